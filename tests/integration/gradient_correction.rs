//! The Bonet & Lok (1999) kernel gradient correction: at the seed's h = 1.2 Δd the plain SPH
//! gradient of a cubic lattice is 0.9817 of the true one, so a column started at the exact
//! hydrostatic density is pushed down at about 1.9 % of g; with the correction the pressure
//! gradient balances gravity. Column without side walls (periodic x and z) on a floor.
use crate::common::{periodic_column, scenario_path};
use sphpms::particles::Kind;
use sphpms::scenario::{self, Scene};
use sphpms::solver::Solver;

/// Mean vertical acceleration over g, after the first force pass of the scenario `name` with
/// `sets`, of the medium particles with `y_lo < y < y_hi` (m).
fn first_step_acceleration(name: &str, sets: &[String], y_lo: f64, y_hi: f64) -> f64 {
    let loaded = scenario::load(&scenario_path(name), sets).unwrap();
    let scene = Scene::build(&loaded.scenario).unwrap();
    let mut s = Solver::from_scene(scene, &loaded.scenario.numerics).unwrap();
    s.step(1e-9).unwrap();
    let p = &s.scene.particles;
    let (mut sum, mut n) = (0.0, 0);
    for i in 0..p.len() {
        let y = p.pos[i].y;
        if p.kind[i] == Kind::Medium && y > y_lo && y < y_hi {
            sum += s.accelerations()[i].y / 9.81;
            n += 1;
        }
    }
    assert!(n > 100);
    sum / n as f64
}

/// The same for the periodic water column, away from the floor and the free surface.
fn interior_acceleration(correction: &str, lattice: &str) -> f64 {
    let dx = 0.02;
    let mut sets = periodic_column(dx);
    sets.push(format!("materials.0.gradient_correction={correction}"));
    sets.push(format!("blocks.0.lattice={lattice}"));
    first_step_acceleration("hydrostatic-column-slab", &sets, 3.0 * dx, 0.3 - 3.0 * dx)
}

#[test]
fn gradient_correction_balances_the_hydrostatic_column() {
    let plain = interior_acceleration("none", "cubic");
    let corrected = interior_acceleration("bonet-lok", "cubic");
    eprintln!("interior a_y / g: plain {plain:.3e}, corrected {corrected:.3e}");
    // Plain: -(1 - 0.9817) g, plus the weak-compressibility term below. Corrected: only the
    // O(g d / c0²) term of particles of equal mass on a lattice of equal spacing whose density
    // grows with depth (d ≈ 0.15 m, c0 = 30 m/s: 0.16 %) remains.
    assert!((plain + 0.0183).abs() < 0.003, "plain a_y/g = {plain}");
    assert!(corrected.abs() < 3e-3, "corrected a_y/g = {corrected}");
    assert!(
        corrected.abs() < 0.2 * plain.abs(),
        "corrected {corrected}, plain {plain}"
    );
}

/// The fcc packing's plain-gradient bias has the other sign (its first moment is 1.0205, see
/// `kernel::first_moment_of_the_gradient_on_cubic_and_fcc_lattices`): a fresh column is pushed
/// up, by about 1.4 % of g at this 2 cm spacing (its layers are stretched a few per cent to fit
/// the 0.2 m periodic width).
#[test]
fn fcc_column_is_pushed_up_by_its_gradient_bias() {
    let fcc = interior_acceleration("none", "fcc");
    eprintln!("interior a_y / g, fcc, plain gradient: {fcc:.3e}");
    assert!(fcc > 0.008 && fcc < 0.02, "fcc a_y/g = {fcc}");
}

/// The same for the plane column of `soil-column` (started geostatic, Δd 2.5 cm, surface at
/// 1 m), over the particles whose neighbours all have a full support: none within two supports
/// of the free surface, where the correction fades out.
fn soil_interior_acceleration(correction: &str) -> f64 {
    let dx = 0.025;
    let sets = [
        format!("materials.0.gradient_correction={correction}"),
        format!("numerics.spacing={dx}"),
    ];
    first_step_acceleration("soil-column", &sets, 3.0 * dx, 1.0 - 5.5 * dx)
}

/// A geostatic soil column is held in discrete equilibrium by the corrected gradient; the plain
/// one lets it sink at its lattice bias (the 2D cubic spline's first moment at h = 1.2 Δd).
#[test]
fn gradient_correction_balances_the_geostatic_soil_column() {
    let plain = soil_interior_acceleration("none");
    let corrected = soil_interior_acceleration("bonet-lok");
    eprintln!("soil interior a_y / g: plain {plain:.3e}, corrected {corrected:.3e}");
    assert!(plain < -0.005, "plain a_y/g = {plain}");
    assert!(corrected.abs() < 1e-12, "corrected a_y/g = {corrected}");
}
