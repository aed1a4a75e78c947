//! sphpms: weakly compressible SPH for water and for elastic-plastic soil, with rigid
//! bodies by the PMS model, wrapped in a scenario runner that measures what the seed study
//! (PMS sinking of a resting body) needs. See docs/method.md and docs/usage.md for the pipeline and the file formats.
/// `println!` that ignores a closed stdout (`sphpms list | head -1`): the run goes on and
/// writes its files instead of panicking.
#[macro_export]
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}

/// `eprintln!` that ignores a closed stderr, for the same reason.
#[macro_export]
macro_rules! note {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}

pub mod bench;
pub mod cli;
pub mod commands;
pub mod compare;
pub mod io;
pub mod kernels;
pub mod math;
pub mod neighbors;
pub mod observe;
pub mod parallel;
pub mod particles;
pub mod physics;
pub mod report;
pub mod rigid;
pub mod runner;
pub mod scenario;
pub mod solver;
pub mod sweep;
pub mod version;
