//! A medium particle that leaves the domain: a blow-up by default, or excluded under
//! `numerics.lost_particles = "exclude"` (parked at rest, in no neighbour list), the run going
//! on.
use crate::common::scenario_path;
use sphpms::particles::Kind;
use sphpms::scenario::{self, schema::LostParticles, Scene};
use sphpms::solver::Solver;

/// The plane dam break at a/10 with its highest water particle lifted just above the domain's
/// top before the first step.
fn lifted(policy: LostParticles) -> (Solver, u32) {
    let policy = match policy {
        LostParticles::Stop => "stop",
        LostParticles::Exclude => "exclude",
    };
    let sets = [
        "numerics.spacing=0.005715".to_string(),
        format!("numerics.lost_particles=\"{policy}\""),
    ];
    let loaded = scenario::load(&scenario_path("dam-break"), &sets).unwrap();
    let scene = Scene::build(&loaded.scenario).unwrap();
    let mut s = Solver::from_scene(scene, &loaded.scenario.numerics).unwrap();
    let p = &mut s.scene.particles;
    let k = (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Medium)
        .max_by(|&a, &b| p.pos[a].y.total_cmp(&p.pos[b].y))
        .unwrap();
    p.pos[k].y = s.scene.domain.max.y + 1e-3;
    let id = p.id[k];
    (s, id)
}

#[test]
fn a_particle_leaving_the_domain_stops_the_run_by_default() {
    let (mut s, id) = lifted(LostParticles::Stop);
    let e = s.step(1.0).expect_err("a blow-up");
    assert_eq!(e.id, id);
    assert!(e.what.contains("left the domain"), "{e}");
}

#[test]
fn an_excluded_particle_is_parked_at_rest_and_no_ones_neighbour() {
    let (mut s, id) = lifted(LostParticles::Exclude);
    let water_before = s.scene.particles.mass.iter().sum::<f64>();
    s.step(1.0).unwrap();
    assert_eq!(s.excluded.len(), 1);
    assert_eq!(s.excluded[0].id, id);
    let slot = |s: &Solver| s.scene.particles.id.iter().position(|&q| q == id).unwrap();
    let k = slot(&s);
    let parked = s.scene.particles.pos[k];
    assert_eq!(s.scene.particles.kind[k], Kind::Lost);
    assert!(s.scene.domain.contains(&parked), "{parked}");
    for _ in 0..20 {
        s.step(1.0).unwrap();
    }
    let p = &s.scene.particles;
    let k = slot(&s);
    assert_eq!(p.pos[k], parked, "it does not move");
    assert_eq!(p.vel[k].norm(), 0.0);
    let mut seen = false;
    for i in 0..p.len() {
        s.for_each_neighbor(i, |j, _, _| seen |= j == k || i == k);
    }
    assert!(
        !seen,
        "an excluded particle has no neighbours and is no one's"
    );
    assert_eq!(s.excluded.len(), 1);
    // Its mass is still in the particle arrays (the summary counts it in `particles_lost`);
    // the sum differs by the round-off of the sorted order only.
    let water_after = p.mass.iter().sum::<f64>();
    assert!((water_after - water_before).abs() < 1e-12 * water_before);
}

/// Lifts the `n` highest water particles of the plane dam break just above the domain's top.
fn spilled(n: usize) -> (Solver, usize) {
    let (mut s, _) = lifted(LostParticles::Exclude);
    let p = &mut s.scene.particles;
    let mut water: Vec<usize> = (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Medium)
        .collect();
    let medium = water.len();
    water.sort_by(|&a, &b| p.pos[b].y.total_cmp(&p.pos[a].y));
    for &k in &water[..n] {
        p.pos[k].y = s.scene.domain.max.y + 1e-3;
    }
    (s, medium)
}

#[test]
fn a_bulk_spill_stops_the_run_where_a_stray_particle_is_excluded() {
    // Up to 1 % of the medium leaving is excluded and the run goes on.
    let (_, medium) = spilled(1);
    let limit = medium / 100;
    let (mut s, _) = spilled(limit);
    s.step(1.0).unwrap();
    assert_eq!(s.excluded.len(), limit);
    // One more is a bulk spill: the run stops and says so.
    let (mut s, _) = spilled(limit + 1);
    let e = s.step(1.0).expect_err("a bulk spill stops the run");
    assert!(e.what.contains("bulk spill"), "{e}");
    assert_eq!(s.excluded.len(), limit + 1);
}
