//! The diagnosis model: z-score, PCA, K-means clusters with boundaries, and
//! the neural network; fitted on a dataset, saved as JSON, and applied to a
//! measured signal to give a verdict that says whether it can be trusted.

use std::path::Path;

use anyhow::{Context, Result, bail};
use nalgebra::DMatrix;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::dataset::Dataset;
use crate::evaluate::{Score, run_holdout, stratified_folds, stratified_holdout};
use crate::features::FeatureParams;
use crate::labels::LabelTable;
use crate::ml::{KMeansParams, Mlp, MlpParams, Pca, PcaParams, Scaler, kmeans::nearest, sq_dist};
use crate::scenario::Scenario;
use crate::series::{Measurement, TimeSeries};

/// Version of the model file format; a file of another version is refused.
pub const SCHEMA_VERSION: u32 = 1;

/// A K-means cluster with what Table 3 and Section 6 say of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// GUID of the FMU that produced the training data, if known.
    pub fmu_guid: Option<String>,
    pub scenario: Option<Scenario>,
    /// The dataset file the model was trained from, if any.
    pub dataset: Option<String>,
    pub train: TrainParams,
    pub tool: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DiagnosisModel {
    pub schema_version: u32,
    pub measurement: Measurement,
    pub features: FeatureParams,
    pub feature_names: Vec<String>,
    pub scaler: Scaler,
    pub pca: Pca,
    /// Ordered by severity: cluster 1 holds the mildest faults.
    pub clusters: Vec<Cluster>,
    /// K-means inertia on the training windows' PCA scores.
    pub kmeans_inertia: f64,
    /// A window is outside a cluster beyond `boundary * (1 + margin)`.
    pub boundary_margin: f64,
    pub network: Mlp,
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
            kmeans: KMeansParams::default(),
            mlp: MlpParams::default(),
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

/// The rows of the paper's hold-out: a stratified share of the labelled
/// windows, the same for a dataset whoever asks.
pub fn holdout_mask(data: &Dataset, table: &LabelTable, params: &TrainParams) -> Vec<bool> {
    let y: Vec<Option<usize>> = data.rows.iter().map(|r| table.label(r.reduction)).collect();
    let labelled: Vec<usize> = (0..y.len()).filter(|&i| y[i].is_some()).collect();
    let labels: Vec<usize> = labelled.iter().map(|&i| y[i].expect("labelled")).collect();
    let held = stratified_holdout(&labels, params.holdout_fraction, params.split_seed);
    let mut mask = vec![false; y.len()];
    for (&i, h) in labelled.iter().zip(held) {
        mask[i] = h;
    }
    mask
}

/// Rows `rows` of `x`.
fn pick(x: &DMatrix<f64>, rows: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), x.ncols(), |r, c| x[(rows[r], c)])
}

/// One training of the network: the scaler is fitted on rows `scale`, the
/// network on rows `train`, and rows `test` are predicted.
struct Job {
    scale: Vec<usize>,
    train: Vec<usize>,
    test: Vec<usize>,
}

impl Job {
    fn run(
        &self,
        x: &DMatrix<f64>,
        y: &[Option<usize>],
        params: &MlpParams,
        classes: usize,
    ) -> Result<(Scaler, Mlp, Vec<usize>)> {
        let scaler = Scaler::fit(&pick(x, &self.scale));
        let labels: Vec<usize> = self
            .train
            .iter()
            .map(|&i| y[i].expect("labelled"))
            .collect();
        let mlp = params.fit(&scaler.transform(&pick(x, &self.train)), &labels, classes)?;
        let predicted = mlp.predict(&scaler.transform(&pick(x, &self.test)));
        Ok((scaler, mlp, predicted))
    }
}

impl DiagnosisModel {
    /// Fits every stage on `data`; labels come from `table` by reduction.
    pub fn fit(
        data: &Dataset,
        table: &LabelTable,
        measurement: Measurement,
        features: FeatureParams,
        params: &TrainParams,
        provenance: Provenance,
    ) -> Result<(Self, Validation)> {
        if data.feature_names != features.names() {
            bail!("the dataset's feature columns are not those of the feature settings");
        }
        let classes = table.len();
        let x = data.matrix(&(0..data.rows.len()).collect::<Vec<_>>());
        let y: Vec<Option<usize>> = data.rows.iter().map(|r| table.label(r.reduction)).collect();
        let labelled: Vec<usize> = (0..y.len()).filter(|&i| y[i].is_some()).collect();
        let labels_of = |rows: &[usize]| {
            rows.iter()
                .map(|&i| y[i].expect("labelled"))
                .collect::<Vec<_>>()
        };
        for c in 0..classes {
            if !labelled.iter().any(|&i| y[i] == Some(c)) {
                bail!("no training window has the class '{}'", table.name(c));
            }
        }

        // The paper's hold-out: 5 % of the labelled windows of each class.
        // Everything else, Table 2's gaps included, trains the scaler, PCA
        // and K-means; the labelled rest trains the network.
        let mask = holdout_mask(data, table, params);
        let test: Vec<usize> = (0..y.len()).filter(|&i| mask[i]).collect();
        let is_test = |i: usize| test.binary_search(&i).is_ok();
        let train_all: Vec<usize> = (0..y.len()).filter(|&i| !is_test(i)).collect();
        let train: Vec<usize> = train_all
            .iter()
            .copied()
            .filter(|&i| y[i].is_some())
            .collect();

        let scaler = Scaler::fit(&pick(&x, &train_all));
        let z_train = scaler.transform(&pick(&x, &train_all));
        let pca = params.pca.fit(&z_train)?;
        let scores = pca.transform(&z_train);
        let kmeans = params.kmeans.fit(&scores)?;
        let assigned = kmeans.predict(&scores);
        let reduction = |i: usize| data.rows[train_all[i]].reduction;
        // Severity order: by the mean reduction of the members.
        let mean_reduction = |k: usize| {
            let r: Vec<f64> = (0..assigned.len())
                .filter(|&i| assigned[i] == k)
                .map(reduction)
                .collect();
            r.iter().sum::<f64>() / r.len().max(1) as f64
        };
        let mut order: Vec<usize> = (0..kmeans.centroids.len()).collect();
        order.sort_by(|&a, &b| mean_reduction(a).total_cmp(&mean_reduction(b)));
        let rank: Vec<usize> = (0..order.len())
            .map(|k| order.iter().position(|&o| o == k).expect("a permutation"))
            .collect();
        let assigned: Vec<usize> = assigned.iter().map(|&k| rank[k]).collect();
        // Each run belongs to the cluster that holds most of its windows.
        let mut run_votes: std::collections::BTreeMap<&str, (f64, Vec<usize>)> = Default::default();
        for (i, &k) in assigned.iter().enumerate() {
            let row = &data.rows[train_all[i]];
            run_votes
                .entry(&row.run)
                .or_insert((row.reduction, vec![0; order.len()]))
                .1[k] += 1;
        }
        let clusters: Vec<Cluster> = order
            .iter()
            .enumerate()
            .map(|(k, &old)| {
                let centroid = kmeans.centroids[old].clone();
                let members: Vec<usize> =
                    (0..assigned.len()).filter(|&i| assigned[i] == k).collect();
                let boundary = members
                    .iter()
                    .map(|&i| sq_dist(&row(&scores, i), &centroid).sqrt())
                    .fold(0.0, f64::max);
                let windows: Vec<f64> = members.iter().map(|&i| reduction(i)).collect();
                let runs: Vec<f64> = run_votes
                    .values()
                    .filter(|(_, votes)| {
                        (0..votes.len()).max_by_key(|&c| (votes[c], std::cmp::Reverse(c)))
                            == Some(k)
                    })
                    .map(|(r, _)| *r)
                    .collect();
                let min = |v: &[f64]| v.iter().copied().reduce(f64::min);
                let max = |v: &[f64]| v.iter().copied().reduce(f64::max);
                Cluster {
                    centroid,
                    boundary,
                    reduction_min: min(&runs),
                    reduction_max: max(&runs),
                    window_reduction_min: min(&windows),
                    window_reduction_max: max(&windows),
                    membership: members.len() as f64 / assigned.len() as f64,
                }
            })
            .collect();

        // The deployed network (the hold-out one, on the model's scaler),
        // then the two stricter evaluations; all trainings in parallel.
        let run_names: Vec<String> = labelled.iter().map(|&i| data.rows[i].run.clone()).collect();
        let run_held = run_holdout(
            &run_names,
            &labels_of(&labelled),
            params.run_holdout_fraction,
            params.split_seed,
        );
        let folds = stratified_folds(&labels_of(&labelled), params.folds, params.split_seed);
        let split = |out: &dyn Fn(usize) -> bool| {
            let (test, train): (Vec<usize>, Vec<usize>) = labelled.iter().partition(|&&i| out(i));
            Job {
                scale: train.clone(),
                train,
                test,
            }
        };
        let mut jobs = vec![Job {
            scale: train_all.clone(),
            train,
            test: test.clone(),
        }];
        let position = |i: usize| labelled.binary_search(&i).expect("a labelled row");
        jobs.push(split(&|i| run_held[position(i)]));
        jobs.extend((0..params.folds).map(|f| split(&|i| folds[position(i)] == f)));
        let results = jobs
            .par_iter()
            .map(|job| job.run(&x, &y, &params.mlp, classes))
            .collect::<Result<Vec<_>>>()?;
        let score = |j: usize| Score::new(&labels_of(&jobs[j].test), &results[j].2, classes);
        let mut held_out_runs: Vec<String> = jobs[1]
            .test
            .iter()
            .map(|&i| data.rows[i].run.clone())
            .collect();
        held_out_runs.dedup();
        let (mut truth, mut predicted, mut fold_accuracy) = (Vec::new(), Vec::new(), Vec::new());
        for j in 2..jobs.len() {
            truth.extend(labels_of(&jobs[j].test));
            predicted.extend(results[j].2.iter().copied());
            fold_accuracy.push(score(j).accuracy);
        }
        debug_assert_eq!(results[0].0, scaler);
        let model = DiagnosisModel {
            schema_version: SCHEMA_VERSION,
            measurement,
            feature_names: data.feature_names.clone(),
            features,
            scaler,
            pca,
            clusters,
            kmeans_inertia: kmeans.inertia,
            boundary_margin: params.boundary_margin,
            network: results[0].1.clone(),
            labels: table.clone(),
            provenance,
        };

        let gap_rows: Vec<usize> = (0..y.len()).filter(|&i| y[i].is_none()).collect();
        let mut gaps: Vec<GapPrediction> = Vec::new();
        for (&i, (class, _)) in gap_rows.iter().zip(model.classify(&pick(&x, &gap_rows))) {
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
            g.prediction = table.name(best).to_string();
        }
        let validation = Validation {
            holdout: score(0),
            run_held_out: RunHoldout {
                score: score(1),
                held_out_runs,
            },
            k_fold: KFold {
                folds: params.folds,
                score: Score::new(&truth, &predicted, classes),
                fold_accuracy,
            },
            gaps,
            classes: table.classes.iter().map(|c| c.name.clone()).collect(),
        };
        Ok((model, validation))
    }

    /// Class and probabilities of each row of raw features.
    fn classify(&self, x: &DMatrix<f64>) -> Vec<(usize, Vec<f64>)> {
        let p = self.network.predict_proba(&self.scaler.transform(x));
        p.row_iter()
            .map(|r| {
                let probs: Vec<f64> = r.iter().copied().collect();
                let best = (0..probs.len())
                    .max_by(|&a, &b| probs[a].total_cmp(&probs[b]))
                    .unwrap_or(0);
                (best, probs)
            })
            .collect()
    }

    /// PCA scores of rows of raw features.
    pub fn scores(&self, x: &DMatrix<f64>) -> DMatrix<f64> {
        self.pca.transform(&self.scaler.transform(x))
    }

    /// The verdict on one analysed signal.
    pub fn diagnose(&self, signal: &[f64]) -> Result<Verdict> {
        let rows = self.features.extract(signal)?;
        let x = DMatrix::from_fn(rows.len(), self.feature_names.len(), |r, c| rows[r][c]);
        let scores = self.scores(&x);
        let classified = self.classify(&x);
        let classes = self.labels.len();
        let mut mean_probability = vec![0.0; classes];
        for (_, p) in &classified {
            mean_probability
                .iter_mut()
                .zip(p)
                .for_each(|(m, v)| *m += v / rows.len() as f64);
        }
        let class = (0..classes)
            .max_by(|&a, &b| mean_probability[a].total_cmp(&mean_probability[b]))
            .unwrap_or(0);
        // A window is an outlier when it lies outside every cluster's
        // outlier radius; the most anomalous window is the one farthest
        // outside, relative to the radius of the cluster it is closest to.
        let distances: Vec<Vec<f64>> = (0..scores.nrows())
            .map(|i| {
                let p = row(&scores, i);
                self.clusters
                    .iter()
                    .map(|c| sq_dist(&p, &c.centroid).sqrt())
                    .collect()
            })
            .collect();
        let excess = |d: &[f64]| {
            d.iter()
                .zip(&self.clusters)
                .map(|(d, c)| d / self.outlier_radius(c).max(f64::MIN_POSITIVE))
                .fold(f64::INFINITY, f64::min)
        };
        let outlier_windows = (0..scores.nrows())
            .filter(|&i| self.beyond(&row(&scores, i)) > 0.0)
            .count();
        let worst = (0..distances.len())
            .max_by(|&a, &b| excess(&distances[a]).total_cmp(&excess(&distances[b])))
            .expect("at least one window");
        let nearest_cluster = nearest(
            &self
                .clusters
                .iter()
                .map(|c| c.centroid.clone())
                .collect::<Vec<_>>(),
            &row(&scores, worst),
        )
        .0;
        Ok(Verdict {
            class: self.labels.name(class).to_string(),
            confidence: mean_probability[class],
            unknown_pattern: outlier_windows > 0,
            outlier_windows,
            windows: rows.len(),
            nearest_cluster: nearest_cluster + 1,
            clusters: self
                .clusters
                .iter()
                .zip(&distances[worst])
                .enumerate()
                .map(|(k, (c, d))| ClusterDistance {
                    cluster: k + 1,
                    boundary: c.boundary,
                    outlier_radius: self.outlier_radius(c),
                    distance: *d,
                    outside: *d > self.outlier_radius(c),
                })
                .collect(),
            scores: (0..scores.nrows()).map(|i| row(&scores, i)).collect(),
        })
    }

    /// How far PCA point `p` lies beyond the nearest cluster's outlier
    /// radius; positive means outside every cluster: an outlier.
    pub fn beyond(&self, p: &[f64]) -> f64 {
        self.clusters
            .iter()
            .map(|c| sq_dist(p, &c.centroid).sqrt() - self.outlier_radius(c))
            .fold(f64::INFINITY, f64::min)
    }

    /// Beyond this distance from its centroid a window is outside a cluster.
    pub fn outlier_radius(&self, cluster: &Cluster) -> f64 {
        cluster.boundary * (1.0 + self.boundary_margin)
    }

    /// The verdict on a time series holding the model's channel.
    pub fn diagnose_series(&self, series: &TimeSeries) -> Result<Verdict> {
        self.diagnose(self.measurement.analysed(series)?)
    }

    pub fn save(&self, path: &Path) -> Result<()> {
        crate::write_atomically(path, |file| {
            serde_json::to_writer_pretty(std::io::BufWriter::new(file), self)?;
            Ok(())
        })
    }

    /// Reads a model file; a wrong version or a damaged file is an error.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let value: serde_json::Value = serde_json::from_str(&text).with_context(|| {
            format!(
                "{} is not a model file (invalid or truncated JSON)",
                path.display()
            )
        })?;
        match value.get("schema_version").and_then(|v| v.as_u64()) {
            Some(v) if v == SCHEMA_VERSION as u64 => {}
            Some(v) => bail!(
                "{} has model schema version {v}; this program reads version {SCHEMA_VERSION}",
                path.display()
            ),
            None => bail!("{} is not a model file (no schema_version)", path.display()),
        }
        serde_json::from_value(value)
            .with_context(|| format!("{} is not a valid model file", path.display()))
    }
}

fn row(m: &DMatrix<f64>, i: usize) -> Vec<f64> {
    m.row(i).iter().copied().collect()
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
    /// PCA scores of every window.
    #[serde(skip)]
    pub scores: Vec<Vec<f64>>,
}
