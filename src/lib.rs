//! sphpms: weakly compressible SPH for water and for elastic-plastic soil, with rigid
//! bodies by the PMS model, wrapped in a scenario runner that measures what the seed study
//! (PMS sinking of a resting body) needs. See README.md for the pipeline and the file formats.
pub mod bench;
pub mod compare;
pub mod io;
pub mod kernels;
pub mod math;
pub mod neighbors;
pub mod observe;
pub mod particles;
pub mod physics;
pub mod report;
pub mod rigid;
pub mod runner;
pub mod scenario;
pub mod solver;
pub mod version;
