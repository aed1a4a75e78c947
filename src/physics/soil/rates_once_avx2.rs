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

use super::rates_avx2::ForceOf;
use super::rates_packed::{SoilMomentumIn, SoilPass};
use crate::math::{Real, Vec3};
use crate::neighbors::verlet_list::INDEX_MASK;
use crate::neighbors::VerletLists;
use crate::physics::avx2_quad::{entries, quad, rows_of, sum, Reach};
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
    let (add, mul) = (_mm256_add_pd, _mm256_mul_pd);
    let ri = &rec[i];
    let c = Reach::new(&v.kernel, lists, &ri.pos);
    let base = rec.as_ptr() as *const f64;
    let of = ForceOf::new(v, ri);
    let zero = _mm256_setzero_pd();
    let (neg_mi, one) = (_mm256_set1_pd(-ri.mass), _mm256_set1_pd(1.0));
    let mut a = [zero; 3];
    let mut pairs = 0;
    for (list, both) in [(owned, true), (one_sided, false)] {
        for chunk in list.chunks(4) {
            let e = entries(chunk, i);
            let Some(q) = (unsafe { quad(&c, base, STRIDE, &e, chunk.len()) }) else {
                continue;
            };
            pairs += q.count;
            let (t, mass) = unsafe { of.pair(&q) };
            let f = _mm256_and_pd(q.f, q.inside);
            let g = t.map(|t| mul(t, f));
            for d in 0..3 {
                a[d] = add(a[d], mul(g[d], mass));
            }
            if !both {
                continue;
            }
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
