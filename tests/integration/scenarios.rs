//! Every canonical scenario runs a few steps end to end; a short, coarse hydrostatic column
//! settles to the hydrostatic pressure.
use crate::common::{scenario_path, temp_dir};
use sphpms::runner::{run, RunOptions};
use sphpms::scenario;

fn short(name: &str, extra: &[&str]) -> sphpms::runner::RunResult {
    let mut sets: Vec<String> = vec![
        "numerics.end_time=0.002".into(),
        "numerics.output_interval=0.001".into(),
    ];
    sets.extend(extra.iter().map(|s| s.to_string()));
    let loaded = scenario::load(&scenario_path(name), &sets).unwrap();
    let out = temp_dir(&format!("smoke-{name}"));
    let r = run(
        &loaded,
        &RunOptions {
            out: Some(out.clone()),
            progress: false,
            ..Default::default()
        },
    )
    .unwrap();
    for f in [
        "summary.json",
        "timeseries.csv",
        "particles.pvd",
        "particles_00000.vtu",
    ] {
        assert!(out.join(f).is_file(), "{name}: {f} missing");
    }
    r
}

#[test]
fn every_canonical_scenario_runs_a_few_steps() {
    let names: Vec<String> = scenario::list_scenarios()
        .into_iter()
        .map(|(n, _, _)| n)
        .collect();
    assert!(names.len() >= 2, "found {names:?}");
    for name in names {
        let r = short(&name, &[]);
        assert!(r.summary.timing.steps > 0, "{name} took no step");
        assert_eq!(r.summary.status, "completed");
    }
}

#[test]
fn coarse_hydrostatic_column_settles() {
    let sets: Vec<String> = [
        "numerics.spacing=0.02",
        "numerics.end_time=0.3",
        "numerics.output_interval=0.05",
        "numerics.snapshot_interval=0",
        "domain.min=[-0.07,-0.07,0.0]",
        "domain.max=[0.27,0.5,0.16]",
        "blocks.0.max=[0.2,0.3,0.16]",
        "walls.0.max=[0.2,0.35,0.16]",
        "materials.0.viscosity_alpha=0.2",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let loaded = scenario::load(&scenario_path("hydrostatic-column-slab"), &sets).unwrap();
    let r = run(&loaded, &RunOptions::default()).unwrap();
    let l2 = r.summary.metrics["pressure_l2_error"].value;
    let grad = r.summary.metrics["pressure_gradient_error"].value;
    let vmax = *r.series.column("max_speed_m_s").unwrap().last().unwrap();
    // At rest: speeds well below the free-fall speed sqrt(2 g H) = 2.4 m/s, pressure close to
    // hydrostatic (coarse: 15 particles over the depth).
    assert!(vmax < 0.05, "max speed {vmax} m/s");
    assert!(l2 < 0.03, "pressure L2 error {l2}");
    assert!(grad < 0.03, "pressure gradient error {grad}");
}
