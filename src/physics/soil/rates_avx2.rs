//! The fast soil passes of `rates_packed` four neighbours at a time with AVX2, as
//! `fluid_rates_avx2` does for water: the neighbours' records loaded side by side, the support and
//! Monaghan's approaching pairs as masks, each particle's sums in four lanes added at the end.
//! The same equations summed in another order: equal to round-off (the test `simd` compares
//! them particle by particle). `pair_passes::PairPasses` chooses them on a CPU with AVX2 and
//! with the cubic spline, on every thread alike.

use super::rates_packed::{SoilContinuityIn, SoilMomentumIn, SoilPass};
use crate::math::{Mat3, Real, Vec3};
use crate::neighbors::VerletLists;
use crate::physics::avx2_quad::{diff_dot, entries, quad, splat3, sum, sym_times, Quad, Reach};
use crate::physics::gradient_correction_avx2::corrected_direction;
use crate::physics::gradient_correction_bonet_lok1999::PairCorrection;
use std::arch::x86_64::*;

#[inline]
#[target_feature(enable = "avx2")]
fn mul(a: __m256d, b: __m256d) -> __m256d {
    _mm256_mul_pd(a, b)
}

#[inline]
#[target_feature(enable = "avx2")]
fn add(a: __m256d, b: __m256d) -> __m256d {
    _mm256_add_pd(a, b)
}

#[inline]
#[target_feature(enable = "avx2")]
fn sub(a: __m256d, b: __m256d) -> __m256d {
    _mm256_sub_pd(a, b)
}

/// [`super::rates_packed::soil_continuity_packed`] of particle `i` over Verlet lists.
///
/// # Safety
/// The CPU must have AVX2, and `rec` must hold every index the lists name (the loads read
/// `rec` through a raw pointer: `SoilContinuityIn` is 11 `f64` in a fixed order, `repr(C)`).
#[target_feature(enable = "avx2")]
pub unsafe fn soil_continuity(
    v: &SoilPass,
    rec: &[SoilContinuityIn],
    lists: &VerletLists,
    i: usize,
) -> (Real, Mat3) {
    const STRIDE: usize = std::mem::size_of::<SoilContinuityIn>() / 8;
    const _: () = assert!(STRIDE == 11);
    let ri = &rec[i];
    let c = Reach::new(&v.kernel, lists, &ri.pos);
    let base = rec.as_ptr() as *const f64;
    let vi = splat3(&ri.vel);
    let zero = _mm256_setzero_pd();
    let mut drho = zero;
    let mut l = [zero; 9];
    for chunk in lists.list(i).chunks(4) {
        let Some(q) = (unsafe { quad(&c, base, STRIDE, &entries(chunk, i), chunk.len()) }) else {
            continue;
        };
        let x = [q.dx, q.dy, q.dz];
        // Fields 3-5 the velocity, 6-8 the gradient's velocity, 9 the mass, 10 the volume.
        let [vx, vy, vz, lx] = unsafe { q.fields(3) };
        let [ly, lz, mass, volume] = unsafe { q.fields(7) };
        let dot = diff_dot(&vi, [vx, vy, vz], &x);
        let f = _mm256_and_pd(q.f, q.inside);
        drho = add(drho, mul(mul(mass, f), dot));
        let k = mul(volume, f);
        let lv = [lx, ly, lz];
        for a in 0..3 {
            let dv = mul(sub(lv[a], vi[a]), k);
            for b in 0..3 {
                l[3 * a + b] = add(l[3 * a + b], mul(dv, x[b]));
            }
        }
    }
    let mut out = [0.0; 9];
    for (o, lane) in out.iter_mut().zip(l) {
        *o = sum(lane);
    }
    (sum(drho), Mat3::from_row_slice(&out))
}

/// What the soil force pass holds of particle `i` for its pairs.
pub(crate) struct ForceOf {
    vi: [__m256d; 3],
    si: [__m256d; 6],
    rhoi: __m256d,
    vh: __m256d,
    eps: __m256d,
    half: __m256d,
    alpha_c: __m256d,
    beta: __m256d,
}

impl ForceOf {
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(crate) fn new(v: &SoilPass, ri: &SoilMomentumIn) -> Self {
        let (s, h) = (&v.soil, v.kernel.h);
        Self {
            vi: splat3(&ri.visc_vel),
            si: ri.s.map(|e| _mm256_set1_pd(e)),
            rhoi: _mm256_set1_pd(ri.rho),
            vh: _mm256_set1_pd(h),
            eps: _mm256_set1_pd(0.01 * h * h),
            half: _mm256_set1_pd(0.5),
            alpha_c: _mm256_set1_pd(-s.alpha * s.wave_speed),
            beta: _mm256_set1_pd(s.beta),
        }
    }

    /// The pairs' `(S_ij − Π_ij) x_ij` (Monaghan's Π for approaching pairs,
    /// `viscosity::monaghan_pi`) and the neighbours' masses.
    ///
    /// # Safety
    /// `q`'s records must be `SoilMomentumIn` (14 `f64`).
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(crate) unsafe fn pair(&self, q: &Quad) -> ([__m256d; 3], __m256d) {
        unsafe { self.pair_along(q, [q.dx, q.dy, q.dz]) }
    }

    /// [`ForceOf::pair`] with `(S_ij − Π_ij) g` for the direction `g` (the corrected `x_ij`).
    ///
    /// # Safety
    /// As [`ForceOf::pair`].
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(crate) unsafe fn pair_along(&self, q: &Quad, g: [__m256d; 3]) -> ([__m256d; 3], __m256d) {
        let x = [q.dx, q.dy, q.dz];
        let zero = _mm256_setzero_pd();
        // Fields 3-5 the velocity, 6 ρ, 7 the mass, 8-13 σ/ρ².
        let [vjx, vjy, vjz, rhoj] = unsafe { q.fields(3) };
        let [mass, s0, s1, s2] = unsafe { q.fields(7) };
        let [_, s3, s4, s5] = unsafe { q.fields(10) };
        let sjs = [s0, s1, s2, s3, s4, s5];
        let vx = diff_dot(&self.vi, [vjx, vjy, vjz], &x);
        let viscous = _mm256_and_pd(q.inside, _mm256_cmp_pd::<_CMP_LT_OQ>(vx, zero));
        let pi = if _mm256_movemask_pd(viscous) != 0 {
            let mu = _mm256_div_pd(mul(self.vh, vx), add(mul(q.r, q.r), self.eps));
            let rho_mean = mul(self.half, add(self.rhoi, rhoj));
            let pi = _mm256_div_pd(
                add(mul(self.alpha_c, mu), mul(mul(self.beta, mu), mu)),
                rho_mean,
            );
            _mm256_and_pd(pi, viscous)
        } else {
            zero
        };
        let sj = |k: usize| add(self.si[k], sjs[k]);
        let (xx, yy, zz) = (sub(sj(0), pi), sub(sj(1), pi), sub(sj(2), pi));
        let (xy, xz, yz) = (sj(3), sj(4), sj(5));
        (sym_times([xx, yy, zz, xy, xz, yz], g), mass)
    }
}

/// [`super::rates_packed::soil_acceleration_packed`] of particle `i` over Verlet lists,
/// with the gradient correction on every pair if `corrected` holds the particles' records.
///
/// # Safety
/// As [`soil_continuity`], for `SoilMomentumIn` (14 `f64`, `repr(C)`), and `corrected` as
/// long as `rec`.
#[target_feature(enable = "avx2")]
pub unsafe fn soil_acceleration(
    v: &SoilPass,
    rec: &[SoilMomentumIn],
    corrected: Option<&[PairCorrection]>,
    lists: &VerletLists,
    i: usize,
) -> (Vec3, u32) {
    const STRIDE: usize = std::mem::size_of::<SoilMomentumIn>() / 8;
    const _: () = assert!(STRIDE == 14);
    let ri = &rec[i];
    let c = Reach::new(&v.kernel, lists, &ri.pos);
    let base = rec.as_ptr() as *const f64;
    let of = ForceOf::new(v, ri);
    let correction = corrected.map(|l| {
        debug_assert_eq!(l.len(), rec.len());
        (l.as_ptr() as *const f64, l[i].l.map(|e| _mm256_set1_pd(e)))
    });
    let zero = _mm256_setzero_pd();
    let mut a = [zero; 3];
    let mut pairs = 0;
    for chunk in lists.list(i).chunks(4) {
        let e = entries(chunk, i);
        let Some(q) = (unsafe { quad(&c, base, STRIDE, &e, chunk.len()) }) else {
            continue;
        };
        pairs += q.count;
        let (t, mass) = match &correction {
            None => unsafe { of.pair(&q) },
            Some((corr, li)) => unsafe {
                of.pair_along(&q, corrected_direction(&q, *corr, &e, li))
            },
        };
        let k = _mm256_and_pd(mul(mass, q.f), q.inside);
        for d in 0..3 {
            a[d] = add(a[d], mul(t[d], k));
        }
    }
    (
        Vec3::new(sum(a[0]), sum(a[1]), sum(a[2])) + v.gravity,
        pairs,
    )
}
