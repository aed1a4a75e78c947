//! PMS variants on a free body (no medium, no wall): thrown and spinning under gravity about a
//! principal axis, it must follow the exact rigid motion `X = X0 + V0 t + g t²/2`, rotation
//! `ω t` about the fixed axis. Tolerance of the centre: the solver's symplectic Euler step
//! (`v += g dt; x += v dt`, which the seed's eq. 12 `v = (x^{t+Δt} - x^t)/Δt` matches) has the
//! error `g t dt / 2` for a uniform acceleration, so `g t dt_max`; every variant must stay
//! within it (a variant that lost or doubled part of gravity would not). The exact
//! rotations keep every particle distance to round-off; the seed's linearised rotation
//! `x += (ω × r) Δt` stretches the body by `(ωΔt)²/2` per step, which the test predicts.
use sphpms::math::Vec3;
use sphpms::rigid::measure::BodyGauge;
use sphpms::rigid::variants::{Rotation, ALL};
use sphpms::scenario::{self, Scene};
use sphpms::solver::Solver;

const FREE_BODY: &str = r#"
name = "free-body"
description = "a body thrown and spinning in vacuum"
gravity = [0.0, -9.81, 0.0]
[numerics]
spacing = 0.05
end_time = 0.6
output_interval = 0.1
[domain]
min = [-3.0, -3.0, -3.0]
max = [3.0, 3.0, 3.0]
[[materials]]
model = "water"
name = "pms-fluid"
density = 1000.0
sound_speed = 20.0
[[bodies]]
name = "b"
center = [0.0, 0.0, 0.0]
size = [0.3, 0.3, 0.6]
density = 1000.0
velocity = [1.0, 2.0, 0.5]
angular_velocity = [0.0, 0.0, 2.0]
"#;

struct Outcome {
    centre_error: f64,
    angle_error: f64,
    rigidity: f64,
    stretch_prediction: f64,
    dt_max: f64,
    time: f64,
}

fn throw(variant: &str) -> Outcome {
    let (sc, _) =
        scenario::load_str(FREE_BODY, "free-body", &[format!("variant={variant}")]).unwrap();
    let scene = Scene::build(&sc).unwrap();
    let mut s = Solver::from_scene(scene, &sc.numerics).unwrap();
    let gauge = BodyGauge::new(&s.scene.bodies.bodies[0]);
    let (x0, w) = (s.scene.bodies.bodies[0].centre0, 2.0);
    let (mut stretch, mut dt_max) = (0.0, 0.0f64);
    while s.clock.time < sc.numerics.end_time {
        let dt = s.step(1.0).unwrap();
        stretch += 0.5 * (w * dt).powi(2);
        dt_max = dt_max.max(dt);
    }
    let t = s.clock.time;
    let b = &s.scene.bodies.bodies[0];
    let (p, slot) = (&s.scene.particles, s.slots());
    let exact = x0 + Vec3::new(1.0, 2.0, 0.5) * t + Vec3::new(0.0, -9.81, 0.0) * (0.5 * t * t);
    let centre = gauge.centre(p, slot, b);
    // A particle off the axis: its angle about z relative to the centre.
    let k = (0..b.r_ref.len())
        .max_by(|&a, &c| b.r_ref[a].x.partial_cmp(&b.r_ref[c].x).unwrap())
        .unwrap();
    let r0 = b.r_ref[k];
    let r = p.pos[slot[b.ids[k] as usize]] - centre;
    let angle = r.y.atan2(r.x) - r0.y.atan2(r0.x);
    let expected = (w * t + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
        - std::f64::consts::PI;
    Outcome {
        centre_error: (centre - exact).norm(),
        angle_error: ((angle - expected + std::f64::consts::PI)
            .rem_euclid(2.0 * std::f64::consts::PI)
            - std::f64::consts::PI)
            .abs(),
        rigidity: gauge.rigidity_error(p, slot, b),
        stretch_prediction: stretch,
        dt_max,
        time: t,
    }
}

#[test]
fn every_variant_follows_the_free_rigid_motion() {
    for v in ALL.iter() {
        let o = throw(v.name);
        let tol = 9.81 * o.time * o.dt_max;
        assert!(
            o.centre_error < tol,
            "{}: centre off by {} m (tolerance {tol})",
            v.name,
            o.centre_error
        );
        match v.rotation {
            Rotation::Exact => {
                assert!(
                    o.rigidity < 1e-12,
                    "{}: rigidity error {}",
                    v.name,
                    o.rigidity
                );
                assert!(
                    o.angle_error < 1e-9,
                    "{}: rotation off by {} rad",
                    v.name,
                    o.angle_error
                );
            }
            Rotation::Linearised if !v.force_based => {
                // The seed's linearised rotation stretches the body as predicted.
                let ratio = o.rigidity / o.stretch_prediction;
                assert!(
                    (0.9..1.1).contains(&ratio),
                    "{}: stretching {} vs predicted {}",
                    v.name,
                    o.rigidity,
                    o.stretch_prediction
                );
                assert!(
                    o.angle_error < 1e-3,
                    "{}: rotation off by {} rad",
                    v.name,
                    o.angle_error
                );
            }
            Rotation::Linearised => {}
        }
    }
}

#[test]
fn two_bodies_in_one_scene_move_independently() {
    let text = FREE_BODY.to_string()
        + r#"
[[bodies]]
name = "c"
center = [1.5, 0.0, 0.0]
size = [0.2, 0.2, 0.2]
density = 500.0
variant = "recommended"
velocity = [-1.0, 0.0, 0.0]
"#;
    let (sc, _) = scenario::load_str(&text, "two-bodies", &[]).unwrap();
    let scene = Scene::build(&sc).unwrap();
    let mut s = Solver::from_scene(scene, &sc.numerics).unwrap();
    let mut dt_max = 0.0f64;
    while s.clock.time < 0.3 {
        dt_max = dt_max.max(s.step(1.0).unwrap());
    }
    let t = s.clock.time;
    let g = Vec3::new(0.0, -9.81, 0.0) * (0.5 * t * t);
    for (k, v0) in [
        (0, Vec3::new(1.0, 2.0, 0.5)),
        (1, Vec3::new(-1.0, 0.0, 0.0)),
    ] {
        let b = &s.scene.bodies.bodies[k];
        let gauge = BodyGauge::new(b);
        let exact = b.centre0 + v0 * t + g;
        let err = (gauge.centre(&s.scene.particles, s.slots(), b) - exact).norm();
        assert!(err < 9.81 * t * dt_max, "body {k}: centre off by {err} m");
    }
}

/// The free body of [`FREE_BODY`] made a box with three different sides (0.4 x 0.25 x 0.1 m),
/// spun about a non-principal axis for 1 s, and its variant.
fn tumbler(variant: &str, more: &[&str]) -> Vec<String> {
    let mut sets: Vec<String> = [
        "bodies.0.size=[0.4,0.25,0.1]",
        "bodies.0.angular_velocity=[1.0,2.0,3.0]",
        "numerics.end_time=1.0",
        "domain.min=[-2.0,-4.0,-2.0]",
        "domain.max=[3.0,3.0,2.0]",
    ]
    .iter()
    .chain(more)
    .map(|s| s.to_string())
    .collect();
    sets.push(format!("variant={variant}"));
    sets
}

/// Momentum, angular momentum about the mass centre and rotational kinetic energy of a body,
/// from its particles' positions and velocities.
fn particle_momenta(s: &Solver) -> (Vec3, Vec3, f64) {
    let b = &s.scene.bodies.bodies[0];
    let (p, slot) = (&s.scene.particles, s.slots());
    let parts: Vec<(f64, Vec3, Vec3)> = b
        .ids
        .iter()
        .zip(&b.mass)
        .map(|(&id, &m)| (m, p.pos[slot[id as usize]], p.vel[slot[id as usize]]))
        .collect();
    let m: f64 = parts.iter().map(|q| q.0).sum();
    let x = parts.iter().fold(Vec3::zeros(), |a, q| a + q.1 * q.0) / m;
    let v = parts.iter().fold(Vec3::zeros(), |a, q| a + q.2 * q.0) / m;
    let l = parts
        .iter()
        .fold(Vec3::zeros(), |a, q| a + (q.1 - x).cross(&(q.2 - v)) * q.0);
    let e = parts
        .iter()
        .map(|q| 0.5 * q.0 * (q.2 - v).norm_squared())
        .sum();
    (v * m, l, e)
}

fn exact_rotation_variants() -> Vec<&'static str> {
    ALL.iter()
        .filter(|v| v.force_based || v.rotation == Rotation::Exact)
        .map(|v| v.name)
        .collect()
}

#[test]
fn a_tumbling_box_keeps_its_angular_momentum_and_energy() {
    for variant in exact_rotation_variants() {
        let (sc, _) = scenario::load_str(FREE_BODY, "tumbler", &tumbler(variant, &[])).unwrap();
        let mut s = Solver::from_scenario(&sc).unwrap();
        let (p0, l0, e0) = particle_momenta(&s);
        let mass = s.scene.bodies.bodies[0].total_mass;
        let g = Vec3::new(0.0, -9.81, 0.0);
        while s.clock.time < 1.0 - 1e-12 {
            s.step(1.0 - s.clock.time).unwrap();
        }
        let (p1, l1, e1) = particle_momenta(&s);
        let dl = (l1 - l0).norm() / l0.norm();
        let dp = (p1 - (p0 + g * (mass * s.clock.time))).norm() / p0.norm();
        let de = (e1 - e0).abs() / e0;
        println!("{variant}: |L(1 s) - L(0)|/|L| = {dl:.2e}, momentum {dp:.2e}, energy {de:.2e}");
        assert!(
            dl < 1e-10,
            "{variant}: angular momentum changed by {dl:.3e}"
        );
        assert!(dp < 1e-10, "{variant}: momentum is off M g t by {dp:.3e}");
        assert!(
            de < 1e-4,
            "{variant}: rotational energy changed by {de:.3e}"
        );
    }
}

/// Complete elliptic integral of the first kind `K(k)` (arithmetic-geometric mean).
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    for _ in 0..40 {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    std::f64::consts::PI / (2.0 * a)
}

/// Period of the body-frame angular velocity of a torque-free rigid body with principal
/// moments `i1 < i2 < i3`, energy `e` and angular momentum `l` (Landau & Lifshitz,
/// Mechanics, § 37): `T = 4 K(k) sqrt(I1 I2 I3 / ((I3 - I2)(L² - 2 E I1)))` with
/// `k² = (I2 - I1)(2 E I3 - L²) / ((I3 - I2)(L² - 2 E I1))` for `L² > 2 E I2`, and the same
/// with `I1` and `I3` exchanged otherwise.
fn torque_free_period(i: [f64; 3], e: f64, l: f64) -> f64 {
    let [mut i1, i2, mut i3] = i;
    if l * l < 2.0 * e * i2 {
        std::mem::swap(&mut i1, &mut i3);
    }
    let d = (i3 - i2) * (l * l - 2.0 * e * i1);
    let k2 = (i2 - i1) * (2.0 * e * i3 - l * l) / d;
    4.0 * elliptic_k(k2.sqrt()) * (i1 * i2 * i3 / d).sqrt()
}

#[test]
fn an_intermediate_axis_spin_flips_with_the_analytic_period() {
    // Spin about the intermediate axis (y: moments about x, y, z grow as 0.0725, 0.17, 0.2225
    // times m) with a small perturbation about the others, no gravity.
    let sets = [
        "gravity=[0.0,0.0,0.0]",
        "bodies.0.velocity=[0.0,0.0,0.0]",
        "bodies.0.angular_velocity=[0.1,4.0,0.1]",
        "numerics.end_time=40.0",
    ];
    for variant in exact_rotation_variants() {
        let sets = tumbler(variant, &sets);
        let (sc, _) = scenario::load_str(FREE_BODY, "tumbler", &sets).unwrap();
        let mut s = Solver::from_scenario(&sc).unwrap();
        let b = &s.scene.bodies.bodies[0];
        let inertia = b.inertia_ref;
        let moments = [inertia[(0, 0)], inertia[(1, 1)], inertia[(2, 2)]];
        let (_, l0, e0) = particle_momenta(&s);
        let period = torque_free_period(moments, e0, l0.norm());
        // Times at which the body's y axis crosses the plane normal to L: the flips.
        let mut crossings = Vec::new();
        let mut last = 1.0;
        while s.clock.time < sc.numerics.end_time - 1e-12 && crossings.len() < 3 {
            let t0 = s.clock.time;
            s.step(1.0).unwrap();
            let b = &s.scene.bodies.bodies[0];
            let axis = sphpms::rigid::quaternion::matrix(&b.orientation) * Vec3::y();
            let c = axis.dot(&l0);
            if c * last < 0.0 {
                // Linear interpolation of the crossing inside the step.
                crossings.push(t0 + (s.clock.time - t0) * last / (last - c));
            }
            last = c;
        }
        assert!(
            crossings.len() == 3,
            "{variant}: {} flips in {} s",
            crossings.len(),
            s.clock.time
        );
        // Successive flips are half a period apart.
        let measured = crossings[2] - crossings[0];
        let err = (measured - period).abs() / period;
        println!("{variant}: flip period {measured:.4} s, analytic {period:.4} s ({err:.2e})");
        assert!(
            err < 0.02,
            "{variant}: period {measured} s against {period} s"
        );
    }
}
