//! The neighbourhood of a run: the cell list of the last sort, the Verlet lists built on it,
//! and the indices that depend on the sorted order (the slot of each particle id, the slots of
//! the wall particles, the medium count before each slot). The particles are reordered by cell
//! at every sort, so that a particle's neighbours lie close to it in memory.

use super::{CellList, Domain, VerletLists};
use crate::math::{Real, Vec3};
use crate::parallel::par_for;
use crate::particles::{Kind, Particles};

/// Skin of the water's Verlet lists, as a fraction of the kernel support (rebuilt once the
/// particles' displacements span more than it, `verlet_list`): with the lists grouped by
/// distance, 0.15 gives the bench's 200k dam break its fastest steps (0.1 and 0.2 are slower).
const SKIN: Real = 0.15;

/// The Verlet skin of a scene: [`SKIN`] of the support, narrowed so that every periodic axis
/// still holds the 5 cells of `(support + skin) / 2` that a scan across it needs (a slab 8
/// spacings thick at `h = 1.5 Δd` is 2.67 supports: skin 0.067 support there, lists rebuilt more
/// often, results the same). An axis shorter than 2.5 supports gets no skin, and the cell list
/// refuses it.
fn list_skin(domain: &Domain, support: Real) -> Real {
    let len = domain.length();
    (0..3)
        .filter(|&a| domain.periodic[a])
        // 5 cells of `reach / 2` fit in `len / 2.5`; a hair less, so that the cell count,
        // `floor(len / (reach / 2))`, does not round down to 4.
        .map(|a| len[a] / 2.5 * (1.0 - 1e-9) - support)
        .fold(SKIN * support, Real::min)
        .max(0.0)
}

/// Cells, lists and the sorted order's indices.
pub struct Neighbourhood {
    pub cells: CellList,
    /// Verlet lists, rebuilt (with a sort) only when they stop holding.
    pub lists: VerletLists,
    /// Scratch of the in-place reorder.
    sort_done: Vec<bool>,
    /// Slot of each particle id after the last sort (filled only when the scene has bodies).
    pub slot: Vec<usize>,
    /// Slots of the wall particles after the last sort (scenes with walls).
    pub wall_slots: Vec<u32>,
    /// `medium_before[k]`: moving (medium and body) particles among the first `k` sorted slots
    /// (scenes with walls).
    pub medium_before: Vec<u32>,
    has_walls: bool,
    has_bodies: bool,
}

impl Neighbourhood {
    /// The neighbourhood of `particles` in `domain` for a kernel of support `support`; nothing
    /// is sorted yet.
    pub fn new(
        domain: &Domain,
        support: Real,
        particles: &Particles,
        has_bodies: bool,
    ) -> Result<Self, String> {
        let cells = CellList::with_skin(domain.clone(), support, list_skin(domain, support))?;
        let lists = VerletLists::new(&cells);
        Ok(Self {
            cells,
            lists,
            sort_done: Vec::new(),
            slot: Vec::new(),
            wall_slots: Vec::new(),
            medium_before: Vec::new(),
            has_walls: particles.kind.contains(&Kind::Wall),
            has_bodies,
        })
    }

    pub fn has_walls(&self) -> bool {
        self.has_walls
    }

    /// Wraps the particles into the domain along its periodic axes, sorts them by cell,
    /// reorders `carried` (a per-particle array of the step) with them, and rebuilds the
    /// indices and the Verlet lists.
    pub fn sort(&mut self, p: &mut Particles, carried: Option<(&mut Vec<Vec3>, &mut Vec<Vec3>)>) {
        let domain = &self.cells.domain;
        if domain.periodic.iter().any(|&a| a) {
            par_for(&mut p.pos, |_, x| domain.wrap(x));
        }
        let order = self.cells.sort(&p.pos);
        p.reorder(order, &mut self.sort_done);
        if let Some((values, scratch)) = carried {
            scratch.clear();
            scratch.extend(order.iter().map(|&o| values[o as usize]));
            std::mem::swap(values, scratch);
        }
        self.index_sorted(p);
        self.lists
            .build(&self.cells, &p.pos, &p.kind, &self.medium_before);
    }

    /// Puts back the lists of a checkpoint: the particles were saved in the order of the sort
    /// that built the lists, by the cells of `origin`, so sorting by those cells again moves
    /// none of them, and the lists built from them are the ones the interrupted run was using.
    pub fn restore(&mut self, p: &Particles, origin: &[Vec3]) -> Result<(), String> {
        if origin.len() != p.len() {
            return Err(format!(
                "the checkpoint holds {} neighbour-list positions for {} particles",
                origin.len(),
                p.len()
            ));
        }
        let order = self.cells.sort(origin);
        if order.iter().enumerate().any(|(k, &o)| o as usize != k) {
            return Err(
                "the checkpoint's particles are not in the order of its neighbour lists".into(),
            );
        }
        self.index_sorted(p);
        self.lists
            .build(&self.cells, origin, &p.kind, &self.medium_before);
        Ok(())
    }

    /// Whether the lists no longer hold for the positions `pos`.
    pub fn stale(&self, pos: &[Vec3]) -> bool {
        self.lists.stale(pos)
    }

    /// The slots of the wall particles, the medium count before each slot, and the slot of each
    /// particle id, for the order of the last sort.
    fn index_sorted(&mut self, p: &Particles) {
        if self.has_walls {
            let kind = &p.kind;
            self.wall_slots.clear();
            self.wall_slots
                .extend((0..kind.len() as u32).filter(|&i| kind[i as usize] == Kind::Wall));
            // Moving particles before each sorted slot, so that a wall particle with no medium
            // in its stencil (a dry wall) is known without scanning its neighbours.
            self.medium_before.clear();
            self.medium_before.push(0);
            let mut count = 0u32;
            for &k in kind.iter() {
                count += k.moves() as u32;
                self.medium_before.push(count);
            }
        }
        if self.has_bodies {
            p.fill_slots(&mut self.slot);
        }
    }
}
