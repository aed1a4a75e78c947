//! The structure the docs describe: modules import only the layers below them
//! (`docs/architecture.md`), and the method page's stage table lists the stages of the code in
//! the code's order (`docs/method.md`, "The step"), and a scene's solver runs only the stages
//! its scene needs.
use crate::common::scenario_path;
use sphpms::scenario;
use sphpms::solver::pipeline::Stage;
use sphpms::solver::Solver;
use std::path::{Path, PathBuf};

/// The layers of `docs/architecture.md`, lowest first.
const LAYERS: [&[&str]; 13] = [
    &["math", "version"],
    &["parallel"],
    &["kernels", "particles"],
    &["neighbors"],
    &["physics"],
    &["rigid"],
    &["scenario"],
    &["solver"],
    &["io"],
    &["observe"],
    &["runner"],
    &["compare", "report", "sweep", "bench"],
    &["cli", "commands"],
];

fn layer(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn modules_import_only_the_layers_below_them() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let mut checked = 0;
    let mut up = Vec::new();
    for f in &files {
        let rel = f.strip_prefix(&src).unwrap();
        let first = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let module = first.trim_end_matches(".rs").to_string();
        let Some(own) = layer(&module) else {
            assert!(
                ["lib", "main"].contains(&module.as_str()),
                "{}: module `{module}` is in no layer of docs/architecture.md",
                rel.display()
            );
            continue;
        };
        let text = std::fs::read_to_string(f).unwrap();
        for (at, _) in text.match_indices("crate::") {
            let name: String = text[at + 7..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if let Some(l) = layer(&name) {
                checked += 1;
                if l > own {
                    up.push(format!("{} imports crate::{name}", rel.display()));
                }
            }
        }
    }
    assert!(checked > 100, "only {checked} crate paths found");
    assert!(
        up.is_empty(),
        "imports that run up the layers:\n{}",
        up.join("\n")
    );
}

/// The stage names of the method page's table, in its order.
fn documented_stages() -> Vec<String> {
    let page =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/method.md")).unwrap();
    let section = page
        .split("## The step")
        .nth(1)
        .expect("a section `The step`");
    let section = section.split("\n## ").next().unwrap();
    section
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| #") && !l.starts_with("| ---"))
        .map(|l| {
            l.split('|')
                .nth(2)
                .unwrap()
                .trim()
                .trim_matches('`')
                .to_string()
        })
        .collect()
}

#[test]
fn the_method_page_lists_the_stages_of_the_code() {
    let code: Vec<String> = Stage::ALL.iter().map(|s| s.name().to_string()).collect();
    assert_eq!(documented_stages(), code);
}

fn stages_of(name: &str, sets: &[&str]) -> Vec<Stage> {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let loaded = scenario::load(&scenario_path(name), &sets).unwrap();
    Solver::from_scenario(&loaded.scenario)
        .unwrap()
        .stages()
        .to_vec()
}

#[test]
fn a_solver_runs_the_stages_its_scene_needs() {
    use Stage::*;
    // Every scene: the stages of every step, in the order of `Stage::ALL`.
    let always = [
        TimeStep,
        ViscosityVelocity,
        Force,
        KickDrift,
        SortIfStaleForContinuity,
        Continuity,
        DensityUpdate,
        AdvanceClock,
        Checks,
    ];
    let cases: [(&str, &[&str], &[Stage]); 5] = [
        ("dam-break", &[], &[Walls]),
        ("soil-column", &[], &[Walls]),
        (
            "resting-body",
            &[],
            &[BodiesBeginStep, SortIfStale, Walls, BodiesAfterContinuity],
        ),
        (
            "resting-body",
            &["variant=recommended"],
            &[
                BodiesBeginStep,
                SortIfStale,
                Walls,
                InterfaceState,
                BodiesBeforeContinuity,
            ],
        ),
        (
            "impact-x0",
            &[],
            &[
                BodiesBeginStep,
                SortIfStale,
                Walls,
                InterfaceState,
                BodiesBeforeContinuity,
                ExcludeLeaving,
            ],
        ),
    ];
    for (name, sets, extra) in cases {
        let got = stages_of(name, sets);
        let want: Vec<Stage> = Stage::ALL
            .into_iter()
            .filter(|s| always.contains(s) || extra.contains(s))
            .collect();
        assert_eq!(got, want, "{name} {sets:?}");
    }
}
