//! Soil's pair passes (stages 4 and 6, Bui et al. 2008): the force pass (seed eq. 8 with the
//! full stress) and the continuity pass (seed eq. 7) with the velocity gradient that drives the
//! Drucker-Prager stress update, in the form chosen at construction: the packed records (with
//! AVX2 where the CPU has it) or the reference form of `physics::soil::rates`, which alone has
//! artificial stress, Coulomb walls and the gradient correction.

use super::coupling::BodyCoupling;
#[cfg(target_arch = "x86_64")]
use super::pair_once;
use super::Scratch;
use crate::math::{Mat3, Real, Vec3};
use crate::neighbors::{HalfLists, VerletLists};
use crate::parallel::{par_map, par_zip2, par_zip3};
use crate::particles::{Kind, Particles};
use crate::physics::gradient_correction_bonet_lok1999::{
    correction_matrix, CorrectedPairs, PairCorrection, VolumeIn,
};
use crate::physics::models::SoilModel;
use crate::physics::pair_passes::PairPasses;
use crate::physics::soil::artificial_stress_monaghan2000::artificial_stress;
use crate::physics::soil::rates::{soil_acceleration, soil_continuity, SoilView};
use crate::physics::soil::rates_packed::{SoilContinuityIn, SoilMomentumIn, SoilPass};
use crate::physics::Fields;
use crate::scenario::Scene;

/// How the soil passes run.
#[derive(Clone, Copy, Debug)]
pub(in crate::solver) enum SoilForm {
    /// `physics::soil::rates`, over the particles' fields.
    Reference,
    /// `physics::soil::rates_packed` (or its AVX2 form) over packed records.
    Packed(PairPasses),
}

/// Soil's passes: the model, the form, and what they read besides the particles.
pub(in crate::solver) struct SoilPasses {
    pub model: SoilModel,
    pub form: SoilForm,
    /// The form chosen at construction (the tests may switch to the reference and back).
    #[cfg_attr(not(any(test, feature = "internals")), allow(dead_code))]
    chosen: SoilForm,
    momentum_in: Vec<SoilMomentumIn>,
    continuity_in: Vec<SoilContinuityIn>,
    /// Artificial stress `R_i` of each particle (empty when switched off).
    art: Vec<Mat3>,
    /// The pair-once force pass's pairs and the partners' sums (scenes without bodies,
    /// `once`).
    half: HalfLists,
    partner_acc: Vec<[Real; 4]>,
    /// The packed form's records for the gradient correction on every pair: the positions
    /// and volumes its matrices are summed from, and each particle's matrix for the pairs.
    volumes: Vec<VolumeIn>,
    corrections: Vec<PairCorrection>,
}

impl SoilPasses {
    /// The packed form, unless the model uses what only the reference form has (artificial
    /// stress) or the walls are Coulomb walls.
    pub fn new(model: SoilModel, form: PairPasses, coulomb: bool) -> Self {
        let reference = model.art_epsilon > 0.0 || coulomb;
        let form = if reference {
            SoilForm::Reference
        } else {
            SoilForm::Packed(form)
        };
        Self {
            model,
            form,
            chosen: form,
            momentum_in: Vec::new(),
            continuity_in: Vec::new(),
            art: Vec::new(),
            half: HalfLists::default(),
            partner_acc: Vec::new(),
            volumes: Vec::new(),
            corrections: Vec::new(),
        }
    }

    /// Runs the reference form (`reference`) or the form chosen at construction: the tests
    /// compare the two.
    #[cfg(any(test, feature = "internals"))]
    pub fn use_reference(&mut self, reference: bool) {
        self.form = if reference {
            SoilForm::Reference
        } else {
            self.chosen
        };
    }

    /// The packed form's AVX2 passes, if the force pass runs pair-once: without the gradient
    /// correction, in a scene without bodies (whose couplings take some pairs out of the
    /// medium's passes).
    fn once(&self, scene: &Scene) -> Option<PairPasses> {
        match self.form {
            SoilForm::Packed(f)
                if f.pair_once() && !self.model.gradient_correction && scene.bodies.is_empty() =>
            {
                Some(f)
            }
            _ => None,
        }
    }

    /// `"avx2, pair-once force"`, `"avx2"` or `"scalar"`.
    pub fn form_name(&self, scene: &Scene) -> &'static str {
        match self.form {
            _ if self.once(scene).is_some() => "avx2, pair-once force",
            SoilForm::Packed(f) => f.name(),
            SoilForm::Reference => "scalar",
        }
    }

    /// Stage 4's pass (`dt`: the step the accelerations will be applied over, which bounds the
    /// Coulomb walls' friction). An interface-coupled body particle's pairs with the medium see
    /// the medium's extrapolated state, swapped into its fields for the pass.
    pub fn force(
        &mut self,
        scene: &mut Scene,
        lists: &VerletLists,
        coupling: &mut BodyCoupling,
        scratch: &mut Scratch,
        dt: Real,
    ) {
        // Without bodies there is no coupling to prepare, and the packed form has neither the
        // gradient correction nor artificial stress.
        #[cfg(target_arch = "x86_64")]
        if let Some(f) = self.once(scene) {
            let p = &scene.particles;
            self.pack_momentum(p, &scratch.visc_vel);
            self.half.update(lists, &p.kind);
            let pass = self.pass(scene);
            let rates = (
                &mut self.partner_acc,
                &mut scratch.acc[..],
                &mut scratch.pairs[..],
            );
            pair_once::soil_force(
                f,
                &pass,
                &self.momentum_in,
                lists,
                &self.half,
                &p.kind,
                rates,
            );
            return;
        }
        if self.model.gradient_correction {
            // From every particle's own volume, before the interface bodies' state is swapped
            // in. A wall's matrix is never read (its pairs take the moving particle's).
            match self.form {
                SoilForm::Packed(f) => self.pair_corrections(f, scene, lists, scratch),
                SoilForm::Reference => correction_matrices(scene, lists, &mut scratch.correction),
            }
        }
        if self.model.art_epsilon > 0.0 {
            self.artificial_stresses(&scene.particles);
        }
        {
            let p = &scene.particles;
            let volume = |j: usize| p.mass[j] / p.rho[j];
            coupling.update_correction(p, lists, (&scene.kernel, &p.pos), volume);
        }
        let view = self.view(scene, scratch, dt);
        coupling.soil_own_pairs(&view, lists, &scene.particles.body);
        coupling.swap_state(&mut scene.particles);
        if self.model.art_epsilon > 0.0 {
            let p = &scene.particles;
            for i in coupling.slots() {
                self.art[i] = artificial_stress(&p.stress[i], p.rho[i], self.model.art_epsilon);
            }
        }
        if let SoilForm::Packed(_) = self.form {
            self.pack_momentum(&scene.particles, &scratch.visc_vel);
        }
        let Scratch {
            acc,
            pairs,
            visc_vel,
            correction,
            ..
        } = scratch;
        let view = self.view_of(scene, visc_vel, correction, dt);
        let (form, records, pass) = (self.form, &self.momentum_in, self.pass(scene));
        let corrected = self
            .model
            .gradient_correction
            .then_some(&self.corrections[..]);
        let (p, coupling_ref) = (&scene.particles, &*coupling);
        let body_view = match view.correction {
            CorrectedPairs::None => SoilView {
                correction: coupling_ref.corrected_pairs(),
                ..self.view_of(scene, visc_vel, correction, dt)
            },
            _ => self.view_of(scene, visc_vel, correction, dt),
        };
        par_zip2(acc, pairs, |i, a, n| {
            (*a, *n) = if view.f.kind[i] == Kind::Wall {
                (Vec3::zeros(), 0)
            } else if coupling_ref.is_interface(p, i) {
                coupling_ref.soil_medium_pairs(&body_view, lists, i)
            } else if coupling_ref.near_body(i) {
                soil_acceleration(&body_view, lists, i)
            } else {
                match form {
                    SoilForm::Packed(f) => f.soil_acceleration(&pass, records, corrected, lists, i),
                    SoilForm::Reference => soil_acceleration(&view, lists, i),
                }
            };
        });
        coupling.swap_state(&mut scene.particles);
    }

    /// The packed form's Bonet & Lok matrices into `scratch.correction` (the identity for
    /// walls, as `correction_matrices`), and their records for the force pass.
    fn pair_corrections(
        &mut self,
        form: PairPasses,
        scene: &Scene,
        lists: &VerletLists,
        scratch: &mut Scratch,
    ) {
        let p = &scene.particles;
        let (pos, mass, rho, kind) = (&p.pos, &p.mass, &p.rho, &p.kind);
        self.volumes.resize(p.len(), VolumeIn::default());
        par_map(&mut self.volumes, |i| VolumeIn {
            pos: pos[i],
            volume: mass[i] / rho[i],
        });
        let (volumes, kernel) = (&self.volumes, &scene.kernel);
        scratch.correction.resize(p.len(), Mat3::identity());
        par_map(&mut scratch.correction, |i| {
            if kind[i] == Kind::Wall {
                Mat3::identity()
            } else {
                form.correction_matrix(kernel, volumes, lists, i)
            }
        });
        let matrix = &scratch.correction;
        self.corrections.resize(p.len(), PairCorrection::default());
        par_map(&mut self.corrections, |i| {
            PairCorrection::new(&matrix[i], kind[i] == Kind::Wall)
        });
    }

    fn artificial_stresses(&mut self, p: &Particles) {
        self.art.resize(p.len(), Mat3::zeros());
        let (stress, rho, kind, eps) = (&p.stress, &p.rho, &p.kind, self.model.art_epsilon);
        par_map(&mut self.art, |i| {
            if kind[i] != Kind::Wall {
                artificial_stress(&stress[i], rho[i], eps)
            } else {
                Mat3::zeros()
            }
        });
    }

    fn pack_momentum(&mut self, p: &Particles, visc_vel: &[Vec3]) {
        let (pos, rho, mass, stress) = (&p.pos, &p.rho, &p.mass, &p.stress);
        self.momentum_in.resize(p.len(), SoilMomentumIn::default());
        par_map(&mut self.momentum_in, |i| {
            SoilMomentumIn::new(pos[i], visc_vel[i], rho[i], mass[i], &stress[i])
        });
    }

    fn pass(&self, scene: &Scene) -> SoilPass {
        SoilPass {
            kernel: scene.kernel,
            gravity: scene.gravity,
            soil: self.model,
        }
    }

    fn view<'a>(&'a self, scene: &'a Scene, scratch: &'a Scratch, dt: Real) -> SoilView<'a> {
        self.view_of(scene, &scratch.visc_vel, &scratch.correction, dt)
    }

    fn view_of<'a>(
        &'a self,
        scene: &'a Scene,
        visc_vel: &'a [Vec3],
        correction: &'a [Mat3],
        dt: Real,
    ) -> SoilView<'a> {
        let p = &scene.particles;
        SoilView {
            f: fields(scene, visc_vel),
            soil: self.model,
            w_dx: scene.kernel.w(scene.dx),
            stress: &p.stress,
            art: &self.art,
            wall_friction: scene.wall_friction.map(|mu| (mu, dt)),
            wall_face: &scene.wall_face,
            id: &p.id,
            correction: if self.model.gradient_correction {
                CorrectedPairs::All(correction)
            } else {
                CorrectedPairs::None
            },
        }
    }

    /// Stage 6's pass: `Dρ/Dt` of every moving particle into `scratch.drho`, and its stress
    /// advanced in place over `dt` by the Drucker-Prager rate and returned to the yield surface
    /// (no neighbour reads the stress in this pass), with the pressure `-tr σ / 3`.
    pub fn continuity(
        &mut self,
        scene: &mut Scene,
        lists: &VerletLists,
        scratch: &mut Scratch,
        dt: Real,
    ) {
        if let SoilForm::Packed(_) = self.form {
            self.pack_continuity(&scene.particles, &scratch.visc_vel);
        }
        // The stress and pressure are written here and read by no neighbour: take them out so
        // that the shared read-only view of the other fields can be borrowed.
        let mut stress = std::mem::take(&mut scene.particles.stress);
        let mut pressure = std::mem::take(&mut scene.particles.pressure);
        let fields = fields(scene, &scratch.visc_vel);
        let (pass, records, form, dp) = (
            self.pass(scene),
            &self.continuity_in,
            self.form,
            self.model.dp,
        );
        par_zip3(
            &mut scratch.drho,
            &mut stress,
            &mut pressure,
            |i, d, sigma, pr| {
                if fields.kind[i].moves() {
                    let (rate, l) = match form {
                        SoilForm::Packed(f) => f.soil_continuity(&pass, records, lists, i),
                        SoilForm::Reference => soil_continuity(&fields, lists, i),
                    };
                    *d = rate;
                    *sigma = dp.return_map(&(*sigma + dp.stress_rate(sigma, &l) * dt));
                    *pr = -sigma.trace() / 3.0;
                } else {
                    *d = 0.0;
                }
            },
        );
        scene.particles.stress = stress;
        scene.particles.pressure = pressure;
    }

    fn pack_continuity(&mut self, p: &Particles, visc_vel: &[Vec3]) {
        let (kind, pos, vel, mass, rho) = (&p.kind, &p.pos, &p.vel, &p.mass, &p.rho);
        self.continuity_in
            .resize(p.len(), SoilContinuityIn::default());
        par_map(&mut self.continuity_in, |i| SoilContinuityIn {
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
}

/// The fields a soil pass reads. Walls always show a ghost velocity: no-slip walls `-ṽ`,
/// free-slip and Coulomb walls `ṽ` mirrored in the wall's plane (on a Coulomb wall the pass
/// replaces the pairs' shear by friction).
fn fields<'a>(scene: &'a Scene, visc_vel: &'a [Vec3]) -> Fields<'a> {
    let p = &scene.particles;
    Fields {
        kernel: scene.kernel,
        gravity: scene.gravity,
        wall_ghosts: true,
        kind: &p.kind,
        pos: &p.pos,
        vel: &p.vel,
        visc_vel,
        rho: &p.rho,
        mass: &p.mass,
    }
}

/// Bonet & Lok (1999) matrices of every non-wall particle from its neighbours' volumes.
fn correction_matrices(scene: &Scene, lists: &VerletLists, corr: &mut Vec<Mat3>) {
    let p = &scene.particles;
    corr.resize(p.len(), Mat3::identity());
    let (kernel, pos, mass, rho, kind) = (&scene.kernel, &p.pos, &p.mass, &p.rho, &p.kind);
    par_map(corr, |i| {
        if kind[i] == Kind::Wall {
            Mat3::identity()
        } else {
            correction_matrix(kernel, pos, |j| mass[j] / rho[j], lists, i)
        }
    });
}
