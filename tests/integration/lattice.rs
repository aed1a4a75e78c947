//! Block packings: the face-centred cubic one holds one particle per Δd³ (the mass of the
//! block is ρ times its volume), gives every particle its 12 nearest neighbours at about
//! 1.12 Δd, and closes on itself across a periodic axis.
use crate::common::{periodic_column, scenario_path};
use sphpms::math::Vec3;
use sphpms::particles::Kind;
use sphpms::scenario::{self, Scene};

/// The medium particles of a hydrostatic-column block (periodic x and z) of the given packing.
fn block(lattice: &str) -> (Scene, f64) {
    let dx = 0.02;
    let mut sets = periodic_column(dx);
    sets.push("blocks.0.hydrostatic=false".into());
    sets.push(format!("blocks.0.lattice={lattice}"));
    let loaded = scenario::load(&scenario_path("hydrostatic-column-slab"), &sets).unwrap();
    (Scene::build(&loaded.scenario).unwrap(), dx)
}

#[test]
fn fcc_block_holds_the_mass_of_its_volume_and_closes_across_periodic_faces() {
    let (scene, dx) = block("fcc");
    let p = &scene.particles;
    let medium: Vec<usize> = (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Medium)
        .collect();
    let mass: f64 = medium.iter().map(|&i| p.mass[i]).sum();
    let volume = 0.2 * 0.3 * 0.16;
    assert!(
        (mass / (1000.0 * volume) - 1.0).abs() < 1e-12,
        "mass {mass} kg"
    );
    assert!((medium.len() as f64 * dx.powi(3) / volume - 1.0).abs() < 0.06);
    // Nearest neighbours, through the periodic faces along x and z.
    let d = &scene.domain;
    let a_nn = 0.5 * 4f64.cbrt() * dx * 2f64.sqrt();
    for &i in &medium {
        let xi = p.pos[i];
        let dist: Vec<f64> = medium
            .iter()
            .filter(|&&j| j != i)
            .map(|&j| d.separation(&xi, &p.pos[j]).norm())
            .collect();
        let nearest = dist.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(
            (nearest / a_nn - 1.0).abs() < 0.06,
            "particle at {xi:?}: {nearest}"
        );
        let interior = xi.y > 0.05 && xi.y < 0.25;
        if interior {
            let shell = dist.iter().filter(|&&r| r < 1.1 * a_nn).count();
            assert_eq!(shell, 12, "particle at {xi:?}");
        }
    }
}

#[test]
fn cubic_block_is_the_spacing_lattice() {
    let (scene, dx) = block("cubic");
    let p = &scene.particles;
    let first = (0..p.len()).find(|&i| p.kind[i] == Kind::Medium).unwrap();
    assert_eq!(p.pos[first], Vec3::new(0.5 * dx, 0.5 * dx, 0.5 * dx));
    assert_eq!(p.mass[first], 1000.0 * dx * dx * dx);
    let n = (0..p.len()).filter(|&i| p.kind[i] == Kind::Medium).count();
    assert_eq!(n, 10 * 15 * 8);
}
