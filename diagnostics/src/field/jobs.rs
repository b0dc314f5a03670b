//! Every simulation a field study needs, in one order. Each is fixed by the
//! plan alone (none depends on a fitted model), so a study can be cut into
//! shards of jobs and merged, and a merge can check it has every one.

use std::collections::HashMap;

use anyhow::{Result, bail};

use crate::field::model::{Component, Condition};
use crate::field::population::CarDraw;
use crate::field::{baseline_study, feedback_study};
use crate::kernel::signal::noise::Noise;

use crate::field::plan::FieldPlan;
use crate::field::runs::FieldRun;

/// What a study keeps of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Keep {
    /// Its features: a run the model learns from or is judged on.
    Sample,
    /// Its whole recording: a run the sensor check, the timing of one
    /// diagnosis or an example of the features is made from.
    Series,
}

/// One simulation of the study.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    pub run: FieldRun,
    pub keep: Keep,
}

/// The runs held out from training: every evaluation set, in the plan's order.
pub fn evaluation_runs(plan: &FieldPlan) -> Vec<FieldRun> {
    plan.evaluation
        .iter()
        .enumerate()
        .flat_map(|(i, set)| plan.runs(set, i + 1))
        .collect()
}

/// The recordings the sensor check is tried on: up to 48 of the target
/// region's held-out runs, evenly spread.
pub fn sensor_runs<'a>(plan: &FieldPlan, held_out: &'a [FieldRun]) -> Vec<&'a FieldRun> {
    let target: Vec<&FieldRun> = held_out.iter().filter(|r| plan.target.holds(r)).collect();
    let stride = (target.len() / 48).max(1);
    target.into_iter().step_by(stride).take(48).collect()
}

/// The runs one diagnosis is timed on: up to 50 held-out runs, evenly spread.
pub fn timed_runs(held_out: &[FieldRun]) -> impl Iterator<Item = &FieldRun> {
    held_out.iter().step_by((held_out.len() / 50).max(1))
}

/// An example of the features: its entity name, its label, and its run.
pub struct ExampleRun {
    pub name: String,
    pub label: String,
    pub run: FieldRun,
}

/// Corner 1 healthy and with half its spring, damper or tyre gone, on the
/// first trained road at a middle trained speed, on the nominal car.
pub fn example_runs(plan: &FieldPlan) -> Vec<ExampleRun> {
    let speeds = &plan.training.speeds;
    let speed = speeds[speeds.len() / 2];
    let mut conditions = vec![(
        "healthy".to_string(),
        "healthy".to_string(),
        Condition::HEALTHY,
    )];
    for component in Component::ALL {
        let name = component.name();
        conditions.push((
            format!("{name}_50"),
            format!("corner 1 {name} -50 %"),
            Condition::fault(1, component, 50.0),
        ));
    }
    conditions
        .into_iter()
        .map(|(name, label, condition)| ExampleRun {
            run: FieldRun {
                id: format!("example/{label}"),
                set: "example".into(),
                road: plan.training.roads[0],
                speed,
                ramp: None,
                noise: Noise {
                    rms: plan.sensors.noise_rms,
                    seed: 1,
                },
                road_seed: 1,
                condition,
                car: CarDraw::default(),
                check_sensors: false,
            },
            name,
            label,
        })
        .collect()
}

/// Every simulation of the study, each once: the samples (training,
/// held out, baseline drives, fed back and tested after feedback), then
/// the recordings (sensor check, timing, examples). A run is named by its
/// id; two different runs of one name are refused, since a merge finds
/// runs by name.
pub fn jobs(plan: &FieldPlan) -> Result<Vec<Job>> {
    let held_out = evaluation_runs(plan);
    let mut samples = plan.runs(&plan.training, 0);
    samples.extend(held_out.iter().cloned());
    samples.extend(baseline_study::drives(plan).into_iter().map(|d| d.run));
    if let Some(f) = &plan.feedback {
        let (learn, test) = feedback_study::runs(plan, f);
        samples.extend(learn);
        samples.extend(test);
    }
    let series = sensor_runs(plan, &held_out)
        .into_iter()
        .chain(timed_runs(&held_out))
        .cloned()
        .chain(example_runs(plan).into_iter().map(|e| e.run));

    let all = (samples.into_iter().map(|run| (run, Keep::Sample)))
        .chain(series.map(|run| (run, Keep::Series)))
        .map(|(run, keep)| Job { run, keep });
    let mut jobs: Vec<Job> = Vec::new();
    let mut seen: HashMap<(Keep, String), usize> = HashMap::new();
    for job in all {
        match seen.get(&(job.keep, job.run.id.clone())) {
            Some(&k) if jobs[k].run == job.run => {}
            Some(_) => bail!(
                "the plan has two different runs named '{}': name its run sets apart",
                job.run.id
            ),
            None => {
                seen.insert((job.keep, job.run.id.clone()), jobs.len());
                jobs.push(job);
            }
        }
    }
    Ok(jobs)
}
