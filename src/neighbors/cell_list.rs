//! Cell-linked list with cells of edge at least half the kernel support, built by a counting
//! sort. After `sort`, particles of one cell are contiguous, cells in x-fastest order, so each
//! particle gathers from its 5 x 5 x 5 surrounding cells in a fixed order: sums do not depend on
//! the number of threads. With cells of half the support `r` the scanned volume is
//! `(5 r/2)³ = 15.6 r³` instead of `(3 r)³ = 27 r³` with cells of `r`: 1.7 times fewer
//! candidates per particle for the same neighbours (the sphere of support is `4.2 r³`).

use super::Located;
use crate::math::{Real, Vec3};
use std::mem::MaybeUninit;

/// Most cells a grid may have (4 bytes each).
pub const MAX_CELLS: usize = 1 << 26;

/// Cells visited on each side of a particle's cell (cells are half a support wide).
const REACH: usize = 2;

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

    /// The point of the box nearest to `p` along the axes that are not periodic.
    pub fn clamp(&self, p: &Vec3) -> Vec3 {
        Vec3::from_fn(|a, _| {
            if self.periodic[a] {
                p[a]
            } else {
                p[a].clamp(self.min[a], self.max[a])
            }
        })
    }

    /// Minimum-image separation along the periodic axes.
    #[inline]
    pub fn separation(&self, a: &Vec3, b: &Vec3) -> Vec3 {
        self.nearest_image(a - b)
    }

    /// The image of a separation `d` nearest to zero along the periodic axes.
    #[inline]
    pub fn nearest_image(&self, mut d: Vec3) -> Vec3 {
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
    /// Distance a particle may move after a sort while the cells still find all its
    /// neighbours closer than `radius` (m); the cells are `(radius + skin) / 2` wide.
    skin: Real,
    dims: [usize; 3],
    inv_cell: Vec3,
    /// `cell_start[c]..cell_start[c+1]` are the (sorted) particles of cell `c`.
    cell_start: Vec<u32>,
    /// Cell of each sorted particle.
    cell_of: Vec<u32>,
    scratch_cell: Vec<u32>,
    next: Vec<u32>,
    order: Vec<u32>,
}

impl CellList {
    /// A grid for neighbours closer than `radius`, with cells of edge at least `radius / 2`.
    /// Periodic axes need at least 5 cells (2.5 radii), so that no cell is visited twice.
    pub fn new(domain: Domain, radius: Real) -> Result<Self, String> {
        Self::with_skin(domain, radius, 0.0)
    }

    /// A grid whose cells are `(radius + skin) / 2` wide: after a sort, the scans find every
    /// neighbour closer than `radius` as long as no particle has moved more than `skin / 2`
    /// (two particles then were closer than `radius + skin` at the sort).
    pub fn with_skin(domain: Domain, radius: Real, skin: Real) -> Result<Self, String> {
        let len = domain.length();
        let reach = radius + skin;
        let mut dims = [1usize; 3];
        let mut inv_cell = Vec3::zeros();
        for a in 0..3 {
            if len[a] <= 0.0 || !len[a].is_finite() {
                return Err(format!(
                    "domain length along axis {a} is {} m, must be positive",
                    len[a]
                ));
            }
            let n = ((len[a] / (0.5 * reach)).floor() as usize).max(1);
            if domain.periodic[a] && n < 2 * REACH + 1 {
                return Err(format!(
                    "key `domain.max`: periodic axis {a} is {} m long, must be at least 2.5 kernel supports ({:.6} m)",
                    len[a],
                    2.5 * reach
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
            skin,
            dims,
            inv_cell,
            cell_start: vec![0; ncell + 1],
            cell_of: Vec::new(),
            scratch_cell: Vec::new(),
            next: Vec::new(),
            order: Vec::new(),
        })
    }

    /// Radius of the neighbours the scans find (m).
    pub fn radius(&self) -> Real {
        self.radius
    }

    /// Skin the cells were widened by (m); the reach of a Verlet list built from them.
    pub fn skin(&self) -> Real {
        self.skin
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
    /// cell keep their previous relative order. Allocates nothing once the buffers have grown.
    pub fn sort(&mut self, pos: &[Vec3]) -> &[u32] {
        let ncell = self.cell_start.len() - 1;
        let mut cell = std::mem::take(&mut self.scratch_cell);
        cell.resize(pos.len(), 0);
        crate::parallel::par_map(&mut cell, |i| {
            self.cell_index(self.cell_coords(&pos[i])) as u32
        });
        self.scratch_cell = cell;
        let counts = &mut self.cell_start;
        counts.iter_mut().for_each(|c| *c = 0);
        for &c in &self.scratch_cell {
            counts[c as usize + 1] += 1;
        }
        for c in 0..ncell {
            counts[c + 1] += counts[c];
        }
        self.next.clear();
        self.next.extend_from_slice(&counts[..ncell]);
        self.order.clear();
        self.order.resize(pos.len(), 0);
        for (i, &c) in self.scratch_cell.iter().enumerate() {
            let slot = &mut self.next[c as usize];
            self.order[*slot as usize] = i as u32;
            *slot += 1;
        }
        self.cell_of.clear();
        let (order, cells) = (&self.order, &self.scratch_cell);
        self.cell_of
            .extend(order.iter().map(|&i| cells[i as usize]));
        &self.order
    }

    /// Calls `f(j, x_ij, r)` for every particle `j != i` with `r = |x_i - x_j| < radius`, in a
    /// fixed order, `x_i - x_j` taken to the nearest periodic image. `pos` must be the positions
    /// sorted by the last `sort`, possibly moved since but not wrapped across a periodic face
    /// (the image shift comes from the cells the particles are listed in). The five cells of a
    /// row along x are contiguous in memory, so each of the 25 rows is one range (unless it
    /// wraps around a periodic x axis).
    /// `pos` may also be any records with a position (`Located`), as a pass packs them.
    #[inline(always)]
    pub fn for_each_neighbor<T: Located>(
        &self,
        i: usize,
        pos: &[T],
        mut f: impl FnMut(usize, Vec3, Real),
    ) {
        let mut stencil = Stencil::new();
        self.ranges(i, &mut stencil);
        self.scan(i, pos, self.radius, stencil.as_slice(), &mut f);
    }

    /// As [`CellList::for_each_neighbor`], but for every particle closer than `radius + skin`
    /// (the candidates of a Verlet list), called with its index, its squared distance and the
    /// [`image_code`] of the periodic image shift added to `x_i - x_j`.
    pub fn for_each_candidate(&self, i: usize, pos: &[Vec3], mut f: impl FnMut(usize, Real, u32)) {
        let mut stencil = Stencil::new();
        self.ranges(i, &mut stencil);
        let reach = self.radius + self.skin;
        let (r2max, xi) = (reach * reach, pos[i]);
        for r in stencil.as_slice() {
            let code = image_code(&r.shift);
            let (s, e) = (r.start as usize, r.end as usize);
            for (k, xj) in pos[s..e].iter().enumerate() {
                let r2 = ((xi - xj) + r.shift).norm_squared();
                let j = s + k;
                if r2 < r2max && j != i {
                    f(j, r2, code);
                }
            }
        }
    }

    /// Whether any particle counted by `prefix` lies in the cells around particle `i`'s:
    /// `prefix[k]` is how many of the sorted particles before `k` are counted (length n + 1).
    /// A quick test over the stencil's ranges, without visiting the particles.
    pub fn any_in_stencil(&self, i: usize, prefix: &[u32]) -> bool {
        let mut stencil = Stencil::new();
        self.ranges(i, &mut stencil);
        stencil
            .as_slice()
            .iter()
            .any(|r| prefix[r.end as usize] > prefix[r.start as usize])
    }

    /// The stencil ranges of particle `i` (see `stencil_ranges`), for this domain's periodicity.
    #[inline(always)]
    fn ranges(&self, i: usize, ranges: &mut Stencil) {
        if self.domain.periodic.iter().any(|&p| p) {
            self.stencil_ranges::<true>(i, ranges)
        } else {
            self.stencil_ranges::<false>(i, ranges)
        }
    }

    /// The ranges of sorted particles in the cells around particle `i`'s, in visiting order.
    /// A range reached across a periodic face carries the image shift of its cells.
    #[inline(always)]
    fn stencil_ranges<const PERIODIC: bool>(&self, i: usize, ranges: &mut Stencil) {
        let ci = self.cell_of[i] as usize;
        let nx = self.dims[0];
        let c = [ci % nx, (ci / nx) % self.dims[1], ci / (nx * self.dims[1])];
        let reach = REACH as i64;
        let x_wraps = PERIODIC && self.domain.periodic[0] && (c[0] < REACH || c[0] + REACH >= nx);
        let (x_lo, x_hi) = (c[0].saturating_sub(REACH), (c[0] + REACH).min(nx - 1));
        for dz in -reach..=reach {
            let Some((z, sz)) = self.neighbor_coord(c[2], dz, 2) else {
                continue;
            };
            for dy in -reach..=reach {
                let Some((y, sy)) = self.neighbor_coord(c[1], dy, 1) else {
                    continue;
                };
                if x_wraps {
                    for dx in -reach..=reach {
                        if let Some((x, sx)) = self.neighbor_coord(c[0], dx, 0) {
                            let cell = self.cell_index([x, y, z]);
                            ranges.push(Range {
                                start: self.cell_start[cell],
                                end: self.cell_start[cell + 1],
                                shift: Vec3::new(sx, sy, sz),
                            });
                        }
                    }
                } else {
                    let first = self.cell_index([x_lo, y, z]);
                    let last = self.cell_index([x_hi, y, z]);
                    ranges.push(Range {
                        start: self.cell_start[first],
                        end: self.cell_start[last + 1],
                        shift: Vec3::new(0.0, sy, sz),
                    });
                }
            }
        }
    }

    // One call site of `f` (the ranges are gathered first, the periodic images are a shift
    // per range rather than a test per candidate), so that the compiler inlines the pair
    // physics into the scan and keeps its sums in registers: 1.4 times faster than with the
    // closure called from two instantiations. (Compacting the candidates into a buffer without
    // a branch first measures slower; so does cutting the stencil to the sphere.)
    #[inline(always)]
    fn scan<T: Located>(
        &self,
        i: usize,
        pos: &[T],
        radius: Real,
        ranges: &[Range],
        f: &mut impl FnMut(usize, Vec3, Real),
    ) {
        let r2max = radius * radius;
        let xi = pos[i].position();
        for r in ranges {
            let (s, e) = (r.start as usize, r.end as usize);
            for (k, xj) in pos[s..e].iter().enumerate() {
                // `x_i - x_j` to the image of `j` nearest to `i` (the shift is zero off the
                // periodic faces, and adding zero changes no bit of a difference).
                let xij = (xi - xj.position()) + r.shift;
                let r2 = xij.norm_squared();
                let j = s + k;
                if r2 < r2max && j != i {
                    f(j, xij, r2.sqrt());
                }
            }
        }
    }

    /// The coordinate `d` cells from `c` along `axis`, and the shift (m) that takes a position
    /// in that cell to its image next to `c` (non-zero only across a periodic face).
    #[inline]
    fn neighbor_coord(&self, c: usize, d: i64, axis: usize) -> Option<(usize, Real)> {
        let n = self.dims[axis] as i64;
        let v = c as i64 + d;
        let length = self.domain.max[axis] - self.domain.min[axis];
        if v >= 0 && v < n {
            Some((v as usize, 0.0))
        } else if self.domain.periodic[axis] {
            // A cell past the upper face is a cell near the lower one: its particles are
            // nearer at `x + L`, so `x_i - x_j` takes `-L` (and `+L` past the lower face).
            let shift = if v < 0 { length } else { -length };
            Some((v.rem_euclid(n) as usize, shift))
        } else {
            None
        }
    }
}

/// The code of a periodic image shift: `c_x + 3 c_y + 9 c_z`, per axis 0 for none, 1 for `+L`,
/// 2 for `-L` (27 codes).
#[inline]
pub fn image_code(shift: &Vec3) -> u32 {
    (0..3).rev().fold(0, |code, a| {
        3 * code + (shift[a] > 0.0) as u32 + 2 * (shift[a] < 0.0) as u32
    })
}

/// The 27 image shifts of a domain, indexed by [`image_code`].
pub fn image_shifts(domain: &Domain) -> [Vec3; 27] {
    let length = domain.length();
    std::array::from_fn(|code| {
        let mut shift = Vec3::zeros();
        let mut c = code;
        for a in 0..3 {
            shift[a] = [0.0, length[a], -length[a]][c % 3];
            c /= 3;
        }
        shift
    })
}

/// A run of sorted particles visited by a scan, with the image shift added to `x_i - x_j`.
#[derive(Clone, Copy, Debug)]
struct Range {
    start: u32,
    end: u32,
    shift: Vec3,
}

/// The ranges of one particle's stencil in visiting order: at most 125, when a periodic x
/// axis wraps (else 25). Left uninitialised past the filled ones: zeroing the 4 KB per particle
/// and pass cost 3 % of a step.
struct Stencil {
    ranges: [MaybeUninit<Range>; 125],
    n: usize,
}

impl Stencil {
    #[inline(always)]
    fn new() -> Self {
        Self {
            ranges: [const { MaybeUninit::uninit() }; 125],
            n: 0,
        }
    }

    #[inline(always)]
    fn push(&mut self, r: Range) {
        self.ranges[self.n].write(r);
        self.n += 1;
    }

    #[inline(always)]
    fn as_slice(&self) -> &[Range] {
        // SAFETY: the first `n` entries were written by `push`, and `Range` is `Copy`.
        unsafe { std::slice::from_raw_parts(self.ranges.as_ptr().cast::<Range>(), self.n) }
    }
}
