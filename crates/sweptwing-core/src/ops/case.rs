//! The case a computation runs on: a loaded case with the front ends' common overrides.

use super::schema::{Column, Kind::*, Record, Value, col};
use crate::case::{Case, LiftSlope, PRESETS};
use std::vec;
use std::vec::Vec;

/// The overrides every computing command and function takes (`--sweep-deg`, `--lift-slope`;
/// Python `sweep_deg=`, `lift_slope=`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Overrides {
    /// Sweep angle Λ of the elastic axis, degrees.
    pub sweep_deg: Option<f64>,
    /// Lift-slope model.
    pub lift_slope: Option<LiftSlope>,
    /// Bending and torsion modes (N, M).
    pub modes: Option<(u8, u8)>,
}

/// `case` with `overrides` applied, validated.
pub fn prepare(mut case: Case, overrides: &Overrides) -> crate::Result<Case> {
    if let Some(s) = overrides.sweep_deg {
        case.wing.sweep_deg = s;
    }
    if let Some(l) = overrides.lift_slope {
        case.aero.lift_slope = l;
    }
    if let Some((n, m)) = overrides.modes {
        case.wing.bending_modes = n;
        case.wing.torsion_modes = m;
    }
    case.validate()?;
    Ok(case)
}

/// What each built-in case is.
pub fn preset_description(name: &str) -> &'static str {
    match name {
        "eken-kaya-2015" => "Eken & Kaya (2015) Table 1 swept cantilever wing",
        "lee-1997" => "Lee, Gong & Wong (1997) two-dimensional typical section",
        "lee-1997-freeplay" => "the lee-1997 section with ±0.25° pitch freeplay (Price, Alighanbari & Lee 1995)",
        _ => "",
    }
}

/// The built-in cases.
#[derive(Debug, Clone, PartialEq)]
pub struct PresetsRecord {
    /// (name, case).
    pub cases: Vec<(&'static str, Case)>,
}

impl Record for PresetsRecord {
    const COLUMNS: &'static [Column] = &[
        col("name", "", Text, "the preset's name (--case NAME)"),
        col("modes", "", Text, "mode shapes: cantilever or section"),
        col("sweep_deg", "deg", Float, "sweep angle Λ"),
        col("lift_slope", "", Text, "lift-slope model"),
        col("description", "", Text, "what the case is"),
    ];
    fn rows(&self) -> Vec<Vec<Value>> {
        self.cases
            .iter()
            .map(|(name, c)| {
                vec![
                    Value::text(name),
                    Value::string(c.wing.modes.to_string()),
                    Value::float(c.wing.sweep_deg),
                    Value::string(c.aero.lift_slope.to_string()),
                    Value::text(preset_description(name)),
                ]
            })
            .collect()
    }
}

/// The built-in cases, in [`PRESETS`] order.
pub fn presets() -> PresetsRecord {
    PresetsRecord { cases: PRESETS.iter().filter_map(|n| Case::preset(n).map(|c| (*n, c))).collect() }
}
