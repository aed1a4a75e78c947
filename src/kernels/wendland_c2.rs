//! Wendland C2 kernel (Wendland 1995, Adv. Comput. Math. 4; in the SPH form of Dehnen & Aly
//! 2012, MNRAS 425, Table 1), written with the seed's `s = r/h` and support `2h`:
//! `W = α (1 - s/2)⁴ (2 s + 1)` for `0 ≤ s ≤ 2`, `α = 21 / (16 π h³)` in 3D, `7 / (4 π h²)` in 2D.
//! Its Fourier transform is positive, so unlike the cubic spline it has no pairing instability
//! at any neighbour number (Dehnen & Aly 2012, § 3): particles do not clump in pairs.

use crate::math::Real;

/// The Wendland C2 kernel for a fixed smoothing length `h`, in 2 or 3 dimensions.
#[derive(Clone, Copy, Debug)]
pub struct WendlandC2 {
    inv_h: Real,
    alpha: Real,
}

impl WendlandC2 {
    /// `dim`: 2 (a plane, W in 1/m²) or 3 (W in 1/m³).
    pub fn new(h: Real, dim: u8) -> Self {
        let pi = std::f64::consts::PI;
        Self {
            inv_h: 1.0 / h,
            alpha: if dim == 2 {
                7.0 / (4.0 * pi * h * h)
            } else {
                21.0 / (16.0 * pi * h * h * h)
            },
        }
    }

    /// Kernel value `W(r)` (1/m³).
    #[inline]
    pub fn w(&self, r: Real) -> Real {
        let s = r * self.inv_h;
        if s < 2.0 {
            let t = 1.0 - 0.5 * s;
            let t2 = t * t;
            self.alpha * t2 * t2 * (2.0 * s + 1.0)
        } else {
            0.0
        }
    }

    /// `(dW/dr) / r` (1/m⁵): `dW/ds = -5 α s (1 - s/2)³`, divided by `r = s h` and by `h`:
    /// `-5 α (1 - s/2)³ / h²`, finite at `r = 0`.
    #[inline]
    pub fn dw_dr_over_r(&self, r: Real) -> Real {
        let s = r * self.inv_h;
        if s < 2.0 {
            let t = 1.0 - 0.5 * s;
            -5.0 * self.alpha * t * t * t * self.inv_h * self.inv_h
        } else {
            0.0
        }
    }
}
