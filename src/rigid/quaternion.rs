//! Orientation as a unit quaternion: `q ← normalise(exp(ω Δt / 2) ⊗ q)`.

use crate::math::{Mat3, Real, Vec3};
use nalgebra::{Quaternion, UnitQuaternion};

/// Advances orientation `q` by the angular velocity `omega` (rad/s, world frame) over `dt`.
pub fn advance(q: &UnitQuaternion<Real>, omega: &Vec3, dt: Real) -> UnitQuaternion<Real> {
    let rot = UnitQuaternion::from_scaled_axis(omega * dt);
    UnitQuaternion::new_normalize(Quaternion::from((rot * q).into_inner().coords))
}

/// Rotation matrix of `q`.
pub fn matrix(q: &UnitQuaternion<Real>) -> Mat3 {
    q.to_rotation_matrix().into_inner()
}
