//! The learning stages, each with a params struct, `fit` and
//! `transform`/`predict`, in the manner of linfa. Data are matrices with
//! one row per sample.

pub mod evaluate;
pub mod isotonic;
pub mod kmeans;
pub mod mlp;
pub mod pca;
pub mod product;
pub mod scaler;

pub use isotonic::Isotonic;
pub use kmeans::{KMeans, KMeansParams};
pub use mlp::{Mlp, MlpParams};
pub use pca::{Pca, PcaParams};
pub use scaler::Scaler;

/// Squared Euclidean distance.
pub fn sq_dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}
