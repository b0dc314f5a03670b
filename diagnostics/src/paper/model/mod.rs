//! The paper's diagnosis model (Sections 4-6): z-score, PCA, K-means
//! clusters with boundaries, and the neural network. Fitted on a dataset,
//! saved as JSON, and applied to a measured signal to give a verdict that
//! says whether it can be trusted.

use std::path::Path;

use anyhow::{Result, bail};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::kernel::ml::evaluate::Score;
use crate::kernel::ml::{Mlp, MlpParams, Pca, Scaler, mlp, sq_dist};
use crate::kernel::signal::features::FeatureParams;
use crate::kernel::signal::series::Measurement;
use crate::paper::dataset::Dataset;
use crate::paper::labels::LabelTable;

mod training;
mod verdict;

pub use training::{
    GapPrediction, KFold, RunHoldout, TrainParams, Validation, holdout_mask, write_dataset,
};
use training::{Parts, scaled_rows, train_and_validate};
pub use verdict::{ClusterDistance, Observation, Verdict};

/// Row `i` of `m` as a vector.
fn row(m: &DMatrix<f64>, i: usize) -> Vec<f64> {
    m.row(i).iter().copied().collect()
}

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
        scenario: &crate::paper::plan::Scenario,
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
    pub noise: Option<crate::kernel::signal::noise::Noise>,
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
        let scaler = Scaler::fit(&x.select_rows(scale));
        let network = params.fit(&scaler.transform(&x.select_rows(train)), labels, classes)?;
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
        for (&i, class) in rows
            .iter()
            .zip(self.classifier.predict(&x.select_rows(&rows)))
        {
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
        crate::kernel::model_file::save(path, self)
    }

    /// Reads and checks a model file; a wrong version, a damaged file or
    /// inconsistent contents are an error naming the file.
    pub fn load(path: &Path) -> Result<Self> {
        crate::kernel::model_file::load(path)
    }
}

impl crate::kernel::model_file::ModelFile for PaperModel {
    const SCHEMA_VERSION: u32 = SCHEMA_VERSION;

    fn check(&self) -> Result<()> {
        PaperModel::check(self)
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
}
