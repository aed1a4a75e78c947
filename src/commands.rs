//! The commands of the command line: each parses nothing (clap did, `cli`), runs one command
//! and turns its outcome into an exit code (2: bad input, 3: a run that blew up or a failed
//! measurement, 130: interrupted), with errors as one line on stderr.

use crate::cli::{Cli, Command, PlanWhat, SweepArgs};
use crate::{runner, scenario};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Runs the parsed command line.
pub fn dispatch(cli: Cli) -> ExitCode {
    if let Err(e) = set_threads(cli.threads) {
        crate::note!("error: {e}");
        return ExitCode::from(2);
    }
    match cli.command {
        Command::List => {
            let list = scenario::list_scenarios();
            let width = list.iter().map(|(n, _, _)| n.len()).max().unwrap_or(0);
            for (name, _, description) in list {
                crate::say!("{name:<width$}  {description}");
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
            cached,
        } => {
            let mut sets = sets;
            sets.extend(variant.map(|v| format!("variant={v}")));
            if cached {
                return run_cached(&name, out.unwrap_or_default(), &sets, quiet);
            }
            let resuming = resume.is_some();
            run_scenario(&name, resume.or(out), &sets, quiet, resuming)
        }
        Command::CompareVariants { name, out, sets } => compare_variants(&name, out, &sets),
        Command::Sweep {
            args,
            out,
            render_only,
        } => sweep(&args, &out, render_only),
        Command::Plan { what } => plan(what),
        Command::Bench {
            sizes,
            steps,
            warmup,
            rounds,
            out,
        } => exit(crate::bench::run(
            &sizes,
            steps,
            (warmup, rounds),
            cli.threads.unwrap_or(2),
            &out,
        )),
        Command::Report {
            paper,
            rerun,
            out,
            check,
            render_only,
            publish,
            studies,
        } => report(
            crate::report::ReportOptions {
                out,
                paper,
                rerun,
                render_only,
                publish,
                studies,
                interrupt: None,
            },
            check,
        ),
        Command::Stability { rerun, out } => stability(&out, rerun),
        Command::BenchDigest { scene, size, steps } => exit(
            crate::bench::digest(&scene, size, steps)
                .map(|d| crate::say!("{d}"))
                .map_err(|e| (2, e)),
        ),
        Command::BenchOne {
            scene,
            size,
            steps,
            threads,
            warmup,
        } => bench_one(&scene, size, steps, threads, warmup),
    }
}

/// `--threads N`: the global pool's worker count.
fn set_threads(threads: Option<usize>) -> Result<(), String> {
    let Some(n) = threads else { return Ok(()) };
    let built = rayon::ThreadPoolBuilder::new()
        .num_threads(n.max(1))
        .build_global();
    if n == 0 || built.is_err() {
        return Err(format!("--threads {n}: must be a positive number"));
    }
    Ok(())
}

/// The exit code of an outcome whose error carries its code (its message printed as one line).
fn exit(outcome: Result<(), (u8, String)>) -> ExitCode {
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err((code, e)) => {
            crate::note!("error: {e}");
            ExitCode::from(code)
        }
    }
}

/// `report`: every figure and table (`--check`: the runs it would make, one a line).
fn report(mut opts: crate::report::ReportOptions, check: bool) -> ExitCode {
    let specs = crate::report::all_specs(opts.paper, opts.studies);
    if let Err(e) = crate::report::check_specs(&specs) {
        crate::note!("error: {e}");
        return ExitCode::from(2);
    }
    if check {
        for s in &specs {
            crate::say!("{:<20} {:<40} {}", s.scenario, s.tag, s.command());
        }
        return ExitCode::SUCCESS;
    }
    opts.interrupt = Some(ctrl_c());
    match crate::report::report(&opts) {
        Ok(index) => {
            crate::say!("report written to {}", index.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            crate::note!("error: {e}");
            ExitCode::from(2)
        }
    }
}

/// `stability`: the stability matrix alone.
fn stability(out: &std::path::Path, rerun: bool) -> ExitCode {
    match crate::report::stability_only(out, rerun, Some(ctrl_c())) {
        Ok(table) => {
            crate::say!("{}", table.trim_end());
            ExitCode::SUCCESS
        }
        Err(e) => {
            crate::note!("error: {e}");
            ExitCode::from(2)
        }
    }
}

/// `bench-one`: one measurement of `bench`, as one CSV row.
fn bench_one(scene: &str, size: usize, steps: u64, threads: usize, warmup: u64) -> ExitCode {
    let Some(kind) = crate::bench::SceneType::by_name(scene) else {
        let known: Vec<&str> = crate::bench::SceneType::ALL
            .iter()
            .map(|k| k.id())
            .collect();
        crate::note!(
            "error: unknown bench scene `{scene}` (one of: {})",
            known.join(", ")
        );
        return ExitCode::from(2);
    };
    match crate::bench::measure(kind, size, steps, threads, warmup) {
        Ok(r) => {
            crate::say!("{}", crate::bench::csv_row(&r));
            ExitCode::SUCCESS
        }
        Err(e) => {
            crate::note!("error: {e}");
            ExitCode::from(3)
        }
    }
}

fn compare_variants(name: &str, out: Option<PathBuf>, sets: &[String]) -> ExitCode {
    let path = match scenario::find_scenario(name) {
        Ok(p) => p,
        Err(e) => {
            crate::note!("error: {e}");
            return ExitCode::from(2);
        }
    };
    match crate::compare::compare_variants(&path, out, sets) {
        Ok(dir) => {
            crate::say!(
                "{}",
                std::fs::read_to_string(dir.join("variants.csv"))
                    .unwrap_or_default()
                    .trim_end()
            );
            crate::say!("outputs in {}", dir.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            crate::note!("error: {e}");
            ExitCode::from(2)
        }
    }
}

/// Ctrl-C: finish the current step, write a checkpoint, stop; a second Ctrl-C quits now.
fn ctrl_c() -> Arc<AtomicBool> {
    let interrupt = Arc::new(AtomicBool::new(false));
    let flag = interrupt.clone();
    let _ = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        crate::note!("\ninterrupt: stopping at the end of this step (Ctrl-C again to quit now)");
    });
    interrupt
}

/// The sweep of the command line's arguments, checked; errors are input errors (exit 2).
fn sweep_of(args: &SweepArgs) -> Result<crate::sweep::Sweep, String> {
    let mut sets = args.sets.clone();
    if let Some(v) = &args.variant {
        sets.push(format!("variant={v}"));
    }
    let (mut grids, mut name) = (args.grids.clone(), args.name.clone());
    if let Some(n) = args.ensemble {
        if !grids.is_empty() || args.cases.is_some() {
            return Err("give one of --ensemble, --grid and --cases".into());
        }
        let (grid, jitter) = crate::sweep::ensemble_grid(n)?;
        grids.push(grid);
        if !sets.iter().any(|s| s.starts_with("numerics.jitter=")) {
            sets.push(jitter);
        }
        name.get_or_insert_with(|| crate::sweep::ensemble_name(&args.scenario));
    }
    let s = crate::sweep::Sweep::new(
        &args.scenario,
        &grids,
        args.cases.as_deref(),
        &sets,
        &args.metrics,
        name.as_deref(),
    )?;
    s.check()?;
    Ok(s)
}

fn sweep(args: &SweepArgs, out: &std::path::Path, render_only: bool) -> ExitCode {
    let s = match sweep_of(args) {
        Ok(s) => s,
        Err(e) => {
            crate::note!("error: {e}");
            return ExitCode::from(2);
        }
    };
    match crate::sweep::run(&s, out, render_only) {
        Ok(dir) => {
            crate::say!("sweep written to {}", dir.join("sweep.csv").display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            crate::note!("error: {e}");
            ExitCode::from(1)
        }
    }
}

fn plan(what: PlanWhat) -> ExitCode {
    let (specs, out) = match what {
        PlanWhat::Report {
            paper,
            studies,
            out,
        } => {
            let specs = crate::report::all_specs(paper, studies);
            if let Err(e) = crate::report::check_specs(&specs) {
                crate::note!("error: {e}");
                return ExitCode::from(2);
            }
            (specs, out)
        }
        PlanWhat::Sweep { args, out } => match sweep_of(&args) {
            Ok(s) => (s.specs(), out),
            Err(e) => {
                crate::note!("error: {e}");
                return ExitCode::from(2);
            }
        },
    };
    for spec in &specs {
        match crate::sweep::plan_line(&out.join("runs"), spec) {
            Ok(line) => crate::say!("{line}"),
            Err(e) => {
                crate::note!("error: {e}");
                return ExitCode::from(2);
            }
        }
    }
    ExitCode::SUCCESS
}

/// `scenario --cached`: runs (or resumes) the entry `out` of a shared run cache under its
/// claim, or does nothing if it is finished.
fn run_cached(name: &str, out: PathBuf, sets: &[String], quiet: bool) -> ExitCode {
    if let Err(e) = scenario::find_scenario(name).and_then(|p| scenario::load(&p, sets)) {
        crate::note!("error: {e}");
        return ExitCode::from(2);
    }
    match crate::report::claim::claim(&out) {
        Ok(None) => {
            crate::say!("finished run already in {}", out.display());
            ExitCode::SUCCESS
        }
        Ok(Some(_claim)) => {
            let resume = out.join(crate::io::checkpoint::FILE).exists();
            run_scenario(name, Some(out), sets, quiet, resume)
        }
        Err(e) => {
            crate::note!("error: {e}");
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
            crate::note!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let out = out.unwrap_or_else(|| runner::default_out(&loaded.scenario.name));
    let interrupt = ctrl_c();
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
                crate::say!("{k:<28} {:>14.6e} {:<6} {}", m.value, m.unit, m.description);
            }
            crate::say!("{}", runner::timing_line(&r.summary.timing));
            crate::say!("outputs in {}", out.display());
            if r.summary.status.starts_with("unstable") {
                // Completed, but the energy rose (runner::ENERGY_RISE_LIMIT): not a result.
                return ExitCode::from(4);
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            crate::note!("error: {e}");
            ExitCode::from(match e {
                runner::RunError::BlowUp { .. } => 3,
                runner::RunError::Interrupted { .. } => 130,
                _ => 2,
            })
        }
    }
}
