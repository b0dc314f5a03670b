//! The paper's diagnosis model (Sections 4-6): z-score, PCA, K-means
//! clusters with boundaries, and the neural network. Fitted on a dataset,
//! saved as JSON, and applied to a measured signal to give a verdict that
//! says whether it can be trusted.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Result, bail};
use nalgebra::DMatrix;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::dataset::Dataset;
use crate::evaluate::{Score, run_holdout, stratified_folds, stratified_holdout};
use crate::features::FeatureParams;
use crate::labels::LabelTable;
use crate::ml::mlp::Stall;
use crate::ml::{KMeans, KMeansParams, Mlp, MlpParams, Pca, PcaParams, Scaler, mlp, sq_dist};
use crate::series::Measurement;

/// Version of the model file format; a file of another version is refused.
pub const SCHEMA_VERSION: u32 = 2;

/// A K-means cluster with what Table 3 and Section 6 say of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cluster {
    /// In PCA space.
    pub centroid: Vec<f64>,
    /// Distance of the farthest training member from the centroid.
    pub boundary: f64,
    /// Range of fault reductions of the runs most of whose windows are in
    /// this cluster, percent; none if no run is.
    pub reduction_min: Option<f64>,
    pub reduction_max: Option<f64>,
    /// Range of fault reductions of the member windows, percent: wider,
    /// since noisy windows of neighbouring severities mix at the edges.
    pub window_reduction_min: Option<f64>,
    pub window_reduction_max: Option<f64>,
    /// Share of the training windows, 0..1.
    pub membership: f64,
}

/// Where a model came from. A record for people, kept as it was written:
/// diagnosis reads back only which fault the scenario injected, to say
/// what the model cannot see.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// GUID of the FMU that produced the training data, if known.
    pub fmu_guid: Option<String>,
    /// The scenario of the training data, if known.
    pub scenario: Option<serde_json::Value>,
    /// The dataset file the model was trained from, if any.
    pub dataset: Option<String>,
    pub train: TrainParams,
    pub tool: String,
    /// Windows fed back into training since the first fit, oldest first.
    #[serde(default)]
    pub learned: Vec<Learned>,
}

impl Provenance {
    /// A first fit's: made by this program with `params` on the runs of
    /// `scenario`, through the FMU `fmu_guid` or from the file `dataset`.
    pub fn first_fit(
        scenario: &crate::scenario::Scenario,
        (fmu_guid, dataset): (Option<String>, Option<String>),
        params: &TrainParams,
    ) -> Result<Self> {
        Ok(Provenance {
            fmu_guid,
            scenario: Some(serde_json::to_value(scenario)?),
            dataset,
            train: params.clone(),
            tool: format!("diagnostics {}", env!("CARGO_PKG_VERSION")),
            learned: Vec::new(),
        })
    }
}

/// Windows fed back into training with their true class.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Learned {
    /// Where they came from: a file, or the runs of the paper's feedback.
    pub source: String,
    /// Their class, or "by reduction" where each takes its reduction's.
    pub label: String,
    /// Their fault reduction, percent, where known.
    pub reduction: Option<f64>,
    /// The sensor noise added to a simulated run, if any.
    pub noise: Option<crate::noise::Noise>,
    pub windows: usize,
}

/// The z-score and the network: what classifies a window.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Classifier {
    pub scaler: Scaler,
    pub network: Mlp,
}

impl Classifier {
    /// The scaler fitted on rows `scale` of `x`, the network on rows
    /// `train` with their `labels`.
    fn fit(
        x: &DMatrix<f64>,
        scale: &[usize],
        train: &[usize],
        labels: &[usize],
        params: &MlpParams,
        classes: usize,
    ) -> Result<Self> {
        let scaler = Scaler::fit(&pick(x, scale));
        let network = params.fit(&scaler.transform(&pick(x, train)), labels, classes)?;
        Ok(Classifier { scaler, network })
    }

    /// Class probabilities of each row of raw features.
    pub fn probabilities(&self, x: &DMatrix<f64>) -> DMatrix<f64> {
        self.network.predict_proba(&self.scaler.transform(x))
    }

    pub fn predict(&self, x: &DMatrix<f64>) -> Vec<usize> {
        self.network.predict(&self.scaler.transform(x))
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperModel {
    pub schema_version: u32,
    pub measurement: Measurement,
    pub features: FeatureParams,
    pub feature_names: Vec<String>,
    pub classifier: Classifier,
    /// Fitted on the classifier's z-scores.
    pub pca: Pca,
    /// Ordered by severity: cluster 1 holds the mildest faults.
    pub clusters: Vec<Cluster>,
    /// K-means inertia on the training windows' PCA scores.
    pub kmeans_inertia: f64,
    /// A window is outside a cluster beyond `boundary * (1 + margin)`.
    pub boundary_margin: f64,
    pub labels: LabelTable,
    pub provenance: Provenance,
}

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
fn scaled_rows(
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

/// Rows `rows` of `x`.
fn pick(x: &DMatrix<f64>, rows: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), x.ncols(), |r, c| x[(rows[r], c)])
}

fn row(m: &DMatrix<f64>, i: usize) -> Vec<f64> {
    m.row(i).iter().copied().collect()
}

/// One training of the classifier: scaler on rows `scale`, network on rows
/// `train`, predictions for rows `test`.
struct Split {
    scale: Vec<usize>,
    train: Vec<usize>,
    test: Vec<usize>,
}

/// A split's classifier and its predictions of the test rows.
struct Trained {
    classifier: Classifier,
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

    fn run(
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
        let predicted = classifier.predict(&pick(x, &self.test));
        Ok(Trained {
            classifier,
            predicted,
        })
    }

    fn score(&self, trained: &Trained, y: &[usize], classes: usize) -> Score {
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
fn train_and_validate(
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

/// What the model makes of each window of raw features.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Windows {
    /// PCA scores, one row per window.
    pub scores: Vec<Vec<f64>>,
    /// Class probabilities, one row per window.
    pub probabilities: Vec<Vec<f64>>,
    /// Distance to each cluster's centroid, one row per window.
    pub distances: Vec<Vec<f64>>,
}

/// What a fit makes before any network: the features and labels, the
/// deployed split, the z-score, PCA and the severity-ordered clusters.
struct Parts {
    x: DMatrix<f64>,
    y: Vec<Option<usize>>,
    /// Labels of the labelled rows; the gaps' rows keep a placeholder that
    /// no split ever trains or tests on.
    y_labelled: Vec<usize>,
    labelled: Vec<usize>,
    deployed: Split,
    pca: Pca,
    clusters: Vec<Cluster>,
    kmeans_inertia: f64,
    measurement: Measurement,
    features: FeatureParams,
    labels: LabelTable,
    boundary_margin: f64,
}

impl Parts {
    fn fit(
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
        let scaler = Scaler::fit(&pick(&x, &fitted));
        let z = scaler.transform(&pick(&x, &fitted));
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
    fn model(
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

impl PaperModel {
    /// Fits every stage on `data`, labelled from `table` by reduction, and
    /// validates the network three ways on windows it never saw.
    pub fn fit(
        data: &Dataset,
        table: &LabelTable,
        measurement: Measurement,
        features: FeatureParams,
        params: &TrainParams,
        provenance: Provenance,
    ) -> Result<(Self, Validation)> {
        let parts = Parts::fit(data, table, measurement, features, params)?;
        let (classifier, holdout, run_held_out, k_fold) = train_and_validate(
            data,
            &parts.x,
            &parts.y_labelled,
            &parts.labelled,
            &parts.deployed,
            params,
            table.len(),
        )?;
        let (model, gaps) = parts.model(data, classifier, provenance);
        let validation = Validation {
            holdout,
            run_held_out,
            k_fold,
            gaps,
            classes: table.classes.iter().map(|c| c.name.clone()).collect(),
        };
        Ok((model, validation))
    }

    /// The model refitted, every stage, on its training `data` with the
    /// windows of `added` fed back (each marked with its class), as the
    /// paper's future work proposes; the provenance records `learned`.
    ///
    /// The refitted network is scored on the paper's hold-out, which no
    /// fed-back window joins. Whole runs and folds held out are a first
    /// fit's validation: not run again here, they would be drawn anew with
    /// the fed-back windows in them.
    /// Also gives the dataset it was refitted on, for the next `learn`.
    pub fn learn(
        &self,
        data: &Dataset,
        added: &Dataset,
        learned: Learned,
    ) -> Result<(Self, Score, Dataset)> {
        if data.feature_names != self.feature_names {
            bail!("the training dataset does not have the model's feature columns");
        }
        if !self.trained_on(data)? {
            bail!(
                "the training dataset is not the model's own: refitted on it, the z-score differs from the model's"
            );
        }
        let all = data.fed_back(added)?;
        let mut provenance = self.provenance.clone();
        provenance.learned.push(learned);
        // A refit's starts race. With the fed-back windows most starts
        // creep along a loss of 1e-3 to 1e-1; where one converges (on five
        // of eleven noise seeds tried) the others mostly crept on for
        // hundreds of iterations, and racing changed no refitted network
        // on any of the eleven. A first fit's starts all converge, and a
        // start still at 1e-5 can speed up and end lowest: racing changed
        // the deployed network on three of ten seeds, so a first fit does
        // not race.
        provenance.train.mlp.race = true;
        let params = provenance.train.clone();
        let parts = Parts::fit(
            &all,
            &self.labels,
            self.measurement.clone(),
            self.features.clone(),
            &params,
        )?;
        let trained =
            parts
                .deployed
                .run(&parts.x, &parts.y_labelled, &params.mlp, self.labels.len())?;
        let holdout = parts
            .deployed
            .score(&trained, &parts.y_labelled, self.labels.len());
        let (model, _) = parts.model(&all, trained.classifier, provenance);
        Ok((model, holdout, all))
    }

    /// Whether this model was trained on `data`: the z-score refitted on
    /// the same rows (all but the hold-out) is the model's, to 1e-9.
    pub fn trained_on(&self, data: &Dataset) -> Result<bool> {
        let (_, fitted) = scaled_rows(data, &self.labels, &self.provenance.train)?;
        let refit = Scaler::fit(&data.matrix(&fitted));
        let own = &self.classifier.scaler;
        let close = |a: &[f64], b: &[f64]| {
            a.len() == b.len()
                && a.iter()
                    .zip(b)
                    .all(|(x, y)| (x - y).abs() <= 1e-9 * x.abs().max(y.abs()))
        };
        Ok(close(&refit.mean, &own.mean) && close(&refit.scale, &own.scale))
    }

    /// The network's majority class for each reduction in Table 2's gaps.
    fn gap_predictions(
        &self,
        data: &Dataset,
        x: &DMatrix<f64>,
        y: &[Option<usize>],
    ) -> Vec<GapPrediction> {
        let classes = self.labels.len();
        let rows: Vec<usize> = (0..y.len()).filter(|&i| y[i].is_none()).collect();
        let mut gaps: Vec<GapPrediction> = Vec::new();
        for (&i, class) in rows.iter().zip(self.classifier.predict(&pick(x, &rows))) {
            let reduction = data.rows[i].reduction;
            if gaps.last().is_none_or(|g| g.reduction != reduction) {
                gaps.push(GapPrediction {
                    reduction,
                    counts: vec![0; classes],
                    prediction: String::new(),
                });
            }
            gaps.last_mut().expect("just pushed").counts[class] += 1;
        }
        for g in &mut gaps {
            let best = (0..classes).max_by_key(|&c| g.counts[c]).unwrap_or(0);
            g.prediction = self.labels.name(best).to_string();
        }
        gaps
    }

    /// Scores, class probabilities and cluster distances of each row of
    /// raw features: the one chain from features to a verdict.
    pub fn windows(&self, x: &DMatrix<f64>) -> Windows {
        let scores = self.pca.transform(&self.classifier.scaler.transform(x));
        let probabilities = self.classifier.probabilities(x);
        let scores: Vec<Vec<f64>> = (0..scores.nrows()).map(|i| row(&scores, i)).collect();
        let distances = scores
            .iter()
            .map(|p| {
                self.clusters
                    .iter()
                    .map(|c| sq_dist(p, &c.centroid).sqrt())
                    .collect()
            })
            .collect();
        Windows {
            scores,
            probabilities: (0..probabilities.nrows())
                .map(|i| row(&probabilities, i))
                .collect(),
            distances,
        }
    }

    /// How far a window with these centroid `distances` lies beyond the
    /// nearest cluster's outlier radius; positive means outside every
    /// cluster: an outlier.
    pub fn beyond(&self, distances: &[f64]) -> f64 {
        distances
            .iter()
            .zip(&self.clusters)
            .map(|(d, c)| d - self.outlier_radius(c))
            .fold(f64::INFINITY, f64::min)
    }

    /// Beyond this distance from its centroid a window is outside a cluster.
    pub fn outlier_radius(&self, cluster: &Cluster) -> f64 {
        cluster.boundary * (1.0 + self.boundary_margin)
    }

    /// The verdict on one analysed signal (sampled at the model's rate).
    pub fn diagnose(&self, signal: &[f64]) -> Result<Verdict> {
        let rows = self
            .features
            .extract(signal, self.measurement.sample_rate)?;
        let x = DMatrix::from_fn(rows.len(), self.feature_names.len(), |r, c| rows[r][c]);
        let w = self.windows(&x);
        let classes = self.labels.len();
        let mean_probability = column_means(&w.probabilities, classes);
        let class = (0..classes)
            .max_by(|&a, &b| mean_probability[a].total_cmp(&mean_probability[b]))
            .unwrap_or(0);
        // The most anomalous window is the one farthest outside, relative
        // to the radius of the cluster it is closest to.
        let excess = |d: &[f64]| {
            d.iter()
                .zip(&self.clusters)
                .map(|(d, c)| d / self.outlier_radius(c).max(f64::MIN_POSITIVE))
                .fold(f64::INFINITY, f64::min)
        };
        let outlier_windows = w.distances.iter().filter(|d| self.beyond(d) > 0.0).count();
        let worst = (0..w.distances.len())
            .max_by(|&a, &b| excess(&w.distances[a]).total_cmp(&excess(&w.distances[b])))
            .expect("at least one window");
        let nearest_cluster = (0..self.clusters.len())
            .min_by(|&a, &b| w.distances[worst][a].total_cmp(&w.distances[worst][b]))
            .expect("at least one cluster");
        Ok(Verdict {
            class: self.labels.name(class).to_string(),
            confidence: mean_probability[class],
            unknown_pattern: outlier_windows > 0,
            trusted: outlier_windows == 0,
            observes: self.observation(),
            not_observed: None,
            outlier_windows,
            windows: rows.len(),
            nearest_cluster: nearest_cluster + 1,
            clusters: self
                .clusters
                .iter()
                .zip(&w.distances[worst])
                .enumerate()
                .map(|(k, (c, d))| ClusterDistance {
                    cluster: k + 1,
                    boundary: c.boundary,
                    outlier_radius: self.outlier_radius(c),
                    distance: *d,
                    outside: *d > self.outlier_radius(c),
                })
                .collect(),
            windows_analysed: w,
        })
    }

    /// The channel this model reads and the fault its training runs
    /// carried (the scenario's corner, and its `fault_component` start
    /// value or else the FMU's default, the paper's spring).
    pub fn observation(&self) -> Observation {
        let scenario = self.provenance.scenario.as_ref();
        let int = |v: &serde_json::Value| v.as_f64().map(|x| x as i32);
        Observation {
            channel: self.measurement.channel.clone(),
            fault_corner: scenario.and_then(|s| s.get("fault_corner")).and_then(int),
            fault_component: scenario.map(|s| {
                s.pointer("/start_values/fault_component")
                    .and_then(int)
                    .unwrap_or(1)
            }),
        }
    }

    /// Every part consistent with the others and every number meaningful,
    /// so that a model read from a file cannot fail later on.
    pub fn check(&self) -> Result<()> {
        self.measurement.check()?;
        self.features.check()?;
        let n = self.features.names().len();
        let (scaler, network) = (&self.classifier.scaler, &self.classifier.network);
        let dims = [
            ("feature_names", self.feature_names.len()),
            ("classifier.scaler.mean", scaler.mean.len()),
            ("classifier.scaler.scale", scaler.scale.len()),
            ("pca.mean", self.pca.mean.len()),
        ];
        if let Some((name, len)) = dims.iter().find(|(_, len)| *len != n) {
            bail!("{name} has {len} entries; the feature settings give {n} features");
        }
        if self.feature_names != self.features.names() {
            bail!("feature_names are not those of the feature settings");
        }
        if let Some(s) = scaler.scale.iter().find(|s| !(s.is_finite() && **s > 0.0)) {
            bail!("classifier.scaler.scale {s} must be finite and > 0");
        }
        let k = self.pca.components.len();
        if k == 0 || self.pca.components.iter().any(|c| c.len() != n) {
            bail!("pca.components must be at least one row of {n} loadings");
        }
        if self.clusters.is_empty() {
            bail!("the model has no clusters");
        }
        for (i, c) in self.clusters.iter().enumerate() {
            if c.centroid.len() != k {
                bail!(
                    "cluster {}: centroid has {} entries, not {k}",
                    i + 1,
                    c.centroid.len()
                );
            }
            if !(c.boundary.is_finite() && c.boundary >= 0.0) {
                bail!(
                    "cluster {}: boundary {} must be finite and >= 0",
                    i + 1,
                    c.boundary
                );
            }
        }
        if !(self.boundary_margin.is_finite() && self.boundary_margin >= 0.0) {
            bail!(
                "boundary_margin {} must be finite and >= 0",
                self.boundary_margin
            );
        }
        if self.labels.is_empty() {
            bail!("the model has no classes");
        }
        let sizes = &network.sizes;
        if sizes.len() < 2 || sizes[0] != n || sizes[sizes.len() - 1] != self.labels.len() {
            bail!(
                "classifier.network.sizes {sizes:?} must run from {n} inputs to {} classes",
                self.labels.len()
            );
        }
        if network.weights.len() != mlp::parameter_count(sizes) {
            bail!(
                "classifier.network.weights has {} entries; sizes {sizes:?} need {}",
                network.weights.len(),
                mlp::parameter_count(sizes)
            );
        }
        let numbers = [&scaler.mean, &network.weights, &self.pca.mean];
        if numbers.iter().any(|v| v.iter().any(|x| !x.is_finite()))
            || self.pca.components.iter().flatten().any(|x| !x.is_finite())
            || self
                .clusters
                .iter()
                .flat_map(|c| &c.centroid)
                .any(|x| !x.is_finite())
        {
            bail!("the model holds a number that is not finite");
        }
        Ok(())
    }

    pub fn save(&self, path: &Path) -> Result<()> {
        super::save(path, self)
    }

    /// Reads and checks a model file; a wrong version, a damaged file or
    /// inconsistent contents are an error naming the file.
    pub fn load(path: &Path) -> Result<Self> {
        super::load(path)
    }
}

impl super::ModelFile for PaperModel {
    const SCHEMA_VERSION: u32 = SCHEMA_VERSION;

    fn check(&self) -> Result<()> {
        PaperModel::check(self)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClusterDistance {
    /// 1-based, in severity order.
    pub cluster: usize,
    /// Distance of the cluster's farthest training member (the paper's).
    pub boundary: f64,
    /// `boundary` widened by the model's margin.
    pub outlier_radius: f64,
    /// Of the most anomalous window, in PCA space.
    pub distance: f64,
    pub outside: bool,
}

/// What a paper model sees of a car: one channel, and the faults of one
/// component at one corner that its training runs carried.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Observation {
    pub channel: String,
    /// The corner the training faults were at, 1-4 (FMI's `fault_corner`),
    /// if the provenance records it.
    pub fault_corner: Option<i32>,
    /// What weakened in training (FMI's `fault_component`: 1 spring, 2
    /// damper, 3 tyre), if the provenance records it.
    pub fault_component: Option<i32>,
}

/// The fault a run is known to carry: the start values it was run with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunFault {
    pub corner: i32,
    pub component: i32,
    /// Fraction lost, 0..1.
    pub reduction: f64,
}

fn component_name(code: i32) -> String {
    match code {
        1 => "spring".into(),
        2 => "damper".into(),
        3 => "tyre".into(),
        other => format!("component {other}"),
    }
}

impl Observation {
    /// "acc_corner1, trained on spring faults at corner 1".
    pub fn text(&self) -> String {
        let component = self
            .fault_component
            .map_or("".into(), |c| component_name(c) + " ");
        match self.fault_corner {
            Some(corner) => format!(
                "{}, trained on {component}faults at corner {corner}",
                self.channel
            ),
            None => format!(
                "{}, trained on {component}faults at a corner its file does not record",
                self.channel
            ),
        }
    }

    /// Why a run carrying `fault` is beyond what the model can judge, if it
    /// is: a fault at another corner or of another component than those it
    /// learned moves the signal in ways no class stands for.
    pub fn blind_to(&self, fault: &RunFault) -> Option<String> {
        if fault.reduction <= 0.0 {
            return None;
        }
        let other_corner = self.fault_corner.is_none_or(|c| c != fault.corner);
        let other_component = self.fault_component.is_none_or(|c| c != fault.component);
        (other_corner || other_component).then(|| {
            format!(
                "the run's {} fault at corner {} ({:.0} %) is not one this model learned (it observes {})",
                component_name(fault.component),
                fault.corner,
                100.0 * fault.reduction,
                self.text()
            )
        })
    }
}

/// What the diagnosis says of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// The network's class (Table 2), by the windows' mean probability.
    pub class: String,
    pub confidence: f64,
    /// Some window lies outside every cluster: the classifier is not to be
    /// trusted on this run.
    pub unknown_pattern: bool,
    pub outlier_windows: usize,
    pub windows: usize,
    pub nearest_cluster: usize,
    pub clusters: Vec<ClusterDistance>,
    /// The channel the model reads and the faults it learned.
    pub observes: Observation,
    /// Why the class cannot be trusted whatever the clusters say: the run
    /// is known to carry a fault the model never learned.
    pub not_observed: Option<String>,
    /// Neither an unknown pattern nor a fault the model cannot see.
    pub trusted: bool,
    /// What the model made of every window.
    #[serde(skip)]
    pub windows_analysed: Windows,
}

impl Verdict {
    /// Marks the verdict of a run known to carry `fault`: one the model
    /// cannot see is not trusted.
    pub fn knowing(mut self, fault: &RunFault) -> Self {
        self.not_observed = self.observes.blind_to(fault);
        self.trusted = self.trusted && self.not_observed.is_none();
        self
    }

    /// The verdict as a reader wants it: the class and whether to trust it.
    pub fn text(&self) -> String {
        let trust = match (&self.not_observed, self.unknown_pattern) {
            (Some(why), _) => format!("NOT OBSERVED: {why}; do not trust the class"),
            (None, true) => format!(
                "UNKNOWN PATTERN: {} of {} windows lie outside every cluster; do not trust the class",
                self.outlier_windows, self.windows
            ),
            (None, false) => "within the known clusters: the class can be trusted".to_string(),
        };
        format!(
            "class: {} (confidence {:.1} %)\nobserves: {}\n{trust}\n",
            self.class,
            100.0 * self.confidence,
            self.observes.text()
        )
    }
}

/// The mean of each of `columns` over `rows`: summed, then divided once,
/// so that rows of probabilities never average above 1 (adding each
/// row's share instead made 18 windows of probability 1 average
/// 1.0000000000000002).
fn column_means(rows: &[Vec<f64>], columns: usize) -> Vec<f64> {
    let mut sums = vec![0.0; columns];
    for row in rows {
        sums.iter_mut().zip(row).for_each(|(s, v)| *s += v);
    }
    sums.iter().map(|s| s / rows.len() as f64).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn certain_windows_average_to_a_confidence_of_exactly_one() {
        for n in 1..=200 {
            let rows = vec![vec![0.0, 1.0, 0.0]; n];
            assert_eq!(column_means(&rows, 3), [0.0, 1.0, 0.0], "{n} windows");
        }
    }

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
