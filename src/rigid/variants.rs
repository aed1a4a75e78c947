//! The PMS variants. Each differs from `paper` (the seed's eqs. 9-12, kept exactly) in one idea:
//!
//! | variant | centre `X^{t+Δt}` | rotation | body density | motion from |
//! | --- | --- | --- | --- | --- |
//! | `paper` | plain mean of provisional positions | linearised `ω × r Δt` | integrated | provisional particles |
//! | `mass-weighted` | mass-weighted mean (and mass-weighted `I_G`) | linearised | integrated | provisional particles |
//! | `momentum-centre` | `X^t + V Δt`, `V` = mean provisional momentum / mass | linearised | integrated | provisional particles |
//! | `exact-rotation` | plain mean | quaternion on a stored reference shape | integrated | provisional particles |
//! | `density-reset` | plain mean | linearised | reset to the body density each step | provisional particles |
//! | `rigid-continuity` | plain mean | linearised | integrated with the *rigid* velocities (correction before the continuity pass) | provisional particles |
//! | `newton-euler` | `X += V Δt`, `V += F/M Δt` | quaternion, Euler's equation with `ω × Iω` | integrated | sum of forces and torques |
//! | `recommended` | momentum | quaternion | integrated with the rigid velocities | provisional particles |
//!
//! `recommended` combines the ideas that the measurements (README, "PMS variants") show remove
//! the drift while keeping the seed's provisional-particle coupling.

/// Where the body's new centre comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Centre {
    PlainMean,
    MassMean,
    Momentum,
}

/// How the body's particles are rotated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rotation {
    /// `x += (ω × r) Δt` (the seed's eq. 11): stretches the body by about `(ωΔt)²/2` per step.
    Linearised,
    /// `x = X + R(q) r_ref` with `q ← exp(ωΔt/2) q`: the shape is kept exactly.
    Exact,
}

/// A PMS variant: a combination of ideas, or the force-based comparator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Variant {
    pub name: &'static str,
    pub centre: Centre,
    pub rotation: Rotation,
    /// Reset the body particles' density to the body's density after each step.
    pub density_reset: bool,
    /// Newton-Euler from the summed forces and torques instead of the provisional motion.
    pub force_based: bool,
    /// Apply the rigid correction before the continuity pass, so that the body particles'
    /// density changes with their rigid velocities, not with the provisional (deforming) ones.
    pub rigid_continuity: bool,
}

const fn v(
    name: &'static str,
    centre: Centre,
    rotation: Rotation,
    density_reset: bool,
    force_based: bool,
    rigid_continuity: bool,
) -> Variant {
    Variant {
        name,
        centre,
        rotation,
        density_reset,
        force_based,
        rigid_continuity,
    }
}

/// Every variant, `paper` first.
pub const ALL: [Variant; 8] = [
    v(
        "paper",
        Centre::PlainMean,
        Rotation::Linearised,
        false,
        false,
        false,
    ),
    v(
        "mass-weighted",
        Centre::MassMean,
        Rotation::Linearised,
        false,
        false,
        false,
    ),
    v(
        "momentum-centre",
        Centre::Momentum,
        Rotation::Linearised,
        false,
        false,
        false,
    ),
    v(
        "exact-rotation",
        Centre::PlainMean,
        Rotation::Exact,
        false,
        false,
        false,
    ),
    v(
        "density-reset",
        Centre::PlainMean,
        Rotation::Linearised,
        true,
        false,
        false,
    ),
    v(
        "rigid-continuity",
        Centre::PlainMean,
        Rotation::Linearised,
        false,
        false,
        true,
    ),
    v(
        "newton-euler",
        Centre::Momentum,
        Rotation::Exact,
        false,
        true,
        false,
    ),
    v(
        "recommended",
        Centre::Momentum,
        Rotation::Exact,
        false,
        false,
        true,
    ),
];

impl Variant {
    /// The variant of that name.
    pub fn by_name(name: &str) -> Option<Variant> {
        ALL.iter().copied().find(|v| v.name == name)
    }

    pub fn names() -> Vec<&'static str> {
        ALL.iter().map(|v| v.name).collect()
    }
}
