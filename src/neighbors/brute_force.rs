//! All-pairs neighbour search: the O(N²) reference the cell list is tested against.

use super::Domain;
use crate::math::{Real, Vec3};

/// Sorted indices `j != i` with minimum-image distance below `radius`.
pub fn neighbors(domain: &Domain, pos: &[Vec3], i: usize, radius: Real) -> Vec<usize> {
    (0..pos.len())
        .filter(|&j| j != i && domain.separation(&pos[i], &pos[j]).norm() < radius)
        .collect()
}
