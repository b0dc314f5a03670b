//! The car in a tool chain: what a controller in the loop does to the ride
//! on a random road, and whether it hides a weak spring from the paper's
//! diagnosis. Both systems come from SSP archives and run on the project's
//! own master ([`crate::kernel::sim::system`]).

use anyhow::{Context, Result, bail};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::exposure::iso2631::{Exposure, HealthParams};
use crate::kernel::signal::series::TimeSeries;
use crate::kernel::sim::system::{System, SystemRun};
use crate::paper::model::PaperModel;
use crate::paper::plan::{Road, Run, Scenario};
use crate::paper::study::Judgement;

/// The component of both systems that is the car.
pub const CAR: &str = "car";
/// The report's names of the two systems.
pub const PASSIVE: &str = "passive";
pub const CLOSED_LOOP: &str = "closed loop";
const CORNERS: usize = 4;

/// What the ride study runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RideParams {
    /// Forward speeds, m/s; each sets `V` of every component that has it.
    pub speeds: Vec<f64>,
    pub stop_time: f64,
    /// Sampling interval, s.
    pub step: f64,
    /// Communication steps per sample, in the ride and the verdicts.
    pub exchanges: usize,
    /// Judged from here on, s: the start, where the car meets the road
    /// from rest, is left out.
    pub from: f64,
}

impl Default for RideParams {
    fn default() -> Self {
        RideParams {
            speeds: vec![10.0, 20.0],
            stop_time: 60.0,
            step: 0.01,
            exchanges: 10,
            from: 5.0,
        }
    }
}

/// The ride of one system at one speed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RideRow {
    pub system: String,
    pub speed: f64,
    /// ISO 2631-1 frequency-weighted (wk) r.m.s. acceleration at the
    /// driver's seat, m/s².
    pub a_w: f64,
    /// R.m.s. of the dynamic tyre load kt (road - y) over the four wheels, N.
    pub tyre_load_rms: f64,
    /// R.m.s. of the suspension deflection over the four corners, m.
    pub travel_rms: f64,
}

/// One fault, judged on the car alone, in the passive system and with the
/// controller in the loop.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VerdictRow {
    pub set: String,
    pub road: String,
    pub corner: i32,
    /// Spring stiffness lost, %.
    pub reduction: f64,
    /// The class the paper's labels give the reduction.
    pub truth: String,
    pub car_alone: Judgement,
    pub passive: Judgement,
    pub closed_loop: Judgement,
}

/// The seat acceleration of both systems at one speed, for the recording.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SeatTraces {
    pub speed: f64,
    pub time: Vec<f64>,
    pub passive: Vec<f64>,
    pub closed_loop: Vec<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ToolchainReport {
    pub passive: String,
    pub closed_loop: String,
    pub ride_params: RideParams,
    pub ride: Vec<RideRow>,
    pub verdicts: Vec<VerdictRow>,
    #[serde(skip)]
    pub seat: Vec<SeatTraces>,
}

/// The two systems, by the names the report gives them.
pub struct Systems<'a> {
    pub passive: &'a System,
    pub closed_loop: &'a System,
}

impl Systems<'_> {
    fn each(&self) -> [(&'static str, &System); 2] {
        [(PASSIVE, self.passive), (CLOSED_LOOP, self.closed_loop)]
    }
}

pub fn study(
    systems: &Systems,
    model: &PaperModel,
    scenario: &Scenario,
    ride_params: &RideParams,
) -> Result<ToolchainReport> {
    for (name, system) in systems.each() {
        if !system.component_names().any(|c| c == CAR) {
            bail!("the {name} system has no component named '{CAR}'");
        }
    }
    let (ride, seat) = ride(systems, ride_params)?;
    Ok(ToolchainReport {
        passive: systems.passive.name.clone(),
        closed_loop: systems.closed_loop.name.clone(),
        ride_params: ride_params.clone(),
        ride,
        verdicts: verdicts(systems, model, scenario, ride_params.exchanges)?,
        seat,
    })
}

fn ride(systems: &Systems, p: &RideParams) -> Result<(Vec<RideRow>, Vec<SeatTraces>)> {
    if !(p.from >= 0.0 && p.from + 1.0 < p.stop_time) {
        bail!(
            "the ride is judged from {} s: that must leave at least 1 s before the stop time {} s",
            p.from,
            p.stop_time
        );
    }
    let channel = |name: &str| format!("{CAR}.{name}");
    let mut channels = vec![channel("acc_seat")];
    for i in 1..=CORNERS {
        channels.extend(["road", "y", "defl", "kt"].map(|n| channel(&format!("{n}{i}"))));
    }
    let cases: Vec<_> = p
        .speeds
        .iter()
        .flat_map(|&v| systems.each().map(move |(name, s)| (v, name, s)))
        .collect();
    let runs = cases
        .par_iter()
        .map(|&(speed, name, system)| {
            let run = SystemRun {
                overrides: vec![("V".into(), speed)],
                stop_time: p.stop_time,
                step: p.step,
                exchanges: p.exchanges,
                channels: channels.clone(),
            };
            let series = system
                .simulate(&run)
                .with_context(|| format!("the {name} system at {speed} m/s"))?;
            let row = judge_ride(&series, name, speed, p)?;
            Ok((row, series))
        })
        .collect::<Result<Vec<_>>>()?;
    let seat = p
        .speeds
        .iter()
        .enumerate()
        .map(|(i, &speed)| {
            let of = |k: usize| {
                runs[2 * i + k]
                    .1
                    .channel(&channel("acc_seat"))
                    .map(<[f64]>::to_vec)
            };
            Ok(SeatTraces {
                speed,
                time: runs[2 * i].1.time.clone(),
                passive: of(0)?,
                closed_loop: of(1)?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((runs.into_iter().map(|(row, _)| row).collect(), seat))
}

fn judge_ride(series: &TimeSeries, system: &str, speed: f64, p: &RideParams) -> Result<RideRow> {
    let get = |name: &str| series.channel(&format!("{CAR}.{name}"));
    let from = (p.from / p.step).round() as usize;
    let rate = 1.0 / p.step;
    let seat = get("acc_seat")?;
    let exposure = Exposure::assess(seat, rate, from, &HealthParams::default())?;
    let (mut load, mut travel, mut n) = (0.0, 0.0, 0usize);
    for i in 1..=CORNERS {
        let (road, y) = (get(&format!("road{i}"))?, get(&format!("y{i}"))?);
        let (defl, kt) = (get(&format!("defl{i}"))?, get(&format!("kt{i}"))?);
        for k in from..road.len() {
            load += (kt[k] * (road[k] - y[k])).powi(2);
            travel += defl[k].powi(2);
            n += 1;
        }
    }
    let rms = |sum: f64| (sum / n as f64).sqrt();
    Ok(RideRow {
        system: system.to_string(),
        speed,
        a_w: exposure.a_w,
        tyre_load_rms: rms(load),
        travel_rms: rms(travel),
    })
}

/// Added to the scenario's noise seed for the runs at the other corners:
/// seeds no other run uses.
const OTHER_CORNERS_SEED_OFFSET: u64 = 3_000_017;

/// Table 4's faults, and the usual road's at the other corners.
fn fault_runs(scenario: &Scenario) -> Vec<(Run, i32)> {
    let mut runs: Vec<(Run, i32)> = scenario
        .test_runs()
        .into_iter()
        .map(|run| (run, scenario.fault_corner))
        .collect();
    let usual = Road::ALL[0];
    for corner in (1..=CORNERS as i32).filter(|&c| c != scenario.fault_corner) {
        for (k, reduction) in [60.0, 100.0].into_iter().enumerate() {
            let seed = scenario
                .noise
                .seed
                .wrapping_add(OTHER_CORNERS_SEED_OFFSET + 2 * corner as u64 + k as u64);
            let mut run = Scenario::run(usual, reduction, seed);
            run.id = format!("corner{corner}/r{reduction:03.0}");
            runs.push((run, corner));
        }
    }
    runs
}

fn verdicts(
    systems: &Systems,
    model: &PaperModel,
    scenario: &Scenario,
    exchanges: usize,
) -> Result<Vec<VerdictRow>> {
    let car_fmu = systems
        .passive
        .fmu_of(CAR)
        .context("the passive system's car")?;
    let channel = &scenario.channel;
    let car_start = car_fmu.start_values();
    // Table 4's roads are the car's built-in ones: the systems' other
    // components take the car's own start values for the variables they
    // share with it (the speed, the road's sine, step and roughness).
    let shared_with_car = |system: &System| -> Result<Vec<(String, f64)>> {
        let mut shared = Vec::new();
        for component in system.component_names().filter(|c| *c != CAR) {
            for (name, _) in system.fmu_of(component)?.start_values() {
                if let Some((_, start)) = car_start.iter().find(|(n, _)| *n == name) {
                    shared.push((format!("{component}.{name}"), *start));
                }
            }
        }
        Ok(shared)
    };
    let shared = [
        shared_with_car(systems.passive)?,
        shared_with_car(systems.closed_loop)?,
    ];
    fault_runs(scenario)
        .par_iter()
        .map(|(run, corner)| {
            let at_corner = Scenario {
                fault_corner: *corner,
                ..scenario.clone()
            };
            let mut spec = at_corner.spec(run);
            spec.channels = vec![channel.clone()];
            let judge = |series: TimeSeries| -> Result<Judgement> {
                let signal = scenario.measure(&series, run.noise_seed)?;
                Ok(Judgement::from(&model.diagnose(&signal)?))
            };
            let alone = car_fmu.simulate(&spec, &run.id)?;
            // The car's road, then the run's own start values.
            let in_system = |system: &System, shared: &[(String, f64)]| -> Result<TimeSeries> {
                let mut overrides = shared.to_vec();
                overrides.extend(spec.start_values.iter().cloned());
                let run = SystemRun {
                    overrides,
                    stop_time: spec.stop_time,
                    step: spec.step,
                    exchanges,
                    channels: spec.channels.clone(),
                };
                system.simulate_component(&run, CAR)
            };
            let truth = model
                .labels
                .label(run.reduction)
                .map_or_else(|| "?".to_string(), |k| model.labels.name(k).to_string());
            Ok(VerdictRow {
                set: run.id.clone(),
                road: run.road.label().into(),
                corner: *corner,
                reduction: run.reduction,
                truth,
                car_alone: judge(alone)?,
                passive: judge(in_system(systems.passive, &shared[0])?)?,
                closed_loop: judge(in_system(systems.closed_loop, &shared[1])?)?,
            })
        })
        .collect::<Result<Vec<_>>>()
        .with_context(|| "judging the faults in the systems".to_string())
}
