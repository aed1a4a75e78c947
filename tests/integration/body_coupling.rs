//! The medium's force on a body (the interface coupling, `rigid::variants::Coupling`): a box
//! held at rest in a medium at rest feels the weight of the medium it displaces, `ρ_m g V`,
//! whatever its own density (Archimedes); the seed's coupling does not.
use approx::assert_relative_eq;
use sphpms::kernels::{Kernel, KernelKind};
use sphpms::math::{Mat3, Vec3};
use sphpms::physics::soil::interface_stress_mls::LinearStressFit;
use sphpms::physics::walls_adami2012::WallSums;
use sphpms::scenario::{self, Scene};
use sphpms::solver::Solver;

/// Water at rest in a tank 0.15 m wide, 0.1 m deep (a slab periodic across z, Δd 5 mm, h =
/// 1.5 Δd); a box of 60 x 30 mm with its centre 45 mm under the surface (other sizes, places
/// and h: `held_box`).
const WATER_TANK: &str = r#"
name = "held-box-water"
description = "a box held at rest in hydrostatic water"
gravity = [0.0, -9.81, 0.0]
[numerics]
spacing = 0.005
h_factor = 1.5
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
variant = "recommended"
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
    let mut s = Solver::from_scene(scene, &sc.numerics).unwrap();
    let force = crate::held_box::mean_force_to_the_end(&mut s, sc.numerics.end_time, window);
    let b = &s.scene.bodies.bodies[0];
    let dx = sc.numerics.spacing;
    force / (rho_medium * 9.81 * b.ids.len() as f64 * dx * dx * dx)
}

#[test]
fn a_body_held_in_water_feels_archimedes_force_whatever_its_density() {
    // The body's own density enters only its rigid motion, which a held body has none of: the
    // five runs step in lockstep through the relaxed start's first 0.05 s with the same force
    // at every step (to round-off); the first then runs on to Archimedes' force.
    let ratios = [0.1, 0.5, 0.8, 2.0, 5.0];
    let mut solvers: Vec<Solver> = ratios
        .iter()
        .map(|ratio| {
            let sets = [format!("bodies.0.density={}", 1000.0 * ratio)];
            let (sc, _) = scenario::load_str(WATER_TANK, "held-box", &sets).unwrap();
            Solver::from_scene(Scene::build(&sc).unwrap(), &sc.numerics).unwrap()
        })
        .collect();
    let mut steps = 0;
    while solvers[0].clock.time < 0.05 {
        for s in solvers.iter_mut() {
            s.step(0.05 - s.clock.time).unwrap();
        }
        let f0 = solvers[0].scene.bodies.bodies[0].contact_force.y;
        for (s, ratio) in solvers.iter().zip(ratios) {
            let f = s.scene.bodies.bodies[0].contact_force.y;
            assert!(
                (f - f0).abs() <= 1e-9 * f0.abs(),
                "body/water {ratio}, step {steps}: {f} against {f0} N"
            );
            assert_eq!(s.clock.time, solvers[0].clock.time, "body/water {ratio}");
        }
        steps += 1;
    }
    assert!(steps > 50, "{steps} steps compared");
    let f = held_force(WATER_TANK, &["bodies.0.density=100".into()], 1000.0, 0.1);
    println!("force / (rho_w g V) = {f:.5}");
    assert!((f - 1.0).abs() < 0.01, "force {f} x Archimedes'");
}

/// Geostatic sand (periodic across x and z, on a floor) 0.12 m deep, Δd 1 cm; a box of
/// 80 x 40 mm with its centre 60 mm under the surface.
const SOIL_BED: &str = r#"
name = "held-box-soil"
description = "a box held at rest in geostatic soil"
gravity = [0.0, -9.81, 0.0]
[numerics]
spacing = 0.01
end_time = 0.3
output_interval = 0.01
relaxation_time = 0.15
[domain]
min = [0.0, -0.04, 0.0]
max = [0.2, 0.2, 0.06]
periodic = [true, false, true]
[[materials]]
model = "soil"
name = "sand"
density = 1800.0
young_modulus = 1.0e6
poisson_ratio = 0.3
friction_angle = 30.0
cohesion = 0.0
dilatancy_angle = 0.0
gradient_correction = "bonet-lok"
[[blocks]]
name = "bed"
material = "sand"
min = [0.0, 0.0, 0.0]
max = [0.2, 0.12, 0.06]
geostatic = true
[[bodies]]
name = "box"
center = [0.1, 0.06, 0.03]
size = [0.08, 0.04, 0.06]
density = 1000.0
variant = "recommended"
held = true
[[walls]]
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, 0.06]
layers = 3
open = ["+y"]
slip = "no-slip"
"#;

#[test]
fn a_body_held_in_geostatic_soil_feels_the_weight_of_the_soil_it_displaces() {
    // Δd 1 cm, the box 8 x 4 particles across, with the Bonet & Lok correction (the default
    // with an interface-coupled body, here also the material's): 1.0095 of ρ_s g V (0.9997
    // at the first step; the bed then settles at the box's lower corners, docs/cases.md).
    // Without it 0.961: the pair sums' 2 % lattice bias leaves the geostatic bed out of
    // equilibrium, and the bed sags away from the held box.
    let mut first = None;
    for ratio in [0.1, 0.5, 0.8, 2.0, 5.0] {
        let sets = [format!("bodies.0.density={}", 1800.0 * ratio)];
        let f = held_force(SOIL_BED, &sets, 1800.0, 0.1);
        println!("body/soil {ratio}: force / (rho_s g V) = {f:.5}");
        assert!(
            (f - 1.0).abs() < 0.01,
            "body/soil {ratio}: force {f} x the soil's weight"
        );
        let f0 = *first.get_or_insert(f);
        assert!((f - f0).abs() < 1e-9, "body/soil {ratio}: {f} against {f0}");
    }
}

/// `resting-on-floor` (short and coarse, as the baselines) with a body 10 times lighter and
/// 10 times denser than the default: its time step stays that of the default (the body
/// particles' sound speed comes from their own equation of state) and it stays on the floor.
#[test]
fn light_and_dense_bodies_rest_on_the_floor_at_the_default_time_step() {
    let path = crate::common::scenario_path("resting-on-floor");
    let text = std::fs::read_to_string(&path).unwrap();
    let run = |density: f64| {
        let mut sets: Vec<String> = crate::baselines::SHORT
            .iter()
            .map(|s| s.to_string())
            .collect();
        sets.push(format!("bodies.0.density={density}"));
        sets.push("variant=recommended".into());
        let (sc, _) = scenario::load_str(&text, "resting-on-floor", &sets).unwrap();
        let mut s = Solver::from_scenario(&sc).unwrap();
        let end = sc.numerics.end_time;
        while s.clock.time < end - 1e-12 {
            s.step(end - s.clock.time).unwrap();
        }
        let b = &s.scene.bodies.bodies[0];
        (
            s.clock.steps,
            b.centre.y - b.centre0.y,
            b.velocity.norm(),
            sc.numerics.spacing,
        )
    };
    let (steps0, ..) = run(1000.0);
    for density in [100.0, 10000.0] {
        let (steps, dy, v, dx) = run(density);
        println!(
            "density {density}: {steps} steps (default {steps0}), dy {dy:.3e} m, |V| {v:.3e} m/s"
        );
        assert!(
            (steps as f64) < 1.5 * steps0 as f64,
            "density {density}: {steps} steps"
        );
        // On the floor: neither through it nor lifted off. (The dense body still bounces on its
        // contact by about ±1 cm at 1 s; docs/validation.md, "PMS variants".)
        assert!(
            dy.abs() < 0.25 * dx,
            "density {density}: dy {dy} m, |V| {v} m/s"
        );
    }
}

/// A body placed inside a block takes the place of the medium: no medium particle inside its
/// box, and the sites left out (within half a spacing of the box) are counted.
#[test]
fn a_body_inside_a_block_leaves_no_medium_in_its_box() {
    let path = crate::common::scenario_path("floating-box-slab");
    let text = std::fs::read_to_string(&path).unwrap();
    let (sc, _) = scenario::load_str(&text, "floating-box", &[]).unwrap();
    let scene = Scene::build(&sc).unwrap();
    let b = &sc.bodies[0];
    let p = &scene.particles;
    let medium: Vec<usize> = (0..p.len())
        .filter(|&i| p.kind[i] == sphpms::particles::Kind::Medium)
        .collect();
    let inside = medium
        .iter()
        .filter(|&&i| (0..3).all(|a| (p.pos[i][a] - b.center[a]).abs() < 0.5 * b.size[a]))
        .count();
    assert_eq!(inside, 0, "medium particles inside the body's box");
    // The block's lattice holds 40 x 20 x 8 sites; the body's box covers 10 x 5 x 8 of them.
    assert_eq!(scene.medium_left_out, 400);
    assert_eq!(medium.len(), 40 * 20 * 8 - 400);
    assert_eq!(scene.bodies.bodies[0].ids.len(), 400);
}

#[test]
fn a_body_in_a_wall_is_an_error_naming_both() {
    let path = crate::common::scenario_path("floating-box-slab");
    let text = std::fs::read_to_string(&path).unwrap();
    let err = scenario::load_str(
        &text,
        "floating-box",
        &["bodies.0.center=[0.2,0.0,0.04]".into()],
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("\"box\"") && err.contains("walls[0]") && err.contains("-y"),
        "{err}"
    );
}

/// A particle whose sound speed runs away sets a time step far below the first: the run
/// stops and names it, instead of crawling on.
#[test]
fn a_time_step_below_the_floor_stops_the_run_naming_the_particle() {
    let path = crate::common::scenario_path("floating-box-slab");
    let text = std::fs::read_to_string(&path).unwrap();
    let (sc, _) = scenario::load_str(&text, "floating-box", &[]).unwrap();
    let mut s = Solver::from_scenario(&sc).unwrap();
    s.step(1.0).unwrap();
    // Tait: c = c0 (ρ/ρ0)^3, so ten times the density is a thousand times the sound speed.
    let k = (0..s.scene.particles.len())
        .find(|&i| s.scene.particles.kind[i] == sphpms::particles::Kind::Medium)
        .unwrap();
    s.scene.particles.rho[k] *= 11.0;
    let id = s.scene.particles.id[k];
    let stop = s.step(1.0).unwrap_err();
    assert_eq!(stop.id, id);
    assert!(
        stop.what.contains("below") && stop.what.contains("signal speed"),
        "{}",
        stop.what
    );
}

/// The floating observer's Archimedes: for `floating-box` (water 0.4 x 0.2 m less the box
/// 0.1 x 0.05 m, the box of half the water's density) the level with the box floating is
/// (0.08 - 0.005 + 0.0025) / 0.4 = 0.19375 m and the draft 25 mm.
#[test]
fn the_floating_observer_predicts_archimedes_level_and_draft() {
    let sets = vec![
        "numerics.end_time=0.02".to_string(),
        "numerics.snapshot_interval=0".to_string(),
    ];
    let loaded = scenario::load(&crate::common::scenario_path("floating-box-slab"), &sets).unwrap();
    let out = crate::common::temp_dir("floating-observer");
    crate::common::run_on_threads(&loaded, &out, 2);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let metric = |k: &str| summary["metrics"][k]["value"].as_f64().unwrap();
    assert!((metric("box_water_level") - 0.19375).abs() < 1e-12);
    assert!((metric("box_draft_archimedes") - 0.025).abs() < 1e-12);
    // At 0.02 s the water above the box is 7 layers of its 10 x 8 columns (about 1 g each).
    let on_top = metric("box_medium_on_top");
    assert!(
        (on_top / 0.56 - 1.0).abs() < 0.01,
        "water on the box: {on_top} kg"
    );
    assert_eq!(metric("medium_left_out"), 400.0);
}

/// Soil neighbours on a cubic lattice of spacing `dx` inside the kernel support of a point at
/// the origin, where `keep(x)`; their kernel weights and the stress `sigma(x)` at each.
fn fit_of(
    dx: f64,
    h: f64,
    keep: impl Fn(&Vec3) -> bool,
    sigma: impl Fn(&Vec3) -> Mat3,
) -> (LinearStressFit, WallSums) {
    let kernel = Kernel::new(KernelKind::CubicSpline, h, 3);
    let (mut fit, mut adami) = (LinearStressFit::default(), WallSums::default());
    let n = (2.0 * h / dx).ceil() as i32;
    for i in -n..=n {
        for j in -n..=n {
            for k in -n..=n {
                let x = Vec3::new(i as f64, j as f64, k as f64) * dx;
                let r = x.norm();
                if r >= 2.0 * h || !keep(&x) {
                    continue;
                }
                let (w, xbf) = (kernel.w(r), -x);
                fit.add(w, 1800.0, &xbf, &sigma(&x));
                adami.add(w, 0.0, 1800.0, &xbf, &Vec3::zeros());
                adami.add_stress(w, &sigma(&x));
            }
        }
    }
    (fit, adami)
}

/// Geostatic stress with lateral coefficient `k0`: the surface at y = 0.2 m.
fn geostatic(k0: f64) -> impl Fn(&Vec3) -> Mat3 {
    move |x: &Vec3| {
        let syy = -1800.0 * 9.81 * (0.2 - x.y);
        Mat3::from_diagonal(&Vec3::new(k0 * syy, syy, k0 * syy))
    }
}

#[test]
fn the_soil_stress_fit_is_linear_up_to_its_regularisation_and_adami_along_one_row() {
    let g = Vec3::new(0.0, -9.81, 0.0);
    let dx = 0.01;
    // A stress varying linearly along every axis with every component (shear included).
    let a0 = Mat3::new(-3e3, 200.0, -50.0, 200.0, -4e3, 80.0, -50.0, 80.0, -3.5e3);
    let b = [
        Mat3::new(1e4, -3e3, 1e3, -3e3, 2e4, 5e2, 1e3, 5e2, 1.5e4),
        Mat3::new(8e3, 2e3, -1e3, 2e3, 1.7e4, 3e3, -1e3, 3e3, 9e3),
        Mat3::new(-2e3, 1e3, 4e3, 1e3, 5e3, -1e3, 4e3, -1e3, 3e3),
    ];
    // Adami's gradient: ρ̄ (-g) on the normal components, none on the shear ones.
    let b0 = |a: usize| Mat3::identity() * (-1800.0 * g[a]);
    // Geostatic soil with lateral coefficients 0.3-1 (Adami's form is exact at 1 only), and
    // the general field; each with its gradient along x, y, z.
    let geo = |k0: f64| {
        let unit = Mat3::from_diagonal(&Vec3::new(k0, 1.0, k0)) * (1800.0 * 9.81);
        (unit * -0.2, [Mat3::zeros(), unit, Mat3::zeros()])
    };
    let mut fields = vec![(a0, b)];
    fields.extend([0.3, 0.5, 0.7, 1.0].map(geo));
    // A point under a face, at an edge and at a corner of a box, the soil outside it.
    let sides: [&dyn Fn(&Vec3) -> bool; 3] = [
        &|x: &Vec3| x.y > 0.5 * dx,
        &|x: &Vec3| x.y > 0.5 * dx || x.x > 0.5 * dx,
        &|x: &Vec3| x.y > 0.5 * dx || x.x > 0.5 * dx || x.z > 0.5 * dx,
    ];
    for hf in [1.2, 1.5] {
        let h = hf * dx;
        let kernel = Kernel::new(KernelKind::CubicSpline, h, 3);
        for ((k, keep), (a0, b)) in sides
            .iter()
            .enumerate()
            .flat_map(|s| fields.iter().map(move |f| (s, f)))
        {
            let linear = |x: &Vec3| a0 + b[0] * x.x + b[1] * x.y + b[2] * x.z;
            let bias: f64 = (0..3)
                .map(|a| (b[a] - b0(a)).norm_squared())
                .sum::<f64>()
                .sqrt();
            let (fit, adami) = fit_of(dx, h, keep, linear);
            // The weighted mean and spread of the neighbours, as the fit sees them.
            let (mut w, mut d, mut dd) = (0.0, Vec3::zeros(), Mat3::zeros());
            let n = (2.0 * h / dx).ceil() as i32;
            for x in
                (-n..=n).flat_map(|i| (-n..=n).flat_map(move |j| (-n..=n).map(move |k| (i, j, k))))
            {
                let x = Vec3::new(x.0 as f64, x.1 as f64, x.2 as f64) * dx;
                if x.norm() < 2.0 * h && keep(&x) {
                    let wk = kernel.w(x.norm());
                    (w, d, dd) = (w + wk, d + x * wk, dd + x * x.transpose() * wk);
                }
            }
            let (d, dd) = (d / w, dd / w);
            let spread = (dd - d * d.transpose()).symmetric_eigenvalues().min();
            let eps = 0.01 * h * h;
            let exact = linear(&Vec3::zeros());
            let err = (fit.stress(&g, h) - exact).norm();
            let bound = eps / (spread + eps) * d.norm() * bias;
            let adami_err = (adami.stress(&g) - exact).norm();
            println!("h {hf} side {k}: fit {err:.3e} (bound {bound:.3e}), Adami {adami_err:.3e}, spread/h2 {:.4}", spread / (h * h));
            // The fit is the field, up to the regularisation's pull towards Adami's gradient.
            assert!(
                err <= bound * (1.0 + 1e-9) + 1e-9,
                "h {hf} side {k}: {err} > {bound}"
            );
            // So it is never further from the field than Adami's form, and nearer wherever
            // the field's gradient is not Adami's.
            assert!(
                err <= adami_err + 1e-9,
                "h {hf} side {k}: {err} vs Adami {adami_err}"
            );
            if bias * d.norm() > 1.0 {
                assert!(
                    err < 0.95 * adami_err,
                    "h {hf} side {k}: {err} vs Adami {adami_err}"
                );
            }
        }
    }
    // One row of soil two spacings above (a body particle two rows inside a box's top): no
    // spread along y, so the fit keeps Adami's gradient there, and the field is constant along
    // the row: the two agree.
    let sigma = geostatic(0.5);
    let (fit, adami) = fit_of(dx, 1.5 * dx, |x| (x.y - 2.0 * dx).abs() < 1e-9, &sigma);
    assert_relative_eq!(
        fit.stress(&g, 1.5 * dx),
        adami.stress(&g),
        max_relative = 1e-9
    );
}

/// `floating-box` with its box a quarter spacing off the water's lattice along x and y (or
/// less than half a spacing along either) is put back onto the lattice: the scene is the same,
/// particle for particle, so the run and its draft are the lattice's (docs/cases.md:
/// −0.4 % from the water's volume).
#[test]
fn a_floating_box_off_the_lattice_floats_as_the_one_on_it() {
    let path = crate::common::scenario_path("floating-box");
    let build = |centre: &str| {
        let loaded = scenario::load(&path, &[format!("bodies.0.center={centre}")]).unwrap();
        Scene::build(&loaded.scenario).unwrap().particles
    };
    let on = build("[0.2,0.105]");
    for off in ["[0.2025,0.1075]", "[0.1976,0.1026]", "[0.2049,0.105]"] {
        let p = build(off);
        assert_eq!(p.len(), on.len(), "{off}");
        let moved = p
            .pos
            .iter()
            .zip(&on.pos)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max);
        assert!(
            moved < 1e-12,
            "{off}: a particle {moved} m from its place on the lattice"
        );
        assert_eq!(p.kind, on.kind, "{off}");
    }
}
