//! The results at a glance: one table of the report's headline numbers, made from its runs.
//! `report --publish` writes it into the published page and between the markers of the
//! README, so that the README quotes the runs and nothing else (a test compares the two).

use super::runs::SavedRun;

/// The line before the table in the README and in the published page.
pub const BEGIN: &str =
    "<!-- results: written by `report --publish docs` from the report's runs; do not edit -->";
/// The line after it.
pub const END: &str = "<!-- end of results -->";

/// `100 x` as a percentage with `d` decimals.
fn pc(x: f64, d: usize) -> String {
    crate::io::plot::without_negative_zero(format!("{:.d$} %", 100.0 * x))
}

fn signed_pc(x: f64, d: usize) -> String {
    crate::io::plot::without_negative_zero(format!("{:+.d$} %", 100.0 * x))
}

fn find<'a>(runs: &'a [SavedRun], scenario: &str, tag: &str) -> Option<&'a SavedRun> {
    runs.iter()
        .find(|r| r.spec.scenario == scenario && r.spec.tag == tag)
}

/// The impact's outcome: direction and signed tilt, time to 45°, final centre.
fn impact_outcome(r: &SavedRun) -> String {
    let m = |k: &str| r.metric(&format!("body_{k}"));
    format!(
        "{}, {:+.1}° at the end, 45° at {:.2} s; centre moved {:+.2} / {:+.2} / {:+.2} m (x / y / z)",
        super::impact::direction(m("topple")),
        m("final_tilt_signed"),
        m("time_to_45deg"),
        m("final_dx"),
        m("final_dy"),
        m("final_dz"),
    )
}

/// One row: case, quantity, value, what it is held against, wall time.
type Row = [String; 5];

fn row(r: &SavedRun, case: &str, quantity: &str, value: String, target: &str) -> Row {
    [
        case.to_string(),
        quantity.to_string(),
        value,
        target.to_string(),
        format!("{:.0} s", r.summary.timing.wall_s),
    ]
}

/// The table, from the runs of a report made with `paper` (rows whose run is missing are left
/// out).
pub fn table(runs: &[SavedRun], paper: bool) -> String {
    let body = super::plan::body_spacing(paper);
    let mut rows: Vec<Row> = Vec::new();
    if let Some(r) = find(runs, "hydrostatic-column", "fcc-bonet-lok-dd0.00500") {
        rows.push(row(
            r,
            "`hydrostatic-column` (plane, Δd 5 mm)",
            "pressure L2 / gradient error at 1 s",
            format!(
                "{} / {}",
                pc(r.metric("pressure_l2_error"), 2),
                pc(r.metric("pressure_gradient_error"), 2)
            ),
            "ρ g (H − y): < 1 % / < 0.5 %",
        ));
    }
    if let Some(r) = find(runs, "dam-break", "fourtakas-a20") {
        rows.push(row(
            r,
            "`dam-break` (plane, a/20)",
            "front RMS error after a fitted clock offset / the offset T0 / residual height error",
            format!(
                "{} / {:.3} / {}",
                pc(r.metric("front_rms_rel_error_offset"), 2),
                r.metric("front_clock_offset_T0"),
                pc(r.metric("residual_rms_rel_error"), 2)
            ),
            "Martin & Moyce (1952): < 3 % / ≤ 0.3 / < 3 %",
        ));
    }
    if let Some(r) = find(runs, "soil-collapse", "plane-strain-dd0.00400") {
        rows.push(row(
            r,
            "`soil-collapse` (plane strain, Δd 4 mm)",
            "run-out / final surface RMS distance / run-out counting every grain",
            format!(
                "{:.3} m ({}) / {:.1} mm / {:.3} m ({})",
                r.metric("runout"),
                signed_pc(r.metric("runout_rel_error"), 1),
                1e3 * r.metric("surface_rms_distance"),
                r.metric("runout_every_grain"),
                signed_pc(r.metric("runout_every_grain_rel_error"), 1)
            ),
            "Bui et al. (2008): 0.44 m ± 10 % / < 3 mm",
        ));
    }
    let paper_drift = find(runs, "resting-body", &format!("paper-dd{body}-3s"));
    if let Some(r) = paper_drift {
        rows.push(row(
            r,
            &format!("`resting-body`, `paper` (Δd {body} m, 3 s)"),
            "sinking drift over 1.5-3 s (R²)",
            format!(
                "{:.3e} m/s ({:.4})",
                r.metric("body_drift_rate"),
                r.metric("body_drift_r2")
            ),
            "the seed: a slow linear sinking",
        ));
    }
    if let Some(r) = find(runs, "resting-body", &format!("recommended-dd{body}-3s")) {
        let share = paper_drift
            .map(|p| {
                format!(
                    " ({} of `paper`'s)",
                    pc(
                        (r.metric("body_drift_rate") / p.metric("body_drift_rate")).abs(),
                        3
                    )
                )
            })
            .unwrap_or_default();
        rows.push(row(
            r,
            &format!("`resting-body`, `recommended` (Δd {body} m, 3 s)"),
            "sinking drift over 1.5-3 s",
            format!("{:.2e} m/s{share}", r.metric("body_drift_rate")),
            "under 1 % of `paper`'s",
        ));
    }
    if let Some(r) = find(runs, "impact-x1.2", &format!("recommended-dd{body}")) {
        rows.push(row(
            r,
            &format!("`impact-x1.2`, `recommended` (Δd {body} m)"),
            "contact; toppling",
            format!(
                "{:.2} s; {}",
                r.metric("body_contact_time"),
                impact_outcome(r)
            ),
            "the seed: contact at ≈ 0.7 s, then the body topples",
        ));
    }
    if let Some(r) = find(runs, "impact-x0", &format!("recommended-dd{body}")) {
        rows.push(row(
            r,
            &format!("`impact-x0`, `recommended` (Δd {body} m)"),
            "toppling",
            impact_outcome(r),
            "the seed: topples the other way from X = 1.2 m",
        ));
    }
    let mut md = String::from(
        "| case | quantity | value | held against | wall (1 thread) |\n| --- | --- | --- | --- | --- |\n",
    );
    for r in rows {
        md.push_str(&format!("| {} |\n", r.join(" | ")));
    }
    md
}

/// The text with the block between [`BEGIN`] and [`END`] replaced by `table`; `None` when the
/// text has no such block.
pub fn splice(text: &str, table: &str) -> Option<String> {
    let (head, rest) = text.split_once(BEGIN)?;
    let (_, tail) = rest.split_once(END)?;
    Some(format!("{head}{BEGIN}\n{table}{END}{tail}"))
}

/// The table between the markers of a text.
pub fn block(text: &str) -> Option<&str> {
    let (_, rest) = text.split_once(BEGIN)?;
    let (table, _) = rest.split_once(END)?;
    Some(table.trim_start_matches('\n'))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splicing_replaces_the_block_and_keeps_the_rest() {
        let text = format!("head\n{BEGIN}\nold\n{END}\ntail\n");
        let new = splice(&text, "| a |\n").unwrap();
        assert_eq!(new, format!("head\n{BEGIN}\n| a |\n{END}\ntail\n"));
        assert_eq!(block(&new), Some("| a |\n"));
        assert!(splice("no markers", "x").is_none());
    }
}
