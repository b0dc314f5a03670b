//! The command line: one file per command, each an `Args` struct and the
//! `run` that hands it to the library; the argument groups several
//! commands share are declared once in [`args`].

mod args;
mod baseline;
mod diagnose;
mod field;
mod health;
mod learn;
mod paper;
mod simulate;
mod sweep;
mod system;
mod toolchain;
mod train;

use anyhow::Result;
use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    version,
    about = "Suspension fault diagnosis through an FMI 2.0 Co-Simulation FMU"
)]
pub struct Cli {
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

pub fn run(cli: Cli) -> Result<()> {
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
