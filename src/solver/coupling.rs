//! The body coupling: everything of the step that knows how bodies enter the medium's passes.
//!
//! Every body's particles carry a reference density (`RigidBody::pair_density`): the body's
//! own under the seed's coupling, the medium's under the interface coupling
//! (`rigid::variants::Coupling`). In water scenes their pressure and sound speed come from the
//! Tait equation of state with that reference density.
//!
//! Interface-coupled bodies (stage 3b and the force pass): each such body particle `b` takes the
//! medium's pressure (water) or stress (soil) extrapolated from its medium neighbours `f` as an
//! Adami wall (Adami, Hu, Adams 2012, J. Comput. Phys. 231, 7057-7075, eqs. 22-23):
//! `p_b = (Σ_f p_f W_bf + g·Σ_f ρ_f (x_b - x_f) W_bf) / Σ_f W_bf`, density from the water's
//! equation of state at `p_b`; for soil the stress of a linear fit of its neighbours' stress
//! evaluated at `x_b` (`soil::interface_stress_mls`, which falls back to Adami's tensor form
//! `σ_b = (Σ_f σ_f W_bf - I g·Σ_f ρ_f (x_b - x_f) W_bf) / Σ_f W_bf` along directions the
//! neighbours do not span), at the soil's reference density. Adami's moving wall adds its acceleration,
//! `g - a_b`; a body's acceleration is known only from the last step, and that lagged term feeds
//! the body's motion back into the pressure that drives it, an explicit added-mass coupling that
//! is unstable for a body lighter than the medium it moves (Causin, Gerbeau, Nobile 2005, Comput.
//! Methods Appl. Mech. Eng. 194, 4506-4527), so it is left out: the pressure near an
//! accelerating body is then off by about `ρ a Δd`, which the medium's own compression against
//! the body corrects. Like a wall, a body never pulls the medium (tension is cut to zero). The
//! pressure is then continuous across the interface, so the pair sums over a body's surface give
//! `-∮ p n dA` whatever the body's own density: a body at rest in a hydrostatic medium feels
//! `ρ_m g V`.
//!
//! In the force pass a body particle's pairs with the medium use this state; its pairs with
//! walls and other bodies use its own compression (the seed's contact), and pairs within its own
//! body are left out (they cancel in every rigid sum). The body particles carry the medium's
//! reference mass `ρ_m Δd³`, so every pair term keeps Newton's third law; the force they gather
//! is divided by the body's real mass ([`BodyCoupling::finish_force`]).

use crate::kernels::Kernel;
use crate::math::{Mat3, Real, Vec3};
use crate::neighbors::{Located, Neighbors, VerletLists};
use crate::parallel::par_map;
use crate::particles::{Kind, Particles};
use crate::physics::eos::Tait;
use crate::physics::fluid_rates::{water_acceleration_over, MomentumIn, WaterPass};
use crate::physics::gradient_correction_bonet_lok1999::CorrectedPairs;
use crate::physics::soil::interface_stress_mls::LinearStressFit;
use crate::physics::soil::rates::{soil_acceleration_over, SoilView};
use crate::physics::walls_adami2012::WallSums;
use crate::rigid::variants::Coupling;
use crate::rigid::Bodies;

use super::body_pair_correction::BodyPairCorrection;
use super::Medium;

/// What the medium sees of one interface-coupled body particle.
#[derive(Clone, Copy, Debug, Default)]
struct InterfaceState {
    pressure: Real,
    rho: Real,
    /// Soil scenes only.
    stress: Mat3,
}

/// The coupling's data: which bodies are interface-coupled, where their particles are, what
/// the medium sees of them, and each body's equation of state in water scenes.
pub(super) struct BodyCoupling {
    /// Per body: whether it is interface-coupled.
    interface: Vec<bool>,
    /// Slots of the interface-coupled bodies' particles after the last sort.
    slots: Vec<u32>,
    state: Vec<InterfaceState>,
    /// The force pass's sums of those particles' pairs with walls and other bodies.
    own: Vec<(Vec3, u32)>,
    /// Equation of state of each body's particles (water scenes): Tait with the reference
    /// density the body's particles carry.
    body_eos: Vec<Tait>,
    /// The gradient correction of the interface particles' pairs with the medium.
    correction: BodyPairCorrection,
}

impl BodyCoupling {
    /// `correct`: the interface particles' pairs with the medium take the gradient correction
    /// (`numerics.interface_correction`, unless the medium corrects every pair already).
    pub fn new(bodies: &Bodies, medium: &Medium, correct: bool) -> Self {
        let body_eos = match medium {
            Medium::Water(w) => bodies
                .bodies
                .iter()
                .map(|b| Tait {
                    rho0: b.pair_density,
                    ..w.eos
                })
                .collect(),
            Medium::Soil(_) => Vec::new(),
        };
        let interface: Vec<bool> = bodies
            .bodies
            .iter()
            .map(|b| b.variant.coupling == Coupling::Interface)
            .collect();
        let correct = correct && !medium.corrects_every_pair() && interface.iter().any(|&b| b);
        Self {
            interface,
            slots: Vec::new(),
            state: Vec::new(),
            own: Vec::new(),
            body_eos,
            correction: BodyPairCorrection::new(correct),
        }
    }

    /// The force pass, first: which particles take part in the corrected body-medium pairs and
    /// their matrices, from the volumes `volume(j)` at the positions `at`.
    pub fn update_correction<T: Located + Sync>(
        &mut self,
        p: &Particles,
        lists: &VerletLists,
        kernel_at: (&Kernel, &[T]),
        volume: impl Fn(usize) -> Real + Sync,
    ) {
        self.correction
            .update(p, &self.slots, lists, kernel_at, volume);
    }

    /// The pairs the force pass corrects for the interface bodies' sake.
    pub fn corrected_pairs(&self) -> CorrectedPairs<'_> {
        self.correction.pairs()
    }

    /// Whether medium particle `i` has corrected pairs with an interface body this step.
    #[inline]
    pub fn near_body(&self, i: usize) -> bool {
        self.correction.near_body(i)
    }

    /// Whether any body is interface-coupled.
    pub fn has_interface_bodies(&self) -> bool {
        self.interface.iter().any(|&b| b)
    }

    /// The slots of the interface-coupled body particles, for the order of the last sort.
    pub fn index(&mut self, p: &Particles) {
        let iface = &self.interface;
        self.slots.clear();
        if iface.iter().any(|&b| b) {
            self.slots.extend((0..p.len() as u32).filter(|&i| {
                p.kind[i as usize] == Kind::Body && iface[p.body[i as usize] as usize]
            }));
        }
        self.state
            .resize(self.slots.len(), InterfaceState::default());
    }

    /// The slots of the interface-coupled body particles.
    pub fn slots(&self) -> impl Iterator<Item = usize> + '_ {
        self.slots.iter().map(|&i| i as usize)
    }

    /// Whether slot `i` is a particle of an interface-coupled body.
    #[inline]
    pub fn is_interface(&self, p: &Particles, i: usize) -> bool {
        p.kind[i] == Kind::Body && self.interface[p.body[i] as usize]
    }

    /// Sound speed (m/s) of a particle of body `body` at density `rho` (water scenes).
    #[inline]
    pub fn body_sound_speed(&self, body: u32, rho: Real) -> Real {
        self.body_eos[body as usize].sound_speed(rho)
    }

    /// Pressure (Pa) of a particle of body `body` at density `rho` (water scenes).
    #[inline]
    pub fn body_pressure(&self, body: u32, rho: Real) -> Real {
        self.body_eos[body as usize].pressure(rho)
    }

    /// Stage 3b: what the medium sees of every interface-coupled body particle.
    pub fn extrapolate(
        &mut self,
        p: &Particles,
        lists: &VerletLists,
        (kernel, gravity): (Kernel, Vec3),
        medium: &Medium,
    ) {
        let (kind, pos, vel, rho, pr, stress) =
            (&p.kind, &p.pos, &p.vel, &p.rho, &p.pressure, &p.stress);
        let slots = &self.slots;
        par_map(&mut self.state, |k| {
            let i = slots[k] as usize;
            match medium {
                Medium::Water(w) => {
                    let mut s = WallSums::default();
                    lists.for_each_neighbor(i, pos, |j, xij, r| {
                        if kind[j] == Kind::Medium {
                            s.add(kernel.w(r), pr[j], rho[j], &xij, &vel[j]);
                        }
                    });
                    let pressure = s.pressure(&gravity);
                    InterfaceState {
                        pressure,
                        rho: w.eos.density(pressure),
                        stress: Mat3::zeros(),
                    }
                }
                Medium::Soil(m) => {
                    let mut fit = LinearStressFit::default();
                    lists.for_each_neighbor(i, pos, |j, xij, r| {
                        if kind[j] == Kind::Medium {
                            fit.add(kernel.w(r), rho[j], &xij, &stress[j]);
                        }
                    });
                    let stress = fit.stress(&gravity, kernel.h);
                    InterfaceState {
                        pressure: -stress.trace() / 3.0,
                        rho: m.rho0,
                        stress,
                    }
                }
            }
        });
    }

    /// Water's force pass, before its loop: the interface particles' pairs with walls and other
    /// bodies from their own state, then the medium's view of them put into their records.
    pub fn water_own_pairs(
        &mut self,
        pass: &WaterPass,
        records: &mut [MomentumIn],
        lists: &VerletLists,
        p: &Particles,
        eos: &Tait,
    ) {
        let (kind, body, slots) = (&p.kind, &p.body, &self.slots);
        self.own.resize(slots.len(), (Vec3::zeros(), 0));
        let shared = &*records;
        par_map(&mut self.own, |k| {
            let i = slots[k] as usize;
            let other = |j: usize| kind[j] != Kind::Medium && body[j] != body[i];
            water_acceleration_over(pass, shared, lists, i, other, Vec3::zeros())
        });
        for (&i, st) in self.slots.iter().zip(&self.state) {
            let r = &mut records[i as usize];
            r.rho = st.rho;
            r.p_rho2 = st.pressure / (st.rho * st.rho);
            r.sound = eos.sound_speed(st.rho);
        }
    }

    /// Water's force pass: an interface particle's pairs with the medium.
    #[inline]
    pub fn water_medium_pairs(
        &self,
        pass: &WaterPass,
        records: &[MomentumIn],
        lists: &VerletLists,
        kind: &[Kind],
        i: usize,
    ) -> (Vec3, u32) {
        let medium = |j: usize| kind[j] == Kind::Medium;
        water_acceleration_over(pass, records, lists, i, medium, Vec3::zeros())
    }

    /// Soil's force pass, before the medium's view is swapped in: the interface particles'
    /// pairs with walls and other bodies from their own stress.
    pub fn soil_own_pairs(&mut self, view: &SoilView, lists: &VerletLists, body: &[u32]) {
        let (kind, slots) = (view.f.kind, &self.slots);
        self.own.resize(slots.len(), (Vec3::zeros(), 0));
        par_map(&mut self.own, |k| {
            let i = slots[k] as usize;
            let (a, n) = soil_acceleration_over(view, lists, i, |j| {
                kind[j] != Kind::Medium && body[j] != body[i]
            });
            (a - view.f.gravity, n)
        });
    }

    /// Soil's force pass: an interface particle's pairs with the medium.
    #[inline]
    pub fn soil_medium_pairs(&self, view: &SoilView, lists: &VerletLists, i: usize) -> (Vec3, u32) {
        let kind = view.f.kind;
        let (a, n) = soil_acceleration_over(view, lists, i, |j| kind[j] == Kind::Medium);
        (a - view.f.gravity, n)
    }

    /// Exchanges the stress and density of the interface particles with what the medium sees of
    /// them (soil's passes read both from the particles' fields): once before soil's force loop,
    /// once after it.
    pub fn swap_state(&mut self, p: &mut Particles) {
        for (&i, st) in self.slots.iter().zip(self.state.iter_mut()) {
            let i = i as usize;
            std::mem::swap(&mut p.stress[i], &mut st.stress);
            std::mem::swap(&mut p.rho[i], &mut st.rho);
        }
    }

    /// After the force pass: an interface particle gathered the force on its fluid-equivalent
    /// mass; its acceleration with the body's real mass, with its own pairs and gravity added.
    pub fn finish_force(
        &self,
        acc: &mut [Vec3],
        pairs: &mut [u32],
        p: &Particles,
        bodies: &Bodies,
        gravity: Vec3,
    ) {
        for (&i, &(a_own, n_own)) in self.slots.iter().zip(&self.own) {
            let i = i as usize;
            let b = &bodies.bodies[p.body[i] as usize];
            acc[i] = b.real_acceleration(acc[i] + a_own) + gravity;
            pairs[i] += n_own;
        }
    }
}
