//! The paper's fault diagnosis (Sections 4-6) driven through any FMI 2.0
//! Co-Simulation FMU: simulate, extract windowed features, cluster and
//! classify, and say when a prediction cannot be trusted.

pub mod cosim;
pub mod dataset;
pub mod evaluate;
pub mod exposure;
pub mod features;
pub mod health;
pub mod labels;
pub mod ml;
pub mod pipeline;
pub mod recording;
pub mod report;
pub mod scenario;
pub mod series;

use std::path::Path;

use anyhow::{Context, Result};

/// Writes `path` through a sibling temporary file and a rename, so that a
/// failure never leaves a file that looks complete.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut std::fs::File) -> Result<()>,
) -> Result<()> {
    let name = path.file_name().context("output path has no file name")?;
    let partial = path.with_file_name(format!(".{}.partial", name.to_string_lossy()));
    let result = (|| {
        let mut file = std::fs::File::create(&partial)
            .with_context(|| format!("cannot create {}", partial.display()))?;
        write(&mut file)?;
        file.sync_all()?;
        std::fs::rename(&partial, path).with_context(|| format!("cannot write {}", path.display()))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&partial);
    }
    result
}
