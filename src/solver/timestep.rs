//! Time-step control and blow-up detection.

use crate::math::{Real, Vec3};
use crate::neighbors::Domain;
use crate::particles::Particles;

/// CFL condition (Monaghan 1992; Morris et al. 1997):
/// `dt = CFL · min( h / (c + |v|)_max , sqrt(h / |a|_max) )`; `signal` is `(c + |v|)_max` over the
/// medium (m/s) and `amax` the largest acceleration of the previous step (m/s²).
pub fn cfl_dt(h: Real, cfl: Real, signal: Real, amax: Real) -> Real {
    let mut dt = h / signal.max(1e-12);
    if amax > 0.0 {
        dt = dt.min((h / amax).sqrt());
    }
    cfl * dt
}

/// Why and where a run stopped.
#[derive(Clone, Debug, thiserror::Error)]
#[error("blew up at step {step}, t = {time:.6} s: particle {id} at ({:.4}, {:.4}, {:.4}) m {what}", pos[0], pos[1], pos[2])]
pub struct BlowUp {
    pub step: u64,
    pub time: Real,
    /// Particle id (creation order).
    pub id: u32,
    pub pos: [Real; 3],
    /// The check that fired.
    pub what: String,
}

/// Why moving particle `i` fails the blow-up checks, if it does.
pub fn failure(p: &Particles, domain: &Domain, max_speed: Real, i: usize) -> Option<String> {
    if !p.kind[i].moves() {
        return None;
    }
    failure_of(&p.pos[i], &p.vel[i], p.rho[i], domain, max_speed)
}

/// Why a moving particle at `x` with velocity `v` and density `rho` fails the blow-up checks,
/// if it does: NaN, runaway speed, out of the domain, non-positive density.
pub fn failure_of(
    x: &Vec3,
    v: &Vec3,
    rho: Real,
    domain: &Domain,
    max_speed: Real,
) -> Option<String> {
    if !(x.iter().all(|c| c.is_finite()) && v.iter().all(|c| c.is_finite()) && rho.is_finite()) {
        Some("has a non-finite position, velocity or density (NaN)".to_string())
    } else if v.norm() > max_speed {
        Some(format!(
            "moves at {:.3} m/s, above the runaway limit {:.3} m/s",
            v.norm(),
            max_speed
        ))
    } else if !domain.contains(x) {
        Some("left the domain".to_string())
    } else if rho <= 0.0 {
        Some(format!("has a non-positive density {rho}"))
    } else {
        None
    }
}

/// First sign of a blow-up, reported for the lowest particle id so that it is deterministic.
pub fn check(
    p: &Particles,
    domain: &Domain,
    max_speed: Real,
    step: u64,
    time: Real,
) -> Result<(), BlowUp> {
    // The lowest failing id, found in parallel (a minimum: the same on any thread count).
    let worst = crate::parallel::par_min(p.len(), |i| {
        failure(p, domain, max_speed, i).map_or(u32::MAX, |_| p.id[i])
    });
    blow_up_of(p, domain, max_speed, worst, step, time)
}

/// The blow-up of the lowest failing id `worst` found by [`check`] or by a loop that checked
/// on the way (`u32::MAX`: none failed).
pub fn blow_up_of(
    p: &Particles,
    domain: &Domain,
    max_speed: Real,
    worst: u32,
    step: u64,
    time: Real,
) -> Result<(), BlowUp> {
    if worst == u32::MAX {
        return Ok(());
    }
    let k = p.id.iter().position(|&q| q == worst).unwrap_or(0);
    Err(BlowUp {
        step,
        time,
        id: worst,
        pos: [p.pos[k].x, p.pos[k].y, p.pos[k].z],
        what: failure(p, domain, max_speed, k).unwrap_or_default(),
    })
}
