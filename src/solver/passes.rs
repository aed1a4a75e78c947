//! The passes of a step over the particles (see the module doc of `solver` for their order):
//! the walls' Adami state, the force pass with the kick and drift, the continuity pass and the
//! density update, with the read-only views of the fields they gather from.

use super::{Medium, Solver};
use crate::math::{Mat3, Real, Vec3};
use crate::neighbors::Neighbors;
use crate::parallel::{par_map, par_max, par_zip2, par_zip3};
use crate::particles::Kind;
use crate::physics::fluid_rates::{water_acceleration_over, ContinuityIn, MomentumIn, WaterPass};
use crate::physics::gradient_correction_bonet_lok1999::correction_matrix;
use crate::physics::models::{SoilModel, WaterModel};
use crate::physics::soil::artificial_stress_monaghan2000::artificial_stress;
use crate::physics::soil::rates::{
    soil_acceleration, soil_acceleration_over, soil_continuity, SoilView,
};
use crate::physics::soil::rates_packed::{SoilContinuityIn, SoilMomentumIn, SoilPass};
use crate::physics::walls_adami2012::WallSums;
use crate::physics::Fields;
use crate::scenario::schema::Slip;

/// What the wall stage gives each wall particle (computed in parallel, then written back).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct WallState {
    visc_vel: Vec3,
    pressure: Real,
    /// Density from the pressure (water).
    rho: Real,
    /// Extrapolated stress (soil).
    stress: Mat3,
}

impl Solver {
    fn fields(&self) -> Fields<'_> {
        let p = &self.scene.particles;
        Fields {
            kernel: self.scene.kernel,
            gravity: self.scene.gravity,
            // Coulomb walls are no-slip walls whose shear the soil pass replaces by friction;
            // soil's free-slip walls show a mirrored ghost (`walls`).
            wall_ghosts: self.scene.slip != Slip::FreeSlip
                || matches!(self.medium, Medium::Soil(_)),
            kind: &p.kind,
            pos: &p.pos,
            vel: &p.vel,
            visc_vel: &self.visc_vel,
            rho: &p.rho,
            mass: &p.mass,
        }
    }

    fn water_pass(&self, w: WaterModel) -> WaterPass<'_> {
        WaterPass {
            kernel: self.scene.kernel,
            gravity: self.scene.gravity,
            water: w,
            wall_ghosts: self.scene.slip != Slip::FreeSlip,
            correction: &self.correction,
        }
    }

    fn soil_view(&self, s: SoilModel, dt: Real) -> SoilView<'_> {
        let p = &self.scene.particles;
        SoilView {
            f: self.fields(),
            soil: s,
            w_dx: self.scene.kernel.w(self.scene.dx),
            stress: &p.stress,
            art: &self.art,
            wall_friction: self.scene.wall_friction.map(|mu| (mu, dt)),
            wall_face: &self.scene.wall_face,
            id: &p.id,
            correction: &self.correction,
        }
    }

    fn soil_pass(&self, s: SoilModel) -> SoilPass {
        SoilPass {
            kernel: self.scene.kernel,
            gravity: self.scene.gravity,
            soil: s,
        }
    }

    /// Whether the soil passes run in their fast form (`rates_packed`): not with artificial
    /// stress, Coulomb walls or the gradient correction, which only `rates` has, nor when a
    /// test asks for `rates`.
    pub(super) fn soil_fast(&self, s: SoilModel) -> bool {
        s.art_epsilon == 0.0
            && !s.gradient_correction
            && self.scene.wall_friction.is_none()
            && !self.soil_reference
    }

    /// Stage 3: wall pressure (or stress), density and ghost velocity from the medium.
    pub(super) fn walls(&mut self) {
        let vel = &self.scene.particles.vel;
        par_map(&mut self.visc_vel, |i| vel[i]);
        if !self.has_walls {
            return;
        }
        let mut state = std::mem::take(&mut self.wall_state);
        self.wall_states(&self.lists, &mut state);
        self.wall_state = state;
        let p = &mut self.scene.particles;
        for (&i, w) in self.wall_slots.iter().zip(&self.wall_state) {
            let i = i as usize;
            self.visc_vel[i] = w.visc_vel;
            p.pressure[i] = w.pressure;
            match self.medium {
                Medium::Water(_) => p.rho[i] = w.rho,
                Medium::Soil(_) => p.stress[i] = w.stress,
            }
        }
    }

    /// What stage 3 gives each wall particle, gathered from its medium neighbours.
    fn wall_states(&self, cells: &impl Neighbors, out: &mut [WallState]) {
        let p = &self.scene.particles;
        let (kernel, gravity) = (self.scene.kernel, self.scene.gravity);
        let soil = matches!(self.medium, Medium::Soil(_));
        let (kind, pos, vel, rho, pr, stress) =
            (&p.kind, &p.pos, &p.vel, &p.rho, &p.pressure, &p.stress);
        let slots = &self.wall_slots;
        let (free_slip, wall_face, id) = (
            self.scene.slip == Slip::FreeSlip,
            &self.scene.wall_face,
            &p.id,
        );
        let medium = self.medium;
        let medium_before = &self.medium_before;
        par_map(out, |k| {
            let mut s = WallSums::default();
            let i = slots[k] as usize;
            // A dry wall's sums stay empty: skip the scan (same result, most of a tray's floor).
            if cells.any_medium_near(i, medium_before) {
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
            match medium {
                Medium::Water(w) => {
                    let pressure = s.pressure(&gravity);
                    WallState {
                        visc_vel: s.no_slip_velocity(),
                        pressure,
                        rho: w.eos.density(pressure),
                        stress: Mat3::zeros(),
                    }
                }
                Medium::Soil(_) => {
                    let (visc_vel, stress) = if free_slip {
                        s.mirrored(&gravity, &wall_face[id[i] as usize].normal())
                    } else {
                        (s.no_slip_velocity(), s.stress(&gravity))
                    };
                    WallState {
                        visc_vel,
                        pressure: -stress.trace() / 3.0,
                        rho: 0.0,
                        stress,
                    }
                }
            }
        });
    }

    /// Stage 6's pass: `Dρ/Dt` of every medium and body particle; for soil also the stress,
    /// advanced in place over `dt` by the Drucker-Prager rate and returned to the yield surface
    /// (no neighbour reads the stress in this pass), and the pressure `-tr σ / 3`.
    pub(super) fn continuity(&mut self, dt: Real) {
        let mut drho = std::mem::take(&mut self.drho);
        match self.medium {
            Medium::Water(w) => {
                let p = &self.scene.particles;
                let (kind, pos, vel, mass, rho) = (&p.kind, &p.pos, &p.vel, &p.mass, &p.rho);
                self.continuity_in.resize(p.len(), ContinuityIn::default());
                par_map(&mut self.continuity_in, |i| ContinuityIn {
                    pos: pos[i],
                    vel: vel[i],
                    mass: mass[i],
                    rho: rho[i],
                    volume: mass[i] / rho[i],
                    medium: (kind[i] == Kind::Medium) as u8 as Real,
                });
                let (pass, cells, records) = (self.water_pass(w), &self.lists, &self.continuity_in);
                let passes = self.passes;
                par_map(&mut drho, |i| {
                    if !kind[i].moves() {
                        0.0
                    } else {
                        passes.continuity(&pass, records, cells, i)
                    }
                });
            }
            Medium::Soil(s) => {
                let fast = self.soil_fast(s);
                if fast {
                    let p = &self.scene.particles;
                    let (kind, pos, vel, visc_vel, mass, rho) =
                        (&p.kind, &p.pos, &p.vel, &self.visc_vel, &p.mass, &p.rho);
                    self.soil_continuity_in
                        .resize(p.len(), SoilContinuityIn::default());
                    par_map(&mut self.soil_continuity_in, |i| SoilContinuityIn {
                        pos: pos[i],
                        vel: vel[i],
                        l_vel: if kind[i] == Kind::Wall {
                            visc_vel[i]
                        } else {
                            vel[i]
                        },
                        mass: mass[i],
                        volume: mass[i] / rho[i],
                    });
                }
                // The stress and pressure are written here and read by no neighbour: take them
                // out so that the shared read-only view of the other fields can be borrowed.
                let mut stress = std::mem::take(&mut self.scene.particles.stress);
                let mut pressure = std::mem::take(&mut self.scene.particles.pressure);
                let (fields, cells) = (self.fields(), &self.lists);
                let (pass, records) = (self.soil_pass(s), &self.soil_continuity_in);
                let passes = self.passes;
                par_zip3(&mut drho, &mut stress, &mut pressure, |i, d, sigma, pr| {
                    if fields.kind[i].moves() {
                        let (rate, l) = if fast {
                            passes.soil_continuity(&pass, records, cells, i)
                        } else {
                            soil_continuity(&fields, cells, i)
                        };
                        *d = rate;
                        *sigma =
                            s.dp.return_map(&(*sigma + s.dp.stress_rate(sigma, &l) * dt));
                        *pr = -sigma.trace() / 3.0;
                    } else {
                        *d = 0.0;
                    }
                });
                self.scene.particles.stress = stress;
                self.scene.particles.pressure = pressure;
            }
        }
        self.drho = drho;
    }

    /// Stage 6's density update over `dt` (and, for water, the pressure).
    pub(super) fn density_update(&mut self, dt: Real) {
        let p = &mut self.scene.particles;
        let (kind, drho, body, body_eos) = (&p.kind, &self.drho, &p.body, &self.body_eos);
        let water = match self.medium {
            Medium::Water(w) => Some(w),
            Medium::Soil(_) => None,
        };
        par_zip2(&mut p.rho, &mut p.pressure, |i, rho, pr| {
            if !kind[i].moves() {
                return;
            }
            *rho += drho[i] * dt;
            if let Some(w) = water {
                *pr = match kind[i] {
                    Kind::Body => body_eos[body[i] as usize].pressure(*rho),
                    _ => w.eos.pressure(*rho),
                };
            }
        });
    }

    /// Kick `v += a dt` (damped during the relaxation) and drift `x += v dt` of every medium
    /// and body particle, in one loop. A particle that crosses a periodic face is wrapped back
    /// into the domain by the next sort, not here: until then it stays next to the cell it is
    /// listed in, which the scans' image shifts rely on.
    pub(super) fn kick_drift(&mut self, dt: Real) {
        let damping = if self.time < self.relaxation_time {
            (-20.0 * dt / self.relaxation_time).exp()
        } else {
            1.0
        };
        let p = &mut self.scene.particles;
        let (kind, acc) = (&p.kind, &self.acc);
        par_zip2(&mut p.vel, &mut p.pos, |i, v, x| {
            if kind[i].moves() {
                *v = (*v + acc[i] * dt) * damping;
                *x += *v * dt;
            }
        });
    }

    /// Exchanges the stress and density of the interface-coupled body particles with what the
    /// medium sees of them (soil's force pass reads both from the particles' fields).
    fn swap_interface_state(&mut self) {
        let p = &mut self.scene.particles;
        for (&i, st) in self.iface_slots.iter().zip(self.iface_state.iter_mut()) {
            let i = i as usize;
            std::mem::swap(&mut p.stress[i], &mut st.stress);
            std::mem::swap(&mut p.rho[i], &mut st.rho);
        }
    }

    /// Stage 4's pass: accelerations of every medium and body particle (`dt`: the step they
    /// will be applied over, which bounds the Coulomb walls' friction).
    pub(super) fn force_pass(&mut self, dt: Real) {
        let mut acc = std::mem::take(&mut self.acc);
        let mut pairs = std::mem::take(&mut self.pairs);
        match self.medium {
            Medium::Water(w) => {
                let p = &self.scene.particles;
                let (kind, pos, rho, pressure, mass, body) =
                    (&p.kind, &p.pos, &p.rho, &p.pressure, &p.mass, &p.body);
                let (visc_vel, body_eos) = (&self.visc_vel, &self.body_eos);
                self.momentum_in.resize(p.len(), MomentumIn::default());
                par_map(&mut self.momentum_in, |i| MomentumIn {
                    pos: pos[i],
                    visc_vel: visc_vel[i],
                    rho: rho[i],
                    mass: mass[i],
                    p_rho2: pressure[i] / (rho[i] * rho[i]),
                    sound: match kind[i] {
                        Kind::Body => body_eos[body[i] as usize].sound_speed(rho[i]),
                        _ => w.eos.sound_speed(rho[i]),
                    },
                    wall: (kind[i] == Kind::Wall) as u8 as Real,
                });
                if w.gradient_correction {
                    let mut corr = std::mem::take(&mut self.correction);
                    corr.resize(acc.len(), Mat3::identity());
                    let (kernel, cells, records) =
                        (&self.scene.kernel, &self.lists, &self.momentum_in);
                    par_map(&mut corr, |i| {
                        if records[i].wall == 0.0 {
                            let volume = |j: usize| records[j].mass / records[j].rho;
                            correction_matrix(kernel, records, volume, cells, i)
                        } else {
                            Mat3::identity()
                        }
                    });
                    self.correction = corr;
                }
                if !self.iface_slots.is_empty() {
                    // Interface-coupled bodies: the pairs with walls and other bodies with the
                    // particles' own state first, then the medium's view of them in the records.
                    let mut own = std::mem::take(&mut self.iface_own);
                    own.resize(self.iface_slots.len(), (Vec3::zeros(), 0));
                    let (pass, cells, records) =
                        (self.water_pass(w), &self.lists, &self.momentum_in);
                    let slots = &self.iface_slots;
                    par_map(&mut own, |k| {
                        let i = slots[k] as usize;
                        water_acceleration_over(
                            &pass,
                            records,
                            cells,
                            i,
                            |j| kind[j] != Kind::Medium && body[j] != body[i],
                            Vec3::zeros(),
                        )
                    });
                    self.iface_own = own;
                    for (&i, st) in self.iface_slots.iter().zip(&self.iface_state) {
                        let r = &mut self.momentum_in[i as usize];
                        r.rho = st.rho;
                        r.p_rho2 = st.pressure / (st.rho * st.rho);
                        r.sound = w.eos.sound_speed(st.rho);
                    }
                }
                let (pass, cells, records) = (self.water_pass(w), &self.lists, &self.momentum_in);
                let passes = self.passes;
                let iface = &self.iface_body;
                par_zip2(&mut acc, &mut pairs, |i, a, n| {
                    (*a, *n) = if records[i].wall > 0.0 {
                        (Vec3::zeros(), 0)
                    } else if Self::is_interface(kind, body, iface, i) {
                        let medium = |j: usize| kind[j] == Kind::Medium;
                        water_acceleration_over(&pass, records, cells, i, medium, Vec3::zeros())
                    } else {
                        passes.acceleration(&pass, records, cells, i)
                    };
                });
            }
            Medium::Soil(s) => {
                if s.gradient_correction {
                    // From every particle's own volume, before the interface bodies' state is
                    // swapped in. A wall's matrix is never read (its pairs take the moving
                    // particle's), so walls keep the identity.
                    let mut corr = std::mem::take(&mut self.correction);
                    corr.resize(acc.len(), Mat3::identity());
                    let p = &self.scene.particles;
                    let (kernel, cells, pos, mass, rho, kind) = (
                        &self.scene.kernel,
                        &self.lists,
                        &p.pos,
                        &p.mass,
                        &p.rho,
                        &p.kind,
                    );
                    par_map(&mut corr, |i| {
                        if kind[i] == Kind::Wall {
                            Mat3::identity()
                        } else {
                            correction_matrix(kernel, pos, |j| mass[j] / rho[j], cells, i)
                        }
                    });
                    self.correction = corr;
                }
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
                let iface = !self.iface_slots.is_empty();
                if iface {
                    // Interface-coupled bodies: the pairs with walls and other bodies with the
                    // particles' own stress; then, for the pass, the medium's view of them is
                    // swapped into their fields (and back after it).
                    let mut own = std::mem::take(&mut self.iface_own);
                    own.resize(self.iface_slots.len(), (Vec3::zeros(), 0));
                    let (view, cells, slots) =
                        (self.soil_view(s, dt), &self.lists, &self.iface_slots);
                    let (kind, body) = (view.f.kind, &self.scene.particles.body);
                    par_map(&mut own, |k| {
                        let i = slots[k] as usize;
                        let (a, n) = soil_acceleration_over(&view, cells, i, |j| {
                            kind[j] != Kind::Medium && body[j] != body[i]
                        });
                        (a - view.f.gravity, n)
                    });
                    self.iface_own = own;
                    self.swap_interface_state();
                    let p = &self.scene.particles;
                    for &i in &self.iface_slots {
                        let i = i as usize;
                        if s.art_epsilon > 0.0 {
                            self.art[i] = artificial_stress(&p.stress[i], p.rho[i], s.art_epsilon);
                        }
                    }
                }
                let fast = self.soil_fast(s);
                if fast {
                    let p = &self.scene.particles;
                    let (pos, visc_vel, rho, mass, stress) =
                        (&p.pos, &self.visc_vel, &p.rho, &p.mass, &p.stress);
                    self.soil_momentum_in
                        .resize(p.len(), SoilMomentumIn::default());
                    par_map(&mut self.soil_momentum_in, |i| {
                        SoilMomentumIn::new(pos[i], visc_vel[i], rho[i], mass[i], &stress[i])
                    });
                }
                let (view, cells) = (self.soil_view(s, dt), &self.lists);
                let (pass, records) = (self.soil_pass(s), &self.soil_momentum_in);
                let passes = self.passes;
                let (body, iface_body) = (&self.scene.particles.body, &self.iface_body);
                par_zip2(&mut acc, &mut pairs, |i, a, n| {
                    let kind = view.f.kind;
                    (*a, *n) = if kind[i] == Kind::Wall {
                        (Vec3::zeros(), 0)
                    } else if Self::is_interface(kind, body, iface_body, i) {
                        let (a, n) =
                            soil_acceleration_over(&view, cells, i, |j| kind[j] == Kind::Medium);
                        (a - view.f.gravity, n)
                    } else if fast {
                        passes.soil_acceleration(&pass, records, cells, i)
                    } else {
                        soil_acceleration(&view, cells, i)
                    };
                });
                if iface {
                    self.swap_interface_state();
                }
            }
        }
        // An interface-coupled body particle gathered the force on its fluid-equivalent mass:
        // its acceleration with the body's real mass.
        let gravity = self.scene.gravity;
        for (&i, &(a_own, n_own)) in self.iface_slots.iter().zip(&self.iface_own) {
            let i = i as usize;
            let b = &self.scene.bodies.bodies[self.scene.particles.body[i] as usize];
            acc[i] = (acc[i] + a_own) / b.mass_ratio() + gravity;
            pairs[i] += n_own;
        }
        self.interactions += pairs.iter().map(|&n| n as u64).sum::<u64>();
        self.amax = par_max(acc.len(), |i| acc[i].norm());
        self.acc = acc;
        self.pairs = pairs;
    }
}
