//! Particle storage: one array per attribute (structure of arrays), reordered by cell.

use crate::math::{Mat3, Real, Vec3};
use serde::{Deserialize, Serialize};

/// What a particle is. Walls are fixed dummy particles; bodies are moved by a rigid coupling.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[repr(u8)]
pub enum Kind {
    /// A particle of a medium (water or soil), moved by the SPH equations.
    Medium = 0,
    /// A fixed wall particle (Adami et al. 2012 dummy particle).
    Wall = 1,
    /// A particle of a rigid body.
    Body = 2,
}

/// All particles of a scene. Every attribute vector has the same length.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Particles {
    /// Stable identity (index in the initial creation order): output is written in this order.
    pub id: Vec<u32>,
    pub kind: Vec<Kind>,
    /// Index into the scene's material table.
    pub material: Vec<u16>,
    /// Index of the rigid body a `Kind::Body` particle belongs to (`u32::MAX` otherwise).
    pub body: Vec<u32>,
    /// Position (m).
    pub pos: Vec<Vec3>,
    /// Velocity (m/s).
    pub vel: Vec<Vec3>,
    /// Density (kg/m³).
    pub rho: Vec<Real>,
    /// Mass (kg).
    pub mass: Vec<Real>,
    /// Rate of density change Dρ/Dt (kg/m³/s) at the end of the last step.
    pub drho: Vec<Real>,
    /// Pressure (Pa); for soil, `-tr(σ)/3`.
    pub pressure: Vec<Real>,
    /// Cauchy stress (Pa, tension positive); empty when the scene has no soil.
    pub stress: Vec<Mat3>,
    /// Stress rate dσ/dt (Pa/s) at the end of the last step; empty when the scene has no soil.
    pub dstress: Vec<Mat3>,
}

impl Particles {
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Appends one particle at rest.
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        kind: Kind,
        material: u16,
        body: u32,
        pos: Vec3,
        rho: Real,
        mass: Real,
        pressure: Real,
    ) {
        self.id.push(self.pos.len() as u32);
        self.kind.push(kind);
        self.material.push(material);
        self.body.push(body);
        self.pos.push(pos);
        self.vel.push(Vec3::zeros());
        self.rho.push(rho);
        self.drho.push(0.0);
        self.mass.push(mass);
        self.pressure.push(pressure);
    }

    /// Reorders every attribute so that new slot `k` holds old particle `order[k]`.
    pub fn reorder(&mut self, order: &[usize]) {
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[usize]) {
            if v.is_empty() {
                return;
            }
            let permuted: Vec<T> = order.iter().map(|&k| v[k]).collect();
            *v = permuted;
        }
        apply(&mut self.id, order);
        apply(&mut self.kind, order);
        apply(&mut self.material, order);
        apply(&mut self.body, order);
        apply(&mut self.pos, order);
        apply(&mut self.vel, order);
        apply(&mut self.rho, order);
        apply(&mut self.drho, order);
        apply(&mut self.mass, order);
        apply(&mut self.pressure, order);
        apply(&mut self.stress, order);
        apply(&mut self.dstress, order);
    }

    /// Slot of each particle id: `slot[id] = k` (for writing in creation order).
    pub fn slots_by_id(&self) -> Vec<usize> {
        let mut slot = vec![0; self.len()];
        for (k, &id) in self.id.iter().enumerate() {
            slot[id as usize] = k;
        }
        slot
    }
}
