//! Scalar and vector types: the one place that names nalgebra types.

/// Floating-point type of the whole solver (f64: the drift under study is small).
pub type Real = f64;
/// A 3-vector in SI units.
pub type Vec3 = nalgebra::Vector3<Real>;
/// A 3x3 matrix (stress, velocity gradient, inertia).
pub type Mat3 = nalgebra::Matrix3<Real>;
