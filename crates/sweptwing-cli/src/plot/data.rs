//! What gets drawn of a [`Figure`]: each series reduced to its finite points (line styles keep the pieces
//! between non-finite points), in its palette colour, and the axis ranges (data units) with 5 % padding.

use super::{Figure, PALETTE, Style};
use plotters::style::RGBColor;

/// A figure's finite data and its axis ranges, in the data's units.
pub(super) struct Prepared {
    pub series: Vec<PreparedSeries>,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
}

/// One series' finite points, split into the pieces a line is drawn through.
pub(super) struct PreparedSeries {
    pub label: String,
    pub style: Style,
    pub colour: RGBColor,
    pub pieces: Vec<Vec<(f64, f64)>>,
}

/// The finite data of `fig` and its ranges (widened to take in the markers); an error when no point
/// is finite or a series has fewer y than x values (or more).
pub(super) fn prepare(fig: &Figure) -> Result<Prepared, String> {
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

#[cfg(test)]
mod tests {
    use super::super::testing::*;
    use super::super::{Series, line_plot, scatter_plot};
    use super::*;

    #[test]
    fn ranges_are_padded_by_five_percent() {
        assert_eq!(padded(0.0, 10.0).unwrap(), (-0.5, 10.5));
        let (lo, hi) = padded(2.0, 2.0).unwrap();
        assert!(lo < 2.0 && hi > 2.0);
        assert!(padded(-f64::MAX, f64::MAX).is_err());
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
}
