//! The moment matrix of the Bonet & Lok (1999) correction (`gradient_correction_bonet_lok1999`,
//! eq. 38) four neighbours at a time with AVX2: `M_i = Σ_j V_j (x_j - x_i) ⊗ ∇_i W_ij`, summed
//! as its upper triangle (it is symmetric), then inverted and faded as the scalar form does.
//! Equal to `correction_matrix` to round-off (the test `soil_passes` compares them). And the
//! corrected direction `c_j (L_i + L_j) x_ij` of a quad's pairs, which the corrected force
//! passes use in place of `x_ij` (`PairCorrection`).

use crate::kernels::Kernel;
use crate::math::Mat3;
use crate::neighbors::VerletLists;
use crate::physics::avx2_quad::{entries, fields_at, quad, sum, sym_times, Quad, Reach};
use crate::physics::gradient_correction_bonet_lok1999::{correction_of_moment, VolumeIn};
use std::arch::x86_64::*;

/// `L_i` of particle `i` from the records `rec` (walls and bodies included as neighbours).
///
/// # Safety
/// The CPU must have AVX2, the kernel must be the cubic spline, and `rec` must hold every
/// index the lists name (`VolumeIn` is 4 `f64`, `repr(C)`).
#[target_feature(enable = "avx2")]
pub unsafe fn correction_matrix(
    kernel: &Kernel,
    rec: &[VolumeIn],
    lists: &VerletLists,
    i: usize,
) -> Mat3 {
    const STRIDE: usize = std::mem::size_of::<VolumeIn>() / 8;
    const _: () = assert!(STRIDE == 4);
    let c = Reach::new(kernel, lists, &rec[i].pos);
    let base = rec.as_ptr() as *const f64;
    let mut m = [_mm256_setzero_pd(); 6];
    for chunk in lists.list(i).chunks(4) {
        let e = entries(chunk, i);
        let Some(q) = (unsafe { quad(&c, base, STRIDE, &e, chunk.len()) }) else {
            continue;
        };
        let [_, _, _, volume] = unsafe { q.fields(0) };
        // (x_j - x_i) ⊗ ∇_i W_ij = -x_ij ⊗ x_ij F(r).
        let k = _mm256_and_pd(_mm256_mul_pd(volume, q.f), q.inside);
        let x = [q.dx, q.dy, q.dz];
        let kx = x.map(|xa| _mm256_mul_pd(xa, k));
        for (slot, (a, b)) in [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]
            .into_iter()
            .enumerate()
        {
            m[slot] = _mm256_sub_pd(m[slot], _mm256_mul_pd(kx[a], x[b]));
        }
    }
    let [xx, yy, zz, xy, xz, yz] = m.map(|lanes| sum(lanes));
    correction_of_moment(Mat3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz))
}

/// `c_j (L_i + L_j) x_ij` of a quad, from the records `corr` (`PairCorrection`, 8 `f64`)
/// of the entries `e` and `li` of particle `i`.
///
/// # Safety
/// `corr` must hold every index of `e`.
#[inline]
#[target_feature(enable = "avx2")]
pub unsafe fn corrected_direction(
    q: &Quad,
    corr: *const f64,
    e: &[u32; 4],
    li: &[__m256d; 6],
) -> [__m256d; 3] {
    let [l0, l1, l2, l3] = unsafe { fields_at(e, corr, 8, 0) };
    let [l4, l5, c, _] = unsafe { fields_at(e, corr, 8, 4) };
    let lj = [l0, l1, l2, l3, l4, l5];
    let g: [__m256d; 6] = std::array::from_fn(|k| _mm256_mul_pd(c, _mm256_add_pd(li[k], lj[k])));
    sym_times(g, [q.dx, q.dy, q.dz])
}
