//! A car's own baseline in use: learned from its healthy drives through
//! the fleet model, and a later drive judged against it. The statistics
//! are the fleet model's ([`crate::field::model::baseline`]).

use anyhow::{Context, Result, bail};

use crate::field::model::baseline::{BaselineVerdict, CarBaseline, DriveInputs};
use crate::field::model::{DriveSpeed, FieldModel, FieldVerdict};
use crate::kernel::signal::sensor_check::SensorFault;
use crate::kernel::signal::series::TimeSeries;
use crate::kernel::signal::transmissibility::Curve;

/// One car's baseline from its healthy drives' recordings, each named and
/// at its speed, and a warning for each drive the fleet model calls
/// faulty, at any confidence: the user vouches for the drives, and a car
/// unlike any the fleet model knows is the one a baseline matters most
/// for. A drive with a sensor fault or beyond the trained speeds is
/// refused by name: a baseline learns from what the sensors truly saw, at
/// speeds the fleet's statistics hold for.
pub fn learn_car(
    model: &FieldModel,
    drives: &[(String, TimeSeries, DriveSpeed)],
) -> Result<(CarBaseline, Vec<String>)> {
    let fleet = model.baseline.as_ref().context(
        "the model has no fleet baseline: a field model fitted by `diagnostics field` has one",
    )?;
    let mut inputs = Vec::with_capacity(drives.len());
    let mut warnings = Vec::new();
    for (name, series, speed) in drives {
        let (verdict, curves) = model
            .diagnose_traced(series, *speed, None)
            .with_context(|| name.clone())?;
        let trained = [model.speed_min, model.speed_max];
        if let Some(why) = refusal(trained, *speed, verdict.sensor_fault.as_ref()) {
            bail!("{name}: {why}");
        }
        if !verdict.healthy && !verdict.unknown {
            warnings.push(format!(
                "{name}: the fleet model calls it {} (confidence {:.2}); learned as this car's \
                 healthy, as its drives are vouched for",
                verdict.class, verdict.confidence
            ));
        }
        let features = model.features.of_curves(&curves)?;
        let level = model.features.level(&curves)?;
        inputs.push(DriveInputs::of(model, &features, *speed, level));
    }
    let names: Vec<&String> = drives.iter().map(|(name, _, _)| name).collect();
    let car = fleet.learn(
        &inputs,
        serde_json::json!({
            "drives": names,
            "warnings": warnings,
            "tool": format!("diagnostics {}", env!("CARGO_PKG_VERSION")),
        }),
    )?;
    Ok((car, warnings))
}

/// Why a drive at `speed` whose recording the sensor check found `fault`
/// in is no drive to learn a baseline from, if it is not: a baseline learns
/// from what the sensors truly saw, at the `trained` speeds (m/s), where
/// the fleet's statistics hold.
pub fn refusal(
    trained: [f64; 2],
    speed: DriveSpeed,
    fault: Option<&SensorFault>,
) -> Option<String> {
    if let Some(f) = fault {
        return Some(format!(
            "{} ({}); a baseline learns from sound drives",
            f.channel, f.why
        ));
    }
    let [min, max] = trained;
    (speed.low < min || speed.high > max).then(|| {
        format!(
            "its speeds {:.1}-{:.1} m/s are beyond the trained {min}-{max} m/s",
            speed.low, speed.high
        )
    })
}

/// What a drive whose field verdict is `verdict` (its spectra `curves`)
/// says against `car`'s baseline; not judged when a sensor is faulty.
pub fn against(
    model: &FieldModel,
    car: &CarBaseline,
    verdict: &FieldVerdict,
    curves: &[Curve],
) -> Result<BaselineVerdict> {
    let fleet = model.baseline.as_ref().context(
        "the model has no fleet baseline: a field model fitted by `diagnostics field` has one",
    )?;
    let speed = DriveSpeed {
        mean: verdict.speed,
        low: verdict.speed_range[0],
        high: verdict.speed_range[1],
    };
    let features = model.features.of_curves(curves)?;
    let level = model.features.level(curves)?;
    let mut v = fleet.judge(car, &DriveInputs::of(model, &features, speed, level))?;
    if let Some(f) = &verdict.sensor_fault {
        v.changed = false;
        v.corner = None;
        v.component = None;
        v.reduction = 0.0;
        v.unknown_reason = Some(format!("a sensor is faulty ({})", f.channel));
    }
    Ok(v)
}
