//! What every AVX2 pair pass (`fluid_rates_avx2`, `soil::rates_avx2`) computes of four listed
//! neighbours at a time: their records' fields side by side ([`Quad::fields`]: four loads of
//! four consecutive fields, transposed), their separations, the support as a mask, and the
//! cubic spline's `F = (dW/dr) / r` with both pieces selected by masks instead of branches.
//!
//! Why loads and a transpose rather than `_mm256_i32gather_pd`: a gather of four `f64` costs
//! about what four scalar loads do, one per field, while one load brings four fields of a
//! record and the transpose is eight shuffles (docs/performance.md).

use crate::kernels::Kernel;
use crate::math::{Real, Vec3};
use crate::neighbors::verlet_list::{INDEX_MASK, SHIFT_BITS};
use crate::neighbors::VerletLists;
use std::arch::x86_64::*;

/// What both passes compute of four listed neighbours of particle `i`.
pub struct Quad {
    /// Their records (the padding lanes: particle `i`'s own).
    rows: [*const f64; 4],
    /// `x_ij` (to the image of the lists' build).
    pub dx: __m256d,
    pub dy: __m256d,
    pub dz: __m256d,
    /// All ones in the lanes of neighbours inside the support.
    pub inside: __m256d,
    /// How many lanes are inside.
    pub count: u32,
    pub r: __m256d,
    /// The cubic spline's `F = (dW/dr) / r`.
    pub f: __m256d,
}

/// The constants of a pass over particle `i`'s list.
pub struct Reach {
    pub xi: __m256d,
    pub yi: __m256d,
    pub zi: __m256d,
    pub r2max: __m256d,
    pub inv_h: __m256d,
    pub alpha: __m256d,
    pub ih2: __m256d,
    /// The periodic image shifts by code (81 `f64`), if any axis is periodic.
    pub shifts: Option<*const f64>,
}

impl Reach {
    #[inline]
    #[target_feature(enable = "avx2")]
    pub fn new(kernel: &Kernel, lists: &VerletLists, xi: &Vec3) -> Self {
        let (alpha, inv_h) = kernel
            .cubic()
            .expect("the AVX2 passes are for the cubic spline");
        Self {
            xi: _mm256_set1_pd(xi.x),
            yi: _mm256_set1_pd(xi.y),
            zi: _mm256_set1_pd(xi.z),
            r2max: _mm256_set1_pd(lists.radius2()),
            inv_h: _mm256_set1_pd(inv_h),
            alpha: _mm256_set1_pd(alpha),
            ih2: _mm256_set1_pd(inv_h * inv_h),
            shifts: lists.shifts().map(|s| s.as_ptr() as *const f64),
        }
    }
}

impl Quad {
    /// Fields `first .. first + 4` of the four records, each as the four lanes.
    ///
    /// # Safety
    /// `first + 4` must not exceed the records' stride.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub unsafe fn fields(&self, first: usize) -> [__m256d; 4] {
        unsafe { transposed(&self.rows, first) }
    }
}

/// Fields `first .. first + 4` of the records that the list entries `e` name in a second
/// array (`base`, `stride` `f64` each), each as the four lanes: what a pass reads besides the
/// quad's own records.
///
/// # Safety
/// The entries index records of `base`, each holding four `f64` from `first` on.
#[inline]
#[target_feature(enable = "avx2")]
pub unsafe fn fields_at(
    e: &[u32; 4],
    base: *const f64,
    stride: usize,
    first: usize,
) -> [__m256d; 4] {
    let rows = e.map(|e| unsafe { base.add((e & INDEX_MASK) as usize * stride) });
    unsafe { transposed(&rows, first) }
}

/// The four `f64` at `first` of each of the four `rows`, transposed: element `k` holds field
/// `first + k` of the four rows.
///
/// # Safety
/// Each row must hold four `f64` from `first` on.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn transposed(rows: &[*const f64; 4], first: usize) -> [__m256d; 4] {
    rows_of(rows.map(|r| unsafe { _mm256_loadu_pd(r.add(first)) }))
}

/// The 4×4 transpose: element `k` of the result holds lane `k` of each of the four inputs (as
/// its lanes 0 to 3).
#[inline]
#[target_feature(enable = "avx2")]
pub fn rows_of([r0, r1, r2, r3]: [__m256d; 4]) -> [__m256d; 4] {
    // (a0 b0 a2 b2), (a1 b1 a3 b3), then the 128-bit halves exchanged.
    let (lo01, hi01) = (_mm256_unpacklo_pd(r0, r1), _mm256_unpackhi_pd(r0, r1));
    let (lo23, hi23) = (_mm256_unpacklo_pd(r2, r3), _mm256_unpackhi_pd(r2, r3));
    [
        _mm256_permute2f128_pd::<0x20>(lo01, lo23),
        _mm256_permute2f128_pd::<0x20>(hi01, hi23),
        _mm256_permute2f128_pd::<0x31>(lo01, lo23),
        _mm256_permute2f128_pd::<0x31>(hi01, hi23),
    ]
}

/// The four list entries `e` (the first `n` real, the others padding), as a [`Quad`] over the
/// records at `base` of `stride` `f64` each (at least four); `None` if none is inside the
/// support.
///
/// # Safety
/// The entries index records of `base`.
#[inline]
#[target_feature(enable = "avx2")]
pub unsafe fn quad(
    c: &Reach,
    base: *const f64,
    stride: usize,
    e: &[u32; 4],
    n: usize,
) -> Option<Quad> {
    let rows = e.map(|e| unsafe { base.add((e & INDEX_MASK) as usize * stride) });
    let [x, y, z, _] = unsafe { transposed(&rows, 0) };
    let (mut dx, mut dy, mut dz) = (
        _mm256_sub_pd(c.xi, x),
        _mm256_sub_pd(c.yi, y),
        _mm256_sub_pd(c.zi, z),
    );
    // Most entries are of no image: their shift (zero) is left out rather than gathered.
    if let Some(sh) = c.shifts.filter(|_| e.iter().any(|&e| e >> SHIFT_BITS != 0)) {
        let code = _mm_set_epi32(
            (e[3] >> SHIFT_BITS) as i32,
            (e[2] >> SHIFT_BITS) as i32,
            (e[1] >> SHIFT_BITS) as i32,
            (e[0] >> SHIFT_BITS) as i32,
        );
        let so = _mm_mullo_epi32(code, _mm_set1_epi32(3));
        unsafe {
            dx = _mm256_add_pd(dx, _mm256_i32gather_pd::<8>(sh, so));
            dy = _mm256_add_pd(dy, _mm256_i32gather_pd::<8>(sh.add(1), so));
            dz = _mm256_add_pd(dz, _mm256_i32gather_pd::<8>(sh.add(2), so));
        }
    }
    let r2 = _mm256_add_pd(
        _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
        _mm256_mul_pd(dz, dz),
    );
    let valid = _mm256_castsi256_pd(_mm256_cmpgt_epi64(
        _mm256_set1_epi64x(n as i64),
        _mm256_set_epi64x(3, 2, 1, 0),
    ));
    let inside = _mm256_and_pd(_mm256_cmp_pd::<_CMP_LT_OQ>(r2, c.r2max), valid);
    let bits = _mm256_movemask_pd(inside);
    if bits == 0 {
        return None;
    }
    // The cubic spline's F, as `CubicSpline::dw_dr_over_r` computes it, both pieces selected.
    let r = _mm256_sqrt_pd(r2);
    let s = _mm256_mul_pd(r, c.inv_h);
    let inner = _mm256_mul_pd(
        _mm256_mul_pd(
            c.alpha,
            _mm256_add_pd(_mm256_set1_pd(-3.0), _mm256_mul_pd(_mm256_set1_pd(2.25), s)),
        ),
        c.ih2,
    );
    let t = _mm256_sub_pd(_mm256_set1_pd(2.0), s);
    let outer = _mm256_div_pd(
        _mm256_mul_pd(
            _mm256_mul_pd(
                _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(-0.75), c.alpha), t),
                t,
            ),
            c.ih2,
        ),
        s,
    );
    let f = _mm256_blendv_pd(
        _mm256_and_pd(outer, _mm256_cmp_pd::<_CMP_LT_OQ>(s, _mm256_set1_pd(2.0))),
        inner,
        _mm256_cmp_pd::<_CMP_LT_OQ>(s, _mm256_set1_pd(1.0)),
    );
    Some(Quad {
        rows,
        dx,
        dy,
        dz,
        inside,
        count: bits.count_ones(),
        r,
        f,
    })
}

/// The four entries of list chunk `chunk` of particle `i`, padded with `i` itself (masked out
/// as not valid by [`quad`]).
#[inline]
pub fn entries(chunk: &[u32], i: usize) -> [u32; 4] {
    if let Ok(full) = <[u32; 4]>::try_from(chunk) {
        return full;
    }
    let mut e = [i as u32; 4];
    e[..chunk.len()].copy_from_slice(chunk);
    e
}

/// The four lanes' sum.
#[inline]
#[target_feature(enable = "avx2")]
pub fn sum(v: __m256d) -> Real {
    let mut a = [0.0; 4];
    // SAFETY: `a` holds four f64.
    unsafe { _mm256_storeu_pd(a.as_mut_ptr(), v) };
    (a[0] + a[1]) + (a[2] + a[3])
}

/// `v` in all four lanes of each component.
#[inline]
#[target_feature(enable = "avx2")]
pub fn splat3(v: &Vec3) -> [__m256d; 3] {
    [
        _mm256_set1_pd(v.x),
        _mm256_set1_pd(v.y),
        _mm256_set1_pd(v.z),
    ]
}

/// `(a - b)·x` in each lane, summed as `(x + y) + z` like the scalar passes' dot products.
#[inline]
#[target_feature(enable = "avx2")]
pub fn diff_dot(a: &[__m256d; 3], b: [__m256d; 3], x: &[__m256d; 3]) -> __m256d {
    _mm256_add_pd(
        _mm256_add_pd(
            _mm256_mul_pd(_mm256_sub_pd(a[0], b[0]), x[0]),
            _mm256_mul_pd(_mm256_sub_pd(a[1], b[1]), x[1]),
        ),
        _mm256_mul_pd(_mm256_sub_pd(a[2], b[2]), x[2]),
    )
}

/// The symmetric matrix `[xx, yy, zz, xy, xz, yz]` times `x`, each row summed as
/// `(a + b) + c` like the scalar passes.
#[inline]
#[target_feature(enable = "avx2")]
pub fn sym_times([xx, yy, zz, xy, xz, yz]: [__m256d; 6], x: [__m256d; 3]) -> [__m256d; 3] {
    [
        _mm256_add_pd(
            _mm256_add_pd(_mm256_mul_pd(xx, x[0]), _mm256_mul_pd(xy, x[1])),
            _mm256_mul_pd(xz, x[2]),
        ),
        _mm256_add_pd(
            _mm256_add_pd(_mm256_mul_pd(xy, x[0]), _mm256_mul_pd(yy, x[1])),
            _mm256_mul_pd(yz, x[2]),
        ),
        _mm256_add_pd(
            _mm256_add_pd(_mm256_mul_pd(xz, x[0]), _mm256_mul_pd(yz, x[1])),
            _mm256_mul_pd(zz, x[2]),
        ),
    ]
}
