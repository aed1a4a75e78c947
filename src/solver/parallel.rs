//! The parallel loops of the solver: the only place that names rayon. Each loop writes one
//! slot per particle, so results are independent of the thread count.

use crate::math::{Real, Vec3};
use crate::particles::Kind;
use rayon::prelude::*;

const CHUNK: usize = 512;

/// `out[i] = f(i)` for every particle, in parallel.
pub fn par_map<T: Send>(out: &mut [T], f: impl Fn(usize) -> T + Sync + Send) {
    out.par_iter_mut()
        .with_min_len(CHUNK)
        .enumerate()
        .for_each(|(i, o)| *o = f(i));
}

/// Runs `f(i, x, v, ρ, p)` on every medium particle's state, in parallel.
pub fn par_update(
    pos: &mut [Vec3],
    vel: &mut [Vec3],
    rho: &mut [Real],
    pressure: &mut [Real],
    kind: &[Kind],
    f: impl Fn(usize, &mut Vec3, &mut Vec3, &mut Real, &mut Real) + Sync + Send,
) {
    pos.par_iter_mut()
        .zip(vel.par_iter_mut())
        .zip(rho.par_iter_mut())
        .zip(pressure.par_iter_mut())
        .with_min_len(CHUNK)
        .enumerate()
        .for_each(|(i, (((x, v), r), p))| {
            if kind[i] == Kind::Medium {
                f(i, x, v, r, p)
            }
        });
}

/// The largest value of `f(i)` over all particles (exact, so independent of the order).
pub fn par_max(n: usize, f: impl Fn(usize) -> Real + Sync + Send) -> Real {
    (0..n)
        .into_par_iter()
        .with_min_len(CHUNK)
        .map(f)
        .reduce(|| 0.0, Real::max)
}
