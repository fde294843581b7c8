//! Grids of line-plot panels in one SVG: LCO frequency ω/ω_α against U/U_L, or phase portraits
//! (dθ/dτ against θ, deg), one panel per sweep angle.

use super::axes::draw_figure;
use super::{Figure, Geometry, Kind, at, data, describe, save};
use std::path::Path;

const PANEL_SIZE: (u32, u32) = (560, 420);

/// Writes `figs` as a grid of line-plot panels, `cols` per row (560×420 px each), into one SVG at
/// `path`; each panel has its own linear axes in the units of its figure's axis labels.
pub fn panels(figs: &[Figure], cols: usize, path: &Path) -> Result<(), String> {
    if figs.is_empty() {
        return Err(at(path, "no panels to draw"));
    }
    if cols == 0 {
        return Err(at(path, "panels need at least one column"));
    }
    let prepared = figs
        .iter()
        .enumerate()
        .map(|(i, f)| data::prepare(f).map_err(|e| at(path, format!("panel {} ({}): {e}", i + 1, describe(f)))))
        .collect::<Result<Vec<_>, _>>()?;
    let cols = cols.min(figs.len());
    let rows = figs.len().div_ceil(cols);
    let (w, h) = PANEL_SIZE;
    save(path, (w * cols as u32, h * rows as u32), |root| {
        let areas = root.split_evenly((rows, cols));
        for ((fig, data), area) in figs.iter().zip(&prepared).zip(&areas) {
            draw_figure(area, fig, data, Kind::Line, &Geometry::PANEL)?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::super::testing::*;
    use super::*;

    #[test]
    fn panels_draw_a_grid_of_subplots() {
        let path = temp_dir("panels").join("phase.svg");
        let figs = phase_portraits(200, "dθ/dτ", |_, r, t| (r * t.cos(), 2.0 * r * t.sin()));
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
}
