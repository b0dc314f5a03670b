//! Diagnosis in the field, end to end: a training sweep through the FMU over
//! a population of cars, random roads, speeds, sensor noise, corners,
//! components and severities;
//! the field model fitted on it; and an evaluation on runs it never saw,
//! held out by road seed, speed, road class and noise level, and on the
//! paper's roads. What it computes is data, which its report and the
//! `diagnostics-rerun` crate render.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::field::baseline_study::{self, BaselineStudy, CarDrive};
use crate::field::design::DesignDraw;
use crate::field::feedback_study::{self, FeedbackStudy};
use crate::field::jobs::{ExampleRun, evaluation_runs, example_runs, sensor_runs, timed_runs};
use crate::field::metrics::{Group, Judged, Metrics, Reliability, judge_all};
use crate::field::model::{Condition, FieldModel, Sample, class_names, inputs};
use crate::field::plan::{FieldPlan, FieldRoad, Goals, iso_letter};
use crate::field::runs::FieldRun;
use crate::field::sensor_study::{Recording, SensorStudy};
use crate::field::simulator::{Simulated, Simulator};
use crate::field::targets::{self, Target};
use crate::kernel::signal::transmissibility::Curve;

/// What the run cost, s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cost {
    pub runs: usize,
    pub simulate_training: f64,
    pub fit: f64,
    pub simulate_evaluation: f64,
    /// The baseline study: its drives simulated, the fleet baseline fitted
    /// and the cars judged.
    pub baseline: f64,
    /// One diagnosis of one recording (features and verdict, from its
    /// channels), the median over the evaluation runs, ms.
    pub diagnosis_ms: f64,
    pub total: f64,
    pub threads: usize,
    /// Of a study merged from shards: what the shards cost; the times
    /// above are then the merge's own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shards: Option<ShardCost>,
}

/// What a study's shards cost.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShardCost {
    pub count: usize,
    /// Each shard's time simulating its runs, summed, s.
    pub simulated: f64,
}

impl Cost {
    /// One line: what the run cost and where the time went.
    pub fn summary(&self) -> String {
        format!(
            "{} runs on {} threads in {:.0} s (training sweep {:.0} s, fit {:.0} s, \
             evaluation sweep {:.0} s, baseline study {:.0} s); one diagnosis {:.1} ms (median)",
            self.runs,
            self.threads,
            self.total,
            self.simulate_training,
            self.fit,
            self.simulate_evaluation,
            self.baseline,
            self.diagnosis_ms
        )
    }

    /// Of a merged study, "; merged from N shards, ..."; else nothing.
    pub fn merged(&self) -> String {
        match &self.shards {
            Some(s) => format!(
                "; merged from {} shards, which simulated for {:.0} s in all",
                s.count, s.simulated
            ),
            None => String::new(),
        }
    }
}

/// An example of the features: a corner's transmissibility, healthy and
/// faulty, on one road at one speed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Example {
    /// Names its entity in the recording.
    pub name: String,
    pub label: String,
    pub condition: Condition,
    /// Corner by corner.
    pub frequency: Vec<f64>,
    pub magnitude: Vec<Vec<f64>>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldReport {
    pub plan: FieldPlan,
    pub fmu_guid: String,
    pub classes: Vec<String>,
    pub training_runs: usize,
    pub novelty_radius: f64,
    pub alarm_threshold: f64,
    pub speed_range: [f64; 2],
    /// Every held-out run in the target region.
    pub target: Group,
    /// The confidence against the share right, in the target region.
    pub reliability: Reliability,
    /// The target region's runs of the designs held out of training.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub held_out_designs: Option<HeldOutDesigns>,
    /// The sensor check on target-region recordings, sound and faulty.
    pub sensors: SensorStudy,
    /// Cars judged against their own baseline.
    pub baseline: BaselineStudy,
    /// Runs fed back, and what changed.
    pub feedback: Option<FeedbackStudy>,
    pub targets: Vec<Target>,
    /// The runs outside training: a road class or a speed not trained on.
    pub outside: Group,
    pub sets: Vec<Group>,
    pub by_road: Vec<Group>,
    pub by_speed: Vec<Group>,
    pub cost: Cost,
}

/// The target region on designs training never saw: its runs, their
/// confidence, and every target of the region measured on them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeldOutDesigns {
    pub group: Group,
    pub reliability: Reliability,
    pub targets: Vec<Target>,
    /// Cars of these designs judged against their own baselines.
    pub baseline: Option<BaselineStudy>,
}

/// The field study's products: the model, the report, every judged run,
/// the training samples and held-out samples (for the feature table), and
/// examples of the features.
pub struct FieldRunOutput {
    pub model: FieldModel,
    pub report: FieldReport,
    pub training: (Vec<FieldRun>, Vec<Sample>),
    pub judged: Vec<Judged>,
    pub held_out: Vec<Sample>,
    pub examples: Vec<Example>,
    /// The baseline study's drives and their samples.
    pub baseline: (Vec<CarDrive>, Vec<Sample>),
}

/// The judged runs' figures by `key`, in the order the keys first appear,
/// each group named by its key.
fn groups<K: PartialEq + std::fmt::Display>(
    judged: &[Judged],
    key: impl Fn(&Judged) -> K,
) -> Vec<(K, Group)> {
    let mut keys: Vec<K> = Vec::new();
    for j in judged {
        let k = key(j);
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .map(|k| {
            let members: Vec<&Judged> = judged.iter().filter(|j| key(j) == k).collect();
            let group = Group {
                name: k.to_string(),
                description: String::new(),
                metrics: Metrics::of(&members),
            };
            (k, group)
        })
        .collect()
}

/// Trains and evaluates the field model through the FMU at `fmu_path` as
/// `plan` says.
pub fn run(fmu_path: &Path, plan: &FieldPlan) -> Result<FieldRunOutput> {
    plan.check()?;
    study(plan, &Simulated::open(fmu_path, plan)?)
}

/// Trains and evaluates the field model on `simulator`'s recordings of
/// `plan`'s runs.
pub fn study(plan: &FieldPlan, simulator: &dyn Simulator) -> Result<FieldRunOutput> {
    let start = Instant::now();
    let training_runs = plan.runs(&plan.training, 0);
    let training = simulator.samples(&training_runs, "training")?;
    let simulate_training = start.elapsed().as_secs_f64();

    let fit_start = Instant::now();
    let mut model = fit(plan, simulator, &training)?;
    let fit = fit_start.elapsed().as_secs_f64();

    let eval_start = Instant::now();
    let runs = evaluation_runs(plan);
    let held_out = simulator.samples(&runs, "evaluation")?;
    let simulate_evaluation = eval_start.elapsed().as_secs_f64();
    let judged = judge_all(&model, runs.iter().zip(&held_out))?;

    let baseline_start = Instant::now();
    let baseline_drives = baseline_study::drives(plan);
    let drive_runs: Vec<FieldRun> = baseline_drives.iter().map(|d| d.run.clone()).collect();
    let drive_samples = simulator.samples(&drive_runs, "baseline drives")?;
    let b = &plan.baseline;
    let fleet = baseline_study::calibrate(&model, &training, &baseline_drives, &drive_samples, b)?;
    let evaluate = |held_out| {
        baseline_study::evaluate(
            &model,
            &fleet,
            &baseline_drives,
            &drive_samples,
            b,
            held_out,
        )
    };
    let baseline = evaluate(false)?;
    let baseline_held_out = match plan.population.designs.held_out {
        Some(_) if b.held_out_cars > 0 => Some(evaluate(true)?),
        _ => None,
    };
    model.baseline = Some(fleet);
    let baseline_cost = baseline_start.elapsed().as_secs_f64();

    let diagnosis_ms = diagnosis_cost(simulator, &model, &runs)?;
    let sensors = sensor_study(plan, simulator, &model, &runs)?;
    let examples = examples(plan, simulator)?;
    let feedback = feedback(plan, simulator, &model, &training, &runs, &held_out)?;
    let feedback_runs = feedback.as_ref().map_or(0, |f| f.runs + f.before.runs);
    let cost = Cost {
        runs: training.len() + runs.len() + baseline_drives.len() + feedback_runs,
        simulate_training,
        fit,
        simulate_evaluation,
        baseline: baseline_cost,
        diagnosis_ms,
        total: start.elapsed().as_secs_f64(),
        threads: rayon::current_num_threads(),
        shards: None,
    };
    let results = Results {
        training: training.len(),
        judged: &judged,
        sensors,
        baseline,
        baseline_held_out,
        feedback,
        cost,
    };
    let report = report(plan, simulator.guid(), &model, results);
    Ok(FieldRunOutput {
        model,
        report,
        training: (training_runs, training),
        judged,
        held_out,
        examples,
        baseline: (baseline_drives, drive_samples),
    })
}

/// The field model fitted on `training`, with where it came from.
fn fit(plan: &FieldPlan, simulator: &dyn Simulator, training: &[Sample]) -> Result<FieldModel> {
    let provenance = serde_json::json!({
        "fmu_guid": simulator.guid(),
        "plan": plan,
        "tool": format!("diagnostics {}", env!("CARGO_PKG_VERSION")),
    });
    FieldModel::fit(
        training,
        plan.seconds,
        plan.sensors.clone(),
        plan.features.clone(),
        &plan.train,
        provenance,
    )
}

/// The feedback study, if the plan has one, on the target region's
/// held-out runs.
fn feedback(
    plan: &FieldPlan,
    simulator: &dyn Simulator,
    model: &FieldModel,
    training: &[Sample],
    runs: &[FieldRun],
    held_out: &[Sample],
) -> Result<Option<FeedbackStudy>> {
    let Some(f) = &plan.feedback else {
        return Ok(None);
    };
    let target_samples: Vec<(&FieldRun, &Sample)> = runs
        .iter()
        .zip(held_out)
        .filter(|(run, _)| plan.target.holds(run))
        .collect();
    feedback_study::run(plan, f, simulator, model, training, &target_samples).map(Some)
}

/// What the study found, before it is grouped into a report.
struct Results<'a> {
    training: usize,
    judged: &'a [Judged],
    sensors: SensorStudy,
    baseline: BaselineStudy,
    baseline_held_out: Option<BaselineStudy>,
    feedback: Option<FeedbackStudy>,
    cost: Cost,
}

/// The judged runs grouped (the target region, outside training, by set,
/// road and speed) and measured against the plan's goals.
fn report(plan: &FieldPlan, guid: &str, model: &FieldModel, r: Results) -> FieldReport {
    let judged = r.judged;
    let in_target: Vec<&Judged> = judged
        .iter()
        .filter(|j| plan.target.holds(&j.run))
        .collect();
    let target = target_group(plan, &in_target);
    let all: Vec<&Judged> = judged.iter().collect();
    let reliability = Reliability::of(&in_target);
    let goals = &plan.goals;
    let mut targets = targets::of(&target.metrics, &reliability, &Metrics::of(&all), goals);
    targets.extend(targets::of_sensors(&r.sensors, goals));
    targets.extend(r.baseline.targets(goals));
    let mut by_speed = groups(judged, |j| j.run.driven());
    by_speed.sort_by(|a, b| a.0.order(&b.0));
    let held_out_designs = held_out_designs(plan, judged, r.baseline_held_out);
    FieldReport {
        fmu_guid: guid.to_string(),
        classes: class_names(),
        training_runs: r.training,
        novelty_radius: model.novelty_radius,
        alarm_threshold: model.alarm_threshold,
        speed_range: [model.speed_min, model.speed_max],
        target,
        reliability,
        held_out_designs,
        sensors: r.sensors,
        baseline: r.baseline,
        feedback: r.feedback,
        targets,
        outside: outside_group(plan, model, judged),
        sets: set_groups(plan, judged),
        by_road: groups(judged, |j| j.run.road)
            .into_iter()
            .map(|g| g.1)
            .collect(),
        by_speed: by_speed.into_iter().map(|g| g.1).collect(),
        cost: r.cost,
        plan: plan.clone(),
    }
}

/// The target region's runs of designs held out of training, if any, and
/// the region's targets measured on them.
fn held_out_designs(
    plan: &FieldPlan,
    judged: &[Judged],
    baseline: Option<BaselineStudy>,
) -> Option<HeldOutDesigns> {
    let runs: Vec<&Judged> = judged
        .iter()
        .filter(|j| plan.target.holds_held_out(&j.run))
        .collect();
    if runs.is_empty() {
        return None;
    }
    let metrics = Metrics::of(&runs);
    let reliability = Reliability::of(&runs);
    let goals = Goals {
        min_located_30: plan.goals.held_out_min_located_30,
        max_severity_error_30: plan.goals.held_out_max_severity_error_30,
        ..plan.goals.clone()
    };
    let mut targets: Vec<Target> = targets::of(&metrics, &reliability, &metrics, &goals)
        .into_iter()
        .map(|t| Target {
            name: t.name.replace(", anywhere", ""),
            ..t
        })
        .collect();
    if let Some(b) = &baseline {
        targets.extend(b.targets(&goals).into_iter().map(|t| Target {
            name: format!("{}, later drives on a rougher class", t.name),
            ..t
        }));
    }
    let group = Group {
        description: format!("{} on designs held out of training", region(plan)),
        name: "designs held out".into(),
        metrics,
    };
    Some(HeldOutDesigns {
        group,
        reliability,
        targets,
        baseline,
    })
}

/// The held-out runs of the plan's target region.
fn target_group(plan: &FieldPlan, in_target: &[&Judged]) -> Group {
    Group {
        name: "target region".into(),
        description: region(plan),
        metrics: Metrics::of(in_target),
    }
}

/// What the plan's target region holds, in words.
fn region(plan: &FieldPlan) -> String {
    let t = &plan.target;
    format!(
        "held-out runs on classes {}, {}-{} m/s, noise up to {} m/s2",
        t.classes
            .iter()
            .map(|c| iso_letter(*c).to_string())
            .collect::<Vec<_>>()
            .join(", "),
        t.speed_min,
        t.speed_max,
        t.noise_max
    )
}

/// The random-road runs of a class or at a speed the model was not
/// trained on.
fn outside_group(plan: &FieldPlan, model: &FieldModel, judged: &[Judged]) -> Group {
    let trained_road = |r: &FieldRoad| plan.training.roads.contains(r);
    let outside: Vec<&Judged> = judged
        .iter()
        .filter(|j| {
            matches!(j.run.road, FieldRoad::Iso(_))
                && (!trained_road(&j.run.road)
                    || j.run.drive().low < model.speed_min
                    || j.run.drive().high > model.speed_max)
        })
        .collect();
    Group {
        name: "outside training".into(),
        description: "random roads of a class or at a speed not trained on".into(),
        metrics: Metrics::of(&outside),
    }
}

/// The judged runs of each evaluation set, described as the plan does.
fn set_groups(plan: &FieldPlan, judged: &[Judged]) -> Vec<Group> {
    groups(judged, |j| j.run.set.clone())
        .into_iter()
        .map(|(name, mut g)| {
            if let Some(set) = plan.evaluation.iter().find(|s| s.name == name) {
                g.description = set.description.clone();
            }
            g
        })
        .collect()
}

/// The sensor check on the sensor runs' recordings, each with its run's
/// sensor noise, as recorded and with each kind of fault.
fn sensor_study(
    plan: &FieldPlan,
    simulator: &dyn Simulator,
    model: &FieldModel,
    held_out: &[FieldRun],
) -> Result<SensorStudy> {
    let recordings = sensor_runs(plan, held_out)
        .par_iter()
        .map(|run| {
            let mut series = simulator.series(run)?;
            let noisy = run
                .noise
                .on_channels(series.channels.iter().map(|(_, x)| x.as_slice()));
            for ((_, x), noisy) in series.channels.iter_mut().zip(noisy) {
                *x = noisy;
            }
            Ok(Recording {
                series,
                speed: run.drive(),
                truth: run.condition,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    SensorStudy::of(model, &recordings)
}

/// The median time of one diagnosis (features and verdict from the
/// recording's channels) over the timed runs, ms.
fn diagnosis_cost(
    simulator: &dyn Simulator,
    model: &FieldModel,
    held_out: &[FieldRun],
) -> Result<f64> {
    let mut times = Vec::new();
    for run in timed_runs(held_out) {
        let series = simulator.series(run)?;
        let begin = Instant::now();
        std::hint::black_box(model.diagnose(&series, run.drive(), Some(&run.noise))?);
        times.push(begin.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    Ok(times[times.len() / 2])
}

/// Each example's transmissibility, corner by corner.
fn examples(plan: &FieldPlan, simulator: &dyn Simulator) -> Result<Vec<Example>> {
    example_runs(plan)
        .into_iter()
        .map(|ExampleRun { name, label, run }| {
            let series = simulator.series(&run)?;
            let channels = plan.sensors.measured(&series, Some(&run.noise))?;
            let curves: Vec<Curve> = plan.features.curves(&channels, plan.sensors.sample_rate)?;
            Ok(Example {
                name,
                label: format!("{label}, {} at {} m/s", run.road, run.speed),
                condition: run.condition,
                frequency: curves[0].frequency.clone(),
                magnitude: curves.into_iter().map(|c| c.magnitude).collect(),
            })
        })
        .collect()
}

impl FieldRunOutput {
    /// The baseline study's drives: the model's inputs, then the car, what
    /// the drive is for and its condition.
    pub fn write_drives(&self, path: &Path) -> Result<()> {
        let (drives, samples) = &self.baseline;
        crate::kernel::atomic::write_atomically(path, |file| {
            let mut w = csv::Writer::from_writer(file);
            let mut header = self.model.input_names.clone();
            header.extend(
                [
                    "car",
                    "calibration",
                    "role",
                    "class",
                    "reduction",
                    "road",
                    "speed",
                    "speed_low",
                    "speed_high",
                    "noise",
                    "payload",
                ]
                .map(String::from),
            );
            w.write_record(&header)?;
            for (d, sample) in drives.iter().zip(samples) {
                let mut record: Vec<String> = inputs(&sample.features, sample.speed)
                    .iter()
                    .map(|v| v.to_string())
                    .collect();
                let drive = d.run.drive();
                record.extend([
                    d.car.to_string(),
                    (d.calibration as u8).to_string(),
                    format!("{:?}", d.role).to_lowercase(),
                    d.run.condition.class().to_string(),
                    d.run.condition.reduction.to_string(),
                    d.run.road.to_string(),
                    drive.mean.to_string(),
                    drive.low.to_string(),
                    drive.high.to_string(),
                    d.run.noise.rms.to_string(),
                    d.run.car.payload.to_string(),
                ]);
                w.write_record(&record)?;
            }
            w.flush()?;
            Ok(())
        })
    }

    /// The feature table: the model's inputs (features, then `ln_speed`),
    /// the true `class` and `reduction`, where the run comes from (`set`,
    /// `road`, `speed`, `noise`, `run`), and for a held-out run the model's
    /// `predicted` class and `unknown` (empty for a training run), so that
    /// another learner can be trained and tested on the same runs; then the
    /// car it drove, its design included.
    pub fn write_features(&self, path: &Path) -> Result<()> {
        let (training_runs, training) = &self.training;
        crate::kernel::atomic::write_atomically(path, |file| {
            let mut w = csv::Writer::from_writer(file);
            let mut header = self.model.input_names.clone();
            header.extend(
                [
                    "class",
                    "reduction",
                    "set",
                    "road",
                    "speed",
                    "noise",
                    "run",
                    "predicted",
                    "unknown",
                    "payload",
                ]
                .map(String::from),
            );
            for part in ["tyre", "spring", "damper"] {
                header.extend((1..=4).map(|i| format!("{part}{i}")));
            }
            header.extend(DESIGN_COLUMNS.map(String::from));
            w.write_record(&header)?;
            let judged = self.judged.iter().map(Some);
            let rows = training_runs
                .iter()
                .zip(training)
                .zip(std::iter::repeat(None))
                .chain(
                    self.judged
                        .iter()
                        .map(|j| &j.run)
                        .zip(&self.held_out)
                        .zip(judged),
                );
            for ((run, sample), judged) in rows {
                let mut record: Vec<String> = inputs(&sample.features, sample.speed)
                    .iter()
                    .map(|v| v.to_string())
                    .collect();
                record.push(run.condition.class().to_string());
                record.push(run.condition.reduction.to_string());
                record.push(run.set.clone());
                record.push(run.road.to_string());
                record.push(run.speed.to_string());
                record.push(run.noise.rms.to_string());
                record.push(run.id.clone());
                match judged {
                    Some(j) => {
                        record.push(j.predicted.class().to_string());
                        record.push((j.unknown as u8).to_string());
                    }
                    None => record.extend([String::new(), String::new()]),
                }
                let car = &run.car;
                record.push(car.payload.to_string());
                for part in [car.tyre, car.spring, car.damper] {
                    record.extend(part.iter().map(|v| v.to_string()));
                }
                record.extend(design_columns(&car.design));
                w.write_record(&record)?;
            }
            w.flush()?;
            Ok(())
        })
    }
}

/// The feature table's columns of a car's design.
const DESIGN_COLUMNS: [&str; 7] = [
    "bar_front",
    "bar_rear",
    "digression",
    "knee",
    "seated",
    "filter_order",
    "held_out_design",
];

fn design_columns(d: &DesignDraw) -> [String; 7] {
    [
        d.bars[0].to_string(),
        d.bars[1].to_string(),
        d.digression.to_string(),
        d.knee.to_string(),
        u8::from(d.seat.is_some()).to_string(),
        d.filter_order.to_string(),
        u8::from(d.held_out).to_string(),
    ]
}
