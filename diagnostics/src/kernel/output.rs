//! An output folder whose `report.json` is written last: its presence means
//! the run is complete. Every file goes in atomically (see [`atomic`]).
//!
//! [`atomic`]: crate::kernel::atomic

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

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
    /// Points of the curves of the frequency charts.
    #[serde(default)]
    pub spectrum_samples: usize,
    /// Every entity path logged to.
    pub entities: Vec<String>,
}

/// `report.json`: the report and what the recording holds.
#[derive(Serialize)]
struct ReportFile<'a, R> {
    #[serde(flatten)]
    report: &'a R,
    recording: RecordingSummary,
}

/// An output folder being written: made, and without its `report.json`
/// until [`Folder::finish`] writes it again.
pub struct Folder {
    dir: PathBuf,
}

impl Folder {
    /// Makes `dir` and removes its `report.json`: until the report is
    /// written again, the folder does not look complete.
    pub fn begin(dir: &Path) -> Result<Folder> {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        remove_if_present(&dir.join("report.json"))?;
        Ok(Folder {
            dir: dir.to_path_buf(),
        })
    }

    pub fn join(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// `report.md`, the recording by `record`, and last `report.json`, the
    /// report with what the recording holds.
    pub fn finish<R: Serialize>(
        self,
        markdown: &str,
        report: &R,
        record: impl FnOnce(&Path) -> Result<RecordingSummary>,
    ) -> Result<()> {
        use std::io::Write;
        crate::kernel::atomic::write_atomically(&self.join("report.md"), |f| {
            Ok(f.write_all(markdown.as_bytes())?)
        })?;
        let recording = record(&self.join("recording.rrd"))?;
        crate::kernel::atomic::write_atomically(&self.join("report.json"), |f| {
            serde_json::to_writer_pretty(f, &ReportFile { report, recording })?;
            Ok(())
        })
    }
}

pub fn remove_if_present(path: &Path) -> Result<()> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(e).with_context(|| format!("cannot remove {}", path.display()))
        }
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_looks_complete_only_once_it_is_finished() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("report.json"), "{}").unwrap();
        let folder = Folder::begin(dir.path()).unwrap();
        assert!(
            !dir.path().join("report.json").exists(),
            "an old report goes first"
        );
        let summary = |_: &Path| -> Result<RecordingSummary> { anyhow::bail!("no recording") };
        let failed = folder.finish("# report", &1, summary);
        assert!(failed.is_err());
        assert!(
            !dir.path().join("report.json").exists(),
            "a failed run is not complete"
        );
        assert!(dir.path().join("report.md").exists());
    }
}
