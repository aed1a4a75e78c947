//! `summary.json`: what was run, what it measured, how long it took.

use serde::Serialize;
use std::collections::BTreeMap;

/// A named measurement with its unit.
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct Metric {
    /// JSON has no NaN: a metric that could not be measured is written `null` and read back
    /// as NaN.
    #[serde(deserialize_with = "nan_if_null")]
    pub value: f64,
    pub unit: String,
    pub description: String,
}

fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    use serde::Deserialize;
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

impl Metric {
    pub fn new(value: f64, unit: &str, description: &str) -> Self {
        Self {
            value,
            unit: unit.into(),
            description: description.into(),
        }
    }
}

/// The timing block.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct Timing {
    pub wall_s: f64,
    pub steps: u64,
    /// Sorts by cell (each with a build of the water's Verlet lists), the first included.
    pub neighbour_builds: u64,
    pub particles: usize,
    pub particle_steps_per_s: f64,
    pub interactions_per_s: f64,
    pub simulated_s: f64,
    pub wall_s_per_simulated_s: f64,
    pub threads: usize,
    /// The form of the pair passes: `"avx2"`, `"avx2 pair-once"`, `"avx2, pair-once force"`
    /// or `"scalar"` (`Solver::pair_passes`; the forms differ by round-off). Empty in older
    /// summaries; summaries of earlier code may also say `"avx2 continuity, scalar force"`.
    #[serde(default)]
    pub pair_passes: String,
}

fn three() -> u8 {
    3
}

/// The whole summary.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct Summary {
    pub scenario: String,
    pub description: String,
    pub version: String,
    /// "completed", or "stopped: <reason>".
    pub status: String,
    /// 3, or 2 for a plane scene, whose masses, forces and energies are per metre of depth
    /// (their units say so: `N/m`, `J/m`, `kg/m`).
    #[serde(default = "three")]
    pub dimension: u8,
    pub parameters: serde_json::Value,
    pub metrics: BTreeMap<String, Metric>,
    pub timing: Timing,
}
