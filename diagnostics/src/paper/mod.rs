//! The paper's run: its plan (the sweep of faults and roads), the feature
//! dataset and its labels (Table 2), the model (z-score, PCA, K-means, a
//! 20-10 ReLU network), the study end to end and its report.

pub mod dataset;
pub mod feedback;
pub mod labels;
pub mod model;
pub mod plan;
pub mod report;
pub mod study;
