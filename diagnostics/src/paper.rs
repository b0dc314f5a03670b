//! The paper end to end (Sections 4-6): the training sweep through the FMU,
//! the model, its validation, and the eight test sets of Tables 4 and 5,
//! then what the paper's title promises and it leaves out, the driver's
//! exposure to vibration. What it computes is data, which the report and
//! recording modules render; nothing here knows of them.

use std::path::Path;

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use crate::cosim::Fmu;
use crate::dataset::{Dataset, Measured, measure_runs};
use crate::exposure::ExposureRow;
use crate::labels::LabelTable;
use crate::model::paper::{
    Cluster, ClusterDistance, PaperModel, Provenance, TrainParams, Validation, Verdict,
};
use crate::scenario::{Run, Scenario};

/// The accuracy the paper reports for its network (Section 5.4).
pub const PAPER_ACCURACY: f64 = 0.971;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Table3Row {
    /// 1-based, in severity order.
    pub cluster: usize,
    #[serde(flatten)]
    pub stats: Cluster,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Table4Row {
    pub set: usize,
    pub road: String,
    pub reduction: f64,
    pub prediction: String,
    pub confidence: f64,
    pub outlier: bool,
    pub outlier_windows: usize,
    pub windows: usize,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Table5Row {
    pub set: usize,
    pub road: String,
    pub reduction: f64,
    pub clusters: Vec<ClusterDistance>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PaperReport {
    pub fmu_guid: String,
    pub runs: usize,
    pub windows: usize,
    pub explained_variance_ratio: Vec<f64>,
    pub table3: Vec<Table3Row>,
    pub validation: Validation,
    pub paper_accuracy: f64,
    pub boundary_margin: f64,
    pub table4: Vec<Table4Row>,
    pub table5: Vec<Table5Row>,
    /// ISO 2631-1 at the driver's seat, by road and fault severity.
    pub exposure: Vec<ExposureRow>,
}

/// Everything the `paper` command computes, with the runs and verdicts
/// kept for whoever draws them.
pub struct PaperRun {
    pub report: PaperReport,
    pub model: PaperModel,
    pub dataset: Dataset,
    pub scenario: Scenario,
    pub training: Vec<(Run, Measured)>,
    pub tests: Vec<(Run, Measured, Verdict)>,
}

pub fn run(fmu_path: &Path, scenario: &Scenario, params: &TrainParams) -> Result<PaperRun> {
    let fmu = Fmu::open(fmu_path)?;
    let table = LabelTable::default();
    let runs = scenario.training_runs();
    let training = measure_runs(&fmu, scenario, &runs, "sweep")?;
    let dataset = Dataset::from_runs(scenario, &runs, &training)?;
    let provenance = Provenance {
        fmu_guid: Some(fmu.guid().to_string()),
        scenario: Some(serde_json::to_value(scenario)?),
        dataset: None,
        train: params.clone(),
        tool: format!("diagnostics {}", env!("CARGO_PKG_VERSION")),
    };
    let measurement = scenario.measurement();
    let bar = crate::progress::bar(1, "training");
    let (model, validation) = PaperModel::fit(
        &dataset,
        &table,
        measurement,
        scenario.features.clone(),
        params,
        provenance,
    )?;
    bar.finish_and_clear();

    let tests = scenario.test_runs();
    let test_runs = measure_runs(&fmu, scenario, &tests, "test sets")?;
    let mut table4 = Vec::new();
    let mut table5 = Vec::new();
    let mut test_verdicts = Vec::new();
    for (i, (run, measured)) in tests.iter().zip(&test_runs).enumerate() {
        let verdict = model
            .diagnose(&measured.signal)
            .with_context(|| format!("test set {}", run.id))?;
        table4.push(Table4Row {
            set: i + 1,
            road: run.road.label().into(),
            reduction: run.reduction,
            prediction: verdict.class.clone(),
            confidence: verdict.confidence,
            outlier: verdict.unknown_pattern,
            outlier_windows: verdict.outlier_windows,
            windows: verdict.windows,
        });
        table5.push(Table5Row {
            set: i + 1,
            road: run.road.label().into(),
            reduction: run.reduction,
            clusters: verdict.clusters.clone(),
        });
        test_verdicts.push((run.clone(), measured.clone(), verdict));
    }
    let exposure = crate::exposure::study(&fmu, scenario)?;
    let report = PaperReport {
        fmu_guid: fmu.guid().to_string(),
        runs: runs.len(),
        windows: dataset.rows.len(),
        explained_variance_ratio: model.pca.explained_variance_ratio.clone(),
        table3: model
            .clusters
            .iter()
            .enumerate()
            .map(|(k, c)| Table3Row {
                cluster: k + 1,
                stats: c.clone(),
            })
            .collect(),
        validation,
        paper_accuracy: PAPER_ACCURACY,
        boundary_margin: model.boundary_margin,
        table4,
        table5,
        exposure,
    };
    Ok(PaperRun {
        report,
        model,
        dataset,
        scenario: scenario.clone(),
        training: runs.into_iter().zip(training).collect(),
        tests: test_verdicts,
    })
}
