//! The gathered sweep: `sweep.csv` (one row per run) and figures, each metric against each
//! swept key and, for two keys, a heat map with the values written in its cells.

use super::Sweep;
use crate::io::plot::{
    write_grid, write_heat_map, write_layout, Axes, Cell, HeatMap, LegendAt, Options, Panel, Row,
    Series,
};
use crate::report::runs::SavedRun;
use crate::report::snapshots;
use std::collections::BTreeSet;
use std::path::Path;

/// A CSV field, quoted when it holds a comma or a quote.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\"").replace('\n', " "))
    } else {
        s.to_string()
    }
}

/// The metrics to show: those asked for, else every metric of the first finished run.
fn metrics(sweep: &Sweep, runs: &[Option<SavedRun>]) -> Vec<String> {
    if !sweep.metrics.is_empty() {
        return sweep.metrics.clone();
    }
    runs.iter()
        .flatten()
        .next()
        .map(|r| r.summary.metrics.keys().cloned().collect())
        .unwrap_or_default()
}

/// A swept value as a number for the axes, if it is one.
fn number(v: &str) -> Option<f64> {
    v.trim().parse::<f64>().ok().filter(|x| x.is_finite())
}

/// Writes `sweep.csv` (a function of the runs' results alone), `sweep-timing.csv` (their wall
/// times), for an ensemble `ensemble.csv`, and the figures into `dir`; run folders are given
/// relative to `out`.
pub fn write(
    sweep: &Sweep,
    runs: &[Option<SavedRun>],
    out: &Path,
    dir: &Path,
) -> Result<(), String> {
    crate::io::ensure_writable(dir, 0)?;
    let metrics = metrics(sweep, runs);
    let keys: Vec<String> = sweep.keys.iter().map(|k| field(k)).collect();
    let mut header = keys.clone();
    header.extend(metrics.iter().map(|m| field(m)));
    header.extend(["status".into(), "run".into()]);
    let mut text = header.join(",") + "\n";
    let mut timing = keys.join(",") + ",status,wall_s,run\n";
    for (values, run) in sweep.cases.iter().zip(runs) {
        let case: Vec<String> = values.iter().map(|v| field(v)).collect();
        let mut row = case.clone();
        let (status, wall, folder) = match run {
            Some(r) => {
                row.extend(metrics.iter().map(|m| format!("{:e}", r.metric(m))));
                let rel = r.dir.strip_prefix(out).unwrap_or(&r.dir);
                (
                    field(&r.summary.status),
                    format!("{:.3}", r.summary.timing.wall_s),
                    field(&rel.display().to_string()),
                )
            }
            None => {
                row.extend(metrics.iter().map(|_| "NaN".to_string()));
                ("missing".into(), "NaN".into(), String::new())
            }
        };
        row.extend([status.clone(), folder.clone()]);
        text += &(row.join(",") + "\n");
        timing += &([case.join(","), status, wall, folder].join(",") + "\n");
    }
    let save = |name: &str, text: &str| {
        crate::io::atomic_write(&dir.join(name), text.as_bytes())
            .map_err(|e| format!("{}: {e}", dir.join(name).display()))
    };
    save("sweep.csv", &text)?;
    save("sweep-timing.csv", &timing)?;
    if sweep.keys == [super::ENSEMBLE_KEY] {
        save("ensemble.csv", &ensemble_table(&metrics, runs))?;
        footprints(sweep, runs, dir)?;
    }
    body_force(sweep, runs, dir)?;
    if sweep.keys == ["numerics.spacing"] {
        save("convergence.csv", &convergence_table(sweep, &metrics, runs))?;
    }
    for m in &metrics {
        figures(sweep, runs, m, dir)?;
    }
    Ok(())
}

/// For a sweep of a scene with a body: `body_force.png`, the medium's force on the first body
/// along x and along y against time, one line per run (an ensemble's members, a resolution
/// series' spacings).
fn body_force(sweep: &Sweep, runs: &[Option<SavedRun>], dir: &Path) -> Result<(), String> {
    let (mut fx, mut fy) = (Vec::new(), Vec::new());
    for (values, run) in sweep.cases.iter().zip(runs) {
        let Some(r) = run else { continue };
        let Some(x_col) = r
            .columns
            .iter()
            .find(|c| c.ends_with("_force_x_N") || c.ends_with("_force_x_N_per_m"))
        else {
            continue;
        };
        let t = r.column("time_s").unwrap_or_default();
        let label = sweep
            .keys
            .iter()
            .zip(values)
            .map(|(k, v)| format!("{} = {v}", k.rsplit('.').next().unwrap_or(k)))
            .collect::<Vec<_>>()
            .join(", ");
        let unit = if x_col.ends_with("_per_m") {
            "kN/m"
        } else {
            "kN"
        };
        for (col, out) in [
            (x_col.clone(), &mut fx),
            (x_col.replace("_x_", "_y_"), &mut fy),
        ] {
            let v = r.column(&col).unwrap_or_default();
            out.push((
                Series::line(
                    &label,
                    t.iter().zip(&v).map(|(&t, &f)| (t, f / 1e3)).collect(),
                ),
                unit,
            ));
        }
    }
    if fx.is_empty() {
        return Ok(());
    }
    let unit = fx[0].1;
    let cell = |title: &str, axis: &str, lines: Vec<(Series, &str)>, legend| {
        Cell::new(
            Panel::new(
                &format!("{}: {title}", sweep.scenario),
                "time (s)",
                &format!("{axis} ({unit})"),
                lines.into_iter().map(|l| l.0).collect(),
            ),
            Axes::Linear,
        )
        .with(Options {
            legend,
            ..Options::default()
        })
    };
    write_layout(
        &dir.join("body_force"),
        &[Row {
            height: 480,
            cells: vec![
                cell(
                    "the medium's force on the body along x",
                    "force along x",
                    fx,
                    LegendAt::Hidden,
                ),
                cell("and along y", "force along y", fy, LegendAt::Outside),
            ],
        }],
        1500,
    )
}

/// For an ensemble of a scene with a body: `footprints.png`, the plan view at the end of every
/// member, the first member's deposit (dots) and each member's body as it lies (the outline of
/// its particles seen from above), labelled with its seed, toppling direction and signed tilt.
fn footprints(sweep: &Sweep, runs: &[Option<SavedRun>], dir: &Path) -> Result<(), String> {
    let mut series = Vec::new();
    let mut tray = None;
    for (values, run) in sweep.cases.iter().zip(runs) {
        let Some(r) = run else { continue };
        if tray.is_none() {
            tray = crate::report::impact::tray_outline(&r.summary.parameters);
        }
        let Some((_, file)) = snapshots::index(&r.dir).last().cloned() else {
            continue;
        };
        let (pos, kind) = snapshots::read(&r.dir.join(file))?;
        let plan = |want: u8| -> Vec<(f64, f64)> {
            pos.iter()
                .zip(&kind)
                .filter(|(_, &k)| k == want)
                .map(|(p, _)| (p[0], p[2]))
                .collect()
        };
        let body = plan(2);
        // Seen from above only in 3D: a plane scene's bodies all lie at z = 0.
        if body.is_empty() || body.iter().all(|p| p.1 == body[0].1) {
            return Ok(());
        }
        if series.is_empty() {
            series.push(
                Series::dots(&format!("deposit (seed {})", values[0]), plan(0))
                    .colored((190, 170, 120)),
            );
        }
        // The first body's (its name is the metrics' prefix).
        let topple_key = r.summary.metrics.keys().find(|k| k.ends_with("_topple"));
        let (topple, tilt) = topple_key.map_or((f64::NAN, f64::NAN), |k| {
            (
                r.metric(k),
                r.metric(&k.replace("_topple", "_final_tilt_signed")),
            )
        });
        let how = match crate::report::impact::direction(topple) {
            "upright" => format!("upright (tilt {:.1}°)", tilt.abs()),
            way => format!("{way}, {tilt:+.0}°"),
        };
        series.push(Series::line(
            &format!("seed {}: {how}", values[0]),
            crate::report::impact::footprint(&body),
        ));
    }
    if series.is_empty() {
        return Ok(());
    }
    let members = series.len() - 1;
    series.extend(tray);
    let panel = Panel::new(
        &format!(
            "{}: where the body ends up, {members} members, seen from above",
            sweep.scenario
        ),
        "x (m)",
        "z (m)",
        series,
    );
    let cell = Cell::new(panel, Axes::Equal).with(Options {
        legend: LegendAt::Outside,
        flip_y: true,
        ..Options::default()
    });
    write_layout(
        &dir.join("footprints"),
        &[Row {
            height: 560,
            cells: vec![cell],
        }],
        1000,
    )
}

/// The spread of each metric over an ensemble's finished members: their count, mean, sample
/// standard deviation, smallest and largest (NaN members left out), and for a toppling
/// direction (`*_topple`) how many toppled each way.
/// For a sweep over `numerics.spacing` alone: per metric, its value at each spacing (coarse to
/// fine) and Roache's GCI of the finest from the three finest (`report::gci`), or why there is
/// none (fewer than three, not monotone, an order outside the asymptotic range).
fn convergence_table(sweep: &Sweep, metrics: &[String], runs: &[Option<SavedRun>]) -> String {
    let mut text =
        String::from("metric,values_coarse_to_fine,observed_order,extrapolated,gci_fine,note\n");
    for m in metrics {
        let mut pts: Vec<(f64, f64)> = sweep
            .cases
            .iter()
            .zip(runs)
            .filter_map(|(case, r)| Some((case[0].parse::<f64>().ok()?, r.as_ref()?.metric(m))))
            .collect();
        pts.sort_by(|a, b| b.0.total_cmp(&a.0));
        let values: Vec<String> = pts.iter().map(|(h, v)| format!("{h}:{v:e}")).collect();
        let row = match crate::report::gci::estimate(&pts) {
            Ok(g) => format!("{:.3},{:e},{:e},", g.order, g.extrapolated, g.gci_fine),
            Err(why) => format!(",,,{}", why.replace(',', ";")),
        };
        text += &format!("{},{},{row}\n", field(m), values.join(" "));
    }
    text
}

fn ensemble_table(metrics: &[String], runs: &[Option<SavedRun>]) -> String {
    let mut text = String::from("metric,members,mean,std,min,max,forwards,backwards,upright\n");
    for m in metrics {
        let v: Vec<f64> = runs
            .iter()
            .flatten()
            .map(|r| r.metric(m))
            .filter(|x| x.is_finite())
            .collect();
        let s = spread(&v);
        let count = |want: f64| v.iter().filter(|&&x| x == want).count().to_string();
        let ways = if m.ends_with("_topple") {
            [count(1.0), count(-1.0), count(0.0)]
        } else {
            [String::new(), String::new(), String::new()]
        };
        text += &format!(
            "{},{},{:e},{:e},{:e},{:e},{}\n",
            field(m),
            v.len(),
            s.mean,
            s.std,
            s.min,
            s.max,
            ways.join(",")
        );
    }
    text
}

/// Mean, sample standard deviation (0 for one value), smallest and largest of `v` (NaN if empty).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread {
    pub mean: f64,
    pub std: f64,
    pub min: f64,
    pub max: f64,
}

pub fn spread(v: &[f64]) -> Spread {
    if v.is_empty() {
        return Spread {
            mean: f64::NAN,
            std: f64::NAN,
            min: f64::NAN,
            max: f64::NAN,
        };
    }
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = if v.len() > 1 {
        v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    Spread {
        mean,
        std: var.sqrt(),
        min: v.iter().copied().fold(f64::INFINITY, f64::min),
        max: v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    }
}

/// The values of key `k` over the cases, in first-seen order.
fn levels(sweep: &Sweep, k: usize) -> Vec<String> {
    let mut seen = BTreeSet::new();
    sweep
        .cases
        .iter()
        .map(|c| c[k].clone())
        .filter(|v| seen.insert(v.clone()))
        .collect()
}

fn figures(
    sweep: &Sweep,
    runs: &[Option<SavedRun>],
    metric: &str,
    dir: &Path,
) -> Result<(), String> {
    let value = |i: usize| {
        runs[i]
            .as_ref()
            .map(|r| r.metric(metric))
            .unwrap_or(f64::NAN)
    };
    let stem = dir.join(metric.replace(['/', ' '], "_"));
    let mut panels = Vec::new();
    for (k, key) in sweep.keys.iter().enumerate() {
        let lv = levels(sweep, k);
        let x_of = |v: &str| {
            if lv.iter().all(|l| number(l).is_some()) {
                number(v).unwrap_or(f64::NAN)
            } else {
                lv.iter().position(|l| l == v).unwrap_or(0) as f64
            }
        };
        // One line per combination of the other keys' values.
        let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
        for (i, case) in sweep.cases.iter().enumerate() {
            let others: Vec<String> = sweep
                .keys
                .iter()
                .zip(case)
                .enumerate()
                .filter(|(j, _)| *j != k)
                .map(|(_, (kk, v))| format!("{kk} = {v}"))
                .collect();
            let label = if others.is_empty() {
                metric.to_string()
            } else {
                others.join(", ")
            };
            let p = (x_of(&case[k]), value(i));
            match lines.iter_mut().find(|l| l.0 == label) {
                Some(l) => l.1.push(p),
                None => lines.push((label, vec![p])),
            }
        }
        let series = lines
            .into_iter()
            .map(|(label, mut pts)| {
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                Series::line(&label, pts)
            })
            .collect();
        panels.push((
            Panel::new(&format!("{metric} against {key}"), key, metric, series),
            Axes::Linear,
        ));
    }
    write_grid(&stem, &panels, panels.len().min(2))?;
    if sweep.keys.len() == 2 {
        let (xs, ys) = (levels(sweep, 0), levels(sweep, 1));
        let mut cells = vec![vec![f64::NAN; xs.len()]; ys.len()];
        for (i, case) in sweep.cases.iter().enumerate() {
            let (cx, cy) = (
                xs.iter().position(|v| *v == case[0]).unwrap_or(0),
                ys.iter().position(|v| *v == case[1]).unwrap_or(0),
            );
            cells[cy][cx] = value(i);
        }
        write_heat_map(
            &dir.join(format!("{}_map", metric.replace(['/', ' '], "_"))),
            &HeatMap {
                title: format!("{metric} ({})", sweep.scenario),
                x_label: sweep.keys[0].clone(),
                y_label: sweep.keys[1].clone(),
                x_levels: xs,
                y_levels: ys,
                cells,
                colour_label: metric.to_string(),
                ..HeatMap::default()
            },
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::spread;

    #[test]
    fn the_spread_of_a_sample() {
        let s = spread(&[1.0, 2.0, 3.0, 6.0]);
        assert_eq!((s.mean, s.min, s.max), (3.0, 1.0, 6.0));
        // Σ (x - 3)² = 4 + 1 + 0 + 9 = 14 over 3.
        assert!((s.std - (14.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(spread(&[2.5]).std, 0.0);
        assert!(spread(&[]).mean.is_nan());
    }
}
