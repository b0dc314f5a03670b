//! How the paper's model is fitted and validated: the training settings,
//! the splits (the paper's 5 % hold-out, whole runs held out, k-fold), the
//! severity-ordered clusters, and the networks trained in parallel.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Result, bail};
use nalgebra::DMatrix;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::kernel::ml::evaluate::{Score, run_holdout, stratified_folds, stratified_holdout};
use crate::kernel::ml::mlp::Stall;
use crate::kernel::ml::{KMeans, KMeansParams, MlpParams, Pca, PcaParams, Scaler, sq_dist};
use crate::kernel::signal::features::FeatureParams;
use crate::kernel::signal::series::Measurement;
use crate::paper::dataset::Dataset;
use crate::paper::labels::LabelTable;
use crate::paper::model::{Classifier, Cluster, PaperModel, Provenance, SCHEMA_VERSION, row};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrainParams {
    pub pca: PcaParams,
    pub kmeans: KMeansParams,
    pub mlp: MlpParams,
    /// The paper's hold-out share (5 %), stratified by class.
    pub holdout_fraction: f64,
    /// Share of each class's runs held out whole.
    pub run_holdout_fraction: f64,
    pub folds: usize,
    pub split_seed: u64,
    /// The paper's boundary is the farthest training member; a window with
    /// fresh sensor noise lands beyond the farthest of a few hundred noisy
    /// training windows now and then, so a window is an outlier only beyond
    /// the boundary widened by this fraction. Unusual roads lie 10 to 400
    /// times beyond it.
    pub boundary_margin: f64,
}

impl Default for TrainParams {
    fn default() -> Self {
        TrainParams {
            pca: PcaParams { components: 3 },
            // Ten starts, as MATLAB's 'Replicates' and scikit-learn's
            // n_init long were: with the paper's one, a run at the edge of
            // two clusters falls either way and Table 3's ranges overlap
            // for some noise seeds; with ten they are contiguous for every
            // one of ten seeds tried (tests/paper.rs).
            kmeans: KMeansParams {
                replicates: 10,
                ..KMeansParams::default()
            },
            // A start caught on a plateau is stopped, not run to the cap:
            // after feedback three of four did, for nothing.
            mlp: MlpParams {
                stall: Some(Stall::default()),
                ..MlpParams::default()
            },
            holdout_fraction: 0.05,
            run_holdout_fraction: 0.2,
            folds: 5,
            split_seed: 5,
            boundary_margin: 0.25,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunHoldout {
    #[serde(flatten)]
    pub score: Score,
    pub held_out_runs: Vec<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KFold {
    pub folds: usize,
    /// All folds' predictions together.
    #[serde(flatten)]
    pub score: Score,
    pub fold_accuracy: Vec<f64>,
}

/// Predictions for reductions in Table 2's gaps, left out of training.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GapPrediction {
    pub reduction: f64,
    /// Windows predicted as each class.
    pub counts: Vec<usize>,
    pub prediction: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Validation {
    /// The paper's stratified 5 % hold-out of windows.
    #[serde(flatten)]
    pub holdout: Score,
    pub run_held_out: RunHoldout,
    pub k_fold: KFold,
    pub gaps: Vec<GapPrediction>,
    pub classes: Vec<String>,
}

/// The rows of the paper's hold-out: a stratified share of the windows
/// labelled by their reduction, the same for a dataset whoever asks.
/// Windows fed back into training are never held out, so the hold-out of a
/// dataset and of the same dataset with windows fed back are the same.
pub fn holdout_mask(data: &Dataset, table: &LabelTable, params: &TrainParams) -> Result<Vec<bool>> {
    let y = labels_of(data, table)?;
    let drawn: Vec<usize> = (0..y.len())
        .filter(|&i| y[i].is_some() && data.rows[i].learned.is_none())
        .collect();
    let labels: Vec<usize> = drawn.iter().filter_map(|&i| y[i]).collect();
    let held = stratified_holdout(&labels, params.holdout_fraction, params.split_seed);
    let mut mask = vec![false; y.len()];
    for (&i, h) in drawn.iter().zip(held) {
        mask[i] = h;
    }
    Ok(mask)
}

/// The hold-out mask, and the rows that fit the scaler, PCA and K-means:
/// every row but the hold-out, Table 2's gaps included.
pub(super) fn scaled_rows(
    data: &Dataset,
    table: &LabelTable,
    params: &TrainParams,
) -> Result<(Vec<bool>, Vec<usize>)> {
    let held = holdout_mask(data, table, params)?;
    let fitted = (0..held.len()).filter(|&i| !held[i]).collect();
    Ok((held, fitted))
}

/// The class of each row; none in Table 2's gaps.
fn labels_of(data: &Dataset, table: &LabelTable) -> Result<Vec<Option<usize>>> {
    data.rows.iter().map(|r| r.class(table)).collect()
}

/// One training of the classifier: scaler on rows `scale`, network on rows
/// `train`, predictions for rows `test`.
pub(super) struct Split {
    scale: Vec<usize>,
    train: Vec<usize>,
    test: Vec<usize>,
}

/// A split's classifier and its predictions of the test rows.
pub(super) struct Trained {
    pub(super) classifier: Classifier,
    predicted: Vec<usize>,
}

impl Split {
    /// Trains on the labelled rows of `out`'s complement and tests on `out`.
    fn holding_out(labelled: &[usize], out: impl Fn(usize) -> bool) -> Self {
        let (test, train): (Vec<usize>, Vec<usize>) = labelled.iter().partition(|&&i| out(i));
        Split {
            scale: train.clone(),
            train,
            test,
        }
    }

    pub(super) fn run(
        &self,
        x: &DMatrix<f64>,
        y: &[usize],
        params: &MlpParams,
        classes: usize,
    ) -> Result<Trained> {
        let labels: Vec<usize> = self.train.iter().map(|&i| y[i]).collect();
        let classifier = Classifier::fit(x, &self.scale, &self.train, &labels, params, classes)?;
        self.tested(x, classifier)
    }

    fn tested(&self, x: &DMatrix<f64>, classifier: Classifier) -> Result<Trained> {
        let predicted = classifier.predict(&x.select_rows(&self.test));
        Ok(Trained {
            classifier,
            predicted,
        })
    }

    pub(super) fn score(&self, trained: &Trained, y: &[usize], classes: usize) -> Score {
        let truth: Vec<usize> = self.test.iter().map(|&i| y[i]).collect();
        Score::new(&truth, &trained.predicted, classes)
    }
}

/// Severity-ordered clusters of the training windows' PCA `scores`, with
/// their statistics; `reductions` (NaN where unknown) and `runs` name each
/// window's run.
fn severity_ordered(
    kmeans: &KMeans,
    scores: &DMatrix<f64>,
    reductions: &[f64],
    runs: &[&str],
) -> Vec<Cluster> {
    let k = kmeans.centroids.len();
    let found = kmeans.predict(scores);
    let mean_reduction = |c: usize| {
        let r: Vec<f64> = (0..found.len())
            .filter(|&i| found[i] == c)
            .map(|i| reductions[i])
            .filter(|r| r.is_finite())
            .collect();
        // A cluster of windows of unknown reduction only comes last.
        if r.is_empty() {
            f64::INFINITY
        } else {
            r.iter().sum::<f64>() / r.len() as f64
        }
    };
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&a, &b| mean_reduction(a).total_cmp(&mean_reduction(b)));
    let mut rank = vec![0; k];
    for (r, &c) in order.iter().enumerate() {
        rank[c] = r;
    }
    let assigned: Vec<usize> = found.iter().map(|&c| rank[c]).collect();
    // Each run belongs to the cluster that holds most of its windows.
    let mut votes: BTreeMap<&str, (f64, Vec<usize>)> = BTreeMap::new();
    for (i, &c) in assigned.iter().enumerate() {
        votes
            .entry(runs[i])
            .or_insert((reductions[i], vec![0; k]))
            .1[c] += 1;
    }
    let majority = |v: &[usize]| (0..k).max_by_key(|&c| (v[c], std::cmp::Reverse(c)));
    let min = |v: &[f64]| v.iter().copied().reduce(f64::min);
    let max = |v: &[f64]| v.iter().copied().reduce(f64::max);
    order
        .iter()
        .enumerate()
        .map(|(c, &old)| {
            let centroid = kmeans.centroids[old].clone();
            let members: Vec<usize> = (0..assigned.len()).filter(|&i| assigned[i] == c).collect();
            let boundary = members
                .iter()
                .map(|&i| sq_dist(&row(scores, i), &centroid).sqrt())
                .fold(0.0, f64::max);
            let windows: Vec<f64> = members
                .iter()
                .map(|&i| reductions[i])
                .filter(|r| r.is_finite())
                .collect();
            let of_runs: Vec<f64> = votes
                .values()
                .filter(|(r, v)| r.is_finite() && majority(v) == Some(c))
                .map(|(r, _)| *r)
                .collect();
            Cluster {
                centroid,
                boundary,
                reduction_min: min(&of_runs),
                reduction_max: max(&of_runs),
                window_reduction_min: min(&windows),
                window_reduction_max: max(&windows),
                membership: members.len() as f64 / assigned.len() as f64,
            }
        })
        .collect()
}

/// The deployed classifier, trained on `deployed`, and the network's three
/// validations: the paper's hold-out (`deployed`'s test rows), whole runs
/// held out (windows of one run are near twins), and k-fold
/// cross-validation; all trainings run in parallel. `y` holds the labels
/// of the `labelled` rows of `x`.
pub(super) fn train_and_validate(
    data: &Dataset,
    x: &DMatrix<f64>,
    y: &[usize],
    labelled: &[usize],
    deployed: &Split,
    params: &TrainParams,
    classes: usize,
) -> Result<(Classifier, Score, RunHoldout, KFold)> {
    let position = |i: usize| labelled.binary_search(&i).expect("a labelled row");
    let run_names: Vec<String> = labelled.iter().map(|&i| data.rows[i].run.clone()).collect();
    let labels: Vec<usize> = labelled.iter().map(|&i| y[i]).collect();
    let whole = run_holdout(
        &run_names,
        &labels,
        params.run_holdout_fraction,
        params.split_seed,
    );
    let whole_runs = Split::holding_out(labelled, |i| whole[position(i)]);
    let fold_of = stratified_folds(&labels, params.folds, params.split_seed);
    let folds: Vec<Split> = (0..params.folds)
        .map(|f| Split::holding_out(labelled, |i| fold_of[position(i)] == f))
        .collect();
    let run = |s: &Split| s.run(x, y, &params.mlp, classes);
    let (trained, (trained_whole, trained_folds)) = rayon::join(
        || run(deployed),
        || {
            rayon::join(
                || run(&whole_runs),
                || folds.par_iter().map(run).collect::<Result<Vec<_>>>(),
            )
        },
    );
    let (trained, trained_whole, trained_folds) = (trained?, trained_whole?, trained_folds?);

    let mut held_out_runs: Vec<String> = whole_runs
        .test
        .iter()
        .map(|&i| data.rows[i].run.clone())
        .collect();
    held_out_runs.dedup();
    let (mut truth, mut predicted) = (Vec::new(), Vec::new());
    for (split, t) in folds.iter().zip(&trained_folds) {
        truth.extend(split.test.iter().map(|&i| y[i]));
        predicted.extend(t.predicted.iter().copied());
    }
    let k_fold = KFold {
        folds: params.folds,
        score: Score::new(&truth, &predicted, classes),
        fold_accuracy: folds
            .iter()
            .zip(&trained_folds)
            .map(|(s, t)| s.score(t, y, classes).accuracy)
            .collect(),
    };
    let holdout = deployed.score(&trained, y, classes);
    let run_held_out = RunHoldout {
        score: whole_runs.score(&trained_whole, y, classes),
        held_out_runs,
    };
    Ok((trained.classifier, holdout, run_held_out, k_fold))
}

/// What a fit makes before any network: the features and labels, the
/// deployed split, the z-score, PCA and the severity-ordered clusters.
pub(super) struct Parts {
    pub(super) x: DMatrix<f64>,
    y: Vec<Option<usize>>,
    /// Labels of the labelled rows; the gaps' rows keep a placeholder that
    /// no split ever trains or tests on.
    pub(super) y_labelled: Vec<usize>,
    pub(super) labelled: Vec<usize>,
    pub(super) deployed: Split,
    pca: Pca,
    clusters: Vec<Cluster>,
    kmeans_inertia: f64,
    measurement: Measurement,
    features: FeatureParams,
    labels: LabelTable,
    boundary_margin: f64,
}

impl Parts {
    pub(super) fn fit(
        data: &Dataset,
        table: &LabelTable,
        measurement: Measurement,
        features: FeatureParams,
        params: &TrainParams,
    ) -> Result<Self> {
        if data.feature_names != features.names() {
            bail!("the dataset's feature columns are not those of the feature settings");
        }
        measurement.check()?;
        let x = data.matrix(&(0..data.rows.len()).collect::<Vec<_>>());
        let y = labels_of(data, table)?;
        for c in 0..table.len() {
            if !y.contains(&Some(c)) {
                bail!("no training window has the class '{}'", table.name(c));
            }
        }
        let y_labelled: Vec<usize> = y.iter().map(|c| c.unwrap_or(usize::MAX)).collect();
        let labelled: Vec<usize> = (0..y.len()).filter(|&i| y[i].is_some()).collect();

        // The paper's hold-out: 5 % of the labelled windows of each class.
        // Everything else, Table 2's gaps included, fits the scaler, PCA and
        // K-means; the labelled rest trains the network.
        let (held, fitted) = scaled_rows(data, table, params)?;
        let deployed = Split {
            scale: fitted.clone(),
            train: fitted.iter().copied().filter(|&i| y[i].is_some()).collect(),
            test: (0..y.len()).filter(|&i| held[i]).collect(),
        };
        let x_fitted = x.select_rows(&fitted);
        let scaler = Scaler::fit(&x_fitted);
        let z = scaler.transform(&x_fitted);
        let pca = params.pca.fit(&z)?;
        let scores = pca.transform(&z);
        let kmeans = params.kmeans.fit(&scores)?;
        let reductions: Vec<f64> = fitted.iter().map(|&i| data.rows[i].reduction).collect();
        let runs: Vec<&str> = fitted.iter().map(|&i| data.rows[i].run.as_str()).collect();
        let clusters = severity_ordered(&kmeans, &scores, &reductions, &runs);
        Ok(Parts {
            x,
            y,
            y_labelled,
            labelled,
            deployed,
            pca,
            clusters,
            kmeans_inertia: kmeans.inertia,
            measurement,
            features,
            labels: table.clone(),
            boundary_margin: params.boundary_margin,
        })
    }

    /// The model with the deployed `classifier`, and its predictions in
    /// Table 2's gaps.
    pub(super) fn model(
        self,
        data: &Dataset,
        classifier: Classifier,
        provenance: Provenance,
    ) -> (PaperModel, Vec<GapPrediction>) {
        let model = PaperModel {
            schema_version: SCHEMA_VERSION,
            measurement: self.measurement,
            feature_names: data.feature_names.clone(),
            features: self.features,
            classifier,
            pca: self.pca,
            clusters: self.clusters,
            kmeans_inertia: self.kmeans_inertia,
            boundary_margin: self.boundary_margin,
            labels: self.labels,
            provenance,
        };
        let gaps = model.gap_predictions(data, &self.x, &self.y);
        (model, gaps)
    }
}

/// `data` as CSV, its `holdout` column the hold-out `params` draw.
pub fn write_dataset(
    data: &Dataset,
    path: &Path,
    table: &LabelTable,
    params: &TrainParams,
) -> Result<()> {
    data.write_csv(path, table, &holdout_mask(data, table, params)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clusters_go_by_severity_and_those_of_unknown_reduction_last() {
        let kmeans = KMeans {
            centroids: vec![vec![0.0], vec![10.0], vec![20.0]],
            inertia: 0.0,
            iterations: 1,
        };
        let scores = DMatrix::from_column_slice(6, 1, &[0.0, 1.0, 10.0, 11.0, 20.0, 21.0]);
        let reductions = [50.0, 50.0, f64::NAN, f64::NAN, 10.0, 10.0];
        let runs = ["a", "a", "learned/1", "learned/1", "b", "b"];
        let clusters = severity_ordered(&kmeans, &scores, &reductions, &runs);
        let centroids: Vec<f64> = clusters.iter().map(|c| c.centroid[0]).collect();
        assert_eq!(centroids, [20.0, 0.0, 10.0]);
        assert_eq!(clusters[0].reduction_min, Some(10.0));
        assert_eq!(clusters[1].reduction_max, Some(50.0));
        assert_eq!(clusters[2].reduction_min, None);
        assert_eq!(clusters[2].window_reduction_min, None);
        assert_eq!(clusters[2].boundary, 1.0);
    }
}
