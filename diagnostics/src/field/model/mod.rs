//! The field model: which corner, spring, damper or tyre, and how bad, from the
//! sensors a car has (an accelerometer on the body above each wheel and one
//! on each wheel) and its forward speed, on roads nobody measured.
//!
//! Each corner's wheel-to-body transmissibility, averaged in frequency
//! bands, is what the suspension sets and the road does not: the road
//! drives both signals and cancels in their ratio. What the road still
//! moves, through the other corners, is a matter of speed (the rear wheels
//! see the front's road later), so the speed is an input too. A network
//! names the condition, the nearest training runs of that condition give
//! the reduction, and a run farther from every training run than the
//! training runs lie from each other is *unknown*. Its confidence is how
//! often verdicts like it were right on training runs the network did not
//! see: a measured frequency, not the network's own probability.
//!
//! Here the model itself, its file and its judgement of one recording;
//! beside it the classes (`condition`), what is read from a recording
//! (`sensors`, `features`), the fit (`train`), the confidence
//! (`calibration`) and what is said (`verdict`).

pub mod baseline;
mod calibration;
mod condition;
mod features;
mod sensors;
mod speed;
mod train;
mod verdict;

use std::path::Path;

use anyhow::{Result, bail};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

pub use calibration::Calibration;
pub use condition::{ALL_DAMPERS, CLASSES, COMPONENTS, Component, Condition, class_names};
pub use features::FeatureParams;
pub use sensors::Sensors;
pub use speed::DriveSpeed;
pub use train::{Sample, TrainParams};
pub use verdict::FieldVerdict;

use calibration::{decide, shares};
use speed::check_speed;

use crate::kernel::ml::{Mlp, Scaler, mlp, sq_dist};
use crate::kernel::signal::noise::Noise;
use crate::kernel::signal::sensor_check::{self, SensorFault};
use crate::kernel::signal::series::TimeSeries;
use crate::kernel::signal::transmissibility;
use baseline::FleetBaseline;

/// Version of the field model file; a file of another version is refused.
pub const SCHEMA_VERSION: u32 = 6;
/// The `kind` of a field model file, which tells it from a paper model's.
pub const KIND: &str = "field";
/// The car's corners: front left, front right, rear left, rear right.
pub const CORNERS: usize = 4;

/// A training run as the model keeps it: its scaled inputs, class and
/// reduction, for the severity and the novelty.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reference {
    pub inputs: Vec<f64>,
    pub class: usize,
    pub reduction: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldModel {
    pub schema_version: u32,
    pub kind: String,
    pub sensors: Sensors,
    /// Length of the training recordings, s: a run made to be diagnosed is
    /// as long.
    pub seconds: f64,
    pub features: FeatureParams,
    /// The features' names, then `ln_speed`.
    pub input_names: Vec<String>,
    /// The speeds trained on, m/s: a run outside is unknown.
    pub speed_min: f64,
    pub speed_max: f64,
    pub scaler: Scaler,
    pub network: Mlp,
    pub references: Vec<Reference>,
    /// Beyond this distance from every training run, in scaled inputs, a
    /// run is unknown.
    pub novelty_radius: f64,
    /// A fault is named only when the network's probability that the car
    /// is healthy is below this. Kept as P(healthy), not 1 - P(healthy):
    /// a confident network's P(healthy) of 1e-20 or 1e-30 is 1.0 when
    /// taken from one, and the threshold would lose the runs it must rank.
    pub alarm_threshold: f64,
    pub calibration: Calibration,
    pub train: TrainParams,
    /// What a car's own baseline is judged by, once a study has fitted it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub baseline: Option<FleetBaseline>,
    /// Where the model came from, for people; not read back to diagnose.
    pub provenance: serde_json::Value,
}

/// The model's inputs, unscaled: the features, then the log of the speed.
pub fn inputs(features: &[f64], speed: f64) -> Vec<f64> {
    let mut v = features.to_vec();
    v.push(speed.ln());
    v
}

impl FieldModel {
    /// The verdict on a recording at `speed` m/s, with `noise` added to its
    /// analysed channels if any.
    pub fn diagnose(
        &self,
        series: &TimeSeries,
        speed: impl Into<DriveSpeed>,
        noise: Option<&Noise>,
    ) -> Result<FieldVerdict> {
        Ok(self.diagnose_traced(series, speed, noise)?.0)
    }

    /// [`FieldModel::diagnose`], with each corner's transmissibility the
    /// verdict was read from.
    pub fn diagnose_traced(
        &self,
        series: &TimeSeries,
        speed: impl Into<DriveSpeed>,
        noise: Option<&Noise>,
    ) -> Result<(FieldVerdict, Vec<transmissibility::Curve>)> {
        let speed = speed.into();
        let rate = self.sensors.sample_rate;
        let mut clean = self.sensors.analysed(series)?;
        // The sensors are checked as they recorded, before any noise.
        let fault = sensor_check::check(&self.sensors.channels(), &clean, rate)?;
        for x in clean.iter_mut().flatten().filter(|x| !x.is_finite()) {
            *x = 0.0;
        }
        let channels = self.sensors.with_noise(clean, noise);
        let curves = self.features.curves(&channels, rate)?;
        let verdict = match fault {
            Some(fault) => self.not_judged(fault, speed)?,
            None => self.judge(&self.features.of_curves(&curves)?, speed)?,
        };
        Ok((verdict, curves))
    }

    /// The verdict when a sensor cannot be trusted: the suspension is not
    /// judged, so that a dead wheel sensor never reads as a fault there.
    fn not_judged(&self, fault: SensorFault, speed: DriveSpeed) -> Result<FieldVerdict> {
        check_speed(speed)?;
        Ok(FieldVerdict {
            healthy: false,
            corner: None,
            component: None,
            reduction: 0.0,
            unknown: true,
            unknown_reason: Some(format!(
                "sensor fault: {} ({}); the suspension is not judged",
                fault.channel, fault.why
            )),
            confidence: 0.0,
            corner_confidence: None,
            component_confidence: None,
            network_probability: 0.0,
            reduction_spread: 0.0,
            class: "not judged".into(),
            probabilities: Vec::new(),
            novelty: f64::NAN,
            novelty_radius: self.novelty_radius,
            speed: speed.mean,
            speed_range: [speed.low, speed.high],
            sensor_fault: Some(fault),
            baseline: None,
        })
    }

    /// The speed of a recording from its column `column`, m/s, over the
    /// part analysed.
    pub fn recorded_speed(&self, series: &TimeSeries, column: &str) -> Result<DriveSpeed> {
        let series = series.at_rate(self.sensors.sample_rate)?;
        let start = series.index_at(series.time[0] + self.sensors.settle)?;
        let speed = &series.channel(column)?[start..];
        if let Some(v) = speed.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            bail!("the speed column '{column}' holds {v}; every sample must be a speed > 0 m/s");
        }
        Ok(DriveSpeed::of_samples(speed))
    }

    /// The scaled inputs of `features` at `speed`.
    pub fn scaled(&self, features: &[f64], speed: f64) -> Vec<f64> {
        let x = inputs(features, speed);
        let x = DMatrix::from_row_slice(1, x.len(), &x);
        self.scaler.transform(&x).iter().copied().collect()
    }

    /// The verdict on a recording's features at `speed` m/s.
    pub fn judge(&self, features: &[f64], speed: impl Into<DriveSpeed>) -> Result<FieldVerdict> {
        let drive = speed.into();
        check_speed(drive)?;
        let speed = drive.mean;
        if features.len() + 1 != self.input_names.len() {
            bail!(
                "{} features given; the model reads {}",
                features.len(),
                self.input_names.len() - 1
            );
        }
        let z = self.scaled(features, speed);
        let p: Vec<f64> = self
            .network
            .predict_proba(&DMatrix::from_row_slice(1, z.len(), &z))
            .row(0)
            .iter()
            .copied()
            .collect();
        let class = decide(&p, self.alarm_threshold);
        let novelty = self
            .references
            .iter()
            .map(|r| sq_dist(&z, &r.inputs))
            .fold(f64::INFINITY, f64::min)
            .sqrt();
        let (reduction, reduction_spread) = match class {
            0 => (0.0, 0.0),
            _ => self.severity(&z, class),
        };
        let condition = Condition::of_class(class, reduction);
        let (corner_share, component_share) = shares(&p, class);
        let c = &self.calibration;
        let unknown_reason = if drive.low < self.speed_min || drive.high > self.speed_max {
            let speed = match drive.low == drive.high {
                true => format!("the speed {speed} m/s is"),
                false => format!(
                    "the speed's range {:.1}-{:.1} m/s is",
                    drive.low, drive.high
                ),
            };
            Some(format!(
                "{speed} outside the trained {}-{} m/s",
                self.speed_min, self.speed_max
            ))
        } else if novelty > self.novelty_radius {
            Some(format!(
                "the recording lies {novelty:.2} from the nearest training run, \
                 beyond the model's radius of {:.2}",
                self.novelty_radius
            ))
        } else {
            None
        };
        Ok(FieldVerdict {
            healthy: class == 0,
            corner: condition.corner,
            component: condition.component,
            reduction,
            unknown: unknown_reason.is_some(),
            unknown_reason,
            confidence: c.verdict.predict(p[class]),
            corner_confidence: corner_share.map(|s| c.corner.predict(s)),
            component_confidence: component_share.map(|s| c.component.predict(s)),
            network_probability: p[class],
            reduction_spread,
            class: class_names()[class].clone(),
            probabilities: p,
            novelty,
            novelty_radius: self.novelty_radius,
            speed,
            speed_range: [drive.low, drive.high],
            sensor_fault: None,
            baseline: None,
        })
    }

    /// The mean and spread of the reductions of the training runs of
    /// `class` nearest to the scaled inputs `z`, by the faulty corner's
    /// features and the speed alone: the fault moves its own corner's
    /// transmissibility, and the other corners' would only add their noise
    /// to the distance. Worn dampers move every corner's.
    fn severity(&self, z: &[f64], class: usize) -> (f64, f64) {
        let speed = z.len() - 1;
        let own = match Condition::of_class(class, 0.0).corner {
            Some(corner) => self.features.of_corner(corner),
            None => (0..speed).collect(),
        };
        let distance = |r: &Reference| {
            own.iter()
                .copied()
                .chain([speed])
                .map(|i| (z[i] - r.inputs[i]).powi(2))
                .sum::<f64>()
        };
        let mut near: Vec<(f64, f64)> = self
            .references
            .iter()
            .filter(|r| r.class == class)
            .map(|r| (distance(r), r.reduction))
            .collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0));
        near.truncate(self.train.neighbours);
        let mean = near.iter().map(|n| n.1).sum::<f64>() / near.len() as f64;
        let var = near.iter().map(|n| (n.1 - mean).powi(2)).sum::<f64>() / near.len() as f64;
        (mean, var.sqrt())
    }

    /// Every part consistent with the others and every number meaningful,
    /// so that a model read from a file cannot fail later on.
    pub fn check(&self) -> Result<()> {
        if self.kind != KIND {
            bail!("kind is '{}', not '{KIND}'", self.kind);
        }
        self.sensors.check()?;
        self.features.check(self.sensors.sample_rate)?;
        self.train.check()?;
        self.calibration.check()?;
        let n = self.features.names().len() + 1;
        self.check_network(n)?;
        self.check_references(n)?;
        let numbers = self
            .scaler
            .mean
            .iter()
            .chain(&self.network.weights)
            .chain(self.references.iter().flat_map(|r| &r.inputs))
            .chain([&self.novelty_radius, &self.alarm_threshold]);
        if numbers.into_iter().any(|x| !x.is_finite()) {
            bail!("the model holds a number that is not finite");
        }
        if let Some(b) = &self.baseline {
            b.check(n - 1)?;
        }
        self.check_ranges()
    }

    /// The scaler and the network fit `n` inputs and the classes.
    fn check_network(&self, n: usize) -> Result<()> {
        let dims = [
            ("input_names", self.input_names.len()),
            ("scaler.mean", self.scaler.mean.len()),
            ("scaler.scale", self.scaler.scale.len()),
        ];
        if let Some((name, len)) = dims.iter().find(|(_, len)| *len != n) {
            bail!("{name} has {len} entries; the feature settings and the speed give {n}");
        }
        let sizes = &self.network.sizes;
        if sizes.len() < 2 || sizes[0] != n || sizes[sizes.len() - 1] != CLASSES {
            bail!("network.sizes {sizes:?} must run from {n} inputs to {CLASSES} classes");
        }
        if self.network.weights.len() != mlp::parameter_count(sizes) {
            bail!(
                "network.weights has {} entries; sizes {sizes:?} need {}",
                self.network.weights.len(),
                mlp::parameter_count(sizes)
            );
        }
        if let Some(s) = self
            .scaler
            .scale
            .iter()
            .find(|s| !(s.is_finite() && **s > 0.0))
        {
            bail!("scaler.scale {s} must be finite and > 0");
        }
        Ok(())
    }

    /// A reference run of every class, each of `n` inputs.
    fn check_references(&self, n: usize) -> Result<()> {
        if let Some(c) = (0..CLASSES).find(|c| !self.references.iter().any(|r| r.class == *c)) {
            bail!(
                "the model has no reference run of the class '{}'",
                class_names()[c]
            );
        }
        for (i, r) in self.references.iter().enumerate() {
            if r.inputs.len() != n || r.class >= CLASSES || !(0.0..=100.0).contains(&r.reduction) {
                bail!(
                    "references[{i}] must have {n} inputs, a class below {CLASSES} and a reduction 0-100"
                );
            }
        }
        Ok(())
    }

    /// The alarm threshold, the recording's length and the trained speeds.
    fn check_ranges(&self) -> Result<()> {
        if !(0.0..=0.5).contains(&self.alarm_threshold) {
            bail!(
                "alarm_threshold = {} must be a probability of being healthy in [0, 0.5]",
                self.alarm_threshold
            );
        }
        if !(self.seconds.is_finite() && self.seconds >= self.sensors.min_seconds) {
            bail!(
                "seconds = {} must be at least sensors.min_seconds = {}",
                self.seconds,
                self.sensors.min_seconds
            );
        }
        if !(self.speed_min > 0.0 && self.speed_min <= self.speed_max && self.speed_max.is_finite())
        {
            bail!(
                "speed_min = {} and speed_max = {} m/s must have 0 < min <= max",
                self.speed_min,
                self.speed_max
            );
        }
        Ok(())
    }

    pub fn save(&self, path: &Path) -> Result<()> {
        crate::kernel::model_file::save(path, self)
    }

    /// Reads and checks a field model file.
    pub fn load(path: &Path) -> Result<Self> {
        crate::kernel::model_file::load(path)
    }
}

impl crate::kernel::model_file::ModelFile for FieldModel {
    const SCHEMA_VERSION: u32 = SCHEMA_VERSION;

    fn check(&self) -> Result<()> {
        FieldModel::check(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    use crate::kernel::ml::MlpParams;
    use features::tests::transmissibility_only;
    use sensors::tests::recording;

    /// Synthetic samples: a fault lowers its own corner's band 1 (spring),
    /// band 5 (damper) or band 7 (tyre) by its reduction, worn dampers every
    /// corner's band 5; the speed lifts every band a little; each feature
    /// has noise.
    fn samples(reductions: &[f64], per: usize, seed: u64) -> Vec<Sample> {
        let p = transmissibility_only();
        let bands = p.bands.len();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let normal = Normal::new(0.0, 0.02).unwrap();
        let mut conditions = vec![Condition::HEALTHY; 4 * per];
        for corner in 1..=4 {
            for component in Component::ALL {
                for &r in reductions {
                    conditions.extend(vec![Condition::fault(corner, component, r); per]);
                }
            }
        }
        for &r in reductions {
            conditions.extend(vec![Condition::all_dampers(r); per]);
        }
        conditions
            .into_iter()
            .enumerate()
            .map(|(i, condition)| {
                let speed = 5.0 + (i % 6) as f64 * 5.0;
                let mut features: Vec<f64> = (0..CORNERS * bands)
                    .map(|_| 0.1 * speed.ln() + normal.sample(&mut rng))
                    .collect();
                if condition.class() == ALL_DAMPERS {
                    for corner in 0..CORNERS {
                        features[corner * bands + 5] -= condition.reduction / 100.0;
                    }
                }
                if let (Some(corner), Some(component)) = (condition.corner, condition.component) {
                    let band = match component {
                        Component::Spring => 1,
                        Component::Damper => 5,
                        Component::Tyre => 7,
                    };
                    features[(corner - 1) * bands + band] -= condition.reduction / 100.0;
                }
                Sample {
                    features,
                    speed,
                    condition,
                    level: None,
                    sensor_fault: None,
                }
            })
            .collect()
    }

    fn fitted() -> FieldModel {
        let reductions: Vec<f64> = (1..=10).map(|i| 10.0 * i as f64).collect();
        let params = TrainParams {
            mlp: MlpParams {
                starts: 1,
                ..TrainParams::default().mlp
            },
            ..TrainParams::default()
        };
        FieldModel::fit(
            &samples(&reductions, 3, 1),
            60.0,
            Sensors::default(),
            transmissibility_only(),
            &params,
            serde_json::Value::Null,
        )
        .unwrap()
    }

    #[test]
    fn a_fitted_model_names_corner_component_and_reduction_and_flags_the_unknown() {
        let model = fitted();
        assert_eq!((model.speed_min, model.speed_max), (5.0, 30.0));
        // Worn dampers are learnt from 80 % on.
        let tests: Vec<Sample> = samples(&[35.0, 55.0, 85.0], 1, 2)
            .into_iter()
            .filter(|t| t.condition.corner.is_some() || t.condition.reduction >= 80.0)
            .collect();
        let mut wrong = 0;
        let mut errors = Vec::new();
        for t in &tests {
            let v = model.judge(&t.features, t.speed).unwrap();
            assert!(!v.unknown, "{:?}: {:?}", t.condition, v.unknown_reason);
            if v.condition().class() != t.condition.class() {
                wrong += 1;
            } else if !t.condition.is_healthy() {
                errors.push((v.reduction - t.condition.reduction).abs());
                assert_eq!(v.corner, t.condition.corner);
                let corner = v.corner_confidence.unwrap_or(v.confidence);
                assert!(corner >= v.confidence - 1e-12);
            } else {
                assert_eq!((v.corner, v.component, v.reduction), (None, None, 0.0));
            }
        }
        assert!(wrong <= 2, "{wrong} of {} wrong", tests.len());
        let mae = errors.iter().sum::<f64>() / errors.len() as f64;
        assert!(mae < 8.0, "severity error {mae}");

        let t = &tests[0];
        let fast = model.judge(&t.features, 45.0).unwrap();
        assert!(fast.unknown);
        assert!(
            fast.unknown_reason
                .unwrap()
                .contains("outside the trained 5-30 m/s")
        );
        let far: Vec<f64> = t.features.iter().map(|f| f + 1.0).collect();
        let v = model.judge(&far, t.speed).unwrap();
        assert!(v.unknown, "{} vs radius {}", v.novelty, v.novelty_radius);
        assert!(v.unknown_reason.unwrap().contains("nearest training run"));
        assert!(model.judge(&t.features, f64::NAN).is_err());
        assert!(model.judge(&t.features[1..], t.speed).is_err());
    }

    #[test]
    fn a_model_with_a_number_that_is_none_is_not_written() {
        let mut model = fitted();
        model.network.history[0].gradient_norm = f64::NAN;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("field.json");
        let e = format!("{:#}", model.save(&path).unwrap_err());
        assert!(
            e.contains("field.json not written: it would not read back"),
            "{e}"
        );
        assert!(!path.exists());
    }

    #[test]
    fn a_model_file_round_trips_and_a_damaged_one_is_refused_by_name() {
        let model = fitted();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("field.json");
        model.save(&path).unwrap();
        assert_eq!(FieldModel::load(&path).unwrap(), model);
        let kind = crate::kernel::model_file::read(&path).unwrap()["kind"].clone();
        assert_eq!(kind, KIND, "a reader tells it from a paper model");
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let damaged = |edit: &dyn Fn(&mut serde_json::Value)| {
            let mut v = json.clone();
            edit(&mut v);
            std::fs::write(&path, serde_json::to_string(&v).unwrap()).unwrap();
            FieldModel::load(&path).unwrap_err().to_string()
        };
        let e = damaged(&|v| {
            v["network"]["weights"].as_array_mut().unwrap().pop();
        });
        assert!(
            e.contains("field.json") && e.contains("network.weights"),
            "{e}"
        );
        let e = damaged(&|v| v["sensors"]["body"] = serde_json::json!(["acc_corner1"]));
        assert!(e.contains("one per corner"), "{e}");
        let e = damaged(&|v| v["speed_min"] = serde_json::json!(-1.0));
        assert!(e.contains("speed_min"), "{e}");
        let e = damaged(&|v| v["references"][0]["reduction"] = serde_json::json!(140.0));
        assert!(e.contains("references[0]"), "{e}");
    }

    #[test]
    fn a_logged_speed_is_its_mean_and_range_after_settling_and_one_beyond_training_unknown() {
        let model = fitted();
        let with_speed = |speed: &dyn Fn(f64) -> f64| {
            let mut series = recording(100.0, 30.0, [1.0; 4]);
            let logged = series.time.iter().map(|t| speed(*t)).collect();
            series.channels.push(("speed".into(), logged));
            series
        };
        // Before the settling time the speed does not count.
        let steady = with_speed(&|t| {
            if t < 1.0 {
                99.0
            } else {
                14.0 + 0.5 * (t / 3.0).sin()
            }
        });
        let v = model.recorded_speed(&steady, "speed").unwrap();
        assert!((v.mean - 14.0).abs() < 0.1, "{v:?}");
        assert!(v.low > 13.4 && v.high < 14.6, "{v:?}");
        let ramp = with_speed(&|t| 8.0 + 27.0 * t / 30.0);
        let v = model.recorded_speed(&ramp, "speed").unwrap();
        let settled = 8.0 + 27.0 * model.sensors.settle / 30.0;
        assert!(
            (v.low - settled).abs() < 1e-9 && (v.high - 34.99).abs() < 0.01,
            "{v:?}"
        );
        assert!((v.mean - (settled + 35.0) / 2.0).abs() < 0.01, "{v:?}");
        // The model was trained on 5-30 m/s: a drive to 35 m/s leaves it.
        let features = vec![0.0; model.input_names.len() - 1];
        let within = model
            .judge(&features, DriveSpeed { high: 29.0, ..v })
            .unwrap();
        assert!(within.unknown_reason.is_none_or(|r| !r.contains("speed")));
        let beyond = model.judge(&features, v).unwrap();
        let why = beyond.unknown_reason.unwrap();
        assert!(
            why.contains("range 9.8") && why.contains("outside the trained 5-30"),
            "{why}"
        );
        assert_eq!(beyond.speed_range, [v.low, v.high]);
        let stopped = with_speed(&|t| if t > 10.0 { 0.0 } else { 14.0 });
        let e = model
            .recorded_speed(&stopped, "speed")
            .unwrap_err()
            .to_string();
        assert!(e.contains("holds 0"), "{e}");
        let e = model.recorded_speed(&steady, "v").unwrap_err().to_string();
        assert!(e.contains("no channel 'v'"), "{e}");
    }
}
