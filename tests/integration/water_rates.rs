//! A water step's density rate is the continuity equation (seed eq. 7) with the Fourtakas
//! density diffusion, evaluated by brute force at the positions and velocities the continuity
//! pass sees, also in a step whose Verlet lists are rebuilt (and the particles re-sorted)
//! between the drift and the continuity pass: what the pass gathers of each neighbour must
//! belong to that neighbour after the sort.
use super::common::solver_of;
use sphpms::neighbors::brute_force;
use sphpms::particles::Kind;
use sphpms::solver::Solver;

/// `Dρ/Dt` of medium particle `i` by brute force, for densities `rho` (the step's, before
/// its update) and the current positions and velocities.
fn continuity(s: &Solver, rho: &[f64], i: usize) -> f64 {
    let sc = &s.scene;
    let (p, k, w) = (&sc.particles, &sc.kernel, sc.water.unwrap());
    let (mut drho, mut diff) = (0.0, 0.0);
    for j in brute_force::neighbors(&sc.domain, &p.pos, i, k.support()) {
        let xij = sc.domain.separation(&p.pos[i], &p.pos[j]);
        let f = k.dw_dr_over_r(xij.norm());
        drho += p.mass[j] * (p.vel[i] - p.vel[j]).dot(&xij) * f;
        if p.kind[j] == Kind::Medium {
            let hydro = -w.eos.rho0 * sc.gravity.dot(&xij) / (w.eos.c0 * w.eos.c0);
            diff += -2.0 * (rho[j] - rho[i] - hydro) * f * p.mass[j] / rho[j];
        }
    }
    drho + w.delta * k.h * w.eos.c0 * diff
}

#[test]
fn the_density_rate_is_the_continuity_equation_also_after_a_sort_mid_step() {
    let mut s = solver_of("dam-break-slab", &[]);
    let mut checked = [false; 2];
    for _ in 0..200 {
        let (builds, slots_before) = (s.clock.rebuilds, s.scene.particles.slots_by_id());
        let rho_by_id: Vec<f64> = slots_before
            .iter()
            .map(|&k| s.scene.particles.rho[k])
            .collect();
        let dt = s.step(1.0).unwrap();
        let sorted = s.clock.rebuilds > builds;
        if checked[sorted as usize] {
            continue;
        }
        let p = &s.scene.particles;
        let rho: Vec<f64> = p.id.iter().map(|&id| rho_by_id[id as usize]).collect();
        let mut worst: f64 = 0.0;
        let mut scale: f64 = 0.0;
        for i in (0..p.len()).filter(|&i| p.kind[i] == Kind::Medium) {
            let expected = continuity(&s, &rho, i);
            let got = (p.rho[i] - rho[i]) / dt;
            worst = worst.max((got - expected).abs());
            scale = scale.max(expected.abs());
        }
        // Round-off: the update `ρ + Dρ/Dt dt` of ρ ≈ 1000 kg/m³ leaves Dρ/Dt to about
        // 1e-13 ρ / dt; the sums differ from the brute force's only by their order.
        assert!(
            worst < 1e-6 * scale,
            "sorted mid-step: {sorted}; the density rate is off by {worst:e} (largest rate {scale:e})"
        );
        checked[sorted as usize] = true;
        if checked == [true, true] {
            return;
        }
    }
    panic!("no step with and without a mid-step sort in 200 steps: {checked:?}");
}
