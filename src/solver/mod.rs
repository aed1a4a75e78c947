//! The time loop's engine. One step runs these stages, in order (symplectic Euler: kick, drift,
//! then the density with the *new* velocity; an early version updated the density with the
//! old velocity, which integrates the density-velocity acoustic oscillation by forward Euler
//! and made a hydrostatic column blow up):
//! 1. time step from the CFL condition (velocities, sound speed, last step's accelerations);
//! 2. sort particles by cell (counting sort) and rebuild the cell list;
//! 3. walls (only if the scene has walls): Adami et al. (2012) pressure (water) or stress
//!    (soil) and ghost velocity of every wall particle, gathered from the medium;
//! 4. force pass: momentum of every medium and body particle; kick `v += a dt`, drift `x += v dt`
//!    (the body particles' `x̂, v̂` of the seed's PMS);
//! 5. rigid bodies whose variant corrects before the continuity pass (`rigid-continuity`);
//! 6. continuity pass with the new velocities: `Dρ/Dt` (and for soil the velocity gradient and
//!    the Drucker-Prager stress rate); `ρ += Dρ/Dt dt`, `σ += dσ/dt dt` returned to the yield
//!    surface; pressure;
//! 7. the other rigid bodies: the rigid motion of their PMS variant (`rigid`), seed eqs. 9-12;
//! 8. blow-up checks (NaN, runaway speed, a particle out of the domain).
//!
//! The medium's physics (water or soil) is chosen once per step, not per pair. Stages gather
//! from neighbours and write only their own particle, so the result is bit-for-bit the same on
//! any number of threads. Only this module and `parallel` use threads.

pub mod parallel;
pub mod timestep;

use crate::math::{Mat3, Real, Vec3};
use crate::neighbors::CellList;
use crate::particles::Kind;
use crate::physics::fluid_rates::{water_acceleration, water_continuity, WaterView};
use crate::physics::soil::artificial_stress_monaghan2000::artificial_stress;
use crate::physics::soil::rates::{soil_acceleration, soil_continuity, SoilView};
use crate::physics::walls_adami2012::WallSums;
use crate::physics::Fields;
use crate::scenario::build::{SoilModel, WaterModel};
use crate::scenario::schema::Slip;
use crate::scenario::Scene;
use parallel::{par_map, par_max, par_zip3};
pub use timestep::BlowUp;

/// The medium of a scene, and so the physics of its passes.
#[derive(Clone, Copy, Debug)]
pub enum Medium {
    Water(WaterModel),
    Soil(SoilModel),
}

/// What of a solver changes from step to step, besides the particles and the bodies (the
/// scratch arrays are recomputed by every step before they are read).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct SolverState {
    pub time: Real,
    pub steps: u64,
    pub interactions: u64,
    pub last_dt: Real,
    pub amax: Real,
}

/// A scene in motion.
pub struct Solver {
    pub scene: Scene,
    pub medium: Medium,
    cells: CellList,
    /// Simulated time (s).
    pub time: Real,
    /// Steps taken.
    pub steps: u64,
    /// Pairs inside the kernel support visited by the force pass, summed over all steps.
    pub interactions: u64,
    /// CFL number (-).
    pub cfl: Real,
    /// Runaway-speed limit (m/s).
    pub max_speed: Real,
    /// The last time step (s).
    pub last_dt: Real,
    /// Dynamic relaxation: until this time (s) velocities are damped, `v ← v exp(-20 dt / T)`,
    /// to remove a start-up transient before anything is measured. 0: off.
    pub relaxation_time: Real,
    /// Largest medium acceleration of the last force pass (m/s²).
    amax: Real,
    /// Accelerations of the last force pass (m/s²), in the current particle order.
    pub acc: Vec<Vec3>,
    force: Vec<(Vec3, u32)>,
    visc_vel: Vec<Vec3>,
    sound: Vec<Real>,
    art: Vec<Mat3>,
    wall_sums: Vec<WallSums>,
    has_walls: bool,
    /// Slot of each particle id after the last sort.
    slot: Vec<usize>,
    /// Equation of state of each body's particles (water scenes): Tait with the body density.
    body_eos: Vec<crate::physics::eos::Tait>,
}

impl Solver {
    pub fn new(scene: Scene, cfl: Real, max_speed: Option<Real>) -> Result<Self, String> {
        let cells = CellList::new(scene.domain.clone(), scene.kernel.support())?;
        let medium = match (scene.water, scene.soil) {
            (Some(w), None) => Medium::Water(w),
            (None, Some(s)) => Medium::Soil(s),
            _ => return Err("the scene needs exactly one medium material (water or soil)".into()),
        };
        let n = scene.particles.len();
        let has_walls = scene.particles.kind.contains(&Kind::Wall);
        if let Some(k) = (0..n).find(|&k| !scene.domain.contains(&scene.particles.pos[k])) {
            return Err(format!(
                "particle {} at {:?} starts outside the domain",
                k,
                scene.particles.pos[k].as_slice()
            ));
        }
        let signal = match medium {
            Medium::Water(w) => w.eos.c0,
            Medium::Soil(s) => s.wave_speed,
        };
        let mut s = Self {
            cells,
            medium,
            time: 0.0,
            steps: 0,
            interactions: 0,
            cfl,
            max_speed: max_speed.unwrap_or(signal),
            last_dt: 0.0,
            relaxation_time: 0.0,
            amax: scene.gravity.norm(),
            acc: vec![Vec3::zeros(); n],
            force: vec![(Vec3::zeros(), 0); n],
            visc_vel: vec![Vec3::zeros(); n],
            sound: vec![0.0; n],
            art: Vec::new(),
            wall_sums: vec![WallSums::default(); n],
            has_walls,
            slot: Vec::new(),
            body_eos: Vec::new(),
            scene,
        };
        if let Medium::Water(w) = medium {
            s.body_eos = s
                .scene
                .bodies
                .bodies
                .iter()
                .map(|b| crate::physics::eos::Tait {
                    rho0: b.density,
                    ..w.eos
                })
                .collect();
        }
        if matches!(medium, Medium::Soil(_)) {
            s.scene.particles.dstress = vec![Mat3::zeros(); n];
            s.sound.fill(signal);
        }
        s.sort();
        for (b, &(v, w)) in s.scene.bodies.bodies.iter_mut().zip(&s.scene.body_motion) {
            b.set_motion(&mut s.scene.particles, &s.slot, v, w);
        }
        s.walls();
        Ok(s)
    }

    pub fn state(&self) -> SolverState {
        SolverState {
            time: self.time,
            steps: self.steps,
            interactions: self.interactions,
            last_dt: self.last_dt,
            amax: self.amax,
        }
    }

    /// Puts back a state taken by [`Solver::state`] with its particles and bodies, so that the
    /// next step is bit for bit the step an uninterrupted run would take. The particles keep the
    /// order they were saved in (the next step sorts them as it always does).
    pub fn restore(
        &mut self,
        state: &SolverState,
        particles: crate::particles::Particles,
        bodies: &[crate::rigid::BodyState],
    ) -> Result<(), String> {
        let p = &self.scene.particles;
        if particles.len() != p.len() || particles.stress.len() != p.stress.len() {
            return Err(format!(
                "the checkpoint holds {} particles, the scene {}",
                particles.len(),
                p.len()
            ));
        }
        if bodies.len() != self.scene.bodies.bodies.len() {
            return Err(format!(
                "the checkpoint holds {} bodies, the scene {}",
                bodies.len(),
                self.scene.bodies.bodies.len()
            ));
        }
        self.scene.particles = particles;
        for (b, s) in self.scene.bodies.bodies.iter_mut().zip(bodies) {
            b.restore(s);
        }
        self.time = state.time;
        self.steps = state.steps;
        self.interactions = state.interactions;
        self.last_dt = state.last_dt;
        self.amax = state.amax;
        if !self.scene.bodies.is_empty() {
            self.slot = self.scene.particles.slots_by_id();
        }
        Ok(())
    }

    pub fn cells(&self) -> &CellList {
        &self.cells
    }

    /// Sorts the particles by cell and rebuilds the cell list.
    pub fn sort(&mut self) {
        let order = self.cells.sort(&self.scene.particles.pos);
        self.scene.particles.reorder(&order);
        if !self.scene.bodies.is_empty() {
            self.slot = self.scene.particles.slots_by_id();
        }
    }

    /// Slot of each particle id after the last sort (filled only when the scene has bodies).
    pub fn slots(&self) -> &[usize] {
        &self.slot
    }

    fn fields(&self) -> Fields<'_> {
        let p = &self.scene.particles;
        Fields {
            kernel: self.scene.kernel,
            gravity: self.scene.gravity,
            no_slip: self.scene.slip == Slip::NoSlip,
            kind: &p.kind,
            pos: &p.pos,
            vel: &p.vel,
            visc_vel: &self.visc_vel,
            rho: &p.rho,
            mass: &p.mass,
        }
    }

    fn water_view(&self, w: WaterModel) -> WaterView<'_> {
        let p = &self.scene.particles;
        WaterView {
            f: self.fields(),
            water: w,
            sound: &self.sound,
            pressure: &p.pressure,
        }
    }

    fn soil_view(&self, s: SoilModel) -> SoilView<'_> {
        let p = &self.scene.particles;
        SoilView {
            f: self.fields(),
            soil: s,
            w_dx: self.scene.kernel.w(self.scene.dx),
            stress: &p.stress,
            art: &self.art,
        }
    }

    /// Stage 3: wall pressure (or stress), density and ghost velocity from the medium.
    fn walls(&mut self) {
        let p = &mut self.scene.particles;
        self.visc_vel.clone_from(&p.vel);
        if !self.has_walls {
            return;
        }
        let (kernel, cells, gravity) = (self.scene.kernel, &self.cells, self.scene.gravity);
        let soil = matches!(self.medium, Medium::Soil(_));
        let (kind, pos, vel, rho, pr, stress) =
            (&p.kind, &p.pos, &p.vel, &p.rho, &p.pressure, &p.stress);
        par_map(&mut self.wall_sums, |i| {
            let mut s = WallSums::default();
            if kind[i] == Kind::Wall {
                cells.for_each_neighbor(i, pos, |j, xij, r| {
                    if kind[j] != Kind::Wall {
                        let w = kernel.w(r);
                        s.add(w, pr[j], rho[j], &xij, &vel[j]);
                        if soil {
                            s.add_stress(w, &stress[j]);
                        }
                    }
                });
            }
            s
        });
        for (i, s) in self.wall_sums.iter().enumerate() {
            if p.kind[i] != Kind::Wall {
                continue;
            }
            self.visc_vel[i] = s.no_slip_velocity();
            match self.medium {
                Medium::Water(w) => {
                    p.pressure[i] = s.pressure(&gravity);
                    p.rho[i] = w.eos.density(p.pressure[i]);
                }
                Medium::Soil(_) => {
                    p.stress[i] = s.stress(&gravity);
                    p.pressure[i] = -p.stress[i].trace() / 3.0;
                }
            }
        }
    }

    /// Stage 6's pass: `Dρ/Dt` (and for soil `dσ/dt`) of every medium particle.
    fn continuity(&mut self) {
        let mut drho = std::mem::take(&mut self.scene.particles.drho);
        match self.medium {
            Medium::Water(w) => {
                let (view, cells) = (self.water_view(w), &self.cells);
                par_map(&mut drho, |i| {
                    if view.f.kind[i] != Kind::Wall {
                        water_continuity(&view, cells, i)
                    } else {
                        0.0
                    }
                });
            }
            Medium::Soil(s) => {
                let mut dstress = std::mem::take(&mut self.scene.particles.dstress);
                {
                    let (view, cells) = (self.soil_view(s), &self.cells);
                    let mut both = vec![(0.0, Mat3::zeros()); drho.len()];
                    par_map(&mut both, |i| {
                        if view.f.kind[i] != Kind::Wall {
                            let (d, l) = soil_continuity(&view, cells, i);
                            (d, s.dp.stress_rate(&view.stress[i], &l))
                        } else {
                            (0.0, Mat3::zeros())
                        }
                    });
                    for (k, (d, ds)) in both.into_iter().enumerate() {
                        drho[k] = d;
                        dstress[k] = ds;
                    }
                }
                self.scene.particles.dstress = dstress;
            }
        }
        self.scene.particles.drho = drho;
    }

    /// Stage 6's density (and stress) update over `dt`.
    fn density_update(&mut self, dt: Real) {
        let p = &mut self.scene.particles;
        let (kind, drho) = (&p.kind, &p.drho);
        match self.medium {
            Medium::Water(w) => {
                let (body, body_eos) = (&p.body, &self.body_eos);
                p.rho
                    .iter_mut()
                    .zip(p.pressure.iter_mut())
                    .enumerate()
                    .for_each(|(i, (rho, pr))| match kind[i] {
                        Kind::Medium => {
                            *rho += drho[i] * dt;
                            *pr = w.eos.pressure(*rho);
                        }
                        Kind::Body => {
                            *rho += drho[i] * dt;
                            *pr = body_eos[body[i] as usize].pressure(*rho);
                        }
                        Kind::Wall => {}
                    });
            }
            Medium::Soil(s) => {
                let dstress = &p.dstress;
                par_zip3(
                    &mut p.rho,
                    &mut p.pressure,
                    &mut p.stress,
                    |i, rho, pr, sigma| {
                        if kind[i] != Kind::Wall {
                            *rho += drho[i] * dt;
                            *sigma = s.dp.return_map(&(*sigma + dstress[i] * dt));
                            *pr = -sigma.trace() / 3.0;
                        }
                    },
                );
            }
        }
    }

    /// Drift `x += v dt` (with `dt` given) of every medium particle, wrapped into the domain.
    fn drift(&mut self, dt: Real) {
        let p = &mut self.scene.particles;
        let (kind, domain) = (&p.kind, &self.scene.domain);
        p.pos
            .iter_mut()
            .zip(p.vel.iter())
            .enumerate()
            .for_each(|(i, (x, v))| {
                if kind[i] != Kind::Wall {
                    *x += *v * dt;
                    domain.wrap(x);
                }
            });
    }

    /// Advances one step of at most `dt_max` seconds; returns the step taken.
    pub fn step(&mut self, dt_max: Real) -> Result<Real, BlowUp> {
        let h = self.scene.kernel.h;
        if !self.scene.bodies.is_empty() {
            self.scene
                .bodies
                .begin_step(&self.scene.particles, &self.slot);
        }
        // Stage 1.
        let dt = {
            let p = &self.scene.particles;
            let (kind, vel, rho) = (&p.kind, &p.vel, &p.rho);
            let signal = match self.medium {
                Medium::Water(w) => par_max(kind.len(), |i| {
                    if kind[i] != Kind::Wall {
                        w.eos.sound_speed(rho[i]) + vel[i].norm()
                    } else {
                        0.0
                    }
                }),
                Medium::Soil(s) => {
                    s.wave_speed
                        + par_max(kind.len(), |i| {
                            if kind[i] != Kind::Wall {
                                vel[i].norm()
                            } else {
                                0.0
                            }
                        })
                }
            };
            timestep::cfl_dt(h, self.cfl, signal, self.amax).min(dt_max)
        };
        // Stages 2 and 3.
        self.sort();
        self.walls();
        // Stage 4.
        self.force_pass();
        {
            let p = &mut self.scene.particles;
            let (kind, acc) = (&p.kind, &self.acc);
            let damping = if self.time < self.relaxation_time {
                (-20.0 * dt / self.relaxation_time).exp()
            } else {
                1.0
            };
            p.vel.iter_mut().enumerate().for_each(|(i, v)| {
                if kind[i] != Kind::Wall {
                    *v = (*v + acc[i] * dt) * damping;
                }
            });
        }
        self.drift(dt);
        // Stages 5 to 7.
        self.correct_bodies(dt, true);
        self.continuity();
        self.density_update(dt);
        self.correct_bodies(dt, false);
        self.time += dt;
        self.steps += 1;
        self.last_dt = dt;
        // Stage 8.
        timestep::check(
            &self.scene.particles,
            &self.scene.domain,
            self.max_speed,
            self.steps,
            self.time,
        )
        .map(|_| dt)
    }

    /// Stages 5 and 7: the rigid correction of the bodies whose variant corrects before
    /// (`before_continuity`) or after the continuity pass.
    fn correct_bodies(&mut self, dt: Real, before_continuity: bool) {
        if self.scene.bodies.is_empty() {
            return;
        }
        let gravity = self.scene.gravity;
        self.scene.bodies.correct(
            &mut self.scene.particles,
            &self.slot,
            &self.acc,
            &gravity,
            dt,
            before_continuity,
        );
    }

    /// Stage 4's pass: accelerations of every medium and body particle.
    fn force_pass(&mut self) {
        let mut force = std::mem::take(&mut self.force);
        match self.medium {
            Medium::Water(w) => {
                let (rho, kind, body, body_eos) = (
                    &self.scene.particles.rho,
                    &self.scene.particles.kind,
                    &self.scene.particles.body,
                    &self.body_eos,
                );
                par_map(&mut self.sound, |i| match kind[i] {
                    Kind::Body => body_eos[body[i] as usize].sound_speed(rho[i]),
                    _ => w.eos.sound_speed(rho[i]),
                });
                let (view, cells) = (self.water_view(w), &self.cells);
                par_map(&mut force, |i| {
                    if view.f.kind[i] != Kind::Wall {
                        water_acceleration(&view, cells, i)
                    } else {
                        (Vec3::zeros(), 0)
                    }
                });
            }
            Medium::Soil(s) => {
                if s.art_epsilon > 0.0 {
                    let p = &self.scene.particles;
                    self.art.resize(p.len(), Mat3::zeros());
                    let (stress, rho, kind) = (&p.stress, &p.rho, &p.kind);
                    par_map(&mut self.art, |i| {
                        if kind[i] != Kind::Wall {
                            artificial_stress(&stress[i], rho[i], s.art_epsilon)
                        } else {
                            Mat3::zeros()
                        }
                    });
                }
                let (view, cells) = (self.soil_view(s), &self.cells);
                par_map(&mut force, |i| {
                    if view.f.kind[i] != Kind::Wall {
                        soil_acceleration(&view, cells, i)
                    } else {
                        (Vec3::zeros(), 0)
                    }
                });
            }
        }
        let mut pairs = 0u64;
        for (k, &(a, n)) in force.iter().enumerate() {
            self.acc[k] = a;
            pairs += n as u64;
        }
        self.interactions += pairs;
        let acc = &self.acc;
        self.amax = par_max(acc.len(), |i| acc[i].norm());
        self.force = force;
    }
}
