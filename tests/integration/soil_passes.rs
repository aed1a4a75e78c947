//! The soil passes in their fast forms (`physics::soil::rates_packed`, and its AVX2 form where
//! the CPU has it) give the reference passes' (`physics::soil::rates`) density rates, velocity
//! gradients and accelerations to round-off, particle by particle: the Bui collapse as a slab
//! (walls, a periodic z axis) and in the plane, mid-flow, and the bench's periodic soil box in
//! its shear flow. And a run with the fast passes stays with the reference run.
use super::common::{soil_fields, solver_of};
use crate::common::soil_records;
use sphpms::bench::{self, SceneType};
use sphpms::math::{Mat3, Vec3};
use sphpms::particles::Kind;
use sphpms::physics::gradient_correction_bonet_lok1999::{
    correction_matrix, CorrectedPairs, PairCorrection, VolumeIn,
};
use sphpms::physics::pair_passes::PairPasses;
use sphpms::physics::soil::rates::{soil_acceleration, soil_continuity, SoilView};
use sphpms::physics::soil::rates_packed::{
    soil_acceleration_packed, soil_continuity_packed, SoilPass,
};
use sphpms::solver::Solver;

/// One form of both soil passes: particle `i`'s density rate, velocity gradient, acceleration
/// and in-support pair count.
type Form<'a> = dyn Fn(usize) -> (f64, sphpms::math::Mat3, Vec3, u32) + 'a;

/// The Bonet & Lok matrices of every particle (the identity for walls, as the solver keeps
/// them) in one form, and the records of the corrected force pass.
fn corrections(
    s: &Solver,
    form: &dyn Fn(&[VolumeIn], usize) -> Mat3,
) -> (Vec<Mat3>, Vec<PairCorrection>) {
    let p = &s.scene.particles;
    let volumes: Vec<VolumeIn> = (0..p.len())
        .map(|i| VolumeIn {
            pos: p.pos[i],
            volume: p.mass[i] / p.rho[i],
        })
        .collect();
    let wall = |i: usize| p.kind[i] == Kind::Wall;
    let matrices: Vec<Mat3> = (0..p.len())
        .map(|i| {
            if wall(i) {
                Mat3::identity()
            } else {
                form(&volumes, i)
            }
        })
        .collect();
    let records = (0..p.len())
        .map(|i| PairCorrection::new(&matrices[i], wall(i)))
        .collect();
    (matrices, records)
}

/// The largest differences between the reference and a fast form over the medium particles,
/// each over the largest value of the reference: density rate, velocity gradient (Frobenius),
/// acceleration, and with `corrected` the Bonet & Lok matrices (else 0); for the scalar fast
/// form and (if the CPU has it) the AVX2 one. With `corrected` every pair of the force pass
/// takes the correction, each form's own matrices. The wall particles' ghost velocity is not
/// public: their velocity stands in for it, in every form.
fn compare(s: &Solver, corrected: bool) -> Vec<[f64; 4]> {
    let p = &s.scene.particles;
    let soil = s.scene.soil.unwrap();
    let fields = soil_fields(s, &p.vel);
    let lists = s.lists();
    let kernel = s.scene.kernel;
    let avx2 = PairPasses::detect(&kernel);
    let reference = corrections(s, &|v, i| {
        correction_matrix(&kernel, v, |j| v[j].volume, lists, i)
    });
    let packed = corrections(s, &|v, i| {
        PairPasses::default().correction_matrix(&kernel, v, lists, i)
    });
    let chosen = corrections(s, &|v, i| avx2.correction_matrix(&kernel, v, lists, i));
    let view = SoilView {
        f: fields,
        soil,
        w_dx: s.scene.kernel.w(s.scene.dx),
        stress: &p.stress,
        art: &[],
        wall_friction: None,
        wall_face: &s.scene.wall_face,
        id: &p.id,
        correction: if corrected {
            CorrectedPairs::All(&reference.0)
        } else {
            CorrectedPairs::None
        },
    };
    let (mom, cont) = soil_records(s);
    let pass = SoilPass {
        kernel,
        gravity: s.scene.gravity,
        soil,
    };
    let (packed_records, packed_matrices) = (corrected.then_some(&packed.1[..]), packed.0.clone());
    let (chosen_records, chosen_matrices) = (corrected.then_some(&chosen.1[..]), chosen.0.clone());
    let forms: Vec<(&str, Box<Form>, Vec<Mat3>)> = vec![
        (
            "packed",
            Box::new(|i| {
                let (d, l) = soil_continuity_packed(&pass, &cont, lists, i);
                let (a, n) = soil_acceleration_packed(&pass, &mom, packed_records, lists, i);
                (d, l, a, n)
            }),
            packed_matrices,
        ),
        (
            "chosen by the CPU",
            Box::new(|i| {
                let (d, l) = avx2.soil_continuity(&pass, &cont, lists, i);
                let (a, n) = avx2.soil_acceleration(&pass, &mom, chosen_records, lists, i);
                (d, l, a, n)
            }),
            chosen_matrices,
        ),
    ];
    let mut out = Vec::new();
    for (name, form, matrices) in &forms {
        let (mut worst, mut scale) = ([0.0f64; 4], [0.0f64; 4]);
        for i in (0..p.len()).filter(|&i| p.kind[i] == Kind::Medium) {
            let (d0, l0) = soil_continuity(&view.f, lists, i);
            let (a0, n0) = soil_acceleration(&view, lists, i);
            let (d, l, a, n) = form(i);
            assert_eq!(n0, n, "{name}, particle {i}: pairs in the support");
            let m0 = reference.0[i];
            worst = [
                worst[0].max((d - d0).abs()),
                worst[1].max((l - l0).norm()),
                worst[2].max((a - a0).norm()),
                worst[3].max((matrices[i] - m0).norm()),
            ];
            scale = [
                scale[0].max(d0.abs()),
                scale[1].max(l0.norm()),
                scale[2].max(a0.norm()),
                scale[3].max(m0.norm()),
            ];
        }
        out.push([
            worst[0] / scale[0],
            worst[1] / scale[1],
            worst[2] / scale[2],
            worst[3] / scale[3],
        ]);
    }
    out
}

/// The runs of the comparisons, mid-flow: the collapses' fronts have started to move, the
/// bench scene (`bench`, 4 000 particles) has been under way as long (`sets` apply to the
/// collapses).
fn mid_flow(sets: &[&str], bench: SceneType) -> Vec<(&'static str, Solver)> {
    let mut runs = vec![
        ("slab collapse", solver_of("soil-collapse-slab", sets)),
        ("plane collapse", solver_of("soil-collapse", sets)),
        (bench.name(), bench::build(bench, 4000).unwrap()),
    ];
    for (_, s) in &mut runs {
        for _ in 0..200 {
            s.step(1.0).unwrap();
        }
    }
    runs
}

#[test]
fn the_fast_soil_passes_give_the_reference_rates() {
    for (name, s) in &mid_flow(&[], SceneType::SoilBox) {
        for (form, rel) in ["packed", "chosen by the CPU"]
            .iter()
            .zip(compare(s, false))
        {
            assert!(
                rel.iter().all(|&e| e <= 1e-12),
                "{name}, {form}: the passes differ by {:e} (density rate), {:e} (velocity gradient), {:e} (acceleration), relative to the largest",
                rel[0],
                rel[1],
                rel[2]
            );
        }
    }
}

/// With the Bonet & Lok correction on every pair of the force pass (a material's
/// `gradient_correction = "bonet-lok"`, and the default in a scene with an interface-coupled
/// body: the bench's soil block with a body), the fast forms' matrices and accelerations are
/// the reference's to round-off, in the plane, in a slab and around a body.
#[test]
fn the_fast_soil_passes_give_the_corrected_reference_rates() {
    let sets = ["materials.0.gradient_correction=bonet-lok"];
    for (name, s) in &mid_flow(&sets, SceneType::SoilWithBody) {
        for (form, rel) in ["packed", "chosen by the CPU"].iter().zip(compare(s, true)) {
            assert!(
                rel.iter().all(|&e| e <= 1e-12),
                "{name}, {form}: the corrected passes differ by {:e} (acceleration), {:e} (matrices), relative to the largest",
                rel[2],
                rel[3]
            );
        }
    }
}

/// The soil stress is symmetric after any number of steps (the fast forms use its upper
/// triangle only).
#[test]
fn the_soil_stress_stays_symmetric() {
    let mut s = solver_of("soil-collapse", &[]);
    for _ in 0..200 {
        s.step(1.0).unwrap();
    }
    let p = &s.scene.particles;
    let worst = (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Medium)
        .map(|i| (p.stress[i] - p.stress[i].transpose()).norm())
        .fold(0.0, f64::max);
    assert_eq!(
        worst, 0.0,
        "the stress has an antisymmetric part of {worst:e} Pa"
    );
}

/// A run with the fast passes follows the run with the reference passes: 0.05 s of the plane
/// collapse, every particle's position within 1e-9 m (round-off grows in a flow, but not to a
/// visible size over that time).
#[test]
fn a_run_with_the_fast_soil_passes_follows_the_reference_run() {
    let mut fast = solver_of("soil-collapse", &[]);
    let mut reference = solver_of("soil-collapse", &[]);
    reference.use_reference_soil_passes(true);
    assert_eq!(reference.pair_passes(), "scalar");
    while fast.clock.time < 0.05 {
        fast.step(0.05 - fast.clock.time).unwrap();
        reference.step(0.05 - reference.clock.time).unwrap();
    }
    assert_eq!(fast.clock.steps, reference.clock.steps);
    let by_id = |s: &Solver| {
        let p = &s.scene.particles;
        let mut v: Vec<(u32, Vec3)> = (0..p.len()).map(|i| (p.id[i], p.pos[i])).collect();
        v.sort_by_key(|e| e.0);
        v
    };
    let (a, b) = (by_id(&fast), by_id(&reference));
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x.1 - y.1).norm())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "the runs are {worst:e} m apart after 0.05 s");
}
