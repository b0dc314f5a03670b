//! What the paper's run simulates, as data: the paper's sweep is the
//! default, so no file is needed; a TOML file may change any part of it.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Result, bail};
use serde::{Deserialize, Serialize};

use crate::exposure::plan::ExposurePlan;
use crate::exposure::study::FaultRuns;
use crate::kernel::config::{Sweep, read_toml, run_id};
use crate::kernel::signal::features::FeatureParams;
use crate::kernel::signal::noise::{Noise, add_noise, seeds};
use crate::kernel::signal::series::{Measurement, TimeSeries};
use crate::kernel::sim::cosim::{DROPPED, MAX_STOP_TIME, RunSpec};
use crate::paper::labels::LabelTable;

/// The roads of the paper (Section 5.5, Fig. 5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum Road {
    /// The usual road: the FMU's 5 mm sine.
    Usual,
    /// A 15 mm sine.
    HighSine,
    /// A +1 cm step on the usual road.
    StepUp,
    /// A -1 cm step on the usual road.
    StepDown,
}

impl Road {
    pub const ALL: [Road; 4] = [Road::Usual, Road::HighSine, Road::StepUp, Road::StepDown];

    pub fn label(self) -> &'static str {
        match self {
            Road::Usual => "5-mm sinusoidal",
            Road::HighSine => "15-mm sinusoidal",
            Road::StepUp => "1-cm step-up",
            Road::StepDown => "1-cm step-down",
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Road::Usual => "usual",
            Road::HighSine => "high_sine",
            Road::StepUp => "step_up",
            Road::StepDown => "step_down",
        }
    }

    /// FMU start values that make this road; `step_time` is inside the
    /// analysis window.
    pub fn start_values(self, step_time: f64) -> Vec<(String, f64)> {
        let v = |pairs: &[(&str, f64)]| pairs.iter().map(|(n, x)| (n.to_string(), *x)).collect();
        match self {
            Road::Usual => Vec::new(),
            Road::HighSine => v(&[("road_amplitude", 0.015)]),
            Road::StepUp => v(&[("step_height", 0.01), ("step_time", step_time)]),
            Road::StepDown => v(&[("step_height", -0.01), ("step_time", step_time)]),
        }
    }
}

/// One simulated run of the car.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// Names the run in datasets and recordings, e.g. `usual/r030`.
    pub id: String,
    /// Fault reduction, percent.
    pub reduction: f64,
    pub road: Road,
    /// Seed of this run's noise.
    pub noise_seed: u64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// The measured channel (the paper: the front-left corner acceleration).
    pub channel: String,
    pub stop_time: f64,
    /// Communication step = sampling interval, s.
    pub step: f64,
    pub fault_corner: i32,
    pub fault_time: f64,
    /// Samples analysed from `fault_time` on.
    pub analysis_samples: usize,
    /// Of those, the first ones left out of the features (the fault's
    /// transient; 1 s by default).
    pub settle_samples: usize,
    pub reductions: Sweep,
    /// When the test sets' road steps happen (inside the analysis window).
    pub step_time: f64,
    /// Reductions of the unusual-road test sets (Table 4).
    pub test_reductions: Vec<f64>,
    /// Reductions at which the unusual roads are fed back into training
    /// with their true labels (the paper's future work): others than the
    /// test sets', so that Table 4 after feedback tests on runs not fed
    /// back. Empty: no feedback.
    pub feedback_reductions: Vec<f64>,
    /// Start values for every run (any FMU variable).
    pub start_values: BTreeMap<String, f64>,
    /// Channels recorded beside the measured one, for the recording.
    pub record: Vec<String>,
    pub noise: Noise,
    pub features: FeatureParams,
    /// The driver's exposure to vibration by road and fault severity.
    pub exposure: ExposurePlan,
}

impl Default for Scenario {
    /// The paper's Section 5: corner 1, fault at 20 s, 10-100 % in 2 % steps,
    /// 100 Hz, the 2000 samples after the fault.
    fn default() -> Self {
        Scenario {
            channel: "acc_corner1".into(),
            stop_time: 40.0,
            step: 0.01,
            fault_corner: 1,
            fault_time: 20.0,
            analysis_samples: 2000,
            settle_samples: 100,
            reductions: Sweep {
                from: 10.0,
                to: 100.0,
                step: 2.0,
            },
            step_time: 30.0,
            test_reductions: vec![30.0, 100.0],
            // Every class, and each class edge near a test set's reduction
            // (28 % beside 30 %, 98 % beside 100 %): without those, the
            // 15 mm sine at 30 % and at 100 % stay misclassified.
            feedback_reductions: vec![
                10.0, 20.0, 24.0, 28.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 94.0, 98.0,
            ],
            start_values: BTreeMap::new(),
            record: ["road1", "road2", "road3", "road4", "acc_body", "acc_wheel1"]
                .map(String::from)
                .to_vec(),
            noise: Noise {
                rms: 0.01,
                seed: 2024,
            },
            features: FeatureParams::default(),
            exposure: ExposurePlan::default(),
        }
    }
}

/// Added to the noise seed for the test sets, so that their noise is unseen
/// in training.
const TEST_SEED_OFFSET: u64 = 1_000_003;
/// Likewise for the runs fed back.
const FEEDBACK_SEED_OFFSET: u64 = 2_000_003;

impl Scenario {
    /// Reads and checks a scenario file; an error names the file and the
    /// field.
    pub fn read(path: &Path) -> Result<Self> {
        read_toml(path, "scenario", Scenario::check)
    }

    /// Every number within its meaningful range, and the parts consistent.
    pub fn check(&self) -> Result<()> {
        if !(self.step.is_finite() && self.step > 0.0 && self.step <= 1.0) {
            bail!("step = {} s must be in (0, 1]", self.step);
        }
        if !(self.stop_time.is_finite() && self.stop_time > 0.0 && self.stop_time <= MAX_STOP_TIME)
        {
            bail!(
                "stop_time = {} s must be in (0, {MAX_STOP_TIME}]",
                self.stop_time
            );
        }
        if !(1..=4).contains(&self.fault_corner) {
            bail!("fault_corner = {} must be 1-4", self.fault_corner);
        }
        if !(self.step_time.is_finite() && self.step_time >= 0.0) {
            bail!("step_time = {} s must be finite and >= 0", self.step_time);
        }
        self.reductions.check("reductions")?;
        self.exposure.reductions.check("exposure.reductions")?;
        for (name, list) in [
            ("test_reductions", &self.test_reductions),
            ("feedback_reductions", &self.feedback_reductions),
        ] {
            if let Some(r) = list.iter().find(|r| !(0.0..=100.0).contains(*r)) {
                bail!("{name}: {r} is not a percentage 0-100");
            }
        }
        if let Some(r) = self
            .feedback_reductions
            .iter()
            .find(|r| self.test_reductions.contains(r))
        {
            bail!(
                "feedback_reductions: {r} is also a test reduction; the test sets after feedback must be runs not fed back"
            );
        }
        let table = LabelTable::default();
        if let Some(r) = self
            .feedback_reductions
            .iter()
            .find(|&&r| table.label(r).is_none())
        {
            bail!("feedback_reductions: {r} % is in a gap of Table 2, so it has no true class");
        }
        if let Some((name, v)) = self.start_values.iter().find(|(_, v)| !v.is_finite()) {
            bail!("start_values: {name} = {v} is not a finite number");
        }
        self.noise.check()?;
        self.features.check()?;
        let m = self.measurement();
        m.check()?;
        if m.stop_time() > self.stop_time + 1e-9 {
            bail!(
                "the analysis window ends at {} s, after stop_time = {} s",
                m.stop_time(),
                self.stop_time
            );
        }
        Ok(())
    }

    /// A run of `road` at `reduction` % with the noise of `noise_seed`.
    pub fn run(road: Road, reduction: f64, noise_seed: u64) -> Run {
        Run {
            id: run_id(road.name(), reduction),
            reduction,
            road,
            noise_seed,
        }
    }

    /// The training sweep on the usual road.
    pub fn training_runs(&self) -> Vec<Run> {
        self.reductions
            .values()
            .into_iter()
            .zip(seeds(self.noise.seed))
            .map(|(r, seed)| Self::run(Road::Usual, r, seed))
            .collect()
    }

    /// The eight sets of Table 4: each road at each test reduction, with
    /// noise seeds never used in training.
    pub fn test_runs(&self) -> Vec<Run> {
        self.runs_of(&Road::ALL, &self.test_reductions, TEST_SEED_OFFSET)
    }

    /// The unusual roads at the feedback reductions, with noise seeds used
    /// nowhere else.
    pub fn feedback_runs(&self) -> Vec<Run> {
        self.runs_of(
            &Road::ALL[1..],
            &self.feedback_reductions,
            FEEDBACK_SEED_OFFSET,
        )
    }

    /// Each of `roads` at each of `reductions`, their noise seeds drawn from
    /// the scenario's seed plus `seed_offset`.
    fn runs_of(&self, roads: &[Road], reductions: &[f64], seed_offset: u64) -> Vec<Run> {
        let sets = roads
            .iter()
            .flat_map(|&road| reductions.iter().map(move |&r| (road, r)));
        sets.zip(seeds(self.noise.seed.wrapping_add(seed_offset)))
            .map(|((road, r), seed)| Self::run(road, r, seed))
            .collect()
    }

    /// What the FMU is asked to do for `run`.
    pub fn spec(&self, run: &Run) -> RunSpec {
        self.run_spec(
            run.reduction,
            run.road.start_values(self.step_time),
            std::iter::once(self.channel.clone())
                .chain(self.record.iter().filter(|c| **c != self.channel).cloned())
                .collect(),
        )
    }

    /// A run of this scenario's car and fault at `reduction` percent, on the
    /// road that `road` start values make, recording `channels`.
    pub fn run_spec(
        &self,
        reduction: f64,
        road: impl IntoIterator<Item = (String, f64)>,
        channels: Vec<String>,
    ) -> RunSpec {
        let dropped = (DROPPED.0.to_string(), DROPPED.1);
        let mut start_values: Vec<(String, f64)> = std::iter::once(dropped)
            .chain(self.start_values.iter().map(|(k, v)| (k.clone(), *v)))
            .collect();
        start_values.extend([
            ("fault_corner".to_string(), self.fault_corner as f64),
            ("fault_reduction".to_string(), reduction / 100.0),
            ("fault_time".to_string(), self.fault_time),
        ]);
        start_values.extend(road);
        RunSpec {
            start_values,
            inputs: Vec::new(),
            stop_time: self.stop_time,
            step: self.step,
            channels,
        }
    }

    pub fn measurement(&self) -> Measurement {
        Measurement {
            channel: self.channel.clone(),
            sample_rate: 1.0 / self.step,
            fault_time: self.fault_time,
            analysis_samples: self.analysis_samples,
            settle_samples: self.settle_samples,
            noise_rms: self.noise.rms,
        }
    }

    /// The analysed samples of `series` with this run's noise added.
    pub fn measure(&self, series: &TimeSeries, noise_seed: u64) -> Result<Vec<f64>> {
        let clean = self.measurement().analysed(series)?;
        Ok(add_noise(&clean, self.noise.rms, noise_seed))
    }
}

impl FaultRuns for Scenario {
    fn run_spec(&self, reduction: f64, road: Vec<(String, f64)>, channels: Vec<String>) -> RunSpec {
        Scenario::run_spec(self, reduction, road, channels)
    }

    fn measurement(&self) -> Measurement {
        Scenario::measurement(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_papers_and_a_file_changes_only_what_it_names() {
        let paper = Scenario::default();
        assert_eq!(paper.training_runs().len(), 46);
        assert_eq!(paper.training_runs()[0].reduction, 10.0);
        assert_eq!(paper.training_runs()[45].reduction, 100.0);
        assert_eq!(paper.test_runs().len(), 8);
        let s: Scenario = toml::from_str(
            "channel = \"acc_corner2\"\n[reductions]\nfrom = 20.0\nto = 60.0\nstep = 10.0\n[noise]\nrms = 0.02\nseed = 3\n",
        )
        .unwrap();
        assert_eq!(s.channel, "acc_corner2");
        assert_eq!(s.reductions.values(), vec![20.0, 30.0, 40.0, 50.0, 60.0]);
        assert_eq!(s.fault_time, paper.fault_time);
        assert!(
            toml::from_str::<Scenario>("chanel = \"x\"").is_err(),
            "a typo is an error"
        );
    }

    #[test]
    fn a_run_drops_the_car_onto_the_road_unless_its_scenario_says_otherwise() {
        let start = |s: &Scenario| s.spec(&s.training_runs()[0]).start_value("start_on_road");
        assert_eq!(start(&Scenario::default()), Some(0.0));
        let s: Scenario = toml::from_str("[start_values]\nstart_on_road = 1.0\n").unwrap();
        assert_eq!(start(&s), Some(1.0));
    }

    #[test]
    fn every_run_has_its_own_noise() {
        let s = Scenario::default();
        let mut seeds: Vec<u64> = s
            .training_runs()
            .into_iter()
            .chain(s.test_runs())
            .chain(s.feedback_runs())
            .map(|r| r.noise_seed)
            .collect();
        seeds.sort();
        seeds.dedup();
        assert_eq!(seeds.len(), 46 + 8 + 3 * 12);
    }

    #[test]
    fn nonsense_is_refused_with_its_name() {
        let refused = |toml: &str, words: &str| {
            let s: Scenario = toml::from_str(toml).unwrap();
            let err = s.check().unwrap_err().to_string();
            assert!(err.contains(words), "{toml}: {err}");
        };
        refused(
            "[reductions]\nfrom = 90.0\nto = 10.0\nstep = 2.0",
            "reductions: from = 90",
        );
        refused(
            "[reductions]\nfrom = 10.0\nto = 90.0\nstep = 0.0",
            "step = 0",
        );
        refused(
            "[reductions]\nfrom = 10.0\nto = 90.0\nstep = -2.0",
            "step = -2",
        );
        refused("[noise]\nrms = nan\nseed = 1", "noise.rms = NaN");
        refused("[noise]\nrms = -0.01\nseed = 1", "noise.rms = -0.01");
        refused("stop_time = inf", "stop_time = inf");
        refused("stop_time = 1e9", "stop_time = 1000000000");
        refused("stop_time = 30.0", "after stop_time = 30");
        refused("step = -0.01", "step = -0.01");
        refused("fault_corner = 5", "fault_corner = 5");
        refused("feedback_reductions = [101.0]", "feedback_reductions: 101");
        refused(
            "feedback_reductions = [30.0]",
            "30 is also a test reduction",
        );
        refused(
            "feedback_reductions = [34.0]",
            "34 % is in a gap of Table 2",
        );
        assert!(Scenario::default().check().is_ok());
        assert!(
            toml::from_str::<Scenario>("[features]\nsample_rate = 37.0").is_err(),
            "the rate is the step's, not the features'"
        );
    }

    #[test]
    fn a_scenario_file_may_change_the_study() {
        let s: Scenario = toml::from_str(
            r#"
            [exposure]
            channel = "acc_corner1"
            [exposure.health]
            daily_hours = 8.0
            weighting = "wd"
            [[exposure.roads]]
            name = "sine_a"
            label = "5-mm sine with class A roughness"
            start_values = { road_class = 1, road_seed = 3 }
            "#,
        )
        .unwrap();
        let e = &s.exposure;
        assert_eq!(e.channel, "acc_corner1");
        assert_eq!(e.health.daily_hours, 8.0);
        assert_eq!(e.health.weighting, crate::exposure::iso2631::Weighting::Wd);
        assert_eq!(e.health.running_tau, 1.0, "unnamed fields keep defaults");
        assert_eq!(e.roads.len(), 1);
        assert_eq!(e.roads[0].start_values["road_class"], 1.0);
        assert_eq!(e.reductions, ExposurePlan::default().reductions);
        assert!(toml::from_str::<Scenario>("[exposure]\nchanel = \"x\"").is_err());
    }
}
