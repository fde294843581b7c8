//! Markers: thin dotted grey vertical lines at a speed (x-axis units, e.g. a jump or shift U/U_L)
//! across the whole plotting area, each with a small label near the top.

use super::axes::Chart;
use super::{FONT, Geometry, Marker, S, SF, SI, drawing_error, text_width};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

const MARKER_GREY: RGBColor = RGBColor(0x55, 0x55, 0x55);

/// The markers' thin dotted vertical lines, across the chart's y range (drawn under the data).
pub(super) fn draw_lines(chart: &mut Chart<'_, '_>, markers: &[Marker]) -> Result<(), String> {
    let y = chart.y_range();
    for m in markers.iter().filter(|m| m.x.is_finite()) {
        chart
            .draw_series(DashedLineSeries::new(
                [(m.x, y.start), (m.x, y.end)],
                2 * S,
                3 * S,
                MARKER_GREY.stroke_width(S),
            ))
            .map_err(drawing_error)?;
    }
    Ok(())
}

/// The markers' labels, near the top of their lines (drawn over the data).
pub(super) fn draw_labels(chart: &mut Chart<'_, '_>, markers: &[Marker], g: &Geometry) -> Result<(), String> {
    let x = chart.x_range();
    let x_range = (x.start, x.end);
    let y1 = chart.y_range().end;
    let line_h = Geometry::px(g.marker) * 1.25;
    for (i, m) in markers.iter().filter(|m| m.x.is_finite()).enumerate() {
        if m.label.is_empty() {
            continue;
        }
        // Labels of neighbouring markers alternate between two rows; near the right edge they go left.
        let (dx, anchor) = if label_right(m.x, x_range) { (4 * SI, HPos::Left) } else { (-4 * SI, HPos::Right) };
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

/// Whether a marker's label goes right of its line (else left, near the right edge).
pub(super) fn label_right(x: f64, (x0, x1): (f64, f64)) -> bool {
    (x - x0) / (x1 - x0) < 0.8
}
