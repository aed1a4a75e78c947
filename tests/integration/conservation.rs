//! Conservation guards. A blob moving in a fully periodic box, with no walls and no gravity:
//! total mass is conserved exactly, linear momentum to round-off (every pair force is
//! antisymmetric: seed eq. 8 with the symmetric `σ_i/ρ_i² + σ_j/ρ_j²` form), and the
//! mechanical energy does not grow.
use sphpms::math::Vec3;
use sphpms::observe::energy::mechanical_energy;
use sphpms::particles::Kind;
use sphpms::scenario::{self, Scene};
use sphpms::solver::Solver;

fn blob(material: &str) -> String {
    in_box(material, [0.2, 0.6])
}

/// The periodic box with `material` filling the cube `[lo, hi]^3` of it.
fn in_box(material: &str, [lo, hi]: [f64; 2]) -> String {
    format!(
        r#"
name = "blob"
description = "moving blob, periodic box, no gravity"
gravity = [0.0, 0.0, 0.0]
[numerics]
spacing = 0.05
end_time = 1.0
output_interval = 0.1
[domain]
min = [0.0, 0.0, 0.0]
max = [0.8, 0.8, 0.8]
periodic = [true, true, true]
{material}
[[blocks]]
name = "blob"
material = "m"
min = [{lo}, {lo}, {lo}]
max = [{hi}, {hi}, {hi}]
"#
    )
}

const WATER: &str = r#"[[materials]]
model = "water"
name = "m"
density = 1000.0
sound_speed = 20.0
viscosity_alpha = 0.1
diffusion = "molteni"
"#;

const SOIL: &str = r#"[[materials]]
model = "soil"
name = "m"
density = 1800.0
young_modulus = 5.0e6
poisson_ratio = 0.3
friction_angle = 30.0
cohesion = 2000.0
artificial_stress = 0.3
viscosity_alpha = 0.1
"#;

fn momentum(s: &Solver) -> (Vec3, f64) {
    let p = &s.scene.particles;
    let mut total = Vec3::zeros();
    let mut scale = 0.0;
    for i in 0..p.len() {
        if p.kind[i] != Kind::Wall {
            total += p.vel[i] * p.mass[i];
            scale += p.vel[i].norm() * p.mass[i];
        }
    }
    (total, scale)
}

/// Runs the blob with a swirling, drifting, compressed start; returns |ΔP| / Σ m|v| and the
/// largest rise of the mechanical energy over its initial value (relative) in the first and
/// in the second half of the steps.
fn run_blob(material: &str, steps: usize) -> (f64, [f64; 2]) {
    run_scene(&blob(material), steps)
}

fn run_scene(text: &str, steps: usize) -> (f64, [f64; 2]) {
    let (sc, _) = scenario::load_str(text, "blob.toml", &[]).unwrap();
    let mut scene = Scene::build(&sc).unwrap();
    let p = &mut scene.particles;
    let tau = std::f64::consts::TAU / 0.8;
    for i in 0..p.len() {
        let x = p.pos[i];
        p.vel[i] = Vec3::new(
            0.3 + 0.5 * (tau * x.y).sin(),
            -0.2 + 0.5 * (tau * x.z).sin(),
            0.1 + 0.5 * (tau * x.x).sin(),
        );
        p.rho[i] *= 1.0 + 0.01 * (tau * (x.x + x.y)).cos();
    }
    let mass0: Vec<u64> = p.mass.iter().map(|m| m.to_bits()).collect();
    let mut s = Solver::from_scene(scene, &sc.numerics).unwrap();
    let (p0, scale) = momentum(&s);
    let e0 = mechanical_energy(&s);
    let mut rise = [0.0f64; 2];
    for k in 0..steps {
        s.step(1.0).unwrap();
        let r = &mut rise[2 * k / steps];
        *r = r.max((mechanical_energy(&s) - e0) / e0.abs());
    }
    // Mass: the same particles with bit-identical masses (sorted back by id).
    let p = &s.scene.particles;
    let mut by_id: Vec<(u32, u64)> =
        p.id.iter()
            .zip(&p.mass)
            .map(|(&i, m)| (i, m.to_bits()))
            .collect();
    by_id.sort();
    assert_eq!(by_id.iter().map(|x| x.1).collect::<Vec<_>>(), mass0);
    let (p1, _) = momentum(&s);
    ((p1 - p0).norm() / scale, rise)
}

fn check(what: &str, material: &str) {
    let (dp, [early, late]) = run_blob(material, 300);
    eprintln!("{what}: |dP|/sum m|v| = {dp:.3e}, energy rise {early:.3e} (first half), {late:.3e} (second half)");
    assert!(dp < 1e-13, "momentum changed by {dp:.3e} of sum m|v|");
    // Symplectic Euler keeps the energy within an O(dt) band (no secular growth): the water
    // only dissipates; the elastic-plastic soil oscillates by < 0.1 % (0.8 % if purely
    // elastic, cohesion 2 MPa), and its rise must not grow from the first half to the second.
    assert!(
        early.max(late) < 1e-2,
        "energy rose by {:.3e}",
        early.max(late)
    );
    assert!(
        late <= 1.05 * early + 1e-9,
        "energy rise grows: {early:.3e} then {late:.3e}"
    );
}

#[test]
fn water_blob_conserves_mass_and_momentum_and_does_not_gain_energy() {
    check("water", WATER);
}

#[test]
fn water_blob_with_gradient_correction_conserves_momentum() {
    // Bonet & Lok: each pair takes the mean of the two particles' correction matrices, so the
    // pair forces stay opposite (not along the line of centres: angular momentum is not exact,
    // and the energy is not guaranteed, so only momentum is checked).
    let material = WATER.replace(
        "diffusion",
        "gradient_correction = \"bonet-lok\"\ndiffusion",
    );
    let (dp, [early, late]) = run_blob(&material, 300);
    eprintln!("water, Bonet-Lok: |dP|/sum m|v| = {dp:.3e}, energy rise {early:.3e}, {late:.3e}");
    assert!(dp < 1e-13, "momentum changed by {dp:.3e} of sum m|v|");
}

#[test]
fn soil_blob_conserves_mass_and_momentum_and_does_not_gain_energy() {
    check("soil", SOIL);
}

/// A closed box: the medium fills the whole periodic box (no free surface, no walls), and the
/// pair passes are the default ones (the fast packed passes where the CPU has AVX2; soil
/// without artificial stress, which would run the reference passes). Over 1 000 steps the
/// total momentum may change by round-off only.
fn closed_box(what: &str, material: &str) {
    let (dp, _) = run_scene(&in_box(material, [0.0, 0.8]), 1000);
    eprintln!("{what}, closed periodic box, 1000 steps: |dP|/sum m|v| = {dp:.3e}");
    assert!(dp < 1e-13, "momentum changed by {dp:.3e} of sum m|v|");
}

#[test]
fn a_closed_periodic_water_box_keeps_its_momentum_over_1000_steps() {
    closed_box("water", WATER);
}

#[test]
fn a_closed_periodic_soil_box_keeps_its_momentum_over_1000_steps() {
    closed_box("soil", &SOIL.replace("artificial_stress = 0.3\n", ""));
}
