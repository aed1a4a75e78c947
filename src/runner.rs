//! The scenario runner: builds the scene, runs the time loop with its observers, and writes
//! the outputs (`timeseries.csv` row by row, VTU snapshots, figures, `summary.json` last).

use crate::io::summary::{Metric, Summary, Timing};
use crate::io::timeseries::TimeSeries;
use crate::io::{atomic_write, ensure_writable, vtu};
use crate::observe;
use crate::particles::Kind;
use crate::scenario::{Loaded, Scene};
use crate::solver::Solver;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How a run is driven.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Output folder; `None` runs without writing anything (tests).
    pub out: Option<PathBuf>,
    /// Show a progress bar on stderr.
    pub progress: bool,
}

/// What a finished run gives back.
pub struct RunResult {
    pub summary: Summary,
    pub series: TimeSeries,
}

/// Errors that end a run: bad input before it starts, I/O, or a blow-up (outputs kept).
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
}

/// Runs a loaded scenario to its end time.
pub fn run(loaded: &Loaded, opts: &RunOptions) -> Result<RunResult, RunError> {
    let file = loaded.path.display().to_string();
    let sc = &loaded.scenario;
    let scene = Scene::build(sc).map_err(|m| RunError::Input(format!("{file}: {m}")))?;
    let mut observers = observe::build(sc, &scene);
    let mut solver = Solver::new(scene, sc.numerics.cfl, sc.numerics.max_speed)
        .map_err(|m| RunError::Input(format!("{file}: {m}")))?;
    solver.relaxation_time = sc.numerics.relaxation_time;
    let out = opts.out.as_deref();
    if let Some(dir) = out {
        ensure_writable(dir).map_err(RunError::Io)?;
    }
    let io = |e: std::io::Error| {
        RunError::Io(format!(
            "{}: {e}",
            out.map(|d| d.display().to_string()).unwrap_or_default()
        ))
    };

    let mut columns = vec![
        "time_s".to_string(),
        "dt_s".into(),
        "kinetic_energy_J".into(),
        "max_speed_m_s".into(),
    ];
    for o in &observers {
        columns.extend(o.columns());
    }
    let mut series = TimeSeries::create(out.map(|d| d.join("timeseries.csv")).as_deref(), columns)
        .map_err(io)?;
    let mut snapshots: Vec<(f64, String)> = Vec::new();
    let n = &sc.numerics;

    solver.sort();
    record(&mut series, &solver, &mut observers).map_err(io)?;
    if let Some(dir) = out {
        vtu::write_snapshot(dir, &solver.scene.particles, 0.0, &mut snapshots).map_err(io)?;
    }
    let bar = progress_bar(opts.progress, n.end_time);
    let start = Instant::now();
    let mut next_output = n.output_interval;
    let mut next_snapshot = if n.snapshot_interval > 0.0 {
        n.snapshot_interval
    } else {
        f64::INFINITY
    };
    let eps = 1e-9 * n.end_time;
    let mut outcome = Ok(());
    while solver.time < n.end_time - eps {
        let dt_max = (next_output.min(n.end_time) - solver.time).max(eps);
        if let Err(b) = solver.step(dt_max) {
            outcome = Err(b);
            break;
        }
        if solver.time >= next_output - eps || solver.time >= n.end_time - eps {
            record(&mut series, &solver, &mut observers).map_err(io)?;
            next_output += n.output_interval;
            bar.set_position((solver.time / n.end_time * 1000.0) as u64);
        }
        if solver.time >= next_snapshot - eps {
            if let Some(dir) = out {
                vtu::write_snapshot(dir, &solver.scene.particles, solver.time, &mut snapshots)
                    .map_err(io)?;
            }
            next_snapshot += n.snapshot_interval;
        }
    }
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    if let Some(dir) = out {
        if snapshots.last().is_none_or(|s| s.0 < solver.time) {
            vtu::write_snapshot(dir, &solver.scene.particles, solver.time, &mut snapshots)
                .map_err(io)?;
        }
    }

    let mut metrics = BTreeMap::new();
    let status = match &outcome {
        Ok(()) => {
            for o in &observers {
                metrics.extend(o.finish(&series, &solver, out).map_err(RunError::Io)?);
            }
            "completed".to_string()
        }
        Err(b) => format!("stopped: {b}"),
    };
    metrics.insert(
        "particles_medium".into(),
        Metric::new(count(&solver, Kind::Medium) as f64, "-", "medium particles"),
    );
    let summary = summarize(loaded, &solver, metrics, status, wall);
    if let Some(dir) = out {
        let json =
            serde_json::to_string_pretty(&summary).map_err(|e| RunError::Io(e.to_string()))?;
        atomic_write(&dir.join("summary.json"), json.as_bytes()).map_err(io)?;
    }
    match outcome {
        Ok(()) => Ok(RunResult { summary, series }),
        Err(b) => Err(RunError::BlowUp {
            file,
            message: b.to_string(),
            out: out
                .map(|d| d.display().to_string())
                .unwrap_or_else(|| "(nowhere)".into()),
        }),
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
    observers: &mut [Box<dyn observe::Observer>],
) -> std::io::Result<()> {
    let p = &s.scene.particles;
    let (mut ke, mut vmax) = (0.0, 0.0f64);
    for i in 0..p.len() {
        if p.kind[i] == Kind::Medium {
            ke += 0.5 * p.mass[i] * p.vel[i].norm_squared();
            vmax = vmax.max(p.vel[i].norm());
        }
    }
    let mut row = vec![s.time, s.last_dt, ke, vmax];
    for o in observers.iter_mut() {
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
        version: env!("CARGO_PKG_VERSION").to_string(),
        status,
        parameters: serde_json::to_value(&loaded.resolved).unwrap_or(serde_json::Value::Null),
        metrics,
        timing: Timing {
            wall_s: wall,
            steps: s.steps,
            particles,
            particle_steps_per_s: per_s(particles as f64 * s.steps as f64),
            interactions_per_s: per_s(s.interactions as f64),
            simulated_s: s.time,
            wall_s_per_simulated_s: if s.time > 0.0 { wall / s.time } else { 0.0 },
            threads: rayon::current_num_threads(),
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
