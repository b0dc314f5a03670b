//! `simulate`: one run of an FMU, its channels to CSV.

use std::path::PathBuf;

use anyhow::Result;
use diagnostics::kernel::sim::cosim::{Fmu, RunSpec};

use crate::args::RunArgs;

/// Simulate one run of an FMU and write its channels to CSV.
#[derive(clap::Args)]
pub struct Args {
    /// The FMU to run.
    #[arg(long)]
    fmu: PathBuf,
    #[command(flatten)]
    run: RunArgs,
}

pub fn run(args: Args) -> Result<()> {
    let RunArgs {
        set,
        stop_time,
        step,
        mut channels,
        out,
    } = args.run;
    if channels.is_empty() {
        channels.push("acc_corner1".into());
    }
    let spec = RunSpec {
        start_values: set,
        inputs: Vec::new(),
        stop_time: stop_time.unwrap_or(40.0),
        step,
        channels,
    };
    Fmu::open(&args.fmu)?
        .simulate(&spec, "simulate")?
        .write_csv(&out)?;
    println!("wrote {}", out.display());
    Ok(())
}
