//! The seed study's figures, regenerated: Fig. 2 (the impacts' particles from the side and
//! from above), Fig. 3 (the body's displacement and tilt), Fig. 4 (the resting body's sinking
//! under every PMS variant).

use super::page::Item;
use super::render::{caption, find, what};
use super::runs::SavedRun;
use super::snapshots;
use crate::io::plot::{write_layout, Axes, Cell, LegendAt, Options, Panel, Row, Series};
use std::fmt::Write as _;
use std::path::Path;

/// Fig. 2: particles of each impact at four times, from the side (x-y) and from above (x-z).
pub fn fig2(out: &Path, runs: &[SavedRun]) -> Result<Vec<Item>, String> {
    let mut items = Vec::new();
    for name in ["impact-x0", "impact-x1.2"] {
        let Some(r) = find(runs, name, "recommended") else {
            continue;
        };
        let snaps = snapshots::index(&r.dir);
        if snaps.is_empty() {
            continue;
        }
        let t_end = snaps.last().map(|s| s.0).unwrap_or(0.0);
        let mut picks: Vec<(f64, String)> = Vec::new();
        for target in [0.0, 0.25 * t_end, 0.5 * t_end, t_end] {
            if let Some(s) = snaps
                .iter()
                .min_by(|a, b| (a.0 - target).abs().total_cmp(&(b.0 - target).abs()))
            {
                if !picks.iter().any(|p| p.1 == s.1) {
                    picks.push(s.clone());
                }
            }
        }
        // The tray's inner box: the side view leaves out the side walls (they would project
        // onto the floor and thicken it), the top view the floor.
        let wall = &r.summary.parameters["walls"][0];
        let inner = |k: &str, i: usize| wall[k][i].as_f64().unwrap_or(f64::NAN);
        let (z0, z1) = (inner("min", 2), inner("max", 2));
        let (x0, x1) = (inner("min", 0) - 0.4, inner("max", 0) + 0.4);
        let mut side = Vec::new();
        let mut top = Vec::new();
        for (k, (t, file)) in picks.iter().enumerate() {
            let (pos, kind) = snapshots::read(&r.dir.join(file))?;
            let view = |a: usize, b: usize, top_view: bool| {
                let keep = |x: &[f64; 3], k: u8| {
                    k != 1
                        || if top_view {
                            x[1] >= 0.0
                        } else {
                            x[2] > z0 && x[2] < z1
                        }
                };
                let pick = |k: u8| {
                    pos.iter()
                        .zip(&kind)
                        .filter(|(x, &kk)| kk == k && keep(x, k))
                        .map(|(x, _)| (x[a], x[b]))
                        .collect::<Vec<_>>()
                };
                vec![
                    Series::dots("wall", pick(1)).colored((150, 150, 150)),
                    Series::dots("soil", pick(0)).colored((196, 150, 90)),
                    Series::dots("body", pick(2)).colored((200, 30, 30)),
                ]
            };
            let legend = if k == 0 {
                LegendAt::Inside
            } else {
                LegendAt::Hidden
            };
            side.push(
                Cell::new(
                    Panel::new(
                        &format!("side, t = {t:.2} s"),
                        "x (m)",
                        "y (m)",
                        view(0, 1, false),
                    ),
                    Axes::Equal,
                )
                .with(Options {
                    legend,
                    x_range: Some((x0, x1)),
                    y_range: Some((-0.4, 3.2)),
                    ..Options::default()
                }),
            );
            top.push(
                Cell::new(
                    Panel::new(
                        &format!("from above, t = {t:.2} s"),
                        "x (m)",
                        "z (m)",
                        view(0, 2, true),
                    ),
                    Axes::Equal,
                )
                .with(Options {
                    legend: LegendAt::Hidden,
                    flip_y: true,
                    ..Options::default()
                }),
            );
        }
        let mut rows = Vec::new();
        for pair in side.chunks(2) {
            rows.push(Row {
                height: 330,
                cells: pair.to_vec(),
            });
        }
        for pair in top.chunks(2) {
            rows.push(Row {
                height: 560,
                cells: pair.to_vec(),
            });
        }
        let stem = out.join(format!("fig2_{}", name.replace('.', "_")));
        write_layout(&stem, &rows, 1280)?;
        items.push(Item::figure(
            &format!("Fig. 2 — {name}: deformation"),
            &stem,
            &caption(&[r], &format!("Particles of {} coloured by material (soil, body, wall) at {} times: from the side (the first rows; the tray's side walls left out) and from above (the last rows, +z down the page as seen from above; the floor left out); each picture thinned to one particle per 2 × 2 pixels.", what(r), picks.len())),
        ));
    }
    Ok(items)
}

/// The body's tilt with the sign of its toppling: + when its long axis leans towards +x.
fn signed_tilt(r: &SavedRun) -> Vec<f64> {
    let tilt = r.column("body_tilt_deg").unwrap_or_default();
    let ax = r.column("body_axis_x").unwrap_or_default();
    tilt.iter()
        .zip(ax.iter().chain(std::iter::repeat(&0.0)))
        .map(|(&t, &a)| if a < 0.0 { -t } else { t })
        .collect()
}

/// Fig. 3: the body's centre displacement and signed tilt against time, contact marked.
pub fn fig3(out: &Path, runs: &[SavedRun]) -> Result<Vec<Item>, String> {
    let mut items = Vec::new();
    for name in ["impact-x1.2", "impact-x0"] {
        let chosen: Vec<&SavedRun> = runs.iter().filter(|r| r.spec.scenario == name).collect();
        if chosen.is_empty() {
            continue;
        }
        // One time axis and one displacement axis for every run of the impact.
        let t_max = chosen
            .iter()
            .filter_map(|r| r.column("time_s").and_then(|t| t.last().copied()))
            .fold(0.0f64, f64::max);
        let (mut lo, mut hi) = (0.0f64, 0.0f64);
        let (mut tilt_lo, mut tilt_hi) = (-10.0f64, 10.0f64);
        for r in &chosen {
            for c in ["dx", "dy", "dz"] {
                for v in r.column(&format!("body_{c}_m")).unwrap_or_default() {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
            for v in signed_tilt(r) {
                tilt_lo = tilt_lo.min(v);
                tilt_hi = tilt_hi.max(v);
            }
        }
        let pad = 0.05 * (hi - lo).max(1e-3);
        let (lo, hi) = (lo - pad, hi + pad);
        let (tilt_lo, tilt_hi) = (tilt_lo - 5.0, tilt_hi + 5.0);
        let mut rows = Vec::new();
        for r in &chosen {
            let t = r.column("time_s").unwrap_or_default();
            let mut series = Vec::new();
            for c in ["dx", "dy", "dz"] {
                let v = r.column(&format!("body_{c}_m")).unwrap_or_default();
                series.push(Series::line(
                    &format!("{c} (m)"),
                    t.iter().copied().zip(v).collect(),
                ));
            }
            // From the summary, or (a run stopped early has no observer metrics) from the series.
            let mut tc = r.metric("body_contact_time");
            if !tc.is_finite() {
                let contact = r.column("body_medium_contact").unwrap_or_default();
                tc = t
                    .iter()
                    .zip(&contact)
                    .find(|(_, &c)| c > 0.5)
                    .map(|(&time, _)| time)
                    .unwrap_or(f64::NAN);
            }
            let variant = r.summary.parameters["bodies"][0]["variant"]
                .as_str()
                .unwrap_or("");
            let status = if r.completed() {
                String::new()
            } else {
                ", stopped early".into()
            };
            let contact_line =
                |a: f64, b: f64| Series::line("", vec![(tc, a), (tc, b)]).colored((170, 170, 170));
            let when = if tc > 0.0 {
                format!("; contact at {tc:.2} s (grey)")
            } else {
                "; in contact from the start".into()
            };
            if tc > 0.0 {
                series.insert(0, contact_line(lo, hi));
            }
            let options = |y: (f64, f64)| Options {
                x_range: Some((0.0, t_max)),
                y_range: Some(y),
                ..Options::default()
            };
            let mut tilt = vec![Series::line(
                "tilt (deg, + forwards)",
                t.iter().copied().zip(signed_tilt(r)).collect(),
            )
            .colored((148, 103, 189))];
            if tc > 0.0 {
                tilt.insert(0, contact_line(tilt_lo, tilt_hi));
            }
            rows.push(Row {
                height: 420,
                cells: vec![
                    Cell::new(
                        Panel::new(
                            &format!("{name}, {variant}{status}{when}"),
                            "time (s)",
                            "centre displacement (m)",
                            series,
                        ),
                        Axes::Linear,
                    )
                    .with(options((lo, hi))),
                    Cell::new(
                        Panel::new(
                            &format!("{name}, {variant}: tilt"),
                            "time (s)",
                            "tilt of the long axis (deg)",
                            tilt,
                        ),
                        Axes::Linear,
                    )
                    .with(options((tilt_lo, tilt_hi))),
                ],
            });
        }
        let stem = out.join(format!("fig3_{}", name.replace('.', "_")));
        write_layout(&stem, &rows, 1280)?;
        items.push(Item::figure(
            &format!("Fig. 3 — {name}: body displacement and tilt"),
            &stem,
            &caption(&chosen, "Displacement dx, dy, dz of the body's mass centre from its initial position (left) and the tilt of its long axis, + when it leans towards +x, forwards (right), against time; the grey line marks the first contact of the soil with the body. The runs of one impact share their axes. A run marked \"stopped early\" ended at a blow-up check (see its summary)."),
        ));
    }
    Ok(items)
}

/// Fig. 4: the resting body's vertical displacement under every PMS variant.
pub fn fig4(out: &Path, runs: &[SavedRun]) -> Result<Vec<Item>, String> {
    if runs.is_empty() {
        return Ok(Vec::new());
    }
    let chosen: Vec<&SavedRun> = runs.iter().collect();
    let mut lines = Vec::new();
    let mut table = String::from("| variant | drift rate (m/s) | R² | settlement (m) | status |\n| --- | --- | --- | --- | --- |\n");
    for r in &chosen {
        let variant = r.summary.parameters["bodies"][0]["variant"]
            .as_str()
            .unwrap_or("?")
            .to_string();
        let rate = r.metric("body_drift_rate");
        let t = r.column("time_s").unwrap_or_default();
        let dy = r.column("body_dy_m").unwrap_or_default();
        let _ = writeln!(
            table,
            "| {variant} | {rate:.3e} | {:.4} | {:.3e} | {} |",
            r.metric("body_drift_r2"),
            r.metric("body_settlement"),
            r.summary.status
        );
        lines.push(crate::compare::VariantLine {
            variant,
            drift_rate: rate,
            dy: t.into_iter().zip(dy).collect(),
            status: r.summary.status.clone(),
        });
    }
    let stem = out.join("fig4_resting_body_variants");
    crate::compare::variants_figure(&stem, "resting body", &lines)?;
    let window = chosen
        .first()
        .map(|r| r.summary.parameters["bodies"][0]["drift_window"].to_string())
        .unwrap_or_default();
    Ok(vec![
        Item::figure(
            "Fig. 4 — resting body under every PMS variant",
            &stem,
            &caption(&chosen, &format!("Vertical displacement dy of the body's mass centre against time, one line per PMS variant, in mm: every variant (left) and, on a scale they can be told apart on, those within three times the median largest |dy| (right); the legend gives the drift rate, the slope of a least-squares line through dy(t) over {window} s. Runs: `resting-body` at Δd = {} m, one per variant.", chosen.first().map(|r| r.summary.parameters["numerics"]["spacing"].to_string()).unwrap_or_default())),
        ),
        Item::table("Drift rate by variant", &table),
    ])
}
