//! What the study is judged against: each target with the figure
//! measured for it.

use serde::{Deserialize, Serialize};

use crate::sensor_study::SensorStudy;

use super::{Metrics, Reliability};

/// A target of the field diagnosis and what was measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Target {
    pub name: String,
    pub goal: String,
    pub measured: String,
    pub met: bool,
}

/// What the field model must reach, against the figures of the target
/// region, and of every held-out run for the misses.
pub(super) fn of(region: &Metrics, reliability: &Reliability, all: &Metrics) -> Vec<Target> {
    let percent = |v: Option<f64>| v.map_or("no runs".into(), |v| format!("{:.1} %", 100.0 * v));
    vec![
        Target {
            name: "corner and component right, faults >= 30 %".into(),
            goal: ">= 95 %".into(),
            measured: format!("{} of {}", percent(region.located_30), region.faults_30),
            met: region.located_30.is_some_and(|v| v >= 0.95),
        },
        Target {
            name: "false alarms on healthy cars".into(),
            goal: "<= 2 %".into(),
            measured: format!(
                "{} of {}",
                percent(region.false_alarms),
                region.healthy_runs
            ),
            met: region.false_alarms.is_some_and(|v| v <= 0.02),
        },
        Target {
            name: "healthy cars flagged unknown".into(),
            goal: "<= 10 %".into(),
            measured: format!(
                "{} of {}",
                percent(region.healthy_unknown),
                region.healthy_runs
            ),
            met: region.healthy_unknown.is_some_and(|v| v <= 0.10),
        },
        Target {
            name: "expected calibration error of the confidence".into(),
            goal: "<= 0.05".into(),
            measured: format!("{:.3}", reliability.ece),
            met: reliability.ece <= 0.05,
        },
        Target {
            name: "verdicts of confidence >= 0.9 that are right".into(),
            goal: ">= 90 %".into(),
            measured: format!(
                "{} of {}",
                percent(reliability.right_at_090),
                reliability.runs_at_090
            ),
            met: reliability.right_at_090.is_none_or(|v| v >= 0.9),
        },
        Target {
            name: "severity error (mean absolute), faults >= 30 %".into(),
            goal: "<= 8 points".into(),
            measured: region
                .severity_mae_30
                .map_or("no runs".into(), |v| format!("{v:.1} points")),
            met: region.severity_mae_30.is_some_and(|v| v <= 8.0),
        },
        Target {
            name: "faults >= 50 % called healthy, not flagged unknown, anywhere".into(),
            goal: "0".into(),
            measured: format!("{} of {} runs", all.missed_50, all.runs),
            met: all.missed_50 == 0,
        },
    ]
}

/// What the sensor check must reach.
pub(super) fn of_sensors(s: &SensorStudy) -> Vec<Target> {
    let runs: usize = s.injections.iter().map(|i| i.runs).sum();
    let share = |i: &crate::sensor_study::InjectionResult| i.reported as f64 / i.runs.max(1) as f64;
    let worst = s
        .injections
        .iter()
        .min_by(|a, b| share(a).total_cmp(&share(b)));
    vec![
        Target {
            name: "sensor faults reported as such, the kind found least often".into(),
            goal: ">= 95 %".into(),
            measured: worst.map_or("no runs".into(), |i| {
                format!(
                    "{:.1} % of {} ({:?}); {:.1} % of all {runs} named on their channel",
                    100.0 * share(i),
                    i.runs,
                    i.injection,
                    100.0 * s.named_share()
                )
            }),
            met: worst.is_some_and(|i| share(i) >= 0.95),
        },
        Target {
            name: "sound recordings called faulty by the sensor check".into(),
            goal: "0".into(),
            measured: format!("{} of {}", s.sound_flagged.len(), s.sound_runs),
            met: s.sound_flagged.is_empty(),
        },
        Target {
            name: "a faulty sensor read as a confident suspension fault".into(),
            goal: "0".into(),
            measured: format!("{} of {runs}", s.confident_suspension_faults()),
            met: s.confident_suspension_faults() == 0,
        },
    ]
}
