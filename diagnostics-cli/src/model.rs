//! A model file of any kind, told apart by what it says it is.

use std::path::Path;

use anyhow::Result;
use diagnostics::field::model::{FieldModel, KIND};
use diagnostics::kernel::model_file::{parse, read};
use diagnostics::paper::model::PaperModel;

/// A model file of either kind.
pub enum Model {
    Paper(Box<PaperModel>),
    Field(Box<FieldModel>),
}

impl Model {
    /// Reads a model file: a field model by its `kind`, else a paper model.
    pub fn load(path: &Path) -> Result<Self> {
        let value = read(path)?;
        Ok(match value.get("kind").and_then(|k| k.as_str()) {
            Some(KIND) => Model::Field(Box::new(parse(path, value)?)),
            _ => Model::Paper(Box::new(parse(path, value)?)),
        })
    }
}
