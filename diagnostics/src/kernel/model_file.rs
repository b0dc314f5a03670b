//! The model file every diagnosis model is saved as: JSON with a schema
//! version, refused whole when the version or any number is not what this
//! program reads.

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
    crate::kernel::atomic::write_atomically(path, |file| {
        std::io::Write::write_all(file, &json)?;
        Ok(())
    })
}

/// What a model file holds: its schema version, and the check that its
/// parts fit together and its numbers mean something.
pub trait ModelFile: DeserializeOwned {
    const SCHEMA_VERSION: u32;
    fn check(&self) -> Result<()>;
}

/// A model file's JSON, read once.
pub fn read(path: &Path) -> Result<serde_json::Value> {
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
pub fn parse<T: ModelFile>(path: &Path, value: serde_json::Value) -> Result<T> {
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
