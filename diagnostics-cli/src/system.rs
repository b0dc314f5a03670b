//! `system`: a system of FMUs from an SSP archive, its signals to CSV.

use std::path::PathBuf;

use anyhow::{Context, Result};
use diagnostics::kernel::sim::system::{System, SystemRun};

use crate::args::RunArgs;

/// Run a system of FMUs from an SSP 1.0 archive (a `SystemStructure.ssd`
/// with its FMUs) and write its signals to CSV.
#[derive(clap::Args)]
pub struct Args {
    /// The SSP archive.
    #[arg(long)]
    ssp: PathBuf,
    /// Communication steps per sampling step (1: the FMUs exchange their
    /// signals at every sample).
    #[arg(long, default_value_t = 1)]
    exchanges: usize,
    #[command(flatten)]
    run: RunArgs,
}

pub fn run(args: Args) -> Result<()> {
    let system = System::open(&args.ssp)?;
    let RunArgs {
        set,
        stop_time,
        step,
        channels,
        out,
    } = args.run;
    let stop_time = stop_time.or(system.stop_time).with_context(|| {
        format!(
            "{} gives no stop time: pass --stop-time",
            args.ssp.display()
        )
    })?;
    let run = SystemRun {
        overrides: set,
        stop_time,
        step,
        exchanges: args.exchanges,
        channels,
    };
    system.simulate(&run)?.write_csv(&out)?;
    println!("wrote {}", out.display());
    Ok(())
}
