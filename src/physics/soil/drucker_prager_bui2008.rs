//! Drucker-Prager elastic-perfectly-plastic soil of Bui, Fukagawa, Sako, Ohno (2008), IJNAMG 32,
//! 1537-1570: stress rate with the Jaumann terms and non-associated plastic flow (their eqs.
//! (26)-(30)), and the return to the yield surface by tension cracking and stress scaling
//! (their section 3.3, eqs. (31)-(33)). Stress is tension positive; `I1 = tr σ`, `s = σ - I1/3 I`,
//! `J2 = s:s/2`; yield `f = sqrt(J2) + α_φ I1 - k_c`, plastic potential `g = sqrt(J2) + α_ψ I1`.

use crate::math::{Mat3, Real};

/// How the Drucker-Prager cone is fitted to the Mohr-Coulomb parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum DpFit {
    /// Plane strain (Bui et al. 2008, eq. 24): `α_φ = tan φ / sqrt(9 + 12 tan² φ)`,
    /// `k_c = 3 C / sqrt(9 + 12 tan² φ)`.
    #[default]
    PlaneStrain,
    /// 3D, cone through the compression meridian of Mohr-Coulomb:
    /// `α_φ = 2 sin φ / (√3 (3 - sin φ))`, `k_c = 6 C cos φ / (√3 (3 - sin φ))`.
    CompressionCone,
}

/// Material constants of the soil, derived once from the scenario's parameters.
#[derive(Clone, Copy, Debug)]
pub struct DruckerPrager {
    /// Bulk modulus K (Pa).
    pub bulk: Real,
    /// Shear modulus G (Pa).
    pub shear: Real,
    pub alpha_phi: Real,
    pub k_c: Real,
    /// Dilatancy coefficient α_ψ, with the same fit as α_φ applied to ψ.
    pub alpha_psi: Real,
}

impl DruckerPrager {
    /// From Young's modulus E (Pa), Poisson's ratio ν, friction angle φ, dilatancy ψ (degrees)
    /// and cohesion C (Pa).
    pub fn new(
        young: Real,
        poisson: Real,
        phi_deg: Real,
        psi_deg: Real,
        cohesion: Real,
        fit: DpFit,
    ) -> Self {
        let (phi, psi) = (phi_deg.to_radians(), psi_deg.to_radians());
        let alpha = |a: Real| match fit {
            DpFit::PlaneStrain => a.tan() / (9.0 + 12.0 * a.tan().powi(2)).sqrt(),
            DpFit::CompressionCone => 2.0 * a.sin() / (3f64.sqrt() * (3.0 - a.sin())),
        };
        let k_c = match fit {
            DpFit::PlaneStrain => 3.0 * cohesion / (9.0 + 12.0 * phi.tan().powi(2)).sqrt(),
            DpFit::CompressionCone => {
                6.0 * cohesion * phi.cos() / (3f64.sqrt() * (3.0 - phi.sin()))
            }
        };
        Self {
            bulk: young / (3.0 * (1.0 - 2.0 * poisson)),
            shear: young / (2.0 * (1.0 + poisson)),
            alpha_phi: alpha(phi),
            k_c,
            alpha_psi: alpha(psi),
        }
    }

    /// Yield function `f = sqrt(J2) + α_φ I1 - k_c` (Pa); `f ≤ 0` is admissible.
    pub fn yield_function(&self, s: &Mat3) -> Real {
        let (i1, dev) = split(s);
        (0.5 * dev.norm_squared()).sqrt() + self.alpha_phi * i1 - self.k_c
    }

    /// Stress rate `dσ/dt` for the velocity gradient `L = ∂v/∂x` (Bui et al. 2008, eq. 29):
    /// `σ ω̇ᵀ + ω̇ σ + 2G ė + K ε̇_v I - λ̇ (3 α_ψ K I + (G / sqrt(J2)) s)`, with
    /// `λ̇ = (3 α_φ K ε̇_v + (G / sqrt(J2)) s:ε̇) / (9 α_φ α_ψ K + G)` when the state is on the
    /// yield surface and loading (`λ̇ > 0`), else zero.
    pub fn stress_rate(&self, sigma: &Mat3, l: &Mat3) -> Mat3 {
        let eps = 0.5 * (l + l.transpose());
        let spin = 0.5 * (l - l.transpose());
        let ev = eps.trace();
        let e_dev = eps - Mat3::identity() * (ev / 3.0);
        let (i1, s) = split(sigma);
        let sqrt_j2 = (0.5 * s.norm_squared()).sqrt();
        let mut rate = sigma * spin.transpose()
            + spin * sigma
            + e_dev * (2.0 * self.shear)
            + Mat3::identity() * (self.bulk * ev);
        let f = sqrt_j2 + self.alpha_phi * i1 - self.k_c;
        let tol = 1e-9 * (self.k_c + self.alpha_phi * i1.abs() + sqrt_j2).max(1e-12);
        if f >= -tol && sqrt_j2 > 0.0 {
            let g_over = self.shear / sqrt_j2;
            let lambda = (3.0 * self.alpha_phi * self.bulk * ev
                + g_over * s.component_mul(&eps).sum())
                / (9.0 * self.alpha_phi * self.alpha_psi * self.bulk + self.shear);
            if lambda > 0.0 {
                rate -=
                    (Mat3::identity() * (3.0 * self.alpha_psi * self.bulk) + s * g_over) * lambda;
            }
        }
        rate
    }

    /// Returns a stress onto the admissible region (Bui et al. 2008, section 3.3): tension
    /// cracking shifts the normal stresses to the apex when `-α_φ I1 + k_c < 0`; then stress
    /// scaling `s ← r s`, `r = (-α_φ I1 + k_c)/sqrt(J2)`, when `-α_φ I1 + k_c < sqrt(J2)`.
    pub fn return_map(&self, sigma: &Mat3) -> Mat3 {
        let mut out = *sigma;
        let i1 = out.trace();
        if -self.alpha_phi * i1 + self.k_c < 0.0 {
            let shift = (i1 - self.k_c / self.alpha_phi) / 3.0;
            for a in 0..3 {
                out[(a, a)] -= shift;
            }
        }
        let (i1, s) = split(&out);
        let sqrt_j2 = (0.5 * s.norm_squared()).sqrt();
        let limit = -self.alpha_phi * i1 + self.k_c;
        if limit < sqrt_j2 {
            let r = if sqrt_j2 > 0.0 {
                limit.max(0.0) / sqrt_j2
            } else {
                0.0
            };
            out = s * r + Mat3::identity() * (i1 / 3.0);
        }
        out
    }

    /// P-wave speed `sqrt((K + 4G/3)/ρ)` (m/s), used for the time step and the viscosity.
    pub fn wave_speed(&self, rho: Real) -> Real {
        ((self.bulk + 4.0 * self.shear / 3.0) / rho).sqrt()
    }
}

/// `(I1, s)`: the trace and the deviatoric part.
pub fn split(sigma: &Mat3) -> (Real, Mat3) {
    let i1 = sigma.trace();
    (i1, sigma - Mat3::identity() * (i1 / 3.0))
}
