//! Whole-body vibration as ISO 2631-1:1997 judges it: the frequency-weighted
//! acceleration (Annex A), the basic and additional evaluation methods
//! (Clause 6), the health guidance caution zone (Annex B) and the comfort
//! reactions (Annex C). The paper's title speaks of the driver's health; this
//! is where it is measured.
//!
//! The weighting is applied in the frequency domain with the standard's exact
//! analogue response: at 100 Hz sampling a bilinear (time-domain) filter bends
//! the response well below the 100 Hz band limit, which lies above Nyquist.
//! The figures are therefore valid up to half the sampling rate, and say so.

use std::f64::consts::{FRAC_1_SQRT_2, PI};

use anyhow::{Result, bail};
use realfft::RealFftPlanner;
use realfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

/// The frequency weightings of ISO 2631-1 Table 3 that this module knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Weighting {
    /// Vertical (z) on the seat, for health, comfort and perception.
    Wk,
    /// Horizontal (x, y) on the seat.
    Wd,
}

/// Band limiting: a second-order high pass at 0.4 Hz and low pass at 100 Hz.
const F1: f64 = 0.4;
const F2: f64 = 100.0;
const Q12: f64 = FRAC_1_SQRT_2;

/// A second-order section `1 + s / (q w) + (s / w)^2` at `s`: 1 at s = 0.
fn quadratic(s: Complex<f64>, f: f64, q: f64) -> Complex<f64> {
    let w = 2.0 * PI * f;
    1.0 + s / (q * w) + (s / w) * (s / w)
}

impl std::str::FromStr for Weighting {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "wk" => Ok(Weighting::Wk),
            "wd" => Ok(Weighting::Wd),
            _ => Err(format!(
                "'{s}' is not a weighting: wk (vertical) or wd (horizontal)"
            )),
        }
    }
}

/// A weighting's constants in ISO 2631-1 Table A.2, Hz.
struct Constants {
    /// Acceleration-velocity transition.
    f3: f64,
    f4: f64,
    q4: f64,
    /// Upward step: f5, Q5, f6, Q6.
    step: Option<[f64; 4]>,
}

impl Weighting {
    fn constants(self) -> Constants {
        match self {
            Weighting::Wk => Constants {
                f3: 12.5,
                f4: 12.5,
                q4: 0.63,
                step: Some([2.37, 0.91, 3.35, 0.91]),
            },
            Weighting::Wd => Constants {
                f3: 2.0,
                f4: 2.0,
                q4: 0.63,
                step: None,
            },
        }
    }

    /// The complex response H(j 2 pi f): band limiting times the
    /// acceleration-velocity transition times the upward step (Annex A).
    pub fn response(self, f: f64) -> Complex<f64> {
        let s = Complex::new(0.0, 2.0 * PI * f);
        let high_pass = (s / (2.0 * PI * F1)).powi(2) / quadratic(s, F1, Q12);
        let low_pass = 1.0 / quadratic(s, F2, Q12);
        let c = self.constants();
        let transition = (1.0 + s / (2.0 * PI * c.f3)) / quadratic(s, c.f4, c.q4);
        // (f5 / f6)^2 at low frequencies, 1 far above f6.
        let upward_step = match c.step {
            Some([f5, q5, f6, q6]) => {
                quadratic(s, f5, q5) / quadratic(s, f6, q6) * (f5 / f6).powi(2)
            }
            None => Complex::new(1.0, 0.0),
        };
        high_pass * low_pass * transition * upward_step
    }

    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "Wk",
            Weighting::Wd => "Wd",
        }
    }
}

/// `signal` (sampled at `rate` Hz) weighted by `weighting`: the mean removed,
/// zero-padded to twice its length so that the filter does not wrap around,
/// multiplied by the response in the frequency domain: like a meter switched
/// on at the first sample, except that the response, cut at Nyquist, rings
/// a little before the record's end (1.5 % of a 31.5 Hz sine, tested).
pub fn weigh(signal: &[f64], rate: f64, weighting: Weighting) -> Vec<f64> {
    let n = signal.len();
    if n == 0 {
        return Vec::new();
    }
    let m = (2 * n).next_power_of_two();
    let mean = signal.iter().sum::<f64>() / n as f64;
    let mut planner = RealFftPlanner::<f64>::new();
    let forward = planner.plan_fft_forward(m);
    let inverse = planner.plan_fft_inverse(m);
    let mut buffer = forward.make_input_vec();
    for (b, x) in buffer.iter_mut().zip(signal) {
        *b = x - mean;
    }
    let mut spectrum = forward.make_output_vec();
    forward
        .process(&mut buffer, &mut spectrum)
        .expect("buffers from the plan");
    let last = spectrum.len() - 1;
    for (k, c) in spectrum.iter_mut().enumerate() {
        *c *= weighting.response(k as f64 * rate / m as f64);
    }
    // A real signal's DC and Nyquist bins are real.
    spectrum[0].im = 0.0;
    spectrum[last].im = 0.0;
    inverse
        .process(&mut spectrum, &mut buffer)
        .expect("buffers from the plan");
    buffer.truncate(n);
    buffer.iter_mut().for_each(|x| *x /= m as f64);
    buffer
}

/// The running r.m.s. of Eq. 2 with linear integration over `tau` s, at
/// each sample from the first full window on.
pub fn running_rms(weighted: &[f64], rate: f64, tau: f64) -> Vec<f64> {
    let width = ((tau * rate).round() as usize).max(1);
    if weighted.len() < width {
        return Vec::new();
    }
    let mut sum: f64 = weighted[..width].iter().map(|x| x * x).sum();
    let mut out = vec![(sum / width as f64).sqrt()];
    for i in width..weighted.len() {
        sum += weighted[i] * weighted[i] - weighted[i - width] * weighted[i - width];
        out.push((sum.max(0.0) / width as f64).sqrt());
    }
    out
}

/// What to evaluate: the weighting and the exposure it stands for.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HealthParams {
    pub weighting: Weighting,
    /// Hours a day at the wheel, for A(8) and the daily VDV.
    pub daily_hours: f64,
    /// Integration time of the running r.m.s., s (ISO: 1 s).
    pub running_tau: f64,
}

impl Default for HealthParams {
    /// Vertical seat vibration, two hours a day.
    fn default() -> Self {
        HealthParams {
            weighting: Weighting::Wk,
            daily_hours: 2.0,
            running_tau: 1.0,
        }
    }
}

/// Annex B, Eq. B.1 at 8 h: A(8) in m/s2 below, within and above the zone.
pub const CAUTION_AW: (f64, f64) = (0.43, 0.87);
/// Annex B, Eq. B.2: the daily VDV in m/s^1.75.
pub const CAUTION_VDV: (f64, f64) = (8.5, 17.0);
/// Clause 6.3.1's limit for the basic method.
pub const BASIC_CREST_LIMIT: f64 = 9.0;

/// Where an exposure lies against the health guidance caution zone.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Zone {
    /// Health effects have not been clearly documented or observed.
    Below,
    /// Caution with respect to potential health risks.
    Caution,
    /// Health risks are likely.
    Above,
}

impl Zone {
    fn of(value: f64, (low, high): (f64, f64)) -> Zone {
        if value < low {
            Zone::Below
        } else if value <= high {
            Zone::Caution
        } else {
            Zone::Above
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Zone::Below => "below the caution zone",
            Zone::Caution => "in the caution zone",
            Zone::Above => "above the caution zone",
        }
    }
}

/// Annex C's likely reactions to a given a_w (the bands overlap).
const COMFORT: [(f64, f64, &str); 6] = [
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, f64::INFINITY, "extremely uncomfortable"),
];

fn comfort(a_w: f64) -> String {
    COMFORT
        .iter()
        .filter(|(low, high, _)| a_w >= *low && a_w < *high)
        .map(|(_, _, label)| *label)
        .collect::<Vec<_>>()
        .join(" / ")
}

/// The signals an [`Exposure`] is computed from.
#[derive(Clone, Debug, PartialEq)]
pub struct Traces {
    /// The whole signal, weighted.
    pub weighted: Vec<f64>,
    /// The running r.m.s. of the evaluated part, one value per sample from
    /// the first full window on.
    pub running: Vec<f64>,
}

/// The ISO 2631-1 figures of one measured signal.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Exposure {
    pub weighting: Weighting,
    /// Length of the evaluated record, s.
    pub duration: f64,
    /// The signal holds nothing above half the sampling rate, Hz.
    pub valid_up_to_hz: f64,
    /// Weighted r.m.s. acceleration, m/s2.
    pub a_w: f64,
    /// Maximum transient vibration value, the largest 1 s running r.m.s.
    pub mtvv: f64,
    /// Peak of the weighted signal over a_w.
    pub crest_factor: f64,
    /// Crest factor at most 9: the basic method (a_w) is enough.
    pub basic_method_valid: bool,
    /// Vibration dose value over the record, m/s^1.75.
    pub vdv: f64,
    /// MTVV / a_w; above 1.5 the additional methods are advised (6.3.3).
    pub mtvv_ratio: f64,
    /// VDV / (a_w T^1/4); above 1.75 the additional methods are advised.
    pub vdv_ratio: f64,
    pub daily_hours: f64,
    /// Daily exposure normalised to 8 h, a_w sqrt(T / 8 h), m/s2.
    pub a8: f64,
    /// The VDV of the whole day's driving, m/s^1.75.
    pub vdv_daily: f64,
    pub zone: Zone,
    pub zone_vdv: Zone,
    /// Daily hours at the wheel after which A(8) reaches the caution zone.
    pub caution_hours: f64,
    /// Daily hours after which the daily VDV reaches the caution zone.
    pub caution_hours_vdv: f64,
    /// Annex C's likely reaction in public transport.
    pub comfort: String,
}

impl Exposure {
    /// Evaluates `signal` sampled at `rate` Hz; the weighting runs over all
    /// of it, the figures over the samples from `from` on (so that the
    /// filter has settled).
    pub fn assess(signal: &[f64], rate: f64, from: usize, params: &HealthParams) -> Result<Self> {
        Ok(Self::assess_traced(signal, rate, from, params)?.0)
    }

    /// [`Exposure::assess`], with the weighted signal (all of it) and the
    /// running r.m.s. (from the first full window after `from`) it was
    /// computed from.
    pub fn assess_traced(
        signal: &[f64],
        rate: f64,
        from: usize,
        params: &HealthParams,
    ) -> Result<(Self, Traces)> {
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if ![rate, params.daily_hours, params.running_tau]
            .into_iter()
            .all(positive)
        {
            bail!("the sampling rate, daily hours and running r.m.s. time must be finite and > 0");
        }
        if params.daily_hours > 24.0 {
            bail!("daily hours = {} exceed a day", params.daily_hours);
        }
        let width = (params.running_tau * rate).round() as usize;
        if signal.len() < from + width.max(2) {
            bail!(
                "{} samples from sample {from} are fewer than one {} s running r.m.s. window",
                signal.len().saturating_sub(from),
                params.running_tau
            );
        }
        if let Some(i) = signal.iter().position(|x| !x.is_finite()) {
            bail!("sample {i} is not a number");
        }
        let weighted = weigh(signal, rate, params.weighting);
        let w = &weighted[from..];
        let dt = 1.0 / rate;
        let duration = w.len() as f64 * dt;
        let a_w = (w.iter().map(|x| x * x).sum::<f64>() / w.len() as f64).sqrt();
        let peak = w.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let running = running_rms(w, rate, params.running_tau);
        let mtvv = running.iter().copied().fold(0.0, f64::max);
        let vdv = (w.iter().map(|x| x.powi(4)).sum::<f64>() * dt).powf(0.25);
        if let Some((name, value)) = [("a_w", a_w), ("MTVV", mtvv), ("VDV", vdv)]
            .into_iter()
            .find(|(_, v)| !v.is_finite())
        {
            bail!(
                "{name} = {value}: samples this large overflow (the largest is {:e}; is the signal in m/s2?)",
                signal.iter().fold(0.0f64, |m, x| m.max(x.abs()))
            );
        }
        let day = params.daily_hours * 3600.0;
        let a8 = a_w * (params.daily_hours / 8.0).sqrt();
        let vdv_daily = vdv * (day / duration).powf(0.25);
        let crest_factor = peak / a_w;
        let exposure = Exposure {
            weighting: params.weighting,
            duration,
            valid_up_to_hz: rate / 2.0,
            a_w,
            mtvv,
            crest_factor,
            basic_method_valid: crest_factor <= BASIC_CREST_LIMIT,
            vdv,
            mtvv_ratio: mtvv / a_w,
            vdv_ratio: vdv / (a_w * duration.powf(0.25)),
            daily_hours: params.daily_hours,
            a8,
            vdv_daily,
            zone: Zone::of(a8, CAUTION_AW),
            zone_vdv: Zone::of(vdv_daily, CAUTION_VDV),
            caution_hours: 8.0 * (CAUTION_AW.0 / a_w).powi(2),
            caution_hours_vdv: duration * (CAUTION_VDV.0 / vdv).powi(4) / 3600.0,
            comfort: comfort(a_w),
        };
        Ok((exposure, Traces { weighted, running }))
    }

    /// Clause 6.3.3: the additional methods are advised.
    pub fn additional_methods_advised(&self) -> bool {
        !self.basic_method_valid || self.mtvv_ratio > 1.5 || self.vdv_ratio > 1.75
    }

    /// The figures as a reader wants them, one per line.
    pub fn text(&self) -> String {
        let basic = if self.basic_method_valid {
            "the basic method holds"
        } else {
            "the basic method does not hold; use MTVV and VDV"
        };
        let additional = if self.additional_methods_advised() {
            "advised"
        } else {
            "not needed"
        };
        format!(
            "ISO 2631-1, {} weighting, {:.1} s of signal, valid up to {} Hz\n\
             weighted r.m.s. a_w      {:.3} m/s2\n\
             MTVV (1 s)               {:.3} m/s2 (ratio {:.2})\n\
             crest factor             {:.2} ({basic})\n\
             VDV                      {:.3} m/s^1.75 (ratio {:.2})\n\
             additional methods       {additional}\n\
             daily exposure           {} h: A(8) {:.3} m/s2, {}; daily VDV {:.2} m/s^1.75, {}\n\
             caution zone reached     after {} a day by A(8), {} by VDV\n\
             comfort (Annex C)        {}\n",
            self.weighting.name(),
            self.duration,
            self.valid_up_to_hz,
            self.a_w,
            self.mtvv,
            self.mtvv_ratio,
            self.crest_factor,
            self.vdv,
            self.vdv_ratio,
            self.daily_hours,
            self.a8,
            self.zone.label(),
            self.vdv_daily,
            self.zone_vdv.label(),
            hours_text(self.caution_hours),
            hours_text(self.caution_hours_vdv),
            self.comfort,
        )
    }
}

/// A daily duration for a reader: minutes, hours, or beyond a day.
pub fn hours_text(h: f64) -> String {
    if h >= 24.0 {
        "more than 24 h".into()
    } else if h >= 1.0 {
        format!("{h:.1} h")
    } else {
        format!("{:.0} min", 60.0 * h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wk_has_the_iso_8041_factors() {
        // ISO 8041-1's tabulated Wk at the third-octave frequencies
        // 10^(n/10) Hz whose nominal values are 1, 4, 8 and 16 Hz.
        for (f, expected) in [
            (1.0, 0.4825),
            (3.981, 0.9648),
            (7.943, 1.037),
            (15.85, 0.7743),
        ] {
            let got = Weighting::Wk.response(f).norm();
            assert!(
                (got / expected - 1.0).abs() < 0.005,
                "Wk({f} Hz) = {got}, ISO 8041: {expected}"
            );
        }
    }

    #[test]
    fn wd_has_the_iso_2631_table_3_factors() {
        // Table 3 gives factors x 1000 at nominal frequencies, which for
        // these bands equal the exact ones to the table's three digits.
        for (f, expected) in [(0.5, 0.853), (1.0, 1.011), (2.0, 0.890), (4.0, 0.512)] {
            let got = Weighting::Wd.response(f).norm();
            assert!(
                (got / expected - 1.0).abs() < 0.005,
                "Wd({f} Hz) = {got}, ISO 2631-1: {expected}"
            );
        }
    }

    fn sine(f: f64, amplitude: f64, seconds: f64) -> Vec<f64> {
        (0..(seconds * 100.0) as usize)
            .map(|i| amplitude * (2.0 * PI * f * i as f64 / 100.0).sin())
            .collect()
    }

    #[test]
    fn a_sine_is_weighted_by_the_factor_up_to_nyquist() {
        let params = HealthParams::default();
        // Up to 15.85 Hz, where a bilinear filter at 100 Hz is already off.
        for (f, factor) in [
            (1.0, 0.4825),
            (7.943, 1.037),
            (15.85, 0.7743),
            (31.5, 0.4048),
        ] {
            let e = Exposure::assess(&sine(f, 2.0, 70.0), 100.0, 1000, &params).unwrap();
            let expected = factor * 2.0 * FRAC_1_SQRT_2;
            assert!(
                (e.a_w / expected - 1.0).abs() < 0.005,
                "{f} Hz: a_w {} against {expected}",
                e.a_w
            );
            assert_eq!(e.valid_up_to_hz, 50.0);
            // A steady sine: crest factor sqrt 2, MTVV = a_w, VDV = A (3T/8)^1/4.
            // The response cut at Nyquist rings before the record's end: by
            // 1.5 % of the amplitude in the last samples at 31.5 Hz.
            assert!(
                (e.crest_factor / 2f64.sqrt() - 1.0).abs() < 0.02,
                "{}",
                e.crest_factor
            );
            assert!((e.mtvv_ratio - 1.0).abs() < 0.01, "{}", e.mtvv_ratio);
            let vdv = factor * 2.0 * (3.0 * e.duration / 8.0).powf(0.25);
            assert!((e.vdv / vdv - 1.0).abs() < 0.005, "{} against {vdv}", e.vdv);
            assert!(e.basic_method_valid && !e.additional_methods_advised());
        }
    }

    #[test]
    fn a_shock_needs_the_additional_methods() {
        let mut signal = sine(4.0, 0.05, 60.0);
        signal[3000] += 30.0;
        let e = Exposure::assess(&signal, 100.0, 500, &HealthParams::default()).unwrap();
        assert!(e.crest_factor > BASIC_CREST_LIMIT, "{}", e.crest_factor);
        assert!(!e.basic_method_valid && e.additional_methods_advised());
        assert!(e.mtvv_ratio > 1.5);
    }

    #[test]
    fn the_daily_exposure_scales_as_annex_b_says() {
        let signal = sine(5.0, 1.0, 60.0);
        let mut params = HealthParams::default();
        let e = Exposure::assess(&signal, 100.0, 500, &params).unwrap();
        // Driving exactly the hours to the zone puts A(8) on its edge.
        params.daily_hours = e.caution_hours;
        let edge = Exposure::assess(&signal, 100.0, 500, &params).unwrap();
        assert!((edge.a8 - CAUTION_AW.0).abs() < 1e-9);
        params.daily_hours = e.caution_hours_vdv;
        let edge = Exposure::assess(&signal, 100.0, 500, &params).unwrap();
        assert!((edge.vdv_daily - CAUTION_VDV.0).abs() < 1e-9);
        params.daily_hours = 8.0;
        let day = Exposure::assess(&signal, 100.0, 500, &params).unwrap();
        assert_eq!(day.a8, day.a_w);
        assert_eq!(day.zone, Zone::Caution, "a_w {} at 8 h", day.a_w);
        params.daily_hours = 0.1;
        let short = Exposure::assess(&signal, 100.0, 500, &params).unwrap();
        assert_eq!(short.zone, Zone::Below);
    }

    #[test]
    fn comfort_bands_overlap_as_annex_c_has_them() {
        assert_eq!(comfort(0.2), "not uncomfortable");
        assert_eq!(
            comfort(0.55),
            "a little uncomfortable / fairly uncomfortable"
        );
        assert_eq!(comfort(3.0), "extremely uncomfortable");
    }

    #[test]
    fn bad_signals_are_errors() {
        let p = HealthParams::default();
        assert!(
            Exposure::assess(&[0.0; 50], 100.0, 0, &p).is_err(),
            "shorter than 1 s"
        );
        let mut nan = vec![0.0; 500];
        nan[7] = f64::NAN;
        assert!(
            Exposure::assess(&nan, 100.0, 0, &p)
                .unwrap_err()
                .to_string()
                .contains("sample 7")
        );
        assert!(Exposure::assess(&[0.0; 500], 0.0, 0, &p).is_err());
    }
}
