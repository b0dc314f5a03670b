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

use std::path::Path;

use anyhow::{Context, Result, bail};
use nalgebra::DMatrix;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::baseline::{BaselineVerdict, FleetBaseline};
use crate::evaluate::stratified_folds;

use crate::ml::{Isotonic, Mlp, MlpParams, Scaler, mlp, sq_dist};
use crate::noise::Noise;
use crate::sensor_check::{self, SensorFault};
use crate::series::TimeSeries;
use crate::transmissibility::{self, WelchParams};

/// Version of the field model file; a file of another version is refused.
pub const SCHEMA_VERSION: u32 = 3;
/// The `kind` of a field model file, which tells it from a paper model's.
pub const KIND: &str = "field";
/// The car's corners: front left, front right, rear left, rear right.
pub const CORNERS: usize = 4;

/// The part that failed. Its number is the FMU's `fault_component`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Component {
    Spring,
    Damper,
    Tyre,
}

impl Component {
    pub const ALL: [Component; 3] = [Component::Spring, Component::Damper, Component::Tyre];

    pub fn name(self) -> &'static str {
        match self {
            Component::Spring => "spring",
            Component::Damper => "damper",
            Component::Tyre => "tyre",
        }
    }

    /// The FMU's `fault_component`.
    pub fn code(self) -> i32 {
        match self {
            Component::Spring => 1,
            Component::Damper => 2,
            Component::Tyre => 3,
        }
    }

    /// Its place in [`Component::ALL`].
    fn index(self) -> usize {
        self as usize
    }
}

/// The components a corner can lose.
pub const COMPONENTS: usize = Component::ALL.len();

/// The state of a car: healthy, or one part of one corner weakened.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Condition {
    /// 1-4; none when healthy.
    pub corner: Option<usize>,
    pub component: Option<Component>,
    /// Percent; 0 when healthy.
    pub reduction: f64,
}

impl Condition {
    pub const HEALTHY: Condition = Condition {
        corner: None,
        component: None,
        reduction: 0.0,
    };

    pub fn fault(corner: usize, component: Component, reduction: f64) -> Self {
        Condition {
            corner: Some(corner),
            component: Some(component),
            reduction,
        }
    }

    /// The class: 0 healthy, then corner by corner, its components in the
    /// order of [`Component::ALL`].
    pub fn class(&self) -> usize {
        match (self.corner, self.component) {
            (Some(corner), Some(c)) if self.reduction > 0.0 => {
                1 + COMPONENTS * (corner - 1) + c.index()
            }
            _ => 0,
        }
    }

    /// The condition of class `class` at `reduction` percent.
    pub fn of_class(class: usize, reduction: f64) -> Self {
        if class == 0 {
            return Condition::HEALTHY;
        }
        Condition::fault(
            1 + (class - 1) / COMPONENTS,
            Component::ALL[(class - 1) % COMPONENTS],
            reduction,
        )
    }

    pub fn is_healthy(&self) -> bool {
        self.class() == 0
    }
}

/// The names of the classes, in class order.
pub fn class_names() -> Vec<String> {
    (0..CLASSES)
        .map(|c| match Condition::of_class(c, 100.0) {
            Condition {
                corner: Some(corner),
                component: Some(component),
                ..
            } => format!("corner {corner} {}", component.name()),
            _ => "healthy".to_string(),
        })
        .collect()
}

/// Healthy, then four corners of three components.
pub const CLASSES: usize = 1 + COMPONENTS * CORNERS;

/// The channels the model reads, how they are sampled and which part of a
/// recording it analyses.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sensors {
    /// The body's vertical acceleration above each wheel, corners 1-4.
    pub body: Vec<String>,
    /// Each wheel's vertical acceleration, corners 1-4.
    pub wheel: Vec<String>,
    /// Hz.
    pub sample_rate: f64,
    /// The first seconds of a recording are left out: the start's
    /// transient is not the state that is diagnosed.
    pub settle: f64,
    /// The shortest recording analysed, s, settling included.
    pub min_seconds: f64,
    /// R.m.s. of the sensor noise a diagnosis adds to a simulated, clean
    /// signal, as a car's accelerometers would, m/s2.
    pub noise_rms: f64,
}

impl Default for Sensors {
    fn default() -> Self {
        let names = |prefix: &str| (1..=CORNERS).map(|i| format!("{prefix}{i}")).collect();
        Sensors {
            body: names("acc_corner"),
            wheel: names("acc_wheel"),
            sample_rate: 100.0,
            settle: 2.0,
            min_seconds: 20.0,
            noise_rms: 0.01,
        }
    }
}

impl Sensors {
    pub fn check(&self) -> Result<()> {
        for (name, list) in [("body", &self.body), ("wheel", &self.wheel)] {
            if list.len() != CORNERS {
                bail!(
                    "sensors.{name} names {} channels, one per corner ({CORNERS}) is needed",
                    list.len()
                );
            }
        }
        if !(self.sample_rate.is_finite() && self.sample_rate > 0.0) {
            bail!("sensors.sample_rate = {} Hz must be > 0", self.sample_rate);
        }
        if !(self.settle.is_finite() && self.settle >= 0.0) {
            bail!("sensors.settle = {} s must be >= 0", self.settle);
        }
        if !(self.min_seconds.is_finite() && self.min_seconds > self.settle) {
            bail!(
                "sensors.min_seconds = {} s must exceed settle = {} s",
                self.min_seconds,
                self.settle
            );
        }
        if !(self.noise_rms.is_finite() && self.noise_rms >= 0.0) {
            bail!("sensors.noise_rms = {} must be >= 0", self.noise_rms);
        }
        Ok(())
    }

    /// The analysed channels ([`Sensors::analysed`]) with `noise` added if
    /// any, each channel's drawn from its own seed.
    pub fn measured(&self, series: &TimeSeries, noise: Option<&Noise>) -> Result<Vec<Vec<f64>>> {
        Ok(self.with_noise(self.analysed(series)?, noise))
    }

    fn with_noise(&self, clean: Vec<Vec<f64>>, noise: Option<&Noise>) -> Vec<Vec<f64>> {
        match noise {
            Some(n) => n.on_channels(clean.iter().map(Vec::as_slice)),
            None => clean,
        }
    }

    /// Every channel: the body's, then the wheels'.
    pub fn channels(&self) -> Vec<String> {
        self.body.iter().chain(&self.wheel).cloned().collect()
    }

    /// The analysed part of each channel of `series`, body channels first,
    /// at the model's rate: a faster series is resampled, a slower one (it
    /// lacks the wheel-hop band) or one too short is refused.
    pub fn analysed(&self, series: &TimeSeries) -> Result<Vec<Vec<f64>>> {
        let series = series.at_rate(self.sample_rate)?;
        let seconds = series.time.len() as f64 / self.sample_rate;
        if seconds < self.min_seconds {
            bail!(
                "the recording is {seconds:.2} s long; the model needs at least {} s",
                self.min_seconds
            );
        }
        let start = series.index_at(series.time[0] + self.settle)?;
        self.channels()
            .iter()
            .map(|name| Ok(series.channel(name)?[start..].to_vec()))
            .collect()
    }
}

/// The features: each corner's transmissibility, averaged in bands.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeatureParams {
    pub welch: WelchParams,
    /// Frequency bands, Hz, each `[low, high]`: around the body modes
    /// (about 1-2 Hz), between them and wheel hop, and around wheel hop
    /// (about 10 Hz), spaced evenly on a log scale.
    pub bands: Vec<[f64; 2]>,
    /// Whether each wheel's own spectrum, relative to the four wheels'
    /// mean, is a feature too. The transmissibility from wheel to body does
    /// not see the tyre, which lies below the wheel; the tyre sets where
    /// the wheel hops. The road's level is common to the wheels and cancels
    /// in the comparison.
    #[serde(default)]
    pub wheel_spectra: bool,
}

impl Default for FeatureParams {
    fn default() -> Self {
        let edges = [0.6, 1.0, 1.6, 2.5, 4.0, 6.3, 10.0, 16.0, 25.0];
        FeatureParams {
            welch: WelchParams::default(),
            bands: edges.windows(2).map(|w| [w[0], w[1]]).collect(),
            wheel_spectra: true,
        }
    }
}

impl FeatureParams {
    pub fn check(&self, sample_rate: f64) -> Result<()> {
        let resolution = sample_rate / self.welch.segment as f64;
        if self.bands.is_empty() {
            bail!("features.bands is empty");
        }
        for &[low, high] in &self.bands {
            if !(low.is_finite() && high.is_finite() && low > 0.0 && high <= sample_rate / 2.0) {
                bail!(
                    "features.bands [{low}, {high}] Hz must lie in (0, {}] Hz",
                    sample_rate / 2.0
                );
            }
            if high - low < resolution {
                bail!(
                    "features.bands [{low}, {high}] Hz is narrower than the spectra's \
                     resolution of {resolution} Hz"
                );
            }
        }
        Ok(())
    }

    /// One name per feature: the transmissibility corner by corner
    /// (`t1_...`), then the wheel spectra (`w1_...`) if any.
    pub fn names(&self) -> Vec<String> {
        let kinds: &[char] = if self.wheel_spectra {
            &['t', 'w']
        } else {
            &['t']
        };
        kinds
            .iter()
            .flat_map(|kind| {
                (1..=CORNERS).flat_map(move |c| {
                    self.bands
                        .iter()
                        .map(move |[low, high]| format!("{kind}{c}_{low}-{high}Hz"))
                })
            })
            .collect()
    }

    /// Where corner `corner`'s (1-4) features lie among them all.
    pub fn of_corner(&self, corner: usize) -> Vec<usize> {
        let bands = self.bands.len();
        let own = (corner - 1) * bands..corner * bands;
        let wheel = own.clone().map(|i| i + CORNERS * bands);
        own.chain(wheel.filter(|_| self.wheel_spectra)).collect()
    }

    /// Each corner's transmissibility from wheel to body.
    pub fn curves(&self, channels: &[Vec<f64>], rate: f64) -> Result<Vec<transmissibility::Curve>> {
        (0..CORNERS)
            .map(|c| {
                transmissibility::estimate(&channels[CORNERS + c], &channels[c], rate, &self.welch)
                    .with_context(|| format!("corner {}", c + 1))
            })
            .collect()
    }

    /// log10 of each band's mean transmissibility, corner by corner.
    pub fn extract(&self, channels: &[Vec<f64>], rate: f64) -> Result<Vec<f64>> {
        self.of_curves(&self.curves(channels, rate)?)
    }

    /// The features of the corners' `curves`.
    pub fn of_curves(&self, curves: &[transmissibility::Curve]) -> Result<Vec<f64>> {
        let mut features = Vec::with_capacity(self.names().len());
        for curve in curves {
            for &[low, high] in &self.bands {
                // A silent band (no input there) is the floor, not -inf.
                features.push(curve.band_mean(low, high)?.max(1e-12).log10());
            }
        }
        if self.wheel_spectra {
            let mut wheels = Vec::with_capacity(CORNERS * self.bands.len());
            for curve in curves {
                for &[low, high] in &self.bands {
                    wheels.push(curve.input_band_mean(low, high)?.max(1e-300).log10());
                }
            }
            let bands = self.bands.len();
            for i in 0..wheels.len() {
                let band = i % bands;
                let mean =
                    (0..CORNERS).map(|c| wheels[c * bands + band]).sum::<f64>() / CORNERS as f64;
                features.push(wheels[i] - mean);
            }
        }
        Ok(features)
    }
}

/// One labelled recording: its features, its speed and the car's state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub features: Vec<f64>,
    /// m/s.
    pub speed: f64,
    pub condition: Condition,
}

/// How the model is fitted.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrainParams {
    pub mlp: MlpParams,
    /// The training runs of the named condition, nearest by the faulty
    /// corner's features and the speed, whose reductions are averaged for
    /// the severity.
    pub neighbours: usize,
    /// A run is unknown beyond this quantile of the training runs' own
    /// distances to their nearest other training run, widened by
    /// `novelty_margin`.
    pub novelty_quantile: f64,
    pub novelty_margin: f64,
    /// The share of healthy cars the model may call faulty, measured on
    /// the training runs out of fold: a fault is named only when the
    /// network's probability of one exceeds what all but this share of the
    /// healthy runs reach when held out.
    pub false_alarm_rate: f64,
    /// Folds of the cross-validation that sets the alarm threshold.
    pub folds: usize,
    /// Faults milder than this, percent, are left out of training: they
    /// move the features less than the road does, and learnt as faults they
    /// teach the network to call healthy cars faulty.
    pub min_reduction: f64,
}

impl Default for TrainParams {
    fn default() -> Self {
        TrainParams {
            mlp: MlpParams {
                hidden: vec![32, 16],
                ..MlpParams::default()
            },
            neighbours: 5,
            novelty_quantile: 0.99,
            novelty_margin: 0.25,
            false_alarm_rate: 0.01,
            folds: 5,
            min_reduction: 20.0,
        }
    }
}

impl TrainParams {
    pub fn check(&self) -> Result<()> {
        if self.neighbours == 0 {
            bail!("train.neighbours must be at least 1");
        }
        if !(0.0..=1.0).contains(&self.novelty_quantile) {
            bail!(
                "train.novelty_quantile = {} must be in [0, 1]",
                self.novelty_quantile
            );
        }
        if !(self.novelty_margin.is_finite() && self.novelty_margin >= 0.0) {
            bail!(
                "train.novelty_margin = {} must be >= 0",
                self.novelty_margin
            );
        }
        if !(0.0..1.0).contains(&self.false_alarm_rate) {
            bail!(
                "train.false_alarm_rate = {} must be in [0, 1)",
                self.false_alarm_rate
            );
        }
        if !(0.0..=100.0).contains(&self.min_reduction) {
            bail!(
                "train.min_reduction = {} must be a percentage 0-100",
                self.min_reduction
            );
        }
        if self.folds < 2 {
            bail!("train.folds = {} must be at least 2", self.folds);
        }
        if self.mlp.hidden.contains(&0) || self.mlp.starts == 0 {
            bail!("train.mlp needs hidden layers of at least one unit and one start");
        }
        Ok(())
    }
}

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

/// How often the training runs' verdicts were right when a network that
/// did not see them (cross-validation) gave them a probability: for the
/// class named, for the corner, and for the component of a fault.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    pub verdict: Isotonic,
    pub corner: Isotonic,
    pub component: Isotonic,
}

impl Calibration {
    /// From held-out probabilities `p` (one row per run) and the runs'
    /// true classes, with faults named as `threshold` says.
    fn fit(p: &DMatrix<f64>, classes: &[usize], threshold: f64) -> Result<Self> {
        let mut verdict = (Vec::new(), Vec::new());
        let mut corner = (Vec::new(), Vec::new());
        let mut component = (Vec::new(), Vec::new());
        let hit = |yes: bool| f64::from(u8::from(yes));
        for (r, &truth) in classes.iter().enumerate() {
            let row: Vec<f64> = p.row(r).iter().copied().collect();
            let named = decide(&row, threshold);
            verdict.0.push(row[named]);
            verdict.1.push(hit(named == truth));
            let (Some(raw_corner), Some(raw_component)) = shares(&row, named) else {
                continue;
            };
            let (said, is) = (
                Condition::of_class(named, 1.0),
                Condition::of_class(truth, 1.0),
            );
            corner.0.push(raw_corner);
            corner.1.push(hit(said.corner == is.corner));
            component.0.push(raw_component);
            component.1.push(hit(said.component == is.component));
        }
        if corner.0.is_empty() {
            bail!(
                "no training run held out of training was called faulty at the alarm threshold \
                 {threshold}: the confidence of a fault cannot be measured (more healthy runs, \
                 or a higher train.false_alarm_rate, lower the threshold)"
            );
        }
        Ok(Calibration {
            verdict: Isotonic::fit(&verdict.0, &verdict.1)?,
            corner: Isotonic::fit(&corner.0, &corner.1)?,
            component: Isotonic::fit(&component.0, &component.1)?,
        })
    }

    fn check(&self) -> Result<()> {
        for (name, map) in [
            ("verdict", &self.verdict),
            ("corner", &self.corner),
            ("component", &self.component),
        ] {
            map.check().with_context(|| format!("calibration.{name}"))?;
            if map.values.iter().any(|v| !(0.0..=1.0).contains(v)) {
                bail!("calibration.{name} must map to frequencies in [0, 1]");
            }
        }
        Ok(())
    }
}

/// The class named from class probabilities `p`: the likeliest fault when
/// the probability of one (1 - P(healthy)) exceeds `threshold`, else healthy.
fn decide(p: &[f64], threshold: f64) -> usize {
    if p[0] < threshold {
        (1..CLASSES)
            .max_by(|&a, &b| p[a].total_cmp(&p[b]))
            .expect("classes")
    } else {
        0
    }
}

/// For a fault class `named`, the summed probability of the classes at its
/// corner and of those of its component; none when healthy.
fn shares(p: &[f64], named: usize) -> (Option<f64>, Option<f64>) {
    let condition = Condition::of_class(named, 100.0);
    let share = |keep: &dyn Fn(Condition) -> bool| -> f64 {
        (1..CLASSES)
            .filter(|&c| keep(Condition::of_class(c, 100.0)))
            .map(|c| p[c])
            .sum()
    };
    (
        condition
            .corner
            .map(|corner| share(&|c| c.corner == Some(corner))),
        condition
            .component
            .map(|component| share(&|c| c.component == Some(component))),
    )
}

/// What the field model says of one recording.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldVerdict {
    pub healthy: bool,
    /// 1-4; null when healthy.
    pub corner: Option<usize>,
    pub component: Option<Component>,
    /// Percent; 0 when healthy.
    pub reduction: f64,
    /// The input lies outside what the model was trained on: the verdict is
    /// not to be trusted.
    pub unknown: bool,
    /// Why it is unknown, if it is.
    pub unknown_reason: Option<String>,
    /// How often a verdict like this one was right, 0-1: the network's
    /// probability of the named class mapped through the calibration.
    pub confidence: f64,
    /// How often the corner, and the component, named were right for a
    /// fault like this one (from the network's probabilities summed over
    /// the classes that share them); null when healthy.
    pub corner_confidence: Option<f64>,
    pub component_confidence: Option<f64>,
    /// The network's own probability of the named class, before calibration.
    pub network_probability: f64,
    /// The spread (standard deviation) of the neighbours' reductions,
    /// percent.
    pub reduction_spread: f64,
    pub class: String,
    pub probabilities: Vec<f64>,
    /// Distance to the nearest training run, and the radius beyond which a
    /// run is unknown.
    pub novelty: f64,
    pub novelty_radius: f64,
    /// m/s: the drive's mean, and its lowest and highest.
    pub speed: f64,
    pub speed_range: [f64; 2],
    /// A channel that cannot be trusted: then the suspension is not judged
    /// (no corner, no component, unknown, confidence 0).
    pub sensor_fault: Option<SensorFault>,
    /// The drive against its car's own baseline, when one was given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub baseline: Option<BaselineVerdict>,
}

impl FieldVerdict {
    pub fn condition(&self) -> Condition {
        Condition {
            corner: self.corner,
            component: self.component,
            reduction: self.reduction,
        }
    }

    /// The verdict as a reader wants it: the fleet model's, then the car's
    /// own baseline's if any.
    pub fn text(&self) -> String {
        let baseline = self.baseline.as_ref().map(BaselineVerdict::text);
        self.fleet_text() + &baseline.unwrap_or_default()
    }

    fn fleet_text(&self) -> String {
        if let Some(f) = &self.sensor_fault {
            return format!(
                "SENSOR FAULT: {} is {} ({}); the suspension is not judged\n",
                f.channel,
                serde_json::to_value(f.kind)
                    .ok()
                    .and_then(|v| v.as_str().map(String::from))
                    .unwrap_or_default(),
                f.why
            );
        }
        let what = match (self.corner, self.component) {
            (Some(corner), Some(component)) => format!(
                "corner {corner} {}: {:.0} % weaker (+/- {:.0} %); corner {:.0} %, \
                 component {:.0} % sure",
                component.name(),
                self.reduction,
                self.reduction_spread,
                100.0 * self.corner_confidence.unwrap_or(0.0),
                100.0 * self.component_confidence.unwrap_or(0.0),
            ),
            _ => "healthy".to_string(),
        };
        let trust = match &self.unknown_reason {
            Some(why) => format!("UNKNOWN: {why}; do not trust the verdict"),
            None => "within what the model was trained on: the verdict can be trusted".into(),
        };
        format!(
            "{what} (confidence {:.1} %)\n{trust}\n",
            100.0 * self.confidence
        )
    }
}

/// A drive's speed as the model reads it, m/s: its mean over the part
/// analysed, which is an input of the model, and how low and high it went,
/// which must lie within the trained speeds. The spectra of a drive whose
/// speed changes are its segments' averaged; the transmissibility of each
/// segment is the car's whatever the road's spectrum at that speed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DriveSpeed {
    pub mean: f64,
    pub low: f64,
    pub high: f64,
}

impl From<f64> for DriveSpeed {
    /// A steady speed.
    fn from(v: f64) -> Self {
        DriveSpeed {
            mean: v,
            low: v,
            high: v,
        }
    }
}

fn check_speed(s: DriveSpeed) -> Result<()> {
    if !([s.mean, s.low, s.high]
        .iter()
        .all(|v| v.is_finite() && *v > 0.0)
        && s.low <= s.mean
        && s.mean <= s.high)
    {
        match s.low == s.high {
            true => bail!("speed = {} m/s must be a positive number", s.mean),
            false => bail!(
                "speed = {} m/s, {}-{} m/s, must be positive numbers, the mean within the range",
                s.mean,
                s.low,
                s.high
            ),
        }
    }
    Ok(())
}

/// The model's inputs, unscaled: the features, then the log of the speed.
pub fn inputs(features: &[f64], speed: f64) -> Vec<f64> {
    let mut v = features.to_vec();
    v.push(speed.ln());
    v
}

impl FieldModel {
    /// Fits the scaler, the network and the references on `samples`.
    pub fn fit(
        samples: &[Sample],
        seconds: f64,
        sensors: Sensors,
        features: FeatureParams,
        params: &TrainParams,
        provenance: serde_json::Value,
    ) -> Result<Self> {
        sensors.check()?;
        features.check(sensors.sample_rate)?;
        params.check()?;
        let n = features.names().len();
        if let Some(s) = samples.iter().find(|s| s.features.len() != n) {
            bail!("a sample has {} features, not {n}", s.features.len());
        }
        // Mild faults are not learnt, but a car in the field may have one:
        // the calibration counts what the model says of them.
        let (samples, mild): (Vec<&Sample>, Vec<&Sample>) = samples.iter().partition(|s| {
            s.condition.is_healthy() || s.condition.reduction >= params.min_reduction
        });
        let classes: Vec<usize> = samples.iter().map(|s| s.condition.class()).collect();
        for c in 0..CLASSES {
            if !classes.contains(&c) {
                bail!("no training run is of the class '{}'", class_names()[c]);
            }
        }
        let matrix = |samples: &[&Sample]| {
            let rows: Vec<Vec<f64>> = samples
                .iter()
                .map(|s| inputs(&s.features, s.speed))
                .collect();
            DMatrix::from_fn(rows.len(), n + 1, |r, c| rows[r][c])
        };
        let x = matrix(&samples);
        let (held_out, mild_held_out) = out_of_fold(&x, &classes, &matrix(&mild), params)?;
        let alarm_threshold = alarm_threshold(&held_out, &classes, params);
        let calibration = Calibration::fit(
            &vstack(&held_out, &mild_held_out),
            &[
                classes.clone(),
                mild.iter().map(|s| s.condition.class()).collect(),
            ]
            .concat(),
            alarm_threshold,
        )?;
        let scaler = Scaler::fit(&x);
        let z = scaler.transform(&x);
        let network = params.mlp.fit(&z, &classes, CLASSES)?;
        let references: Vec<Reference> = samples
            .iter()
            .enumerate()
            .map(|(i, s)| Reference {
                inputs: z.row(i).iter().copied().collect(),
                class: classes[i],
                reduction: s.condition.reduction,
            })
            .collect();
        let novelty_radius = novelty_radius(&references, params);
        let speeds = samples.iter().map(|s| s.speed);
        let mut input_names = features.names();
        input_names.push("ln_speed".into());
        Ok(FieldModel {
            schema_version: SCHEMA_VERSION,
            kind: KIND.into(),
            sensors,
            seconds,
            features,
            input_names,
            speed_min: speeds.clone().fold(f64::INFINITY, f64::min),
            speed_max: speeds.fold(f64::NEG_INFINITY, f64::max),
            scaler,
            network,
            references,
            novelty_radius,
            alarm_threshold,
            calibration,
            train: params.clone(),
            baseline: None,
            provenance,
        })
    }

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
        let (low, high) = speed
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(a, b), v| (a.min(*v), b.max(*v)));
        Ok(DriveSpeed {
            mean: speed.iter().sum::<f64>() / speed.len() as f64,
            low,
            high,
        })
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
        let (reduction, reduction_spread) = match Condition::of_class(class, 0.0) {
            Condition {
                corner: Some(corner),
                ..
            } => self.severity(&z, class, corner),
            _ => (0.0, 0.0),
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
    /// `class` nearest to the scaled inputs `z`, by the faulty `corner`'s
    /// features and the speed alone: the fault moves its own corner's
    /// transmissibility, and the other corners' would only add their noise
    /// to the distance.
    fn severity(&self, z: &[f64], class: usize, corner: usize) -> (f64, f64) {
        let own = self.features.of_corner(corner);
        let speed = z.len() - 1;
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
        super::save(path, self)
    }

    /// Reads and checks a field model file.
    pub fn load(path: &Path) -> Result<Self> {
        super::load(path)
    }
}

impl super::ModelFile for FieldModel {
    const SCHEMA_VERSION: u32 = SCHEMA_VERSION;

    fn check(&self) -> Result<()> {
        FieldModel::check(self)
    }
}

/// Every training run's class probabilities from a network that did not
/// see it: stratified folds, each fold predicted by a network (and scaler)
/// fitted on the others. The rows of `extra`, which no network learns, are
/// shared out among the folds' networks in turn.
fn out_of_fold(
    x: &DMatrix<f64>,
    classes: &[usize],
    extra: &DMatrix<f64>,
    params: &TrainParams,
) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let folds = stratified_folds(classes, params.folds, params.mlp.seed);
    type Rows = Vec<(usize, Vec<f64>)>;
    let predicted: Vec<(Rows, Rows)> = (0..params.folds)
        .into_par_iter()
        .map(|k| {
            let train: Vec<usize> = (0..classes.len()).filter(|&i| folds[i] != k).collect();
            let test: Vec<usize> = (0..classes.len()).filter(|&i| folds[i] == k).collect();
            let others: Vec<usize> = (0..extra.nrows())
                .filter(|i| i % params.folds == k)
                .collect();
            let scaler = Scaler::fit(&pick(x, &train));
            let labels: Vec<usize> = train.iter().map(|&i| classes[i]).collect();
            let network = params
                .mlp
                .fit(&scaler.transform(&pick(x, &train)), &labels, CLASSES)?;
            let rows = |m: &DMatrix<f64>, at: &[usize]| -> Rows {
                let p = network.predict_proba(&scaler.transform(&pick(m, at)));
                at.iter()
                    .enumerate()
                    .map(|(r, &i)| (i, p.row(r).iter().copied().collect()))
                    .collect()
            };
            Ok((rows(x, &test), rows(extra, &others)))
        })
        .collect::<Result<_>>()?;
    let mut p = DMatrix::zeros(classes.len(), CLASSES);
    let mut q = DMatrix::zeros(extra.nrows(), CLASSES);
    for (mine, theirs) in predicted {
        for (i, row) in mine {
            p.row_mut(i).copy_from_slice(&row);
        }
        for (i, row) in theirs {
            q.row_mut(i).copy_from_slice(&row);
        }
    }
    Ok((p, q))
}

/// `a` above `b`.
fn vstack(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(a.nrows() + b.nrows(), a.ncols(), |r, c| {
        if r < a.nrows() {
            a[(r, c)]
        } else {
            b[(r - a.nrows(), c)]
        }
    })
}

/// The alarm threshold: the `false_alarm_rate` quantile of the healthy
/// training runs' held-out probability of being healthy; at most 0.5, so
/// that a fault is named only when more likely than not.
fn alarm_threshold(held_out: &DMatrix<f64>, classes: &[usize], params: &TrainParams) -> f64 {
    let mut healthy: Vec<f64> = (0..classes.len())
        .filter(|&i| classes[i] == 0)
        .map(|i| held_out[(i, 0)])
        .collect();
    healthy.sort_by(f64::total_cmp);
    let at = ((healthy.len() - 1) as f64 * params.false_alarm_rate).round() as usize;
    healthy[at].min(0.5)
}

/// Rows `rows` of `x`.
fn pick(x: &DMatrix<f64>, rows: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), x.ncols(), |r, c| x[(rows[r], c)])
}

/// The quantile `q` of the references' distances to their nearest other
/// reference, widened by the margin.
fn novelty_radius(references: &[Reference], params: &TrainParams) -> f64 {
    let mut nearest: Vec<f64> = references
        .iter()
        .enumerate()
        .map(|(i, a)| {
            references
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != i)
                .map(|(_, b)| sq_dist(&a.inputs, &b.inputs))
                .fold(f64::INFINITY, f64::min)
                .sqrt()
        })
        .collect();
    nearest.sort_by(f64::total_cmp);
    let at = ((nearest.len() - 1) as f64 * params.novelty_quantile).round() as usize;
    nearest[at] * (1.0 + params.novelty_margin)
}

#[cfg(test)]
mod tests {
    use super::*;

    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    fn noise(n: usize, seed: u64) -> Vec<f64> {
        crate::noise::add_noise(&vec![0.0; n], 1.0, seed)
    }

    /// Eight channels of `seconds` at `rate` Hz: each wheel random, each
    /// body above it the wheel times `gain[corner]`.
    fn recording(rate: f64, seconds: f64, gain: [f64; 4]) -> TimeSeries {
        let n = (rate * seconds).round() as usize;
        let wheels: Vec<Vec<f64>> = (0..CORNERS).map(|c| noise(n, c as u64)).collect();
        let sensors = Sensors::default();
        let mut channels: Vec<(String, Vec<f64>)> = (0..CORNERS)
            .map(|c| {
                let body = wheels[c].iter().map(|w| gain[c] * w).collect();
                (sensors.body[c].clone(), body)
            })
            .collect();
        channels.extend((0..CORNERS).map(|c| (sensors.wheel[c].clone(), wheels[c].clone())));
        TimeSeries {
            time: (0..n).map(|i| i as f64 / rate).collect(),
            channels,
        }
    }

    #[test]
    fn a_body_that_moves_as_its_wheel_times_g_has_log_g_in_every_band() {
        let gain = [0.5, 1.0, 2.0, 0.25];
        let series = recording(100.0, 60.0, gain);
        let sensors = Sensors::default();
        let channels = sensors.analysed(&series).unwrap();
        assert_eq!(channels.len(), 8);
        assert_eq!(channels[0].len(), 5800, "60 s less 2 s of settling");
        let p = transmissibility_only();
        let features = p.extract(&channels, 100.0).unwrap();
        assert_eq!(features.len(), p.names().len());
        assert_eq!(p.names()[9], "t2_1-1.6Hz");
        for (i, f) in features.iter().enumerate() {
            let want = gain[i / p.bands.len()].log10();
            assert!((f - want).abs() < 1e-9, "{}: {f} vs {want}", p.names()[i]);
        }
    }

    fn transmissibility_only() -> FeatureParams {
        FeatureParams {
            wheel_spectra: false,
            ..FeatureParams::default()
        }
    }

    #[test]
    fn a_wheel_that_moves_twice_as_much_has_four_times_the_power_of_its_peers() {
        // One road under every wheel, each wheel scaled by its own factor.
        let scale = [1.0, 2.0, 1.0, 1.0];
        let road = noise(6000, 9);
        let sensors = Sensors::default();
        let mut channels: Vec<Vec<f64>> = (0..CORNERS).map(|_| road.clone()).collect();
        channels.extend(scale.map(|s| road.iter().map(|r| s * r).collect::<Vec<_>>()));
        let p = FeatureParams::default();
        let features = p.extract(&channels, sensors.sample_rate).unwrap();
        let names = p.names();
        assert_eq!(features.len(), 2 * CORNERS * p.bands.len());
        assert_eq!(names[CORNERS * p.bands.len()], "w1_0.6-1Hz");
        // log10 of the power, less the four wheels' mean: 2 log10(s) - 0.15.
        let mean = scale.iter().map(|s| 2.0 * s.log10()).sum::<f64>() / 4.0;
        for (c, s) in scale.iter().enumerate() {
            for b in 0..p.bands.len() {
                let i = CORNERS * p.bands.len() + c * p.bands.len() + b;
                let want = 2.0 * s.log10() - mean;
                assert!(
                    (features[i] - want).abs() < 1e-9,
                    "{}: {} vs {want}",
                    names[i],
                    features[i]
                );
            }
        }
        assert_eq!(
            p.of_corner(2),
            [8, 9, 10, 11, 12, 13, 14, 15, 40, 41, 42, 43, 44, 45, 46, 47]
        );
    }

    #[test]
    fn sensors_resample_a_faster_recording_and_refuse_a_slower_or_short_one() {
        let sensors = Sensors::default();
        let gain = [0.5, 1.0, 2.0, 0.25];
        let fast = sensors.analysed(&recording(200.0, 30.0, gain)).unwrap();
        assert_eq!(fast[0].len(), 2800);
        let err = |s: TimeSeries| sensors.analysed(&s).unwrap_err().to_string();
        assert!(
            err(recording(50.0, 30.0, gain)).contains("50 Hz, below the model's 100 Hz"),
            "{}",
            err(recording(50.0, 30.0, gain))
        );
        assert!(
            err(recording(100.0, 10.0, gain))
                .contains("10.00 s long; the model needs at least 20 s")
        );
        let mut missing = recording(100.0, 30.0, gain);
        missing.channels.remove(6);
        assert!(err(missing).contains("no channel 'acc_wheel3'"));
    }

    /// Synthetic samples: a fault lowers its own corner's band 1 (spring),
    /// band 5 (damper) or band 7 (tyre) by its reduction; the speed lifts every band a
    /// little; each feature has noise.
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
        conditions
            .into_iter()
            .enumerate()
            .map(|(i, condition)| {
                let speed = 5.0 + (i % 6) as f64 * 5.0;
                let mut features: Vec<f64> = (0..CORNERS * bands)
                    .map(|_| 0.1 * speed.ln() + normal.sample(&mut rng))
                    .collect();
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
        let tests = samples(&[35.0, 55.0, 85.0], 1, 2);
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
                assert!(v.corner_confidence.unwrap() >= v.confidence - 1e-12);
            } else {
                assert_eq!((v.corner, v.component, v.reduction), (None, None, 0.0));
            }
        }
        assert!(wrong <= 1, "{wrong} of {} wrong", tests.len());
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
    fn a_model_file_round_trips_and_a_damaged_one_is_refused_by_name() {
        let model = fitted();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("field.json");
        model.save(&path).unwrap();
        assert_eq!(FieldModel::load(&path).unwrap(), model);
        assert!(matches!(
            super::super::Model::load(&path).unwrap(),
            super::super::Model::Field(_)
        ));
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

    #[test]
    fn the_calibration_is_the_frequency_of_right_verdicts_held_out() {
        let row = |class: usize, p: f64| {
            let mut r = vec![0.0; CLASSES];
            r[class] = p;
            r[0] += 1.0 - p;
            r
        };
        // Two runs called "corner 1 spring" at 0.9, one of them right (the
        // other is corner 1's damper); two called healthy at 0.8, one
        // right (the other is corner 2's spring).
        let rows = [row(1, 0.9), row(1, 0.9), row(0, 0.8), row(0, 0.8)];
        let p = DMatrix::from_fn(4, CLASSES, |r, c| rows[r][c]);
        let c = Calibration::fit(&p, &[1, 2, 0, 4], 0.5).unwrap();
        assert_eq!(c.verdict.predict(0.9), 0.5);
        assert_eq!(c.verdict.predict(0.8), 0.5);
        assert_eq!(
            c.corner.predict(0.9),
            1.0,
            "the corner was right both times"
        );
        assert_eq!(c.component.predict(0.9), 0.5);
        c.check().unwrap();
        // Nothing called faulty: no frequency for a fault's confidence.
        let healthy = DMatrix::from_fn(1, CLASSES, |_, c| row(0, 1.0)[c]);
        assert!(Calibration::fit(&healthy, &[0], 0.5).is_err());
    }

    #[test]
    fn the_alarm_threshold_ranks_healthy_runs_the_network_is_sure_are_faulty() {
        // 100 healthy runs held out, P(healthy) from 1e-30 to 0.5: as a
        // probability of a fault, the first half would all be 1.0.
        let p: Vec<f64> = (0..100)
            .map(|i| 10f64.powf(-30.0 + 0.3 * i as f64))
            .collect();
        let held_out = DMatrix::from_fn(100, CLASSES, |r, c| match c {
            0 => p[r],
            1 => 1.0 - p[r],
            _ => 0.0,
        });
        let params = TrainParams {
            false_alarm_rate: 0.01,
            ..TrainParams::default()
        };
        let threshold = alarm_threshold(&held_out, &[0; 100], &params);
        assert_eq!(threshold, p[1]);
        let named: Vec<usize> = (0..100)
            .map(|r| {
                decide(
                    &held_out.row(r).iter().copied().collect::<Vec<_>>(),
                    threshold,
                )
            })
            .collect();
        assert_eq!(named.iter().filter(|c| **c != 0).count(), 1);
        assert_eq!(named[0], 1);
    }

    #[test]
    fn classes_go_healthy_then_corner_by_corner_spring_damper_tyre() {
        assert_eq!(Condition::HEALTHY.class(), 0);
        assert_eq!(Condition::fault(1, Component::Spring, 30.0).class(), 1);
        assert_eq!(Condition::fault(1, Component::Damper, 30.0).class(), 2);
        assert_eq!(Condition::fault(1, Component::Tyre, 30.0).class(), 3);
        assert_eq!(Condition::fault(4, Component::Damper, 30.0).class(), 11);
        assert_eq!(Condition::fault(4, Component::Tyre, 30.0).class(), 12);
        assert_eq!(CLASSES, 13);
        assert_eq!(
            Condition::fault(3, Component::Damper, 0.0).class(),
            0,
            "no reduction is healthy"
        );
        for c in 0..CLASSES {
            assert_eq!(Condition::of_class(c, 50.0).class(), c);
        }
        assert_eq!(class_names()[3], "corner 1 tyre");
        assert_eq!(class_names()[4], "corner 2 spring");
    }
}
