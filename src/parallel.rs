//! The parallel loops of the solver and the neighbour lists: the only place that names rayon. Each loop writes one
//! slot per particle, so results are independent of the thread count.

use crate::math::{Real, Vec3};
use rayon::prelude::*;

const CHUNK: usize = 512;

/// `out[i] = f(i)` for every particle, in parallel.
pub fn par_map<T: Send>(out: &mut [T], f: impl Fn(usize) -> T + Sync + Send) {
    out.par_iter_mut()
        .with_min_len(CHUNK)
        .enumerate()
        .for_each(|(i, o)| *o = f(i));
}

/// `f(i, &mut a[i])` for every particle, in parallel.
pub fn par_for<A: Send>(a: &mut [A], f: impl Fn(usize, &mut A) + Sync + Send) {
    a.par_iter_mut()
        .with_min_len(CHUNK)
        .enumerate()
        .for_each(|(i, x)| f(i, x));
}

/// `f(i, &mut a[i], &mut b[i])` for every particle, in parallel.
pub fn par_zip2<A: Send, B: Send>(
    a: &mut [A],
    b: &mut [B],
    f: impl Fn(usize, &mut A, &mut B) + Sync + Send,
) {
    a.par_iter_mut()
        .zip(b.par_iter_mut())
        .with_min_len(CHUNK)
        .enumerate()
        .for_each(|(i, (x, y))| f(i, x, y));
}

/// `f(i, &mut a[i], &mut b[i], &mut c[i])` for every particle, in parallel.
pub fn par_zip3<A: Send, B: Send, C: Send>(
    a: &mut [A],
    b: &mut [B],
    c: &mut [C],
    f: impl Fn(usize, &mut A, &mut B, &mut C) + Sync + Send,
) {
    a.par_iter_mut()
        .zip(b.par_iter_mut())
        .zip(c.par_iter_mut())
        .with_min_len(CHUNK)
        .enumerate()
        .for_each(|(i, ((x, y), z))| f(i, x, y, z));
}

/// `f(i, &mut a[i], &mut b[i])` for every particle, in parallel, with what `f` returns
/// combined by `combine` from `identity`: a loop that updates the particles and measures them
/// on the way. `combine` must be exact (a minimum, a maximum) for the result to be independent
/// of the thread count.
pub fn par_zip2_reduce<A: Send, B: Send, R: Send + Sync + Copy>(
    a: &mut [A],
    b: &mut [B],
    identity: R,
    f: impl Fn(usize, &mut A, &mut B) -> R + Sync + Send,
    combine: impl Fn(R, R) -> R + Sync + Send,
) -> R {
    a.par_iter_mut()
        .zip(b.par_iter_mut())
        .with_min_len(CHUNK)
        .enumerate()
        .map(|(i, (x, y))| f(i, x, y))
        .reduce(|| identity, combine)
}

/// The largest value of `f(i)` over all particles (exact, so independent of the order).
pub fn par_max(n: usize, f: impl Fn(usize) -> Real + Sync + Send) -> Real {
    (0..n)
        .into_par_iter()
        .with_min_len(CHUNK)
        .map(f)
        .reduce(|| 0.0, Real::max)
}

/// The smallest value of `f(i)` over all particles (`u32::MAX` if there are none).
pub fn par_min(n: usize, f: impl Fn(usize) -> u32 + Sync + Send) -> u32 {
    (0..n)
        .into_par_iter()
        .with_min_len(CHUNK)
        .map(f)
        .reduce(|| u32::MAX, u32::min)
}

/// The componentwise smallest and largest of `f(i)` over all particles (exact, so independent
/// of the order; zeros if there are none).
pub fn par_bounds(n: usize, f: impl Fn(usize) -> Vec3 + Sync + Send) -> (Vec3, Vec3) {
    if n == 0 {
        return (Vec3::zeros(), Vec3::zeros());
    }
    let first = f(0);
    (0..n)
        .into_par_iter()
        .with_min_len(CHUNK)
        .map(|i| {
            let v = f(i);
            (v, v)
        })
        .reduce(|| (first, first), |(a, b), (c, d)| (a.inf(&c), b.sup(&d)))
}

/// `f(k, &mut a[k])` for every item of a short list of large work items (one per task).
pub fn par_each<A: Send>(a: &mut [A], f: impl Fn(usize, &mut A) + Sync + Send) {
    a.par_iter_mut().enumerate().for_each(|(k, x)| f(k, x));
}

/// `f(b)` for every block `b < blocks` in `phases` phases: in phase `k` the blocks `b` with
/// `b % phases == k` side by side (the schedule of the pair-once passes,
/// `neighbors::half_lists`, whose blocks of one phase never write to the same particle).
pub fn par_phases(blocks: usize, phases: usize, f: impl Fn(usize) + Sync + Send) {
    for k in 0..phases.min(blocks) {
        (k..blocks)
            .step_by(phases)
            .collect::<Vec<_>>()
            .into_par_iter()
            .for_each(&f);
    }
}

/// A slice that the tasks of [`par_phases`] share, each writing only elements no other
/// task of its phase writes (the caller's proof).
pub struct Disjoint<T>(*mut T, usize);

// SAFETY: the tasks write disjoint elements (the callers of `at`).
unsafe impl<T: Send> Sync for Disjoint<T> {}
unsafe impl<T: Send> Send for Disjoint<T> {}

impl<T> Disjoint<T> {
    pub fn new(s: &mut [T]) -> Self {
        Self(s.as_mut_ptr(), s.len())
    }

    /// The first element, for a pass that writes through it.
    pub fn ptr(&self) -> *mut T {
        self.0
    }

    /// Element `i`.
    ///
    /// # Safety
    /// No other task writes or reads element `i` meanwhile.
    #[allow(clippy::mut_from_ref)]
    pub unsafe fn at(&self, i: usize) -> &mut T {
        assert!(i < self.1);
        unsafe { &mut *self.0.add(i) }
    }
}
