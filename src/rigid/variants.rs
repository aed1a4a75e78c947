//! The PMS variants. Each differs from `paper` (the seed's eqs. 9-12, kept exactly) in one idea:
//!
//! The table of what each changes is in docs/method.md ("The PMS variants").
//!
//! Medium-body pairs (`Coupling`): `seed` computes the body's particles as a medium of the
//! body's own density, so that a medium neighbour's stress enters the pair term scaled by the
//! density ratio (the net force leans towards the body's own weight); `interface` gives the
//! body particles the medium's reference density and, in their pairs with the medium, the
//! medium's pressure or stress extrapolated onto them (`solver::interface`), and moves the body
//! with its real mass.
//!
//! `recommended` combines the ideas that the measurements (docs/validation.md, "PMS variants") show remove
//! the drift and give the medium's force independent of the density ratio, while keeping the
//! seed's provisional-particle coupling.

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

/// How the body's particles enter the pair terms of the SPH passes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coupling {
    /// The seed's: a medium of the body's own density (mass `ρ_b Δd³`, equation of state with
    /// reference density `ρ_b`) in every pair.
    Seed,
    /// Fluid-equivalent particles (mass `ρ_m Δd³` of the medium's reference density `ρ_m`);
    /// towards the medium they carry the medium's state extrapolated onto them (Adami et al.
    /// 2012, eqs. 22-23), towards walls and other
    /// bodies their own compression; the rigid motion uses the body's real mass.
    Interface,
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
    /// How medium-body pairs are computed.
    pub coupling: Coupling,
}

const fn v(
    name: &'static str,
    centre: Centre,
    rotation: Rotation,
    density_reset: bool,
    force_based: bool,
    rigid_continuity: bool,
    coupling: Coupling,
) -> Variant {
    Variant {
        name,
        centre,
        rotation,
        density_reset,
        force_based,
        rigid_continuity,
        coupling,
    }
}

/// Every variant, `paper` first.
#[rustfmt::skip]
pub const ALL: [Variant; 9] = [
    v("paper", Centre::PlainMean, Rotation::Linearised, false, false, false, Coupling::Seed),
    v("mass-weighted", Centre::MassMean, Rotation::Linearised, false, false, false, Coupling::Seed),
    v("momentum-centre", Centre::Momentum, Rotation::Linearised, false, false, false, Coupling::Seed),
    v("exact-rotation", Centre::PlainMean, Rotation::Exact, false, false, false, Coupling::Seed),
    v("density-reset", Centre::PlainMean, Rotation::Linearised, true, false, false, Coupling::Seed),
    v("rigid-continuity", Centre::PlainMean, Rotation::Linearised, false, false, true, Coupling::Seed),
    v("newton-euler", Centre::Momentum, Rotation::Exact, false, true, false, Coupling::Seed),
    v("interface", Centre::PlainMean, Rotation::Linearised, false, false, false, Coupling::Interface),
    v("recommended", Centre::Momentum, Rotation::Exact, false, false, true, Coupling::Interface),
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
