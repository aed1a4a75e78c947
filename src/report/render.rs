//! The report's figures and tables, drawn from saved runs. Each returns the sections of the
//! page it fills (`page::Item`s with captions).

use super::page::Item;
use super::plan::{Case, Study};
use super::runs::SavedRun;
use crate::io::plot::{write_layout, Axes, Cell, LegendAt, Options, Panel, Row, Series};
use std::fmt::Write as _;
use std::path::Path;

pub use super::seed_figures::{fig2, fig3, fig4};

const REMAKE: &str = "cargo run --release -- report";

/// `scenario, Δd, variant` of a run, for captions.
pub(super) fn what(r: &SavedRun) -> String {
    let p = &r.summary.parameters;
    let dx = p["numerics"]["spacing"].as_f64().unwrap_or(f64::NAN);
    let variant = p["bodies"][0]["variant"].as_str().unwrap_or("");
    let mut s = format!("`{}` at Δd = {dx:.4} m", r.spec.scenario);
    if !variant.is_empty() {
        s += &format!(", PMS variant `{variant}`");
    }
    s
}

/// The threads the runs' wall times were measured on, for a caption: "1 thread" or "1-2
/// threads" (the report makes its runs side by side on one thread each, `queue`).
fn threads_used<'a>(runs: impl IntoIterator<Item = &'a SavedRun>) -> String {
    let t: Vec<usize> = runs.into_iter().map(|r| r.summary.timing.threads).collect();
    match (t.iter().min(), t.iter().max()) {
        (Some(1), Some(1)) => "1 thread".to_string(),
        (Some(a), Some(b)) if a == b => format!("{a} threads"),
        (Some(a), Some(b)) => format!("{a}-{b} threads"),
        _ => "no runs".to_string(),
    }
}

/// A caption: the text, the code version, the command that remakes the figure and (for a
/// few runs) the commands of its runs.
pub(super) fn caption(runs: &[&SavedRun], text: &str) -> String {
    let version = runs
        .first()
        .map(|r| r.summary.version.clone())
        .unwrap_or_else(crate::version::code_version);
    let mut c = format!("{text} Code version {version}. Remake: `{REMAKE}`.");
    if !runs.is_empty() && runs.len() <= 3 {
        c += " The runs by hand:";
        for r in runs {
            let _ = write!(c, " `{}`;", r.spec.command());
        }
        c.pop();
        c += ".";
    } else if !runs.is_empty() {
        c += &format!(" Its {} runs are kept under `reports/runs/` (each folder has the run's summary.json with all parameters).", runs.len());
    }
    c
}

pub(super) fn find<'a>(
    runs: &'a [SavedRun],
    scenario: &str,
    tag_start: &str,
) -> Option<&'a SavedRun> {
    runs.iter()
        .find(|r| r.spec.scenario == scenario && r.spec.tag.starts_with(tag_start))
}

fn slope(xs: &[f64], ys: &[f64]) -> f64 {
    let pts: Vec<(f64, f64)> = xs
        .iter()
        .zip(ys)
        .filter(|(x, y)| **x > 0.0 && **y > 0.0 && x.is_finite() && y.is_finite())
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if pts.len() < 2 {
        return f64::NAN;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

fn error_of(r: &SavedRun, metric: &str) -> f64 {
    match metric.strip_suffix("_abs") {
        Some(m) => r.metric(m).abs(),
        None => r.metric(metric),
    }
}

/// Error against run time (and against Δd) for one study, with the observed orders.
pub fn study(out: &Path, st: &Study, runs: &[SavedRun]) -> Result<Vec<Item>, String> {
    let get = |spec: &super::runs::RunSpec| super::runs::find(runs, spec);
    let mut csv = String::from("method,spacing_m,particles,wall_s,error,status\n");
    let mut table = String::from("| method | Δd (m) | particles | wall (s) | error | order in Δd | order in wall time |\n| --- | --- | --- | --- | --- | --- | --- |\n");
    let (mut by_wall, mut by_dx) = (Vec::new(), Vec::new());
    let mut spacings: Vec<f64> = Vec::new();
    let mut used = Vec::new();
    let mut uncertainty = String::from("| method | three finest Δd (m) | observed order | Richardson-extrapolated | GCI of the finest |\n| --- | --- | --- | --- | --- |\n");
    for (method, list) in &st.methods {
        let mut pts = Vec::new();
        for (dx, spec) in list {
            let Some(r) = get(spec) else { continue };
            used.push(r);
            let e = error_of(r, st.error_metric);
            let t = &r.summary.timing;
            let _ = writeln!(
                csv,
                "{method},{dx},{},{},{e},{}",
                t.particles,
                t.wall_s,
                r.summary.status.replace(',', ";")
            );
            pts.push((*dx, t.particles, t.wall_s, e));
        }
        let dxs: Vec<f64> = pts.iter().map(|p| p.0).collect();
        let walls: Vec<f64> = pts.iter().map(|p| p.2).collect();
        let errs: Vec<f64> = pts.iter().map(|p| p.3).collect();
        let (p_dx, p_wall) = (slope(&dxs, &errs), slope(&walls, &errs));
        let mut finest = dxs.clone();
        finest.sort_by(|a, b| a.total_cmp(b));
        let finest: Vec<String> = finest.iter().take(3).map(|d| format!("{d:.4}")).collect();
        let pairs: Vec<(f64, f64)> = dxs.iter().copied().zip(errs.iter().copied()).collect();
        let _ = match super::gci::estimate(&pairs) {
            Ok(g) => writeln!(
                uncertainty,
                "| {method} | {} | {:.2} | {:.3e} | {:.1} % |",
                finest.join(", "),
                g.order,
                g.extrapolated,
                100.0 * g.gci_fine
            ),
            Err(why) => writeln!(
                uncertainty,
                "| {method} | {} | {why} | | |",
                finest.join(", ")
            ),
        };
        for (k, p) in pts.iter().enumerate() {
            let orders = if k == 0 {
                format!("{p_dx:.2} | {p_wall:.2}")
            } else {
                " | ".into()
            };
            let _ = writeln!(
                table,
                "| {} | {:.4} | {} | {:.1} | {:.3e} | {orders} |",
                if k == 0 { method.as_str() } else { "" },
                p.0,
                p.1,
                p.2,
                p.3
            );
        }
        // A run that stopped (a blow-up check) has no error: named in the legend.
        let stopped: Vec<String> = list
            .iter()
            .filter_map(|(dx, spec)| get(spec).map(|r| (dx, r)))
            .filter(|(_, r)| !r.completed() || !error_of(r, st.error_metric).is_finite())
            .map(|(dx, _)| format!("{dx:.4}"))
            .collect();
        let label = if stopped.is_empty() {
            method.clone()
        } else {
            format!("{method} (blew up at Δd {} m)", stopped.join(", "))
        };
        let finite: Vec<_> = pts.iter().filter(|p| p.3.is_finite()).collect();
        by_wall.push(Series::line(
            &label,
            finite.iter().map(|p| (p.2, p.3)).collect(),
        ));
        by_dx.push(Series::line(
            &label,
            finite.iter().map(|p| (p.0, p.3)).collect(),
        ));
        spacings.extend(dxs.iter().copied());
    }
    // Reference slopes of order 1 and 2 over the spacings, through the middle of the errors.
    spacings.sort_by(|a, b| a.total_cmp(b));
    spacings.dedup();
    let mut errs: Vec<f64> = by_dx
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .filter(|e| *e > 0.0)
        .collect();
    errs.sort_by(|a, b| a.total_cmp(b));
    if let (Some(&lo), Some(&hi), Some(&mid)) =
        (spacings.first(), spacings.last(), errs.get(errs.len() / 2))
    {
        for (order, shade) in [(1, 150u8), (2, 200u8)] {
            by_dx.push(
                Series::line(
                    &format!("order {order} (reference)"),
                    vec![(lo, mid * (lo / hi).powi(order)), (hi, mid)],
                )
                .colored((shade, shade, shade)),
            );
        }
    }
    let stem = out.join(format!("error_vs_time_{}", st.scenario));
    crate::io::atomic_write(&stem.with_extension("csv"), csv.as_bytes())
        .map_err(|e| e.to_string())?;
    let legend = Options {
        legend: LegendAt::Outside,
        ..Options::default()
    };
    write_layout(
        &stem,
        &[Row {
            height: 500,
            cells: vec![
                Cell::new(
                    Panel::new(
                        &format!("{}: error against run time", st.scenario),
                        "wall time (s)",
                        st.error_label,
                        by_wall,
                    ),
                    Axes::LogLog,
                )
                .with(Options {
                    legend: LegendAt::Hidden,
                    ..Options::default()
                }),
                Cell::new(
                    Panel::new(
                        &format!("{}: error against resolution", st.scenario),
                        "spacing Δd (m)",
                        st.error_label,
                        by_dx,
                    ),
                    Axes::LogLog,
                )
                .with(Options {
                    x_ticks: spacings.clone(),
                    ..legend
                }),
            ],
        }],
        1600,
    )?;
    Ok(vec![
        Item::figure(
            &format!("Error against run time — {}", st.scenario),
            &stem,
            &caption(&used, &format!("{} of `{}` against the wall time of the run ({}; the report makes its runs side by side, so a run shares the machine with another and times are indicative) and against the spacing, log-log, one line per method (the legend, right, serves both panels; grey lines: orders 1 and 2 for reference; the spacings are labelled); the observed orders are least-squares slopes of log error over log Δd and over log wall time. Data: `{}`.", st.error_label, st.scenario, threads_used(used.iter().copied()), stem.with_extension("csv").file_name().map(|f| f.to_string_lossy().to_string()).unwrap_or_default())),
        ),
        Item::table(&format!("Convergence — {}", st.scenario), &table),
        Item::table(
            &format!(
                "Discretisation uncertainty — {} (Richardson and Roache's GCI, Celik et al. 2008)",
                st.scenario
            ),
            &uncertainty,
        ),
    ])
}

/// How a stability case ended.
pub fn classify(r: &SavedRun) -> (&'static str, String) {
    let rise = r.metric("energy_rise_max");
    if r.summary.status.starts_with("stopped") {
        (
            "stopped",
            r.summary.status.trim_start_matches("stopped: ").to_string(),
        )
    } else if rise.is_nan() || rise > crate::runner::ENERGY_RISE_LIMIT {
        (
            "unstable",
            format!(
                "not caught: energy rose by {:.1} % of the energy scale",
                100.0 * rise
            ),
        )
    } else {
        (
            "stable",
            format!(
                "energy rise {} %, change {} %",
                percent(rise, 2),
                percent(r.metric("energy_change"), 1)
            ),
        )
    }
}

/// `100 x` with `decimals` decimals, a zero without its sign.
fn percent(x: f64, decimals: usize) -> String {
    crate::io::plot::without_negative_zero(format!("{:.decimals$}", 100.0 * x))
}

/// The stability matrix as a coloured table.
pub fn stability(out: &Path, cases: &[Case], runs: &[SavedRun]) -> Result<Vec<Item>, String> {
    let mut csv = String::from("group,case,class,diagnostic\n");
    let mut md =
        String::from("| group | case | result | diagnostic |\n| --- | --- | --- | --- |\n");
    let mut html = String::from("<table class=\"stability\"><tr><th>group</th><th>case</th><th>result</th><th>diagnostic</th></tr>\n");
    let mut used = Vec::new();
    for c in cases {
        let Some(r) = runs
            .iter()
            .find(|r| r.spec.scenario == c.spec.scenario && r.spec.sets == c.spec.sets)
        else {
            continue;
        };
        used.push(r);
        let (class, diag) = classify(r);
        let _ = writeln!(
            csv,
            "{},{},{class},{}",
            c.group.replace(',', ";"),
            c.label,
            diag.replace(',', ";")
        );
        let _ = writeln!(
            md,
            "| {} | {} | **{class}** | {} |",
            c.group,
            c.label,
            diag.replace('|', "/")
        );
        let colour = match class {
            "stable" => "#c8e6c9",
            "stopped" => "#fff3b0",
            _ => "#f8bbbb",
        };
        let _ = writeln!(html, "<tr><td>{}</td><td>{}</td><td style=\"background:{colour}\"><b>{class}</b></td><td>{}</td></tr>", c.group, c.label, diag);
    }
    html.push_str("</table>\n");
    crate::io::atomic_write(&out.join("stability.csv"), csv.as_bytes())
        .map_err(|e| e.to_string())?;
    let note = caption(&used, "Each case runs a short simulated time. **stable**: completed, mechanical energy never rose more than 1 % of the energy scale (moving mass × |g| × height) above its start; **stopped**: a blow-up check fired (which, when and where is given); **unstable**: completed but the energy rose more than that — an instability no check caught (a bug to fix). Data: `stability.csv`.");
    Ok(vec![Item::html_table(
        "Stability matrix",
        &md,
        &html,
        &note,
    )])
}

/// Speed of every run and run time against particle count.
pub fn performance(
    out: &Path,
    studies: &[Study],
    runs: &[SavedRun],
    bench_csv: Option<&str>,
) -> Result<Vec<Item>, String> {
    let mut table = String::from("| scenario | run | particles | steps | wall (s) | M particle-steps/s | M interactions/s | wall s per simulated s |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    let mut csv = String::from("scenario,run,particles,steps,wall_s,particle_steps_per_s,interactions_per_s,wall_s_per_simulated_s\n");
    let mut seen = Vec::new();
    for r in runs {
        if seen.contains(&r.dir) {
            continue;
        }
        seen.push(r.dir.clone());
        let t = &r.summary.timing;
        let _ = writeln!(
            table,
            "| {} | {} | {} | {} | {:.1} | {:.3} | {:.1} | {:.1} |",
            r.spec.scenario,
            r.spec.tag,
            t.particles,
            t.steps,
            t.wall_s,
            t.particle_steps_per_s / 1e6,
            t.interactions_per_s / 1e6,
            t.wall_s_per_simulated_s
        );
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{}",
            r.spec.scenario,
            r.spec.tag,
            t.particles,
            t.steps,
            t.wall_s,
            t.particle_steps_per_s,
            t.interactions_per_s,
            t.wall_s_per_simulated_s
        );
    }
    // The legend names the scenario only (a method's name can be longer than the legend's
    // room); the caption says which method each line is.
    let (mut series, mut methods) = (Vec::new(), Vec::new());
    for st in studies {
        if let Some((method, list)) = st.methods.first() {
            let pts: Vec<(f64, f64)> = list
                .iter()
                .filter_map(|(_, spec)| super::runs::find(runs, spec))
                .map(|r| {
                    let t = &r.summary.timing;
                    (t.particles as f64, t.wall_s / t.steps.max(1) as f64)
                })
                .collect();
            series.push(Series::line(st.scenario, pts));
            methods.push(format!("`{}` {method}", st.scenario));
        }
    }
    // Linear cost for reference: through the first series' largest run, over the sizes shown.
    let all: Vec<(f64, f64)> = series.iter().flat_map(|s| s.points.clone()).collect();
    if let Some(&(n_ref, t_ref)) = all.iter().max_by(|a, b| a.0.total_cmp(&b.0)) {
        let n_min = all.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        series.push(
            Series::line(
                "linear cost (reference)",
                vec![(n_min, t_ref * n_min / n_ref), (n_ref, t_ref)],
            )
            .colored((170, 170, 170)),
        );
    }
    let stem = out.join("performance_scaling");
    crate::io::atomic_write(&out.join("performance.csv"), csv.as_bytes())
        .map_err(|e| e.to_string())?;
    let mut cells = vec![Cell::new(
        Panel::new(
            "the report's runs: time per step",
            "particles",
            "wall time per step (s)",
            series,
        ),
        Axes::LogLog,
    )
    .with(Options {
        legend: LegendAt::Outside,
        ..Options::default()
    })];
    let mut bench_note = "the speed of a step on larger scenes is measured by `cargo run --release -- bench` (no `reports/bench/bench.csv` was there to draw)".to_string();
    if let Some(text) = bench_csv {
        let bench = bench_series(text);
        if !bench.is_empty() {
            bench_note = "right: the rows of `reports/bench/bench.csv` (`cargo run --release -- bench`), M particle-steps/s of each bench scene against its size, 2 threads solid and 1 thread in the lighter shade; a flat line is linear cost".to_string();
            cells.push(
                Cell::new(
                    Panel::new(
                        "bench: speed of a step",
                        "particles",
                        "M particle-steps/s",
                        bench,
                    ),
                    Axes::LogLog,
                )
                .with(Options {
                    legend: LegendAt::Outside,
                    ..Options::default()
                }),
            );
        }
    }
    let width = 900 * cells.len() as u32;
    write_layout(&stem, &[Row { height: 520, cells }], width)?;
    Ok(vec![
        Item::figure("Performance — run time against particle count", &stem, &caption(&[], &format!("Left: wall time per step ({}, runs side by side) against the number of particles for the resolution series of each validation scenario (its first method: {}), with a line of linear cost for reference; {bench_note}. Data: `performance.csv`.", threads_used(runs), methods.join("; ")))),
        Item::table("Speed of every run of the report", &table),
    ])
}

/// The bench's rows as lines: per scene and thread count, M particle-steps/s against size.
fn bench_series(csv: &str) -> Vec<Series> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name);
    let (Some(scene), Some(threads), Some(particles), Some(speed)) = (
        col("scene"),
        col("threads"),
        col("particles"),
        col("particle_steps_per_s"),
    ) else {
        return Vec::new();
    };
    let mut by: std::collections::BTreeMap<(String, String), Vec<(f64, f64)>> =
        std::collections::BTreeMap::new();
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        let (Some(n), Some(v)) = (
            f.get(particles).and_then(|x| x.parse::<f64>().ok()),
            f.get(speed).and_then(|x| x.parse::<f64>().ok()),
        ) else {
            continue;
        };
        let key = (f[scene].to_string(), f[threads].to_string());
        by.entry(key).or_default().push((n, v / 1e6));
    }
    let scenes: Vec<String> = by
        .keys()
        .map(|k| k.0.clone())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    let mut out = Vec::new();
    for ((name, threads), mut pts) in by {
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let k = scenes.iter().position(|s| *s == name).unwrap_or(0);
        let (r, g, b) = crate::io::plot::palette(k);
        let colour = if threads == "1" {
            let light = |c: u8| ((c as u16 + 2 * 255) / 3) as u8;
            (light(r), light(g), light(b))
        } else {
            (r, g, b)
        };
        out.push(Series::line(&format!("{name}, {threads} thr"), pts).colored(colour));
    }
    out
}
