//! The soil passes of `rates` in their fast form: the same sums (Bui et al. 2008; seed eqs. 7-8)
//! over one packed record per particle, filled by the solver right before each pass, so that a
//! neighbour is one gather of two cache lines instead of one per field (six fields and a 3×3
//! stress in the force pass).
//!
//! Two rewrites of the arithmetic, exact in real numbers, make a pair cheaper:
//! - the stress enters as its upper triangle `σ/ρ²` (the Drucker-Prager rate, its return map
//!   and the walls' extrapolation keep it symmetric), divided once per particle, not per pair;
//! - `∇_i W_ij = x_ij F(r)`, so the momentum pair is `m_j F (S_ij x_ij - Π_ij x_ij)` with
//!   `S_ij = σ_i/ρ_i² + σ_j/ρ_j²`, and the velocity gradient's pair `(V_j F) (v_j - v_i) ⊗ x_ij`.
//!
//! The sums therefore differ from `rates`' in round-off only (the tests compare them particle by
//! particle). Artificial stress and Coulomb walls have no fast form: the solver runs `rates` for
//! them. The gradient correction on every pair has one, in the force pass (the continuity pass
//! has no correction).

use crate::kernels::Kernel;
use crate::math::{Mat3, Real, Vec3};
use crate::neighbors::Neighbors;
use crate::physics::gradient_correction_bonet_lok1999::PairCorrection;
use crate::physics::models::SoilModel;

/// What the soil force pass reads of a particle.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C)]
pub struct SoilMomentumIn {
    pub pos: Vec3,
    /// The velocity the viscosity sees: the particle's own, or a wall's ghost velocity.
    pub visc_vel: Vec3,
    pub rho: Real,
    pub mass: Real,
    /// `σ/ρ²` as `[xx, yy, zz, xy, xz, yz]`.
    pub s: [Real; 6],
}

/// What the soil continuity pass reads of a particle.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C)]
pub struct SoilContinuityIn {
    pub pos: Vec3,
    /// The velocity of the density rate (a wall's own).
    pub vel: Vec3,
    /// The velocity of the velocity gradient: a medium or body particle's own, a wall's ghost.
    pub l_vel: Vec3,
    pub mass: Real,
    /// `m/ρ`.
    pub volume: Real,
}

crate::located_by_pos!(SoilMomentumIn, SoilContinuityIn);

impl SoilMomentumIn {
    pub fn new(pos: Vec3, visc_vel: Vec3, rho: Real, mass: Real, stress: &Mat3) -> Self {
        let k = 1.0 / (rho * rho);
        let s = stress;
        Self {
            pos,
            visc_vel,
            rho,
            mass,
            s: [
                s[(0, 0)] * k,
                s[(1, 1)] * k,
                s[(2, 2)] * k,
                s[(0, 1)] * k,
                s[(0, 2)] * k,
                s[(1, 2)] * k,
            ],
        }
    }
}

/// What both fast soil passes read besides the records.
#[derive(Clone, Copy, Debug)]
pub struct SoilPass {
    pub kernel: Kernel,
    pub gravity: Vec3,
    pub soil: SoilModel,
}

/// Momentum of soil (or body) particle `i` with gravity, and its in-support neighbour count:
/// `rates::soil_acceleration` without artificial stress and Coulomb walls; with `corrected`,
/// the Bonet & Lok gradient correction on every pair (`CorrectedPairs::All`), each pair's
/// `∇W` replaced by `c_j (L_i + L_j) ∇W` ([`PairCorrection`]).
#[inline]
pub fn soil_acceleration_packed(
    v: &SoilPass,
    rec: &[SoilMomentumIn],
    corrected: Option<&[PairCorrection]>,
    cells: &impl Neighbors,
    i: usize,
) -> (Vec3, u32) {
    let s = &v.soil;
    let h = v.kernel.h;
    let eps = 0.01 * h * h;
    let c = s.wave_speed;
    let SoilMomentumIn {
        visc_vel: vi,
        rho: rhoi,
        s: si,
        ..
    } = rec[i];
    let mut acc = Vec3::zeros();
    let mut pairs = 0u32;
    cells.for_each_neighbor(i, rec, |j, x, r| {
        pairs += 1;
        let rj = &rec[j];
        let vx = (vi - rj.visc_vel).dot(&x);
        // Monaghan's Π_ij (`viscosity::monaghan_pi`), for approaching pairs only.
        let pi = if vx < 0.0 {
            let mu = h * vx / (r * r + eps);
            (-s.alpha * c * mu + s.beta * mu * mu) / (0.5 * (rhoi + rj.rho))
        } else {
            0.0
        };
        let sj = &rj.s;
        let (xx, yy, zz) = (si[0] + sj[0] - pi, si[1] + sj[1] - pi, si[2] + sj[2] - pi);
        let (xy, xz, yz) = (si[3] + sj[3], si[4] + sj[4], si[5] + sj[5]);
        let g = match corrected {
            Some(l) => l[j].gradient(&l[i], &x),
            None => x,
        };
        let t = Vec3::new(
            xx * g.x + xy * g.y + xz * g.z,
            xy * g.x + yy * g.y + yz * g.z,
            xz * g.x + yz * g.y + zz * g.z,
        );
        acc += t * (rj.mass * v.kernel.dw_dr_over_r(r));
    });
    (acc + v.gravity, pairs)
}

/// `(Dρ/Dt, L)` of soil (or body) particle `i`: `rates::soil_continuity`.
#[inline]
pub fn soil_continuity_packed(
    v: &SoilPass,
    rec: &[SoilContinuityIn],
    cells: &impl Neighbors,
    i: usize,
) -> (Real, Mat3) {
    let vi = rec[i].vel;
    let mut drho = 0.0;
    let mut l = [0.0; 9];
    cells.for_each_neighbor(i, rec, |j, x, r| {
        let rj = &rec[j];
        let f = v.kernel.dw_dr_over_r(r);
        drho += rj.mass * f * (vi - rj.vel).dot(&x);
        let dv = (rj.l_vel - vi) * (rj.volume * f);
        for a in 0..3 {
            l[3 * a] += dv[a] * x.x;
            l[3 * a + 1] += dv[a] * x.y;
            l[3 * a + 2] += dv[a] * x.z;
        }
    });
    (drho, Mat3::from_row_slice(&l))
}
