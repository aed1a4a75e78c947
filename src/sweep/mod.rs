//! Parameter studies: a scenario run over the product of value grids (`--grid KEY=V1,V2`) or
//! the rows of a CSV file (`--cases`). Each run is an entry of the run cache that `report`
//! uses (`reports/runs/`, keyed by the resolved parameters and the code version, claimed by
//! one process at a time), so a sweep can be run here in one process, or printed as
//! independent command lines (`plan sweep`) for any scheduler and gathered afterwards
//! (`sweep --render-only`). The gathered table and figures go to `reports/sweeps/<name>/`.

pub mod render;

use crate::report::runs::{self, RunSpec, SavedRun};
use std::path::{Path, PathBuf};

/// One parameter study.
#[derive(Clone, Debug)]
pub struct Sweep {
    pub scenario: String,
    /// Output folder name under `sweeps/`.
    pub name: String,
    /// The swept keys (dotted, as for `--set`).
    pub keys: Vec<String>,
    /// One row of values (TOML text, as for `--set`) per run, in the order of `keys`.
    pub cases: Vec<Vec<String>>,
    /// Fixed overrides of every run (`--set`, and `variant=NAME` of `--variant`).
    pub sets: Vec<String>,
    /// Metrics of `summary.json` to tabulate and plot; empty: all of the first finished run.
    pub metrics: Vec<String>,
}

/// Splits `text` at the commas that are not inside brackets or quotes (`[0.1,0.2],[0.3,0.4]`
/// is two values).
fn split_values(text: &str) -> Vec<String> {
    let (mut out, mut cur, mut depth, mut quote) = (Vec::new(), String::new(), 0i32, None);
    for c in text.chars() {
        match (quote, c) {
            (None, '"' | '\'') => {
                quote = Some(c);
                cur.push(c);
            }
            (Some(q), c) if c == q => {
                quote = None;
                cur.push(c);
            }
            (None, '[' | '{') => {
                depth += 1;
                cur.push(c);
            }
            (None, ']' | '}') => {
                depth -= 1;
                cur.push(c);
            }
            (None, ',') if depth == 0 => out.push(std::mem::take(&mut cur).trim().to_string()),
            _ => cur.push(c),
        }
    }
    out.push(cur.trim().to_string());
    out
}

/// `KEY=V1,V2,...` as the key and its values.
pub fn parse_grid(arg: &str) -> Result<(String, Vec<String>), String> {
    let (key, values) = arg
        .split_once('=')
        .ok_or_else(|| format!("--grid {arg}: expected KEY=V1,V2,..."))?;
    let key = key.trim();
    if key.is_empty() {
        return Err(format!("--grid {arg}: empty key"));
    }
    let values = split_values(values);
    if values.iter().any(String::is_empty) {
        return Err(format!(
            "--grid {arg}: key `{key}` has an empty value (give V1,V2,...)"
        ));
    }
    Ok((key.to_string(), values))
}

/// The cases of a `--cases` CSV file: a header of keys, then one row of values per run.
pub fn parse_cases(path: &Path) -> Result<(Vec<String>, Vec<Vec<String>>), String> {
    let file = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: cannot read: {e}"))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines
        .next()
        .ok_or_else(|| format!("{file}: empty (a header of keys is needed)"))?;
    let keys = split_values(header);
    if keys.iter().any(String::is_empty) {
        return Err(format!(
            "{file}: line 1: an empty key in the header `{header}`"
        ));
    }
    let mut cases = Vec::new();
    for (n, line) in lines {
        let values = split_values(line);
        if values.len() != keys.len() || values.iter().any(String::is_empty) {
            return Err(format!(
                "{file}: line {}: `{line}` has {} values for {} keys",
                n + 1,
                values.iter().filter(|v| !v.is_empty()).count(),
                keys.len()
            ));
        }
        cases.push(values);
    }
    if cases.is_empty() {
        return Err(format!("{file}: no cases after the header"));
    }
    Ok((keys, cases))
}

impl Sweep {
    /// The sweep of `scenario` over the product of `grids` (the first key varies slowest), or
    /// over the rows of `cases` (the two are exclusive).
    pub fn new(
        scenario: &str,
        grids: &[String],
        cases: Option<&Path>,
        sets: &[String],
        metrics: &[String],
        name: Option<&str>,
    ) -> Result<Sweep, String> {
        let (keys, rows) = match (grids.is_empty(), cases) {
            (false, Some(_)) => return Err("give --grid or --cases, not both".into()),
            (true, None) => {
                return Err("nothing to sweep: give --grid KEY=V1,V2,... or --cases FILE".into())
            }
            (true, Some(path)) => parse_cases(path)?,
            (false, None) => {
                let parsed: Vec<(String, Vec<String>)> = grids
                    .iter()
                    .map(|g| parse_grid(g))
                    .collect::<Result<_, _>>()?;
                let keys: Vec<String> = parsed.iter().map(|p| p.0.clone()).collect();
                let mut rows: Vec<Vec<String>> = vec![Vec::new()];
                for (_, values) in &parsed {
                    rows = rows
                        .iter()
                        .flat_map(|r| {
                            values.iter().map(move |v| {
                                let mut r = r.clone();
                                r.push(v.clone());
                                r
                            })
                        })
                        .collect();
                }
                (keys, rows)
            }
        };
        if let Some(k) = keys
            .iter()
            .enumerate()
            .find_map(|(i, k)| keys[..i].contains(k).then_some(k))
        {
            return Err(format!("key `{k}` is swept twice"));
        }
        let name = name.map(str::to_string).unwrap_or_else(|| {
            let keys: Vec<String> = keys.iter().map(|k| k.replace('.', "_")).collect();
            format!("{scenario}-{}", keys.join("-"))
        });
        if name.is_empty() || name.contains(['/', '\\']) || name.starts_with('.') {
            return Err(format!("--name {name}: must be a plain folder name"));
        }
        Ok(Sweep {
            scenario: scenario.to_string(),
            name,
            keys,
            cases: rows,
            sets: sets.to_vec(),
            metrics: metrics.to_vec(),
        })
    }

    /// The run of each case: the fixed overrides, then the case's values.
    pub fn specs(&self) -> Vec<RunSpec> {
        self.cases
            .iter()
            .map(|values| {
                let mut sets = self.sets.clone();
                sets.extend(
                    self.keys
                        .iter()
                        .zip(values)
                        .map(|(k, v)| format!("{k}={v}")),
                );
                let tag: String = values
                    .join("_")
                    .chars()
                    .map(|c| {
                        if c.is_ascii_alphanumeric() || c == '.' || c == '-' {
                            c
                        } else {
                            '_'
                        }
                    })
                    .collect();
                RunSpec::new(&self.scenario, &format!("sweep-{tag}"), &sets)
            })
            .collect()
    }

    /// Every case's parameters checked (scenario, keys, types, geometry) before anything runs.
    pub fn check(&self) -> Result<(), String> {
        for (spec, values) in self.specs().iter().zip(&self.cases) {
            let path = crate::scenario::find_scenario(&spec.scenario).map_err(|e| e.to_string())?;
            let case: Vec<String> = self
                .keys
                .iter()
                .zip(values)
                .map(|(k, v)| format!("{k}={v}"))
                .collect();
            let loaded = crate::scenario::load(&path, &spec.sets)
                .map_err(|e| format!("sweep case {}: {e}", case.join(" ")))?;
            crate::scenario::Scene::build(&loaded.scenario)
                .map_err(|e| format!("sweep case {}: {e}", case.join(" ")))?;
        }
        Ok(())
    }
}

/// The key an ensemble sweeps.
pub const ENSEMBLE_KEY: &str = "numerics.seed";
/// The medium's starting perturbation of an ensemble's members unless the command line sets
/// one (a fraction of the spacing): small against the kernel's support, large against
/// round-off, so that what spreads is what the outcome owes to where the particles start.
pub const ENSEMBLE_JITTER: f64 = 0.1;

/// The grid of an ensemble of `n` members (`numerics.seed=1,...,n`) and its default jitter
/// (`numerics.jitter=...`).
pub fn ensemble_grid(n: usize) -> Result<(String, String), String> {
    if n == 0 {
        return Err("--ensemble 0: an ensemble needs at least 1 member".into());
    }
    let seeds: Vec<String> = (1..=n).map(|k| k.to_string()).collect();
    Ok((
        format!("{ENSEMBLE_KEY}={}", seeds.join(",")),
        format!("numerics.jitter={ENSEMBLE_JITTER}"),
    ))
}

/// The default folder name of an ensemble of `scenario` (a name or a path).
pub fn ensemble_name(scenario: &str) -> String {
    // A path's file stem; a name as it is (`impact-x1.2` keeps its `.2`).
    let stem = match scenario.strip_suffix(".toml") {
        Some(path) => Path::new(path)
            .file_name()
            .map_or(path.to_string(), |s| s.to_string_lossy().into_owned()),
        None => scenario.to_string(),
    };
    format!("{stem}-ensemble")
}

/// The command line that makes the run of `spec` as the cache entry under `runs_root`.
pub fn plan_line(runs_root: &Path, spec: &RunSpec) -> Result<String, String> {
    let dir = runs::run_dir(runs_root, spec)?;
    let mut c = format!("sphpms scenario {}", spec.scenario);
    for s in &spec.sets {
        match s.strip_prefix("variant=") {
            Some(v) => c += &format!(" --variant {v}"),
            None => c += &format!(" --set '{}'", s.replace('\'', "'\\''")),
        }
    }
    c += &format!(" --out {} --cached --quiet", dir.display());
    Ok(c)
}

/// Runs (or, with `render_only`, only gathers) every case of `sweep` with its runs under
/// `<out>/runs`, and writes `<out>/sweeps/<name>/`; returns that folder. A case that blows up
/// is a row with its status; with `render_only` a case not yet run is a row `missing`.
pub fn run(sweep: &Sweep, out: &Path, render_only: bool) -> Result<PathBuf, String> {
    sweep.check()?;
    let root = out.join("runs");
    let specs = sweep.specs();
    // Made side by side, one per thread, as the report's runs (`report::queue`).
    let runs: Vec<Option<SavedRun>> = if render_only {
        specs.iter().map(|spec| runs::saved(&root, spec)).collect()
    } else {
        let label = format!("sweep {}", sweep.name);
        crate::report::ensure_all(&root, &specs, false, false, None, &label)?
            .into_iter()
            .map(Some)
            .collect()
    };
    let dir = out.join("sweeps").join(&sweep.name);
    render::write(sweep, &runs, out, &dir)?;
    Ok(dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_ensembles_folder_is_named_after_its_scenario() {
        assert_eq!(ensemble_name("impact-x1.2"), "impact-x1.2-ensemble");
        assert_eq!(ensemble_name("cases/my-case.toml"), "my-case-ensemble");
        assert!(ensemble_grid(0).is_err());
        assert_eq!(
            ensemble_grid(3).unwrap(),
            (
                "numerics.seed=1,2,3".to_string(),
                "numerics.jitter=0.1".to_string()
            )
        );
    }
}
