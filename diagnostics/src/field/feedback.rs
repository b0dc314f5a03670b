//! Runs fed back into a field model: recordings the model called unknown,
//! with the condition a workshop found, join its training runs and every
//! part of the model is fitted again, as `field` fitted it.

use std::path::Path;

use anyhow::{Context, Result, bail};

use crate::field::model::{
    Condition, DriveSpeed, FieldModel, FieldVerdict, Sample, class_names, inputs,
};
use crate::kernel::signal::noise::Noise;
use crate::kernel::signal::series::TimeSeries;

/// The training runs of a feature table (`field`'s `features.csv`, or one
/// `learn` wrote): every row of the set `training`, its inputs named as the
/// model names them.
pub fn read_training(path: &Path, model: &FieldModel) -> Result<Vec<Sample>> {
    let what = || format!("the feature table {}", path.display());
    let mut reader = csv::Reader::from_path(path).with_context(what)?;
    let header = reader.headers().with_context(what)?.clone();
    let column = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .with_context(|| format!("{} has no column '{name}'", path.display()))
    };
    // The features by name, then the speed as run (ln_speed is its log).
    let (_, features) = model
        .input_names
        .split_last()
        .context("a model has inputs")?;
    let inputs: Vec<usize> = features
        .iter()
        .map(|n| column(n))
        .chain([column("speed")])
        .collect::<Result<_>>()?;
    let (class, reduction, set) = (column("class")?, column("reduction")?, column("set")?);
    let mut samples = Vec::new();
    for (line, record) in reader.records().enumerate() {
        let record = record.with_context(what)?;
        if &record[set] != "training" {
            continue;
        }
        let number = |i: usize| -> Result<f64> {
            record[i]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .with_context(|| {
                    format!(
                        "{} row {}: '{}' in column '{}' is not a number",
                        path.display(),
                        line + 2,
                        &record[i],
                        &header[i]
                    )
                })
        };
        let x: Vec<f64> = inputs.iter().map(|&i| number(i)).collect::<Result<_>>()?;
        let c = number(class)?;
        if !(c >= 0.0 && c.fract() == 0.0 && (c as usize) < class_names().len()) {
            bail!(
                "{} row {}: class {c} is not one of the model's",
                path.display(),
                line + 2
            );
        }
        let (&speed, features) = x.split_last().expect("the speed is read");
        if speed <= 0.0 {
            bail!(
                "{} row {}: speed {speed} is not above 0",
                path.display(),
                line + 2
            );
        }
        samples.push(Sample {
            features: features.to_vec(),
            speed,
            condition: Condition::of_class(c as usize, number(reduction)?),
            level: None,
            sensor_fault: None,
        });
    }
    if samples.is_empty() {
        bail!("{} holds no training run", path.display());
    }
    Ok(samples)
}

/// `model` fitted again on its `training` runs and the runs `added` with
/// their true conditions; the rest of its settings are its own. A fleet
/// baseline is fitted on the old model's scaled inputs, so the new model has
/// none until a study fits one again.
pub fn learn(
    model: &FieldModel,
    training: &[Sample],
    added: &[Sample],
    provenance: serde_json::Value,
) -> Result<FieldModel> {
    if added.is_empty() {
        bail!("no run to feed back");
    }
    let all: Vec<Sample> = training.iter().chain(added).cloned().collect();
    FieldModel::fit(
        &all,
        model.seconds,
        model.sensors.clone(),
        model.features.clone(),
        &model.train,
        provenance,
    )
}

/// The condition a workshop names: a class of the model (`healthy`,
/// `corner 2 damper`, ...) and, for a fault, its reduction in percent.
pub fn condition(label: &str, reduction: Option<f64>) -> Result<Condition> {
    let names = class_names();
    let class = names.iter().position(|n| n == label).with_context(|| {
        format!(
            "'{label}' is not a class of the model: {}",
            names.join(", ")
        )
    })?;
    match (class, reduction) {
        (0, None) => Ok(Condition::HEALTHY),
        (0, Some(_)) => bail!("a healthy car has no --reduction"),
        (_, Some(r)) if r > 0.0 && r <= 100.0 => Ok(Condition::of_class(class, r)),
        (_, Some(r)) => bail!("--reduction {r} must be in (0, 100] percent"),
        (_, None) => bail!("--reduction R (percent) says how weak the '{label}' is"),
    }
}

/// The sample of one recording to feed back as `condition`, and what the
/// model said of it. A recording with a sensor fault is refused: its
/// features would teach the model a broken sensor.
pub fn sample_of(
    model: &FieldModel,
    series: &TimeSeries,
    speed: DriveSpeed,
    noise: Option<&Noise>,
    condition: Condition,
) -> Result<(Sample, FieldVerdict)> {
    let (verdict, curves) = model.diagnose_traced(series, speed, noise)?;
    if let Some(f) = &verdict.sensor_fault {
        bail!(
            "{} ({}): a recording with a sensor fault is not fed back",
            f.channel,
            f.why
        );
    }
    let sample = Sample {
        features: model.features.of_curves(&curves)?,
        speed: speed.mean,
        condition,
        level: Some(model.features.level(&curves)?),
        sensor_fault: None,
    };
    Ok((sample, verdict))
}

/// A feature table of `samples` as training runs, which
/// [`read_training`] reads back, for the next `learn`.
pub fn write_training(path: &Path, model: &FieldModel, samples: &[Sample]) -> Result<()> {
    crate::kernel::atomic::write_atomically(path, |file| {
        let mut w = csv::Writer::from_writer(file);
        let mut header = model.input_names.clone();
        header.extend(["class", "reduction", "set", "speed"].map(String::from));
        w.write_record(&header)?;
        for s in samples {
            let mut record: Vec<String> = inputs(&s.features, s.speed)
                .iter()
                .map(|v| v.to_string())
                .collect();
            record.extend([
                s.condition.class().to_string(),
                s.condition.reduction.to_string(),
                "training".into(),
                s.speed.to_string(),
            ]);
            w.write_record(&record)?;
        }
        w.flush()?;
        Ok(())
    })
}
