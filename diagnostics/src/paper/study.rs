//! The paper end to end (Sections 4-6): the training sweep through the FMU,
//! the model, its validation, and the eight test sets of Tables 4 and 5,
//! then what the paper's title promises and it leaves out, the driver's
//! exposure to vibration. What it computes is data, which its report and
//! the `diagnostics-rerun` crate render; nothing here knows of them.

use std::path::Path;

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use crate::exposure::study::ExposureRow;
use crate::kernel::sim::cosim::Fmu;
use crate::paper::dataset::{Dataset, Measured, measure_runs};
use crate::paper::labels::LabelTable;
use crate::paper::model::{
    Cluster, ClusterDistance, Learned, PaperModel, Provenance, TrainParams, Validation, Verdict,
};
use crate::paper::plan::{Run, Scenario};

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
    #[serde(flatten)]
    pub judged: Judgement,
}

/// What a model makes of a run: Table 4's cells.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Judgement {
    pub prediction: String,
    pub confidence: f64,
    /// Some window lies outside every cluster: an unknown pattern.
    pub outlier: bool,
    pub outlier_windows: usize,
    pub windows: usize,
}

impl From<&Verdict> for Judgement {
    fn from(v: &Verdict) -> Self {
        Judgement {
            prediction: v.class.clone(),
            confidence: v.confidence,
            outlier: v.unknown_pattern,
            outlier_windows: v.outlier_windows,
            windows: v.windows,
        }
    }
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
    /// The unusual roads fed back into training, and Table 4 again; none
    /// when the scenario has no feedback reductions.
    pub feedback: Option<Feedback>,
}

/// One test set of Table 4 before and after the feedback.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FeedbackRow {
    pub set: usize,
    pub road: String,
    pub reduction: f64,
    /// The class Table 2 gives the set's reduction.
    pub truth: String,
    pub before: Judgement,
    pub after: Judgement,
}

/// The paper's future work done: the unusual roads, at reductions other
/// than the test sets', fed back into training with their true labels.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Feedback {
    /// The runs fed back.
    pub runs: Vec<String>,
    pub windows: usize,
    /// The paper's hold-out of the usual road's windows (the same windows
    /// before and after: fed-back windows are never held out).
    pub holdout_accuracy_before: f64,
    pub holdout_accuracy_after: f64,
    /// Table 4's eight sets, with the same measured signals.
    pub table4: Vec<FeedbackRow>,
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
    /// The model after the feedback, if any, and the dataset it was
    /// refitted on.
    pub learned: Option<(PaperModel, Dataset)>,
}

/// The paper's run end to end through the FMU at `fmu_path`: the sweep,
/// the model fitted on it, Tables 3-5, the feedback and the driver's
/// exposure.
pub fn run(fmu_path: &Path, scenario: &Scenario, params: &TrainParams) -> Result<PaperRun> {
    let fmu = Fmu::open(fmu_path)?;
    let table = LabelTable::default();
    let runs = scenario.training_runs();
    let training = measure_runs(&fmu, scenario, &runs, "sweep")?;
    let dataset = Dataset::from_runs(scenario, &runs, &training)?;
    let provenance = Provenance::first_fit(scenario, (Some(fmu.guid().to_string()), None), params)?;
    let measurement = scenario.measurement();
    // The runs that do not depend on the model are simulated while it is
    // fitted, so that neither waits for the other's last thread.
    let tests = scenario.test_runs();
    let feedback_runs = scenario.feedback_runs();
    let (fitted, measured) = rayon::join(
        || {
            let bar = crate::kernel::progress::bar(1, "training");
            let fitted = PaperModel::fit(
                &dataset,
                &table,
                measurement,
                scenario.features.clone(),
                params,
                provenance,
            );
            bar.finish_and_clear();
            fitted
        },
        || -> Result<_> {
            Ok((
                measure_runs(&fmu, scenario, &tests, "test sets")?,
                measure_runs(&fmu, scenario, &feedback_runs, "feedback")?,
            ))
        },
    );
    let (model, validation) = fitted?;
    let (test_runs, feedback_measured) = measured?;
    let (table4, table5, test_verdicts) = judge_tests(&model, &tests, &test_runs)?;
    // The exposure study does not depend on the model either: it fills
    // the threads the refit's network starts leave idle.
    let (fed_back, exposure) = rayon::join(
        || {
            feed_back(
                scenario,
                &model,
                (&dataset, &validation),
                (&feedback_runs, &feedback_measured),
                &test_verdicts,
            )
        },
        || crate::exposure::study::study(&fmu, &scenario.exposure, scenario),
    );
    let (learned, feedback) = fed_back?.unzip();
    let report = PaperReport {
        fmu_guid: fmu.guid().to_string(),
        runs: runs.len(),
        windows: dataset.rows.len(),
        explained_variance_ratio: model.pca.explained_variance_ratio.clone(),
        table3: table3(&model),
        validation,
        paper_accuracy: PAPER_ACCURACY,
        boundary_margin: model.boundary_margin,
        table4,
        table5,
        exposure: exposure?,
        feedback,
    };
    Ok(PaperRun {
        report,
        model,
        dataset,
        scenario: scenario.clone(),
        training: runs.into_iter().zip(training).collect(),
        tests: test_verdicts,
        learned,
    })
}

/// Table 3: the clusters in severity order.
fn table3(model: &PaperModel) -> Vec<Table3Row> {
    model
        .clusters
        .iter()
        .enumerate()
        .map(|(k, c)| Table3Row {
            cluster: k + 1,
            stats: c.clone(),
        })
        .collect()
}

/// A test set, as measured and as judged.
type Tested = (Run, Measured, Verdict);

/// Tables 4 and 5: each test set as `model` judges it, and the verdicts.
fn judge_tests(
    model: &PaperModel,
    tests: &[Run],
    measured: &[Measured],
) -> Result<(Vec<Table4Row>, Vec<Table5Row>, Vec<Tested>)> {
    let mut table4 = Vec::new();
    let mut table5 = Vec::new();
    let mut verdicts = Vec::new();
    for (i, (run, measured)) in tests.iter().zip(measured).enumerate() {
        let verdict = model
            .diagnose(&measured.signal)
            .with_context(|| format!("test set {}", run.id))?;
        table4.push(Table4Row {
            set: i + 1,
            road: run.road.label().into(),
            reduction: run.reduction,
            judged: Judgement::from(&verdict),
        });
        table5.push(Table5Row {
            set: i + 1,
            road: run.road.label().into(),
            reduction: run.reduction,
            clusters: verdict.clusters.clone(),
        });
        verdicts.push((run.clone(), measured.clone(), verdict));
    }
    Ok((table4, table5, verdicts))
}

/// Feeds the scenario's feedback `runs`, as `measured`, back into
/// `model`'s training `data` (of which `validation` is the first fit's)
/// with their true labels, and judges the test sets again; none without
/// feedback runs.
fn feed_back(
    scenario: &Scenario,
    model: &PaperModel,
    (data, validation): (&Dataset, &Validation),
    (runs, measured): (&[Run], &[Measured]),
    tests: &[(Run, Measured, Verdict)],
) -> Result<Option<((PaperModel, Dataset), Feedback)>> {
    let labels = &model.labels;
    let reductions = &scenario.feedback_reductions;
    if reductions.is_empty() {
        return Ok(None);
    }
    let mut added = Dataset::from_runs(scenario, runs, measured)?;
    // The scenario's check keeps feedback reductions out of Table 2's gaps.
    for row in &mut added.rows {
        row.learned = labels
            .label(row.reduction)
            .map(|c| labels.name(c).to_string());
    }
    let learned = Learned {
        source: format!(
            "the unusual roads at {} %",
            reductions
                .iter()
                .map(|r| r.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        label: "by reduction".into(),
        reduction: None,
        noise: None,
        windows: added.rows.len(),
    };
    let bar = crate::kernel::progress::bar(1, "feedback");
    let (after, after_holdout, all) = model.learn(data, &added, learned)?;
    bar.finish_and_clear();
    let table4 = tests
        .iter()
        .enumerate()
        .map(|(i, (run, measured, before))| {
            let verdict = after
                .diagnose(&measured.signal)
                .with_context(|| format!("test set {} after feedback", run.id))?;
            Ok(FeedbackRow {
                set: i + 1,
                road: run.road.label().into(),
                reduction: run.reduction,
                truth: labels
                    .label(run.reduction)
                    .map_or("-", |c| labels.name(c))
                    .to_string(),
                before: Judgement::from(before),
                after: Judgement::from(&verdict),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let feedback = Feedback {
        runs: runs.iter().map(|r| r.id.clone()).collect(),
        windows: added.rows.len(),
        holdout_accuracy_before: validation.holdout.accuracy,
        holdout_accuracy_after: after_holdout.accuracy,
        table4,
    };
    Ok(Some(((after, all), feedback)))
}
