#![cfg(target_arch = "x86_64")]
//! The AVX2 continuity pass (`physics::fluid_rates_avx2`) gives the scalar pass's density rates
//! to round-off, particle by particle: a dam break (walls, a periodic z axis, moving water)
//! after 30 steps, and the bench's periodic water box in its shear flow.
use super::common::scenario_path;
use sphpms::bench::{self, SceneType};
use sphpms::particles::Kind;
use sphpms::physics::fluid_rates::{water_continuity, ContinuityIn, WaterPass};
use sphpms::scenario::{self, Scene};
use sphpms::solver::Solver;

/// The largest difference between the two passes over the medium and body particles, and the
/// largest rate.
fn compare(s: &Solver) -> (f64, f64) {
    let p = &s.scene.particles;
    let rec: Vec<ContinuityIn> = (0..p.len())
        .map(|i| ContinuityIn {
            pos: p.pos[i],
            vel: p.vel[i],
            mass: p.mass[i],
            rho: p.rho[i],
            volume: p.mass[i] / p.rho[i],
            medium: (p.kind[i] == Kind::Medium) as u8 as f64,
        })
        .collect();
    let pass = WaterPass {
        kernel: s.scene.kernel,
        gravity: s.scene.gravity,
        water: s.scene.water.unwrap(),
        wall_ghosts: false,
        correction: &[],
    };
    let lists = s.lists().unwrap();
    let (mut worst, mut scale) = (0.0f64, 0.0f64);
    for i in (0..p.len()).filter(|&i| p.kind[i] != Kind::Wall) {
        let a = water_continuity(&pass, &rec, lists, i);
        // SAFETY: the caller checked for AVX2; `rec` covers every particle.
        let b =
            unsafe { sphpms::physics::fluid_rates_avx2::water_continuity(&pass, &rec, lists, i) };
        worst = worst.max((a - b).abs());
        scale = scale.max(a.abs());
    }
    (worst, scale)
}

#[test]
fn the_avx2_continuity_pass_gives_the_scalar_rates() {
    if !std::arch::is_x86_feature_detected!("avx2") {
        eprintln!("this CPU has no AVX2: nothing to compare");
        return;
    }
    let sc = scenario::load(&scenario_path("dam-break"), &[])
        .unwrap()
        .scenario;
    let mut dam = Solver::new(Scene::build(&sc).unwrap(), sc.numerics.cfl, None).unwrap();
    let mut others = bench::build(SceneType::WaterBox, 5000).unwrap();
    for _ in 0..30 {
        dam.step(1.0).unwrap();
        others.step(1.0).unwrap();
    }
    for (name, s) in [("dam break", &dam), ("water box", &others)] {
        let (worst, scale) = compare(s);
        assert!(scale > 0.0, "{name}: no density rate to compare");
        assert!(
            worst <= 1e-12 * scale,
            "{name}: the passes differ by {worst:e} (largest rate {scale:e})"
        );
    }
}
