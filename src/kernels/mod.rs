//! SPH smoothing kernels, both with support `2h`: the seed's cubic spline (the default) and
//! Wendland C2 (`numerics.kernel = "wendland-c2"`).
pub mod cubic_spline;
pub mod wendland_c2;
pub use cubic_spline::CubicSpline;
pub use wendland_c2::WendlandC2;

use crate::math::{Real, Vec3};
use serde::{Deserialize, Serialize};

/// Which kernel a scene uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KernelKind {
    #[default]
    CubicSpline,
    WendlandC2,
}

/// The kernel of a scene: one of the shapes for a fixed smoothing length `h` (the shapes keep
/// only the constants they evaluate with; `h` is read from here).
#[derive(Clone, Copy, Debug)]
pub struct Kernel {
    /// Smoothing length h (m).
    pub h: Real,
    shape: Shape,
}

#[derive(Clone, Copy, Debug)]
enum Shape {
    CubicSpline(CubicSpline),
    WendlandC2(WendlandC2),
}

impl Kernel {
    /// The kernel of smoothing length `h` in `dim` = 2 (a plane) or 3 dimensions.
    pub fn new(kind: KernelKind, h: Real, dim: u8) -> Self {
        let shape = match kind {
            KernelKind::CubicSpline => Shape::CubicSpline(CubicSpline::new(h, dim)),
            KernelKind::WendlandC2 => Shape::WendlandC2(WendlandC2::new(h, dim)),
        };
        Self { h, shape }
    }

    /// The cubic spline's `(α, 1/h)`, if this is the cubic spline (for the SIMD passes).
    pub fn cubic(&self) -> Option<(Real, Real)> {
        match &self.shape {
            Shape::CubicSpline(k) => Some(k.constants()),
            Shape::WendlandC2(_) => None,
        }
    }

    /// Support radius `2h` (m).
    pub fn support(&self) -> Real {
        2.0 * self.h
    }

    /// Kernel value `W(r)` (1/m³; 1/m² in a plane).
    #[inline(always)]
    pub fn w(&self, r: Real) -> Real {
        match &self.shape {
            Shape::CubicSpline(k) => k.w(r),
            Shape::WendlandC2(k) => k.w(r),
        }
    }

    /// `(dW/dr) / r` (1/m⁵; 1/m⁴ in a plane), so that `∇_i W_ij = x_ij · dw_dr_over_r(r)`; finite at `r = 0`.
    #[inline(always)]
    pub fn dw_dr_over_r(&self, r: Real) -> Real {
        match &self.shape {
            Shape::CubicSpline(k) => k.dw_dr_over_r(r),
            Shape::WendlandC2(k) => k.dw_dr_over_r(r),
        }
    }

    /// Gradient `∇_i W_ij` for the separation `x_ij = x_i - x_j` of length `r`.
    #[inline(always)]
    pub fn grad(&self, xij: &Vec3, r: Real) -> Vec3 {
        xij * self.dw_dr_over_r(r)
    }
}
