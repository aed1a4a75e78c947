//! Helpers shared by the test modules.
use sphpms::math::Vec3;
use sphpms::particles::Kind;
use sphpms::physics::fluid_rates::{ContinuityIn, MomentumIn};
use sphpms::physics::soil::rates_packed::{SoilContinuityIn, SoilMomentumIn};
use sphpms::physics::Fields;
use sphpms::solver::Solver;
use std::path::PathBuf;

/// The fields a soil pass of `s` reads, with `visc_vel` as the velocity every particle shows the
/// viscosity and the velocity gradient (a wall's ghost velocity is not public).
pub fn soil_fields<'a>(s: &'a Solver, visc_vel: &'a [Vec3]) -> Fields<'a> {
    let p = &s.scene.particles;
    Fields {
        kernel: s.scene.kernel,
        gravity: s.scene.gravity,
        wall_ghosts: true,
        kind: &p.kind,
        pos: &p.pos,
        vel: &p.vel,
        visc_vel,
        rho: &p.rho,
        mass: &p.mass,
    }
}

/// The water force pass's records of every particle of `s`, with the velocity standing in for
/// the viscosity's (a wall's ghost velocity is not public).
pub fn water_momentum_records(s: &Solver) -> Vec<MomentumIn> {
    let p = &s.scene.particles;
    let eos = s.scene.water.expect("a water scene").eos;
    (0..p.len())
        .map(|i| MomentumIn {
            pos: p.pos[i],
            visc_vel: p.vel[i],
            rho: p.rho[i],
            mass: p.mass[i],
            p_rho2: p.pressure[i] / (p.rho[i] * p.rho[i]),
            sound: eos.sound_speed(p.rho[i]),
            wall: (p.kind[i] == Kind::Wall) as u8 as f64,
        })
        .collect()
}

/// The water continuity pass's records of every particle of `s`.
pub fn water_continuity_records(s: &Solver) -> Vec<ContinuityIn> {
    let p = &s.scene.particles;
    (0..p.len())
        .map(|i| ContinuityIn {
            pos: p.pos[i],
            vel: p.vel[i],
            mass: p.mass[i],
            rho: p.rho[i],
            volume: p.mass[i] / p.rho[i],
            medium: (p.kind[i] == Kind::Medium) as u8 as f64,
        })
        .collect()
}

/// The soil force and continuity passes' records of every particle of `s`, with the velocity
/// standing in for the viscosity's and the velocity gradient's.
pub fn soil_records(s: &Solver) -> (Vec<SoilMomentumIn>, Vec<SoilContinuityIn>) {
    let p = &s.scene.particles;
    let n = p.len();
    let momentum = (0..n)
        .map(|i| SoilMomentumIn::new(p.pos[i], p.vel[i], p.rho[i], p.mass[i], &p.stress[i]))
        .collect();
    let continuity = (0..n)
        .map(|i| SoilContinuityIn {
            pos: p.pos[i],
            vel: p.vel[i],
            l_vel: p.vel[i],
            mass: p.mass[i],
            volume: p.mass[i] / p.rho[i],
        })
        .collect();
    (momentum, continuity)
}

/// Path of a canonical scenario file.
pub fn scenario_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(format!("{name}.toml"))
}

/// The solver of canonical scenario `name` with the `--set` overrides `sets`.
pub fn solver_of(name: &str, sets: &[&str]) -> Solver {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let sc = sphpms::scenario::load(&scenario_path(name), &sets)
        .unwrap()
        .scenario;
    Solver::from_scenario(&sc).unwrap()
}

/// A fresh empty folder under the target directory.
pub fn temp_dir(tag: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(tag);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The release or debug binary built for the tests.
pub fn binary() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_sphpms"))
}

/// Overrides that turn `hydrostatic-column` into a column without side walls (periodic x and
/// z, 0.2 x 0.3 x 0.16 m of water on a floor) at spacing `dx`; callers add their own keys.
pub fn periodic_column(dx: f64) -> Vec<String> {
    vec![
        format!("numerics.spacing={dx}"),
        "domain.min=[0.0,-0.1,0.0]".into(),
        "domain.max=[0.2,0.5,0.16]".into(),
        "domain.periodic=[true,false,true]".into(),
        "blocks.0.max=[0.2,0.3,0.16]".into(),
        "walls.0.max=[0.2,0.35,0.16]".into(),
        r#"walls.0.open=["+y","-x","+x"]"#.into(),
    ]
}

/// Runs `loaded` into `out` (no progress bar) on a pool of `threads` threads.
pub fn run_on_threads(
    loaded: &sphpms::scenario::Loaded,
    out: &std::path::Path,
    threads: usize,
) -> sphpms::runner::RunResult {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        sphpms::runner::run(
            loaded,
            &sphpms::runner::RunOptions {
                out: Some(out.to_path_buf()),
                progress: false,
                ..Default::default()
            },
        )
    })
    .unwrap()
}
