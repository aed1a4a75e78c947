//! One plotting helper for every figure: side-by-side panels of lines and markers, written as
//! PNG and SVG. The font is DejaVu Sans, embedded from `assets/`.

use image::ImageEncoder;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

mod heat_map;
pub use heat_map::{write_heat_map, HeatMap};

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    Line,
    Markers,
    /// Many small points (particles): thinned to one per 2 x 2 pixels before drawing.
    Dots,
}

/// One labelled series of (x, y) points.
#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    /// Colour (RGB); `None`: the next of the palette.
    pub color: Option<(u8, u8, u8)>,
}

impl Series {
    pub fn line(label: &str, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            style: Style::Line,
            color: None,
        }
    }
    pub fn markers(label: &str, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            style: Style::Markers,
            color: None,
        }
    }
    pub fn dots(label: &str, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            style: Style::Dots,
            color: None,
        }
    }
    pub fn colored(mut self, rgb: (u8, u8, u8)) -> Self {
        self.color = Some(rgb);
        self
    }
}

/// One panel: a title, axis labels (with units) and its series.
#[derive(Clone, Debug)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

impl Panel {
    pub fn new(title: &str, x_label: &str, y_label: &str, series: Vec<Series>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series,
        }
    }
}

/// How a panel's axes are scaled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axes {
    Linear,
    /// Logarithmic axes (non-positive values are left out).
    LogLog,
    /// Linear, with the same scale on both axes (particle pictures).
    Equal,
}

/// Where a panel's legend goes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LegendAt {
    /// Inside the plot, in the corner that covers the least data.
    #[default]
    Inside,
    /// In a column right of the plot, clear of the data.
    Outside,
    /// No legend (another panel of the figure carries it).
    Hidden,
}

/// How one panel of a [`write_layout`] figure is drawn, beyond its series.
#[derive(Clone, Debug, Default)]
pub struct Options {
    pub legend: LegendAt,
    /// Draw y downwards (a plan view x-z seen from above has +z pointing down the page).
    pub flip_y: bool,
    /// Fixed ranges instead of the data's (panels that must share their axes).
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// Log axes: values to label besides the decades (e.g. the spacings of a study).
    pub x_ticks: Vec<f64>,
    pub y_ticks: Vec<f64>,
}

/// One panel of a figure: what it shows, its axes and its options.
#[derive(Clone, Debug)]
pub struct Cell {
    pub panel: Panel,
    pub axes: Axes,
    pub options: Options,
}

impl Cell {
    pub fn new(panel: Panel, axes: Axes) -> Self {
        Self {
            panel,
            axes,
            options: Options::default(),
        }
    }
    pub fn with(mut self, options: Options) -> Self {
        self.options = options;
        self
    }
}

/// A row of a figure: its height in pixels and its panels side by side.
#[derive(Clone, Debug)]
pub struct Row {
    pub height: u32,
    pub cells: Vec<Cell>,
}

const COLORS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
];

/// The `k`-th colour of the palette that series without a colour take in turn.
pub fn palette(k: usize) -> (u8, u8, u8) {
    let c = COLORS[k % COLORS.len()];
    (c.0, c.1, c.2)
}

/// The corner of the plot where the legend covers the least data, for the legend: the points of
/// every series, and points along the segments of lines (a line of three points crosses a
/// corner without a point in it), counted in a box of the legend's estimated size.
fn legend_corner(panel: &Panel, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> SeriesLabelPosition {
    // The legend's size as fractions of a plot area of about 540 x 390 pixels: a 14-pixel font
    // is about 7.5 pixels per character, 19 per entry, and the marker takes 40.
    let longest = panel
        .series
        .iter()
        .map(|s| s.label.chars().count())
        .max()
        .unwrap_or(0);
    let w = ((40.0 + 7.5 * longest as f64) / 540.0).min(0.95);
    let h = ((12.0 + 19.0 * panel.series.len() as f64) / 390.0).min(0.95);
    let unit = |(x, y): (f64, f64)| ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0));
    let mut samples = Vec::new();
    for s in &panel.series {
        let pts: Vec<(f64, f64)> = s.points.iter().map(|&p| unit(p)).collect();
        samples.extend(&pts);
        if s.style == Style::Line {
            for pair in pts.windows(2) {
                let ((ua, va), (ub, vb)) = (pair[0], pair[1]);
                samples.extend((1..8).map(|k| {
                    let t = k as f64 / 8.0;
                    (ua + t * (ub - ua), va + t * (vb - va))
                }));
            }
        }
    }
    let corners = [
        (SeriesLabelPosition::UpperRight, 1.0, 1.0),
        (SeriesLabelPosition::UpperLeft, 0.0, 1.0),
        (SeriesLabelPosition::LowerLeft, 0.0, 0.0),
        (SeriesLabelPosition::LowerRight, 1.0, 0.0),
    ];
    let covered = |cx: f64, cy: f64| {
        samples
            .iter()
            .filter(|(u, v)| (u - cx).abs() < w && (v - cy).abs() < h)
            .count()
    };
    let mut best = (usize::MAX, SeriesLabelPosition::UpperRight);
    for (pos, cx, cy) in corners {
        let c = covered(cx, cy);
        if c < best.0 {
            best = (c, pos);
        }
    }
    best.1
}

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let font: &'static [u8] = include_bytes!("../../assets/DejaVuSans.ttf");
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, font);
    });
}

/// Writes `<stem>.png` and `<stem>.svg` with the panels side by side, each atomically.
pub fn write_figure(stem: &Path, panels: &[Panel]) -> Result<(), String> {
    let with: Vec<(Panel, Axes)> = panels.iter().map(|p| (p.clone(), Axes::Linear)).collect();
    write_grid(stem, &with, panels.len().max(1))
}

/// Like [`write_figure`], each panel with its axes, in rows of `columns`.
pub fn write_grid(stem: &Path, panels: &[(Panel, Axes)], columns: usize) -> Result<(), String> {
    let columns = columns.max(1);
    let rows: Vec<Row> = panels
        .chunks(columns)
        .map(|c| Row {
            height: 480,
            cells: c.iter().map(|(p, a)| Cell::new(p.clone(), *a)).collect(),
        })
        .collect();
    write_layout(stem, &rows, 640 * columns.min(panels.len().max(1)) as u32)
}

/// Writes `<stem>.png` and `<stem>.svg`, `width` pixels wide, of rows of panels, each
/// atomically.
pub fn write_layout(stem: &Path, rows: &[Row], width: u32) -> Result<(), String> {
    register_font();
    let (w, h) = (width, rows.iter().map(|r| r.height).sum::<u32>().max(1));
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    draw(
        BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area(),
        rows,
    )
    .map_err(|e| format!("{}: {e}", png.display()))?;
    save_png(&png, &rgb, (w, h))?;
    let mut text = String::new();
    draw(
        SVGBackend::with_string(&mut text, (w, h)).into_drawing_area(),
        rows,
    )
    .map_err(|e| format!("{}: {e}", svg.display()))?;
    crate::io::atomic_write(&svg, text.as_bytes()).map_err(|e| format!("{}: {e}", svg.display()))
}

/// Encodes an RGB buffer of `w x h` pixels as PNG and writes it atomically.
fn save_png(png: &Path, rgb: &[u8], (w, h): (u32, u32)) -> Result<(), String> {
    let mut encoded = Vec::new();
    image::codecs::png::PngEncoder::new(&mut encoded)
        .write_image(rgb, w, h, image::ColorType::Rgb8)
        .map_err(|e| format!("{}: {e}", png.display()))?;
    crate::io::atomic_write(png, &encoded).map_err(|e| format!("{}: {e}", png.display()))
}

/// Whether a point can be drawn on the panel's axes.
fn drawable(log: bool, (x, y): (f64, f64)) -> bool {
    x.is_finite() && y.is_finite() && (!log || (x > 0.0 && y > 0.0))
}

fn bounds(panel: &Panel, log: bool) -> ((f64, f64), (f64, f64)) {
    let pts = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|&&p| drawable(log, p));
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 > x1 {
        return if log {
            ((1.0, 10.0), (1.0, 10.0))
        } else {
            ((0.0, 1.0), (0.0, 1.0))
        };
    }
    if log {
        // A factor of 1.3 of room on each side (a decade if the data is a single value).
        let pad = |a: f64, b: f64| {
            if b > a {
                (a / 1.3, b * 1.3)
            } else {
                (a / 10.0, a * 10.0)
            }
        };
        return (pad(x0, x1), pad(y0, y1));
    }
    // A flat series (e.g. a tilt that stays exactly 0) gets a visible range: half its value,
    // or ±1 around zero, instead of a range of 1e-12 whose tick labels all read "0.0".
    let pad = |a: f64, b: f64| {
        let d = if b > a {
            0.05 * (b - a)
        } else if a != 0.0 {
            0.5 * a.abs()
        } else {
            1.0
        };
        (a - d, b + d)
    };
    (pad(x0, x1), pad(y0, y1))
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    rows: &[Row],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut rest = root.clone();
    for row in rows {
        let (area, below) = rest.split_vertically(row.height);
        rest = below;
        let areas = area.split_evenly((1, row.cells.len().max(1)));
        for (cell, area) in row.cells.iter().zip(areas) {
            draw_cell(area, cell)?;
        }
    }
    root.present().map_err(|e| e.to_string())
}

/// The legend column's width, in pixels, for a panel's labels.
fn legend_width(panel: &Panel) -> u32 {
    let longest = panel
        .series
        .iter()
        .map(|s| s.label.chars().count())
        .max()
        .unwrap_or(0);
    (48 + 8 * longest as u32).min(420)
}

fn draw_cell<DB: DrawingBackend>(
    area: DrawingArea<DB, plotters::coord::Shift>,
    cell: &Cell,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (panel, axes, o) = (&cell.panel, cell.axes, &cell.options);
    let log = axes == Axes::LogLog;
    // Log axes: the data is drawn as log10 on linear axes, labelled with the values; a flipped
    // axis is drawn negated, labelled with the values.
    let mut shown = if log {
        log10_panel(panel)
    } else {
        panel.clone()
    };
    if o.flip_y {
        for s in &mut shown.series {
            for p in &mut s.points {
                p.1 = -p.1;
            }
        }
    }
    let (plot_area, legend_area) = if o.legend == LegendAt::Outside {
        let (w, _) = area.dim_in_pixel();
        let lw = legend_width(panel).min(w / 2);
        let (a, b) = area.split_horizontally(w - lw);
        (a, Some(b))
    } else {
        (area, None)
    };
    let ((mut x0, mut x1), (mut y0, mut y1)) = bounds(&shown, false);
    let to_shown = |r: (f64, f64), flip: bool| {
        let r = if log { (r.0.log10(), r.1.log10()) } else { r };
        if flip {
            (-r.1, -r.0)
        } else {
            r
        }
    };
    if let Some(r) = o.x_range {
        (x0, x1) = to_shown(r, false);
    }
    if let Some(r) = o.y_range {
        (y0, y1) = to_shown(r, o.flip_y);
    }
    let (pw, ph) = plot_area.dim_in_pixel();
    if axes == Axes::Equal {
        // Widen one range so that a metre is as long on both axes (the plot area is the
        // panel less its margins and label areas).
        let (aw, ah) = ((pw as f64 - 100.0).max(50.0), (ph as f64 - 90.0).max(50.0));
        let (sx, sy) = ((x1 - x0) / aw, (y1 - y0) / ah);
        if sx > sy {
            let c = 0.5 * (y0 + y1);
            (y0, y1) = (c - 0.5 * ah * sx, c + 0.5 * ah * sx);
        } else {
            let c = 0.5 * (x0 + x1);
            (x0, x1) = (c - 0.5 * aw * sy, c + 0.5 * aw * sy);
        }
    }
    let mut builder = ChartBuilder::on(&plot_area);
    builder
        .caption(&panel.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70);
    let chart = builder
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    let ticks = if log {
        Some((
            log_ticks((x0, x1), &o.x_ticks),
            log_ticks((y0, y1), &o.y_ticks),
        ))
    } else {
        None
    };
    let (legend, (px, py)) = fill(chart, &shown, log, (x0, x1), (y0, y1), o, ticks.clone())?;
    if let Some((xt, yt)) = ticks {
        // The log axes' labels, in the label areas beside the plot.
        let (bx, by) = plot_area.get_base_pixel();
        let font = ("sans-serif", 14).into_font().color(&BLACK);
        let at = |v: f64, (a, b): (f64, f64), (p, q): (i32, i32)| {
            p + ((v - a) / (b - a) * (q - p) as f64).round() as i32
        };
        // Below the plot, centred on the tick; left of it, right-aligned.
        let below = xt.into_iter().map(|x| {
            let text = log_label(&x);
            let u = at(x, (x0, x1), (px.start, px.end));
            let half = 4 * text.chars().count() as i32;
            (text, (u - bx - half, py.end - by + 6))
        });
        let left = yt.into_iter().map(|y| {
            let text = log_label(&y);
            let v = at(y, (y0, y1), (py.end, py.start));
            let width = 8 * text.chars().count() as i32;
            (text, (px.start - bx - width - 6, v - by - 8))
        });
        for (text, at) in below.chain(left).collect::<Vec<_>>() {
            plot_area
                .draw(&Text::new(text, at, font.clone()))
                .map_err(|e| e.to_string())?;
        }
    }
    if let Some(la) = legend_area {
        draw_legend_column(&la, &legend)?;
    }
    Ok(())
}

/// The positions (log10) to label on a log axis over `(a, b)` (log10): the values asked for
/// (the spacings of a study), then the decades (with 2 and 5 times them under two decades, and
/// every integer or half-integer multiple where that still leaves fewer than two labels), each
/// standard value
/// left out where it would crowd a label already kept.
fn log_ticks((a, b): (f64, f64), extra: &[f64]) -> Vec<f64> {
    let span = b - a;
    let inside = |v: &f64| *v >= a && *v <= b;
    let standard = |mantissas: &[f64]| -> Vec<f64> {
        ((a.floor() as i32)..=(b.ceil() as i32))
            .flat_map(|k| mantissas.iter().map(move |m| (m * 10f64.powi(k)).log10()))
            .filter(inside)
            .collect()
    };
    let mut candidates = standard(if span < 2.0 { &[1.0, 2.0, 5.0] } else { &[1.0] });
    if candidates.len() < 2 {
        candidates = standard(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    }
    if candidates.len() < 2 {
        let halves: Vec<f64> = (2..20).map(|k| k as f64 / 2.0).collect();
        candidates = standard(&halves);
    }
    let mut kept: Vec<f64> = extra
        .iter()
        .filter(|x| **x > 0.0)
        .map(|x| x.log10())
        .filter(inside)
        .collect();
    for v in candidates {
        if kept.iter().all(|k| (v - k).abs() > span / 10.0) {
            kept.push(v);
        }
    }
    kept.sort_by(|p, q| p.total_cmp(q));
    kept.dedup_by(|p, q| (*p - *q).abs() < 1e-12);
    kept
}

/// A legend entry: its label, colour and how its series is drawn.
type Entry = (String, RGBColor, Style);

fn draw_legend_column<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[Entry],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let font = ("sans-serif", 14).into_font();
    for (k, (label, color, style)) in entries.iter().enumerate() {
        let y = 50 + 22 * k as i32;
        match style {
            Style::Line => area
                .draw(&PathElement::new(
                    vec![(6, y), (30, y)],
                    color.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?,
            _ => area
                .draw(&Circle::new((18, y), 4, color.filled()))
                .map_err(|e| e.to_string())?,
        }
        area.draw(&Text::new(
            label.clone(),
            (38, y - 8),
            font.clone().color(&BLACK),
        ))
        .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The panel with every point as (log10 x, log10 y); points not positive are left out.
fn log10_panel(panel: &Panel) -> Panel {
    let mut p = panel.clone();
    for s in &mut p.series {
        s.points = s
            .points
            .iter()
            .filter(|&&q| drawable(true, q))
            .map(|&(x, y)| (x.log10(), y.log10()))
            .collect();
    }
    p
}

/// A tick label of a log axis at log10 value `v`: the value to two significant digits, with
/// no trailing zeros (0.001, 0.0057, 0.075, 32, 1600), as `1e-4` or `2.5e-7` outside
/// [0.001, 10⁵).
fn log_label(v: &f64) -> String {
    let x = 10f64.powf(*v);
    let e = x.log10().floor() as i32;
    let m = x / 10f64.powi(e);
    let m = (m * 10.0).round() / 10.0;
    let (m, e) = if m >= 10.0 { (1.0, e + 1) } else { (m, e) };
    if (-3..5).contains(&e) {
        let value = m * 10f64.powi(e);
        let decimals = (1 - e).max(0) as usize;
        let text = format!("{value:.decimals$}");
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            text
        }
    } else if (m - m.round()).abs() < 1e-9 {
        format!("{}e{e}", m.round())
    } else {
        format!("{m:.1}e{e}")
    }
}

/// Lines of at most this many points are drawn with markers at their points.
const MARKED_LINE_POINTS: usize = 12;

/// Whether two lines have the same x values and y values within 0.5 % of the y range, about
/// the width of a line (one would hide the other).
fn same_line(a: &[(f64, f64)], b: &[(f64, f64)], (y0, y1): (f64, f64)) -> bool {
    let tol = 5e-3 * (y1 - y0).abs();
    a.len() == b.len()
        && !a.is_empty()
        && a.iter()
            .zip(b)
            .all(|(p, q)| p.0 == q.0 && (p.1 - q.1).abs() <= tol)
}

/// A tick label of a linear axis: plotters' own, without the sign of a zero ("-0.0").
fn linear_label(v: &f64) -> String {
    let s = plotters::data::float::FloatPrettyPrinter {
        allow_scientific: false,
        min_decimal: 1,
        max_decimal: 5,
    }
    .print(*v);
    without_negative_zero(s)
}

/// A formatted number without the sign of a zero: "-0.0" becomes "0.0" (it reads as a loss).
pub fn without_negative_zero(s: String) -> String {
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// Thins a particle cloud to one point per cell of a 270 x 195 grid over the axes (about
/// 2 x 2 pixels), keeping the first point of each cell.
fn thin(points: &[(f64, f64)], (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> Vec<(f64, f64)> {
    let (nx, ny) = (270usize, 195usize);
    let mut seen = vec![false; nx * ny];
    let mut out = Vec::new();
    for &(x, y) in points {
        let i = ((x - x0) / (x1 - x0) * nx as f64).floor();
        let j = ((y - y0) / (y1 - y0) * ny as f64).floor();
        if !(0.0..nx as f64).contains(&i) || !(0.0..ny as f64).contains(&j) {
            continue;
        }
        let k = j as usize * nx + i as usize;
        if !seen[k] {
            seen[k] = true;
            out.push((x, y));
        }
    }
    out
}

/// The plotting area's pixel ranges (x, y) on the backend.
type PixelRange = (std::ops::Range<i32>, std::ops::Range<i32>);

#[allow(clippy::too_many_arguments)]
fn fill<'a, DB: DrawingBackend + 'a>(
    mut chart: ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    panel: &Panel,
    log: bool,
    xr: (f64, f64),
    yr: (f64, f64),
    o: &Options,
    ticks: Option<(Vec<f64>, Vec<f64>)>,
) -> Result<(Vec<Entry>, PixelRange), String>
where
    DB::ErrorType: 'static,
{
    let flip = o.flip_y;
    let flipped_label = |v: &f64| linear_label(&-*v);
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235));
    if log {
        // The labels and grid lines at the chosen values are drawn after the mesh.
        mesh.disable_mesh()
            .x_label_formatter(&|_| String::new())
            .y_label_formatter(&|_| String::new());
    } else if flip {
        mesh.x_label_formatter(&linear_label)
            .y_label_formatter(&flipped_label);
    } else {
        mesh.x_label_formatter(&linear_label)
            .y_label_formatter(&linear_label);
    }
    mesh.draw().map_err(|e| e.to_string())?;
    if let Some((xt, yt)) = &ticks {
        let grid = RGBColor(215, 215, 215);
        for &x in xt {
            chart
                .draw_series(LineSeries::new(vec![(x, yr.0), (x, yr.1)], grid))
                .map_err(|e| e.to_string())?;
        }
        for &y in yt {
            chart
                .draw_series(LineSeries::new(vec![(xr.0, y), (xr.1, y)], grid))
                .map_err(|e| e.to_string())?;
        }
    }
    let mut entries: Vec<Entry> = Vec::new();
    for (k, s) in panel.series.iter().enumerate() {
        let color = s
            .color
            .map(|(r, g, b)| RGBColor(r, g, b))
            .unwrap_or(COLORS[k % COLORS.len()]);
        if !s.label.is_empty() {
            entries.push((s.label.clone(), color, s.style));
        }
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|&p| drawable(false, p))
            .collect();
        match s.style {
            Style::Line => {
                // A line on top of an earlier one is dashed, and says so in the legend, so
                // that both colours show; a line of a few points shows them as markers too.
                let under = panel.series[..k]
                    .iter()
                    .find(|e| e.style == Style::Line && same_line(&e.points, &s.points, yr));
                let label = match under {
                    Some(e) => format!(
                        "{}, on {}'s line",
                        s.label,
                        e.label.split(" (").next().unwrap_or("")
                    ),
                    None => s.label.clone(),
                };
                let few = pts.len() <= MARKED_LINE_POINTS && !s.label.is_empty();
                if few {
                    chart
                        .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
                        .map_err(|e| e.to_string())?;
                }
                let drawn = if under.is_some() {
                    let dash = 6 + 4 * (k % 3) as u32;
                    chart.draw_series(DashedLineSeries::new(
                        pts,
                        dash,
                        dash,
                        color.stroke_width(2),
                    ))
                } else {
                    chart.draw_series(LineSeries::new(pts, color.stroke_width(2)))
                };
                let drawn = drawn.map_err(|e| e.to_string())?;
                if s.label.is_empty() {
                    continue;
                }
                drawn.label(label).legend(move |(x, y)| {
                    let line = PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2));
                    let dot = Circle::new((x + 10, y), if few { 3 } else { 0 }, color.filled());
                    EmptyElement::at((0, 0)) + line + dot
                })
            }
            Style::Markers if s.label.is_empty() => {
                chart
                    .draw_series(pts.into_iter().map(|p| Circle::new(p, 3, color.filled())))
                    .map_err(|e| e.to_string())?;
                continue;
            }
            Style::Markers => chart
                .draw_series(pts.into_iter().map(|p| Circle::new(p, 3, color.filled())))
                .map_err(|e| e.to_string())?
                .label(&s.label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled())),
            Style::Dots => chart
                .draw_series(
                    thin(&pts, xr, yr)
                        .into_iter()
                        .map(|p| Circle::new(p, 2, color.filled())),
                )
                .map_err(|e| e.to_string())?
                .label(&s.label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled())),
        };
    }
    if o.legend == LegendAt::Inside {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .position(legend_corner(panel, xr, yr))
            .draw()
            .map_err(|e| e.to_string())?;
    }
    Ok((entries, chart.plotting_area().get_pixel_range()))
}
