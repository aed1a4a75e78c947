//! Physics as per-particle and per-pair functions. None of them touches threads: the solver's
//! runner decides the parallel loops and calls these for particle `i`.
pub mod eos;
pub mod fluid_rates;
pub mod gradient_correction_bonet_lok1999;
pub mod soil;
pub mod viscosity;
pub mod walls_adami2012;

use crate::kernels::CubicSpline;
use crate::math::{Real, Vec3};
use crate::particles::Kind;

/// The particle fields every medium pass reads (water and soil alike).
pub struct Fields<'a> {
    pub kernel: CubicSpline,
    pub gravity: Vec3,
    /// No-slip walls (viscosity with the ghost velocity) rather than free-slip.
    pub no_slip: bool,
    pub kind: &'a [Kind],
    pub pos: &'a [Vec3],
    pub vel: &'a [Vec3],
    /// Velocity a neighbour shows in the viscous term (the ghost velocity for no-slip walls).
    pub visc_vel: &'a [Vec3],
    pub rho: &'a [Real],
    pub mass: &'a [Real],
}
