//! The field study's test of the sensor check: held-out recordings of the
//! target region, each once as recorded and once with a sensor fault of
//! each kind injected into one channel (the channel turning with the run),
//! then diagnosed whole. A fault must be named on its channel, and the
//! suspension must never be judged confidently wrong from a faulty channel
//! (a car's own fault may still be named right).

use anyhow::Result;
use serde::{Deserialize, Serialize};

use crate::field::model::{Condition, DriveSpeed, FieldModel, FieldVerdict};
use crate::kernel::signal::noise::add_noise;
use crate::kernel::signal::sensor_check::{Kind, SensorFault};
use crate::kernel::signal::series::TimeSeries;

/// One way a channel goes wrong, as injected.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Injection {
    /// 2 % of the samples lost, in runs of half a second.
    Missing,
    /// Zero throughout.
    Zero,
    /// Sensor noise alone (0.02 m/s2).
    Noise,
    /// The value at 40 % of the recording held to its end.
    Stuck,
    /// Clipped at 30 % of its largest magnitude.
    Clipped,
    /// Gain twice, and half, the true one.
    Doubled,
    Halved,
}

impl Injection {
    pub const ALL: [Injection; 7] = [
        Injection::Missing,
        Injection::Zero,
        Injection::Noise,
        Injection::Stuck,
        Injection::Clipped,
        Injection::Doubled,
        Injection::Halved,
    ];

    /// The kind the check must name.
    pub fn kind(self) -> Kind {
        match self {
            Injection::Missing => Kind::Missing,
            Injection::Zero | Injection::Noise => Kind::Dead,
            Injection::Stuck => Kind::Stuck,
            Injection::Clipped => Kind::Saturated,
            Injection::Doubled | Injection::Halved => Kind::Gain,
        }
    }

    /// `x` with this fault, noise drawn from `seed`.
    pub fn apply(self, x: &mut [f64], seed: u64) {
        let n = x.len();
        match self {
            Injection::Missing => {
                for start in (n / 10..n).step_by(n / 4).take(4) {
                    let end = (start + n / 200).min(n);
                    x[start..end].fill(f64::NAN);
                }
            }
            Injection::Zero => x.fill(0.0),
            Injection::Noise => x.copy_from_slice(&add_noise(&vec![0.0; n], 0.02, seed)),
            Injection::Stuck => {
                let at = 2 * n / 5;
                let v = x[at];
                x[at..].fill(v);
            }
            Injection::Clipped => {
                let top = 0.3 * x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                x.iter_mut().for_each(|v| *v = v.clamp(-top, top));
            }
            Injection::Doubled => x.iter_mut().for_each(|v| *v *= 2.0),
            Injection::Halved => x.iter_mut().for_each(|v| *v *= 0.5),
        }
    }
}

/// What the check made of one kind of injection.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InjectionResult {
    pub injection: Injection,
    pub runs: usize,
    /// Named as a sensor fault of the right kind on the right channel.
    pub named: usize,
    /// Reported as a sensor fault at all.
    pub reported: usize,
    /// Judged a suspension fault the car does not have, and not flagged
    /// unknown: read from the faulty channel and trusted.
    pub misread: usize,
    /// For a gain, the suspension judged as if the sensor check had let
    /// the channel through: how much the verdict rests on the check.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unchecked: Option<Unchecked>,
}

/// A gain's recordings judged past the sensor check: how many were called
/// a fault the car does not have, and how many of those were trusted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Unchecked {
    pub wrong: usize,
    pub misread: usize,
}

/// A recording of the study and what its car has.
pub struct Recording {
    pub series: TimeSeries,
    pub speed: DriveSpeed,
    pub truth: Condition,
}

/// The sensor check on recordings as recorded and with faults injected.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorStudy {
    /// Sound recordings, and what the check wrongly found in them.
    pub sound_runs: usize,
    pub sound_flagged: Vec<SensorFault>,
    pub injections: Vec<InjectionResult>,
}

impl SensorStudy {
    /// Over `recordings`, the injection turning through the model's
    /// channels with the run.
    pub fn of(model: &FieldModel, recordings: &[Recording]) -> Result<Self> {
        let channels = model.sensors.channels();
        let mut sound_flagged = Vec::new();
        let mut injections: Vec<InjectionResult> = Injection::ALL
            .iter()
            .map(|&injection| InjectionResult {
                injection,
                runs: 0,
                named: 0,
                reported: 0,
                misread: 0,
                unchecked: (injection.kind() == Kind::Gain).then(Unchecked::default),
            })
            .collect();
        for (r, recording) in recordings.iter().enumerate() {
            if let Some(f) = model
                .diagnose(&recording.series, recording.speed, None)?
                .sensor_fault
            {
                sound_flagged.push(f);
            }
            for (k, result) in injections.iter_mut().enumerate() {
                let channel = &channels[(r + k) % channels.len()];
                result.add(model, recording, channel, r as u64)?;
            }
        }
        Ok(SensorStudy {
            sound_runs: recordings.len(),
            sound_flagged,
            injections,
        })
    }

    /// Share of injected faults named right, over all kinds.
    pub fn named_share(&self) -> f64 {
        let (named, runs) = self
            .injections
            .iter()
            .fold((0, 0), |(n, r), i| (n + i.named, r + i.runs));
        named as f64 / runs.max(1) as f64
    }

    pub fn misread(&self) -> usize {
        self.injections.iter().map(|i| i.misread).sum()
    }
}

impl InjectionResult {
    /// `recording` with this injection into `channel`, noise drawn from
    /// `seed`, diagnosed and counted.
    fn add(
        &mut self,
        model: &FieldModel,
        recording: &Recording,
        channel: &str,
        seed: u64,
    ) -> Result<()> {
        let mut faulty = recording.series.clone();
        let (_, x) = faulty
            .channels
            .iter_mut()
            .find(|(n, _)| n == channel)
            .expect("the model's channel was simulated");
        self.injection.apply(x, seed);
        let (v, curves) = model.diagnose_traced(&faulty, recording.speed, None)?;
        self.runs += 1;
        if let Some(f) = &v.sensor_fault {
            self.reported += 1;
            if f.channel == channel && f.kind == self.injection.kind() {
                self.named += 1;
            }
        }
        let wrong =
            |v: &FieldVerdict| !v.healthy && v.condition().class() != recording.truth.class();
        self.misread += usize::from(wrong(&v) && v.sensor_fault.is_none() && !v.unknown);
        if let Some(unchecked) = &mut self.unchecked {
            // The same curves, judged as if the check had passed them.
            let v = model.judge(&model.features.of_curves(&curves)?, recording.speed)?;
            unchecked.wrong += usize::from(wrong(&v));
            unchecked.misread += usize::from(wrong(&v) && !v.unknown);
        }
        Ok(())
    }
}
