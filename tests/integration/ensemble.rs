//! Ensembles: `numerics.jitter` moves the medium's starting positions off the lattice by up to
//! that fraction of the spacing, reproducibly from `numerics.seed` (the same bytes on 1 and 2
//! threads, other bytes for another seed, the lattice's bytes at jitter 0), and
//! `sweep --ensemble N` runs N seeds and tabulates the spread of every metric.
use crate::common::{binary, run_on_threads, scenario_path, temp_dir};
use sphpms::particles::Kind;
use sphpms::scenario::{self, Scene};
use std::process::Command;

/// The plane dam break at a/10, 0.05 s, written to a folder named by `tag`.
fn dam_break(tag: &str, extra: &[&str], threads: usize) -> std::path::PathBuf {
    let mut sets = vec![
        "numerics.spacing=0.005715".to_string(),
        "numerics.end_time=0.05".to_string(),
        "numerics.output_interval=0.005".to_string(),
        "numerics.snapshot_interval=0.025".to_string(),
    ];
    sets.extend(extra.iter().map(|s| s.to_string()));
    let loaded = scenario::load(&scenario_path("dam-break"), &sets).unwrap();
    let out = temp_dir(&format!("ensemble-{tag}-{threads}"));
    run_on_threads(&loaded, &out, threads);
    out
}

/// The bytes of a run's time series and snapshots.
fn outputs(dir: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".csv") || n.ends_with(".vtu") || n.ends_with(".pvd"))
        .map(|n| (n.clone(), std::fs::read(dir.join(&n)).unwrap()))
        .collect();
    files.sort();
    assert!(files.len() >= 3, "{}", dir.display());
    files
}

#[test]
fn jitter_zero_is_the_lattice_and_a_seed_is_the_same_on_any_thread_count() {
    let plain = outputs(&dam_break("plain", &[], 1));
    assert!(plain == outputs(&dam_break("zero", &["numerics.jitter=0"], 1)));
    let seeded = ["numerics.jitter=0.1", "numerics.seed=7"];
    let one = outputs(&dam_break("seed7", &seeded, 1));
    assert!(one == outputs(&dam_break("seed7", &seeded, 2)));
    let other = outputs(&dam_break(
        "seed8",
        &["numerics.jitter=0.1", "numerics.seed=8"],
        1,
    ));
    let series = |o: &[(String, Vec<u8>)]| {
        o.iter()
            .find(|f| f.0 == "timeseries.csv")
            .unwrap()
            .1
            .clone()
    };
    assert!(
        series(&one) != series(&other),
        "seeds 7 and 8 gave the same run"
    );
    assert!(
        series(&one) != series(&plain),
        "jitter 0.1 gave the lattice's run"
    );
}

#[test]
fn the_jitter_moves_each_medium_particle_within_its_bound_in_the_scenes_dimensions() {
    for (name, dim) in [("dam-break", 2), ("dam-break-slab", 3), ("resting-body", 3)] {
        let scene = |sets: &[&str]| {
            let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
            Scene::build(
                &scenario::load(&scenario_path(name), &sets)
                    .unwrap()
                    .scenario,
            )
            .unwrap()
        };
        let (a, b) = (
            scene(&[]),
            scene(&["numerics.jitter=0.3", "numerics.seed=3"]),
        );
        let (pa, pb) = (&a.particles, &b.particles);
        assert_eq!(pa.len(), pb.len(), "{name}");
        let (mut largest, mut moved) = ([0.0f64; 3], 0);
        for i in 0..pa.len() {
            let d = pb.pos[i] - pa.pos[i];
            if pa.kind[i] != Kind::Medium {
                assert_eq!(
                    d.norm(),
                    0.0,
                    "{name}: particle {i} of kind {:?} moved",
                    pa.kind[i]
                );
                continue;
            }
            moved += (d.norm() > 0.0) as usize;
            for k in 0..3 {
                largest[k] = largest[k].max(d[k].abs() / a.dx);
            }
        }
        assert!(
            largest.iter().all(|&l| l <= 0.3),
            "{name}: {largest:?} spacings"
        );
        assert!(
            largest[0] > 0.29 && largest[1] > 0.29,
            "{name}: {largest:?} spacings"
        );
        assert_eq!(
            largest[2] > 0.29,
            dim == 3,
            "{name}: {largest:?} spacings along z"
        );
        let medium = pa.kind.iter().filter(|&&k| k == Kind::Medium).count();
        assert_eq!(moved, medium, "{name}");
    }
}

#[test]
fn an_ensemble_sweep_tabulates_the_spread_of_its_members() {
    let dir = temp_dir("ensemble-sweep");
    let d = dir.display().to_string();
    let args = [
        "sweep",
        "dam-break",
        "--ensemble",
        "3",
        "--set",
        "numerics.spacing=0.005715",
        "--set",
        "numerics.end_time=0.05",
        "--set",
        "numerics.snapshot_interval=0",
        "--metrics=front_m,energy_change",
        "--out",
        &d,
    ];
    let out = Command::new(binary())
        .args(args)
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let folder = dir.join("sweeps/dam-break-ensemble");
    let sweep = std::fs::read_to_string(folder.join("sweep.csv")).unwrap();
    assert_eq!(sweep.lines().count(), 4, "{sweep}");
    assert!(
        sweep.starts_with("numerics.seed,front_m,energy_change,status,run\n"),
        "{sweep}"
    );
    let table = std::fs::read_to_string(folder.join("ensemble.csv")).unwrap();
    let energy: Vec<&str> = table
        .lines()
        .find(|l| l.starts_with("energy_change,"))
        .unwrap()
        .split(',')
        .collect();
    assert_eq!(energy[1], "3", "{table}");
    // The members differ (their starting positions do), so the spread is not zero.
    let std: f64 = energy[3].parse().unwrap();
    assert!(std > 0.0, "{table}");
    let timing = std::fs::read_to_string(folder.join("sweep-timing.csv")).unwrap();
    assert!(
        timing.starts_with("numerics.seed,status,wall_s,run\n"),
        "{timing}"
    );
}

#[test]
fn bad_ensembles_are_input_errors_and_run_nothing() {
    let dir = temp_dir("ensemble-bad");
    let d = dir.display().to_string();
    for (extra, needle) in [
        (vec!["--ensemble", "0"], "--ensemble 0"),
        (
            vec!["--ensemble", "2", "--set", "numerics.jitter=0.5"],
            "numerics.jitter",
        ),
        (
            vec!["--ensemble", "2", "--set", "numerics.jitter=-0.1"],
            "numerics.jitter",
        ),
        (
            vec!["--ensemble", "2", "--grid", "numerics.cfl=0.1,0.2"],
            "one of --ensemble",
        ),
    ] {
        let mut args = vec!["sweep", "dam-break", "--out", &d];
        args.extend(&extra);
        let out = Command::new(binary()).args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(
            err.contains(needle) && err.lines().count() == 1,
            "{extra:?}: {err}"
        );
    }
    for seed in ["1.5", "-1", "\"a\""] {
        let set = format!("numerics.seed={seed}");
        let out = Command::new(binary())
            .args(["scenario", "dam-break", "--set", &set, "--out", &d])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {err}");
        assert!(
            err.contains("numerics.seed") && err.lines().count() == 1,
            "{set}: {err}"
        );
    }
    assert!(
        std::fs::read_dir(&dir).unwrap().next().is_none(),
        "something was written"
    );
}
