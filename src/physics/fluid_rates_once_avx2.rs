//! The water passes ([`super::fluid_rates::water_acceleration`] and
//! [`super::fluid_rates::water_continuity`]) with each pair computed once for both particles,
//! four pairs at a time with AVX2 as in `fluid_rates_avx2`: a particle's owned pairs
//! (`neighbors::half_lists`) add their terms to its own sum in registers and the opposite terms
//! to the partner's row of a shared buffer, so that Newton's third law holds pair by pair. Its
//! one-sided pairs (with walls) add to its own sum only.
//!
//! Why: the kernel gradient, the pressure and viscous terms and the density rate of a pair are
//! the same numbers for both particles up to sign and mass, and the two-sided passes compute
//! each twice (docs/performance.md).
//!
//! The caller runs particle `i` in its block's task (`HalfLists::bounds`), so that no two tasks
//! write the same row at once and each row's additions come in an order fixed by the blocks.

use super::avx2_quad::{diff_dot, entries, quad, rows_of, splat3, sum, Quad, Reach};
use super::fluid_rates::{ContinuityIn, MomentumIn, WaterPass};
use super::fluid_rates_avx2::DiffusionOf;
use crate::math::{Real, Vec3};
use crate::neighbors::verlet_list::INDEX_MASK;
use crate::neighbors::VerletLists;
use std::arch::x86_64::*;

/// The pairs' `F coef` (zero outside the support), with `coef = p_i/ρ_i² + p_j/ρ_j² + Π_ij`
/// (Monaghan's Π for approaching pairs the viscosity sees), as `fluid_rates_avx2` forms it.
#[inline]
#[target_feature(enable = "avx2")]
fn force_factor(v: &WaterPass, ri: &MomentumIn, q: &Quad) -> __m256d {
    let w = &v.water;
    let h = v.kernel.h;
    let zero = _mm256_setzero_pd();
    let half = _mm256_set1_pd(0.5);
    // SAFETY: a `MomentumIn` record is 11 `f64` (checked by the caller's stride).
    let [vjx, vjy, vjz, rhoj] = unsafe { q.fields(3) };
    let [_, p_rho2, cj, wall] = unsafe { q.fields(7) };
    let mut coef = _mm256_add_pd(_mm256_set1_pd(ri.p_rho2), p_rho2);
    let vx = diff_dot(&splat3(&ri.visc_vel), [vjx, vjy, vjz], &[q.dx, q.dy, q.dz]);
    let mut viscous = _mm256_and_pd(q.inside, _mm256_cmp_pd::<_CMP_LT_OQ>(vx, zero));
    if !v.wall_ghosts {
        viscous = _mm256_andnot_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(wall, zero), viscous);
    }
    if _mm256_movemask_pd(viscous) != 0 {
        let mu = _mm256_div_pd(
            _mm256_mul_pd(_mm256_set1_pd(h), vx),
            _mm256_add_pd(_mm256_mul_pd(q.r, q.r), _mm256_set1_pd(0.01 * h * h)),
        );
        let c_mean = _mm256_mul_pd(half, _mm256_add_pd(_mm256_set1_pd(ri.sound), cj));
        let rho_mean = _mm256_mul_pd(half, _mm256_add_pd(_mm256_set1_pd(ri.rho), rhoj));
        let pi = _mm256_div_pd(
            _mm256_add_pd(
                _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(-w.alpha), c_mean), mu),
                _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(w.beta), mu), mu),
            ),
            rho_mean,
        );
        coef = _mm256_add_pd(coef, _mm256_and_pd(pi, viscous));
    }
    _mm256_and_pd(_mm256_mul_pd(q.f, coef), q.inside)
}

/// Particle `i`'s share of the water force pass over its owned and one-sided pairs
/// (`HalfLists::of`): its own sum `−Σ ∇_i W_ij m_j coef` (gravity left out) and its pairs in
/// the support; each owned pair's `+∇_i W_ij m_i coef` added to the partner's row of
/// `partner` (x, y, z, and 1 in the fourth for the pair count).
///
/// # Safety
/// The CPU must have AVX2; `rec` and `partner` must hold every index the lists name, and no
/// other thread may touch the partners' rows meanwhile.
#[target_feature(enable = "avx2")]
pub unsafe fn water_acceleration(
    v: &WaterPass,
    rec: &[MomentumIn],
    lists: &VerletLists,
    (owned, one_sided): (&[u32], &[u32]),
    i: usize,
    partner: *mut [Real; 4],
) -> (Vec3, u32) {
    const STRIDE: usize = std::mem::size_of::<MomentumIn>() / 8;
    const _: () = assert!(STRIDE == 11);
    let ri = &rec[i];
    let c = Reach::new(&v.kernel, lists, &ri.pos);
    let base = rec.as_ptr() as *const f64;
    let (mi, one, zero) = (
        _mm256_set1_pd(ri.mass),
        _mm256_set1_pd(1.0),
        _mm256_setzero_pd(),
    );
    let (mut ax, mut ay, mut az) = (zero, zero, zero);
    let mut pairs = 0;
    for (list, both) in [(owned, true), (one_sided, false)] {
        for chunk in list.chunks(4) {
            let e = entries(chunk, i);
            let Some(q) = (unsafe { quad(&c, base, STRIDE, &e, chunk.len()) }) else {
                continue;
            };
            pairs += q.count;
            let k = force_factor(v, ri, &q);
            // Field 7 the mass.
            let [massj, ..] = unsafe { q.fields(7) };
            let (gx, gy, gz) = (
                _mm256_mul_pd(q.dx, k),
                _mm256_mul_pd(q.dy, k),
                _mm256_mul_pd(q.dz, k),
            );
            ax = _mm256_sub_pd(ax, _mm256_mul_pd(gx, massj));
            ay = _mm256_sub_pd(ay, _mm256_mul_pd(gy, massj));
            az = _mm256_sub_pd(az, _mm256_mul_pd(gz, massj));
            if !both {
                continue;
            }
            let rows = rows_of([
                _mm256_mul_pd(gx, mi),
                _mm256_mul_pd(gy, mi),
                _mm256_mul_pd(gz, mi),
                _mm256_and_pd(q.inside, one),
            ]);
            for (lane, row) in rows.iter().enumerate().take(chunk.len()) {
                // SAFETY: the caller's.
                unsafe {
                    let p = partner.add((e[lane] & INDEX_MASK) as usize) as *mut f64;
                    _mm256_storeu_pd(p, _mm256_add_pd(_mm256_loadu_pd(p), *row));
                }
            }
        }
    }
    (Vec3::new(sum(ax), sum(ay), sum(az)), pairs)
}

/// Particle `i`'s share of the water continuity pass over its owned and one-sided pairs: its
/// own `Dρ/Dt` sum, and each owned pair's share of the partner's added to `partner`.
///
/// # Safety
/// As [`water_acceleration`], for `ContinuityIn` (10 `f64`, `repr(C)`).
#[target_feature(enable = "avx2")]
pub unsafe fn water_continuity(
    v: &WaterPass,
    rec: &[ContinuityIn],
    lists: &VerletLists,
    (owned, one_sided): (&[u32], &[u32]),
    i: usize,
    partner: *mut Real,
) -> Real {
    const STRIDE: usize = std::mem::size_of::<ContinuityIn>() / 8;
    const _: () = assert!(STRIDE == 10);
    let w = &v.water;
    let ri = &rec[i];
    let c = Reach::new(&v.kernel, lists, &ri.pos);
    let diffusion = DiffusionOf::new(v, ri);
    let base = rec.as_ptr() as *const f64;
    let vi = splat3(&ri.vel);
    let (mi, voli) = (_mm256_set1_pd(ri.mass), _mm256_set1_pd(ri.volume));
    let zero = _mm256_setzero_pd();
    let k_diffusion = w.delta * v.kernel.h * w.eos.c0;
    let kd = _mm256_set1_pd(k_diffusion);
    let (mut acc, mut accd) = (zero, zero);
    for (list, both) in [(owned, true), (one_sided, false)] {
        for chunk in list.chunks(4) {
            let e = entries(chunk, i);
            let Some(q) = (unsafe { quad(&c, base, STRIDE, &e, chunk.len()) }) else {
                continue;
            };
            // Fields 3-5 the velocity, 6 the mass (7-9 read by `DiffusionOf::pair`).
            let [vx, vy, vz, mass] = unsafe { q.fields(3) };
            // (v_i − v_j)·x_ij F: the same for both particles of the pair.
            let dot_f = _mm256_and_pd(
                _mm256_mul_pd(diff_dot(&vi, [vx, vy, vz], &[q.dx, q.dy, q.dz]), q.f),
                q.inside,
            );
            acc = _mm256_add_pd(acc, _mm256_mul_pd(mass, dot_f));
            let mut theirs = _mm256_mul_pd(mi, dot_f);
            // ψ_ji = −ψ_ij.
            let pair = if diffusion.on {
                unsafe { diffusion.pair(&q) }
            } else {
                None
            };
            if let Some((mask, psi_f, volume)) = pair {
                let psi_f = _mm256_and_pd(psi_f, mask);
                accd = _mm256_add_pd(accd, _mm256_mul_pd(psi_f, volume));
                theirs = _mm256_sub_pd(theirs, _mm256_mul_pd(kd, _mm256_mul_pd(psi_f, voli)));
            }
            if !both {
                continue;
            }
            let mut lanes = [0.0; 4];
            unsafe { _mm256_storeu_pd(lanes.as_mut_ptr(), theirs) };
            for (lane, x) in lanes.iter().enumerate().take(chunk.len()) {
                // SAFETY: the caller's.
                unsafe { *partner.add((e[lane] & INDEX_MASK) as usize) += x };
            }
        }
    }
    sum(acc) + k_diffusion * sum(accd)
}
