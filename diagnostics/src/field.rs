//! Diagnosis in the field, end to end: a training sweep through the FMU over
//! a population of cars, random roads, speeds, sensor noise, corners,
//! components and severities;
//! the field model fitted on it; and an evaluation on runs it never saw,
//! held out by road seed, speed, road class and noise level, and on the
//! paper's roads. What it computes is data, which the report and recording
//! modules render.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::baseline_study::{self, BaselinePlan, BaselineStudy, CarDrive};
use crate::cosim::{Fmu, MAX_STOP_TIME, RunSpec, Schedule};
use crate::feedback_study::{self, FeedbackPlan, FeedbackStudy};
use crate::model::field::{
    CLASSES, Component, Condition, DriveSpeed, FeatureParams, FieldModel, FieldVerdict, Sample,
    Sensors, TrainParams, class_names, inputs,
};
use crate::noise::{Noise, seeds};
use crate::population::{CarDraw, Nominal, Population};
use crate::scenario::{Road, Sweep, read_toml};
use crate::sensor_study::SensorStudy;
use crate::transmissibility::Curve;

/// A road of the field study.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FieldRoad {
    /// A random road of ISO 8608 class 1-8 (A-H), a fresh seed each run.
    Iso(u8),
    /// One of the paper's roads.
    Paper(Road),
}

impl FieldRoad {
    pub fn name(self) -> String {
        match self {
            FieldRoad::Iso(class) => format!("class {}", iso_letter(class)),
            FieldRoad::Paper(road) => road.label().to_string(),
        }
    }

    fn check(self) -> Result<()> {
        match self {
            FieldRoad::Iso(class) if !(1..=8).contains(&class) => {
                bail!("iso = {class} must be an ISO 8608 class 1-8 (A-H)")
            }
            _ => Ok(()),
        }
    }

    /// FMU start values that make this road; `road_seed` picks the random
    /// road's realisation, and the paper's steps come half way through.
    fn start_values(self, road_seed: i32, seconds: f64) -> Vec<(String, f64)> {
        match self {
            FieldRoad::Iso(class) => vec![
                ("road_class".into(), f64::from(class)),
                ("road_amplitude".into(), 0.0),
                ("road_seed".into(), f64::from(road_seed)),
            ],
            FieldRoad::Paper(road) => road.start_values(seconds / 2.0),
        }
    }
}

fn iso_letter(class: u8) -> char {
    char::from(b'A' + class.saturating_sub(1))
}

/// Runs of one kind: every condition on every road at every speed,
/// `repeats` times, the noise levels taken in turn.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSet {
    pub name: String,
    /// What the set holds out, for the report.
    #[serde(default)]
    pub description: String,
    pub roads: Vec<FieldRoad>,
    /// m/s.
    pub speeds: Vec<f64>,
    /// Drives whose speed changes evenly over the run, `[from, to]` m/s,
    /// run as the speeds are.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub ramps: Vec<[f64; 2]>,
    /// Sensor noise levels, r.m.s., m/s2.
    pub noise: Vec<f64>,
    #[serde(default = "one")]
    pub repeats: usize,
    /// The cars of this set, if not the plan's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub population: Option<Population>,
}

fn one() -> usize {
    1
}

impl RunSet {
    fn new(
        name: &str,
        description: &str,
        roads: &[FieldRoad],
        speeds: &[f64],
        noise: &[f64],
    ) -> Self {
        RunSet {
            name: name.into(),
            description: description.into(),
            roads: roads.to_vec(),
            speeds: speeds.to_vec(),
            ramps: Vec::new(),
            noise: noise.to_vec(),
            repeats: 1,
            population: None,
        }
    }

    fn check(&self) -> Result<()> {
        let name = &self.name;
        let what = || format!("run set '{name}'");
        if self.roads.is_empty()
            || (self.speeds.is_empty() && self.ramps.is_empty())
            || self.noise.is_empty()
        {
            bail!(
                "{}: roads, speeds or ramps, and noise must each name at least one",
                what()
            );
        }
        for road in &self.roads {
            road.check().with_context(what)?;
        }
        if let Some(v) = self
            .speeds
            .iter()
            .chain(self.ramps.iter().flatten())
            .find(|v| !(v.is_finite() && **v > 0.0 && **v <= 100.0))
        {
            bail!("{}: speed {v} m/s must be in (0, 100]", what());
        }
        if let Some(n) = self
            .noise
            .iter()
            .find(|n| !(n.is_finite() && **n >= 0.0 && **n <= 10.0))
        {
            bail!("{}: noise {n} m/s2 must be in [0, 10]", what());
        }
        if self.repeats == 0 {
            bail!("{}: repeats must be at least 1", what());
        }
        if let Some(p) = &self.population {
            p.check().with_context(what)?;
        }
        Ok(())
    }
}

/// What the field study simulates, trains and evaluates; the defaults are
/// the full study, and a TOML file may change any part.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FieldPlan {
    /// Length of each run, s, at the sensors' rate.
    pub seconds: f64,
    pub seed: u64,
    /// Fault reductions of every corner and component, percent.
    pub reductions: Sweep,
    /// Healthy runs per road, speed and repeat: enough that the false
    /// alarms are counted on as many healthy cars as faulty ones of one
    /// component.
    pub healthy_runs: usize,
    /// The cars every run draws its own from, unless its set names others.
    pub population: Population,
    pub sensors: Sensors,
    pub features: FeatureParams,
    pub train: TrainParams,
    pub training: RunSet,
    pub evaluation: Vec<RunSet>,
    /// The population the targets are measured on.
    pub target: TargetRegion,
    /// The test of a car's own baseline, on cars of the target region.
    pub baseline: BaselinePlan,
    /// The test of runs fed back, if any.
    pub feedback: Option<FeedbackPlan>,
}

/// Where the field targets are measured: held-out runs of these road
/// classes, speeds and noise levels.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetRegion {
    pub classes: Vec<u8>,
    pub speed_min: f64,
    pub speed_max: f64,
    pub noise_max: f64,
}

/// The trained speeds, m/s: each about 1.2 times the last. What the road
/// still moves in the features through the other corners changes with the
/// time the rear wheels take to reach the front's road, (a + b) / V; a
/// step of a fifth in speed keeps neighbours alike.
const TRAINED_SPEEDS: [f64; 11] = [5.0, 6.0, 7.0, 8.5, 10.0, 12.0, 14.5, 17.5, 21.0, 25.0, 30.0];

impl Default for FieldPlan {
    fn default() -> Self {
        use FieldRoad::{Iso, Paper};
        let trained = [Iso(1), Iso(3)];
        FieldPlan {
            seconds: 60.0,
            seed: 8608,
            reductions: Sweep {
                from: 10.0,
                to: 100.0,
                step: 10.0,
            },
            healthy_runs: 40,
            population: Population::default(),
            sensors: Sensors::default(),
            features: FeatureParams::default(),
            train: TrainParams::default(),
            training: RunSet::new(
                "training",
                "classes A and C, 5-30 m/s in steps of about a fifth, noise 0.005-0.05 m/s2",
                &trained,
                &TRAINED_SPEEDS,
                &[0.005, 0.02, 0.05],
            ),
            evaluation: vec![
                RunSet::new(
                    "road seeds",
                    "the trained classes, speeds and noise levels on road seeds not trained on",
                    &trained,
                    &[8.5, 14.5, 21.0],
                    &[0.005, 0.02],
                ),
                RunSet::new(
                    "speeds between",
                    "speeds between the trained ones",
                    &trained,
                    &[7.7, 9.2, 11.0, 13.2, 16.0, 19.2, 23.0],
                    &[0.005, 0.02],
                ),
                RunSet::new(
                    "speeds beyond",
                    "speeds below and above the trained 5-30 m/s",
                    &trained,
                    &[3.0, 35.0],
                    &[0.005, 0.02],
                ),
                RunSet {
                    ramps: vec![[8.0, 25.0], [25.0, 8.0], [10.0, 20.0], [20.0, 10.0]],
                    ..RunSet::new(
                        "speed changing",
                        "speeding up and slowing down evenly over the run, on the trained classes",
                        &trained,
                        &[],
                        &[0.005, 0.02],
                    )
                },
                RunSet::new(
                    "class between",
                    "class B, between the trained A and C",
                    &[Iso(2)],
                    &[10.0, 20.0],
                    &[0.005, 0.02],
                ),
                RunSet::new(
                    "classes beyond",
                    "classes D and E, rougher than any trained",
                    &[Iso(4), Iso(5)],
                    &[10.0, 20.0],
                    &[0.005, 0.02],
                ),
                RunSet::new(
                    "noise",
                    "noise levels not trained on: 0.01 and 0.035 between, 0.1 beyond",
                    &trained,
                    &[15.0],
                    &[0.01, 0.035, 0.1],
                ),
                RunSet::new(
                    "paper roads",
                    "the paper's 5 mm and 15 mm sines and its +/-1 cm steps",
                    &[
                        Paper(Road::Usual),
                        Paper(Road::HighSine),
                        Paper(Road::StepUp),
                        Paper(Road::StepDown),
                    ],
                    &[10.0],
                    &[0.01],
                ),
            ],
            target: TargetRegion {
                classes: vec![1, 2, 3],
                speed_min: 8.0,
                speed_max: 25.0,
                noise_max: 0.02,
            },
            baseline: BaselinePlan::default(),
            feedback: Some(FeedbackPlan {
                learn: RunSet::new(
                    "35 m/s fed back",
                    "the trained classes at 35 m/s, above the trained speeds",
                    &trained,
                    &[35.0],
                    &[0.005, 0.02],
                ),
                test: RunSet::new(
                    "35 m/s after feedback",
                    "the trained classes at 35 m/s on other seeds",
                    &trained,
                    &[35.0],
                    &[0.005, 0.02],
                ),
            }),
        }
    }
}

impl FieldPlan {
    pub fn read(path: &Path) -> Result<Self> {
        read_toml(path, "field plan", FieldPlan::check)
    }

    pub fn check(&self) -> Result<()> {
        if !(self.seconds.is_finite() && self.seconds > 0.0 && self.seconds <= MAX_STOP_TIME) {
            bail!("seconds = {} must be in (0, {MAX_STOP_TIME}]", self.seconds);
        }
        self.population.check()?;
        self.sensors.check()?;
        if self.seconds < self.sensors.min_seconds {
            bail!(
                "seconds = {} is shorter than the {} s a diagnosis needs (sensors.min_seconds)",
                self.seconds,
                self.sensors.min_seconds
            );
        }
        self.features.check(self.sensors.sample_rate)?;
        self.train.check()?;
        self.reductions.check("reductions")?;
        if self.reductions.values().iter().any(|r| *r <= 0.0) {
            bail!("reductions must be above 0: the healthy runs are healthy_runs");
        }
        if self.healthy_runs == 0 {
            bail!("healthy_runs must be at least 1");
        }
        self.training.check()?;
        for set in &self.evaluation {
            set.check()?;
        }
        if self
            .training
            .roads
            .iter()
            .any(|r| matches!(r, FieldRoad::Paper(_)))
        {
            bail!("the training set takes random ISO 8608 roads only");
        }
        let t = &self.target;
        if !(t.speed_min.is_finite() && t.speed_min <= t.speed_max && t.noise_max >= 0.0) {
            bail!("target: speed_min <= speed_max and noise_max >= 0 are needed");
        }
        if let Some(c) = t.classes.iter().find(|c| !(1..=8).contains(*c)) {
            bail!("target.classes: {c} is not an ISO 8608 class 1-8 (A-H)");
        }
        if t.classes.is_empty() {
            bail!("target.classes must name at least one class");
        }
        self.baseline.check()?;
        if let Some(f) = &self.feedback {
            f.learn.check()?;
            f.test.check()?;
        }
        Ok(())
    }

    /// Every condition a set runs, healthy ones first.
    fn conditions(&self) -> Vec<Condition> {
        let mut all = vec![Condition::HEALTHY; self.healthy_runs];
        for corner in 1..=4 {
            for component in Component::ALL {
                for r in self.reductions.values() {
                    all.push(Condition::fault(corner, component, r));
                }
            }
        }
        all
    }

    /// The mean speed, m/s, over the part analysed of a run whose speed
    /// goes evenly `from` `to`: what a logged speed says of it.
    pub fn analysed_speed(&self, from: f64, to: f64) -> f64 {
        let settled = from + (to - from) * (self.sensors.settle / self.seconds).min(1.0);
        (settled + to) / 2.0
    }

    /// The cars of `set`.
    pub fn population_of<'a>(&'a self, set: &'a RunSet) -> &'a Population {
        set.population.as_ref().unwrap_or(&self.population)
    }

    /// The runs of `set`, each with its own road and noise seeds and its own
    /// car, drawn in order from the plan's seed and the set's place, so that
    /// any thread count makes the same runs. The cars come from a stream of
    /// their own: the roads and noise of a plan do not depend on its
    /// population.
    pub fn runs(&self, set: &RunSet, place: usize) -> Vec<FieldRun> {
        let mut draws = seeds(self.seed.wrapping_add(place as u64 * 1_000_003));
        let mut cars = seeds(self.seed.wrapping_add(place as u64 * 1_000_003) ^ CAR_STREAM);
        let population = self.population_of(set);
        let conditions = self.conditions();
        let mut runs = Vec::new();
        let drives = set
            .speeds
            .iter()
            .map(|v| [*v, *v])
            .chain(set.ramps.iter().copied());
        for road in &set.roads {
            for [from, to] in drives.clone() {
                let ramp = (from != to).then_some([from, to]);
                let speed = self.analysed_speed(from, to);
                for repeat in 0..set.repeats {
                    for &condition in &conditions {
                        let rms = set.noise[runs.len() % set.noise.len()];
                        let id = format!(
                            "{}/{}/{}/{}/{}",
                            set.name,
                            road.name(),
                            drive_name(ramp, speed),
                            repeat,
                            runs.len()
                        );
                        runs.push(FieldRun {
                            id,
                            set: set.name.clone(),
                            road: *road,
                            speed,
                            ramp,
                            // The FMU's seed is a 31-bit Integer.
                            road_seed: (draws.next().expect("endless") >> 33) as i32,
                            noise: Noise {
                                rms,
                                seed: draws.next().expect("endless"),
                            },
                            condition,
                            car: population.draw(cars.next().expect("endless")),
                        });
                    }
                }
            }
        }
        runs
    }
}

/// One simulated recording of the field study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldRun {
    pub id: String,
    pub set: String,
    pub road: FieldRoad,
    /// m/s; of a drive whose speed changes, its mean over the part analysed.
    pub speed: f64,
    /// A speed that changes evenly over the run, `[from, to]` m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp: Option<[f64; 2]>,
    /// Its sensor noise, on every channel.
    pub noise: Noise,
    pub road_seed: i32,
    pub condition: Condition,
    /// The car, as fractions off the nominal one.
    pub car: CarDraw,
}

/// Told apart from the roads' and noise's stream, the cars' seeds.
const CAR_STREAM: u64 = 0x9E37_79B9_7F4A_7C15;

impl FieldRun {
    /// The drive's speed: its mean over the part analysed, its lowest and
    /// its highest.
    pub fn drive(&self) -> DriveSpeed {
        let [from, to] = self.ramp.unwrap_or([self.speed; 2]);
        DriveSpeed {
            mean: self.speed,
            low: from.min(to),
            high: from.max(to),
        }
    }

    /// The FMU run on `nominal`'s car as drawn: the condition held from the
    /// start.
    pub fn spec(&self, plan: &FieldPlan, nominal: &Nominal) -> RunSpec {
        let mut start_values = self.car.start_values(nominal);
        start_values.extend(self.road.start_values(self.road_seed, plan.seconds));
        let [from, to] = self.ramp.unwrap_or([self.speed; 2]);
        start_values.push(("V".into(), from));
        start_values.push(("fault_time".into(), 0.0));
        if let Condition {
            corner: Some(corner),
            component: Some(component),
            reduction,
        } = self.condition
        {
            start_values.push(("fault_corner".into(), corner as f64));
            start_values.push(("fault_component".into(), f64::from(component.code())));
            start_values.push(("fault_reduction".into(), reduction / 100.0));
        }
        let inputs = match self.ramp {
            Some(_) => vec![Schedule::ramp("V", (0.0, from), (plan.seconds, to))],
            None => Vec::new(),
        };
        RunSpec {
            start_values,
            inputs,
            stop_time: plan.seconds,
            step: 1.0 / plan.sensors.sample_rate,
            channels: plan.sensors.channels(),
        }
    }

    /// The sample the model learns from or is tested on.
    fn sample(&self, plan: &FieldPlan, fmu: &Fmu, nominal: &Nominal) -> Result<Sample> {
        let series = fmu
            .simulate(&self.spec(plan, nominal), &self.id)
            .with_context(|| format!("run {}", self.id))?;
        let channels = plan.sensors.measured(&series, Some(&self.noise))?;
        Ok(Sample {
            features: plan
                .features
                .extract(&channels, plan.sensors.sample_rate)
                .with_context(|| format!("run {}", self.id))?,
            speed: self.speed,
            condition: self.condition,
        })
    }
}

/// What `model` says of each run from its sample.
pub(crate) fn judge_all<'a>(
    model: &FieldModel,
    runs: impl IntoIterator<Item = (&'a FieldRun, &'a Sample)>,
) -> Result<Vec<Judged>> {
    runs.into_iter()
        .map(|(run, s)| {
            let v: FieldVerdict = model.judge(&s.features, run.drive())?;
            Ok(Judged {
                run: run.clone(),
                predicted: v.condition(),
                unknown: v.unknown,
                confidence: v.confidence,
            })
        })
        .collect()
}

/// Every run simulated and its features extracted, in parallel, one FMU
/// instance per run.
pub(crate) fn sample_runs(
    plan: &FieldPlan,
    fmu: &Fmu,
    nominal: &Nominal,
    runs: &[FieldRun],
    what: &str,
) -> Result<Vec<Sample>> {
    let bar = crate::progress::bar(runs.len(), what);
    let samples = runs
        .par_iter()
        .map(|run| {
            let s = run.sample(plan, fmu, nominal);
            bar.inc(1);
            s
        })
        .collect::<Result<Vec<_>>>();
    bar.finish_and_clear();
    samples
}

/// A held-out run and what the model said of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Judged {
    pub run: FieldRun,
    pub predicted: Condition,
    pub unknown: bool,
    /// The verdict's confidence, which the reliability table checks.
    pub confidence: f64,
}

impl Judged {
    fn truth(&self) -> usize {
        self.run.condition.class()
    }

    /// Healthy called healthy, or the faulty corner and component named.
    pub fn right(&self) -> bool {
        self.predicted.class() == self.truth()
    }
}

/// The figures of a group of judged runs.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    pub runs: usize,
    /// Truth by row, prediction by column, in class order (healthy, then
    /// corner by corner, spring before damper).
    pub confusion: Vec<Vec<usize>>,
    /// Share of runs right: the class named.
    pub right: f64,
    pub unknown: f64,
    /// Share of runs wrong and not flagged unknown: confidently wrong.
    pub wrong_trusted: f64,
    /// Corner and component right, among faults of 30 % or more.
    pub located_30: Option<f64>,
    pub faults_30: usize,
    /// Healthy cars called faulty and not flagged unknown.
    pub false_alarms: Option<f64>,
    /// Healthy cars flagged unknown.
    pub healthy_unknown: Option<f64>,
    pub healthy_runs: usize,
    /// Mean absolute error of the reduction, percentage points, among
    /// faults of 30 % or more whose corner and component are right.
    pub severity_mae_30: Option<f64>,
    /// Faults of 50 % or more called healthy without being flagged unknown.
    pub missed_50: usize,
    /// Share of faults detected (called faulty), by component and reduction.
    pub detection: Vec<Detection>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Detection {
    pub component: Component,
    pub reduction: f64,
    pub runs: usize,
    pub detected: f64,
    /// The corner and component named right.
    pub located: f64,
}

fn share(n: usize, of: usize) -> Option<f64> {
    (of > 0).then(|| n as f64 / of as f64)
}

impl Metrics {
    pub fn of(judged: &[&Judged]) -> Self {
        let mut confusion = vec![vec![0; CLASSES]; CLASSES];
        for j in judged {
            confusion[j.truth()][j.predicted.class()] += 1;
        }
        let n = judged.len();
        let count = |f: &dyn Fn(&Judged) -> bool| judged.iter().filter(|j| f(j)).count();
        let faults_30: Vec<&&Judged> = judged
            .iter()
            .filter(|j| !j.run.condition.is_healthy() && j.run.condition.reduction >= 30.0 - 1e-9)
            .collect();
        let located: Vec<&&&Judged> = faults_30.iter().filter(|j| j.right()).collect();
        let healthy = count(&|j| j.run.condition.is_healthy());
        let errors: Vec<f64> = located
            .iter()
            .map(|j| (j.predicted.reduction - j.run.condition.reduction).abs())
            .collect();
        let mut detection = Vec::new();
        for component in Component::ALL {
            let mut reductions: Vec<f64> = judged
                .iter()
                .filter(|j| j.run.condition.component == Some(component))
                .map(|j| j.run.condition.reduction)
                .collect();
            reductions.sort_by(f64::total_cmp);
            reductions.dedup();
            for reduction in reductions {
                let runs: Vec<&&Judged> = judged
                    .iter()
                    .filter(|j| {
                        j.run.condition.component == Some(component)
                            && j.run.condition.reduction == reduction
                    })
                    .collect();
                let detected = runs.iter().filter(|j| !j.predicted.is_healthy()).count();
                let right = runs.iter().filter(|j| j.right()).count();
                detection.push(Detection {
                    component,
                    reduction,
                    runs: runs.len(),
                    detected: detected as f64 / runs.len() as f64,
                    located: right as f64 / runs.len() as f64,
                });
            }
        }
        Metrics {
            runs: n,
            confusion,
            right: share(count(&|j| j.right()), n).unwrap_or(0.0),
            unknown: share(count(&|j| j.unknown), n).unwrap_or(0.0),
            wrong_trusted: share(count(&|j| !j.right() && !j.unknown), n).unwrap_or(0.0),
            located_30: share(located.len(), faults_30.len()),
            faults_30: faults_30.len(),
            false_alarms: share(
                count(&|j| j.run.condition.is_healthy() && !j.predicted.is_healthy() && !j.unknown),
                healthy,
            ),
            healthy_unknown: share(
                count(&|j| j.run.condition.is_healthy() && j.unknown),
                healthy,
            ),
            healthy_runs: healthy,
            severity_mae_30: (!errors.is_empty())
                .then(|| errors.iter().sum::<f64>() / errors.len() as f64),
            missed_50: count(&|j| {
                j.run.condition.reduction >= 50.0 - 1e-9
                    && !j.run.condition.is_healthy()
                    && j.predicted.is_healthy()
                    && !j.unknown
            }),
            detection,
        }
    }
}

/// Whether the confidence is a frequency: verdicts binned by confidence,
/// each bin's share right beside its mean confidence.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reliability {
    pub bins: Vec<ReliabilityBin>,
    /// Expected calibration error: the runs' mean gap between a bin's mean
    /// confidence and its share right.
    pub ece: f64,
    /// Among verdicts of confidence 0.9 or more, the share right.
    pub right_at_090: Option<f64>,
    pub runs_at_090: usize,
    /// The highest confidence given to a healthy car called faulty, and
    /// the share right in its bin.
    pub false_alarm_confidence: Option<[f64; 2]>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReliabilityBin {
    /// Confidences in `[low, high)` (the last bin includes 1).
    pub low: f64,
    pub high: f64,
    pub runs: usize,
    pub mean_confidence: f64,
    pub right: f64,
}

impl Reliability {
    /// Ten bins of width 0.1.
    pub fn of(judged: &[&Judged]) -> Self {
        let bin_of = |c: f64| ((c * 10.0).floor() as usize).min(9);
        let mut members: Vec<Vec<&Judged>> = vec![Vec::new(); 10];
        for j in judged {
            members[bin_of(j.confidence)].push(j);
        }
        let bins: Vec<ReliabilityBin> = members
            .iter()
            .enumerate()
            .map(|(b, m)| {
                let n = m.len().max(1) as f64;
                ReliabilityBin {
                    low: b as f64 / 10.0,
                    high: (b + 1) as f64 / 10.0,
                    runs: m.len(),
                    mean_confidence: m.iter().map(|j| j.confidence).sum::<f64>() / n,
                    right: m.iter().filter(|j| j.right()).count() as f64 / n,
                }
            })
            .collect();
        let total = judged.len().max(1) as f64;
        let ece = bins
            .iter()
            .map(|b| b.runs as f64 / total * (b.right - b.mean_confidence).abs())
            .sum();
        let confident: Vec<&&Judged> = judged.iter().filter(|j| j.confidence >= 0.9).collect();
        let false_alarm_confidence = judged
            .iter()
            .filter(|j| j.run.condition.is_healthy() && !j.predicted.is_healthy())
            .map(|j| j.confidence)
            .max_by(f64::total_cmp)
            .map(|c| [c, bins[bin_of(c)].right]);
        Reliability {
            ece,
            right_at_090: share(
                confident.iter().filter(|j| j.right()).count(),
                confident.len(),
            ),
            runs_at_090: confident.len(),
            false_alarm_confidence,
            bins,
        }
    }
}

/// A group's figures under its name (a set, a road, a speed).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Group {
    pub name: String,
    #[serde(default)]
    pub description: String,
    #[serde(flatten)]
    pub metrics: Metrics,
}

/// A target of the field diagnosis and what was measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Target {
    pub name: String,
    pub goal: String,
    pub measured: String,
    pub met: bool,
}

/// What the run cost, s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cost {
    pub runs: usize,
    pub simulate_training: f64,
    pub fit: f64,
    pub simulate_evaluation: f64,
    /// The baseline study: its drives simulated, the fleet baseline fitted
    /// and the cars judged.
    pub baseline: f64,
    /// One diagnosis of one recording (features and verdict, from its
    /// channels), the median over the evaluation runs, ms.
    pub diagnosis_ms: f64,
    pub total: f64,
    pub threads: usize,
}

impl Cost {
    /// One line: what the run cost and where the time went.
    pub fn summary(&self) -> String {
        format!(
            "{} runs on {} threads in {:.0} s (training sweep {:.0} s, fit {:.0} s, \
             evaluation sweep {:.0} s, baseline study {:.0} s); one diagnosis {:.1} ms (median)",
            self.runs,
            self.threads,
            self.total,
            self.simulate_training,
            self.fit,
            self.simulate_evaluation,
            self.baseline,
            self.diagnosis_ms
        )
    }
}

/// An example of the features: a corner's transmissibility, healthy and
/// faulty, on one road at one speed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Example {
    /// Names its entity in the recording.
    pub name: String,
    pub label: String,
    pub condition: Condition,
    /// Corner by corner.
    pub frequency: Vec<f64>,
    pub magnitude: Vec<Vec<f64>>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldReport {
    pub plan: FieldPlan,
    pub fmu_guid: String,
    pub classes: Vec<String>,
    pub training_runs: usize,
    pub novelty_radius: f64,
    pub alarm_threshold: f64,
    pub speed_range: [f64; 2],
    /// Every held-out run in the target region.
    pub target: Group,
    /// The confidence against the share right, in the target region.
    pub reliability: Reliability,
    /// The sensor check on target-region recordings, sound and faulty.
    pub sensors: SensorStudy,
    /// Cars judged against their own baseline.
    pub baseline: BaselineStudy,
    /// Runs fed back, and what changed.
    pub feedback: Option<FeedbackStudy>,
    pub targets: Vec<Target>,
    /// The runs outside training: a road class or a speed not trained on.
    pub outside: Group,
    pub sets: Vec<Group>,
    pub by_road: Vec<Group>,
    pub by_speed: Vec<Group>,
    pub cost: Cost,
}

/// The field study's products: the model, the report, every judged run,
/// the training samples and held-out samples (for the feature table), and
/// examples of the features.
pub struct FieldRunOutput {
    pub model: FieldModel,
    pub report: FieldReport,
    pub training: (Vec<FieldRun>, Vec<Sample>),
    pub judged: Vec<Judged>,
    pub held_out: Vec<Sample>,
    pub examples: Vec<Example>,
    /// The baseline study's drives and their samples.
    pub baseline: (Vec<CarDrive>, Vec<Sample>),
}

/// A drive's name: its speed, or the ramp's ends.
fn drive_name(ramp: Option<[f64; 2]>, speed: f64) -> String {
    match ramp {
        Some([from, to]) => format!("{from}-{to} m/s"),
        None => format!("{speed} m/s"),
    }
}

impl TargetRegion {
    fn holds(&self, run: &FieldRun) -> bool {
        let DriveSpeed { low, high, .. } = run.drive();
        matches!(run.road, FieldRoad::Iso(c) if self.classes.contains(&c))
            && low >= self.speed_min - 1e-9
            && high <= self.speed_max + 1e-9
            && run.noise.rms <= self.noise_max + 1e-12
    }
}

/// Trains and evaluates the field model through `fmu` as `plan` says.
pub fn run(fmu_path: &Path, plan: &FieldPlan) -> Result<FieldRunOutput> {
    plan.check()?;
    let start = Instant::now();
    let fmu = Fmu::open(fmu_path)?;
    let nominal = Nominal::from_start_values(&fmu.start_values())?;
    let training_runs = plan.runs(&plan.training, 0);
    let training = sample_runs(plan, &fmu, &nominal, &training_runs, "training")?;
    let simulate_training = start.elapsed().as_secs_f64();

    let fit_start = Instant::now();
    let provenance = serde_json::json!({
        "fmu_guid": fmu.guid(),
        "plan": plan,
        "tool": format!("diagnostics {}", env!("CARGO_PKG_VERSION")),
    });
    let mut model = FieldModel::fit(
        &training,
        plan.seconds,
        plan.sensors.clone(),
        plan.features.clone(),
        &plan.train,
        provenance,
    )?;
    let fit = fit_start.elapsed().as_secs_f64();

    let eval_start = Instant::now();
    let runs: Vec<FieldRun> = plan
        .evaluation
        .iter()
        .enumerate()
        .flat_map(|(i, set)| plan.runs(set, i + 1))
        .collect();
    let held_out = sample_runs(plan, &fmu, &nominal, &runs, "evaluation")?;
    let simulate_evaluation = eval_start.elapsed().as_secs_f64();
    let judged = judge_all(&model, runs.iter().zip(&held_out))?;
    let baseline_start = Instant::now();
    let baseline_drives = baseline_study::drives(plan);
    let drive_runs: Vec<FieldRun> = baseline_drives.iter().map(|d| d.run.clone()).collect();
    let drive_samples = sample_runs(plan, &fmu, &nominal, &drive_runs, "baseline drives")?;
    let b = &plan.baseline;
    let fleet = baseline_study::calibrate(&model, &training, &baseline_drives, &drive_samples, b)?;
    let baseline = baseline_study::evaluate(&model, &fleet, &baseline_drives, &drive_samples, b)?;
    model.baseline = Some(fleet);
    let baseline_cost = baseline_start.elapsed().as_secs_f64();
    let diagnosis_ms = diagnosis_cost(plan, &fmu, &nominal, &model, &runs)?;
    let sensors = sensor_study(plan, &fmu, &nominal, &model, &runs)?;
    let examples = examples(plan, &fmu, &nominal)?;

    let groups = |key: &dyn Fn(&Judged) -> String| -> Vec<Group> {
        let mut names: Vec<String> = Vec::new();
        for j in &judged {
            let name = key(j);
            if !names.contains(&name) {
                names.push(name);
            }
        }
        names
            .into_iter()
            .map(|name| {
                let members: Vec<&Judged> = judged.iter().filter(|j| key(j) == name).collect();
                Group {
                    name,
                    description: String::new(),
                    metrics: Metrics::of(&members),
                }
            })
            .collect()
    };
    let mut sets = groups(&|j| j.run.set.clone());
    for g in &mut sets {
        if let Some(set) = plan.evaluation.iter().find(|s| s.name == g.name) {
            g.description = set.description.clone();
        }
    }
    let target_samples: Vec<(&FieldRun, &Sample)> = runs
        .iter()
        .zip(&held_out)
        .filter(|(run, _)| plan.target.holds(run))
        .collect();
    let in_target: Vec<&Judged> = judged
        .iter()
        .filter(|j| plan.target.holds(&j.run))
        .collect();
    let feedback = match &plan.feedback {
        Some(f) => {
            let at = (&fmu, &nominal);
            Some(feedback_study::run(
                plan,
                f,
                at,
                &model,
                &training,
                &target_samples,
            )?)
        }
        None => None,
    };
    let feedback_runs = feedback.as_ref().map_or(0, |f| f.runs + f.before.runs);
    let trained_road = |r: &FieldRoad| plan.training.roads.contains(r);
    let outside: Vec<&Judged> = judged
        .iter()
        .filter(|j| {
            matches!(j.run.road, FieldRoad::Iso(_))
                && (!trained_road(&j.run.road)
                    || j.run.drive().low < model.speed_min
                    || j.run.drive().high > model.speed_max)
        })
        .collect();
    let t = &plan.target;
    let target = Group {
        name: "target region".into(),
        description: format!(
            "held-out runs on classes {}, {}-{} m/s, noise up to {} m/s2",
            t.classes
                .iter()
                .map(|c| iso_letter(*c).to_string())
                .collect::<Vec<_>>()
                .join(", "),
            t.speed_min,
            t.speed_max,
            t.noise_max
        ),
        metrics: Metrics::of(&in_target),
    };
    let all: Vec<&Judged> = judged.iter().collect();
    let reliability = Reliability::of(&in_target);
    let mut targets = targets(&target.metrics, &reliability, &Metrics::of(&all));
    targets.extend(sensor_targets(&sensors));
    targets.extend(baseline.targets());
    // Steady speeds in order, then the ramps.
    let mut drives: Vec<(bool, f64, String)> = Vec::new();
    for j in &judged {
        let name = drive_name(j.run.ramp, j.run.speed);
        if !drives.iter().any(|d| d.2 == name) {
            drives.push((j.run.ramp.is_some(), j.run.drive().low, name));
        }
    }
    drives.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let by_drive = groups(&|j| drive_name(j.run.ramp, j.run.speed));
    let by_speed = drives
        .iter()
        .filter_map(|d| by_drive.iter().find(|g| g.name == d.2).cloned())
        .collect();
    let report = FieldReport {
        fmu_guid: fmu.guid().to_string(),
        classes: class_names(),
        training_runs: training.len(),
        novelty_radius: model.novelty_radius,
        alarm_threshold: model.alarm_threshold,
        speed_range: [model.speed_min, model.speed_max],
        target,
        reliability,
        sensors,
        baseline,
        feedback,
        targets,
        outside: Group {
            name: "outside training".into(),
            description: "random roads of a class or at a speed not trained on".into(),
            metrics: Metrics::of(&outside),
        },
        sets,
        by_road: groups(&|j| j.run.road.name()),
        by_speed,
        cost: Cost {
            runs: training.len() + runs.len() + baseline_drives.len() + feedback_runs,
            simulate_training,
            fit,
            simulate_evaluation,
            baseline: baseline_cost,
            diagnosis_ms,
            total: start.elapsed().as_secs_f64(),
            threads: rayon::current_num_threads(),
        },
        plan: plan.clone(),
    };
    Ok(FieldRunOutput {
        model,
        report,
        training: (training_runs, training),
        judged,
        held_out,
        examples,
        baseline: (baseline_drives, drive_samples),
    })
}

/// What the field model must reach, against the figures of the target
/// region, and of every held-out run for the misses.
fn targets(region: &Metrics, reliability: &Reliability, all: &Metrics) -> Vec<Target> {
    let percent = |v: Option<f64>| v.map_or("no runs".into(), |v| format!("{:.1} %", 100.0 * v));
    vec![
        Target {
            name: "corner and component right, faults >= 30 %".into(),
            goal: ">= 95 %".into(),
            measured: format!("{} of {}", percent(region.located_30), region.faults_30),
            met: region.located_30.is_some_and(|v| v >= 0.95),
        },
        Target {
            name: "false alarms on healthy cars".into(),
            goal: "<= 2 %".into(),
            measured: format!(
                "{} of {}",
                percent(region.false_alarms),
                region.healthy_runs
            ),
            met: region.false_alarms.is_some_and(|v| v <= 0.02),
        },
        Target {
            name: "healthy cars flagged unknown".into(),
            goal: "<= 10 %".into(),
            measured: format!(
                "{} of {}",
                percent(region.healthy_unknown),
                region.healthy_runs
            ),
            met: region.healthy_unknown.is_some_and(|v| v <= 0.10),
        },
        Target {
            name: "expected calibration error of the confidence".into(),
            goal: "<= 0.05".into(),
            measured: format!("{:.3}", reliability.ece),
            met: reliability.ece <= 0.05,
        },
        Target {
            name: "verdicts of confidence >= 0.9 that are right".into(),
            goal: ">= 90 %".into(),
            measured: format!(
                "{} of {}",
                percent(reliability.right_at_090),
                reliability.runs_at_090
            ),
            met: reliability.right_at_090.is_none_or(|v| v >= 0.9),
        },
        Target {
            name: "severity error (mean absolute), faults >= 30 %".into(),
            goal: "<= 8 points".into(),
            measured: region
                .severity_mae_30
                .map_or("no runs".into(), |v| format!("{v:.1} points")),
            met: region.severity_mae_30.is_some_and(|v| v <= 8.0),
        },
        Target {
            name: "faults >= 50 % called healthy, not flagged unknown, anywhere".into(),
            goal: "0".into(),
            measured: format!("{} of {} runs", all.missed_50, all.runs),
            met: all.missed_50 == 0,
        },
    ]
}

/// What the sensor check must reach.
fn sensor_targets(s: &SensorStudy) -> Vec<Target> {
    let runs: usize = s.injections.iter().map(|i| i.runs).sum();
    let share = |i: &crate::sensor_study::InjectionResult| i.reported as f64 / i.runs.max(1) as f64;
    let worst = s
        .injections
        .iter()
        .min_by(|a, b| share(a).total_cmp(&share(b)));
    vec![
        Target {
            name: "sensor faults reported as such, the kind found least often".into(),
            goal: ">= 95 %".into(),
            measured: worst.map_or("no runs".into(), |i| {
                format!(
                    "{:.1} % of {} ({:?}); {:.1} % of all {runs} named on their channel",
                    100.0 * share(i),
                    i.runs,
                    i.injection,
                    100.0 * s.named_share()
                )
            }),
            met: worst.is_some_and(|i| share(i) >= 0.95),
        },
        Target {
            name: "sound recordings called faulty by the sensor check".into(),
            goal: "0".into(),
            measured: format!("{} of {}", s.sound_flagged.len(), s.sound_runs),
            met: s.sound_flagged.is_empty(),
        },
        Target {
            name: "a faulty sensor read as a confident suspension fault".into(),
            goal: "0".into(),
            measured: format!("{} of {runs}", s.confident_suspension_faults()),
            met: s.confident_suspension_faults() == 0,
        },
    ]
}

/// The sensor check on up to 48 recordings of the target region, each with
/// its run's sensor noise, as recorded and with each kind of fault.
fn sensor_study(
    plan: &FieldPlan,
    fmu: &Fmu,
    nominal: &Nominal,
    model: &FieldModel,
    runs: &[FieldRun],
) -> Result<SensorStudy> {
    let target: Vec<&FieldRun> = runs.iter().filter(|r| plan.target.holds(r)).collect();
    let stride = (target.len() / 48).max(1);
    let chosen: Vec<&FieldRun> = target.into_iter().step_by(stride).take(48).collect();
    let recordings = chosen
        .par_iter()
        .map(|run| {
            let mut series = fmu.simulate(&run.spec(plan, nominal), &run.id)?;
            let noisy = run
                .noise
                .on_channels(series.channels.iter().map(|(_, x)| x.as_slice()));
            for ((_, x), noisy) in series.channels.iter_mut().zip(noisy) {
                *x = noisy;
            }
            Ok(series)
        })
        .collect::<Result<Vec<_>>>()?;
    let speeds: Vec<DriveSpeed> = chosen.iter().map(|r| r.drive()).collect();
    SensorStudy::of(model, &recordings, &speeds)
}

/// The median time of one diagnosis (features and verdict from the
/// recording's channels) over up to 50 evaluation runs, ms.
fn diagnosis_cost(
    plan: &FieldPlan,
    fmu: &Fmu,
    nominal: &Nominal,
    model: &FieldModel,
    runs: &[FieldRun],
) -> Result<f64> {
    let stride = (runs.len() / 50).max(1);
    let mut times = Vec::new();
    for run in runs.iter().step_by(stride) {
        let series = fmu.simulate(&run.spec(plan, nominal), &run.id)?;
        let begin = Instant::now();
        std::hint::black_box(model.diagnose(&series, run.drive(), Some(&run.noise))?);
        times.push(begin.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    Ok(times[times.len() / 2])
}

/// Corner 1's transmissibility healthy and with half its spring, damper or
/// tyre gone, on the first trained road at a middle trained speed, on the
/// nominal car.
fn examples(plan: &FieldPlan, fmu: &Fmu, nominal: &Nominal) -> Result<Vec<Example>> {
    let speeds = &plan.training.speeds;
    let speed = speeds[speeds.len() / 2];
    let mut conditions = vec![(
        "healthy".to_string(),
        "healthy".to_string(),
        Condition::HEALTHY,
    )];
    for component in Component::ALL {
        let name = component.name();
        conditions.push((
            format!("{name}_50"),
            format!("corner 1 {name} -50 %"),
            Condition::fault(1, component, 50.0),
        ));
    }
    conditions
        .iter()
        .map(|(name, label, condition)| {
            let run = FieldRun {
                id: format!("example/{label}"),
                set: "example".into(),
                road: plan.training.roads[0],
                speed,
                ramp: None,
                noise: Noise {
                    rms: plan.sensors.noise_rms,
                    seed: 1,
                },
                road_seed: 1,
                condition: *condition,
                car: CarDraw::default(),
            };
            let series = fmu.simulate(&run.spec(plan, nominal), &run.id)?;
            let channels = plan.sensors.measured(&series, Some(&run.noise))?;
            let curves: Vec<Curve> = plan.features.curves(&channels, plan.sensors.sample_rate)?;
            Ok(Example {
                name: name.to_string(),
                label: format!("{label}, {} at {speed} m/s", run.road.name()),
                condition: *condition,
                frequency: curves[0].frequency.clone(),
                magnitude: curves.into_iter().map(|c| c.magnitude).collect(),
            })
        })
        .collect()
}

impl FieldRunOutput {
    /// The baseline study's drives: the model's inputs, then the car, what
    /// the drive is for and its condition.
    pub fn write_drives(&self, path: &Path) -> Result<()> {
        let (drives, samples) = &self.baseline;
        crate::atomic::write_atomically(path, |file| {
            let mut w = csv::Writer::from_writer(file);
            let mut header = self.model.input_names.clone();
            header.extend(
                [
                    "car",
                    "calibration",
                    "role",
                    "class",
                    "reduction",
                    "road",
                    "speed",
                    "speed_low",
                    "speed_high",
                    "noise",
                    "payload",
                ]
                .map(String::from),
            );
            w.write_record(&header)?;
            for (d, sample) in drives.iter().zip(samples) {
                let mut record: Vec<String> = inputs(&sample.features, sample.speed)
                    .iter()
                    .map(|v| v.to_string())
                    .collect();
                let drive = d.run.drive();
                record.extend([
                    d.car.to_string(),
                    (d.calibration as u8).to_string(),
                    format!("{:?}", d.role).to_lowercase(),
                    d.run.condition.class().to_string(),
                    d.run.condition.reduction.to_string(),
                    d.run.road.name(),
                    drive.mean.to_string(),
                    drive.low.to_string(),
                    drive.high.to_string(),
                    d.run.noise.rms.to_string(),
                    d.run.car.payload.to_string(),
                ]);
                w.write_record(&record)?;
            }
            w.flush()?;
            Ok(())
        })
    }

    /// The feature table: the model's inputs (features, then `ln_speed`),
    /// the true `class` and `reduction`, where the run comes from (`set`,
    /// `road`, `speed`, `noise`, `run`), and for a held-out run the model's
    /// `predicted` class and `unknown` (empty for a training run), so that
    /// another learner can be trained and tested on the same runs.
    pub fn write_features(&self, path: &Path) -> Result<()> {
        let (training_runs, training) = &self.training;
        crate::atomic::write_atomically(path, |file| {
            let mut w = csv::Writer::from_writer(file);
            let mut header = self.model.input_names.clone();
            header.extend(
                [
                    "class",
                    "reduction",
                    "set",
                    "road",
                    "speed",
                    "noise",
                    "run",
                    "predicted",
                    "unknown",
                    "payload",
                ]
                .map(String::from),
            );
            for part in ["tyre", "spring", "damper"] {
                header.extend((1..=4).map(|i| format!("{part}{i}")));
            }
            w.write_record(&header)?;
            let judged = self.judged.iter().map(Some);
            let rows = training_runs
                .iter()
                .zip(training)
                .zip(std::iter::repeat(None))
                .chain(
                    self.judged
                        .iter()
                        .map(|j| &j.run)
                        .zip(&self.held_out)
                        .zip(judged),
                );
            for ((run, sample), judged) in rows {
                let mut record: Vec<String> = inputs(&sample.features, sample.speed)
                    .iter()
                    .map(|v| v.to_string())
                    .collect();
                record.push(run.condition.class().to_string());
                record.push(run.condition.reduction.to_string());
                record.push(run.set.clone());
                record.push(run.road.name());
                record.push(run.speed.to_string());
                record.push(run.noise.rms.to_string());
                record.push(run.id.clone());
                match judged {
                    Some(j) => {
                        record.push(j.predicted.class().to_string());
                        record.push((j.unknown as u8).to_string());
                    }
                    None => record.extend([String::new(), String::new()]),
                }
                let car = &run.car;
                record.push(car.payload.to_string());
                for part in [car.tyre, car.spring, car.damper] {
                    record.extend(part.iter().map(|v| v.to_string()));
                }
                w.write_record(&record)?;
            }
            w.flush()?;
            Ok(())
        })
    }
}
