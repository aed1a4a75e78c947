//! The plotting helper renders PNG and SVG from a small synthetic input (no system fonts).
use crate::common::temp_dir;
use sphpms::report::plot::{write_figure, Panel, Series};

#[test]
fn lines_and_markers_render_to_png_and_svg() {
    let dir = temp_dir("plots");
    let line: Vec<(f64, f64)> = (0..50)
        .map(|k| (k as f64 * 0.1, (k as f64 * 0.1).sin()))
        .collect();
    let panel = |t: &str| Panel {
        title: t.into(),
        x_label: "time (s)".into(),
        y_label: "value (m)".into(),
        series: vec![
            Series::line("line", line.clone()),
            Series::markers("markers", vec![(0.5, 0.2), (2.0, -0.4)]),
        ],
    };
    write_figure(&dir.join("two_panels"), &[panel("a"), panel("b")]).unwrap();
    for ext in ["png", "svg"] {
        let len = std::fs::metadata(dir.join(format!("two_panels.{ext}")))
            .unwrap()
            .len();
        assert!(len > 1000, "{ext} only {len} bytes");
    }
    let svg = std::fs::read_to_string(dir.join("two_panels.svg")).unwrap();
    assert!(svg.contains("time (s)") && svg.contains("markers"));
}
