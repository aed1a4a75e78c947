//! Monaghan artificial viscosity (Monaghan 1992, Annu. Rev. Astron. Astrophys. 30, eq. 4.1),
//! added to the momentum sum as `-Σ_j m_j Π_ij ∇_i W_ij`.

use crate::math::{Real, Vec3};

/// `Π_ij = (-α c̄ μ + β μ²) / ρ̄` with `μ = h v_ij·x_ij / (r² + 0.01 h²)` for approaching pairs,
/// zero for receding ones.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn monaghan_pi(
    alpha: Real,
    beta: Real,
    h: Real,
    vij: &Vec3,
    xij: &Vec3,
    r: Real,
    c_mean: Real,
    rho_mean: Real,
) -> Real {
    let vx = vij.dot(xij);
    if vx >= 0.0 {
        return 0.0;
    }
    let mu = h * vx / (r * r + 0.01 * h * h);
    (-alpha * c_mean * mu + beta * mu * mu) / rho_mean
}
