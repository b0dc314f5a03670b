//! A recording of the field study (`field`): the feature space with the
//! training cloud and every held-out run, each corner's transmissibility
//! healthy against faulty, the confusion matrix and the report.

use std::path::Path;

use anyhow::Result;
use nalgebra::DMatrix;
use rerun::blueprint::Blueprint;

use crate::{Writer, chart, entities as e, save};
use diagnostics::field::model::{
    ALL_DAMPERS, COMPONENTS, CORNERS, FieldModel, FieldVerdict, class_names,
};
use diagnostics::field::study::FieldRunOutput;
use diagnostics::kernel::ml::PcaParams;
use diagnostics::kernel::output::RecordingSummary;
use diagnostics::kernel::signal::series::TimeSeries;
use diagnostics::kernel::signal::transmissibility::Curve;

/// One colour per class: grey for healthy, then a hue per corner, light
/// for the spring, mid for the damper and dark for the tyre, and red for
/// all four dampers worn.
fn class_color(class: usize) -> rerun::Rgba32 {
    const HUES: [[[u8; 3]; COMPONENTS]; CORNERS] = [
        [[150, 190, 255], [40, 100, 230], [10, 30, 120]],
        [[255, 190, 130], [230, 110, 10], [130, 50, 0]],
        [[160, 230, 160], [40, 160, 60], [0, 80, 20]],
        [[240, 170, 240], [180, 60, 180], [90, 10, 90]],
    ];
    let [r, g, b] = match class {
        0 => [150, 150, 150],
        ALL_DAMPERS => [220, 30, 40],
        c => HUES[(c - 1) / COMPONENTS][(c - 1) % COMPONENTS],
    };
    rerun::Rgba32::from_rgb(r, g, b)
}

/// The class of each point by id: its name and colour, which the viewer
/// shows as a legend and on hover.
fn class_context() -> rerun::AnnotationContext {
    let names = class_names();
    rerun::AnnotationContext::new(
        names
            .iter()
            .enumerate()
            .map(|(class, name)| (class as u16, name.as_str(), class_color(class))),
    )
}

pub fn write(path: &Path, out: &FieldRunOutput, markdown: &str) -> Result<RecordingSummary> {
    write_with_layout(path, out, markdown, crate::blueprint::field())
}

/// The field recording laid out by `layout`.
pub fn write_with_layout(
    path: &Path,
    out: &FieldRunOutput,
    markdown: &str,
    layout: Blueprint,
) -> Result<RecordingSummary> {
    save(path, "suspension_field", Some(layout), |w| {
        w.feature_space(out)?;
        for corner in 0..CORNERS {
            let curves: Vec<chart::Curve> = out
                .examples
                .iter()
                .map(|example| chart::Curve {
                    name: &example.name,
                    label: &example.label,
                    frequency: &example.frequency,
                    magnitude: &example.magnitude[corner],
                })
                .collect();
            w.chart(&e::transmissibility(corner + 1), &curves)?;
        }
        let r = &out.report;
        w.confusion(
            e::FIELD_CONFUSION_IMAGE,
            e::FIELD_CONFUSION_TABLE,
            &r.classes,
            &r.target.metrics.confusion,
        )?;
        w.text(e::FIELD_REPORT, markdown)
    })
}

/// A row of scores as a point of the 3-D feature space.
fn point(m: &DMatrix<f64>, i: usize) -> [f32; 3] {
    [m[(i, 0)] as f32, m[(i, 1)] as f32, m[(i, 2)] as f32]
}

impl Writer {
    /// The model's scaled inputs on their first three principal axes: the
    /// training runs, and the held-out runs, known and unknown.
    fn feature_space(&mut self, out: &FieldRunOutput) -> Result<()> {
        let model = &out.model;
        let z = DMatrix::from_fn(model.references.len(), model.input_names.len(), |r, c| {
            model.references[r].inputs[c]
        });
        let pca = PcaParams { components: 3 }.fit(&z)?;
        let train = pca.transform(&z);
        let space = self.entity(e::FIELD_SPACE);
        self.rec.log_static(space, &class_context())?;
        let reach = (0..train.nrows())
            .flat_map(|i| point(&train, i))
            .fold(0.0f32, |m, v| m.max(v.abs()));
        let axes = self.entity(e::FIELD_AXES);
        self.rec.log_static(
            axes,
            &rerun::Arrows3D::from_vectors([
                [reach, 0.0, 0.0],
                [0.0, reach, 0.0],
                [0.0, 0.0, reach],
            ])
            .with_labels(["principal axis 1", "principal axis 2", "principal axis 3"])
            .with_colors([rerun::Color::from_rgb(110, 110, 110)]),
        )?;
        let path = self.entity(e::FIELD_TRAINING);
        self.rec.log_static(
            path,
            &rerun::Points3D::new((0..train.nrows()).map(|i| point(&train, i)))
                .with_class_ids(model.references.iter().map(|r| r.class as u16))
                .with_radii([0.03]),
        )?;
        let held: Vec<Vec<f64>> = out
            .held_out
            .iter()
            .map(|s| model.scaled(&s.features, s.speed))
            .collect();
        let h = DMatrix::from_fn(held.len(), model.input_names.len(), |r, c| held[r][c]);
        self.held_out(out, &pca.transform(&h))?;
        self.summary.pca_points += train.nrows();
        Ok(())
    }

    /// The held-out runs at their `scores`, the known ones and the unknown
    /// ones apart, each labelled right or wrong.
    fn held_out(&mut self, out: &FieldRunOutput, scores: &DMatrix<f64>) -> Result<()> {
        for (entity, unknown) in [(e::FIELD_HELD_OUT, false), (e::FIELD_UNKNOWN, true)] {
            let rows: Vec<usize> = (0..out.judged.len())
                .filter(|&i| out.judged[i].unknown == unknown)
                .collect();
            let path = self.entity(entity);
            let labels = rows.iter().map(|&i| {
                let j = &out.judged[i];
                format!(
                    "{}: {}",
                    j.run.id,
                    if j.right() { "right" } else { "wrong" }
                )
            });
            self.rec.log_static(
                path,
                &rerun::Points3D::new(rows.iter().map(|&i| point(scores, i)))
                    .with_class_ids(
                        rows.iter()
                            .map(|&i| out.judged[i].run.condition.class() as u16),
                    )
                    .with_radii([if unknown { 0.09 } else { 0.06 }])
                    .with_labels(labels)
                    .with_show_labels(false),
            )?;
            self.summary.pca_points += rows.len();
        }
        Ok(())
    }
}

/// A recording of one field diagnosis: the channels, each corner's
/// transmissibility the verdict was read from (sensor noise included), and
/// the verdict.
pub fn write_diagnosis(
    path: &Path,
    model: &FieldModel,
    series: &TimeSeries,
    (verdict, curves): (&FieldVerdict, &[Curve]),
) -> Result<RecordingSummary> {
    save(path, "suspension_field_diagnosis", None, |w| {
        for name in model.sensors.channels() {
            w.trace(
                &format!("{}/{name}", e::DIAGNOSIS),
                &series.time,
                series.channel(&name)?,
            )?;
        }
        for (corner, curve) in curves.iter().enumerate() {
            let measured = chart::Curve {
                name: "measured",
                label: "measured, its sensor noise included",
                frequency: &curve.frequency,
                magnitude: &curve.magnitude,
            };
            w.chart(&e::transmissibility(corner + 1), &[measured])?;
        }
        w.text(e::VERDICT, verdict.text())
    })
}
