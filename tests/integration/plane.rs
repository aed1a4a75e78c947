//! Plane (2D) scenes: the kernels' plane normalisation and lattice sums, the neighbour search
//! in a plane, the `[x, y]` input and its errors, plane strain in the soil model, a body
//! rotating about z, a column at rest, the dam break held by its tank, and determinism.
use crate::common::{binary, run_on_threads, scenario_path, temp_dir};
use approx::assert_relative_eq;
use sphpms::kernels::{Kernel, KernelKind};
use sphpms::math::{Mat3, Vec3};
use sphpms::neighbors::{brute_force, CellList, Domain};
use sphpms::particles::Kind;
use sphpms::physics::soil::drucker_prager_bui2008::{DpFit, DruckerPrager};
use sphpms::scenario::{self, Scene};
use sphpms::solver::Solver;

const KINDS: [KernelKind; 2] = [KernelKind::CubicSpline, KernelKind::WendlandC2];

#[test]
fn plane_kernels_integrate_to_one_over_the_plane() {
    for kind in KINDS {
        let k = Kernel::new(kind, 0.5, 2);
        let n = 400;
        let d = 2.0 * k.support() / n as f64;
        let mut sum = 0.0;
        for i in 0..n {
            for j in 0..n {
                let x = Vec3::new(i as f64 + 0.5, j as f64 + 0.5, 0.0) * d
                    - Vec3::new(k.support(), k.support(), 0.0);
                sum += k.w(x.norm()) * d * d;
            }
        }
        assert_relative_eq!(sum, 1.0, epsilon = 1e-5);
    }
    // The published constants: 10/(7π h²) and 7/(4π h²) at r = 0 (times 1 for both forms).
    let h: f64 = 0.3;
    let pi = std::f64::consts::PI;
    assert_relative_eq!(
        Kernel::new(KernelKind::CubicSpline, h, 2).w(0.0),
        10.0 / (7.0 * pi * h * h),
        max_relative = 1e-15
    );
    assert_relative_eq!(
        Kernel::new(KernelKind::WendlandC2, h, 2).w(0.0),
        7.0 / (4.0 * pi * h * h),
        max_relative = 1e-15
    );
}

/// `(Σ V W, Σ V ∇W, Σ V (x_j - x_i)_x (∇_i W)_x)` at a site of an infinite plane lattice.
fn lattice_sums(k: &Kernel, sites: &[Vec3], area: f64) -> (f64, Vec3, f64) {
    let mut s = (0.0, Vec3::zeros(), 0.0);
    for x in sites {
        let r = x.norm();
        s.0 += area * k.w(r);
        // x_j - x_i = x, x_ij = -x.
        let g = -x * k.dw_dr_over_r(r);
        s.1 += g * area;
        s.2 += area * x.x * g.x;
    }
    s
}

#[test]
fn plane_lattice_sums_of_the_kernel_and_its_gradient() {
    let dx = 1.0;
    let k = Kernel::new(KernelKind::CubicSpline, 1.2 * dx, 2);
    let square: Vec<Vec3> = (-5i32..=5)
        .flat_map(|i| (-5i32..=5).map(move |j| Vec3::new(i as f64, j as f64, 0.0)))
        .collect();
    // Hexagonal packing of one site per Δd² (the scene builder's plane "fcc").
    let a = (2.0 / 3f64.sqrt()).sqrt() * dx;
    let hex: Vec<Vec3> = (-12i32..=12)
        .flat_map(|i| (-8i32..=8).map(move |j| (i, j)))
        .filter(|(i, j)| (i + j).rem_euclid(2) == 0)
        .map(|(i, j)| Vec3::new(i as f64 * 0.5 * a, j as f64 * 0.5 * 3f64.sqrt() * a, 0.0))
        .collect();
    for (name, sites) in [("square", &square), ("hexagonal", &hex)] {
        let (w, g, m) = lattice_sums(&k, sites, dx * dx);
        eprintln!("{name}: sum W {w:.5}, first moment {m:.5}");
        // Partition of unity within 1 %, a symmetric lattice's gradient sum vanishes, and the
        // first moment (1 for an exact gradient) is off by the few per cent that the
        // Bonet-Lok correction removes.
        assert_relative_eq!(w, 1.0, epsilon = 0.01);
        assert!(g.norm() < 1e-12, "{name}: {g:?}");
        assert!((m - 1.0).abs() < 0.04, "{name}: first moment {m}");
    }
}

#[test]
fn plane_neighbour_search_matches_brute_force() {
    for periodic_x in [false, true] {
        let dx = 0.05;
        let domain = Domain {
            min: Vec3::new(0.0, 0.0, -0.5 * dx),
            max: Vec3::new(1.0, 0.6, 0.5 * dx),
            periodic: [periodic_x, false, false],
        };
        // A scattered plane cloud, deterministic.
        let pos: Vec<Vec3> = (0..400)
            .map(|n| {
                let u = ((n * 7919) % 1000) as f64 / 1000.0;
                let v = ((n * 104729) % 997) as f64 / 997.0;
                Vec3::new(u, 0.6 * v, 0.0)
            })
            .collect();
        let radius = 2.4 * dx;
        let mut cells = CellList::new(domain.clone(), radius).unwrap();
        let order = cells.sort(&pos);
        let sorted: Vec<Vec3> = order.iter().map(|&k| pos[k as usize]).collect();
        for i in 0..sorted.len() {
            let mut found = Vec::new();
            cells.for_each_neighbor(i, &sorted, |j, xij, _| {
                assert_eq!(xij.z, 0.0);
                found.push(j);
            });
            found.sort();
            assert_eq!(
                found,
                brute_force::neighbors(&domain, &sorted, i, radius),
                "periodic x {periodic_x}, particle {i}"
            );
        }
    }
}

#[test]
fn plane_input_is_x_y_and_z_keys_are_errors() {
    let f = scenario_path("dam-break").display().to_string();
    let cases: [(&str, &[&str]); 4] = [
        (
            "blocks.0.max=[0.05715,0.1143,0.04]",
            &["blocks.0.max", "[x, y]"],
        ),
        (
            "domain.periodic=[false,false,true]",
            &["domain.periodic", "z"],
        ),
        (r#"walls.0.open=["+y","-z"]"#, &["walls.0.open", "z faces"]),
        ("dimension=4", &["dimension", "2"]),
    ];
    for (set, needles) in cases {
        let out = std::process::Command::new(binary())
            .args(["scenario", &f, "--quiet", "--set", set])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{set}: {err}");
        for n in needles.iter().chain([&f.as_str()]) {
            assert!(err.contains(n), "{set}: `{n}` not in {err}");
        }
    }
    let text = std::fs::read_to_string(scenario_path("floating-box")).unwrap();
    for (w, ok) in [
        ("[0.0, 0.0, 1.0]", true),
        ("[1.0]", true),
        ("[0.5, 0.0, 1.0]", false),
    ] {
        let text = text.replace(
            "variant = \"recommended\"",
            &format!("variant = \"recommended\"\nangular_velocity = {w}"),
        );
        let r = scenario::load_str(&text, "floating-box", &[]);
        assert_eq!(r.is_ok(), ok, "{w}: {:?}", r.err());
        if let Err(e) = r {
            assert!(e.message.contains("bodies.0.angular_velocity"), "{e}");
        }
    }
}

#[test]
fn a_plane_scene_is_one_layer_at_z_zero_with_masses_per_metre() {
    let loaded = scenario::load(&scenario_path("dam-break"), &[]).unwrap();
    let scene = Scene::build(&loaded.scenario).unwrap();
    let p = &scene.particles;
    assert_eq!(scene.dimension, 2);
    assert!(p.pos.iter().all(|x| x.z == 0.0));
    let dx = scene.dx;
    let water: Vec<usize> = (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Medium)
        .collect();
    // a/20 = Δd: a 20 x 40 column of particles of mass ρ Δd² (kg per metre of depth).
    assert_eq!(water.len(), 800);
    let mass: f64 = water.iter().map(|&i| p.mass[i]).sum();
    let rho0 = 1000.0;
    assert_relative_eq!(mass, rho0 * 0.05715 * 0.1143, max_relative = 0.01);
    for &i in &water {
        assert_relative_eq!(p.mass[i] / p.rho[i], dx * dx, max_relative = 2e-3);
    }
}

#[test]
fn plane_strain_keeps_the_out_of_plane_strain_zero_and_carries_sigma_zz() {
    // An elastic state under an in-plane velocity gradient (no ∂/∂z, no v_z): the stress rate's
    // zz entry is λ (ε̇_xx + ε̇_yy), so σ_zz = ν (σ_xx + σ_yy) for a start from zero stress.
    let (e, nu) = (1.0e7, 0.3);
    let dp = DruckerPrager::new(e, nu, 30.0, 0.0, 1.0e9, DpFit::PlaneStrain);
    let l = Mat3::new(-1e-3, 2e-4, 0.0, 5e-4, -3e-3, 0.0, 0.0, 0.0, 0.0);
    let mut sigma = Mat3::zeros();
    for _ in 0..10 {
        sigma += dp.stress_rate(&sigma, &l) * 1e-2;
    }
    let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    assert_relative_eq!(
        sigma[(2, 2)],
        nu * (sigma[(0, 0)] + sigma[(1, 1)]),
        max_relative = 1e-3
    );
    assert_relative_eq!(sigma[(2, 2)], lambda * (-4e-3) * 0.1, max_relative = 1e-3);
    assert_eq!(sigma[(0, 2)], 0.0);
    assert_eq!(sigma[(1, 2)], 0.0);
    // And σ_zz enters the yield function (it is part of I1 and J2).
    let mut s2 = sigma;
    s2[(2, 2)] *= 2.0;
    assert!(dp.yield_function(&s2) != dp.yield_function(&sigma));
}

const PLANE_BODY: &str = r#"
name = "plane-body"
description = "a plane body thrown and spinning in vacuum"
dimension = 2
gravity = [0.0, -9.81]
[numerics]
spacing = 0.02
end_time = 1.0
output_interval = 0.1
[domain]
min = [-4.0, -4.0]
max = [4.0, 4.0]
[[materials]]
model = "water"
name = "pms-fluid"
density = 1000.0
sound_speed = 20.0
[[bodies]]
name = "b"
center = [0.0, 0.0]
size = [0.3, 0.14]
density = 1000.0
velocity = [1.0, 2.0]
angular_velocity = [3.0]
"#;

#[test]
fn a_plane_body_rotates_about_z_and_keeps_its_angular_momentum() {
    for variant in ["exact-rotation", "newton-euler", "recommended"] {
        let (sc, _) =
            scenario::load_str(PLANE_BODY, "plane-body", &[format!("variant={variant}")]).unwrap();
        let scene = Scene::build(&sc).unwrap();
        let mut s = Solver::from_scene(scene, &sc.numerics).unwrap();
        let lz = |s: &Solver| {
            let b = &s.scene.bodies.bodies[0];
            let (p, slot) = (&s.scene.particles, s.slots());
            let m: f64 = b.mass.iter().sum();
            let (mut x, mut v) = (Vec3::zeros(), Vec3::zeros());
            for (&id, &mi) in b.ids.iter().zip(&b.mass) {
                x += p.pos[slot[id as usize]] * mi;
                v += p.vel[slot[id as usize]] * mi;
            }
            let (x, v) = (x / m, v / m);
            let mut l = Vec3::zeros();
            for (&id, &mi) in b.ids.iter().zip(&b.mass) {
                let k = slot[id as usize];
                l += (p.pos[k] - x).cross(&(p.vel[k] - v)) * mi;
                assert_eq!(p.pos[k].z, 0.0);
            }
            l
        };
        let l0 = lz(&s);
        assert!(l0.z > 0.0 && l0.x == 0.0 && l0.y == 0.0);
        while s.clock.time < sc.numerics.end_time {
            s.step(1.0).unwrap();
        }
        let l1 = lz(&s);
        assert_eq!((l1.x, l1.y), (0.0, 0.0), "{variant}");
        assert!(
            ((l1.z - l0.z) / l0.z).abs() < 1e-10,
            "{variant}: L_z {} -> {}",
            l0.z,
            l1.z
        );
    }
}

/// The outputs of a plane run of `name` on `threads` threads.
fn plane_run(name: &str, sets: &[String], threads: usize) -> std::path::PathBuf {
    let loaded = scenario::load(&scenario_path(name), sets).unwrap();
    let out = temp_dir(&format!("plane-{name}-{threads}"));
    run_on_threads(&loaded, &out, threads);
    out
}

#[test]
fn a_plane_water_column_settles_at_hydrostatic_pressure() {
    let sets = vec![
        "numerics.spacing=0.01".to_string(),
        "numerics.end_time=0.6".into(),
        "numerics.snapshot_interval=0".into(),
    ];
    let out = plane_run("hydrostatic-column", &sets, 2);
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["dimension"], 2);
    let l2 = summary["metrics"]["pressure_l2_error"]["value"]
        .as_f64()
        .unwrap();
    assert!(l2 < 0.02, "pressure L2 error {l2}");
    assert_eq!(summary["metrics"]["energy_change"]["unit"], "-");
    let header = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert!(header.starts_with("time_s,dt_s,kinetic_energy_J_per_m,"));
}

#[test]
fn the_plane_dam_break_stays_in_its_tank_to_t_12() {
    // a/10, to T = t sqrt(2g/a) = 12: the surge runs up the far wall and falls back.
    let loaded = scenario::load(
        &scenario_path("dam-break"),
        &["numerics.spacing=0.005715".to_string()],
    )
    .unwrap();
    let scene = Scene::build(&loaded.scenario).unwrap();
    let mut s = Solver::from_scene(scene, &loaded.scenario.numerics).unwrap();
    let end = 12.0 / (2.0 * 9.81 / 0.05715f64).sqrt();
    let dx = s.scene.dx;
    let mut deepest = 0.0f64;
    while s.clock.time < end {
        s.step(1.0).unwrap();
        let p = &s.scene.particles;
        for i in 0..p.len() {
            if p.kind[i] == Kind::Medium {
                let x = p.pos[i];
                deepest = deepest.max(-x.x).max(x.x - 0.4572).max(-x.y);
            }
        }
    }
    // No water centre deeper in a wall than half a spacing past its face.
    assert!(deepest < 0.5 * dx, "deepest {deepest} m, dx {dx} m");
}

#[test]
fn plane_scenes_are_identical_on_one_and_two_threads() {
    for (name, end) in [
        ("dam-break", "0.05"),
        ("soil-collapse", "0.01"),
        ("floating-box", "0.02"),
    ] {
        let sets = vec![
            format!("numerics.end_time={end}"),
            "numerics.output_interval=0.002".to_string(),
        ];
        let a = plane_run(name, &sets, 1);
        let b = plane_run(name, &sets, 2);
        for f in ["timeseries.csv", "particles_00001.vtu"] {
            assert!(
                std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(),
                "{name}: {f} differs between 1 and 2 threads"
            );
        }
    }
}
