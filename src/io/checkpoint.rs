//! Checkpoints: everything a run needs to continue bit for bit (solver state, particles in
//! their current order, bodies, the time-series rows, the output schedule), written atomically
//! with bincode. A checkpoint names the code version and the scenario's parameter hash, and
//! is refused by any other code or scenario.

use crate::math::Real;
use crate::particles::Particles;
use crate::rigid::BodyState;
use crate::solver::SolverState;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The checkpoint's file name inside the output folder.
pub const FILE: &str = "checkpoint.bin";
const MAGIC: &str = "sphpms-checkpoint-1";

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Checkpoint {
    pub magic: String,
    pub code_version: String,
    pub scenario: String,
    pub parameters_hash: String,
    pub solver: SolverState,
    pub particles: Particles,
    pub bodies: Vec<BodyState>,
    pub rows: Vec<Vec<f64>>,
    /// Written snapshots (time, file name) and the next output and snapshot times (s).
    pub snapshots: Vec<(f64, String)>,
    pub next_output: Real,
    pub next_snapshot: Real,
    /// Wall time of the run so far (s).
    pub wall_s: f64,
}

impl Checkpoint {
    pub fn magic() -> String {
        MAGIC.to_string()
    }

    pub fn write(&self, dir: &Path) -> std::io::Result<()> {
        let bytes = bincode::serialize(self).map_err(std::io::Error::other)?;
        super::atomic_write(&dir.join(FILE), &bytes)
    }

    /// Reads the checkpoint of `dir` and checks that it belongs to this code and scenario.
    pub fn read(dir: &Path, scenario: &str, parameters_hash: &str) -> Result<Self, String> {
        let path = dir.join(FILE);
        let name = path.display();
        let bytes = std::fs::read(&path).map_err(|e| format!("{name}: cannot read: {e}"))?;
        let ck: Checkpoint = bincode::deserialize(&bytes)
            .map_err(|e| format!("{name}: not a checkpoint of this program ({e})"))?;
        if ck.magic != MAGIC {
            return Err(format!("{name}: not a checkpoint of this program"));
        }
        let code = crate::version::code_version();
        if ck.code_version != code {
            return Err(format!(
                "{name}: written by code version {}, this is {code}; a checkpoint resumes only with the code that wrote it",
                ck.code_version
            ));
        }
        if ck.scenario != scenario || ck.parameters_hash != parameters_hash {
            return Err(format!(
                "{name}: checkpoint of scenario `{}` with parameters {}, not of `{scenario}` with parameters {parameters_hash}; resume with the same scenario and --set values",
                ck.scenario, ck.parameters_hash
            ));
        }
        Ok(ck)
    }
}
