//! The `bench` command's checks against the performance targets: what they compute from a
//! table's rows (synthetic rows here; no time is measured).

use sphpms::bench::{checks, sizes_of, Row, SceneType};

fn row(kind: SceneType, threads: usize, particles: usize, speed: f64) -> Row {
    Row {
        scene: kind.name(),
        threads,
        particles,
        moving: particles,
        neighbours: 56.0,
        steps: 20,
        warmup: 2,
        particle_steps_per_s: speed,
        interactions_per_s: 50.0 * speed,
        bytes_per_particle: 380.0,
        builds_per_step: 0.15,
        runs: 1,
        median_particle_steps_per_s: speed,
    }
}

fn line<'a>(text: &'a str, start: &str) -> &'a str {
    text.lines()
        .find(|l| l.starts_with(&format!("| {start}")))
        .unwrap_or_else(|| panic!("no line `{start}` in\n{text}"))
}

#[test]
fn checks_compute_speed_ups_and_spreads_from_the_rows() {
    let rows = vec![
        row(SceneType::Water, 2, 20_000, 4.0e6),
        row(SceneType::Water, 2, 200_000, 2.0e6),
        row(SceneType::Water, 1, 200_000, 1.0e6),
        row(SceneType::Water, 1, 20_000, 0.96e6),
        row(SceneType::SoilBox, 2, 20_000, 0.70e6),
        row(SceneType::SoilBox, 2, 195_000, 0.80e6),
        row(SceneType::SoilBox, 1, 195_000, 0.50e6),
        row(SceneType::SoilBox, 2, 1_000_000, 0.75e6),
    ];
    let text = checks(&rows, 2);
    // 2.0 M at 200k with 50 pairs each: 100 M interactions/s; under the 3 M target.
    assert!(
        line(&text, "water dam break, 200000 particles: ≥ 3 M").ends_with("| 2.000 M | **no** |")
    );
    assert!(line(&text, "water dam break, 200000 particles: ≥ 80 M").contains("| 100.0 M | yes |"));
    assert!(line(&text, "water dam break, 200000 particles: speed-up").contains("| 2.00 | yes |"));
    // 0.80 / 0.50 = 1.60 < 1.85.
    assert!(
        line(&text, "soil box (periodic), 195000 particles: speed-up")
            .contains("| 1.60 | **no** |")
    );
    // Fastest 0.80 M, slowest 0.70 M: 14.3 % apart, a periodic box: checked.
    assert!(line(&text, "soil box (periodic): cost").contains("| 14.3 % apart | yes |"));
    // The tank's 4.0 M against 2.0 M is shown, not checked.
    assert!(line(&text, "water dam break: cost").contains("| 100.0 % apart | (shown) |"));
    // The small scene: faster than at 200k on 2 threads, 4 % slower on 1 (within 5 %).
    assert!(line(
        &text,
        "water dam break, 20000 particles, 2 thread(s): per particle-step within 5 %"
    )
    .contains("| 4.000 M against 2.000 M | yes |"));
    assert!(line(
        &text,
        "water dam break, 20000 particles, 1 thread(s): per particle-step within 5 %"
    )
    .contains("| 0.960 M against 1.000 M | yes |"));
    // 0.70 M at 20k is 12.5 % under 0.80 M at 195k.
    assert!(
        line(&text, "soil box (periodic), 20000 particles, 2 thread(s)").contains("| **no** |")
    );
    assert!(line(&text, "soil box (periodic), 195000 particles: ≥ 90 M")
        .contains("| 40.0 M | **no** |"));
    // No soil block rows: no soil target.
    assert!(!text.contains("soil block,"));
}

#[test]
fn the_3d_periodic_boxes_start_at_one_shear_wave() {
    let sizes = [3_000, 20_000, 200_000];
    // 27 spacings (19 683 particles) is the shear flow's wavelength: a smaller box is left out.
    for kind in [SceneType::WaterBox, SceneType::SoilBox] {
        assert_eq!(sizes_of(kind, &sizes), vec![20_000, 200_000]);
    }
    for kind in [
        SceneType::Water,
        SceneType::PlaneWaterBox,
        SceneType::PlaneSoilBox,
    ] {
        assert_eq!(sizes_of(kind, &sizes), sizes.to_vec());
    }
}
