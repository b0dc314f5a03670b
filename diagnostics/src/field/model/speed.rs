//! The speed a drive was driven at, as the model reads it.

use anyhow::{Result, bail};
use serde::{Deserialize, Serialize};

/// A drive's speed as the model reads it, m/s: its mean over the part
/// analysed, which is an input of the model, and how low and high it went,
/// which must lie within the trained speeds. The spectra of a drive whose
/// speed changes are its segments' averaged; the transmissibility of each
/// segment is the car's whatever the road's spectrum at that speed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DriveSpeed {
    pub mean: f64,
    pub low: f64,
    pub high: f64,
}

impl From<f64> for DriveSpeed {
    /// A steady speed.
    fn from(v: f64) -> Self {
        DriveSpeed {
            mean: v,
            low: v,
            high: v,
        }
    }
}

impl DriveSpeed {
    /// The speed of logged `samples`, all finite. The mean is held within
    /// the samples' range: summed, a constant column's mean can round below
    /// its own value, and a steady drive is that speed.
    pub fn of_samples(samples: &[f64]) -> DriveSpeed {
        let (low, high) = samples
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        let mean = samples.iter().sum::<f64>() / samples.len() as f64;
        DriveSpeed {
            mean: mean.clamp(low, high),
            low,
            high,
        }
    }
}

pub(super) fn check_speed(s: DriveSpeed) -> Result<()> {
    if !([s.mean, s.low, s.high]
        .iter()
        .all(|v| v.is_finite() && *v > 0.0)
        && s.low <= s.mean
        && s.mean <= s.high)
    {
        match s.low == s.high {
            true => bail!("speed = {} m/s must be a positive number", s.mean),
            false => bail!(
                "speed = {} m/s, {}-{} m/s, must be positive numbers, the mean within the range",
                s.mean,
                s.low,
                s.high
            ),
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_steady_column_is_its_own_speed() {
        for v in [11.99, 12.0, 0.1, 33.3] {
            let steady = DriveSpeed::of_samples(&vec![v; 3000]);
            assert_eq!(steady, DriveSpeed::from(v));
            check_speed(steady).unwrap();
        }
        let changing = DriveSpeed::of_samples(&[10.0, 12.0, 14.0]);
        assert_eq!(
            (changing.mean, changing.low, changing.high),
            (12.0, 10.0, 14.0)
        );
    }
}
