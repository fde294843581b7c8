//! Heat maps: one quantity over a grid of two axes (an atlas: a case field against speed), each
//! cell coloured by the perceptually uniform viridis map with a colour bar labelled with the
//! quantity and its unit, cells without a value in a neutral grey, and optional lines drawn over
//! the map (bifurcation curves). The legend (the grey cells' meaning and the lines) goes in a
//! strip under the chart, so that it hides no cell.

use super::axes::{Chart, format_tick, tick_decimals};
use super::data::PreparedSeries;
use super::{
    Area, FONT, Geometry, PALETTE, S, SF, SI, Series, Style, drawing_error, line, outline, render, text_width,
};
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use sweptwing_core::ops::{Table, Value};

/// The colour of a cell without a value.
pub const NULL_GREY: RGBColor = RGBColor(0xC8, 0xC8, 0xC8);

/// Size of a heat-map figure, pixels.
const SIZE: (u32, u32) = (900, 640);
/// Width of the colour bar's column (bar, ticks and label), pixels.
const BAR_COLUMN: u32 = 150;
/// Width of the colour bar itself, pixels.
const BAR_WIDTH: u32 = 26;
/// Colour steps drawn in the bar.
const BAR_STEPS: usize = 128;

/// One heat map: the request [`heatmap`] takes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HeatMap {
    /// Drawn above the chart; empty for none.
    pub title: String,
    /// The x-axis label with its unit (e.g. "sweep angle Λ (deg)").
    pub x_label: String,
    /// The y-axis label with its unit (e.g. "U/U_L").
    pub y_label: String,
    /// The colour bar's label: the quantity and its unit (e.g. "pitch amplitude (deg)").
    pub quantity: String,
    /// The grid's abscissae, as given (cells reach halfway to their neighbours).
    pub x: Vec<f64>,
    /// The grid's ordinates.
    pub y: Vec<f64>,
    /// `z[i * y.len() + j]` at `(x[i], y[j])` (x outer); `None` (or not finite) is drawn grey.
    pub z: Vec<Option<f64>>,
    /// The legend entry of the grey cells; empty for none.
    pub null_note: String,
    /// Lines over the map, in data units; labelled ones get a legend entry.
    pub curves: Vec<Series>,
    /// Cells outside the model's validity, indexed as `z` (empty: none), drawn lightened.
    pub outside: Vec<bool>,
    /// The legend entry of the lightened cells; empty for none.
    pub outside_note: String,
}

/// The veil over cells outside the model's validity: white at this opacity, so their colour
/// still reads.
const OUTSIDE_VEIL: f64 = 0.55;

/// The cell edges of grid values: halfway between neighbours, the outer ones as far out as the
/// nearest inner one (one value: ± 0.5, or ± 5 % of it).
fn edges(v: &[f64]) -> Vec<f64> {
    match v {
        [] => vec![],
        [a] => {
            let h = if *a == 0.0 { 0.5 } else { 0.05 * a.abs() };
            vec![a - h, a + h]
        }
        _ => {
            let mut e = Vec::with_capacity(v.len() + 1);
            e.push(v[0] - 0.5 * (v[1] - v[0]));
            e.extend(v.windows(2).map(|w| 0.5 * (w[0] + w[1])));
            e.push(v[v.len() - 1] + 0.5 * (v[v.len() - 1] - v[v.len() - 2]));
            e
        }
    }
}

/// The colour range of the finite values (a constant one widened a little).
fn z_range(z: &[Option<f64>]) -> Option<(f64, f64)> {
    let finite = z.iter().flatten().copied().filter(|v| v.is_finite());
    let (lo, hi) =
        finite.fold(None, |r: Option<(f64, f64)>, v| Some(r.map_or((v, v), |(a, b)| (a.min(v), b.max(v)))))?;
    if hi > lo {
        return Some((lo, hi));
    }
    let h = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
    Some((lo - h, hi + h))
}

/// Writes `map` as one SVG of 900×640 px to `path`. An error (naming the path) when the grid and
/// the values do not match, or the grid is empty; a map with no value at all is all grey.
pub fn heatmap(map: &HeatMap, path: &Path) -> Result<(), String> {
    let at = |e: String| format!("{}: {e}", path.display());
    if map.x.is_empty() || map.y.is_empty() {
        return Err(at("heat map: empty grid".into()));
    }
    if map.z.len() != map.x.len() * map.y.len() {
        return Err(at(format!("heat map: {} values for a grid of {} × {}", map.z.len(), map.x.len(), map.y.len())));
    }
    if map.x.iter().chain(&map.y).any(|v| !v.is_finite()) {
        return Err(at("heat map: a grid value is not finite".into()));
    }
    let svg = render(SIZE, |root| draw(root, map)).map_err(at)?;
    // Cells edge to edge without the hairline seams anti-aliasing leaves between them.
    let svg = svg.replace("<rect ", "<rect shape-rendering=\"crispEdges\" ");
    std::fs::write(path, svg).map_err(|e| at(format!("cannot write the SVG file: {e}")))
}

/// The legend entries: a grey swatch for the null cells, a veiled one for the cells outside the
/// model's validity, then each labelled line.
enum Entry<'a> {
    Grey(&'a str),
    Veiled(&'a str),
    Line(&'a Series),
}

fn draw(root: &Area<'_>, map: &HeatMap) -> Result<(), String> {
    let g = &Geometry::SINGLE.scaled();
    let m = g.margin as i32;
    let mut inner = root.margin(m, m, m, m);
    if !map.title.is_empty() {
        inner = inner.titled(&map.title, (FONT, g.title)).map_err(drawing_error)?;
    }
    let mut entries: Vec<Entry> = Vec::new();
    if !map.null_note.is_empty() && map.z.iter().any(|z| !z.is_some_and(f64::is_finite)) {
        entries.push(Entry::Grey(&map.null_note));
    }
    if !map.outside_note.is_empty() && map.outside.iter().any(|&o| o) {
        entries.push(Entry::Veiled(&map.outside_note));
    }
    entries.extend(map.curves.iter().filter(|c| !c.label.is_empty()).map(Entry::Line));
    let (w, h) = inner.dim_in_pixel();
    let row_h = (Geometry::px(g.legend) * 1.6).round() as u32;
    let rows = legend_rows(&entries, g, w);
    let legend_h = if rows.is_empty() { 0 } else { row_h * rows.len() as u32 + 10 * S };
    let (upper, legend) = inner.split_vertically(h.saturating_sub(legend_h));
    let (chart_area, bar_area) = upper.split_horizontally(w.saturating_sub(BAR_COLUMN * S));

    let (xe, ye) = (edges(&map.x), edges(&map.y));
    let x_range = (xe[0].min(xe[xe.len() - 1]), xe[0].max(xe[xe.len() - 1]));
    let y_range = (ye[0].min(ye[ye.len() - 1]), ye[0].max(ye[ye.len() - 1]));
    let zr = z_range(&map.z);
    let mut chart = frame(&chart_area, x_range, y_range, &map.x_label, &map.y_label, g)?;
    let colour = |v: f64| match zr {
        Some((lo, hi)) => ViridisRGB.get_color_normalized(v, lo, hi),
        None => NULL_GREY,
    };
    let cells = map.x.iter().enumerate().flat_map(|(i, _)| {
        let (xe, ye) = (&xe, &ye);
        map.y.iter().enumerate().map(move |(j, _)| {
            let z = map.z[i * map.y.len() + j].filter(|v| v.is_finite());
            let fill = z.map_or(NULL_GREY, colour);
            Rectangle::new([(xe[i], ye[j]), (xe[i + 1], ye[j + 1])], fill.filled())
        })
    });
    chart.draw_series(cells).map_err(drawing_error)?;
    let veil = WHITE.mix(OUTSIDE_VEIL).filled();
    let veiled = map.outside.iter().enumerate().filter(|(_, o)| **o).map(|(k, _)| {
        let (i, j) = (k / map.y.len(), k % map.y.len());
        Rectangle::new([(xe[i], ye[j]), (xe[i + 1], ye[j + 1])], veil)
    });
    chart.draw_series(veiled).map_err(drawing_error)?;
    for c in &map.curves {
        line::draw_lines(&mut chart, &prepared(c, x_range, y_range), g)?;
    }
    let plot = chart.plotting_area().strip_coord_spec();
    let (pw, ph) = plot.dim_in_pixel();
    plot.draw(&outline((0, 0), (pw as i32 - 1, ph as i32 - 1), BLACK.stroke_width(S))).map_err(drawing_error)?;

    colour_bar(&bar_area, zr, &map.quantity, g, ph)?;
    draw_legend(&legend, &rows, g, row_h)
}

/// The chart's axes, ticks and labels over `x_range` × `y_range` (no grid lines: the cells fill
/// the plot).
fn frame<'a, 'b>(
    area: &'a Area<'b>,
    x_range: (f64, f64),
    y_range: (f64, f64),
    x_label: &str,
    y_label: &str,
    g: &Geometry,
) -> Result<Chart<'a, 'b>, String> {
    let tick_px = Geometry::px(g.ticks);
    let desc_px = Geometry::px(g.axis_desc);
    let (x_dec, y_dec) = (tick_decimals(x_range, g.x_labels), tick_decimals(y_range, g.y_labels));
    let widest = RangedCoordf64Ticks::widest(y_range, g.y_labels, y_dec);
    let y_area = (widest as f64 * 0.6 * tick_px + 14.0 * SF + desc_px * 1.6).ceil() as u32;
    let x_area = (tick_px * 1.5 + 8.0 * SF + desc_px * 1.6).ceil() as u32;
    let mut chart = ChartBuilder::on(area)
        .margin_top(6 * SI)
        .margin_right(10 * SI)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
        .map_err(drawing_error)?;
    let x_fmt = |v: &f64| format_tick(*v, x_dec);
    let y_fmt = |v: &f64| format_tick(*v, y_dec);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(g.x_labels)
        .y_labels(g.y_labels)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style((FONT, g.ticks))
        .axis_desc_style((FONT, g.axis_desc))
        .x_desc(x_label)
        .y_desc(y_label)
        .axis_style(BLACK.stroke_width(S))
        .set_all_tick_mark_size(5 * S)
        .draw()
        .map_err(drawing_error)?;
    Ok(chart)
}

/// The widest tick label of a range, in characters.
struct RangedCoordf64Ticks;

impl RangedCoordf64Ticks {
    fn widest(range: (f64, f64), max_ticks: usize, decimals: usize) -> usize {
        use plotters::coord::types::RangedCoordf64;
        RangedCoordf64::from(range.0..range.1)
            .key_points(max_ticks)
            .iter()
            .map(|&t| format_tick(t, decimals).chars().count())
            .max()
            .unwrap_or(1)
    }
}

/// A line's points inside the chart's ranges, split where it leaves them (or is not finite).
fn prepared(c: &Series, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> PreparedSeries {
    let mut pieces = vec![];
    let mut piece = vec![];
    for (&x, &y) in c.x.iter().zip(&c.y) {
        if x.is_finite() && y.is_finite() && (x0..=x1).contains(&x) && (y0..=y1).contains(&y) {
            piece.push((x, y));
        } else if !piece.is_empty() {
            pieces.push(std::mem::take(&mut piece));
        }
    }
    if !piece.is_empty() {
        pieces.push(piece);
    }
    PreparedSeries {
        label: c.label.clone(),
        style: if c.style == Style::Dashed { Style::Dashed } else { Style::Solid },
        colour: PALETTE[c.colour % PALETTE.len()],
        pieces,
    }
}

/// The colour bar: the map's colours from its lowest value (bottom) to its highest (top), with
/// ticks on its right and the quantity's label beside them; the bar as tall as the plot
/// (`plot_h` canvas pixels) and level with it.
fn colour_bar(
    area: &Area<'_>,
    zr: Option<(f64, f64)>,
    quantity: &str,
    g: &Geometry,
    plot_h: u32,
) -> Result<(), String> {
    let (w, h) = area.dim_in_pixel();
    let top = 6 * S;
    let bottom = h.saturating_sub(top + plot_h);
    let (lo, hi) = zr.unwrap_or((0.0, 1.0));
    let tick_px = Geometry::px(g.ticks);
    let desc_px = Geometry::px(g.axis_desc);
    let dec = tick_decimals((lo, hi), g.y_labels);
    let ticks_w = RangedCoordf64Ticks::widest((lo, hi), g.y_labels, dec) as f64 * 0.6 * tick_px;
    let right = (ticks_w + 14.0 * SF + desc_px * 1.6).ceil() as u32;
    let left = w.saturating_sub(BAR_WIDTH * S + right);
    let mut bar = ChartBuilder::on(area)
        .margin_top(top)
        .margin_left(left.min(20 * S))
        .right_y_label_area_size(right)
        .x_label_area_size(bottom)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(drawing_error)?;
    let fmt = |v: &f64| format_tick(*v, dec);
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(g.y_labels)
        .y_label_formatter(&fmt)
        .label_style((FONT, g.ticks))
        .axis_desc_style((FONT, g.axis_desc))
        .y_desc(quantity)
        .axis_style(BLACK.stroke_width(S))
        .set_all_tick_mark_size(5 * S)
        .draw()
        .map_err(drawing_error)?;
    if zr.is_some() {
        let step = (hi - lo) / BAR_STEPS as f64;
        let slices = (0..BAR_STEPS).map(|k| {
            let (a, b) = (lo + k as f64 * step, lo + (k + 1) as f64 * step);
            Rectangle::new([(0.0, a), (1.0, b)], ViridisRGB.get_color_normalized(0.5 * (a + b), lo, hi).filled())
        });
        bar.draw_series(slices).map_err(drawing_error)?;
    } else {
        bar.draw_series(std::iter::once(Rectangle::new([(0.0, lo), (1.0, hi)], NULL_GREY.filled())))
            .map_err(drawing_error)?;
    }
    let plot = bar.plotting_area().strip_coord_spec();
    let (pw, ph) = plot.dim_in_pixel();
    plot.draw(&outline((0, 0), (pw as i32 - 1, ph as i32 - 1), BLACK.stroke_width(S))).map_err(drawing_error)
}

/// Width of a legend entry, canvas pixels.
fn entry_width(e: &Entry, g: &Geometry) -> u32 {
    let sample = (Geometry::px(g.legend) * 2.2).round();
    let text = match e {
        Entry::Grey(t) | Entry::Veiled(t) => t,
        Entry::Line(s) => s.label.as_str(),
    };
    (sample + Geometry::px(g.legend) * 0.6 + text_width(text, g.legend) + 28.0 * SF).ceil() as u32
}

/// The entries packed into rows no wider than `w`.
fn legend_rows<'a>(entries: &'a [Entry<'a>], g: &Geometry, w: u32) -> Vec<Vec<&'a Entry<'a>>> {
    let mut rows: Vec<Vec<&Entry>> = vec![];
    let mut used = 0;
    for e in entries {
        let ew = entry_width(e, g);
        match rows.last_mut() {
            Some(row) if used + ew <= w => {
                row.push(e);
                used += ew;
            }
            _ => {
                rows.push(vec![e]);
                used = ew;
            }
        }
    }
    rows
}

fn draw_legend(area: &Area<'_>, rows: &[Vec<&Entry>], g: &Geometry, row_h: u32) -> Result<(), String> {
    let font_px = Geometry::px(g.legend);
    let sample = (font_px * 2.2).round() as i32;
    let gap = (font_px * 0.6).round() as i32;
    let style = TextStyle::from((FONT, g.legend).into_font()).color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
    for (r, row) in rows.iter().enumerate() {
        let yc = 10 * SI + row_h as i32 * r as i32 + row_h as i32 / 2;
        let mut x = 0;
        for e in row {
            let (text, result) = match e {
                Entry::Grey(t) => {
                    let half = (font_px * 0.45).round() as i32;
                    let a = (x + sample / 2 - half, yc - half);
                    let b = (x + sample / 2 + half, yc + half);
                    let drawn = area
                        .draw(&Rectangle::new([a, b], NULL_GREY.filled()))
                        .and_then(|_| area.draw(&outline(a, b, RGBColor(0x80, 0x80, 0x80).stroke_width(S))));
                    (*t, drawn)
                }
                Entry::Veiled(t) => {
                    let half = (font_px * 0.45).round() as i32;
                    let a = (x + sample / 2 - half, yc - half);
                    let b = (x + sample / 2 + half, yc + half);
                    let under = ViridisRGB.get_color_normalized(0.5, 0.0, 1.0);
                    let drawn = area
                        .draw(&Rectangle::new([a, b], under.filled()))
                        .and_then(|_| area.draw(&Rectangle::new([a, b], WHITE.mix(OUTSIDE_VEIL).filled())))
                        .and_then(|_| area.draw(&outline(a, b, RGBColor(0x80, 0x80, 0x80).stroke_width(S))));
                    (*t, drawn)
                }
                Entry::Line(s) => {
                    let colour = PALETTE[s.colour % PALETTE.len()];
                    let line = colour.stroke_width(g.line_width);
                    let drawn = if s.style == Style::Dashed {
                        let d = (sample - 8 * SI) / 3;
                        (0..3).try_for_each(|k| {
                            let x0 = x + k * (d + 4 * SI);
                            area.draw(&PathElement::new(vec![(x0, yc), (x0 + d, yc)], line))
                        })
                    } else {
                        area.draw(&PathElement::new(vec![(x, yc), (x + sample, yc)], line))
                    };
                    (s.label.as_str(), drawn)
                }
            };
            result.map_err(drawing_error)?;
            area.draw(&Text::new(text.to_string(), (x + sample + gap, yc), style.clone())).map_err(drawing_error)?;
            x += entry_width(e, g) as i32;
        }
    }
    Ok(())
}

/// A heat map of one column of an atlas table over its grid: x the distinct values of the
/// table's first column (the param), in order, y the speeds `y` of the grid (each param value has
/// one row per speed, in this order), cells from the column `quantity`. Rows an interrupted atlas
/// left out are grey.
pub fn atlas_map(table: &Table, quantity: &str, y: &[f64]) -> Result<HeatMap, String> {
    let qi = table.index(quantity).ok_or_else(|| format!("the atlas has no column '{quantity}'"))?;
    let x_of = |r: &Vec<Value>| r[0].as_f64().unwrap_or(f64::NAN);
    let mut x: Vec<f64> = vec![];
    let mut z: Vec<Option<f64>> = vec![];
    let vi = table.index("valid");
    let mut outside: Vec<bool> = vec![];
    let mut filled = 0;
    for r in &table.rows {
        let v = x_of(r);
        if x.last().is_none_or(|u| u.to_bits() != v.to_bits()) || filled == y.len() {
            x.push(v);
            z.resize(x.len() * y.len(), None);
            outside.resize(x.len() * y.len(), false);
            filled = 0;
        }
        if filled < y.len() {
            z[(x.len() - 1) * y.len() + filled] = r[qi].as_f64();
            // Null (not run) is not "outside": only an orbit measured beyond the limit is.
            outside[(x.len() - 1) * y.len() + filled] = vi.is_some_and(|i| r[i] == Value::Bool(false));
            filled += 1;
        }
    }
    Ok(HeatMap { x, y: y.to_vec(), z, outside, ..HeatMap::default() })
}

#[cfg(test)]
mod tests {
    use super::super::testing::*;
    use super::*;

    fn sample(curves: Vec<Series>) -> HeatMap {
        let x: Vec<f64> = (0..=12).map(|i| 5.0 * i as f64).collect();
        let y: Vec<f64> = (0..=20).map(|j| 0.9 + 0.1 * j as f64).collect();
        let z = x
            .iter()
            .flat_map(|&s| {
                y.iter().map(move |&r| (r > 1.0 && s < 55.0).then(|| 10.0 * (r - 1.0).sqrt() * (1.0 + s / 60.0)))
            })
            .collect();
        HeatMap {
            title: "pitch amplitude".into(),
            x_label: "sweep angle Λ (deg)".into(),
            y_label: "U/U_L".into(),
            quantity: "amplitude θ (deg)".into(),
            x,
            y,
            z,
            null_note: "no oscillation (rest, divergent or no flutter point)".into(),
            curves,
            ..HeatMap::default()
        }
    }

    #[test]
    fn cells_outside_the_model_validity_are_veiled_with_a_legend_entry() {
        let path = temp_dir("heatmap-veil").join("map.svg");
        let plain = sample(vec![]);
        heatmap(&plain, &path).unwrap();
        let (before, rects) = (read(&path), |svg: &str| svg.matches("<rect").count());
        let mut map = sample(vec![]);
        map.outside = map.z.iter().map(|z| z.is_some_and(|v| v > 15.0)).collect();
        let veiled = map.outside.iter().filter(|&&o| o).count();
        assert!(veiled > 0);
        map.outside_note = "outside model validity".into();
        heatmap(&map, &path).unwrap();
        let svg = read(&path);
        assert_svg(&svg);
        assert!(svg.contains("outside model validity") && !before.contains("outside model validity"));
        // One veil per outside cell, and the legend's swatch (its colour and its veil).
        assert_eq!(rects(&svg), rects(&before) + veiled + 2, "veils missing");
        assert!(svg.contains("opacity=\"0.55\""), "the veil is not translucent");
        // None outside: no legend entry though the note is set.
        map.outside.iter_mut().for_each(|o| *o = false);
        heatmap(&map, &path).unwrap();
        assert!(!read(&path).contains("outside model validity"));
    }

    #[test]
    fn heat_map_writes_cells_colour_bar_axis_labels_and_the_grey_note() {
        let path = temp_dir("heatmap").join("map.svg");
        heatmap(&sample(vec![]), &path).unwrap();
        let svg = read(&path);
        assert_svg(&svg);
        for text in ["amplitude θ (deg)", "sweep angle Λ (deg)", "U/U_L", "pitch amplitude", "no oscillation"] {
            assert!(svg.contains(text), "missing {text:?}");
        }
        // Viridis ends (the bar's bottom and top) and the grey of the null cells.
        assert!(svg.contains("#440154"), "no viridis low end");
        assert!(svg.contains("#C8C8C8"));
        assert!(svg.matches("<rect").count() > 13 * 21, "cells missing");
        assert!(svg.contains("width=\"900\"") && svg.contains("height=\"640\""));
    }

    #[test]
    fn curves_over_a_heat_map_are_lines_with_a_legend() {
        let path = temp_dir("heatmap-curves").join("map.svg");
        let hopf = Series {
            label: "hopf curve".into(),
            x: vec![0.0, 30.0, 60.0],
            y: vec![1.0, 1.0, 1.0],
            style: Style::Solid,
            colour: 1,
        };
        let fold = Series {
            label: "fold curve".into(),
            x: vec![10.0, 30.0, 50.0],
            y: vec![0.95, 1.5, 2.5],
            style: Style::Dashed,
            colour: 6,
        };
        heatmap(&sample(vec![hopf, fold]), &path).unwrap();
        let svg = read(&path);
        assert_svg(&svg);
        assert!(svg.contains("hopf curve") && svg.contains("fold curve"));
        assert!(svg.contains("<polyline") || svg.contains("<path"), "no line elements");
        // The hopf line in vermillion, the dashed fold in many black segments.
        assert!(svg.contains("#D55E00"));
        assert!(svg.matches("#000000").count() > 10);
    }

    #[test]
    fn bad_grids_are_errors_naming_the_path() {
        let path = temp_dir("heatmap-bad").join("map.svg");
        let mut map = sample(vec![]);
        map.z.pop();
        let e = heatmap(&map, &path).unwrap_err();
        assert!(e.contains(&path.display().to_string()) && e.contains("values"), "{e}");
        assert!(heatmap(&HeatMap::default(), &path).is_err());
    }

    #[test]
    fn edges_are_halfway_between_grid_values() {
        assert_eq!(edges(&[0.0, 1.0, 3.0]), [-0.5, 0.5, 2.0, 4.0]);
        assert_eq!(edges(&[2.0]), [1.9, 2.1]);
    }
}
