//! What the study is judged against: the plan's goals, and each target
//! with the figure measured for it.

use serde::{Deserialize, Serialize};

use crate::field::sensor_study::SensorStudy;

use crate::field::metrics::{Metrics, Reliability};
use crate::field::plan::Goals;
use crate::kernel::markdown::pct;

/// A target of the field diagnosis and what was measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Target {
    pub name: String,
    pub goal: String,
    pub measured: String,
    pub met: bool,
}

/// `>= 95 %` for a goal of 95 and a share measured as 0.95.
pub(crate) fn at_least(percent: f64) -> (String, impl Fn(f64) -> bool) {
    (format!(">= {percent} %"), move |v| v >= percent / 100.0)
}

/// `<= 2 %` for a goal of 2 and a share measured as 0.02.
pub(crate) fn at_most(percent: f64) -> (String, impl Fn(f64) -> bool) {
    (format!("<= {percent} %"), move |v| v <= percent / 100.0)
}

/// A share as a percentage, or "no runs".
fn percent(v: Option<f64>) -> String {
    v.map_or("no runs".into(), pct)
}

/// `0`, or `<= 3`, for a count.
fn at_most_count(n: usize) -> String {
    match n {
        0 => "0".into(),
        n => format!("<= {n}"),
    }
}

/// What the field model must reach, against the figures of the target
/// region, and of every held-out run for the misses.
pub(super) fn of(
    region: &Metrics,
    reliability: &Reliability,
    all: &Metrics,
    goals: &Goals,
) -> Vec<Target> {
    let located = at_least(goals.min_located_30);
    let false_alarms = at_most(goals.max_false_alarms);
    let healthy_unknown = at_most(goals.max_healthy_unknown);
    let right = at_least(goals.min_right_at_090);
    vec![
        Target {
            name: "corner and component right, faults of one corner >= 30 %".into(),
            measured: format!("{} of {}", percent(region.located_30), region.faults_30),
            met: region.located_30.is_some_and(&located.1),
            goal: located.0,
        },
        Target {
            name: "false alarms on healthy cars".into(),
            measured: format!(
                "{} of {}",
                percent(region.false_alarms),
                region.healthy_runs
            ),
            met: region.false_alarms.is_some_and(&false_alarms.1),
            goal: false_alarms.0,
        },
        Target {
            name: "healthy cars flagged unknown".into(),
            measured: format!(
                "{} of {}",
                percent(region.healthy_unknown),
                region.healthy_runs
            ),
            met: region.healthy_unknown.is_some_and(&healthy_unknown.1),
            goal: healthy_unknown.0,
        },
        Target {
            name: "expected calibration error of the confidence".into(),
            goal: format!("<= {}", goals.max_calibration_error),
            measured: format!("{:.3}", reliability.ece),
            met: reliability.ece <= goals.max_calibration_error,
        },
        Target {
            name: "verdicts of confidence >= 0.9 that are right".into(),
            measured: format!(
                "{} of {}",
                percent(reliability.right_at_090),
                reliability.runs_at_090
            ),
            met: reliability.right_at_090.is_none_or(&right.1),
            goal: right.0,
        },
        Target {
            name: "severity error (mean absolute), faults of one corner >= 30 %".into(),
            goal: format!("<= {} points", goals.max_severity_error_30),
            measured: region
                .severity_mae_30
                .map_or("no runs".into(), |v| format!("{v:.1} points")),
            met: region
                .severity_mae_30
                .is_some_and(|v| v <= goals.max_severity_error_30),
        },
    ]
    .into_iter()
    .chain(misses(all, goals))
    .collect()
}

/// What must never be called healthy, or one corner's fault, anywhere.
fn misses(all: &Metrics, goals: &Goals) -> Vec<Target> {
    vec![
        Target {
            name: "faults >= 50 % called healthy, not flagged unknown, anywhere".into(),
            goal: at_most_count(goals.max_missed_50),
            measured: format!(
                "{} of {} runs ({} of them all four dampers worn)",
                all.missed_50, all.runs, all.all_dampers_missed_50
            ),
            met: all.missed_50 <= goals.max_missed_50,
        },
        Target {
            name: "all four dampers worn alike, called one corner's fault and trusted, anywhere"
                .into(),
            goal: at_most_count(goals.max_all_dampers_one_corner),
            measured: format!(
                "{} of {} runs ({} named all dampers)",
                all.all_dampers_one_corner,
                all.all_dampers_runs,
                percent(all.all_dampers_named)
            ),
            met: all.all_dampers_one_corner <= goals.max_all_dampers_one_corner,
        },
    ]
}

/// What the sensor check must reach.
pub(super) fn of_sensors(s: &SensorStudy, goals: &Goals) -> Vec<Target> {
    let runs: usize = s.injections.iter().map(|i| i.runs).sum();
    let share =
        |i: &crate::field::sensor_study::InjectionResult| i.reported as f64 / i.runs.max(1) as f64;
    let worst = s
        .injections
        .iter()
        .min_by(|a, b| share(a).total_cmp(&share(b)));
    let reported = at_least(goals.min_sensor_faults_reported);
    vec![
        Target {
            name: "sensor faults reported as such, the kind found least often".into(),
            measured: worst.map_or("no runs".into(), |i| {
                format!(
                    "{:.1} % of {} ({:?}); {:.1} % of all {runs} named on their channel",
                    100.0 * share(i),
                    i.runs,
                    i.injection,
                    100.0 * s.named_share()
                )
            }),
            met: worst.is_some_and(|i| reported.1(share(i))),
            goal: reported.0,
        },
        Target {
            name: "sound recordings called faulty by the sensor check".into(),
            goal: at_most_count(goals.max_sound_flagged),
            measured: format!("{} of {}", s.sound_flagged.len(), s.sound_runs),
            met: s.sound_flagged.len() <= goals.max_sound_flagged,
        },
        Target {
            name: "a faulty sensor read as a confident suspension fault the car does not have"
                .into(),
            goal: at_most_count(goals.max_sensor_faults_misread),
            measured: format!("{} of {runs}", s.misread()),
            met: s.misread() <= goals.max_sensor_faults_misread,
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::plan::FieldPlan;

    /// Figures exactly at the default goals, which a goal as a percentage
    /// must compare as the share it is.
    fn at_the_goals() -> (Metrics, Reliability, Metrics) {
        let region = Metrics {
            located_30: Some(0.95),
            faults_30: 20,
            false_alarms: Some(0.02),
            healthy_unknown: Some(0.1),
            healthy_runs: 50,
            severity_mae_30: Some(8.0),
            ..Metrics::default()
        };
        let reliability = Reliability {
            bins: Vec::new(),
            ece: 0.05,
            right_at_090: Some(0.9),
            runs_at_090: 10,
            false_alarm_confidence: None,
        };
        let all = Metrics {
            runs: 100,
            missed_50: 1,
            all_dampers_runs: 10,
            all_dampers_one_corner: 1,
            ..Metrics::default()
        };
        (region, reliability, all)
    }

    #[test]
    fn a_target_is_met_or_missed_as_the_plans_goals_say() {
        let (region, reliability, all) = at_the_goals();
        let loose = Goals {
            max_missed_50: 1,
            max_all_dampers_one_corner: 1,
            ..Goals::default()
        };
        let targets = of(&region, &reliability, &all, &loose);
        assert!(targets.iter().all(|t| t.met), "{targets:#?}");
        let goals: Vec<&str> = targets.iter().map(|t| t.goal.as_str()).collect();
        assert_eq!(
            goals,
            [
                ">= 95 %",
                "<= 2 %",
                "<= 10 %",
                "<= 0.05",
                ">= 90 %",
                "<= 8 points",
                "<= 1",
                "<= 1"
            ]
        );
        let strict = Goals {
            min_located_30: 96.0,
            max_false_alarms: 1.0,
            max_healthy_unknown: 9.0,
            max_calibration_error: 0.04,
            min_right_at_090: 91.0,
            max_severity_error_30: 7.0,
            max_missed_50: 0,
            max_all_dampers_one_corner: 0,
            ..Goals::default()
        };
        let targets = of(&region, &reliability, &all, &strict);
        assert!(targets.iter().all(|t| !t.met), "{targets:#?}");
        assert_eq!(targets[6].goal, "0");
    }

    #[test]
    fn a_plan_with_a_goal_that_is_no_percentage_is_refused_by_name() {
        let plan = FieldPlan {
            goals: Goals {
                max_false_alarms: 120.0,
                ..Goals::default()
            },
            ..FieldPlan::default()
        };
        let err = plan.check().unwrap_err().to_string();
        assert!(
            err.contains("goals.max_false_alarms = 120 must be a percentage 0-100"),
            "{err}"
        );
    }
}
