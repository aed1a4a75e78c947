//! The soil's stress as an interface-coupled body particle sees it: a first-order moving least
//! squares fit of its soil neighbours' stress, evaluated at the body particle (the linear MLS
//! of Dilts 1999, Int. J. Numer. Meth. Engng 44, 1115-1155, as Marrone et al. 2011, Comput.
//! Methods Appl. Mech. Engrg. 200, 1526-1542, use it for their ghost particles).
//!
//! Why not Adami's extrapolation alone (`walls_adami2012::WallSums::stress`): it adds the
//! weight of the soil between the particle and its neighbours, `ρ g·d`, to every normal
//! component alike. Geostatic soil's lateral stress grows with depth by `K₀ ρ g` only, so a
//! body particle whose neighbours lie mostly above or below it (a box's top and bottom corners)
//! shows the soil a lateral stress off by `(1 - K₀) ρ g d`, and the soil beside the box starts
//! pushed sideways by up to 7 % of g (h = 1.2 Δd, K₀ = 0.5); as it settles, the box's sides take
//! shear and its vertical force moves by a few per cent. The linear fit is exact for any stress
//! that varies linearly in space, whatever its `K₀`.
//!
//! With weights `W_f`, separations `d_f = x_f - x_b`, weighted means `d̄`, `σ̄` and covariances
//! `C = ⟨(d - d̄)(d - d̄)ᵀ⟩`, `c = ⟨(σ - σ̄)(d - d̄)⟩`, each stress component's gradient `b`
//! solves `(C + ε I) b = c + ε b₀` and the value at the body particle is `σ̄ - b·d̄`. `b₀` is
//! Adami's gradient (`-ρ̄ g` on the normal components, zero on the shear ones) and
//! `ε = (h/10)²`: along a direction in which the neighbours spread by less than a tenth of the
//! smoothing length (a body particle two rows inside the surface sees one row of soil) the data
//! cannot tell a gradient, and Adami's stands; along the others the data's own does, to 1 % for
//! neighbours spread by a smoothing length. A plane scene has no spread along z, and so keeps
//! `b₀ = 0` there.

use crate::math::{Mat3, Real, Vec3};

/// Running sums over the soil neighbours of one body particle.
#[derive(Clone, Copy, Debug, Default)]
pub struct LinearStressFit {
    /// `Σ W`, `Σ W ρ`, `Σ W d`, `Σ W d dᵀ`.
    w: Real,
    rho_w: Real,
    d_w: Vec3,
    dd_w: Mat3,
    /// `Σ W σ`, and `Σ W σ d_k` for k = x, y, z.
    sigma_w: Mat3,
    sigma_d_w: [Mat3; 3],
}

/// The regularisation `ε` in units of `h²` (see the top).
const SPREAD: Real = 0.01;

impl LinearStressFit {
    /// Adds soil neighbour `f` with kernel value `w`, density `rho`, stress `sigma` and
    /// separation `x_bf = x_b - x_f` (the sign the neighbour scans give).
    #[inline]
    pub fn add(&mut self, w: Real, rho: Real, x_bf: &Vec3, sigma: &Mat3) {
        let d = -x_bf;
        self.w += w;
        self.rho_w += rho * w;
        self.d_w += d * w;
        self.dd_w += d * d.transpose() * w;
        self.sigma_w += sigma * w;
        for k in 0..3 {
            self.sigma_d_w[k] += sigma * (w * d[k]);
        }
    }

    /// The fitted stress at the body particle for smoothing length `h`; zero without a soil
    /// neighbour, and, like a wall, zero where it would pull (a tensile mean stress).
    pub fn stress(&self, gravity: &Vec3, h: Real) -> Mat3 {
        if self.w <= 0.0 {
            return Mat3::zeros();
        }
        let inv_w = 1.0 / self.w;
        let d_mean = self.d_w * inv_w;
        let s_mean = self.sigma_w * inv_w;
        let rho_mean = self.rho_w * inv_w;
        let eps = SPREAD * h * h;
        let spread = self.dd_w * inv_w - d_mean * d_mean.transpose() + Mat3::identity() * eps;
        let Some(k) = spread.try_inverse() else {
            return Mat3::zeros();
        };
        // Right-hand side per direction k: the covariance c_k (a tensor) plus ε b₀_k, with
        // b₀_k = -ρ̄ g_k on the normal components.
        let rhs: [Mat3; 3] = std::array::from_fn(|a| {
            self.sigma_d_w[a] * inv_w
                - s_mean * d_mean[a]
                - Mat3::identity() * (eps * rho_mean * gravity[a])
        });
        let mut s = s_mean;
        for j in 0..3 {
            let grad_j = rhs[0] * k[(j, 0)] + rhs[1] * k[(j, 1)] + rhs[2] * k[(j, 2)];
            s -= grad_j * d_mean[j];
        }
        if s.trace() > 0.0 {
            Mat3::zeros()
        } else {
            s
        }
    }
}
