//! Line plots: flutter speed (m/s) against sweep angle (deg), LCO frequency ratio ω/ω_α against
//! U/U_L, pitch θ (deg) against non-dimensional time τ; and the solid or dashed lines of any chart.

use super::axes::Chart;
use super::data::PreparedSeries;
use super::{Figure, Geometry, Kind, Style, drawing_error, single};
use plotters::prelude::*;
use std::path::Path;

/// Writes `fig` as a line plot of 800×560 px to `path`: each series in its own [`Style`] (`Points` as
/// dots of 3 px radius), linear axes in the units of `fig`'s axis labels.
pub fn line_plot(fig: &Figure, path: &Path) -> Result<(), String> {
    single(fig, path, Kind::Line)
}

/// The lines of a `Solid`, `Dashed` or `SolidWithPoints` series, one per finite piece (points are drawn
/// by [`super::scatter::draw_points`]).
pub(super) fn draw_lines(chart: &mut Chart<'_, '_>, s: &PreparedSeries, g: &Geometry) -> Result<(), String> {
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
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::testing::*;
    use super::*;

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
}
