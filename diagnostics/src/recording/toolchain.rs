//! A recording of the tool-chain study (`toolchain`): the seat acceleration
//! with and without the controller at each speed, and the report's tables.

use std::path::Path;

use anyhow::Result;

use super::entities as e;
use super::{RecordingSummary, save};
use crate::report::toolchain as report;
use crate::toolchain::{CLOSED_LOOP, PASSIVE, ToolchainReport};

pub fn write(path: &Path, r: &ToolchainReport) -> Result<RecordingSummary> {
    save(path, "suspension_toolchain", None, |w| {
        for seat in &r.seat {
            for (system, values) in [(PASSIVE, &seat.passive), (CLOSED_LOOP, &seat.closed_loop)] {
                let entity = format!("{}/{}ms/{}", e::SEAT, seat.speed, system.replace(' ', "_"));
                w.trace(&entity, &seat.time, values)?;
            }
        }
        w.text(e::RIDE_TABLE, report::ride(r))?;
        w.text(e::VERDICT_TABLE, report::verdicts(r))
    })
}
