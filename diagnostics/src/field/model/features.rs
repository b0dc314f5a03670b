//! The features of a recording: each corner's transmissibility from wheel
//! to body, averaged in frequency bands, and each wheel's own spectrum.

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};

use crate::field::model::CORNERS;
use crate::kernel::signal::transmissibility::{self, WelchParams};

/// The features: each corner's transmissibility, averaged in bands.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeatureParams {
    pub welch: WelchParams,
    /// Frequency bands, Hz, each `[low, high]`: around the body modes
    /// (about 1-2 Hz), between them and wheel hop, and around wheel hop
    /// (about 10 Hz), spaced evenly on a log scale.
    pub bands: Vec<[f64; 2]>,
    /// Whether each wheel's own spectrum, relative to the four wheels'
    /// mean, is a feature too. The transmissibility from wheel to body does
    /// not see the tyre, which lies below the wheel; the tyre sets where
    /// the wheel hops. The road's level is common to the wheels and cancels
    /// in the comparison.
    #[serde(default)]
    pub wheel_spectra: bool,
}

impl Default for FeatureParams {
    fn default() -> Self {
        let edges = [0.6, 1.0, 1.6, 2.5, 4.0, 6.3, 10.0, 16.0, 25.0];
        FeatureParams {
            welch: WelchParams::default(),
            bands: edges.windows(2).map(|w| [w[0], w[1]]).collect(),
            wheel_spectra: true,
        }
    }
}

impl FeatureParams {
    pub fn check(&self, sample_rate: f64) -> Result<()> {
        let resolution = sample_rate / self.welch.segment as f64;
        if self.bands.is_empty() {
            bail!("features.bands is empty");
        }
        for &[low, high] in &self.bands {
            if !(low.is_finite() && high.is_finite() && low > 0.0 && high <= sample_rate / 2.0) {
                bail!(
                    "features.bands [{low}, {high}] Hz must lie in (0, {}] Hz",
                    sample_rate / 2.0
                );
            }
            if high - low < resolution {
                bail!(
                    "features.bands [{low}, {high}] Hz is narrower than the spectra's \
                     resolution of {resolution} Hz"
                );
            }
        }
        Ok(())
    }

    /// One name per feature: the transmissibility corner by corner
    /// (`t1_...`), then the wheel spectra (`w1_...`) if any.
    pub fn names(&self) -> Vec<String> {
        let kinds: &[char] = if self.wheel_spectra {
            &['t', 'w']
        } else {
            &['t']
        };
        kinds
            .iter()
            .flat_map(|kind| {
                (1..=CORNERS).flat_map(move |c| {
                    self.bands
                        .iter()
                        .map(move |[low, high]| format!("{kind}{c}_{low}-{high}Hz"))
                })
            })
            .collect()
    }

    /// Where corner `corner`'s (1-4) features lie among them all.
    pub fn of_corner(&self, corner: usize) -> Vec<usize> {
        let bands = self.bands.len();
        let own = (corner - 1) * bands..corner * bands;
        let wheel = own.clone().map(|i| i + CORNERS * bands);
        own.chain(wheel.filter(|_| self.wheel_spectra)).collect()
    }

    /// Each corner's transmissibility from wheel to body.
    pub fn curves(&self, channels: &[Vec<f64>], rate: f64) -> Result<Vec<transmissibility::Curve>> {
        (0..CORNERS)
            .map(|c| {
                transmissibility::estimate(&channels[CORNERS + c], &channels[c], rate, &self.welch)
                    .with_context(|| format!("corner {}", c + 1))
            })
            .collect()
    }

    /// The road's level as the car's own sensors feel it: log10 of the
    /// wheels' acceleration power across the bands, (m/s2)^2/Hz, averaged
    /// over the four wheels. The features leave it out (each wheel is
    /// compared with its peers); a car's baseline, whose dampers may work
    /// otherwise on a rougher road, needs it.
    pub fn level(&self, curves: &[transmissibility::Curve]) -> Result<f64> {
        let low = self
            .bands
            .iter()
            .map(|b| b[0])
            .fold(f64::INFINITY, f64::min);
        let high = self.bands.iter().map(|b| b[1]).fold(0.0, f64::max);
        let mut sum = 0.0;
        for curve in curves {
            sum += curve.input_band_mean(low, high)?.max(1e-300).log10();
        }
        Ok(sum / curves.len() as f64)
    }

    /// log10 of each band's mean transmissibility, corner by corner.
    pub fn extract(&self, channels: &[Vec<f64>], rate: f64) -> Result<Vec<f64>> {
        self.of_curves(&self.curves(channels, rate)?)
    }

    /// The features of the corners' `curves`.
    pub fn of_curves(&self, curves: &[transmissibility::Curve]) -> Result<Vec<f64>> {
        let mut features = Vec::with_capacity(self.names().len());
        for curve in curves {
            for &[low, high] in &self.bands {
                // A silent band (no input there) is the floor, not -inf.
                features.push(curve.band_mean(low, high)?.max(1e-12).log10());
            }
        }
        if self.wheel_spectra {
            let mut wheels = Vec::with_capacity(CORNERS * self.bands.len());
            for curve in curves {
                for &[low, high] in &self.bands {
                    wheels.push(curve.input_band_mean(low, high)?.max(1e-300).log10());
                }
            }
            let bands = self.bands.len();
            for i in 0..wheels.len() {
                let band = i % bands;
                let mean =
                    (0..CORNERS).map(|c| wheels[c * bands + band]).sum::<f64>() / CORNERS as f64;
                features.push(wheels[i] - mean);
            }
        }
        Ok(features)
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::field::model::Sensors;
    use crate::field::model::sensors::tests::{noise, recording};

    #[test]
    fn a_body_that_moves_as_its_wheel_times_g_has_log_g_in_every_band() {
        let gain = [0.5, 1.0, 2.0, 0.25];
        let series = recording(100.0, 60.0, gain);
        let sensors = Sensors::default();
        let channels = sensors.analysed(&series).unwrap();
        assert_eq!(channels.len(), 8);
        assert_eq!(channels[0].len(), 5800, "60 s less 2 s of settling");
        let p = transmissibility_only();
        let features = p.extract(&channels, 100.0).unwrap();
        assert_eq!(features.len(), p.names().len());
        assert_eq!(p.names()[9], "t2_1-1.6Hz");
        for (i, f) in features.iter().enumerate() {
            let want = gain[i / p.bands.len()].log10();
            assert!((f - want).abs() < 1e-9, "{}: {f} vs {want}", p.names()[i]);
        }
    }

    pub(in crate::field::model) fn transmissibility_only() -> FeatureParams {
        FeatureParams {
            wheel_spectra: false,
            ..FeatureParams::default()
        }
    }

    #[test]
    fn a_wheel_that_moves_twice_as_much_has_four_times_the_power_of_its_peers() {
        // One road under every wheel, each wheel scaled by its own factor.
        let scale = [1.0, 2.0, 1.0, 1.0];
        let road = noise(6000, 9);
        let sensors = Sensors::default();
        let mut channels: Vec<Vec<f64>> = (0..CORNERS).map(|_| road.clone()).collect();
        channels.extend(scale.map(|s| road.iter().map(|r| s * r).collect::<Vec<_>>()));
        let p = FeatureParams::default();
        let features = p.extract(&channels, sensors.sample_rate).unwrap();
        let names = p.names();
        assert_eq!(features.len(), 2 * CORNERS * p.bands.len());
        assert_eq!(names[CORNERS * p.bands.len()], "w1_0.6-1Hz");
        // log10 of the power, less the four wheels' mean: 2 log10(s) - 0.15.
        let mean = scale.iter().map(|s| 2.0 * s.log10()).sum::<f64>() / 4.0;
        for (c, s) in scale.iter().enumerate() {
            for b in 0..p.bands.len() {
                let i = CORNERS * p.bands.len() + c * p.bands.len() + b;
                let want = 2.0 * s.log10() - mean;
                assert!(
                    (features[i] - want).abs() < 1e-9,
                    "{}: {} vs {want}",
                    names[i],
                    features[i]
                );
            }
        }
        assert_eq!(
            p.of_corner(2),
            [8, 9, 10, 11, 12, 13, 14, 15, 40, 41, 42, 43, 44, 45, 46, 47]
        );
    }
}
