//! `toolchain`: the car in a tool chain with a road and a controller.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use diagnostics::kernel::output::Folder;
use diagnostics::kernel::sim::system::System;
use diagnostics::paper::model::PaperModel;
use diagnostics::paper::plan::Scenario;
use diagnostics::toolchain::study as toolchain;
use diagnostics::toolchain::study::{RideParams, Systems};
use diagnostics_rerun as recording;

/// The car in a tool chain: the ride on a random road with and without
/// a controller in the loop, and the paper model's verdicts on Table 4's
/// faults there. Writes report.md, recording.rrd and report.json (last).
#[derive(clap::Args)]
pub struct Args {
    /// SSP archive of the passive car on its road.
    #[arg(long)]
    passive: PathBuf,
    /// SSP archive of the same with the controller in the loop.
    #[arg(long)]
    closed_loop: PathBuf,
    /// A paper model (`paper`'s model.json).
    #[arg(long)]
    model: PathBuf,
    /// Speeds of the ride study, m/s (repeatable).
    #[arg(long = "speed", default_values_t = RideParams::default().speeds, allow_negative_numbers = true)]
    speeds: Vec<f64>,
    /// Length of each ride, s.
    #[arg(long, default_value_t = RideParams::default().stop_time, allow_negative_numbers = true)]
    stop_time: f64,
    /// The output folder.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: Args) -> Result<()> {
    let model = PaperModel::load(&args.model)?;
    let scenario = match &model.provenance.scenario {
        Some(value) => {
            serde_json::from_value(value.clone()).context("the model's scenario cannot be read")?
        }
        None => Scenario::default(),
    };
    if let Some(v) = args.speeds.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        bail!("--speed {v} must be a positive number of m/s");
    }
    let ride = RideParams {
        speeds: args.speeds,
        stop_time: args.stop_time,
        ..RideParams::default()
    };
    let (passive, closed_loop) = (
        System::open(&args.passive)?,
        System::open(&args.closed_loop)?,
    );
    let systems = Systems {
        passive: &passive,
        closed_loop: &closed_loop,
    };
    let study = toolchain::study(&systems, &model, &scenario, &ride)?;
    // report.md, recording.rrd, then report.json.
    let folder = Folder::begin(&args.out)?;
    let md = diagnostics::toolchain::report::markdown(&study);
    folder.finish(&md, &study, |path| {
        recording::toolchain::write(path, &study)
    })?;
    println!("report: {}", args.out.join("report.md").display());
    Ok(())
}
