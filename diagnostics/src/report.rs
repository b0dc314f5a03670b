//! The paper end to end (Sections 4-6): the training sweep through the FMU,
//! the model, its validation, and the eight test sets of Tables 4 and 5,
//! then what the paper's title promises and it leaves out, the driver's
//! exposure to vibration; written as `report.md`, `report.json` and
//! `recording.rrd` beside the dataset and model.

use std::fmt::Write;
use std::path::Path;

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use crate::cosim::Fmu;
use crate::dataset::{Dataset, Measured, measure_runs};
use crate::exposure::ExposureRow;
use crate::health::{CAUTION_AW, CAUTION_VDV, hours_text};
use crate::labels::LabelTable;
use crate::pipeline::{
    Cluster, ClusterDistance, DiagnosisModel, Provenance, TrainParams, Validation, Verdict,
    holdout_mask,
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
    /// What `recording.rrd` holds, once written.
    pub recording: Option<crate::recording::RecordingSummary>,
}

/// Everything the `paper` command computes, with the runs and verdicts
/// kept for whoever draws them.
pub struct PaperRun {
    pub report: PaperReport,
    pub model: DiagnosisModel,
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
        scenario: Some(scenario.clone()),
        dataset: None,
        train: params.clone(),
        tool: format!("diagnostics {}", env!("CARGO_PKG_VERSION")),
    };
    let measurement = scenario.measurement();
    let bar = crate::dataset::progress(1, "training");
    let (model, validation) = DiagnosisModel::fit(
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
        recording: None,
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

impl PaperRun {
    /// `dataset.csv`, `model.json`, `report.md`, `recording.rrd`, then
    /// `report.json`: the report comes last, so its presence means the run
    /// is complete.
    pub fn write(&mut self, out: &Path, params: &TrainParams) -> Result<()> {
        std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
        let _ = std::fs::remove_file(out.join("report.json"));
        let table = &self.model.labels;
        let holdout = holdout_mask(&self.dataset, table, params);
        self.dataset
            .write_csv(&out.join("dataset.csv"), table, &holdout)?;
        self.model.save(&out.join("model.json"))?;
        let md = markdown(&self.report);
        crate::write_atomically(&out.join("report.md"), |f| {
            Ok(std::io::Write::write_all(f, md.as_bytes())?)
        })?;
        self.report.recording = Some(crate::recording::write(&out.join("recording.rrd"), self)?);
        crate::write_atomically(&out.join("report.json"), |f| {
            serde_json::to_writer_pretty(std::io::BufWriter::new(f), &self.report)?;
            Ok(())
        })
    }
}

fn pct(x: f64) -> String {
    format!("{:.1} %", 100.0 * x)
}

/// A confusion matrix as a markdown table (rows: true class).
pub fn confusion(out: &mut String, classes: &[String], m: &[Vec<usize>]) {
    let _ = writeln!(out, "| true \\ predicted | {} |", classes.join(" | "));
    let _ = writeln!(out, "|---|{}", "---|".repeat(classes.len()));
    for (name, row) in classes.iter().zip(m) {
        let cells: Vec<String> = row.iter().map(|v| v.to_string()).collect();
        let _ = writeln!(out, "| {name} | {} |", cells.join(" | "));
    }
}

/// The report as readable tables.
pub fn markdown(r: &PaperReport) -> String {
    let mut s = String::new();
    let v = &r.validation;
    let _ = writeln!(
        s,
        "# Suspension fault diagnosis: the paper's pipeline through the FMU\n"
    );
    let _ = writeln!(
        s,
        "FMU `{}`; {} training runs, {} analysis windows. PCA explained variance ratio of the kept components: {}.\n",
        r.fmu_guid,
        r.runs,
        r.windows,
        r.explained_variance_ratio
            .iter()
            .map(|x| format!("{x:.4}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        s,
        "## Table 3: K-means clusters (K = 4) of the training windows\n"
    );
    let _ = writeln!(
        s,
        "Spring reduction: the runs most of whose windows fall in the cluster; windows: the range of all member windows.\n"
    );
    let _ = writeln!(
        s,
        "| cluster | spring reduction | windows | membership | centroid (PCA) | boundary |\n|---|---|---|---|---|---|"
    );
    let range = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => format!("{a:.0} %-{b:.0} %"),
        _ => "no run".to_string(),
    };
    for row in &r.table3 {
        let c = &row.stats;
        let centroid: Vec<String> = c.centroid.iter().map(|x| format!("{x:.4}")).collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | ({}) | {:.4} |",
            row.cluster,
            range(c.reduction_min, c.reduction_max),
            range(c.window_reduction_min, c.window_reduction_max),
            pct(c.membership),
            centroid.join(", "),
            c.boundary
        );
    }
    let _ = writeln!(
        s,
        "\n## Validation of the neural network (20-10 ReLU, L-BFGS)\n"
    );
    let _ = writeln!(s, "| split | windows tested | accuracy |\n|---|---|---|");
    let _ = writeln!(
        s,
        "| stratified 5 % hold-out of windows (the paper's) | {} | {} |",
        v.holdout.samples,
        pct(v.holdout.accuracy)
    );
    let _ = writeln!(
        s,
        "| whole runs held out ({}) | {} | {} |",
        v.run_held_out.held_out_runs.join(", "),
        v.run_held_out.score.samples,
        pct(v.run_held_out.score.accuracy)
    );
    let _ = writeln!(
        s,
        "| {}-fold cross-validation | {} | {} (folds: {}) |",
        v.k_fold.folds,
        v.k_fold.score.samples,
        pct(v.k_fold.score.accuracy),
        v.k_fold
            .fold_accuracy
            .iter()
            .map(|a| pct(*a))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        s,
        "\nThe paper reports {} on its hold-out.\n",
        pct(r.paper_accuracy)
    );
    let _ = writeln!(s, "Confusion matrix of the hold-out (Fig. 4):\n");
    confusion(&mut s, &v.classes, &v.holdout.confusion_matrix);
    let _ = writeln!(s, "\nConfusion matrix with whole runs held out:\n");
    confusion(&mut s, &v.classes, &v.run_held_out.score.confusion_matrix);
    if !v.gaps.is_empty() {
        let _ = writeln!(
            s,
            "\nReductions in Table 2's gaps (not trained on), windows per predicted class:\n"
        );
        let _ = writeln!(
            s,
            "| reduction | {} | prediction |\n|---|{}---|",
            v.classes.join(" | "),
            "---|".repeat(v.classes.len())
        );
        for g in &v.gaps {
            let counts: Vec<String> = g.counts.iter().map(|c| c.to_string()).collect();
            let _ = writeln!(
                s,
                "| {:.0} % | {} | {} |",
                g.reduction,
                counts.join(" | "),
                g.prediction
            );
        }
    }
    let _ = writeln!(
        s,
        "\n## Table 4: predictions on the test sets (noise unseen in training)\n"
    );
    let _ = writeln!(
        s,
        "| set | road | reduction | prediction | confidence | unknown pattern (outlier windows) |\n|---|---|---|---|---|---|"
    );
    for t in &r.table4 {
        let _ = writeln!(
            s,
            "| Set-{} | {} | {:.0} % | {} | {} | {} ({}/{}) |",
            t.set,
            t.road,
            t.reduction,
            t.prediction,
            pct(t.confidence),
            if t.outlier {
                "yes: do not trust the prediction"
            } else {
                "no"
            },
            t.outlier_windows,
            t.windows
        );
    }
    let _ = writeln!(
        s,
        "\n## Table 5: distance of each set's most anomalous window to each cluster\n"
    );
    let _ = writeln!(
        s,
        "| set | road | reduction | cluster | boundary | outlier radius | distance | outside |\n|---|---|---|---|---|---|---|---|"
    );
    for t in &r.table5 {
        for c in &t.clusters {
            let _ = writeln!(
                s,
                "| Set-{} | {} | {:.0} % | {} | {:.4} | {:.4} | {:.4} | {} |",
                t.set,
                t.road,
                t.reduction,
                c.cluster,
                c.boundary,
                c.outlier_radius,
                c.distance,
                if c.outside { "yes" } else { "no" }
            );
        }
    }
    exposure_markdown(&mut s, &r.exposure);
    s
}

/// The driver's exposure: a summary per road, then every cell.
fn exposure_markdown(s: &mut String, rows: &[ExposureRow]) {
    let Some(first) = rows.first() else {
        return;
    };
    let e = &first.exposure;
    let seat = if first.channel == "acc_seat" {
        " (the body's vertical acceleration under the driver's seat)"
    } else {
        ""
    };
    let _ = writeln!(
        s,
        "\n## Beyond the paper: the driver's exposure (ISO 2631-1)\n\n\
         `{}`{seat}, {} weighted in the frequency domain, \
         over {:.0} s of the faulted run; valid up to {} Hz (half the sampling rate). \
         A(8) and the daily VDV assume {} h a day at the wheel. \
         Health guidance caution zone (Annex B): A(8) {}-{} m/s2, daily VDV {}-{} m/s^1.75.\n",
        first.channel,
        e.weighting.name(),
        e.duration,
        e.valid_up_to_hz,
        e.daily_hours,
        CAUTION_AW.0,
        CAUTION_AW.1,
        CAUTION_VDV.0,
        CAUTION_VDV.1,
    );
    let _ = writeln!(
        s,
        "| road | a_w healthy | a_w worst fault | change | caution zone after, healthy | after, worst fault |\n|---|---|---|---|---|---|"
    );
    for of_road in rows.chunk_by(|a, b| a.road == b.road) {
        let (best, worst) = (&of_road[0], &of_road[of_road.len() - 1]);
        let _ = writeln!(
            s,
            "| {} | {:.3} m/s2 ({:.0} %) | {:.3} m/s2 ({:.0} %) | {:+.0} % | {} | {} |",
            best.label,
            best.exposure.a_w,
            best.reduction,
            worst.exposure.a_w,
            worst.reduction,
            100.0 * (worst.exposure.a_w / best.exposure.a_w - 1.0),
            hours_text(best.exposure.caution_hours),
            hours_text(worst.exposure.caution_hours),
        );
    }
    let _ = writeln!(
        s,
        "\n| road | reduction | a_w (m/s2) | MTVV (m/s2) | crest factor | VDV (m/s^1.75) | A(8) (m/s2) | zone | caution zone after | comfort |\n|---|---|---|---|---|---|---|---|---|---|"
    );
    for r in rows {
        let e = &r.exposure;
        let _ = writeln!(
            s,
            "| {} | {:.0} % | {:.3} | {:.3} | {:.2}{} | {:.3} | {:.3} | {} | {} | {} |",
            r.label,
            r.reduction,
            e.a_w,
            e.mtvv,
            e.crest_factor,
            if e.basic_method_valid { "" } else { " (> 9)" },
            e.vdv,
            e.a8,
            e.zone.label(),
            hours_text(e.caution_hours),
            e.comfort,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::health::{Exposure, HealthParams};

    #[test]
    fn the_exposure_section_names_the_channel_it_judged() {
        let signal: Vec<f64> = (0..3000).map(|i| (0.05 * i as f64).sin()).collect();
        let exposure = Exposure::assess(&signal, 100.0, 500, &HealthParams::default()).unwrap();
        let row = |channel: &str| ExposureRow {
            road: "sine".into(),
            label: "5-mm sinusoidal".into(),
            channel: channel.into(),
            reduction: 0.0,
            exposure: exposure.clone(),
        };
        let mut seat = String::new();
        exposure_markdown(&mut seat, &[row("acc_seat")]);
        assert!(
            seat.contains("`acc_seat` (the body's vertical acceleration under the driver's seat)")
        );
        let mut corner = String::new();
        exposure_markdown(&mut corner, &[row("acc_corner1")]);
        assert!(corner.contains("`acc_corner1`, Wk weighted"), "{corner}");
        assert!(!corner.contains("seat"), "{corner}");
    }
}
