//! Runs that survive interruption: a resumed run writes the same bytes as an uninterrupted one
//! (interrupted at a step the test picks, by Ctrl-C, and by `kill -9` at a random moment);
//! after `kill -9` every output file present is complete; checkpoints of other code or other
//! scenarios are refused.
use crate::common::{binary, scenario_path, temp_dir};
use sphpms::io::checkpoint::{Checkpoint, FILE};
use sphpms::runner::{run, RunError, RunOptions};
use sphpms::scenario;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

fn sets(end: &str) -> Vec<String> {
    vec![
        format!("numerics.end_time={end}"),
        "numerics.output_interval=0.001".into(),
        "numerics.snapshot_interval=0.004".into(),
    ]
}

/// `summary.json` without its timing block (wall times differ from run to run).
fn summary_without_timing(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v.as_object_mut().unwrap().remove("timing");
    v
}

/// Every output file of `a` is in `b` with the same bytes (summary.json: but for its timing).
fn assert_same_outputs(a: &Path, b: &Path) {
    let mut compared = 0;
    for entry in std::fs::read_dir(a).unwrap() {
        let name = entry.unwrap().file_name();
        let n = name.to_string_lossy().to_string();
        if n == "summary.json" {
            assert_eq!(summary_without_timing(a), summary_without_timing(b));
        } else {
            let other = std::fs::read(b.join(&name))
                .unwrap_or_else(|_| panic!("{n} is missing from {}", b.display()));
            assert!(
                std::fs::read(a.join(&name)).unwrap() == other,
                "{n} differs"
            );
        }
        compared += 1;
    }
    assert_eq!(
        compared,
        std::fs::read_dir(b).unwrap().count(),
        "file sets differ"
    );
    assert!(compared >= 5, "only {compared} files compared");
}

fn resume_matches(name: &str, end: &str, extra: &[&str]) {
    let mut all = sets(end);
    all.extend(extra.iter().map(|s| s.to_string()));
    let loaded = scenario::load(&scenario_path(name), &all).unwrap();
    let whole = temp_dir(&format!("resume-{name}-whole"));
    let opts = |dir: &Path| RunOptions {
        out: Some(dir.to_path_buf()),
        ..Default::default()
    };
    let full = run(&loaded, &opts(&whole)).unwrap();
    assert!(
        !whole.join(FILE).exists(),
        "a completed run leaves no checkpoint"
    );
    // Stop at a step that is neither an output step nor the first or last.
    let stop = full.summary.timing.steps * 3 / 7;
    let parts = temp_dir(&format!("resume-{name}-parts"));
    let first = run(
        &loaded,
        &RunOptions {
            stop_after_steps: Some(stop),
            ..opts(&parts)
        },
    );
    match first {
        Err(RunError::Interrupted { steps, .. }) => assert_eq!(steps, stop),
        other => panic!("expected an interruption, got {:?}", other.err()),
    }
    assert!(parts.join(FILE).exists());
    let resumed = run(
        &loaded,
        &RunOptions {
            resume: true,
            ..opts(&parts)
        },
    )
    .unwrap();
    assert_eq!(resumed.summary.timing.steps, full.summary.timing.steps);
    assert_eq!(
        resumed.summary.timing.neighbour_builds,
        full.summary.timing.neighbour_builds
    );
    assert!(
        full.summary.timing.neighbour_builds >= 5,
        "the run must rebuild its neighbours on both sides of the stop"
    );
    assert_same_outputs(&whole, &parts);
}

#[test]
fn resumed_water_run_writes_the_same_bytes() {
    // 0.05 s: about 380 steps, over which the collapsing column rebuilds its Verlet lists
    // about 11 times, so the run stops and resumes between two builds.
    resume_matches("dam-break", "0.05", &[]);
}

#[test]
fn resumed_soil_run_with_a_body_writes_the_same_bytes() {
    // The body thrown into the soil, so that it moves the lists' skin several times over:
    // about 160 steps and 7 builds.
    resume_matches("resting-body", "0.06", &["bodies.0.velocity=[3,-3,0]"]);
}

#[test]
fn checkpoints_of_other_scenarios_or_code_are_refused() {
    let loaded = scenario::load(&scenario_path("resting-body"), &sets("0.01")).unwrap();
    let dir = temp_dir("resume-refused");
    let r = run(
        &loaded,
        &RunOptions {
            out: Some(dir.clone()),
            stop_after_steps: Some(5),
            ..Default::default()
        },
    );
    assert!(matches!(r, Err(RunError::Interrupted { .. })));
    let resume = |sets: &[String], name: &str| {
        let l = scenario::load(&scenario_path(name), sets).unwrap();
        run(
            &l,
            &RunOptions {
                out: Some(dir.clone()),
                resume: true,
                ..Default::default()
            },
        )
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default()
    };
    let other_params = resume(&sets("0.02"), "resting-body");
    assert!(other_params.contains("with parameters"), "{other_params}");
    let other_scenario = resume(&sets("0.01"), "dam-break");
    assert!(
        other_scenario.contains("not of `dam-break`"),
        "{other_scenario}"
    );
    // The same checkpoint as if written by another version of the code.
    let bytes = std::fs::read(dir.join(FILE)).unwrap();
    let mut ck: Checkpoint = bincode::deserialize(&bytes).unwrap();
    ck.code_version = "0.0.0+0000000000000000".into();
    std::fs::write(dir.join(FILE), bincode::serialize(&ck).unwrap()).unwrap();
    let other_code = resume(&sets("0.01"), "resting-body");
    assert!(
        other_code.contains("written by code version 0.0.0"),
        "{other_code}"
    );
    std::fs::write(dir.join(FILE), b"not a checkpoint").unwrap();
    let garbage = resume(&sets("0.01"), "resting-body");
    assert!(garbage.contains("not a checkpoint"), "{garbage}");
}

/// Checks that a file written by a run is complete: parses as what its name says.
fn assert_complete(path: &Path) {
    let n = path.file_name().unwrap().to_string_lossy().to_string();
    let bytes = std::fs::read(path).unwrap();
    let text = || String::from_utf8(bytes.clone()).unwrap();
    if n.ends_with(".json") {
        serde_json::from_slice::<serde_json::Value>(&bytes).unwrap_or_else(|e| panic!("{n}: {e}"));
    } else if n.ends_with(".csv") {
        let t = text();
        assert!(t.ends_with('\n'), "{n} ends inside a line");
        let mut lines = t.lines();
        let width = lines.next().unwrap().split(',').count();
        for l in lines {
            let cells: Vec<&str> = l.split(',').collect();
            assert_eq!(cells.len(), width, "{n}: short row {l}");
            assert!(cells.iter().all(|c| c.parse::<f64>().is_ok()), "{n}: {l}");
        }
    } else if n.ends_with(".vtu") || n.ends_with(".pvd") {
        assert!(
            text().trim_end().ends_with("</VTKFile>"),
            "{n} is cut short"
        );
    } else if n.ends_with(".svg") {
        assert!(text().trim_end().ends_with("</svg>"), "{n} is cut short");
    } else if n.ends_with(".png") {
        image::load_from_memory(&bytes).unwrap_or_else(|e| panic!("{n}: {e}"));
    } else if n == FILE {
        bincode::deserialize::<Checkpoint>(&bytes).unwrap_or_else(|e| panic!("{n}: {e}"));
    } else {
        panic!("unexpected output file {n}");
    }
}

fn cli_args(dir: &Path, resume: bool) -> Vec<String> {
    let mut a = vec![
        "--threads".into(),
        "2".into(),
        "scenario".into(),
        "dam-break".into(),
    ];
    a.extend([
        if resume { "--resume" } else { "--out" }.into(),
        dir.display().to_string(),
    ]);
    a.push("--quiet".into());
    for s in sets("0.02")
        .into_iter()
        .chain(["numerics.checkpoint_steps=10".to_string()])
    {
        a.extend(["--set".into(), s]);
    }
    a
}

#[test]
fn after_kill_9_every_file_is_complete_and_the_run_resumes_to_the_same_bytes() {
    let whole = temp_dir("kill-whole");
    let t0 = Instant::now();
    let ok = Command::new(binary())
        .args(cli_args(&whole, false))
        .output()
        .unwrap();
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let duration = t0.elapsed();
    // A moment in the run that changes from one test run to the next (printed to reproduce).
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .subsec_nanos();
    let mut resumed_once = false;
    for k in 0..3u32 {
        let frac = ((nanos / (k + 1)) % 1000) as f64 / 1000.0;
        let delay = duration.mul_f64(0.1 + 0.8 * frac);
        eprintln!(
            "kill -9 after {:.3} s of a {:.3} s run",
            delay.as_secs_f64(),
            duration.as_secs_f64()
        );
        let dir = temp_dir(&format!("kill-{k}"));
        let mut child = Command::new(binary())
            .args(cli_args(&dir, false))
            .spawn()
            .unwrap();
        std::thread::sleep(delay);
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if !p.to_string_lossy().ends_with(sphpms::io::PARTIAL) {
                assert_complete(&p);
            }
        }
        if dir.join(FILE).exists() {
            let r = Command::new(binary())
                .args(cli_args(&dir, true))
                .output()
                .unwrap();
            assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
            let leftovers: Vec<_> = std::fs::read_dir(&dir)
                .unwrap()
                .filter_map(|e| e.ok())
                .filter(|e| {
                    e.file_name()
                        .to_string_lossy()
                        .ends_with(sphpms::io::PARTIAL)
                })
                .collect();
            assert!(
                leftovers.is_empty(),
                "partial files left after the resumed run"
            );
            assert_same_outputs(&whole, &dir);
            resumed_once = true;
        }
    }
    if !resumed_once {
        eprintln!("no kill came after the first checkpoint: resume not exercised this time");
    }
}

#[test]
fn ctrl_c_stops_at_the_end_of_a_step_with_a_checkpoint() {
    let dir = temp_dir("ctrl-c");
    let mut args = cli_args(&dir, false);
    args.extend(["--set".into(), "numerics.end_time=5".into()]);
    let child = Command::new(binary()).args(&args).spawn().unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while !dir.join("timeseries.csv").exists() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(50));
    }
    std::thread::sleep(Duration::from_millis(300));
    let k = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(k.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130));
    assert!(dir.join(FILE).exists(), "no checkpoint after Ctrl-C");
    let summary = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    assert!(summary.contains("interrupted at step"), "{summary}");
}
