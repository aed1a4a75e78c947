//! `compare-variants`: one scenario under every PMS variant, side by side. Writes
//! `variants.csv` (variant, drift rate, R², settlement, rigidity error, run time) and a figure
//! of every variant's `dy(t)` of the first body.

use crate::io::plot::{Panel, Series};
use crate::rigid::variants::ALL;
use crate::runner::{self, RunOptions};
use crate::scenario;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One variant's result.
#[derive(Clone, Debug)]
pub struct VariantRow {
    pub variant: String,
    pub drift_rate: f64,
    pub drift_r2: f64,
    pub settlement: f64,
    pub rigidity_error: f64,
    pub wall_s: f64,
    pub status: String,
    pub dy: Vec<(f64, f64)>,
}

/// Runs every variant of the scenario at `path`; returns the rows (first body of the scene).
pub fn run_all(
    path: &Path,
    sets: &[String],
    out: Option<&Path>,
) -> Result<Vec<VariantRow>, String> {
    let mut rows = Vec::new();
    for v in ALL.iter() {
        let mut s = sets.to_vec();
        s.push(format!("variant={}", v.name));
        let loaded = scenario::load(path, &s).map_err(|e| e.to_string())?;
        let body = loaded
            .scenario
            .bodies
            .first()
            .map(|b| b.name.clone())
            .ok_or_else(|| format!("{}: the scenario has no body", path.display()))?;
        let opts = RunOptions {
            out: out.map(|d| d.join(v.name)),
            progress: false,
            ..Default::default()
        };
        crate::note!("variant {} ...", v.name);
        let (summary, series, status) = match runner::run(&loaded, &opts) {
            Ok(r) => {
                let status = r.summary.status.clone();
                (r.summary, r.series, status)
            }
            Err(runner::RunError::BlowUp { message, .. }) => {
                rows.push(VariantRow {
                    variant: v.name.into(),
                    drift_rate: f64::NAN,
                    drift_r2: f64::NAN,
                    settlement: f64::NAN,
                    rigidity_error: f64::NAN,
                    wall_s: f64::NAN,
                    status: format!("stopped: {message}"),
                    dy: Vec::new(),
                });
                continue;
            }
            Err(e) => return Err(e.to_string()),
        };
        let metric = |k: &str| {
            summary
                .metrics
                .get(&format!("{body}_{k}"))
                .map(|m| m.value)
                .unwrap_or(f64::NAN)
        };
        let t = series.column("time_s").unwrap_or_default();
        let dy = series.column(&format!("{body}_dy_m")).unwrap_or_default();
        rows.push(VariantRow {
            variant: v.name.into(),
            drift_rate: metric("drift_rate"),
            drift_r2: metric("drift_r2"),
            settlement: metric("settlement"),
            rigidity_error: metric("max_rigidity_error"),
            wall_s: summary.timing.wall_s,
            status,
            dy: t.into_iter().zip(dy).collect(),
        });
    }
    Ok(rows)
}

/// The `variants.csv` text.
pub fn csv_text(rows: &[VariantRow]) -> String {
    let mut s = String::from(
        "variant,drift_rate_m_s,drift_r2,settlement_m,max_rigidity_error,wall_s,status\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{},{:e},{:.6},{:e},{:e},{:.2},{}",
            r.variant,
            r.drift_rate,
            r.drift_r2,
            r.settlement,
            r.rigidity_error,
            r.wall_s,
            r.status.replace(',', ";")
        );
    }
    s
}

/// The command: runs, writes `variants.csv` and `variants_dy.png/svg`, returns the folder.
pub fn compare_variants(
    path: &Path,
    out: Option<PathBuf>,
    sets: &[String],
) -> Result<PathBuf, String> {
    let loaded = scenario::load(path, sets).map_err(|e| e.to_string())?;
    let dir = out.unwrap_or_else(|| runner::default_out(&loaded.scenario.name).join("variants"));
    crate::io::ensure_writable(&dir, 0)?;
    let rows = run_all(path, sets, Some(&dir))?;
    crate::io::atomic_write(&dir.join("variants.csv"), csv_text(&rows).as_bytes())
        .map_err(|e| format!("{}: {e}", dir.display()))?;
    let lines: Vec<VariantLine> = rows
        .iter()
        .map(|r| VariantLine {
            variant: r.variant.clone(),
            drift_rate: r.drift_rate,
            dy: r.dy.clone(),
            status: r.status.clone(),
        })
        .collect();
    variants_figure(
        &dir.join("variants_dy"),
        &format!("{}: the body's dy by PMS variant", loaded.scenario.name),
        &lines,
    )?;
    Ok(dir)
}

/// One variant's line of a dy(t) figure.
pub struct VariantLine {
    pub variant: String,
    pub drift_rate: f64,
    /// (t, dy) in s and m.
    pub dy: Vec<(f64, f64)>,
    pub status: String,
}

/// The body's dy(t) under each variant: every variant on the left; on the right those whose
/// largest |dy| is under a tenth of the largest, on their own scale, so that the variants that
/// do not sink can be told apart; the legend beside them, a variant with no rows named in it.
pub fn variants_figure(stem: &Path, title: &str, lines: &[VariantLine]) -> Result<(), String> {
    use crate::io::plot::{palette, write_layout, Axes, Cell, LegendAt, Options, Row};
    let reach = |l: &VariantLine| l.dy.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    let largest = lines.iter().map(reach).fold(0.0, f64::max);
    let (mut all, mut near, mut off) = (Vec::new(), Vec::new(), Vec::new());
    for (k, l) in lines.iter().enumerate() {
        if l.dy.is_empty() {
            // In the legend only.
            let why = l.status.split(':').next().unwrap_or("no rows");
            near.push(
                Series::line(&format!("{} ({why}: not drawn)", l.variant), Vec::new())
                    .colored(palette(k)),
            );
            continue;
        }
        let stopped = if l.status.starts_with("completed") {
            String::new()
        } else {
            ", stopped early".into()
        };
        let line = Series::line(
            &format!("{} ({:.2e} m/s{stopped})", l.variant, l.drift_rate),
            l.dy.iter().map(|&(t, y)| (t, y * 1e3)).collect(),
        )
        .colored(palette(k));
        if reach(l) <= 0.1 * largest {
            near.push(line.clone());
        } else {
            // In the legend, off the zoomed scale.
            off.push(l.variant.clone());
            near.push(Series {
                label: format!("{}, left panel only", line.label),
                points: Vec::new(),
                ..line.clone()
            });
        }
        all.push(Series {
            label: String::new(),
            ..line
        });
    }
    let zoom_title = "the variants under a tenth of the largest |dy|".to_string();
    let left_title = format!("{title}: every variant");
    let rows = [Row {
        height: 520,
        cells: vec![
            Cell::new(
                Panel::new(&left_title, "time (s)", "dy (mm)", all),
                Axes::Linear,
            )
            .with(Options {
                legend: LegendAt::Hidden,
                ..Options::default()
            }),
            Cell::new(
                Panel::new(&zoom_title, "time (s)", "dy (mm)", near),
                Axes::Linear,
            )
            .with(Options {
                legend: LegendAt::Outside,
                ..Options::default()
            }),
        ],
    }];
    write_layout(stem, &rows, 1500)
}
