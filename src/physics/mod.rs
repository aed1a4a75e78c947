//! Physics as per-particle and per-pair functions. None of them touches threads: the solver's
//! runner decides the parallel loops and calls these for particle `i`.
#[cfg(target_arch = "x86_64")]
#[doc(hidden)]
pub mod avx2_quad;
pub mod eos;
pub mod fluid_rates;
#[cfg(target_arch = "x86_64")]
pub mod fluid_rates_avx2;
#[cfg(target_arch = "x86_64")]
pub mod fluid_rates_once_avx2;
#[cfg(target_arch = "x86_64")]
pub mod gradient_correction_avx2;
pub mod gradient_correction_bonet_lok1999;
pub mod models;
pub mod pair_passes;
pub mod soil;
pub mod viscosity;
pub mod walls_adami2012;

use crate::kernels::Kernel;
use crate::math::{Real, Vec3};
use crate::particles::Kind;

/// The particle fields every medium pass reads (water and soil alike).
pub struct Fields<'a> {
    pub kernel: Kernel,
    pub gravity: Vec3,
    /// Walls enter the viscosity (and the soil's velocity gradient) with their ghost velocity
    /// `visc_vel`: no-slip walls, and soil's free-slip and Coulomb walls (whose ghost mirrors
    /// only the normal velocity); water's free-slip walls stay out of the viscosity.
    pub wall_ghosts: bool,
    pub kind: &'a [Kind],
    pub pos: &'a [Vec3],
    pub vel: &'a [Vec3],
    /// Velocity a neighbour shows in the viscous term (the ghost velocity for no-slip walls).
    pub visc_vel: &'a [Vec3],
    pub rho: &'a [Real],
    pub mass: &'a [Real],
}
