//! Saved runs of the report: each simulation the report needs is kept in
//! `reports/runs/<scenario>/<tag>-<key>/`, where the key hashes the resolved parameters and
//! the simulation code's version. A later `report` reuses a saved run whose key matches
//! (reading its `summary.json` and `timeseries.csv`), resumes one that was interrupted, and
//! runs the others; `--rerun` runs everything afresh.

use crate::io::checkpoint;
use crate::io::summary::Summary;
use crate::runner::{self, RunError, RunOptions};
use crate::scenario;
use crate::version;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// One simulation the report needs.
#[derive(Clone, Debug)]
pub struct RunSpec {
    pub scenario: String,
    /// Short name of this run inside its scenario's folder (e.g. `dd0.01-h1.5`).
    pub tag: String,
    pub sets: Vec<String>,
}

impl RunSpec {
    pub fn new(scenario: &str, tag: &str, sets: &[String]) -> Self {
        Self {
            scenario: scenario.into(),
            tag: tag.into(),
            sets: sets.to_vec(),
        }
    }

    /// The command that makes this run by hand.
    pub fn command(&self) -> String {
        let mut c = format!("cargo run --release -- scenario {}", self.scenario);
        for s in &self.sets {
            if let Some(v) = s.strip_prefix("variant=") {
                c += &format!(" --variant {v}");
            } else {
                c += &format!(" --set {s}");
            }
        }
        c
    }
}

/// A run on disk: its folder, summary and time series.
#[derive(Clone, Debug)]
pub struct SavedRun {
    pub spec: RunSpec,
    pub dir: PathBuf,
    pub summary: Summary,
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
    /// Whether this report ran (or resumed) it, rather than reading it back.
    pub fresh: bool,
}

/// The run of `spec` among `runs` (the same scenario and overrides, whatever its tag).
pub fn find<'a>(runs: &'a [SavedRun], spec: &RunSpec) -> Option<&'a SavedRun> {
    runs.iter()
        .find(|r| r.spec.scenario == spec.scenario && r.spec.sets == spec.sets)
}

impl SavedRun {
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }

    pub fn metric(&self, name: &str) -> f64 {
        self.summary
            .metrics
            .get(name)
            .map(|m| m.value)
            .unwrap_or(f64::NAN)
    }

    pub fn completed(&self) -> bool {
        self.summary.status == "completed"
    }
}

/// The folder of a run under `root` (normally `reports/runs`).
pub fn run_dir(root: &Path, spec: &RunSpec) -> Result<PathBuf, String> {
    let path = scenario::find_scenario(&spec.scenario).map_err(|e| e.to_string())?;
    let loaded = scenario::load(&path, &spec.sets).map_err(|e| e.to_string())?;
    let key = version::fnv1a(
        format!(
            "{}|{}",
            version::parameters_hash(&loaded.resolved),
            version::code_version()
        )
        .as_bytes(),
    );
    Ok(root
        .join(&spec.scenario)
        .join(format!("{}-{key:016x}", spec.tag)))
}

fn read_back(spec: &RunSpec, dir: &Path, fresh: bool) -> Result<SavedRun, String> {
    let text = std::fs::read_to_string(dir.join("summary.json"))
        .map_err(|e| format!("{}: {e}", dir.display()))?;
    let summary: Summary =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", dir.display()))?;
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap_or_default();
    let mut lines = csv.lines();
    let columns: Vec<String> = lines
        .next()
        .unwrap_or("")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    Ok(SavedRun {
        spec: spec.clone(),
        dir: dir.to_path_buf(),
        summary,
        columns,
        rows,
        fresh,
    })
}

/// The saved run of `spec` if there is a finished one.
pub fn saved(root: &Path, spec: &RunSpec) -> Option<SavedRun> {
    let dir = run_dir(root, spec).ok()?;
    let r = read_back(spec, &dir, false).ok()?;
    (!r.summary.status.starts_with("interrupted")).then_some(r)
}

/// The saved run of `spec`, made (or resumed) first if needed. A run that blows up is a
/// result too (its summary says `stopped: ...`) and is kept.
pub fn ensure(root: &Path, spec: &RunSpec, rerun: bool) -> Result<SavedRun, String> {
    ensure_with(root, spec, rerun, None, true)
}

/// [`ensure`], stopping with a checkpoint when `interrupt` is raised (Ctrl-C); the next call
/// resumes the run. `progress`: the run's progress bar (off when runs share the terminal).
pub fn ensure_with(
    root: &Path,
    spec: &RunSpec,
    rerun: bool,
    interrupt: Option<Arc<AtomicBool>>,
    progress: bool,
) -> Result<SavedRun, String> {
    let dir = run_dir(root, spec)?;
    if rerun {
        let _ = std::fs::remove_dir_all(&dir);
    }
    // Another process may be running this entry: wait for it, or take over its stale claim.
    let Some(_claim) = super::claim::claim(&dir)? else {
        return read_back(spec, &dir, false);
    };
    let resume = dir.join(checkpoint::FILE).exists();
    let path = scenario::find_scenario(&spec.scenario).map_err(|e| e.to_string())?;
    let loaded = scenario::load(&path, &spec.sets).map_err(|e| e.to_string())?;
    crate::note!(
        "{} {} ({}) ...",
        if resume { "resuming" } else { "running" },
        spec.scenario,
        spec.tag
    );
    let opts = RunOptions {
        out: Some(dir.clone()),
        progress,
        resume,
        interrupt,
        ..Default::default()
    };
    match runner::run(&loaded, &opts) {
        Ok(_) | Err(RunError::BlowUp { .. }) => read_back(spec, &dir, true),
        Err(RunError::Interrupted { .. }) => Err(format!(
            "interrupted during {} ({}); run the same command again to resume",
            spec.scenario, spec.tag
        )),
        Err(e) => Err(e.to_string()),
    }
}
