//! What the model says of one recording.

use serde::{Deserialize, Serialize};

use crate::field::model::baseline::BaselineVerdict;
use crate::field::model::condition::{Component, Condition};
use crate::kernel::signal::sensor_check::SensorFault;

/// What the field model says of one recording.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldVerdict {
    pub healthy: bool,
    /// 1-4; null when healthy.
    pub corner: Option<usize>,
    pub component: Option<Component>,
    /// Percent; 0 when healthy.
    pub reduction: f64,
    /// The input lies outside what the model was trained on: the verdict is
    /// not to be trusted.
    pub unknown: bool,
    /// Why it is unknown, if it is.
    pub unknown_reason: Option<String>,
    /// How often a verdict like this one was right, 0-1: the network's
    /// probability of the named class mapped through the calibration.
    pub confidence: f64,
    /// How often the corner, and the component, named were right for a
    /// fault like this one (from the network's probabilities summed over
    /// the classes that share them); null when healthy.
    pub corner_confidence: Option<f64>,
    pub component_confidence: Option<f64>,
    /// The network's own probability of the named class, before calibration.
    pub network_probability: f64,
    /// The spread (standard deviation) of the neighbours' reductions,
    /// percent.
    pub reduction_spread: f64,
    pub class: String,
    pub probabilities: Vec<f64>,
    /// Distance to the nearest training run, and the radius beyond which a
    /// run is unknown.
    pub novelty: f64,
    pub novelty_radius: f64,
    /// m/s: the drive's mean, and its lowest and highest.
    pub speed: f64,
    pub speed_range: [f64; 2],
    /// A channel that cannot be trusted: then the suspension is not judged
    /// (no corner, no component, unknown, confidence 0).
    pub sensor_fault: Option<SensorFault>,
    /// The drive against its car's own baseline, when one was given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub baseline: Option<BaselineVerdict>,
}

impl FieldVerdict {
    pub fn condition(&self) -> Condition {
        Condition {
            corner: self.corner,
            component: self.component,
            reduction: self.reduction,
        }
    }

    /// The verdict as a reader wants it: the fleet model's, then the car's
    /// own baseline's if any.
    pub fn text(&self) -> String {
        let baseline = self.baseline.as_ref().map(BaselineVerdict::text);
        self.fleet_text() + &baseline.unwrap_or_default()
    }

    fn fleet_text(&self) -> String {
        if let Some(f) = &self.sensor_fault {
            return format!(
                "SENSOR FAULT: {} is {} ({}); the suspension is not judged\n",
                f.channel,
                serde_json::to_value(f.kind)
                    .ok()
                    .and_then(|v| v.as_str().map(String::from))
                    .unwrap_or_default(),
                f.why
            );
        }
        let what = match self.healthy {
            true => "healthy".to_string(),
            false => {
                let sure: Vec<String> = [
                    ("corner", self.corner_confidence),
                    ("component", self.component_confidence),
                ]
                .iter()
                .filter_map(|(what, share)| share.map(|s| format!("{what} {:.0} %", 100.0 * s)))
                .collect();
                format!(
                    "{}: {:.0} % weaker (+/- {:.0} %); {} sure",
                    self.condition().name(),
                    self.reduction,
                    self.reduction_spread,
                    sure.join(", ")
                )
            }
        };
        let trust = match &self.unknown_reason {
            Some(why) => format!("UNKNOWN: {why}; do not trust the verdict"),
            None => "within what the model was trained on: the verdict can be trusted".into(),
        };
        format!(
            "{what} (confidence {:.1} %)\n{trust}\n",
            100.0 * self.confidence
        )
    }
}
