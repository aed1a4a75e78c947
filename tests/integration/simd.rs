#![cfg(target_arch = "x86_64")]
//! The AVX2 passes (`physics::fluid_rates_avx2`) give the scalar passes' density rates and
//! accelerations to round-off, particle by particle: a dam break (walls, a periodic z axis,
//! moving water) after 30 steps, the same with no-slip walls (whose ghost velocities enter the
//! viscosity), and the bench's periodic water box in its shear flow.
use super::common::solver_of;
use crate::common::{water_continuity_records, water_momentum_records};
use sphpms::bench::{self, SceneType};
use sphpms::math::Mat3;
use sphpms::particles::Kind;
use sphpms::physics::fluid_rates::{water_acceleration, water_continuity, WaterPass};
use sphpms::physics::fluid_rates_avx2 as avx2;
use sphpms::physics::gradient_correction_avx2 as correction_avx2;
use sphpms::physics::gradient_correction_bonet_lok1999::{
    correction_matrix, CorrectedPairs, PairCorrection, VolumeIn,
};
use sphpms::solver::Solver;

/// The largest differences between the scalar and AVX2 passes over the medium and body
/// particles, each over the largest value: density rate, acceleration, and with `corrected`
/// (the Bonet & Lok correction on every pair of the force pass, each form's own matrices)
/// the matrices (else 0). The force pass's records take the wall stage's state of the last
/// step (`visc_vel` is not public: the velocity stands in for it, the same for both passes).
fn compare(s: &Solver, no_slip: bool, corrected: bool) -> [f64; 3] {
    let p = &s.scene.particles;
    let w = s.scene.water.unwrap();
    let rec = water_continuity_records(s);
    let mom = water_momentum_records(s);
    let lists = s.lists();
    let kernel = s.scene.kernel;
    let volumes: Vec<VolumeIn> = mom
        .iter()
        .map(|r| VolumeIn {
            pos: r.pos,
            volume: r.mass / r.rho,
        })
        .collect();
    let wall = |i: usize| p.kind[i] == Kind::Wall;
    let matrices = |form: &dyn Fn(usize) -> Mat3| -> Vec<Mat3> {
        (0..p.len())
            .map(|i| if wall(i) { Mat3::identity() } else { form(i) })
            .collect()
    };
    let scalar_matrices =
        matrices(&|i| correction_matrix(&kernel, &volumes, |j| volumes[j].volume, lists, i));
    // SAFETY: the caller checked for AVX2; the records cover every particle.
    let avx2_matrices =
        matrices(&|i| unsafe { correction_avx2::correction_matrix(&kernel, &volumes, lists, i) });
    let records: Vec<PairCorrection> = (0..p.len())
        .map(|i| PairCorrection::new(&avx2_matrices[i], wall(i)))
        .collect();
    let pass = WaterPass {
        kernel,
        gravity: s.scene.gravity,
        water: w,
        wall_ghosts: no_slip,
        correction: if corrected {
            CorrectedPairs::All(&scalar_matrices)
        } else {
            CorrectedPairs::None
        },
    };
    let avx2_records = corrected.then_some(&records[..]);
    let (mut worst, mut scale) = ([0.0f64; 3], [0.0f64; 3]);
    for i in (0..p.len()).filter(|&i| !wall(i)) {
        let a = water_continuity(&pass, &rec, lists, i);
        let (fa, na) = water_acceleration(&pass, &mom, lists, i);
        // SAFETY: as above.
        let (b, (fb, nb)) = unsafe {
            (
                avx2::water_continuity(&pass, &rec, lists, i),
                avx2::water_acceleration(&pass, &mom, avx2_records, lists, i),
            )
        };
        assert_eq!(na, nb, "particle {i}: pairs in the support");
        let (m0, m1) = (scalar_matrices[i], avx2_matrices[i]);
        worst = [
            worst[0].max((a - b).abs()),
            worst[1].max((fa - fb).norm()),
            worst[2].max((m0 - m1).norm()),
        ];
        scale = [
            scale[0].max(a.abs()),
            scale[1].max(fa.norm()),
            scale[2].max(m0.norm()),
        ];
    }
    [
        worst[0] / scale[0],
        worst[1] / scale[1],
        if corrected { worst[2] / scale[2] } else { 0.0 },
    ]
}

#[test]
fn the_avx2_passes_give_the_scalar_rates() {
    if !std::arch::is_x86_feature_detected!("avx2") {
        eprintln!("this CPU has no AVX2: nothing to compare");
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
            "water box",
            bench::build(SceneType::WaterBox, 5000).unwrap(),
            false,
        ),
    ];
    for (name, s, no_slip) in &mut runs {
        for _ in 0..30 {
            s.step(1.0).unwrap();
        }
        let [rate, acc, _] = compare(s, *no_slip, false);
        assert!(
            rate <= 1e-12 && acc <= 1e-12,
            "{name}: the passes differ by {rate:e} (density rate) and {acc:e} (acceleration), relative to the largest"
        );
    }
}

/// With the Bonet & Lok correction on every pair of the force pass (a material's
/// `gradient_correction = "bonet-lok"`, and the default around an interface-coupled body: the
/// floating box), the AVX2 matrices and accelerations are the scalar ones to round-off.
#[test]
fn the_corrected_avx2_force_pass_gives_the_scalar_rates() {
    if !std::arch::is_x86_feature_detected!("avx2") {
        eprintln!("this CPU has no AVX2: nothing to compare");
        return;
    }
    let scene = solver_of;
    let corrected = ["materials.0.gradient_correction=bonet-lok"];
    let mut runs = [
        ("dam break", scene("dam-break-slab", &corrected), false),
        (
            "dam break, no-slip walls",
            scene("dam-break-slab", &[corrected[0], "walls.0.slip=no-slip"]),
            true,
        ),
        ("floating box", scene("floating-box-slab", &[]), false),
        (
            "hydrostatic column",
            scene("hydrostatic-column", &corrected),
            false,
        ),
    ];
    for (name, s, no_slip) in &mut runs {
        for _ in 0..30 {
            s.step(1.0).unwrap();
        }
        let [_, acc, matrices] = compare(s, *no_slip, true);
        assert!(
            acc <= 1e-12 && matrices <= 1e-12,
            "{name}: the corrected passes differ by {acc:e} (acceleration) and {matrices:e} (matrices), relative to the largest"
        );
    }
}
