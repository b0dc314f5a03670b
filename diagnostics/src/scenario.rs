//! What to simulate, as data: the paper's sweep is the default, so no file is
//! needed; a TOML file may change any part of it.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use crate::cosim::RunSpec;
use crate::exposure::ExposureStudy;
use crate::features::FeatureParams;
use crate::series::{Measurement, TimeSeries};

/// Fault reductions in percent: `from`, `from + step`, ... up to `to`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    pub from: f64,
    pub to: f64,
    pub step: f64,
}

impl Sweep {
    pub fn values(&self) -> Vec<f64> {
        let n = ((self.to - self.from) / self.step + 1e-9).floor() as usize;
        (0..=n).map(|i| self.from + i as f64 * self.step).collect()
    }
}

/// Simulated accelerometer noise, added by the diagnostics (not the FMU) so
/// that every window differs as real measurements do.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Noise {
    /// White Gaussian noise, r.m.s. in the channel's unit. The default,
    /// 0.01 m/s2, is the noise floor of an ordinary MEMS accelerometer
    /// (about 100-300 ug/sqrt(Hz)) over the 50 Hz band of 100 Hz sampling.
    pub rms: f64,
    pub seed: u64,
}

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
    fn start_values(self, step_time: f64) -> Vec<(String, f64)> {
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
    /// Start values for every run (any FMU variable).
    pub start_values: BTreeMap<String, f64>,
    /// Channels recorded beside the measured one, for the recording.
    pub record: Vec<String>,
    pub noise: Noise,
    pub features: FeatureParams,
    /// The driver's exposure to vibration by road and fault severity.
    pub exposure: ExposureStudy,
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
            start_values: BTreeMap::new(),
            record: ["road1", "road2", "road3", "road4", "acc_body", "acc_wheel1"]
                .map(String::from)
                .to_vec(),
            noise: Noise {
                rms: 0.01,
                seed: 2024,
            },
            features: FeatureParams::default(),
            exposure: ExposureStudy::default(),
        }
    }
}

/// splitmix64: independent, reproducible seeds for each run, whatever the
/// order or thread the runs are computed in.
fn mix(seed: u64, index: u64) -> u64 {
    let mut z = seed.wrapping_add(index.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Added to the noise seed for the test sets, so that their noise is unseen
/// in training.
const TEST_SEED_OFFSET: u64 = 1_000_003;

impl Scenario {
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        toml::from_str(&text).with_context(|| format!("{} is not a valid scenario", path.display()))
    }

    fn run(&self, road: Road, reduction: f64, seed: u64, index: u64) -> Run {
        Run {
            id: format!("{}/r{:03}", road.name(), reduction.round() as i64),
            reduction,
            road,
            noise_seed: mix(seed, index),
        }
    }

    /// The training sweep on the usual road.
    pub fn training_runs(&self) -> Vec<Run> {
        self.reductions
            .values()
            .into_iter()
            .enumerate()
            .map(|(i, r)| self.run(Road::Usual, r, self.noise.seed, i as u64))
            .collect()
    }

    /// The eight sets of Table 4: each road at each test reduction, with
    /// noise seeds never used in training.
    pub fn test_runs(&self) -> Vec<Run> {
        let seed = self.noise.seed.wrapping_add(TEST_SEED_OFFSET);
        let mut runs = Vec::new();
        for road in Road::ALL {
            for &r in &self.test_reductions {
                let index = runs.len() as u64;
                runs.push(self.run(road, r, seed, index));
            }
        }
        runs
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
        let mut start_values: Vec<(String, f64)> = self
            .start_values
            .iter()
            .map(|(k, v)| (k.clone(), *v))
            .collect();
        start_values.extend([
            ("fault_corner".to_string(), self.fault_corner as f64),
            ("fault_reduction".to_string(), reduction / 100.0),
            ("fault_time".to_string(), self.fault_time),
        ]);
        start_values.extend(road);
        RunSpec {
            start_values,
            stop_time: self.stop_time,
            step: self.step,
            channels,
        }
    }

    pub fn measurement(&self) -> Measurement {
        Measurement {
            channel: self.channel.clone(),
            fault_time: self.fault_time,
            analysis_samples: self.analysis_samples,
            settle_samples: self.settle_samples,
        }
    }

    /// The analysed samples of `series` with this run's noise added.
    pub fn measure(&self, series: &TimeSeries, noise_seed: u64) -> Result<Vec<f64>> {
        let clean = self.measurement().analysed(series)?;
        Ok(add_noise(clean, self.noise.rms, noise_seed))
    }
}

/// `signal` plus white Gaussian noise of r.m.s. `rms`, reproducible by seed.
pub fn add_noise(signal: &[f64], rms: f64, seed: u64) -> Vec<f64> {
    if rms == 0.0 {
        return signal.to_vec();
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let normal = Normal::new(0.0, rms).expect("a finite, positive r.m.s.");
    signal.iter().map(|x| x + normal.sample(&mut rng)).collect()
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
    fn noise_is_reproducible_per_seed_and_has_its_rms() {
        let zero = vec![0.0; 20_000];
        let a = add_noise(&zero, 0.01, 5);
        assert_eq!(a, add_noise(&zero, 0.01, 5));
        assert_ne!(a, add_noise(&zero, 0.01, 6));
        let rms = (a.iter().map(|v| v * v).sum::<f64>() / a.len() as f64).sqrt();
        assert!((rms - 0.01).abs() < 3e-4, "{rms}");
        let runs = Scenario::default().training_runs();
        let mut seeds: Vec<u64> = runs.iter().map(|r| r.noise_seed).collect();
        seeds.sort();
        seeds.dedup();
        assert_eq!(seeds.len(), runs.len(), "every run its own noise");
    }
}
