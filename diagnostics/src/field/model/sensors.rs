//! The channels the model reads and the part of a recording it analyses.

use anyhow::{Result, bail};
use serde::{Deserialize, Serialize};

use crate::field::model::CORNERS;
use crate::kernel::signal::noise::Noise;
use crate::kernel::signal::series::TimeSeries;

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

    pub(super) fn with_noise(&self, clean: Vec<Vec<f64>>, noise: Option<&Noise>) -> Vec<Vec<f64>> {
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

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    pub(in crate::field::model) fn noise(n: usize, seed: u64) -> Vec<f64> {
        crate::kernel::signal::noise::add_noise(&vec![0.0; n], 1.0, seed)
    }

    /// Eight channels of `seconds` at `rate` Hz: each wheel random, each
    /// body above it the wheel times `gain[corner]`.
    pub(in crate::field::model) fn recording(
        rate: f64,
        seconds: f64,
        gain: [f64; 4],
    ) -> TimeSeries {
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
}
