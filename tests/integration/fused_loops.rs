//! The small loops that ride on other stages' loops (`solver::pipeline::Fused`: the lists'
//! staleness on the kick-drift, the blow-up checks on the density update, the largest
//! acceleration on the kick-drift) give what separate loops give, bit for bit.
use crate::common::solver_of;
use sphpms::bench::{self, SceneType};
use sphpms::solver::Solver;

/// Steps `a` (fused) and `b` (separate loops) side by side; both must take the same steps and
/// stop at the same blow-up, if any. Returns the steps taken and the sorts.
fn step_both(a: &mut Solver, b: &mut Solver, steps: usize, name: &str) -> (usize, u64) {
    b.fuse_small_loops(false);
    for k in 0..steps {
        let (ra, rb) = (a.step(1.0), b.step(1.0));
        match (ra, rb) {
            (Ok(x), Ok(y)) => assert_eq!(x.to_bits(), y.to_bits(), "{name}: step {k}"),
            (Err(x), Err(y)) => {
                assert_eq!(x.to_string(), y.to_string(), "{name}: the blow-ups differ");
                return (k, a.clock.rebuilds);
            }
            (x, y) => panic!("{name}: step {k}: fused {x:?}, separate {y:?}"),
        }
        let amax = a
            .accelerations()
            .iter()
            .map(|v| v.norm())
            .fold(0.0, f64::max);
        assert_eq!(
            a.clock.amax.to_bits(),
            amax.to_bits(),
            "{name}: largest acceleration"
        );
    }
    let (p, q) = (&a.scene.particles, &b.scene.particles);
    assert_eq!(p.id, q.id, "{name}: particle order");
    for i in 0..p.len() {
        assert!(
            p.pos[i] == q.pos[i]
                && p.vel[i] == q.vel[i]
                && p.rho[i].to_bits() == q.rho[i].to_bits(),
            "{name}: particle {} differs",
            p.id[i]
        );
    }
    assert_eq!(a.clock.rebuilds, b.clock.rebuilds, "{name}: sorts");
    assert_eq!(a.clock.interactions, b.clock.interactions, "{name}: pairs");
    (steps, a.clock.rebuilds)
}

/// How a case builds its solver (twice: fused and separate).
type Build = dyn Fn() -> Solver;

#[test]
fn fused_loops_give_the_separate_loops_results() {
    let cases: Vec<(&str, Box<Build>)> = vec![
        ("dam break", Box::new(|| solver_of("dam-break-slab", &[]))),
        (
            "soil collapse",
            Box::new(|| solver_of("soil-collapse-slab", &[])),
        ),
        ("resting body", Box::new(|| solver_of("resting-body", &[]))),
        (
            "resting body, rigid-continuity",
            Box::new(|| solver_of("resting-body", &["variant=rigid-continuity"])),
        ),
        (
            "water box (periodic)",
            Box::new(|| bench::build(SceneType::WaterBox, 3000).unwrap()),
        ),
        (
            "soil box (periodic, sheared)",
            Box::new(|| bench::build(SceneType::SoilBox, 3000).unwrap()),
        ),
    ];
    let mut sorted = 0;
    for (name, build) in &cases {
        let (mut a, mut b) = (build(), build());
        let (steps, sorts) = step_both(&mut a, &mut b, 60, name);
        assert_eq!(steps, 60, "{name} stopped");
        sorted += (sorts > 1) as usize;
    }
    assert!(
        sorted >= 2,
        "too few scenes re-sorted in their steps to test the staleness"
    );
}

/// A run that blows up (a runaway limit far below the dam break's speeds) stops at the same
/// step with the same particle and message either way.
#[test]
fn fused_checks_stop_a_run_where_the_separate_checks_do() {
    let build = || solver_of("dam-break-slab", &["numerics.max_speed=0.05"]);
    let (mut a, mut b) = (build(), build());
    let (steps, _) = step_both(&mut a, &mut b, 2000, "dam break, runaway limit 0.05 m/s");
    assert!(steps < 2000, "the dam break did not reach 0.05 m/s");
}
