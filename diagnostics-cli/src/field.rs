//! `field`: the field model trained and evaluated through the FMU, on one
//! machine or in shards merged afterwards.

use std::path::PathBuf;

use anyhow::Result;
use diagnostics::field::plan::FieldPlan;
use diagnostics::field::shard::{Shard, ShardIndex};
use diagnostics::field::study::FieldRunOutput;
use diagnostics::kernel::output::Folder;
use diagnostics_rerun as recording;

/// Diagnosis in the field: train the field model through the FMU on
/// random roads, speeds and noise, and evaluate it on runs it never saw.
/// Writes model.json, features.csv, drives.csv, report.md, recording.rrd
/// and report.json (last). With --shard, simulates one shard of the plan's
/// runs and writes only shard-I-of-N.json; --merge makes the study of all
/// N shards, the same files as one machine makes.
#[derive(clap::Args)]
pub struct Args {
    /// The car's FMU.
    #[arg(long, required_unless_present = "merge")]
    fmu: Option<PathBuf>,
    /// TOML plan; the full study when absent.
    #[arg(long)]
    plan: Option<PathBuf>,
    /// Simulate only shard I of N (counting from 1) of the plan's runs.
    #[arg(long, value_name = "I/N", value_parser = clap::value_parser!(ShardIndex))]
    shard: Option<ShardIndex>,
    /// Fit and evaluate on the shards in these folders (or files), all N
    /// of one plan; takes the plan and FMU GUID from them.
    #[arg(long, num_args = 1.., value_name = "DIR", conflicts_with_all = ["fmu", "plan", "shard"])]
    merge: Vec<PathBuf>,
    /// The output folder.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: Args) -> Result<()> {
    if !args.merge.is_empty() {
        // Every shard is read and checked before the folder is touched.
        let (plan, recorded) = diagnostics::field::shard::merge(&args.merge)?;
        return write(&args.out, || {
            let mut study = diagnostics::field::study::study(&plan, &recorded)?;
            study.report.cost.shards = Some(recorded.cost());
            Ok(study)
        });
    }
    let fmu = args.fmu.expect("clap requires --fmu without --merge");
    let plan = match &args.plan {
        Some(path) => FieldPlan::read(path)?,
        None => FieldPlan::default(),
    };
    match args.shard {
        Some(shard) => {
            let shard = Shard::simulate(&fmu, &plan, shard)?;
            let path = shard.save(&args.out)?;
            println!(
                "shard {}: {} of {} jobs in {:.1} s",
                shard.shard,
                shard.done.len(),
                shard.jobs,
                shard.seconds
            );
            println!("shard: {}", path.display());
            Ok(())
        }
        None => write(&args.out, || diagnostics::field::study::run(&fmu, &plan)),
    }
}

/// The study's files in `out`, report.json last, so that a folder whose
/// study failed does not look complete.
fn write(out: &std::path::Path, study: impl FnOnce() -> Result<FieldRunOutput>) -> Result<()> {
    let folder = Folder::begin(out)?;
    let field = study()?;
    field.model.save(&folder.join("model.json"))?;
    field.write_features(&folder.join("features.csv"))?;
    field.write_drives(&folder.join("drives.csv"))?;
    let md = diagnostics::field::report::markdown(&field.report);
    folder.finish(&md, &field.report, |path| {
        recording::field::write(path, &field, &md)
    })?;
    let cost = &field.report.cost;
    println!("field: {}{}", cost.summary(), cost.merged());
    println!("recording: {}", out.join("recording.rrd").display());
    println!("report: {}", out.join("report.md").display());
    Ok(())
}
