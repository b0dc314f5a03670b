//! Entity paths, defined once: the writers log to them and the blueprint
//! lays them out, so the two cannot drift apart.

/// The runs of the training sweep and of the test sets.
pub const TRAINING_RUNS: &str = "runs/training";
pub const TEST_RUNS: &str = "runs/test";
/// One run's channels, below `TRAINING_RUNS` or `TEST_RUNS`.
pub fn run(runs: &str, run_id: &str) -> String {
    format!("{runs}/{run_id}")
}
/// Beside a run's FMU channels: the analysed signal with its sensor noise.
pub const MEASURED: &str = "measured";
/// Beside a run's FMU channels: the fault, road steps and analysis windows.
pub const EVENTS: &str = "events";
/// Beside a run's FMU channels: the model's channel from
/// [`BEFORE_FAULT`] s before the fault to [`AFTER_FAULT`] s after it, a
/// window short enough that the road's cycles are seen one by one.
pub const AROUND_FAULT: &str = "around_fault";
pub const BEFORE_FAULT: f64 = 2.0;
pub const AFTER_FAULT: f64 = 4.0;

/// Holds the annotation context of the clusters' colours.
pub const PCA: &str = "pca";
pub const PCA_2D: &str = "pca/2d";
pub const PCA_3D: &str = "pca/3d";
/// Below `PCA_2D` or `PCA_3D`.
pub const PCA_TRAINING: &str = "training";
pub const PCA_CENTROIDS: &str = "centroids";
pub const PCA_BOUNDARIES: &str = "boundaries";
/// Below `PCA_2D` or `PCA_3D`, then one entity per test set.
pub const PCA_TEST_SETS: &str = "test_sets";
pub const PCA_OUTLIERS: &str = "outliers";

/// The training curves on the `iteration` timeline.
pub const LOSS: &str = "training/loss";
pub const GRADIENT_NORM: &str = "training/gradient_norm";
/// The same curves as bar charts, visible on any timeline.
pub const LOSS_CHART: &str = "training/charts/loss";
pub const GRADIENT_NORM_CHART: &str = "training/charts/gradient_norm";
pub const CONFUSION_IMAGE: &str = "training/confusion_matrix";
pub const CONFUSION_TABLE: &str = "training/confusion_matrix_table";

/// The exposure study's figure `figure` of `road` on the `reduction_pct`
/// timeline.
pub fn exposure(figure: &str, road: &str) -> String {
    format!("health/{figure}/{road}")
}
/// The same as a bar chart by reduction, visible on any timeline.
pub fn exposure_chart(figure: &str, road: &str) -> String {
    format!("health/charts/{figure}/{road}")
}
pub const EXPOSURE_CHARTS: &str = "health/charts";
/// The caution zone's edge `edge` (lower or upper) beside the A(8) curves.
pub fn caution_zone(edge: &str) -> String {
    format!("health/a8/caution_zone_{edge}")
}

pub const TABLE3: &str = "tables/table3";
pub const TABLE4: &str = "tables/table4";
pub const TABLE5: &str = "tables/table5";
pub const FEEDBACK: &str = "tables/feedback";
pub const EXPOSURE_TABLE: &str = "tables/exposure";
pub const REPORT: &str = "tables/report";

/// A recording of one diagnosis.
pub const DIAGNOSIS: &str = "diagnosis";
pub const VERDICT: &str = "diagnosis/verdict";

/// A recording of one exposure.
pub const HEALTH: &str = "health";
pub const HEALTH_FIGURES: &str = "health/figures";

/// The tool-chain study: the seat acceleration of each system, below
/// `SEAT` then `{speed}ms/{system}`, and its two tables.
pub const SEAT: &str = "toolchain/seat";
/// The seats of both systems at `speed`, m/s.
pub fn seat(speed: f64) -> String {
    format!("{SEAT}/{speed}ms")
}
pub const RIDE_TABLE: &str = "toolchain/ride";
pub const VERDICT_TABLE: &str = "toolchain/verdicts";

/// The field study: its feature space (PCA of the model's scaled inputs),
/// the training cloud and the held-out runs; a chart of each corner's
/// transmissibility, healthy and faulty ([`transmissibility`]); the
/// confusion matrix and the report.
pub const FIELD_SPACE: &str = "field/feature_space";
pub const FIELD_TRAINING: &str = "field/feature_space/training";
pub const FIELD_AXES: &str = "field/feature_space/axes";
pub const FIELD_HELD_OUT: &str = "field/feature_space/held_out";
pub const FIELD_UNKNOWN: &str = "field/feature_space/unknown";
/// The chart of corner `corner`'s (1-4) transmissibility: a curve per
/// example, with `axes`, `ticks` and `legend`.
pub fn transmissibility(corner: usize) -> String {
    format!("field/transmissibility/corner{corner}")
}
pub const FIELD_CONFUSION_IMAGE: &str = "field/confusion_matrix";
pub const FIELD_CONFUSION_TABLE: &str = "field/confusion_matrix_table";
pub const FIELD_REPORT: &str = "field/report";
