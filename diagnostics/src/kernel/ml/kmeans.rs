//! K-means as the paper configures it (Section 5.3): squared Euclidean
//! distance, k-means++ seeding (greedy, as scikit-learn's), `replicates` starts (one by default) keeping
//! the lowest inertia, an empty cluster re-seeded with the point farthest
//! from its centroid ("singleton"), at most `max_iter` iterations.

use anyhow::{Result, bail};
use nalgebra::DMatrix;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::kernel::ml::sq_dist;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KMeansParams {
    pub k: usize,
    pub replicates: usize,
    pub max_iter: usize,
    pub seed: u64,
}

impl Default for KMeansParams {
    fn default() -> Self {
        KMeansParams {
            k: 4,
            replicates: 1,
            max_iter: 100,
            seed: 1,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KMeans {
    pub centroids: Vec<Vec<f64>>,
    /// Sum of squared distances of the training points to their centroid.
    pub inertia: f64,
    pub iterations: usize,
}

fn rows(x: &DMatrix<f64>) -> Vec<Vec<f64>> {
    x.row_iter().map(|r| r.iter().copied().collect()).collect()
}

impl KMeansParams {
    pub fn fit(&self, x: &DMatrix<f64>) -> Result<KMeans> {
        let points = rows(x);
        if self.k == 0 || points.len() < self.k {
            bail!(
                "k-means: {} clusters asked of {} points",
                self.k,
                points.len()
            );
        }
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut best: Option<KMeans> = None;
        for _ in 0..self.replicates.max(1) {
            let fit = self.lloyd(&points, plus_plus(&points, self.k, &mut rng));
            if best.as_ref().is_none_or(|b| fit.inertia < b.inertia) {
                best = Some(fit);
            }
        }
        Ok(best.expect("at least one replicate"))
    }

    fn lloyd(&self, points: &[Vec<f64>], mut centroids: Vec<Vec<f64>>) -> KMeans {
        let dim = points[0].len();
        let mut labels = vec![usize::MAX; points.len()];
        let mut iterations = 0;
        for _ in 0..self.max_iter {
            iterations += 1;
            let mut changed = false;
            for (p, label) in points.iter().zip(labels.iter_mut()) {
                let nearest = nearest(&centroids, p).0;
                changed |= nearest != *label;
                *label = nearest;
            }
            let mut sums = vec![vec![0.0; dim]; self.k];
            let mut counts = vec![0usize; self.k];
            for (p, &l) in points.iter().zip(&labels) {
                counts[l] += 1;
                sums[l].iter_mut().zip(p).for_each(|(s, v)| *s += v);
            }
            for c in 0..self.k {
                if counts[c] > 0 {
                    centroids[c] = sums[c].iter().map(|s| s / counts[c] as f64).collect();
                }
            }
            // Singleton: an empty cluster takes the point farthest from its
            // own centroid.
            for c in 0..self.k {
                if counts[c] == 0 {
                    let far = (0..points.len())
                        .max_by(|&a, &b| {
                            sq_dist(&points[a], &centroids[labels[a]])
                                .total_cmp(&sq_dist(&points[b], &centroids[labels[b]]))
                        })
                        .expect("points exist");
                    centroids[c] = points[far].clone();
                    labels[far] = c;
                }
            }
            if !changed {
                break;
            }
        }
        let inertia = points.iter().map(|p| nearest(&centroids, p).1).sum();
        KMeans {
            centroids,
            inertia,
            iterations,
        }
    }
}

/// Greedy k-means++ (as scikit-learn seeds): each next seed is the best of
/// `2 + ln k` candidates drawn with probability proportional to their
/// squared distance from the seeds so far, best meaning the lowest total
/// squared distance once it is added.
fn plus_plus(points: &[Vec<f64>], k: usize, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
    let trials = 2 + (k as f64).ln() as usize;
    let mut seeds = vec![points[rng.random_range(0..points.len())].clone()];
    let mut d2: Vec<f64> = points.iter().map(|p| sq_dist(p, &seeds[0])).collect();
    while seeds.len() < k {
        let total: f64 = d2.iter().sum();
        let mut best: Option<(f64, usize, Vec<f64>)> = None;
        for _ in 0..trials {
            let candidate = if total > 0.0 {
                let mut target = rng.random::<f64>() * total;
                d2.iter()
                    .position(|&d| {
                        target -= d;
                        target < 0.0
                    })
                    .unwrap_or(points.len() - 1)
            } else {
                rng.random_range(0..points.len())
            };
            let with: Vec<f64> = d2
                .iter()
                .zip(points)
                .map(|(d, p)| d.min(sq_dist(p, &points[candidate])))
                .collect();
            let potential: f64 = with.iter().sum();
            if best.as_ref().is_none_or(|b| potential < b.0) {
                best = Some((potential, candidate, with));
            }
        }
        let (_, chosen, with) = best.expect("at least one trial");
        seeds.push(points[chosen].clone());
        d2 = with;
    }
    seeds
}

/// Index of the nearest centroid and the squared distance to it.
pub fn nearest(centroids: &[Vec<f64>], p: &[f64]) -> (usize, f64) {
    centroids
        .iter()
        .enumerate()
        .map(|(i, c)| (i, sq_dist(p, c)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("at least one centroid")
}

impl KMeans {
    pub fn predict(&self, x: &DMatrix<f64>) -> Vec<usize> {
        x.row_iter()
            .map(|r| {
                nearest(
                    &self.centroids,
                    r.iter().copied().collect::<Vec<_>>().as_slice(),
                )
                .0
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separates_four_obvious_blobs() {
        let centres = [[0.0, 0.0], [10.0, 0.0], [0.0, 10.0], [10.0, 10.0]];
        let mut data = Vec::new();
        for c in centres {
            for i in 0..25 {
                let a = i as f64 * 0.7;
                data.extend([c[0] + 0.3 * a.sin(), c[1] + 0.3 * a.cos()]);
            }
        }
        let x = DMatrix::from_row_slice(100, 2, &data);
        let fit = KMeansParams {
            replicates: 5,
            ..Default::default()
        }
        .fit(&x)
        .unwrap();
        let labels = fit.predict(&x);
        for blob in 0..4 {
            let l = &labels[blob * 25..blob * 25 + 25];
            assert!(l.iter().all(|v| *v == l[0]), "one cluster per blob");
        }
        let mut distinct = labels.clone();
        distinct.sort();
        distinct.dedup();
        assert_eq!(distinct.len(), 4);
        // Each centroid is its blob's mean: the ring points average to the centre.
        for c in &fit.centroids {
            assert!(centres.iter().any(|t| sq_dist(c, t) < 0.01), "{c:?}");
        }
    }

    #[test]
    fn an_empty_cluster_takes_the_farthest_point() {
        // Five identical points and one far away, k = 2 seeded on duplicates:
        // the singleton rule must give the far point its own cluster.
        let x = DMatrix::from_row_slice(6, 1, &[0.0, 0.0, 0.0, 0.0, 0.0, 9.0]);
        let params = KMeansParams {
            k: 2,
            ..Default::default()
        };
        let fit = params.lloyd(&rows(&x), vec![vec![0.0], vec![0.0]]);
        assert!(
            fit.centroids.iter().any(|c| c[0] == 9.0),
            "{:?}",
            fit.centroids
        );
        assert_eq!(fit.inertia, 0.0);
    }
}
