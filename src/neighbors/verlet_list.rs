//! Verlet neighbour lists (Verlet 1967, Phys. Rev. 159, 98-103): the particles closer than the
//! support `r` plus a skin `s`, found once by a scan of the cell list and reused for every pass
//! of the following steps while no pair inside the support can be missing. A pass then visits
//! about 84 listed candidates per particle (skin 0.15 support, 55 in the support) instead of the
//! 210 of a cell stencil of half-support cells, and the build's cell scan (cells wider by half
//! the skin, 310 candidates) is paid once per build.
//!
//! When to rebuild: a pair closer than `r` now but not listed was `r + s` apart or more at the
//! build, so its displacements since differ by more than `s`: `|d_i - d_j| > s`. For any vector
//! `u`, `|d_i - d_j| <= |d_i - u| + |d_j - u|`; with `u` the centre of the box that bounds every
//! displacement, both terms are at most half the box's diagonal. So the lists hold while that
//! diagonal is at most `s`. This is the usual "a particle moved half the skin" test made blind
//! to a common motion: a block of water moving at 3 m/s past fixed walls spans displacements
//! from 0 to its own, and keeps its lists twice as long as with the usual test.
//!
//! Each list holds, in the order of the cell scan that built it, first the candidates that
//! were within half the support at the build, then those within the support, then those in the
//! skin; each entry carries the periodic image shift the scan added to `x_i - x_j` (a code in
//! its top bits), so that a pass needs no minimum-image test. The grouping is for the branch
//! predictor: the in-support test of a pass and the cubic spline's two pieces then change
//! outcome about twice per list instead of at random (cachegrind, 20k dam break: these two
//! branches were 57 % of a water run's mispredicted branches, most of them the in-support test).
//! Wall particles list only medium and body particles: the wall stage reads nothing else.

use super::cell_list::image_shifts;
use super::{CellList, Located, Neighbors};
use crate::math::{Real, Vec3};
use crate::parallel::{par_bounds, par_each};
use crate::particles::Kind;

/// Most particles the lists can index: the top bits of an entry hold its image-shift code.
pub const MAX_PARTICLES: usize = 1 << SHIFT_BITS;
pub const SHIFT_BITS: u32 = 27;
pub const INDEX_MASK: u32 = (1 << SHIFT_BITS) - 1;

/// Particles per block of lists, as a power of two: from 2^6 to 2^10, and at least 32 blocks
/// where the particles allow. Blocks are built in parallel, each into its own buffers, so a
/// build scans the cells once and copies nothing; the lists are the same whatever the blocks.
/// Small blocks for a small scene, so that its build splits evenly over the threads (in blocks
/// of 1024, a 3k scene would have three, and one of two threads would build two).
fn block_bits(n: usize) -> u32 {
    (n / 32).max(1).ilog2().clamp(6, 10)
}

/// The lists of a block of consecutive sorted particles.
#[derive(Clone, Debug, Default)]
struct Block {
    /// `neighbours[start[k]..start[k + 1]]` is the list of the block's `k`-th particle.
    start: Vec<u32>,
    neighbours: Vec<u32>,
    /// Scratch of a build: a particle's candidates within half the support, in the outer half,
    /// and in the skin.
    inner: Vec<u32>,
    outer: Vec<u32>,
    skin: Vec<u32>,
}

/// The lists of every particle, and the positions they were built from.
#[derive(Clone, Debug)]
pub struct VerletLists {
    periodic: bool,
    /// The 27 image shifts, by code `c_x + 3 c_y + 9 c_z` (per axis 0: none, 1: `+L`, 2: `-L`).
    shifts: [Vec3; 27],
    radius: Real,
    skin: Real,
    /// Particles per block: `1 << block_bits`.
    block_bits: u32,
    blocks: Vec<Block>,
    /// Positions at the last build (m), in the particles' order.
    origin: Vec<Vec3>,
    /// How many builds these lists have had (what derived lists compare to know they are stale).
    builds: u64,
}

impl VerletLists {
    /// Empty lists for the radius and skin of `cells` (the grid every `build` scans, so that
    /// the candidates' reach and the rebuild test's skin are one number); `build` fills them.
    pub fn new(cells: &CellList) -> Self {
        let domain = &cells.domain;
        Self {
            periodic: domain.periodic.iter().any(|&p| p),
            shifts: image_shifts(domain),
            radius: cells.radius(),
            skin: cells.skin(),
            block_bits: 10,
            blocks: Vec::new(),
            origin: Vec::new(),
            builds: 0,
        }
    }

    /// Positions the lists were built from.
    pub fn origin(&self) -> &[Vec3] {
        &self.origin
    }

    /// Rebuilds every list from `cells` (the grid of `new`, sorted by `pos`). Wall particles
    /// without medium in their stencil (`medium_before`, see [`Neighbors::any_medium_near`])
    /// get empty lists without a scan. At most [`MAX_PARTICLES`] particles.
    pub fn build(&mut self, cells: &CellList, pos: &[Vec3], kind: &[Kind], medium_before: &[u32]) {
        let n = pos.len();
        assert!(
            n <= MAX_PARTICLES,
            "Verlet lists index at most 2^27 particles"
        );
        self.origin.clear();
        self.origin.extend_from_slice(pos);
        self.builds += 1;
        self.block_bits = block_bits(n);
        let block_len = 1 << self.block_bits;
        self.blocks.resize(n.div_ceil(block_len), Block::default());
        // Squared bounds of the groups: half the support, the support.
        let (half2, radius2) = (0.25 * self.radius * self.radius, self.radius * self.radius);
        par_each(&mut self.blocks, |b, block| {
            let Block {
                start,
                neighbours,
                inner,
                outer,
                skin,
            } = block;
            start.clear();
            neighbours.clear();
            start.push(0);
            for i in b * block_len..((b + 1) * block_len).min(n) {
                let wall = kind[i] == Kind::Wall;
                inner.clear();
                outer.clear();
                skin.clear();
                // An excluded particle has no neighbours and is no one's.
                let lost = kind[i] == Kind::Lost;
                if !lost && (!wall || cells.any_in_stencil(i, medium_before)) {
                    cells.for_each_candidate(i, pos, |j, r2, code| {
                        if (wall && kind[j] == Kind::Wall) || kind[j] == Kind::Lost {
                            return;
                        }
                        // The neighbour's index, and the code of its image shift in the top bits.
                        let e = j as u32 | (code << SHIFT_BITS);
                        if r2 < half2 {
                            inner.push(e);
                        } else if r2 < radius2 {
                            outer.push(e);
                        } else {
                            skin.push(e);
                        }
                    });
                }
                neighbours.extend_from_slice(inner);
                neighbours.extend_from_slice(outer);
                neighbours.extend_from_slice(skin);
                start.push(neighbours.len() as u32);
            }
        });
    }

    /// Whether the lists may miss a pair: the box bounding the particles' displacements since
    /// the last build has a diagonal longer than the skin (module doc), or there was no build,
    /// or the particle count changed.
    pub fn stale(&self, pos: &[Vec3]) -> bool {
        if self.origin.len() != pos.len() || self.blocks.is_empty() {
            return true;
        }
        let (lo, hi) = par_bounds(pos.len(), |i| pos[i] - self.origin[i]);
        self.stale_by(lo, hi)
    }

    /// [`VerletLists::stale`] from the componentwise least and greatest displacement `lo`,
    /// `hi` of every particle since the build, measured by the caller (the kick-drift loop,
    /// `solver::integrate`) from [`VerletLists::origin`].
    pub fn stale_by(&self, lo: Vec3, hi: Vec3) -> bool {
        self.blocks.is_empty() || (hi - lo).norm_squared() > self.skin * self.skin
    }

    /// The image shifts by code, if any axis is periodic.
    pub fn shifts(&self) -> Option<&[Vec3; 27]> {
        self.periodic.then_some(&self.shifts)
    }

    /// How many builds these lists have had.
    pub fn builds(&self) -> u64 {
        self.builds
    }

    /// Squared radius of the support.
    pub fn radius2(&self) -> Real {
        self.radius * self.radius
    }

    /// The raw entries of `i`'s list (index in the low bits, image code in the top ones).
    #[inline(always)]
    pub fn list(&self, i: usize) -> &[u32] {
        let block = &self.blocks[i >> self.block_bits];
        let k = i & ((1 << self.block_bits) - 1);
        &block.neighbours[block.start[k] as usize..block.start[k + 1] as usize]
    }
}

impl Neighbors for VerletLists {
    /// The listed candidates of `i` inside the support, in the list's order (grouped by
    /// distance at the build, each group in the building scan's order).
    /// `pos` may have moved since the build (while `stale` is false), but not been wrapped
    /// across a periodic face (the solver wraps at the sort): `x_i - x_j` takes the image
    /// shift of the build, as the cell scan does.
    #[inline(always)]
    fn for_each_neighbor<T: Located>(
        &self,
        i: usize,
        pos: &[T],
        mut f: impl FnMut(usize, Vec3, Real),
    ) {
        let r2max = self.radius * self.radius;
        let xi = pos[i].position();
        for &e in self.list(i) {
            let j = (e & INDEX_MASK) as usize;
            let mut xij = xi - pos[j].position();
            if self.periodic {
                xij += self.shifts[(e >> SHIFT_BITS) as usize];
            }
            let r2 = xij.norm_squared();
            if r2 < r2max {
                f(j, xij, r2.sqrt());
            }
        }
    }

    fn any_medium_near(&self, i: usize, _medium_before: &[u32]) -> bool {
        !self.list(i).is_empty()
    }
}
