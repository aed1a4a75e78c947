//! The command line, as the binary parses it (here so that tests can parse the commands the
//! documentation shows with the same parser).

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "sphpms",
    version,
    about = "SPH + PMS validation harness (water, soil, rigid bodies)"
)]
pub struct Cli {
    /// Worker threads (default: all cores, for `bench` 2; results are identical for any count).
    #[arg(long, global = true)]
    pub threads: Option<usize>,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// List the canonical scenarios.
    List,
    /// Run one scenario: a name from `list` or a path to a .toml file.
    Scenario {
        /// A scenario name from `sphpms list` (e.g. resting-body) or a path to a .toml file.
        #[arg(value_name = "NAME|PATH.toml")]
        name: String,
        /// Output folder (default reports/<scenario>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a parameter of the file: dotted.key=value (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// PMS variant for every body of the scene: paper (the default: the seed study's
        /// equations, which sink), mass-weighted, momentum-centre, exact-rotation,
        /// density-reset, rigid-continuity, newton-euler, interface, recommended (for new work).
        #[arg(long)]
        variant: Option<String>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Continue the interrupted run whose checkpoint is in this folder (the outputs go
        /// there too); give the same scenario and --set values as the first run.
        #[arg(long, value_name = "DIR", conflicts_with = "out")]
        resume: Option<PathBuf>,
        /// The --out folder is an entry of a run cache shared by several processes (the lines
        /// of `plan`): a finished run there is kept and nothing runs; a run another process is
        /// making is waited for; an interrupted one is resumed from its checkpoint.
        #[arg(long, requires = "out")]
        cached: bool,
    },
    /// Speed of a step: water dam break, soil, soil-with-body and periodic water and soil boxes,
    /// and plane (2D) dam break and boxes, at several sizes, on the --threads count (default 2) and on 1 thread; each measurement repeated in
    /// rounds, the fastest kept; a table and its checks against the performance targets, also
    /// written to OUT/bench.csv and OUT/bench.md.
    Bench {
        /// Approximate particle counts of the scenes (the 3D periodic boxes skip those under
        /// 19 683, one wave of their shear flow).
        #[arg(long, value_delimiter = ',', default_values_t = [3_000usize, 20_000, 200_000, 1_000_000])]
        sizes: Vec<usize>,
        /// Timed steps per measurement, at every size (at least 10).
        #[arg(long, default_value_t = 20)]
        steps: u64,
        /// Steps run before the timed ones (a soil flow's step gets dearer as its lattice
        /// disorders: about 100 steps reach the steady cost).
        #[arg(long, default_value_t = crate::bench::WARMUP)]
        warmup: u64,
        /// Rounds over every measurement; a row keeps its fastest run (and shows the median):
        /// on a shared machine, other loads only ever slow a run down.
        #[arg(long, default_value_t = 3)]
        rounds: usize,
        /// Output folder.
        #[arg(long, default_value = "reports/bench")]
        out: PathBuf,
    },
    /// Regenerate every figure and table of the report into reports/ (index.md, index.html),
    /// reusing saved runs whose parameters and code are unchanged.
    Report {
        /// Add the paper resolutions (much longer; with --studies, the two impacts at Δd 0.05 m, 263 220 particles each, take about 1 h each on one thread).
        #[arg(long)]
        paper: bool,
        /// Run every simulation afresh.
        #[arg(long)]
        rerun: bool,
        /// Output folder.
        #[arg(long, default_value = "reports")]
        out: PathBuf,
        /// Only check that every run's parameters are valid, then list the runs.
        #[arg(long)]
        check: bool,
        /// Run nothing: render from the runs already saved (missing ones are left out).
        #[arg(long, conflicts_with = "rerun")]
        render_only: bool,
        /// Add the impact study: both impacts over the soil's friction angle (20-40 deg) and
        /// Young's modulus (1-50 MPa), 18 runs of a few minutes each; and where the body ends
        /// up: both impacts at three resolutions and as ensembles of 8, 22 runs (`report
        /// --studies` in all: 112 runs, about 1 h 15 min on 2 cores).
        #[arg(long)]
        studies: bool,
        /// Also write the report as DIR/validation.md with its figures as PNG in DIR/figures/
        /// (for the repository's docs: `--publish docs`); the same runs give the same bytes.
        #[arg(long, value_name = "DIR")]
        publish: Option<PathBuf>,
    },
    /// A parameter study: the scenario over the product of --grid values (or the rows of
    /// --cases), each run kept in the run cache (OUT/runs); the table sweep.csv and figures go to
    /// OUT/sweeps/NAME/.
    Sweep {
        #[command(flatten)]
        args: SweepArgs,
        /// Output folder (runs in OUT/runs, the sweep in OUT/sweeps/NAME).
        #[arg(long, default_value = "reports")]
        out: PathBuf,
        /// Run nothing: gather the runs already in the cache (made by `plan sweep` lines).
        #[arg(long)]
        render_only: bool,
    },
    /// Print the runs of a report or a sweep as independent command lines, one per line, for
    /// any scheduler (`xargs -P`, GNU parallel, a Slurm array: contrib/slurm/plan-array.sbatch).
    Plan {
        #[command(subcommand)]
        what: PlanWhat,
    },
    /// Run the stability matrix (stiff and extreme cases, short runs) and print it; the runs
    /// are saved and shared with `report`.
    Stability {
        /// Run every case afresh.
        #[arg(long)]
        rerun: bool,
        /// Output folder (runs in OUT/runs, the table in OUT/figures/stability.csv).
        #[arg(long, default_value = "reports")]
        out: PathBuf,
    },
    /// One measurement of `bench` (the processes `bench` starts; prints one CSV row).
    BenchOne {
        /// A bench scene: water, soil, soil-body, water-box, soil-box, plane-water,
        /// plane-water-box, plane-soil-box.
        scene: String,
        /// Approximate particle count.
        size: usize,
        /// Timed steps.
        steps: u64,
        /// Worker threads.
        threads: usize,
        /// Steps run before the timed ones.
        #[arg(default_value_t = crate::bench::WARMUP)]
        warmup: u64,
    },
    /// A bench scene after a number of steps, as one hash of its particles' state (for
    /// `scripts/same-bytes.sh`: a change of structure must leave it as it was).
    #[command(hide = true)]
    BenchDigest {
        scene: String,
        size: usize,
        steps: u64,
    },
    /// Run one scenario under every PMS variant: variants.csv and a dy(t) figure.
    CompareVariants {
        /// A scenario name from `sphpms list` or a path to a .toml file.
        #[arg(value_name = "NAME|PATH.toml")]
        name: String,
        /// Output folder (default reports/<scenario>/variants/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a parameter of the file: dotted.key=value (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
}

/// The study of `sweep` and `plan sweep`.
#[derive(Args, Clone, Debug)]
pub struct SweepArgs {
    /// A scenario name from `list` or a path to a .toml file.
    pub scenario: String,
    /// A swept key and its values: KEY=V1,V2,... (repeatable; the product is run). Values are
    /// TOML, as for --set (arrays in brackets: `blocks.0.max=[0.2,0.1],[0.3,0.1]`).
    #[arg(long = "grid", value_name = "KEY=V1,V2,...")]
    pub grids: Vec<String>,
    /// A CSV file of cases instead of grids: a header of keys, then one row of values per run.
    #[arg(long, value_name = "FILE")]
    pub cases: Option<PathBuf>,
    /// An ensemble of N runs instead of grids: `numerics.seed` = 1..N, the medium's starting
    /// positions moved by `numerics.jitter` (0.1 of a spacing unless --set gives it); the
    /// spread of every metric goes to ensemble.csv.
    #[arg(long, value_name = "N")]
    pub ensemble: Option<usize>,
    /// Override a parameter of every run: dotted.key=value (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// PMS variant for every body of every run (the names `scenario --help` lists).
    #[arg(long)]
    pub variant: Option<String>,
    /// Metrics of summary.json to tabulate and plot (default: all).
    #[arg(long, value_delimiter = ',', value_name = "M1,M2,...")]
    pub metrics: Vec<String>,
    /// Name of the sweep's folder (default: the scenario and the swept keys, or
    /// SCENARIO-ensemble).
    #[arg(long)]
    pub name: Option<String>,
}

/// What `plan` prints.
#[derive(Subcommand)]
pub enum PlanWhat {
    /// The report's runs.
    Report {
        /// The paper resolutions too.
        #[arg(long)]
        paper: bool,
        /// The impact study's runs too.
        #[arg(long)]
        studies: bool,
        /// The cache folder the lines write into (as `report --out`).
        #[arg(long, default_value = "reports")]
        out: PathBuf,
    },
    /// A sweep's runs (the arguments of `sweep`).
    Sweep {
        #[command(flatten)]
        args: SweepArgs,
        /// The cache folder the lines write into (as `sweep --out`).
        #[arg(long, default_value = "reports")]
        out: PathBuf,
    },
}

/// Parses the command line; a parse error (bad input) is printed as one line and exits with
/// 2, `--help` and `--version` print as usual.
pub fn parse() -> Cli {
    match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) => {
            crate::note!("{}", one_line(&e.to_string()));
            std::process::exit(2);
        }
    }
}

/// A clap message as one line: its first paragraph, without the pointer to `--help`.
pub fn one_line(message: &str) -> String {
    let text: Vec<&str> = message
        .lines()
        .map(str::trim)
        .take_while(|l| !l.is_empty())
        .collect();
    format!("{} (see --help)", text.join(" "))
}
