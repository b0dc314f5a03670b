//! The paper run written once per tab of the default layout, each file laid
//! out with that tab alone, for `cargo xtask screenshot`:
//!
//!     cargo run --release -p diagnostics --example tab_recordings -- FMU OUT_DIR
//!
//! writes `OUT_DIR/{1..5}-{tab}.rrd`.

#![forbid(unsafe_code)]

use std::path::PathBuf;

use anyhow::{Context, Result};
use diagnostics::model::paper::TrainParams;
use diagnostics::recording::{blueprint, paper};
use diagnostics::scenario::Scenario;

fn main() -> Result<()> {
    let mut args = std::env::args_os().skip(1).map(PathBuf::from);
    let (fmu, out) = args
        .next()
        .zip(args.next())
        .context("usage: tab_recordings FMU OUT_DIR")?;
    let scenario = Scenario::default();
    let run = diagnostics::paper::run(&fmu, &scenario, &TrainParams::default())?;
    std::fs::create_dir_all(&out)?;
    for (i, tab) in blueprint::PAPER_TABS.iter().enumerate() {
        let name = tab.to_lowercase().replace(' ', "-");
        let path = out.join(format!("{}-{name}.rrd", i + 1));
        paper::write_with_layout(&path, &run, blueprint::paper_tab(&scenario, i))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
