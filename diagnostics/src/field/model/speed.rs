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
