//! Cubic spline kernel in the form of Bui, Fukagawa, Sako, Ohno (2008), IJNAMG 32, eq. (9),
//! which is the seed study's kernel: `s = r/h`, support `2h`, `α = 1/(π h³)` in 3D and
//! `10/(7π h²)` in 2D (Monaghan & Lattanzio 1985, eq. 21; the seed brief's plane form):
//! `W = α (1 - 1.5 s² + 0.75 s³)` for `0 ≤ s ≤ 1`, `W = α (2 - s)³ / 4` for `1 ≤ s ≤ 2`.

use crate::math::Real;

/// The cubic spline kernel for a fixed smoothing length `h`, in 2 or 3 dimensions.
#[derive(Clone, Copy, Debug)]
pub struct CubicSpline {
    inv_h: Real,
    alpha: Real,
}

impl CubicSpline {
    /// `dim`: 2 (a plane, W in 1/m²) or 3 (W in 1/m³).
    pub fn new(h: Real, dim: u8) -> Self {
        let pi = std::f64::consts::PI;
        Self {
            inv_h: 1.0 / h,
            alpha: if dim == 2 {
                10.0 / (7.0 * pi * h * h)
            } else {
                1.0 / (pi * h * h * h)
            },
        }
    }

    /// `(α, 1/h)`.
    pub fn constants(&self) -> (Real, Real) {
        (self.alpha, self.inv_h)
    }

    /// Kernel value `W(r)` (1/m³).
    #[inline]
    pub fn w(&self, r: Real) -> Real {
        let s = r * self.inv_h;
        if s < 1.0 {
            self.alpha * (1.0 - 1.5 * s * s + 0.75 * s * s * s)
        } else if s < 2.0 {
            let t = 2.0 - s;
            self.alpha * 0.25 * t * t * t
        } else {
            0.0
        }
    }

    /// `(dW/dr) / r` (1/m⁵), so that `∇_i W_ij = x_ij · dw_dr_over_r(r)` with `x_ij = x_i - x_j`.
    /// Finite at r = 0 (where it tends to `-3α/h²`), so coincident particles do not divide by zero.
    #[inline]
    pub fn dw_dr_over_r(&self, r: Real) -> Real {
        let s = r * self.inv_h;
        let ih2 = self.inv_h * self.inv_h;
        if s < 1.0 {
            // dW/ds = α(-3 s + 2.25 s²); divided by r = s h: α(-3 + 2.25 s)/h².
            self.alpha * (-3.0 + 2.25 * s) * ih2
        } else if s < 2.0 {
            let t = 2.0 - s;
            -0.75 * self.alpha * t * t * ih2 / s
        } else {
            0.0
        }
    }
}
