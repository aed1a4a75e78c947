//! Tait equation of state for weakly compressible water (Monaghan 1994; Batchelor 1967):
//! `p = B ((ρ/ρ0)^γ - 1)`, `B = ρ0 c0² / γ`.

use crate::math::Real;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tait {
    /// Reference density ρ0 (kg/m³).
    pub rho0: Real,
    /// Numerical sound speed c0 (m/s).
    pub c0: Real,
    /// Exponent γ (7 for water).
    pub gamma: Real,
}

impl Tait {
    /// Stiffness `B = ρ0 c0² / γ` (Pa).
    pub fn b(&self) -> Real {
        self.rho0 * self.c0 * self.c0 / self.gamma
    }

    /// Pressure from density (Pa).
    #[inline]
    pub fn pressure(&self, rho: Real) -> Real {
        self.b() * (pow(rho / self.rho0, self.gamma) - 1.0)
    }

    /// Density from pressure, the inverse of [`Tait::pressure`] (kg/m³).
    #[inline]
    pub fn density(&self, p: Real) -> Real {
        self.rho0 * (p / self.b() + 1.0).max(0.0).powf(1.0 / self.gamma)
    }

    /// Sound speed at density ρ: `c = c0 (ρ/ρ0)^((γ-1)/2)` (m/s).
    #[inline]
    pub fn sound_speed(&self, rho: Real) -> Real {
        self.c0 * pow(rho / self.rho0, 0.5 * (self.gamma - 1.0))
    }
}

/// `x^e`, by repeated multiplication when `e` is a small whole number (γ = 7 gives `x^7` and
/// `x^3`): `powf` was 3-4 % of a water step. The two differ by round-off only.
#[inline]
fn pow(x: Real, e: Real) -> Real {
    if e.fract() == 0.0 && e.abs() <= 16.0 {
        x.powi(e as i32)
    } else {
        x.powf(e)
    }
}
