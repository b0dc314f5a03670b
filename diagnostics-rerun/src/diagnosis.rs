//! A recording of one diagnosis (`diagnose --rrd`): the analysed signal, its
//! windows among the model's clusters, and the verdict.

use std::path::Path;

use anyhow::Result;

use crate::clusters::Diagnosed;
use crate::{entities as e, save};
use diagnostics::kernel::output::RecordingSummary;
use diagnostics::paper::model::{PaperModel, Verdict, Windows};

pub fn write(
    path: &Path,
    model: &PaperModel,
    signal: &[f64],
    verdict: &Verdict,
) -> Result<RecordingSummary> {
    save(path, "suspension_diagnosis", None, |w| {
        let m = &model.measurement;
        let start = m.fault_time + m.settle_samples as f64 * m.step();
        let time: Vec<f64> = (0..signal.len())
            .map(|i| start + i as f64 * m.step())
            .collect();
        w.trace(&format!("{}/{}", e::DIAGNOSIS, m.channel), &time, signal)?;
        let run = Diagnosed {
            title: "this run".into(),
            verdict,
        };
        w.clusters(model, &Windows::default(), &[run])?;
        w.text(
            e::VERDICT,
            format!("# Verdict\n\n```\n{}```\n", verdict.text()),
        )
    })
}
