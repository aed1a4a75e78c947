//! Command line: parse, call the runner, print errors as one line.

use clap::Parser;
use sphpms::cli::{Cli, Command, PlanWhat, SweepArgs};
use sphpms::{runner, scenario};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        if n == 0
            || rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build_global()
                .is_err()
        {
            sphpms::note!("error: --threads {n}: must be a positive number");
            return ExitCode::from(2);
        }
    }
    match cli.command {
        Command::List => {
            for (name, _, description) in scenario::list_scenarios() {
                sphpms::say!("{name:<22} {description}");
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
            if let Some(v) = variant {
                sets.push(format!("variant={v}"));
            }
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
        } => bench(
            &sizes,
            steps,
            warmup,
            rounds,
            cli.threads.unwrap_or(2),
            &out,
        ),
        Command::Report {
            paper,
            rerun,
            out,
            check,
            render_only,
            publish,
            studies,
        } => {
            let specs = sphpms::report::all_specs(paper, studies);
            if let Err(e) = sphpms::report::check_specs(&specs) {
                sphpms::note!("error: {e}");
                return ExitCode::from(2);
            }
            if check {
                for s in &specs {
                    sphpms::say!("{:<20} {:<40} {}", s.scenario, s.tag, s.command());
                }
                return ExitCode::SUCCESS;
            }
            let opts = sphpms::report::ReportOptions {
                out,
                paper,
                rerun,
                render_only,
                publish,
                studies,
                interrupt: Some(ctrl_c()),
            };
            match sphpms::report::report(&opts) {
                Ok(index) => {
                    sphpms::say!("report written to {}", index.display());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    sphpms::note!("error: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Command::Stability { rerun, out } => {
            match sphpms::report::stability_only(&out, rerun, Some(ctrl_c())) {
                Ok(table) => {
                    sphpms::say!("{}", table.trim_end());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    sphpms::note!("error: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Command::BenchDigest { scene, size, steps } => {
            match sphpms::bench::digest(&scene, size, steps) {
                Ok(d) => {
                    sphpms::say!("{d}");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    sphpms::note!("error: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Command::BenchOne {
            scene,
            size,
            steps,
            threads,
            warmup,
        } => {
            let Some(kind) = sphpms::bench::SceneType::by_name(&scene) else {
                let known: Vec<&str> = sphpms::bench::SceneType::ALL
                    .iter()
                    .map(|k| k.id())
                    .collect();
                sphpms::note!(
                    "error: unknown bench scene `{scene}` (one of: {})",
                    known.join(", ")
                );
                return ExitCode::from(2);
            };
            match sphpms::bench::measure(kind, size, steps, threads, warmup) {
                Ok(r) => {
                    sphpms::say!("{}", sphpms::bench::csv_row(&r));
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    sphpms::note!("error: {e}");
                    ExitCode::from(3)
                }
            }
        }
    }
}

fn bench(
    sizes: &[usize],
    steps: u64,
    warmup: u64,
    rounds: usize,
    threads: usize,
    out: &std::path::Path,
) -> ExitCode {
    use sphpms::bench::{best_of, parse_row, SceneType};
    if rounds == 0 {
        sphpms::note!("error: option `--rounds`: 0 (at least one round is needed)");
        return ExitCode::from(2);
    }
    if let Err(e) = sphpms::io::ensure_writable(out, 0) {
        sphpms::note!("error: {e}");
        return ExitCode::from(2);
    }
    let exe = match std::env::current_exe() {
        Ok(e) => e,
        Err(e) => {
            sphpms::note!("error: cannot find this program to run the measurements: {e}");
            return ExitCode::from(2);
        }
    };
    // The measurements: scene, size, timed steps, threads.
    let mut plan = Vec::new();
    for kind in SceneType::ALL {
        for &n in sizes {
            // The same timed steps at every size (at least 10, so that a water scene's include
            // a build of its Verlet lists, about every 7 steps in the bench's flows): with
            // fewer at 1M, its rows had 0.10 builds per step against 0.15, and looked cheaper.
            let k = steps.max(10);
            // Runs per round: small scenes time well under a second, where one busy moment of
            // a shared machine weighs most, and a 2-thread run is slowed by a busy moment on
            // either vCPU: the scenes up to the speed targets' size run more often (4 runs up
            // to 50k particles, 2 up to 300k; they cost little next to the 1M rows).
            let repeats = match n {
                0..=50_000 => 4,
                50_001..=300_000 => 2,
                _ => 1,
            };
            plan.push((kind, n, k, threads, repeats));
            // 1-thread rows at the middle size (the speed-up) and at the smallest (small scenes).
            if threads > 1 && (n == sizes[sizes.len() / 2] || n == sizes[0]) {
                plan.push((kind, n, k, 1, repeats));
            }
        }
    }
    // Rounds over the whole plan rather than repeats in a row, so that a busy minute of the
    // machine slows one round of many measurements, not every round of one.
    let mut runs = vec![Vec::new(); plan.len()];
    for round in 1..=rounds {
        for (m, &(kind, n, k, t, repeats)) in plan.iter().enumerate() {
            sphpms::note!(
                "round {round}/{rounds}: {} at about {n} particles, {t} thread(s), {k} steps after {warmup}{} ...",
                kind.name(),
                if repeats > 1 {
                    format!(", {repeats} runs")
                } else {
                    String::new()
                }
            );
            for _ in 0..repeats {
                // A fresh process per measurement: its peak resident set is the scene's.
                let run = std::process::Command::new(&exe)
                    .args([
                        "bench-one",
                        kind.id(),
                        &n.to_string(),
                        &k.to_string(),
                        &t.to_string(),
                        &warmup.to_string(),
                    ])
                    .output();
                let row = run.ok().filter(|o| o.status.success()).and_then(|o| {
                    parse_row(
                        String::from_utf8_lossy(&o.stdout)
                            .lines()
                            .last()
                            .unwrap_or(""),
                    )
                });
                match row {
                    Some(r) => runs[m].push(r),
                    None => {
                        sphpms::note!(
                            "error: {} at {n} particles: the measurement failed",
                            kind.name()
                        );
                        return ExitCode::from(3);
                    }
                }
            }
        }
    }
    let rows: Vec<_> = runs.iter().map(|r| best_of(r)).collect();
    sphpms::say!("{}", sphpms::bench::table(&rows).trim_end());
    let checks = sphpms::bench::checks(&rows, threads);
    sphpms::say!("\n{}", checks.trim_end());
    let md = out.join("bench.md");
    let page = sphpms::bench::table(&rows) + "\n" + &checks;
    if let Err(e) = sphpms::io::atomic_write(&md, page.as_bytes()) {
        sphpms::note!("error: {}: {e}", md.display());
        return ExitCode::from(2);
    }
    let csv = out.join("bench.csv");
    let text: Vec<String> = std::iter::once(sphpms::bench::CSV_HEADER.to_string())
        .chain(rows.iter().map(sphpms::bench::csv_row))
        .collect();
    if let Err(e) = sphpms::io::atomic_write(&csv, (text.join("\n") + "\n").as_bytes()) {
        sphpms::note!("error: {}: {e}", csv.display());
        return ExitCode::from(2);
    }
    sphpms::say!("written to {} and {}", csv.display(), md.display());
    ExitCode::SUCCESS
}

fn compare_variants(name: &str, out: Option<PathBuf>, sets: &[String]) -> ExitCode {
    let path = match scenario::find_scenario(name) {
        Ok(p) => p,
        Err(e) => {
            sphpms::note!("error: {e}");
            return ExitCode::from(2);
        }
    };
    match sphpms::compare::compare_variants(&path, out, sets) {
        Ok(dir) => {
            sphpms::say!(
                "{}",
                std::fs::read_to_string(dir.join("variants.csv"))
                    .unwrap_or_default()
                    .trim_end()
            );
            sphpms::say!("outputs in {}", dir.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            sphpms::note!("error: {e}");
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
        sphpms::note!("\ninterrupt: stopping at the end of this step (Ctrl-C again to quit now)");
    });
    interrupt
}

/// The sweep of the command line's arguments, checked; errors are input errors (exit 2).
fn sweep_of(args: &SweepArgs) -> Result<sphpms::sweep::Sweep, String> {
    let mut sets = args.sets.clone();
    if let Some(v) = &args.variant {
        sets.push(format!("variant={v}"));
    }
    let s = sphpms::sweep::Sweep::new(
        &args.scenario,
        &args.grids,
        args.cases.as_deref(),
        &sets,
        &args.metrics,
        args.name.as_deref(),
    )?;
    s.check()?;
    Ok(s)
}

fn sweep(args: &SweepArgs, out: &std::path::Path, render_only: bool) -> ExitCode {
    let s = match sweep_of(args) {
        Ok(s) => s,
        Err(e) => {
            sphpms::note!("error: {e}");
            return ExitCode::from(2);
        }
    };
    match sphpms::sweep::run(&s, out, render_only) {
        Ok(dir) => {
            sphpms::say!("sweep written to {}", dir.join("sweep.csv").display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            sphpms::note!("error: {e}");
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
            let specs = sphpms::report::all_specs(paper, studies);
            if let Err(e) = sphpms::report::check_specs(&specs) {
                sphpms::note!("error: {e}");
                return ExitCode::from(2);
            }
            (specs, out)
        }
        PlanWhat::Sweep { args, out } => match sweep_of(&args) {
            Ok(s) => (s.specs(), out),
            Err(e) => {
                sphpms::note!("error: {e}");
                return ExitCode::from(2);
            }
        },
    };
    for spec in &specs {
        match sphpms::sweep::plan_line(&out.join("runs"), spec) {
            Ok(line) => sphpms::say!("{line}"),
            Err(e) => {
                sphpms::note!("error: {e}");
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
        sphpms::note!("error: {e}");
        return ExitCode::from(2);
    }
    match sphpms::report::claim::claim(&out) {
        Ok(None) => {
            sphpms::say!("finished run already in {}", out.display());
            ExitCode::SUCCESS
        }
        Ok(Some(_claim)) => {
            let resume = out.join(sphpms::io::checkpoint::FILE).exists();
            run_scenario(name, Some(out), sets, quiet, resume)
        }
        Err(e) => {
            sphpms::note!("error: {e}");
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
            sphpms::note!("error: {e}");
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
                sphpms::say!("{k:<28} {:>14.6e} {:<6} {}", m.value, m.unit, m.description);
            }
            sphpms::say!("{}", runner::timing_line(&r.summary.timing));
            sphpms::say!("outputs in {}", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            sphpms::note!("error: {e}");
            ExitCode::from(match e {
                runner::RunError::BlowUp { .. } => 3,
                runner::RunError::Interrupted { .. } => 130,
                _ => 2,
            })
        }
    }
}
