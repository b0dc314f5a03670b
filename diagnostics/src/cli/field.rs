//! `field`: the field model trained and evaluated through the FMU.

use std::path::PathBuf;

use anyhow::Result;
use diagnostics::field::FieldPlan;
use diagnostics::output::Folder;
use diagnostics::recording;
use diagnostics::report;

/// Diagnosis in the field: train the field model through the FMU on
/// random roads, speeds and noise, and evaluate it on runs it never saw.
/// Writes model.json, features.csv, drives.csv, report.md, recording.rrd
/// and report.json (last).
#[derive(clap::Args)]
pub struct Args {
    /// The car's FMU.
    #[arg(long)]
    fmu: PathBuf,
    /// TOML plan; the full study when absent.
    #[arg(long)]
    plan: Option<PathBuf>,
    /// The output folder.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: Args) -> Result<()> {
    let plan = match &args.plan {
        Some(path) => FieldPlan::read(path)?,
        None => FieldPlan::default(),
    };
    // A folder whose run failed does not look complete.
    let folder = Folder::begin(&args.out)?;
    let field = diagnostics::field::run(&args.fmu, &plan)?;
    field.model.save(&folder.join("model.json"))?;
    field.write_features(&folder.join("features.csv"))?;
    field.write_drives(&folder.join("drives.csv"))?;
    let md = report::field::markdown(&field.report);
    folder.finish(&md, &field.report, |path| {
        recording::field::write(path, &field, &md)
    })?;
    println!("field: {}", field.report.cost.summary());
    println!("recording: {}", args.out.join("recording.rrd").display());
    println!("report: {}", args.out.join("report.md").display());
    Ok(())
}
