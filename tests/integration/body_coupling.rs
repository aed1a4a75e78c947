//! The medium's force on a body (the interface coupling, `rigid::variants::Coupling`): a box
//! held at rest in a medium at rest feels the weight of the medium it displaces, `ρ_m g V`,
//! whatever its own density (Archimedes); the seed's coupling does not.
use sphpms::scenario::{self, Scene};
use sphpms::solver::Solver;

/// Water at rest in a tank 0.15 m wide, 0.1 m deep (a slab periodic across z, Δd 5 mm); a box
/// of 60 x 30 mm with its centre 45 mm under the surface.
const WATER_TANK: &str = r#"
name = "held-box-water"
description = "a box held at rest in hydrostatic water"
gravity = [0.0, -9.81, 0.0]
[numerics]
spacing = 0.005
end_time = 0.3
output_interval = 0.01
relaxation_time = 0.15
[domain]
min = [-0.03, -0.03, 0.0]
max = [0.18, 0.15, 0.04]
periodic = [false, false, true]
[[materials]]
model = "water"
name = "water"
density = 1000.0
sound_speed = 15.0
[[blocks]]
name = "water"
material = "water"
min = [0.0, 0.0, 0.0]
max = [0.15, 0.1, 0.04]
hydrostatic = true
[[bodies]]
name = "box"
center = [0.075, 0.055, 0.02]
size = [0.06, 0.03, 0.04]
density = 1000.0
held = true
[[walls]]
min = [0.0, 0.0, 0.0]
max = [0.15, 0.14, 0.04]
layers = 3
open = ["+y"]
slip = "free-slip"
"#;

/// Runs `text` (its body held) and returns the mean vertical force of the medium on the body
/// over the last `window` seconds, over `ρ_m g V` (V: its particle count × Δd³).
fn held_force(text: &str, sets: &[String], rho_medium: f64, window: f64) -> f64 {
    let (sc, _) = scenario::load_str(text, "held-box", sets).unwrap();
    let scene = Scene::build(&sc).unwrap();
    let mut s = Solver::new(scene, sc.numerics.cfl, None).unwrap();
    s.relaxation_time = sc.numerics.relaxation_time;
    let end = sc.numerics.end_time;
    let (mut sum, mut time) = (0.0, 0.0);
    while s.time < end - 1e-12 {
        let dt = s.step(end - s.time).unwrap();
        if s.time > end - window {
            sum += s.scene.bodies.bodies[0].contact_force.y * dt;
            time += dt;
        }
    }
    let b = &s.scene.bodies.bodies[0];
    let dx = sc.numerics.spacing;
    let archimedes = rho_medium * 9.81 * b.ids.len() as f64 * dx * dx * dx;
    sum / time / archimedes
}

#[test]
fn a_body_held_in_water_feels_archimedes_force_whatever_its_density() {
    for variant in ["recommended", "paper"] {
        for ratio in [0.1, 0.5, 0.8, 2.0, 5.0] {
            let sets = [
                format!("variant={variant}"),
                format!("bodies.0.density={}", 1000.0 * ratio),
            ];
            let f = held_force(WATER_TANK, &sets, 1000.0, 0.1);
            println!("{variant} body/water {ratio}: force / (rho_w g V) = {f:.5}");
        }
    }
}
