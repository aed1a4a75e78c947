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
    let mut s = Solver::new(scene, sc.numerics.cfl, None).unwrap();
    let gauge = BodyGauge::new(&s.scene.bodies.bodies[0]);
    let (x0, w) = (s.scene.bodies.bodies[0].centre0, 2.0);
    let (mut stretch, mut dt_max) = (0.0, 0.0f64);
    while s.time < sc.numerics.end_time {
        let dt = s.step(1.0).unwrap();
        stretch += 0.5 * (w * dt).powi(2);
        dt_max = dt_max.max(dt);
    }
    let t = s.time;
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
    let mut s = Solver::new(scene, sc.numerics.cfl, None).unwrap();
    let mut dt_max = 0.0f64;
    while s.time < 0.3 {
        dt_max = dt_max.max(s.step(1.0).unwrap());
    }
    let t = s.time;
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
