//! The case's fields, stated once: TOML key, Python keyword, unit, range and meaning.
//!
//! [`FIELDS`] is the one registry of the case. [`Case::validate`] checks every range from it,
//! [`Case::set`] and [`Case::get`] find fields through it, and the Python package builds its
//! keyword table (`Case(mu=...)`, `case.replace(...)`, `to_dict()`) and checks its stub
//! against it. A new field is added here, once.

use crate::case::*;
use crate::error::Error;

/// What a field holds and how it is checked.
#[derive(Clone, Copy)]
pub enum Kind {
    /// A number with its range; `low_open`/`high_open` exclude the bound itself.
    Number {
        /// Reads the field.
        get: fn(&Case) -> f64,
        /// Writes the field.
        set: fn(&mut Case, f64),
        /// Lowest allowed value.
        min: f64,
        /// Highest allowed value.
        max: f64,
        /// Whether `min` itself is excluded.
        low_open: bool,
        /// Whether `max` itself is excluded.
        high_open: bool,
        /// The range in words, for the error message (the numbers are the bounds').
        allowed: &'static str,
    },
    /// `"2pi"`, `"3d"` or a number per radian within the lift-slope range.
    LiftSlope,
    /// One of a few words (`wing.modes`, the springs' `kind`).
    Choice {
        /// Reads the field's word.
        get: fn(&Case) -> &'static str,
        /// Writes the field from its word; `false` for a word not among the choices.
        set: fn(&mut Case, &str) -> bool,
        /// The choices in words, for the error message.
        choices: &'static str,
    },
    /// b ω_α in m/s, or none.
    Reference,
    /// A whole number within `min..=max` (the mode counts).
    Count {
        /// Reads the field.
        get: fn(&Case) -> u8,
        /// Writes the field.
        set: fn(&mut Case, u8),
        /// Lowest allowed value.
        min: u8,
        /// Highest allowed value.
        max: u8,
        /// The range in words.
        allowed: &'static str,
    },
}

/// One field of a case.
#[derive(Clone, Copy)]
pub struct Field {
    /// TOML key, `table.key`.
    pub key: &'static str,
    /// Python keyword: the key's last part, prefixed by the degree of freedom in a spring law's
    /// table (`springs.pitch.kind` is `pitch_kind`); unambiguous.
    pub keyword: &'static str,
    /// Unit (`""` for pure numbers).
    pub unit: &'static str,
    /// What it is.
    pub doc: &'static str,
    /// What it holds and its range.
    pub kind: Kind,
}

impl Field {
    /// Checks a number against the field's range; the error names the field.
    pub fn check(&self, v: f64) -> Result<(), Error> {
        match self.kind {
            Kind::Number { min, max, low_open, high_open, allowed, .. } => {
                let low = if low_open { v > min } else { v >= min };
                let high = if high_open { v < max } else { v <= max };
                if v.is_finite() && low && high {
                    Ok(())
                } else {
                    Err(Error::InvalidField { field: self.key, value: v, allowed })
                }
            }
            Kind::LiftSlope => {
                if v.is_finite() && v > 0.0 && v <= MAX_LIFT_SLOPE {
                    Ok(())
                } else {
                    Err(Error::InvalidField { field: self.key, value: v, allowed: LIFT_SLOPE_RANGE })
                }
            }
            Kind::Reference => {
                if v.is_finite() && v > 0.0 && v <= MAX_REFERENCE_SPEED {
                    Ok(())
                } else {
                    Err(Error::InvalidField { field: self.key, value: v, allowed: REFERENCE_RANGE })
                }
            }
            Kind::Choice { .. } => Ok(()),
            Kind::Count { min, max, allowed, .. } => {
                if v.is_finite() && libm::trunc(v) == v && v >= f64::from(min) && v <= f64::from(max) {
                    Ok(())
                } else {
                    Err(Error::InvalidField { field: self.key, value: v, allowed })
                }
            }
        }
    }

    /// What the field holds and its range, in words (`must be within ...`).
    pub fn allowed(&self) -> &'static str {
        match self.kind {
            Kind::Number { allowed, .. } | Kind::Count { allowed, .. } => allowed,
            Kind::LiftSlope => LIFT_SLOPE_RANGE,
            Kind::Reference => REFERENCE_RANGE,
            Kind::Choice { choices, .. } => choices,
        }
    }

    /// Whether the field is an input of `[wing.dimensional]` (it needs the table).
    pub fn is_dimensional(&self) -> bool {
        self.key.starts_with("wing.dimensional.")
    }

    /// Whether the field is a plain number ([`Case::set`] and sweeps take it).
    pub fn is_number(&self) -> bool {
        matches!(self.kind, Kind::Number { .. } | Kind::LiftSlope)
    }
}

/// The springs' kinds in words.
const SPRING_KINDS: &str = "must be 'cubic', 'polynomial' or 'piecewise'";

/// The range of a lift slope given as a number.
pub const LIFT_SLOPE_RANGE: &str = "must be within 0 < lift_slope <= 4 pi per rad";
/// The mode counts' range in words (the bound is [`crate::modes::MAX_MODES`]).
const MODE_COUNT_RANGE: &str = "must be a whole number from 1 to 4";
const REFERENCE_RANGE: &str = "must be within 0 < b_omega_alpha <= 1e4 m/s";

macro_rules! number {
    ($key:literal, $kw:literal, $unit:literal, $doc:literal, $($path:ident).+, [$min:expr, $max:expr], $lo:literal, $hi:literal, $allowed:literal) => {
        Field {
            key: $key,
            keyword: $kw,
            unit: $unit,
            doc: $doc,
            kind: Kind::Number {
                get: |c| c.$($path).+,
                set: |c, v| c.$($path).+ = v,
                min: $min,
                max: $max,
                low_open: $lo,
                high_open: $hi,
                allowed: $allowed,
            },
        }
    };
}

/// A `[wing.dimensional]` input, open at 0 (every one is positive): NaN without the table, whose
/// absence [`Case::get`] and [`Case::set`] report.
macro_rules! dimensional {
    ($name:ident, $unit:literal, $doc:literal, $min:expr, $max:expr, $hi:literal, $allowed:literal) => {
        Field {
            key: concat!("wing.dimensional.", stringify!($name)),
            keyword: stringify!($name),
            unit: $unit,
            doc: $doc,
            kind: Kind::Number {
                get: |c| c.wing.dimensional.map_or(f64::NAN, |d| d.$name),
                set: |c, v| {
                    if let Some(d) = c.wing.dimensional.as_mut() {
                        d.$name = v;
                    }
                },
                min: $min,
                max: $max,
                low_open: true,
                high_open: $hi,
                allowed: $allowed,
            },
        }
    };
}

/// Every field of a case, in the order of the TOML tables.
pub const FIELDS: [Field; 47] = [
    number!(
        "section.mu",
        "mu",
        "",
        "mass ratio m/(π ρ b²)",
        section.mu,
        [MIN_MASS_RATIO, MAX_MASS_RATIO],
        false,
        false,
        "must be within 0.01 <= mu <= 1e5"
    ),
    number!(
        "section.a",
        "a",
        "b",
        "elastic axis behind mid-chord, semichords",
        section.a,
        [-MAX_ELASTIC_AXIS, MAX_ELASTIC_AXIS],
        false,
        false,
        "must be within the chord, -1 <= a <= 1"
    ),
    number!(
        "section.x_alpha",
        "x_alpha",
        "b",
        "centre of mass behind the elastic axis, semichords",
        section.x_alpha,
        [-MAX_CENTRE_OF_MASS, MAX_CENTRE_OF_MASS],
        false,
        false,
        "must be finite with |x_alpha| <= 2 semichords"
    ),
    number!(
        "section.r_alpha",
        "r_alpha",
        "b",
        "radius of gyration about the elastic axis, semichords",
        section.r_alpha,
        [MIN_RADIUS_OF_GYRATION, MAX_RADIUS_OF_GYRATION],
        false,
        false,
        "must be within 0.01 <= r_alpha <= 5 semichords"
    ),
    number!(
        "section.omega_ratio",
        "omega_ratio",
        "",
        "plunge to pitch frequency ratio ω_h/ω_α",
        section.omega_ratio,
        [MIN_FREQUENCY_RATIO, MAX_FREQUENCY_RATIO],
        false,
        false,
        "must be within 0.001 <= omega_ratio <= 100"
    ),
    number!(
        "section.zeta_xi",
        "zeta_xi",
        "",
        "viscous damping ratio in plunge",
        section.zeta_xi,
        [0.0, MAX_DAMPING_RATIO],
        false,
        false,
        "must be within 0 <= zeta_xi <= 10"
    ),
    number!(
        "section.zeta_alpha",
        "zeta_alpha",
        "",
        "viscous damping ratio in pitch",
        section.zeta_alpha,
        [0.0, MAX_DAMPING_RATIO],
        false,
        false,
        "must be within 0 <= zeta_alpha <= 10"
    ),
    number!(
        "springs.beta_xi",
        "beta_xi",
        "",
        "linear plunge stiffness factor β_ξ",
        springs.beta_xi,
        [MIN_LINEAR_STIFFNESS, MAX_LINEAR_STIFFNESS],
        false,
        false,
        "must be within 0.001 <= beta <= 1e8 (a factor on the spring that sets the frequency)"
    ),
    number!(
        "springs.gamma_xi",
        "gamma_xi",
        "",
        "cubic plunge stiffness γ_ξ",
        springs.gamma_xi,
        [-MAX_CUBIC_STIFFNESS, MAX_CUBIC_STIFFNESS],
        false,
        false,
        "must be finite with |gamma| <= 1e12"
    ),
    number!(
        "springs.beta_alpha",
        "beta_alpha",
        "",
        "linear pitch stiffness factor β_α",
        springs.beta_alpha,
        [MIN_LINEAR_STIFFNESS, MAX_LINEAR_STIFFNESS],
        false,
        false,
        "must be within 0.001 <= beta <= 1e8 (a factor on the spring that sets the frequency)"
    ),
    number!(
        "springs.gamma_alpha",
        "gamma_alpha",
        "",
        "cubic pitch stiffness γ_α",
        springs.gamma_alpha,
        [-MAX_CUBIC_STIFFNESS, MAX_CUBIC_STIFFNESS],
        false,
        false,
        "must be finite with |gamma| <= 1e12"
    ),
    Field {
        key: "springs.pitch.kind",
        keyword: "pitch_kind",
        unit: "",
        doc: "pitch restoring law: cubic, polynomial or piecewise",
        kind: Kind::Choice {
            get: |c| c.springs.pitch.kind.as_str(),
            set: |c, w| SpringKind::parse(w).map(|k| c.springs.pitch.kind = k).is_some(),
            choices: SPRING_KINDS,
        },
    },
    number!(
        "springs.pitch.gamma5",
        "pitch_gamma5",
        "",
        "quintic pitch stiffness γ₅ (polynomial law)",
        springs.pitch.gamma5,
        [-MAX_QUINTIC_STIFFNESS, MAX_QUINTIC_STIFFNESS],
        false,
        false,
        "must be finite with |gamma5| <= 1e12"
    ),
    number!(
        "springs.pitch.gap_start_deg",
        "pitch_gap_start_deg",
        "deg",
        "start α_f of the pitch gap (piecewise law)",
        springs.pitch.gap_start,
        [-MAX_GAP_DEG, MAX_GAP_DEG],
        false,
        false,
        "must be finite with |gap_start_deg| <= 45"
    ),
    number!(
        "springs.pitch.gap_width_deg",
        "pitch_gap_width_deg",
        "deg",
        "width δ of the pitch gap (piecewise law)",
        springs.pitch.gap_width,
        [0.0, MAX_GAP_DEG],
        false,
        false,
        "must be within 0 <= gap_width_deg <= 45"
    ),
    number!(
        "springs.pitch.inner_ratio",
        "pitch_inner_ratio",
        "",
        "stiffness ratio M inside the pitch gap: 0 freeplay, 0 < M < 1 bilinear (piecewise law)",
        springs.pitch.inner_ratio,
        [0.0, MAX_INNER_RATIO],
        false,
        false,
        "must be within 0 <= inner_ratio <= 1000"
    ),
    number!(
        "springs.pitch.preload_deg",
        "pitch_preload_deg",
        "deg",
        "pitch preload M₀ as a deflection of the outer spring (piecewise law)",
        springs.pitch.preload,
        [-MAX_GAP_DEG, MAX_GAP_DEG],
        false,
        false,
        "must be finite with |preload_deg| <= 45"
    ),
    Field {
        key: "springs.plunge.kind",
        keyword: "plunge_kind",
        unit: "",
        doc: "plunge restoring law: cubic, polynomial or piecewise",
        kind: Kind::Choice {
            get: |c| c.springs.plunge.kind.as_str(),
            set: |c, w| SpringKind::parse(w).map(|k| c.springs.plunge.kind = k).is_some(),
            choices: SPRING_KINDS,
        },
    },
    number!(
        "springs.plunge.gamma5",
        "plunge_gamma5",
        "",
        "quintic plunge stiffness γ₅ (polynomial law)",
        springs.plunge.gamma5,
        [-MAX_QUINTIC_STIFFNESS, MAX_QUINTIC_STIFFNESS],
        false,
        false,
        "must be finite with |gamma5| <= 1e12"
    ),
    number!(
        "springs.plunge.gap_start",
        "plunge_gap_start",
        "b",
        "start of the plunge gap (piecewise law)",
        springs.plunge.gap_start,
        [-MAX_GAP_SEMICHORDS, MAX_GAP_SEMICHORDS],
        false,
        false,
        "must be finite with |gap_start| <= 10 semichords"
    ),
    number!(
        "springs.plunge.gap_width",
        "plunge_gap_width",
        "b",
        "width of the plunge gap (piecewise law)",
        springs.plunge.gap_width,
        [0.0, MAX_GAP_SEMICHORDS],
        false,
        false,
        "must be within 0 <= gap_width <= 10 semichords"
    ),
    number!(
        "springs.plunge.inner_ratio",
        "plunge_inner_ratio",
        "",
        "stiffness ratio inside the plunge gap (piecewise law)",
        springs.plunge.inner_ratio,
        [0.0, MAX_INNER_RATIO],
        false,
        false,
        "must be within 0 <= inner_ratio <= 1000"
    ),
    number!(
        "springs.plunge.preload",
        "plunge_preload",
        "b",
        "plunge preload as a deflection of the outer spring (piecewise law)",
        springs.plunge.preload,
        [-MAX_GAP_SEMICHORDS, MAX_GAP_SEMICHORDS],
        false,
        false,
        "must be finite with |preload| <= 10 semichords"
    ),
    Field {
        key: "wing.modes",
        keyword: "modes",
        unit: "",
        doc: "mode shapes: cantilever or section",
        kind: Kind::Choice {
            get: |c| c.wing.modes.as_str(),
            set: |c, w| match w {
                "cantilever" => {
                    c.wing.modes = ModeShapes::Cantilever;
                    true
                }
                "section" => {
                    c.wing.modes = ModeShapes::Section;
                    true
                }
                _ => false,
            },
            choices: "must be 'cantilever' or 'section'",
        },
    },
    number!(
        "wing.sweep_deg",
        "sweep_deg",
        "deg",
        "sweep angle Λ of the elastic axis",
        wing.sweep_deg,
        [-MAX_SWEEP_DEG, MAX_SWEEP_DEG],
        true,
        true,
        "must be finite with |sweep_deg| < 90"
    ),
    number!(
        "wing.span_ratio",
        "span_ratio",
        "b",
        "semi-span over semichord l/b",
        wing.span_ratio,
        [MIN_SPAN_RATIO, MAX_SPAN_RATIO],
        false,
        false,
        "must be within 0.1 <= span_ratio <= 1000"
    ),
    number!(
        "wing.bending_root",
        "bending_root",
        "",
        "root β₁ of the bending mode shape",
        wing.bending_root,
        [MIN_BENDING_ROOT, MAX_BENDING_ROOT],
        false,
        false,
        "must be within 1 <= bending_root <= 20 (the first root is 1.8751)"
    ),
    Field {
        key: "wing.bending_modes",
        keyword: "bending_modes",
        unit: "",
        doc: "cantilever bending modes N (1 is the paper's single mode)",
        kind: Kind::Count {
            get: |c| c.wing.bending_modes,
            set: |c, n| c.wing.bending_modes = n,
            min: 1,
            max: crate::modes::MAX_MODES as u8,
            allowed: MODE_COUNT_RANGE,
        },
    },
    Field {
        key: "wing.torsion_modes",
        keyword: "torsion_modes",
        unit: "",
        doc: "torsion modes M (1 is the paper's single mode)",
        kind: Kind::Count {
            get: |c| c.wing.torsion_modes,
            set: |c, n| c.wing.torsion_modes = n,
            min: 1,
            max: crate::modes::MAX_MODES as u8,
            allowed: MODE_COUNT_RANGE,
        },
    },
    dimensional!(
        semi_span_m,
        "m",
        "semi-span l along the elastic axis",
        0.0,
        MAX_LENGTH_M,
        false,
        "must be within 0 < semi_span_m <= 1e4 m"
    ),
    dimensional!(
        chord_m,
        "m",
        "chord c = 2b normal to the elastic axis",
        0.0,
        MAX_LENGTH_M,
        false,
        "must be within 0 < chord_m <= 1e4 m"
    ),
    dimensional!(
        elastic_axis,
        "",
        "elastic axis, fraction of the chord from the leading edge",
        0.0,
        1.0,
        true,
        "outside the chord: must be within 0 < elastic_axis < 1 (a fraction of the chord from the leading edge)"
    ),
    dimensional!(
        centre_of_gravity,
        "",
        "centre of gravity, fraction of the chord from the leading edge",
        0.0,
        1.0,
        true,
        "outside the chord: must be within 0 < centre_of_gravity < 1 (a fraction of the chord from the leading edge)"
    ),
    dimensional!(
        mass_per_length_kg_m,
        "kg/m",
        "mass per length m",
        0.0,
        MAX_MASS_PER_LENGTH_KG_M,
        false,
        "must be within 0 < mass_per_length_kg_m <= 1e6 kg/m"
    ),
    dimensional!(
        inertia_per_length_kg_m,
        "kg·m",
        "pitch inertia per length I_α about the elastic axis",
        0.0,
        MAX_INERTIA_PER_LENGTH_KG_M,
        false,
        "must be within 0 < inertia_per_length_kg_m <= 1e12 kg·m"
    ),
    dimensional!(
        ei_n_m2,
        "N·m²",
        "bending stiffness EI",
        0.0,
        MAX_STIFFNESS_N_M2,
        false,
        "must be within 0 < ei_n_m2 <= 1e15 N·m²"
    ),
    dimensional!(
        gj_n_m2,
        "N·m²",
        "torsional stiffness GJ",
        0.0,
        MAX_STIFFNESS_N_M2,
        false,
        "must be within 0 < gj_n_m2 <= 1e15 N·m²"
    ),
    dimensional!(
        air_density_kg_m3,
        "kg/m³",
        "air density ρ",
        0.0,
        MAX_AIR_DENSITY_KG_M3,
        false,
        "must be within 0 < air_density_kg_m3 <= 1e3 kg/m³"
    ),
    Field {
        key: "aero.lift_slope",
        keyword: "lift_slope",
        unit: "1/rad",
        doc: "lift slope C_Lα: 2pi, 3d (the paper's 3-D correction) or a number",
        kind: Kind::LiftSlope,
    },
    number!(
        "aero.section_lift_slope",
        "section_lift_slope",
        "1/rad",
        "section lift slope of the 3-D correction",
        aero.section_lift_slope,
        [0.0, MAX_LIFT_SLOPE],
        true,
        false,
        "must be within 0 < section_lift_slope <= 4 pi per rad"
    ),
    number!(
        "aero.aspect_ratio",
        "aspect_ratio",
        "",
        "unswept aspect ratio AR₀ of the 3-D correction",
        aero.aspect_ratio,
        [MIN_ASPECT_RATIO, MAX_ASPECT_RATIO],
        false,
        false,
        "must be within 0.01 <= aspect_ratio <= 1e6"
    ),
    number!(
        "aero.wagner.psi1",
        "psi1",
        "",
        "Wagner coefficient ψ₁ (R. T. Jones: 0.165)",
        aero.wagner.psi1,
        [0.0, 1.0],
        false,
        false,
        "must be within 0 <= psi1 <= 1"
    ),
    number!(
        "aero.wagner.psi2",
        "psi2",
        "",
        "Wagner coefficient ψ₂ (R. T. Jones: 0.335)",
        aero.wagner.psi2,
        [0.0, 1.0],
        false,
        false,
        "must be within 0 <= psi2 <= 1"
    ),
    number!(
        "aero.wagner.eps1",
        "eps1",
        "1/τ",
        "Wagner lag rate ε₁ (R. T. Jones: 0.0455)",
        aero.wagner.eps1,
        [0.0, MAX_WAGNER_RATE],
        true,
        false,
        "must be within 0 < eps <= 100 per unit tau"
    ),
    number!(
        "aero.wagner.eps2",
        "eps2",
        "1/τ",
        "Wagner lag rate ε₂ (R. T. Jones: 0.3)",
        aero.wagner.eps2,
        [0.0, MAX_WAGNER_RATE],
        true,
        false,
        "must be within 0 < eps <= 100 per unit tau"
    ),
    Field {
        key: "reference.b_omega_alpha",
        keyword: "b_omega_alpha",
        unit: "m/s",
        doc: "reference speed b ω_α that converts U* to m/s, or none",
        kind: Kind::Reference,
    },
    number!(
        "initial.alpha_deg",
        "alpha_deg",
        "deg",
        "initial pitch θ(0)",
        initial.alpha_deg,
        [-MAX_INITIAL_PITCH_DEG, MAX_INITIAL_PITCH_DEG],
        true,
        true,
        "must be finite with |alpha_deg| < 90"
    ),
];

/// The field with this TOML key or Python keyword.
pub fn field(name: &str) -> Option<&'static Field> {
    FIELDS.iter().find(|f| f.key == name || f.keyword == name)
}

/// The numeric fields ([`Case::set`] and sweeps take them), by TOML key.
pub fn numeric_keys() -> impl Iterator<Item = &'static str> {
    FIELDS.iter().filter(|f| f.is_number()).map(|f| f.key)
}
