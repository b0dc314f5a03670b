//! `diagnostics`: the paper's fault-diagnosis pipeline on the command line,
//! a thin shell over the library (see `cli/`).

#![forbid(unsafe_code)]

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    match cli::run(cli::Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("diagnostics: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
