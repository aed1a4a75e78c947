//! Command line: parse, then run the command (`sphpms::commands`).

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    sphpms::commands::dispatch(sphpms::cli::Cli::parse())
}
