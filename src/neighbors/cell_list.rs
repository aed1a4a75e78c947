//! Cell-linked list with cells of edge at least the kernel support, built by a counting sort.
//! After `sort`, particles of one cell are contiguous, cells in x-fastest order, so each
//! particle gathers from its 27 surrounding cells in a fixed order: sums do not depend on the
//! number of threads.

use crate::math::{Real, Vec3};

/// Most cells a grid may have (4 bytes each).
pub const MAX_CELLS: usize = 1 << 26;

/// The simulation box; periodic axes wrap, the others end the run if a particle leaves.
#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    pub min: Vec3,
    pub max: Vec3,
    pub periodic: [bool; 3],
}

impl Domain {
    pub fn length(&self) -> Vec3 {
        self.max - self.min
    }

    /// Wraps a position into the box along the periodic axes.
    #[inline]
    pub fn wrap(&self, p: &mut Vec3) {
        for a in 0..3 {
            if self.periodic[a] {
                let l = self.max[a] - self.min[a];
                if p[a] < self.min[a] {
                    p[a] += l;
                } else if p[a] >= self.max[a] {
                    p[a] -= l;
                }
            }
        }
    }

    /// Whether a position lies inside the box (periodic axes always count as inside).
    pub fn contains(&self, p: &Vec3) -> bool {
        (0..3).all(|a| self.periodic[a] || (p[a] >= self.min[a] && p[a] <= self.max[a]))
    }

    /// Minimum-image separation along the periodic axes.
    #[inline]
    pub fn separation(&self, a: &Vec3, b: &Vec3) -> Vec3 {
        let mut d = a - b;
        for k in 0..3 {
            if self.periodic[k] {
                let l = self.max[k] - self.min[k];
                if d[k] > 0.5 * l {
                    d[k] -= l;
                } else if d[k] < -0.5 * l {
                    d[k] += l;
                }
            }
        }
        d
    }
}

/// A uniform grid of cells over the domain.
#[derive(Clone, Debug)]
pub struct CellList {
    pub domain: Domain,
    radius: Real,
    dims: [usize; 3],
    inv_cell: Vec3,
    /// `cell_start[c]..cell_start[c+1]` are the (sorted) particles of cell `c`.
    cell_start: Vec<u32>,
    /// Cell of each sorted particle.
    cell_of: Vec<u32>,
    scratch_cell: Vec<u32>,
}

impl CellList {
    /// A grid for neighbours closer than `radius`. Periodic axes need at least 3 cells, so that
    /// no cell is visited twice.
    pub fn new(domain: Domain, radius: Real) -> Result<Self, String> {
        let len = domain.length();
        let mut dims = [1usize; 3];
        let mut inv_cell = Vec3::zeros();
        for a in 0..3 {
            if len[a] <= 0.0 || !len[a].is_finite() {
                return Err(format!(
                    "domain length along axis {a} is {} m, must be positive",
                    len[a]
                ));
            }
            let n = ((len[a] / radius).floor() as usize).max(1);
            if domain.periodic[a] && n < 3 {
                return Err(format!(
                    "periodic axis {a} is {} m long, must be at least 3 kernel supports ({} m)",
                    len[a],
                    3.0 * radius
                ));
            }
            if n > 1 << 20 {
                return Err(format!("domain along axis {a} has {n} cells, too many"));
            }
            dims[a] = n;
            inv_cell[a] = n as Real / len[a];
        }
        let ncell = dims[0]
            .checked_mul(dims[1])
            .and_then(|v| v.checked_mul(dims[2]))
            .filter(|&v| v <= MAX_CELLS)
            .ok_or_else(|| format!("domain has too many cells ({dims:?}); enlarge the spacing or shrink the domain"))?;
        Ok(Self {
            domain,
            radius,
            dims,
            inv_cell,
            cell_start: vec![0; ncell + 1],
            cell_of: Vec::new(),
            scratch_cell: Vec::new(),
        })
    }

    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    #[inline]
    fn cell_coords(&self, p: &Vec3) -> [usize; 3] {
        let mut c = [0usize; 3];
        for a in 0..3 {
            let f = ((p[a] - self.domain.min[a]) * self.inv_cell[a]).floor();
            c[a] = (f.max(0.0) as usize).min(self.dims[a] - 1);
        }
        c
    }

    #[inline]
    fn cell_index(&self, c: [usize; 3]) -> usize {
        c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])
    }

    /// Counting sort of the particles by cell. Returns the order (`order[k]` = old index of the
    /// particle now at `k`); the caller reorders its arrays with it. Stable: particles of one
    /// cell keep their previous relative order.
    pub fn sort(&mut self, pos: &[Vec3]) -> Vec<usize> {
        let ncell = self.cell_start.len() - 1;
        let mut cell = std::mem::take(&mut self.scratch_cell);
        cell.clear();
        cell.extend(
            pos.iter()
                .map(|p| self.cell_index(self.cell_coords(p)) as u32),
        );
        self.scratch_cell = cell;
        let counts = &mut self.cell_start;
        counts.iter_mut().for_each(|c| *c = 0);
        for &c in &self.scratch_cell {
            counts[c as usize + 1] += 1;
        }
        for c in 0..ncell {
            counts[c + 1] += counts[c];
        }
        let mut next: Vec<u32> = counts[..ncell].to_vec();
        let mut order = vec![0usize; pos.len()];
        for (i, &c) in self.scratch_cell.iter().enumerate() {
            let slot = &mut next[c as usize];
            order[*slot as usize] = i;
            *slot += 1;
        }
        self.cell_of.clear();
        self.cell_of
            .extend(order.iter().map(|&i| self.scratch_cell[i]));
        order
    }

    /// Calls `f(j, x_ij, r)` for every particle `j != i` with `r = |x_i - x_j| < radius`, in a
    /// fixed order. `pos` must be the sorted positions of the last `sort`. The three cells of a
    /// row along x are contiguous in memory, so each of the 9 rows is one range (unless it wraps
    /// around a periodic x axis).
    #[inline]
    pub fn for_each_neighbor(&self, i: usize, pos: &[Vec3], mut f: impl FnMut(usize, Vec3, Real)) {
        let ci = self.cell_of[i] as usize;
        let nx = self.dims[0];
        let c = [ci % nx, (ci / nx) % self.dims[1], ci / (nx * self.dims[1])];
        let r2max = self.radius * self.radius;
        let xi = pos[i];
        let periodic_any = self.domain.periodic.iter().any(|&p| p);
        let mut visit = |s: usize, e: usize| {
            for (j, xj) in pos.iter().enumerate().take(e).skip(s) {
                let xij = if periodic_any {
                    self.domain.separation(&xi, xj)
                } else {
                    xi - xj
                };
                let r2 = xij.norm_squared();
                if r2 < r2max && j != i {
                    f(j, xij, r2.sqrt());
                }
            }
        };
        let x_wraps = self.domain.periodic[0] && (c[0] == 0 || c[0] + 1 == nx);
        let (x_lo, x_hi) = (c[0].saturating_sub(1), (c[0] + 1).min(nx - 1));
        for dz in -1i64..=1 {
            let Some(z) = self.neighbor_coord(c[2], dz, 2) else {
                continue;
            };
            for dy in -1i64..=1 {
                let Some(y) = self.neighbor_coord(c[1], dy, 1) else {
                    continue;
                };
                if x_wraps {
                    for dx in -1i64..=1 {
                        if let Some(x) = self.neighbor_coord(c[0], dx, 0) {
                            let cell = self.cell_index([x, y, z]);
                            visit(
                                self.cell_start[cell] as usize,
                                self.cell_start[cell + 1] as usize,
                            );
                        }
                    }
                } else {
                    let first = self.cell_index([x_lo, y, z]);
                    let last = self.cell_index([x_hi, y, z]);
                    visit(
                        self.cell_start[first] as usize,
                        self.cell_start[last + 1] as usize,
                    );
                }
            }
        }
    }

    #[inline]
    fn neighbor_coord(&self, c: usize, d: i64, axis: usize) -> Option<usize> {
        let n = self.dims[axis] as i64;
        let v = c as i64 + d;
        if v >= 0 && v < n {
            Some(v as usize)
        } else if self.domain.periodic[axis] {
            Some(v.rem_euclid(n) as usize)
        } else {
            None
        }
    }
}
