//! Isotonic regression by pool-adjacent-violators: the non-decreasing step
//! function nearest (least squares) to scores and outcomes. Fitted on a
//! classifier's held-out scores and whether each verdict was right, it
//! turns a score into the frequency with which verdicts of that score are
//! right: a confidence that means what it says (as scikit-learn's
//! `CalibratedClassifierCV(method="isotonic")`). Written here because the
//! crates that have it are licensed LGPL or are betas of a larger suite.

use anyhow::{Result, bail};
use serde::{Deserialize, Serialize};

/// A non-decreasing step function: `values[i]` from `scores[i]` up to the
/// next score; below the first score the first value, above the last the
/// last.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Isotonic {
    pub scores: Vec<f64>,
    pub values: Vec<f64>,
}

impl Isotonic {
    /// Fits `outcomes` (each 0 or 1, or any number) against `scores`.
    pub fn fit(scores: &[f64], outcomes: &[f64]) -> Result<Self> {
        if scores.is_empty() || scores.len() != outcomes.len() {
            bail!(
                "isotonic fit: {} scores and {} outcomes; at least one pair is needed",
                scores.len(),
                outcomes.len()
            );
        }
        if scores.iter().chain(outcomes).any(|v| !v.is_finite()) {
            bail!("isotonic fit: a score or outcome is not finite");
        }
        let mut order: Vec<usize> = (0..scores.len()).collect();
        order.sort_by(|&a, &b| scores[a].total_cmp(&scores[b]));
        // Blocks of (first score, sum, count), pooled while a block's mean
        // is below its predecessor's; equal scores always share a block.
        let mut blocks: Vec<(f64, f64, f64)> = Vec::new();
        for &i in &order {
            match blocks.last_mut() {
                Some(last) if last.0 == scores[i] => {
                    last.1 += outcomes[i];
                    last.2 += 1.0;
                }
                _ => blocks.push((scores[i], outcomes[i], 1.0)),
            }
            while blocks.len() > 1 {
                let (s1, n1) = (blocks[blocks.len() - 1].1, blocks[blocks.len() - 1].2);
                let (s0, n0) = (blocks[blocks.len() - 2].1, blocks[blocks.len() - 2].2);
                if s0 / n0 <= s1 / n1 {
                    break;
                }
                blocks.pop();
                let last = blocks.last_mut().expect("two blocks");
                last.1 = s0 + s1;
                last.2 = n0 + n1;
            }
        }
        Ok(Isotonic {
            scores: blocks.iter().map(|b| b.0).collect(),
            values: blocks.iter().map(|b| b.1 / b.2).collect(),
        })
    }

    /// The fitted value at `score`.
    pub fn predict(&self, score: f64) -> f64 {
        let at = self.scores.partition_point(|s| *s <= score);
        self.values[at.saturating_sub(1)]
    }

    /// Both lists as long as each other, not empty, sorted and finite.
    pub fn check(&self) -> Result<()> {
        let sorted = self.scores.windows(2).all(|w| w[0] < w[1])
            && self.values.windows(2).all(|w| w[0] <= w[1]);
        let finite = self
            .scores
            .iter()
            .chain(&self.values)
            .all(|v| v.is_finite());
        if self.scores.is_empty() || self.scores.len() != self.values.len() || !sorted || !finite {
            bail!("the calibration must be a finite, non-decreasing step function");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pools_violators_into_their_mean() {
        let iso = Isotonic::fit(&[0.1, 0.2, 0.3, 0.4], &[0.0, 1.0, 0.0, 1.0]).unwrap();
        assert_eq!(iso.scores, vec![0.1, 0.2, 0.4]);
        assert_eq!(iso.values, vec![0.0, 0.5, 1.0]);
        assert_eq!(iso.predict(0.0), 0.0);
        assert_eq!(iso.predict(0.25), 0.5);
        assert_eq!(iso.predict(0.35), 0.5);
        assert_eq!(iso.predict(0.9), 1.0);
    }

    #[test]
    fn a_monotone_series_is_kept_and_ties_share_their_mean() {
        let iso = Isotonic::fit(&[3.0, 1.0, 2.0, 2.0], &[0.9, 0.1, 0.2, 0.6]).unwrap();
        assert_eq!(iso.scores, vec![1.0, 2.0, 3.0]);
        assert!((iso.values[1] - 0.4).abs() < 1e-12);
        assert_eq!(iso.values, vec![0.1, iso.values[1], 0.9]);
        iso.check().unwrap();
    }

    #[test]
    fn the_fit_is_the_frequency_of_outcomes_at_a_score() {
        // Scores that are right 30 % of the time at 0.9 and 80 % at 0.95.
        let mut scores = vec![0.9; 10];
        scores.extend(vec![0.95; 10]);
        let mut outcomes = vec![0.0; 7];
        outcomes.extend(vec![1.0; 3 + 8]);
        outcomes.extend(vec![0.0; 2]);
        let iso = Isotonic::fit(&scores, &outcomes).unwrap();
        assert!((iso.predict(0.9) - 0.3).abs() < 1e-12);
        assert!((iso.predict(0.95) - 0.8).abs() < 1e-12);
    }

    #[test]
    fn bad_input_is_refused() {
        assert!(Isotonic::fit(&[], &[]).is_err());
        assert!(Isotonic::fit(&[0.1], &[0.0, 1.0]).is_err());
        assert!(Isotonic::fit(&[f64::NAN], &[1.0]).is_err());
        let broken = Isotonic {
            scores: vec![0.2, 0.1],
            values: vec![0.0, 1.0],
        };
        assert!(broken.check().is_err());
    }
}
