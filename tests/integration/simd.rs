#![cfg(target_arch = "x86_64")]
//! The AVX2 passes (`physics::fluid_rates_avx2`) give the scalar passes' density rates and
//! accelerations to round-off, particle by particle: a dam break (walls, a periodic z axis,
//! moving water) after 30 steps, the same with no-slip walls (whose ghost velocities enter the
//! viscosity), and the bench's periodic water box in its shear flow.
use super::common::scenario_path;
use crate::common::{water_continuity_records, water_momentum_records};
use sphpms::bench::{self, SceneType};
use sphpms::particles::Kind;
use sphpms::physics::fluid_rates::{water_acceleration, water_continuity, WaterPass};
use sphpms::physics::fluid_rates_avx2 as avx2;
use sphpms::physics::gradient_correction_bonet_lok1999::CorrectedPairs;
use sphpms::scenario;
use sphpms::solver::Solver;

/// The largest differences between the scalar and AVX2 passes over the medium and body
/// particles, each over the largest value: density rate, acceleration. The force pass's records
/// take the wall stage's state of the last step (`visc_vel` is not public: the velocity stands in
/// for it, the same for both passes).
fn compare(s: &Solver, no_slip: bool) -> (f64, f64) {
    let p = &s.scene.particles;
    let w = s.scene.water.unwrap();
    let rec = water_continuity_records(s);
    let mom = water_momentum_records(s);
    let pass = WaterPass {
        kernel: s.scene.kernel,
        gravity: s.scene.gravity,
        water: w,
        wall_ghosts: no_slip,
        correction: CorrectedPairs::None,
    };
    let lists = s.lists();
    let (mut worst, mut scale) = ([0.0f64; 2], [0.0f64; 2]);
    for i in (0..p.len()).filter(|&i| p.kind[i] != Kind::Wall) {
        let a = water_continuity(&pass, &rec, lists, i);
        let (fa, na) = water_acceleration(&pass, &mom, lists, i);
        // SAFETY: the caller checked for AVX2; the records cover every particle.
        let (b, (fb, nb)) = unsafe {
            (
                avx2::water_continuity(&pass, &rec, lists, i),
                avx2::water_acceleration(&pass, &mom, lists, i),
            )
        };
        assert_eq!(na, nb, "particle {i}: pairs in the support");
        worst = [worst[0].max((a - b).abs()), worst[1].max((fa - fb).norm())];
        scale = [scale[0].max(a.abs()), scale[1].max(fa.norm())];
    }
    (worst[0] / scale[0], worst[1] / scale[1])
}

#[test]
fn the_avx2_passes_give_the_scalar_rates() {
    if !std::arch::is_x86_feature_detected!("avx2") {
        eprintln!("this CPU has no AVX2: nothing to compare");
        return;
    }
    let scene = |sets: &[String]| {
        let sc = scenario::load(&scenario_path("dam-break-slab"), sets)
            .unwrap()
            .scenario;
        Solver::from_scenario(&sc).unwrap()
    };
    let mut runs = [
        ("dam break", scene(&[]), false),
        (
            "dam break, no-slip walls",
            scene(&["walls.0.slip=no-slip".to_string()]),
            true,
        ),
        (
            "water box",
            bench::build(SceneType::WaterBox, 5000).unwrap(),
            false,
        ),
    ];
    for (name, s, no_slip) in &mut runs {
        for _ in 0..30 {
            s.step(1.0).unwrap();
        }
        let (rate, acc) = compare(s, *no_slip);
        assert!(
            rate <= 1e-12 && acc <= 1e-12,
            "{name}: the passes differ by {rate:e} (density rate) and {acc:e} (acceleration), relative to the largest"
        );
    }
}
