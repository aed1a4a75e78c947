//! One rigid body and its PMS correction (the seed's eqs. 9-12 and the variants' changes).
//!
//! The exact rotations carry the angular momentum `L` about the centre in the world frame and
//! take `ω = I(q)⁻¹ L` with the inertia of the orientation `ω` is used at: the orientation
//! advances by the implicit midpoint rule `q' = exp(ω_½ Δt) q`, `ω_½ = I(q_½)⁻¹ L`,
//! `q_½ = exp(ω_½ Δt/2) q` (a fixed number of fixed-point sweeps), and the particles leave the
//! step with `ω' = I(q')⁻¹ L`, so that their own `Σ m r × v` is `L` again. A torque-free body
//! keeps `L` to round-off and its energy `L·I⁻¹L/2` without drift (the rule is symmetric in
//! time); setting `ω` from the old orientation's inertia instead turns `L` with the body
//! (`L' = I(t+Δt) I(t)⁻¹ L`).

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
    pub angular_momentum: Vec3,
}

/// A rigid body: its particles (by id), reference shape and rigid state.
#[derive(Clone, Debug)]
pub struct RigidBody {
    pub name: String,
    pub variant: Variant,
    /// Body density (kg/m³): its particles' real masses are `density` × their volume.
    pub density: Real,
    /// Reference density its particles carry in the SPH passes (kg/m³): the body's own under
    /// the seed's coupling, the medium's under the interface coupling.
    pub pair_density: Real,
    /// Ids of its particles, ascending (the fixed order of every body sum).
    pub ids: Vec<u32>,
    pub mass: Vec<Real>,
    pub total_mass: Real,
    /// Reference shape: particle positions relative to the initial centre.
    pub r_ref: Vec<Vec3>,
    /// Inertia tensor about the centre in the reference orientation (kg m²), with the weights
    /// of the variant's eq. (10) (each particle's mass, or their mean for the plain centre).
    pub inertia_ref: Mat3,
    inertia_ref_inv: Mat3,
    /// Centre X (m), velocity V (m/s), angular velocity ω (rad/s), orientation q.
    pub centre: Vec3,
    pub velocity: Vec3,
    pub omega: Vec3,
    pub orientation: UnitQuaternion<Real>,
    pub centre0: Vec3,
    /// Net force the medium and walls exert on the body in the last step (N).
    pub contact_force: Vec3,
    /// Held in place: the correction keeps the body where it is (the force is still summed).
    pub held: bool,
    /// Angular momentum about the centre, world frame (kg m²/s).
    pub angular_momentum: Vec3,
    x_start: Vec<Vec3>,
}

fn inertia(r: &[Vec3], m: &[Real]) -> Mat3 {
    r.iter().zip(m).fold(Mat3::zeros(), |acc, (r, &m)| {
        acc + (Mat3::identity() * r.norm_squared() - r * r.transpose()) * m
    })
}

impl RigidBody {
    /// A body from its particles' ids, positions and real masses (ids ascending);
    /// `pair_density`: the reference density of its particles in the passes.
    pub fn new(
        name: &str,
        variant: Variant,
        (density, pair_density): (Real, Real),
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
        let weights = if variant.centre == Centre::PlainMean {
            vec![total_mass / mass.len().max(1) as Real; mass.len()]
        } else {
            mass.clone()
        };
        let inertia_ref = inertia(&r_ref, &weights);
        Self {
            name: name.into(),
            variant,
            density,
            pair_density,
            inertia_ref_inv: inertia_ref.try_inverse().unwrap_or_else(Mat3::zeros),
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
            held: false,
            angular_momentum: Vec3::zeros(),
        }
    }

    /// Real mass over the mass its particles carry in the passes.
    pub fn mass_ratio(&self) -> Real {
        self.density / self.pair_density
    }

    /// The real mass (kg) of a particle of this body that carries `pass_mass` in the passes.
    pub fn real_mass(&self, pass_mass: Real) -> Real {
        pass_mass * self.mass_ratio()
    }

    /// The density (kg/m³) in the body's own units of a particle of this body whose density in
    /// the passes is `pass_rho`.
    pub fn real_density(&self, pass_rho: Real) -> Real {
        pass_rho * self.mass_ratio()
    }

    /// The acceleration (m/s²) of a particle of this body from the force per mass `a` it
    /// gathered in the passes on the mass it carries there.
    pub fn real_acceleration(&self, a: Vec3) -> Vec3 {
        a / self.mass_ratio()
    }

    /// Inertia tensor about the centre at orientation `q`, and its inverse.
    fn inertia_at(&self, q: &UnitQuaternion<Real>) -> (Mat3, Mat3) {
        let r = quaternion::matrix(q);
        (
            r * self.inertia_ref * r.transpose(),
            r * self.inertia_ref_inv * r.transpose(),
        )
    }

    /// The orientation after `dt` and the angular velocity there, for angular momentum `l`
    /// (implicit midpoint rule, see the module doc).
    fn rotate(&self, l: &Vec3, dt: Real) -> (UnitQuaternion<Real>, Vec3) {
        let q0 = self.orientation;
        let mut w = self.inertia_at(&q0).1 * l;
        for _ in 0..4 {
            let half = quaternion::advance(&q0, &w, 0.5 * dt);
            w = self.inertia_at(&half).1 * l;
        }
        let q1 = quaternion::advance(&q0, &w, dt);
        (q1, self.inertia_at(&q1).1 * l)
    }

    pub fn state(&self) -> BodyState {
        BodyState {
            centre: self.centre,
            velocity: self.velocity,
            omega: self.omega,
            orientation: self.orientation,
            contact_force: self.contact_force,
            angular_momentum: self.angular_momentum,
        }
    }

    pub fn restore(&mut self, s: &BodyState) {
        self.centre = s.centre;
        self.velocity = s.velocity;
        self.omega = s.omega;
        self.orientation = s.orientation;
        self.contact_force = s.contact_force;
        self.angular_momentum = s.angular_momentum;
    }

    /// Sets a rigid initial motion on the body's particles.
    pub fn set_motion(&mut self, p: &mut Particles, slot: &[usize], velocity: Vec3, omega: Vec3) {
        self.velocity = velocity;
        self.omega = omega;
        self.angular_momentum = self.inertia_at(&self.orientation).0 * omega;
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

    /// Replaces the provisional motion `x̂, v̂` of the particles by a rigid one (`acc`: the
    /// particles' accelerations with the body's real masses). Each idea of the variant table
    /// (`docs/method.md`, "The PMS variants") is one function below: the centre (eq. 9,
    /// [`Self::centre_plain_mean`], [`Self::centre_mass_mean`], [`Self::centre_momentum`]), the
    /// rotation (eq. 10, [`Self::angular_momentum`]; exact: [`Self::rotate`]), the force-based
    /// motion ([`Self::newton_euler`]), the placement (eqs. 11-12, [`Self::place_linearised`],
    /// [`Self::place_exact`]) and the density reset ([`Self::reset_density`]); when the
    /// correction runs (`rigid_continuity`) is the solver's choice of stage.
    pub fn correct(
        &mut self,
        p: &mut Particles,
        slot: &[usize],
        acc: &[Vec3],
        gravity: &Vec3,
        dt: Real,
    ) {
        let slots: Vec<usize> = self.ids.iter().map(|&id| slot[id as usize]).collect();
        let x0 = self.centre;
        let (force, torque) = self.force_and_torque(&slots, acc, &x0);
        self.contact_force = force - gravity * self.total_mass;
        let v = self.variant;
        let exact = v.force_based || v.rotation == Rotation::Exact;
        let (x1, vel) = if self.held {
            self.hold(&x0)
        } else if v.force_based {
            self.newton_euler(&force, &torque, &x0, dt)
        } else {
            self.provisional_motion(p, &slots, &x0, dt, exact)
        };
        self.velocity = vel;
        if exact && !self.held {
            (self.orientation, self.omega) = self.rotate(&self.angular_momentum, dt);
        }
        if exact {
            self.place_exact(p, &slots, &x1, &vel);
        } else {
            self.place_linearised(p, &slots, &x0, &x1, dt);
        }
        if v.density_reset {
            self.reset_density(p, &slots);
        }
        self.centre = x1;
    }

    /// The net force and the torque about `x0` of the particles' accelerations times their
    /// real masses, at the positions `x^t`.
    fn force_and_torque(&self, slots: &[usize], acc: &[Vec3], x0: &Vec3) -> (Vec3, Vec3) {
        let mut force = Vec3::zeros();
        let mut torque = Vec3::zeros();
        for (k, &s) in slots.iter().enumerate() {
            let f = acc[s] * self.mass[k];
            force += f;
            torque += (self.x_start[k] - x0).cross(&f);
        }
        (force, torque)
    }

    /// A held body stays where it is, at rest.
    fn hold(&mut self, x0: &Vec3) -> (Vec3, Vec3) {
        self.angular_momentum = Vec3::zeros();
        self.omega = Vec3::zeros();
        (*x0, Vec3::zeros())
    }

    /// `newton-euler`: `V += F/M Δt`, `L += τ Δt` (world frame; the gyroscopic term of Euler's
    /// equation is the turning of `I(q)` in `ω = I(q)⁻¹ L`), `X += V Δt`.
    fn newton_euler(&mut self, force: &Vec3, torque: &Vec3, x0: &Vec3, dt: Real) -> (Vec3, Vec3) {
        self.velocity += force / self.total_mass * dt;
        self.angular_momentum += torque * dt;
        (x0 + self.velocity * dt, self.velocity)
    }

    /// The seed's PMS: the rigid motion recovered from the provisional particles, the centre by
    /// the variant's eq. (9) and the angular momentum by eq. (10) (and, linearised, `ω` from it).
    fn provisional_motion(
        &mut self,
        p: &Particles,
        slots: &[usize],
        x0: &Vec3,
        dt: Real,
        exact: bool,
    ) -> (Vec3, Vec3) {
        let x1 = match self.variant.centre {
            Centre::PlainMean => self.centre_plain_mean(p, slots),
            Centre::MassMean => self.centre_mass_mean(p, slots),
            Centre::Momentum => self.centre_momentum(p, slots, x0, dt),
        };
        let (r, w) = self.lever_arms_and_weights(x0);
        let l = self.angular_momentum(p, slots, &r, &w);
        self.angular_momentum = l;
        if !exact {
            self.omega = inertia(&r, &w)
                .try_inverse()
                .map(|inv| inv * l)
                .unwrap_or_else(Vec3::zeros);
        }
        (x1, (x1 - x0) / dt)
    }

    /// Seed eq. (9): `X = (1/N) Σ x̂`.
    fn centre_plain_mean(&self, p: &Particles, slots: &[usize]) -> Vec3 {
        slots.iter().fold(Vec3::zeros(), |a, &s| a + p.pos[s]) / slots.len() as Real
    }

    /// `mass-weighted`: `X = Σ m x̂ / M`.
    fn centre_mass_mean(&self, p: &Particles, slots: &[usize]) -> Vec3 {
        slots
            .iter()
            .zip(&self.mass)
            .fold(Vec3::zeros(), |a, (&s, &m)| a + p.pos[s] * m)
            / self.total_mass
    }

    /// `momentum-centre`: `X = X^t + (Σ m v̂ / M) Δt`.
    fn centre_momentum(&self, p: &Particles, slots: &[usize], x0: &Vec3, dt: Real) -> Vec3 {
        x0 + slots
            .iter()
            .zip(&self.mass)
            .fold(Vec3::zeros(), |a, (&s, &m)| a + p.vel[s] * m)
            / self.total_mass
            * dt
    }

    /// The lever arms `x^G` of eq. (10) (linearised: `x^t - X^t`; exact: the reference shape
    /// turned by `q`) and the weights (plain centre: one mean mass; else each particle's).
    fn lever_arms_and_weights(&self, x0: &Vec3) -> (Vec<Vec3>, Vec<Real>) {
        let n = self.ids.len();
        let m_mean = self.total_mass / n as Real;
        let r: Vec<Vec3> = match self.variant.rotation {
            Rotation::Linearised => self.x_start.iter().map(|x| x - x0).collect(),
            Rotation::Exact => {
                let rot = quaternion::matrix(&self.orientation);
                self.r_ref.iter().map(|r| rot * r).collect()
            }
        };
        let w = (0..n)
            .map(|k| {
                if self.variant.centre == Centre::PlainMean {
                    m_mean
                } else {
                    self.mass[k]
                }
            })
            .collect();
        (r, w)
    }

    /// Seed eq. (10): `L = Σ w x^G × v̂` (`ω = I_G⁻¹ L` follows).
    fn angular_momentum(&self, p: &Particles, slots: &[usize], r: &[Vec3], w: &[Real]) -> Vec3 {
        (0..slots.len()).fold(Vec3::zeros(), |a, k| {
            a + r[k].cross(&p.vel[slots[k]]) * w[k]
        })
    }

    /// Seed eqs. (11)-(12): `x = x^t + (X^{t+Δt} - X^t) + (ω × x^G) Δt`, `v = (x - x^t)/Δt`.
    fn place_linearised(&self, p: &mut Particles, slots: &[usize], x0: &Vec3, x1: &Vec3, dt: Real) {
        for (k, &s) in slots.iter().enumerate() {
            let xk = self.x_start[k] + (x1 - x0) + self.omega.cross(&(self.x_start[k] - x0)) * dt;
            p.pos[s] = xk;
            p.vel[s] = (xk - self.x_start[k]) / dt;
        }
    }

    /// The exact rotations: `x = X + R(q) r_ref`, `v = V + ω × R(q) r_ref`.
    fn place_exact(&self, p: &mut Particles, slots: &[usize], x1: &Vec3, vel: &Vec3) {
        let rot = quaternion::matrix(&self.orientation);
        for (k, &s) in slots.iter().enumerate() {
            let r = rot * self.r_ref[k];
            p.pos[s] = x1 + r;
            p.vel[s] = vel + self.omega.cross(&r);
        }
    }

    /// `density-reset`: the particles' density back to the reference density they carry, at
    /// zero pressure.
    fn reset_density(&self, p: &mut Particles, slots: &[usize]) {
        for &s in slots {
            p.rho[s] = self.pair_density;
            p.pressure[s] = 0.0;
        }
    }
}
