//! Publication-style SVG figures: line plots, scatter plots (bifurcation diagrams) and grids of panels.
//!
//! Plain data in, one SVG file out. Every error is a `String` that names the output path. Non-finite
//! points are skipped (they break a line into separate pieces); a figure with no finite point at all is
//! an error. Axis ranges come from the data (and the markers) with 5 % padding on each side. Colours come
//! from the Okabe–Ito palette, which stays distinguishable under the common colour-vision deficiencies.
//!
//! | module | draws |
//! | --- | --- |
//! | [`line`] | line plots (flutter speed against sweep, LCO frequency, pitch time histories) and line pieces |
//! | [`scatter`] | scatter plots (bifurcation diagrams of Poincaré points) and point series |
//! | [`panels`] | grids of line-plot panels (one per sweep angle) in one SVG |
//! | [`heatmap`] | heat maps of a quantity over a grid (atlases), with a colour bar and lines over them |
//! | [`axes`] | the frame of one chart: title, axes, ticks, grid and the order of the layers |
//! | [`markers`] | dotted vertical marker lines with labels (jump and shift speeds) |
//! | [`legend`] | the legend box and the corner it goes in |
//! | [`data`] | the finite pieces of each series and the padded axis ranges |
//!
//! This file holds what every figure shares: the data types, the palette, the layout sizes and the
//! step that renders a drawing and writes it to a file.

mod axes;
mod data;
pub mod heatmap;
mod legend;
mod line;
mod markers;
mod panels;
mod scatter;

pub use heatmap::{atlas_map, heatmap};
pub use line::line_plot;
pub use panels::panels;
pub use scatter::scatter_plot;

use plotters::coord::Shift;
use plotters::prelude::*;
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
    /// A solid line through the points.
    #[default]
    Solid,
    /// A dashed line through the points (e.g. an unstable branch).
    Dashed,
    /// Dots only (measured or Poincaré points).
    Points,
    /// A line with a dot at every point (no caller in the CLI yet).
    #[allow(dead_code)]
    SolidWithPoints,
}

/// One data series, in the units of its figure's axes. `colour` indexes [`PALETTE`] (modulo its
/// length); an empty `label` keeps the series out of the legend.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    /// Legend entry; empty for none.
    pub label: String,
    /// Abscissae, in the x-axis units; a non-finite value (or y value) breaks the line.
    pub x: Vec<f64>,
    /// Ordinates, in the y-axis units, one per x value.
    pub y: Vec<f64>,
    pub style: Style,
    /// Index into [`PALETTE`].
    pub colour: usize,
}

/// A thin vertical dotted line at `x` (in x-axis units) with a small label near the top (e.g. a jump
/// speed).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Marker {
    /// Where the line stands, in x-axis units; a non-finite value draws nothing.
    pub x: f64,
    /// Text near the top of the line; empty for none.
    pub label: String,
}

/// One chart: the request every drawing function takes. The axis labels carry the units (e.g.
/// "flutter speed U (m/s)"); the axes themselves are linear in the data's units. An empty `title` draws
/// no title.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Figure {
    pub title: String,
    /// The x-axis label, with its unit (e.g. "sweep angle Λ (deg)").
    pub x_label: String,
    /// The y-axis label, with its unit (e.g. "flutter speed U (m/s)").
    pub y_label: String,
    /// Drawn in order (later series on top), each with a legend entry if labelled.
    pub series: Vec<Series>,
    /// Vertical marker lines, drawn under the data with their labels over it.
    pub markers: Vec<Marker>,
}

const SINGLE_SIZE: (u32, u32) = (800, 560);
const FONT: &str = "sans-serif";
/// plotters writes `font-size = size / 1.24` into the SVG; sizes below are in plotters' units.
const SVG_FONT_SCALE: f64 = 1.0 / 1.24;
/// Sub-pixel resolution: plotters rounds every coordinate to an integer, so the drawing is made on a
/// canvas `S` times the figure size and the SVG's `viewBox` scales it back (no visible staircase on
/// smooth curves). All pixel sizes of [`Geometry`] are figure pixels and get multiplied by `S`.
const S: u32 = 4;
const SI: i32 = S as i32;
const SF: f64 = S as f64;

/// The SVG drawing area a chart (or the whole figure) is drawn on, in canvas pixels.
type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// How `Points` series are drawn: as markers of [`Geometry::point_radius`] (line plots) or as 1 px dots,
/// one per figure pixel (scatter plots).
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

/// How a figure is named in an error: its title, else its axis labels.
fn describe(fig: &Figure) -> String {
    if fig.title.is_empty() { format!("'{}' vs '{}'", fig.y_label, fig.x_label) } else { format!("'{}'", fig.title) }
}

/// An error message that starts with the output path.
fn at(path: &Path, msg: impl std::fmt::Display) -> String {
    format!("{}: {msg}", path.display())
}

/// Writes `fig` as one chart of 800×560 px to `path` (line and scatter plots).
fn single(fig: &Figure, path: &Path, kind: Kind) -> Result<(), String> {
    let data = data::prepare(fig).map_err(|e| at(path, format!("figure {}: {e}", describe(fig))))?;
    save(path, SINGLE_SIZE, |root| axes::draw_figure(root, fig, &data, kind, &Geometry::SINGLE))
}

/// Renders a figure of `size` pixels and writes it to `path`; nothing is written when drawing fails.
fn save(path: &Path, size: (u32, u32), draw: impl FnOnce(&Area<'_>) -> Result<(), String>) -> Result<(), String> {
    let svg = render(size, draw).map_err(|e| at(path, e))?;
    std::fs::write(path, svg).map_err(|e| at(path, format!("cannot write the SVG file: {e}")))
}

/// Renders into an in-memory SVG document (the file is written only once the drawing succeeded), on a
/// canvas [`S`] times `size` shown at `size`.
fn render(size: (u32, u32), draw: impl FnOnce(&Area<'_>) -> Result<(), String>) -> Result<String, String> {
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

/// The outline of a rectangle as a closed path (the SVG backend ignores a rectangle's stroke width).
fn outline(a: (i32, i32), b: (i32, i32), style: ShapeStyle) -> PathElement<(i32, i32)> {
    PathElement::new(vec![a, (b.0, a.1), b, (a.0, b.1), a], style)
}

/// Estimated rendered width of `text` in a sans-serif font of `size` (plotters units).
fn text_width(text: &str, size: f64) -> f64 {
    0.58 * Geometry::px(size) * text.chars().count() as f64
}

/// Shared pieces of the tests: sample figures and checks of the written SVG.
#[cfg(test)]
mod testing {
    use super::{Figure, Marker, Series, Style};
    use std::path::{Path, PathBuf};

    pub fn temp_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("sweptwing-plot-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// LCO amplitude (deg) against U/U_L: a rising stable and a falling unstable branch, one marker.
    pub fn sample_figure() -> Figure {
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

    /// Phase portraits (θ against dθ/dτ) at Λ = 0°, 15°, 30°, 45°, three speeds each (the middle one
    /// dashed): `orbit(sweep_deg, speed_ratio, t)` gives the point at phase `t` of `points` per orbit.
    pub fn phase_portraits(points: usize, y_label: &str, orbit: impl Fn(f64, f64, f64) -> (f64, f64)) -> Vec<Figure> {
        [0, 15, 30, 45]
            .iter()
            .map(|&sweep| Figure {
                title: format!("Λ = {sweep}°"),
                x_label: "θ (deg)".into(),
                y_label: y_label.into(),
                series: [0.9, 1.0, 1.1]
                    .iter()
                    .enumerate()
                    .map(|(k, &r)| {
                        let t = (0..=points).map(|i| i as f64 * std::f64::consts::TAU / points as f64);
                        let (x, y) = t.map(|t| orbit(sweep as f64, r, t)).unzip();
                        Series {
                            label: format!("U/U_L = {r}"),
                            x,
                            y,
                            style: if k == 1 { Style::Dashed } else { Style::Solid },
                            colour: k,
                        }
                    })
                    .collect(),
                markers: vec![],
            })
            .collect()
    }

    /// A bifurcation diagram without title: Poincaré points (`y_label` against U/U_L) in palette
    /// colour `colour`, with a flutter-speed marker U_F at 0.9.
    pub fn bifurcation(x: Vec<f64>, y: Vec<f64>, y_label: &str, colour: usize) -> Figure {
        Figure {
            title: String::new(),
            x_label: "U/U_L".into(),
            y_label: y_label.into(),
            series: vec![Series { label: "Poincaré points".into(), x, y, style: Style::Points, colour }],
            markers: vec![Marker { x: 0.9, label: "U_F".into() }],
        }
    }

    pub fn read(path: &Path) -> String {
        std::fs::read_to_string(path).unwrap()
    }

    pub fn assert_svg(svg: &str) {
        assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(80)]);
        assert!(svg.trim_end().ends_with("</svg>"));
        assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count());
    }
}

#[cfg(test)]
mod tests {
    use super::testing::*;
    use super::*;
    use std::path::PathBuf;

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
        let figs = phase_portraits(300, "dθ/dτ (deg)", |sweep, r, t| {
            ((5.0 + sweep / 10.0) * r * t.cos(), 12.0 * r * (t.sin() + 0.2 * (3.0 * t).sin()))
        });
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
        scatter_plot(&bifurcation(x, y, "α at θ̇ = 0 (deg)", 0), &dir.join("sample_scatter.svg")).unwrap();
    }
}
