//! No silent energy gain: a closed scene only dissipates, so a completed run whose mechanical
//! energy rose above its start by more than `runner::ENERGY_RISE_LIMIT` of the energy scale
//! ends `unstable` (and the `scenario` command exits with 4), under every PMS variant.
use crate::baselines::SHORT;
use crate::common::{binary, scenario_path};
use sphpms::rigid::variants::ALL;
use sphpms::runner::{self, RunOptions, ENERGY_RISE_LIMIT};
use sphpms::scenario;

/// The body of `resting-on-floor` ten times denser than the medium, on the floor (coarse: Δd
/// 0.1 m, 1 s).
fn heavy(variant: &str) -> Vec<String> {
    let mut sets: Vec<String> = SHORT.iter().map(|s| s.to_string()).collect();
    sets.push("bodies.0.density=10000".into());
    sets.push(format!("variant={variant}"));
    sets
}

#[test]
fn a_heavy_body_on_the_floor_gains_no_energy_silently_under_any_variant() {
    let mut flagged = 0;
    for v in ALL {
        let loaded = scenario::load(&scenario_path("resting-on-floor"), &heavy(v.name)).unwrap();
        let r = match runner::run(&loaded, &RunOptions::default()) {
            Ok(r) => r,
            // A blow-up stops the run with exit 3: not silent either.
            Err(runner::RunError::BlowUp { .. }) => continue,
            Err(e) => panic!("{}: {e}", v.name),
        };
        let rise = r.summary.metrics["energy_rise_max"].value;
        let status = &r.summary.status;
        if rise > ENERGY_RISE_LIMIT {
            flagged += 1;
            assert!(
                status.starts_with("unstable: the mechanical energy rose"),
                "{}: energy rose {rise} of its scale, status {status}",
                v.name
            );
        } else {
            assert_eq!(status, "completed", "{}", v.name);
        }
    }
    // The seed coupling's wall pairs push a body much denser than the medium off the floor
    // (the walls carry the medium's mass and density): the check must see it.
    assert!(
        flagged > 0,
        "no variant gained energy: the case no longer tests the check"
    );
}

#[test]
fn an_unstable_run_exits_with_code_4_and_a_warning() {
    let out = crate::common::temp_dir("energy-gain-exit");
    let mut args = vec![
        "--threads".to_string(),
        "1".into(),
        "scenario".into(),
        "resting-on-floor".into(),
        "--quiet".into(),
        "--out".into(),
        out.display().to_string(),
    ];
    for s in heavy("paper") {
        args.push("--set".into());
        args.push(s);
    }
    let run = std::process::Command::new(binary())
        .args(&args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(4), "{stderr}");
    assert!(
        stderr.contains("warning:") && stderr.contains("from t = "),
        "{stderr}"
    );
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"unstable: "), "{summary}");
}
