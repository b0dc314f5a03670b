//! The driver's exposure to vibration, fault by fault and road by road: how
//! much harm a worn spring does, in ISO 2631-1's terms ([`crate::health`]).

use std::collections::BTreeMap;

use anyhow::{Context, Result};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::cosim::Fmu;
use crate::health::{Exposure, HealthParams};
use crate::scenario::{Scenario, Sweep};
use crate::series::Measurement;

/// A road of the study, as the FMU start values that make it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyRoad {
    pub name: String,
    pub label: String,
    #[serde(default)]
    pub start_values: BTreeMap<String, f64>,
}

impl StudyRoad {
    fn new(name: &str, label: &str, start_values: &[(&str, f64)]) -> Self {
        StudyRoad {
            name: name.into(),
            label: label.into(),
            start_values: start_values
                .iter()
                .map(|(k, v)| (k.to_string(), *v))
                .collect(),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExposureStudy {
    /// The channel judged: the body under the driver's seat.
    pub channel: String,
    /// Fault reductions, percent; 0 is the healthy car.
    pub reductions: Sweep,
    pub roads: Vec<StudyRoad>,
    pub health: HealthParams,
}

impl Default for ExposureStudy {
    /// The paper's sine road and ISO 8608 classes A (a good motorway) and C
    /// (an average minor road), 0-100 % in 10 % steps.
    fn default() -> Self {
        ExposureStudy {
            channel: "acc_seat".into(),
            reductions: Sweep {
                from: 0.0,
                to: 100.0,
                step: 10.0,
            },
            roads: vec![
                StudyRoad::new("sine", "5-mm sinusoidal", &[]),
                StudyRoad::new(
                    "class_a",
                    "ISO 8608 class A",
                    &[("road_class", 1.0), ("road_amplitude", 0.0)],
                ),
                StudyRoad::new(
                    "class_c",
                    "ISO 8608 class C",
                    &[("road_class", 3.0), ("road_amplitude", 0.0)],
                ),
            ],
            health: HealthParams::default(),
        }
    }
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
    let bar = crate::dataset::progress(cells.len(), "exposure");
    let measurement = Measurement {
        channel: s.channel.clone(),
        ..scenario.measurement()
    };
    let rows = cells
        .par_iter()
        .map(|&(road, reduction)| {
            let id = format!("{}/r{:03}", road.name, reduction.round() as i64);
            let road_values = road.start_values.iter().map(|(k, v)| (k.clone(), *v));
            let spec = scenario.run_spec(reduction, road_values, vec![s.channel.clone()]);
            let series = fmu
                .simulate(&spec, &id)
                .with_context(|| format!("exposure run {id}"))?;
            let analysed = measurement.range(&series)?;
            let signal = &series.channel(&s.channel)?[..analysed.end];
            let exposure = Exposure::assess(signal, 1.0 / scenario.step, analysed.start, &s.health)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scenario_file_may_change_the_study() {
        let s: Scenario = toml::from_str(
            r#"
            [exposure]
            channel = "acc_corner1"
            [exposure.health]
            daily_hours = 8.0
            weighting = "wd"
            [[exposure.roads]]
            name = "sine_a"
            label = "5-mm sine with class A roughness"
            start_values = { road_class = 1, road_seed = 3 }
            "#,
        )
        .unwrap();
        let e = &s.exposure;
        assert_eq!(e.channel, "acc_corner1");
        assert_eq!(e.health.daily_hours, 8.0);
        assert_eq!(e.health.weighting, crate::health::Weighting::Wd);
        assert_eq!(e.health.running_tau, 1.0, "unnamed fields keep defaults");
        assert_eq!(e.roads.len(), 1);
        assert_eq!(e.roads[0].start_values["road_class"], 1.0);
        assert_eq!(e.reductions, ExposureStudy::default().reductions);
        assert!(toml::from_str::<Scenario>("[exposure]\nchanel = \"x\"").is_err());
    }
}
