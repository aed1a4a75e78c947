//! The step as a list of stages, chosen once when the solver is built from its scene: a stage
//! the scene does not need (walls, bodies, interface-coupled bodies, excluding lost particles)
//! is not in the list, and each medium's pass form (reference, packed, AVX2) and gradient
//! correction are fixed here, so that no pass asks again at run time what the scene already
//! said. `docs/method.md` ("The step") lists the same stages in the same order.

use super::soil::SoilPasses;
use super::water::WaterPasses;
use crate::physics::models::{SoilModel, WaterModel};
use crate::physics::pair_passes::PairPasses;

/// One stage of the step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Each body remembers its particles' positions `x^t` (scenes with bodies).
    BodiesBeginStep,
    /// 1. The CFL time step (and the floor check against the run's first step).
    TimeStep,
    /// 2. Sort and rebuild the lists if the bodies' last correction moved particles out of them
    ///    (scenes with bodies; otherwise the lists were checked before the last continuity pass).
    SortIfStale,
    /// 3. The velocity each particle shows the viscosity: its own.
    ViscosityVelocity,
    /// 3. Walls: Adami et al. (2012) pressure or stress and ghost velocity of every wall
    ///    particle (scenes with walls).
    Walls,
    /// 3b. The medium's state extrapolated onto interface-coupled body particles.
    InterfaceState,
    /// 4. Momentum, seed eq. (8): the accelerations of every medium and body particle.
    Force,
    /// 4. Kick `v += a Δt` and drift `x += v Δt` (the body particles' `x̂, v̂`).
    KickDrift,
    /// 5. The rigid correction of the bodies whose variant corrects before the continuity pass.
    BodiesBeforeContinuity,
    /// 5. Sort and rebuild the lists if the drift moved particles out of them.
    SortIfStaleForContinuity,
    /// 6. Continuity, seed eq. (7), with the new velocities; for soil also the Drucker-Prager
    ///    stress update and the pressure.
    Continuity,
    /// 6. `ρ += Dρ/Dt Δt`; for water the pressure from the equation of state.
    DensityUpdate,
    /// 7. The rigid correction of the other bodies, seed eqs. (9)-(12).
    BodiesAfterContinuity,
    /// The clock advances by the step.
    AdvanceClock,
    /// 8. Medium particles that left the domain are excluded (`lost_particles = "exclude"`).
    ExcludeLeaving,
    /// 8. Blow-up checks: NaN, runaway speed, a particle out of the domain.
    Checks,
}

impl Stage {
    /// The name `docs/method.md` gives the stage.
    pub fn name(self) -> &'static str {
        match self {
            Stage::BodiesBeginStep => "bodies-begin-step",
            Stage::TimeStep => "time-step",
            Stage::SortIfStale => "sort-if-stale",
            Stage::ViscosityVelocity => "viscosity-velocity",
            Stage::Walls => "walls",
            Stage::InterfaceState => "interface-state",
            Stage::Force => "force",
            Stage::KickDrift => "kick-drift",
            Stage::BodiesBeforeContinuity => "bodies-before-continuity",
            Stage::SortIfStaleForContinuity => "sort-if-stale-for-continuity",
            Stage::Continuity => "continuity",
            Stage::DensityUpdate => "density-update",
            Stage::BodiesAfterContinuity => "bodies-after-continuity",
            Stage::AdvanceClock => "advance-clock",
            Stage::ExcludeLeaving => "exclude-leaving",
            Stage::Checks => "checks",
        }
    }

    /// Every stage, in the order of a step that has them all.
    pub const ALL: [Stage; 16] = [
        Stage::BodiesBeginStep,
        Stage::TimeStep,
        Stage::SortIfStale,
        Stage::ViscosityVelocity,
        Stage::Walls,
        Stage::InterfaceState,
        Stage::Force,
        Stage::KickDrift,
        Stage::BodiesBeforeContinuity,
        Stage::SortIfStaleForContinuity,
        Stage::Continuity,
        Stage::DensityUpdate,
        Stage::BodiesAfterContinuity,
        Stage::AdvanceClock,
        Stage::ExcludeLeaving,
        Stage::Checks,
    ];
}

/// What the scene asks of the step, read once at construction.
pub(super) struct Needs {
    pub walls: bool,
    pub bodies: bool,
    pub interface_bodies: bool,
    /// Bodies that correct before the continuity pass, and bodies that correct after it.
    pub rigid_before: bool,
    pub rigid_after: bool,
    pub exclude_lost: bool,
}

/// A medium's pair passes, with the form and the scratch records they run on.
pub(super) enum MediumPasses {
    Water(WaterPasses),
    Soil(SoilPasses),
}

/// The stages of a step and the passes they run.
pub(super) struct Pipeline {
    pub stages: Vec<Stage>,
    pub passes: MediumPasses,
    pub fused: Fused,
}

/// The small per-particle loops a stage's loop does on the way, so that a step hands its
/// work to the threads fewer times. Each holds only when no stage in between moves a particle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Fused {
    /// The kick-drift loop measures the lists' staleness for the sort before the continuity
    /// pass (no body correction before the continuity moves particles in between).
    pub drift_measures_lists: bool,
    /// The density update runs the blow-up checks (no body correction after the continuity
    /// and no exclusion of lost particles in between).
    pub density_checks: bool,
}

impl Fused {
    pub fn of(stages: &[Stage]) -> Self {
        let has = |s: Stage| stages.contains(&s);
        Self {
            drift_measures_lists: !has(Stage::BodiesBeforeContinuity),
            density_checks: !has(Stage::BodiesAfterContinuity) && !has(Stage::ExcludeLeaving),
        }
    }
}

impl Pipeline {
    /// The stages `needs` asks for, in the order of [`Stage::ALL`].
    pub fn stages(needs: &Needs) -> Vec<Stage> {
        Stage::ALL
            .into_iter()
            .filter(|s| match s {
                Stage::BodiesBeginStep | Stage::SortIfStale => needs.bodies,
                Stage::Walls => needs.walls,
                Stage::InterfaceState => needs.interface_bodies,
                Stage::BodiesBeforeContinuity => needs.rigid_before,
                Stage::BodiesAfterContinuity => needs.rigid_after,
                Stage::ExcludeLeaving => needs.exclude_lost,
                _ => true,
            })
            .collect()
    }

    pub fn for_water(needs: &Needs, w: WaterModel, form: PairPasses) -> Self {
        Self {
            stages: Self::stages(needs),
            passes: MediumPasses::Water(WaterPasses::new(w, form)),
            fused: Fused::of(&Self::stages(needs)),
        }
    }

    pub fn for_soil(needs: &Needs, s: SoilModel, form: PairPasses, coulomb: bool) -> Self {
        Self {
            stages: Self::stages(needs),
            passes: MediumPasses::Soil(SoilPasses::new(s, form, coulomb)),
            fused: Fused::of(&Self::stages(needs)),
        }
    }

    /// The form the pair passes run in for `scene`, for the run's summary.
    pub fn form_name(&self, scene: &crate::scenario::Scene) -> &'static str {
        match &self.passes {
            MediumPasses::Water(w) => w.form_name(scene),
            MediumPasses::Soil(s) => s.form_name(scene),
        }
    }
}
