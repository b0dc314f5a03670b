//! Principal component analysis by SVD (nalgebra), with a fixed sign
//! convention so that results are reproducible: the largest-magnitude
//! loading of each component is positive (scikit-learn's `svd_flip` on V).

use anyhow::{Result, bail};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PcaParams {
    pub components: usize,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pca {
    pub mean: Vec<f64>,
    /// One row per component, one column per input feature.
    pub components: Vec<Vec<f64>>,
    /// Variance along each component (ddof 1, as scikit-learn).
    pub explained_variance: Vec<f64>,
    pub explained_variance_ratio: Vec<f64>,
}

impl PcaParams {
    pub fn fit(&self, x: &DMatrix<f64>) -> Result<Pca> {
        let (n, m) = x.shape();
        if self.components == 0 || self.components > m.min(n) {
            bail!(
                "PCA: {} components asked of {n} samples x {m} features",
                self.components
            );
        }
        let mean: Vec<f64> = x.column_iter().map(|c| c.sum() / n as f64).collect();
        let centred = DMatrix::from_fn(n, m, |r, c| x[(r, c)] - mean[c]);
        let svd = centred.svd(false, true);
        let vt = svd.v_t.expect("asked for V^T");
        let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
        order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
        let total: f64 = svd.singular_values.iter().map(|s| s * s).sum();
        let mut components = Vec::new();
        let mut explained_variance = Vec::new();
        let mut explained_variance_ratio = Vec::new();
        for &k in order.iter().take(self.components) {
            let mut row: Vec<f64> = vt.row(k).iter().copied().collect();
            let largest = row
                .iter()
                .copied()
                .fold(0.0f64, |a, v| if v.abs() > a.abs() { v } else { a });
            if largest < 0.0 {
                row.iter_mut().for_each(|v| *v = -*v);
            }
            components.push(row);
            let s2 = svd.singular_values[k].powi(2);
            explained_variance.push(s2 / (n as f64 - 1.0));
            explained_variance_ratio.push(if total > 0.0 { s2 / total } else { 0.0 });
        }
        Ok(Pca {
            mean,
            components,
            explained_variance,
            explained_variance_ratio,
        })
    }
}

impl Pca {
    /// Scores: one row per sample, one column per component.
    pub fn transform(&self, x: &DMatrix<f64>) -> DMatrix<f64> {
        DMatrix::from_fn(x.nrows(), self.components.len(), |r, k| {
            self.components[k]
                .iter()
                .enumerate()
                .map(|(c, w)| (x[(r, c)] - self.mean[c]) * w)
                .sum()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_axis_of_a_line_of_points() {
        // Pairs of points either side of the line y = 2x, offset along
        // its normal: the first axis is exactly (1, 2) / sqrt 5.
        let rows: Vec<f64> = (0..10)
            .flat_map(|i| {
                let t = i as f64 - 4.5;
                [t + 0.2, 2.0 * t - 0.1, t - 0.2, 2.0 * t + 0.1]
            })
            .collect();
        let x = DMatrix::from_row_slice(20, 2, &rows);
        let pca = PcaParams { components: 2 }.fit(&x).unwrap();
        let axis = &pca.components[0];
        let norm = 5f64.sqrt();
        assert!((axis[0] - 1.0 / norm).abs() < 1e-12 && (axis[1] - 2.0 / norm).abs() < 1e-12);
        assert!(pca.explained_variance[0] > 100.0 * pca.explained_variance[1]);
        assert!((pca.explained_variance_ratio.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        let scores = pca.transform(&x);
        assert!(scores.column(0).sum().abs() < 1e-9, "centred scores");
        assert!(PcaParams { components: 3 }.fit(&x).is_err());
    }
}
