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

/// The two-layer toe of a deposit ends where it thins to one layer of particles. The front
/// leaves out bins of fewer than 2 particles per layer across z, so that a plane deposit and
/// the same deposit repeated over the layers of a slab have the same front.
#[test]
fn the_front_of_a_plane_deposit_and_of_its_slab_are_the_same() {
    use sphpms::math::Vec3;
    use sphpms::observe::geometry::{front, thick_toe};
    use sphpms::particles::{Kind, Particles};
    let dx = 0.01;
    // Three layers up to x = 0.3 m, then one layer to 0.5 m, repeated over `layers` along z.
    let deposit = |layers: usize| {
        let mut p = Particles::default();
        for i in 0..50 {
            let x = (i as f64 + 0.5) * dx;
            let rows = if x < 0.3 { 3 } else { 1 };
            for j in 0..rows {
                for k in 0..layers {
                    let at = Vec3::new(x, (j as f64 + 0.5) * dx, (k as f64 + 0.5) * dx);
                    p.push(Kind::Medium, 0, u32::MAX, at, 1.0, 1.0, 0.0);
                }
            }
        }
        p
    };
    let (plane, slab) = (deposit(1), deposit(4));
    for p in [&plane, &slab] {
        let toe = thick_toe(p, 0, 0.0, 0.0, dx);
        assert!((toe - 0.3).abs() < 1e-9, "toe {toe}");
    }
    let f_plane = front(&plane, 0, 0.0, dx, 1);
    let f_slab = front(&slab, 0, 0.0, dx, 4);
    assert!((f_plane - 0.3).abs() < 1e-9, "plane front {f_plane}");
    assert_eq!(f_plane, f_slab);
    // Counted as a plane, the slab's single layer (4 particles a bin) would be the front.
    let f_slab_as_plane = front(&slab, 0, 0.0, dx, 1);
    assert!((f_slab_as_plane - 0.5).abs() < 1e-9, "{f_slab_as_plane}");
}

mod coulomb_wall {
    use sphpms::math::Vec3;
    use sphpms::particles::Kind;
    use sphpms::physics::soil::wall_friction_coulomb::CoulombWall;
    use sphpms::scenario::{self, Scene};
    use sphpms::solver::Solver;

    const G: f64 = 9.81;

    fn floor(a_w: Vec3) -> CoulombWall {
        let mut w = CoulombWall::default();
        w.add(&(a_w * 0.5), &Vec3::y());
        w.add(&(a_w * 0.5), &Vec3::y());
        w
    }

    #[test]
    fn a_particle_sliding_on_a_floor_decelerates_at_mu_g_and_keeps_the_normal_push() {
        // The floor pushes up with g and (for Coulomb, wrongly) along x; the particle slides at
        // 1 m/s along x: the push stays, the shear becomes -μ g along x.
        let w = floor(Vec3::new(0.3, G, 0.0));
        let a = w.acceleration(Vec3::new(1.0, -G * 1e-4, 0.0), 0.5, 1e-4);
        assert!((a.y - G).abs() < 1e-12, "{a}");
        assert!((a.x + 0.5 * G).abs() < 1e-9, "{a}");
        assert_eq!(a.z, 0.0);
    }

    #[test]
    fn friction_stops_a_slow_slip_within_the_step_but_never_reverses_it() {
        let dt = 1e-3;
        let a = floor(Vec3::new(0.0, G, 0.0)).acceleration(Vec3::new(1e-3, 0.0, 0.0), 0.5, dt);
        let v_t = 1e-3 + a.x * dt;
        assert!(
            v_t.abs() < 1e-15,
            "tangential velocity after the step {v_t}"
        );
    }

    #[test]
    fn a_wall_that_does_not_push_gives_no_friction() {
        let a = floor(Vec3::new(0.0, -1.0, 0.0)).acceleration(Vec3::new(1.0, 0.0, 0.0), 0.5, 1e-4);
        assert_eq!(a, Vec3::new(0.0, -1.0, 0.0));
    }

    #[test]
    fn in_a_corner_each_face_keeps_its_own_push() {
        // A floor pair pushing up and a back-wall pair pushing along +x, each with some shear:
        // both pushes stay whole (a blended normal would lose part of the floor's support).
        let mut w = CoulombWall::default();
        w.add(&Vec3::new(0.2, G, 0.0), &Vec3::y());
        w.add(&Vec3::new(2.0, 0.4, 0.0), &Vec3::x());
        let a = w.acceleration(Vec3::zeros(), 0.5, 1e-4);
        assert_eq!(a, Vec3::new(2.0, G, 0.0));
    }

    /// A soil layer 4 particles thick, periodic along x and z, on a Coulomb floor of friction
    /// angle `delta`, sliding at 0.5 m/s along x: its mean velocity after 0.05 s.
    fn sliding_layer(delta: f64) -> f64 {
        let text = format!(
            r#"
name = "sliding-layer"
description = "soil layer sliding on a Coulomb floor"
[numerics]
spacing = 0.01
end_time = 1.0
output_interval = 0.1
[domain]
min = [0.0, -0.04, 0.0]
max = [0.2, 0.1, 0.06]
periodic = [true, false, true]
[[materials]]
model = "soil"
name = "sand"
density = 1800.0
young_modulus = 5.0e6
poisson_ratio = 0.3
friction_angle = 30.0
cohesion = 0.0
[[blocks]]
name = "layer"
material = "sand"
min = [0.0, 0.0, 0.0]
max = [0.2, 0.04, 0.06]
geostatic = true
[[walls]]
min = [0.0, 0.0, 0.0]
max = [0.2, 0.1, 0.06]
open = ["+y"]
slip = "coulomb"
friction_angle = {delta}
"#
        );
        let (sc, _) = scenario::load_str(&text, "sliding-layer.toml", &[]).unwrap();
        let mut scene = Scene::build(&sc).unwrap();
        for (v, k) in scene.particles.vel.iter_mut().zip(&scene.particles.kind) {
            if *k != Kind::Wall {
                *v = Vec3::new(0.5, 0.0, 0.0);
            }
        }
        let mut s = Solver::from_scene(scene, &sc.numerics).unwrap();
        while s.clock.time < 0.05 {
            s.step(0.05 - s.clock.time).unwrap();
        }
        let p = &s.scene.particles;
        let (mut mv, mut m) = (0.0, 0.0);
        for i in 0..p.len() {
            if p.kind[i] != Kind::Wall {
                mv += p.mass[i] * p.vel[i].x;
                m += p.mass[i];
            }
        }
        mv / m
    }

    #[test]
    fn a_frictionless_coulomb_floor_keeps_the_layers_momentum() {
        // Only wall pairs can change the layer's total momentum along x, and with δ = 0 their
        // shear is dropped whole (a no-slip floor would brake the layer through its viscosity).
        let v = sliding_layer(0.0);
        assert!(
            (v - 0.5).abs() < 1e-12,
            "mean velocity {v} m/s, started at 0.5"
        );
    }

    #[test]
    fn a_layer_sliding_on_a_coulomb_floor_decelerates_at_tan_delta_g() {
        let delta: f64 = 20.0;
        let v = sliding_layer(delta);
        let decel = (0.5 - v) / 0.05;
        let expected = delta.to_radians().tan() * G;
        eprintln!("deceleration {decel:.4} m/s^2, tan(δ) g = {expected:.4}");
        assert!(
            (decel / expected - 1.0).abs() < 0.1,
            "deceleration {decel:.3} m/s², tan δ g = {expected:.3}"
        );
    }
}

#[test]
fn a_soil_collapse_on_a_free_slip_floor_stays_in_its_tank() {
    // Free-slip soil walls mirror the velocity and the stress in the wall's plane. When they
    // were instead left out of the velocity gradient, nothing compressed a particle falling
    // onto them: at 1 cm this collapse lost a particle through the floor at 0.157 s.
    use sphpms::scenario::{self, Scene};
    use sphpms::solver::Solver;
    let sets: Vec<String> = [
        "walls.0.slip=free-slip",
        "numerics.spacing=0.01",
        "domain.min=[-0.08,-0.08,0.0]",
        "domain.max=[0.7,0.2,0.08]",
        "blocks.0.max=[0.2,0.1,0.08]",
        "walls.0.max=[0.6,0.15,0.08]",
    ]
    .map(String::from)
    .to_vec();
    let loaded =
        scenario::load(&crate::common::scenario_path("soil-collapse-slab"), &sets).unwrap();
    let scene = Scene::build(&loaded.scenario).unwrap();
    let mut s = Solver::from_scene(scene, &loaded.scenario.numerics).unwrap();
    while s.clock.time < 0.2 {
        if let Err(e) = s.step(0.2 - s.clock.time) {
            panic!("blew up: {e:?}");
        }
    }
}
