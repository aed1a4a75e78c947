//! The `bench` command: the speed of a step on eight scene types (3D water dam break, soil
//! block, soil block with a standing rigid body, and periodic boxes of water and of soil,
//! whose make-up does not change with their size; and as plane scenes of the same particle
//! counts, the dam break and the two boxes) at several sizes, on 2 threads and on 1. Prints
//! one table (particles, neighbours, particle-steps/s, in-support pair interactions/s of the
//! force pass, bytes per particle from the peak resident set) and writes it as CSV.

mod run;

pub use run::{digest, run};

use crate::particles::Kind;
use crate::scenario::{self, Scene};
use crate::solver::Solver;
use std::time::Instant;

/// The scene types measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SceneType {
    Water,
    Soil,
    SoilWithBody,
    /// Water at rest filling a box periodic along all three axes: no walls and no free
    /// surface at any size, so its cost per particle-step shows how the step scales with the
    /// particle count alone (the tank scenes' share of cheap wall particles falls with size).
    WaterBox,
    /// The same box filled with soil: the soil step's scaling with the particle count alone.
    SoilBox,
    /// The water dam break as a plane (2D) scene of the same particle count.
    PlaneWater,
    /// The periodic water box as a plane scene.
    PlaneWaterBox,
    /// The periodic soil box as a plane scene.
    PlaneSoilBox,
}

impl SceneType {
    pub fn by_name(name: &str) -> Option<SceneType> {
        Self::ALL.into_iter().find(|k| k.id() == name)
    }

    /// Short name for the command line.
    pub fn id(self) -> &'static str {
        match self {
            SceneType::Water => "water",
            SceneType::Soil => "soil",
            SceneType::SoilWithBody => "soil-body",
            SceneType::WaterBox => "water-box",
            SceneType::SoilBox => "soil-box",
            SceneType::PlaneWater => "plane-water",
            SceneType::PlaneWaterBox => "plane-water-box",
            SceneType::PlaneSoilBox => "plane-soil-box",
        }
    }

    pub const ALL: [SceneType; 8] = [
        SceneType::Water,
        SceneType::Soil,
        SceneType::SoilWithBody,
        SceneType::WaterBox,
        SceneType::SoilBox,
        SceneType::PlaneWater,
        SceneType::PlaneWaterBox,
        SceneType::PlaneSoilBox,
    ];

    /// A plane (2D) scene.
    pub fn is_plane(self) -> bool {
        matches!(
            self,
            SceneType::PlaneWater | SceneType::PlaneWaterBox | SceneType::PlaneSoilBox
        )
    }

    /// A box periodic along every axis of its dimension.
    pub fn is_periodic_box(self) -> bool {
        matches!(
            self,
            SceneType::WaterBox
                | SceneType::SoilBox
                | SceneType::PlaneWaterBox
                | SceneType::PlaneSoilBox
        )
    }

    fn is_water(self) -> bool {
        matches!(
            self,
            SceneType::Water
                | SceneType::WaterBox
                | SceneType::PlaneWater
                | SceneType::PlaneWaterBox
        )
    }

    pub fn name(self) -> &'static str {
        match self {
            SceneType::Water => "water dam break",
            SceneType::Soil => "soil block",
            SceneType::SoilWithBody => "soil block + body",
            SceneType::WaterBox => "water box (periodic)",
            SceneType::SoilBox => "soil box (periodic)",
            SceneType::PlaneWater => "plane water dam break",
            SceneType::PlaneWaterBox => "plane water box (periodic)",
            SceneType::PlaneSoilBox => "plane soil box (periodic)",
        }
    }
}

/// A 3D scene: a 0.6 m cube of medium against the back wall of a 1.6 x 0.7 x 0.6 m tank,
/// released at t = 0 (for soil, a sand at geostatic stress; with a standing body beside it).
pub fn scene_text(kind: SceneType, spacing: f64) -> String {
    if kind.is_periodic_box() {
        return box_text(kind, spacing);
    }
    if kind == SceneType::PlaneWater {
        return plane_dam_break_text(spacing);
    }
    let material = match kind {
        SceneType::Water => WATER,
        _ => SOIL,
    };
    let start = if kind == SceneType::Water {
        "hydrostatic = true"
    } else {
        "geostatic = true"
    };
    let body = if kind == SceneType::SoilWithBody {
        "[[bodies]]\nname = \"body\"\ncenter = [1.0, 0.15, 0.3]\nsize = [0.09, 0.3, 0.09]\ndensity = 2000.0\nvariant = \"recommended\"\n"
    } else {
        ""
    };
    let pad = 4.0 * spacing;
    format!(
        "name = \"bench\"\ndescription = \"bench\"\n[numerics]\nspacing = {spacing}\nend_time = 1.0\noutput_interval = 0.1\n\
         [domain]\nmin = [{lo}, {lo}, {lo}]\nmax = [{x}, 0.8, {z}]\n[[materials]]\n{material}\
         [[blocks]]\nname = \"column\"\nmaterial = \"m\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.6, 0.6, 0.6]\n{start}\n\
         [[walls]]\nmin = [0.0, 0.0, 0.0]\nmax = [1.6, 0.7, 0.6]\nlayers = 3\nopen = [\"+y\"]\nslip = \"free-slip\"\n{body}",
        lo = -pad,
        x = 1.6 + pad,
        z = 0.6 + pad,
    )
}

/// The plane dam break: the 0.6 m square column against the back wall of a 1.6 x 0.7 m tank.
fn plane_dam_break_text(spacing: f64) -> String {
    let pad = 4.0 * spacing;
    format!(
        "name = \"bench\"\ndescription = \"bench\"\ndimension = 2\ngravity = [0.0, -9.81]\n[numerics]\nspacing = {spacing}\nend_time = 1.0\noutput_interval = 0.1\n\
         [domain]\nmin = [{lo}, {lo}]\nmax = [{x}, 0.8]\n[[materials]]\n{WATER}\
         [[blocks]]\nname = \"column\"\nmaterial = \"m\"\nmin = [0.0, 0.0]\nmax = [0.6, 0.6]\nhydrostatic = true\n\
         [[walls]]\nmin = [0.0, 0.0]\nmax = [1.6, 0.7]\nlayers = 3\nopen = [\"+y\"]\nslip = \"free-slip\"\n",
        lo = -pad,
        x = 1.6 + pad,
    )
}

/// The bench's materials: water, and a sand (cohesionless in the tanks).
const WATER: &str = "model = \"water\"\nname = \"m\"\ndensity = 1000.0\nsound_speed = 20.0\nviscosity_alpha = 0.02\ndiffusion = \"fourtakas\"\n";
const SOIL: &str = "model = \"soil\"\nname = \"m\"\ndensity = 1800.0\nyoung_modulus = 5.0e6\npoisson_ratio = 0.3\nfriction_angle = 30.0\ncohesion = 0.0\nviscosity_alpha = 0.1\n";

/// Side of the periodic boxes (m).
const BOX: f64 = 0.6;

/// A `BOX`-wide cube of water (or soil) at rest, periodic along x, y and z, without gravity;
/// `spacing` should divide `BOX` so that the lattice closes across the periodic faces.
fn box_text(kind: SceneType, spacing: f64) -> String {
    let material = if kind.is_water() { WATER } else { SOIL };
    if kind.is_plane() {
        return format!(
            "name = \"bench\"\ndescription = \"bench\"\ndimension = 2\ngravity = [0.0, 0.0]\n[numerics]\nspacing = {spacing}\nend_time = 1.0\noutput_interval = 0.1\n\
             [domain]\nmin = [0.0, 0.0]\nmax = [{BOX}, {BOX}]\nperiodic = [true, true]\n\
             [[materials]]\n{material}\
             [[blocks]]\nname = \"box\"\nmaterial = \"m\"\nmin = [0.0, 0.0]\nmax = [{BOX}, {BOX}]\n"
        );
    }
    format!(
        "name = \"bench\"\ndescription = \"bench\"\ngravity = [0.0, 0.0, 0.0]\n[numerics]\nspacing = {spacing}\nend_time = 1.0\noutput_interval = 0.1\n\
         [domain]\nmin = [0.0, 0.0, 0.0]\nmax = [{BOX}, {BOX}, {BOX}]\nperiodic = [true, true, true]\n\
         [[materials]]\n{material}\
         [[blocks]]\nname = \"box\"\nmaterial = \"m\"\nmin = [0.0, 0.0, 0.0]\nmax = [{BOX}, {BOX}, {BOX}]\n"
    )
}

/// Speed (m/s) given to the water of the water scenes at the start: the front speed
/// `2 sqrt(g H)` of Ritter's dam-break solution for the 0.6 m column, which a dam break's
/// fastest particles approach but hardly pass. Water at rest would keep its Verlet lists for
/// ever and time a step without their rebuilds; moving at this speed past the fixed walls
/// (the dam break), or in a shear flow whose speeds span the same range (the periodic box,
/// which has no walls, and whose lists a common motion would not age), the lists are rebuilt
/// at least as often as in the fastest part of a dam break, whatever the size.
pub fn flow_speed() -> f64 {
    2.0 * (9.81_f64 * 0.6).sqrt()
}

/// Spacings per wavelength of the periodic box's shear flow, about: the wavelength is the box
/// over a whole number of waves.
const SHEAR_WAVELENGTH: f64 = 27.0;

/// Sets the water of a water scene in motion (see [`flow_speed`]): along x at the flow speed
/// in the tank, `u_x = (U / 2) sin(2 pi y / λ)` in the periodic box, with the wavelength λ
/// about 27 spacings at every size (the whole box at 20k particles, a quarter of it at 1M), so
/// that the lattice is sheared by the same strain per step at every size: with one wave
/// across the box at every size, the 20k box was strained 3.7 times more per step than the
/// 1M one, and its neighbour count rose from 56 to 58 over the timed steps.
fn set_in_motion(kind: SceneType, mut s: Solver) -> Solver {
    let u = flow_speed();
    let waves = (BOX / s.scene.dx / SHEAR_WAVELENGTH).round().max(1.0);
    let wavenumber = 2.0 * std::f64::consts::PI * waves / BOX;
    let p = &mut s.scene.particles;
    for ((v, x), k) in p.vel.iter_mut().zip(&p.pos).zip(&p.kind) {
        match (kind, *k) {
            (_, Kind::Wall) | (SceneType::Soil | SceneType::SoilWithBody, _) => {}
            (SceneType::Water | SceneType::PlaneWater, _) => v.x += u,
            (
                SceneType::WaterBox
                | SceneType::SoilBox
                | SceneType::PlaneWaterBox
                | SceneType::PlaneSoilBox,
                _,
            ) => v.x += 0.5 * u * (wavenumber * x.y).sin(),
        }
    }
    s
}

/// Builds the scene of `kind` with about `target` particles (its water in motion, see
/// [`flow_speed`]).
pub fn build(kind: SceneType, target: usize) -> Result<Solver, String> {
    // Particles per axis of a box, and the spacing's scaling with the count, by dimension.
    let root = |x: f64| if kind.is_plane() { x.sqrt() } else { x.cbrt() };
    if kind.is_periodic_box() {
        let n = root(target as f64).round().max(6.0);
        let (sc, _) = scenario::load_str(&box_text(kind, BOX / n), "bench", &[])
            .map_err(|e| e.to_string())?;
        return Solver::from_scene(Scene::build(&sc)?, &sc.numerics)
            .map(|s| set_in_motion(kind, s));
    }
    let mut spacing = 0.02;
    let mut scene = None;
    for _ in 0..3 {
        let (sc, _) = scenario::load_str(&scene_text(kind, spacing), "bench", &[])
            .map_err(|e| e.to_string())?;
        let s = Scene::build(&sc)?;
        let n = s.particles.len();
        scene = Some((s, sc.numerics));
        if (n as f64 / target as f64 - 1.0).abs() < 0.1 {
            break;
        }
        spacing *= root(n as f64 / target as f64);
    }
    let (scene, numerics) = scene.ok_or("no scene")?;
    Solver::from_scene(scene, &numerics).map(|s| set_in_motion(kind, s))
}

/// One measured line of the table.
#[derive(Clone, Debug)]
pub struct Row {
    pub scene: &'static str,
    pub threads: usize,
    pub particles: usize,
    /// Medium and body particles (the others are fixed walls).
    pub moving: usize,
    pub neighbours: f64,
    pub steps: u64,
    /// Steps run before the timed ones.
    pub warmup: u64,
    pub particle_steps_per_s: f64,
    pub interactions_per_s: f64,
    pub bytes_per_particle: f64,
    /// Sorts (and Verlet-list builds) per measured step.
    pub builds_per_step: f64,
    /// Runs this row was chosen from ([`best_of`]; 1 for a single measurement), and the
    /// median of their particle-steps/s.
    pub runs: usize,
    pub median_particle_steps_per_s: f64,
}

/// The fastest of several runs of one measurement, with their count and median speed.
pub fn best_of(runs: &[Row]) -> Row {
    let mut speeds: Vec<f64> = runs.iter().map(|r| r.particle_steps_per_s).collect();
    speeds.sort_by(f64::total_cmp);
    let m = speeds.len() / 2;
    let median = if speeds.len() % 2 == 1 {
        speeds[m]
    } else {
        0.5 * (speeds[m - 1] + speeds[m])
    };
    let best = runs
        .iter()
        .max_by(|a, b| a.particle_steps_per_s.total_cmp(&b.particle_steps_per_s))
        .expect("at least one run");
    Row {
        runs: runs.len(),
        median_particle_steps_per_s: median,
        ..best.clone()
    }
}

/// Peak resident set of this process (bytes), from /proc (Linux; NaN elsewhere).
fn peak_rss() -> f64 {
    let text = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    text.lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse::<f64>().ok())
        .map(|kb| kb * 1024.0)
        .unwrap_or(f64::NAN)
}

/// Steps a measurement runs before the timed ones, by default.
pub const WARMUP: u64 = 2;

/// Measures `steps` steps (after `warmup` steps) of a scene on `threads` threads. Run it in a
/// fresh process (the `bench` command does) so that the peak resident set is this scene's.
pub fn measure(
    kind: SceneType,
    target: usize,
    steps: u64,
    threads: usize,
    warmup: u64,
) -> Result<Row, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| e.to_string())?;
    pool.install(|| {
        let mut s = build(kind, target)?;
        let n = s.scene.particles.len();
        let moving = s
            .scene
            .particles
            .kind
            .iter()
            .filter(|&&k| k != Kind::Wall)
            .count();
        for _ in 0..warmup {
            s.step(1.0).map_err(|e| e.to_string())?;
        }
        let (pairs0, builds0) = (s.clock.interactions, s.clock.rebuilds);
        let t0 = Instant::now();
        for _ in 0..steps {
            s.step(1.0).map_err(|e| e.to_string())?;
        }
        let wall = t0.elapsed().as_secs_f64();
        let pairs = (s.clock.interactions - pairs0) as f64;
        Ok(Row {
            scene: kind.name(),
            threads,
            particles: n,
            moving,
            neighbours: pairs / steps as f64 / moving as f64,
            steps,
            warmup,
            particle_steps_per_s: n as f64 * steps as f64 / wall,
            interactions_per_s: pairs / wall,
            bytes_per_particle: peak_rss() / n as f64,
            builds_per_step: (s.clock.rebuilds - builds0) as f64 / steps as f64,
            runs: 1,
            median_particle_steps_per_s: n as f64 * steps as f64 / wall,
        })
    })
}

/// The table as Markdown.
pub fn table(rows: &[Row]) -> String {
    let mut s = String::from(
        "| scene | threads | particles (moving) | neighbours | steps (after) | M particle-steps/s (median) | M pair interactions/s | bytes/particle | builds/step |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for r in rows {
        s += &format!(
            "| {} | {} | {} ({}) | {:.1} | {} ({}) | {:.3} ({:.3}) | {:.1} | {:.0} | {:.2} |\n",
            r.scene,
            r.threads,
            r.particles,
            r.moving,
            r.neighbours,
            r.steps,
            r.warmup,
            r.particle_steps_per_s / 1e6,
            r.median_particle_steps_per_s / 1e6,
            r.interactions_per_s / 1e6,
            r.bytes_per_particle,
            r.builds_per_step
        );
    }
    s
}

/// The bench's rows of one scene type on `threads` threads, by size.
fn rows_of(rows: &[Row], kind: SceneType, threads: usize) -> Vec<&Row> {
    rows.iter()
        .filter(|r| r.scene == kind.name() && r.threads == threads)
        .collect()
}

/// Speed-up from 1 thread to `threads` of a scene type, at the size measured on both.
fn speed_up(rows: &[Row], kind: SceneType, threads: usize) -> Option<(f64, usize)> {
    let one = near_200k(rows, kind, 1)?;
    let many = rows_of(rows, kind, threads)
        .into_iter()
        .find(|r| r.particles == one.particles)?;
    Some((
        many.particle_steps_per_s / one.particle_steps_per_s,
        one.particles,
    ))
}

/// How far apart the cost per particle-step of a scene type is over its sizes: the slowest
/// row's cost over the fastest's, minus one.
fn spread(rows: &[Row], kind: SceneType, threads: usize) -> Option<f64> {
    let speeds: Vec<f64> = rows_of(rows, kind, threads)
        .iter()
        .map(|r| r.particle_steps_per_s)
        .collect();
    if speeds.len() < 2 {
        return None;
    }
    let (lo, hi) = speeds
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    Some(hi / lo - 1.0)
}

/// The speed targets at about 200k particles on the bench's threads (issue 22): scene type,
/// M particle-steps/s and, where set, M pair interactions/s.
const SPEED_TARGETS: [(SceneType, f64, Option<f64>); 4] = [
    (SceneType::Water, 3.0, Some(80.0)),
    (SceneType::Soil, 2.8, Some(90.0)),
    (SceneType::SoilWithBody, 2.8, Some(90.0)),
    (SceneType::SoilBox, 2.8, Some(90.0)),
];

/// The sizes a scene type is measured at: a 3D periodic box smaller than one shear wave of
/// [`SHEAR_WAVELENGTH`] spacings (19 683 particles) is left out, since it would be sheared
/// harder and gather more neighbours than the larger boxes (docs/performance.md).
pub fn sizes_of(kind: SceneType, sizes: &[usize]) -> Vec<usize> {
    let smallest = SHEAR_WAVELENGTH.powi(3) as usize;
    sizes
        .iter()
        .copied()
        .filter(|&n| kind.is_plane() || !kind.is_periodic_box() || n >= smallest)
        .collect()
}

/// How much slower per particle-step a small scene may be than the same scene type at about
/// 200k particles.
const SMALL_SLOWER: f64 = 0.05;

/// The least speed-up from 1 thread to the bench's threads at about 200k particles.
const SPEED_UP: f64 = 1.85;

/// The most bytes per particle of soil with a body at 100k particles and more.
const BODY_BYTES: f64 = 900.0;

/// The particle counts of a small scene (the README's `resting-body` has 3 060).
const SMALL: (usize, usize) = (2_000, 20_500);

/// The row of a scene type nearest 200k particles (the size of the speed targets).
fn near_200k(rows: &[Row], kind: SceneType, threads: usize) -> Option<&Row> {
    rows_of(rows, kind, threads)
        .into_iter()
        .min_by_key(|r| r.particles.abs_diff(200_000))
}

/// The table's figures against the performance targets of the project: a Markdown
/// table of target, measured value and whether it holds. The flatness target is checked on the
/// periodic boxes, whose make-up does not change with size; the tanks' spreads are shown too
/// (their share of cheap wall particles falls from about two thirds at 20k to a quarter at 1M).
pub fn checks(rows: &[Row], threads: usize) -> String {
    let mut s = String::from("| target | measured | holds |\n| --- | --- | --- |\n");
    let mut line = |target: String, measured: String, holds: Option<bool>| {
        let mark = match holds {
            Some(true) => "yes",
            Some(false) => "**no**",
            None => "(shown)",
        };
        s += &format!("| {target} | {measured} | {mark} |\n");
    };
    // Speeds at about 200k particles: particle-steps and pair interactions per second.
    for (kind, steps, pairs) in SPEED_TARGETS {
        if let Some(r) = near_200k(rows, kind, threads) {
            line(
                format!(
                    "{}, {} particles: ≥ {steps} M particle-steps/s",
                    kind.name(),
                    r.particles
                ),
                format!("{:.3} M", r.particle_steps_per_s / 1e6),
                Some(r.particle_steps_per_s >= steps * 1e6),
            );
            if let Some(pairs) = pairs {
                line(
                    format!(
                        "{}, {} particles: ≥ {pairs} M pair interactions/s",
                        kind.name(),
                        r.particles
                    ),
                    format!("{:.1} M", r.interactions_per_s / 1e6),
                    Some(r.interactions_per_s >= pairs * 1e6),
                );
            }
        }
    }
    // Small scenes (2k-20k particles) within 5 % per particle-step of the same scene type at
    // about 200k, on the bench's threads and on 1.
    for kind in SceneType::ALL {
        for t in [threads, 1] {
            let Some(big) = near_200k(rows, kind, t).filter(|r| r.particles > SMALL.1) else {
                continue;
            };
            for r in rows_of(rows, kind, t)
                .into_iter()
                .filter(|r| (SMALL.0..=SMALL.1).contains(&r.particles))
            {
                line(
                    format!(
                        "{}, {} particles, {t} thread(s): per particle-step within {:.0} % of {}",
                        kind.name(),
                        r.particles,
                        100.0 * SMALL_SLOWER,
                        big.particles
                    ),
                    format!(
                        "{:.3} M against {:.3} M",
                        r.particle_steps_per_s / 1e6,
                        big.particle_steps_per_s / 1e6
                    ),
                    Some(r.particle_steps_per_s >= (1.0 - SMALL_SLOWER) * big.particle_steps_per_s),
                );
            }
        }
    }
    for kind in SceneType::ALL {
        if let Some((x, n)) = speed_up(rows, kind, threads) {
            line(
                format!(
                    "{}, {n} particles: speed-up 1 → {threads} threads ≥ {SPEED_UP}",
                    kind.name()
                ),
                format!("{x:.2}"),
                Some(x >= SPEED_UP),
            );
        }
    }
    for kind in SceneType::ALL {
        if let Some(x) = spread(rows, kind, threads) {
            let periodic = kind.is_periodic_box();
            line(
                format!(
                    "{}: cost per particle-step within 20 % over the sizes",
                    kind.name()
                ),
                format!("{:.1} % apart", 100.0 * x),
                periodic.then_some(x <= 0.2),
            );
        }
    }
    for r in rows_of(rows, SceneType::SoilWithBody, threads) {
        // Below 100k particles the program's own memory (about 20 MB) outweighs the scene's.
        if r.particles >= 100_000 {
            line(
                format!(
                    "soil block + body, {} particles: ≤ {BODY_BYTES} bytes/particle",
                    r.particles
                ),
                format!("{:.0}", r.bytes_per_particle),
                Some(r.bytes_per_particle <= BODY_BYTES),
            );
        }
    }
    s
}

/// The CSV header and one row.
pub const CSV_HEADER: &str = "scene,threads,particles,moving,neighbours,steps,particle_steps_per_s,interactions_per_s,bytes_per_particle,builds_per_step,runs,median_particle_steps_per_s,warmup_steps";

pub fn csv_row(r: &Row) -> String {
    format!(
        "{},{},{},{},{},{},{},{},{},{},{},{},{}",
        r.scene,
        r.threads,
        r.particles,
        r.moving,
        r.neighbours,
        r.steps,
        r.particle_steps_per_s,
        r.interactions_per_s,
        r.bytes_per_particle,
        r.builds_per_step,
        r.runs,
        r.median_particle_steps_per_s,
        r.warmup
    )
}

/// Reads back a row written by [`csv_row`].
pub fn parse_row(line: &str) -> Option<Row> {
    let c: Vec<&str> = line.trim().split(',').collect();
    if c.len() != 13 {
        return None;
    }
    let scene = SceneType::ALL
        .into_iter()
        .find(|k| k.name() == c[0])?
        .name();
    Some(Row {
        scene,
        threads: c[1].parse().ok()?,
        particles: c[2].parse().ok()?,
        moving: c[3].parse().ok()?,
        neighbours: c[4].parse().ok()?,
        steps: c[5].parse().ok()?,
        particle_steps_per_s: c[6].parse().ok()?,
        interactions_per_s: c[7].parse().ok()?,
        bytes_per_particle: c[8].parse().ok()?,
        builds_per_step: c[9].parse().ok()?,
        runs: c[10].parse().ok()?,
        median_particle_steps_per_s: c[11].parse().ok()?,
        warmup: c[12].parse().ok()?,
    })
}
