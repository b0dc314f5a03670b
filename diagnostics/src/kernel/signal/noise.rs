//! Simulated accelerometer noise, added by the diagnostics (not the FMU) so
//! that every window differs as real measurements do, reproducible by seed.

use anyhow::{Result, bail};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use rand_xoshiro::SplitMix64;
use rand_xoshiro::rand_core::Rng;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Noise {
    /// White Gaussian noise, r.m.s. in the channel's unit. The default,
    /// 0.01 m/s2, is the noise floor of an ordinary MEMS accelerometer
    /// (about 100-300 ug/sqrt(Hz)) over the 50 Hz band of 100 Hz sampling.
    pub rms: f64,
    pub seed: u64,
}

impl Noise {
    pub fn check(&self) -> Result<()> {
        if !(self.rms.is_finite() && self.rms >= 0.0) {
            bail!("noise.rms = {} must be finite and >= 0", self.rms);
        }
        Ok(())
    }

    /// `channels`, each with its own noise: channel i's drawn from the
    /// i-th seed of [`seeds`]`(self.seed)`.
    pub fn on_channels<'a>(&self, channels: impl IntoIterator<Item = &'a [f64]>) -> Vec<Vec<f64>> {
        channels
            .into_iter()
            .zip(seeds(self.seed))
            .map(|(channel, seed)| add_noise(channel, self.rms, seed))
            .collect()
    }
}

/// Independent seeds for a list of runs, drawn from `seed` by splitmix64:
/// run i gets the i-th draw whatever the order or thread it is computed in.
pub fn seeds(seed: u64) -> impl Iterator<Item = u64> {
    let mut g = SplitMix64::seed_from_u64(seed);
    std::iter::repeat_with(move || g.next_u64())
}

/// `signal` plus white Gaussian noise of r.m.s. `rms`, reproducible by seed.
pub fn add_noise(signal: &[f64], rms: f64, seed: u64) -> Vec<f64> {
    if rms == 0.0 {
        return signal.to_vec();
    }
    let normal = Normal::new(0.0, rms).expect("an r.m.s. checked where it was read");
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    signal.iter().map(|x| x + normal.sample(&mut rng)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_is_reproducible_per_seed_and_has_its_rms() {
        let zero = vec![0.0; 20_000];
        let a = add_noise(&zero, 0.01, 5);
        assert_eq!(a, add_noise(&zero, 0.01, 5));
        assert_ne!(a, add_noise(&zero, 0.01, 6));
        let rms = (a.iter().map(|v| v * v).sum::<f64>() / a.len() as f64).sqrt();
        assert!((rms - 0.01).abs() < 3e-4, "{rms}");
        assert_eq!(add_noise(&zero[..3], 0.0, 5), zero[..3]);
    }

    #[test]
    fn seeds_are_splitmix64s_draws() {
        // The first outputs of splitmix64 seeded with 0 (Vigna's reference).
        let first: Vec<u64> = seeds(0).take(2).collect();
        assert_eq!(first, [0xE220_A839_7B1D_CDAF, 0x6E78_9E6A_A1B9_65F4]);
        let mut all: Vec<u64> = seeds(2024).take(100).collect();
        all.sort();
        all.dedup();
        assert_eq!(all.len(), 100);
    }
}
