//! The media and wall data as the passes read them: the models a scenario's materials resolve
//! to (`scenario::build` makes them from the validated file), built before the first step.

use crate::math::{Real, Vec3};
use crate::physics::eos::Tait;
use crate::physics::soil::drucker_prager_bui2008::DruckerPrager;
use serde::{Deserialize, Serialize};
use std::sync::LazyLock;

/// Density diffusion of the water's continuity equation: none, Molteni & Colagrossi (2009) or
/// Fourtakas et al. (2019).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Diffusion {
    #[default]
    None,
    Molteni,
    Fourtakas,
}

/// Water as the solver needs it.
#[derive(Clone, Copy, Debug)]
pub struct WaterModel {
    pub eos: Tait,
    pub alpha: Real,
    pub beta: Real,
    pub diffusion: Diffusion,
    pub delta: Real,
    /// Bonet & Lok (1999) kernel gradient correction in the momentum equation.
    pub gradient_correction: bool,
}

/// Soil as the solver needs it.
#[derive(Clone, Copy, Debug)]
pub struct SoilModel {
    pub rho0: Real,
    pub dp: DruckerPrager,
    /// Friction angle φ (rad), for K0.
    pub phi: Real,
    pub alpha: Real,
    pub beta: Real,
    /// Artificial stress coefficient ε (0: off).
    pub art_epsilon: Real,
    /// Exponent n of `f_ij^n`, `W(0)/W(Δd)` (2.55 at h = 1.2 Δd).
    pub art_exponent: Real,
    /// P-wave speed (m/s).
    pub wave_speed: Real,
    /// Bonet & Lok kernel gradient correction of the momentum equation.
    pub gradient_correction: bool,
}

/// Which side of its tank's inner box a wall particle lies on: -1, 0 or +1 per axis, in one
/// byte (`(s_x + 1) + 3 (s_y + 1) + 9 (s_z + 1)`), instead of a 24-byte normal per particle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WallFace(u8);

impl WallFace {
    /// Not a wall particle (or inside the box).
    pub const NONE: WallFace = WallFace(13);

    /// The face of a wall particle at `x` outside the box `lo..hi`.
    pub fn outside(x: &Vec3, lo: &Vec3, hi: &Vec3) -> WallFace {
        let side = |a: usize| {
            if x[a] < lo[a] {
                2
            } else if x[a] > hi[a] {
                0
            } else {
                1
            }
        };
        WallFace((side(0) + 3 * side(1) + 9 * side(2)) as u8)
    }

    /// Unit normal into the tank: a face's normal, or for a particle outside the box along two
    /// or three axes (an edge or a corner of the tank) the normalised sum of its faces' normals.
    /// From a table of the 27 codes, normalised once (it is read per wall pair).
    #[inline]
    pub fn normal(self) -> Vec3 {
        static NORMALS: LazyLock<[Vec3; 27]> = LazyLock::new(|| {
            std::array::from_fn(|c| {
                let s = |k: usize| ((c / k) % 3) as Real - 1.0;
                let n = Vec3::new(s(1), s(3), s(9));
                if n == Vec3::zeros() {
                    n
                } else {
                    n.normalize()
                }
            })
        });
        NORMALS[self.0 as usize]
    }
}
