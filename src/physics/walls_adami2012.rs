//! Generalised wall boundary of Adami, Hu, Adams (2012), J. Comput. Phys. 231, 7057-7075,
//! eqs. (22)-(23): a fixed wall particle `w` takes the pressure and (for no-slip) the velocity
//! extrapolated from its medium neighbours `f`:
//! `p_w = (Σ_f p_f W_wf + (g - a_w)·Σ_f ρ_f (x_w - x_f) W_wf) / Σ_f W_wf`,
//! `ṽ_w = Σ_f v_f W_wf / Σ_f W_wf`, and the ghost velocity `2 v_w - ṽ_w` in the viscous term.

use crate::math::{Mat3, Real, Vec3};

/// Running sums over the medium neighbours of one wall particle.
#[derive(Clone, Copy, Debug, Default)]
pub struct WallSums {
    pub w: Real,
    pub p_w: Real,
    pub rho_x_w: Vec3,
    pub v_w: Vec3,
    /// `Σ_f σ_f W_wf` (soil scenes only).
    pub stress_w: Mat3,
}

impl WallSums {
    /// Adds medium neighbour `f` with kernel value `w`, pressure `p`, density `rho`,
    /// separation `x_wf = x_w - x_f` and velocity `v`.
    #[inline]
    pub fn add(&mut self, w: Real, p: Real, rho: Real, x_wf: &Vec3, v: &Vec3) {
        self.w += w;
        self.p_w += p * w;
        self.rho_x_w += x_wf * (rho * w);
        self.v_w += v * w;
    }

    /// Adds the stress of soil neighbour `f` (call after `add`).
    #[inline]
    pub fn add_stress(&mut self, w: Real, sigma: &Mat3) {
        self.stress_w += sigma * w;
    }

    /// Extrapolated wall stress for soil, the tensor counterpart of the pressure:
    /// `σ_w = (Σ_f σ_f W_wf - I g·Σ_f ρ_f (x_w - x_f) W_wf) / Σ_f W_wf`; a wall never pulls, so
    /// a tensile mean stress gives zero.
    pub fn stress(&self, gravity: &Vec3) -> Mat3 {
        if self.w <= 0.0 {
            return Mat3::zeros();
        }
        let s = (self.stress_w - Mat3::identity() * gravity.dot(&self.rho_x_w)) / self.w;
        if s.trace() > 0.0 {
            Mat3::zeros()
        } else {
            s
        }
    }

    /// Extrapolated wall pressure for a fixed wall (`a_w = 0`), clamped at zero so that the
    /// wall never pulls the medium (a free surface sliding along a wall would otherwise stick).
    /// Zero if the wall particle has no medium neighbour.
    pub fn pressure(&self, gravity: &Vec3) -> Real {
        if self.w <= 0.0 {
            return 0.0;
        }
        ((self.p_w + gravity.dot(&self.rho_x_w)) / self.w).max(0.0)
    }

    /// Free-slip ghost of a soil wall particle with face normal `n`: the extrapolated velocity
    /// and stress mirrored in the wall's plane, `R ṽ_w` and `R σ_w R` with `R = I - 2 n nᵀ`:
    /// the normal velocity and the normal-tangential shear change sign, so a soil particle
    /// approaching the wall is compressed through its velocity gradient, and the pair sums give
    /// no shear along the wall. (Leaving the wall out of `L` instead let nothing compress a
    /// particle falling onto it: on the soil collapse one passed through the floor.)
    pub fn mirrored(&self, gravity: &Vec3, n: &Vec3) -> (Vec3, Mat3) {
        let r = Mat3::identity() - n * n.transpose() * 2.0;
        let v = if self.w <= 0.0 {
            Vec3::zeros()
        } else {
            r * (self.v_w / self.w)
        };
        (v, r * self.stress(gravity) * r)
    }

    /// Ghost velocity for a no-slip fixed wall: `-ṽ_w` (wall velocity zero).
    pub fn no_slip_velocity(&self) -> Vec3 {
        if self.w <= 0.0 {
            Vec3::zeros()
        } else {
            -self.v_w / self.w
        }
    }
}
