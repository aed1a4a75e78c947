//! The time integration of the moving particles (symplectic Euler): kick and drift after the
//! force pass (stage 4), the density after the continuity pass (stage 6).

use super::coupling::BodyCoupling;
use super::{Medium, Scratch};
use crate::math::Real;
use crate::parallel::par_zip2;
use crate::particles::{Kind, Particles};

/// Kick `v += a dt` (damped by `damping` during the dynamic relaxation) and drift `x += v dt`
/// of every medium and body particle, in one loop. A particle that crosses a periodic face is
/// wrapped back into the domain by the next sort, not here: until then it stays next to the
/// cell it is listed in, which the scans' image shifts rely on.
pub(super) fn kick_drift(p: &mut Particles, scratch: &Scratch, dt: Real, damping: Real) {
    let (kind, acc) = (&p.kind, &scratch.acc);
    par_zip2(&mut p.vel, &mut p.pos, |i, v, x| {
        if kind[i].moves() {
            *v = (*v + acc[i] * dt) * damping;
            *x += *v * dt;
        }
    });
}

/// The dynamic relaxation's damping factor of a step `dt` at time `time`: `exp(-20 dt / T)`
/// until the relaxation time `T`, then 1.
pub(super) fn damping(time: Real, relaxation_time: Real, dt: Real) -> Real {
    if time < relaxation_time {
        (-20.0 * dt / relaxation_time).exp()
    } else {
        1.0
    }
}

/// `ρ += Dρ/Dt dt` of every moving particle and, for water, the pressure from its equation of
/// state (a body particle's from its body's).
pub(super) fn density_update(
    p: &mut Particles,
    scratch: &Scratch,
    medium: &Medium,
    coupling: &BodyCoupling,
    dt: Real,
) {
    let (kind, drho, body) = (&p.kind, &scratch.drho, &p.body);
    let water = match medium {
        Medium::Water(w) => Some(w),
        Medium::Soil(_) => None,
    };
    par_zip2(&mut p.rho, &mut p.pressure, |i, rho, pr| {
        if !kind[i].moves() {
            return;
        }
        *rho += drho[i] * dt;
        if let Some(w) = water {
            *pr = match kind[i] {
                Kind::Body => coupling.body_pressure(body[i], *rho),
                _ => w.eos.pressure(*rho),
            };
        }
    });
}
