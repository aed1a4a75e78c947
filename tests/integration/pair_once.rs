//! The water passes and the soil force pass pair-once (`solver::pair_once`): equal to the
//! two-sided passes to round-off particle by particle, the same bytes on 1 and 3
//! threads over many blocks, and how much faster than the two-sided AVX2 passes (a measurement,
//! not a check: `cargo test --release measure_pair_once_passes -- --ignored --nocapture`).
#![cfg(target_arch = "x86_64")]

use crate::common::{soil_records, solver_of, water_continuity_records, water_momentum_records};
use sphpms::bench::{build, SceneType};
use sphpms::math::Vec3;
use sphpms::neighbors::HalfLists;
use sphpms::particles::Kind;
use sphpms::physics::fluid_rates::{self, ContinuityIn, MomentumIn, WaterPass};
use sphpms::physics::fluid_rates_avx2;
use sphpms::physics::gradient_correction_bonet_lok1999::CorrectedPairs;
use sphpms::physics::pair_passes::PairPasses;
use sphpms::physics::soil::rates_packed::{soil_acceleration_packed, SoilPass};
use sphpms::solver::pair_once::{soil_force, water_continuity, water_force};
use sphpms::solver::Solver;
use std::time::Instant;

/// A scene's pass inputs: the force and continuity records (the velocity standing in for the
/// viscosity's), the pass, and its half lists.
struct Inputs {
    mom: Vec<MomentumIn>,
    con: Vec<ContinuityIn>,
    pass: WaterPass<'static>,
    half: HalfLists,
    form: PairPasses,
}

fn inputs(s: &Solver, no_slip: bool) -> Inputs {
    let p = &s.scene.particles;
    let con = water_continuity_records(s);
    let mut half = HalfLists::default();
    half.update(s.lists(), &p.kind);
    Inputs {
        mom: water_momentum_records(s),
        con,
        pass: WaterPass {
            kernel: s.scene.kernel,
            gravity: s.scene.gravity,
            water: s.scene.water.expect("a water scene"),
            wall_ghosts: no_slip,
            correction: CorrectedPairs::None,
        },
        half,
        form: PairPasses::detect(&s.scene.kernel),
    }
}

/// The pair-once passes' accelerations, pair counts and density rates.
fn once(s: &Solver, x: &Inputs) -> (Vec<Vec3>, Vec<u32>, Vec<f64>) {
    let (p, lists) = (&s.scene.particles, s.lists());
    let n = p.len();
    let (mut acc, mut pairs, mut drho) = (vec![Vec3::zeros(); n], vec![0; n], vec![0.0; n]);
    let mut partner = Vec::new();
    let rates = (&mut partner, &mut acc[..], &mut pairs[..]);
    water_force(x.form, &x.pass, &x.mom, lists, &x.half, &p.kind, rates);
    let mut partner = Vec::new();
    let rates = (&mut partner, &mut drho[..]);
    water_continuity(x.form, &x.pass, &x.con, lists, &x.half, &p.kind, rates);
    (acc, pairs, drho)
}

#[test]
fn the_pair_once_passes_give_the_scalar_two_sided_rates() {
    if !std::arch::is_x86_feature_detected!("avx2") {
        eprintln!("this CPU has no AVX2: the pair-once passes do not run");
        return;
    }
    let mut runs = [
        ("dam break", solver_of("dam-break-slab", &[]), false),
        (
            "dam break, no-slip walls",
            solver_of("dam-break-slab", &["walls.0.slip=no-slip"]),
            true,
        ),
        (
            "water box, 5 000",
            build(SceneType::WaterBox, 5000).unwrap(),
            false,
        ),
        (
            "water box, 20 000",
            build(SceneType::WaterBox, 20_000).unwrap(),
            false,
        ),
        (
            "dam break, 20 000",
            build(SceneType::Water, 20_000).unwrap(),
            false,
        ),
    ];
    for (name, s, no_slip) in &mut runs {
        for _ in 0..30 {
            s.step(1.0).unwrap();
        }
        let x = inputs(s, *no_slip);
        let (acc, pairs, drho) = once(s, &x);
        let (p, lists) = (&s.scene.particles, s.lists());
        let (mut worst, mut scale) = ([0.0f64; 2], [0.0f64; 2]);
        for i in (0..p.len()).filter(|&i| p.kind[i] != Kind::Wall) {
            let (a, n) = fluid_rates::water_acceleration(&x.pass, &x.mom, lists, i);
            let d = fluid_rates::water_continuity(&x.pass, &x.con, lists, i);
            assert_eq!(n, pairs[i], "{name}, particle {i}: pairs in the support");
            worst = [
                worst[0].max((d - drho[i]).abs()),
                worst[1].max((a - acc[i]).norm()),
            ];
            scale = [scale[0].max(d.abs()), scale[1].max(a.norm())];
        }
        let (rate, force) = (worst[0] / scale[0], worst[1] / scale[1]);
        assert!(
            rate <= 1e-12 && force <= 1e-12,
            "{name}: pair-once and two-sided differ by {rate:e} (density rate) and {force:e} (acceleration), relative to the largest"
        );
    }
}

/// The soil pair-once force pass's accelerations and pair counts.
fn soil_once(s: &Solver) -> (Vec<Vec3>, Vec<u32>) {
    let (p, lists) = (&s.scene.particles, s.lists());
    let n = p.len();
    let (mom, _) = soil_records(s);
    let pass = soil_pass(s);
    let mut half = HalfLists::default();
    half.update(lists, &p.kind);
    let form = PairPasses::detect(&s.scene.kernel);
    let (mut acc, mut pairs) = (vec![Vec3::zeros(); n], vec![0; n]);
    let mut partner = Vec::new();
    let out = (&mut partner, &mut acc[..], &mut pairs[..]);
    soil_force(form, &pass, &mom, lists, &half, &p.kind, out);
    (acc, pairs)
}

fn soil_pass(s: &Solver) -> SoilPass {
    SoilPass {
        kernel: s.scene.kernel,
        gravity: s.scene.gravity,
        soil: s.scene.soil.expect("a soil scene"),
    }
}

#[test]
fn the_soil_pair_once_force_pass_gives_the_packed_two_sided_rates() {
    if !std::arch::is_x86_feature_detected!("avx2") {
        eprintln!("this CPU has no AVX2: the pair-once passes do not run");
        return;
    }
    for (kind, size) in [
        (SceneType::Soil, 20_000),
        (SceneType::SoilBox, 5000),
        (SceneType::SoilBox, 20_000),
        (SceneType::PlaneSoilBox, 5000),
    ] {
        let mut s = build(kind, size).unwrap();
        for _ in 0..30 {
            s.step(1.0).unwrap();
        }
        let (acc, pairs) = soil_once(&s);
        let (p, lists) = (&s.scene.particles, s.lists());
        let (mom, _) = soil_records(&s);
        let pass = soil_pass(&s);
        let (mut worst, mut scale) = (0.0f64, 0.0f64);
        for i in (0..p.len()).filter(|&i| p.kind[i] != Kind::Wall) {
            let (a, n) = soil_acceleration_packed(&pass, &mom, None, lists, i);
            let name = kind.name();
            assert_eq!(n, pairs[i], "{name}, particle {i}: pairs in the support");
            worst = worst.max((a - acc[i]).norm());
            scale = scale.max(a.norm());
        }
        assert!(
            worst <= 1e-12 * scale,
            "{}: pair-once and two-sided accelerations differ by {:e} of the largest",
            kind.name(),
            worst / scale
        );
    }
}

#[test]
fn the_pair_once_passes_give_the_same_bytes_on_one_and_three_threads() {
    if !std::arch::is_x86_feature_detected!("avx2") {
        eprintln!("this CPU has no AVX2: the pair-once passes do not run");
        return;
    }
    for (kind, size) in [(SceneType::WaterBox, 20_000), (SceneType::Water, 20_000)] {
        let mut s = build(kind, size).unwrap();
        for _ in 0..10 {
            s.step(1.0).unwrap();
        }
        let x = inputs(&s, false);
        let (blocks, phases) = (x.half.bounds().len() - 1, x.half.phases());
        assert!(
            blocks / phases >= 4,
            "{}: {blocks} blocks in {phases} phases, too few for a phase's to run side by side",
            kind.name()
        );
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| once(&s, &x))
        };
        let (a, b) = (on(1), on(3));
        let bits = |v: &[Vec3]| -> Vec<u64> {
            v.iter()
                .flat_map(|x| x.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
                .collect()
        };
        assert_eq!(bits(&a.0), bits(&b.0), "{}: accelerations", kind.name());
        assert_eq!(a.1, b.1, "{}: pair counts", kind.name());
        let drho = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(drho(&a.2), drho(&b.2), "{}: density rates", kind.name());
    }
    for (kind, size) in [(SceneType::SoilBox, 20_000), (SceneType::Soil, 20_000)] {
        let mut s = build(kind, size).unwrap();
        for _ in 0..10 {
            s.step(1.0).unwrap();
        }
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let (acc, pairs) = pool.install(|| soil_once(&s));
            let bits: Vec<u64> = acc
                .iter()
                .flat_map(|a| a.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
                .collect();
            (bits, pairs)
        };
        assert!(
            on(1) == on(3),
            "{}: the rates differ between 1 and 3 threads",
            kind.name()
        );
    }
}

/// Best time (s) of 8 runs of each, alternated.
fn alternate(mut a: impl FnMut(), mut b: impl FnMut()) -> (f64, f64) {
    let (mut ta, mut tb) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..8 {
        let t = Instant::now();
        a();
        ta = ta.min(t.elapsed().as_secs_f64());
        let t = Instant::now();
        b();
        tb = tb.min(t.elapsed().as_secs_f64());
    }
    (ta, tb)
}

#[test]
#[ignore]
fn measure_pair_once_passes() {
    if !is_x86_feature_detected!("avx2") {
        println!("no AVX2: nothing to measure");
        return;
    }
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            for (kind, size) in [
                (SceneType::Water, 200_000),
                (SceneType::WaterBox, 200_000),
                (SceneType::WaterBox, 19_683),
            ] {
                let mut s = build(kind, size).expect("bench scene");
                for _ in 0..2 {
                    s.step(1.0).expect("stable");
                }
                measure(&s, threads);
            }
            for kind in [SceneType::Soil, SceneType::SoilBox] {
                let mut s = build(kind, 200_000).expect("bench scene");
                for _ in 0..2 {
                    s.step(1.0).expect("stable");
                }
                measure_soil(&s, threads);
            }
        });
    }
}

/// Times the two-sided AVX2 passes (a parallel loop over the particles, as the solver ran them)
/// against the pair-once ones and prints a line per pass.
fn measure(s: &Solver, threads: usize) {
    let (p, lists) = (&s.scene.particles, s.lists());
    let n = p.len();
    let x = inputs(s, false);
    let moving = |i: usize| p.kind[i] != Kind::Wall;
    let shape = (threads, x.half.bounds().len() - 1, x.half.phases());
    time_force(
        s,
        shape,
        "force",
        |i| unsafe { fluid_rates_avx2::water_acceleration(&x.pass, &x.mom, None, lists, i) }.0,
        |rates| water_force(x.form, &x.pass, &x.mom, lists, &x.half, &p.kind, rates),
    );
    let (mut two, mut drho) = (vec![0.0; n], vec![0.0; n]);
    let mut partner = Vec::new();
    let (t2, t1) = alternate(
        || {
            sphpms::parallel::par_map(&mut two, |i| {
                if moving(i) {
                    unsafe { fluid_rates_avx2::water_continuity(&x.pass, &x.con, lists, i) }
                } else {
                    0.0
                }
            })
        },
        || {
            let rates = (&mut partner, &mut drho[..]);
            water_continuity(x.form, &x.pass, &x.con, lists, &x.half, &p.kind, rates)
        },
    );
    let diff = (0..n).map(|i| (two[i] - drho[i]).abs()).fold(0.0, f64::max);
    let scale = two.iter().map(|x| x.abs()).fold(0.0, f64::max);
    report(s, shape, "continuity", (t2, t1), diff / scale);
}

/// The force pass's line of [`measure`]: the two-sided pass `two_sided(i)` over the moving
/// particles in a parallel loop, against the pair-once pass `once(rates)`.
fn time_force(
    s: &Solver,
    shape: (usize, usize, usize),
    pass: &str,
    two_sided: impl Fn(usize) -> Vec3 + Sync + Send,
    mut once: impl FnMut((&mut Vec<[f64; 4]>, &mut [Vec3], &mut [u32])),
) {
    let p = &s.scene.particles;
    let n = p.len();
    let moving = |i: usize| p.kind[i] != Kind::Wall;
    let (mut two, mut acc, mut pairs) =
        (vec![Vec3::zeros(); n], vec![Vec3::zeros(); n], vec![0; n]);
    let mut partner = Vec::new();
    let (t2, t1) = alternate(
        || {
            sphpms::parallel::par_map(&mut two, |i| {
                if moving(i) {
                    two_sided(i)
                } else {
                    Vec3::zeros()
                }
            })
        },
        || once((&mut partner, &mut acc[..], &mut pairs[..])),
    );
    let diff = (0..n)
        .filter(|&i| moving(i))
        .map(|i| (two[i] - acc[i]).norm())
        .fold(0.0, f64::max);
    let scale = (0..n)
        .filter(|&i| moving(i))
        .map(|i| two[i].norm())
        .fold(0.0, f64::max);
    report(s, shape, pass, (t2, t1), diff / scale);
}

fn report(
    s: &Solver,
    (threads, blocks, phases): (usize, usize, usize),
    pass: &str,
    (t2, t1): (f64, f64),
    rel: f64,
) {
    println!(
        "{} particles, {threads} thread(s), {blocks} blocks in {phases} phases, best of 8: {pass} pass two-sided {:.1} ms, \
         pair-once {:.1} ms, ratio {:.2}; largest difference {rel:.1e} of the largest value",
        s.scene.particles.len(),
        t2 * 1e3,
        t1 * 1e3,
        t2 / t1
    );
}

/// [`measure`] for the soil force pass.
fn measure_soil(s: &Solver, threads: usize) {
    use sphpms::physics::soil::rates_avx2;
    let (p, lists) = (&s.scene.particles, s.lists());
    let (mom, _) = soil_records(s);
    let pass = soil_pass(s);
    let mut half = HalfLists::default();
    half.update(lists, &p.kind);
    let form = PairPasses::detect(&s.scene.kernel);
    let shape = (threads, half.bounds().len() - 1, half.phases());
    time_force(
        s,
        shape,
        "soil force",
        |i| unsafe { rates_avx2::soil_acceleration(&pass, &mom, None, lists, i) }.0,
        |rates| soil_force(form, &pass, &mom, lists, &half, &p.kind, rates),
    );
}
