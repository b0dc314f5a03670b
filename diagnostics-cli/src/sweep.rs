//! `sweep`: a scenario's training runs, their features to a dataset CSV.

use std::path::PathBuf;

use anyhow::Result;
use diagnostics::kernel::sim::cosim::Fmu;
use diagnostics::paper::dataset::{Dataset, measure_runs};
use diagnostics::paper::labels::LabelTable;
use diagnostics::paper::model::{TrainParams, write_dataset};

use crate::args::ScenarioArg;

/// Simulate a scenario's training sweep and write the feature dataset.
#[derive(clap::Args)]
pub struct Args {
    /// The FMU to run.
    #[arg(long)]
    fmu: PathBuf,
    #[command(flatten)]
    scenario: ScenarioArg,
    /// The dataset CSV to write.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: Args) -> Result<()> {
    let s = args.scenario.read()?;
    let fmu = Fmu::open(&args.fmu)?;
    let runs = s.training_runs();
    let measured = measure_runs(&fmu, &s, &runs, "sweep")?;
    let data = Dataset::from_runs(&s, &runs, &measured)?;
    let table = LabelTable::default();
    write_dataset(&data, &args.out, &table, &TrainParams::default())?;
    println!(
        "wrote {} ({} windows of {} runs)",
        args.out.display(),
        data.rows.len(),
        runs.len()
    );
    Ok(())
}
