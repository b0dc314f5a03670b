//! A sensor's gain, the reading a fault verdict must rule out before it is
//! trusted. A body sensor whose gain is off scales its corner's
//! transmissibility alike in every band; a wheel sensor's divides it and
//! lifts the wheel's power against its peers. The network never saw
//! either, and may read them as a part of that corner. The sensor check
//! catches gains beyond sqrt(2) on the signals; this is the second line,
//! on the features, for what it lets through.
//!
//! The question is put to the training runs: undo a gain on one sensor,
//! and is the car then much nearer a healthy training run than it was to a
//! training run of the fault named? Every sensor is tried, not only the
//! named corner's: a wheel's gain moves its peers' relative power too, and
//! the network may name another corner.

use crate::field::model::{Condition, FieldModel};
use crate::kernel::ml::sq_dist;

/// The gains a sensor is tried at, each and its inverse: from what a
/// calibration would catch to what a swapped or loose sensor gives.
const GAINS: [f64; 6] = [1.2, 1.4, 1.7, 2.0, 2.5, 3.0];

/// How much nearer a healthy run the corrected features must lie than the
/// recording lies to the fault named: a fault of that class and a gain
/// differ in shape, so a gain brings a real fault no nearer health.
const NEARER: f64 = 0.6;

impl FieldModel {
    /// Why a verdict of `class` on `features` at `speed` m/s is not to be
    /// trusted, when a sensor's gain explains it better than the fault
    /// does; none for a healthy verdict.
    pub(super) fn doubt(&self, features: &[f64], speed: f64, class: usize) -> Option<String> {
        if Condition::of_class(class, 0.0).is_healthy() {
            return None;
        }
        let nearest = |x: &[f64], class: usize| {
            let z = self.scaled(x, speed);
            self.references
                .iter()
                .filter(|r| r.class == class)
                .map(|r| sq_dist(&z, &r.inputs))
                .fold(f64::INFINITY, f64::min)
                .sqrt()
        };
        let fault = nearest(features, class);
        let channels = self.sensors.channels();
        let (channel, gain, healthy) = (0..channels.len())
            .flat_map(|c| GAINS.iter().flat_map(move |&g| [(c, g), (c, 1.0 / g)]))
            .map(|(c, g)| {
                (
                    c,
                    g,
                    nearest(&self.features.without_gain(features, c, g), 0),
                )
            })
            .min_by(|a, b| a.2.total_cmp(&b.2))?;
        (healthy < NEARER * fault).then(|| {
            format!(
                "{} reading {gain:.2} times the truth would explain the recording better than \
                 the fault does (a healthy run {healthy:.2} away, against {fault:.2}): a sensor's \
                 gain or a fault, which the recording cannot tell apart; check that sensor",
                channels[channel]
            )
        })
    }
}
