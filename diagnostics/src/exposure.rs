//! The driver's exposure to vibration, fault by fault and road by road: how
//! much harm a worn spring does, in ISO 2631-1's terms ([`crate::health`]),
//! as the scenario's [`ExposureStudy`](crate::scenario::ExposureStudy) asks.

use anyhow::{Context, Result};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::cosim::Fmu;
use crate::health::Exposure;
use crate::scenario::{Scenario, StudyRoad, run_id};
use crate::series::Measurement;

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
/// samples the diagnosis analyses: the scenario's analysis window less its
/// settling samples (the fault's own transient is not driving). The
/// weighting runs from the start of the run.
pub fn study(fmu: &Fmu, scenario: &Scenario) -> Result<Vec<ExposureRow>> {
    let s = &scenario.exposure;
    let cells: Vec<(&StudyRoad, f64)> = s
        .roads
        .iter()
        .flat_map(|road| s.reductions.values().into_iter().map(move |r| (road, r)))
        .collect();
    let bar = crate::progress::bar(cells.len(), "exposure");
    let measurement = Measurement {
        channel: s.channel.clone(),
        ..scenario.measurement()
    };
    let rows = cells
        .par_iter()
        .map(|&(road, reduction)| {
            let id = run_id(&road.name, reduction);
            let road_values = road.start_values.iter().map(|(k, v)| (k.clone(), *v));
            let spec = scenario.run_spec(reduction, road_values, vec![s.channel.clone()]);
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
