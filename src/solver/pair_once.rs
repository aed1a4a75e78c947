//! The water passes and the soil force pass pair-once (`physics::fluid_rates_once_avx2`,
//! `physics::soil::rates_once_avx2`) over every particle: each
//! block of the sorted order in its task (`neighbors::half_lists`), phase after phase, then each particle's own sum and its partners' added. The order of
//! every addition is fixed by the blocks, which depend on the lists only: the same bytes on any
//! number of threads.

use crate::math::{Real, Vec3};
use crate::neighbors::{HalfLists, VerletLists};
use crate::parallel::{par_phases, par_zip2, par_zip3, Disjoint};
use crate::particles::Kind;
use crate::physics::fluid_rates::{ContinuityIn, MomentumIn, WaterPass};
use crate::physics::pair_passes::PairPasses;
use crate::physics::soil::rates_packed::{SoilMomentumIn, SoilPass};

/// `v` as `n` zeros: kept as it is if it has `n` rows already, since every pass leaves its
/// partners' rows zero (it takes each row as it adds it), so that no pass clears them first.
fn zeros<T: Default + Clone>(v: &mut Vec<T>, n: usize) {
    if v.len() != n {
        v.clear();
        v.resize(n, T::default());
    }
}

/// The force pass: every particle's acceleration (gravity included; walls zero) and pairs in
/// the support into `acc` and `pairs`; `partner` is scratch (all zeros, as the passes leave
/// it, or of another length). `half` must be up to date with `lists` (`HalfLists::update`).
///
/// # Panics
/// If `form` has no pair-once form (`PairPasses::pair_once`) or `pass` corrects gradients.
pub fn water_force(
    form: PairPasses,
    pass: &WaterPass,
    records: &[MomentumIn],
    lists: &VerletLists,
    half: &HalfLists,
    kind: &[Kind],
    rates: (&mut Vec<[Real; 4]>, &mut [Vec3], &mut [u32]),
) {
    assert!(form.pair_once() && pass.correction.is_none());
    // SAFETY: `form` has the pair-once form (asserted); `force` passes the caller's promise on.
    let one =
        |i, rows| unsafe { form.acceleration_once(pass, records, lists, half.of(i), i, rows) };
    force(half, kind, pass.gravity, rates, one);
}

/// The force passes' schedule: `one(i, rows)` (particle `i`'s own sum and pair count, its
/// partners' shares added to `rows`) for every non-wall particle, block by block in the phases
/// of `half`, then each particle's own sum, its partners' and gravity added.
fn force(
    half: &HalfLists,
    kind: &[Kind],
    gravity: Vec3,
    (partner, acc, pairs): (&mut Vec<[Real; 4]>, &mut [Vec3], &mut [u32]),
    one: impl Fn(usize, *mut [Real; 4]) -> (Vec3, u32) + Sync + Send,
) {
    zeros(partner, kind.len());
    let bounds = half.bounds();
    let rows = Disjoint::new(partner);
    let (own, count) = (Disjoint::new(acc), Disjoint::new(pairs));
    par_phases(bounds.len() - 1, half.phases(), |b| {
        for i in (bounds[b]..bounds[b + 1]).filter(|&i| kind[i] != Kind::Wall) {
            // SAFETY: block `b`'s owned pairs name particles of blocks `b` to
            // `b + phases - 1` only (`HalfLists::phases`), which no other task of this phase
            // touches, and `i` is of block `b`.
            unsafe { (*own.at(i), *count.at(i)) = one(i, rows.ptr()) };
        }
    });
    par_zip3(acc, pairs, partner, |i, a, n, row| {
        let r = std::mem::take(row);
        if kind[i] == Kind::Wall {
            (*a, *n) = (Vec3::zeros(), 0);
        } else {
            *a = (*a + Vec3::new(r[0], r[1], r[2])) + gravity;
            *n += r[3] as u32;
        }
    });
}

/// The continuity pass: every particle's `Dρ/Dt` (non-moving particles: zero) into `drho`,
/// as [`water_force`].
///
/// # Panics
/// If `form` has no pair-once form.
pub fn water_continuity(
    form: PairPasses,
    pass: &WaterPass,
    records: &[ContinuityIn],
    lists: &VerletLists,
    half: &HalfLists,
    kind: &[Kind],
    (partner, drho): (&mut Vec<Real>, &mut [Real]),
) {
    assert!(form.pair_once());
    zeros(partner, kind.len());
    let bounds = half.bounds();
    let rows = Disjoint::new(partner);
    let own = Disjoint::new(drho);
    par_phases(bounds.len() - 1, half.phases(), |b| {
        for i in (bounds[b]..bounds[b + 1]).filter(|&i| kind[i].moves()) {
            // SAFETY: `form` has the pair-once form (asserted); the rows as in `force`.
            unsafe {
                *own.at(i) = form.continuity_once(pass, records, lists, half.of(i), i, rows.ptr());
            }
        }
    });
    par_zip2(drho, partner, |i, d, row| {
        let r = std::mem::take(row);
        *d = if kind[i].moves() { *d + r } else { 0.0 };
    });
}

/// The soil force pass: every particle's acceleration (gravity included; walls zero) and pairs
/// in the support, as [`water_force`].
///
/// # Panics
/// If `form` has no pair-once form.
pub fn soil_force(
    form: PairPasses,
    pass: &SoilPass,
    records: &[SoilMomentumIn],
    lists: &VerletLists,
    half: &HalfLists,
    kind: &[Kind],
    rates: (&mut Vec<[Real; 4]>, &mut [Vec3], &mut [u32]),
) {
    assert!(form.pair_once());
    // SAFETY: as in `water_force`.
    let one =
        |i, rows| unsafe { form.soil_acceleration_once(pass, records, lists, half.of(i), i, rows) };
    force(half, kind, pass.gravity, rates, one);
}
