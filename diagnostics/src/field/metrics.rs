//! The figures of a group of judged runs, and their calibration.

use anyhow::Result;
use serde::{Deserialize, Serialize};

use crate::field::model::{
    ALL_DAMPERS, CLASSES, Component, Condition, FieldModel, FieldVerdict, Sample,
};
use crate::field::runs::FieldRun;

/// A held-out run and what the model said of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Judged {
    pub run: FieldRun,
    pub predicted: Condition,
    pub unknown: bool,
    /// The verdict's confidence, which the reliability table checks.
    pub confidence: f64,
}

impl Judged {
    fn truth(&self) -> usize {
        self.run.condition.class()
    }

    /// Healthy called healthy, or the faulty corner and component named.
    pub fn right(&self) -> bool {
        self.predicted.class() == self.truth()
    }
}

/// The figures of a group of judged runs.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    pub runs: usize,
    /// Truth by row, prediction by column, in class order (healthy, then
    /// corner by corner, spring before damper).
    pub confusion: Vec<Vec<usize>>,
    /// Share of runs right: the class named.
    pub right: f64,
    pub unknown: f64,
    /// Share of runs wrong and not flagged unknown: confidently wrong.
    pub wrong_trusted: f64,
    /// Corner and component right, among faults of one corner of 30 % or
    /// more.
    pub located_30: Option<f64>,
    pub faults_30: usize,
    /// Healthy cars called faulty and not flagged unknown.
    pub false_alarms: Option<f64>,
    /// Healthy cars flagged unknown.
    pub healthy_unknown: Option<f64>,
    pub healthy_runs: usize,
    /// Mean absolute error of the reduction, percentage points, among
    /// faults of one corner of 30 % or more whose corner and component are
    /// right.
    pub severity_mae_30: Option<f64>,
    /// Faults of 50 % or more called healthy without being flagged unknown.
    pub missed_50: usize,
    /// Share of faults of one corner detected (called faulty), by
    /// component and reduction.
    pub detection: Vec<Detection>,
    /// Cars with all four dampers worn alike: how many, the share named
    /// so, and how many were called one corner's fault and trusted.
    #[serde(default)]
    pub all_dampers_runs: usize,
    #[serde(default)]
    pub all_dampers_named: Option<f64>,
    #[serde(default)]
    pub all_dampers_one_corner: usize,
    /// Of `missed_50`, the cars with all four dampers worn.
    #[serde(default)]
    pub all_dampers_missed_50: usize,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Detection {
    pub component: Component,
    pub reduction: f64,
    pub runs: usize,
    pub detected: f64,
    /// The corner and component named right.
    pub located: f64,
}

/// A fault of 50 % or more called healthy, and not flagged unknown.
fn missed_50(j: &Judged) -> bool {
    j.run.condition.reduction >= 50.0 - 1e-9
        && !j.run.condition.is_healthy()
        && j.predicted.is_healthy()
        && !j.unknown
}

fn share(n: usize, of: usize) -> Option<f64> {
    (of > 0).then(|| n as f64 / of as f64)
}

impl Metrics {
    pub fn of(judged: &[&Judged]) -> Self {
        let mut confusion = vec![vec![0; CLASSES]; CLASSES];
        for j in judged {
            confusion[j.truth()][j.predicted.class()] += 1;
        }
        let n = judged.len();
        let count = |f: &dyn Fn(&Judged) -> bool| judged.iter().filter(|j| f(j)).count();
        let faults_30: Vec<&&Judged> = judged
            .iter()
            .filter(|j| {
                j.run.condition.corner.is_some() && j.run.condition.reduction >= 30.0 - 1e-9
            })
            .collect();
        let located: Vec<&&&Judged> = faults_30.iter().filter(|j| j.right()).collect();
        let healthy = count(&|j| j.run.condition.is_healthy());
        let errors: Vec<f64> = located
            .iter()
            .map(|j| (j.predicted.reduction - j.run.condition.reduction).abs())
            .collect();
        let worn: Vec<&&Judged> = judged.iter().filter(|j| j.truth() == ALL_DAMPERS).collect();
        let mut detection = Vec::new();
        for component in Component::ALL {
            let mut reductions: Vec<f64> = judged
                .iter()
                .filter(|j| j.run.condition.component == Some(component))
                .filter(|j| j.run.condition.corner.is_some())
                .map(|j| j.run.condition.reduction)
                .collect();
            reductions.sort_by(f64::total_cmp);
            reductions.dedup();
            for reduction in reductions {
                let runs: Vec<&&Judged> = judged
                    .iter()
                    .filter(|j| {
                        j.run.condition.component == Some(component)
                            && j.run.condition.corner.is_some()
                            && j.run.condition.reduction == reduction
                    })
                    .collect();
                let detected = runs.iter().filter(|j| !j.predicted.is_healthy()).count();
                let right = runs.iter().filter(|j| j.right()).count();
                detection.push(Detection {
                    component,
                    reduction,
                    runs: runs.len(),
                    detected: detected as f64 / runs.len() as f64,
                    located: right as f64 / runs.len() as f64,
                });
            }
        }
        Metrics {
            runs: n,
            confusion,
            right: share(count(&|j| j.right()), n).unwrap_or(0.0),
            unknown: share(count(&|j| j.unknown), n).unwrap_or(0.0),
            wrong_trusted: share(count(&|j| !j.right() && !j.unknown), n).unwrap_or(0.0),
            located_30: share(located.len(), faults_30.len()),
            faults_30: faults_30.len(),
            false_alarms: share(
                count(&|j| j.run.condition.is_healthy() && !j.predicted.is_healthy() && !j.unknown),
                healthy,
            ),
            healthy_unknown: share(
                count(&|j| j.run.condition.is_healthy() && j.unknown),
                healthy,
            ),
            healthy_runs: healthy,
            severity_mae_30: (!errors.is_empty())
                .then(|| errors.iter().sum::<f64>() / errors.len() as f64),
            missed_50: count(&missed_50),
            detection,
            all_dampers_runs: worn.len(),
            all_dampers_named: share(worn.iter().filter(|j| j.right()).count(), worn.len()),
            all_dampers_one_corner: worn
                .iter()
                .filter(|j| j.predicted.corner.is_some() && !j.unknown)
                .count(),
            all_dampers_missed_50: worn.iter().filter(|j| missed_50(j)).count(),
        }
    }
}

/// Whether the confidence is a frequency: verdicts binned by confidence,
/// each bin's share right beside its mean confidence.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reliability {
    pub bins: Vec<ReliabilityBin>,
    /// Expected calibration error: the runs' mean gap between a bin's mean
    /// confidence and its share right.
    pub ece: f64,
    /// Among verdicts of confidence 0.9 or more, the share right.
    pub right_at_090: Option<f64>,
    pub runs_at_090: usize,
    /// The highest confidence given to a healthy car called faulty, and
    /// the share right in its bin.
    pub false_alarm_confidence: Option<[f64; 2]>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReliabilityBin {
    /// Confidences in `[low, high)` (the last bin includes 1).
    pub low: f64,
    pub high: f64,
    pub runs: usize,
    pub mean_confidence: f64,
    pub right: f64,
}

impl Reliability {
    /// Ten bins of width 0.1.
    pub fn of(judged: &[&Judged]) -> Self {
        let bin_of = |c: f64| ((c * 10.0).floor() as usize).min(9);
        let mut members: Vec<Vec<&Judged>> = vec![Vec::new(); 10];
        for j in judged {
            members[bin_of(j.confidence)].push(j);
        }
        let bins: Vec<ReliabilityBin> = members
            .iter()
            .enumerate()
            .map(|(b, m)| {
                let n = m.len().max(1) as f64;
                ReliabilityBin {
                    low: b as f64 / 10.0,
                    high: (b + 1) as f64 / 10.0,
                    runs: m.len(),
                    mean_confidence: m.iter().map(|j| j.confidence).sum::<f64>() / n,
                    right: m.iter().filter(|j| j.right()).count() as f64 / n,
                }
            })
            .collect();
        let total = judged.len().max(1) as f64;
        let ece = bins
            .iter()
            .map(|b| b.runs as f64 / total * (b.right - b.mean_confidence).abs())
            .sum();
        let confident: Vec<&&Judged> = judged.iter().filter(|j| j.confidence >= 0.9).collect();
        let false_alarm_confidence = judged
            .iter()
            .filter(|j| j.run.condition.is_healthy() && !j.predicted.is_healthy())
            .map(|j| j.confidence)
            .max_by(f64::total_cmp)
            .map(|c| [c, bins[bin_of(c)].right]);
        Reliability {
            ece,
            right_at_090: share(
                confident.iter().filter(|j| j.right()).count(),
                confident.len(),
            ),
            runs_at_090: confident.len(),
            false_alarm_confidence,
            bins,
        }
    }
}

/// A group's figures under its name (a set, a road, a speed).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Group {
    pub name: String,
    #[serde(default)]
    pub description: String,
    #[serde(flatten)]
    pub metrics: Metrics,
}

/// What `model` says of each run from its sample.
pub(crate) fn judge_all<'a>(
    model: &FieldModel,
    runs: impl IntoIterator<Item = (&'a FieldRun, &'a Sample)>,
) -> Result<Vec<Judged>> {
    runs.into_iter()
        .map(|(run, s)| {
            let v: FieldVerdict = model.judge(&s.features, run.drive())?;
            Ok(Judged {
                run: run.clone(),
                predicted: v.condition(),
                unknown: v.unknown,
                confidence: v.confidence,
            })
        })
        .collect()
}
