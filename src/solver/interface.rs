//! Stage 3b: the state the medium sees on the particles of interface-coupled bodies
//! (`rigid::variants::Coupling::Interface`).
//!
//! Each such body particle `b` takes the medium's pressure (water) or stress (soil)
//! extrapolated from its medium neighbours `f` as an Adami wall (Adami, Hu, Adams 2012,
//! J. Comput. Phys. 231, 7057-7075, eqs. 22-23):
//! `p_b = (Σ_f p_f W_bf + g·Σ_f ρ_f (x_b - x_f) W_bf) / Σ_f W_bf`, density from the water's
//! equation of state at `p_b`; for soil `σ_b = (Σ_f σ_f W_bf - I g·Σ_f ρ_f (x_b - x_f) W_bf)
//! / Σ_f W_bf` at the soil's reference density. Adami's moving wall adds its acceleration,
//! `g - a_b`; a body's acceleration is known only from the last step, and that lagged term
//! feeds the body's motion back into the pressure that drives it — an explicit added-mass
//! coupling, unstable for a body lighter than the medium it moves (Causin, Gerbeau, Nobile
//! 2005, Comput. Methods Appl. Mech. Eng. 194, 4506-4527). Measured with it: in `impact-x0` a sand
//! grain was thrown out of the domain at 1.58 s, and the floating box's roll grew faster.
//! Without it the pressure near an accelerating body is off by about `ρ a Δd`, which the
//! medium's own compression against the body corrects. Like a wall, a body never
//! pulls the medium (tension is cut to zero). The pressure is then continuous across the
//! interface, so the pair sums over a body's surface give `-∮ p n dA` whatever the body's own
//! density: a body at rest in a hydrostatic medium feels `ρ_m g V`.
//!
//! In the force pass (`passes`), a body particle's pairs with the medium use this state; its
//! pairs with walls and other bodies use its own compression (the seed's contact), and pairs
//! within its own body are left out (they cancel in every rigid sum). The body particles carry
//! the medium's reference mass `ρ_m Δd³`, so every pair term keeps Newton's third law; the
//! force they gather is divided by the body's real mass.

use super::{Medium, Solver};
use crate::math::{Mat3, Real};
use crate::neighbors::Neighbors;
use crate::parallel::par_map;
use crate::particles::Kind;
use crate::physics::walls_adami2012::WallSums;

/// What the medium sees of one interface-coupled body particle.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct InterfaceState {
    pub pressure: Real,
    pub rho: Real,
    /// Soil scenes only.
    pub stress: Mat3,
}

impl Solver {
    /// The slots of the interface-coupled body particles, for the order of the last sort.
    pub(super) fn index_interface(&mut self) {
        let p = &self.scene.particles;
        let iface = &self.iface_body;
        self.iface_slots.clear();
        if iface.iter().any(|&b| b) {
            self.iface_slots.extend((0..p.len() as u32).filter(|&i| {
                p.kind[i as usize] == Kind::Body && iface[p.body[i as usize] as usize]
            }));
        }
        self.iface_state
            .resize(self.iface_slots.len(), InterfaceState::default());
    }

    /// Whether slot `i` is a particle of an interface-coupled body.
    #[inline]
    pub(super) fn is_interface(kind: &[Kind], body: &[u32], iface: &[bool], i: usize) -> bool {
        kind[i] == Kind::Body && iface[body[i] as usize]
    }

    /// Stage 3b: [`InterfaceState`] of every interface-coupled body particle.
    pub(super) fn interface(&mut self) {
        if self.iface_slots.is_empty() {
            return;
        }
        let mut state = std::mem::take(&mut self.iface_state);
        self.interface_states(&self.lists, &mut state);
        self.iface_state = state;
    }

    fn interface_states(&self, cells: &impl Neighbors, out: &mut [InterfaceState]) {
        let p = &self.scene.particles;
        let (kernel, gravity, medium) = (self.scene.kernel, self.scene.gravity, self.medium);
        let (kind, pos, vel, rho, pr, stress) =
            (&p.kind, &p.pos, &p.vel, &p.rho, &p.pressure, &p.stress);
        let slots = &self.iface_slots;
        par_map(out, |k| {
            let i = slots[k] as usize;
            let mut s = WallSums::default();
            cells.for_each_neighbor(i, pos, |j, xij, r| {
                if kind[j] == Kind::Medium {
                    let w = kernel.w(r);
                    s.add(w, pr[j], rho[j], &xij, &vel[j]);
                    if let Medium::Soil(_) = medium {
                        s.add_stress(w, &stress[j]);
                    }
                }
            });
            match medium {
                Medium::Water(w) => {
                    let pressure = s.pressure(&gravity);
                    InterfaceState {
                        pressure,
                        rho: w.eos.density(pressure),
                        stress: Mat3::zeros(),
                    }
                }
                Medium::Soil(m) => {
                    let stress = s.stress(&gravity);
                    InterfaceState {
                        pressure: -stress.trace() / 3.0,
                        rho: m.rho0,
                        stress,
                    }
                }
            }
        });
    }
}
