//! One rigid body and its PMS correction (the seed's eqs. 9-12 and the variants' changes).

use super::quaternion;
use super::variants::{Centre, Rotation, Variant};
use crate::math::{Mat3, Real, Vec3};
use crate::particles::Particles;
use nalgebra::UnitQuaternion;
use serde::{Deserialize, Serialize};

/// What of a body changes during a run (everything else follows from the scene): the state a
/// checkpoint stores.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BodyState {
    pub centre: Vec3,
    pub velocity: Vec3,
    pub omega: Vec3,
    pub orientation: UnitQuaternion<Real>,
    pub contact_force: Vec3,
}

/// A rigid body: its particles (by id), reference shape and rigid state.
#[derive(Clone, Debug)]
pub struct RigidBody {
    pub name: String,
    pub variant: Variant,
    /// Body density (kg/m³): the reference density its particles are computed with.
    pub density: Real,
    /// Ids of its particles, ascending (the fixed order of every body sum).
    pub ids: Vec<u32>,
    pub mass: Vec<Real>,
    pub total_mass: Real,
    /// Reference shape: particle positions relative to the initial centre.
    pub r_ref: Vec<Vec3>,
    /// Inertia tensor about the centre in the reference orientation (kg m²).
    pub inertia_ref: Mat3,
    /// Centre X (m), velocity V (m/s), angular velocity ω (rad/s), orientation q.
    pub centre: Vec3,
    pub velocity: Vec3,
    pub omega: Vec3,
    pub orientation: UnitQuaternion<Real>,
    pub centre0: Vec3,
    /// Net force the medium and walls exert on the body in the last step (N).
    pub contact_force: Vec3,
    x_start: Vec<Vec3>,
}

fn inertia(r: &[Vec3], m: &[Real]) -> Mat3 {
    r.iter().zip(m).fold(Mat3::zeros(), |acc, (r, &m)| {
        acc + (Mat3::identity() * r.norm_squared() - r * r.transpose()) * m
    })
}

impl RigidBody {
    /// A body from its particles' ids, positions and masses (ids ascending).
    pub fn new(
        name: &str,
        variant: Variant,
        density: Real,
        ids: Vec<u32>,
        pos: &[Vec3],
        mass: Vec<Real>,
    ) -> Self {
        let total_mass: Real = mass.iter().sum();
        let centre = pos
            .iter()
            .zip(&mass)
            .fold(Vec3::zeros(), |a, (x, &m)| a + x * m)
            / total_mass;
        let r_ref: Vec<Vec3> = pos.iter().map(|x| x - centre).collect();
        let inertia_ref = inertia(&r_ref, &mass);
        Self {
            name: name.into(),
            variant,
            density,
            x_start: pos.to_vec(),
            ids,
            mass,
            total_mass,
            r_ref,
            inertia_ref,
            centre,
            velocity: Vec3::zeros(),
            omega: Vec3::zeros(),
            orientation: UnitQuaternion::identity(),
            centre0: centre,
            contact_force: Vec3::zeros(),
        }
    }

    pub fn state(&self) -> BodyState {
        BodyState {
            centre: self.centre,
            velocity: self.velocity,
            omega: self.omega,
            orientation: self.orientation,
            contact_force: self.contact_force,
        }
    }

    pub fn restore(&mut self, s: &BodyState) {
        self.centre = s.centre;
        self.velocity = s.velocity;
        self.omega = s.omega;
        self.orientation = s.orientation;
        self.contact_force = s.contact_force;
    }

    /// Sets a rigid initial motion on the body's particles.
    pub fn set_motion(&mut self, p: &mut Particles, slot: &[usize], velocity: Vec3, omega: Vec3) {
        self.velocity = velocity;
        self.omega = omega;
        for &id in &self.ids {
            let s = slot[id as usize];
            p.vel[s] = velocity + omega.cross(&(p.pos[s] - self.centre));
        }
    }

    /// Remembers `x^t` of every particle.
    pub fn begin_step(&mut self, p: &Particles, slot: &[usize]) {
        for (k, &id) in self.ids.iter().enumerate() {
            self.x_start[k] = p.pos[slot[id as usize]];
        }
    }

    /// Replaces the provisional motion `x̂, v̂` of the particles by a rigid one.
    pub fn correct(
        &mut self,
        p: &mut Particles,
        slot: &[usize],
        acc: &[Vec3],
        gravity: &Vec3,
        dt: Real,
    ) {
        let n = self.ids.len();
        let slots: Vec<usize> = self.ids.iter().map(|&id| slot[id as usize]).collect();
        let x0 = self.centre;
        let m_mean = self.total_mass / n as Real;
        let mut force = Vec3::zeros();
        let mut torque = Vec3::zeros();
        for (k, &s) in slots.iter().enumerate() {
            let f = acc[s] * self.mass[k];
            force += f;
            torque += (self.x_start[k] - x0).cross(&f);
        }
        self.contact_force = force - gravity * self.total_mass;
        let v = self.variant;
        let (x1, vel) = if v.force_based {
            // Newton-Euler with the gyroscopic term: I ω̇ = τ - ω × (I ω).
            self.velocity += force / self.total_mass * dt;
            let r = quaternion::matrix(&self.orientation);
            let i_world = r * self.inertia_ref * r.transpose();
            let inv = i_world.try_inverse().unwrap_or_else(Mat3::zeros);
            self.omega += inv * (torque - self.omega.cross(&(i_world * self.omega))) * dt;
            (x0 + self.velocity * dt, self.velocity)
        } else {
            let x1 = match v.centre {
                // Seed eq. (9): X = (1/N) Σ x̂.
                Centre::PlainMean => {
                    slots.iter().fold(Vec3::zeros(), |a, &s| a + p.pos[s]) / n as Real
                }
                Centre::MassMean => {
                    slots
                        .iter()
                        .zip(&self.mass)
                        .fold(Vec3::zeros(), |a, (&s, &m)| a + p.pos[s] * m)
                        / self.total_mass
                }
                Centre::Momentum => {
                    x0 + slots
                        .iter()
                        .zip(&self.mass)
                        .fold(Vec3::zeros(), |a, (&s, &m)| a + p.vel[s] * m)
                        / self.total_mass
                        * dt
                }
            };
            // Seed eq. (10): ω = m I_G⁻¹ Σ x^G × v̂ (plain: one mean mass m; else each m_i).
            let weight = |k: usize| {
                if v.centre == Centre::PlainMean {
                    m_mean
                } else {
                    self.mass[k]
                }
            };
            let r: Vec<Vec3> = match v.rotation {
                Rotation::Linearised => self.x_start.iter().map(|x| x - x0).collect(),
                Rotation::Exact => {
                    let rot = quaternion::matrix(&self.orientation);
                    self.r_ref.iter().map(|r| rot * r).collect()
                }
            };
            let w: Vec<Real> = (0..n).map(weight).collect();
            let i_g = inertia(&r, &w);
            let l = (0..n).fold(Vec3::zeros(), |a, k| {
                a + r[k].cross(&p.vel[slots[k]]) * w[k]
            });
            self.omega = i_g
                .try_inverse()
                .map(|inv| inv * l)
                .unwrap_or_else(Vec3::zeros);
            (x1, (x1 - x0) / dt)
        };
        self.velocity = vel;
        let exact = v.force_based || v.rotation == Rotation::Exact;
        if exact {
            self.orientation = quaternion::advance(&self.orientation, &self.omega, dt);
        }
        let rot = quaternion::matrix(&self.orientation);
        for (k, &s) in slots.iter().enumerate() {
            if exact {
                let r = rot * self.r_ref[k];
                p.pos[s] = x1 + r;
                p.vel[s] = vel + self.omega.cross(&r);
            } else {
                // Seed eqs. (11)-(12): x = x^t + (X^{t+Δt} - X^t) + (ω × x^G) Δt; v = (x - x^t)/Δt.
                let xk =
                    self.x_start[k] + (x1 - x0) + self.omega.cross(&(self.x_start[k] - x0)) * dt;
                p.pos[s] = xk;
                p.vel[s] = (xk - self.x_start[k]) / dt;
            }
            if v.density_reset {
                p.rho[s] = self.density;
                p.pressure[s] = 0.0;
            }
        }
        self.centre = x1;
    }
}
