//! Builds the particles of a scene from its validated scenario: blocks of medium on a cubic
//! lattice of spacing Δd (positions `min + (k + ½) Δd`) or a face-centred cubic packing of the
//! same number density, tanks of wall particles outside their inner box.

use super::schema::{self, Scenario, Slip};
use crate::kernels::Kernel;
use crate::math::Mat3;
use crate::math::{Real, Vec3};
use crate::neighbors::Domain;
use crate::particles::{Kind, Particles};
use crate::physics::eos::Tait;
pub use crate::physics::models::{SoilModel, WallFace, WaterModel};
use crate::physics::soil::drucker_prager_bui2008::DruckerPrager;
use crate::rigid::variants::Coupling;
use crate::rigid::{Bodies, RigidBody, Variant};

/// A block as built (for observers that measure against its initial geometry).
#[derive(Clone, Debug)]
pub struct BlockInfo {
    pub name: String,
    pub material: u16,
    pub min: Vec3,
    pub max: Vec3,
}

/// Everything a run starts from.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: String,
    /// 3, or 2 for a plane scene (masses, forces and energies per metre of depth).
    pub dimension: u8,
    pub particles: Particles,
    pub domain: Domain,
    /// Initial particle spacing Δd (m).
    pub dx: Real,
    pub kernel: Kernel,
    pub gravity: Vec3,
    pub water: Option<WaterModel>,
    pub soil: Option<SoilModel>,
    pub slip: Slip,
    /// Friction coefficient `tan δ` of Coulomb walls (`slip = "coulomb"`).
    pub wall_friction: Option<Real>,
    /// Face of each wall particle by particle id (`WallFace`, one byte), for soil's Coulomb
    /// and free-slip walls; empty otherwise.
    pub wall_face: Vec<WallFace>,
    /// Material names by index; walls are the last entry, "wall".
    pub material_names: Vec<String>,
    pub blocks: Vec<BlockInfo>,
    /// The rigid bodies (empty: no coupling at all).
    pub bodies: Bodies,
    /// Initial velocity and angular velocity of each body.
    pub body_motion: Vec<(Vec3, Vec3)>,
    /// Sites of the blocks left empty because they lie within half a spacing of a body's box.
    pub medium_left_out: usize,
}

/// Where a body's particles stand: `n[a]` sites along each axis, a spacing apart, centred on
/// `centre`.
#[derive(Clone, Copy, Debug)]
struct BodySites {
    centre: Vec3,
    n: [usize; 3],
}

impl BodySites {
    /// The sites of body `b`: `size / Δd` of them along each axis (at least one), centred on the
    /// body's centre moved onto the lattice of the cubic block its box overlaps most (by less
    /// than half a spacing along each axis; not at all when it is on that lattice to round-off
    /// or overlaps no cubic block). On the block's lattice the body's particles stand on the
    /// block's sites, so that the medium left around them is a spacing away on every side,
    /// wherever the user put the box; off it, the gap would be between 1 and 2 spacings, and
    /// different on opposite faces.
    fn of(b: &schema::Body, blocks: &[schema::Block], dx: Real) -> Self {
        let n: [usize; 3] = std::array::from_fn(|a| count(b.size[a], dx).max(1));
        let mut centre = v3(&b.center);
        let half = |a: usize| 0.5 * n[a] as Real * dx;
        let overlap = |blk: &schema::Block| {
            (0..3)
                .map(|a| {
                    let lo = blk.min[a].max(centre[a] - half(a));
                    let hi = blk.max[a].min(centre[a] + half(a));
                    (hi - lo).max(0.0)
                })
                .product::<Real>()
        };
        let host = blocks
            .iter()
            .filter(|blk| blk.lattice == schema::Lattice::Cubic && overlap(blk) > 0.0)
            .max_by(|x, y| overlap(x).total_cmp(&overlap(y)));
        if let Some(blk) = host {
            for a in 0..3 {
                // The body's first site in units of Δd from the block's first site.
                let u = (centre[a] - half(a) - blk.min[a]) / dx;
                let off = u - u.round();
                if off.abs() > 1e-9 {
                    centre[a] -= off * dx;
                }
            }
        }
        Self { centre, n }
    }

    /// Whether `x` lies within half a spacing of the sites' box (a block's site there is left
    /// empty: the body takes the place of the medium).
    fn near(&self, x: &Vec3, dx: Real) -> bool {
        (0..3).all(|a| {
            (x[a] - self.centre[a]).abs() < 0.5 * (self.n[a] as Real * dx + dx) * (1.0 - 1e-9)
        })
    }

    /// The position of site `(i, j, k)`.
    fn site(&self, [i, j, k]: [usize; 3], dx: Real) -> Vec3 {
        let n = &self.n;
        let off = Vec3::new(
            i as Real + 0.5 - 0.5 * n[0] as Real,
            j as Real + 0.5 - 0.5 * n[1] as Real,
            k as Real + 0.5 - 0.5 * n[2] as Real,
        );
        self.centre + off * dx
    }
}

/// The water material's model, if the scene has one.
fn water_model(s: &Scenario) -> Option<WaterModel> {
    s.materials.iter().find_map(|m| match m {
        schema::Material::Water(w) => Some(WaterModel {
            eos: Tait {
                rho0: w.density,
                c0: w.sound_speed,
                gamma: w.gamma,
            },
            alpha: w.viscosity_alpha,
            beta: w.viscosity_beta,
            diffusion: w.diffusion,
            delta: w.diffusion_delta,
            gradient_correction: w.gradient_correction == schema::GradientCorrection::BonetLok,
        }),
        _ => None,
    })
}

/// The soil material's model, if the scene has one (artificial stress on by default for a
/// cohesive soil).
fn soil_model(s: &Scenario, kernel: &Kernel, dx: Real) -> Option<SoilModel> {
    s.materials.iter().find_map(|m| match m {
        schema::Material::Soil(m) => {
            let dp = DruckerPrager::new(
                m.young_modulus,
                m.poisson_ratio,
                m.friction_angle,
                m.dilatancy_angle,
                m.cohesion,
                m.dp_fit,
            );
            Some(SoilModel {
                rho0: m.density,
                dp,
                phi: m.friction_angle.to_radians(),
                alpha: m.viscosity_alpha,
                beta: m.viscosity_beta,
                art_epsilon: m.artificial_stress.unwrap_or(if m.cohesion > 0.0 {
                    0.5
                } else {
                    0.0
                }),
                art_exponent: kernel.w(0.0) / kernel.w(dx),
                wave_speed: dp.wave_speed(m.density),
                gradient_correction: m.gradient_correction == schema::GradientCorrection::BonetLok,
            })
        }
        _ => None,
    })
}

/// The medium particles of every block, at rest, hydrostatic (water) or geostatic (soil) where
/// the block asks; returns the sites left out because they lie in a body's box.
fn add_blocks(
    p: &mut Particles,
    s: &Scenario,
    (water, soil): (&Option<WaterModel>, &Option<SoilModel>),
    domain: &Domain,
    gravity: Vec3,
) -> Result<usize, String> {
    let (dx, dim) = (s.numerics.spacing, s.dimension);
    let bodies: Vec<BodySites> = s
        .bodies
        .iter()
        .map(|b| BodySites::of(b, &s.blocks, dx))
        .collect();
    let mut medium_left_out = 0;
    for b in &s.blocks {
        let mat = s
            .materials
            .iter()
            .position(|m| m.name() == b.material)
            .ok_or("unknown material")? as u16;
        let (lo, hi) = (v3(&b.min), v3(&b.max));
        let top = hi.y;
        let (sites, volume) = lattice_sites(b.lattice, lo, hi, dx, domain.periodic, dim);
        for site in sites {
            if bodies.iter().any(|body| body.near(&site, dx)) {
                medium_left_out += 1;
                continue;
            }
            // The state below is that of the moved position.
            let x = site + jitter(&s.numerics, p.len(), dim) * dx;
            let (rho, pressure, stress) = match (water, soil) {
                (Some(w), _) if b.hydrostatic => {
                    let ph = w.eos.rho0 * gravity.norm() * (top - x.y);
                    (w.eos.density(ph), ph, None)
                }
                (Some(w), _) => (w.eos.rho0, 0.0, None),
                (None, Some(sm)) => {
                    let mut sigma = Mat3::zeros();
                    if b.geostatic {
                        let syy = -sm.rho0 * gravity.norm() * (top - x.y);
                        let k0 = 1.0 - sm.phi.sin();
                        sigma = Mat3::from_diagonal(&Vec3::new(k0 * syy, syy, k0 * syy));
                    }
                    (sm.rho0, -sigma.trace() / 3.0, Some(sigma))
                }
                (None, None) => return Err("a block needs a water or soil material".into()),
            };
            let mass = match b.lattice {
                // Δd³ multiplied in turn, as for every lattice site (`site_mass`).
                schema::Lattice::Cubic => site_mass(rho, dx, dim),
                schema::Lattice::Fcc => rho * volume,
            };
            p.push(Kind::Medium, mat, u32::MAX, x, rho, mass, pressure);
            if let Some(sigma) = stress {
                p.stress.push(sigma);
            }
        }
    }
    Ok(medium_left_out)
}

/// The offset (in spacings) of the starting position of the particle with id `id` from its
/// lattice site: each axis of the scene uniform in `[-jitter, jitter)`, from `numerics.seed` and
/// the id alone (splitmix64, Steele, Lea & Flood 2014), so the same on any number of threads.
fn jitter(n: &schema::Numerics, id: usize, dim: u8) -> Vec3 {
    if n.jitter == 0.0 {
        return Vec3::zeros();
    }
    let mix = |mut z: u64| {
        z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    };
    let base = mix(n.seed).wrapping_add(3 * id as u64);
    let axis = |a: u64| {
        let unit = (mix(base.wrapping_add(a)) >> 11) as Real / (1u64 << 53) as Real;
        n.jitter * (2.0 * unit - 1.0)
    };
    Vec3::new(axis(0), axis(1), if dim == 3 { axis(2) } else { 0.0 })
}

/// The wall particles of every tank, of material `material` and density `rho`; returns each
/// particle's wall face where soil's Coulomb or free-slip walls need them (else empty).
fn add_walls(
    p: &mut Particles,
    s: &Scenario,
    soil: bool,
    domain: &Domain,
    (material, rho): (u16, Real),
) -> Vec<WallFace> {
    let (dx, dim) = (s.numerics.spacing, s.dimension);
    let normals_needed = soil && s.walls.iter().any(|t| t.slip != Slip::NoSlip);
    let mut wall_face = Vec::new();
    for t in &s.walls {
        let normals = normals_needed.then(|| {
            wall_face.resize(p.len(), WallFace::NONE);
            &mut wall_face
        });
        add_tank(
            p,
            normals,
            t,
            domain,
            dx,
            material,
            (rho, site_mass(rho, dx, dim)),
        );
    }
    wall_face
}

/// The particles of every body, on a lattice of `size / Δd` sites centred on its centre, with
/// the reference density its coupling gives them (`medium_rho` under the interface coupling),
/// and each body's initial velocity and angular velocity.
fn add_bodies(
    p: &mut Particles,
    s: &Scenario,
    material_names: &mut Vec<String>,
    medium_rho: Real,
) -> Result<(Bodies, Vec<(Vec3, Vec3)>), String> {
    let (dx, dim) = (s.numerics.spacing, s.dimension);
    let mut bodies = Bodies::default();
    let mut body_motion = Vec::new();
    for (bi, b) in s.bodies.iter().enumerate() {
        let mat = material_names.len() as u16;
        material_names.push(b.name.clone());
        let sites = BodySites::of(b, &s.blocks, dx);
        let first = p.len() as u32;
        let variant = Variant::by_name(&b.variant).ok_or("unknown variant")?;
        // The reference density of the body's particles in the passes (`Coupling`).
        let pair_density = match variant.coupling {
            Coupling::Seed => b.density,
            Coupling::Interface => medium_rho,
        };
        let m = site_mass(pair_density, dx, dim);
        for k in 0..sites.n[2] {
            for j in 0..sites.n[1] {
                for i in 0..sites.n[0] {
                    let x = sites.site([i, j, k], dx);
                    p.push(Kind::Body, mat, bi as u32, x, pair_density, m, 0.0);
                }
            }
        }
        let ids: Vec<u32> = (first..p.len() as u32).collect();
        let pos: Vec<Vec3> = ids.iter().map(|&id| p.pos[id as usize]).collect();
        let mass = vec![site_mass(b.density, dx, dim); ids.len()];
        let mut body = RigidBody::new(&b.name, variant, (b.density, pair_density), ids, &pos, mass);
        body.held = b.held;
        bodies.bodies.push(body);
        body_motion.push((v3(&b.velocity), v3(&b.angular_velocity)));
    }
    Ok((bodies, body_motion))
}

/// The blocks as built, for the observers.
fn block_infos(s: &Scenario) -> Vec<BlockInfo> {
    s.blocks
        .iter()
        .map(|b| BlockInfo {
            name: b.name.clone(),
            material: s
                .materials
                .iter()
                .position(|m| m.name() == b.material)
                .unwrap_or(0) as u16,
            min: v3(&b.min),
            max: v3(&b.max),
        })
        .collect()
}

fn v3(a: &[f64; 3]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

/// The volume a lattice site stands for: Δd³, or Δd² in a plane (per metre of depth).
pub fn cell_volume(dx: Real, dim: u8) -> Real {
    site_mass(1.0, dx, dim)
}

/// The mass of a lattice site of density `rho`: `ρ Δd³` (`ρ Δd²` in a plane), `ρ` times each
/// factor in turn.
fn site_mass(rho: Real, dx: Real, dim: u8) -> Real {
    if dim == 2 {
        rho * dx * dx
    } else {
        rho * dx * dx * dx
    }
}

fn count(len: Real, dx: Real) -> usize {
    ((len / dx) + 1e-6).floor().max(0.0) as usize
}

/// The particle sites of the block `[lo, hi]` and the volume each one stands for (m³; m² in a
/// plane, `dim` = 2).
///
/// Cubic: `lo + (k + ½) Δd`, volume Δd³ (Δd²). Face-centred cubic: the sites of a cubic grid of
/// half the cube side `a = 4^(1/3) Δd` whose indices sum to an even number, volume `a³/4 = Δd³`.
/// In a plane the same rule on a grid of half sides `a/2` along x and `a √3/2` along y, with
/// `a = (2/√3)^(1/2) Δd`, is the hexagonal close packing of one site per Δd² (the plane's
/// "fcc"), on the single layer of the plane's z slice.
/// Along each axis the half side is stretched to fill the block with whole layers (an even
/// number across a periodic axis, so that the packing closes on itself); the volume follows.
/// Why close packing: under pressure a cubic lattice is not a stable packing for SPH — a
/// compressed column rearranges once it is left alone — while the close-packed one stays put.
fn lattice_sites(
    lattice: schema::Lattice,
    lo: Vec3,
    hi: Vec3,
    dx: Real,
    periodic: [bool; 3],
    dim: u8,
) -> (Vec<Vec3>, Real) {
    let mut sites = Vec::new();
    match lattice {
        schema::Lattice::Cubic => {
            let n: Vec<usize> = (0..3).map(|a| count(hi[a] - lo[a], dx)).collect();
            for k in 0..n[2] {
                for j in 0..n[1] {
                    for i in 0..n[0] {
                        let ijk = Vec3::new(i as Real + 0.5, j as Real + 0.5, k as Real + 0.5);
                        sites.push(lo + ijk * dx);
                    }
                }
            }
            (sites, cell_volume(dx, dim))
        }
        schema::Lattice::Fcc => {
            let half_side = if dim == 2 {
                let a = (2.0 / 3f64.sqrt()).sqrt() * dx;
                Vec3::new(0.5 * a, 0.5 * 3f64.sqrt() * a, dx)
            } else {
                Vec3::repeat(0.5 * 4f64.cbrt() * dx)
            };
            let mut n = [0usize; 3];
            let mut step = Vec3::zeros();
            for a in 0..3 {
                let layers = (hi[a] - lo[a]) / half_side[a];
                n[a] = if dim == 2 && a == 2 {
                    1
                } else if periodic[a] {
                    2 * ((0.5 * layers).round() as usize).max(1)
                } else {
                    (layers.round() as usize).max(1)
                };
                step[a] = (hi[a] - lo[a]) / n[a] as Real;
            }
            for k in 0..n[2] {
                for j in 0..n[1] {
                    for i in 0..n[0] {
                        if (i + j + k) % 2 == 0 {
                            let ijk = Vec3::new(i as Real + 0.5, j as Real + 0.5, k as Real + 0.5);
                            sites.push(lo + ijk.component_mul(&step));
                        }
                    }
                }
            }
            let volume = if dim == 2 {
                2.0 * step.x * step.y
            } else {
                2.0 * step.x * step.y * step.z
            };
            (sites, volume)
        }
    }
}

impl Scene {
    /// The scene of a validated scenario: its media's models, then the particles of its blocks,
    /// tanks and bodies, in that order (the particles' ids).
    pub fn build(s: &Scenario) -> Result<Scene, String> {
        let dx = s.numerics.spacing;
        let dim = s.dimension;
        let domain = Domain {
            min: v3(&s.domain.min),
            max: v3(&s.domain.max),
            periodic: s.domain.periodic,
        };
        let gravity = v3(&s.gravity);
        let kernel = Kernel::new(s.numerics.kernel, s.numerics.h_factor * dx, s.dimension);
        let water = water_model(s);
        let soil = soil_model(s, &kernel, dx);
        let mut material_names: Vec<String> =
            s.materials.iter().map(|m| m.name().to_string()).collect();
        let wall_material = material_names.len() as u16;
        material_names.push("wall".into());
        let mut p = Particles::default();
        let medium_left_out = add_blocks(&mut p, s, (&water, &soil), &domain, gravity)?;
        let wall_rho = water
            .map(|w| w.eos.rho0)
            .or(soil.map(|s| s.rho0))
            .unwrap_or(1000.0);
        let wall_face = add_walls(
            &mut p,
            s,
            soil.is_some(),
            &domain,
            (wall_material, wall_rho),
        );
        let (bodies, body_motion) = add_bodies(&mut p, s, &mut material_names, wall_rho)?;
        if soil.is_some() {
            p.stress.resize(p.len(), Mat3::zeros());
        }
        if p.is_empty() {
            return Err("the scene has no particles".into());
        }
        let slip = s.walls.first().map(|t| t.slip).unwrap_or_default();
        let wall_friction = s
            .walls
            .first()
            .and_then(|t| t.friction_angle)
            .filter(|_| slip == Slip::Coulomb)
            .map(|d| d.to_radians().tan());
        Ok(Scene {
            name: s.name.clone(),
            dimension: dim,
            particles: p,
            domain,
            dx,
            kernel,
            gravity,
            water,
            soil,
            slip,
            wall_friction,
            wall_face,
            material_names,
            blocks: block_infos(s),
            bodies,
            body_motion,
            medium_left_out,
        })
    }

    pub fn block(&self, name: &str) -> Option<&BlockInfo> {
        self.blocks.iter().find(|b| b.name == name)
    }
}

/// Wall particles on the lattice continued outside the tank's inner box, `layers` deep on each
/// closed face (corners included); periodic axes span the domain and carry no wall.
fn add_tank(
    p: &mut Particles,
    mut faces: Option<&mut Vec<WallFace>>,
    t: &schema::Tank,
    domain: &Domain,
    dx: Real,
    material: u16,
    (rho, mass): (Real, Real),
) {
    let names = [["-x", "+x"], ["-y", "+y"], ["-z", "+z"]];
    let pad = t.layers as Real * dx;
    let mut inner_lo = v3(&t.min);
    let mut inner_hi = v3(&t.max);
    let mut lo = inner_lo;
    let mut hi = inner_hi;
    for a in 0..3 {
        if domain.periodic[a] {
            inner_lo[a] = domain.min[a];
            inner_hi[a] = domain.max[a];
            lo[a] = domain.min[a];
            hi[a] = domain.max[a];
            continue;
        }
        if !t.open.iter().any(|f| f == names[a][0]) {
            lo[a] -= pad;
        }
        if !t.open.iter().any(|f| f == names[a][1]) {
            hi[a] += pad;
        }
    }
    let n: Vec<usize> = (0..3).map(|a| count(hi[a] - lo[a], dx)).collect();
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                let x = lo + Vec3::new(i as Real + 0.5, j as Real + 0.5, k as Real + 0.5) * dx;
                let inside = (0..3).all(|a| x[a] > inner_lo[a] && x[a] < inner_hi[a]);
                if !inside {
                    if let Some(faces) = faces.as_deref_mut() {
                        faces.push(WallFace::outside(&x, &inner_lo, &inner_hi));
                    }
                    p.push(Kind::Wall, material, u32::MAX, x, rho, mass, 0.0);
                }
            }
        }
    }
}
