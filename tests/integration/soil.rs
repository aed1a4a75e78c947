//! The Drucker-Prager update of Bui et al. (2008) at a single point.
use approx::assert_relative_eq;
use sphpms::math::{Mat3, Vec3};
use sphpms::physics::soil::drucker_prager_bui2008::{split, DpFit, DruckerPrager};

fn sand() -> DruckerPrager {
    DruckerPrager::new(5e6, 0.3, 30.0, 0.0, 0.0, DpFit::PlaneStrain)
}

fn sqrt_j2(s: &Mat3) -> f64 {
    (0.5 * split(s).1.norm_squared()).sqrt()
}

#[test]
fn an_elastic_step_matches_hookes_law() {
    let dp = DruckerPrager::new(5e6, 0.3, 30.0, 0.0, 1e9, DpFit::PlaneStrain);
    let sigma = Mat3::from_diagonal(&Vec3::new(-1e4, -2e4, -1e4));
    let l = Mat3::new(1e-3, 2e-4, 0.0, 2e-4, -3e-3, 0.0, 0.0, 0.0, 5e-4); // symmetric: no spin
    let eps = l;
    let ev = eps.trace();
    let (k, g) = (5e6 / (3.0 * 0.4), 5e6 / 2.6);
    let hooke = (eps - Mat3::identity() * (ev / 3.0)) * (2.0 * g) + Mat3::identity() * (k * ev);
    assert_relative_eq!(dp.stress_rate(&sigma, &l), hooke, max_relative = 1e-12);
}

#[test]
fn a_trial_stress_outside_the_cone_returns_onto_it() {
    let dp = sand();
    let trial = Mat3::new(-1e4, 8e3, 0.0, 8e3, -3e4, 0.0, 0.0, 0.0, -1e4);
    assert!(dp.yield_function(&trial) > 0.0);
    let back = dp.return_map(&trial);
    let scale = sqrt_j2(&trial);
    assert!(
        dp.yield_function(&back).abs() < 1e-12 * scale,
        "f = {}",
        dp.yield_function(&back)
    );
    // Scaling keeps the mean stress.
    assert_relative_eq!(back.trace(), trial.trace(), max_relative = 1e-14);
}

#[test]
fn tension_beyond_the_apex_goes_to_the_apex() {
    let dp = DruckerPrager::new(5e6, 0.3, 30.0, 0.0, 2e3, DpFit::PlaneStrain);
    let trial = Mat3::new(2e4, 1e3, 0.0, 1e3, 8e3, 0.0, 0.0, 0.0, 6e3);
    assert!(trial.trace() > dp.k_c / dp.alpha_phi);
    let back = dp.return_map(&trial);
    let apex_i1 = dp.k_c / dp.alpha_phi;
    assert_relative_eq!(back.trace(), apex_i1, max_relative = 1e-12);
    assert!(sqrt_j2(&back) < 1e-9 * apex_i1.abs());
    // Cohesionless: the apex is the stress-free state.
    let zero = sand().return_map(&trial);
    assert!(zero.norm() < 1e-9, "{zero}");
}

#[test]
fn a_rigid_rotation_keeps_the_stress_invariants() {
    let dp = sand();
    let sigma0 = Mat3::new(-3e4, 2e3, 1e3, 2e3, -5e4, -4e3, 1e3, -4e3, -2e4);
    let w = Vec3::new(0.3, -1.1, 0.7); // rad/s
    let spin = w.cross_matrix(); // L for v = w × x
                                 // Instantaneous: no change of I1 or J2.
    let rate = dp.stress_rate(&sigma0, &spin);
    let (_, s) = split(&sigma0);
    assert!(rate.trace().abs() < 1e-9 * sigma0.norm());
    assert!(s.component_mul(&rate).sum().abs() < 1e-9 * sigma0.norm_squared());
    // Integrated (RK4) for 1 s: the stress is carried along, R σ0 Rᵀ.
    let n = 2000;
    let dt = 1.0 / n as f64;
    let mut sig = sigma0;
    for _ in 0..n {
        let k1 = dp.stress_rate(&sig, &spin);
        let k2 = dp.stress_rate(&(sig + k1 * (0.5 * dt)), &spin);
        let k3 = dp.stress_rate(&(sig + k2 * (0.5 * dt)), &spin);
        let k4 = dp.stress_rate(&(sig + k3 * dt), &spin);
        sig += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
    }
    let r = nalgebra::Rotation3::new(w).into_inner();
    assert_relative_eq!(
        sig,
        r * sigma0 * r.transpose(),
        max_relative = 1e-9,
        epsilon = 1e-6
    );
}

#[test]
fn with_no_friction_and_a_large_cohesion_the_soil_stays_elastic() {
    let dp = DruckerPrager::new(5e6, 0.3, 0.0, 0.0, 1e9, DpFit::PlaneStrain);
    let mut sig = Mat3::zeros();
    let l = Mat3::new(2e-3, 1e-3, 0.0, 0.0, -4e-3, 5e-4, 0.0, 0.0, 1e-3);
    let (eps, spin) = (0.5 * (l + l.transpose()), 0.5 * (l - l.transpose()));
    let ev = eps.trace();
    for _ in 0..100 {
        let rate = dp.stress_rate(&sig, &l);
        let elastic = sig * spin.transpose()
            + spin * sig
            + (eps - Mat3::identity() * (ev / 3.0)) * (2.0 * dp.shear)
            + Mat3::identity() * (dp.bulk * ev);
        assert_relative_eq!(rate, elastic, max_relative = 1e-12);
        sig = dp.return_map(&(sig + rate * 1e-2));
    }
    assert!(dp.yield_function(&sig) < 0.0);
}

/// The two-layer toe of a deposit ends where it thins to one layer of particles; the front
/// counts the sliding single layer too.
#[test]
fn the_two_layer_toe_leaves_out_a_single_sliding_layer() {
    use sphpms::math::Vec3;
    use sphpms::observe::geometry::{front, thick_toe};
    use sphpms::particles::{Kind, Particles};
    let dx = 0.01;
    let mut p = Particles::default();
    let mut put = |x: f64, y: f64| {
        p.push(
            Kind::Medium,
            0,
            u32::MAX,
            Vec3::new(x, y, 0.0),
            1.0,
            1.0,
            0.0,
        )
    };
    for i in 0..50 {
        let x = (i as f64 + 0.5) * dx;
        // Three layers up to x = 0.3 m, then one layer to 0.5 m.
        let layers = if x < 0.3 { 3 } else { 1 };
        for j in 0..layers {
            for _ in 0..2 {
                put(x, (j as f64 + 0.5) * dx);
            }
        }
    }
    let toe = thick_toe(&p, 0, 0.0, 0.0, dx);
    assert!((toe - 0.3).abs() < 1e-9, "toe {toe}");
    let f = front(&p, 0, 0.0, dx);
    assert!((f - 0.5).abs() < 1e-9, "front {f}");
}
