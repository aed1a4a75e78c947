//! What the report runs: the seed's figures, the resolution series of the error-against-run-time
//! study and the stability matrix, each as a list of [`RunSpec`]s. `paper` adds the finer
//! resolutions (the seed's Δd = 0.05 m for the bodies).

use super::runs::RunSpec;
use crate::rigid::variants::ALL;

fn s(k: &str, v: impl std::fmt::Display) -> String {
    format!("{k}={v}")
}

/// Δd-dependent geometry of the resting body: bed surface and body centre on the lattice.
fn resting_body(variant: &str, dx: f64) -> RunSpec {
    // Rounded so that the overrides read well (0.45, not 0.44999999999999996).
    let top = ((0.5 / dx).round() * dx * 1e6).round() / 1e6;
    let centre = ((top + 0.15) * 1e6).round() / 1e6;
    RunSpec::new(
        "resting-body",
        &format!("{variant}-dd{dx}"),
        &[
            s("numerics.spacing", dx),
            s("blocks.0.max", format!("[0.6,{top},2.5]")),
            s("bodies.0.center", format!("[0.0,{centre},1.0]")),
            format!("variant={variant}"),
        ],
    )
}

/// Spacing of the bodies' scenes.
pub fn body_spacing(paper: bool) -> f64 {
    if paper {
        0.05
    } else {
        0.1
    }
}

/// Fig. 2 and 3: the impacts (recommended variant: `paper` stops before the body comes to
/// rest, see docs/validation.md; its x = 1.2 m run is drawn for comparison).
pub fn impacts(paper: bool) -> Vec<RunSpec> {
    let dx = body_spacing(paper);
    let mut v = Vec::new();
    for (name, variants) in [
        ("impact-x0", &["recommended"][..]),
        ("impact-x1.2", &["recommended", "paper"][..]),
    ] {
        for var in variants {
            v.push(RunSpec::new(
                name,
                &format!("{var}-dd{dx}"),
                &[s("numerics.spacing", dx), format!("variant={var}")],
            ));
        }
    }
    v
}

/// The resting body for the drift figures: 3 s, drift fitted over [1.5, 3] s (the bed has
/// settled under the body by 1 s; 3 s instead of the scenario's 5 s keeps the report's eight
/// variants and its resolution series within its time budget).
fn resting_body_3s(variant: &str, dx: f64) -> RunSpec {
    let mut r = resting_body(variant, dx);
    r.tag += "-3s";
    r.sets.push("numerics.end_time=3.0".into());
    r.sets.push("bodies.0.drift_window=[1.5,3.0]".into());
    r
}

/// Fig. 4: the resting body under every PMS variant.
pub fn variants(paper: bool) -> Vec<RunSpec> {
    ALL.iter()
        .map(|v| resting_body_3s(v.name, body_spacing(paper)))
        .collect()
}

/// One study of error against run time: a scenario at several resolutions, for each method.
pub struct Study {
    pub scenario: &'static str,
    /// Metric that is the error, and how to read it.
    pub error_metric: &'static str,
    pub error_label: &'static str,
    /// (method label, runs from coarse to fine with their spacing).
    pub methods: Vec<(String, Vec<(f64, RunSpec)>)>,
}

/// The spacing and `[x, y]` geometry overrides of a plane study run.
fn plane(dx: f64, boxes: &[(&str, [f64; 2])]) -> Vec<String> {
    let mut v = vec![s("numerics.spacing", dx)];
    for (key, xy) in boxes {
        v.push(s(key, format!("[{},{}]", xy[0], xy[1])));
    }
    v
}

pub fn studies(paper: bool) -> Vec<Study> {
    // Spacings that divide the 0.2 x 0.5 m column.
    let hydro: Vec<f64> = if paper {
        vec![0.02, 0.01, 0.005, 0.0025]
    } else {
        vec![0.02, 0.01, 0.005]
    };
    // a / n.
    let dam: Vec<f64> = if paper {
        vec![10.0, 20.0, 40.0, 80.0]
    } else {
        vec![10.0, 20.0, 40.0]
    };
    // Spacings that divide the 0.2 x 0.1 m column; 2 mm is the paper's, 1 mm a `--paper` point.
    let soil: Vec<f64> = if paper {
        vec![0.01, 0.005, 0.004, 0.002, 0.001]
    } else {
        vec![0.01, 0.005, 0.004]
    };
    let body: Vec<f64> = if paper {
        vec![0.15, 0.1, 0.075, 0.05]
    } else {
        vec![0.15, 0.1, 0.075]
    };
    let a = 0.05715;
    vec![
        Study {
            scenario: "hydrostatic-column",
            error_metric: "pressure_l2_error",
            error_label: "pressure L2 error (-)",
            // The file's hexagonal packing with and without the Bonet-Lok gradient correction,
            // and the square lattice.
            methods: [("fcc", "bonet-lok"), ("fcc", "none"), ("cubic", "none")]
                .iter()
                .map(|&(lattice, correction)| {
                    let runs = hydro
                        .iter()
                        .map(|&dx| {
                            let mut sets = plane(
                                dx,
                                &[("domain.min", [-0.1, -0.1]), ("domain.max", [0.3, 0.7])],
                            );
                            sets.push(format!("blocks.0.lattice={lattice}"));
                            sets.push(format!("materials.0.gradient_correction={correction}"));
                            (
                                dx,
                                RunSpec::new(
                                    "hydrostatic-column",
                                    &format!("{lattice}-{correction}-dd{dx:.5}"),
                                    &sets,
                                ),
                            )
                        })
                        .collect();
                    let packing = if lattice == "fcc" {
                        "fcc (hexagonal in a plane)"
                    } else {
                        "cubic (square in a plane)"
                    };
                    (format!("lattice {packing}, correction {correction}"), runs)
                })
                .collect(),
        },
        Study {
            scenario: "dam-break",
            error_metric: "front_rms_rel_error_offset",
            error_label: "front RMS relative error after a fitted clock offset (-)",
            methods: ["fourtakas", "none"]
                .iter()
                .map(|&diff| {
                    let runs = dam
                        .iter()
                        .map(|&n| {
                            let dx = a / n;
                            let mut sets = plane(dx, &[]);
                            sets.push(s("materials.0.diffusion", format!("\"{diff}\"")));
                            (
                                dx,
                                RunSpec::new("dam-break", &format!("{diff}-a{n}"), &sets),
                            )
                        })
                        .collect();
                    (format!("diffusion {diff}"), runs)
                })
                .collect(),
        },
        Study {
            scenario: "soil-collapse",
            error_metric: "surface_rms_distance",
            error_label: "final surface RMS distance (m)",
            methods: ["plane-strain", "compression-cone"]
                .iter()
                .map(|&fit| {
                    let runs = soil
                        .iter()
                        .map(|&dx| {
                            let mut sets = plane(
                                dx,
                                &[("domain.min", [-0.04, -0.04]), ("domain.max", [0.65, 0.2])],
                            );
                            sets.push(s("materials.0.dp_fit", format!("\"{fit}\"")));
                            (
                                dx,
                                RunSpec::new("soil-collapse", &format!("{fit}-dd{dx:.5}"), &sets),
                            )
                        })
                        .collect();
                    (format!("DP fit {fit}"), runs)
                })
                .collect(),
        },
        Study {
            scenario: "resting-body",
            error_metric: "body_drift_rate_abs",
            error_label: "|sinking drift rate| (m/s)",
            methods: ["paper", "recommended"]
                .iter()
                .map(|&var| {
                    let runs = body
                        .iter()
                        .map(|&dx| (dx, resting_body_3s(var, dx)))
                        .collect();
                    (format!("PMS {var}"), runs)
                })
                .collect(),
        },
    ]
}

/// One cell of the stability matrix.
pub struct Case {
    pub group: String,
    pub label: String,
    pub spec: RunSpec,
}

/// The stability matrix: stiff and extreme cases, each for a short simulated time.
pub fn stability() -> Vec<Case> {
    // The plane collapse at Δd 1 cm, run to rest (the bars stop by about 0.7 s).
    let collapse = |tag: String, extra: Vec<String>| {
        let mut sets = plane(
            0.01,
            &[("domain.min", [-0.04, -0.04]), ("domain.max", [0.65, 0.2])],
        );
        sets.push("numerics.end_time=1.0".into());
        sets.push("numerics.output_interval=0.01".into());
        sets.push("numerics.snapshot_interval=0".into());
        sets.extend(extra);
        RunSpec::new("soil-collapse", &format!("stability-{tag}"), &sets)
    };
    const COLLAPSE: &str = "(plane soil-collapse, dd 1 cm, 1 s: to rest)";
    let mut v = Vec::new();
    for e in [1e5, 1e6, 1e7, 1e8, 1e9, 1e10] {
        v.push(Case {
            group: format!("soil Young's modulus {COLLAPSE}"),
            label: format!("E = {e:.0e} Pa"),
            spec: collapse(format!("E{e:.0e}"), vec![s("materials.0.young_modulus", e)]),
        });
    }
    for cfl in [0.05, 0.1, 0.2, 0.5, 1.0] {
        v.push(Case {
            group: format!("CFL number {COLLAPSE}"),
            label: format!("CFL = {cfl}"),
            spec: collapse(format!("cfl{cfl}"), vec![s("numerics.cfl", cfl)]),
        });
    }
    for phi in [0.0, 15.0, 30.0, 45.0, 50.0] {
        v.push(Case {
            group: format!("friction angle {COLLAPSE}; cohesion 0, but 1 kPa at 0 deg"),
            label: format!("phi = {phi} deg"),
            spec: collapse(
                format!("phi{phi}"),
                // A soil with neither friction nor cohesion has no strength (refused as input).
                vec![
                    s("materials.0.friction_angle", phi),
                    s("materials.0.cohesion", if phi == 0.0 { 1e3 } else { 0.0 }),
                ],
            ),
        });
    }
    for c in [0.0, 1e3, 1e4, 1e5] {
        v.push(Case {
            group: format!("cohesion {COLLAPSE}; artificial stress on if cohesive"),
            label: format!("C = {c:.0e} Pa"),
            spec: collapse(format!("C{c:.0e}"), vec![s("materials.0.cohesion", c)]),
        });
    }
    v.push(Case {
        group: "a column ten times taller (plane soil-collapse, 0.2 x 1 m, dd 1 cm, 2 s)".into(),
        label: "H = 1 m".into(),
        spec: {
            let mut spec = collapse(
                "tall".into(),
                plane(
                    0.01,
                    &[
                        ("domain.max", [2.6, 1.1]),
                        ("blocks.0.max", [0.2, 1.0]),
                        ("walls.0.max", [2.5, 1.05]),
                    ],
                ),
            );
            spec.sets.push("numerics.end_time=2.0".into());
            spec
        },
    });
    let body = |tag: String, variant: &str, extra: Vec<String>| {
        let mut spec = resting_body(variant, 0.15);
        spec.tag = format!("stability-{tag}-{variant}");
        spec.sets.push("numerics.end_time=0.5".into());
        spec.sets.push("numerics.snapshot_interval=0".into());
        spec.sets.push("bodies.0.drift_window=[0.0,0.5]".into());
        spec.sets.extend(extra);
        spec
    };
    for ratio in [0.1, 0.5, 1.0, 2.0, 10.0] {
        for variant in ["paper", "recommended"] {
            v.push(Case {
                group: "body-to-soil density ratio (resting-body, dd 0.15 m, 0.5 s)".into(),
                label: format!("{ratio} ({variant})"),
                spec: body(
                    format!("rho{ratio}"),
                    variant,
                    vec![s("bodies.0.density", 1800.0 * ratio)],
                ),
            });
        }
    }
    for speed in [10.0, 30.0] {
        for variant in ["paper", "recommended"] {
            v.push(Case {
                group: "high-speed impact (body dropped into the bed, dd 0.15 m, 0.5 s, domain 16 m tall)".into(),
                label: format!("{speed} m/s ({variant})"),
                spec: body(
                    format!("v{speed}"),
                    variant,
                    // A domain 16 m tall: sand splashed up at the impact's speed stays in it for
                    // the 0.5 s (v t - g t²/2 = 13.8 m at 30 m/s), so the case measures the
                    // impact, not the domain's top.
                    vec![
                        s("bodies.0.velocity", format!("[0.0,-{speed},0.0]")),
                        "domain.max=[0.6,16.0,2.5]".into(),
                    ],
                ),
            });
        }
    }
    v
}

/// One run of the impact study: the impact case, the soil's friction angle (deg) and Young's
/// modulus (Pa).
pub struct ImpactCase {
    pub scenario: &'static str,
    pub phi: f64,
    pub young: f64,
    pub spec: RunSpec,
}

/// The impact study (`report --studies`): both impacts over the soil's friction angle and
/// Young's modulus, `recommended` variant, at Δd 0.15 m (`--paper`: 0.1 m).
pub fn impact_study(paper: bool) -> Vec<ImpactCase> {
    let dx = if paper { 0.1 } else { 0.15 };
    let mut v = Vec::new();
    for scenario in ["impact-x0", "impact-x1.2"] {
        for phi in [20.0, 30.0, 40.0] {
            for young in [1e6, 1e7, 5e7] {
                v.push(ImpactCase {
                    scenario,
                    phi,
                    young,
                    spec: RunSpec::new(
                        scenario,
                        &format!("study-phi{phi}-E{young:.0e}-dd{dx}"),
                        &[
                            s("numerics.spacing", dx),
                            // Room for three wall layers of 0.15 m beside the tray.
                            "domain.min=[-0.5,-0.5,-4.0]".into(),
                            "domain.max=[8.9,4.0,6.4]".into(),
                            s("materials.0.friction_angle", phi),
                            s("materials.0.young_modulus", young),
                            "variant=recommended".into(),
                        ],
                    ),
                });
            }
        }
    }
    v
}
