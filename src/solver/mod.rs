//! The time loop's engine: a scene in motion, as its state (the scene's particles and bodies
//! and the [`Clock`]), its neighbourhood (`neighbors::Neighbourhood`), and a pipeline of stages
//! chosen once from the scene (`pipeline`). One step is symplectic Euler: kick, drift, then the
//! density with the *new* velocity (the density advanced with the old velocity would integrate
//! the density-velocity acoustic oscillation by forward Euler, which makes a hydrostatic column
//! blow up). The stages, in order, are [`pipeline::Stage::ALL`] (`docs/method.md`, "The step").
//!
//! Stages gather from neighbours and write only their own particle, so the result is bit for
//! bit the same on any number of threads. The parallel loops go through `crate::parallel`.

mod body_pair_correction;
mod coupling;
mod integrate;
#[cfg(target_arch = "x86_64")]
pub mod pair_once;
pub mod pipeline;
mod soil;
pub mod timestep;
mod walls;
mod water;

use crate::math::{Mat3, Real, Vec3};
use crate::neighbors::{Neighbors, Neighbourhood, VerletLists};
use crate::parallel::{par_max, par_min};
use crate::particles::Kind;
use crate::physics::models::{SoilModel, WaterModel};
use crate::physics::pair_passes::PairPasses;
use crate::rigid::variants::Coupling;
use crate::rigid::Bodies;
use crate::scenario::schema::{InterfaceCorrection, LostParticles, Numerics, Scenario};
use crate::scenario::Scene;
use coupling::BodyCoupling;
use pipeline::{MediumPasses, Needs, Pipeline, Stage};
pub use timestep::BlowUp;

/// A run stops (exit 3) when its CFL step falls below this fraction of its first step: a step
/// that small means a particle's sound speed or acceleration ran away, and the run would take
/// a thousand times longer than planned without saying why.
pub const DT_FLOOR: Real = 1e-3;

/// The medium of a scene, and so the physics of its passes.
#[derive(Clone, Copy, Debug)]
pub enum Medium {
    Water(WaterModel),
    Soil(SoilModel),
}

impl Medium {
    /// Whether the momentum equation corrects the gradient of every pair (Bonet & Lok 1999).
    pub fn corrects_every_pair(&self) -> bool {
        match self {
            Medium::Water(w) => w.gradient_correction,
            Medium::Soil(s) => s.gradient_correction,
        }
    }
}

/// A medium particle excluded when it left the domain (`numerics.lost_particles = "exclude"`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Excluded {
    pub id: u32,
    /// End of the step it left in (s).
    pub time: Real,
    /// Where it was found outside the domain (m).
    pub pos: [Real; 3],
    /// Its speed then (m/s).
    pub speed: Real,
}

/// The run's clock and counters: what of a solver changes from step to step besides the
/// particles and the bodies.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Clock {
    /// Simulated time (s).
    pub time: Real,
    /// Steps taken.
    pub steps: u64,
    /// Pairs inside the kernel support visited by the force pass, summed over all steps.
    pub interactions: u64,
    /// The last CFL time step (s), before a step is shortened to land on an output time.
    pub last_dt: Real,
    /// Largest medium acceleration of the last force pass (m/s²).
    pub amax: Real,
    /// Builds of the neighbour lists (sorts) so far.
    pub rebuilds: u64,
    /// The CFL step of the run's first step (s): the reference of [`DT_FLOOR`].
    pub first_dt: Real,
}

/// What a checkpoint keeps of a solver besides its particles and bodies.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct SolverState {
    pub clock: Clock,
    /// Positions the Verlet lists were last built from, in the particles' order: a resumed run
    /// rebuilds the same lists from them.
    pub list_origin: Vec<Vec3>,
}

/// The numerics of a run, from the scenario's `[numerics]`.
#[derive(Clone, Copy, Debug)]
pub struct SolverConfig {
    pub medium: Medium,
    /// CFL number (-).
    pub cfl: Real,
    /// Runaway-speed limit (m/s).
    pub max_speed: Real,
    /// Dynamic relaxation: until this time (s) velocities are damped, `v ← v exp(-20 dt / T)`,
    /// to remove a start-up transient before anything is measured. 0: off.
    pub relaxation_time: Real,
    /// A medium particle leaving the domain: a blow-up, or excluded (`Kind::Lost`).
    pub lost_particles: LostParticles,
    /// Excluded particles beyond which the run stops: [`BULK_SPILL`] of the medium particles
    /// the scene starts with.
    pub lost_limit: usize,
}

/// Under `lost_particles = "exclude"` a run stops (exit 3) once more than this fraction of its
/// medium particles has left the domain: a stray grain is excluded, a bulk spill is a run that
/// no longer measures its scene.
pub const BULK_SPILL: Real = 0.01;

/// The per-particle arrays a step computes before it reads them.
#[derive(Default)]
pub(crate) struct Scratch {
    /// Accelerations of the last force pass (m/s²), in the current particle order.
    acc: Vec<Vec3>,
    /// The accelerations reordered by a sort in mid-step.
    acc_sorted: Vec<Vec3>,
    /// In-support neighbours of each particle in the last force pass.
    pairs: Vec<u32>,
    /// Velocity a neighbour shows the viscosity: its own, or a wall's Adami ghost velocity.
    visc_vel: Vec<Vec3>,
    /// Rate of density change Dρ/Dt of each particle in this step (kg/m³/s).
    drho: Vec<Real>,
    /// Bonet & Lok gradient correction matrix of each particle (scenes that ask for it).
    correction: Vec<Mat3>,
    wall_state: Vec<walls::WallState>,
    /// The particles' least and greatest displacement since the lists' build, measured by the
    /// kick-drift loop for the sort before the continuity pass (`pipeline::Fused`).
    moved: Option<(Vec3, Vec3)>,
    /// The lowest id failing the blow-up checks, found by the density update's loop for the
    /// checks stage (`u32::MAX`: none).
    first_failure: Option<u32>,
}

/// A scene in motion.
pub struct Solver {
    /// The scene: its particles and bodies move, the rest is fixed.
    pub scene: Scene,
    pub config: SolverConfig,
    pub clock: Clock,
    /// The particles excluded by this solver's steps, in the order they left (not kept in
    /// checkpoints: their kind is).
    pub excluded: Vec<Excluded>,
    hood: Neighbourhood,
    pipeline: Pipeline,
    coupling: BodyCoupling,
    scratch: Scratch,
}

impl SolverConfig {
    /// The numerics of `n` for a scene of medium `medium` (the runaway limit defaults to the
    /// medium's signal speed).
    pub fn new(medium: Medium, n: &Numerics, medium_particles: usize) -> Self {
        let signal = match medium {
            Medium::Water(w) => w.eos.c0,
            Medium::Soil(s) => s.wave_speed,
        };
        Self {
            medium,
            cfl: n.cfl,
            max_speed: n.max_speed.unwrap_or(signal),
            relaxation_time: n.relaxation_time,
            lost_particles: n.lost_particles,
            lost_limit: (BULK_SPILL * medium_particles as Real).floor() as usize,
        }
    }
}

/// The medium's model with the gradient correction on every pair when `correction` asks for it
/// and an interface-coupled body is in the scene (`numerics.interface_correction`).
fn correct_for_bodies(medium: Medium, bodies: &Bodies, correction: InterfaceCorrection) -> Medium {
    let interface = bodies
        .bodies
        .iter()
        .any(|b| b.variant.coupling == Coupling::Interface);
    match (
        medium,
        interface && correction == InterfaceCorrection::Medium,
    ) {
        (Medium::Water(w), true) => Medium::Water(WaterModel {
            gradient_correction: true,
            ..w
        }),
        (Medium::Soil(s), true) => Medium::Soil(SoilModel {
            gradient_correction: true,
            ..s
        }),
        (m, false) => m,
    }
}

impl Solver {
    /// The solver of a validated scenario: its scene built, its numerics applied.
    pub fn from_scenario(sc: &Scenario) -> Result<Self, String> {
        Self::from_scene(Scene::build(sc)?, &sc.numerics)
    }

    /// The solver of a built scene (a test or the bench may set the particles in motion first)
    /// with the numerics `n` of its scenario.
    pub fn from_scene(scene: Scene, n: &Numerics) -> Result<Self, String> {
        let medium = match (scene.water, scene.soil) {
            (Some(w), None) => Medium::Water(w),
            (None, Some(s)) => Medium::Soil(s),
            _ => return Err("the scene needs exactly one medium material (water or soil)".into()),
        };
        let medium_particles = scene
            .particles
            .kind
            .iter()
            .filter(|&&k| k == Kind::Medium)
            .count();
        let medium = if medium_particles > 0 {
            correct_for_bodies(medium, &scene.bodies, n.interface_correction)
        } else {
            medium
        };
        let config = SolverConfig::new(medium, n, medium_particles);
        if scene.particles.len() > crate::neighbors::verlet_list::MAX_PARTICLES {
            return Err(format!(
                "key `numerics.spacing`: {} particles, more than the {} a scene can hold",
                scene.particles.len(),
                crate::neighbors::verlet_list::MAX_PARTICLES
            ));
        }
        let p = &scene.particles;
        let has_bodies = !scene.bodies.is_empty();
        let hood = Neighbourhood::new(&scene.domain, scene.kernel.support(), p, has_bodies)?;
        if let Some(k) = (0..p.len()).find(|&k| !scene.domain.contains(&p.pos[k])) {
            return Err(format!(
                "particle {} at {:?} starts outside the domain",
                k,
                p.pos[k].as_slice()
            ));
        }
        let correct_pairs = n.interface_correction == InterfaceCorrection::BodyPairs;
        let coupling = BodyCoupling::new(&scene.bodies, &medium, correct_pairs);
        let bodies = &scene.bodies.bodies;
        let needs = Needs {
            walls: hood.has_walls(),
            bodies: has_bodies,
            interface_bodies: coupling.has_interface_bodies(),
            rigid_before: bodies.iter().any(|b| b.variant.rigid_continuity),
            rigid_after: bodies.iter().any(|b| !b.variant.rigid_continuity),
            exclude_lost: config.lost_particles == LostParticles::Exclude,
        };
        let form = PairPasses::detect(&scene.kernel);
        let pipeline = match medium {
            Medium::Water(w) => Pipeline::for_water(&needs, w, form),
            Medium::Soil(s) => Pipeline::for_soil(&needs, s, form, scene.wall_friction.is_some()),
        };
        let n = p.len();
        let mut s = Self {
            clock: Clock {
                amax: scene.gravity.norm(),
                ..Clock::default()
            },
            config,
            excluded: Vec::new(),
            hood,
            pipeline,
            coupling,
            scratch: Scratch {
                acc: vec![Vec3::zeros(); n],
                pairs: vec![0; n],
                visc_vel: vec![Vec3::zeros(); n],
                drho: vec![0.0; n],
                ..Scratch::default()
            },
            scene,
        };
        s.sort();
        for (b, &(v, w)) in s.scene.bodies.bodies.iter_mut().zip(&s.scene.body_motion) {
            b.set_motion(&mut s.scene.particles, &s.hood.slot, v, w);
        }
        s.run_stage(Stage::ViscosityVelocity, 0.0)
            .and_then(|_| s.run_stage(Stage::Walls, 0.0))
            .and_then(|_| s.run_stage(Stage::InterfaceState, 0.0))
            .map_err(|b| b.to_string())?;
        Ok(s)
    }

    /// Runs soil's passes in their reference form (`physics::soil::rates`) or in the form chosen
    /// at construction, for the tests and benches that compare the two.
    #[cfg(any(test, feature = "internals"))]
    pub fn use_reference_soil_passes(&mut self, reference: bool) {
        if let MediumPasses::Soil(s) = &mut self.pipeline.passes {
            s.use_reference(reference);
        }
    }

    /// Runs the measurements of `pipeline::Fused` on the way of other stages' loops (`true`,
    /// as built) or as loops of their own (`false`), for the test that compares the two.
    #[cfg(any(test, feature = "internals"))]
    pub fn fuse_small_loops(&mut self, fuse: bool) {
        self.pipeline.fused = match fuse {
            true => pipeline::Fused::of(&self.pipeline.stages),
            false => pipeline::Fused {
                drift_measures_lists: false,
                density_checks: false,
            },
        };
    }

    /// Runs one stage on the current state without advancing time, for the criterion bench:
    /// `SortIfStale` sorts whatever the lists say, `Force` runs over the last step, the others
    /// over a zero step.
    #[cfg(any(test, feature = "internals"))]
    pub fn run_stage_alone(&mut self, stage: Stage) {
        match stage {
            Stage::SortIfStale => self.sort(),
            Stage::Force => self.force(self.clock.last_dt),
            Stage::TimeStep => {
                let _ = self.time_step(1.0);
            }
            _ => {
                let _ = self.run_stage(stage, 0.0);
            }
        }
    }

    /// The stages of this solver's step, in order.
    pub fn stages(&self) -> &[Stage] {
        &self.pipeline.stages
    }

    /// What a checkpoint keeps of the solver besides the particles and bodies.
    pub fn state(&self) -> SolverState {
        SolverState {
            clock: self.clock.clone(),
            list_origin: self.hood.lists.origin().to_vec(),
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
        self.clock = state.clock.clone();
        self.hood
            .restore(&self.scene.particles, &state.list_origin)?;
        self.coupling.index(&self.scene.particles);
        Ok(())
    }

    /// The form the pair passes run in, for the run's summary: `"avx2"` or `"scalar"`, chosen
    /// by the CPU and the kernel (`"avx2 pair-once"` for water and `"avx2, pair-once force"`
    /// for soil in a scene without bodies and without the gradient correction); soil's passes
    /// with artificial stress or Coulomb walls are scalar.
    pub fn pair_passes(&self) -> &'static str {
        self.pipeline.form_name(&self.scene)
    }

    /// The Verlet lists the passes scan.
    pub fn lists(&self) -> &VerletLists {
        &self.hood.lists
    }

    /// Calls `f(j, x_ij, r)` for every particle `j` closer than the kernel support to particle
    /// `i` (a slot) at the current positions, as the passes see them.
    pub fn for_each_neighbor(&self, i: usize, f: impl FnMut(usize, Vec3, Real)) {
        let pos = &self.scene.particles.pos;
        self.hood.lists.for_each_neighbor(i, pos, f)
    }

    /// Slot of each particle id after the last sort (filled only when the scene has bodies).
    pub fn slots(&self) -> &[usize] {
        &self.hood.slot
    }

    /// Accelerations of the last force pass (m/s²), by slot.
    pub fn accelerations(&self) -> &[Vec3] {
        &self.scratch.acc
    }

    /// Wraps the particles into the domain along its periodic axes, sorts them by cell and
    /// rebuilds the cell list and the Verlet lists.
    pub fn sort(&mut self) {
        self.resort(false);
    }

    /// [`Solver::sort`]; `carry_acc`: also reorder the force pass's accelerations (a sort in
    /// the middle of a step, between the drift and the continuity).
    fn resort(&mut self, carry_acc: bool) {
        let s = &mut self.scratch;
        let carried = carry_acc.then_some((&mut s.acc, &mut s.acc_sorted));
        self.hood.sort(&mut self.scene.particles, carried);
        if !self.scene.bodies.is_empty() {
            self.coupling.index(&self.scene.particles);
        }
        self.clock.rebuilds += 1;
    }

    /// Sorts unless the lists still hold for the current positions.
    fn sort_if_stale(&mut self, carry_acc: bool) {
        if self.hood.stale(&self.scene.particles.pos) {
            self.resort(carry_acc);
        }
    }

    /// Advances one step of at most `dt_max` seconds; returns the step taken.
    pub fn step(&mut self, dt_max: Real) -> Result<Real, BlowUp> {
        let mut dt = dt_max;
        for k in 0..self.pipeline.stages.len() {
            let stage = self.pipeline.stages[k];
            if stage == Stage::TimeStep {
                dt = self.time_step(dt_max)?;
            } else {
                self.run_stage(stage, dt)?;
            }
        }
        Ok(dt)
    }

    /// Runs one stage over a step `dt` (the time step itself is [`Solver::time_step`]).
    fn run_stage(&mut self, stage: Stage, dt: Real) -> Result<(), BlowUp> {
        let gravity = self.scene.gravity;
        let (scene, scratch) = (&mut self.scene, &mut self.scratch);
        match stage {
            Stage::BodiesBeginStep => scene.bodies.begin_step(&scene.particles, &self.hood.slot),
            Stage::TimeStep => {}
            Stage::SortIfStale => self.sort_if_stale(false),
            Stage::ViscosityVelocity => walls::viscosity_velocity(scene, scratch),
            Stage::Walls => walls::walls(scene, &self.hood, &self.config.medium, scratch),
            Stage::InterfaceState => self.coupling.extrapolate(
                &scene.particles,
                &self.hood.lists,
                (scene.kernel, gravity),
                &self.config.medium,
            ),
            Stage::Force => self.force(dt),
            Stage::KickDrift => {
                let damping = integrate::damping(self.clock.time, self.config.relaxation_time, dt);
                let origin = self.hood.lists.origin();
                let origin = (self.pipeline.fused.drift_measures_lists
                    && origin.len() == scene.particles.len())
                .then_some(origin);
                let drift =
                    integrate::kick_drift(&mut scene.particles, scratch, dt, damping, origin);
                self.clock.amax = drift.amax;
                scratch.moved = drift.moved;
            }
            Stage::BodiesBeforeContinuity => self.correct_bodies(dt, true),
            Stage::SortIfStaleForContinuity => match scratch.moved.take() {
                Some((lo, hi)) => {
                    if self.hood.lists.stale_by(lo, hi) {
                        self.resort(true);
                    }
                }
                None => self.sort_if_stale(true),
            },
            Stage::Continuity => match &mut self.pipeline.passes {
                MediumPasses::Water(w) => w.continuity(scene, &self.hood.lists, scratch),
                MediumPasses::Soil(s) => s.continuity(scene, &self.hood.lists, scratch, dt),
            },
            Stage::DensityUpdate => {
                let checks = self
                    .pipeline
                    .fused
                    .density_checks
                    .then_some((&scene.domain, self.config.max_speed));
                let worst = integrate::density_update(
                    &mut scene.particles,
                    scratch,
                    &self.config.medium,
                    &self.coupling,
                    dt,
                    checks,
                );
                scratch.first_failure = checks.map(|_| worst);
            }
            Stage::BodiesAfterContinuity => self.correct_bodies(dt, false),
            Stage::AdvanceClock => {
                self.clock.time += dt;
                self.clock.steps += 1;
            }
            Stage::ExcludeLeaving => self.exclude_leaving()?,
            Stage::Checks => {
                let (p, domain, max_speed) =
                    (&scene.particles, &scene.domain, self.config.max_speed);
                let (steps, time) = (self.clock.steps, self.clock.time);
                match scratch.first_failure.take() {
                    Some(worst) => timestep::blow_up_of(p, domain, max_speed, worst, steps, time)?,
                    None => timestep::check(p, domain, max_speed, steps, time)?,
                }
            }
        }
        Ok(())
    }

    /// Stage 1: the CFL step, at most `dt_max`; a blow-up if it fell below [`DT_FLOOR`] of the
    /// run's first step.
    fn time_step(&mut self, dt_max: Real) -> Result<Real, BlowUp> {
        let h = self.scene.kernel.h;
        let dt = {
            let signal = par_max(self.scene.particles.len(), |i| self.signal_speed(i));
            timestep::cfl_dt(h, self.config.cfl, signal, self.clock.amax)
        };
        if self.clock.first_dt == 0.0 {
            self.clock.first_dt = dt;
        } else if dt < DT_FLOOR * self.clock.first_dt {
            return Err(self.dt_floor_blow_up(dt));
        }
        self.clock.last_dt = dt;
        Ok(dt.min(dt_max))
    }

    /// Stage 4: the medium's force pass, then the interface bodies' accelerations with their
    /// real mass and the pair count (the largest acceleration is the kick-drift loop's).
    fn force(&mut self, dt: Real) {
        let (scene, hood, scratch) = (&mut self.scene, &self.hood, &mut self.scratch);
        let coupling = &mut self.coupling;
        match &mut self.pipeline.passes {
            MediumPasses::Water(w) => w.force(scene, &hood.lists, coupling, scratch),
            MediumPasses::Soil(s) => s.force(scene, &hood.lists, coupling, scratch, dt),
        }
        let Scratch { acc, pairs, .. } = scratch;
        coupling.finish_force(acc, pairs, &scene.particles, &scene.bodies, scene.gravity);
        self.clock.interactions += pairs.iter().map(|&n| n as u64).sum::<u64>();
    }

    /// Stages 5 and 7: the rigid correction of the bodies whose variant corrects before
    /// (`before_continuity`) or after the continuity pass.
    fn correct_bodies(&mut self, dt: Real, before_continuity: bool) {
        let gravity = self.scene.gravity;
        self.scene.bodies.correct(
            &mut self.scene.particles,
            &self.hood.slot,
            &self.scratch.acc,
            &gravity,
            dt,
            before_continuity,
        );
    }

    /// Stage 8 under `lost_particles = "exclude"`: every medium particle outside the domain
    /// (with finite fields: a NaN is still a blow-up) becomes `Kind::Lost`, parked at rest at
    /// the nearest point of the domain, and the lists are rebuilt without it. As in
    /// DualSPHysics's excluded particles, the run goes on without it, unless more than
    /// [`BULK_SPILL`] of the medium has left: then the run stops.
    fn exclude_leaving(&mut self) -> Result<(), BlowUp> {
        let p = &self.scene.particles;
        let domain = &self.scene.domain;
        let leaving = |i: usize| {
            p.kind[i] == Kind::Medium
                && p.pos[i]
                    .iter()
                    .chain(p.vel[i].iter())
                    .all(|c| c.is_finite())
                && !domain.contains(&p.pos[i])
        };
        if par_min(p.len(), |i| if leaving(i) { 0 } else { 1 }) == 1 {
            return Ok(());
        }
        let mut gone: Vec<usize> = (0..p.len()).filter(|&i| leaving(i)).collect();
        gone.sort_by_key(|&i| p.id[i]);
        let p = &mut self.scene.particles;
        for i in gone {
            self.excluded.push(Excluded {
                id: p.id[i],
                time: self.clock.time,
                pos: p.pos[i].into(),
                speed: p.vel[i].norm(),
            });
            p.kind[i] = Kind::Lost;
            p.vel[i] = Vec3::zeros();
            p.pos[i] = domain.clamp(&p.pos[i]);
        }
        self.resort(false);
        let lost = self.excluded.len();
        if lost <= self.config.lost_limit {
            return Ok(());
        }
        let last = self.excluded[lost - 1];
        Err(BlowUp {
            step: self.clock.steps,
            time: self.clock.time,
            id: last.id,
            pos: last.pos,
            what: format!(
                "left the domain, the {lost}th medium particle to leave: more than {} % of the medium ({} particles) is out of the domain, a bulk spill (numerics.lost_particles = \"exclude\" takes out stray particles only)",
                100.0 * BULK_SPILL,
                self.config.lost_limit
            ),
        })
    }

    /// Signal speed `c + |v|` of particle `i` for the CFL step (m/s; 0 for a wall). A body
    /// particle's sound speed comes from its own equation of state, as the force pass's does.
    #[inline]
    fn signal_speed(&self, i: usize) -> Real {
        let p = &self.scene.particles;
        match (p.kind[i], self.config.medium) {
            (Kind::Wall | Kind::Lost, _) => 0.0,
            (Kind::Body, Medium::Water(_)) => {
                self.coupling.body_sound_speed(p.body[i], p.rho[i]) + p.vel[i].norm()
            }
            (_, Medium::Water(w)) => w.eos.sound_speed(p.rho[i]) + p.vel[i].norm(),
            (_, Medium::Soil(s)) => s.wave_speed + p.vel[i].norm(),
        }
    }

    /// The stop of a step whose CFL step `dt` fell below the floor: names the particle with the
    /// fastest signal or the largest acceleration, whichever set the step.
    fn dt_floor_blow_up(&self, dt: Real) -> BlowUp {
        let p = &self.scene.particles;
        let h = self.scene.kernel.h;
        let acc = &self.scratch.acc;
        let signal = |i: usize| self.signal_speed(i);
        let argmax = |f: &dyn Fn(usize) -> Real| {
            (0..p.len()).fold(0, |best, i| if f(i) > f(best) { i } else { best })
        };
        let (is, ia) = (argmax(&signal), argmax(&|i| acc[i].norm()));
        let by_signal = self.config.cfl * h / signal(is).max(1e-12) <= dt * (1.0 + 1e-9);
        let first = self.clock.first_dt;
        let (i, what) = if by_signal {
            (
                is,
                format!(
                    "set a time step of {dt:.3e} s, below {DT_FLOOR} of the first ({first:.3e} s): stage 1, signal speed c + |v| = {:.4e} m/s (density {:.6e} kg/m³)",
                    signal(is),
                    p.rho[is]
                ),
            )
        } else {
            (
                ia,
                format!(
                    "set a time step of {dt:.3e} s, below {DT_FLOOR} of the first ({first:.3e} s): stage 1, acceleration {:.4e} m/s² of the last force pass",
                    acc[ia].norm()
                ),
            )
        };
        BlowUp {
            step: self.clock.steps,
            time: self.clock.time,
            id: p.id[i],
            pos: [p.pos[i].x, p.pos[i].y, p.pos[i].z],
            what,
        }
    }
}
