//! Splits and scores: the paper's stratified 5 % hold-out, a split that
//! holds out whole runs (windows of one run are near twins), and k-fold
//! cross-validation.

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Accuracy and confusion matrix (rows: true class, columns: predicted).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Score {
    pub accuracy: f64,
    pub confusion_matrix: Vec<Vec<usize>>,
    pub samples: usize,
}

impl Score {
    pub fn new(truth: &[usize], predicted: &[usize], classes: usize) -> Self {
        let mut confusion_matrix = vec![vec![0; classes]; classes];
        for (&t, &p) in truth.iter().zip(predicted) {
            confusion_matrix[t][p] += 1;
        }
        let right = truth.iter().zip(predicted).filter(|(a, b)| a == b).count();
        Score {
            accuracy: if truth.is_empty() {
                0.0
            } else {
                right as f64 / truth.len() as f64
            },
            confusion_matrix,
            samples: truth.len(),
        }
    }
}

/// Marks `fraction` of each class present (at least one sample) as test.
pub fn stratified_holdout(labels: &[usize], fraction: f64, seed: u64) -> Vec<bool> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut test = vec![false; labels.len()];
    let classes = labels.iter().copied().max().map_or(0, |m| m + 1);
    for c in 0..classes {
        let mut members: Vec<usize> = (0..labels.len()).filter(|&i| labels[i] == c).collect();
        members.shuffle(&mut rng);
        let n = ((members.len() as f64 * fraction).round() as usize)
            .clamp(1.min(members.len()), members.len());
        for &i in &members[..n] {
            test[i] = true;
        }
    }
    test
}

/// Marks whole runs as test: `fraction` of each class's runs, at least one
/// of each class present.
/// `runs[i]` names the run of sample i.
pub fn run_holdout(runs: &[String], labels: &[usize], fraction: f64, seed: u64) -> Vec<bool> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let classes = labels.iter().copied().max().map_or(0, |m| m + 1);
    let mut chosen = std::collections::BTreeSet::new();
    for c in 0..classes {
        let mut names: Vec<&String> = runs
            .iter()
            .zip(labels)
            .filter(|(_, l)| **l == c)
            .map(|(r, _)| r)
            .collect();
        names.sort();
        names.dedup();
        names.shuffle(&mut rng);
        let n = ((names.len() as f64 * fraction).round() as usize)
            .clamp(1.min(names.len()), names.len());
        chosen.extend(names.into_iter().take(n));
    }
    runs.iter().map(|r| chosen.contains(r)).collect()
}

/// Fold of each sample for stratified k-fold cross-validation.
pub fn stratified_folds(labels: &[usize], k: usize, seed: u64) -> Vec<usize> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut fold = vec![0; labels.len()];
    let classes = labels.iter().copied().max().map_or(0, |m| m + 1);
    for c in 0..classes {
        let mut members: Vec<usize> = (0..labels.len()).filter(|&i| labels[i] == c).collect();
        members.shuffle(&mut rng);
        for (j, &i) in members.iter().enumerate() {
            fold[i] = j % k;
        }
    }
    fold
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn score_counts_right_and_wrong() {
        let s = Score::new(&[0, 0, 1, 2], &[0, 1, 1, 2], 3);
        assert_eq!(s.accuracy, 0.75);
        assert_eq!(
            s.confusion_matrix,
            vec![vec![1, 1, 0], vec![0, 1, 0], vec![0, 0, 1]]
        );
    }

    #[test]
    fn holdouts_are_stratified_and_reproducible() {
        let labels: Vec<usize> = (0..200).map(|i| i % 4).collect();
        let test = stratified_holdout(&labels, 0.05, 3);
        for c in 0..4 {
            let n = (0..200).filter(|&i| labels[i] == c && test[i]).count();
            assert!(n == 2 || n == 3, "class {c}: {n}");
        }
        assert_eq!(test, stratified_holdout(&labels, 0.05, 3));

        let runs: Vec<String> = (0..200).map(|i| format!("run{}", i / 10)).collect();
        let labels: Vec<usize> = (0..200).map(|i| (i / 10) % 4).collect();
        let test = run_holdout(&runs, &labels, 0.2, 3);
        for r in 0..20 {
            let held: Vec<bool> = (r * 10..r * 10 + 10).map(|i| test[i]).collect();
            assert!(
                held.iter().all(|h| *h == held[0]),
                "a run is held out whole"
            );
        }
        assert!(test.iter().any(|t| *t) && !test.iter().all(|t| *t));

        let folds = stratified_folds(&labels, 5, 3);
        for f in 0..5 {
            assert_eq!(folds.iter().filter(|&&x| x == f).count(), 40);
        }
    }

    #[test]
    fn a_class_absent_from_the_labels_is_skipped() {
        // Only class 3 present, as in a sweep of 90-100 % alone.
        let labels = vec![3; 36];
        let test = stratified_holdout(&labels, 0.05, 3);
        assert_eq!(test.iter().filter(|t| **t).count(), 2);
        let runs: Vec<String> = (0..36).map(|i| format!("run{}", i / 18)).collect();
        let test = run_holdout(&runs, &labels, 0.2, 3);
        assert_eq!(test.iter().filter(|t| **t).count(), 18);
    }
}
