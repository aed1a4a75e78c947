//! Kernel gradient correction after Bonet & Lok (1999), Comput. Methods Appl. Mech. Engrg. 180,
//! 97-115, eq. (38): `∇̃_i W_ij = L_i ∇_i W_ij` with
//! `L_i = (Σ_j V_j (x_j - x_i) ⊗ ∇_i W_ij)⁻¹`, `V_j = m_j / ρ_j`, which makes the SPH gradient of
//! any linear field exact. Why it matters here: at the seed's `h = 1.2 Δd` the cubic spline's
//! matrix on a cubic lattice is `0.9817 I`, so an uncorrected column holds a pressure gradient
//! 1.9 % steeper than `ρ g`, and a disordered one scatters around that.
//!
//! Near a free surface the support is cut and `L_i` grows without bound; there the correction is
//! faded out: `L_i = I + w (M_i⁻¹ - I)` with `w` rising linearly from 0 at `det M_i = 0.4` to 1
//! at `det M_i = 0.8` (a full support gives `det M ≈ 0.95-1`). In a plane the same holds for
//! the 2×2 matrix of the x-y plane.

use crate::kernels::Kernel;
use crate::math::{Mat3, Real, Vec3};
use crate::neighbors::{Located, Neighbors};

/// Which pairs of a momentum pass take the corrected gradient.
#[derive(Clone, Copy, Debug, Default)]
pub enum CorrectedPairs<'a> {
    /// No pair.
    #[default]
    None,
    /// Every pair (a material's `gradient_correction = "bonet-lok"`), `matrix[i]` of every
    /// particle.
    All(&'a [Mat3]),
    /// The pairs of an interface-coupled body particle with a medium particle only
    /// (`numerics.interface_correction`). `side[i]`: 2 for an interface body particle, 1 for a
    /// medium particle in one's neighbour list, 0 for the others; `matrix[i]` of the first two.
    BodyMedium { matrix: &'a [Mat3], side: &'a [u8] },
}

impl CorrectedPairs<'_> {
    pub fn is_none(&self) -> bool {
        matches!(self, CorrectedPairs::None)
    }

    /// The gradient pair `(i, j)` uses in place of `grad = ∇_i W_ij`: `½ (L_i + L_j) ∇W` for a
    /// corrected pair of moving particles (the pair forces stay opposite, so momentum is kept),
    /// `L_i ∇W` against a wall (a mirror of the medium, `j_wall`), else `∇W`.
    #[inline]
    pub fn gradient(&self, i: usize, j: usize, j_wall: bool, grad: Vec3) -> Vec3 {
        match *self {
            CorrectedPairs::None => grad,
            CorrectedPairs::All(m) if j_wall => m[i] * grad,
            CorrectedPairs::All(m) => (m[i] + m[j]) * grad * 0.5,
            CorrectedPairs::BodyMedium { matrix, side } if side[i] + side[j] == 3 => {
                (matrix[i] + matrix[j]) * grad * 0.5
            }
            CorrectedPairs::BodyMedium { .. } => grad,
        }
    }
}

/// `det M` below which the correction is off, and above which it is whole.
const DET_OFF: Real = 0.4;
const DET_FULL: Real = 0.8;

/// The correction matrix `L_i` of particle `i` (walls and bodies included as neighbours), for
/// the positions of the records `at` and the neighbours' volumes `volume(j) = m_j / ρ_j`.
#[inline]
pub fn correction_matrix<T: Located>(
    kernel: &Kernel,
    at: &[T],
    volume: impl Fn(usize) -> Real,
    cells: &impl Neighbors,
    i: usize,
) -> Mat3 {
    let mut m = Mat3::zeros();
    cells.for_each_neighbor(i, at, |j, xij, r| {
        // (x_j - x_i) ⊗ ∇_i W_ij = -x_ij ⊗ x_ij F(r).
        let c = -volume(j) * kernel.dw_dr_over_r(r);
        m += (xij * c) * xij.transpose();
    });
    correction_of_moment(m)
}

/// `L_i` from the moment matrix `M_i = Σ_j V_j (x_j - x_i) ⊗ ∇_i W_ij`: its inverse, faded
/// out towards the identity as `det M_i` falls (module doc).
pub fn correction_of_moment(mut m: Mat3) -> Mat3 {
    // A plane scene has no neighbour off z = 0: its moment along z is empty, and the plane's
    // 2×2 matrix is inverted with a unit z entry.
    if m[(2, 2)] == 0.0 {
        m[(2, 2)] = 1.0;
    }
    let det = m.determinant();
    let w = ((det - DET_OFF) / (DET_FULL - DET_OFF)).clamp(0.0, 1.0);
    match m.try_inverse() {
        Some(inv) if w > 0.0 => Mat3::identity() + (inv - Mat3::identity()) * w,
        _ => Mat3::identity(),
    }
}

/// What a packed momentum pass with the correction on every pair reads of a particle `j`:
/// the pair `(i, j)` takes the matrix `c_j (L_i + L_j)`, which is `½ (L_i + L_j)` for a moving
/// `j` (`c_j = ½`) and `L_i` for a wall (`c_j = 1`, `L_j = 0`), as
/// [`CorrectedPairs::gradient`] of `CorrectedPairs::All`. `L` is symmetric (the inverse of a
/// sum of `x ⊗ x`, faded towards `I`), so it is kept as its upper triangle.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C)]
pub struct PairCorrection {
    /// `L` as `[xx, yy, zz, xy, xz, yz]`.
    pub l: [Real; 6],
    pub c: Real,
    /// Makes the record 8 `f64` (one cache line), read as two loads of four.
    pub pad: Real,
}

impl PairCorrection {
    /// The record of a particle with matrix `l` (never read for a wall, which gets `L = 0`).
    pub fn new(l: &Mat3, wall: bool) -> Self {
        if wall {
            return Self {
                c: 1.0,
                ..Self::default()
            };
        }
        Self {
            l: [
                l[(0, 0)],
                l[(1, 1)],
                l[(2, 2)],
                l[(0, 1)],
                l[(0, 2)],
                l[(1, 2)],
            ],
            c: 0.5,
            pad: 0.0,
        }
    }

    /// `c_j (L_i + L_j) x` for this record as `j` and `li` as `i`.
    #[inline]
    pub fn gradient(&self, li: &PairCorrection, x: &Vec3) -> Vec3 {
        let g: [Real; 6] = std::array::from_fn(|k| self.c * (li.l[k] + self.l[k]));
        Vec3::new(
            g[0] * x.x + g[3] * x.y + g[4] * x.z,
            g[3] * x.x + g[1] * x.y + g[5] * x.z,
            g[4] * x.x + g[5] * x.y + g[2] * x.z,
        )
    }
}

/// What a correction matrix's pass reads of a neighbour: its position and volume `m/ρ`.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C)]
pub struct VolumeIn {
    pub pos: Vec3,
    pub volume: Real,
}

crate::located_by_pos!(VolumeIn);
