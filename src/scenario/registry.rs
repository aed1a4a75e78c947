//! Canonical scenarios: the TOML files in `scenarios/`. A name resolves to
//! `scenarios/NAME.toml` in the working directory, then in the crate's own folder.

use super::InputError;
use std::path::{Path, PathBuf};

fn scenario_dirs() -> Vec<PathBuf> {
    let mut dirs = vec![PathBuf::from("scenarios")];
    let own = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    if !dirs.contains(&own) {
        dirs.push(own);
    }
    dirs
}

/// Resolves `NAME` or `PATH.toml` to a scenario file.
pub fn find_scenario(name_or_path: &str) -> Result<PathBuf, InputError> {
    let p = Path::new(name_or_path);
    if name_or_path.ends_with(".toml") || p.components().count() > 1 {
        if p.is_file() {
            return Ok(p.to_path_buf());
        }
        return Err(InputError::new(name_or_path, "no such scenario file"));
    }
    for d in scenario_dirs() {
        let f = d.join(format!("{name_or_path}.toml"));
        if f.is_file() {
            return Ok(f);
        }
    }
    let known: Vec<String> = list_scenarios().into_iter().map(|(n, _, _)| n).collect();
    Err(InputError::new(
        name_or_path,
        format!(
            "unknown scenario (known: {})",
            if known.is_empty() {
                "none found".into()
            } else {
                known.join(", ")
            }
        ),
    ))
}

/// `(name, path, one-line description)` of every canonical scenario, sorted by name.
pub fn list_scenarios() -> Vec<(String, PathBuf, String)> {
    for d in scenario_dirs() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        let mut out: Vec<(String, PathBuf, String)> = entries
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .map(|p| {
                let name = p
                    .file_stem()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .to_string();
                let description = std::fs::read_to_string(&p)
                    .ok()
                    .and_then(|t| t.parse::<toml::Table>().ok())
                    .and_then(|t| {
                        t.get("description")
                            .and_then(|d| d.as_str())
                            .map(str::to_string)
                    })
                    .unwrap_or_default();
                (name, p, description)
            })
            .collect();
        if !out.is_empty() {
            out.sort();
            return out;
        }
    }
    Vec::new()
}
