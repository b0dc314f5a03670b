//! Sensor faults told from suspension faults: a channel with missing
//! samples, one that is dead (zero, or noise without the car's motion),
//! stuck, saturated, or whose gain is off. Each test rests on what the car
//! cannot do: the body is rigid, so its four corners' accelerations obey
//! one linear relation whatever the suspension; below wheel hop every wheel
//! follows its road, and the four tracks of one road have one spectrum.

use anyhow::Result;
use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};

use crate::kernel::signal::transmissibility::{self, WelchParams};

/// What is wrong with a channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// Samples that are not numbers (empty cells, NaN).
    Missing,
    /// Zero throughout, or noise that carries none of the car's motion.
    Dead,
    /// One value held for a second or more.
    Stuck,
    /// Clipped at the ends of its range.
    Saturated,
    /// A gain off by more than a factor of sqrt(2) against what the other
    /// channels say it must be.
    Gain,
}

/// A channel that cannot be trusted, and why.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorFault {
    pub channel: String,
    pub kind: Kind,
    pub why: String,
}

/// The tests' limits, with the reason for each.
const STUCK_SECONDS: f64 = 1.0;
/// A share of samples at the very top or bottom of the range; a live
/// signal reaches its extremes once each.
const CLIPPED_SHARE: f64 = 0.005;
/// Spectral flatness (geometric over arithmetic mean of the spectrum,
/// 0.5-40 Hz) above which a channel is white noise: a car's motion spans
/// decades across that band, a Welch estimate of white noise is near 1.
const NOISE_FLATNESS: f64 = 0.7;
/// A gain off by this factor of power (a factor of sqrt(2) in amplitude).
const GAIN_POWER: f64 = 2.0;
/// The band the body modes and the road's long waves drive, Hz, well
/// above sensor noise and below wheel hop.
const LOW_BAND: (f64, f64) = (0.6, 4.0);
/// Bands from the body modes to above wheel hop, Hz: a gain scales them
/// all alike, a tyre that no longer holds the wheel to the road does not.
const BANDS: [f64; 9] = [0.6, 1.0, 1.6, 2.5, 4.0, 6.3, 10.0, 16.0, 25.0];
/// Bands in which a wheel with a gain may not stand apart from its axle
/// partner: the tracks' longest waves differ between left and right, and a
/// tyre fault at the partner moves the partner's wheel hop.
const BANDS_APART: usize = 2;
/// How far apart a gain's band ratios below wheel hop may lie, in power:
/// the tracks' own differences. A wheel whose tyre no longer holds it to
/// the road falls by decades from band to band there.
const SPREAD_POWER: f64 = 4.0;

/// The first fault found among `body` (corners 1-4) and `wheel` (corners
/// 1-4) channels sampled at `rate` Hz, or none. `names` are the channels'
/// names, body first.
pub fn check(names: &[String], channels: &[Vec<f64>], rate: f64) -> Result<Option<SensorFault>> {
    let fault = |(i, kind, why): (usize, Kind, String)| SensorFault {
        channel: names[i].clone(),
        kind,
        why,
    };
    if let Some(found) = channels
        .iter()
        .enumerate()
        .find_map(|(i, x)| in_samples(x, rate).map(|(kind, why)| (i, kind, why)))
    {
        return Ok(Some(fault(found)));
    }
    let welch = WelchParams::default();
    let spectra: Vec<transmissibility::Curve> = channels
        .iter()
        .map(|x| transmissibility::estimate(x, x, rate, &welch))
        .collect::<Result<_>>()?;
    for (i, s) in spectra.iter().enumerate() {
        let flat = flatness(s, 0.5, 40.0_f64.min(0.5 * rate));
        if flat > NOISE_FLATNESS {
            let why = format!("it holds white noise alone (spectral flatness {flat:.2})");
            return Ok(Some(fault((i, Kind::Dead, why))));
        }
    }
    let corners = channels.len() / 2;
    if let Some((j, gain)) = body_gain(&channels[..corners], rate)? {
        let why = format!("its gain is {gain:.2} times what the body's other corners say");
        return Ok(Some(fault((j, Kind::Gain, why))));
    }
    Ok(wheel_gain(&spectra[corners..])?.map(|(c, why)| fault((corners + c, Kind::Gain, why))))
}

/// A fault that one channel's samples show alone: samples that are not
/// numbers, zero throughout, clipped at its extremes, or stuck at one value.
fn in_samples(x: &[f64], rate: f64) -> Option<(Kind, String)> {
    let missing = x.iter().filter(|v| !v.is_finite()).count();
    if missing > 0 {
        return Some((Kind::Missing, format!("{missing} samples are not numbers")));
    }
    if x.iter().all(|v| *v == 0.0) {
        return Some((Kind::Dead, "it reads zero throughout".into()));
    }
    let (low, high) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let at_ends = x.iter().filter(|v| **v == low || **v == high).count();
    if at_ends as f64 > CLIPPED_SHARE * x.len() as f64 && at_ends > 4 {
        let why = format!("{at_ends} samples sit at its extremes {low} and {high}");
        return Some((Kind::Saturated, why));
    }
    let run = longest_run(x);
    if run as f64 >= STUCK_SECONDS * rate {
        let why = format!("it holds one value for {:.1} s", run as f64 / rate);
        return Some((Kind::Stuck, why));
    }
    None
}

/// A wheel sensor whose power below wheel hop stands apart from the other
/// wheels', scaled alike in every band against its axle partner: its
/// index among `wheels` (the wheel channels' spectra) and why.
fn wheel_gain(wheels: &[transmissibility::Curve]) -> Result<Option<(usize, String)>> {
    let low: Vec<f64> = wheels
        .iter()
        .map(|s| s.input_band_mean(LOW_BAND.0, LOW_BAND.1))
        .collect::<Result<_>>()?;
    let mut sorted = low.clone();
    sorted.sort_by(f64::total_cmp);
    let median = 0.5 * (sorted[1] + sorted[2]);
    for (c, p) in low.iter().enumerate() {
        let ratio = p / median;
        let partner = &wheels[c ^ 1];
        if !(1.0 / GAIN_POWER..=GAIN_POWER).contains(&ratio)
            && scaled_alike(&wheels[c], partner, ratio > 1.0)?
        {
            let why = format!(
                "below wheel hop it moves {:.2} times as much as the other wheels, which all follow one road",
                ratio.sqrt()
            );
            return Ok(Some((c, why)));
        }
    }
    Ok(None)
}

/// Whether `wheel`'s spectrum is its axle partner's scaled by a factor of
/// power beyond [`GAIN_POWER`] (`up`: above it, else below), in all bands
/// but [`BANDS_APART`], and by one factor within [`SPREAD_POWER`] below
/// wheel hop: the mark of a gain, where a tyre fault moves power between
/// bands. Around and above wheel hop a fault at either corner may move
/// the ratio; below it both wheels follow their road.
fn scaled_alike(
    wheel: &transmissibility::Curve,
    partner: &transmissibility::Curve,
    up: bool,
) -> Result<bool> {
    let (mut beyond, mut below_hop) = (0, Vec::new());
    for w in BANDS.windows(2) {
        let ratio = wheel.input_band_mean(w[0], w[1])? / partner.input_band_mean(w[0], w[1])?;
        if (up && ratio > GAIN_POWER) || (!up && ratio < 1.0 / GAIN_POWER) {
            beyond += 1;
        }
        if w[1] <= LOW_BAND.1 {
            below_hop.push(ratio);
        }
    }
    let (low, high) = below_hop
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(a, b), r| (a.min(*r), b.max(*r)));
    Ok(beyond + BANDS_APART >= BANDS.len() - 1 && high <= SPREAD_POWER * low)
}

/// The longest run of one value, samples.
fn longest_run(x: &[f64]) -> usize {
    let (mut best, mut run) = (1, 1);
    for w in x.windows(2) {
        run = if w[0] == w[1] { run + 1 } else { 1 };
        best = best.max(run);
    }
    best
}

/// Geometric over arithmetic mean of the spectrum in `[low, high]` Hz.
fn flatness(s: &transmissibility::Curve, low: f64, high: f64) -> f64 {
    let power: Vec<f64> = s
        .frequency
        .iter()
        .zip(&s.input_power)
        .filter(|(f, _)| **f >= low && **f <= high)
        .map(|(_, p)| p.max(1e-300))
        .collect();
    let n = power.len() as f64;
    let log_mean = power.iter().map(|p| p.ln()).sum::<f64>() / n;
    log_mean.exp() / (power.iter().sum::<f64>() / n)
}

/// A body channel whose gain is off: the rigid body's corners obey
/// a1 - a2 - a3 + a4 = 0 (corners at x = a, a, -b, -b and l = -c, d, -c,
/// d), so with one channel scaled by g the others fix 1 / g. The channel
/// whose rescaling leaves by far the smallest residual, in the band the
/// body moves in, with g beyond sqrt(2) either way, and its g.
fn body_gain(body: &[Vec<f64>], rate: f64) -> Result<Option<(usize, f64)>> {
    const W: [f64; 4] = [1.0, -1.0, -1.0, 1.0];
    let band: Vec<Vec<f64>> = body
        .iter()
        .map(|x| band_pass(x, rate, LOW_BAND))
        .collect::<Result<_>>()?;
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let n = band[0].len();
    let residual: Vec<f64> = (0..n)
        .map(|t| (0..4).map(|i| W[i] * band[i][t]).sum())
        .collect();
    let plain = dot(&residual, &residual);
    let signal = band.iter().map(|x| dot(x, x)).sum::<f64>() / 4.0;
    // Healthy, the residual is sensor noise: well below the signal.
    if plain < 0.05 * signal {
        return Ok(None);
    }
    let mut best: Option<(usize, f64, f64)> = None;
    for j in 0..4 {
        let v: Vec<f64> = band[j].iter().map(|x| W[j] * x).collect();
        let u: Vec<f64> = residual.iter().zip(&v).map(|(r, v)| r - v).collect();
        let vv = dot(&v, &v);
        if vv == 0.0 {
            continue;
        }
        let h = -dot(&u, &v) / vv;
        let left = dot(&u, &u) + 2.0 * h * dot(&u, &v) + h * h * vv;
        if best.is_none_or(|b| left < b.1) {
            best = Some((j, left, h));
        }
    }
    Ok(best.and_then(|(j, left, h)| {
        let gain = 1.0 / h;
        let off = !(1.0 / GAIN_POWER.sqrt()..=GAIN_POWER.sqrt()).contains(&gain);
        (off && left < 0.2 * plain && gain.is_finite()).then_some((j, gain))
    }))
}

/// `x` with every frequency outside `band` (Hz) removed.
fn band_pass(x: &[f64], rate: f64, band: (f64, f64)) -> Result<Vec<f64>> {
    let n = x.len();
    let mut planner = RealFftPlanner::<f64>::new();
    let forward = planner.plan_fft_forward(n);
    let inverse = planner.plan_fft_inverse(n);
    let mut input = x.to_vec();
    let mut spectrum = forward.make_output_vec();
    forward.process(&mut input, &mut spectrum)?;
    for (k, c) in spectrum.iter_mut().enumerate() {
        let f = k as f64 * rate / n as f64;
        if f < band.0 || f > band.1 {
            *c = realfft::num_complex::Complex::new(0.0, 0.0);
        }
    }
    let mut out = inverse.make_output_vec();
    inverse.process(&mut spectrum, &mut out)?;
    Ok(out.into_iter().map(|v| v / n as f64).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    use std::f64::consts::TAU;

    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// An injected fault: what it is, how it edits a channel, what it reads as.
    type Case<'a> = (&'a str, &'a dyn Fn(&mut Vec<f64>), Kind);

    const RATE: f64 = 100.0;
    const N: usize = 6000;

    /// A sum of sinusoids from 0.5 to `top` Hz with random phases.
    fn motion(rng: &mut ChaCha8Rng, top: f64) -> Vec<f64> {
        let lines: Vec<(f64, f64)> = (0..60)
            .map(|k| {
                (
                    0.5 + (top - 0.5) * k as f64 / 60.0,
                    rng.random::<f64>() * TAU,
                )
            })
            .collect();
        (0..N)
            .map(|i| {
                let t = i as f64 / RATE;
                lines
                    .iter()
                    .map(|(f, p)| (TAU * f * t + p).sin() / f)
                    .sum::<f64>()
                    * 0.05
            })
            .collect()
    }

    /// A rigid body on four corners (Table 1's lever arms) and four wheels
    /// on tracks of one spectrum, each channel with a little sensor noise.
    fn car(seed: u64) -> (Vec<String>, Vec<Vec<f64>>) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (heave, pitch, roll) = (
            motion(&mut rng, 4.0),
            motion(&mut rng, 4.0),
            motion(&mut rng, 4.0),
        );
        let (x, l) = ([1.2, 1.2, -1.4, -1.4], [-0.7, 0.8, -0.7, 0.8]);
        let mut channels: Vec<Vec<f64>> = (0..4)
            .map(|c| {
                (0..N)
                    .map(|i| heave[i] + x[c] * pitch[i] + l[c] * roll[i])
                    .collect()
            })
            .collect();
        channels.extend((0..4).map(|_| motion(&mut rng, 20.0)));
        for (k, ch) in channels.iter_mut().enumerate() {
            let noise =
                crate::kernel::signal::noise::add_noise(&vec![0.0; N], 0.01, seed * 10 + k as u64);
            ch.iter_mut().zip(noise).for_each(|(v, n)| *v += n);
        }
        let names = ["acc_corner", "acc_wheel"]
            .iter()
            .flat_map(|p| (1..=4).map(move |i| format!("{p}{i}")))
            .collect();
        (names, channels)
    }

    fn found(edit: &dyn Fn(&mut Vec<f64>), channel: usize) -> Option<SensorFault> {
        let (names, mut channels) = car(3);
        edit(&mut channels[channel]);
        check(&names, &channels, RATE).unwrap()
    }

    #[test]
    fn sound_sensors_pass() {
        for seed in 0..4 {
            let (names, channels) = car(seed);
            assert_eq!(check(&names, &channels, RATE).unwrap(), None, "seed {seed}");
        }
    }

    /// `x` with its motion in `band` (Hz) scaled by `gain`.
    fn scale_band(x: &mut [f64], band: (f64, f64), gain: f64) {
        let part = band_pass(x, RATE, band).unwrap();
        x.iter_mut()
            .zip(part)
            .for_each(|(v, p)| *v += (gain - 1.0) * p);
    }

    #[test]
    fn a_wheel_with_a_gain_is_found_though_a_fault_moves_a_hop_band() {
        // The channel whose hop a fault moves, the band (Hz) and how; the
        // wheel with the gain, and the gain.
        let cases = [
            // The partner's tyre fault: its wheel hop a tenth as strong,
            // where the halved wheel then moves more than it.
            (5, (10.0, 50.0), 0.1, 4, 0.5),
            // A weak damper of its own lets the wheel hop more.
            (5, (6.0, 16.0), 3.0, 5, 2.0),
        ];
        for (hop, band, scale, wheel, gain) in cases {
            let (names, mut channels) = car(3);
            scale_band(&mut channels[hop], band, scale);
            channels[wheel].iter_mut().for_each(|v| *v *= gain);
            let fault = check(&names, &channels, RATE).unwrap().expect("found");
            assert_eq!(
                (fault.kind, fault.channel.as_str()),
                (Kind::Gain, names[wheel].as_str())
            );
        }
    }

    #[test]
    fn a_wheel_off_its_road_is_not_a_gain() {
        // A tyre that no longer holds the wheel to the road: it moves less
        // than its peers below wheel hop, and ever less above.
        let (names, mut channels) = car(3);
        scale_band(&mut channels[6], (0.0, 2.5), 0.6);
        scale_band(&mut channels[6], (2.5, 6.3), 0.2);
        scale_band(&mut channels[6], (6.3, 50.0), 0.03);
        let fault = check(&names, &channels, RATE).unwrap();
        assert!(
            fault.as_ref().is_none_or(|f| f.kind != Kind::Gain),
            "{fault:?}"
        );
    }

    #[test]
    fn every_kind_is_named_on_its_channel() {
        let cases: [Case; 7] = [
            ("missing", &|x| x[100..160].fill(f64::NAN), Kind::Missing),
            ("zero", &|x| x.fill(0.0), Kind::Dead),
            (
                "noise",
                &|x| *x = crate::kernel::signal::noise::add_noise(&vec![0.0; N], 0.02, 99),
                Kind::Dead,
            ),
            (
                "stuck",
                &|x| {
                    let v = x[2000];
                    x[2000..].fill(v)
                },
                Kind::Stuck,
            ),
            (
                "clipped",
                &|x| {
                    let top = 0.3 * x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                    x.iter_mut().for_each(|v| *v = v.clamp(-top, top))
                },
                Kind::Saturated,
            ),
            (
                "doubled",
                &|x| x.iter_mut().for_each(|v| *v *= 2.0),
                Kind::Gain,
            ),
            (
                "halved",
                &|x| x.iter_mut().for_each(|v| *v *= 0.5),
                Kind::Gain,
            ),
        ];
        for (what, edit, kind) in cases {
            for channel in 0..8 {
                let fault = found(edit, channel)
                    .unwrap_or_else(|| panic!("{what} on {channel}: not found"));
                assert_eq!(
                    (fault.kind, fault.channel.as_str()),
                    (kind, car(3).0[channel].as_str()),
                    "{what}: {fault:?}"
                );
            }
        }
    }
}
