//! A recording of the tool-chain study (`toolchain`): the seat acceleration
//! with and without the controller at each speed, and the report's tables,
//! laid out by [`crate::blueprint::toolchain`].

use std::path::Path;

use anyhow::Result;
use rerun::blueprint::Blueprint;

use crate::{entities as e, save};
use diagnostics::kernel::output::RecordingSummary;
use diagnostics::toolchain::report;
use diagnostics::toolchain::study::{CLOSED_LOOP, PASSIVE, ToolchainReport};

/// Writes the recording of a tool-chain study to `path`, with the default
/// layout.
pub fn write(path: &Path, r: &ToolchainReport) -> Result<RecordingSummary> {
    write_with_layout(path, r, crate::blueprint::toolchain(&speeds(r)))
}

/// The speeds of the study, m/s, in order.
pub fn speeds(r: &ToolchainReport) -> Vec<f64> {
    r.seat.iter().map(|s| s.speed).collect()
}

/// Writes the recording of a tool-chain study to `path`, laid out by
/// `layout`.
pub fn write_with_layout(
    path: &Path,
    r: &ToolchainReport,
    layout: Blueprint,
) -> Result<RecordingSummary> {
    save(path, "suspension_toolchain", Some(layout), |w| {
        for seat in &r.seat {
            for (system, values) in [(PASSIVE, &seat.passive), (CLOSED_LOOP, &seat.closed_loop)] {
                let entity = format!("{}/{}", e::seat(seat.speed), system.replace(' ', "_"));
                // Two colours apart, whatever the viewer would pick.
                let [red, green, blue] = if system == PASSIVE {
                    [90, 90, 90]
                } else {
                    [230, 120, 20]
                };
                let style = rerun::SeriesLines::new()
                    .with_colors([rerun::Color::from_rgb(red, green, blue)])
                    .with_names([system]);
                w.trace(&entity, &seat.time, values)?;
                w.rec.log_static(entity, &style)?;
            }
        }
        w.text(e::RIDE_TABLE, report::ride(r))?;
        w.text(e::VERDICT_TABLE, report::verdicts(r))
    })
}
