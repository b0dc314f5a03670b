//! `paper`: the whole paper pipeline through the FMU.

use std::path::PathBuf;

use anyhow::Result;
use diagnostics::kernel::output::{Folder, remove_if_present};
use diagnostics::paper::model::write_dataset;
use diagnostics_rerun as recording;

use crate::args::{KMeansArgs, ScenarioArg};

/// The whole paper: sweep, train, validate, Tables 3-5, and the driver's
/// exposure. Writes dataset.csv, model.json, learned-model.json and
/// learned-dataset.csv (after the feedback), report.md, recording.rrd and
/// report.json (last).
#[derive(clap::Args)]
pub struct Args {
    /// The car's FMU.
    #[arg(long)]
    fmu: PathBuf,
    #[command(flatten)]
    scenario: ScenarioArg,
    #[command(flatten)]
    kmeans: KMeansArgs,
    /// The output folder.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: Args) -> Result<()> {
    let s = args.scenario.read()?;
    let params = args.kmeans.train_params();
    let paper = diagnostics::paper::study::run(&args.fmu, &s, &params)?;
    let folder = Folder::begin(&args.out)?;
    let table = &paper.model.labels;
    write_dataset(&paper.dataset, &folder.join("dataset.csv"), table, &params)?;
    paper.model.save(&folder.join("model.json"))?;
    let learned = (
        folder.join("learned-model.json"),
        folder.join("learned-dataset.csv"),
    );
    match &paper.learned {
        Some((model, dataset)) => {
            model.save(&learned.0)?;
            write_dataset(dataset, &learned.1, table, &params)?;
        }
        None => {
            remove_if_present(&learned.0)?;
            remove_if_present(&learned.1)?;
        }
    }
    let md = diagnostics::paper::report::markdown(&paper.report);
    folder.finish(&md, &paper.report, |path| {
        recording::paper::write(path, &paper)
    })?;
    println!("recording: {}", args.out.join("recording.rrd").display());
    println!("report: {}", args.out.join("report.md").display());
    Ok(())
}
