//! Publication-style SVG figures: line plots, scatter plots (bifurcation diagrams) and grids of panels.
//!
//! Plain data in, one SVG file out. Every error is a `String` that names the output path. Non-finite
//! points are skipped (they break a line into separate pieces); a figure with no finite point at all is
//! an error. Axis ranges come from the data (and the markers) with 5 % padding on each side. Colours come
//! from the Okabe–Ito palette, which stays distinguishable under the common colour-vision deficiencies.

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::collections::HashSet;
use std::path::Path;

/// The Okabe–Ito palette, in the order the colour index picks it (yellow last: it is faint on white).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0x00, 0x72, 0xB2), // blue
    RGBColor(0xD5, 0x5E, 0x00), // vermillion
    RGBColor(0x00, 0x9E, 0x73), // bluish green
    RGBColor(0xCC, 0x79, 0xA7), // reddish purple
    RGBColor(0xE6, 0x9F, 0x00), // orange
    RGBColor(0x56, 0xB4, 0xE9), // sky blue
    RGBColor(0x00, 0x00, 0x00), // black
    RGBColor(0xF0, 0xE4, 0x42), // yellow
];

/// How a series is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Style {
    #[default]
    Solid,
    Dashed,
    Points,
    /// A line with a dot at every point (no caller in the CLI yet).
    #[allow(dead_code)]
    SolidWithPoints,
}

/// One data series. `colour` indexes [`PALETTE`] (modulo its length); an empty `label` keeps the
/// series out of the legend.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub style: Style,
    pub colour: usize,
}

/// A thin vertical dotted line at `x` with a small label near the top (e.g. a jump speed).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Marker {
    pub x: f64,
    pub label: String,
}

/// One chart. An empty `title` draws no title.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Figure {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub markers: Vec<Marker>,
}

/// Writes `fig` as a line plot (each series in its own [`Style`]) of 800×560 px to `path`.
pub fn line_plot(fig: &Figure, path: &Path) -> Result<(), String> {
    single(fig, path, Kind::Line)
}

/// Writes `fig` as a scatter plot of 800×560 px to `path`: `Points` series are drawn as 1 px dots
/// (one per pixel, however many points fall on it), other styles as in [`line_plot`].
pub fn scatter_plot(fig: &Figure, path: &Path) -> Result<(), String> {
    single(fig, path, Kind::Scatter)
}

/// Writes `figs` as a grid of line-plot panels, `cols` per row (560×420 px each), into one SVG at `path`.
pub fn panels(figs: &[Figure], cols: usize, path: &Path) -> Result<(), String> {
    let err = |msg: String| format!("{}: {msg}", path.display());
    if figs.is_empty() {
        return Err(err("no panels to draw".into()));
    }
    if cols == 0 {
        return Err(err("panels need at least one column".into()));
    }
    let prepared = figs
        .iter()
        .enumerate()
        .map(|(i, f)| prepare(f).map_err(|e| err(format!("panel {} ({}): {e}", i + 1, describe(f)))))
        .collect::<Result<Vec<_>, _>>()?;
    let cols = cols.min(figs.len());
    let rows = figs.len().div_ceil(cols);
    let (w, h) = PANEL_SIZE;
    let size = (w * cols as u32, h * rows as u32);
    let svg = render(size, |root| {
        let areas = root.split_evenly((rows, cols));
        for ((fig, data), area) in figs.iter().zip(&prepared).zip(&areas) {
            draw_figure(area, fig, data, Kind::Line, &Geometry::PANEL)?;
        }
        Ok(())
    })
    .map_err(err)?;
    write(&svg, path)
}

const SINGLE_SIZE: (u32, u32) = (800, 560);
const PANEL_SIZE: (u32, u32) = (560, 420);
const FONT: &str = "sans-serif";
/// plotters writes `font-size = size / 1.24` into the SVG; sizes below are in plotters' units.
const SVG_FONT_SCALE: f64 = 1.0 / 1.24;
/// Sub-pixel resolution: plotters rounds every coordinate to an integer, so the drawing is made on a
/// canvas `S` times the figure size and the SVG's `viewBox` scales it back (no visible staircase on
/// smooth curves). All pixel sizes of [`Geometry`] are figure pixels and get multiplied by `S`.
const S: u32 = 4;
const SI: i32 = S as i32;
const SF: f64 = S as f64;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Line,
    Scatter,
}

/// Sizes (pixels, plotters font units) of one chart layout.
struct Geometry {
    title: f64,
    ticks: f64,
    axis_desc: f64,
    legend: f64,
    marker: f64,
    margin: u32,
    line_width: u32,
    point_radius: u32,
    dash: (u32, u32),
    x_labels: usize,
    y_labels: usize,
}

impl Geometry {
    const SINGLE: Geometry = Geometry {
        title: 24.0,
        ticks: 20.0,
        axis_desc: 22.0,
        legend: 19.0,
        marker: 17.0,
        margin: 18,
        line_width: 2,
        point_radius: 3,
        dash: (9, 6),
        x_labels: 9,
        y_labels: 8,
    };
    const PANEL: Geometry = Geometry {
        title: 21.0,
        ticks: 18.0,
        axis_desc: 20.0,
        legend: 17.0,
        marker: 15.0,
        margin: 14,
        line_width: 2,
        point_radius: 2,
        dash: (8, 5),
        x_labels: 7,
        y_labels: 6,
    };

    /// The same layout in canvas units (see [`S`]).
    fn scaled(&self) -> Geometry {
        Geometry {
            title: self.title * SF,
            ticks: self.ticks * SF,
            axis_desc: self.axis_desc * SF,
            legend: self.legend * SF,
            marker: self.marker * SF,
            margin: self.margin * S,
            line_width: self.line_width * S,
            point_radius: self.point_radius * S,
            dash: (self.dash.0 * S, self.dash.1 * S),
            ..*self
        }
    }

    /// Rendered glyph height of a font size, in pixels.
    fn px(size: f64) -> f64 {
        size * SVG_FONT_SCALE
    }
}

/// A series reduced to its finite points: line styles keep the pieces between non-finite points.
struct Prepared {
    series: Vec<PreparedSeries>,
    x_range: (f64, f64),
    y_range: (f64, f64),
}

struct PreparedSeries {
    label: String,
    style: Style,
    colour: RGBColor,
    pieces: Vec<Vec<(f64, f64)>>,
}

fn describe(fig: &Figure) -> String {
    if fig.title.is_empty() { format!("'{}' vs '{}'", fig.y_label, fig.x_label) } else { format!("'{}'", fig.title) }
}

fn single(fig: &Figure, path: &Path, kind: Kind) -> Result<(), String> {
    let err = |msg: String| format!("{}: {msg}", path.display());
    let data = prepare(fig).map_err(|e| err(format!("figure {}: {e}", describe(fig))))?;
    let svg = render(SINGLE_SIZE, |root| draw_figure(root, fig, &data, kind, &Geometry::SINGLE)).map_err(err)?;
    write(&svg, path)
}

fn write(svg: &str, path: &Path) -> Result<(), String> {
    std::fs::write(path, svg).map_err(|e| format!("{}: cannot write the SVG file: {e}", path.display()))
}

/// Renders into an in-memory SVG document (the file is written only once the drawing succeeded), on a
/// canvas [`S`] times `size` shown at `size`.
fn render(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), String>,
) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (size.0 * S, size.1 * S)).into_drawing_area();
        root.fill(&WHITE).map_err(drawing_error)?;
        draw(&root)?;
        root.present().map_err(drawing_error)?;
    }
    let canvas = format!("width=\"{}\" height=\"{}\"", size.0 * S, size.1 * S);
    if !svg.starts_with(&format!("<svg {canvas}")) {
        return Err("unexpected SVG header from plotters".into());
    }
    Ok(svg.replacen(&canvas, &format!("width=\"{}\" height=\"{}\"", size.0, size.1), 1))
}

fn drawing_error(e: impl std::fmt::Display) -> String {
    format!("drawing failed: {e}")
}

fn prepare(fig: &Figure) -> Result<Prepared, String> {
    let mut series = Vec::with_capacity(fig.series.len());
    let (mut x_min, mut x_max, mut y_min, mut y_max) =
        (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for s in &fig.series {
        if s.x.len() != s.y.len() {
            return Err(format!("series '{}' has {} x values but {} y values", s.label, s.x.len(), s.y.len()));
        }
        let mut pieces = vec![];
        let mut piece = vec![];
        for (&x, &y) in s.x.iter().zip(&s.y) {
            if x.is_finite() && y.is_finite() {
                piece.push((x, y));
                (x_min, x_max, y_min, y_max) = (x_min.min(x), x_max.max(x), y_min.min(y), y_max.max(y));
            } else if !piece.is_empty() && s.style != Style::Points {
                pieces.push(std::mem::take(&mut piece));
            }
        }
        if !piece.is_empty() {
            pieces.push(piece);
        }
        if !pieces.is_empty() {
            let colour = PALETTE[s.colour % PALETTE.len()];
            series.push(PreparedSeries { label: s.label.clone(), style: s.style, colour, pieces });
        }
    }
    if series.is_empty() {
        return Err(if fig.series.iter().all(|s| s.x.is_empty()) {
            "no data to plot".to_string()
        } else {
            "no finite data point to plot".to_string()
        });
    }
    for m in fig.markers.iter().filter(|m| m.x.is_finite()) {
        (x_min, x_max) = (x_min.min(m.x), x_max.max(m.x));
    }
    Ok(Prepared { series, x_range: padded(x_min, x_max)?, y_range: padded(y_min, y_max)? })
}

/// The data range widened by 5 % on each side (a single value gets a range around it).
fn padded(lo: f64, hi: f64) -> Result<(f64, f64), String> {
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.05 * span
    } else if lo != 0.0 {
        0.05 * lo.abs()
    } else {
        1.0
    };
    let range = (lo - pad, hi + pad);
    if range.0.is_finite() && range.1.is_finite() && range.1 > range.0 {
        Ok(range)
    } else {
        Err(format!("data range [{lo}, {hi}] is too wide to plot"))
    }
}

/// Tick values as plotters will place them, and the number of decimals that shows them all exactly.
fn tick_decimals(range: (f64, f64), max_ticks: usize) -> usize {
    let ticks = RangedCoordf64::from(range.0..range.1).key_points(max_ticks);
    (0..=8)
        .find(|&d| {
            let scale = 10f64.powi(d as i32);
            ticks.iter().all(|&t| ((t * scale).round() - t * scale).abs() < 1e-6)
        })
        .unwrap_or(8)
}

fn format_tick(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    // A true minus sign; no "-0.00" for a value that rounds to zero.
    match s.strip_prefix('-') {
        Some(digits) if digits.chars().all(|c| c == '0' || c == '.') => digits.to_string(),
        Some(digits) => format!("\u{2212}{digits}"),
        None => s,
    }
}

/// Longest tick label (in characters) of a range, for the size of the y label area.
fn widest_tick(range: (f64, f64), max_ticks: usize, decimals: usize) -> usize {
    RangedCoordf64::from(range.0..range.1)
        .key_points(max_ticks)
        .iter()
        .map(|&t| format_tick(t, decimals).chars().count())
        .max()
        .unwrap_or(1)
}

/// Estimated rendered width of `text` in a sans-serif font of `size` (plotters units).
fn text_width(text: &str, size: f64) -> f64 {
    0.58 * Geometry::px(size) * text.chars().count() as f64
}

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn draw_figure(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    fig: &Figure,
    data: &Prepared,
    kind: Kind,
    g: &Geometry,
) -> Result<(), String> {
    let g = &g.scaled();
    let tick_px = Geometry::px(g.ticks);
    let desc_px = Geometry::px(g.axis_desc);
    let y_area_for = |y_range: (f64, f64)| {
        let ticks = widest_tick(y_range, g.y_labels, tick_decimals(y_range, g.y_labels)) as f64 * 0.6 * tick_px;
        (ticks + 14.0 * SF + if fig.y_label.is_empty() { 0.0 } else { desc_px * 1.6 }).ceil() as u32
    };
    let x_area = (tick_px * 1.5 + 8.0 * SF + if fig.x_label.is_empty() { 0.0 } else { desc_px * 1.6 }).ceil() as u32;

    let m = g.margin as i32;
    let mut inner = area.margin(m, m, m, m + 12 * SI);
    if !fig.title.is_empty() {
        inner = inner.titled(&fig.title, (FONT, g.title)).map_err(drawing_error)?;
    }
    let (inner_w, inner_h) = inner.dim_in_pixel();
    let x_range = data.x_range;
    let mut y_range = data.y_range;
    let plot_w = inner_w.saturating_sub(y_area_for(y_range)).max(1) as f64;
    let plot_h = inner_h.saturating_sub(x_area).max(1) as f64;
    let legend = LegendLayout::new(data, g).map(|layout| {
        let corner = layout.place(data, &fig.markers, x_range, &mut y_range, (plot_w, plot_h));
        (layout, corner)
    });
    let y_area = y_area_for(y_range);
    let x_dec = tick_decimals(x_range, g.x_labels);
    let y_dec = tick_decimals(y_range, g.y_labels);

    let mut chart = ChartBuilder::on(&inner)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
        .map_err(drawing_error)?;
    let x_fmt = |v: &f64| format_tick(*v, x_dec);
    let y_fmt = |v: &f64| format_tick(*v, y_dec);
    chart
        .configure_mesh()
        .x_labels(g.x_labels)
        .y_labels(g.y_labels)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style((FONT, g.ticks))
        .axis_desc_style((FONT, g.axis_desc))
        .x_desc(fig.x_label.as_str())
        .y_desc(fig.y_label.as_str())
        .bold_line_style(RGBColor(0xE4, 0xE4, 0xE4).stroke_width(S))
        .light_line_style(TRANSPARENT)
        .axis_style(BLACK.stroke_width(S))
        .set_all_tick_mark_size(5 * S)
        .draw()
        .map_err(drawing_error)?;

    draw_marker_lines(&mut chart, &fig.markers, y_range)?;
    for s in &data.series {
        draw_series(&mut chart, s, kind, g)?;
    }
    draw_marker_labels(&mut chart, &fig.markers, x_range, y_range, g)?;

    // Frame around the plotting area.
    let plot = chart.plotting_area().strip_coord_spec();
    let (w, h) = plot.dim_in_pixel();
    plot.draw(&outline((0, 0), (w as i32 - 1, h as i32 - 1), BLACK.stroke_width(S))).map_err(drawing_error)?;

    match legend {
        Some((layout, corner)) => layout.draw(&plot, data, corner, g),
        None => Ok(()),
    }
}

fn draw_series(chart: &mut Chart<'_, '_>, s: &PreparedSeries, kind: Kind, g: &Geometry) -> Result<(), String> {
    let line = s.colour.stroke_width(g.line_width);
    match s.style {
        Style::Solid | Style::SolidWithPoints => {
            for piece in &s.pieces {
                chart.draw_series(LineSeries::new(piece.iter().copied(), line)).map_err(drawing_error)?;
            }
        }
        Style::Dashed => {
            for piece in &s.pieces {
                chart
                    .draw_series(DashedLineSeries::new(piece.iter().copied(), g.dash.0, g.dash.1, line))
                    .map_err(drawing_error)?;
            }
        }
        Style::Points => {}
    }
    match (s.style, kind) {
        (Style::Points, Kind::Scatter) => {
            // Bifurcation diagrams hold many coincident points: keep one dot per figure pixel.
            let mut seen = HashSet::new();
            let dots: Vec<(f64, f64)> = s
                .pieces
                .iter()
                .flatten()
                .copied()
                .filter(|p| {
                    seen.insert({
                        let (u, v) = chart.backend_coord(p);
                        (u / SI, v / SI)
                    })
                })
                .collect();
            chart.draw_series(dots.into_iter().map(|p| Circle::new(p, S, s.colour.filled()))).map_err(drawing_error)?;
        }
        (Style::Points | Style::SolidWithPoints, _) => {
            chart
                .draw_series(s.pieces.iter().flatten().map(|&p| Circle::new(p, g.point_radius, s.colour.filled())))
                .map_err(drawing_error)?;
        }
        _ => {}
    }
    Ok(())
}

const MARKER_GREY: RGBColor = RGBColor(0x55, 0x55, 0x55);

/// The markers' thin dotted vertical lines (drawn under the data).
fn draw_marker_lines(chart: &mut Chart<'_, '_>, markers: &[Marker], (y0, y1): (f64, f64)) -> Result<(), String> {
    for m in markers.iter().filter(|m| m.x.is_finite()) {
        chart
            .draw_series(DashedLineSeries::new([(m.x, y0), (m.x, y1)], 2 * S, 3 * S, MARKER_GREY.stroke_width(S)))
            .map_err(drawing_error)?;
    }
    Ok(())
}

/// The markers' labels, near the top of their lines (drawn over the data).
fn draw_marker_labels(
    chart: &mut Chart<'_, '_>,
    markers: &[Marker],
    x_range: (f64, f64),
    (_, y1): (f64, f64),
    g: &Geometry,
) -> Result<(), String> {
    let line_h = Geometry::px(g.marker) * 1.25;
    for (i, m) in markers.iter().filter(|m| m.x.is_finite()).enumerate() {
        if m.label.is_empty() {
            continue;
        }
        // Labels of neighbouring markers alternate between two rows; near the right edge they go left.
        let (dx, anchor) = if marker_label_right(m.x, x_range) { (4 * SI, HPos::Left) } else { (-4 * SI, HPos::Right) };
        let dy = 5 * SI + (i % 2) as i32 * line_h.round() as i32;
        let style = TextStyle::from((FONT, g.marker).into_font()).color(&MARKER_GREY).pos(Pos::new(anchor, VPos::Top));
        // A translucent white backing keeps the label legible over other markers' lines and the data.
        let w = (text_width(&m.label, g.marker) + 2.0 * SF) as i32 * if dx > 0 { 1 } else { -1 };
        let backing = Rectangle::new(
            [(dx - dx.signum() * SI, dy - SI), (dx + w, dy + (Geometry::px(g.marker) * 1.15) as i32)],
            WHITE.mix(0.85).filled(),
        );
        chart
            .draw_series(std::iter::once(
                EmptyElement::at((m.x, y1)) + backing + Text::new(m.label.clone(), (dx, dy), style),
            ))
            .map_err(drawing_error)?;
    }
    Ok(())
}

/// The outline of a rectangle as a closed path (the SVG backend ignores a rectangle's stroke width).
fn outline(a: (i32, i32), b: (i32, i32), style: ShapeStyle) -> PathElement<(i32, i32)> {
    PathElement::new(vec![a, (b.0, a.1), b, (a.0, b.1), a], style)
}

/// Whether a marker's label goes right of its line (else left, near the right edge).
fn marker_label_right(x: f64, (x0, x1): (f64, f64)) -> bool {
    (x - x0) / (x1 - x0) < 0.8
}

/// Size of the legend box (pixels) and of its rows.
struct LegendLayout {
    rows: usize,
    box_w: i32,
    box_h: i32,
    row_h: i32,
    pad: i32,
    sample: i32,
    gap: i32,
}

/// Distance of the legend box from the frame of the plotting area, in canvas units.
const LEGEND_INSET: i32 = 8 * SI;

impl LegendLayout {
    fn new(data: &Prepared, g: &Geometry) -> Option<LegendLayout> {
        let labels: Vec<&str> = data.series.iter().map(|s| s.label.as_str()).filter(|l| !l.is_empty()).collect();
        if labels.is_empty() {
            return None;
        }
        let font_px = Geometry::px(g.legend);
        let row_h = (font_px * 1.45).round() as i32;
        let pad = (font_px * 0.6).round() as i32;
        let sample = (font_px * 2.2).round() as i32;
        let gap = (font_px * 0.6).round() as i32;
        let text_w = labels.iter().map(|l| text_width(l, g.legend)).fold(0.0, f64::max).ceil() as i32;
        let rows = labels.len();
        Some(LegendLayout {
            rows,
            box_w: pad * 2 + sample + gap + text_w,
            box_h: pad * 2 + row_h * rows as i32,
            row_h,
            pad,
            sample,
            gap,
        })
    }

    /// Picks the corner (0 upper right, 1 upper left, 2 lower right, 3 lower left) that covers the fewest
    /// data points. When every corner covers data, the y range grows upwards to make room for the legend
    /// above the data (unless that would take more than 40 % of the height).
    fn place(
        &self,
        data: &Prepared,
        markers: &[Marker],
        x_range: (f64, f64),
        y_range: &mut (f64, f64),
        (w, h): (f64, f64),
    ) -> usize {
        let (fx, fy) = (self.box_w as f64 / w, self.box_h as f64 / h);
        let (ix, iy) = (LEGEND_INSET as f64 / w, LEGEND_INSET as f64 / h);
        // Corner boxes in normalised coordinates (0..1, y downwards), with a little clearance.
        let boxes = [(1.0 - ix - fx, iy), (ix, iy), (1.0 - ix - fx, 1.0 - iy - fy), (ix, 1.0 - iy - fy)]
            .map(|(u, v)| (u - 0.02, v - 0.02, u + fx + 0.02, v + fy + 0.02));
        let inside = |b: &(f64, f64, f64, f64), (u, v): (f64, f64)| u >= b.0 && u <= b.2 && v >= b.1 && v <= b.3;
        let count = |b: &(f64, f64, f64, f64), y_range: (f64, f64)| -> usize {
            data.series.iter().map(|s| sample_points(s, x_range, y_range).filter(|&p| inside(b, p)).count()).sum()
        };
        // Marker lines and their labels (at the top) count as much as a whole line of data.
        let marker_hits = |b: &(f64, f64, f64, f64)| -> usize {
            markers
                .iter()
                .filter(|m| m.x.is_finite())
                .map(|m| {
                    let u = (m.x - x_range.0) / (x_range.1 - x_range.0);
                    let label_u = if marker_label_right(m.x, x_range) { u + 0.05 } else { u - 0.05 };
                    let line = (0..=20).filter(|&k| inside(b, (u, k as f64 / 20.0))).count();
                    line + if inside(b, (label_u, 0.03)) && !m.label.is_empty() { 20 } else { 0 }
                })
                .sum()
        };
        let data_hits: Vec<usize> = boxes.iter().map(|b| count(b, *y_range)).collect();
        let total = |i: usize| data_hits[i] * 4 + marker_hits(&boxes[i]);
        let best = (0..4).min_by_key(|&i| (total(i), i)).unwrap_or(0);
        if data_hits[best] == 0 {
            return best;
        }
        let f = fy + 2.0 * iy + 0.02;
        if f > 0.4 {
            return best;
        }
        let (y0, y1) = *y_range;
        *y_range = (y0, (y1 - f * y0) / (1.0 - f));
        if marker_hits(&boxes[1]) < marker_hits(&boxes[0]) { 1 } else { 0 }
    }

    fn draw(
        &self,
        plot: &DrawingArea<SVGBackend<'_>, Shift>,
        data: &Prepared,
        corner: usize,
        g: &Geometry,
    ) -> Result<(), String> {
        let (w, h) = plot.dim_in_pixel();
        let (w, h) = (w as i32, h as i32);
        let bx = if corner.is_multiple_of(2) { w - self.box_w - LEGEND_INSET } else { LEGEND_INSET };
        let by = if corner < 2 { LEGEND_INSET } else { h - self.box_h - LEGEND_INSET };
        let frame = [(bx, by), (bx + self.box_w, by + self.box_h)];
        plot.draw(&Rectangle::new(frame, WHITE.filled())).map_err(drawing_error)?;
        plot.draw(&outline(frame[0], frame[1], RGBColor(0x90, 0x90, 0x90).stroke_width(S))).map_err(drawing_error)?;
        let text_style =
            TextStyle::from((FONT, g.legend).into_font()).color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
        let entries = data.series.iter().filter(|s| !s.label.is_empty()).take(self.rows);
        for (i, s) in entries.enumerate() {
            let yc = by + self.pad + self.row_h * i as i32 + self.row_h / 2;
            let x0 = bx + self.pad;
            let sample = self.sample;
            let line = s.colour.stroke_width(g.line_width);
            let r = g.point_radius.max(3 * S) as i32;
            let result = match s.style {
                Style::Solid => plot.draw(&PathElement::new(vec![(x0, yc), (x0 + sample, yc)], line)),
                Style::Dashed => {
                    let gap = 4 * SI;
                    let d = (sample - 2 * gap) / 3;
                    let dash =
                        |k: i32| PathElement::new(vec![(x0 + k * (d + gap), yc), (x0 + k * (d + gap) + d, yc)], line);
                    plot.draw(&dash(0)).and_then(|_| plot.draw(&dash(1))).and_then(|_| plot.draw(&dash(2)))
                }
                Style::Points => plot.draw(&Circle::new((x0 + sample / 2, yc), r, s.colour.filled())),
                Style::SolidWithPoints => plot
                    .draw(&PathElement::new(vec![(x0, yc), (x0 + sample, yc)], line))
                    .and_then(|_| plot.draw(&Circle::new((x0 + sample / 2, yc), r, s.colour.filled()))),
            };
            result.map_err(drawing_error)?;
            plot.draw(&Text::new(s.label.clone(), (x0 + sample + self.gap, yc), text_style.clone()))
                .map_err(drawing_error)?;
        }
        Ok(())
    }
}

/// A series' points in normalised plot coordinates (0..1, y downwards), with line segments sampled
/// densely enough to count where the lines run.
fn sample_points(
    s: &PreparedSeries,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> impl Iterator<Item = (f64, f64)> + '_ {
    let norm = move |(x, y): (f64, f64)| ((x - x0) / (x1 - x0), (y1 - y) / (y1 - y0));
    let lines = s.style != Style::Points;
    s.pieces.iter().flat_map(move |piece| {
        let segments = if lines { piece.windows(2).collect::<Vec<_>>() } else { vec![] };
        let pts = piece.iter().map(move |&p| norm(p));
        let seg_pts = segments.into_iter().flat_map(move |w| {
            (1..10).map(move |k| {
                let t = k as f64 / 10.0;
                norm((w[0].0 + t * (w[1].0 - w[0].0), w[0].1 + t * (w[1].1 - w[0].1)))
            })
        });
        pts.chain(seg_pts)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn temp_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("sweptwing-plot-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn sample_figure() -> Figure {
        let u: Vec<f64> = (0..=60).map(|i| 0.7 + 0.01 * i as f64).collect();
        let stable: Vec<f64> = u.iter().map(|&u| (u - 0.7) * 30.0).collect();
        let unstable: Vec<f64> = u.iter().map(|&u| 18.0 - (u - 0.7) * 10.0).collect();
        Figure {
            title: "LCO amplitude".into(),
            x_label: "U/U_L".into(),
            y_label: "θ (deg)".into(),
            series: vec![
                Series { label: "stable LCO".into(), x: u.clone(), y: stable, style: Style::Solid, colour: 0 },
                Series { label: "unstable, ω/ω_α".into(), x: u, y: unstable, style: Style::Dashed, colour: 1 },
            ],
            markers: vec![Marker { x: 0.95, label: "jump U_J".into() }],
        }
    }

    fn read(path: &Path) -> String {
        std::fs::read_to_string(path).unwrap()
    }

    fn assert_svg(svg: &str) {
        assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(80)]);
        assert!(svg.trim_end().ends_with("</svg>"));
        assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count());
    }

    #[test]
    fn line_plot_writes_labels_legend_dashes_and_markers() {
        let path = temp_dir("line").join("line.svg");
        line_plot(&sample_figure(), &path).unwrap();
        let svg = read(&path);
        assert_svg(&svg);
        for text in ["LCO amplitude", "U/U_L", "θ (deg)", "stable LCO", "unstable, ω/ω_α", "jump U_J"] {
            assert!(svg.contains(text), "missing {text:?}");
        }
        // The dashed series and the marker are drawn as many short segments in their colours.
        let dash_colour = "#D55E00";
        assert!(svg.matches(dash_colour).count() > 20, "no dashed segments");
        assert!(svg.contains("#0072B2"));
        assert!(svg.contains("width=\"800\"") && svg.contains("height=\"560\""));
    }

    #[test]
    fn ranges_are_padded_by_five_percent() {
        assert_eq!(padded(0.0, 10.0).unwrap(), (-0.5, 10.5));
        let (lo, hi) = padded(2.0, 2.0).unwrap();
        assert!(lo < 2.0 && hi > 2.0);
        assert!(padded(-f64::MAX, f64::MAX).is_err());
        assert_eq!(format_tick(-0.0001, 2), "0.00");
        assert_eq!(format_tick(-1.5, 1), "\u{2212}1.5");
        assert_eq!(tick_decimals((-0.05, 1.05), 9), 1);
    }

    #[test]
    fn legend_avoids_data_or_makes_room_above_it() {
        let g = &Geometry::SINGLE.scaled();
        // A rising line leaves the upper left and lower right free: the legend takes the lower right.
        let line = prepare(&sample_figure()).unwrap();
        let layout = LegendLayout::new(&line, g).unwrap();
        let mut y_range = line.y_range;
        let crossing = layout.place(&line, &[], line.x_range, &mut y_range, (700.0 * SF, 450.0 * SF));
        assert_eq!(y_range, line.y_range);
        assert!(crossing == 1 || crossing == 2 || crossing == 3, "corner {crossing}");
        // A closed orbit fills every corner: the y range grows upwards and the legend sits on top.
        let t: Vec<f64> = (0..=100).map(|i| i as f64 * std::f64::consts::TAU / 100.0).collect();
        let orbit = Figure {
            series: vec![Series {
                label: "orbit".into(),
                x: t.iter().map(|t| t.cos()).collect(),
                y: t.iter().map(|t| t.sin() + 0.3 * (3.0 * t).sin()).collect(),
                ..Series::default()
            }],
            ..Figure::default()
        };
        let orbit = prepare(&orbit).unwrap();
        let layout = LegendLayout::new(&orbit, g).unwrap();
        let mut y_range = orbit.y_range;
        let corner = layout.place(&orbit, &[], orbit.x_range, &mut y_range, (700.0 * SF, 450.0 * SF));
        assert!(corner < 2 && y_range.0 == orbit.y_range.0 && y_range.1 > orbit.y_range.1, "{y_range:?}");
    }

    #[test]
    fn nan_points_are_skipped_and_all_nan_is_an_error() {
        let dir = temp_dir("nan");
        let mut fig = sample_figure();
        fig.series[0].y[5] = f64::NAN;
        fig.series[1].x[7] = f64::INFINITY;
        line_plot(&fig, &dir.join("some_nan.svg")).unwrap();
        assert!(!read(&dir.join("some_nan.svg")).contains("NaN"));

        for s in &mut fig.series {
            s.y.iter_mut().for_each(|y| *y = f64::NAN);
        }
        let path = dir.join("all_nan.svg");
        let err = line_plot(&fig, &path).unwrap_err();
        assert!(err.contains("all_nan.svg") && err.contains("finite"), "{err}");
        assert!(!path.exists());

        let empty = Figure { series: vec![Series::default()], ..Figure::default() };
        let err = scatter_plot(&empty, &dir.join("empty.svg")).unwrap_err();
        assert!(err.contains("empty.svg") && err.contains("no data"), "{err}");
        let err = line_plot(&Figure::default(), &dir.join("none.svg")).unwrap_err();
        assert!(err.contains("none.svg"), "{err}");

        let ragged = Figure {
            series: vec![Series { label: "r".into(), x: vec![1.0, 2.0], y: vec![1.0], ..Series::default() }],
            ..Figure::default()
        };
        assert!(line_plot(&ragged, &dir.join("ragged.svg")).unwrap_err().contains("1 y values"));
    }

    #[test]
    fn unwritable_path_is_an_error_naming_it() {
        let dir = temp_dir("unwritable");
        let file = dir.join("not_a_dir");
        std::fs::write(&file, "x").unwrap();
        let path = file.join("fig.svg");
        let err = line_plot(&sample_figure(), &path).unwrap_err();
        assert!(err.contains(&path.display().to_string()), "{err}");
        let err = panels(&[sample_figure()], 1, &path).unwrap_err();
        assert!(err.contains(&path.display().to_string()), "{err}");
    }

    #[test]
    fn scatter_plot_draws_one_dot_per_pixel() {
        let path = temp_dir("scatter").join("bifurcation.svg");
        let mut x = vec![];
        let mut y = vec![];
        for i in 0..2000 {
            let u = 0.6 + 0.6 * (i / 20) as f64 / 100.0;
            x.push(u);
            y.push(if u < 0.9 { 0.0 } else { ((u - 0.9) * 50.0).sqrt() * if i % 2 == 0 { 1.0 } else { -1.0 } });
        }
        let fig = Figure {
            title: String::new(),
            x_label: "U/U_L".into(),
            y_label: "α (deg)".into(),
            series: vec![Series { label: "Poincaré points".into(), x, y, style: Style::Points, colour: 2 }],
            markers: vec![Marker { x: 0.9, label: "U_F".into() }],
        };
        scatter_plot(&fig, &path).unwrap();
        let svg = read(&path);
        assert_svg(&svg);
        assert!(svg.contains("Poincaré points") && svg.contains("α (deg)") && svg.contains("U_F"));
        let dots = svg.matches(&format!("r=\"{S}\"")).count();
        assert!(dots > 50 && dots < 2000, "{dots} dots");
    }

    #[test]
    fn panels_draw_a_grid_of_subplots() {
        let path = temp_dir("panels").join("phase.svg");
        let figs: Vec<Figure> = [0, 15, 30, 45]
            .iter()
            .map(|&sweep| {
                let series = [0.9, 1.0, 1.1]
                    .iter()
                    .enumerate()
                    .map(|(k, &r)| {
                        let t: Vec<f64> = (0..=200).map(|i| i as f64 * std::f64::consts::TAU / 200.0).collect();
                        Series {
                            label: format!("U/U_L = {r}"),
                            x: t.iter().map(|t| r * t.cos()).collect(),
                            y: t.iter().map(|t| 2.0 * r * t.sin()).collect(),
                            style: if k == 1 { Style::Dashed } else { Style::Solid },
                            colour: k,
                        }
                    })
                    .collect();
                Figure {
                    title: format!("Λ = {sweep}°"),
                    x_label: "θ (deg)".into(),
                    y_label: "dθ/dτ".into(),
                    series,
                    markers: vec![],
                }
            })
            .collect();
        panels(&figs, 2, &path).unwrap();
        let svg = read(&path);
        assert_svg(&svg);
        assert!(svg.contains("width=\"1120\"") && svg.contains("height=\"840\""));
        for sweep in ["Λ = 0°", "Λ = 15°", "Λ = 30°", "Λ = 45°"] {
            assert!(svg.contains(sweep), "missing {sweep}");
        }
        assert_eq!(svg.matches("U/U_L = 1.1").count(), 4);
        assert!(panels(&figs, 0, &path).unwrap_err().contains("column"));
        assert!(panels(&[], 2, &path).unwrap_err().contains("phase.svg"));
        let mut bad = figs.clone();
        bad[2].series.clear();
        let err = panels(&bad, 2, &path).unwrap_err();
        assert!(err.contains("panel 3") && err.contains("Λ = 30°"), "{err}");
    }

    /// Renders the sample figures to $SWEPTWING_PLOT_SAMPLES (if set) for a visual check.
    #[test]
    fn sample_figures_for_visual_check() {
        let Some(dir) = std::env::var_os("SWEPTWING_PLOT_SAMPLES") else { return };
        let dir = PathBuf::from(dir);
        let mut fig = sample_figure();
        fig.series.push(Series {
            label: "harmonic balance".into(),
            x: (0..=12).map(|i| 0.7 + 0.05 * i as f64).collect(),
            y: (0..=12).map(|i| 2.0 + 1.4 * i as f64).collect(),
            style: Style::SolidWithPoints,
            colour: 2,
        });
        fig.markers.push(Marker { x: 1.0, label: "U_L".into() });
        line_plot(&fig, &dir.join("sample_line.svg")).unwrap();
        let figs: Vec<Figure> = [0, 15, 30, 45]
            .iter()
            .map(|&sweep| Figure {
                title: format!("Λ = {sweep}°"),
                x_label: "θ (deg)".into(),
                y_label: "dθ/dτ (deg)".into(),
                series: [0.9, 1.0, 1.1]
                    .iter()
                    .enumerate()
                    .map(|(k, &r)| {
                        let t: Vec<f64> = (0..=300).map(|i| i as f64 * std::f64::consts::TAU / 300.0).collect();
                        Series {
                            label: format!("U/U_L = {r}"),
                            x: t.iter().map(|t| (5.0 + sweep as f64 / 10.0) * r * t.cos()).collect(),
                            y: t.iter().map(|t| 12.0 * r * (t.sin() + 0.2 * (3.0 * t).sin())).collect(),
                            style: if k == 1 { Style::Dashed } else { Style::Solid },
                            colour: k,
                        }
                    })
                    .collect(),
                markers: vec![],
            })
            .collect();
        panels(&figs, 2, &dir.join("sample_panels.svg")).unwrap();

        // A bifurcation diagram: a fixed point up to U_F, then a growing, slightly noisy LCO.
        let (mut x, mut y) = (vec![], vec![]);
        for i in 0..400 {
            let u = 0.6 + 0.8 * i as f64 / 400.0;
            for k in 0..50 {
                let a = if u < 0.9 {
                    0.0
                } else {
                    8.0 * (u - 0.9).sqrt() * (1.0 + 0.02 * ((k * 7919 % 13) as f64 - 6.0) / 6.0)
                };
                x.push(u);
                y.push(if k % 2 == 0 { a } else { -a });
            }
        }
        let bif = Figure {
            title: String::new(),
            x_label: "U/U_L".into(),
            y_label: "α at θ̇ = 0 (deg)".into(),
            series: vec![Series { label: "Poincaré points".into(), x, y, style: Style::Points, colour: 0 }],
            markers: vec![Marker { x: 0.9, label: "U_F".into() }],
        };
        scatter_plot(&bif, &dir.join("sample_scatter.svg")).unwrap();
    }
}
