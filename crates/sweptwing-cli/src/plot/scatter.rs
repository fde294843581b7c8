//! Scatter plots: bifurcation diagrams, the Poincaré points of θ (deg) against U/U_L; and the points of
//! any chart.

use super::axes::Chart;
use super::data::PreparedSeries;
use super::{Figure, Geometry, Kind, S, SI, Style, drawing_error, single};
use plotters::prelude::*;
use std::collections::HashSet;
use std::path::Path;

/// Writes `fig` as a scatter plot of 800×560 px to `path`: `Points` series are drawn as 1 px dots
/// (one per pixel, however many points fall on it), other styles as in [`super::line_plot`]; linear
/// axes in the units of `fig`'s axis labels.
pub fn scatter_plot(fig: &Figure, path: &Path) -> Result<(), String> {
    single(fig, path, Kind::Scatter)
}

/// The points of a `Points` or `SolidWithPoints` series: 1 px dots, one per figure pixel, for a
/// `Points` series of a scatter plot, else dots of [`Geometry::point_radius`].
pub(super) fn draw_points(
    chart: &mut Chart<'_, '_>,
    s: &PreparedSeries,
    kind: Kind,
    g: &Geometry,
) -> Result<(), String> {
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

#[cfg(test)]
mod tests {
    use super::super::testing::*;
    use super::*;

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
        scatter_plot(&bifurcation(x, y, "α (deg)", 2), &path).unwrap();
        let svg = read(&path);
        assert_svg(&svg);
        assert!(svg.contains("Poincaré points") && svg.contains("α (deg)") && svg.contains("U_F"));
        let dots = svg.matches(&format!("r=\"{S}\"")).count();
        assert!(dots > 50 && dots < 2000, "{dots} dots");
    }
}
