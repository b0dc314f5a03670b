//! The field study's test of a car's own baseline: cars of the population,
//! each driven a few times healthy to learn its baseline, then driven again
//! healthy and with a small fault of its own. Calibration cars set how far a
//! healthy car's drives stray from its baseline; other cars are judged.

use anyhow::{Context, Result};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::field::baseline;
use crate::field::design::DesignPart;
use crate::field::model::baseline::{BaselineVerdict, DriveInputs, FleetBaseline};
use crate::field::model::{COMPONENTS, Component, Condition, FieldModel, Sample};
use crate::field::plan::{BaselinePlan, FieldPlan, FieldRoad, Goals};
use crate::field::runs::FieldRun;
use crate::field::targets::{Target, at_least, at_most};
use crate::kernel::markdown::pct;
use crate::kernel::signal::noise::{Noise, seeds};

/// What a drive is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// One of the drives the car's baseline learns from.
    Baseline,
    /// A later drive, judged against the baseline.
    Test,
}

/// One drive of a car of the baseline study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CarDrive {
    /// The car's number, and whether it calibrates.
    pub car: usize,
    pub calibration: bool,
    pub role: Role,
    pub run: FieldRun,
}

/// Told apart from the other streams of a plan, the baseline study's seeds.
const BASELINE_STREAM: u64 = 0xB5AD_4ECE_DA1C_E2F6;

/// Every drive of the baseline study, car by car: the baseline drives, then
/// the healthy tests, then (for a judged car) its fault at each reduction,
/// then its four dampers worn alike at each reduction, as an ageing car's
/// are.
/// Each car keeps its build and tyres from drive to drive; its payload,
/// road, speed and noise change with every drive.
pub fn drives(plan: &FieldPlan) -> Vec<CarDrive> {
    let b = &plan.baseline;
    let t = &plan.target;
    let mut car_seeds = seeds(plan.seed ^ BASELINE_STREAM);
    let mut all = Vec::new();
    let held_out_cars = match plan.population.designs.held_out {
        Some(_) => b.held_out_cars,
        None => 0,
    };
    for car in 0..b.calibration_cars + b.cars + held_out_cars {
        let calibration = car < b.calibration_cars;
        let held_out = car >= b.calibration_cars + b.cars;
        let part = match held_out {
            true => DesignPart::HeldOut,
            false => DesignPart::Trained,
        };
        let mut rng = ChaCha8Rng::seed_from_u64(car_seeds.next().expect("endless"));
        let build = plan.population.draw_in(rng.random(), part);
        let corner = rng.random_range(1..=4);
        let component = Component::ALL[rng.random_range(0..COMPONENTS)];
        let mut conditions = vec![(Role::Baseline, Condition::HEALTHY); b.fit.drives];
        let tests = match calibration {
            true => b.calibration_tests,
            false => b.healthy_tests,
        };
        conditions.extend(std::iter::repeat_n((Role::Test, Condition::HEALTHY), tests));
        if !calibration {
            for &r in &b.reductions {
                conditions.push((Role::Test, Condition::fault(corner, component, r)));
            }
            for &r in &b.reductions {
                conditions.push((Role::Test, Condition::all_dampers(r)));
            }
        }
        for (i, (role, condition)) in conditions.into_iter().enumerate() {
            let n = t.classes.len();
            let class = match (held_out, role) {
                (false, _) => t.classes[rng.random_range(0..n)],
                (true, Role::Baseline) => t.classes[rng.random_range(0..(n - 1).max(1))],
                (true, Role::Test) => t.classes[n - 1],
            };
            let mut speed = || t.speed_min + (t.speed_max - t.speed_min) * rng.random::<f64>();
            let (from, to) = (speed(), speed());
            let ramp = rng.random::<f64>() < b.ramp_share;
            let to = if ramp { to } else { from };
            let payload = plan.population.payload;
            let mut draw = build;
            draw.payload = payload[0] + (payload[1] - payload[0]) * rng.random::<f64>();
            let rms = 0.005 + (t.noise_max - 0.005).max(0.0) * rng.random::<f64>();
            all.push(CarDrive {
                car,
                calibration,
                role,
                run: FieldRun {
                    id: format!("baseline/car {car}/drive {i}"),
                    set: match (calibration, held_out) {
                        (true, _) => "baseline calibration".into(),
                        (false, false) => "baseline".into(),
                        (false, true) => "baseline held out".into(),
                    },
                    road: FieldRoad::Iso(class),
                    speed: plan.analysed_speed(from, to),
                    ramp: ramp.then_some([from, to]),
                    noise: Noise {
                        rms,
                        seed: rng.random(),
                    },
                    // The FMU's seed is a 31-bit Integer.
                    road_seed: (rng.random::<u64>() >> 33) as i32,
                    condition,
                    car: draw,
                    check_sensors: true,
                },
            });
        }
    }
    all
}

/// A drive of a car, its inputs and its sample.
type CarDriven<'a> = (&'a CarDrive, DriveInputs, &'a Sample);

/// The drives that `keep` keeps, car by car, each with its inputs.
fn by_car<'a>(
    model: &FieldModel,
    drives: &'a [CarDrive],
    samples: &'a [Sample],
    keep: impl Fn(&CarDrive, &Sample) -> bool,
) -> Result<Vec<Vec<CarDriven<'a>>>> {
    let mut cars: Vec<Vec<CarDriven>> = Vec::new();
    for (d, s) in drives.iter().zip(samples) {
        if !keep(d, s) {
            continue;
        }
        let inputs = DriveInputs::of(model, &s.features, d.run.drive(), level(s)?);
        match cars.last_mut() {
            Some(car) if car[0].0.car == d.car => car.push((d, inputs, s)),
            _ => cars.push(vec![(d, inputs, s)]),
        }
    }
    Ok(cars)
}

/// The fleet baseline of `model`, from its `training` samples and the
/// calibration cars' healthy drives.
pub fn calibrate(
    model: &FieldModel,
    training: &[Sample],
    drives: &[CarDrive],
    samples: &[Sample],
    plan: &BaselinePlan,
) -> Result<FleetBaseline> {
    let trained = [model.speed_min, model.speed_max];
    let sound = |d: &CarDrive, s: &Sample| d.calibration && refusal(trained, d, s).is_none();
    let cars: Vec<Vec<DriveInputs>> = by_car(model, drives, samples, sound)?
        .into_iter()
        .map(|car| car.into_iter().map(|(_, inputs, _)| inputs).collect())
        .collect();
    let training: Vec<(DriveInputs, Condition)> = training
        .iter()
        .map(|s| {
            let inputs = DriveInputs::of(model, &s.features, s.speed.into(), level(s)?);
            Ok((inputs, s.condition))
        })
        .collect::<Result<_>>()?;
    FleetBaseline::fit(&training, &cars, &plan.fit)
}

/// The baseline study's figures, on the judged cars' later drives.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaselineStudy {
    pub calibration_cars: usize,
    pub cars: usize,
    /// The share of cars whose baseline was learned from their baseline
    /// drives: a car with a drive the CLI refuses has none, and its later
    /// drives are judged by the fleet model alone.
    pub learned: f64,
    /// Healthy drives each car's baseline learned from.
    pub drives: usize,
    pub threshold: f64,
    /// The healthy calibration drives the threshold was set on, and the
    /// share of them beyond it.
    pub calibration_drives: usize,
    pub calibration_false_alarms: f64,
    /// Later drives judged against their car's baseline, the others being
    /// beyond its speeds.
    pub judged: f64,
    pub healthy_drives: usize,
    /// Healthy later drives called faulty, by the fleet model (a fault not
    /// flagged unknown) or by the baseline (changed).
    pub false_alarms: f64,
    pub false_alarms_fleet: f64,
    /// Faults of one corner, reduction by reduction.
    pub by_reduction: Vec<BaselineDetection>,
    /// All four dampers worn alike, reduction by reduction: the fleet model
    /// learns them only from far worn, where a healthy digressive design no
    /// longer looks like them.
    pub worn_dampers: Vec<BaselineDetection>,
}

/// How the judged cars' faults of one reduction were found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaselineDetection {
    pub reduction: f64,
    pub drives: usize,
    /// Called faulty by the fleet model or the baseline; by each alone.
    pub detected: f64,
    pub fleet: f64,
    pub baseline: f64,
    /// Corner and component right: the baseline's when it changed, else the
    /// fleet model's.
    pub located: f64,
    /// Detected, component by component, of those among the faults.
    pub by_component: Vec<(Component, f64)>,
    /// Mean absolute error of the baseline's reduction where it changed
    /// and named the fault right, percentage points.
    pub severity_mae: Option<f64>,
}

/// One later drive of a judged car, and what each model said.
struct Judgement {
    truth: Condition,
    fleet_faulty: bool,
    fleet: Condition,
    baseline: BaselineVerdict,
}

impl Judgement {
    fn faulty(&self) -> bool {
        self.fleet_faulty || self.baseline.changed
    }

    fn named(&self) -> (Option<usize>, Option<Component>) {
        match self.baseline.changed {
            true => (self.baseline.corner, self.baseline.component),
            false => (self.fleet.corner, self.fleet.component),
        }
    }
}

/// The share of `of` that `f` holds for.
fn share(of: &[&Judgement], f: &dyn Fn(&Judgement) -> bool) -> f64 {
    of.iter().filter(|j| f(j)).count() as f64 / of.len().max(1) as f64
}

/// How the `judged` drives' faults of `reduction` were found: those of one
/// corner, or (`worn`) all four dampers worn alike.
fn detection(judged: &[Judgement], reduction: f64, worn: bool) -> BaselineDetection {
    let faults: Vec<&Judgement> = (judged.iter())
        .filter(|j| !j.truth.is_healthy() && j.truth.reduction == reduction)
        .filter(|j| j.truth.corner.is_none() == worn)
        .collect();
    let right = |j: &Judgement| j.named() == (j.truth.corner, j.truth.component);
    let errors: Vec<f64> = faults
        .iter()
        .filter(|j| j.baseline.changed && right(j))
        .map(|j| (j.baseline.reduction - reduction).abs())
        .collect();
    let of_component = |c: Component| {
        let of: Vec<&Judgement> = (faults.iter().copied())
            .filter(|j| j.truth.component == Some(c))
            .collect();
        (!of.is_empty()).then(|| (c, share(&of, &|j| j.faulty())))
    };
    BaselineDetection {
        reduction,
        drives: faults.len(),
        detected: share(&faults, &|j| j.faulty()),
        fleet: share(&faults, &|j| j.fleet_faulty),
        baseline: share(&faults, &|j| j.baseline.changed),
        located: share(&faults, &|j| j.faulty() && right(j)),
        by_component: Component::ALL
            .into_iter()
            .filter_map(of_component)
            .collect(),
        severity_mae: (!errors.is_empty())
            .then(|| errors.iter().sum::<f64>() / errors.len() as f64),
    }
}

/// Each judged car's baseline from its baseline drives, and its later
/// drives judged by the fleet model and against the baseline: the cars of
/// the trained designs, or (`held_out`) those of the held-out ones.
pub fn evaluate(
    model: &FieldModel,
    fleet: &FleetBaseline,
    drives: &[CarDrive],
    samples: &[Sample],
    plan: &BaselinePlan,
    held_out: bool,
) -> Result<BaselineStudy> {
    let mut judged = Vec::new();
    let judged_car =
        |d: &CarDrive, _: &Sample| !d.calibration && d.run.car.design.held_out == held_out;
    let cars = by_car(model, drives, samples, judged_car)?;
    let mut learned = 0;
    let trained = [model.speed_min, model.speed_max];
    for car in &cars {
        let (baseline, tests): (Vec<_>, Vec<_>) =
            car.iter().partition(|(d, _, _)| d.role == Role::Baseline);
        let refused = baseline.iter().find_map(|(d, _, s)| refusal(trained, d, s));
        let inputs: Vec<DriveInputs> = baseline.iter().map(|(_, i, _)| i.clone()).collect();
        // The baseline, or why the CLI would have refused one.
        let own = match refused {
            None => Ok(fleet.learn(&inputs, serde_json::Value::Null)?),
            Some(why) => Err(why),
        };
        learned += usize::from(own.is_ok());
        for (d, inputs, s) in tests {
            let v = model.judge(&s.features, d.run.drive())?;
            let baseline = match &own {
                Ok(own) => fleet.judge(own, inputs)?,
                Err(why) => BaselineVerdict::not_learned(why.clone()),
            };
            judged.push(Judgement {
                truth: d.run.condition,
                fleet_faulty: !v.healthy && !v.unknown,
                fleet: v.condition(),
                baseline,
            });
        }
    }
    let all: Vec<&Judgement> = judged.iter().collect();
    let healthy: Vec<&Judgement> = judged.iter().filter(|j| j.truth.is_healthy()).collect();
    let by_reduction = |worn| {
        (plan.reductions.iter())
            .map(|&reduction| detection(&judged, reduction, worn))
            .collect()
    };
    Ok(BaselineStudy {
        calibration_cars: plan.calibration_cars,
        cars: cars.len(),
        learned: learned as f64 / cars.len().max(1) as f64,
        drives: plan.fit.drives,
        threshold: fleet.threshold,
        calibration_drives: fleet.calibration_drives,
        calibration_false_alarms: fleet.calibration_false_alarms,
        judged: share(&all, &|j| j.baseline.unknown_reason.is_none()),
        healthy_drives: healthy.len(),
        false_alarms: share(&healthy, &|j| j.faulty()),
        false_alarms_fleet: share(&healthy, &|j| j.fleet_faulty),
        by_reduction: by_reduction(false),
        worn_dampers: by_reduction(true),
    })
}

impl BaselineStudy {
    /// What a car's own baseline must reach: learned by nearly every car,
    /// most faults of 20 % and half of 10 % found (of one corner, and all
    /// four dampers worn alike), and few false alarms, fleet model and
    /// baseline together.
    pub fn targets(&self, goals: &Goals) -> Vec<Target> {
        let (goal, met) = at_least(goals.min_baseline_learned);
        let mut targets = vec![Target {
            name: format!(
                "cars whose baseline is learned from their first {} healthy drives",
                self.drives
            ),
            goal,
            measured: format!("{} of {}", pct(self.learned), self.cars),
            met: met(self.learned),
        }];
        let kinds = [
            ("faults of one corner", &self.by_reduction),
            ("all four dampers worn alike", &self.worn_dampers),
        ];
        for (what, rows) in kinds {
            targets.extend(
                goals
                    .baseline_detected
                    .iter()
                    .filter_map(|&[reduction, goal]| {
                        let d = rows.iter().find(|d| d.reduction == reduction)?;
                        let (goal, met) = at_least(goal);
                        Some(Target {
                            name: format!(
                                "{reduction} % {what} detected with a baseline of {} drives",
                                self.drives
                            ),
                            goal,
                            measured: format!("{} of {}", pct(d.detected), d.drives),
                            met: met(d.detected),
                        })
                    }),
            );
        }
        let (goal, met) = at_most(goals.max_baseline_false_alarms);
        targets.push(Target {
            name: format!(
                "false alarms with a baseline of {} drives, fleet model and baseline together",
                self.drives
            ),
            goal,
            measured: format!("{} of {}", pct(self.false_alarms), self.healthy_drives),
            met: met(self.false_alarms),
        });
        targets
    }
}

/// Why `baseline` would refuse drive `d` of sample `s`, if it would: a
/// sensor fault in its recording as logged, or speeds beyond the `trained`
/// ones.
fn refusal(trained: [f64; 2], d: &CarDrive, s: &Sample) -> Option<String> {
    baseline::refusal(trained, d.run.drive(), s.sensor_fault.as_ref())
        .map(|why| format!("{}: {why}", d.run.id))
}

/// A sample's road level, which a fleet baseline needs: a sample read
/// from a feature table has none.
fn level(sample: &Sample) -> Result<f64> {
    sample.level.context(
        "a fleet baseline needs each run's road level, which a feature table does not keep",
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::signal::sensor_check::{Kind, SensorFault};

    #[test]
    fn a_drive_with_a_sensor_fault_or_beyond_the_speeds_teaches_no_baseline() {
        let plan = FieldPlan::default();
        let d = &drives(&plan)[0];
        let speed = d.run.drive();
        let trained = [speed.low, speed.high];
        let mut s = d.run.sample_of(vec![0.0; 64], Some(0.0));
        assert_eq!(refusal(trained, d, &s), None);
        let faster = refusal([speed.low, 0.9 * speed.high], d, &s).expect("refused");
        assert!(faster.contains("beyond the trained"), "{faster}");
        s.sensor_fault = Some(SensorFault {
            channel: "acc_wheel2".into(),
            kind: Kind::Gain,
            why: "its gain is off".into(),
        });
        let faulty = refusal(trained, d, &s).expect("refused");
        assert!(faulty.contains("acc_wheel2 (its gain is off)"), "{faulty}");
    }
}
