//! The paper run as a recording: every run's traces on a `sim_time`
//! timeline, the PCA scores with clusters, boundaries and outliers, the
//! training curves, the confusion matrix, the driver's exposure, and the
//! report's tables, laid out by [`crate::blueprint::paper`].

use std::path::Path;

use anyhow::Result;
use rerun::blueprint::Blueprint;

use crate::clusters::Diagnosed;
use crate::{Writer, entities as e, save};
use diagnostics::exposure::iso2631::{CAUTION_AW, Exposure};
use diagnostics::exposure::study::ExposureRow;
use diagnostics::kernel::output::RecordingSummary;
use diagnostics::paper::dataset::Measured;
use diagnostics::paper::model::PaperModel;
use diagnostics::paper::plan::{Road, Run, Scenario};
use diagnostics::paper::report;
use diagnostics::paper::study::PaperRun;

/// Writes the recording of a paper run to `path`, with the default layout.
pub fn write(path: &Path, paper: &PaperRun) -> Result<RecordingSummary> {
    write_with_layout(path, paper, crate::blueprint::paper(&paper.scenario))
}

/// Writes the recording of a paper run to `path`, laid out by `layout`.
pub fn write_with_layout(
    path: &Path,
    paper: &PaperRun,
    layout: Blueprint,
) -> Result<RecordingSummary> {
    save(path, "suspension_diagnostics", Some(layout), |w| {
        for (run, measured) in &paper.training {
            w.run(e::TRAINING_RUNS, run, measured, &paper.scenario)?;
        }
        for (run, measured, _) in &paper.tests {
            w.run(e::TEST_RUNS, run, measured, &paper.scenario)?;
        }
        let model = &paper.model;
        let rows: Vec<usize> = (0..paper.dataset.rows.len()).collect();
        let training = model.windows(&paper.dataset.matrix(&rows));
        let tests: Vec<Diagnosed> = paper
            .tests
            .iter()
            .enumerate()
            .map(|(i, (_, _, verdict))| Diagnosed {
                // Table 4 names the sets; a short label stays readable
                // where two sets' outliers lie close together.
                title: format!("Set-{}", i + 1),
                verdict,
            })
            .collect();
        w.clusters(model, &training, &tests)?;
        let v = &paper.report.validation;
        w.training(model, &v.holdout.confusion_matrix, &v.classes)?;
        w.exposure(&paper.report.exposure)?;
        let r = &paper.report;
        w.text(e::TABLE3, report::table3(r))?;
        w.text(e::TABLE4, report::table4(r))?;
        w.text(e::TABLE5, report::table5(r))?;
        w.text(e::FEEDBACK, report::feedback(r))?;
        w.text(
            e::EXPOSURE_TABLE,
            diagnostics::exposure::report::exposure(&r.exposure),
        )?;
        w.text(e::REPORT, report::markdown(r))
    })
}

/// A figure of the exposure study: its entity name and how to read it.
type Figure = (&'static str, fn(&Exposure) -> f64);

/// The figures of the exposure study plotted against the fault.
const EXPOSURE_FIGURES: [Figure; 4] = [
    ("a8", |e| e.a8),
    ("a_w", |e| e.a_w),
    ("vdv", |e| e.vdv),
    ("caution_hours", |e| e.caution_hours),
];

impl Writer {
    /// The FMU's channels, the measured signal and the events of one run.
    fn run(
        &mut self,
        kind: &str,
        run: &Run,
        measured: &Measured,
        scenario: &Scenario,
    ) -> Result<()> {
        let base = e::run(kind, &run.id);
        let series = &measured.series;
        for (name, values) in &series.channels {
            self.trace(&format!("{base}/{name}"), &series.time, values)?;
        }
        self.around_fault(&base, measured, scenario)?;
        let step = scenario.step;
        let start = scenario.fault_time + scenario.settle_samples as f64 * step;
        let time: Vec<f64> = (0..measured.signal.len())
            .map(|i| start + i as f64 * step)
            .collect();
        self.trace(&format!("{base}/{}", e::MEASURED), &time, &measured.signal)?;

        let events = self.entity(&format!("{base}/{}", e::EVENTS));
        let mut marks = vec![(
            scenario.fault_time,
            format!("fault: corner spring loses {:.0} %", run.reduction),
        )];
        if matches!(run.road, Road::StepUp | Road::StepDown) {
            marks.push((
                scenario.step_time,
                "the front wheels reach the road step".into(),
            ));
        }
        let f = &scenario.features;
        for k in 0..f.windows(measured.signal.len()) {
            let t0 = start + (k * f.hop) as f64 * step;
            let t1 = t0 + f.window as f64 * step;
            marks.push((t0, format!("analysis window {}: {t0:.2}-{t1:.2} s", k + 1)));
        }
        for (t, text) in marks {
            self.rec.set_duration_secs("sim_time", t);
            self.rec.log(
                events.as_str(),
                &rerun::TextLog::new(text).with_level(rerun::TextLogLevel::INFO),
            )?;
        }
        self.rec.reset_time();
        Ok(())
    }

    /// The model's channel around the fault, where a run's trace parts from
    /// the others'.
    fn around_fault(&mut self, base: &str, measured: &Measured, scenario: &Scenario) -> Result<()> {
        let series = &measured.series;
        let Some((_, values)) = series.channels.iter().find(|(n, _)| *n == scenario.channel) else {
            return Ok(());
        };
        let (from, to) = (
            scenario.fault_time - e::BEFORE_FAULT,
            scenario.fault_time + e::AFTER_FAULT,
        );
        let (time, values): (Vec<f64>, Vec<f64>) = series
            .time
            .iter()
            .zip(values)
            .filter(|(t, _)| (from..=to).contains(*t))
            .unzip();
        let path = format!("{base}/{}/{}", e::AROUND_FAULT, scenario.channel);
        self.trace(&path, &time, &values)
    }

    /// The loss and gradient norm by iteration, and the hold-out's
    /// confusion matrix as a heat map and a table.
    fn training(
        &mut self,
        model: &PaperModel,
        confusion_matrix: &[Vec<usize>],
        classes: &[String],
    ) -> Result<()> {
        let history = &model.classifier.network.history;
        let iterations: Vec<i64> = history.iter().map(|h| h.iteration as i64).collect();
        let loss: Vec<f64> = history.iter().map(|h| h.loss).collect();
        let gradient: Vec<f64> = history.iter().map(|h| h.gradient_norm).collect();
        for (path, chart, values) in [
            (e::LOSS, e::LOSS_CHART, &loss),
            (e::GRADIENT_NORM, e::GRADIENT_NORM_CHART, &gradient),
        ] {
            self.summary.training_samples +=
                self.sequence(path, "iteration", &iterations, values)?;
            self.bars(chart, &iterations, values)?;
        }

        self.confusion(
            e::CONFUSION_IMAGE,
            e::CONFUSION_TABLE,
            classes,
            confusion_matrix,
        )
    }

    /// Each figure of each road against the fault reduction, as curves on
    /// the `reduction_pct` timeline and as bar charts, and A(8)'s caution
    /// zone edges beside the curves.
    fn exposure(&mut self, rows: &[ExposureRow]) -> Result<()> {
        let percent = |r: &ExposureRow| r.reduction.round() as i64;
        for of_road in rows.chunk_by(|a, b| a.road == b.road) {
            let reductions: Vec<i64> = of_road.iter().map(percent).collect();
            for (figure, get) in EXPOSURE_FIGURES {
                let values: Vec<f64> = of_road.iter().map(|r| get(&r.exposure)).collect();
                let road = &of_road[0].road;
                self.summary.exposure_samples += self.sequence(
                    &e::exposure(figure, road),
                    "reduction_pct",
                    &reductions,
                    &values,
                )?;
                self.bars(&e::exposure_chart(figure, road), &reductions, &values)?;
            }
        }
        let lo = rows.iter().map(percent).min().unwrap_or(0);
        let hi = rows.iter().map(percent).max().unwrap_or(0);
        for (edge, value) in [("lower", CAUTION_AW.0), ("upper", CAUTION_AW.1)] {
            self.summary.exposure_samples += self.sequence(
                &e::caution_zone(edge),
                "reduction_pct",
                &[lo, hi],
                &[value; 2],
            )?;
        }
        Ok(())
    }
}
