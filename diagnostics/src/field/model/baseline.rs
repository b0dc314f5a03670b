//! A car's own baseline, as condition monitoring keeps one for any machine.
//!
//! The fleet model must allow for every car of the population, so a 10-20 %
//! loss hides in the tolerances. A car's own healthy drives say where its
//! inputs lie; a later drive is judged by how far it moved from there, and
//! whether the move is one a fault makes.
//!
//! All of it is in the field model's scaled inputs, the speed left out:
//! - the fleet's healthy mean at speed v on a road of level L (the road as
//!   the car's own wheels feel it), a quadratic in ln v and L;
//! - a car's offset from it, the mean over its baseline drives, and how
//!   the offset moves with the road's level, fitted over those drives
//!   with a ridge: a car whose dampers are digressive works otherwise on a
//!   rougher road, and one constant offset cannot follow it;
//! - a drive's residual, its inputs less the fleet's mean at its speed and
//!   level and less its car's offset at that level;
//! - how each fault moves the inputs per percent (its direction), from the
//!   fleet's training runs of small and moderate faults;
//! - how a healthy car's residuals spread from drive to drive (payload,
//!   road, speed, noise), from half the calibration cars, and how the
//!   spread grows with the square of how far a drive's road level lies
//!   from its baseline drives': a slope from a few drives says less the
//!   further it reaches, and a design unlike the fleet's bends away from
//!   it;
//! - the statistic: the largest, over the faults, squared projection of
//!   the residual on a fault's direction, whitened by that spread (the
//!   generalized likelihood ratio of a fault of unknown size), and its
//!   threshold, which a given share of the other half's healthy drives
//!   exceed: drives that fitted nothing of it.

use anyhow::{Context, Result, bail};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::field::model::FieldModel;
use crate::field::model::condition::{CLASSES, Component, Condition, class_names};
use crate::field::model::speed::DriveSpeed;

/// How a fleet baseline is fitted.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BaselineParams {
    /// Healthy drives a car's baseline needs, as its calibration had.
    pub drives: usize,
    /// The share of healthy calibration drives the threshold lets through.
    pub false_alarm_rate: f64,
    /// Of the spread's covariance, the share moved onto its diagonal: 64
    /// inputs from a few hundred drives need it to be invertible and to hold
    /// on cars it was not fitted on.
    pub shrinkage: f64,
    /// Faults up to this reduction, percent, give the directions: large
    /// enough that the car-to-car spread of the training runs averages out,
    /// small enough that a fault still moves the inputs in proportion.
    pub direction_max_reduction: f64,
    /// A drive is judged against its car's baseline only within this factor
    /// of the baseline drives' speeds: how a car differs from the fleet
    /// changes with speed, and a few drives say it only where they went.
    pub speed_margin: f64,
}

impl Default for BaselineParams {
    fn default() -> Self {
        BaselineParams {
            drives: 5,
            false_alarm_rate: 0.01,
            shrinkage: 0.05,
            direction_max_reduction: 40.0,
            speed_margin: 1.2,
        }
    }
}

impl BaselineParams {
    pub fn check(&self) -> Result<()> {
        if self.drives < 2 {
            bail!("baseline.fit.drives = {} must be at least 2", self.drives);
        }
        if !(self.false_alarm_rate > 0.0 && self.false_alarm_rate < 0.5) {
            bail!(
                "baseline.fit.false_alarm_rate = {} must be in (0, 0.5)",
                self.false_alarm_rate
            );
        }
        if !(self.shrinkage > 0.0 && self.shrinkage <= 1.0) {
            bail!(
                "baseline.fit.shrinkage = {} must be in (0, 1]",
                self.shrinkage
            );
        }
        if !(self.direction_max_reduction > 0.0 && self.direction_max_reduction <= 100.0) {
            bail!(
                "baseline.fit.direction_max_reduction = {} % must be in (0, 100]",
                self.direction_max_reduction
            );
        }
        if !(self.speed_margin.is_finite() && self.speed_margin >= 1.0) {
            bail!(
                "baseline.fit.speed_margin = {} must be >= 1",
                self.speed_margin
            );
        }
        Ok(())
    }
}

/// What the fleet knows of every car's baseline; part of a field model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FleetBaseline {
    pub params: BaselineParams,
    /// Input by input, the healthy fleet's mean in [`basis`].
    pub healthy: Vec<[f64; BASIS]>,
    /// The ridge on a car's slope against the road's level: the one of
    /// [`RIDGES`] whose baselines left the calibration drives' residuals
    /// least.
    pub slope_ridge: f64,
    /// Fault class by fault class (1, 2, ...), how one percent moves the
    /// inputs.
    pub directions: Vec<Vec<f64>>,
    /// The covariance of a healthy drive's residual on its baseline drives'
    /// mean road level, and its growth per squared unit of level away from
    /// it, each row by row.
    pub spread: Vec<f64>,
    pub spread_per_level: Vec<f64>,
    /// Beyond this statistic a drive has changed.
    pub threshold: f64,
    /// The healthy calibration drives, and the share beyond the threshold.
    pub calibration_drives: usize,
    pub calibration_false_alarms: f64,
}

/// One car's healthy signature: its own file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarBaseline {
    pub schema_version: u32,
    pub kind: String,
    /// The fleet baseline it was learned against, by a hash of it: another
    /// model's inputs are scaled otherwise.
    pub model: String,
    /// How many drives it learned from, and the speeds they went at, m/s.
    pub drives: usize,
    pub speed_range: [f64; 2],
    /// Its mean offset from the fleet's healthy mean, input by input, at
    /// the mean road level of its drives.
    pub offset: Vec<f64>,
    /// How the offset moves per unit of road level, input by input.
    pub slope: Vec<f64>,
    /// The mean road level of its drives, and the sum of their squared
    /// distances from it.
    pub level: f64,
    pub level_spread: f64,
    /// Where it came from, for people.
    pub provenance: serde_json::Value,
}

pub const CAR_KIND: &str = "car-baseline";
const CAR_SCHEMA_VERSION: u32 = 2;

/// What a drive says against its car's baseline.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaselineVerdict {
    /// The drive moved from its car's baseline as a fault does, beyond the
    /// threshold.
    pub changed: bool,
    /// The fault whose direction fits the move best, and its size, percent.
    pub corner: Option<usize>,
    pub component: Option<Component>,
    pub reduction: f64,
    pub statistic: f64,
    pub threshold: f64,
    /// The share of healthy calibration drives beyond the threshold.
    pub false_alarm_rate: f64,
    /// Why the drive was not judged against the baseline, if it was not.
    pub unknown_reason: Option<String>,
    pub drives: usize,
}

impl BaselineVerdict {
    /// The verdict on a drive of a car that has no baseline, and why.
    pub fn not_learned(why: String) -> Self {
        BaselineVerdict {
            changed: false,
            corner: None,
            component: None,
            reduction: 0.0,
            statistic: 0.0,
            threshold: 0.0,
            false_alarm_rate: 0.0,
            unknown_reason: Some(format!("no baseline was learned ({why})")),
            drives: 0,
        }
    }

    pub fn text(&self) -> String {
        let against = format!("against this car's baseline of {} drives", self.drives);
        if let Some(why) = &self.unknown_reason {
            return format!("{against}: not judged, {why}\n");
        }
        let like = Condition {
            corner: self.corner,
            component: self.component,
            reduction: self.reduction,
        };
        match self.changed {
            true => format!(
                "{against}: CHANGED, as {} {:.0} % weaker does \
                 (statistic {:.1} > {:.1}, which {:.1} % of healthy drives exceed)\n",
                like.name(),
                self.reduction,
                self.statistic,
                self.threshold,
                100.0 * self.false_alarm_rate
            ),
            false => format!(
                "{against}: no change (statistic {:.1} <= {:.1})\n",
                self.statistic, self.threshold
            ),
        }
    }
}

/// Terms of the healthy mean's basis.
const BASIS: usize = 6;

/// The basis of the healthy mean: a quadratic in ln v and the road's
/// level.
fn basis(speed: f64, level: f64) -> [f64; BASIS] {
    let l = speed.ln();
    [1.0, l, l * l, level, level * l, level * level]
}

/// The ridges a car's slope is tried with: from a slope that its drives
/// alone say to none at all.
const RIDGES: [f64; 6] = [0.01, 0.03, 0.1, 0.3, 1.0, 1e6];

/// A drive: the model's scaled inputs, the speed left out, its speed and
/// the road's level its sensors felt.
#[derive(Clone, Debug, PartialEq)]
pub struct DriveInputs {
    pub inputs: Vec<f64>,
    pub speed: DriveSpeed,
    pub level: f64,
}

impl DriveInputs {
    pub fn of(model: &FieldModel, features: &[f64], speed: DriveSpeed, level: f64) -> Self {
        let mut inputs = model.scaled(features, speed.mean);
        inputs.pop();
        DriveInputs {
            inputs,
            speed,
            level,
        }
    }
}

/// The fleet's healthy mean of each input in [`basis`], fitted by least
/// squares on the healthy `training` runs.
fn healthy_mean(training: &[(DriveInputs, Condition)]) -> Result<Vec<[f64; BASIS]>> {
    let n = training.first().context("no training runs")?.0.inputs.len();
    let healthy: Vec<&DriveInputs> = training
        .iter()
        .filter(|(_, c)| c.is_healthy())
        .map(|(d, _)| d)
        .collect();
    if healthy.len() < 10 {
        bail!("a fleet baseline needs at least 10 healthy training runs");
    }
    let design = DMatrix::from_fn(healthy.len(), BASIS, |i, j| {
        basis(healthy[i].speed.mean, healthy[i].level)[j]
    });
    let targets = DMatrix::from_fn(healthy.len(), n, |i, j| healthy[i].inputs[j]);
    let coefficients = design
        .svd(true, true)
        .solve(&targets, 1e-12)
        .map_err(|e| anyhow::anyhow!("the healthy mean cannot be fitted: {e}"))?;
    Ok((0..n)
        .map(|j| std::array::from_fn(|k| coefficients[(k, j)]))
        .collect())
}

impl FleetBaseline {
    /// From the fleet's `training` runs (the healthy mean and the fault
    /// directions) and `calibration` cars' healthy drives, each drive in
    /// turn judged against the baseline of its car's first `drives`
    /// others: the even cars' residuals choose the slope's ridge and fit
    /// the spread, the odd cars' set the threshold.
    pub fn fit(
        training: &[(DriveInputs, Condition)],
        calibration: &[Vec<DriveInputs>],
        params: &BaselineParams,
    ) -> Result<Self> {
        params.check()?;
        let mut fleet = FleetBaseline {
            params: params.clone(),
            healthy: healthy_mean(training)?,
            slope_ridge: RIDGES[0],
            directions: Vec::new(),
            spread: Vec::new(),
            spread_per_level: Vec::new(),
            threshold: 0.0,
            calibration_drives: 0,
            calibration_false_alarms: 0.0,
        };
        fleet.directions = (1..CLASSES)
            .map(|class| fleet.direction(training, class))
            .collect::<Result<_>>()?;
        let (spread, threshold): (Vec<_>, Vec<_>) = calibration
            .iter()
            .enumerate()
            .partition(|(i, _)| i % 2 == 0);
        let unzip = |cars: Vec<(usize, &Vec<DriveInputs>)>| -> Vec<Vec<DriveInputs>> {
            cars.into_iter().map(|(_, car)| car.clone()).collect()
        };
        let (spread, threshold) = (unzip(spread), unzip(threshold));
        fleet.slope_ridge = fleet.best_ridge(&spread);
        let residuals = fleet.calibration_residuals(&spread);
        fleet.fit_spread(&residuals)?;
        fleet.set_threshold(&fleet.calibration_residuals(&threshold))?;
        Ok(fleet)
    }

    /// The ridge of [`RIDGES`] whose baselines leave the healthy drives of
    /// `cars` the least residual.
    fn best_ridge(&self, cars: &[Vec<DriveInputs>]) -> f64 {
        let size = |ridge: f64| {
            let fleet = FleetBaseline {
                slope_ridge: ridge,
                ..self.clone()
            };
            let residuals = fleet.calibration_residuals(cars);
            let total: f64 = residuals.iter().flat_map(|(r, _)| r).map(|r| r * r).sum();
            total / residuals.len().max(1) as f64
        };
        RIDGES
            .into_iter()
            .map(|ridge| (size(ridge), ridge))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map_or(RIDGES[0], |(_, ridge)| ridge)
    }

    /// How the faults of `class` move a drive's inputs per percent: the
    /// mean over the training runs of small and moderate such faults.
    fn direction(&self, training: &[(DriveInputs, Condition)], class: usize) -> Result<Vec<f64>> {
        let n = self.healthy.len();
        let mut sum = vec![0.0; n];
        let mut runs = 0;
        for (d, c) in training.iter().filter(|(_, c)| {
            c.class() == class && c.reduction <= self.params.direction_max_reduction
        }) {
            for (j, r) in self.off_fleet(d).iter().enumerate() {
                sum[j] += r / c.reduction;
            }
            runs += 1;
        }
        if runs == 0 {
            bail!(
                "no training run of {} at {} % or less gives its direction",
                class_names()[class],
                self.params.direction_max_reduction
            );
        }
        Ok(sum.iter().map(|v| v / runs as f64).collect())
    }

    /// Each calibration drive's residual against the baseline of its car's
    /// first `drives` others, where their speeds cover it, and how far its
    /// road level lies from theirs.
    fn calibration_residuals(&self, calibration: &[Vec<DriveInputs>]) -> Vec<(Vec<f64>, f64)> {
        let params = &self.params;
        calibration
            .iter()
            .filter(|car| car.len() > params.drives)
            .flat_map(|car| {
                (0..car.len()).map(move |i| {
                    let others: Vec<&DriveInputs> = (0..car.len())
                        .filter(|&j| j != i)
                        .take(params.drives)
                        .map(|j| &car[j])
                        .collect();
                    let baseline = self.learn_from(&others);
                    let covered = baseline.covers(car[i].speed, params.speed_margin);
                    let moved = car[i].level - baseline.level;
                    ((self.residual(&baseline, &car[i]), moved), covered)
                })
            })
            .filter(|(_, covered)| *covered)
            .map(|(r, _)| r)
            .collect()
    }

    /// The spread of healthy drives' `residuals` (each with how far its road
    /// level moved from its baseline's): by moments, each element of the
    /// covariance a line in the squared move, and each part cut to what a
    /// covariance can be.
    fn fit_spread(&mut self, residuals: &[(Vec<f64>, f64)]) -> Result<()> {
        let n = self.healthy.len();
        if residuals.len() < 2 * n {
            bail!(
                "{} calibration drives of half the calibration cars within their baselines' \
                 speeds; a fleet baseline of {n} inputs needs at least {}",
                residuals.len(),
                2 * n
            );
        }
        let m = residuals.len() as f64;
        let r = DMatrix::from_fn(residuals.len(), n, |i, j| residuals[i].0[j]);
        let x = DVector::from_iterator(residuals.len(), residuals.iter().map(|(_, d)| d * d));
        let centred = x.add_scalar(-x.mean());
        let var = centred.norm_squared() / m;
        let mean = r.transpose() * &r / m;
        let weighted = r.transpose() * DMatrix::from_diagonal(&centred) * &r / m;
        let per_level = match var > 0.0 {
            true => weighted / var,
            false => DMatrix::zeros(n, n),
        };
        let on_level = mean - &per_level * x.mean();
        self.spread = as_covariance(on_level).iter().copied().collect();
        self.spread_per_level = as_covariance(per_level).iter().copied().collect();
        self.precision(0.0)?;
        Ok(())
    }

    /// The inverse of a healthy drive's spread at a road level `moved` from
    /// its baseline's, shrunk towards the diagonal.
    fn precision(&self, moved: f64) -> Result<DMatrix<f64>> {
        let n = self.healthy.len();
        let on_level = DMatrix::from_column_slice(n, n, &self.spread);
        let per_level = DMatrix::from_column_slice(n, n, &self.spread_per_level);
        let mut covariance = on_level + per_level * (moved * moved);
        for i in 0..n {
            for j in 0..n {
                if i != j {
                    covariance[(i, j)] *= 1.0 - self.params.shrinkage;
                }
            }
        }
        Ok(covariance
            .cholesky()
            .context("the calibration drives' spread is singular")?
            .inverse())
    }

    /// The threshold that the given share of healthy drives' `residuals`
    /// exceed.
    fn set_threshold(&mut self, residuals: &[(Vec<f64>, f64)]) -> Result<()> {
        let m = residuals.len();
        if m == 0 {
            bail!("no calibration drive of the threshold's cars lies within its baseline's speeds");
        }
        let mut statistics: Vec<f64> = (residuals.iter())
            .map(|(r, moved)| Ok(self.best_fault(r, *moved)?.0))
            .collect::<Result<_>>()?;
        statistics.sort_by(f64::total_cmp);
        // The largest value that no more than the given share exceed.
        let exceed = (self.params.false_alarm_rate * m as f64).floor() as usize;
        self.threshold = statistics[m - 1 - exceed];
        self.calibration_drives = m;
        self.calibration_false_alarms =
            statistics.iter().filter(|s| **s > self.threshold).count() as f64 / m as f64;
        Ok(())
    }

    /// A drive's inputs less the fleet's healthy mean at its speed and
    /// road level.
    fn off_fleet(&self, drive: &DriveInputs) -> Vec<f64> {
        let b = basis(drive.speed.mean, drive.level);
        drive
            .inputs
            .iter()
            .zip(&self.healthy)
            .map(|(x, c)| x - c.iter().zip(&b).map(|(c, b)| c * b).sum::<f64>())
            .collect()
    }

    /// The baseline of `drives` of one car, without a file's bookkeeping:
    /// `learn` names the fleet baseline it belongs to, which fitting, still
    /// building it, has no use for.
    fn learn_from(&self, drives: &[&DriveInputs]) -> CarBaseline {
        let n = self.healthy.len();
        let k = drives.len() as f64;
        let residuals: Vec<Vec<f64>> = drives.iter().map(|d| self.off_fleet(d)).collect();
        let level = drives.iter().map(|d| d.level).sum::<f64>() / k;
        let spread: f64 = drives.iter().map(|d| (d.level - level).powi(2)).sum();
        let offset: Vec<f64> = (0..n)
            .map(|j| residuals.iter().map(|r| r[j]).sum::<f64>() / k)
            .collect();
        let slope = (0..n)
            .map(|j| {
                let moved: f64 = (drives.iter().zip(&residuals))
                    .map(|(d, r)| (d.level - level) * (r[j] - offset[j]))
                    .sum();
                moved / (spread + self.slope_ridge)
            })
            .collect();
        let low = drives
            .iter()
            .map(|d| d.speed.low)
            .fold(f64::INFINITY, f64::min);
        let high = drives.iter().map(|d| d.speed.high).fold(0.0, f64::max);
        CarBaseline {
            schema_version: CAR_SCHEMA_VERSION,
            kind: CAR_KIND.into(),
            model: String::new(),
            drives: drives.len(),
            speed_range: [low, high],
            offset,
            slope,
            level,
            level_spread: spread,
            provenance: serde_json::Value::Null,
        }
    }

    /// `drive` less the fleet's mean and less its car's offset at its
    /// road level, in units of a drive's own spread: the further from the
    /// baseline drives' levels, the less their slope says, as a
    /// regression's prediction error grows (1 + 1/k + d² S / (S + λ)² of
    /// a drive's variance, for k drives of spread S and the ridge λ).
    fn residual(&self, car: &CarBaseline, drive: &DriveInputs) -> Vec<f64> {
        let moved = drive.level - car.level;
        let (k, spread) = (car.drives as f64, car.level_spread);
        let uncertain = moved * moved * spread / (spread + self.slope_ridge).powi(2);
        let scale = (1.0 + 1.0 / k + uncertain).sqrt();
        (self
            .off_fleet(drive)
            .iter()
            .zip(&car.offset)
            .zip(&car.slope))
        .map(|((r, o), s)| (r - o - s * moved) / scale)
        .collect()
    }

    /// The statistic of `residual`, on a road level `moved` from its
    /// baseline's, the fault class (1, ...) that gives it and that fault's
    /// size, percent.
    fn best_fault(&self, residual: &[f64], moved: f64) -> Result<(f64, usize, f64)> {
        let w = self.precision(moved)?;
        let r = DVector::from_column_slice(residual);
        let wr = &w * &r;
        let mut best = (0.0, 0, 0.0);
        for (k, d) in self.directions.iter().enumerate() {
            let d = DVector::from_column_slice(d);
            let (along, norm) = (d.dot(&wr), d.dot(&(&w * &d)));
            // A fault weakens a part: only a positive size is one.
            let statistic = if along > 0.0 {
                along * along / norm
            } else {
                0.0
            };
            if statistic > best.0 {
                best = (statistic, k + 1, along / norm);
            }
        }
        Ok(best)
    }

    /// The hash a car's baseline names its fleet baseline by.
    pub fn id(&self) -> String {
        let json = serde_json::to_vec(self).expect("a fleet baseline serializes");
        let digest = Sha256::digest(&json);
        digest[..8].iter().map(|b| format!("{b:02x}")).collect()
    }

    /// One car's baseline from its healthy `drives`.
    pub fn learn(
        &self,
        drives: &[DriveInputs],
        provenance: serde_json::Value,
    ) -> Result<CarBaseline> {
        if drives.len() < self.params.drives {
            bail!(
                "{} drives given; a car's baseline needs at least {}, as its calibration had",
                drives.len(),
                self.params.drives
            );
        }
        let refs: Vec<&DriveInputs> = drives.iter().collect();
        Ok(CarBaseline {
            model: self.id(),
            provenance,
            ..self.learn_from(&refs)
        })
    }

    /// What `drive` says against `car`'s baseline.
    pub fn judge(&self, car: &CarBaseline, drive: &DriveInputs) -> Result<BaselineVerdict> {
        if car.model != self.id() {
            bail!(
                "the car's baseline was learned with another model ({}; this one is {})",
                car.model,
                self.id()
            );
        }
        let moved = drive.level - car.level;
        let (statistic, class, size) = self.best_fault(&self.residual(car, drive), moved)?;
        let unknown_reason = (!car.covers(drive.speed, self.params.speed_margin)).then(|| {
            format!(
                "its speeds {:.1}-{:.1} m/s are beyond the baseline's {:.1}-{:.1} m/s by more \
                 than a factor {}",
                drive.speed.low,
                drive.speed.high,
                car.speed_range[0],
                car.speed_range[1],
                self.params.speed_margin
            )
        });
        let changed = statistic > self.threshold && unknown_reason.is_none();
        let fault = Condition::of_class(class, 0.0);
        Ok(BaselineVerdict {
            changed,
            corner: fault.corner.filter(|_| changed),
            component: fault.component.filter(|_| changed),
            reduction: if changed { size.clamp(0.0, 100.0) } else { 0.0 },
            statistic,
            threshold: self.threshold,
            false_alarm_rate: self.calibration_false_alarms,
            unknown_reason,
            drives: car.drives,
        })
    }

    pub fn check(&self, inputs: usize) -> Result<()> {
        self.params.check()?;
        if self.healthy.len() != inputs
            || !(self.slope_ridge > 0.0 && self.slope_ridge.is_finite())
            || self.directions.len() != CLASSES - 1
            || self.directions.iter().any(|d| d.len() != inputs)
            || self.spread.len() != inputs * inputs
            || self.spread_per_level.len() != inputs * inputs
        {
            bail!(
                "baseline: {inputs} inputs need a healthy mean of {inputs}, {} directions of \
                 {inputs} and spreads of {inputs} x {inputs}",
                CLASSES - 1
            );
        }
        let numbers = self
            .healthy
            .iter()
            .flatten()
            .chain(self.directions.iter().flatten())
            .chain(&self.spread)
            .chain(&self.spread_per_level)
            .chain([&self.threshold]);
        if numbers.into_iter().any(|x| !x.is_finite()) || self.threshold <= 0.0 {
            bail!("baseline: a number is not finite, or the threshold is not above 0");
        }
        Ok(())
    }
}

/// The nearest covariance to a symmetric `matrix`: its negative
/// eigenvalues, which a moment fit of few drives can give, set to zero.
fn as_covariance(matrix: DMatrix<f64>) -> DMatrix<f64> {
    let symmetric = (&matrix + matrix.transpose()) * 0.5;
    let eigen = symmetric.symmetric_eigen();
    let kept = eigen.eigenvalues.map(|v| v.max(0.0));
    &eigen.eigenvectors * DMatrix::from_diagonal(&kept) * eigen.eigenvectors.transpose()
}

impl CarBaseline {
    /// Whether `speed` lies within `margin` of the baseline drives' speeds.
    fn covers(&self, speed: DriveSpeed, margin: f64) -> bool {
        speed.low >= self.speed_range[0] / margin && speed.high <= self.speed_range[1] * margin
    }

    pub fn save(&self, path: &std::path::Path) -> Result<()> {
        crate::kernel::model_file::save(path, self)
    }

    pub fn load(path: &std::path::Path) -> Result<Self> {
        crate::kernel::model_file::load(path)
    }
}

impl crate::kernel::model_file::ModelFile for CarBaseline {
    const SCHEMA_VERSION: u32 = CAR_SCHEMA_VERSION;

    fn check(&self) -> Result<()> {
        if self.kind != CAR_KIND {
            bail!("kind is '{}', not '{CAR_KIND}'", self.kind);
        }
        let [low, high] = self.speed_range;
        if self.drives < 2 || !(low > 0.0 && low <= high && high.is_finite()) {
            bail!("a car's baseline needs 2 drives or more and speeds 0 < low <= high");
        }
        if self
            .offset
            .iter()
            .chain(&self.slope)
            .any(|x| !x.is_finite())
            || self.offset.is_empty()
            || self.slope.len() != self.offset.len()
            || !(self.level.is_finite() && self.level_spread >= 0.0)
        {
            bail!(
                "its offset, slope or level holds a number that is not finite, or they differ in length"
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, Normal};

    /// Twelve inputs: fault class k moves input k - 1 by 0.05 per percent;
    /// the healthy mean rises with ln v on input 0; cars differ from one
    /// another by 0.5 on every input (a 10 % fault's move), a car's drives
    /// by 0.1. Half the cars, drawn at random, are digressive: their
    /// inputs move with the road's level, each by its own slope (0.8 per
    /// unit of level, about 0.5 from one road class to the next), and, if
    /// the fleet bends, by its own share of the level's square.
    struct Fleet {
        rng: ChaCha8Rng,
        /// The spread of a digressive car's inputs' moves with the level's
        /// square.
        bend: f64,
    }

    struct Car {
        offset: Vec<f64>,
        slope: Vec<f64>,
        bend: Vec<f64>,
    }

    const N: usize = CLASSES - 1;
    /// The road levels of three road classes.
    const LEVELS: [f64; 3] = [0.0, 0.6, 1.2];

    impl Fleet {
        fn car(&mut self) -> Car {
            let between = Normal::new(0.0, 0.5).unwrap();
            let slopes = Normal::new(0.0, 0.8).unwrap();
            let bends = Normal::new(0.0, self.bend.max(1e-12)).unwrap();
            let digressive = rand::RngExt::random::<bool>(&mut self.rng);
            let mut own = |spread: &Normal<f64>| -> Vec<f64> {
                (0..N)
                    .map(|_| match digressive {
                        true => spread.sample(&mut self.rng),
                        false => 0.0,
                    })
                    .collect()
            };
            let (slope, bend) = (own(&slopes), own(&bends));
            Car {
                offset: (0..N).map(|_| between.sample(&mut self.rng)).collect(),
                slope,
                bend,
            }
        }

        fn drive(&mut self, car: &Car, speed: f64, level: f64, fault: Condition) -> DriveInputs {
            let within = Normal::new(0.0, 0.1).unwrap();
            let mut inputs: Vec<f64> = (car.offset.iter().zip(&car.slope).zip(&car.bend))
                .map(|((o, s), b)| o + s * level + b * level * level)
                .map(|x| x + within.sample(&mut self.rng))
                .collect();
            inputs[0] += 0.3 * speed.ln();
            if !fault.is_healthy() {
                inputs[fault.class() - 1] += 0.05 * fault.reduction;
            }
            DriveInputs {
                inputs,
                speed: speed.into(),
                level,
            }
        }

        fn fitted() -> (Self, FleetBaseline) {
            Fleet::bending(0.0)
        }

        fn bending(bend: f64) -> (Self, FleetBaseline) {
            let mut fleet = Fleet {
                rng: ChaCha8Rng::seed_from_u64(7),
                bend,
            };
            let mut training = Vec::new();
            for i in 0..2800 {
                let speed = 8.0 + (i % 9) as f64 * 2.0;
                let condition = match i % CLASSES {
                    0 => Condition::HEALTHY,
                    c => Condition::of_class(c, 10.0 + 10.0 * ((i / CLASSES) % 4) as f64),
                };
                let car = fleet.car();
                let level = LEVELS[i % 3];
                training.push((fleet.drive(&car, speed, level, condition), condition));
            }
            for i in 0..30 {
                let car = fleet.car();
                let drive = fleet.drive(&car, 12.0, LEVELS[i % 3], Condition::HEALTHY);
                training.push((drive, Condition::HEALTHY));
            }
            let calibration: Vec<Vec<DriveInputs>> = (0..60)
                .map(|_| {
                    let car = fleet.car();
                    (0..8)
                        .map(|i| {
                            let speed = 9.0 + i as f64 * 2.0;
                            fleet.drive(&car, speed, LEVELS[i % 3], Condition::HEALTHY)
                        })
                        .collect()
                })
                .collect();
            let baseline = FleetBaseline::fit(&training, &calibration, &BaselineParams::default());
            (fleet, baseline.unwrap())
        }
    }

    /// Of 50 digressive cars, each learning from 5 drives on the two
    /// smoother roads: how many healthy later drives on the roughest road
    /// `fleet` calls changed, and how many 20 % faults there it finds.
    fn on_a_rougher_road(fleet: &mut Fleet, baseline: &FleetBaseline) -> (usize, usize) {
        let (mut false_alarms, mut found) = (0, 0);
        for _ in 0..50 {
            let car = loop {
                let car = fleet.car();
                if car.slope.iter().any(|s| *s != 0.0) {
                    break car;
                }
            };
            let drives: Vec<DriveInputs> = (0..5)
                .map(|i| {
                    fleet.drive(
                        &car,
                        10.0 + 2.0 * i as f64,
                        LEVELS[i % 2],
                        Condition::HEALTHY,
                    )
                })
                .collect();
            let own = baseline.learn(&drives, serde_json::Value::Null).unwrap();
            let healthy = fleet.drive(&car, 14.0, LEVELS[2], Condition::HEALTHY);
            false_alarms += baseline.judge(&own, &healthy).unwrap().changed as usize;
            let fault = Condition::fault(2, Component::Spring, 20.0);
            let faulty = fleet.drive(&car, 14.0, LEVELS[2], fault);
            let v = baseline.judge(&own, &faulty).unwrap();
            found += (v.changed && v.corner == Some(2)) as usize;
        }
        (false_alarms, found)
    }

    #[test]
    fn a_baseline_follows_a_road_rougher_than_its_drives_saw_and_still_finds_a_fault() {
        let (mut fleet, baseline) = Fleet::fitted();
        assert!(baseline.slope_ridge < 1.0, "{}", baseline.slope_ridge);
        let (false_alarms, found) = on_a_rougher_road(&mut fleet, &baseline);
        assert!(
            false_alarms <= 2,
            "{false_alarms} of 50 healthy drives changed"
        );
        assert!(found >= 40, "{found} of 50 faults found");
        // One constant offset per car, as a baseline without a slope keeps,
        // calls the rougher road a change.
        let constant = FleetBaseline {
            slope_ridge: 1e6,
            ..baseline.clone()
        };
        let (false_alarms, _) = on_a_rougher_road(&mut fleet, &constant);
        assert!(false_alarms >= 20, "{false_alarms} of 50 without a slope");
    }

    #[test]
    fn a_car_that_bends_away_from_its_slope_on_a_rougher_road_widens_its_spread_there() {
        let (mut fleet, baseline) = Fleet::bending(0.3);
        assert!(baseline.spread_per_level.iter().any(|v| *v != 0.0));
        let (false_alarms, found) = on_a_rougher_road(&mut fleet, &baseline);
        assert!(
            false_alarms <= 4,
            "{false_alarms} of 50 healthy drives changed"
        );
        assert!(found >= 30, "{found} of 50 faults found");
        // The spread of the baseline drives' own road levels alone calls
        // the bend a change.
        let flat = FleetBaseline {
            spread_per_level: vec![0.0; N * N],
            ..baseline.clone()
        };
        let (false_alarms, _) = on_a_rougher_road(&mut fleet, &flat);
        assert!(false_alarms >= 9, "{false_alarms} of 50 without the growth");
    }

    #[test]
    fn a_small_fault_is_found_against_the_cars_own_baseline_though_cars_differ_as_much() {
        let (mut fleet, baseline) = Fleet::fitted();
        baseline.check(N).unwrap();
        assert!(baseline.calibration_false_alarms <= 0.01);
        let mut false_alarms = 0;
        let mut errors = Vec::new();
        for _ in 0..50 {
            let car = fleet.car();
            let drives: Vec<DriveInputs> = (0..5)
                .map(|i| {
                    fleet.drive(
                        &car,
                        9.0 + 2.5 * i as f64,
                        LEVELS[i % 3],
                        Condition::HEALTHY,
                    )
                })
                .collect();
            let own = baseline.learn(&drives, serde_json::Value::Null).unwrap();
            let healthy = fleet.drive(&car, 15.0, LEVELS[1], Condition::HEALTHY);
            false_alarms += baseline.judge(&own, &healthy).unwrap().changed as usize;
            // 15 %: 0.75 on one input, 1.5 car-to-car spreads.
            let fault = Condition::fault(3, Component::Damper, 15.0);
            let v = baseline
                .judge(&own, &fleet.drive(&car, 15.0, LEVELS[1], fault))
                .unwrap();
            assert!(v.unknown_reason.is_none());
            if v.changed {
                assert_eq!((v.corner, v.component), (Some(3), Some(Component::Damper)));
                errors.push((v.reduction - 15.0).abs());
            }
        }
        assert!(
            false_alarms <= 2,
            "{false_alarms} of 50 healthy drives changed"
        );
        assert!(errors.len() >= 48, "{} of 50 faults found", errors.len());
        // A drive's spread, 0.1 on each input, is 2 % of this fault's size;
        // the fault's direction is learnt from 200 training runs of cars
        // that differ by 0.5 on each input.
        let mae = errors.iter().sum::<f64>() / errors.len() as f64;
        assert!(mae < 3.5, "the reduction is {mae} points off on average");
    }

    #[test]
    fn a_drive_beyond_the_baselines_speeds_is_not_judged_and_another_models_is_refused() {
        let (mut fleet, baseline) = Fleet::fitted();
        let car = fleet.car();
        let drives: Vec<DriveInputs> = (0..5)
            .map(|i| fleet.drive(&car, 10.0, LEVELS[i % 3], Condition::HEALTHY))
            .collect();
        let e = baseline
            .learn(&drives[..4], serde_json::Value::Null)
            .unwrap_err();
        assert!(e.to_string().contains("needs at least 5"), "{e}");
        let own = baseline.learn(&drives, serde_json::Value::Null).unwrap();
        let fault = Condition::fault(1, Component::Tyre, 50.0);
        let fast = baseline
            .judge(&own, &fleet.drive(&car, 13.0, LEVELS[0], fault))
            .unwrap();
        assert!(!fast.changed && fast.corner.is_none());
        let why = fast.unknown_reason.unwrap();
        assert!(why.contains("beyond the baseline's 10.0-10.0 m/s"), "{why}");
        let near = baseline
            .judge(&own, &fleet.drive(&car, 11.5, LEVELS[0], fault))
            .unwrap();
        assert!(near.changed && near.corner == Some(1));
        let other = FleetBaseline {
            threshold: baseline.threshold * 1.01,
            ..baseline.clone()
        };
        let e = other.judge(&own, &drives[0]).unwrap_err().to_string();
        assert!(e.contains("learned with another model"), "{e}");
    }
}
