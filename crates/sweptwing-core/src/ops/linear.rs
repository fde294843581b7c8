//! Linear operations: the flutter point, flutter speed against sweep, the paper's Table 2 and
//! V-g data.

use super::limits::{MAX_SWEEP_POINTS, check};
use super::schema::{Column, Kind::*, Record, SPEED, Value, col};
use crate::case::{Case, LiftSlope};
use crate::control::Control;
use crate::error::{Error, Shown};
use crate::flutter::{Flutter, FlutterKind, FlutterOptions};
use crate::paper::Table2Row;
use std::format;
use std::string::String;
use std::vec;
use std::vec::Vec;

/// The unsteady aerodynamics of a linear flutter solve (`--aero`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AeroMethod {
    /// R. T. Jones's approximation of Wagner's function: the state-space eigenvalues (the
    /// paper's, and the model every other operation uses).
    #[default]
    Jones,
    /// Theodorsen's exact function, in the frequency domain ([`crate::theodorsen`]).
    Theodorsen,
}

impl AeroMethod {
    /// The name users see.
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Jones => "jones",
            Self::Theodorsen => "theodorsen",
        }
    }
}

impl core::str::FromStr for AeroMethod {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s {
            "jones" => Ok(Self::Jones),
            "theodorsen" => Ok(Self::Theodorsen),
            _ => Err(Error::InvalidArgument { name: "aero", value: f64::NAN, allowed: "must be jones or theodorsen" }),
        }
    }
}

/// Settings of [`flutter`] (and of each point of [`flutter_sweep`] and [`table2`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlutterRequest {
    /// Search limit in free-stream U* = U/(b ω_α) (`--max-speed`).
    pub max_speed: f64,
    /// The unsteady aerodynamics (`--aero`; [`flutter`] only).
    pub aero: AeroMethod,
}

impl Default for FlutterRequest {
    fn default() -> Self {
        Self { max_speed: FlutterOptions::default().max_speed, aero: AeroMethod::Jones }
    }
}

impl FlutterRequest {
    fn options(&self) -> Result<FlutterOptions, Error> {
        let o = FlutterOptions { max_speed: self.max_speed, ..FlutterOptions::default() };
        if !(self.max_speed.is_finite() && self.max_speed > o.min_speed) {
            return Err(Error::InvalidArgument {
                name: "max_speed",
                value: self.max_speed,
                allowed: "must be a finite U* above the scan's lowest speed, 0.05",
            });
        }
        Ok(o)
    }
}

/// The linear flutter (or divergence) point of a case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlutterRecord {
    /// The boundary.
    pub flutter: Flutter,
    /// Sweep Λ of the case, degrees.
    pub sweep_deg: f64,
    /// C_Lα used, per radian.
    pub lift_slope: f64,
}

const FLUTTER_COLUMNS: &[Column] = &[
    col("kind", "", Text, "flutter, divergence, or stable (no crossing up to the search limit)"),
    col("speed", "U*", Float, "free-stream speed U/(b ω_α) at the crossing (the limit when stable)"),
    col("speed_normal", "U*", Float, "normal speed U* cos Λ"),
    col("frequency_ratio", "", Float, "ω/ω_α of the critical root (0 for divergence)"),
    col("velocity_m_s", "m/s", OptFloat, "the speed in m/s (null without a reference b ω_α)"),
    col("frequency_rad_s", "rad/s", OptFloat, "the frequency ω in rad/s (null without [wing.dimensional])"),
    col("frequency_hz", "Hz", OptFloat, "the frequency ω/(2π) in Hz (null without [wing.dimensional])"),
    col("sweep_deg", "deg", Float, "sweep angle Λ"),
    col("lift_slope", "1/rad", Float, "lift slope C_Lα"),
];

impl Record for FlutterRecord {
    const COLUMNS: &'static [Column] = FLUTTER_COLUMNS;
    const SINGLE: bool = true;
    fn rows(&self) -> Vec<Vec<Value>> {
        let f = &self.flutter;
        vec![vec![
            Value::text(f.kind.as_str()),
            Value::float(f.speed),
            Value::float(f.speed_normal),
            Value::float(f.frequency_ratio),
            Value::opt(f.velocity_m_s),
            Value::opt(f.frequency_rad_s),
            Value::opt(f.frequency_hz),
            Value::float(self.sweep_deg),
            Value::float(self.lift_slope),
        ]]
    }
    fn notes(&self) -> Vec<String> {
        match self.flutter.kind {
            FlutterKind::Stable => {
                vec![format!("stable up to U* = {} (the search limit, --max-speed)", Shown(self.flutter.speed))]
            }
            _ => Vec::new(),
        }
    }
}

/// The linear flutter (or divergence) speed and frequency of `case`.
///
/// ```
/// use sweptwing_core::{Case, FlutterKind};
/// use sweptwing_core::ops::{self, AeroMethod, Control, FlutterRequest};
///
/// let mut case = Case::eken_kaya_2015();
/// case.wing.sweep_deg = 30.0;
/// let jones = ops::flutter(&case, &FlutterRequest::default(), &Control::NONE)?.flutter;
/// assert_eq!(jones.kind, FlutterKind::Flutter);
/// // The section sees the flow normal to the elastic axis: U_n = U cos Λ.
/// assert!((jones.speed_normal - jones.speed * 30f64.to_radians().cos()).abs() < 1e-12);
/// // Jones's approximation of Wagner's function against Theodorsen's exact C(k): within 1 %.
/// let exact = FlutterRequest { aero: AeroMethod::Theodorsen, ..FlutterRequest::default() };
/// let theodorsen = ops::flutter(&case, &exact, &Control::NONE)?.flutter;
/// assert!((jones.speed - theodorsen.speed).abs() < 0.01 * theodorsen.speed);
/// # Ok::<(), sweptwing_core::Error>(())
/// ```
pub fn flutter(case: &Case, request: &FlutterRequest, _control: &Control<'_>) -> Result<FlutterRecord, Error> {
    let options = request.options()?;
    let f = match request.aero {
        AeroMethod::Jones => crate::multimode::boundary(case, &options)?,
        AeroMethod::Theodorsen => crate::multimode::boundary_theodorsen(case, &options)?,
    };
    Ok(FlutterRecord { flutter: f, sweep_deg: case.wing.sweep_deg, lift_slope: case.lift_slope_value() })
}

/// Flutter speed against sweep angle, for one or more lift-slope models (paper Fig. 2).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FlutterSweepRequest {
    /// Sweep angles Λ, degrees.
    pub sweep_deg: Vec<f64>,
    /// Lift-slope models; empty means both `2pi` and `3d`, as the paper compares them.
    pub lift_slopes: Vec<LiftSlope>,
    /// The search at each point.
    pub flutter: FlutterRequest,
}

/// One angle and lift slope of a flutter sweep: the boundary, or `None` where the search found
/// no crossing to report (the wing is already unstable at the lowest speed scanned, e.g. a
/// forward-swept wing that diverges at any speed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlutterSweepRow {
    /// Sweep angle Λ, degrees.
    pub sweep_deg: f64,
    /// The lift-slope model.
    pub lift_slope: LiftSlope,
    /// C_Lα at this sweep, per radian.
    pub lift_slope_value: f64,
    /// The boundary, when found.
    pub flutter: Option<Flutter>,
    /// The same boundary with Theodorsen's exact function ([`crate::theodorsen`]), when found.
    pub theodorsen: Option<Flutter>,
}

/// A flutter sweep, ordered by sweep angle, then by lift-slope model.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FlutterSweepRecord {
    /// The rows done (all of them unless interrupted).
    pub rows: Vec<FlutterSweepRow>,
    /// Points asked for.
    pub requested: usize,
}

impl Record for FlutterSweepRecord {
    const COLUMNS: &'static [Column] = &[
        col("sweep_deg", "deg", Float, "sweep angle Λ"),
        col("lift_slope", "", Text, "lift-slope model: 2pi, 3d or the number given"),
        col("lift_slope_value", "1/rad", Float, "C_Lα at this sweep"),
        col("kind", "", Text, "flutter, divergence, stable (up to the search limit) or not-found"),
        col("speed", "U*", OptFloat, "flutter speed U/(b ω_α)"),
        col("speed_normal", "U*", OptFloat, "U* cos Λ"),
        col("frequency_ratio", "", OptFloat, "ω/ω_α at flutter"),
        col("velocity_m_s", "m/s", OptFloat, "flutter speed in m/s (null without a reference)"),
        col("frequency_rad_s", "rad/s", OptFloat, "flutter frequency in rad/s (null without [wing.dimensional])"),
        col("frequency_hz", "Hz", OptFloat, "flutter frequency in Hz (null without [wing.dimensional])"),
        col("speed_theodorsen", "U*", OptFloat, "the flutter (or divergence) speed U* with Theodorsen's exact C(k)"),
    ];
    fn rows(&self) -> Vec<Vec<Value>> {
        self.rows
            .iter()
            .map(|r| {
                let f = r.flutter.as_ref();
                let t = r.theodorsen.as_ref().filter(|t| t.kind != crate::flutter::FlutterKind::Stable);
                vec![
                    Value::float(r.sweep_deg),
                    Value::string(r.lift_slope.to_string()),
                    Value::float(r.lift_slope_value),
                    Value::text(f.map_or("not-found", |f| f.kind.as_str())),
                    Value::opt(f.map(|f| f.speed)),
                    Value::opt(f.map(|f| f.speed_normal)),
                    Value::opt(f.map(|f| f.frequency_ratio)),
                    Value::opt(f.and_then(|f| f.velocity_m_s)),
                    Value::opt(f.and_then(|f| f.frequency_rad_s)),
                    Value::opt(f.and_then(|f| f.frequency_hz)),
                    Value::opt(t.map(|t| t.speed)),
                ]
            })
            .collect()
    }
    fn warnings(&self) -> Vec<String> {
        let mut w: Vec<String> = self
            .rows
            .iter()
            .filter(|r| r.flutter.is_none())
            .map(|r| {
                format!(
                    "sweep {} deg ({}): no crossing found (the wing is already unstable at the lowest speed scanned)",
                    Shown(r.sweep_deg),
                    r.lift_slope
                )
            })
            .collect();
        w.extend(super::schema::interrupted(self.rows.len(), self.requested, "points"));
        w
    }
}

/// Whether a flutter search failed because the wing is unstable from the lowest speed on.
fn unstable_from_start(e: &Error) -> bool {
    matches!(e, Error::InvalidArgument { name: "min_speed", .. })
}

/// Flutter speed against sweep, in parallel; every row is returned, angles without a crossing
/// as `not-found` (with a warning), so one angle does not lose the sweep.
pub fn flutter_sweep(
    case: &Case,
    request: &FlutterSweepRequest,
    control: &Control<'_>,
) -> Result<FlutterSweepRecord, Error> {
    use rayon::prelude::*;
    let options = request.flutter.options()?;
    let slopes: Vec<LiftSlope> = if request.lift_slopes.is_empty() {
        vec![LiftSlope::TwoPi, LiftSlope::ThreeD]
    } else {
        request.lift_slopes.clone()
    };
    let total = request.sweep_deg.len().saturating_mul(slopes.len());
    check("points", total as f64, MAX_SWEEP_POINTS as f64, "sweep fewer angles")?;
    let points: Vec<(f64, LiftSlope)> =
        request.sweep_deg.iter().flat_map(|&s| slopes.iter().map(move |&l| (s, l))).collect();
    // Points skipped after a stop are dropped as they come: nothing is kept for rows not made.
    let rows: Vec<FlutterSweepRow> = points
        .par_iter()
        .map(|&(sweep_deg, lift_slope)| {
            if control.stopped() {
                return Ok(None);
            }
            let mut c = *case;
            c.wing.sweep_deg = sweep_deg;
            c.aero.lift_slope = lift_slope;
            let flutter = match crate::multimode::boundary(&c, &options) {
                Ok(f) => Some(f),
                Err(e) if unstable_from_start(&e) => None,
                Err(e) => return Err(e),
            };
            let theodorsen = flutter.map(|f| crate::multimode::boundary_theodorsen_from(&c, &f)).transpose()?;
            control.tick();
            Ok(Some(FlutterSweepRow {
                sweep_deg,
                lift_slope,
                lift_slope_value: c.lift_slope_value(),
                flutter,
                theodorsen,
            }))
        })
        .filter_map(Result::transpose)
        .collect::<Result<_, Error>>()?;
    Ok(FlutterSweepRecord { rows, requested: total })
}

/// Flutter with 1+1, 2+2, ... modes (the convergence of the boundary in the modes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlutterModesRequest {
    /// The most modes of each family: rows N+N for N = 1..=`max_modes` (1 to
    /// [`crate::modes::MAX_MODES`]).
    pub max_modes: u8,
    /// The search at each row (its `aero` is not used: every row has both).
    pub flutter: FlutterRequest,
}

impl Default for FlutterModesRequest {
    fn default() -> Self {
        Self { max_modes: crate::modes::MAX_MODES as u8, flutter: FlutterRequest::default() }
    }
}

/// One row of [`flutter_modes`]: N bending and N torsion modes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlutterModesRow {
    /// N = M.
    pub modes: u8,
    /// The boundary with R. T. Jones's lags (the eigenvalues).
    pub jones: Flutter,
    /// The boundary with Theodorsen's function.
    pub theodorsen: Flutter,
}

/// The flutter boundary against the number of modes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FlutterModesRecord {
    /// Rows 1+1, 2+2, ... (all asked for unless interrupted).
    pub rows: Vec<FlutterModesRow>,
    /// Rows asked for.
    pub requested: usize,
}

/// Relative change in percent from the previous row (none for the first).
fn change_pct(rows: &[FlutterModesRow], i: usize, get: impl Fn(&FlutterModesRow) -> f64) -> Option<f64> {
    (i > 0).then(|| 100.0 * (get(&rows[i]) - get(&rows[i - 1])) / get(&rows[i - 1]))
}

impl Record for FlutterModesRecord {
    const COLUMNS: &'static [Column] = &[
        col("modes", "", Text, "bending + torsion modes, N+M"),
        col("kind", "", Text, "flutter, divergence or stable (R. T. Jones's lags)"),
        col("speed", "U*", Float, "flutter speed U/(b ω_α), Jones"),
        col("frequency_ratio", "", Float, "ω/ω_α at flutter, Jones"),
        col("velocity_m_s", "m/s", OptFloat, "flutter speed in m/s, Jones (null without a reference)"),
        col("frequency_rad_s", "rad/s", OptFloat, "flutter frequency, Jones (null without a dimensional wing)"),
        col("speed_change_pct", "%", OptFloat, "Jones speed against the row before"),
        col("speed_theodorsen", "U*", Float, "flutter speed with Theodorsen's function"),
        col("frequency_ratio_theodorsen", "", Float, "ω/ω_α at flutter, Theodorsen"),
        col("velocity_m_s_theodorsen", "m/s", OptFloat, "flutter speed in m/s, Theodorsen"),
        col("frequency_rad_s_theodorsen", "rad/s", OptFloat, "flutter frequency, Theodorsen"),
        col("speed_theodorsen_change_pct", "%", OptFloat, "Theodorsen speed against the row before"),
    ];
    fn rows(&self) -> Vec<Vec<Value>> {
        (0..self.rows.len())
            .map(|i| {
                let r = &self.rows[i];
                vec![
                    Value::string(format!("{}+{}", r.modes, r.modes)),
                    Value::text(r.jones.kind.as_str()),
                    Value::float(r.jones.speed),
                    Value::float(r.jones.frequency_ratio),
                    Value::opt(r.jones.velocity_m_s),
                    Value::opt(r.jones.frequency_rad_s),
                    Value::opt(change_pct(&self.rows, i, |r| r.jones.speed)),
                    Value::float(r.theodorsen.speed),
                    Value::float(r.theodorsen.frequency_ratio),
                    Value::opt(r.theodorsen.velocity_m_s),
                    Value::opt(r.theodorsen.frequency_rad_s),
                    Value::opt(change_pct(&self.rows, i, |r| r.theodorsen.speed)),
                ]
            })
            .collect()
    }
    fn warnings(&self) -> Vec<String> {
        super::schema::interrupted(self.rows.len(), self.requested, "rows").into_iter().collect()
    }
}

/// The flutter boundary of `case` with 1+1 up to N+N modes, each with Jones's lags and with
/// Theodorsen's function; rows in parallel.
pub fn flutter_modes(
    case: &Case,
    request: &FlutterModesRequest,
    control: &Control<'_>,
) -> Result<FlutterModesRecord, Error> {
    use rayon::prelude::*;
    let max = request.max_modes;
    if !(1..=crate::modes::MAX_MODES as u8).contains(&max) {
        return Err(Error::InvalidArgument {
            name: "max_modes",
            value: f64::from(max),
            allowed: "must be a whole number from 1 to 4",
        });
    }
    let options = request.flutter.options()?;
    let rows = (1..=max)
        .into_par_iter()
        .map(|n| {
            if control.stopped() {
                return Ok(None);
            }
            let mut c = *case;
            c.wing.bending_modes = n;
            c.wing.torsion_modes = n;
            let jones = crate::multimode::boundary(&c, &options)?;
            let theodorsen = crate::multimode::boundary_theodorsen_from(&c, &jones)?;
            control.tick();
            Ok(Some(FlutterModesRow { modes: n, jones, theodorsen }))
        })
        .filter_map(Result::transpose)
        .collect::<Result<Vec<_>, Error>>()?;
    Ok(FlutterModesRecord { rows, requested: usize::from(max) })
}

/// The paper's Table 2 beside ours.
#[derive(Debug, Clone, PartialEq)]
pub struct Table2Record {
    /// One row per sweep angle of the paper's table: (the paper's row, ours with 2π, ours with
    /// the 3-D slope).
    pub rows: Vec<(Table2Row, Flutter, Flutter)>,
}

/// Relative difference in percent, ours against theirs.
pub fn percent(ours: Option<f64>, theirs: f64) -> Option<f64> {
    ours.map(|o| 100.0 * (o - theirs) / theirs)
}

impl Record for Table2Record {
    const COLUMNS: &'static [Column] = &[
        col("sweep_deg", "deg", Float, "sweep angle Λ"),
        col("barmby_m_s", "m/s", Float, "Barmby et al. (1950) experiment, as the paper quotes it"),
        col("paper_2pi_m_s", "m/s", Float, "the paper's flutter speed with C_Lα = 2π"),
        col("ours_2pi_m_s", "m/s", OptFloat, "ours with C_Lα = 2π"),
        col("diff_2pi_pct", "%", OptFloat, "ours against the paper's, 2π"),
        col("paper_3d_m_s", "m/s", Float, "the paper's flutter speed with the 3-D slope"),
        col("ours_3d_m_s", "m/s", OptFloat, "ours with the 3-D slope"),
        col("diff_3d_pct", "%", OptFloat, "ours against the paper's, 3-D"),
        col("ours_3d_vs_barmby_pct", "%", OptFloat, "ours (3-D) against the experiment"),
    ];
    fn rows(&self) -> Vec<Vec<Value>> {
        self.rows
            .iter()
            .map(|(p, two_pi, three_d)| {
                let (a, b) = (two_pi.velocity_m_s, three_d.velocity_m_s);
                vec![
                    Value::float(p.sweep_deg),
                    Value::float(p.barmby_m_s),
                    Value::float(p.two_pi_m_s),
                    Value::opt(a),
                    Value::opt(percent(a, p.two_pi_m_s)),
                    Value::float(p.three_d_m_s),
                    Value::opt(b),
                    Value::opt(percent(b, p.three_d_m_s)),
                    Value::opt(percent(b, p.barmby_m_s)),
                ]
            })
            .collect()
    }
    fn notes(&self) -> Vec<String> {
        vec!["Eken & Kaya (2015) Table 2 beside sweptwing; differences are ours against the paper's.".into()]
    }
}

/// The paper's Table 2 recomputed for `case` (its sweep and lift slope are set per row); the
/// case needs a reference b ω_α to give m/s.
pub fn table2(case: &Case, request: &FlutterRequest, _control: &Control<'_>) -> Result<Table2Record, Error> {
    if case.reference.b_omega_alpha.is_none() {
        return Err(Error::InvalidArgument {
            name: "reference.b_omega_alpha",
            value: f64::NAN,
            allowed: "Table 2 needs a case with a reference b ω_α to convert to m/s",
        });
    }
    let rows = crate::sweep::table2(case, &request.options()?)?;
    Ok(Table2Record { rows: rows.into_iter().map(|r| (r.paper, r.two_pi, r.three_d)).collect() })
}

/// V-g / V-f data at the given free-stream speeds.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VgRequest {
    /// Free-stream speeds U* (> 0), ascending or descending.
    pub speeds: Vec<f64>,
}

/// Every root of J at each speed, tracked by continuity.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VgRecord {
    /// One point per speed.
    pub points: Vec<crate::flutter::VgPoint>,
}

impl Record for VgRecord {
    const COLUMNS: &'static [Column] = &[
        SPEED,
        col(
            "root",
            "",
            Int,
            "root number (0..7 for one mode of each, 0..4(N+M)-1 for several), followed by continuity",
        ),
        col("real", "1/τ", Float, "Re λ per unit τ"),
        col("imag", "1/τ", Float, "Im λ per unit τ"),
        col("growth_rate", "", Float, "σ/ω_α = Re λ · U_n* (positive is unstable)"),
        col("damping_ratio", "", Float, "ζ = −Re λ/|λ|"),
        col("frequency_ratio", "", Float, "ω/ω_α = Im λ · U_n*"),
    ];
    fn rows(&self) -> Vec<Vec<Value>> {
        let mut out = Vec::with_capacity(self.points.first().map_or(0, |p| p.roots.len()) * self.points.len());
        for p in &self.points {
            for (i, r) in p.roots.iter().enumerate() {
                out.push(vec![
                    Value::float(p.speed),
                    Value::int(i),
                    Value::float(r.eigenvalue.re),
                    Value::float(r.eigenvalue.im),
                    Value::float(r.growth_rate),
                    Value::float(r.damping_ratio),
                    Value::float(r.frequency_ratio),
                ]);
            }
        }
        out
    }
}

/// Damping and frequency of every root against speed.
pub fn vg(case: &Case, request: &VgRequest, control: &Control<'_>) -> Result<VgRecord, Error> {
    Ok(VgRecord { points: crate::flutter::vg_tracked(case, &request.speeds, control)?.points })
}
