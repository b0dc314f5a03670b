//! Rerun recordings (`.rrd`), one module per recording, with the entity
//! paths of [`entities`] shared by the writers and the [`blueprint`]:
//!
//! - [`paper`]: the paper run, with the default layout;
//! - [`diagnosis`]: one diagnosis among the model's clusters;
//! - [`health`]: one exposure to vibration;
//! - [`toolchain`]: the car with and without a controller in the loop;
//! - [`field`]: the field model's feature space, features and confusion.

pub mod blueprint;
mod chart;
mod clusters;
pub mod diagnosis;
pub mod entities;
pub mod field;
pub mod health;
pub mod paper;
pub mod toolchain;

use std::path::Path;

use anyhow::{Context, Result};
pub use diagnostics::kernel::output::RecordingSummary;
use rerun::blueprint::Blueprint;
use rerun::{RecordingStream, RecordingStreamBuilder, TimeColumn};

/// A recording being written, counting what it holds.
struct Writer {
    rec: RecordingStream,
    summary: RecordingSummary,
}

impl Writer {
    /// Notes `path` as logged to.
    fn entity(&mut self, path: &str) -> String {
        if !self.summary.entities.iter().any(|e| e == path) {
            self.summary.entities.push(path.to_string());
        }
        path.to_string()
    }

    /// A whole channel at once on the `sim_time` timeline, as columns.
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

    /// `values` against `at` as a static bar chart: visible whichever
    /// timeline the viewer shows.
    fn bars(&mut self, path: &str, at: &[i64], values: &[f64]) -> Result<()> {
        let path = self.entity(path);
        self.rec
            .log_static(path, &rerun::BarChart::new(values).with_abscissa(at))?;
        Ok(())
    }

    /// A confusion matrix (rows: true class) as a heat map at `image` and
    /// a markdown table at `table_path`.
    fn confusion(
        &mut self,
        image: &str,
        table_path: &str,
        classes: &[String],
        confusion_matrix: &[Vec<usize>],
    ) -> Result<()> {
        // 40 px cells, white to blue by the share of the true class.
        let n = confusion_matrix.len();
        let cell = 40usize;
        let side = n * cell;
        let mut rgb = vec![0u8; side * side * 3];
        for (r, row) in confusion_matrix.iter().enumerate() {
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
        let image = self.entity(image);
        self.rec.log_static(
            image,
            &rerun::Image::from_rgb24(rgb, [side as u32, side as u32]),
        )?;
        let mut table = format!(
            "rows: true class, columns: predicted ({})\n\n",
            classes.join(", ")
        );
        diagnostics::kernel::markdown::confusion(&mut table, classes, confusion_matrix);
        self.text(table_path, table)
    }

    /// A static markdown document.
    fn text(&mut self, path: &str, markdown: impl Into<String>) -> Result<()> {
        let path = self.entity(path);
        self.rec
            .log_static(path, &rerun::TextDocument::from_markdown(markdown.into()))?;
        Ok(())
    }
}

/// Records to `path` atomically ([`diagnostics::kernel::atomic::commit`]):
/// a failure never leaves a recording that looks complete.
fn save(
    path: &Path,
    application_id: &'static str,
    blueprint: Option<Blueprint>,
    body: impl FnOnce(&mut Writer) -> Result<()>,
) -> Result<RecordingSummary> {
    diagnostics::kernel::atomic::commit(path, |partial| {
        let mut builder = RecordingStreamBuilder::new(application_id);
        if let Some(blueprint) = blueprint {
            builder = builder.with_blueprint(blueprint);
        }
        let rec = builder
            .save(partial)
            .with_context(|| format!("cannot write {}", partial.display()))?;
        let mut w = Writer {
            rec,
            summary: RecordingSummary::default(),
        };
        body(&mut w)?;
        w.rec.flush_blocking().context("flushing the recording")?;
        Ok(w.summary)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failing_recording_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.rrd");
        let err = save(&path, "test", None, |w| {
            w.trace("x", &[0.0, 0.01], &[1.0, 2.0])?;
            anyhow::bail!("the run failed half way")
        })
        .unwrap_err();
        assert!(err.to_string().contains("half way"));
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert!(left.is_empty(), "{left:?}");

        let summary = save(&path, "test", None, |w| {
            w.trace("x", &[0.0, 0.01], &[1.0, 2.0])
        })
        .unwrap();
        assert_eq!(summary.trace_samples, 2);
        assert!(std::fs::metadata(&path).unwrap().len() > 100);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
