//! The driver's exposure to vibration, fault by fault and road by road: how
//! much harm a worn spring does, in ISO 2631-1's terms
//! ([`crate::exposure::iso2631`]), as an [`ExposurePlan`] asks.

use anyhow::{Context, Result};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::exposure::iso2631::Exposure;
use crate::exposure::plan::{ExposurePlan, StudyRoad};
use crate::kernel::config::run_id;
use crate::kernel::signal::series::Measurement;
use crate::kernel::sim::cosim::{Fmu, RunSpec};

/// The runs a study is made of: the car with a fault at a reduction, on a
/// road its start values make, and the window each run is judged over.
/// A study's plan says how; the paper's is one.
pub trait FaultRuns: Sync {
    /// The car with its fault at `reduction` percent, on the road `road`
    /// start values make, recording `channels`.
    fn run_spec(&self, reduction: f64, road: Vec<(String, f64)>, channels: Vec<String>) -> RunSpec;
    /// The window of a run that is judged.
    fn measurement(&self) -> Measurement;
}

/// One cell of the study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExposureRow {
    pub road: String,
    pub label: String,
    /// The FMU output judged.
    pub channel: String,
    /// Fault reduction, percent.
    pub reduction: f64,
    #[serde(flatten)]
    pub exposure: Exposure,
}

/// Every road at every reduction through the FMU, each judged over the
/// samples the diagnosis analyses: the runs' analysis window less its
/// settling samples (the fault's own transient is not driving). The
/// weighting runs from the start of the run.
pub fn study(fmu: &Fmu, s: &ExposurePlan, runs: &impl FaultRuns) -> Result<Vec<ExposureRow>> {
    let cells: Vec<(&StudyRoad, f64)> = s
        .roads
        .iter()
        .flat_map(|road| s.reductions.values().into_iter().map(move |r| (road, r)))
        .collect();
    let bar = crate::kernel::progress::bar(cells.len(), "exposure");
    let measurement = Measurement {
        channel: s.channel.clone(),
        ..runs.measurement()
    };
    let rows = cells
        .par_iter()
        .map(|&(road, reduction)| {
            let id = run_id(&road.name, reduction);
            let road_values = road.start_values.iter().map(|(k, v)| (k.clone(), *v));
            let spec = runs.run_spec(reduction, road_values.collect(), vec![s.channel.clone()]);
            let series = fmu
                .simulate(&spec, &id)
                .with_context(|| format!("exposure run {id}"))?;
            let analysed = measurement.range(&series)?;
            let signal = &series.channel(&s.channel)?[..analysed.end];
            let exposure =
                Exposure::assess(signal, measurement.sample_rate, analysed.start, &s.health)
                    .with_context(|| format!("exposure run {id}"))?;
            bar.inc(1);
            Ok(ExposureRow {
                road: road.name.clone(),
                label: road.label.clone(),
                channel: s.channel.clone(),
                reduction,
                exposure,
            })
        })
        .collect::<Result<Vec<_>>>();
    bar.finish_and_clear();
    rows
}
