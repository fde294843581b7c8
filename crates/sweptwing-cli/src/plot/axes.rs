//! The frame of one chart: margins and title, both axes (labels, ticks with exact decimals and a true
//! minus sign, light grid lines), the plotting area's outline, and the order of the layers drawn in it
//! (marker lines, data, marker labels, legend). Axes are linear, in the data's units.

use super::data::Prepared;
use super::legend::LegendLayout;
use super::{Area, FONT, Figure, Geometry, Kind, S, SF, SI, drawing_error, line, markers, outline, scatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// A chart's coordinate system: data units on both axes, drawn on the SVG canvas.
pub(super) type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws `fig` (prepared as `data`) into `area`: title, axes, grid, markers, the series and the legend,
/// with the sizes of `g` (figure pixels).
pub(super) fn draw_figure(
    area: &Area<'_>,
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
        let (corner, legend_y_range) = layout.place(data, &fig.markers, (plot_w, plot_h));
        y_range = legend_y_range;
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

    markers::draw_lines(&mut chart, &fig.markers)?;
    for s in &data.series {
        line::draw_lines(&mut chart, s, g)?;
        scatter::draw_points(&mut chart, s, kind, g)?;
    }
    markers::draw_labels(&mut chart, &fig.markers, g)?;

    // Frame around the plotting area.
    let plot = chart.plotting_area().strip_coord_spec();
    let (w, h) = plot.dim_in_pixel();
    plot.draw(&outline((0, 0), (w as i32 - 1, h as i32 - 1), BLACK.stroke_width(S))).map_err(drawing_error)?;

    match legend {
        Some((layout, corner)) => layout.draw(&plot, data, corner, g),
        None => Ok(()),
    }
}

/// Tick values as plotters will place them, and the number of decimals that shows them all exactly.
pub(super) fn tick_decimals(range: (f64, f64), max_ticks: usize) -> usize {
    let ticks = RangedCoordf64::from(range.0..range.1).key_points(max_ticks);
    (0..=8)
        .find(|&d| {
            let scale = 10f64.powi(d as i32);
            ticks.iter().all(|&t| ((t * scale).round() - t * scale).abs() < 1e-6)
        })
        .unwrap_or(8)
}

pub(super) fn format_tick(v: f64, decimals: usize) -> String {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_exact_with_a_true_minus_sign() {
        assert_eq!(format_tick(-0.0001, 2), "0.00");
        assert_eq!(format_tick(-1.5, 1), "\u{2212}1.5");
        assert_eq!(tick_decimals((-0.05, 1.05), 9), 1);
    }
}
