//! The impact study of `report --studies`: both impacts over the soil's friction angle and
//! Young's modulus, as heat maps, a table and plan-view burial maps.

use super::page::Item;
use super::render::caption;
use super::runs::SavedRun;
use super::snapshots;
use crate::io::plot::{write_grid, write_heat_map, Axes, HeatMap, Panel, Series};
use std::fmt::Write as _;
use std::path::Path;

/// The seed study's contact time of the soil with the body (s), read from its figures.
const SEED_CONTACT_S: f64 = 0.7;

/// The impact study: per impact case, contact time, final tilt, toppling direction and final
/// position against the soil's friction angle and Young's modulus (a table and heat maps), and
/// a plan-view burial map of the final body footprints over the deposit.
pub fn render(
    out: &Path,
    cases: &[super::plan::ImpactCase],
    runs: &[SavedRun],
) -> Result<Vec<Item>, String> {
    let get = |spec: &super::runs::RunSpec| {
        runs.iter()
            .find(|r| r.spec.scenario == spec.scenario && r.spec.sets == spec.sets)
    };
    let mut items = Vec::new();
    let mut table = String::from("| case | φ (deg) | E (MPa) | contact (s) | final tilt (deg) | toppled | final centre dx, dy, dz (m) | status |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    let mut reproduce = Vec::new();
    for scenario in ["impact-x0", "impact-x1.2"] {
        let mine: Vec<&super::plan::ImpactCase> =
            cases.iter().filter(|c| c.scenario == scenario).collect();
        let mut phis: Vec<f64> = mine.iter().map(|c| c.phi).collect();
        let mut youngs: Vec<f64> = mine.iter().map(|c| c.young).collect();
        phis.dedup();
        youngs.sort_by(|a, b| a.total_cmp(b));
        youngs.dedup();
        let mut contact = vec![vec![f64::NAN; phis.len()]; youngs.len()];
        let mut tilt = contact.clone();
        let mut used = Vec::new();
        let mut burial: Vec<Series> = Vec::new();
        // The deposit drawn under the footprints: the middle case of the grid.
        let middle = mine.len() / 2;
        for (k, c) in mine.iter().enumerate() {
            let Some(r) = get(&c.spec) else { continue };
            used.push(r);
            let last = |col: &str| {
                r.column(&format!("body_{col}"))
                    .and_then(|v| v.last().copied())
                    .unwrap_or(f64::NAN)
            };
            let (t_contact, t_final) = (r.metric("body_contact_time"), r.metric("body_final_tilt"));
            let toppled = direction(crate::observe::body::toppling(last("axis_x")));
            let (i, j) = (
                phis.iter().position(|&p| p == c.phi).unwrap_or(0),
                youngs.iter().position(|&e| e == c.young).unwrap_or(0),
            );
            contact[j][i] = t_contact;
            tilt[j][i] = t_final;
            if (t_contact - SEED_CONTACT_S).abs() <= 0.1 {
                reproduce.push(format!(
                    "{scenario} φ = {}°, E = {} MPa",
                    c.phi,
                    c.young / 1e6
                ));
            }
            let _ = writeln!(
                table,
                "| {scenario} | {} | {} | {t_contact:.2} | {t_final:.1} | {toppled} | {:.2}, {:.2}, {:.2} | {} |",
                c.phi,
                c.young / 1e6,
                last("dx_m"),
                last("dy_m"),
                last("dz_m"),
                r.summary.status
            );
            // The final snapshot: the deposit (of the middle case) and the body's footprint.
            if let Some((_, file)) = snapshots::index(&r.dir).last() {
                let (pos, kind) = snapshots::read(&r.dir.join(file))?;
                if k == middle {
                    burial.insert(
                        0,
                        Series::dots(
                            &format!("deposit (φ = {}°, E = {} MPa)", c.phi, c.young / 1e6),
                            pos.iter()
                                .zip(&kind)
                                .filter(|(_, &k)| k == 0)
                                .map(|(p, _)| (p[0], p[2]))
                                .collect(),
                        )
                        .colored((190, 170, 120)),
                    );
                }
                let body: Vec<(f64, f64)> = pos
                    .iter()
                    .zip(&kind)
                    .filter(|(_, &k)| k == 2)
                    .map(|(p, _)| (p[0], p[2]))
                    .collect();
                if !body.is_empty() {
                    burial.push(Series::line(
                        &format!("body, φ = {}°, E = {} MPa", c.phi, c.young / 1e6),
                        footprint(&body),
                    ));
                }
            }
        }
        if used.is_empty() {
            continue;
        }
        let stem_name = scenario.replace('.', "_");
        let levels = |v: &[f64], scale: f64| v.iter().map(|x| format!("{}", x / scale)).collect();
        for (what, cells, label) in [
            (
                "contact",
                contact,
                format!("{scenario}: contact time (s; the seed: ≈ {SEED_CONTACT_S} s)"),
            ),
            ("tilt", tilt, format!("{scenario}: final tilt (deg)")),
        ] {
            let stem = out.join(format!("study_{stem_name}_{what}"));
            write_heat_map(
                &stem,
                &HeatMap {
                    title: label.clone(),
                    x_label: "friction angle φ (deg)".into(),
                    y_label: "Young's modulus E (MPa)".into(),
                    x_levels: levels(&phis, 1.0),
                    y_levels: levels(&youngs, 1e6),
                    cells,
                },
            )?;
            items.push(Item::figure(
                &label,
                &stem,
                &caption(&used, &format!("`{scenario}` (PMS `recommended`) over the soil's friction angle and Young's modulus; each cell one run.")),
            ));
        }
        let stem = out.join(format!("study_{stem_name}_burial"));
        write_grid(
            &stem,
            &[(
                Panel::new(
                    &format!("{scenario}: where the body ends up (plan view)"),
                    "x (m)",
                    "z (m)",
                    burial,
                ),
                Axes::Equal,
            )],
            1,
        )?;
        items.push(Item::figure(
            &format!("{scenario}: burial map"),
            &stem,
            &caption(&used, "Plan view at the end of each run: the deposit of the grid's middle case (dots) and the footprint of the body for every case (the outline of its particles seen from above, as it lies)."),
        ));
    }
    items.push(Item::table("Impact study", &table));
    items.push(Item::table(
        "Which parameters give the seed's contact time",
        &if reproduce.is_empty() {
            format!("No swept case comes within 0.1 s of the seed's ≈ {SEED_CONTACT_S} s.\n")
        } else {
            format!(
                "Within 0.1 s of the seed's ≈ {SEED_CONTACT_S} s: {}.\n",
                reproduce.join("; ")
            )
        },
    ));
    Ok(items)
}

/// The words for a toppling direction of `observe::body::toppling`.
pub fn direction(topple: f64) -> &'static str {
    match topple {
        t if t > 0.5 => "forwards (+x)",
        t if t < -0.5 => "backwards (−x)",
        0.0 => "upright",
        _ => "-",
    }
}

/// The outline of a body seen from above: the convex hull of its particles' `(x, z)`, closed
/// (its first point again at the end), counter-clockwise; follows the body as it lies, where an
/// axis-aligned box would not (Andrew's monotone chain, 1979).
pub fn footprint(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    p.dedup();
    if p.len() < 3 {
        let mut closed = p.clone();
        closed.extend(p.first());
        return closed;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::new();
    for pass in [p.clone(), p.iter().rev().copied().collect()] {
        let start = hull.len();
        for q in pass {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull.push(hull[0]);
    hull
}

#[cfg(test)]
mod tests {
    use super::footprint;

    #[test]
    fn a_footprint_is_the_outline_of_the_points_as_they_lie() {
        // A 3 x 2 grid of points turned by 30 degrees: its outline is the turned rectangle.
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let pts: Vec<(f64, f64)> = (0..3)
            .flat_map(|i| (0..2).map(move |j| (i as f64, j as f64)))
            .map(|(x, z)| (c * x - s * z, s * x + c * z))
            .collect();
        let hull = footprint(&pts);
        assert_eq!(hull.len(), 5, "{hull:?}");
        assert_eq!(hull.first(), hull.last());
        // Its area (shoelace) is the rectangle's, 2 x 1.
        let area: f64 = hull
            .windows(2)
            .map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1)
            .sum::<f64>()
            / 2.0;
        assert!((area - 2.0).abs() < 1e-12, "{area}");
    }
}
