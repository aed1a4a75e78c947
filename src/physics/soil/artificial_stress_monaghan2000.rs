//! Artificial stress against the tensile instability: Monaghan (2000), J. Comput. Phys. 159,
//! 290-311, and Gray, Monaghan, Swift (2001), Comput. Methods Appl. Mech. Eng. 190, 6641-6662,
//! as used by Bui et al. (2008), eqs. (37)-(40). `R_i` is built in the principal frame of `σ_i`:
//! `-ε σ_aa / ρ_i²` for each tensile principal stress, zero otherwise, rotated back; the pair
//! term `f_ij^n (R_i + R_j)` with `f_ij = W(r_ij)/W(Δd)` joins the momentum sum.

use crate::math::{Mat3, Real};

/// `R_i` for stress `sigma` and density `rho` with coefficient `epsilon`.
pub fn artificial_stress(sigma: &Mat3, rho: Real, epsilon: Real) -> Mat3 {
    let eig = nalgebra::SymmetricEigen::new(*sigma);
    let mut r = Mat3::zeros();
    for a in 0..3 {
        let s = eig.eigenvalues[a];
        if s > 0.0 {
            let v = eig.eigenvectors.column(a);
            r += v * v.transpose() * (-epsilon * s / (rho * rho));
        }
    }
    r
}
