//! Rates of change of a water particle, gathered from its neighbours, in two passes (see
//! `solver` for why the time integrator needs them apart):
//! - momentum, seed eq. (8) with `σ = -p I`:
//!   `a_i = -Σ_j m_j (p_i/ρ_i² + p_j/ρ_j² + Π_ij) ∇_i W_ij + g`, `Π_ij` Monaghan's viscosity;
//! - continuity, seed eq. (7): `Dρ_i/Dt = Σ_j m_j (v_i - v_j)·∇_i W_ij`, plus the optional
//!   density diffusion (delta-SPH) on medium-medium pairs:
//!   `δ h c0 Σ_j ψ_ij·∇_i W_ij V_j`, `ψ_ij = 2 (ρ_j - ρ_i - ρ^H_ji) (x_j - x_i)/|x_ij|²`, where
//!   the hydrostatic part `ρ^H_ji` is zero for Molteni & Colagrossi (2009), Comput. Phys.
//!   Commun. 180, 861-872, eq. (9), and `ρ0 ((1 + ρ0 g·(x_j - x_i)/B)^(1/γ) - 1)` (linearised
//!   here) for Fourtakas, van Rijt, Rogers et al. (2019), Comput. Fluids 190, 346-361, eq. (10).
//!   Wall neighbours take the Adami pressure and density of `walls_adami2012`.

use super::viscosity::monaghan_pi;
use crate::math::{Mat3, Real, Vec3};
use crate::neighbors::Neighbors;
use crate::particles::Kind;
use crate::physics::Fields;
use crate::scenario::build::WaterModel;
use crate::scenario::schema::Diffusion;

/// Read-only view of the particle fields a water pass reads.
pub struct WaterView<'a> {
    pub f: Fields<'a>,
    pub water: WaterModel,
    /// Sound speed of each particle (m/s), computed once per step.
    pub sound: &'a [Real],
    pub pressure: &'a [Real],
    /// `p/ρ²` of each particle, computed once per step.
    pub p_rho2: &'a [Real],
    /// `m/ρ` of each particle, computed once per step (the force pass's, read by the
    /// continuity pass of the same step: the density has not changed in between).
    pub volume: &'a [Real],
    /// Bonet & Lok correction matrix of each particle (empty: no correction).
    pub correction: &'a [Mat3],
}

/// Momentum (pressure and viscosity) and gravity for medium particle `i`; also returns the
/// number of neighbours inside the support (for the interaction count).
#[inline]
pub fn water_acceleration(v: &WaterView, cells: &impl Neighbors, i: usize) -> (Vec3, u32) {
    let w = &v.water;
    let h = v.f.kernel.h;
    let (vi, rhoi) = (v.f.vel[i], v.f.rho[i]);
    let pi_term = v.p_rho2[i];
    let ci = v.sound[i];
    let corrected = !v.correction.is_empty();
    let li = if corrected {
        v.correction[i]
    } else {
        Mat3::identity()
    };
    let mut acc = Vec3::zeros();
    let mut pairs = 0u32;
    cells.for_each_neighbor(i, v.f.pos, |j, xij, r| {
        pairs += 1;
        let rhoj = v.f.rho[j];
        let mut coef = pi_term + v.p_rho2[j];
        if v.f.kind[j] != Kind::Wall || v.f.wall_ghosts {
            let vij = vi - v.f.visc_vel[j];
            coef += monaghan_pi(
                w.alpha,
                w.beta,
                h,
                &vij,
                &xij,
                r,
                0.5 * (ci + v.sound[j]),
                0.5 * (rhoi + rhoj),
            );
        }
        let grad = v.f.kernel.grad(&xij, r);
        let grad = if corrected {
            // The pair's mean correction keeps the pair forces opposite (momentum conserved);
            // a wall neighbour, a mirror of the medium, takes the particle's own.
            if v.f.kind[j] == Kind::Wall {
                li * grad
            } else {
                (li + v.correction[j]) * grad * 0.5
            }
        } else {
            grad
        };
        acc -= grad * (v.f.mass[j] * coef);
    });
    (acc + v.f.gravity, pairs)
}

/// Continuity and density diffusion for medium particle `i`.
#[inline]
pub fn water_continuity(v: &WaterView, cells: &impl Neighbors, i: usize) -> Real {
    let w = &v.water;
    let (vi, rhoi) = (v.f.vel[i], v.f.rho[i]);
    let diffusion = w.diffusion != Diffusion::None && w.delta > 0.0 && v.f.kind[i] == Kind::Medium;
    let fourtakas = w.diffusion == Diffusion::Fourtakas;
    let inv_c0_sq = 1.0 / (w.eos.c0 * w.eos.c0);
    let mut drho = 0.0;
    let mut diff = 0.0;
    cells.for_each_neighbor(i, v.f.pos, |j, xij, r| {
        // ∇_i W_ij = x_ij F(r), so x_ij·∇_i W_ij / r² = F(r).
        let f = v.f.kernel.dw_dr_over_r(r);
        drho += v.f.mass[j] * (vi - v.f.vel[j]).dot(&xij) * f;
        if diffusion && v.f.kind[j] == Kind::Medium && r > 0.0 {
            // ρ_j^H - ρ_i^H of a hydrostatic column: p_j^H - p_i^H = -ρ0 g·(x_i - x_j), dρ = dp/c0².
            let hydro = if fourtakas {
                -w.eos.rho0 * v.f.gravity.dot(&xij) * inv_c0_sq
            } else {
                0.0
            };
            diff += -2.0 * (v.f.rho[j] - rhoi - hydro) * f * v.volume[j];
        }
    });
    drho + w.delta * v.f.kernel.h * w.eos.c0 * diff
}
