//! The scenario file format. Every key is documented here and, with its unit, in the files of
//! `scenarios/`. Unknown keys are rejected.

pub use crate::physics::models::Diffusion;
use serde::{Deserialize, Serialize};

/// One scenario file.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name (used for the default output folder).
    pub name: String,
    /// One line shown by `list`.
    pub description: String,
    /// The paper or data the case is checked against.
    #[serde(default)]
    pub reference: String,
    /// 3 (default) or 2: a plane scene in x-y, its points and extents given as [x, y], its
    /// masses, forces and energies per metre of depth (`scenario::plane`).
    #[serde(default = "default_dimension")]
    pub dimension: u8,
    pub numerics: Numerics,
    /// Gravity (m/s²); y is vertical.
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    pub domain: DomainSpec,
    pub materials: Vec<Material>,
    #[serde(default)]
    pub blocks: Vec<Block>,
    #[serde(default)]
    pub walls: Vec<Tank>,
    #[serde(default)]
    pub bodies: Vec<Body>,
    #[serde(default)]
    pub observers: Vec<Observer>,
}

fn default_dimension() -> u8 {
    3
}

fn default_gravity() -> [f64; 3] {
    [0.0, -9.81, 0.0]
}

/// Resolution and time control.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Numerics {
    /// Initial particle spacing Δd (m).
    pub spacing: f64,
    /// Smoothing length over spacing, h/Δd (-); the seed uses 1.2.
    #[serde(default = "default_h_factor")]
    pub h_factor: f64,
    /// Smoothing kernel: "cubic-spline" (the seed's, default) or "wendland-c2".
    #[serde(default)]
    pub kernel: crate::kernels::KernelKind,
    /// Courant number (-).
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    /// Simulated end time (s).
    pub end_time: f64,
    /// Time between rows of timeseries.csv (s).
    pub output_interval: f64,
    /// Time between ParaView snapshots (s); 0 writes only the first and last.
    #[serde(default)]
    pub snapshot_interval: f64,
    /// Dynamic relaxation (s): velocities are damped until this time to remove the start-up
    /// transient of a case at rest; measure only after it. 0 (default): off.
    #[serde(default)]
    pub relaxation_time: f64,
    /// A particle faster than this stops the run as blown up (m/s); default: the sound speed.
    #[serde(default)]
    pub max_speed: Option<f64>,
    /// Write a checkpoint every this many steps (-); 0 (default): only by wall time.
    #[serde(default)]
    pub checkpoint_steps: u64,
    /// Write a checkpoint every this many minutes of wall time (min); 0: never by time.
    #[serde(default = "default_checkpoint_minutes")]
    pub checkpoint_minutes: f64,
    /// A medium particle that leaves the domain: "stop" the run as blown up (default), or
    /// "exclude" it (parked at rest where it left, counted in `particles_lost`).
    #[serde(default)]
    pub lost_particles: LostParticles,
    /// Bonet & Lok (1999) gradient correction in a scene with interface-coupled bodies
    /// (variants `interface`, `recommended`): "medium" (default: every pair of the momentum
    /// equation, as the material's `gradient_correction = "bonet-lok"`), "body-pairs" (the
    /// bodies' pairs with the medium only) or "none".
    #[serde(default)]
    pub interface_correction: InterfaceCorrection,
    /// The medium particles' starting positions moved off their lattice sites by up to this
    /// fraction of the spacing along each axis, uniformly at random (-), so that an ensemble of
    /// runs (`sweep --ensemble`) shows what the outcome owes to where the particles start;
    /// at least 0 and below 0.5. 0 (default): on the lattice.
    #[serde(default)]
    pub jitter: f64,
    /// Seed of that perturbation (a non-negative integer): the same seed, the same starting
    /// positions, on any number of threads.
    #[serde(default)]
    pub seed: u64,
}

/// Which pairs the gradient correction acts on in a scene with interface-coupled bodies.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum InterfaceCorrection {
    /// Every pair of the momentum equation: the medium's discrete equilibrium is then its
    /// starting hydrostatic or geostatic state, and the bodies' pair sums are exact for it.
    #[default]
    Medium,
    /// The bodies' pairs with the medium only; the medium's other pairs keep the plain
    /// gradient (and the fast AVX2 form).
    BodyPairs,
    None,
}

/// What a medium particle leaving the domain does to the run.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum LostParticles {
    #[default]
    Stop,
    Exclude,
}

fn default_checkpoint_minutes() -> f64 {
    10.0
}

fn default_h_factor() -> f64 {
    1.2
}
fn default_cfl() -> f64 {
    0.2
}

/// The simulation box.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// Lower corner (m).
    pub min: [f64; 3],
    /// Upper corner (m).
    pub max: [f64; 3],
    /// Periodic axes [x, y, z]; a periodic length must be a multiple of the spacing.
    #[serde(default)]
    pub periodic: [bool; 3],
}

/// A material, selected by its `model`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(tag = "model", rename_all = "kebab-case")]
pub enum Material {
    Water(Water),
    Soil(Soil),
}

impl Material {
    pub fn name(&self) -> &str {
        match self {
            Material::Water(w) => &w.name,
            Material::Soil(s) => &s.name,
        }
    }
}

/// Elastic-perfectly-plastic Drucker-Prager soil (Bui et al. 2008).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Soil {
    pub name: String,
    /// Density ρ0 (kg/m³).
    pub density: f64,
    /// Young's modulus E (Pa).
    pub young_modulus: f64,
    /// Poisson's ratio ν (-), in [0, 0.5).
    pub poisson_ratio: f64,
    /// Friction angle φ (degrees).
    pub friction_angle: f64,
    /// Cohesion C (Pa).
    #[serde(default)]
    pub cohesion: f64,
    /// Dilatancy angle ψ (degrees).
    #[serde(default)]
    pub dilatancy_angle: f64,
    /// Drucker-Prager fit to Mohr-Coulomb: plane-strain (Bui 2008) or compression-cone.
    #[serde(default)]
    pub dp_fit: crate::physics::soil::drucker_prager_bui2008::DpFit,
    /// Monaghan artificial viscosity α (-).
    #[serde(default = "default_soil_alpha")]
    pub viscosity_alpha: f64,
    /// Monaghan artificial viscosity β (-).
    #[serde(default)]
    pub viscosity_beta: f64,
    /// Artificial stress coefficient ε (-); default 0.5 for cohesive soil, 0 (off) otherwise.
    #[serde(default)]
    pub artificial_stress: Option<f64>,
    /// Kernel gradient correction of the momentum equation: none, or bonet-lok (Bonet & Lok
    /// 1999), which holds a geostatic stress field in discrete equilibrium.
    #[serde(default)]
    pub gradient_correction: GradientCorrection,
}

fn default_soil_alpha() -> f64 {
    0.1
}

/// Weakly compressible water: Tait equation of state, Monaghan viscosity, density diffusion.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Water {
    pub name: String,
    /// Reference density ρ0 (kg/m³).
    pub density: f64,
    /// Numerical sound speed c0 (m/s); at least 10× the largest flow speed.
    pub sound_speed: f64,
    /// Tait exponent γ (-).
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    /// Monaghan artificial viscosity α (-).
    #[serde(default = "default_alpha")]
    pub viscosity_alpha: f64,
    /// Monaghan artificial viscosity β (-).
    #[serde(default)]
    pub viscosity_beta: f64,
    /// Density diffusion: none, molteni (Molteni & Colagrossi 2009) or fourtakas (2019).
    #[serde(default)]
    pub diffusion: Diffusion,
    /// Density diffusion coefficient δ (-).
    #[serde(default = "default_delta")]
    pub diffusion_delta: f64,
    /// Kernel gradient correction of the momentum equation: none, or bonet-lok (Bonet & Lok
    /// 1999), which makes the SPH gradient exact for linear fields.
    #[serde(default)]
    pub gradient_correction: GradientCorrection,
}

fn default_gamma() -> f64 {
    7.0
}
fn default_alpha() -> f64 {
    0.02
}
fn default_delta() -> f64 {
    0.1
}

/// Kernel gradient correction of the momentum equation (water and soil).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum GradientCorrection {
    #[default]
    None,
    BonetLok,
}

/// How a block's particles are packed, one particle per Δd³ either way.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Lattice {
    /// Simple cubic, spacing Δd: positions `min + (k + ½) Δd`.
    #[default]
    Cubic,
    /// Face-centred cubic of cube side `4^(1/3) Δd` (12 nearest neighbours at 1.12 Δd), its
    /// layer spacing adjusted per axis so that whole layers fill the block.
    Fcc,
}

/// A box of medium particles.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Block {
    pub name: String,
    /// Name of a material of `materials`.
    pub material: String,
    /// Lower corner (m).
    pub min: [f64; 3],
    /// Upper corner (m).
    pub max: [f64; 3],
    /// Packing of the particles: cubic (default) | fcc.
    #[serde(default)]
    pub lattice: Lattice,
    /// Start from the hydrostatic density of a column whose free surface is `max.y`.
    #[serde(default)]
    pub hydrostatic: bool,
    /// Start a soil block from the geostatic stress `σ_yy = -ρ g (max.y - y)`, `σ_xx = σ_zz = K0 σ_yy`, `K0 = 1 - sin φ`.
    #[serde(default)]
    pub geostatic: bool,
}

/// A rigid body: a box of particles on the lattice, moved by a PMS variant.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    pub name: String,
    /// Centre of the box (m).
    pub center: [f64; 3],
    /// Extent along x, y, z (m); a standing person is [0.3, 2.0, 0.3].
    pub size: [f64; 3],
    /// Density (kg/m³); a person is about 1000.
    pub density: f64,
    /// PMS variant: paper, mass-weighted, momentum-centre, exact-rotation, density-reset,
    /// rigid-continuity, newton-euler, interface, recommended.
    #[serde(default = "default_variant")]
    pub variant: String,
    /// Initial velocity (m/s).
    #[serde(default)]
    pub velocity: [f64; 3],
    /// Initial angular velocity (rad/s).
    #[serde(default)]
    pub angular_velocity: [f64; 3],
    /// Time window [start, end] (s) of the linear fit of dy(t) that gives the drift rate;
    /// default: the second half of the run.
    #[serde(default)]
    pub drift_window: Option<[f64; 2]>,
    /// Held in place: the body does not move (no initial motion allowed), and the force the
    /// medium and walls exert on it is still measured (`B_force_*_N`).
    #[serde(default)]
    pub held: bool,
}

fn default_variant() -> String {
    "paper".into()
}

/// A tank of fixed wall particles around an inner box, open on the faces listed.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Tank {
    /// Inner lower corner (m): the wall's face on the medium side.
    pub min: [f64; 3],
    /// Inner upper corner (m).
    pub max: [f64; 3],
    /// Layers of wall particles (-); at least 2h/Δd, so 3 at h = 1.2 Δd.
    #[serde(default = "default_layers")]
    pub layers: usize,
    /// Faces without a wall, from "-x", "+x", "-y", "+y", "-z", "+z".
    #[serde(default)]
    pub open: Vec<String>,
    /// free-slip, no-slip, or coulomb (soil only: Coulomb friction with `friction_angle`).
    #[serde(default)]
    pub slip: Slip,
    /// Wall friction angle δ (degrees) of `slip = "coulomb"`: friction coefficient tan δ. The
    /// other slips ignore it (so `--set walls.0.slip=no-slip` compares floors on one file).
    #[serde(default)]
    pub friction_angle: Option<f64>,
}

fn default_collapse_reference() -> String {
    "none".into()
}

fn default_layers() -> usize {
    3
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Slip {
    #[default]
    FreeSlip,
    NoSlip,
    /// Soil on a rough wall: the normal push of the free-slip wall, and Coulomb friction
    /// (`physics::soil::wall_friction_coulomb`) in place of its shear.
    Coulomb,
}

/// A measurement recorded at every output step, with its metrics and figures.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Observer {
    /// Particle pressure against `ρ g (H - y)` in a column at rest.
    HydrostaticPressure {
        /// The block whose top is the free surface H.
        block: String,
    },
    /// Soil column at rest: stresses against the geostatic state, settlement.
    SoilColumn {
        /// The soil block; its top is the free surface.
        block: String,
    },
    /// Collapse of a soil column against its back wall: front over time, final run-out and surface.
    SoilCollapse {
        /// The collapsing block (its min.x is the back wall, max.x the released face).
        block: String,
        /// "bui2008" compares with the aluminium-bar experiment; "none" only measures.
        #[serde(default = "default_collapse_reference")]
        reference: String,
    },
    /// A body floating in a water block: equilibrium draft against Archimedes (with the fall
    /// of the water level as the body emerges), first peak and heave period.
    Floating {
        /// The water block (its x-z extent is the tank's).
        block: String,
        /// The floating body.
        body: String,
    },
    /// Dam-break surge front and residual height against Martin & Moyce (1952).
    DamBreak {
        /// The released column: its x-width is `a`, its back face the back wall.
        block: String,
    },
}
