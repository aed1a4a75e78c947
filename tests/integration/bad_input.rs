//! Bad input ends with one clear line naming the file, key and value, and exit code 2; a run
//! that blows up stops with step, time and particle, exit code 3, and keeps its outputs.
use crate::common::{binary, scenario_path, temp_dir};
use std::process::Command;

fn run(args: &[&str]) -> (i32, String) {
    let out = Command::new(binary()).args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

fn with_file(tag: &str, text: &str) -> String {
    let d = temp_dir(&format!("bad-{tag}"));
    let f = d.join("case.toml");
    std::fs::write(&f, text).unwrap();
    f.display().to_string()
}

fn expect_error(args: &[&str], needles: &[&str]) {
    let (code, err) = run(args);
    assert_eq!(code, 2, "args {args:?}: stderr {err}");
    assert_eq!(err.trim().lines().count(), 1, "not one line: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
}

fn dam_break_text() -> String {
    std::fs::read_to_string(scenario_path("dam-break")).unwrap()
}

#[test]
fn malformed_file() {
    let f = with_file("malformed", "name = \"x\"\n[numerics\nspacing = 1");
    expect_error(&["scenario", &f, "--quiet"], &[&f, "line"]);
}

#[test]
fn unknown_key() {
    let f = with_file(
        "unknown",
        &dam_break_text().replace("[numerics]", "[numerics]\nclf = 0.3"),
    );
    expect_error(&["scenario", &f, "--quiet"], &[&f, "clf"]);
}

#[test]
fn wrong_type() {
    let f = with_file(
        "type",
        &dam_break_text().replace("spacing = 0.0028575", "spacing = \"fine\""),
    );
    expect_error(
        &["scenario", &f, "--quiet"],
        &[&f, "numerics.spacing", "fine"],
    );
}

#[test]
fn unknown_name_of_a_choice() {
    let f = scenario_path("hydrostatic-column-slab")
        .display()
        .to_string();
    expect_error(
        &["scenario", &f, "--quiet", "--set", "blocks.0.lattice=hex"],
        &[&f, "blocks[0].lattice", "hex", "fcc"],
    );
}

#[test]
fn an_unknown_variant_is_bad_input_with_or_without_bodies() {
    for name in ["dam-break", "resting-body"] {
        let f = scenario_path(name).display().to_string();
        expect_error(
            &["scenario", &f, "--quiet", "--variant", "foo"],
            &[&f, "--variant foo", "unknown PMS variant", "recommended"],
        );
    }
}

#[test]
fn non_positive_density_and_spacing() {
    let f = scenario_path("dam-break").display().to_string();
    expect_error(
        &[
            "scenario",
            &f,
            "--quiet",
            "--set",
            "materials.0.density=-1000",
        ],
        &["materials[0].density", "-1000"],
    );
    expect_error(
        &["scenario", &f, "--quiet", "--set", "numerics.spacing=0"],
        &["numerics.spacing", "= 0"],
    );
}

#[test]
fn block_outside_the_tank() {
    let f = scenario_path("dam-break").display().to_string();
    expect_error(
        &[
            "scenario",
            &f,
            "--quiet",
            "--set",
            "blocks.0.max=[0.6,0.1143]",
        ],
        &["blocks[0]", "0.6"],
    );
}

#[test]
fn unknown_scenario_name() {
    expect_error(
        &["scenario", "no-such-case", "--quiet"],
        &["no-such-case", "unknown scenario", "dam-break"],
    );
}

#[test]
fn bad_override_syntax() {
    expect_error(
        &[
            "scenario",
            "dam-break",
            "--quiet",
            "--set",
            "numerics.spacing",
        ],
        &["--set numerics.spacing", "key=value"],
    );
}

#[test]
fn a_blow_up_stops_at_once_and_keeps_the_outputs() {
    let out = temp_dir("blowup");
    let o = out.display().to_string();
    // A runaway-speed limit below what gravity gives in the first steps: the check must fire.
    let (code, err) = run(&[
        "scenario",
        "dam-break",
        "--quiet",
        "--out",
        &o,
        "--set",
        "numerics.max_speed=0.01",
    ]);
    assert_eq!(code, 3, "{err}");
    assert!(
        err.contains("blew up at step") && err.contains("particle") && err.contains("runaway"),
        "{err}"
    );
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert!(csv.lines().count() >= 2);
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(
        summary.contains("\"status\": \"stopped: blew up"),
        "{summary}"
    );
}

#[test]
fn an_output_folder_that_cannot_be_made_is_an_error_before_the_run() {
    let d = temp_dir("bad-out");
    let file = d.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let out = file.join("sub").display().to_string();
    expect_error(
        &["scenario", "dam-break", "--out", &out, "--quiet"],
        &[&out],
    );
}

#[test]
fn too_little_free_space_is_an_error_before_the_run() {
    let d = temp_dir("bad-space");
    let e = sphpms::io::ensure_writable(&d, u64::MAX).unwrap_err();
    assert!(
        e.contains("MB free") && e.contains(&d.display().to_string()),
        "{e}"
    );
    assert!(sphpms::io::ensure_writable(&d, 1).is_ok());
}

#[test]
fn a_closed_stdout_is_not_a_panic() {
    // The read end is closed before the program starts, so its first line already fails
    // (`sphpms list | head -0`); Rust ignores SIGPIPE, so a bare println! would panic.
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let out = Command::new(binary())
        .arg("list")
        .stdout(writer)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(out.status.code(), Some(0), "{err}");
}

#[test]
fn coulomb_walls_need_a_friction_angle_and_soil() {
    let text = std::fs::read_to_string(scenario_path("soil-collapse")).unwrap();
    let without: String = text
        .lines()
        .filter(|l| !l.contains("wall friction angle"))
        .map(|l| format!("{l}\n"))
        .collect();
    assert!(without.contains("slip = \"coulomb\"") && without.len() < text.len());
    let f = with_file("coulomb-angle", &without);
    expect_error(
        &["scenario", &f, "--quiet"],
        &[&f, "walls[0].friction_angle", "missing"],
    );
    expect_error(
        &[
            "scenario",
            "soil-collapse",
            "--quiet",
            "--set",
            "walls.0.slip=coulomb",
            "--set",
            "walls.0.friction_angle=95",
        ],
        &["walls[0].friction_angle", "95"],
    );
    expect_error(
        &[
            "scenario",
            "dam-break",
            "--quiet",
            "--set",
            "walls.0.slip=coulomb",
            "--set",
            "walls.0.friction_angle=20",
        ],
        &["walls[0].slip", "soil"],
    );
}

#[test]
fn a_command_line_error_is_one_line_with_exit_2() {
    expect_error(&["scenario"], &["<NAME|PATH.toml>"]);
    expect_error(&["scenario", "dam-break", "--bogus"], &["--bogus"]);
    expect_error(
        &["sweep", "dam-break", "--ensemble", "x"],
        &["--ensemble", "x"],
    );
}

#[test]
fn an_unknown_variant_is_bad_input_in_every_scene() {
    for name in sphpms::scenario::list_scenarios()
        .into_iter()
        .map(|(n, _, _)| n)
    {
        let f = scenario_path(&name).display().to_string();
        expect_error(
            &[
                "scenario",
                &f,
                "--quiet",
                "--variant",
                "foo",
                "--out",
                "/nonexistent/x",
            ],
            &["--variant foo", "paper", "recommended"],
        );
    }
}

#[test]
fn help_names_every_variant_and_list_reads_as_a_table() {
    let out = Command::new(binary())
        .args(["scenario", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&out.stdout);
    for v in sphpms::rigid::Variant::names() {
        assert!(help.contains(v), "`scenario --help` does not name `{v}`");
    }
    let out = Command::new(binary()).arg("list").output().unwrap();
    let list = String::from_utf8_lossy(&out.stdout);
    let rows: Vec<&str> = list.lines().collect();
    assert!(rows.len() >= 10, "{list}");
    // Every description starts in the same column, and no two scenarios share one.
    let start = rows.iter().map(|r| r.find(' ').unwrap()).max().unwrap() + 2;
    let mut seen = std::collections::BTreeSet::new();
    for r in &rows {
        assert!(
            r[..start].ends_with("  ") && !r[start..].starts_with(' '),
            "out of line: {r}"
        );
        assert!(
            seen.insert(&r[start..]),
            "two scenarios share: {}",
            &r[start..]
        );
    }
}
