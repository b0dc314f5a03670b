//! The paper run as a rerun recording (`.rrd`): every run's traces on a
//! `sim_time` timeline, the PCA scores with clusters, boundaries and
//! outliers in 2-D and 3-D, the training curves on an `iteration`
//! timeline, the confusion matrix and the tables, the driver's exposure on a
//! `reduction_pct` timeline, and a default blueprint that lays them out.

use std::path::Path;

use anyhow::{Context, Result};
use rerun::blueprint::{
    Blueprint, ContainerLike, Grid, Spatial2DView, Spatial3DView, Tabs, TextDocumentView,
    TimeSeriesView, Vertical,
};
use rerun::{RecordingStream, RecordingStreamBuilder, TimeColumn};
use serde::{Deserialize, Serialize};

use crate::dataset::Measured;
use crate::exposure::ExposureRow;
use crate::health::{CAUTION_AW, Exposure, HealthParams, running_rms, weigh};
use crate::pipeline::{DiagnosisModel, Verdict};
use crate::report::{PaperRun, confusion as confusion_table, markdown};
use crate::scenario::{Road, Run, Scenario};
use crate::series::TimeSeries;

/// What was written, so that a reader can check that nothing was lost.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RecordingSummary {
    /// Scalar samples logged on the `sim_time` timeline.
    pub trace_samples: usize,
    /// Scalar samples logged on the `iteration` timeline.
    pub training_samples: usize,
    /// Points logged in the PCA views (2-D and 3-D together).
    pub pca_points: usize,
    /// Scalar samples logged on the `reduction_pct` timeline.
    pub exposure_samples: usize,
    /// Every entity path logged to.
    pub entities: Vec<String>,
}

/// Cluster colours, mildest to most severe.
const COLORS: [[u8; 3]; 4] = [[46, 160, 67], [230, 180, 30], [235, 110, 30], [200, 30, 45]];
/// Class id of the test-set points, drawn apart from the clusters.
const TEST_CLASS: u16 = 10;
const OUTLIER_CLASS: u16 = 11;

fn run_path(kind: &str, run: &Run) -> String {
    format!(
        "runs/{kind}/{}/r{:03}",
        run.road.name(),
        run.reduction.round() as i64
    )
}

struct Writer {
    rec: RecordingStream,
    summary: RecordingSummary,
}

impl Writer {
    fn entity(&mut self, path: &str) -> String {
        if !self.summary.entities.iter().any(|e| e == path) {
            self.summary.entities.push(path.to_string());
        }
        path.to_string()
    }

    /// A whole channel at once, as columns.
    fn trace(&mut self, path: &str, time: &[f64], values: &[f64]) -> Result<()> {
        let path = self.entity(path);
        self.rec.send_columns(
            path,
            [TimeColumn::new_duration_secs(
                "sim_time",
                time.iter().copied(),
            )],
            rerun::Scalars::new(values.iter().copied()).columns_of_unit_batches()?,
        )?;
        self.summary.trace_samples += values.len();
        Ok(())
    }

    /// A whole series at once on the sequence timeline `timeline`; returns
    /// the number of samples.
    fn sequence(
        &mut self,
        path: &str,
        timeline: &'static str,
        indices: &[i64],
        values: &[f64],
    ) -> Result<usize> {
        let path = self.entity(path);
        self.rec.send_columns(
            path,
            [TimeColumn::new_sequence(timeline, indices.iter().copied())],
            rerun::Scalars::new(values.iter().copied()).columns_of_unit_batches()?,
        )?;
        Ok(values.len())
    }

    /// The FMU's channels, the measured signal and the events of one run.
    fn run(
        &mut self,
        kind: &str,
        run: &Run,
        measured: &Measured,
        scenario: &Scenario,
    ) -> Result<()> {
        let base = run_path(kind, run);
        let series = &measured.series;
        for (name, values) in &series.channels {
            self.trace(&format!("{base}/{name}"), &series.time, values)?;
        }
        let step = scenario.step;
        let start = scenario.fault_time + scenario.settle_samples as f64 * step;
        let time: Vec<f64> = (0..measured.signal.len())
            .map(|i| start + i as f64 * step)
            .collect();
        self.trace(&format!("{base}/measured"), &time, &measured.signal)?;

        let events = self.entity(&format!("{base}/events"));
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
    /// Each figure of each road against the fault reduction, and A(8)'s
    /// caution zone edges beside them.
    fn exposure(&mut self, rows: &[ExposureRow]) -> Result<()> {
        let percent = |r: &ExposureRow| r.reduction.round() as i64;
        for of_road in rows.chunk_by(|a, b| a.road == b.road) {
            let reductions: Vec<i64> = of_road.iter().map(percent).collect();
            for (figure, get) in EXPOSURE_FIGURES {
                let values: Vec<f64> = of_road.iter().map(|r| get(&r.exposure)).collect();
                let path = format!("health/{figure}/{}", of_road[0].road);
                self.summary.exposure_samples +=
                    self.sequence(&path, "reduction_pct", &reductions, &values)?;
            }
        }
        let lo = rows.iter().map(percent).min().unwrap_or(0);
        let hi = rows.iter().map(percent).max().unwrap_or(0);
        for (edge, value) in [("lower", CAUTION_AW.0), ("upper", CAUTION_AW.1)] {
            let path = format!("health/a8/caution_zone_{edge}");
            self.summary.exposure_samples +=
                self.sequence(&path, "reduction_pct", &[lo, hi], &[value; 2])?;
        }
        Ok(())
    }
}

fn circle(center: [f32; 2], radius: f32) -> Vec<[f32; 2]> {
    (0..=64)
        .map(|i| {
            let a = i as f32 / 64.0 * std::f32::consts::TAU;
            [center[0] + radius * a.cos(), center[1] + radius * a.sin()]
        })
        .collect()
}

fn point2(p: &[f64]) -> [f32; 2] {
    [p[0] as f32, p.get(1).copied().unwrap_or(0.0) as f32]
}

fn point3(p: &[f64]) -> [f32; 3] {
    [
        p[0] as f32,
        p.get(1).copied().unwrap_or(0.0) as f32,
        p.get(2).copied().unwrap_or(0.0) as f32,
    ]
}

impl Writer {
    fn pca(
        &mut self,
        model: &DiagnosisModel,
        train_scores: &[Vec<f64>],
        train_clusters: &[u16],
        tests: &[(Run, Verdict)],
    ) -> Result<()> {
        let mut classes: Vec<(u16, String, rerun::Rgba32)> = model
            .clusters
            .iter()
            .zip(COLORS)
            .enumerate()
            .map(|(k, (c, [r, g, b]))| {
                let range = match (c.reduction_min, c.reduction_max) {
                    (Some(a), Some(b)) => format!("{a:.0}-{b:.0} %"),
                    _ => "no run".into(),
                };
                (
                    k as u16,
                    format!("cluster {}: {range}", k + 1),
                    rerun::Rgba32::from_rgb(r, g, b),
                )
            })
            .collect();
        classes.push((
            TEST_CLASS,
            "test set window".into(),
            rerun::Rgba32::from_rgb(60, 110, 220),
        ));
        classes.push((
            OUTLIER_CLASS,
            "outlier (unknown pattern)".into(),
            rerun::Rgba32::from_rgb(150, 30, 200),
        ));
        let context = self.entity("pca");
        self.rec.log_static(
            context,
            &rerun::AnnotationContext::new(
                classes
                    .iter()
                    .map(|(id, label, color)| (*id, label.as_str(), *color)),
            ),
        )?;

        let centroids: Vec<&[f64]> = model
            .clusters
            .iter()
            .map(|c| c.centroid.as_slice())
            .collect();
        let labels: Vec<String> = (1..=centroids.len())
            .map(|k| format!("centroid {k}"))
            .collect();
        let ids: Vec<u16> = (0..centroids.len() as u16).collect();

        // 2-D: the first two components.
        let path = self.entity("pca/2d/training");
        self.rec.log_static(
            path,
            &rerun::Points2D::new(train_scores.iter().map(|p| point2(p)))
                .with_class_ids(train_clusters.iter().copied())
                .with_radii([0.04])
                .with_show_labels(false),
        )?;
        let path = self.entity("pca/2d/centroids");
        self.rec.log_static(
            path,
            &rerun::Points2D::new(centroids.iter().map(|c| point2(c)))
                .with_class_ids(ids.clone())
                .with_labels(labels.clone())
                .with_radii([0.15]),
        )?;
        let path = self.entity("pca/2d/boundaries");
        self.rec.log_static(
            path,
            &rerun::LineStrips2D::new(
                model
                    .clusters
                    .iter()
                    .map(|c| circle(point2(&c.centroid), model.outlier_radius(c) as f32)),
            )
            .with_class_ids(ids.clone()),
        )?;
        // 3-D: three components, boundaries as spheres.
        let path = self.entity("pca/3d/training");
        self.rec.log_static(
            path,
            &rerun::Points3D::new(train_scores.iter().map(|p| point3(p)))
                .with_class_ids(train_clusters.iter().copied())
                .with_radii([0.04])
                .with_show_labels(false),
        )?;
        let path = self.entity("pca/3d/centroids");
        self.rec.log_static(
            path,
            &rerun::Points3D::new(centroids.iter().map(|c| point3(c)))
                .with_class_ids(ids.clone())
                .with_labels(labels)
                .with_radii([0.15]),
        )?;
        let path = self.entity("pca/3d/boundaries");
        self.rec.log_static(
            path,
            &rerun::Ellipsoids3D::from_centers_and_radii(
                centroids.iter().map(|c| point3(c)),
                model
                    .clusters
                    .iter()
                    .map(|c| model.outlier_radius(c) as f32),
            )
            .with_class_ids(ids)
            .with_fill_mode(rerun::FillMode::MajorWireframe),
        )?;
        self.summary.pca_points += 2 * (train_scores.len() + centroids.len());

        // The test sets of Table 4, their outlier windows labelled with the
        // distance to the nearest outlier radius.
        for (i, (run, verdict)) in tests.iter().enumerate() {
            let set = format!("set{}", i + 1);
            let (outside, inside): (Vec<&Vec<f64>>, Vec<&Vec<f64>>) =
                verdict.scores.iter().partition(|p| model.beyond(p) > 0.0);
            let title = format!("Set-{} {} {:.0} %", i + 1, run.road.label(), run.reduction);
            let path = self.entity(&format!("pca/2d/test_sets/{set}"));
            self.rec.log_static(
                path,
                &rerun::Points2D::new(inside.iter().map(|p| point2(p)))
                    .with_class_ids([TEST_CLASS])
                    .with_radii([0.06])
                    .with_show_labels(false),
            )?;
            let path = self.entity(&format!("pca/3d/test_sets/{set}"));
            self.rec.log_static(
                path,
                &rerun::Points3D::new(inside.iter().map(|p| point3(p)))
                    .with_class_ids([TEST_CLASS])
                    .with_radii([0.06])
                    .with_show_labels(false),
            )?;
            // One label per set, on its farthest window, so that the view
            // stays readable.
            let gaps: Vec<f64> = outside.iter().map(|p| model.beyond(p)).collect();
            let farthest = (0..gaps.len()).max_by(|&a, &b| gaps[a].total_cmp(&gaps[b]));
            let labels: Vec<String> = (0..gaps.len())
                .map(|j| {
                    if Some(j) == farthest {
                        format!("{title}: {:.2} beyond the nearest boundary", gaps[j])
                    } else {
                        String::new()
                    }
                })
                .collect();
            let path = self.entity(&format!("pca/2d/outliers/{set}"));
            self.rec.log_static(
                path,
                &rerun::Points2D::new(outside.iter().map(|p| point2(p)))
                    .with_class_ids([OUTLIER_CLASS])
                    .with_labels(labels.clone())
                    .with_radii([0.08]),
            )?;
            let path = self.entity(&format!("pca/3d/outliers/{set}"));
            self.rec.log_static(
                path,
                &rerun::Points3D::new(outside.iter().map(|p| point3(p)))
                    .with_class_ids([OUTLIER_CLASS])
                    .with_labels(labels)
                    .with_radii([0.08]),
            )?;
            self.summary.pca_points += 2 * verdict.scores.len();
        }
        Ok(())
    }

    fn training(
        &mut self,
        model: &DiagnosisModel,
        confusion: &[Vec<usize>],
        classes: &[String],
    ) -> Result<()> {
        let history = &model.network.history;
        let iterations: Vec<i64> = history.iter().map(|h| h.iteration as i64).collect();
        for (name, values) in [
            (
                "training/loss",
                history.iter().map(|h| h.loss).collect::<Vec<_>>(),
            ),
            (
                "training/gradient_norm",
                history.iter().map(|h| h.gradient_norm).collect(),
            ),
        ] {
            self.summary.training_samples +=
                self.sequence(name, "iteration", &iterations, &values)?;
        }

        // The confusion matrix as a heat map: 40 px cells, white to blue by
        // the share of the true class.
        let n = confusion.len();
        let cell = 40usize;
        let side = n * cell;
        let mut rgb = vec![0u8; side * side * 3];
        for (r, row) in confusion.iter().enumerate() {
            let total = row.iter().sum::<usize>().max(1) as f64;
            for (c, &v) in row.iter().enumerate() {
                let share = v as f64 / total;
                let color = [
                    (255.0 * (1.0 - share)) as u8,
                    (255.0 * (1.0 - 0.6 * share)) as u8,
                    255,
                ];
                for y in r * cell..(r + 1) * cell {
                    for x in c * cell..(c + 1) * cell {
                        rgb[(y * side + x) * 3..(y * side + x) * 3 + 3].copy_from_slice(&color);
                    }
                }
            }
        }
        let path = self.entity("training/confusion_matrix");
        self.rec.log_static(
            path,
            &rerun::Image::from_rgb24(rgb, [side as u32, side as u32]),
        )?;
        let mut table = format!(
            "rows: true class, columns: predicted ({})\n\n",
            classes.join(", ")
        );
        confusion_table(&mut table, classes, confusion);
        let path = self.entity("training/confusion_matrix_table");
        self.rec
            .log_static(path, &rerun::TextDocument::from_markdown(table))?;
        Ok(())
    }
}

/// The layout a newcomer sees first: traces on the left, the clusters in
/// the middle, training and tables on the right.
fn blueprint() -> Blueprint {
    let traces: Vec<ContainerLike> = Road::ALL
        .iter()
        .map(|road| {
            TimeSeriesView::new(format!("test sets: {}", road.label()))
                .with_origin(format!("runs/test/{}", road.name()))
                .into()
        })
        .collect();
    let training_traces = TimeSeriesView::new("training sweep: measured acc_corner1")
        .with_origin("runs/training")
        .with_contents(["+ runs/training/**/measured"]);
    Blueprint::new(Grid::new([
        Vertical::new(std::iter::once(training_traces.into()).chain(traces)).into(),
        Vertical::new([
            Spatial2DView::new("PCA 2-D: clusters, boundaries, test-set windows inside them")
                .with_origin("pca/2d")
                .with_contents(["+ pca/2d/**", "- pca/2d/outliers/**"])
                .into(),
            Spatial2DView::new("PCA 2-D: with the outliers (unknown patterns)")
                .with_origin("pca/2d")
                .into(),
            Spatial3DView::new("PCA 3-D").with_origin("pca/3d").into(),
        ])
        .into(),
        Vertical::new([
            TimeSeriesView::new("training: loss and gradient norm (iteration timeline)")
                .with_origin("training")
                .with_contents(["+ training/loss", "+ training/gradient_norm"])
                .into(),
            TimeSeriesView::new(
                "driver's A(8) by road against the fault, caution zone edges (reduction_pct timeline)",
            )
            .with_origin("health/a8")
            .into(),
            Spatial2DView::new("confusion matrix")
                .with_origin("training/confusion_matrix")
                .into(),
            Tabs::new([
                TextDocumentView::new("confusion matrix table")
                    .with_origin("training/confusion_matrix_table")
                    .into(),
                TextDocumentView::new("Table 3")
                    .with_origin("tables/table3")
                    .into(),
                TextDocumentView::new("Table 4")
                    .with_origin("tables/table4")
                    .into(),
                TextDocumentView::new("Table 5")
                    .with_origin("tables/table5")
                    .into(),
                TextDocumentView::new("driver exposure (ISO 2631-1)")
                    .with_origin("tables/exposure")
                    .into(),
                TextDocumentView::new("report")
                    .with_origin("tables/report")
                    .into(),
            ])
            .into(),
        ])
        .into(),
    ]))
}

/// Splits the report's markdown into its tables by heading.
fn section(md: &str, heading: &str) -> String {
    let start = md.find(heading).unwrap_or(0);
    let rest = &md[start..];
    let end = rest[2..].find("\n## ").map_or(rest.len(), |e| e + 3);
    rest[..end].to_string()
}

/// Records to `path` through a sibling partial file renamed at the end, so
/// that a failure never leaves a recording that looks complete.
fn save(
    path: &Path,
    application_id: &'static str,
    blueprint: Option<Blueprint>,
    body: impl FnOnce(&mut Writer) -> Result<()>,
) -> Result<RecordingSummary> {
    let partial = path.with_extension("rrd.partial");
    let mut builder = RecordingStreamBuilder::new(application_id);
    if let Some(blueprint) = blueprint {
        builder = builder.with_blueprint(blueprint);
    }
    let result = (|| {
        let rec = builder
            .save(&partial)
            .with_context(|| format!("cannot write {}", partial.display()))?;
        let mut w = Writer {
            rec,
            summary: RecordingSummary::default(),
        };
        body(&mut w)?;
        w.rec.flush_blocking().context("flushing the recording")?;
        drop(w.rec);
        std::fs::rename(&partial, path)
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(w.summary)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&partial);
    }
    result
}

/// Writes the recording of a paper run to `path`.
pub fn write(path: &Path, paper: &PaperRun) -> Result<RecordingSummary> {
    save(path, "suspension_diagnostics", Some(blueprint()), |w| {
        paper_body(w, paper)
    })
}

fn paper_body(w: &mut Writer, paper: &PaperRun) -> Result<()> {
    for (run, measured) in &paper.training {
        w.run("training", run, measured, &paper.scenario)?;
    }
    for (run, measured, _) in &paper.tests {
        w.run("test", run, measured, &paper.scenario)?;
    }

    let model = &paper.model;
    let rows: Vec<usize> = (0..paper.dataset.rows.len()).collect();
    let scores = model.scores(&paper.dataset.matrix(&rows));
    let train_scores: Vec<Vec<f64>> = scores
        .row_iter()
        .map(|r| r.iter().copied().collect())
        .collect();
    let centroids: Vec<Vec<f64>> = model.clusters.iter().map(|c| c.centroid.clone()).collect();
    let train_clusters: Vec<u16> = train_scores
        .iter()
        .map(|p| crate::ml::kmeans::nearest(&centroids, p).0 as u16)
        .collect();
    let tests: Vec<(Run, Verdict)> = paper
        .tests
        .iter()
        .map(|(r, _, v)| (r.clone(), v.clone()))
        .collect();
    w.pca(model, &train_scores, &train_clusters, &tests)?;
    w.training(
        model,
        &paper.report.validation.holdout.confusion_matrix,
        &paper.report.validation.classes,
    )?;
    w.exposure(&paper.report.exposure)?;

    let md = markdown(&paper.report);
    for (name, heading) in [
        ("tables/table3", "## Table 3"),
        ("tables/table4", "## Table 4"),
        ("tables/table5", "## Table 5"),
        (
            "tables/exposure",
            "## Beyond the paper: the driver's exposure",
        ),
    ] {
        let entity = w.entity(name);
        w.rec.log_static(
            entity,
            &rerun::TextDocument::from_markdown(section(&md, heading)),
        )?;
    }
    let report = w.entity("tables/report");
    w.rec
        .log_static(report, &rerun::TextDocument::from_markdown(md))?;
    Ok(())
}

/// A recording of one diagnosis (`diagnose --rrd`): the analysed signal,
/// its windows among the model's clusters, and the verdict.
pub fn write_diagnosis(
    path: &Path,
    model: &DiagnosisModel,
    signal: &[f64],
    verdict: &Verdict,
) -> Result<RecordingSummary> {
    save(path, "suspension_diagnosis", None, |w| {
        diagnosis_body(w, model, signal, verdict)
    })
}

fn diagnosis_body(
    w: &mut Writer,
    model: &DiagnosisModel,
    signal: &[f64],
    verdict: &Verdict,
) -> Result<()> {
    let m = &model.measurement;
    let step = 1.0 / model.features.sample_rate;
    let start = m.fault_time + m.settle_samples as f64 * step;
    let time: Vec<f64> = (0..signal.len()).map(|i| start + i as f64 * step).collect();
    w.trace(&format!("diagnosis/{}", m.channel), &time, signal)?;
    let run = Run {
        id: "diagnosis".into(),
        reduction: f64::NAN,
        road: Road::Usual,
        noise_seed: 0,
    };
    w.pca(model, &[], &[], &[(run, verdict.clone())])?;
    let text = format!(
        "# Verdict\n\nclass **{}** (confidence {:.1} %)\n\n{}\n",
        verdict.class,
        100.0 * verdict.confidence,
        if verdict.unknown_pattern {
            format!(
                "UNKNOWN PATTERN: {} of {} windows lie outside every cluster; do not trust the class.",
                verdict.outlier_windows, verdict.windows
            )
        } else {
            "Within the known clusters: the class can be trusted.".to_string()
        }
    );
    let path_text = w.entity("diagnosis/verdict");
    w.rec
        .log_static(path_text, &rerun::TextDocument::from_markdown(text))?;
    Ok(())
}

/// A recording of one exposure (`health --rrd`): the signal, its weighted
/// form and running r.m.s. on `sim_time`, and the figures.
pub fn write_health(
    path: &Path,
    series: &TimeSeries,
    channel: &str,
    start: usize,
    params: &HealthParams,
    exposure: &Exposure,
) -> Result<RecordingSummary> {
    let (time, signal) = (&series.time[..], series.channel(channel)?);
    let rate = series.sample_rate()?;
    save(path, "suspension_health", None, |w| {
        let weighted = weigh(signal, rate, params.weighting);
        let name = params.weighting.name();
        w.trace(&format!("health/{channel}"), time, signal)?;
        w.trace(&format!("health/{channel}_{name}"), time, &weighted)?;
        let running = running_rms(&weighted[start..], rate, params.running_tau);
        let width = time.len() - start - running.len();
        w.trace(
            &format!("health/running_rms_{name}"),
            &time[start + width..],
            &running,
        )?;
        let figures = w.entity("health/figures");
        w.rec.log_static(
            figures,
            &rerun::TextDocument::from_markdown(format!(
                "# ISO 2631-1 from t = {} s\n\n```\n{}```\n",
                time[start],
                exposure.text()
            )),
        )?;
        Ok(())
    })
}
