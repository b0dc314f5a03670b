//! What the paper's model says of a run: the class, how far its windows
//! lie from each cluster, what the model observes, and whether to trust it.

use serde::{Deserialize, Serialize};

use crate::kernel::sim::source::RunFault;
use crate::paper::model::Windows;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClusterDistance {
    /// 1-based, in severity order.
    pub cluster: usize,
    /// Distance of the cluster's farthest training member (the paper's).
    pub boundary: f64,
    /// `boundary` widened by the model's margin.
    pub outlier_radius: f64,
    /// Of the most anomalous window, in PCA space.
    pub distance: f64,
    pub outside: bool,
}

/// What a paper model sees of a car: one channel, and the faults of one
/// component at one corner that its training runs carried.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Observation {
    pub channel: String,
    /// The corner the training faults were at, 1-4 (FMI's `fault_corner`),
    /// if the provenance records it.
    pub fault_corner: Option<i32>,
    /// What weakened in training (FMI's `fault_component`: 1 spring, 2
    /// damper, 3 tyre), if the provenance records it.
    pub fault_component: Option<i32>,
}

fn component_name(code: i32) -> String {
    match code {
        1 => "spring".into(),
        2 => "damper".into(),
        3 => "tyre".into(),
        other => format!("component {other}"),
    }
}

impl Observation {
    /// "acc_corner1, trained on spring faults at corner 1".
    pub fn text(&self) -> String {
        let component = self
            .fault_component
            .map_or("".into(), |c| component_name(c) + " ");
        match self.fault_corner {
            Some(corner) => format!(
                "{}, trained on {component}faults at corner {corner}",
                self.channel
            ),
            None => format!(
                "{}, trained on {component}faults at a corner its file does not record",
                self.channel
            ),
        }
    }

    /// Why a run carrying `fault` is beyond what the model can judge, if it
    /// is: a fault at another corner or of another component than those it
    /// learned moves the signal in ways no class stands for.
    pub fn blind_to(&self, fault: &RunFault) -> Option<String> {
        if fault.reduction <= 0.0 {
            return None;
        }
        let other_corner = self.fault_corner.is_none_or(|c| c != fault.corner);
        let other_component = self.fault_component.is_none_or(|c| c != fault.component);
        (other_corner || other_component).then(|| {
            format!(
                "the run's {} fault at corner {} ({:.0} %) is not one this model learned (it observes {})",
                component_name(fault.component),
                fault.corner,
                100.0 * fault.reduction,
                self.text()
            )
        })
    }
}

/// What the diagnosis says of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// The network's class (Table 2), by the windows' mean probability.
    pub class: String,
    pub confidence: f64,
    /// Some window lies outside every cluster: the classifier is not to be
    /// trusted on this run.
    pub unknown_pattern: bool,
    pub outlier_windows: usize,
    pub windows: usize,
    pub nearest_cluster: usize,
    pub clusters: Vec<ClusterDistance>,
    /// The channel the model reads and the faults it learned.
    pub observes: Observation,
    /// Why the class cannot be trusted whatever the clusters say: the run
    /// is known to carry a fault the model never learned.
    pub not_observed: Option<String>,
    /// Neither an unknown pattern nor a fault the model cannot see.
    pub trusted: bool,
    /// What the model made of every window.
    #[serde(skip)]
    pub windows_analysed: Windows,
}

impl Verdict {
    /// Marks the verdict of a run known to carry `fault`: one the model
    /// cannot see is not trusted.
    pub fn knowing(mut self, fault: &RunFault) -> Self {
        self.not_observed = self.observes.blind_to(fault);
        self.trusted = self.trusted && self.not_observed.is_none();
        self
    }

    /// The verdict as a reader wants it: the class and whether to trust it.
    pub fn text(&self) -> String {
        let trust = match (&self.not_observed, self.unknown_pattern) {
            (Some(why), _) => format!("NOT OBSERVED: {why}; do not trust the class"),
            (None, true) => format!(
                "UNKNOWN PATTERN: {} of {} windows lie outside every cluster; do not trust the class",
                self.outlier_windows, self.windows
            ),
            (None, false) => "within the known clusters: the class can be trusted".to_string(),
        };
        format!(
            "class: {} (confidence {:.1} %)\nobserves: {}\n{trust}\n",
            self.class,
            100.0 * self.confidence,
            self.observes.text()
        )
    }
}
