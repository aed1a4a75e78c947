//! The time loop's engine. One step of a water scene runs these stages, in order (a
//! position-Verlet scheme with the density on the half step, as in SPHinXsys' dual-criteria
//! integration; the density must see the *new* velocity, or the density-velocity acoustic
//! oscillation is integrated by forward Euler and grows without bound):
//! 1. time step from the CFL condition (velocities, densities, last step's accelerations);
//! 2. half drift: `ρ += Dρ/Dt dt/2; p = EOS(ρ); x += v dt/2`;
//! 3. sort particles by cell (counting sort) and rebuild the cell list;
//! 4. walls (only if the scene has walls): Adami et al. (2012) pressure, density and ghost
//!    velocity of every wall particle, gathered from the medium;
//! 5. force pass: momentum and viscosity of every medium particle; kick `v += a dt`, then the
//!    second half drift `x += v dt/2`;
//! 6. continuity pass with the new velocities: `Dρ/Dt`, and `ρ += Dρ/Dt dt/2; p = EOS(ρ)`;
//! 7. blow-up checks (NaN, runaway speed, a particle out of the domain).
//!
//! Stages gather from neighbours and write only their own particle, so the result is
//! bit-for-bit the same on any number of threads. Only this module and `parallel` use threads.

pub mod parallel;
pub mod timestep;

use crate::math::{Real, Vec3};
use crate::neighbors::CellList;
use crate::particles::Kind;
use crate::physics::fluid_rates::{water_acceleration, water_continuity, WaterView};
use crate::physics::walls_adami2012::WallSums;
use crate::scenario::build::WaterModel;
use crate::scenario::schema::Slip;
use crate::scenario::Scene;
use parallel::{par_map, par_max, par_update};
pub use timestep::BlowUp;

/// A scene in motion.
pub struct Solver {
    pub scene: Scene,
    cells: CellList,
    water: WaterModel,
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
    /// Largest medium acceleration of the last force pass (m/s²).
    amax: Real,
    acc: Vec<Vec3>,
    pairs: Vec<u32>,
    visc_vel: Vec<Vec3>,
    sound: Vec<Real>,
    wall_sums: Vec<WallSums>,
    has_walls: bool,
}

impl Solver {
    pub fn new(scene: Scene, cfl: Real, max_speed: Option<Real>) -> Result<Self, String> {
        let cells = CellList::new(scene.domain.clone(), scene.kernel.support())?;
        let water = scene.water.ok_or("the scene needs a water material")?;
        let n = scene.particles.len();
        let has_walls = scene.particles.kind.contains(&Kind::Wall);
        if let Some(k) = (0..n).find(|&k| !scene.domain.contains(&scene.particles.pos[k])) {
            return Err(format!(
                "particle {} at {:?} starts outside the domain",
                k,
                scene.particles.pos[k].as_slice()
            ));
        }
        let mut s = Self {
            cells,
            water,
            time: 0.0,
            steps: 0,
            interactions: 0,
            cfl,
            max_speed: max_speed.unwrap_or(water.eos.c0),
            last_dt: 0.0,
            amax: scene.gravity.norm(),
            acc: vec![Vec3::zeros(); n],
            pairs: vec![0; n],
            visc_vel: vec![Vec3::zeros(); n],
            sound: vec![0.0; n],
            wall_sums: vec![WallSums::default(); n],
            has_walls,
            scene,
        };
        s.sort();
        s.continuity();
        Ok(s)
    }

    pub fn cells(&self) -> &CellList {
        &self.cells
    }

    /// Sorts the particles by cell and rebuilds the cell list.
    pub fn sort(&mut self) {
        let order = self.cells.sort(&self.scene.particles.pos);
        self.scene.particles.reorder(&order);
    }

    fn view(&self) -> WaterView<'_> {
        let p = &self.scene.particles;
        WaterView {
            kernel: self.scene.kernel,
            water: self.water,
            gravity: self.scene.gravity,
            no_slip: self.scene.slip == Slip::NoSlip,
            kind: &p.kind,
            pos: &p.pos,
            vel: &p.vel,
            visc_vel: &self.visc_vel,
            rho: &p.rho,
            sound: &self.sound,
            mass: &p.mass,
            pressure: &p.pressure,
        }
    }

    /// Stage 4: wall pressure, density and ghost velocity from the medium.
    fn walls(&mut self) {
        let p = &mut self.scene.particles;
        self.visc_vel.clone_from(&p.vel);
        if !self.has_walls {
            return;
        }
        let (kernel, cells, gravity, eos) = (
            self.scene.kernel,
            &self.cells,
            self.scene.gravity,
            self.water.eos,
        );
        let (kind, pos, vel, rho, pr) = (&p.kind, &p.pos, &p.vel, &p.rho, &p.pressure);
        par_map(&mut self.wall_sums, |i| {
            let mut s = WallSums::default();
            if kind[i] == Kind::Wall {
                cells.for_each_neighbor(i, pos, |j, xij, r| {
                    if kind[j] == Kind::Medium {
                        s.add(kernel.w(r), pr[j], rho[j], &xij, &vel[j]);
                    }
                });
            }
            s
        });
        for (i, s) in self.wall_sums.iter().enumerate() {
            if p.kind[i] == Kind::Wall {
                p.pressure[i] = s.pressure(&gravity);
                p.rho[i] = eos.density(p.pressure[i]);
                self.visc_vel[i] = s.no_slip_velocity();
            }
        }
    }

    /// Stage 6's pass: `Dρ/Dt` of every medium particle with the current velocities.
    fn continuity(&mut self) {
        let mut drho = std::mem::take(&mut self.scene.particles.drho);
        {
            let (view, cells) = (self.view(), &self.cells);
            par_map(&mut drho, |i| {
                if view.kind[i] == Kind::Medium {
                    water_continuity(&view, cells, i)
                } else {
                    0.0
                }
            });
        }
        self.scene.particles.drho = drho;
    }

    /// Advances one step of at most `dt_max` seconds; returns the step taken.
    pub fn step(&mut self, dt_max: Real) -> Result<Real, BlowUp> {
        let eos = self.water.eos;
        let h = self.scene.kernel.h;
        let p = &mut self.scene.particles;
        // Stage 1.
        let dt =
            timestep::cfl_dt(&eos, h, self.cfl, &p.kind, &p.vel, &p.rho, self.amax).min(dt_max);
        let half = 0.5 * dt;
        // Stage 2.
        let domain = self.scene.domain.clone();
        let drho = &p.drho;
        par_update(
            &mut p.pos,
            &mut p.vel,
            &mut p.rho,
            &mut p.pressure,
            &p.kind,
            |i, x, v, rho, pr| {
                *rho += drho[i] * half;
                *pr = eos.pressure(*rho);
                *x += *v * half;
                domain.wrap(x);
            },
        );
        // Stages 3 and 4.
        self.sort();
        self.walls();
        // Stage 5.
        {
            let rho = &self.scene.particles.rho;
            par_map(&mut self.sound, |i| eos.sound_speed(rho[i]));
        }
        let mut acc = std::mem::take(&mut self.acc);
        let mut pairs = std::mem::take(&mut self.pairs);
        {
            let (view, cells) = (self.view(), &self.cells);
            let mut both: Vec<(Vec3, u32)> = Vec::new();
            both.resize(view.kind.len(), (Vec3::zeros(), 0));
            par_map(&mut both, |i| {
                if view.kind[i] == Kind::Medium {
                    water_acceleration(&view, cells, i)
                } else {
                    (Vec3::zeros(), 0)
                }
            });
            for (k, (a, n)) in both.into_iter().enumerate() {
                acc[k] = a;
                pairs[k] = n;
            }
        }
        self.interactions += pairs.iter().map(|&n| n as u64).sum::<u64>();
        self.amax = par_max(acc.len(), |i| acc[i].norm());
        let p = &mut self.scene.particles;
        par_update(
            &mut p.pos,
            &mut p.vel,
            &mut p.rho,
            &mut p.pressure,
            &p.kind,
            |i, x, v, _, _| {
                *v += acc[i] * dt;
                *x += *v * half;
                domain.wrap(x);
            },
        );
        self.acc = acc;
        self.pairs = pairs;
        // Stage 6.
        self.continuity();
        let p = &mut self.scene.particles;
        let drho = &p.drho;
        par_update(
            &mut p.pos,
            &mut p.vel,
            &mut p.rho,
            &mut p.pressure,
            &p.kind,
            |i, _, _, rho, pr| {
                *rho += drho[i] * half;
                *pr = eos.pressure(*rho);
            },
        );
        self.time += dt;
        self.steps += 1;
        self.last_dt = dt;
        // Stage 7.
        timestep::check(
            &self.scene.particles,
            &domain,
            self.max_speed,
            self.steps,
            self.time,
        )?;
        Ok(dt)
    }
}
