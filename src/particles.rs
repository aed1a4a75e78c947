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
    /// A medium particle that left the domain under `numerics.lost_particles = "exclude"`:
    /// parked where it left, at rest, in no neighbour list, and neither moved nor updated by
    /// any stage.
    Lost = 3,
}

impl Kind {
    /// Whether the step moves the particle and updates its density (and stress): medium and
    /// body particles, not walls or excluded particles.
    #[inline]
    pub fn moves(self) -> bool {
        matches!(self, Kind::Medium | Kind::Body)
    }
}

/// One particle's attributes, while it is moved by [`Particles::reorder`].
#[derive(Clone, Copy)]
struct Record {
    id: u32,
    kind: Kind,
    material: u16,
    body: u32,
    pos: Vec3,
    vel: Vec3,
    rho: Real,
    mass: Real,
    pressure: Real,
    stress: Mat3,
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
    /// Pressure (Pa); for soil, `-tr(σ)/3`.
    pub pressure: Vec<Real>,
    /// Cauchy stress (Pa, tension positive); empty when the scene has no soil.
    pub stress: Vec<Mat3>,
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
        self.mass.push(mass);
        self.pressure.push(pressure);
    }

    /// Reorders every attribute in place so that new slot `k` holds old particle `order[k]`,
    /// by following the cycles of the permutation: no copy of the arrays is made, and a
    /// near-identity order (particles rarely change cell between steps) costs little.
    /// `done` is scratch, resized here.
    pub fn reorder(&mut self, order: &[u32], done: &mut Vec<bool>) {
        done.clear();
        done.resize(self.len(), false);
        let soil = !self.stress.is_empty();
        for start in 0..order.len() {
            if done[start] || order[start] as usize == start {
                continue;
            }
            let saved = self.take(start, soil);
            let mut k = start;
            loop {
                done[k] = true;
                let src = order[k] as usize;
                if src == start {
                    self.put(k, saved, soil);
                    break;
                }
                self.copy(k, src, soil);
                k = src;
            }
        }
    }

    fn take(&self, k: usize, soil: bool) -> Record {
        Record {
            id: self.id[k],
            kind: self.kind[k],
            material: self.material[k],
            body: self.body[k],
            pos: self.pos[k],
            vel: self.vel[k],
            rho: self.rho[k],
            mass: self.mass[k],
            pressure: self.pressure[k],
            stress: if soil { self.stress[k] } else { Mat3::zeros() },
        }
    }

    fn put(&mut self, k: usize, r: Record, soil: bool) {
        self.id[k] = r.id;
        self.kind[k] = r.kind;
        self.material[k] = r.material;
        self.body[k] = r.body;
        self.pos[k] = r.pos;
        self.vel[k] = r.vel;
        self.rho[k] = r.rho;
        self.mass[k] = r.mass;
        self.pressure[k] = r.pressure;
        if soil {
            self.stress[k] = r.stress;
        }
    }

    fn copy(&mut self, dst: usize, src: usize, soil: bool) {
        let r = self.take(src, soil);
        self.put(dst, r, soil);
    }

    /// Slot of each particle id: `slot[id] = k` (for writing in creation order).
    pub fn slots_by_id(&self) -> Vec<usize> {
        let mut slot = Vec::new();
        self.fill_slots(&mut slot);
        slot
    }

    /// [`Particles::slots_by_id`] into an existing vector.
    pub fn fill_slots(&self, slot: &mut Vec<usize>) {
        slot.resize(self.len(), 0);
        for (k, &id) in self.id.iter().enumerate() {
            slot[id as usize] = k;
        }
    }
}
