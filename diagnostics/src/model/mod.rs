//! The diagnosis models, one file each, and the model file they share: JSON
//! with a schema version, refused whole when the version or any number is
//! not what this program reads.
//!
//! - [`paper`]: the paper's pipeline (z-score, PCA, K-means, network) on
//!   one channel.
//! - [`field`]: corner, component and severity from eight accelerometers
//!   and the speed, on any road.

pub mod field;
pub mod paper;

use std::path::Path;

use anyhow::{Context, Result, bail};
use serde::Serialize;
use serde::de::DeserializeOwned;

/// Writes a model file atomically.
pub(crate) fn save<T: Serialize>(path: &Path, model: &T) -> Result<()> {
    crate::atomic::write_atomically(path, |file| {
        serde_json::to_writer_pretty(file, model)?;
        Ok(())
    })
}

/// Reads a model file of schema `version`; a file of another version, a
/// damaged file or one with unknown keys is an error naming the file.
pub(crate) fn load<T: DeserializeOwned>(path: &Path, version: u32) -> Result<T> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let value: serde_json::Value = serde_json::from_str(&text).with_context(|| {
        format!(
            "{} is not a model file (invalid or truncated JSON)",
            path.display()
        )
    })?;
    match value.get("schema_version").and_then(|v| v.as_u64()) {
        Some(v) if v == u64::from(version) => {}
        Some(v) => bail!(
            "{} has model schema version {v}; this program reads version {version}",
            path.display()
        ),
        None => bail!("{} is not a model file (no schema_version)", path.display()),
    }
    serde_json::from_value(value)
        .with_context(|| format!("{} is not a valid model file", path.display()))
}

/// A model file of either kind.
pub enum Model {
    Paper(Box<paper::PaperModel>),
    Field(Box<field::FieldModel>),
}

impl Model {
    /// Reads a model file: a field model by its `kind`, else a paper model.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let kind = serde_json::from_str::<serde_json::Value>(&text)
            .ok()
            .and_then(|v| v.get("kind").and_then(|k| k.as_str().map(String::from)));
        match kind.as_deref() {
            Some(field::KIND) => Ok(Model::Field(Box::new(field::FieldModel::load(path)?))),
            _ => Ok(Model::Paper(Box::new(paper::PaperModel::load(path)?))),
        }
    }
}
