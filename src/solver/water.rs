//! Water's pair passes (stages 4 and 6): the force pass (seed eq. 8 with `σ = -p I`,
//! `physics::fluid_rates`) and the continuity pass (seed eq. 7), each over packed records filled
//! right before it, in the form chosen at construction.

use super::coupling::BodyCoupling;
#[cfg(target_arch = "x86_64")]
use super::pair_once;
use super::Scratch;
use crate::math::{Mat3, Real};
use crate::neighbors::{HalfLists, VerletLists};
use crate::parallel::{par_map, par_zip2};
use crate::particles::{Kind, Particles};
use crate::physics::fluid_rates::{water_acceleration, ContinuityIn, MomentumIn, WaterPass};
use crate::physics::gradient_correction_bonet_lok1999::{CorrectedPairs, PairCorrection, VolumeIn};
use crate::physics::models::WaterModel;
use crate::physics::pair_passes::PairPasses;
use crate::scenario::schema::Slip;
use crate::scenario::Scene;

/// Water's passes: the model, the forms, and the records they read.
pub(in crate::solver) struct WaterPasses {
    pub model: WaterModel,
    /// The passes' form (the CPU's).
    form: PairPasses,
    momentum_in: Vec<MomentumIn>,
    continuity_in: Vec<ContinuityIn>,
    /// The pair-once passes' pairs and the partners' sums (scenes without bodies, `once`).
    half: HalfLists,
    partner_acc: Vec<[Real; 4]>,
    partner_drho: Vec<Real>,
    /// The gradient correction's records: the positions and volumes its matrices are summed
    /// from, and each particle's matrix for the force pass's pairs.
    volumes: Vec<VolumeIn>,
    corrections: Vec<PairCorrection>,
}

impl WaterPasses {
    pub fn new(model: WaterModel, form: PairPasses) -> Self {
        Self {
            model,
            form,
            momentum_in: Vec::new(),
            continuity_in: Vec::new(),
            half: HalfLists::default(),
            partner_acc: Vec::new(),
            partner_drho: Vec::new(),
            volumes: Vec::new(),
            corrections: Vec::new(),
        }
    }

    /// `"avx2 pair-once"`, `"avx2"` or `"scalar"`.
    pub fn form_name(&self, scene: &Scene) -> &'static str {
        if self.once(scene) {
            "avx2 pair-once"
        } else {
            self.form.name()
        }
    }

    /// Whether the passes run pair-once: the AVX2 form, without the gradient correction, in a
    /// scene without bodies (whose couplings take some pairs out of the medium's passes).
    fn once(&self, scene: &Scene) -> bool {
        cfg!(target_arch = "x86_64")
            && self.form.pair_once()
            && !self.model.gradient_correction
            && scene.bodies.is_empty()
    }

    fn pass<'a>(&self, scene: &Scene, correction: &'a [Mat3]) -> WaterPass<'a> {
        WaterPass {
            kernel: scene.kernel,
            gravity: scene.gravity,
            water: self.model,
            wall_ghosts: scene.slip != Slip::FreeSlip,
            correction: if self.model.gradient_correction {
                CorrectedPairs::All(correction)
            } else {
                CorrectedPairs::None
            },
        }
    }

    /// Stage 4's pass: the acceleration and in-support neighbour count of every particle
    /// (zero for walls); an interface-coupled body particle's pairs with the medium only (its
    /// other pairs are the coupling's, `BodyCoupling::water_own_pairs`). The pairs of those
    /// particles with the medium take the coupling's gradient correction, so a medium particle
    /// with one in its list runs the scalar form.
    pub fn force(
        &mut self,
        scene: &Scene,
        lists: &VerletLists,
        coupling: &mut BodyCoupling,
        scratch: &mut Scratch,
    ) {
        let p = &scene.particles;
        self.pack_momentum(p, coupling, scratch);
        if self.model.gradient_correction {
            self.correction_matrices(scene, lists, scratch);
        }
        let records = &self.momentum_in;
        let volume = |j: usize| records[j].mass / records[j].rho;
        coupling.update_correction(p, lists, (&scene.kernel, records), volume);
        let Scratch {
            acc,
            pairs,
            correction,
            ..
        } = scratch;
        let pass = self.pass(scene, correction);
        #[cfg(target_arch = "x86_64")]
        if self.once(scene) {
            let (records, form) = (&self.momentum_in, self.form);
            self.half.update(lists, &p.kind);
            let rates = (&mut self.partner_acc, &mut acc[..], &mut pairs[..]);
            return pair_once::water_force(form, &pass, records, lists, &self.half, &p.kind, rates);
        }
        coupling.water_own_pairs(&pass, &mut self.momentum_in, lists, p, &self.model.eos);
        let (records, form, kind) = (&self.momentum_in, self.form, &p.kind);
        let corrected = self
            .model
            .gradient_correction
            .then_some(&self.corrections[..]);
        let coupling = &*coupling;
        let body_pass = match pass.correction {
            CorrectedPairs::None => WaterPass {
                correction: coupling.corrected_pairs(),
                ..pass
            },
            _ => pass,
        };
        par_zip2(acc, pairs, |i, a, n| {
            (*a, *n) = if records[i].wall > 0.0 {
                (crate::math::Vec3::zeros(), 0)
            } else if coupling.is_interface(p, i) {
                coupling.water_medium_pairs(&body_pass, records, lists, kind, i)
            } else if coupling.near_body(i) {
                water_acceleration(&body_pass, records, lists, i)
            } else {
                form.acceleration(&pass, records, corrected, lists, i)
            };
        });
    }

    /// The force pass's records: each particle's position, viscosity velocity, density, mass,
    /// `p/ρ²` and sound speed (a body particle's from its body's equation of state).
    fn pack_momentum(&mut self, p: &Particles, coupling: &BodyCoupling, scratch: &Scratch) {
        let (kind, pos, rho, pressure, mass) = (&p.kind, &p.pos, &p.rho, &p.pressure, &p.mass);
        let (visc_vel, eos) = (&scratch.visc_vel, &self.model.eos);
        self.momentum_in.resize(p.len(), MomentumIn::default());
        par_map(&mut self.momentum_in, |i| MomentumIn {
            pos: pos[i],
            visc_vel: visc_vel[i],
            rho: rho[i],
            mass: mass[i],
            p_rho2: pressure[i] / (rho[i] * rho[i]),
            sound: match kind[i] {
                Kind::Body => coupling.body_sound_speed(p.body[i], rho[i]),
                _ => eos.sound_speed(rho[i]),
            },
            wall: (kind[i] == Kind::Wall) as u8 as Real,
        });
    }

    /// Bonet & Lok (1999) matrices of every moving particle, from the records' volumes (walls
    /// keep the identity), and their records for the force pass's pairs.
    fn correction_matrices(&mut self, scene: &Scene, lists: &VerletLists, scratch: &mut Scratch) {
        let records = &self.momentum_in;
        self.volumes.resize(records.len(), VolumeIn::default());
        par_map(&mut self.volumes, |i| VolumeIn {
            pos: records[i].pos,
            volume: records[i].mass / records[i].rho,
        });
        let mut corr = std::mem::take(&mut scratch.correction);
        corr.resize(scratch.acc.len(), Mat3::identity());
        let (kernel, volumes, form) = (&scene.kernel, &self.volumes, self.form);
        par_map(&mut corr, |i| {
            if records[i].wall == 0.0 {
                form.correction_matrix(kernel, volumes, lists, i)
            } else {
                Mat3::identity()
            }
        });
        self.corrections
            .resize(records.len(), PairCorrection::default());
        par_map(&mut self.corrections, |i| {
            PairCorrection::new(&corr[i], records[i].wall > 0.0)
        });
        scratch.correction = corr;
    }

    /// Stage 6's pass: `Dρ/Dt` of every moving particle (0 for the others) into `scratch.drho`.
    pub fn continuity(&mut self, scene: &Scene, lists: &VerletLists, scratch: &mut Scratch) {
        let p = &scene.particles;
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
        let pass = self.pass(scene, &scratch.correction);
        #[cfg(target_arch = "x86_64")]
        if self.once(scene) {
            let (records, form) = (&self.continuity_in, self.form);
            self.half.update(lists, kind);
            let rates = (&mut self.partner_drho, &mut scratch.drho[..]);
            return pair_once::water_continuity(
                form, &pass, records, lists, &self.half, kind, rates,
            );
        }
        let (records, form) = (&self.continuity_in, self.form);
        par_map(&mut scratch.drho, |i| {
            if !kind[i].moves() {
                0.0
            } else {
                form.continuity(&pass, records, lists, i)
            }
        });
    }
}
