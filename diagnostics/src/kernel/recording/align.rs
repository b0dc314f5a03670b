//! Channels of their own time bases brought onto one. An acceleration must
//! be sampled evenly, at the model's rate or faster: a faster one is
//! band-limited and resampled, a slower one lacks the band the features
//! need. The speed, which a bus logs at 10-50 Hz, is interpolated.

use anyhow::{Result, bail};

use crate::kernel::signal::series::TimeSeries;

/// A recorded channel taken as one of the model's, in SI units.
#[derive(Clone, Debug)]
pub struct Taken {
    /// The model's name for it.
    pub model: String,
    /// The recording's.
    pub name: String,
    pub time: Vec<f64>,
    pub values: Vec<f64>,
}

/// An evenly sampled channel: its first time, its interval, and its
/// samples with NaN where its time base has a gap.
struct Even {
    start: f64,
    step: f64,
    values: Vec<f64>,
}

/// A time base's intervals may stray from its own by this share of it.
const JITTER: f64 = 0.01;
/// The speed's time base has a gap where an interval exceeds its typical
/// one this many times.
const SPEED_GAP: f64 = 3.0;

/// `accelerations` and `speed` (under its recorded name) on one time base at
/// `rate` Hz, or at the slowest acceleration's own rate when none.
pub fn onto_one_base(
    accelerations: &[Taken],
    speed: Option<&Taken>,
    rate: Option<f64>,
) -> Result<TimeSeries> {
    let even: Vec<Even> = accelerations.iter().map(even).collect::<Result<_>>()?;
    let Some(latest) = even.iter().map(|e| e.start).reduce(f64::max) else {
        bail!("no acceleration channel to read");
    };
    // Rounded: a rate read off a time base carries its rounding.
    let rate = rate.unwrap_or_else(|| {
        let slowest = even
            .iter()
            .map(|e| 1.0 / e.step)
            .fold(f64::INFINITY, f64::min);
        (slowest * 1e6).round() / 1e6
    });
    let mut columns = Vec::new();
    for (taken, e) in accelerations.iter().zip(&even) {
        columns.push(on_grid(taken, e, latest, rate)?);
    }
    let len = columns.iter().map(Vec::len).min().unwrap_or(0);
    let mut time: Vec<f64> = (0..len).map(|j| latest + j as f64 / rate).collect();
    let mut channels: Vec<(String, Vec<f64>)> = accelerations
        .iter()
        .zip(columns)
        .map(|(t, mut c)| {
            c.truncate(len);
            (t.model.clone(), c)
        })
        .collect();
    if let Some(speed) = speed {
        let (covered, values) = interpolated(speed, &time)?;
        time = time[covered.clone()].to_vec();
        for (_, c) in &mut channels {
            *c = c[covered.clone()].to_vec();
        }
        channels.push((speed.name.clone(), values));
    }
    if time.len() < 2 {
        bail!("the channels share fewer than two samples of time");
    }
    Ok(TimeSeries { time, channels })
}

/// `taken` as an even time base, with NaN in its gaps; one that is not
/// increasing, or whose samples stray off its interval, is refused.
fn even(taken: &Taken) -> Result<Even> {
    let name = &taken.name;
    let t = &taken.time;
    if t.len() < 2 {
        bail!("'{name}' has fewer than two samples");
    }
    if let Some(at) = not_increasing(t) {
        bail!(
            "'{name}' is not sampled at a constant interval: its time goes back or repeats at t = {at} s"
        );
    }
    let step = typical_interval(t);
    let mut values = vec![taken.values[0]];
    for (w, v) in t.windows(2).zip(&taken.values[1..]) {
        let k = (w[1] - w[0]) / step;
        if (k - k.round()).abs() > JITTER {
            bail!(
                "'{name}' is not sampled at a constant interval: {step} s, but a sample lies at t = {} s",
                w[1]
            );
        }
        // A whole number of intervals more than one: samples missed.
        values.extend(std::iter::repeat_n(f64::NAN, k.round() as usize - 1));
        values.push(*v);
    }
    Ok(Even {
        start: t[0],
        step,
        values,
    })
}

/// Where times `t` first fail to increase (or are not numbers).
fn not_increasing(t: &[f64]) -> Option<f64> {
    t.windows(2)
        .find(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        .map(|w| w[0])
}

/// The median interval of increasing times `t`.
fn typical_interval(t: &[f64]) -> f64 {
    let mut d: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    d.sort_by(f64::total_cmp);
    d[d.len() / 2]
}

/// `e`'s samples on the grid from `start` at `rate` Hz: as they are at the
/// model's rate, band-limited and resampled from a faster one.
fn on_grid(taken: &Taken, e: &Even, start: f64, rate: f64) -> Result<Vec<f64>> {
    let name = &taken.name;
    let own = 1.0 / e.step;
    if own < rate * (1.0 - 1e-6) {
        // Rounded: a rate read off a time base carries its rounding.
        let own = (own * 1e6).round() / 1e6;
        bail!(
            "'{name}' is sampled at {own} Hz, below the model's {rate} Hz (a faster one is resampled)"
        );
    }
    let skip = (start - e.start) / e.step;
    if (skip - skip.round()).abs() > JITTER {
        bail!(
            "'{name}' is sampled at t = {} s + k {} s, off the other channels' time base from t = {start} s: they must be logged on one clock",
            e.start,
            e.step
        );
    }
    let values = &e.values[skip.round() as usize..];
    if (own / rate - 1.0).abs() < 1e-6 {
        return Ok(values.to_vec());
    }
    let filled = filled(values);
    let series = TimeSeries {
        time: (0..values.len())
            .map(|i| start + i as f64 * e.step)
            .collect(),
        channels: vec![(taken.model.clone(), filled)],
    };
    let mut resampled = series.resampled(rate)?.channels.remove(0).1;
    // Every new sample within one old interval of a missed one is missed.
    let per_old = rate * e.step;
    for i in (0..values.len()).filter(|&i| values[i].is_nan()) {
        let from = ((i as f64 - 1.0) * per_old).ceil().max(0.0) as usize;
        let to = ((i as f64 + 1.0) * per_old).floor() as usize;
        for x in resampled.iter_mut().take(to + 1).skip(from) {
            *x = f64::NAN;
        }
    }
    Ok(resampled)
}

/// `values` with each run of NaN drawn as the line between its neighbours
/// (held at the ends), for a transform that needs numbers throughout; the
/// run is marked missed again after it.
fn filled(values: &[f64]) -> Vec<f64> {
    let known: Vec<usize> = (0..values.len())
        .filter(|&i| values[i].is_finite())
        .collect();
    if known.is_empty() {
        return vec![0.0; values.len()];
    }
    let mut out = values.to_vec();
    let mut next = 0;
    for (i, x) in out.iter_mut().enumerate() {
        while next < known.len() && known[next] < i {
            next += 1;
        }
        if x.is_finite() {
            continue;
        }
        *x = match (next.checked_sub(1).map(|p| known[p]), known.get(next)) {
            (Some(a), Some(&b)) => {
                let w = (i - a) as f64 / (b - a) as f64;
                values[a] + w * (values[b] - values[a])
            }
            (Some(a), None) => values[a],
            (None, Some(&b)) => values[b],
            (None, None) => unreachable!("some sample is known"),
        };
    }
    out
}

/// The speed at `time`, linear between its samples and held for one of its
/// own intervals beyond its ends, and which of `time` it covers; NaN in a
/// gap of its time base.
fn interpolated(speed: &Taken, time: &[f64]) -> Result<(std::ops::Range<usize>, Vec<f64>)> {
    let name = &speed.name;
    let (t, v) = (&speed.time, &speed.values);
    if let Some(at) = not_increasing(t) {
        bail!("the speed '{name}' has a time that goes back or repeats at t = {at} s");
    }
    let step = if t.len() > 1 {
        typical_interval(t)
    } else {
        0.0
    };
    let (first, last) = (t[0] - step, t[t.len() - 1] + step);
    let from = time.iter().position(|&x| x >= first).unwrap_or(time.len());
    let to = time.iter().rposition(|&x| x <= last).map_or(0, |i| i + 1);
    if from >= to {
        bail!(
            "the speed '{name}' covers t = {}-{} s, none of the accelerations' {}-{} s",
            t[0],
            t[t.len() - 1],
            time.first().unwrap_or(&0.0),
            time.last().unwrap_or(&0.0)
        );
    }
    let mut k = 0;
    let values = time[from..to]
        .iter()
        .map(|&x| {
            while k + 1 < t.len() && t[k + 1] <= x {
                k += 1;
            }
            match (x < t[0], t.get(k + 1)) {
                (true, _) => v[0],
                (false, None) => v[k],
                (false, Some(&next)) if next - t[k] > SPEED_GAP * step => f64::NAN,
                (false, Some(&next)) => v[k] + (x - t[k]) / (next - t[k]) * (v[k + 1] - v[k]),
            }
        })
        .collect();
    Ok((from..to, values))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn taken(name: &str, rate: f64, start: f64, seconds: f64, f: impl Fn(f64) -> f64) -> Taken {
        let time: Vec<f64> = (0..(seconds * rate).round() as usize)
            .map(|i| start + i as f64 / rate)
            .collect();
        Taken {
            model: name.into(),
            name: name.into(),
            values: time.iter().map(|&t| f(t)).collect(),
            time,
        }
    }

    #[test]
    fn channels_of_their_own_rates_land_on_one_base() {
        use std::f64::consts::TAU;
        let wave = |t: f64| (TAU * 3.0 * t).sin();
        let fast = taken("a", 200.0, 0.0, 20.0, wave);
        let same = taken("b", 100.0, 0.5, 20.0, wave);
        let speed = taken("v", 20.0, 0.0, 30.0, |t| 10.0 + t);
        let s = onto_one_base(&[fast, same], Some(&speed), Some(100.0)).unwrap();
        assert_eq!(s.time[0], 0.5, "from the latest start");
        assert!((s.sample_rate().unwrap() - 100.0).abs() < 1e-9);
        let (a, b, v) = (&s.channels[0].1, &s.channels[1].1, &s.channels[2].1);
        assert_eq!(s.channels[2].0, "v");
        for i in [100, 500, 1500] {
            assert!((a[i] - b[i]).abs() < 1e-3, "{i}: {} {}", a[i], b[i]);
            assert!((v[i] - (10.0 + s.time[i])).abs() < 1e-9);
        }
    }

    #[test]
    fn a_gap_is_samples_missed_and_a_slower_or_stray_channel_is_refused() {
        let mut gappy = taken("a", 200.0, 0.0, 10.0, |t| t);
        gappy.time.drain(400..420);
        gappy.values.drain(400..420);
        let s = onto_one_base(&[gappy], None, Some(100.0)).unwrap();
        let x = &s.channels[0].1;
        assert!(x[200..210].iter().all(|v| v.is_nan()), "{:?}", &x[195..215]);
        assert!(x[190].is_finite() && x[215].is_finite());
        let slow = taken("a", 50.0, 0.0, 10.0, |t| t);
        let e = onto_one_base(&[slow], None, Some(100.0)).unwrap_err();
        assert!(
            e.to_string()
                .contains("sampled at 50 Hz, below the model's 100 Hz"),
            "{e}"
        );
        let stray = taken("b", 100.0, 0.003, 10.0, |t| t);
        let e = onto_one_base(
            &[taken("a", 100.0, 0.0, 10.0, |t| t), stray],
            None,
            Some(100.0),
        )
        .unwrap_err();
        assert!(e.to_string().contains("one clock"), "{e}");
        let mut jitter = taken("a", 100.0, 0.0, 10.0, |t| t);
        jitter.time[50] += 0.004;
        let e = onto_one_base(&[jitter], None, Some(100.0)).unwrap_err();
        assert!(e.to_string().contains("constant interval"), "{e}");
    }
}
