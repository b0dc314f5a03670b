//! Windows to feed back into a paper model's training (the paper's future
//! work): one run's, with its true class, or a dataset's labelled ones.

use anyhow::{Context, Result, bail};

use crate::kernel::signal::noise::Noise;
use crate::paper::dataset::{Dataset, Row};
use crate::paper::model::{Learned, PaperModel};

/// The windows of one run's analysed `signal` (from `source`, with `noise`
/// added), marked with their true class `label`.
pub fn run_windows(
    model: &PaperModel,
    signal: &[f64],
    (source, noise): (String, Option<Noise>),
    label: &str,
    reduction: Option<f64>,
) -> Result<(Dataset, Learned)> {
    if model.labels.index(label).is_none() {
        let names: Vec<&str> = model
            .labels
            .classes
            .iter()
            .map(|c| c.name.as_str())
            .collect();
        bail!(
            "--label '{label}' is not a class of the model ({})",
            names.join(", ")
        );
    }
    if let Some(r) = reduction.filter(|r| !(0.0..=100.0).contains(r)) {
        bail!("--reduction {r} is not a percentage 0-100");
    }
    // A run of its own in the cross-validations, whatever file it came from.
    let run = format!("learned/{}", model.provenance.learned.len() + 1);
    let rows = model
        .features
        .extract(signal, model.measurement.sample_rate)
        .with_context(|| source.clone())?
        .into_iter()
        .enumerate()
        .map(|(window, features)| Row {
            run: run.clone(),
            road: "learned".into(),
            reduction: reduction.unwrap_or(f64::NAN),
            window,
            features,
            learned: Some(label.to_string()),
        })
        .collect::<Vec<_>>();
    let learned = Learned {
        source,
        label: label.to_string(),
        reduction,
        noise,
        windows: rows.len(),
    };
    let added = Dataset {
        feature_names: model.feature_names.clone(),
        rows,
    };
    Ok((added, learned))
}

/// The labelled windows of a dataset (`sweep`'s CSV, read from `source`),
/// each marked with the class its reduction has.
pub fn labelled_windows(
    model: &PaperModel,
    mut data: Dataset,
    source: &str,
) -> Result<(Dataset, Learned)> {
    let mut rows = Vec::new();
    for mut row in data.rows {
        if let Some(class) = row.class(&model.labels)? {
            row.learned = Some(model.labels.name(class).to_string());
            rows.push(row);
        }
    }
    if rows.is_empty() {
        bail!("{source}: no labelled windows to feed back");
    }
    data.rows = rows;
    let learned = Learned {
        source: source.to_string(),
        label: "by reduction".into(),
        reduction: None,
        noise: None,
        windows: data.rows.len(),
    };
    Ok((data, learned))
}
