//! Command line: parse, call the runner, print errors as one line.

use clap::{Parser, Subcommand};
use sphpms::{runner, scenario};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

#[derive(Parser)]
#[command(
    name = "sphpms",
    version,
    about = "SPH + PMS validation harness (water, soil, rigid bodies)"
)]
struct Cli {
    /// Worker threads (default: all cores; results are identical for any count).
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the canonical scenarios.
    List,
    /// Run one scenario: a name from `list` or a path to a .toml file.
    Scenario {
        name: String,
        /// Output folder (default reports/<scenario>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a parameter of the file: dotted.key=value (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// PMS variant for every body of the scene (see `compare-variants`).
        #[arg(long)]
        variant: Option<String>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Continue the interrupted run whose checkpoint is in this folder (the outputs go
        /// there too); give the same scenario and --set values as the first run.
        #[arg(long, value_name = "DIR", conflicts_with = "out")]
        resume: Option<PathBuf>,
    },
    /// Run one scenario under every PMS variant: variants.csv and a dy(t) figure.
    CompareVariants {
        name: String,
        /// Output folder (default reports/<scenario>/variants/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a parameter of the file: dotted.key=value (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        if n == 0
            || rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build_global()
                .is_err()
        {
            eprintln!("error: --threads {n}: must be a positive number");
            return ExitCode::from(2);
        }
    }
    match cli.command {
        Command::List => {
            for (name, _, description) in scenario::list_scenarios() {
                println!("{name:<22} {description}");
            }
            ExitCode::SUCCESS
        }
        Command::Scenario {
            name,
            out,
            sets,
            variant,
            quiet,
            resume,
        } => {
            let mut sets = sets;
            if let Some(v) = variant {
                sets.push(format!("variant={v}"));
            }
            let resuming = resume.is_some();
            run_scenario(&name, resume.or(out), &sets, quiet, resuming)
        }
        Command::CompareVariants { name, out, sets } => compare_variants(&name, out, &sets),
    }
}

fn compare_variants(name: &str, out: Option<PathBuf>, sets: &[String]) -> ExitCode {
    let path = match scenario::find_scenario(name) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    match sphpms::compare::compare_variants(&path, out, sets) {
        Ok(dir) => {
            println!(
                "{}",
                std::fs::read_to_string(dir.join("variants.csv"))
                    .unwrap_or_default()
                    .trim_end()
            );
            println!("outputs in {}", dir.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn run_scenario(
    name: &str,
    out: Option<PathBuf>,
    sets: &[String],
    quiet: bool,
    resume: bool,
) -> ExitCode {
    let loaded = match scenario::find_scenario(name).and_then(|p| scenario::load(&p, sets)) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let out = out.unwrap_or_else(|| runner::default_out(&loaded.scenario.name));
    // Ctrl-C: finish the current step, write a checkpoint, stop; a second Ctrl-C quits now.
    let interrupt = Arc::new(AtomicBool::new(false));
    let flag = interrupt.clone();
    let _ = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        eprintln!("\ninterrupt: stopping at the end of this step (Ctrl-C again to quit now)");
    });
    let opts = runner::RunOptions {
        out: Some(out.clone()),
        progress: !quiet,
        resume,
        stop_after_steps: None,
        interrupt: Some(interrupt),
    };
    match runner::run(&loaded, &opts) {
        Ok(r) => {
            for (k, m) in &r.summary.metrics {
                println!("{k:<28} {:>14.6e} {:<6} {}", m.value, m.unit, m.description);
            }
            println!("{}", runner::timing_line(&r.summary.timing));
            println!("outputs in {}", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(match e {
                runner::RunError::BlowUp { .. } => 3,
                runner::RunError::Interrupted { .. } => 130,
                _ => 2,
            })
        }
    }
}
