//! Transmissibility between two measured signals by Welch's method: how much
//! of the motion at one point (a wheel) reaches another (the body above it),
//! frequency by frequency. The suspension sets it, not the road: the road
//! drives both signals, and the ratio of their cross spectrum to the
//! input's own spectrum cancels it. This is what makes it a feature for
//! roads nobody measured.

use std::f64::consts::PI;

use anyhow::{Result, bail};
use realfft::RealFftPlanner;
use realfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

/// How the spectra are estimated.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WelchParams {
    /// Samples per segment (a power of two is fastest).
    pub segment: usize,
    /// Samples between the starts of consecutive segments.
    pub hop: usize,
}

impl Default for WelchParams {
    /// 2.56 s segments at 100 Hz (0.39 Hz resolution), overlapping by half.
    fn default() -> Self {
        WelchParams {
            segment: 256,
            hop: 128,
        }
    }
}

/// A transmissibility estimate: frequencies, Hz, |H1(f)| = |Sxy| / Sxx, and
/// the input's own spectrum Sxx.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    pub frequency: Vec<f64>,
    pub magnitude: Vec<f64>,
    /// The input's auto spectrum, summed over the segments and not scaled:
    /// comparable between estimates of the same length and settings only.
    pub input_power: Vec<f64>,
}

impl Curve {
    /// The mean magnitude over the frequencies in `[low, high]`, Hz.
    pub fn band_mean(&self, low: f64, high: f64) -> Result<f64> {
        band_mean(&self.frequency, &self.magnitude, low, high)
    }

    /// The mean input power over the frequencies in `[low, high]`, Hz.
    pub fn input_band_mean(&self, low: f64, high: f64) -> Result<f64> {
        band_mean(&self.frequency, &self.input_power, low, high)
    }
}

/// The mean of `values` over the `frequency` in `[low, high]`.
fn band_mean(frequency: &[f64], values: &[f64], low: f64, high: f64) -> Result<f64> {
    let values: Vec<f64> = frequency
        .iter()
        .zip(values)
        .filter(|(f, _)| **f >= low && **f <= high)
        .map(|(_, m)| *m)
        .collect();
    if values.is_empty() {
        bail!("no frequency of the estimate lies in {low}-{high} Hz");
    }
    Ok(values.iter().sum::<f64>() / values.len() as f64)
}

/// The H1 estimate of the transmissibility from `input` to `output`, both
/// sampled at `rate` Hz: Hann-windowed segments, cross and auto spectra
/// averaged over them.
pub fn estimate(input: &[f64], output: &[f64], rate: f64, p: &WelchParams) -> Result<Curve> {
    if input.len() != output.len() {
        bail!(
            "input and output differ in length ({} and {} samples)",
            input.len(),
            output.len()
        );
    }
    if p.segment < 8 || p.hop == 0 || p.hop > p.segment {
        bail!(
            "segment = {} must be at least 8 and hop = {} in 1..=segment",
            p.segment,
            p.hop
        );
    }
    if input.len() < p.segment {
        bail!(
            "{} samples are fewer than one segment of {}",
            input.len(),
            p.segment
        );
    }
    if !(rate.is_finite() && rate > 0.0) {
        bail!("rate = {rate} Hz must be finite and > 0");
    }
    if let Some(i) = input.iter().chain(output).position(|v| !v.is_finite()) {
        bail!("sample {} is not a finite number", i % input.len());
    }
    let n = p.segment;
    let window: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / n as f64).cos())
        .collect();
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    let (mut x_in, mut y_in) = (fft.make_input_vec(), fft.make_input_vec());
    let (mut x_out, mut y_out) = (fft.make_output_vec(), fft.make_output_vec());
    let bins = x_out.len();
    let mut sxx = vec![0.0; bins];
    let mut sxy = vec![Complex::new(0.0, 0.0); bins];
    let mut start = 0;
    while start + n <= input.len() {
        for i in 0..n {
            x_in[i] = window[i] * input[start + i];
            y_in[i] = window[i] * output[start + i];
        }
        fft.process(&mut x_in, &mut x_out)?;
        fft.process(&mut y_in, &mut y_out)?;
        for k in 0..bins {
            sxx[k] += x_out[k].norm_sqr();
            sxy[k] += x_out[k].conj() * y_out[k];
        }
        start += p.hop;
    }
    // The common scale of the spectra cancels in the ratio.
    let frequency = (0..bins).map(|k| k as f64 * rate / n as f64).collect();
    let magnitude = sxy
        .iter()
        .zip(&sxx)
        .map(|(c, a)| if *a > 0.0 { c.norm() / a } else { 0.0 })
        .collect();
    Ok(Curve {
        frequency,
        magnitude,
        input_power: sxx,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn noise(n: usize, seed: u64) -> Vec<f64> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n).map(|_| rng.random::<f64>() - 0.5).collect()
    }

    #[test]
    fn a_two_point_average_has_its_cosine_response() {
        // y[n] = (x[n] + x[n-1]) / 2: |H(f)| = |cos(pi f / fs)|.
        let rate = 100.0;
        let x = noise(20_000, 1);
        let y: Vec<f64> = (0..x.len())
            .map(|i| 0.5 * (x[i] + if i > 0 { x[i - 1] } else { 0.0 }))
            .collect();
        let curve = estimate(&x, &y, rate, &WelchParams::default()).unwrap();
        for (f, m) in curve.frequency.iter().zip(&curve.magnitude) {
            let exact = (PI * f / rate).cos().abs();
            assert!((m - exact).abs() < 0.01, "{f} Hz: {m} vs {exact}");
        }
    }

    /// A linear quarter car: the body (ms) on a spring ks and damper cs
    /// over a wheel (mu) on a tyre kt, driven by a random road.
    /// Returns the wheel's and the body's accelerations at 100 Hz.
    fn quarter_car(ms: f64, ks: f64, cs: f64, seconds: f64) -> (Vec<f64>, Vec<f64>) {
        let (mu, kt) = (40.0, 200_000.0);
        let dt = 1e-3;
        let steps = (seconds / dt) as usize;
        // A random road, band-limited to 0.2-29 Hz: a line every 1/seconds
        // Hz with a random phase, made on the integration grid by inverse
        // FFT and read between grid points linearly. Nothing lies above the
        // sampling's Nyquist frequency to fold back.
        let inverse = RealFftPlanner::<f64>::new().plan_fft_inverse(steps);
        let mut spectrum = inverse.make_input_vec();
        let phases = noise(spectrum.len(), 2);
        for (k, line) in spectrum.iter_mut().enumerate() {
            let f = k as f64 / seconds;
            if (0.2..=29.0).contains(&f) {
                *line = Complex::from_polar(1e-3 / f, 2.0 * PI * phases[k]);
            }
        }
        let mut heights = inverse.make_output_vec();
        inverse.process(&mut spectrum, &mut heights).unwrap();
        heights.push(heights[0]);
        let road = |t: f64| -> f64 {
            let x = t / dt;
            let i = (x.floor() as usize).min(steps - 1);
            heights[i] + (x - i as f64) * (heights[i + 1] - heights[i])
        };
        let acc = |s: [f64; 4], t: f64| -> [f64; 2] {
            let [zb, zw, vb, vw] = s;
            let suspension = ks * (zb - zw) + cs * (vb - vw);
            [-suspension / ms, (suspension - kt * (zw - road(t))) / mu]
        };
        let deriv = |s: [f64; 4], t: f64| {
            let [ab, aw] = acc(s, t);
            [s[2], s[3], ab, aw]
        };
        let mut s = [0.0; 4];
        let (mut wheel, mut body) = (Vec::new(), Vec::new());
        for i in 0..steps {
            let t = i as f64 * dt;
            if i % 10 == 0 {
                let [ab, aw] = acc(s, t);
                body.push(ab);
                wheel.push(aw);
            }
            let add = |a: [f64; 4], k: [f64; 4], h: f64| std::array::from_fn(|j| a[j] + h * k[j]);
            let k1 = deriv(s, t);
            let k2 = deriv(add(s, k1, dt / 2.0), t + dt / 2.0);
            let k3 = deriv(add(s, k2, dt / 2.0), t + dt / 2.0);
            let k4 = deriv(add(s, k3, dt), t + dt);
            s = std::array::from_fn(|j| s[j] + dt / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]));
        }
        (wheel, body)
    }

    #[test]
    fn a_quarter_cars_wheel_to_body_transmissibility_is_its_closed_form() {
        let (ms, ks, cs) = (250.0, 15_000.0, 1_200.0);
        let (wheel, body) = quarter_car(ms, ks, cs, 200.0);
        // 10 s segments, fine enough (0.1 Hz) for the body mode's peak.
        let fine = WelchParams {
            segment: 1024,
            hop: 512,
        };
        let curve = estimate(&wheel, &body, 100.0, &fine).unwrap();
        // Body over wheel: (cs jw + ks) / (-ms w^2 + cs jw + ks), whatever
        // the road.
        let exact = |f: f64| {
            let w = 2.0 * PI * f;
            let num = Complex::new(ks, cs * w);
            let den = Complex::new(ks - ms * w * w, cs * w);
            (num / den).norm()
        };
        let mut checked = 0;
        for (f, m) in curve.frequency.iter().zip(&curve.magnitude) {
            if (0.5..=15.0).contains(f) {
                let e = exact(*f);
                // Within 5 %: the window smooths the curve over about
                // 0.2 Hz, which flattens the body mode's peak by up to 4 %.
                assert!((m / e - 1.0).abs() < 0.05, "{f:.2} Hz: {m} vs {e}");
                checked += 1;
            }
        }
        assert!(checked > 30);
        // The body mode near 1.2 Hz amplifies; far above it the body is
        // isolated.
        assert!(curve.band_mean(1.0, 1.5).unwrap() > 1.5);
        assert!(curve.band_mean(8.0, 12.0).unwrap() < 0.3);
    }

    #[test]
    fn a_softer_spring_moves_the_curve_whatever_the_road() {
        let band = |ks: f64| {
            let (wheel, body) = quarter_car(250.0, ks, 1_200.0, 100.0);
            let curve = estimate(&wheel, &body, 100.0, &WelchParams::default()).unwrap();
            curve.band_mean(2.0, 4.0).unwrap()
        };
        assert!(band(0.7 * 15_000.0) < 0.9 * band(15_000.0));
    }

    #[test]
    fn bad_input_is_refused_by_name() {
        let p = WelchParams::default();
        let x = vec![0.0; 300];
        let err = |r: Result<Curve>| r.unwrap_err().to_string();
        assert!(err(estimate(&x, &x[..299], 100.0, &p)).contains("differ in length"));
        assert!(err(estimate(&x[..100], &x[..100], 100.0, &p)).contains("fewer than one segment"));
        let mut bad = x.clone();
        bad[7] = f64::NAN;
        assert!(err(estimate(&x, &bad, 100.0, &p)).contains("sample 7"));
        assert!(err(estimate(&x, &x, 0.0, &p)).contains("rate"));
        let hop = WelchParams {
            segment: 256,
            hop: 0,
        };
        assert!(err(estimate(&x, &x, 100.0, &hop)).contains("hop"));
    }
}
