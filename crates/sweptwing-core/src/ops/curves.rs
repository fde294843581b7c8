//! The bifurcation curves over a case field and speed ([`crate::curves`]), as rows.

use super::schema::{Column, Kind::*, Record, Table, Value, col};
use crate::case::Case;
use crate::control::Control;
use crate::curves::{Curve, CurveLabel, CurveOptions};
use crate::error::Error;
use std::string::String;
use std::vec::Vec;

/// The curves of one case field over a range, against speed.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvesRequest {
    /// A numeric case field by TOML key or keyword (`sweep_deg`, `springs.gamma_xi`, ...) and
    /// its range (lo, hi), lo < hi.
    pub param: (String, f64, f64),
    /// Continuation settings.
    pub options: CurveOptions,
}

/// The curves, each with its points in arclength order.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvesRecord {
    /// The param's TOML key (`wing.sweep_deg`).
    pub param: &'static str,
    /// The curves: the Hopf curve first, then the LCO curves by kind.
    pub curves: Vec<Curve>,
    /// Seeds that started no curve ([`crate::curves::Skipped`]).
    pub skipped: Vec<crate::curves::Skipped>,
    /// Stopped before every seed was followed: the curves finished are kept.
    pub interrupted: bool,
}

impl CurvesRecord {
    /// The speed ratios U/U_L where the curves of `kind` cross the param value `value`, in curve
    /// order: a curve point at `value` itself (a seed or a range end) as it is, otherwise linear
    /// between the two points either side. Empty when no curve of that kind reaches `value`.
    pub fn speed_ratios_at(&self, kind: crate::curves::CurveKind, value: f64) -> Vec<f64> {
        let mut out = Vec::new();
        for c in self.curves.iter().filter(|c| c.kind == kind) {
            for (i, p) in c.points.iter().enumerate() {
                if p.value == value {
                    out.push(p.speed_ratio);
                    continue;
                }
                let Some(q) = c.points.get(i + 1) else { continue };
                if q.value != value && (p.value - value) * (q.value - value) < 0.0 {
                    let t = (value - p.value) / (q.value - p.value);
                    out.push(p.speed_ratio + t * (q.speed_ratio - p.speed_ratio));
                }
            }
        }
        out
    }
}

const COLUMNS: [Column; 11] = [
    col("curve", "", Text, "hopf, fold, branch-point, period-doubling or neimark-sacker"),
    col("curve_id", "", Int, "which curve of its kind (0, 1, ...): rows of one curve are in arclength order"),
    col("param", "", Float, "the param's value"),
    col("speed_ratio", "", Float, "U/U_L(param): the speed over the linear flutter speed at this param value"),
    col("speed", "U*", Float, "free-stream speed U/(b ω_α)"),
    col("frequency_ratio", "", Float, "ω/ω_α of the oscillation (the flutter frequency on the Hopf curve)"),
    col("amplitude_deg", "deg", Float, "half the peak-to-peak of θ (0 on the Hopf curve)"),
    col("mean_deg", "deg", Float, "mean of θ"),
    col(
        "lyapunov",
        "",
        OptFloat,
        "first Lyapunov coefficient l1 on the Hopf curve (< 0 supercritical), per τ per rad²",
    ),
    col(
        "label",
        "",
        OptText,
        "seed, bautin, turn; at a curve's ends why it stopped: end-range, end-speed, end-amplitude (met the Hopf \
         curve), end-step-too-small, end-max-points, end-superseded",
    ),
    super::schema::VALID,
];

/// The columns of the curves over the field with TOML key `key`: `param` named after the field.
pub fn curves_columns(key: &str) -> &'static [Column] {
    use std::sync::OnceLock;
    static ALL: OnceLock<Vec<(&'static str, [Column; 11])>> = OnceLock::new();
    let all = ALL.get_or_init(|| {
        crate::fields::FIELDS
            .iter()
            .map(|f| {
                let mut c = COLUMNS;
                c[2] = col(f.keyword, f.unit, Float, f.doc);
                (f.key, c)
            })
            .collect()
    });
    all.iter().find(|(k, _)| *k == key).map_or(&COLUMNS[..], |(_, c)| &c[..])
}

impl Record for CurvesRecord {
    const COLUMNS: &'static [Column] = &COLUMNS;
    fn rows(&self) -> Vec<Vec<Value>> {
        let mut ids = [0usize; 5];
        let mut rows = Vec::new();
        for c in &self.curves {
            let id = &mut ids[c.kind as usize];
            let last = c.points.len().saturating_sub(1);
            for (i, p) in c.points.iter().enumerate() {
                let label = match p.label {
                    Some(CurveLabel::End) => Value::text(c.ends[usize::from(i == last && i > 0)].label()),
                    Some(l) => Value::text(l.as_str()),
                    None => Value::Null,
                };
                rows.push(std::vec![
                    Value::text(c.kind.as_str()),
                    Value::int(*id),
                    Value::float(p.value),
                    Value::float(p.speed_ratio),
                    Value::float(p.speed),
                    Value::float(p.frequency_ratio),
                    Value::float(p.amplitude_deg),
                    Value::float(p.mean_deg),
                    Value::opt(p.lyapunov),
                    label,
                    Value::Bool(crate::lco::within_validity(p.amplitude_deg, p.mean_deg)),
                ]);
            }
            *id += 1;
        }
        rows
    }
    fn notes(&self) -> Vec<String> {
        self.curves
            .iter()
            .map(|c| {
                std::format!(
                    "{} curve: {} points, ends: {} / {}",
                    c.kind.as_str(),
                    c.points.len(),
                    c.ends[0].as_str(),
                    c.ends[1].as_str()
                )
            })
            .chain(self.skipped.iter().map(|k| {
                std::format!(
                    "no {} curve from the branch at {} = {}: {}",
                    k.kind.as_str(),
                    self.param,
                    k.value,
                    k.reason
                )
            }))
            .collect()
    }
    fn warnings(&self) -> Vec<String> {
        if self.interrupted {
            std::vec!["interrupted: the curves finished are kept, the rest of the seeds were not followed".into()]
        } else {
            Vec::new()
        }
    }
    fn table(&self) -> Table {
        Table {
            columns: curves_columns(self.param),
            single: false,
            rows: self.rows(),
            notes: self.notes(),
            warnings: self.warnings(),
        }
    }
}

/// The curves of `case` over the requested field and range ([`crate::curves::curves`]).
pub fn curves(case: &Case, request: &CurvesRequest, control: &Control<'_>) -> Result<CurvesRecord, Error> {
    let (name, lo, hi) = (&request.param.0, request.param.1, request.param.2);
    let field = match crate::fields::field(name) {
        Some(f) if f.is_number() => f,
        _ => return Err(Error::UnknownField { field: "param" }),
    };
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(Error::InvalidArgument { name: "param", value: lo, allowed: "must be a range lo:hi with lo < hi" });
    }
    field.check(lo)?;
    field.check(hi)?;
    let found = crate::curves::curves(case, field, (lo, hi), &request.options, control)?;
    Ok(CurvesRecord { param: field.key, curves: found.curves, skipped: found.skipped, interrupted: found.interrupted })
}
