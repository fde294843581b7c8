//! Static equilibria and the linear stability of each region's system at one speed
//! ([`crate::equilibria`]).

use super::schema::{Column, Kind::*, Record, SPEED, SPEED_RATIO, Value, col};
use super::speed::{Speed, SpeedPoint, resolve_speed};
use crate::case::Case;
use crate::control::Control;
use crate::equilibria::{Equilibria, Linear, Shape};
use crate::error::Error;
use crate::model::{Aeroelastic, idx};
use crate::restoring::{ABOVE, BELOW, Region};
use std::format;
use std::string::String;
use std::vec;
use std::vec::Vec;

/// Settings of [`equilibria`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EquilibriaRequest {
    /// The speed.
    pub speed: Speed,
}

/// The static equilibria and the region systems of a case at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquilibriaRecord {
    /// The speed.
    pub speed: SpeedPoint,
    /// U_n* of the model (eigenvalues are per unit τ at this normal speed).
    pub speed_normal: f64,
    /// Which degrees of freedom have piecewise laws (plunge, pitch).
    pub piecewise: [bool; 2],
    /// The result.
    pub result: Equilibria,
}

/// The static equilibria and every region's linear system (module docs of
/// [`crate::equilibria`]).
pub fn equilibria(case: &Case, request: &EquilibriaRequest, _control: &Control<'_>) -> Result<EquilibriaRecord, Error> {
    let sys = Aeroelastic::new(case)?;
    let speed = resolve_speed(&sys, request.speed)?;
    let model = sys.at_speed(speed.speed)?;
    let result = crate::equilibria::equilibria(&model)?;
    Ok(EquilibriaRecord {
        speed,
        speed_normal: model.speed_normal(),
        piecewise: [model.surfaces(0).is_some(), model.surfaces(1).is_some()],
        result,
    })
}

const COLUMNS: &[Column] = &[
    col(
        "what",
        "",
        Text,
        "point (an isolated equilibrium), continuum (a segment of them) or region (a region's linear system)",
    ),
    col("plunge_region", "", Text, "below, gap or above the plunge law's gap; all for a smooth law"),
    col("pitch_region", "", Text, "below, gap or above the pitch law's gap; all for a smooth law"),
    col("plunge", "b", OptFloat, "plunge ξ of the equilibrium (a continuum's first end)"),
    col("alpha_deg", "deg", OptFloat, "pitch θ of the equilibrium (a continuum's first end)"),
    col("plunge_end", "b", OptFloat, "plunge at a continuum's other end"),
    col("alpha_end_deg", "deg", OptFloat, "pitch at a continuum's other end"),
    col(
        "stability",
        "",
        Text,
        "of the linearisation: stable, flutter, divergence or neutral (a zero eigenvalue, nothing unstable)",
    ),
    col("growth_rate", "ω_α", Float, "Re λ U_n* of the leading eigenvalue, per unit ω_α t"),
    col("frequency_ratio", "", Float, "|Im λ| U_n* of the leading eigenvalue: ω/ω_α"),
    col("zero_eigenvalue", "", Bool, "whether an eigenvalue is zero (a free direction), also when another is unstable"),
    SPEED,
    SPEED_RATIO,
];

fn region_word(piecewise: bool, r: Region) -> &'static str {
    match (piecewise, r) {
        (false, _) => "all",
        (true, BELOW) => "below",
        (true, ABOVE) => "above",
        _ => "gap",
    }
}

impl EquilibriaRecord {
    fn row(&self, what: &'static str, regions: [Region; 2], ends: [Option<(f64, f64)>; 2], l: &Linear) -> Vec<Value> {
        let un = self.speed_normal;
        let pair = |e: Option<(f64, f64)>| match e {
            Some((xi, th)) => [Value::float(xi), Value::float(th.to_degrees())],
            None => [Value::Null, Value::Null],
        };
        let [p0, a0] = pair(ends[0]);
        let [p1, a1] = pair(ends[1]);
        vec![
            Value::text(what),
            Value::text(region_word(self.piecewise[0], regions[0])),
            Value::text(region_word(self.piecewise[1], regions[1])),
            p0,
            a0,
            p1,
            a1,
            Value::text(l.stability.as_str()),
            Value::float(l.leading.re * un),
            Value::float(l.leading.im.abs() * un),
            Value::Bool(l.zero_eigenvalue),
            Value::float(self.speed.speed),
            Value::opt(self.speed.speed_ratio),
        ]
    }
}

impl Record for EquilibriaRecord {
    const COLUMNS: &'static [Column] = COLUMNS;
    fn rows(&self) -> Vec<Vec<Value>> {
        let q = |x: &crate::model::State| Some((x[idx::XI], x[idx::THETA]));
        let mut rows: Vec<Vec<Value>> = self
            .result
            .equilibria()
            .map(|e| match e.shape {
                Shape::Point(x) => self.row("point", e.regions, [q(&x), None], &e.linear),
                Shape::Continuum(a, b) => self.row("continuum", e.regions, [q(&a), q(&b)], &e.linear),
            })
            .collect();
        rows.extend(self.result.regions().map(|r| self.row("region", r.regions, [None, None], &r.linear)));
        rows
    }
    fn notes(&self) -> Vec<String> {
        let mut notes = Vec::new();
        if self.result.equilibria().any(|e| matches!(e.shape, Shape::Continuum(..))) {
            notes.push(String::from(
                "continuum: every state on the segment is an equilibrium (no stiffness in the gap and no aerodynamic \
                 moment that depends on the angle, as with the elastic axis at the quarter chord)",
            ));
        }
        if self.piecewise == [false, false] {
            notes.push(String::from("smooth springs: one region, the linearisation at the origin"));
        }
        let unstable = self.result.regions().filter(|r| r.linear.stability != crate::equilibria::Stability::Stable);
        let n = unstable.count();
        if n > 0 && self.piecewise != [false, false] {
            notes.push(format!(
                "{n} region(s) with an unstable or neutral linear system: a freeplay LCO lives between such a gap \
                 system and a stable outer one"
            ));
        }
        notes
    }
}
