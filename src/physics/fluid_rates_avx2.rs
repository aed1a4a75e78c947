//! The water continuity pass ([`super::fluid_rates::water_continuity`]) four neighbours at a
//! time with AVX2: the neighbours' fields are gathered from the packed records
//! (`_mm256_i32gather_pd`), the support, the cubic spline's pieces and the diffusion's pairs are
//! masks instead of branches, and each particle's sums run in four lanes added at the end. The
//! same equations as the scalar pass, summed in another order: equal to round-off (the test
//! `simd` compares them particle by particle). The solver uses it when the CPU has AVX2 and the
//! kernel is the cubic spline (`Solver::new`), on every thread alike, so results stay the same
//! on any number of threads (but differ by round-off from a machine without AVX2).
//!
//! Why: the passes are bound by their instruction count (about 3 per cycle), and four pairs
//! take one vector instruction where the scalar pass takes four. Alternating runs of the 200k
//! dam break (`benches/alternate.sh`): the whole step 1.10 times faster at best.

use super::fluid_rates::{ContinuityIn, WaterPass};
use crate::math::Real;
use crate::scenario::schema::Diffusion;

/// [`super::fluid_rates::water_continuity`] of particle `i` over Verlet lists, four neighbours
/// at a time (module doc).
///
/// # Safety
/// The CPU must have AVX2 (`is_x86_feature_detected!("avx2")`), and `rec` must hold every index
/// the lists name (the gathers read `rec` through a raw pointer, at offsets that fit an `i32`:
/// `ContinuityIn` is 10 `f64` in a fixed order, `repr(C)`, and the lists index at most 2^27
/// particles).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub unsafe fn water_continuity(
    v: &WaterPass,
    rec: &[ContinuityIn],
    lists: &crate::neighbors::VerletLists,
    i: usize,
) -> Real {
    use crate::neighbors::verlet_list::{INDEX_MASK, SHIFT_BITS};
    use std::arch::x86_64::*;
    const STRIDE: i32 = (std::mem::size_of::<ContinuityIn>() / 8) as i32;
    let w = &v.water;
    let k = v
        .kernel
        .cubic()
        .expect("the AVX2 continuity pass is for the cubic spline");
    let (alpha, inv_h) = k;
    let ih2 = inv_h * inv_h;
    let ri = &rec[i];
    let diffusion = w.diffusion != Diffusion::None && w.delta > 0.0 && ri.medium > 0.0;
    let fourtakas = w.diffusion == Diffusion::Fourtakas;
    let inv_c0_sq = 1.0 / (w.eos.c0 * w.eos.c0);
    let base = rec.as_ptr() as *const f64;
    let shifts = lists.shifts().map(|s| s.as_ptr() as *const f64);
    let set = |x: Real| _mm256_set1_pd(x);
    let (xi, yi, zi) = (set(ri.pos.x), set(ri.pos.y), set(ri.pos.z));
    let (uxi, uyi, uzi) = (set(ri.vel.x), set(ri.vel.y), set(ri.vel.z));
    let rhoi = set(ri.rho);
    let r2max = set(lists.radius2());
    let (vinv_h, valpha, vih2) = (set(inv_h), set(alpha), set(ih2));
    let (one, two, zero) = (set(1.0), set(2.0), _mm256_setzero_pd());
    let (c3, c225, c075, cm2) = (set(-3.0), set(2.25), set(-0.75), set(-2.0));
    let (gx, gy, gz) = (set(v.gravity.x), set(v.gravity.y), set(v.gravity.z));
    let hydro_k = set(-w.eos.rho0);
    let vinv_c0 = set(inv_c0_sq);
    let diff_on = if diffusion {
        _mm256_castsi256_pd(_mm256_set1_epi64x(-1))
    } else {
        zero
    };
    let mut acc = zero;
    let mut accd = zero;
    let list = lists.list(i);
    let mut e = [0u32; 4];
    for chunk in list.chunks(4) {
        let n = chunk.len();
        // A short last chunk is padded with `i` itself, masked out below.
        for k in 0..4 {
            e[k] = if k < n { chunk[k] } else { i as u32 };
        }
        let idx = _mm_set_epi32(
            (e[3] & INDEX_MASK) as i32,
            (e[2] & INDEX_MASK) as i32,
            (e[1] & INDEX_MASK) as i32,
            (e[0] & INDEX_MASK) as i32,
        );
        let off = _mm_mullo_epi32(idx, _mm_set1_epi32(STRIDE));
        let g = |field: usize| _mm256_i32gather_pd::<8>(base.add(field), off);
        let mut dx = _mm256_sub_pd(xi, g(0));
        let mut dy = _mm256_sub_pd(yi, g(1));
        let mut dz = _mm256_sub_pd(zi, g(2));
        if let Some(sh) = shifts {
            let code = _mm_set_epi32(
                (e[3] >> SHIFT_BITS) as i32,
                (e[2] >> SHIFT_BITS) as i32,
                (e[1] >> SHIFT_BITS) as i32,
                (e[0] >> SHIFT_BITS) as i32,
            );
            let so = _mm_mullo_epi32(code, _mm_set1_epi32(3));
            dx = _mm256_add_pd(dx, _mm256_i32gather_pd::<8>(sh, so));
            dy = _mm256_add_pd(dy, _mm256_i32gather_pd::<8>(sh.add(1), so));
            dz = _mm256_add_pd(dz, _mm256_i32gather_pd::<8>(sh.add(2), so));
        }
        let r2 = _mm256_add_pd(
            _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
            _mm256_mul_pd(dz, dz),
        );
        let valid = _mm256_castsi256_pd(_mm256_cmpgt_epi64(
            _mm256_set1_epi64x(n as i64),
            _mm256_set_epi64x(3, 2, 1, 0),
        ));
        let inside = _mm256_and_pd(_mm256_cmp_pd::<_CMP_LT_OQ>(r2, r2max), valid);
        if _mm256_movemask_pd(inside) == 0 {
            continue;
        }
        let r = _mm256_sqrt_pd(r2);
        let s = _mm256_mul_pd(r, vinv_h);
        let inner = _mm256_mul_pd(
            _mm256_mul_pd(valpha, _mm256_add_pd(c3, _mm256_mul_pd(c225, s))),
            vih2,
        );
        let t = _mm256_sub_pd(two, s);
        let outer = _mm256_div_pd(
            _mm256_mul_pd(
                _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(c075, valpha), t), t),
                vih2,
            ),
            s,
        );
        let f = _mm256_blendv_pd(
            _mm256_and_pd(outer, _mm256_cmp_pd::<_CMP_LT_OQ>(s, two)),
            inner,
            _mm256_cmp_pd::<_CMP_LT_OQ>(s, one),
        );
        let dot = _mm256_add_pd(
            _mm256_add_pd(
                _mm256_mul_pd(_mm256_sub_pd(uxi, g(3)), dx),
                _mm256_mul_pd(_mm256_sub_pd(uyi, g(4)), dy),
            ),
            _mm256_mul_pd(_mm256_sub_pd(uzi, g(5)), dz),
        );
        let term = _mm256_mul_pd(_mm256_mul_pd(g(6), dot), f);
        acc = _mm256_add_pd(acc, _mm256_and_pd(term, inside));
        let med = _mm256_cmp_pd::<_CMP_GT_OQ>(g(9), zero);
        let dmask = _mm256_and_pd(
            _mm256_and_pd(inside, _mm256_and_pd(med, diff_on)),
            _mm256_cmp_pd::<_CMP_GT_OQ>(r, zero),
        );
        if _mm256_movemask_pd(dmask) != 0 {
            let hydro = if fourtakas {
                let gdot = _mm256_add_pd(
                    _mm256_add_pd(_mm256_mul_pd(gx, dx), _mm256_mul_pd(gy, dy)),
                    _mm256_mul_pd(gz, dz),
                );
                _mm256_mul_pd(_mm256_mul_pd(hydro_k, gdot), vinv_c0)
            } else {
                zero
            };
            let dterm = _mm256_mul_pd(
                _mm256_mul_pd(
                    _mm256_mul_pd(cm2, _mm256_sub_pd(_mm256_sub_pd(g(7), rhoi), hydro)),
                    f,
                ),
                g(8),
            );
            accd = _mm256_add_pd(accd, _mm256_and_pd(dterm, dmask));
        }
    }
    let mut a = [0.0; 4];
    let mut d = [0.0; 4];
    _mm256_storeu_pd(a.as_mut_ptr(), acc);
    _mm256_storeu_pd(d.as_mut_ptr(), accd);
    let drho = (a[0] + a[1]) + (a[2] + a[3]);
    let diff = (d[0] + d[1]) + (d[2] + d[3]);
    drho + w.delta * v.kernel.h * w.eos.c0 * diff
}
