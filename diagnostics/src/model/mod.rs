//! The diagnosis models, one file each, and the model file they share: JSON
//! with a schema version, refused whole when the version or any number is
//! not what this program reads.
//!
//! - [`paper`]: the paper's pipeline (z-score, PCA, K-means, network) on
//!   one channel.
//! - [`field`]: corner, component and severity from eight accelerometers
//!   and the speed, on any road.
//! - [`baseline`]: a car's own healthy signature, and a drive judged
//!   against it.
//! - [`feedback`]: runs a field model called unknown, labelled, fed back.
//! - [`learned`]: windows fed back into a paper model.

pub mod baseline;
pub mod feedback;
pub mod field;
pub mod learned;
pub mod paper;

use std::path::Path;

use anyhow::{Context, Result, bail};
use serde::Serialize;
use serde::de::DeserializeOwned;

/// Writes a model file atomically, and only one that reads back: JSON has
/// no NaN (serde writes it as null), so a number that is none would leave
/// a file no program reads.
pub(crate) fn save<T: Serialize + ModelFile>(path: &Path, model: &T) -> Result<()> {
    let json = serde_json::to_vec_pretty(model)?;
    parse::<T>(path, serde_json::from_slice(&json)?)
        .with_context(|| format!("{} not written: it would not read back", path.display()))?;
    crate::atomic::write_atomically(path, |file| {
        std::io::Write::write_all(file, &json)?;
        Ok(())
    })
}

/// What a model file holds: its schema version, and the check that its
/// parts fit together and its numbers mean something.
pub(crate) trait ModelFile: DeserializeOwned {
    const SCHEMA_VERSION: u32;
    fn check(&self) -> Result<()>;
}

/// A model file's JSON, read once.
fn read(path: &Path) -> Result<serde_json::Value> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| {
        format!(
            "{} is not a model file (invalid or truncated JSON)",
            path.display()
        )
    })
}

/// The model in `value`, read from `path`; a file of another schema
/// version, with unknown keys or whose parts do not fit together is an
/// error naming the file.
fn parse<T: ModelFile>(path: &Path, value: serde_json::Value) -> Result<T> {
    let version = T::SCHEMA_VERSION;
    match value.get("schema_version").and_then(|v| v.as_u64()) {
        Some(v) if v == u64::from(version) => {}
        Some(v) => bail!(
            "{} has model schema version {v}; this program reads version {version}",
            path.display()
        ),
        None => bail!("{} is not a model file (no schema_version)", path.display()),
    }
    let model: T = serde_json::from_value(value)
        .with_context(|| format!("{} is not a valid model file", path.display()))?;
    model
        .check()
        .map_err(|e| anyhow::anyhow!("{} is not a valid model file: {e}", path.display()))?;
    Ok(model)
}

/// Reads and checks a model file of kind `T`.
pub(crate) fn load<T: ModelFile>(path: &Path) -> Result<T> {
    parse(path, read(path)?)
}

/// A model file of either kind.
pub enum Model {
    Paper(Box<paper::PaperModel>),
    Field(Box<field::FieldModel>),
}

impl Model {
    /// Reads a model file: a field model by its `kind`, else a paper model.
    pub fn load(path: &Path) -> Result<Self> {
        let value = read(path)?;
        Ok(match value.get("kind").and_then(|k| k.as_str()) {
            Some(field::KIND) => Model::Field(Box::new(parse(path, value)?)),
            _ => Model::Paper(Box::new(parse(path, value)?)),
        })
    }
}
