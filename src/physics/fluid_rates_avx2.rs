//! The water passes ([`super::fluid_rates::water_continuity`] and
//! [`super::fluid_rates::water_acceleration`]) four neighbours at a time with AVX2: the
//! neighbours' fields are loaded side by side from the packed records (`avx2_quad`), the support,
//! the cubic spline's pieces, Monaghan's approaching pairs and the diffusion's pairs are masks
//! instead of branches, and each particle's sums run in four lanes added at the end. The same
//! equations as the scalar passes, summed in another order: equal to round-off (the test `simd`
//! compares them particle by particle). The solver uses them when the CPU has AVX2 and the
//! kernel is the cubic spline (`pair_passes::PairPasses`), on every thread alike, so results
//! stay the same on any number of
//! threads (but differ by round-off from a machine without AVX2).
//!
//! Why: four pairs take one vector instruction where the scalar passes take four, and the
//! neighbours' fields come by loads rather than gathers (docs/performance.md).

use super::avx2_quad::{diff_dot, entries, quad, splat3, sum, Quad, Reach};
use super::fluid_rates::{ContinuityIn, MomentumIn, WaterPass};
use super::gradient_correction_avx2::corrected_direction;
use super::gradient_correction_bonet_lok1999::PairCorrection;
use crate::math::{Real, Vec3};
use crate::neighbors::VerletLists;
use crate::physics::models::Diffusion;
use std::arch::x86_64::*;

/// What the density diffusion of the continuity pass holds of particle `i` for its pairs.
pub(crate) struct DiffusionOf {
    /// Whether `i` diffuses at all (a medium particle, the diffusion on).
    pub(crate) on: bool,
    fourtakas: bool,
    rhoi: __m256d,
    g: [__m256d; 3],
    hydro_k: __m256d,
    inv_c0_sq: __m256d,
}

impl DiffusionOf {
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(crate) fn new(v: &WaterPass, ri: &ContinuityIn) -> Self {
        let w = &v.water;
        Self {
            on: w.diffusion != Diffusion::None && w.delta > 0.0 && ri.medium > 0.0,
            fourtakas: w.diffusion == Diffusion::Fourtakas,
            rhoi: _mm256_set1_pd(ri.rho),
            g: splat3(&v.gravity),
            hydro_k: _mm256_set1_pd(-w.eos.rho0),
            inv_c0_sq: _mm256_set1_pd(1.0 / (w.eos.c0 * w.eos.c0)),
        }
    }

    /// The pairs that diffuse (medium neighbours inside the support, not at `r = 0`), and their
    /// `ψ_ij F` (Molteni & Colagrossi's `ψ = −2 (ρ_j − ρ_i)`, less the hydrostatic part with
    /// Fourtakas') and volumes; `None` if no pair of the quad diffuses.
    ///
    /// # Safety
    /// `q`'s records must be `ContinuityIn` (10 `f64`).
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(crate) unsafe fn pair(&self, q: &Quad) -> Option<(__m256d, __m256d, __m256d)> {
        let zero = _mm256_setzero_pd();
        let [_, rhoj, volume, medium] = unsafe { q.fields(6) };
        let medium = _mm256_cmp_pd::<_CMP_GT_OQ>(medium, zero);
        let mask = _mm256_and_pd(
            _mm256_and_pd(q.inside, medium),
            _mm256_cmp_pd::<_CMP_GT_OQ>(q.r, zero),
        );
        if _mm256_movemask_pd(mask) == 0 {
            return None;
        }
        let hydro = if self.fourtakas {
            let [gx, gy, gz] = self.g;
            let gdot = _mm256_add_pd(
                _mm256_add_pd(_mm256_mul_pd(gx, q.dx), _mm256_mul_pd(gy, q.dy)),
                _mm256_mul_pd(gz, q.dz),
            );
            _mm256_mul_pd(_mm256_mul_pd(self.hydro_k, gdot), self.inv_c0_sq)
        } else {
            zero
        };
        let psi = _mm256_mul_pd(
            _mm256_set1_pd(-2.0),
            _mm256_sub_pd(_mm256_sub_pd(rhoj, self.rhoi), hydro),
        );
        Some((mask, _mm256_mul_pd(psi, q.f), volume))
    }
}

/// [`super::fluid_rates::water_continuity`] of particle `i` over Verlet lists, four neighbours
/// at a time (module doc).
///
/// # Safety
/// The CPU must have AVX2 (`is_x86_feature_detected!("avx2")`), and `rec` must hold every index
/// the lists name (the loads read `rec` through a raw pointer: `ContinuityIn` is 10 `f64` in a
/// fixed order, `repr(C)`).
#[target_feature(enable = "avx2")]
pub unsafe fn water_continuity(
    v: &WaterPass,
    rec: &[ContinuityIn],
    lists: &VerletLists,
    i: usize,
) -> Real {
    const STRIDE: usize = std::mem::size_of::<ContinuityIn>() / 8;
    const _: () = assert!(STRIDE == 10);
    let w = &v.water;
    let ri = &rec[i];
    let c = Reach::new(&v.kernel, lists, &ri.pos);
    let diffusion = DiffusionOf::new(v, ri);
    let base = rec.as_ptr() as *const f64;
    let vi = splat3(&ri.vel);
    let zero = _mm256_setzero_pd();
    let mut acc = zero;
    let mut accd = zero;
    for chunk in lists.list(i).chunks(4) {
        let Some(q) = (unsafe { quad(&c, base, STRIDE, &entries(chunk, i), chunk.len()) }) else {
            continue;
        };
        // Fields 3-5 the velocity, 6 the mass, 7 ρ, 8 the volume, 9 the medium flag.
        let [vx, vy, vz, mass] = unsafe { q.fields(3) };
        let dot = diff_dot(&vi, [vx, vy, vz], &[q.dx, q.dy, q.dz]);
        let term = _mm256_mul_pd(_mm256_mul_pd(mass, dot), q.f);
        acc = _mm256_add_pd(acc, _mm256_and_pd(term, q.inside));
        if !diffusion.on {
            continue;
        }
        let Some((mask, psi_f, volume)) = (unsafe { diffusion.pair(&q) }) else {
            continue;
        };
        let dterm = _mm256_mul_pd(psi_f, volume);
        accd = _mm256_add_pd(accd, _mm256_and_pd(dterm, mask));
    }
    sum(acc) + w.delta * v.kernel.h * w.eos.c0 * sum(accd)
}

/// [`super::fluid_rates::water_acceleration`] of particle `i` over Verlet lists, four
/// neighbours at a time (module doc); with the gradient correction on every pair if
/// `corrected` holds the particles' records (`CorrectedPairs::All`).
///
/// # Safety
/// As [`water_continuity`], for `MomentumIn` (11 `f64`, `repr(C)`), and `corrected` as long
/// as `rec`.
#[target_feature(enable = "avx2")]
pub unsafe fn water_acceleration(
    v: &WaterPass,
    rec: &[MomentumIn],
    corrected: Option<&[PairCorrection]>,
    lists: &VerletLists,
    i: usize,
) -> (Vec3, u32) {
    const STRIDE: usize = std::mem::size_of::<MomentumIn>() / 8;
    const _: () = assert!(STRIDE == 11);
    let w = &v.water;
    let ri = &rec[i];
    let c = Reach::new(&v.kernel, lists, &ri.pos);
    let base = rec.as_ptr() as *const f64;
    let vi = splat3(&ri.visc_vel);
    let (rhoi, pi_term, ci) = (
        _mm256_set1_pd(ri.rho),
        _mm256_set1_pd(ri.p_rho2),
        _mm256_set1_pd(ri.sound),
    );
    let h = v.kernel.h;
    let (vh, eps, half) = (
        _mm256_set1_pd(h),
        _mm256_set1_pd(0.01 * h * h),
        _mm256_set1_pd(0.5),
    );
    let (alpha, beta) = (_mm256_set1_pd(w.alpha), _mm256_set1_pd(w.beta));
    let zero = _mm256_setzero_pd();
    let ghosts = v.wall_ghosts;
    let correction = corrected.map(|l| {
        debug_assert_eq!(l.len(), rec.len());
        (l.as_ptr() as *const f64, l[i].l.map(|e| _mm256_set1_pd(e)))
    });
    let (mut ax, mut ay, mut az) = (zero, zero, zero);
    let mut pairs = 0;
    for chunk in lists.list(i).chunks(4) {
        let e = entries(chunk, i);
        let Some(q) = (unsafe { quad(&c, base, STRIDE, &e, chunk.len()) }) else {
            continue;
        };
        pairs += q.count;
        // Fields 3-5 the velocity, 6 ρ, 7 the mass, 8 p/ρ², 9 the sound speed, 10 the wall flag.
        let [vjx, vjy, vjz, rhoj] = unsafe { q.fields(3) };
        let [massj, p_rho2, cj, wall] = unsafe { q.fields(7) };
        let mut coef = _mm256_add_pd(pi_term, p_rho2);
        // Monaghan's Π for approaching pairs (`viscosity::monaghan_pi`), of the neighbours the
        // viscosity sees (not free-slip walls).
        let vx = diff_dot(&vi, [vjx, vjy, vjz], &[q.dx, q.dy, q.dz]);
        let mut viscous = _mm256_and_pd(q.inside, _mm256_cmp_pd::<_CMP_LT_OQ>(vx, zero));
        if !ghosts {
            let wall = _mm256_cmp_pd::<_CMP_GT_OQ>(wall, zero);
            viscous = _mm256_andnot_pd(wall, viscous);
        }
        if _mm256_movemask_pd(viscous) != 0 {
            let mu = _mm256_div_pd(
                _mm256_mul_pd(vh, vx),
                _mm256_add_pd(_mm256_mul_pd(q.r, q.r), eps),
            );
            let c_mean = _mm256_mul_pd(half, _mm256_add_pd(ci, cj));
            let rho_mean = _mm256_mul_pd(half, _mm256_add_pd(rhoi, rhoj));
            let pi = _mm256_div_pd(
                _mm256_add_pd(
                    _mm256_mul_pd(_mm256_mul_pd(_mm256_sub_pd(zero, alpha), c_mean), mu),
                    _mm256_mul_pd(_mm256_mul_pd(beta, mu), mu),
                ),
                rho_mean,
            );
            coef = _mm256_add_pd(coef, _mm256_and_pd(pi, viscous));
        }
        // a_i -= ∇_i W_ij m_j coef, ∇_i W_ij = x_ij F (corrected: c_j (L_i + L_j) x_ij F).
        let [gx, gy, gz] = match &correction {
            None => [q.dx, q.dy, q.dz],
            Some((corr, li)) => unsafe { corrected_direction(&q, *corr, &e, li) },
        };
        let k = _mm256_and_pd(_mm256_mul_pd(massj, coef), q.inside);
        ax = _mm256_sub_pd(ax, _mm256_mul_pd(_mm256_mul_pd(gx, q.f), k));
        ay = _mm256_sub_pd(ay, _mm256_mul_pd(_mm256_mul_pd(gy, q.f), k));
        az = _mm256_sub_pd(az, _mm256_mul_pd(_mm256_mul_pd(gz, q.f), k));
    }
    (Vec3::new(sum(ax), sum(ay), sum(az)) + v.gravity, pairs)
}
