//! Fitting the field model: the network, the alarm threshold and the
//! calibration from held-out runs, the references and the novelty radius.

use anyhow::{Result, bail};
use nalgebra::DMatrix;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::field::model::*;
use crate::kernel::ml::evaluate::stratified_folds;
use crate::kernel::ml::{MlpParams, Scaler, sq_dist};
use crate::kernel::signal::sensor_check::SensorFault;

/// One labelled recording: its features, its speed and the car's state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub features: Vec<f64>,
    /// m/s.
    pub speed: f64,
    pub condition: Condition,
    /// The road's level its sensors felt ([`FeatureParams::level`]); a
    /// feature table does not keep it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub level: Option<f64>,
    /// What the sensor check found on the recording as logged, noise and
    /// all, where its run asks for the check: a car's baseline refuses such
    /// a drive. A feature table does not keep it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor_fault: Option<SensorFault>,
}

/// How the model is fitted.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrainParams {
    pub mlp: MlpParams,
    /// The training runs of the named condition, nearest by the faulty
    /// corner's features and the speed, whose reductions are averaged for
    /// the severity.
    pub neighbours: usize,
    /// A run is unknown beyond this quantile of the training runs' own
    /// distances to their nearest other training run, widened by
    /// `novelty_margin`.
    pub novelty_quantile: f64,
    pub novelty_margin: f64,
    /// The share of healthy cars the model may call faulty, measured on
    /// the training runs out of fold: a fault is named only when the
    /// network's probability of one exceeds what all but this share of the
    /// healthy runs reach when held out.
    pub false_alarm_rate: f64,
    /// Folds of the cross-validation that sets the alarm threshold.
    pub folds: usize,
    /// Faults milder than this, percent, are left out of training: they
    /// move the features less than the road does, and learnt as faults they
    /// teach the network to call healthy cars faulty.
    pub min_reduction: f64,
    /// All four dampers worn alike are learnt from this reduction, percent,
    /// on: the fleet's own dampers differ by their tolerances and designs
    /// (a digressive damper is a softer one on a rough road) by more than a
    /// milder wear, which learnt teaches the network to call healthy cars
    /// worn.
    pub min_all_dampers_reduction: f64,
}

impl Default for TrainParams {
    fn default() -> Self {
        TrainParams {
            mlp: MlpParams {
                hidden: vec![32, 16],
                ..MlpParams::default()
            },
            neighbours: 5,
            novelty_quantile: 0.99,
            novelty_margin: 0.25,
            false_alarm_rate: 0.01,
            folds: 5,
            min_reduction: 20.0,
            min_all_dampers_reduction: 80.0,
        }
    }
}

impl TrainParams {
    /// Whether a run of `condition` is learnt, not only counted by the
    /// calibration.
    fn learns(&self, condition: &Condition) -> bool {
        let from = match condition.class() {
            ALL_DAMPERS => self.min_all_dampers_reduction,
            _ => self.min_reduction,
        };
        condition.is_healthy() || condition.reduction >= from
    }

    pub fn check(&self) -> Result<()> {
        if self.neighbours == 0 {
            bail!("train.neighbours must be at least 1");
        }
        if !(0.0..=1.0).contains(&self.novelty_quantile) {
            bail!(
                "train.novelty_quantile = {} must be in [0, 1]",
                self.novelty_quantile
            );
        }
        if !(self.novelty_margin.is_finite() && self.novelty_margin >= 0.0) {
            bail!(
                "train.novelty_margin = {} must be >= 0",
                self.novelty_margin
            );
        }
        if !(0.0..1.0).contains(&self.false_alarm_rate) {
            bail!(
                "train.false_alarm_rate = {} must be in [0, 1)",
                self.false_alarm_rate
            );
        }
        for (name, v) in [
            ("min_reduction", self.min_reduction),
            ("min_all_dampers_reduction", self.min_all_dampers_reduction),
        ] {
            if !(0.0..=100.0).contains(&v) {
                bail!("train.{name} = {v} must be a percentage 0-100");
            }
        }
        if self.folds < 2 {
            bail!("train.folds = {} must be at least 2", self.folds);
        }
        if self.mlp.hidden.contains(&0) || self.mlp.starts == 0 {
            bail!("train.mlp needs hidden layers of at least one unit and one start");
        }
        Ok(())
    }
}

impl FieldModel {
    /// Fits the scaler, the network and the references on `samples`.
    pub fn fit(
        samples: &[Sample],
        seconds: f64,
        sensors: Sensors,
        features: FeatureParams,
        params: &TrainParams,
        provenance: serde_json::Value,
    ) -> Result<Self> {
        sensors.check()?;
        features.check(sensors.sample_rate)?;
        params.check()?;
        let n = features.names().len();
        if let Some(s) = samples.iter().find(|s| s.features.len() != n) {
            bail!("a sample has {} features, not {n}", s.features.len());
        }
        // Mild faults are not learnt, but a car in the field may have one:
        // the calibration counts what the model says of them.
        let (samples, mild): (Vec<&Sample>, Vec<&Sample>) =
            samples.iter().partition(|s| params.learns(&s.condition));
        let classes: Vec<usize> = samples.iter().map(|s| s.condition.class()).collect();
        for c in 0..CLASSES {
            if !classes.contains(&c) {
                bail!("no training run is of the class '{}'", class_names()[c]);
            }
        }
        let x = input_matrix(&samples, n);
        let (held_out, mild_held_out) = out_of_fold(&x, &classes, &input_matrix(&mild, n), params)?;
        let alarm_threshold = alarm_threshold(&held_out, &classes, params);
        let calibration = Calibration::fit(
            &vstack(&held_out, &mild_held_out),
            &[
                classes.clone(),
                mild.iter().map(|s| s.condition.class()).collect(),
            ]
            .concat(),
            alarm_threshold,
        )?;
        let scaler = Scaler::fit(&x);
        let z = scaler.transform(&x);
        let network = params.mlp.fit(&z, &classes, CLASSES)?;
        let references = references(&samples, &z, &classes);
        let novelty_radius = novelty_radius(&references, params);
        let speeds = samples.iter().map(|s| s.speed);
        let mut input_names = features.names();
        input_names.push("ln_speed".into());
        Ok(FieldModel {
            schema_version: SCHEMA_VERSION,
            kind: KIND.into(),
            sensors,
            seconds,
            features,
            input_names,
            speed_min: speeds.clone().fold(f64::INFINITY, f64::min),
            speed_max: speeds.fold(f64::NEG_INFINITY, f64::max),
            scaler,
            network,
            references,
            novelty_radius,
            alarm_threshold,
            calibration,
            train: params.clone(),
            baseline: None,
            provenance,
        })
    }
}

/// The model's inputs of `samples`, `n` features and the speed, a row each.
fn input_matrix(samples: &[&Sample], n: usize) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = samples
        .iter()
        .map(|s| inputs(&s.features, s.speed))
        .collect();
    DMatrix::from_fn(rows.len(), n + 1, |r, c| rows[r][c])
}

/// Each training run's scaled inputs `z`, its class and its reduction.
fn references(samples: &[&Sample], z: &DMatrix<f64>, classes: &[usize]) -> Vec<Reference> {
    samples
        .iter()
        .enumerate()
        .map(|(i, s)| Reference {
            inputs: z.row(i).iter().copied().collect(),
            class: classes[i],
            reduction: s.condition.reduction,
        })
        .collect()
}

/// Every training run's class probabilities from a network that did not
/// see it: stratified folds, each fold predicted by a network (and scaler)
/// fitted on the others. The rows of `extra`, which no network learns, are
/// shared out among the folds' networks in turn.
fn out_of_fold(
    x: &DMatrix<f64>,
    classes: &[usize],
    extra: &DMatrix<f64>,
    params: &TrainParams,
) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let folds = stratified_folds(classes, params.folds, params.mlp.seed);
    type Rows = Vec<(usize, Vec<f64>)>;
    let predicted: Vec<(Rows, Rows)> = (0..params.folds)
        .into_par_iter()
        .map(|k| {
            let train: Vec<usize> = (0..classes.len()).filter(|&i| folds[i] != k).collect();
            let test: Vec<usize> = (0..classes.len()).filter(|&i| folds[i] == k).collect();
            let others: Vec<usize> = (0..extra.nrows())
                .filter(|i| i % params.folds == k)
                .collect();
            let fitted = x.select_rows(&train);
            let scaler = Scaler::fit(&fitted);
            let labels: Vec<usize> = train.iter().map(|&i| classes[i]).collect();
            let network = params
                .mlp
                .fit(&scaler.transform(&fitted), &labels, CLASSES)?;
            let rows = |m: &DMatrix<f64>, at: &[usize]| -> Rows {
                let p = network.predict_proba(&scaler.transform(&m.select_rows(at)));
                at.iter()
                    .enumerate()
                    .map(|(r, &i)| (i, p.row(r).iter().copied().collect()))
                    .collect()
            };
            Ok((rows(x, &test), rows(extra, &others)))
        })
        .collect::<Result<_>>()?;
    let mut p = DMatrix::zeros(classes.len(), CLASSES);
    let mut q = DMatrix::zeros(extra.nrows(), CLASSES);
    for (mine, theirs) in predicted {
        for (i, row) in mine {
            p.row_mut(i).copy_from_slice(&row);
        }
        for (i, row) in theirs {
            q.row_mut(i).copy_from_slice(&row);
        }
    }
    Ok((p, q))
}

/// `a` above `b`.
fn vstack(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(a.nrows() + b.nrows(), a.ncols(), |r, c| {
        if r < a.nrows() {
            a[(r, c)]
        } else {
            b[(r - a.nrows(), c)]
        }
    })
}

/// The alarm threshold: the `false_alarm_rate` quantile of the healthy
/// training runs' held-out probability of being healthy; at most 0.5, so
/// that a fault is named only when more likely than not.
fn alarm_threshold(held_out: &DMatrix<f64>, classes: &[usize], params: &TrainParams) -> f64 {
    let mut healthy: Vec<f64> = (0..classes.len())
        .filter(|&i| classes[i] == 0)
        .map(|i| held_out[(i, 0)])
        .collect();
    healthy.sort_by(f64::total_cmp);
    let at = ((healthy.len() - 1) as f64 * params.false_alarm_rate).round() as usize;
    healthy[at].min(0.5)
}

/// The quantile `q` of the references' distances to their nearest other
/// reference, widened by the margin.
fn novelty_radius(references: &[Reference], params: &TrainParams) -> f64 {
    let mut nearest: Vec<f64> = references
        .iter()
        .enumerate()
        .map(|(i, a)| {
            references
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != i)
                .map(|(_, b)| sq_dist(&a.inputs, &b.inputs))
                .fold(f64::INFINITY, f64::min)
                .sqrt()
        })
        .collect();
    nearest.sort_by(f64::total_cmp);
    let at = ((nearest.len() - 1) as f64 * params.novelty_quantile).round() as usize;
    nearest[at] * (1.0 + params.novelty_margin)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::model::calibration::decide;

    #[test]
    fn the_alarm_threshold_ranks_healthy_runs_the_network_is_sure_are_faulty() {
        // 100 healthy runs held out, P(healthy) from 1e-30 to 0.5: as a
        // probability of a fault, the first half would all be 1.0.
        let p: Vec<f64> = (0..100)
            .map(|i| 10f64.powf(-30.0 + 0.3 * i as f64))
            .collect();
        let held_out = DMatrix::from_fn(100, CLASSES, |r, c| match c {
            0 => p[r],
            1 => 1.0 - p[r],
            _ => 0.0,
        });
        let params = TrainParams {
            false_alarm_rate: 0.01,
            ..TrainParams::default()
        };
        let threshold = alarm_threshold(&held_out, &[0; 100], &params);
        assert_eq!(threshold, p[1]);
        let named: Vec<usize> = (0..100)
            .map(|r| {
                decide(
                    &held_out.row(r).iter().copied().collect::<Vec<_>>(),
                    threshold,
                )
            })
            .collect();
        assert_eq!(named.iter().filter(|c| **c != 0).count(), 1);
        assert_eq!(named[0], 1);
    }
}
