//! A recording of one exposure (`health --rrd`): the signal, its weighted
//! form and running r.m.s. on `sim_time`, and the figures.

use std::path::Path;

use anyhow::Result;

use crate::{entities as e, save};
use diagnostics::exposure::iso2631::{Exposure, HealthParams, Traces};
use diagnostics::kernel::output::RecordingSummary;

/// `channel` sampled at `time`, judged from sample `start` on.
pub fn write(
    path: &Path,
    time: &[f64],
    channel: (&str, &[f64]),
    start: usize,
    params: &HealthParams,
    (exposure, traces): (&Exposure, &Traces),
) -> Result<RecordingSummary> {
    let (name, signal) = channel;
    save(path, "suspension_health", None, |w| {
        let weighting = params.weighting.name();
        w.trace(&format!("{}/{name}", e::HEALTH), time, signal)?;
        w.trace(
            &format!("{}/{name}_{weighting}", e::HEALTH),
            time,
            &traces.weighted,
        )?;
        let skipped = time.len() - start - traces.running.len();
        w.trace(
            &format!("{}/running_rms_{weighting}", e::HEALTH),
            &time[start + skipped..],
            &traces.running,
        )?;
        w.text(
            e::HEALTH_FIGURES,
            format!(
                "# ISO 2631-1 from t = {} s\n\n```\n{}```\n",
                time[start],
                exposure.text()
            ),
        )
    })
}
