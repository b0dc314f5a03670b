//! `diagnostics`: the paper's fault-diagnosis pipeline on the command line,
//! a thin shell over the library: one file per command, each an `Args`
//! struct and the `run` that hands it to the library; the argument groups
//! several commands share are declared once in [`args`].

#![forbid(unsafe_code)]

mod args;
mod baseline;
mod diagnose;
mod field;
mod health;
mod learn;
mod model;
mod paper;
mod simulate;
mod sweep;
mod system;
mod toolchain;
mod train;

use std::process::ExitCode;

use anyhow::Result;
use clap::{Parser, Subcommand};

/// glibc's allocator returns the pages of a freed matrix to the kernel and
/// faults them in again for the next: a training's every evaluation paid
/// that, in system time that varied from run to run.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("diagnostics: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

#[derive(Parser)]
#[command(
    name = "diagnostics",
    version,
    about = "Suspension fault diagnosis through an FMI 2.0 Co-Simulation FMU"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    Simulate(simulate::Args),
    System(system::Args),
    Toolchain(toolchain::Args),
    Sweep(sweep::Args),
    Train(train::Args),
    Learn(learn::Args),
    Diagnose(diagnose::Args),
    Baseline(baseline::Args),
    Health(health::Args),
    Field(field::Args),
    Paper(paper::Args),
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Simulate(args) => simulate::run(args),
        Command::System(args) => system::run(args),
        Command::Toolchain(args) => toolchain::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Train(args) => train::run(args),
        Command::Learn(args) => learn::run(args),
        Command::Diagnose(args) => diagnose::run(args),
        Command::Baseline(args) => baseline::run(args),
        Command::Health(args) => health::run(args),
        Command::Field(args) => field::run(args),
        Command::Paper(args) => paper::run(args),
    }
}
