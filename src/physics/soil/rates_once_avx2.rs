//! The fast soil force pass of `rates_packed` with each pair computed once for both particles,
//! as `fluid_rates_once_avx2` does for water: a particle's owned pairs
//! (`neighbors::half_lists`) add their terms to its own sum in registers and the partner's to
//! its row of a shared buffer; its one-sided pairs (with walls) to its own sum only. The
//! momentum term of a pair of moving particles (Bui et al. 2008; seed eq. 8, in
//! `rates_packed`'s form) `g = F (S_ij − Π_ij) x_ij` is odd in the pair: `a_i += m_j g`,
//! `a_j −= m_i g`.
//!
//! The soil continuity pass stays two-sided: its partner's share is ten numbers a pair (the
//! density rate and the velocity gradient), whose additions cost more than the pair's
//! arithmetic saves (docs/performance.md).
//!
//! The caller runs particle `i` in its block's task (`HalfLists::bounds`), as for water.

use super::rates_packed::{SoilMomentumIn, SoilPass};
use crate::math::{Real, Vec3};
use crate::neighbors::verlet_list::INDEX_MASK;
use crate::neighbors::VerletLists;
use crate::physics::avx2_quad::{diff_dot, entries, quad, rows_of, splat3, sum, Reach};
use std::arch::x86_64::*;

/// `row += add`, four `f64` at `row`.
///
/// # Safety
/// `row` must point at four `f64` no other thread touches meanwhile.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn add_into(row: *mut f64, add: __m256d) {
    unsafe { _mm256_storeu_pd(row, _mm256_add_pd(_mm256_loadu_pd(row), add)) };
}

/// Particle `i`'s share of the soil force pass over its owned and one-sided pairs: its own sum
/// (gravity left out) and its pairs in the support; each owned pair's `−m_i g` added to the
/// partner's row of `partner` (x, y, z, and 1 in the fourth for the pair count).
///
/// # Safety
/// The CPU must have AVX2; `rec` and `partner` must hold every index the lists name, and no
/// other thread may touch the partners' rows meanwhile (`SoilMomentumIn`: 14 `f64`,
/// `repr(C)`).
#[target_feature(enable = "avx2")]
pub unsafe fn soil_acceleration(
    v: &SoilPass,
    rec: &[SoilMomentumIn],
    lists: &VerletLists,
    (owned, one_sided): (&[u32], &[u32]),
    i: usize,
    partner: *mut [Real; 4],
) -> (Vec3, u32) {
    const STRIDE: usize = std::mem::size_of::<SoilMomentumIn>() / 8;
    const _: () = assert!(STRIDE == 14);
    let (add, sub, mul) = (_mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd);
    let s = &v.soil;
    let ri = &rec[i];
    let c = Reach::new(&v.kernel, lists, &ri.pos);
    let base = rec.as_ptr() as *const f64;
    let vi = splat3(&ri.visc_vel);
    let si = ri.s.map(|e| _mm256_set1_pd(e));
    let (rhoi, mi) = (_mm256_set1_pd(ri.rho), _mm256_set1_pd(ri.mass));
    let h = v.kernel.h;
    let (vh, eps, half, one) = (
        _mm256_set1_pd(h),
        _mm256_set1_pd(0.01 * h * h),
        _mm256_set1_pd(0.5),
        _mm256_set1_pd(1.0),
    );
    let (alpha_c, beta) = (
        _mm256_set1_pd(-s.alpha * s.wave_speed),
        _mm256_set1_pd(s.beta),
    );
    let zero = _mm256_setzero_pd();
    let mut a = [zero; 3];
    let mut pairs = 0;
    for (list, both) in [(owned, true), (one_sided, false)] {
        for chunk in list.chunks(4) {
            let e = entries(chunk, i);
            let Some(q) = (unsafe { quad(&c, base, STRIDE, &e, chunk.len()) }) else {
                continue;
            };
            pairs += q.count;
            let x = [q.dx, q.dy, q.dz];
            // Fields 3-5 the velocity, 6 ρ, 7 the mass, 8-13 σ/ρ².
            let [vjx, vjy, vjz, rhoj] = unsafe { q.fields(3) };
            let [mass, s0, s1, s2] = unsafe { q.fields(7) };
            let [_, s3, s4, s5] = unsafe { q.fields(10) };
            let sjs = [s0, s1, s2, s3, s4, s5];
            let vx = diff_dot(&vi, [vjx, vjy, vjz], &x);
            // Monaghan's Π for approaching pairs (`viscosity::monaghan_pi`).
            let viscous = _mm256_and_pd(q.inside, _mm256_cmp_pd::<_CMP_LT_OQ>(vx, zero));
            let pi = if _mm256_movemask_pd(viscous) != 0 {
                let mu = _mm256_div_pd(mul(vh, vx), add(mul(q.r, q.r), eps));
                let rho_mean = mul(half, add(rhoi, rhoj));
                let pi = _mm256_div_pd(add(mul(alpha_c, mu), mul(mul(beta, mu), mu)), rho_mean);
                _mm256_and_pd(pi, viscous)
            } else {
                zero
            };
            let sj = |k: usize| add(si[k], sjs[k]);
            let (xx, yy, zz) = (sub(sj(0), pi), sub(sj(1), pi), sub(sj(2), pi));
            let (xy, xz, yz) = (sj(3), sj(4), sj(5));
            let f = _mm256_and_pd(q.f, q.inside);
            let g = [
                mul(add(add(mul(xx, x[0]), mul(xy, x[1])), mul(xz, x[2])), f),
                mul(add(add(mul(xy, x[0]), mul(yy, x[1])), mul(yz, x[2])), f),
                mul(add(add(mul(xz, x[0]), mul(yz, x[1])), mul(zz, x[2])), f),
            ];
            for d in 0..3 {
                a[d] = add(a[d], mul(g[d], mass));
            }
            if !both {
                continue;
            }
            let neg_mi = _mm256_sub_pd(zero, mi);
            let rows = rows_of([
                mul(g[0], neg_mi),
                mul(g[1], neg_mi),
                mul(g[2], neg_mi),
                _mm256_and_pd(q.inside, one),
            ]);
            for (lane, row) in rows.iter().enumerate().take(chunk.len()) {
                // SAFETY: the caller's.
                unsafe {
                    add_into(
                        partner.add((e[lane] & INDEX_MASK) as usize) as *mut f64,
                        *row,
                    )
                };
            }
        }
    }
    (Vec3::new(sum(a[0]), sum(a[1]), sum(a[2])), pairs)
}
