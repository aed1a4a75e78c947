//! Mechanical energy of a scene: kinetic and gravitational energy of every moving particle
//! (medium and bodies) plus the medium's stored elastic energy. Fixed walls do no work, so in
//! a closed scene this energy can only fall (viscosity, plasticity and the relaxation damping
//! dissipate it); a rise is a numerical instability. The runner records it at every row and
//! reports its change in `summary.json`.

use crate::math::{Mat3, Real};
use crate::particles::{Kind, Particles};
use crate::physics::eos::Tait;
use crate::physics::soil::drucker_prager_bui2008::{split, DruckerPrager};
use crate::solver::{Medium, Solver};

/// Stored energy per unit mass of Tait water compressed to ρ (J/kg):
/// `e = ∫_{ρ0}^{ρ} p/ρ'² dρ' = B [((ρ/ρ0)^{γ-1} - 1) / ((γ-1) ρ0) + 1/ρ - 1/ρ0]`.
pub fn water_internal_energy(eos: &Tait, rho: Real) -> Real {
    let g = eos.gamma;
    eos.b()
        * (((rho / eos.rho0).powf(g - 1.0) - 1.0) / ((g - 1.0) * eos.rho0) + 1.0 / rho
            - 1.0 / eos.rho0)
}

/// Elastic energy per unit mass of a linear-elastic soil at stress σ (J/kg):
/// `(p²/(2K) + s:s/(4G)) / ρ`, with `p = -tr σ / 3` and `s` the deviator.
pub fn soil_elastic_energy(dp: &DruckerPrager, sigma: &Mat3, rho: Real) -> Real {
    let (i1, s) = split(sigma);
    let p = -i1 / 3.0;
    (p * p / (2.0 * dp.bulk) + s.component_mul(&s).sum() / (4.0 * dp.shear)) / rho
}

/// Real mass of particle `i` (kg): a body particle's, its body's (its mass in the passes may be
/// the medium's, `RigidBody::real_mass`).
fn real_mass(s: &Solver, i: usize) -> Real {
    let p = &s.scene.particles;
    match p.kind[i] {
        Kind::Body => s.scene.bodies.bodies[p.body[i] as usize].real_mass(p.mass[i]),
        _ => p.mass[i],
    }
}

/// Total mechanical energy (J).
pub fn mechanical_energy(s: &Solver) -> Real {
    let p: &Particles = &s.scene.particles;
    let g = s.scene.gravity;
    let mut e = 0.0;
    for i in 0..p.len() {
        if p.kind[i] == Kind::Wall {
            continue;
        }
        e += real_mass(s, i) * (0.5 * p.vel[i].norm_squared() - g.dot(&p.pos[i]));
        if p.kind[i] == Kind::Medium {
            e += p.mass[i]
                * match s.config.medium {
                    Medium::Water(w) => water_internal_energy(&w.eos, p.rho[i]),
                    Medium::Soil(m) => soil_elastic_energy(&m.dp, &p.stress[i], p.rho[i]),
                };
        }
    }
    e
}

/// The energy scale that energy changes are reported against (J): the moving mass times `|g|`
/// times its vertical extent, or the initial energy when there is no gravity.
pub fn energy_scale(s: &Solver, initial_energy: Real) -> Real {
    let p = &s.scene.particles;
    let (mut m, mut lo, mut hi) = (0.0, Real::INFINITY, Real::NEG_INFINITY);
    for i in 0..p.len() {
        if p.kind[i] != Kind::Wall {
            m += real_mass(s, i);
            lo = lo.min(p.pos[i].y);
            hi = hi.max(p.pos[i].y);
        }
    }
    let scale = m * s.scene.gravity.norm() * (hi - lo).max(0.0);
    if scale > 0.0 {
        scale
    } else {
        initial_energy.abs().max(Real::MIN_POSITIVE)
    }
}
