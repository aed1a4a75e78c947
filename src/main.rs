//! Command line: parse, then run the command (`sphpms::commands`).

use std::process::ExitCode;

fn main() -> ExitCode {
    sphpms::commands::dispatch(sphpms::cli::parse())
}
