//! What a field study runs: its roads, run sets, the trained speeds and
//! the target region, read from TOML.

use std::path::Path;

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};

use crate::field::design::DesignPart;
use crate::field::model::baseline::BaselineParams;
use crate::field::model::{Component, Condition, FeatureParams, Sensors, TrainParams};
use crate::field::population::Population;
use crate::kernel::config::{Sweep, read_toml};
use crate::kernel::sim::cosim::MAX_STOP_TIME;
use crate::paper::plan::Road;

/// A road of the field study.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FieldRoad {
    /// A random road of ISO 8608 class 1-8 (A-H), a fresh seed each run.
    Iso(u8),
    /// One of the paper's roads.
    Paper(Road),
}

/// Its name in reports: `class C`, or the paper road's label.
impl std::fmt::Display for FieldRoad {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match *self {
            FieldRoad::Iso(class) => write!(f, "class {}", iso_letter(class)),
            FieldRoad::Paper(road) => f.write_str(road.label()),
        }
    }
}

impl FieldRoad {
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
    pub(super) fn start_values(self, road_seed: i32, seconds: f64) -> Vec<(String, f64)> {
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

pub(super) fn iso_letter(class: u8) -> char {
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
    /// Which of the population's designs its cars are built to.
    #[serde(default, skip_serializing_if = "DesignPart::is_trained")]
    pub designs: DesignPart,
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
            designs: DesignPart::Trained,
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
    /// What the study must reach.
    pub goals: Goals,
}

/// Where the field targets are measured: held-out runs of these road
/// classes, speeds and noise levels, on the trained designs and, apart,
/// on the designs held out of training.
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
        let trained = [FieldRoad::Iso(1), FieldRoad::Iso(3)];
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
            evaluation: evaluation_sets(&trained),
            target: TargetRegion {
                classes: vec![1, 2, 3],
                speed_min: 8.0,
                speed_max: 25.0,
                noise_max: 0.02,
            },
            baseline: BaselinePlan::default(),
            feedback: Some(feedback_sets(&trained)),
            goals: Goals::default(),
        }
    }
}

/// The default plan's held-out sets: each a way in which a drive may
/// differ from the trained ones.
fn evaluation_sets(trained: &[FieldRoad]) -> Vec<RunSet> {
    use FieldRoad::{Iso, Paper};
    vec![
        RunSet::new(
            "road seeds",
            "the trained classes, speeds and noise levels on road seeds not trained on",
            trained,
            &[8.5, 14.5, 21.0],
            &[0.005, 0.02],
        ),
        RunSet::new(
            "speeds between",
            "speeds between the trained ones",
            trained,
            &[7.7, 9.2, 11.0, 13.2, 16.0, 19.2, 23.0],
            &[0.005, 0.02],
        ),
        RunSet::new(
            "speeds beyond",
            "speeds below and above the trained 5-30 m/s",
            trained,
            &[3.0, 35.0],
            &[0.005, 0.02],
        ),
        RunSet {
            ramps: vec![[8.0, 25.0], [25.0, 8.0], [10.0, 20.0], [20.0, 10.0]],
            ..RunSet::new(
                "speed changing",
                "speeding up and slowing down evenly over the run, on the trained classes",
                trained,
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
            trained,
            &[15.0],
            &[0.01, 0.035, 0.1],
        ),
        held_out_designs(),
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
    ]
}

/// The default plan's set of the designs held out of training, on the
/// target region's classes at steady and changing speeds.
fn held_out_designs() -> RunSet {
    use FieldRoad::Iso;
    RunSet {
        ramps: vec![[8.0, 25.0], [25.0, 8.0]],
        designs: DesignPart::HeldOut,
        ..RunSet::new(
            "designs held out",
            "the stiffest bars on the most digressive dampers, never trained on: classes A-C, \
             steady and changing speeds",
            &[Iso(1), Iso(2), Iso(3)],
            &[12.0, 20.0],
            &[0.005, 0.02],
        )
    }
}

/// The default plan's feedback: a speed above the trained ones.
fn feedback_sets(trained: &[FieldRoad]) -> FeedbackPlan {
    FeedbackPlan {
        learn: RunSet::new(
            "35 m/s fed back",
            "the trained classes at 35 m/s, above the trained speeds",
            trained,
            &[35.0],
            &[0.005, 0.02],
        ),
        test: RunSet::new(
            "35 m/s after feedback",
            "the trained classes at 35 m/s on other seeds",
            trained,
            &[35.0],
            &[0.005, 0.02],
        ),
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
        if !self.training.designs.is_trained() {
            bail!("the training set cannot drive the designs held out of training");
        }
        for set in &self.evaluation {
            if !set.designs.is_trained() && self.population_of(set).designs.held_out.is_none() {
                bail!(
                    "run set '{}' drives held-out designs, but its population holds none out",
                    set.name
                );
            }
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
        self.goals.check()?;
        if let Some(f) = &self.feedback {
            f.learn.check()?;
            f.test.check()?;
        }
        Ok(())
    }

    /// Every condition a set runs, healthy ones first, all the dampers
    /// worn last.
    pub(crate) fn conditions(&self) -> Vec<Condition> {
        let mut all = vec![Condition::HEALTHY; self.healthy_runs];
        for corner in 1..=4 {
            for component in Component::ALL {
                for r in self.reductions.values() {
                    all.push(Condition::fault(corner, component, r));
                }
            }
        }
        all.extend(
            self.reductions
                .values()
                .into_iter()
                .map(Condition::all_dampers),
        );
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
}

/// What the study must reach: data of the plan (its `[goals]` table), each
/// a bound on a figure it measures. Shares are percent of the runs counted.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Goals {
    /// Faults of at least 30 % in the target region whose corner and
    /// component are named right, at least, %.
    pub min_located_30: f64,
    /// Healthy cars of the target region called faulty, at most, %.
    pub max_false_alarms: f64,
    /// Healthy cars of the target region flagged unknown, at most, %.
    pub max_healthy_unknown: f64,
    /// Expected calibration error of the confidence, at most.
    pub max_calibration_error: f64,
    /// Verdicts of confidence 0.9 or more that are right, at least, %.
    pub min_right_at_090: f64,
    /// Mean absolute error of the severity, faults of at least 30 %, at
    /// most, percentage points.
    pub max_severity_error_30: f64,
    /// On the designs held out of training: faults of at least 30 % named
    /// right, at least, %, and the severity error, at most, points; the
    /// other targets are those above.
    pub held_out_min_located_30: f64,
    pub held_out_max_severity_error_30: f64,
    /// Faults of at least 50 % anywhere called healthy and not unknown, at
    /// most.
    pub max_missed_50: usize,
    /// Cars anywhere with all four dampers worn alike called one corner's
    /// fault and not unknown, at most.
    pub max_all_dampers_one_corner: usize,
    /// Injected sensor faults of the kind found least often that are
    /// reported as sensor faults, at least, %.
    pub min_sensor_faults_reported: f64,
    /// Sound recordings the sensor check calls faulty, at most.
    pub max_sound_flagged: usize,
    /// Faulty sensors read as a confident suspension fault, at most.
    pub max_sensor_faults_misread: usize,
    /// Cars whose baseline is learned from their first healthy drives, at
    /// least, %: a drive the sensor check or the speeds refuse is not
    /// learned from.
    pub min_baseline_learned: f64,
    /// `[reduction, detected]`: faults of this reduction, %, a car's own
    /// baseline must detect, at least, %.
    pub baseline_detected: Vec<[f64; 2]>,
    /// False alarms of the fleet model and a car's baseline together, at
    /// most, %.
    pub max_baseline_false_alarms: f64,
}

impl Default for Goals {
    fn default() -> Self {
        Goals {
            min_located_30: 95.0,
            max_false_alarms: 2.0,
            max_healthy_unknown: 10.0,
            max_calibration_error: 0.05,
            min_right_at_090: 90.0,
            max_severity_error_30: 8.0,
            held_out_min_located_30: 90.0,
            held_out_max_severity_error_30: 10.0,
            max_missed_50: 0,
            max_all_dampers_one_corner: 0,
            min_sensor_faults_reported: 95.0,
            max_sound_flagged: 0,
            max_sensor_faults_misread: 0,
            min_baseline_learned: 95.0,
            baseline_detected: vec![[20.0, 80.0], [10.0, 50.0]],
            max_baseline_false_alarms: 2.0,
        }
    }
}

impl Goals {
    pub fn check(&self) -> Result<()> {
        let percents = [
            ("min_located_30", self.min_located_30),
            ("held_out_min_located_30", self.held_out_min_located_30),
            ("max_false_alarms", self.max_false_alarms),
            ("max_healthy_unknown", self.max_healthy_unknown),
            ("min_right_at_090", self.min_right_at_090),
            (
                "min_sensor_faults_reported",
                self.min_sensor_faults_reported,
            ),
            ("max_baseline_false_alarms", self.max_baseline_false_alarms),
            ("min_baseline_learned", self.min_baseline_learned),
        ];
        let detected = self.baseline_detected.iter().flat_map(|[r, d]| {
            [
                ("baseline_detected reduction", *r),
                ("baseline_detected share", *d),
            ]
        });
        for (name, v) in percents.into_iter().chain(detected) {
            if !(0.0..=100.0).contains(&v) {
                bail!("goals.{name} = {v} must be a percentage 0-100");
            }
        }
        for (name, v) in [
            ("max_calibration_error", self.max_calibration_error),
            ("max_severity_error_30", self.max_severity_error_30),
            (
                "held_out_max_severity_error_30",
                self.held_out_max_severity_error_30,
            ),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                bail!("goals.{name} = {v} must be >= 0");
            }
        }
        Ok(())
    }
}

/// How many cars, drives and faults the baseline study runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BaselinePlan {
    /// How the fleet baseline is fitted, and how many drives a car's
    /// baseline learns from.
    pub fit: BaselineParams,
    /// Cars whose healthy drives set how far a drive strays from its car's
    /// baseline, and the threshold of a change.
    pub calibration_cars: usize,
    /// Healthy drives of each calibration car after its baseline ones.
    pub calibration_tests: usize,
    /// Cars judged, each with a corner and component of its own that fails.
    pub cars: usize,
    /// Cars of the designs held out of training, judged as the others,
    /// their baseline drives on the target region's classes but its last
    /// and their later drives on that last class: a rougher road than any
    /// their baseline saw.
    pub held_out_cars: usize,
    /// Healthy drives of each judged car after its baseline ones.
    pub healthy_tests: usize,
    /// The reductions each judged car's fault is driven at, percent.
    pub reductions: Vec<f64>,
    /// The share of a drive that is a ramp between two speeds.
    pub ramp_share: f64,
}

impl Default for BaselinePlan {
    fn default() -> Self {
        BaselinePlan {
            fit: BaselineParams::default(),
            calibration_cars: 100,
            calibration_tests: 3,
            cars: 100,
            held_out_cars: 100,
            healthy_tests: 4,
            reductions: vec![10.0, 20.0],
            ramp_share: 0.25,
        }
    }
}

impl BaselinePlan {
    pub fn check(&self) -> Result<()> {
        self.fit.check()?;
        if self.calibration_cars < 2 || self.calibration_tests == 0 {
            bail!("baseline: calibration_cars >= 2 and calibration_tests >= 1 are needed");
        }
        if self.cars == 0 || self.healthy_tests == 0 {
            bail!("baseline: cars and healthy_tests must be at least 1");
        }
        if let Some(r) = self
            .reductions
            .iter()
            .find(|r| !(r.is_finite() && **r > 0.0 && **r <= 100.0))
        {
            bail!("baseline.reductions: {r} % must be in (0, 100]");
        }
        if !(0.0..=1.0).contains(&self.ramp_share) {
            bail!(
                "baseline.ramp_share = {} must be in [0, 1]",
                self.ramp_share
            );
        }
        Ok(())
    }
}

/// The runs fed back and the runs that judge the result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeedbackPlan {
    /// Runs of a condition not trained on; those called unknown are fed
    /// back, labelled with their true condition.
    pub learn: RunSet,
    /// Held-out runs of the same condition.
    pub test: RunSet,
}
