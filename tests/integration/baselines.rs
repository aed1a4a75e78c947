//! Sinking regressions: every PMS variant's drift rate on a short, coarse `resting-on-floor`
//! run must stay inside the band around its committed baseline
//! (`reports/baselines/resting-on-floor-short.csv`). The band is 5 % of the variant's own
//! baseline or 2 % of `paper`'s drift, whichever is larger; a variant that stopped (blew up)
//! in the baseline must still stop. The seed's finding (`paper` sinks steadily) and the fix
//! (`rigid-continuity` below 3 % of `paper` at this coarse resolution) are checked too.
use crate::common::scenario_path;
use sphpms::compare::run_all;

pub const SHORT: [&str; 6] = [
    "numerics.spacing=0.1",
    "numerics.end_time=1.0",
    "bodies.0.drift_window=[0.3,1.0]",
    "numerics.snapshot_interval=0",
    "domain.max=[0.8,1.0,2.6]",
    "domain.min=[-0.8,-0.5,-0.6]",
];

fn baseline() -> Vec<(String, f64)> {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/reports/baselines/resting-on-floor-short.csv"
    ))
    .unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("variant,"))
        .map(|l| {
            let mut it = l.split(',');
            (
                it.next().unwrap().to_string(),
                it.next().unwrap().parse::<f64>().unwrap(),
            )
        })
        .collect()
}

#[test]
fn drift_of_every_variant_stays_in_its_baseline_band() {
    let sets: Vec<String> = SHORT.iter().map(|s| s.to_string()).collect();
    let rows = run_all(&scenario_path("resting-on-floor"), &sets, None).unwrap();
    let base = baseline();
    let paper = base.iter().find(|b| b.0 == "paper").unwrap().1;
    assert!(
        paper < -1e-3,
        "the baseline itself must show the seed's sinking"
    );
    for (name, b) in &base {
        let row = rows
            .iter()
            .find(|r| &r.variant == name)
            .unwrap_or_else(|| panic!("variant {name} missing"));
        if b.is_nan() {
            assert!(
                row.drift_rate.is_nan(),
                "{name}: used to stop (blow up), now drifts {} m/s",
                row.drift_rate
            );
            continue;
        }
        let band = (0.05 * b.abs()).max(0.02 * paper.abs());
        assert!(
            (row.drift_rate - b).abs() <= band,
            "{name}: drift {} m/s left its band {b} ± {band} m/s",
            row.drift_rate
        );
    }
    let r = |n: &str| rows.iter().find(|r| r.variant == n).unwrap();
    assert!(
        r("paper").drift_r2 > 0.99,
        "paper's sinking is no longer linear: R² {}",
        r("paper").drift_r2
    );
    assert!(r("rigid-continuity").drift_rate.abs() < 0.03 * r("paper").drift_rate.abs());
}
