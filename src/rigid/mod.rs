//! Rigid bodies: the one narrow seam between the SPH core and the bodies. The solver computes
//! a body's particles as particles of the medium with the body's own density for one step
//! (the seed's PMS, after Koshizuka, Nobe, Oka 1998); then [`Bodies::correct`] recovers and
//! imposes a rigid motion. A scene without bodies has an empty [`Bodies`], which costs nothing.
//!
//! Each variant changes one idea of the seed's eqs. (9)-(12) (see `variants.rs`), so that the
//! sinking drift can be attributed term by term.

pub mod body;
pub mod measure;
pub mod quaternion;
pub mod variants;

pub use body::{BodyState, RigidBody};
pub use variants::Variant;

use crate::math::{Real, Vec3};
use crate::particles::Particles;

/// All rigid bodies of a scene.
#[derive(Clone, Debug, Default)]
pub struct Bodies {
    pub bodies: Vec<RigidBody>,
}

impl Bodies {
    pub fn is_empty(&self) -> bool {
        self.bodies.is_empty()
    }

    /// Before the step: remember where each body's particles are (`x^t`).
    pub fn begin_step(&mut self, p: &Particles, slot: &[usize]) {
        for b in &mut self.bodies {
            b.begin_step(p, slot);
        }
    }

    /// After the step: replace the provisional motion of the body particles by a rigid one.
    /// `acc` are the particles' accelerations of the force pass (for the force-based variant).
    /// `before_continuity` selects the bodies whose variant corrects before the continuity
    /// pass (`rigid_continuity`) or the others, after it.
    pub fn correct(
        &mut self,
        p: &mut Particles,
        slot: &[usize],
        acc: &[Vec3],
        gravity: &Vec3,
        dt: Real,
        before_continuity: bool,
    ) {
        for b in self
            .bodies
            .iter_mut()
            .filter(|b| b.variant.rigid_continuity == before_continuity)
        {
            b.correct(p, slot, acc, gravity, dt);
        }
    }
}
