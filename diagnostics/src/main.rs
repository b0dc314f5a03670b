//! `diagnostics`: the paper's fault-diagnosis pipeline on the command line,
//! a thin shell over the library (see `cli/`).

#![forbid(unsafe_code)]

mod cli;

use std::process::ExitCode;

use clap::Parser;

/// glibc's allocator returns the pages of a freed matrix to the kernel and
/// faults them in again for the next: a training's every evaluation paid
/// that, in system time that varied from run to run.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    match cli::run(cli::Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("diagnostics: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
