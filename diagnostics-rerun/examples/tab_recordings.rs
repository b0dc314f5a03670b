//! The paper run, the small field study and a short tool-chain study, each
//! written once per tab of its default layout, each file laid out with
//! that tab alone, for `cargo xtask screenshot`:
//!
//!     cargo run --release -p diagnostics-rerun --example tab_recordings -- FMU SYSTEMS_DIR FIELD_PLAN OUT_DIR
//!
//! writes `OUT_DIR/{paper,field,toolchain}-{1..}-{tab}.rrd` and each run's
//! report as `OUT_DIR/{paper,field,toolchain}.json`, from which the
//! pictures' record of what they show is made. The field study and the
//! tool chain run as the tests run them (the plan given; 10 m/s for 10 s),
//! so that the tests can tell a picture that no longer shows their report.

#![forbid(unsafe_code)]

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use diagnostics::field::plan::FieldPlan;
use diagnostics::kernel::sim::system::System;
use diagnostics::paper::model::TrainParams;
use diagnostics::paper::plan::Scenario;
use diagnostics::toolchain::study as toolchain;
use diagnostics::toolchain::study::{RideParams, Systems};
use diagnostics_rerun as recording;
use diagnostics_rerun::blueprint;

fn main() -> Result<()> {
    let mut args = std::env::args_os().skip(1).map(PathBuf::from);
    let mut next = || {
        args.next()
            .context("usage: tab_recordings FMU SYSTEMS_DIR FIELD_PLAN OUT_DIR")
    };
    let (fmu, systems, plan, out) = (next()?, next()?, next()?, next()?);
    std::fs::create_dir_all(&out)?;

    let scenario = Scenario::default();
    let paper = diagnostics::paper::study::run(&fmu, &scenario, &TrainParams::default())?;
    tabs(&out, "paper", &blueprint::PAPER_TABS, |path, i| {
        recording::paper::write_with_layout(path, &paper, blueprint::paper_tab(&scenario, i))
    })?;
    json(&out, "paper", &paper.report)?;

    let field = diagnostics::field::study::run(&fmu, &FieldPlan::read(&plan)?)?;
    let md = diagnostics::field::report::markdown(&field.report);
    tabs(&out, "field", &blueprint::FIELD_TABS, |path, i| {
        recording::field::write_with_layout(path, &field, &md, blueprint::field_tab(i))
    })?;
    json(&out, "field", &field.report)?;

    let (passive, closed_loop) = (
        System::open(&systems.join("passive.ssp"))?,
        System::open(&systems.join("closed-loop.ssp"))?,
    );
    let ride = RideParams {
        speeds: vec![10.0],
        stop_time: 10.0,
        ..RideParams::default()
    };
    let systems = Systems {
        passive: &passive,
        closed_loop: &closed_loop,
    };
    let study = toolchain::study(&systems, &paper.model, &scenario, &ride)?;
    let speeds = recording::toolchain::speeds(&study);
    tabs(&out, "toolchain", &blueprint::TOOLCHAIN_TABS, |path, i| {
        recording::toolchain::write_with_layout(path, &study, blueprint::toolchain_tab(&speeds, i))
    })?;
    json(&out, "toolchain", &study)
}

/// One recording per tab of `names`, written by `write` with that tab.
fn tabs<T>(
    out: &Path,
    kind: &str,
    names: &[&str],
    write: impl Fn(&Path, usize) -> Result<T>,
) -> Result<()> {
    for (i, tab) in names.iter().enumerate() {
        let name = tab.to_lowercase().replace(' ', "-");
        let path = out.join(format!("{kind}-{}-{name}.rrd", i + 1));
        write(&path, i)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn json(out: &Path, kind: &str, report: &impl serde::Serialize) -> Result<()> {
    let path = out.join(format!("{kind}.json"));
    std::fs::write(&path, serde_json::to_vec_pretty(report)?)?;
    println!("wrote {}", path.display());
    Ok(())
}
