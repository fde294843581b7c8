//! The case a computation runs on: a loaded case with the front ends' common overrides.

use super::schema::{Column, Kind::*, Record, Value, col};
use crate::case::{Case, LiftSlope, PRESETS};
use std::string::String;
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
        "goland" => "the Goland (1945) wing, dimensional, linear, 2π strip theory",
        "hale-patil-2001" => "Patil, Hodges & Cesnik (2001) HALE wing at 20 km, dimensional, linear, 2π strip theory",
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

/// A case's two forms (`case show NAME --derived`): the dimensional inputs and every value they
/// determine, or the nondimensional values alone when the case has no dimensional table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DerivedRecord {
    /// The case.
    pub case: Case,
}

impl DerivedRecord {
    /// (quantity, symbol, value, unit, what) rows.
    fn entries(&self) -> Vec<(&'static str, &'static str, Option<f64>, &'static str, &'static str)> {
        let c = &self.case;
        let s = &c.section;
        let mut rows = Vec::new();
        let derived = c.derived();
        if let Some(d) = c.wing.dimensional {
            rows.extend([
                ("semi_span_m", "l", Some(d.semi_span_m), "m", "input: semi-span along the elastic axis"),
                ("chord_m", "c", Some(d.chord_m), "m", "input: chord normal to the elastic axis"),
                ("elastic_axis", "x_ea", Some(d.elastic_axis), "", "input: chord fraction from the leading edge"),
                (
                    "centre_of_gravity",
                    "x_cg",
                    Some(d.centre_of_gravity),
                    "",
                    "input: chord fraction from the leading edge",
                ),
                ("mass_per_length_kg_m", "m", Some(d.mass_per_length_kg_m), "kg/m", "input: mass per length"),
                (
                    "inertia_per_length_kg_m",
                    "I_α",
                    Some(d.inertia_per_length_kg_m),
                    "kg·m",
                    "input: pitch inertia about the EA",
                ),
                ("ei_n_m2", "EI", Some(d.ei_n_m2), "N·m²", "input: bending stiffness"),
                ("gj_n_m2", "GJ", Some(d.gj_n_m2), "N·m²", "input: torsional stiffness"),
                ("air_density_kg_m3", "ρ", Some(d.air_density_kg_m3), "kg/m³", "input: air density"),
            ]);
        }
        let how = |dim: &'static str, nondim: &'static str| if derived.is_some() { dim } else { nondim };
        rows.extend([
            ("mu", "μ", Some(s.mu), "", how("m/(π ρ b²)", "mass ratio (given)")),
            ("a", "a", Some(s.a), "b", how("2 x_ea − 1", "elastic axis (given)")),
            ("x_alpha", "x_α", Some(s.x_alpha), "b", how("2 (x_cg − x_ea)", "centre of mass (given)")),
            ("r_alpha", "r_α", Some(s.r_alpha), "b", how("√(I_α/(m b²))", "radius of gyration (given)")),
            ("omega_ratio", "ω̄", Some(s.omega_ratio), "", how("ω_h/ω_α", "frequency ratio (given)")),
            ("span_ratio", "l/b", Some(c.wing.span_ratio), "", how("l/b", "span ratio (given)")),
            ("semichord_m", "b", derived.map(|d| d.semichord_m), "m", "c/2"),
            ("omega_h_rad_s", "ω_h", derived.map(|d| d.omega_h_rad_s), "rad/s", "√(c1 EI/(c3 m l⁴))"),
            ("omega_h_hz", "f_h", derived.map(|d| d.omega_h_rad_s / (2.0 * core::f64::consts::PI)), "Hz", "ω_h/(2π)"),
            ("omega_alpha_rad_s", "ω_α", derived.map(|d| d.omega_alpha_rad_s), "rad/s", "√(c2 GJ/(c4 I_α l²))"),
            (
                "omega_alpha_hz",
                "f_α",
                derived.map(|d| d.omega_alpha_rad_s / (2.0 * core::f64::consts::PI)),
                "Hz",
                "ω_α/(2π)",
            ),
            ("b_omega_alpha", "b ω_α", c.reference.b_omega_alpha, "m/s", how("b ω_α", "reference speed (given)")),
        ]);
        rows
    }
}

impl Record for DerivedRecord {
    const COLUMNS: &'static [Column] = &[
        col("quantity", "", Text, "the name (a TOML key's last part where it is one)"),
        col("symbol", "", Text, "its symbol (MODEL.md §1)"),
        col("value", "", OptFloat, "its value (null where the case has no dimensional reference)"),
        col("unit", "", Text, "its unit (b: semichords)"),
        col("formula", "", Text, "how it is derived, or what it is"),
    ];
    fn rows(&self) -> Vec<Vec<Value>> {
        self.entries()
            .into_iter()
            .map(|(q, sym, v, unit, what)| {
                vec![Value::text(q), Value::text(sym), Value::opt(v), Value::text(unit), Value::text(what)]
            })
            .collect()
    }
    fn notes(&self) -> Vec<String> {
        if self.case.wing.dimensional.is_some() {
            vec!["the case is dimensional: [wing.dimensional] determines μ, a, x_α, r_α, ω̄, l/b and b ω_α".into()]
        } else {
            vec!["no dimensional reference: the case has no [wing.dimensional] table (values as given)".into()]
        }
    }
}

/// The conversion of `case` between its dimensional and nondimensional forms.
pub fn derived(case: &Case) -> DerivedRecord {
    DerivedRecord { case: *case }
}
