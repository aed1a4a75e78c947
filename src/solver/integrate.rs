//! The time integration of the moving particles (symplectic Euler): kick and drift after the
//! force pass (stage 4), the density after the continuity pass (stage 6).

use super::coupling::BodyCoupling;
use super::timestep::failure_of;
use super::{Medium, Scratch};
use crate::math::{Real, Vec3};
use crate::neighbors::Domain;
use crate::parallel::par_zip2_reduce;
use crate::particles::{Kind, Particles};

/// What the kick-drift loop measures on the way, so that the step runs no loop of its own for
/// it: the largest acceleration of the force pass (m/s², the next step's CFL bound) and, when
/// the lists' build positions were given, the componentwise least and greatest displacement
/// of every particle since the build (the lists' staleness, `VerletLists::stale_by`).
pub(super) struct Drift {
    pub amax: Real,
    pub moved: Option<(Vec3, Vec3)>,
}

/// Kick `v += a dt` (damped by `damping` during the dynamic relaxation) and drift `x += v dt`
/// of every medium and body particle, in one loop that also measures [`Drift`] (`origin`: the
/// positions the lists were built from, one per particle). A particle that crosses a periodic
/// face is wrapped back into the domain by the next sort, not here: until then it stays next
/// to the cell it is listed in, which the scans' image shifts rely on.
pub(super) fn kick_drift(
    p: &mut Particles,
    scratch: &Scratch,
    dt: Real,
    damping: Real,
    origin: Option<&[Vec3]>,
) -> Drift {
    let (kind, acc) = (&p.kind, &scratch.acc);
    let none = (
        Vec3::repeat(Real::INFINITY),
        Vec3::repeat(Real::NEG_INFINITY),
    );
    let (amax, (lo, hi)) = par_zip2_reduce(
        &mut p.vel,
        &mut p.pos,
        (0.0, none),
        |i, v, x| {
            if kind[i].moves() {
                *v = (*v + acc[i] * dt) * damping;
                *x += *v * dt;
            }
            let d = origin.map_or_else(Vec3::zeros, |o| *x - o[i]);
            (acc[i].norm(), (d, d))
        },
        |(a, (lo, hi)), (b, (lo2, hi2))| (a.max(b), (lo.inf(&lo2), hi.sup(&hi2))),
    );
    Drift {
        amax,
        moved: origin.map(|_| (lo, hi)),
    }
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
/// state (a body particle's from its body's). With `checks` (the domain and the runaway
/// speed), the same loop runs the blow-up checks on the updated particles and returns the
/// lowest failing id (`u32::MAX`: none; `timestep::blow_up_of`), for a step in which nothing
/// moves a particle between this stage and the checks.
pub(super) fn density_update(
    p: &mut Particles,
    scratch: &Scratch,
    medium: &Medium,
    coupling: &BodyCoupling,
    dt: Real,
    checks: Option<(&Domain, Real)>,
) -> u32 {
    let (kind, drho, body) = (&p.kind, &scratch.drho, &p.body);
    let (pos, vel, id) = (&p.pos, &p.vel, &p.id);
    let water = match medium {
        Medium::Water(w) => Some(w),
        Medium::Soil(_) => None,
    };
    par_zip2_reduce(
        &mut p.rho,
        &mut p.pressure,
        u32::MAX,
        |i, rho, pr| {
            if !kind[i].moves() {
                return u32::MAX;
            }
            *rho += drho[i] * dt;
            if let Some(w) = water {
                *pr = match kind[i] {
                    Kind::Body => coupling.body_pressure(body[i], *rho),
                    _ => w.eos.pressure(*rho),
                };
            }
            match checks {
                Some((domain, max_speed))
                    if failure_of(&pos[i], &vel[i], *rho, domain, max_speed).is_some() =>
                {
                    id[i]
                }
                _ => u32::MAX,
            }
        },
        u32::min,
    )
}
