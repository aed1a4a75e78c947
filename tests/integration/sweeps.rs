//! Parameter studies: a sweep run in one process and the same sweep's plan run by `xargs -P 2`
//! then gathered give the same table, byte for byte, and figures; two processes starting the same cache entry
//! make it once; a case that blows up is a row; bad grids are input errors.
use crate::common::{binary, temp_dir};
use std::process::Command;

/// A short plane dam break at a/10 over two grids (4 runs of about a second).
const SWEEP: [&str; 12] = [
    "dam-break",
    "--grid",
    "materials.0.viscosity_alpha=0.02,0.05",
    "--grid",
    "materials.0.sound_speed=20,25",
    "--set",
    "numerics.spacing=0.005715",
    "--set",
    "numerics.end_time=0.1",
    "--set",
    "numerics.snapshot_interval=0",
    "--metrics=energy_change,particles_medium",
];

fn sphpms(args: &[&str]) -> std::process::Output {
    Command::new(binary())
        .args(args)
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .unwrap()
}

#[test]
fn a_plan_run_by_xargs_gathers_to_the_sweep_of_one_process() {
    let (one, many) = (temp_dir("sweep-one"), temp_dir("sweep-xargs"));
    let (one_s, many_s) = (one.display().to_string(), many.display().to_string());
    let mut args = vec!["sweep"];
    args.extend(SWEEP);
    args.extend(["--out", &one_s]);
    let out = sphpms(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The plan, one command per line, run two at a time by xargs.
    let mut plan = vec!["plan", "sweep"];
    plan.extend(SWEEP);
    plan.extend(["--out", &many_s]);
    let lines = sphpms(&plan);
    assert!(lines.status.success());
    let text = String::from_utf8(lines.stdout).unwrap();
    assert_eq!(text.lines().count(), 4);
    let bin = binary().display().to_string();
    let script = text.replace("sphpms scenario", &format!("{bin} scenario"));
    let file = many.join("plan.txt");
    std::fs::write(&file, script).unwrap();
    let status = Command::new("sh")
        .arg("-c")
        .arg(format!("xargs -P 2 -I CMD sh -c CMD < {}", file.display()))
        .env("RAYON_NUM_THREADS", "1")
        .status()
        .unwrap();
    assert!(status.success());
    let mut gather = vec!["sweep"];
    gather.extend(SWEEP);
    gather.extend(["--out", &many_s, "--render-only"]);
    let out = sphpms(&gather);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let name = "dam-break-materials_0_viscosity_alpha-materials_0_sound_speed";
    let (a, b) = (
        one.join("sweeps").join(name),
        many.join("sweeps").join(name),
    );
    let csv_a = std::fs::read_to_string(a.join("sweep.csv")).unwrap();
    let csv_b = std::fs::read_to_string(b.join("sweep.csv")).unwrap();
    // A function of the runs alone: the wall times are in sweep-timing.csv.
    assert_eq!(csv_a, csv_b);
    let timing = std::fs::read_to_string(a.join("sweep-timing.csv")).unwrap();
    assert_eq!(timing.lines().count(), 5);
    assert!(timing
        .lines()
        .next()
        .unwrap()
        .ends_with(",status,wall_s,run"));
    assert_eq!(csv_a.lines().count(), 5);
    assert!(!csv_a.contains("missing"));
    let mut figures = 0;
    for e in std::fs::read_dir(&a).unwrap() {
        let f = e.unwrap().file_name();
        if f.to_string_lossy().ends_with(".png") || f.to_string_lossy().ends_with(".svg") {
            assert!(
                std::fs::read(a.join(&f)).unwrap() == std::fs::read(b.join(&f)).unwrap(),
                "{f:?} differs"
            );
            figures += 1;
        }
    }
    // Each metric against each key, and its map: 2 metrics x 2 figures x (png, svg).
    assert_eq!(figures, 8);
}

#[test]
fn two_processes_starting_one_cache_entry_make_it_once() {
    let dir = temp_dir("cache-race");
    let entry = dir.join("runs").join("entry");
    let e = entry.display().to_string();
    let args = [
        "scenario",
        "dam-break",
        "--set",
        "numerics.spacing=0.005715",
        "--set",
        "numerics.end_time=0.15",
        "--out",
        &e,
        "--cached",
        "--quiet",
    ];
    let spawn = || {
        Command::new(binary())
            .args(args)
            .env("RAYON_NUM_THREADS", "1")
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn(), spawn());
    let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
    assert!(a.status.success() && b.status.success());
    let said = |o: &std::process::Output| {
        String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr)
    };
    // One made it; the other waited for it and found it finished.
    let reused = [&a, &b]
        .iter()
        .filter(|o| said(o).contains("finished run already"))
        .count();
    assert_eq!(reused, 1, "{}\n---\n{}", said(&a), said(&b));
    let summary = std::fs::read_to_string(entry.join("summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"completed\""));
    let leftovers: Vec<_> = std::fs::read_dir(&entry)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".partial") || n == "run.lock" || n == "checkpoint.bin")
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn a_case_that_blows_up_is_a_row_of_the_sweep() {
    let dir = temp_dir("sweep-stop");
    let d = dir.display().to_string();
    let out = sphpms(&[
        "sweep",
        "dam-break",
        "--grid",
        "numerics.max_speed=50,0.3",
        "--set",
        "numerics.spacing=0.005715",
        "--set",
        "numerics.end_time=0.1",
        "--metrics",
        "energy_change",
        "--out",
        &d,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv =
        std::fs::read_to_string(dir.join("sweeps/dam-break-numerics_max_speed/sweep.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 2);
    assert!(rows[0].contains(",completed,"), "{csv}");
    assert!(rows[1].contains("stopped: "), "{csv}");
}

#[test]
fn bad_grids_and_case_files_are_input_errors_and_run_nothing() {
    let dir = temp_dir("sweep-bad");
    let d = dir.display().to_string();
    let cases = dir.join("cases.csv");
    std::fs::write(&cases, "numerics.cfl,numerics.spacing\n0.2,0.005715\n0.3\n").unwrap();
    let c = cases.display().to_string();
    for (args, needle) in [
        (vec!["--grid", "numerics.nope=1,2"], "nope"),
        (vec!["--grid", "numerics.cfl="], "empty value"),
        (vec!["--grid", "numerics.cfl=fast,0.2"], "numerics.cfl"),
        (vec!["--cases", c.as_str()], "line 3"),
        (vec![], "nothing to sweep"),
    ] {
        let mut a = vec!["sweep", "dam-break", "--out", &d];
        a.extend(args.iter());
        let out = sphpms(&a);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: `{needle}` not in {err}");
        assert!(!dir.join("runs").exists(), "{args:?} ran something");
    }
}

#[test]
fn a_sweep_over_the_spacing_tabulates_each_metrics_convergence() {
    let dir = temp_dir("sweep-spacing");
    let d = dir.display().to_string();
    let out = sphpms(&[
        "sweep",
        "dam-break",
        "--grid",
        "numerics.spacing=0.011430,0.008573,0.005715",
        "--set",
        "domain.min=[-0.06,-0.06]",
        "--set",
        "domain.max=[0.53,0.7]",
        "--set",
        "numerics.end_time=0.05",
        "--set",
        "numerics.snapshot_interval=0",
        "--metrics=particles_medium,energy_change",
        "--out",
        &d,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table =
        std::fs::read_to_string(dir.join("sweeps/dam-break-numerics_spacing/convergence.csv"))
            .unwrap();
    let rows: Vec<&str> = table.lines().collect();
    assert_eq!(
        rows[0],
        "metric,values_coarse_to_fine,observed_order,extrapolated,gci_fine,note"
    );
    assert_eq!(rows.len(), 3, "{table}");
    // Every row gives its three values coarse to fine, and either an estimate or why not.
    for r in &rows[1..] {
        let f: Vec<&str> = r.split(',').collect();
        assert_eq!(f.len(), 6, "{r}");
        assert_eq!(f[1].split(' ').count(), 3, "{r}");
        assert!(f[1].starts_with("0.01143:"), "{r}");
        assert!(!f[2].is_empty() || !f[5].is_empty(), "{r}");
    }
}
