//! The scenario runner: builds the scene, runs the time loop with its observers, and writes
//! the outputs (`timeseries.csv` row by row, VTU snapshots, figures, `summary.json` last);
//! checkpoints on a schedule, on Ctrl-C, and resumes from them.

use crate::io::checkpoint::{self, Checkpoint};
use crate::io::summary::{Metric, Summary, Timing};
use crate::io::timeseries::TimeSeries;
use crate::io::{atomic_write, ensure_writable, units, vtu};
use crate::observe::{self, energy};
use crate::particles::Kind;
use crate::scenario::{Loaded, Scene};
use crate::solver::{BlowUp, Solver};
use crate::version;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// A completed run whose mechanical energy rose above its start by more than this fraction of
/// the energy scale (moving mass × |g| × height) ends `unstable`: a closed scene only
/// dissipates, so the rise is numerical (the stability matrix's criterion).
pub const ENERGY_RISE_LIMIT: f64 = 0.01;

/// How a run is driven.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Output folder; `None` runs without writing anything (tests).
    pub out: Option<PathBuf>,
    /// Show a progress bar on stderr.
    pub progress: bool,
    /// Continue from the checkpoint in `out` instead of starting at t = 0.
    pub resume: bool,
    /// Stop as Ctrl-C does (checkpoint, then [`RunError::Interrupted`]) once this many steps
    /// are done: lets a test interrupt a run at a step it picks.
    pub stop_after_steps: Option<u64>,
    /// Raised by Ctrl-C: the run stops at the end of the current step.
    pub interrupt: Option<Arc<AtomicBool>>,
}

/// What a finished run gives back.
pub struct RunResult {
    pub summary: Summary,
    pub series: TimeSeries,
}

/// Errors that end a run: bad input before it starts, I/O, a blow-up (outputs kept), or an
/// interruption (checkpoint written).
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("{0}")]
    Input(String),
    #[error("{0}")]
    Io(String),
    #[error("{file}: {message}; outputs so far are kept in {out}")]
    BlowUp {
        file: String,
        message: String,
        out: String,
    },
    #[error("interrupted at t = {time:.6} s (step {steps}); checkpoint written to {out}; continue with --resume {out}")]
    Interrupted { time: f64, steps: u64, out: String },
}

/// Where the run loop is: what a checkpoint stores besides the solver.
struct Schedule {
    next_output: f64,
    next_snapshot: f64,
    snapshots: Vec<(f64, String)>,
    /// Wall time spent before this process took over (a resumed run), s.
    wall_before: f64,
}

/// Writes a snapshot of the particles now (if the run writes outputs) and records it.
fn snapshot(out: Option<&Path>, solver: &Solver, plan: &mut Schedule) -> std::io::Result<()> {
    match out {
        Some(dir) => vtu::write_snapshot(
            dir,
            &solver.scene.particles,
            solver.clock.time,
            &mut plan.snapshots,
        ),
        None => Ok(()),
    }
}

/// Bytes a run is expected to write: its snapshots (about 200 B per particle as VTU text) and
/// two checkpoints' worth (one being written while the other exists).
fn bytes_needed(particles: usize, n: &crate::scenario::schema::Numerics) -> u64 {
    let snapshots = if n.snapshot_interval > 0.0 {
        (n.end_time / n.snapshot_interval).ceil() + 2.0
    } else {
        2.0
    };
    let per = std::mem::size_of::<crate::math::Mat3>() * 2 + 160;
    (particles as f64 * (200.0 * snapshots + 2.0 * per as f64)) as u64
}

/// Runs a loaded scenario to its end time (or, with `opts.resume`, from its checkpoint).
///
/// The run's loop runs on a worker of the thread pool, not on the calling thread: a parallel
/// loop started from outside the pool hands its work to a worker and sleeps until it is done,
/// two context switches per loop (about 15 loops a step), which cost a 3k-particle scene a
/// fifth of its time on 1 thread. Results do not change (each loop writes its own slots).
pub fn run(loaded: &Loaded, opts: &RunOptions) -> Result<RunResult, RunError> {
    rayon::scope(|_| run_on_worker(loaded, opts))
}

/// A run in progress: what the loop and the end of the run share.
struct Run<'a> {
    loaded: &'a Loaded,
    file: String,
    out: Option<&'a Path>,
    params_hash: String,
    solver: Solver,
    observers: Vec<Box<dyn observe::Observer>>,
    series: TimeSeries,
    plan: Schedule,
}

impl Run<'_> {
    fn io(&self) -> impl Fn(std::io::Error) -> RunError + '_ {
        move |e| {
            RunError::Io(format!(
                "{}: {e}",
                self.out
                    .map(|d| d.display().to_string())
                    .unwrap_or_default()
            ))
        }
    }
}

fn run_on_worker(loaded: &Loaded, opts: &RunOptions) -> Result<RunResult, RunError> {
    let mut run = start(loaded, opts)?;
    let wall_start = Instant::now();
    let outcome = time_loop(&mut run, opts, wall_start)?;
    finish(run, outcome, wall_start)
}

/// The solver and observers of a run, its time series and output schedule: fresh (the first
/// row and snapshot written), or from the checkpoint of a resumed run.
fn start<'a>(loaded: &'a Loaded, opts: &'a RunOptions) -> Result<Run<'a>, RunError> {
    let file = loaded.path.display().to_string();
    let sc = &loaded.scenario;
    let scene = Scene::build(sc).map_err(|m| RunError::Input(format!("{file}: {m}")))?;
    let observers = observe::build(sc, &scene);
    let mut solver = Solver::from_scene(scene, &sc.numerics)
        .map_err(|m| RunError::Input(format!("{file}: {m}")))?;
    let out = opts.out.as_deref();
    let params_hash = version::parameters_hash(&loaded.resolved);
    let checkpoint = match (out, opts.resume) {
        (Some(dir), true) => {
            Some(Checkpoint::read(dir, &sc.name, &params_hash).map_err(RunError::Input)?)
        }
        (None, true) => return Err(RunError::Input("--resume needs an output folder".into())),
        _ => None,
    };
    if let Some(dir) = out {
        ensure_writable(
            dir,
            bytes_needed(solver.scene.particles.len(), &sc.numerics),
        )
        .map_err(RunError::Io)?;
    }
    let columns = columns(&observers, solver.scene.dimension);
    let csv_path = out.map(|d| d.join("timeseries.csv"));
    let n = &sc.numerics;
    let io = |e: std::io::Error| {
        RunError::Io(format!(
            "{}: {e}",
            out.map(|d| d.display().to_string()).unwrap_or_default()
        ))
    };
    let (series, plan) = match checkpoint {
        Some(ck) => {
            solver
                .restore(&ck.solver, ck.particles, &ck.bodies)
                .map_err(|m| RunError::Input(format!("{}: {m}", file)))?;
            let series = TimeSeries::create(csv_path.as_deref(), columns, ck.rows).map_err(io)?;
            let plan = Schedule {
                next_output: ck.next_output,
                next_snapshot: ck.next_snapshot,
                snapshots: ck.snapshots,
                wall_before: ck.wall_s,
            };
            (series, plan)
        }
        None => {
            let mut series =
                TimeSeries::create(csv_path.as_deref(), columns, Vec::new()).map_err(io)?;
            let mut plan = Schedule {
                next_output: n.output_interval,
                next_snapshot: if n.snapshot_interval > 0.0 {
                    n.snapshot_interval
                } else {
                    f64::INFINITY
                },
                snapshots: Vec::new(),
                wall_before: 0.0,
            };
            solver.sort();
            record(&mut series, &solver, &observers).map_err(io)?;
            snapshot(out, &solver, &mut plan).map_err(io)?;
            (series, plan)
        }
    };
    Ok(Run {
        loaded,
        file,
        out,
        params_hash,
        solver,
        observers,
        series,
        plan,
    })
}

/// The columns of `timeseries.csv`: the run's own, then each observer's, with their units.
fn columns(observers: &[Box<dyn observe::Observer>], dim: u8) -> Vec<String> {
    let mut columns = vec![
        "time_s".to_string(),
        "dt_s".into(),
        "kinetic_energy_J".into(),
        "max_speed_m_s".into(),
        "energy_J".into(),
    ];
    for o in observers {
        columns.extend(o.columns());
    }
    columns.iter().map(|c| units::column(c, dim)).collect()
}

/// Steps to the end time, writing rows, snapshots and checkpoints on their schedules; returns
/// the blow-up that stopped it, if one did (an interruption is an error: checkpoint written).
fn time_loop(
    run: &mut Run,
    opts: &RunOptions,
    start: Instant,
) -> Result<Result<(), BlowUp>, RunError> {
    let n = &run.loaded.scenario.numerics;
    let bar = progress_bar(opts.progress, n.end_time);
    bar.set_position((run.solver.clock.time / n.end_time * 1000.0) as u64);
    let mut last_checkpoint = Instant::now();
    let eps = 1e-9 * n.end_time;
    let mut excluded_told = run.solver.excluded.len();
    while run.solver.clock.time < n.end_time - eps {
        let dt_max = (run.plan.next_output.min(n.end_time) - run.solver.clock.time).max(eps);
        if let Err(b) = run.solver.step(dt_max) {
            bar.finish_and_clear();
            return Ok(Err(b));
        }
        let solver = &run.solver;
        if solver.excluded.len() > excluded_told {
            tell_excluded(&bar, &solver.excluded[excluded_told..], excluded_told);
            excluded_told = solver.excluded.len();
        }
        let time = solver.clock.time;
        if time >= run.plan.next_output - eps || time >= n.end_time - eps {
            record(&mut run.series, solver, &run.observers).map_err(run.io())?;
            run.plan.next_output += n.output_interval;
            bar.set_position((time / n.end_time * 1000.0) as u64);
        }
        if time >= run.plan.next_snapshot - eps {
            let (out, solver) = (run.out, &run.solver);
            snapshot(out, solver, &mut run.plan).map_err(run.io())?;
            run.plan.next_snapshot += n.snapshot_interval;
        }
        let Some(dir) = run.out else { continue };
        let steps = run.solver.clock.steps;
        let stop = opts.stop_after_steps.is_some_and(|k| steps >= k)
            || opts
                .interrupt
                .as_ref()
                .is_some_and(|f| f.load(Ordering::SeqCst));
        let due = (n.checkpoint_steps > 0 && steps.is_multiple_of(n.checkpoint_steps))
            || (n.checkpoint_minutes > 0.0
                && last_checkpoint.elapsed().as_secs_f64() >= 60.0 * n.checkpoint_minutes);
        if stop || due {
            let wall = run.plan.wall_before + start.elapsed().as_secs_f64();
            write_checkpoint(dir, run, wall).map_err(run.io())?;
            last_checkpoint = Instant::now();
        }
        if stop {
            bar.finish_and_clear();
            let wall = run.plan.wall_before + start.elapsed().as_secs_f64();
            let status = format!("interrupted at step {steps}; resume with --resume");
            let summary = summarize(run.loaded, &run.solver, BTreeMap::new(), status, wall);
            write_summary(dir, &summary)?;
            return Err(RunError::Interrupted {
                time: run.solver.clock.time,
                steps,
                out: dir.display().to_string(),
            });
        }
    }
    bar.finish_and_clear();
    Ok(Ok(()))
}

/// The end of a run: the last snapshot, the observers' metrics (of a completed run), the
/// run's own, and the summary.
fn finish(
    mut run: Run,
    outcome: Result<(), BlowUp>,
    start: Instant,
) -> Result<RunResult, RunError> {
    let wall = run.plan.wall_before + start.elapsed().as_secs_f64();
    let (out, solver) = (run.out, &run.solver);
    if run
        .plan
        .snapshots
        .last()
        .is_none_or(|s| s.0 < solver.clock.time)
    {
        snapshot(out, solver, &mut run.plan).map_err(run.io())?;
    }
    let mut metrics = BTreeMap::new();
    let status = match &outcome {
        Ok(()) => {
            for o in &run.observers {
                metrics.extend(o.finish(&run.series, solver, out).map_err(RunError::Io)?);
            }
            "completed".to_string()
        }
        Err(b) => format!("stopped: {b}"),
    };
    metrics.extend(energy_metrics(&run.series, solver));
    metrics.extend(particle_metrics(solver));
    let status = match energy_rise(&run.series, solver) {
        Some(rise) if outcome.is_ok() => {
            crate::note!("warning: {}: {rise}", run.file);
            format!("unstable: {rise}")
        }
        _ => status,
    };
    for m in metrics.values_mut() {
        m.unit = units::unit(&m.unit, solver.scene.dimension);
    }
    let summary = summarize(run.loaded, solver, metrics, status, wall);
    if let Some(dir) = out {
        write_summary(dir, &summary)?;
        if outcome.is_ok() {
            // The run is complete: nothing is left to resume.
            let _ = std::fs::remove_file(dir.join(checkpoint::FILE));
        }
    }
    match outcome {
        Ok(()) => Ok(RunResult {
            summary,
            series: run.series,
        }),
        Err(b) => Err(RunError::BlowUp {
            file: run.file,
            message: b.to_string(),
            out: out
                .map(|d| d.display().to_string())
                .unwrap_or_else(|| "(nowhere)".into()),
        }),
    }
}

/// The rise of the mechanical energy above its start, said as the warning and status of an
/// unstable run, if it passed [`ENERGY_RISE_LIMIT`] of the energy scale.
fn energy_rise(series: &TimeSeries, solver: &Solver) -> Option<String> {
    let e = series.column(&units::column("energy_J", solver.scene.dimension))?;
    let t = series.column("time_s")?;
    let e0 = *e.first()?;
    let scale = energy::energy_scale(solver, e0);
    let first = e.iter().position(|&v| v - e0 > ENERGY_RISE_LIMIT * scale)?;
    let (k, top) = e
        .iter()
        .enumerate()
        .fold((0, e0), |b, (k, &v)| if v > b.1 { (k, v) } else { b });
    Some(format!(
        "the mechanical energy rose above its start by more than {:.0} % of the energy scale (moving mass x |g| x height) from t = {:.4} s, by {:.1} % at most (t = {:.4} s); a closed scene only dissipates",
        100.0 * ENERGY_RISE_LIMIT,
        t[first],
        100.0 * (top - e0) / scale,
        t[k]
    ))
}

/// The particle counts of the summary.
fn particle_metrics(solver: &Solver) -> BTreeMap<String, Metric> {
    let mut metrics = BTreeMap::new();
    metrics.insert(
        "particles_medium".into(),
        Metric::new(count(solver, Kind::Medium) as f64, "-", "medium particles"),
    );
    metrics.insert(
        "particles_lost".into(),
        Metric::new(
            count(solver, Kind::Lost) as f64,
            "-",
            "medium particles excluded when they left the domain (numerics.lost_particles = \"exclude\")",
        ),
    );
    metrics.insert(
        "medium_left_out".into(),
        Metric::new(
            solver.scene.medium_left_out as f64,
            "-",
            "block sites left empty because they lie within half a spacing of a body's box",
        ),
    );
    metrics
}

fn write_summary(dir: &Path, summary: &Summary) -> Result<(), RunError> {
    let json = serde_json::to_string_pretty(summary).map_err(|e| RunError::Io(e.to_string()))?;
    atomic_write(&dir.join("summary.json"), json.as_bytes())
        .map_err(|e| RunError::Io(format!("{}: {e}", dir.display())))
}

fn write_checkpoint(dir: &Path, run: &Run, wall_s: f64) -> std::io::Result<()> {
    let (loaded, solver, series, plan) = (run.loaded, &run.solver, &run.series, &run.plan);
    Checkpoint {
        magic: Checkpoint::magic(),
        code_version: version::code_version(),
        scenario: loaded.scenario.name.clone(),
        parameters_hash: run.params_hash.clone(),
        solver: solver.state(),
        particles: solver.scene.particles.clone(),
        bodies: solver
            .scene
            .bodies
            .bodies
            .iter()
            .map(|b| b.state())
            .collect(),
        rows: series.rows.clone(),
        snapshots: plan.snapshots.clone(),
        next_output: plan.next_output,
        next_snapshot: plan.next_snapshot,
        wall_s,
    }
    .write(dir)
}

/// The energy change over the run and its largest rise, relative to the scene's energy scale.
fn energy_metrics(series: &TimeSeries, solver: &Solver) -> BTreeMap<String, Metric> {
    let e = series
        .column(&units::column("energy_J", solver.scene.dimension))
        .unwrap_or_default();
    let mut m = BTreeMap::new();
    let (Some(&e0), Some(&e1)) = (e.first(), e.last()) else {
        return m;
    };
    let scale = energy::energy_scale(solver, e0);
    let rise = e.iter().fold(0.0f64, |a, &v| a.max(v - e0));
    m.insert(
        "energy_change".into(),
        Metric::new(
            (e1 - e0) / scale,
            "-",
            "change of mechanical energy (kinetic + gravitational + elastic) over the run, over moving mass x |g| x height (negative: dissipated)",
        ),
    );
    m.insert(
        "energy_rise_max".into(),
        Metric::new(
            rise / scale,
            "-",
            "largest rise of mechanical energy above its initial value, same scale (a closed scene only dissipates: a rise is numerical)",
        ),
    );
    m
}

/// The first few particles excluded for leaving the domain, one line each (the summary's
/// `particles_lost` counts them all).
fn tell_excluded(bar: &indicatif::ProgressBar, new: &[crate::solver::Excluded], before: usize) {
    const TOLD: usize = 5;
    for (k, e) in new.iter().enumerate().take(TOLD.saturating_sub(before)) {
        bar.suspend(|| {
            crate::note!(
                "t = {:.4} s: particle {} left the domain at ({:.3}, {:.3}, {:.3}) m at {:.2} m/s and is excluded{}",
                e.time,
                e.id,
                e.pos[0],
                e.pos[1],
                e.pos[2],
                e.speed,
                if before + k + 1 == TOLD { " (further ones: `particles_lost` in summary.json)" } else { "" }
            )
        });
    }
}

fn count(s: &Solver, kind: Kind) -> usize {
    s.scene
        .particles
        .kind
        .iter()
        .filter(|&&k| k == kind)
        .count()
}

fn record(
    series: &mut TimeSeries,
    s: &Solver,
    observers: &[Box<dyn observe::Observer>],
) -> std::io::Result<()> {
    let p = &s.scene.particles;
    let (mut ke, mut vmax) = (0.0, 0.0f64);
    for i in 0..p.len() {
        if p.kind[i] == Kind::Medium {
            ke += 0.5 * p.mass[i] * p.vel[i].norm_squared();
            vmax = vmax.max(p.vel[i].norm());
        }
    }
    let mut row = vec![
        s.clock.time,
        s.clock.last_dt,
        ke,
        vmax,
        energy::mechanical_energy(s),
    ];
    for o in observers.iter() {
        row.extend(o.record(s));
    }
    series.push(row)
}

fn progress_bar(show: bool, end_time: f64) -> indicatif::ProgressBar {
    if !show {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(1000);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {wide_bar} {percent}% of {msg} simulated, ETA {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_message(format!("{end_time} s"));
    bar
}

fn summarize(
    loaded: &Loaded,
    s: &Solver,
    metrics: BTreeMap<String, Metric>,
    status: String,
    wall: f64,
) -> Summary {
    let particles = s.scene.particles.len();
    let per_s = |x: f64| if wall > 0.0 { x / wall } else { 0.0 };
    Summary {
        scenario: loaded.scenario.name.clone(),
        description: loaded.scenario.description.clone(),
        version: version::code_version(),
        status,
        dimension: s.scene.dimension,
        parameters: serde_json::to_value(&loaded.resolved).unwrap_or(serde_json::Value::Null),
        metrics,
        timing: Timing {
            wall_s: wall,
            steps: s.clock.steps,
            neighbour_builds: s.clock.rebuilds,
            particles,
            particle_steps_per_s: per_s(particles as f64 * s.clock.steps as f64),
            interactions_per_s: per_s(s.clock.interactions as f64),
            simulated_s: s.clock.time,
            wall_s_per_simulated_s: if s.clock.time > 0.0 {
                wall / s.clock.time
            } else {
                0.0
            },
            threads: rayon::current_num_threads(),
            pair_passes: s.pair_passes().to_string(),
        },
    }
}

/// The one line printed at the end of a run.
pub fn timing_line(t: &Timing) -> String {
    format!(
        "wall {:.2} s, {} steps, {} particles, {:.3} M particle-steps/s, {:.1} M interactions/s ({} threads)",
        t.wall_s,
        t.steps,
        t.particles,
        t.particle_steps_per_s / 1e6,
        t.interactions_per_s / 1e6,
        t.threads
    )
}

/// The default output folder of a scenario: `reports/<name>/`.
pub fn default_out(name: &str) -> PathBuf {
    Path::new("reports").join(name)
}
