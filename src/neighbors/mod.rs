//! Neighbour search: a cell-linked list built by counting sort (particles reordered by cell),
//! Verlet lists kept across steps on top of it, and a brute-force reference used by the tests.
pub mod brute_force;
pub mod cell_list;
pub mod half_lists;
pub mod neighbourhood;
pub mod verlet_list;
pub use cell_list::{CellList, Domain};
pub use half_lists::HalfLists;
pub use neighbourhood::Neighbourhood;
pub use verlet_list::VerletLists;

use crate::math::{Real, Vec3};

/// A per-particle record a neighbour search can scan: a position, or a pass's packed record of
/// everything it reads of a neighbour (`physics::fluid_rates`).
pub trait Located {
    fn position(&self) -> Vec3;
}

/// [`Located`] for packed records whose position is their field `pos`.
#[macro_export]
macro_rules! located_by_pos {
    ($($t:ty),+) => {
        $(impl $crate::neighbors::Located for $t {
            #[inline(always)]
            fn position(&self) -> $crate::math::Vec3 {
                self.pos
            }
        })+
    };
}

impl Located for Vec3 {
    #[inline(always)]
    fn position(&self) -> Vec3 {
        *self
    }
}

/// What a pass asks of a neighbour search: visit every particle `j != i` closer than the kernel
/// support, in an order fixed by the last sort (so that sums do not depend on the threads).
pub trait Neighbors: Sync {
    /// Calls `f(j, x_ij, r)` for each neighbour `j` of `i`, `x_ij = x_i - x_j` to the nearest
    /// periodic image, `r = |x_ij|`, for the positions of the records `at` (in sorted order).
    fn for_each_neighbor<T: Located>(&self, i: usize, at: &[T], f: impl FnMut(usize, Vec3, Real));

    /// Whether wall particle `i` may have a medium particle among its neighbours
    /// (`medium_before[k]`: medium particles among the first `k` sorted slots). A wall for
    /// which this is false has dry sums, and its scan is skipped.
    fn any_medium_near(&self, i: usize, medium_before: &[u32]) -> bool;
}

impl Neighbors for CellList {
    #[inline(always)]
    fn for_each_neighbor<T: Located>(&self, i: usize, at: &[T], f: impl FnMut(usize, Vec3, Real)) {
        CellList::for_each_neighbor(self, i, at, f)
    }

    fn any_medium_near(&self, i: usize, medium_before: &[u32]) -> bool {
        self.any_in_stencil(i, medium_before)
    }
}
