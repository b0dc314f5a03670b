//! One run of the field study (a car, a road, a speed and a condition,
//! and the start values and inputs that make it), and runs judged in bulk.

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use crate::field::model::{ALL_DAMPERS, Condition, DriveSpeed, Sample};
use crate::field::plan::{FieldPlan, FieldRoad, RunSet, TargetRegion};
use crate::field::population::{CarDraw, Nominal};
use crate::kernel::signal::noise::{Noise, seeds};
use crate::kernel::signal::sensor_check;
use crate::kernel::signal::series::TimeSeries;
use crate::kernel::sim::cosim::{DROPPED, Fmu, RunSpec, Schedule};

/// One simulated recording of the field study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldRun {
    pub id: String,
    pub set: String,
    pub road: FieldRoad,
    /// m/s; of a drive whose speed changes, its mean over the part analysed.
    pub speed: f64,
    /// A speed that changes evenly over the run, `[from, to]` m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp: Option<[f64; 2]>,
    /// Its sensor noise, on every channel.
    pub noise: Noise,
    pub road_seed: i32,
    pub condition: Condition,
    /// The car, as fractions off the nominal one.
    pub car: CarDraw,
    /// Whether its sample keeps the sensor check's finding on the recording
    /// as logged: a car's baseline drives need it, and it costs a spectrum
    /// of every channel.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub check_sensors: bool,
}

/// How a run is driven, m/s: what the study groups runs by, named as its
/// `Display` says.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drive {
    Steady(f64),
    Ramp([f64; 2]),
}

impl Drive {
    /// A ramp if it has one, else the steady `speed`.
    pub fn new(ramp: Option<[f64; 2]>, speed: f64) -> Self {
        ramp.map_or(Drive::Steady(speed), Drive::Ramp)
    }

    /// Steady drives first, then ramps, each kind from its lowest speed up.
    pub fn order(&self, other: &Drive) -> std::cmp::Ordering {
        let rank = |d: &Drive| match *d {
            Drive::Steady(v) => (false, v),
            Drive::Ramp([from, to]) => (true, from.min(to)),
        };
        let (a, b) = (rank(self), rank(other));
        a.0.cmp(&b.0).then(a.1.total_cmp(&b.1))
    }
}

impl std::fmt::Display for Drive {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Drive::Steady(v) => write!(f, "{v} m/s"),
            Drive::Ramp([from, to]) => write!(f, "{from}-{to} m/s"),
        }
    }
}

/// Told apart from the roads' and noise's stream, the cars' seeds.
const CAR_STREAM: u64 = 0x9E37_79B9_7F4A_7C15;

impl FieldRun {
    pub fn driven(&self) -> Drive {
        Drive::new(self.ramp, self.speed)
    }

    /// The drive's speed: its mean over the part analysed, its lowest and
    /// its highest.
    pub fn drive(&self) -> DriveSpeed {
        let [from, to] = self.ramp.unwrap_or([self.speed; 2]);
        DriveSpeed {
            mean: self.speed,
            low: from.min(to),
            high: from.max(to),
        }
    }

    /// The FMU run on `nominal`'s car as drawn: the condition held from the
    /// start.
    pub fn spec(&self, plan: &FieldPlan, nominal: &Nominal) -> RunSpec {
        let mut start_values = vec![(DROPPED.0.to_string(), DROPPED.1)];
        start_values.extend(self.worn_car().start_values(nominal));
        start_values.extend(self.road.start_values(self.road_seed, plan.seconds));
        let [from, to] = self.ramp.unwrap_or([self.speed; 2]);
        start_values.push(("V".into(), from));
        start_values.push(("fault_time".into(), 0.0));
        if let Condition {
            corner: Some(corner),
            component: Some(component),
            reduction,
        } = self.condition
        {
            start_values.push(("fault_corner".into(), corner as f64));
            start_values.push(("fault_component".into(), f64::from(component.code())));
            start_values.push(("fault_reduction".into(), reduction / 100.0));
        }
        let inputs = match self.ramp {
            Some(_) => vec![Schedule::ramp("V", (0.0, from), (plan.seconds, to))],
            None => Vec::new(),
        };
        RunSpec {
            start_values,
            inputs,
            stop_time: plan.seconds,
            step: 1.0 / plan.sensors.sample_rate,
            channels: plan.sensors.channels(),
        }
    }

    /// The car, its four dampers worn when its condition says so: the
    /// FMU's fault weakens one corner, so worn dampers are the car's own.
    /// Scaling `be` and `bc` scales the paper's law and the digressive one,
    /// as the FMU's damper fault does.
    fn worn_car(&self) -> CarDraw {
        let mut car = self.car;
        if self.condition.class() == ALL_DAMPERS {
            let keep = 1.0 - self.condition.reduction / 100.0;
            car.damper = car.damper.map(|d| (1.0 + d) * keep - 1.0);
        }
        car
    }

    /// The recording as simulated, before sensor noise.
    pub(crate) fn simulate(
        &self,
        plan: &FieldPlan,
        fmu: &Fmu,
        nominal: &Nominal,
    ) -> Result<TimeSeries> {
        fmu.simulate(&self.spec(plan, nominal), &self.id)
            .with_context(|| format!("run {}", self.id))
    }

    /// The sample the model learns from or is tested on.
    pub(crate) fn sample(&self, plan: &FieldPlan, fmu: &Fmu, nominal: &Nominal) -> Result<Sample> {
        let series = self.simulate(plan, fmu, nominal)?;
        let channels = plan.sensors.measured(&series, Some(&self.noise))?;
        let measured = || {
            let curves = plan.features.curves(&channels, plan.sensors.sample_rate)?;
            Ok::<_, anyhow::Error>((
                plan.features.of_curves(&curves)?,
                plan.features.level(&curves)?,
            ))
        };
        let (features, level) = measured().with_context(|| format!("run {}", self.id))?;
        let rate = plan.sensors.sample_rate;
        let sensor_fault = match self.check_sensors {
            true => sensor_check::check(&plan.sensors.channels(), &channels, rate)?,
            false => None,
        };
        Ok(Sample {
            sensor_fault,
            ..self.sample_of(features, Some(level))
        })
    }

    /// The sample of this run with `features` on a road of `level`.
    pub(crate) fn sample_of(&self, features: Vec<f64>, level: Option<f64>) -> Sample {
        Sample {
            features,
            speed: self.speed,
            condition: self.condition,
            level,
            sensor_fault: None,
        }
    }
}

impl FieldPlan {
    /// The runs of `set`, each with its own road and noise seeds and its own
    /// car, drawn in order from the plan's seed and the set's place, so that
    /// any thread count makes the same runs. The cars come from a stream of
    /// their own: the roads and noise of a plan do not depend on its
    /// population.
    pub fn runs(&self, set: &RunSet, place: usize) -> Vec<FieldRun> {
        let mut draws = seeds(self.seed.wrapping_add(place as u64 * 1_000_003));
        let mut cars = seeds(self.seed.wrapping_add(place as u64 * 1_000_003) ^ CAR_STREAM);
        let population = self.population_of(set);
        let conditions = self.conditions();
        let mut runs = Vec::new();
        let drives = set
            .speeds
            .iter()
            .map(|v| [*v, *v])
            .chain(set.ramps.iter().copied());
        for road in &set.roads {
            for [from, to] in drives.clone() {
                let ramp = (from != to).then_some([from, to]);
                let speed = self.analysed_speed(from, to);
                for repeat in 0..set.repeats {
                    for &condition in &conditions {
                        let rms = set.noise[runs.len() % set.noise.len()];
                        let id = format!(
                            "{}/{}/{}/{}/{}",
                            set.name,
                            road,
                            Drive::new(ramp, speed),
                            repeat,
                            runs.len()
                        );
                        runs.push(FieldRun {
                            id,
                            set: set.name.clone(),
                            road: *road,
                            speed,
                            ramp,
                            // The FMU's seed is a 31-bit Integer.
                            road_seed: (draws.next().expect("endless") >> 33) as i32,
                            noise: Noise {
                                rms,
                                seed: draws.next().expect("endless"),
                            },
                            condition,
                            car: population.draw_in(cars.next().expect("endless"), set.designs),
                            check_sensors: false,
                        });
                    }
                }
            }
        }
        runs
    }
}

impl TargetRegion {
    /// Whether `run` drives a trained design on a class, at speeds and
    /// with noise of the region.
    pub(crate) fn holds(&self, run: &FieldRun) -> bool {
        !run.car.design.held_out && self.drives(run)
    }

    /// Whether `run` drives a design held out of training on a class, at
    /// speeds and with noise of the region.
    pub(crate) fn holds_held_out(&self, run: &FieldRun) -> bool {
        run.car.design.held_out && self.drives(run)
    }

    fn drives(&self, run: &FieldRun) -> bool {
        let DriveSpeed { low, high, .. } = run.drive();
        matches!(run.road, FieldRoad::Iso(c) if self.classes.contains(&c))
            && low >= self.speed_min - 1e-9
            && high <= self.speed_max + 1e-9
            && run.noise.rms <= self.noise_max + 1e-12
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::population::Population;

    #[test]
    fn every_field_run_drops_its_car_onto_the_road() {
        let plan = FieldPlan::default();
        let values: Vec<_> = Nominal::names().into_iter().map(|n| (n, 1.0)).collect();
        let nominal = Nominal::from_start_values(&values).unwrap();
        let drawn = FieldRun {
            car: Population::default().draw(7),
            ..plan.runs(&plan.training, 0)[0].clone()
        };
        for run in [&plan.runs(&plan.training, 0)[0], &drawn] {
            let start = run.spec(&plan, &nominal).start_value("start_on_road");
            assert_eq!(start, Some(0.0), "{:?}", run.car);
        }
    }

    #[test]
    fn worn_dampers_are_the_cars_own_and_no_fault_of_the_fmu() {
        let plan = FieldPlan::default();
        let values: Vec<_> = Nominal::names().into_iter().map(|n| (n, 2.0)).collect();
        let nominal = Nominal::from_start_values(&values).unwrap();
        let runs = plan.runs(&plan.training, 0);
        let worn = runs
            .iter()
            .find(|r| r.condition == Condition::all_dampers(40.0))
            .expect("the plan trains worn dampers");
        let spec = worn.spec(&plan, &nominal);
        assert_eq!(spec.start_value("fault_corner"), None);
        for i in 0..4 {
            let kept = 2.0 * (1.0 + worn.car.damper[i]) * 0.6;
            for name in [format!("be{}", i + 1), format!("bc{}", i + 1)] {
                let value = spec.start_value(&name).unwrap();
                assert!((value - kept).abs() < 1e-12, "{name}: {value} vs {kept}");
            }
            let spring = spec.start_value(&format!("k{}", i + 1)).unwrap();
            assert!((spring - 2.0 * (1.0 + worn.car.spring[i])).abs() < 1e-12);
        }
    }
}
