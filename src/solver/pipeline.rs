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

    /// Whether the stage moves particles or changes which of them take part: a measure of the
    /// positions taken before it (the lists' staleness, the blow-up checks) does not hold after
    /// it. The sorts reorder the particles without moving them; `Fused::of` reads this.
    pub fn moves_particles(self) -> bool {
        match self {
            Stage::KickDrift
            | Stage::BodiesBeforeContinuity
            | Stage::BodiesAfterContinuity
            | Stage::ExcludeLeaving => true,
            Stage::BodiesBeginStep
            | Stage::TimeStep
            | Stage::SortIfStale
            | Stage::ViscosityVelocity
            | Stage::Walls
            | Stage::InterfaceState
            | Stage::Force
            | Stage::SortIfStaleForContinuity
            | Stage::Continuity
            | Stage::DensityUpdate
            | Stage::AdvanceClock
            | Stage::Checks => false,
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
    /// Which fusions hold for `stages`: a measure taken in one stage's loop stands for a later
    /// stage only if no stage in between [`Stage::moves_particles`].
    pub fn of(stages: &[Stage]) -> Self {
        let still_between = |from: Stage, to: Stage| {
            let at = |s: Stage| stages.iter().position(|&t| t == s);
            match (at(from), at(to)) {
                (Some(a), Some(b)) => stages[a + 1..b].iter().all(|s| !s.moves_particles()),
                _ => false,
            }
        };
        Self {
            drift_measures_lists: still_between(Stage::KickDrift, Stage::SortIfStaleForContinuity),
            density_checks: still_between(Stage::DensityUpdate, Stage::Checks),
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

    fn with_passes(needs: &Needs, passes: MediumPasses) -> Self {
        let stages = Self::stages(needs);
        let fused = Fused::of(&stages);
        Self {
            stages,
            passes,
            fused,
        }
    }

    pub fn for_water(needs: &Needs, w: WaterModel, form: PairPasses) -> Self {
        Self::with_passes(needs, MediumPasses::Water(WaterPasses::new(w, form)))
    }

    pub fn for_soil(needs: &Needs, s: SoilModel, form: PairPasses, coulomb: bool) -> Self {
        Self::with_passes(needs, MediumPasses::Soil(SoilPasses::new(s, form, coulomb)))
    }

    /// The form the pair passes run in for `scene`, for the run's summary.
    pub fn form_name(&self, scene: &crate::scenario::Scene) -> &'static str {
        match &self.passes {
            MediumPasses::Water(w) => w.form_name(scene),
            MediumPasses::Soil(s) => s.form_name(scene),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn needs(rigid_before: bool, rigid_after: bool, exclude_lost: bool) -> Needs {
        Needs {
            walls: true,
            bodies: rigid_before || rigid_after,
            interface_bodies: false,
            rigid_before,
            rigid_after,
            exclude_lost,
        }
    }

    #[test]
    fn a_stage_that_moves_particles_inside_a_window_turns_its_fusion_off() {
        for s in Stage::ALL {
            let ends = [Stage::KickDrift, Stage::SortIfStaleForContinuity];
            if ends.contains(&s) {
                continue;
            }
            let fused = Fused::of(&[Stage::KickDrift, s, Stage::SortIfStaleForContinuity]);
            assert_eq!(fused.drift_measures_lists, !s.moves_particles(), "{s:?}");
            // A stage outside the window changes nothing.
            let fused = Fused::of(&[s, Stage::KickDrift, Stage::SortIfStaleForContinuity]);
            assert!(fused.drift_measures_lists, "{s:?}");
        }
        // Without its reader in the list, a measure is not fused.
        assert!(!Fused::of(&[Stage::DensityUpdate]).density_checks);
    }

    #[test]
    fn the_pipelines_fuse_what_no_body_correction_or_exclusion_crosses() {
        let fused = |n: Needs| Fused::of(&Pipeline::stages(&n));
        let all = Fused {
            drift_measures_lists: true,
            density_checks: true,
        };
        assert_eq!(fused(needs(false, false, false)), all);
        assert!(!fused(needs(true, false, false)).drift_measures_lists);
        assert!(fused(needs(true, false, false)).density_checks);
        assert!(fused(needs(false, true, false)).drift_measures_lists);
        assert!(!fused(needs(false, true, false)).density_checks);
        assert!(!fused(needs(false, false, true)).density_checks);
    }
}
