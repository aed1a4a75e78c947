//! The time loop's engine. One step runs these stages, in order (symplectic Euler: kick, drift,
//! then the density with the *new* velocity; the density advanced with the old velocity would
//! integrate the density-velocity acoustic oscillation by forward Euler, which makes a
//! hydrostatic column blow up):
//! 1. time step from the CFL condition (velocities, sound speed, last step's accelerations);
//! 2. sort particles by cell (counting sort) and rebuild the cell list and the Verlet lists,
//!    only when the lists stop holding (`neighbors::verlet_list`);
//! 3. walls (only if the scene has walls): Adami et al. (2012) pressure (water) or stress
//!    (soil) and ghost velocity of every wall particle, gathered from the medium; then the
//!    medium's state extrapolated onto the particles of interface-coupled bodies (`interface`);
//! 4. force pass: momentum of every medium and body particle; kick `v += a dt`, drift `x += v dt`
//!    (the body particles' `x̂, v̂` of the seed's PMS);
//! 5. rigid bodies whose variant corrects before the continuity pass (`rigid-continuity`);
//!    then water scenes check their lists again for the moved positions, and sort and rebuild
//!    them if needed (the accelerations are reordered with the particles for stage 7);
//! 6. continuity pass with the new velocities: `Dρ/Dt` (and for soil the velocity gradient and
//!    the Drucker-Prager stress rate); `ρ += Dρ/Dt dt`, `σ += dσ/dt dt` returned to the yield
//!    surface; pressure;
//! 7. the other rigid bodies: the rigid motion of their PMS variant (`rigid`), seed eqs. 9-12;
//! 8. medium particles that left the domain are excluded if the scene says so
//!    (`numerics.lost_particles`); blow-up checks (NaN, runaway speed, a particle out of the
//!    domain; and, before the step, a CFL step below [`DT_FLOOR`] of the run's first step).
//!
//! The medium's physics (water or soil) is chosen once per step, not per pair. Stages gather
//! from neighbours and write only their own particle, so the result is bit-for-bit the same on
//! any number of threads. Only this module and `parallel` use threads (the cell list's sort
//! and the Verlet lists' build and check go through `parallel`).

mod interface;
mod passes;
pub mod timestep;

use crate::math::{Mat3, Real, Vec3};
use crate::neighbors::{CellList, Neighbors, VerletLists};
use crate::parallel::{par_for, par_max, par_min};
use crate::particles::Kind;
use crate::physics::fluid_rates::{ContinuityIn, MomentumIn};
use crate::physics::models::{SoilModel, WaterModel};
use crate::physics::pair_passes::PairPasses;
use crate::scenario::schema::LostParticles;
use crate::scenario::Scene;
use passes::WallState;
pub use timestep::BlowUp;

/// Skin of the water's Verlet lists, as a fraction of the kernel support (rebuilt once the
/// particles' displacements span more than it, `neighbors::verlet_list`). Against 0.1, with
/// the lists grouped by distance: 10-15 % faster steps in alternating runs of the bench's
/// 200k dam break, 5 % fewer instructions and 16 % fewer mispredicted branches (cachegrind,
/// 20k, 40 steps); 0.2 was no faster than 0.15.
const SKIN: Real = 0.15;

/// The Verlet skin of a water scene: [`SKIN`] of the support, narrowed so that every periodic
/// axis still holds the 5 cells of `(support + skin) / 2` that a scan across it needs (a slab
/// 8 spacings thick at `h = 1.5 Δd` is 2.67 supports: skin 0.067 support there, lists rebuilt
/// more often, results the same). An axis shorter than 2.5 supports gets no skin, and the cell
/// list refuses it.
fn list_skin(domain: &crate::neighbors::Domain, support: Real) -> Real {
    let len = domain.length();
    (0..3)
        .filter(|&a| domain.periodic[a])
        // 5 cells of `reach / 2` fit in `len / 2.5`; a hair less, so that the cell count,
        // `floor(len / (reach / 2))`, does not round down to 4.
        .map(|a| len[a] / 2.5 * (1.0 - 1e-9) - support)
        .fold(SKIN * support, Real::min)
        .max(0.0)
}

/// A run stops (exit 3) when its CFL step falls below this fraction of its first step: a step
/// that small means a particle's sound speed or acceleration ran away, and the run would take
/// a thousand times longer than planned without saying why.
pub const DT_FLOOR: Real = 1e-3;

/// A stage of the step that the benchmarks time on its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Stage 2: counting sort and cell list (and a water scene's Verlet lists).
    Sort,
    /// Stage 3: wall pressure (or stress) from the medium.
    Walls,
    /// Stage 4's pass: accelerations.
    Force,
    /// Stage 6's pass: density rate (and the soil's stress, over a zero step).
    Continuity,
}

/// The medium of a scene, and so the physics of its passes.
#[derive(Clone, Copy, Debug)]
pub enum Medium {
    Water(WaterModel),
    Soil(SoilModel),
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

/// What of a solver changes from step to step, besides the particles and the bodies (the
/// scratch arrays are recomputed by every step before they are read).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct SolverState {
    pub time: Real,
    pub steps: u64,
    pub interactions: u64,
    pub last_dt: Real,
    pub amax: Real,
    /// Builds of the neighbour lists so far.
    pub rebuilds: u64,
    /// Positions the water's Verlet lists were last built from, in the particles' order
    /// (empty for soil): a resumed run rebuilds the same lists from them.
    pub list_origin: Vec<Vec3>,
    pub first_dt: Real,
}

/// A scene in motion.
pub struct Solver {
    pub scene: Scene,
    pub medium: Medium,
    cells: CellList,
    /// Verlet lists, rebuilt (with a sort) only when they stop holding.
    lists: VerletLists,
    /// Builds of the neighbour lists (sorts) so far.
    pub rebuilds: u64,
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
    /// The last CFL time step (s), before a step is shortened to land on an output time.
    pub last_dt: Real,
    /// Dynamic relaxation: until this time (s) velocities are damped, `v ← v exp(-20 dt / T)`,
    /// to remove a start-up transient before anything is measured. 0: off.
    pub relaxation_time: Real,
    /// A medium particle leaving the domain: a blow-up, or excluded (`Kind::Lost`).
    pub lost_particles: LostParticles,
    /// The particles excluded by this solver's steps, in the order they left (not kept in
    /// checkpoints: their kind is).
    pub excluded: Vec<Excluded>,
    /// Largest medium acceleration of the last force pass (m/s²).
    amax: Real,
    /// Accelerations of the last force pass (m/s²), in the current particle order.
    pub acc: Vec<Vec3>,
    /// In-support neighbours of each particle in the last force pass.
    pairs: Vec<u32>,
    /// Velocity a neighbour shows the viscosity: its own, or a wall's Adami ghost velocity.
    visc_vel: Vec<Vec3>,
    /// What the water passes read of each particle, packed by the solver before each pass
    /// (`physics::fluid_rates`; empty for soil).
    momentum_in: Vec<MomentumIn>,
    continuity_in: Vec<ContinuityIn>,
    /// The pair passes' implementation: scalar, or four neighbours at a time with AVX2
    /// (`physics::pair_passes`) on a CPU that has it, with the cubic spline.
    passes: PairPasses,
    /// What the soil passes read of each particle in their fast form
    /// (`physics::soil::rates_packed`; empty for water).
    soil_momentum_in: Vec<crate::physics::soil::rates_packed::SoilMomentumIn>,
    soil_continuity_in: Vec<crate::physics::soil::rates_packed::SoilContinuityIn>,
    /// Run the soil passes in their reference form (`physics::soil::rates`), for the tests.
    pub soil_reference: bool,
    art: Vec<Mat3>,
    /// Bonet & Lok gradient correction matrix of each particle (scenes that ask for it).
    correction: Vec<Mat3>,
    /// Rate of density change Dρ/Dt of each particle in this step (kg/m³/s).
    drho: Vec<Real>,
    /// Scratch of the in-place reorder, and of the accelerations reordered by a sort mid-step.
    sort_done: Vec<bool>,
    acc_sorted: Vec<Vec3>,
    /// Slots of the wall particles after the last sort, and what the wall stage gives them.
    wall_slots: Vec<u32>,
    wall_state: Vec<WallState>,
    /// `medium_before[k]`: medium and body particles among the first `k` sorted slots.
    medium_before: Vec<u32>,
    has_walls: bool,
    /// Slot of each particle id after the last sort.
    slot: Vec<usize>,
    /// Equation of state of each body's particles (water scenes): Tait with the reference
    /// density the body's particles carry (`RigidBody::pair_density`).
    body_eos: Vec<crate::physics::eos::Tait>,
    /// Per body: whether it is interface-coupled; the slots of those bodies' particles after
    /// the last sort, what the medium sees of them (stage 3b), and the force pass's scratch.
    iface_body: Vec<bool>,
    iface_slots: Vec<u32>,
    iface_state: Vec<interface::InterfaceState>,
    iface_own: Vec<(Vec3, u32)>,
    /// The CFL step of the run's first step (s): the reference of [`DT_FLOOR`].
    first_dt: Real,
}

impl Solver {
    pub fn new(scene: Scene, cfl: Real, max_speed: Option<Real>) -> Result<Self, String> {
        let medium = match (scene.water, scene.soil) {
            (Some(w), None) => Medium::Water(w),
            (None, Some(s)) => Medium::Soil(s),
            _ => return Err("the scene needs exactly one medium material (water or soil)".into()),
        };
        let support = scene.kernel.support();
        if scene.particles.len() > crate::neighbors::verlet_list::MAX_PARTICLES {
            return Err(format!(
                "key `numerics.spacing`: {} particles, more than the {} a scene can hold",
                scene.particles.len(),
                crate::neighbors::verlet_list::MAX_PARTICLES
            ));
        }
        let skin = list_skin(&scene.domain, support);
        let cells = CellList::with_skin(scene.domain.clone(), support, skin)?;
        let lists = VerletLists::new(&cells);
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
            lists,
            rebuilds: 0,
            medium,
            time: 0.0,
            steps: 0,
            interactions: 0,
            cfl,
            max_speed: max_speed.unwrap_or(signal),
            last_dt: 0.0,
            relaxation_time: 0.0,
            lost_particles: LostParticles::Stop,
            excluded: Vec::new(),
            amax: scene.gravity.norm(),
            acc: vec![Vec3::zeros(); n],
            pairs: vec![0; n],
            visc_vel: vec![Vec3::zeros(); n],
            momentum_in: Vec::new(),
            continuity_in: Vec::new(),
            passes: PairPasses::default(),
            soil_momentum_in: Vec::new(),
            soil_continuity_in: Vec::new(),
            soil_reference: false,
            art: Vec::new(),
            correction: Vec::new(),
            drho: vec![0.0; n],
            sort_done: Vec::new(),
            acc_sorted: Vec::new(),
            wall_slots: Vec::new(),
            wall_state: Vec::new(),
            medium_before: Vec::new(),
            has_walls,
            slot: Vec::new(),
            body_eos: Vec::new(),
            iface_body: scene
                .bodies
                .bodies
                .iter()
                .map(|b| b.variant.coupling == crate::rigid::variants::Coupling::Interface)
                .collect(),
            iface_slots: Vec::new(),
            iface_state: Vec::new(),
            iface_own: Vec::new(),
            first_dt: 0.0,
            scene,
        };
        s.passes = PairPasses::detect(&s.scene.kernel);
        if let Medium::Water(w) = medium {
            s.body_eos = s
                .scene
                .bodies
                .bodies
                .iter()
                .map(|b| crate::physics::eos::Tait {
                    rho0: b.pair_density,
                    ..w.eos
                })
                .collect();
        }
        s.sort();
        for (b, &(v, w)) in s.scene.bodies.bodies.iter_mut().zip(&s.scene.body_motion) {
            b.set_motion(&mut s.scene.particles, &s.slot, v, w);
        }
        s.walls();
        s.interface();
        Ok(s)
    }

    pub fn state(&self) -> SolverState {
        SolverState {
            time: self.time,
            steps: self.steps,
            interactions: self.interactions,
            last_dt: self.last_dt,
            amax: self.amax,
            rebuilds: self.rebuilds,
            list_origin: self.lists.origin().to_vec(),
            first_dt: self.first_dt,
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
        self.rebuilds = state.rebuilds;
        self.first_dt = state.first_dt;
        // The particles were saved in the order of the sort that built the lists, by the cells
        // of `list_origin`: sorting by those cells again moves none of them, and the lists
        // built from them are the ones the interrupted run was using.
        let origin = &state.list_origin;
        if origin.len() != self.scene.particles.len() {
            return Err(format!(
                "the checkpoint holds {} neighbour-list positions for {} particles",
                origin.len(),
                self.scene.particles.len()
            ));
        }
        let order = self.cells.sort(origin);
        if order.iter().enumerate().any(|(k, &o)| o as usize != k) {
            return Err(
                "the checkpoint's particles are not in the order of its neighbour lists".into(),
            );
        }
        self.index_sorted();
        self.lists.build(
            &self.cells,
            origin,
            &self.scene.particles.kind,
            &self.medium_before,
        );
        Ok(())
    }

    /// The form the pair passes run in, for the run's summary: `"avx2"` or `"scalar"`, chosen
    /// by the CPU and the kernel; water's force pass with the gradient correction and soil's
    /// passes with artificial stress, Coulomb walls or the gradient correction are scalar.
    pub fn pair_passes(&self) -> &'static str {
        match self.medium {
            Medium::Water(w) => self.passes.name(w.gradient_correction),
            Medium::Soil(s) if self.soil_fast(s) => self.passes.name(false),
            Medium::Soil(_) => "scalar",
        }
    }

    /// The Verlet lists the passes scan.
    pub fn lists(&self) -> &VerletLists {
        &self.lists
    }

    /// The cell list of the last sort. Its scans are exact for the positions of that sort;
    /// for the current positions use [`Solver::for_each_neighbor`] (water scenes sort only when
    /// their Verlet lists must be rebuilt).
    pub fn cells(&self) -> &CellList {
        &self.cells
    }

    /// Calls `f(j, x_ij, r)` for every particle `j` closer than the kernel support to particle
    /// `i` (a slot) at the current positions, as the passes see them.
    pub fn for_each_neighbor(&self, i: usize, f: impl FnMut(usize, Vec3, Real)) {
        let pos = &self.scene.particles.pos;
        self.lists.for_each_neighbor(i, pos, f)
    }

    /// Wraps the particles into the domain along its periodic axes, sorts them by cell and
    /// rebuilds the cell list and the Verlet lists.
    pub fn sort(&mut self) {
        self.resort(false);
    }

    /// [`Solver::sort`]; `carry_acc`: also reorder the force pass's accelerations (a sort in
    /// the middle of a step, between the drift and the continuity).
    fn resort(&mut self, carry_acc: bool) {
        let domain = &self.scene.domain;
        if domain.periodic.iter().any(|&p| p) {
            par_for(&mut self.scene.particles.pos, |_, x| domain.wrap(x));
        }
        let order = self.cells.sort(&self.scene.particles.pos);
        self.scene.particles.reorder(order, &mut self.sort_done);
        if carry_acc {
            self.acc_sorted.clear();
            self.acc_sorted
                .extend(order.iter().map(|&o| self.acc[o as usize]));
            std::mem::swap(&mut self.acc, &mut self.acc_sorted);
        }
        self.index_sorted();
        let p = &self.scene.particles;
        self.lists
            .build(&self.cells, &p.pos, &p.kind, &self.medium_before);
        self.rebuilds += 1;
    }

    /// Stage 2 (and, for Verlet lists, before the continuity pass): sorts unless the lists
    /// still hold.
    fn sort_if_stale(&mut self, carry_acc: bool) {
        if self.lists.stale(&self.scene.particles.pos) {
            self.resort(carry_acc);
        }
    }

    /// The slots of the wall particles, the medium count before each slot, and the slot of each
    /// body particle, for the order of the last sort.
    fn index_sorted(&mut self) {
        if self.has_walls {
            let kind = &self.scene.particles.kind;
            self.wall_slots.clear();
            self.wall_slots
                .extend((0..kind.len() as u32).filter(|&i| kind[i as usize] == Kind::Wall));
            self.wall_state
                .resize(self.wall_slots.len(), WallState::default());
            // Medium particles before each sorted slot, so that a wall particle with no medium
            // in its stencil (a dry wall) is known without scanning its neighbours.
            self.medium_before.clear();
            self.medium_before.push(0);
            let mut count = 0u32;
            for &k in kind.iter() {
                count += k.moves() as u32;
                self.medium_before.push(count);
            }
        }
        if !self.scene.bodies.is_empty() {
            self.scene.particles.fill_slots(&mut self.slot);
            self.index_interface();
        }
    }

    /// Runs one stage on the current state without advancing time (for the benchmarks).
    pub fn run_stage(&mut self, stage: Stage) {
        match stage {
            Stage::Sort => self.sort(),
            Stage::Walls => self.walls(),
            Stage::Force => self.force_pass(self.last_dt),
            Stage::Continuity => self.continuity(0.0),
        }
    }

    /// Slot of each particle id after the last sort (filled only when the scene has bodies).
    pub fn slots(&self) -> &[usize] {
        &self.slot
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
            let signal = par_max(self.scene.particles.len(), |i| self.signal_speed(i));
            timestep::cfl_dt(h, self.cfl, signal, self.amax)
        };
        if self.first_dt == 0.0 {
            self.first_dt = dt;
        } else if dt < DT_FLOOR * self.first_dt {
            return Err(self.dt_floor_blow_up(dt));
        }
        self.last_dt = dt;
        let dt = dt.min(dt_max);
        // Stages 2 and 3. Without bodies nothing has moved since the lists were last checked,
        // before the last continuity pass (or built: new, sorted, restored).
        if !self.scene.bodies.is_empty() {
            self.sort_if_stale(false);
        }
        self.walls();
        self.interface();
        // Stage 4.
        self.force_pass(dt);
        self.kick_drift(dt);
        // Stages 5 to 7.
        self.correct_bodies(dt, true);
        // The continuity pass reads the moved positions: the lists must hold for them.
        self.sort_if_stale(true);
        self.continuity(dt);
        self.density_update(dt);
        self.correct_bodies(dt, false);
        self.time += dt;
        self.steps += 1;
        // Stage 8.
        if self.lost_particles == LostParticles::Exclude {
            self.exclude_leaving();
        }
        timestep::check(
            &self.scene.particles,
            &self.scene.domain,
            self.max_speed,
            self.steps,
            self.time,
        )
        .map(|_| dt)
    }

    /// Stage 8 under `lost_particles = "exclude"`: every medium particle outside the domain
    /// (with finite fields: a NaN is still a blow-up) becomes `Kind::Lost`, parked at rest at
    /// the nearest point of the domain, and the lists are rebuilt without it. As in
    /// DualSPHysics's excluded particles, the run goes on without it.
    fn exclude_leaving(&mut self) {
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
            return;
        }
        let mut gone: Vec<usize> = (0..p.len()).filter(|&i| leaving(i)).collect();
        gone.sort_by_key(|&i| p.id[i]);
        let p = &mut self.scene.particles;
        for i in gone {
            self.excluded.push(Excluded {
                id: p.id[i],
                time: self.time,
                pos: p.pos[i].into(),
                speed: p.vel[i].norm(),
            });
            p.kind[i] = Kind::Lost;
            p.vel[i] = Vec3::zeros();
            p.pos[i] = domain.clamp(&p.pos[i]);
        }
        self.resort(false);
    }

    /// Signal speed `c + |v|` of particle `i` for the CFL step (m/s; 0 for a wall). A body
    /// particle's sound speed comes from its own equation of state, as the force pass's does.
    #[inline]
    fn signal_speed(&self, i: usize) -> Real {
        let p = &self.scene.particles;
        match (p.kind[i], self.medium) {
            (Kind::Wall | Kind::Lost, _) => 0.0,
            (Kind::Body, Medium::Water(_)) => {
                self.body_eos[p.body[i] as usize].sound_speed(p.rho[i]) + p.vel[i].norm()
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
        let signal = |i: usize| self.signal_speed(i);
        let argmax = |f: &dyn Fn(usize) -> Real| {
            (0..p.len()).fold(0, |best, i| if f(i) > f(best) { i } else { best })
        };
        let (is, ia) = (argmax(&signal), argmax(&|i| self.acc[i].norm()));
        let by_signal = self.cfl * h / signal(is).max(1e-12) <= dt * (1.0 + 1e-9);
        let (i, what) = if by_signal {
            (
                is,
                format!(
                    "set a time step of {dt:.3e} s, below {DT_FLOOR} of the first ({:.3e} s): stage 1, signal speed c + |v| = {:.4e} m/s (density {:.6e} kg/m³)",
                    self.first_dt,
                    signal(is),
                    p.rho[is]
                ),
            )
        } else {
            (
                ia,
                format!(
                    "set a time step of {dt:.3e} s, below {DT_FLOOR} of the first ({:.3e} s): stage 1, acceleration {:.4e} m/s² of the last force pass",
                    self.first_dt,
                    self.acc[ia].norm()
                ),
            )
        };
        BlowUp {
            step: self.steps,
            time: self.time,
            id: p.id[i],
            pos: [p.pos[i].x, p.pos[i].y, p.pos[i].z],
            what,
        }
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
}
