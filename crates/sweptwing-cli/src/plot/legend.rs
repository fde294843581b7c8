//! The legend: a white box with a grey outline holding a short sample of each labelled series' line,
//! dashes or dot and its label, in the corner of the plotting area that covers the fewest data points
//! (or above the data, the y range grown to make room).

use super::data::{Prepared, PreparedSeries};
use super::markers::label_right;
use super::{Area, FONT, Geometry, Marker, S, SI, Style, drawing_error, outline, text_width};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Size of the legend box (pixels) and of its rows.
pub(super) struct LegendLayout {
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
    pub(super) fn new(data: &Prepared, g: &Geometry) -> Option<LegendLayout> {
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

    /// Picks the corner (0 upper right, 1 upper left, 2 lower right, 3 lower left) of a plotting area of
    /// `w`×`h` canvas pixels that covers the fewest data points, and returns it with the y range to draw.
    /// When every corner covers data, the y range grows upwards to make room for the legend above the
    /// data (unless that would take more than 40 % of the height).
    pub(super) fn place(&self, data: &Prepared, markers: &[Marker], (w, h): (f64, f64)) -> (usize, (f64, f64)) {
        let (x_range, y_range) = (data.x_range, data.y_range);
        let (fx, fy) = (self.box_w as f64 / w, self.box_h as f64 / h);
        let (ix, iy) = (LEGEND_INSET as f64 / w, LEGEND_INSET as f64 / h);
        // Corner boxes in normalised coordinates (0..1, y downwards), with a little clearance.
        let boxes = [(1.0 - ix - fx, iy), (ix, iy), (1.0 - ix - fx, 1.0 - iy - fy), (ix, 1.0 - iy - fy)]
            .map(|(u, v)| (u - 0.02, v - 0.02, u + fx + 0.02, v + fy + 0.02));
        let inside = |b: &(f64, f64, f64, f64), (u, v): (f64, f64)| u >= b.0 && u <= b.2 && v >= b.1 && v <= b.3;
        let count = |b: &(f64, f64, f64, f64)| -> usize {
            data.series.iter().map(|s| sample_points(s, x_range, y_range).filter(|&p| inside(b, p)).count()).sum()
        };
        // Marker lines and their labels (at the top) count as much as a whole line of data.
        let marker_hits = |b: &(f64, f64, f64, f64)| -> usize {
            markers
                .iter()
                .filter(|m| m.x.is_finite())
                .map(|m| {
                    let u = (m.x - x_range.0) / (x_range.1 - x_range.0);
                    let label_u = if label_right(m.x, x_range) { u + 0.05 } else { u - 0.05 };
                    let line = (0..=20).filter(|&k| inside(b, (u, k as f64 / 20.0))).count();
                    line + if inside(b, (label_u, 0.03)) && !m.label.is_empty() { 20 } else { 0 }
                })
                .sum()
        };
        let data_hits: Vec<usize> = boxes.iter().map(count).collect();
        let total = |i: usize| data_hits[i] * 4 + marker_hits(&boxes[i]);
        let best = (0..4).min_by_key(|&i| (total(i), i)).unwrap_or(0);
        if data_hits[best] == 0 {
            return (best, y_range);
        }
        let f = fy + 2.0 * iy + 0.02;
        if f > 0.4 {
            return (best, y_range);
        }
        let (y0, y1) = y_range;
        let corner = if marker_hits(&boxes[1]) < marker_hits(&boxes[0]) { 1 } else { 0 };
        (corner, (y0, (y1 - f * y0) / (1.0 - f)))
    }

    /// Draws the legend box in `corner` (as numbered by [`LegendLayout::place`]) of the plotting area.
    pub(super) fn draw(&self, plot: &Area<'_>, data: &Prepared, corner: usize, g: &Geometry) -> Result<(), String> {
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
    use super::super::data::prepare;
    use super::super::testing::*;
    use super::super::{Figure, SF, Series};
    use super::*;

    #[test]
    fn legend_avoids_data_or_makes_room_above_it() {
        let g = &Geometry::SINGLE.scaled();
        // A rising line leaves the upper left and lower right free: the legend takes the lower right.
        let line = prepare(&sample_figure()).unwrap();
        let layout = LegendLayout::new(&line, g).unwrap();
        let (crossing, y_range) = layout.place(&line, &[], (700.0 * SF, 450.0 * SF));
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
        let (corner, y_range) = layout.place(&orbit, &[], (700.0 * SF, 450.0 * SF));
        assert!(corner < 2 && y_range.0 == orbit.y_range.0 && y_range.1 > orbit.y_range.1, "{y_range:?}");
    }
}
