//! Windowed features of a signal: eight in the time domain, band r.m.s.
//! values and the dominant frequency from its spectrum (realfft).

use anyhow::{Result, bail};
use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FeatureParams {
    /// Samples per window.
    pub window: usize,
    /// Samples between window starts.
    pub hop: usize,
    /// Frequency bands [low, high) in Hz whose r.m.s. is a feature.
    pub bands: Vec<[f64; 2]>,
}

impl Default for FeatureParams {
    /// 2 s windows every 1 s; octave-like bands that separate the body
    /// modes (1-2 Hz), the road's 2 Hz and the wheel hop (12-16 Hz).
    fn default() -> Self {
        FeatureParams {
            window: 200,
            hop: 100,
            bands: vec![
                [0.0, 1.0],
                [1.0, 2.5],
                [2.5, 5.0],
                [5.0, 10.0],
                [10.0, 20.0],
                [20.0, 50.0],
            ],
        }
    }
}

const TIME_FEATURES: [&str; 8] = [
    "mean",
    "std",
    "rms",
    "peak",
    "peak_to_peak",
    "crest_factor",
    "skewness",
    "kurtosis",
];

impl FeatureParams {
    pub fn names(&self) -> Vec<String> {
        let mut names: Vec<String> = TIME_FEATURES.iter().map(|s| s.to_string()).collect();
        names.extend(
            self.bands
                .iter()
                .map(|[lo, hi]| format!("band_{lo}_{hi}_hz")),
        );
        names.push("dominant_hz".into());
        names
    }

    pub fn check(&self) -> Result<()> {
        if self.window < 4 || self.hop == 0 {
            bail!(
                "features: window = {} must be >= 4 and hop = {} >= 1",
                self.window,
                self.hop
            );
        }
        for band in &self.bands {
            if !(band[0].is_finite() && band[1].is_finite() && 0.0 <= band[0] && band[0] < band[1])
            {
                bail!("features: band {band:?} Hz must have 0 <= low < high");
            }
        }
        Ok(())
    }

    /// Number of windows in `n` samples.
    pub fn windows(&self, n: usize) -> usize {
        if n < self.window {
            0
        } else {
            (n - self.window) / self.hop + 1
        }
    }

    /// One feature row per window of `signal`, sampled at `rate` Hz.
    pub fn extract(&self, signal: &[f64], rate: f64) -> Result<Vec<Vec<f64>>> {
        self.check()?;
        let count = self.windows(signal.len());
        if count == 0 {
            bail!(
                "{} samples are fewer than one window of {}",
                signal.len(),
                self.window
            );
        }
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(self.window);
        let mut input = fft.make_input_vec();
        let mut spectrum = fft.make_output_vec();
        let mut rows = Vec::with_capacity(count);
        for w in 0..count {
            let x = &signal[w * self.hop..w * self.hop + self.window];
            let mut row = time_features(x).to_vec();
            input.copy_from_slice(x);
            fft.process(&mut input, &mut spectrum)
                .expect("buffers come from the plan");
            row.extend(self.spectral_features(&spectrum, rate));
            if let Some(i) = row.iter().position(|v| !v.is_finite()) {
                bail!(
                    "window {w}: feature {} = {} is not finite: samples this large overflow (is the signal in the model's unit?)",
                    self.names()[i],
                    row[i]
                );
            }
            rows.push(row);
        }
        Ok(rows)
    }

    /// Band r.m.s. (Parseval, mean removed) and the frequency of the largest
    /// non-DC spectral line.
    fn spectral_features(
        &self,
        spectrum: &[realfft::num_complex::Complex<f64>],
        rate: f64,
    ) -> Vec<f64> {
        let n = self.window as f64;
        let df = rate / n;
        // Power of line k as its share of the mean square; one-sided lines
        // other than DC and Nyquist count twice.
        let power = |k: usize| {
            let twice = k != 0 && !(self.window % 2 == 0 && k == spectrum.len() - 1);
            spectrum[k].norm_sqr() / (n * n) * if twice { 2.0 } else { 1.0 }
        };
        let mut out: Vec<f64> = self
            .bands
            .iter()
            .map(|[lo, hi]| {
                (1..spectrum.len())
                    .filter(|&k| {
                        let f = k as f64 * df;
                        f >= *lo && f < *hi
                    })
                    .map(power)
                    .sum::<f64>()
                    .sqrt()
            })
            .collect();
        let dominant = (1..spectrum.len())
            .max_by(|&a, &b| power(a).total_cmp(&power(b)))
            .unwrap_or(0);
        out.push(dominant as f64 * df);
        out
    }
}

/// Mean, standard deviation, r.m.s., peak |x|, peak-to-peak, crest factor
/// (peak / r.m.s.), skewness and kurtosis (not excess: 3 for a Gaussian).
pub fn time_features(x: &[f64]) -> [f64; 8] {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let (mut m2, mut m3, mut m4) = (0.0, 0.0, 0.0);
    for v in x {
        let d = v - mean;
        m2 += d * d;
        m3 += d * d * d;
        m4 += d * d * d * d;
    }
    let (m2, m3, m4) = (m2 / n, m3 / n, m4 / n);
    let std = m2.sqrt();
    let rms = (x.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
    let peak = x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let max = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = x.iter().copied().fold(f64::INFINITY, f64::min);
    let ratio = |a: f64, b: f64| if b > 0.0 { a / b } else { 0.0 };
    [
        mean,
        std,
        rms,
        peak,
        max - min,
        ratio(peak, rms),
        ratio(m3, std.powi(3)),
        ratio(m4, m2 * m2),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sine_has_its_known_features() {
        let p = FeatureParams::default();
        let x: Vec<f64> = (0..200)
            .map(|i| 2.0 * (2.0 * std::f64::consts::PI * 3.0 * i as f64 / 100.0).sin())
            .collect();
        let row = &p.extract(&x, 100.0).unwrap()[0];
        let names = p.names();
        let get = |name: &str| row[names.iter().position(|n| n == name).unwrap()];
        assert!(get("mean").abs() < 1e-12);
        assert!((get("rms") - 2f64.sqrt()).abs() < 1e-12);
        assert!((get("std") - 2f64.sqrt()).abs() < 1e-12);
        assert!((get("peak") - 2.0).abs() < 1e-3);
        assert!((get("crest_factor") - 2f64.sqrt()).abs() < 1e-3);
        assert!(get("skewness").abs() < 1e-9);
        assert!(
            (get("kurtosis") - 1.5).abs() < 1e-9,
            "a sine's kurtosis is 3/2"
        );
        assert_eq!(get("dominant_hz"), 3.0);
        // All the power is in the 2.5-5 Hz band (Parseval).
        assert!((get("band_2.5_5_hz") - 2f64.sqrt()).abs() < 1e-12);
        assert!(get("band_0_1_hz") < 1e-12);
    }

    #[test]
    fn windows_hop_along_the_signal() {
        let p = FeatureParams::default();
        assert_eq!(p.windows(2000), 19);
        let x: Vec<f64> = (0..2000).map(|i| i as f64).collect();
        let rows = p.extract(&x, 100.0).unwrap();
        assert_eq!(rows.len(), 19);
        assert_eq!(
            rows[1][0],
            rows[0][0] + 100.0,
            "second window starts 100 samples later"
        );
        assert!(p.extract(&x[..100], 100.0).is_err());
    }
}
