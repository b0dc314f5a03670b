//! What the exposure study asks: the channel judged, the roads, the fault
//! reductions and ISO 2631-1's parameters.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::exposure::iso2631::HealthParams;
use crate::kernel::config::Sweep;

/// A road of the exposure study, as the FMU start values that make it.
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

/// The driver's exposure to vibration, judged by ISO 2631-1 for each road
/// at each fault reduction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExposurePlan {
    /// The channel judged: the body under the driver's seat.
    pub channel: String,
    /// Fault reductions, percent; 0 is the healthy car.
    pub reductions: Sweep,
    pub roads: Vec<StudyRoad>,
    pub health: HealthParams,
}

impl Default for ExposurePlan {
    /// The paper's sine road and ISO 8608 classes A (a good motorway) and C
    /// (an average minor road), 0-100 % in 10 % steps.
    fn default() -> Self {
        ExposurePlan {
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
