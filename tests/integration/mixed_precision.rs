//! Is a mixed-precision water force pass worth offering (issue: each pair computed once, its
//! optional point)? A prototype of `fluid_rates_avx2::water_acceleration` with the pair terms in
//! single precision, eight neighbours per AVX2 instruction where the double pass takes four, the
//! records half as wide, and each particle's sums accumulated in double; timed against the
//! double pass in the same process on the `bench` command's water dam break, one thread, the two
//! alternated. A measurement, not a check: `cargo test --release
//! measure_mixed_precision_pair_passes -- --ignored --nocapture`.
#![cfg(target_arch = "x86_64")]

use crate::common::{soil_records, water_momentum_records};
use sphpms::bench::{build, SceneType};
use sphpms::neighbors::verlet_list::INDEX_MASK;
use sphpms::neighbors::VerletLists;
use sphpms::particles::Kind;
use sphpms::physics::fluid_rates::{MomentumIn, WaterPass};
use sphpms::physics::fluid_rates_avx2::water_acceleration;
use sphpms::physics::gradient_correction_bonet_lok1999::CorrectedPairs;
use sphpms::physics::soil::rates_avx2::{soil_acceleration, soil_continuity};
use sphpms::physics::soil::rates_packed::SoilPass;
use std::arch::x86_64::*;
use std::time::Instant;

/// What the single-precision pass reads of a particle: [`MomentumIn`] in `f32`, padded to 12.
#[derive(Clone, Copy, Default)]
#[repr(C)]
struct Record32 {
    pos: [f32; 3],
    visc_vel: [f32; 3],
    rho: f32,
    mass: f32,
    p_rho2: f32,
    sound: f32,
    wall: f32,
    _pad: f32,
}

impl From<&MomentumIn> for Record32 {
    fn from(r: &MomentumIn) -> Self {
        Self {
            pos: [r.pos.x as f32, r.pos.y as f32, r.pos.z as f32],
            visc_vel: [
                r.visc_vel.x as f32,
                r.visc_vel.y as f32,
                r.visc_vel.z as f32,
            ],
            rho: r.rho as f32,
            mass: r.mass as f32,
            p_rho2: r.p_rho2 as f32,
            sound: r.sound as f32,
            wall: r.wall as f32,
            _pad: 0.0,
        }
    }
}

/// The eight `f32` lanes of `v` added into four `f64` accumulators.
#[inline]
#[target_feature(enable = "avx2")]
fn add_wide(acc: __m256d, v: __m256) -> __m256d {
    let lo = _mm256_cvtps_pd(_mm256_castps256_ps128(v));
    let hi = _mm256_cvtps_pd(_mm256_extractf128_ps::<1>(v));
    _mm256_add_pd(acc, _mm256_add_pd(lo, hi))
}

/// What every single-precision pass computes of eight listed neighbours (as `avx2_quad::quad`
/// does of four in double): the records' offsets, `x_ij`, `r`, the support mask and the cubic
/// spline's `F = (dW/dr) / r`.
struct Oct {
    off: __m256i,
    x: [__m256; 3],
    r: __m256,
    inside: __m256,
    count: u32,
    f: __m256,
}

/// The constants of a pass over particle `i`'s list.
struct Reach8 {
    xi: [__m256; 3],
    r2max: __m256,
    inv_h: __m256,
    alpha: __m256,
    ih2: __m256,
}

impl Reach8 {
    #[target_feature(enable = "avx2")]
    fn new(v: &sphpms::kernels::Kernel, lists: &VerletLists, pos: &[f32; 3]) -> Self {
        let (alpha, inv_h) = v.cubic().expect("cubic spline");
        let s1 = _mm256_set1_ps;
        Self {
            xi: [s1(pos[0]), s1(pos[1]), s1(pos[2])],
            r2max: s1(lists.radius2() as f32),
            inv_h: s1(inv_h as f32),
            alpha: s1(alpha as f32),
            ih2: s1((inv_h * inv_h) as f32),
        }
    }
}

/// The chunk of up to eight list entries of particle `i` over the records at `base` of `stride`
/// `f32` (position first); `None` if none is inside the support.
///
/// # Safety
/// The entries index records of `base`.
#[target_feature(enable = "avx2")]
unsafe fn oct(c: &Reach8, base: *const f32, stride: i32, chunk: &[u32], i: usize) -> Option<Oct> {
    let mut e = [i as u32; 8];
    e[..chunk.len()].copy_from_slice(chunk);
    let m = |k: usize| (e[k] & INDEX_MASK) as i32;
    let idx = _mm256_set_epi32(m(7), m(6), m(5), m(4), m(3), m(2), m(1), m(0));
    let off = _mm256_mullo_epi32(idx, _mm256_set1_epi32(stride));
    let g = |field: usize| unsafe { _mm256_i32gather_ps::<4>(base.add(field), off) };
    let x = [
        _mm256_sub_ps(c.xi[0], g(0)),
        _mm256_sub_ps(c.xi[1], g(1)),
        _mm256_sub_ps(c.xi[2], g(2)),
    ];
    let r2 = _mm256_add_ps(
        _mm256_add_ps(_mm256_mul_ps(x[0], x[0]), _mm256_mul_ps(x[1], x[1])),
        _mm256_mul_ps(x[2], x[2]),
    );
    let valid = _mm256_castsi256_ps(_mm256_cmpgt_epi32(
        _mm256_set1_epi32(chunk.len() as i32),
        _mm256_set_epi32(7, 6, 5, 4, 3, 2, 1, 0),
    ));
    let inside = _mm256_and_ps(_mm256_cmp_ps::<_CMP_LT_OQ>(r2, c.r2max), valid);
    let bits = _mm256_movemask_ps(inside);
    if bits == 0 {
        return None;
    }
    let s1 = _mm256_set1_ps;
    let r = _mm256_sqrt_ps(r2);
    let s = _mm256_mul_ps(r, c.inv_h);
    let inner = _mm256_mul_ps(
        _mm256_mul_ps(c.alpha, _mm256_add_ps(s1(-3.0), _mm256_mul_ps(s1(2.25), s))),
        c.ih2,
    );
    let t = _mm256_sub_ps(s1(2.0), s);
    let outer = _mm256_div_ps(
        _mm256_mul_ps(
            _mm256_mul_ps(_mm256_mul_ps(s1(-0.75), c.alpha), t),
            _mm256_mul_ps(t, c.ih2),
        ),
        s,
    );
    let f = _mm256_blendv_ps(
        _mm256_and_ps(outer, _mm256_cmp_ps::<_CMP_LT_OQ>(s, s1(2.0))),
        inner,
        _mm256_cmp_ps::<_CMP_LT_OQ>(s, s1(1.0)),
    );
    Some(Oct {
        off,
        x,
        r,
        inside,
        count: bits.count_ones(),
        f,
    })
}

/// The four lanes' sum.
#[target_feature(enable = "avx2")]
fn lanes(a: __m256d) -> f64 {
    let mut b = [0.0; 4];
    unsafe { _mm256_storeu_pd(b.as_mut_ptr(), a) };
    (b[0] + b[1]) + (b[2] + b[3])
}

/// `water_acceleration`'s equations (no periodic images, no gradient correction) over eight
/// neighbours at a time in `f32`, the sums in `f64`; gravity left out.
///
/// # Safety
/// AVX2, and `rec` holds every index the lists name.
#[target_feature(enable = "avx2")]
unsafe fn water_acceleration_f32(
    v: &WaterPass,
    rec: &[Record32],
    lists: &VerletLists,
    i: usize,
) -> ([f64; 3], u32) {
    const STRIDE: i32 = (std::mem::size_of::<Record32>() / 4) as i32;
    let w = &v.water;
    let ri = &rec[i];
    let c = Reach8::new(&v.kernel, lists, &ri.pos);
    let base = rec.as_ptr() as *const f32;
    let s1 = _mm256_set1_ps;
    let vi = ri.visc_vel.map(|x| _mm256_set1_ps(x));
    let h = v.kernel.h as f32;
    let (rhoi, pi_term, ci) = (s1(ri.rho), s1(ri.p_rho2), s1(ri.sound));
    let (vh, eps, half) = (s1(h), s1(0.01 * h * h), s1(0.5));
    let (alpha, beta) = (s1(w.alpha as f32), s1(w.beta as f32));
    let zero = _mm256_setzero_ps();
    let mut a = [_mm256_setzero_pd(); 3];
    let mut pairs = 0;
    for chunk in lists.list(i).chunks(8) {
        let Some(q) = (unsafe { oct(&c, base, STRIDE, chunk, i) }) else {
            continue;
        };
        pairs += q.count;
        let g = |field: usize| unsafe { _mm256_i32gather_ps::<4>(base.add(field), q.off) };
        let (rhoj, massj) = (g(6), g(7));
        let mut coef = _mm256_add_ps(pi_term, g(8));
        let vx = dot_diff(&vi, [g(3), g(4), g(5)], &q.x);
        let mut viscous = _mm256_and_ps(q.inside, _mm256_cmp_ps::<_CMP_LT_OQ>(vx, zero));
        if !v.wall_ghosts {
            viscous = _mm256_andnot_ps(_mm256_cmp_ps::<_CMP_GT_OQ>(g(10), zero), viscous);
        }
        if _mm256_movemask_ps(viscous) != 0 {
            let mu = _mm256_div_ps(
                _mm256_mul_ps(vh, vx),
                _mm256_add_ps(_mm256_mul_ps(q.r, q.r), eps),
            );
            let c_mean = _mm256_mul_ps(half, _mm256_add_ps(ci, g(9)));
            let rho_mean = _mm256_mul_ps(half, _mm256_add_ps(rhoi, rhoj));
            let pi = _mm256_div_ps(
                _mm256_add_ps(
                    _mm256_mul_ps(_mm256_mul_ps(_mm256_sub_ps(zero, alpha), c_mean), mu),
                    _mm256_mul_ps(_mm256_mul_ps(beta, mu), mu),
                ),
                rho_mean,
            );
            coef = _mm256_add_ps(coef, _mm256_and_ps(pi, viscous));
        }
        let k = _mm256_and_ps(_mm256_mul_ps(_mm256_mul_ps(massj, coef), q.f), q.inside);
        for (ad, xd) in a.iter_mut().zip(q.x) {
            *ad = add_wide(*ad, _mm256_sub_ps(zero, _mm256_mul_ps(xd, k)));
        }
    }
    ([lanes(a[0]), lanes(a[1]), lanes(a[2])], pairs)
}

/// `(a - b)·x` in each lane.
#[inline]
#[target_feature(enable = "avx2")]
fn dot_diff(a: &[__m256; 3], b: [__m256; 3], x: &[__m256; 3]) -> __m256 {
    _mm256_add_ps(
        _mm256_add_ps(
            _mm256_mul_ps(_mm256_sub_ps(a[0], b[0]), x[0]),
            _mm256_mul_ps(_mm256_sub_ps(a[1], b[1]), x[1]),
        ),
        _mm256_mul_ps(_mm256_sub_ps(a[2], b[2]), x[2]),
    )
}

/// What the single-precision soil force pass reads: [`SoilMomentumIn`] in `f32`, padded to 16.
#[derive(Clone, Copy, Default)]
#[repr(C)]
struct SoilMomentum32 {
    pos: [f32; 3],
    visc_vel: [f32; 3],
    rho: f32,
    mass: f32,
    s: [f32; 6],
    _pad: [f32; 2],
}

/// What the single-precision soil continuity pass reads: [`SoilContinuityIn`] in `f32`, padded
/// to 12.
#[derive(Clone, Copy, Default)]
#[repr(C)]
struct SoilContinuity32 {
    pos: [f32; 3],
    vel: [f32; 3],
    l_vel: [f32; 3],
    mass: f32,
    volume: f32,
    _pad: f32,
}

fn f3(v: &sphpms::math::Vec3) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// `rates_avx2::soil_acceleration`'s equations over eight neighbours at a time in `f32`, the
/// sums in `f64`; gravity left out.
///
/// # Safety
/// AVX2, and `rec` holds every index the lists name.
#[target_feature(enable = "avx2")]
unsafe fn soil_acceleration_f32(
    v: &SoilPass,
    rec: &[SoilMomentum32],
    lists: &VerletLists,
    i: usize,
) -> ([f64; 3], u32) {
    const STRIDE: i32 = (std::mem::size_of::<SoilMomentum32>() / 4) as i32;
    let s = &v.soil;
    let ri = &rec[i];
    let c = Reach8::new(&v.kernel, lists, &ri.pos);
    let base = rec.as_ptr() as *const f32;
    let s1 = _mm256_set1_ps;
    let (add, sub, mul) = (_mm256_add_ps, _mm256_sub_ps, _mm256_mul_ps);
    let vi = ri.visc_vel.map(|x| _mm256_set1_ps(x));
    let si = ri.s.map(|x| _mm256_set1_ps(x));
    let rhoi = s1(ri.rho);
    let h = v.kernel.h as f32;
    let (vh, eps, half) = (s1(h), s1(0.01 * h * h), s1(0.5));
    let (alpha_c, beta) = (s1((-s.alpha * s.wave_speed) as f32), s1(s.beta as f32));
    let zero = _mm256_setzero_ps();
    let mut a = [_mm256_setzero_pd(); 3];
    let mut pairs = 0;
    for chunk in lists.list(i).chunks(8) {
        let Some(q) = (unsafe { oct(&c, base, STRIDE, chunk, i) }) else {
            continue;
        };
        pairs += q.count;
        let g = |field: usize| unsafe { _mm256_i32gather_ps::<4>(base.add(field), q.off) };
        let x = q.x;
        let vx = dot_diff(&vi, [g(3), g(4), g(5)], &x);
        let viscous = _mm256_and_ps(q.inside, _mm256_cmp_ps::<_CMP_LT_OQ>(vx, zero));
        let pi = if _mm256_movemask_ps(viscous) != 0 {
            let mu = _mm256_div_ps(mul(vh, vx), add(mul(q.r, q.r), eps));
            let rho_mean = mul(half, add(rhoi, g(6)));
            let pi = _mm256_div_ps(add(mul(alpha_c, mu), mul(mul(beta, mu), mu)), rho_mean);
            _mm256_and_ps(pi, viscous)
        } else {
            zero
        };
        let sj = |k: usize| add(si[k], g(8 + k));
        let (xx, yy, zz) = (sub(sj(0), pi), sub(sj(1), pi), sub(sj(2), pi));
        let (xy, xz, yz) = (sj(3), sj(4), sj(5));
        let t = [
            add(add(mul(xx, x[0]), mul(xy, x[1])), mul(xz, x[2])),
            add(add(mul(xy, x[0]), mul(yy, x[1])), mul(yz, x[2])),
            add(add(mul(xz, x[0]), mul(yz, x[1])), mul(zz, x[2])),
        ];
        let k = _mm256_and_ps(mul(g(7), q.f), q.inside);
        for d in 0..3 {
            a[d] = add_wide(a[d], mul(t[d], k));
        }
    }
    ([lanes(a[0]), lanes(a[1]), lanes(a[2])], pairs)
}

/// `rates_avx2::soil_continuity`'s equations over eight neighbours at a time in `f32`, the sums
/// in `f64`: `(Dρ/Dt, L)` with `L` row by row.
///
/// # Safety
/// AVX2, and `rec` holds every index the lists name.
#[target_feature(enable = "avx2")]
unsafe fn soil_continuity_f32(
    v: &SoilPass,
    rec: &[SoilContinuity32],
    lists: &VerletLists,
    i: usize,
) -> (f64, [f64; 9]) {
    const STRIDE: i32 = (std::mem::size_of::<SoilContinuity32>() / 4) as i32;
    let ri = &rec[i];
    let c = Reach8::new(&v.kernel, lists, &ri.pos);
    let base = rec.as_ptr() as *const f32;
    let (sub, mul) = (_mm256_sub_ps, _mm256_mul_ps);
    let vi = ri.vel.map(|x| _mm256_set1_ps(x));
    let mut drho = _mm256_setzero_pd();
    let mut l = [_mm256_setzero_pd(); 9];
    for chunk in lists.list(i).chunks(8) {
        let Some(q) = (unsafe { oct(&c, base, STRIDE, chunk, i) }) else {
            continue;
        };
        let g = |field: usize| unsafe { _mm256_i32gather_ps::<4>(base.add(field), q.off) };
        let x = q.x;
        let dot = dot_diff(&vi, [g(3), g(4), g(5)], &x);
        let f = _mm256_and_ps(q.f, q.inside);
        drho = add_wide(drho, mul(mul(g(9), f), dot));
        let k = mul(g(10), f);
        for a in 0..3 {
            let dv = mul(sub(g(6 + a), vi[a]), k);
            for b in 0..3 {
                l[3 * a + b] = add_wide(l[3 * a + b], mul(dv, x[b]));
            }
        }
    }
    (lanes(drho), l.map(|lane| lanes(lane)))
}

/// Best time (s) of `reps` runs of `pass` over `moving`, alternated with `other`'s.
fn alternate(reps: usize, mut pass: impl FnMut(), mut other: impl FnMut()) -> (f64, f64) {
    let (mut a, mut b) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..reps {
        let t = Instant::now();
        pass();
        a = a.min(t.elapsed().as_secs_f64());
        let t = Instant::now();
        other();
        b = b.min(t.elapsed().as_secs_f64());
    }
    (a, b)
}

/// Largest difference of two fields over `moving`, and the largest magnitude of the first.
fn worst<const N: usize>(moving: &[usize], a: &[[f64; N]], b: &[[f64; N]]) -> (f64, f64) {
    let norm = |x: &[f64; N]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut diff = [0.0; N];
    moving.iter().fold((0.0, 0.0), |(d, m), &i| {
        for k in 0..N {
            diff[k] = a[i][k] - b[i][k];
        }
        (f64::max(d, norm(&diff)), f64::max(m, norm(&a[i])))
    })
}

#[test]
#[ignore]
fn measure_mixed_precision_pair_passes() {
    if !is_x86_feature_detected!("avx2") {
        println!("no AVX2: nothing to measure");
        return;
    }
    for size in [20_000, 200_000] {
        let mut s = build(SceneType::Water, size).expect("bench scene");
        for _ in 0..2 {
            s.step(1.0).expect("stable");
        }
        let (p, lists) = (&s.scene.particles, s.lists());
        assert!(
            lists.shifts().is_none(),
            "the prototype has no periodic images"
        );
        let water = s.scene.water.expect("a water scene");
        let pass = WaterPass {
            kernel: s.scene.kernel,
            gravity: s.scene.gravity,
            water,
            wall_ghosts: true,
            correction: CorrectedPairs::None,
        };
        let rec64 = water_momentum_records(&s);
        let rec32: Vec<Record32> = rec64.iter().map(Record32::from).collect();
        let moving: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] != Kind::Wall).collect();
        let gravity = pass.gravity;
        compare(
            "water dam break",
            "force",
            &moving,
            p.len(),
            |i| {
                let a = unsafe { water_acceleration(&pass, &rec64, None, lists, i) }.0 - gravity;
                [a.x, a.y, a.z]
            },
            |i| unsafe { water_acceleration_f32(&pass, &rec32, lists, i) }.0,
        );

        let mut s = build(SceneType::Soil, size).expect("bench scene");
        for _ in 0..2 {
            s.step(1.0).expect("stable");
        }
        let (p, lists) = (&s.scene.particles, s.lists());
        assert!(
            lists.shifts().is_none(),
            "the prototype has no periodic images"
        );
        let pass = SoilPass {
            kernel: s.scene.kernel,
            gravity: s.scene.gravity,
            soil: s.scene.soil.expect("a soil scene"),
        };
        let n = p.len();
        let (m64, c64) = soil_records(&s);
        let m32: Vec<SoilMomentum32> = m64
            .iter()
            .map(|r| SoilMomentum32 {
                pos: f3(&r.pos),
                visc_vel: f3(&r.visc_vel),
                rho: r.rho as f32,
                mass: r.mass as f32,
                s: r.s.map(|x| x as f32),
                _pad: [0.0; 2],
            })
            .collect();
        let c32: Vec<SoilContinuity32> = c64
            .iter()
            .map(|r| SoilContinuity32 {
                pos: f3(&r.pos),
                vel: f3(&r.vel),
                l_vel: f3(&r.l_vel),
                mass: r.mass as f32,
                volume: r.volume as f32,
                _pad: 0.0,
            })
            .collect();
        let moving: Vec<usize> = (0..n).filter(|&i| p.kind[i] != Kind::Wall).collect();
        let gravity = pass.gravity;
        compare(
            "soil block",
            "force",
            &moving,
            n,
            |i| {
                let a = unsafe { soil_acceleration(&pass, &m64, None, lists, i) }.0 - gravity;
                [a.x, a.y, a.z]
            },
            |i| unsafe { soil_acceleration_f32(&pass, &m32, lists, i) }.0,
        );
        compare(
            "soil block",
            "continuity",
            &moving,
            n,
            |i| {
                let (d, l) = unsafe { soil_continuity(&pass, &c64, lists, i) };
                let mut out = [d; 10];
                for k in 0..9 {
                    out[1 + k] = l[(k / 3, k % 3)];
                }
                out
            },
            |i| {
                let (d, l) = unsafe { soil_continuity_f32(&pass, &c32, lists, i) };
                let mut out = [d; 10];
                out[1..].copy_from_slice(&l);
                out
            },
        );
    }
}

/// Times the pass `double` and its single-precision form `mixed` over `moving` (best of 8,
/// alternated) and prints the line of [`report`].
fn compare<const N: usize>(
    scene: &str,
    pass: &str,
    moving: &[usize],
    n: usize,
    double: impl Fn(usize) -> [f64; N],
    mixed: impl Fn(usize) -> [f64; N],
) {
    let (mut a, mut b) = (vec![[0.0; N]; n], vec![[0.0; N]; n]);
    let (t64, t32) = alternate(
        8,
        || moving.iter().for_each(|&i| a[i] = double(i)),
        || moving.iter().for_each(|&i| b[i] = mixed(i)),
    );
    report(scene, n, pass, (t64, t32), worst(moving, &a, &b));
}

/// One line of the measurement: the pass's best times in double and mixed precision, their
/// ratio, and the largest difference against the largest magnitude of the double pass's output.
fn report(scene: &str, n: usize, pass: &str, (t64, t32): (f64, f64), (diff, scale): (f64, f64)) {
    println!(
        "{scene}, {n} particles, one thread, best of 8: {pass} pass double {:.1} ms, mixed \
         {:.1} ms, ratio {:.2}; largest difference {diff:.2e} ({:.1e} of the largest value)",
        t64 * 1e3,
        t32 * 1e3,
        t64 / t32,
        diff / scale
    );
}
