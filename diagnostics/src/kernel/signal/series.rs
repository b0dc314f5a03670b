//! Time series on one time base, a `time` column and named channels: as an
//! FMU run gives them, and as a recording is read onto
//! ([`crate::kernel::recording`]).

use std::borrow::Cow;
use std::ops::Range;
use std::path::Path;

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};

/// What a diagnosis model measures: the channel, its sampling and sensor
/// noise, and which part of a run it analyses. A model file carries this,
/// so it needs nothing else to read a new recording.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Measurement {
    pub channel: String,
    /// Samples per second the features were computed at, Hz.
    pub sample_rate: f64,
    /// The analysis window starts here, s.
    pub fault_time: f64,
    pub analysis_samples: usize,
    /// Samples at the start of the analysis window left out of the
    /// features: the fault's own transient is an event, not the state that
    /// is classified.
    pub settle_samples: usize,
    /// R.m.s. of the white sensor noise on the training signals, in the
    /// channel's unit.
    pub noise_rms: f64,
}

impl Measurement {
    pub fn check(&self) -> Result<()> {
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !positive(self.sample_rate) {
            bail!(
                "sample_rate = {} Hz must be finite and > 0",
                self.sample_rate
            );
        }
        if !(self.fault_time.is_finite() && self.fault_time >= 0.0) {
            bail!("fault_time = {} s must be finite and >= 0", self.fault_time);
        }
        if self.settle_samples >= self.analysis_samples {
            bail!(
                "settle_samples = {} must be fewer than analysis_samples = {}",
                self.settle_samples,
                self.analysis_samples
            );
        }
        if !(self.noise_rms.is_finite() && self.noise_rms >= 0.0) {
            bail!("noise_rms = {} must be finite and >= 0", self.noise_rms);
        }
        Ok(())
    }

    /// The sampling interval, s.
    pub fn step(&self) -> f64 {
        1.0 / self.sample_rate
    }

    /// The length of run that holds the whole analysis window, s.
    pub fn stop_time(&self) -> f64 {
        self.fault_time + self.analysis_samples as f64 * self.step()
    }

    /// Where the analysed samples lie in `series` (sampled at this rate):
    /// the analysis window from `fault_time` on, less its first
    /// `settle_samples`.
    pub fn range(&self, series: &TimeSeries) -> Result<Range<usize>> {
        let (name, t, n) = (&self.channel, self.fault_time, self.analysis_samples);
        let values = series.channel(name)?;
        if let Some(&first) = series.time.first()
            && first > t + 1e-9
        {
            bail!("the series starts at t = {first} s, after the analysis window's start at {t} s");
        }
        let start = series.index_at(t)?;
        if values.len() < start + n {
            bail!(
                "'{name}' has {} samples from t = {t} s, {n} are needed",
                values.len() - start
            );
        }
        Ok(start + self.settle_samples..start + n)
    }

    /// The analysed samples of `series`. A series sampled faster than the
    /// model is resampled to its rate first; a slower one lacks the upper
    /// band the features need and is refused, as is an uneven time axis.
    pub fn analysed(&self, series: &TimeSeries) -> Result<Vec<f64>> {
        let series = series.at_rate(self.sample_rate)?;
        let range = self.range(&series)?;
        Ok(series.channel(&self.channel)?[range].to_vec())
    }
}

/// Sampled channels on a common time axis.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TimeSeries {
    pub time: Vec<f64>,
    pub channels: Vec<(String, Vec<f64>)>,
}

impl TimeSeries {
    /// The samples of `name`, or an error naming the channels there are.
    pub fn channel(&self, name: &str) -> Result<&[f64]> {
        match self.channels.iter().find(|(n, _)| n == name) {
            Some((_, values)) => Ok(values),
            None => {
                let names: Vec<_> = self.channels.iter().map(|(n, _)| n.as_str()).collect();
                bail!("no channel '{name}' (there are: {})", names.join(", "))
            }
        }
    }

    /// Samples per second, for a series sampled at a constant interval.
    pub fn sample_rate(&self) -> Result<f64> {
        let [first, .., last] = self.time[..] else {
            bail!("fewer than two samples");
        };
        let step = (last - first) / (self.time.len() - 1) as f64;
        let uneven = self
            .time
            .windows(2)
            .any(|w| ((w[1] - w[0]) - step).abs() > 1e-6 * step);
        if step.is_nan() || step <= 0.0 || uneven {
            bail!("the time column is not sampled at a constant interval");
        }
        Ok(1.0 / step)
    }

    /// This series at a model's `rate`, Hz: itself, or resampled when it is
    /// sampled faster. A slower one lacks the upper band the model's
    /// features need and is refused, as is an uneven time axis.
    pub fn at_rate(&self, rate: f64) -> Result<Cow<'_, TimeSeries>> {
        let own = self.sample_rate()?;
        if (own / rate - 1.0).abs() < 1e-6 {
            Ok(Cow::Borrowed(self))
        } else if own > rate {
            Ok(Cow::Owned(self.resampled(rate)?))
        } else {
            // Rounded: a rate read off a time column carries its rounding.
            let own = (own * 1e6).round() / 1e6;
            bail!(
                "the series is sampled at {own} Hz, below the model's {rate} Hz (a faster one is resampled)"
            )
        }
    }

    /// The first sample at or after `t`.
    pub fn index_at(&self, t: f64) -> Result<usize> {
        self.time
            .iter()
            .position(|&x| x >= t - 1e-9)
            .with_context(|| format!("the series ends before t = {t} s"))
    }

    /// Every channel at `rate` Hz, below the series' own rate: band-limited
    /// to the new Nyquist frequency in the frequency domain (as
    /// `scipy.signal.resample` does), after the line through the first and
    /// last samples is taken out so that the ends do not ring. Trailing
    /// samples that do not fill a whole new interval are dropped.
    pub fn resampled(&self, rate: f64) -> Result<TimeSeries> {
        let from = self.sample_rate()?;
        let ratio = rate / from;
        // The longest head of the series whose length maps to a whole
        // number of samples at the new rate.
        let n = (0..self.time.len().min(1000))
            .map(|drop| self.time.len() - drop)
            .find(|&n| {
                let m = n as f64 * ratio;
                m >= 2.0 && (m - m.round()).abs() < 1e-6
            })
            .with_context(|| {
                format!(
                    "cannot resample {} samples at {from} Hz to {rate} Hz",
                    self.time.len()
                )
            })?;
        let m = (n as f64 * ratio).round() as usize;
        let mut planner = realfft::RealFftPlanner::<f64>::new();
        let forward = planner.plan_fft_forward(n);
        let inverse = planner.plan_fft_inverse(m);
        let resample = |x: &[f64]| -> Vec<f64> {
            let x = &x[..n];
            let slope = (x[n - 1] - x[0]) / (n - 1) as f64;
            let line = |i: f64| x[0] + slope * i;
            let mut input: Vec<f64> = x
                .iter()
                .enumerate()
                .map(|(i, v)| v - line(i as f64))
                .collect();
            let mut spectrum = forward.make_output_vec();
            forward
                .process(&mut input, &mut spectrum)
                .expect("buffers of the plan's length");
            let mut kept = inverse.make_input_vec();
            let last = kept.len() - 1;
            for (k, c) in kept.iter_mut().enumerate() {
                *c = spectrum[k] / n as f64;
                // The new Nyquist line stands for both halves of its power.
                if m % 2 == 0 && k == last {
                    *c = realfft::num_complex::Complex::new(c.re, 0.0);
                }
            }
            kept[0].im = 0.0;
            let mut out = inverse.make_output_vec();
            inverse
                .process(&mut kept, &mut out)
                .expect("buffers of the plan's length");
            let per_sample = n as f64 / m as f64;
            out.iter()
                .enumerate()
                .map(|(j, v)| v + line(j as f64 * per_sample))
                .collect()
        };
        let t0 = self.time[0];
        Ok(TimeSeries {
            time: (0..m).map(|j| t0 + j as f64 / rate).collect(),
            channels: self
                .channels
                .iter()
                .map(|(name, values)| (name.clone(), resample(values)))
                .collect(),
        })
    }

    /// Writes beside `path` and renames, so a failed write never looks complete.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        crate::kernel::atomic::write_atomically(path, |file| {
            let mut w = csv::Writer::from_writer(file);
            let mut header = vec!["time".to_string()];
            header.extend(self.channels.iter().map(|(n, _)| n.clone()));
            w.write_record(&header)?;
            for (i, t) in self.time.iter().enumerate() {
                let mut row = vec![t.to_string()];
                row.extend(self.channels.iter().map(|(_, v)| v[i].to_string()));
                w.write_record(&row)?;
            }
            w.flush()?;
            Ok(())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sampled(rate: f64, seconds: f64, f: impl Fn(f64) -> f64) -> TimeSeries {
        let time: Vec<f64> = (0..=(seconds * rate).round() as usize)
            .map(|i| i as f64 / rate)
            .collect();
        let values = time.iter().map(|&t| f(t)).collect();
        TimeSeries {
            time,
            channels: vec![("x".into(), values)],
        }
    }

    #[test]
    fn resampling_keeps_the_band_and_drops_what_lies_above_it() {
        use std::f64::consts::TAU;
        let slow = |t: f64| 0.3 + 0.1 * t + (TAU * 3.0 * t).sin() + 0.5 * (TAU * 41.0 * t).cos();
        // 70 Hz lies above the new Nyquist frequency: it must go, not alias
        // to 30 Hz.
        let fast = sampled(200.0, 40.0, |t| slow(t) + 0.4 * (TAU * 70.0 * t).sin());
        let down = fast.resampled(100.0).unwrap();
        assert_eq!(down.time.len(), 4000, "the 40 s endpoint has no pair");
        assert!((down.sample_rate().unwrap() - 100.0).abs() < 1e-9);
        let want = sampled(100.0, 40.0, slow);
        let x = down.channel("x").unwrap();
        let worst = (200..3800)
            .map(|i| (x[i] - want.channels[0].1[i]).abs())
            .fold(0.0, f64::max);
        // The record is not periodic, so the edges leak a little into the
        // band: 3e-4 here, a thirtieth of the sensor noise; the 70 Hz line
        // aliased would be an error of 0.4.
        assert!(worst < 1e-3, "{worst}");
        // 250 Hz to 100 Hz: 5 samples become 2.
        let odd = sampled(250.0, 10.0, slow).resampled(100.0).unwrap();
        assert_eq!(odd.time.len(), 1000);
        assert!((odd.channels[0].1[500] - slow(5.0)).abs() < 1e-6);
    }

    #[test]
    fn a_measurement_reads_its_window_at_its_own_rate() {
        let m = Measurement {
            channel: "x".into(),
            sample_rate: 100.0,
            fault_time: 20.0,
            analysis_samples: 2000,
            settle_samples: 100,
            noise_rms: 0.0,
        };
        let ramp = |t: f64| (0.2 * t).sin();
        let at_100 = m.analysed(&sampled(100.0, 40.0, ramp)).unwrap();
        assert_eq!(at_100.len(), 1900);
        assert_eq!(at_100[0], ramp(21.0));
        let at_200 = m.analysed(&sampled(200.0, 40.0, ramp)).unwrap();
        assert_eq!(at_200.len(), 1900);
        let worst = at_100
            .iter()
            .zip(&at_200)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-4, "{worst}");
        let err = m.analysed(&sampled(50.0, 40.0, ramp)).unwrap_err();
        assert!(
            err.to_string().contains("50 Hz, below the model's 100 Hz"),
            "{err}"
        );
        let mut uneven = sampled(100.0, 40.0, ramp);
        uneven.time.swap(5, 6);
        assert!(m.analysed(&uneven).is_err(), "time must run forward evenly");
    }
}
