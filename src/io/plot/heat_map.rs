//! Heat maps: a table of values over two swept keys as coloured cells with a colour bar.

use super::{register_font, save_png};
use plotters::prelude::*;
use std::path::Path;

/// A table of values over two swept keys, drawn as coloured cells with the values in them and
/// a colour bar.
#[derive(Clone, Debug, Default)]
pub struct HeatMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_levels: Vec<String>,
    pub y_levels: Vec<String>,
    /// `cells[y][x]`; NaN is drawn grey and written "-".
    pub cells: Vec<Vec<f64>>,
    /// The text of each cell (`texts[y][x]`); empty: the value to four significant digits.
    pub texts: Vec<Vec<String>>,
    /// What the colour bar shows, with its unit.
    pub colour_label: String,
    /// A signed quantity: a diverging map centred on zero (blue below, red above); otherwise
    /// a sequential one from the smallest value to the largest.
    pub signed: bool,
}

/// Colour of `t` in [0, 1] on a sequential map (viridis: dark blue through green to yellow,
/// its lightness rising with `t`; van der Walt & Smith 2015, five of its stops).
fn sequential(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = t.clamp(0.0, 1.0) * 4.0;
    let k = (x.floor() as usize).min(3);
    let f = x - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Black or white, whichever reads on `c` (by its relative luminance).
fn text_on(c: RGBColor) -> RGBColor {
    let l = 0.2126 * c.0 as f64 + 0.7152 * c.1 as f64 + 0.0722 * c.2 as f64;
    if l < 128.0 {
        WHITE
    } else {
        BLACK
    }
}

/// Colour of `t` in [0, 1], from blue through white (at ½) to red.
fn diverging(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let mix = |a: f64, b: f64, s: f64| (a + (b - a) * s).round() as u8;
    if t < 0.5 {
        let s = t / 0.5;
        RGBColor(
            mix(59.0, 247.0, s),
            mix(76.0, 247.0, s),
            mix(192.0, 247.0, s),
        )
    } else {
        let s = (t - 0.5) / 0.5;
        RGBColor(
            mix(247.0, 180.0, s),
            mix(247.0, 4.0, s),
            mix(247.0, 38.0, s),
        )
    }
}

fn draw_heat_map<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    map: &HeatMap,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (nx, ny) = (map.x_levels.len().max(1), map.y_levels.len().max(1));
    let finite: Vec<f64> = map
        .cells
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    let (mut lo, mut hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if map.signed {
        let m = lo.abs().max(hi.abs());
        (lo, hi) = (-m, m);
    }
    let colour = |v: f64| {
        let t = if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
        if map.signed {
            diverging(t)
        } else {
            sequential(t)
        }
    };
    let (w, _) = root.dim_in_pixel();
    let (main, bar) = root.split_horizontally(w - 120);
    let mut chart = ChartBuilder::on(&main)
        .caption(&map.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(90)
        .build_cartesian_2d(0.0..nx as f64, 0.0..ny as f64)
        .map_err(|e| e.to_string())?;
    let (xl, yl) = (map.x_levels.clone(), map.y_levels.clone());
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(nx * 2 + 1)
        .y_labels(ny * 2 + 1)
        .x_label_formatter(&|v| level_label(&xl, *v))
        .y_label_formatter(&|v| level_label(&yl, *v))
        .x_desc(&map.x_label)
        .y_desc(&map.y_label)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| e.to_string())?;
    for (j, row) in map.cells.iter().enumerate() {
        for (i, &v) in row.iter().enumerate() {
            let fill = if v.is_finite() {
                colour(v)
            } else {
                RGBColor(200, 200, 200)
            };
            let (x, y) = (i as f64, j as f64);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x, y), (x + 1.0, y + 1.0)],
                    fill.filled(),
                )))
                .map_err(|e| e.to_string())?;
            let text = match map.texts.get(j).and_then(|r| r.get(i)) {
                Some(t) => t.clone(),
                None if v.is_finite() => cell_label(v),
                None => "-".into(),
            };
            chart
                .draw_series(std::iter::once(Text::new(
                    text,
                    (x + 0.5, y + 0.5),
                    ("sans-serif", 15).into_font().color(&text_on(fill)).pos(
                        plotters::style::text_anchor::Pos::new(
                            plotters::style::text_anchor::HPos::Center,
                            plotters::style::text_anchor::VPos::Center,
                        ),
                    ),
                )))
                .map_err(|e| e.to_string())?;
        }
    }
    // The colour bar: the map's range from bottom to top, labelled at its ends and middle.
    if lo.is_finite() && hi.is_finite() {
        let (_, h) = bar.dim_in_pixel();
        let (top, bottom) = (50i32, h as i32 - 60);
        let steps = 64;
        for k in 0..steps {
            let t0 = k as f64 / steps as f64;
            let y0 = bottom - ((bottom - top) as f64 * (k + 1) as f64 / steps as f64) as i32;
            let y1 = bottom - ((bottom - top) as f64 * t0) as i32;
            bar.draw(&Rectangle::new(
                [(14, y0), (34, y1)],
                colour(lo + (hi - lo) * (t0 + 0.5 / steps as f64)).filled(),
            ))
            .map_err(|e| e.to_string())?;
        }
        let font = ("sans-serif", 13).into_font().color(&BLACK);
        for (t, v) in [(0.0, lo), (0.5, 0.5 * (lo + hi)), (1.0, hi)] {
            let y = bottom - ((bottom - top) as f64 * t) as i32;
            let label = cell_label(v);
            let label = if label.contains('.') && !label.contains('e') {
                label
                    .trim_end_matches('0')
                    .trim_end_matches('.')
                    .to_string()
            } else {
                label
            };
            bar.draw(&Text::new(label, (40, y - 7), font.clone()))
                .map_err(|e| e.to_string())?;
        }
        bar.draw(&Text::new(
            map.colour_label.clone(),
            (4, top - 30),
            font.clone(),
        ))
        .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())
}

/// The level at the centre of a cell (`k + 0.5`), empty elsewhere.
fn level_label(levels: &[String], v: f64) -> String {
    let k = (v - 0.5).round();
    if (v - 0.5 - k).abs() < 1e-6 && k >= 0.0 {
        levels.get(k as usize).cloned().unwrap_or_default()
    } else {
        String::new()
    }
}

/// A heat-map cell's value with four significant digits: plain between 0.01 and 10⁴ (`87.82`,
/// `0.5200`), in exponent form outside that range (`1.234e-5`).
fn cell_label(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-2..1e4).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.3e}")
    }
}

/// Writes `<stem>.png` and `<stem>.svg` of a heat map, each atomically.
pub fn write_heat_map(stem: &Path, map: &HeatMap) -> Result<(), String> {
    register_font();
    let (w, h) = (
        (280 + 110 * map.x_levels.len().max(1)).max(760) as u32,
        (140 + 60 * map.y_levels.len().max(1)).max(480) as u32,
    );
    let png = stem.with_extension("png");
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    draw_heat_map(
        BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area(),
        map,
    )
    .map_err(|e| format!("{}: {e}", png.display()))?;
    save_png(&png, &rgb, (w, h))?;
    let svg = stem.with_extension("svg");
    let mut text = String::new();
    draw_heat_map(
        SVGBackend::with_string(&mut text, (w, h)).into_drawing_area(),
        map,
    )
    .map_err(|e| format!("{}: {e}", svg.display()))?;
    crate::io::atomic_write(&svg, text.as_bytes()).map_err(|e| format!("{}: {e}", svg.display()))
}
