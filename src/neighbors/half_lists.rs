//! Each pair of the Verlet lists once, for the passes that compute a pair for both of its
//! particles (`physics::fluid_rates_once_avx2`), and the blocks those passes run in so that
//! their sums do not depend on the threads.
//!
//! A pair of moving particles belongs to the one from which the other lies less than half the
//! particle count ahead in the sorted order, read circularly (so that a neighbour across a
//! periodic face, at the other end of the order, is close behind or ahead). Non-moving
//! neighbours (walls, excluded particles) have no rates: each of a moving particle's is its own,
//! one-sided. The sorted order is cut into blocks so that a block's pairs reach only itself and
//! the next `P - 1` blocks (circularly), `P` the phases: the blocks of one phase (every `P`th)
//! run side by side, phase after phase, and each particle's sum is added up in an order fixed
//! by the blocks, which depend on the particle count and the lists only.

use super::verlet_list::INDEX_MASK;
use super::VerletLists;
use crate::parallel::par_each;
use crate::particles::Kind;

/// Particles per chunk of the build (a build's unit of parallel work).
const CHUNK_BITS: u32 = 10;

#[derive(Clone, Debug, Default)]
struct Chunk {
    /// Per particle: start of its owned pairs, start of its one-sided pairs (two entries each,
    /// and one past the end).
    start: Vec<u32>,
    entries: Vec<u32>,
    /// The farthest owned pair's circular distance in the order.
    reach: usize,
}

/// The owned pairs of every particle, from one build of the Verlet lists.
#[derive(Clone, Debug, Default)]
pub struct HalfLists {
    /// The lists' build these come from (`VerletLists::builds`); `None` before the first.
    builds: Option<u64>,
    chunks: Vec<Chunk>,
    /// Block boundaries in the sorted order (blocks + 1 of them).
    bounds: Vec<usize>,
    /// Phases of the schedule: the blocks `b` with the same `b % phases` run side by side.
    phases: usize,
}

/// Whether the pair (`i`, `j`) of moving particles belongs to `i`: `j` lies less than half of
/// `n` ahead of `i`, circularly (exactly half: the lower index).
fn owns(i: usize, j: usize, n: usize) -> bool {
    let ahead = (j + n - i) % n;
    let behind = n - ahead;
    ahead < behind || (ahead == behind && i < j)
}

impl HalfLists {
    /// Brings these up to date with `lists` (a no-op if they are of its last build).
    pub fn update(&mut self, lists: &VerletLists, kind: &[Kind]) {
        if self.builds == Some(lists.builds()) {
            return;
        }
        self.builds = Some(lists.builds());
        let n = kind.len();
        self.chunks
            .resize(n.div_ceil(1 << CHUNK_BITS), Chunk::default());
        par_each(&mut self.chunks, |c, chunk| {
            chunk.start.clear();
            chunk.entries.clear();
            chunk.reach = 0;
            let first = c << CHUNK_BITS;
            for i in first..(first + (1 << CHUNK_BITS)).min(n) {
                chunk.start.push(chunk.entries.len() as u32);
                let list = if kind[i].moves() { lists.list(i) } else { &[] };
                for &e in list {
                    let j = (e & INDEX_MASK) as usize;
                    if kind[j].moves() && owns(i, j, n) {
                        chunk.entries.push(e);
                        chunk.reach = chunk.reach.max((j + n - i) % n);
                    }
                }
                chunk.start.push(chunk.entries.len() as u32);
                chunk.entries.extend(
                    list.iter()
                        .filter(|&&e| !kind[(e & INDEX_MASK) as usize].moves()),
                );
            }
            chunk.start.push(chunk.entries.len() as u32);
        });
        let reach = self.chunks.iter().map(|c| c.reach).max().unwrap_or(0);
        (self.phases, self.bounds) = schedule(n, reach.max(1));
    }

    /// Block boundaries in the sorted order: block `b` is `bounds[b]..bounds[b + 1]`.
    pub fn bounds(&self) -> &[usize] {
        &self.bounds
    }

    /// Phases of the schedule: a block's owned pairs reach only its own particles and those of
    /// the next `phases - 1` blocks (circularly), and the block count is a multiple of
    /// `phases`, so the blocks `b` of one `b % phases` write to disjoint particles.
    pub fn phases(&self) -> usize {
        self.phases
    }

    /// Particle `i`'s owned pairs (with moving particles) and its one-sided ones (with
    /// non-moving particles), as entries of the Verlet lists, each in the lists' order.
    #[inline]
    pub fn of(&self, i: usize) -> (&[u32], &[u32]) {
        let chunk = &self.chunks[i >> CHUNK_BITS];
        let k = 2 * (i & ((1 << CHUNK_BITS) - 1));
        let s = &chunk.start[k..k + 3];
        let (a, b, c) = (s[0] as usize, s[1] as usize, s[2] as usize);
        (&chunk.entries[a..b], &chunk.entries[b..c])
    }
}

/// Tasks per phase the schedule aims at: enough that threads finishing early find work.
const TASKS_PER_PHASE: usize = 8;

/// The phases and block boundaries of `n` particles whose owned pairs reach `reach` ahead:
/// with `P` phases, blocks at least `reach / (P - 1)` long, their count a multiple of `P`. The
/// fewest phases that give [`TASKS_PER_PHASE`] blocks a phase, else the most blocks a phase
/// (at most 8 phases); one block if no schedule has two a phase.
fn schedule(n: usize, reach: usize) -> (usize, Vec<usize>) {
    let blocks_of = |phases: usize| {
        let shortest = reach.div_ceil(phases - 1);
        let blocks = n / shortest.max(1);
        blocks - blocks % phases
    };
    let mut best = (1, 1);
    for phases in 2..=8 {
        let blocks = blocks_of(phases);
        if blocks / phases > best.1 / best.0 {
            best = (phases, blocks);
        }
        if blocks / phases >= TASKS_PER_PHASE {
            break;
        }
    }
    if best.1 / best.0 < 2 {
        best = (1, 1);
    }
    let (phases, blocks) = best;
    (phases, (0..=blocks).map(|b| b * n / blocks).collect())
}

#[cfg(test)]
mod tests {
    use super::{owns, schedule};

    #[test]
    fn a_block_reaches_only_the_blocks_of_its_phase_window() {
        for (n, reach) in [
            (10, 9),
            (100, 7),
            (1000, 130),
            (20_000, 4_000),
            (195_112, 12_000),
        ] {
            let (phases, bounds) = schedule(n, reach);
            let blocks = bounds.len() - 1;
            assert_eq!(blocks % phases, 0, "n {n}, reach {reach}");
            if blocks == 1 {
                continue;
            }
            for b in 0..blocks {
                // Block `b`'s farthest write, `reach` past its last particle, must fall before
                // the end of block `b + phases - 1` (circularly: unrolled past `n`).
                let far = bounds[b + 1] - 1 + reach;
                let last = b + phases - 1;
                let end = bounds[last % blocks + 1] + if last >= blocks { n } else { 0 };
                assert!(far < end, "n {n}, reach {reach}, block {b}");
            }
        }
    }

    #[test]
    fn every_pair_has_exactly_one_owner() {
        for n in [1, 2, 3, 4, 7, 10] {
            for i in 0..n {
                for j in 0..n {
                    if i != j {
                        assert!(owns(i, j, n) != owns(j, i, n), "n {n}, pair ({i}, {j})");
                    }
                }
            }
        }
    }
}
