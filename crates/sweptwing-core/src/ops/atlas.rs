//! The atlas: what the wing's motion settles into over a grid of one case field (by default the
//! sweep angle) against speed, every point run from the case's initial condition on the
//! lockstep settling integrator ([`crate::settle`]), or, with several modes, on the
//! several-mode model one point at a time.

use super::limits::{MAX_SWEEP_POINTS, check};
use super::periodic::{Harmonics, Method, STABILITY_TOL};
use super::schema::{Column, Kind::*, Record, Table, Value, col};
use super::time_domain::{MOTION_COLUMNS, SimulateRequest};
use crate::case::Case;
use crate::control::Control;
use crate::error::Error;
use crate::flutter::{Flutter, FlutterKind, FlutterOptions, Speed, flutter_of};
use crate::galerkin::ModeCounts;
use crate::harmonic_balance::Layout;
use crate::integrate::initial_state;
use crate::lco::{Lco, LcoKind, LcoOptions};
use crate::model::Aeroelastic;
use rayon::prelude::*;
use std::string::String;
use std::vec::Vec;

/// The speed axis of an atlas: ratios U/U_L to each grid point's own linear flutter (or
/// divergence) speed, or free-stream speeds U* = U/(b ω_α) common to every point.
#[derive(Debug, Clone, PartialEq)]
pub enum AtlasSpeeds {
    /// U/U_L(param), each > 0 (`--speed-ratio`, Python `speed_ratio=`).
    Ratios(Vec<f64>),
    /// U* = U/(b ω_α), each within 0 < U* ≤ 10⁴ (`--speed`, Python `speed=`).
    Free(Vec<f64>),
}

impl AtlasSpeeds {
    /// The values, as given.
    pub fn values(&self) -> &[f64] {
        match self {
            Self::Ratios(v) | Self::Free(v) => v,
        }
    }
}

/// An atlas: the grid `param.1 × speeds` (param outer, speed inner).
#[derive(Debug, Clone, PartialEq)]
pub struct AtlasRequest {
    /// A numeric case field by TOML key or keyword (`sweep_deg`, `wing.sweep_deg`, `mu`, ...)
    /// and its values.
    pub param: (String, Vec<f64>),
    /// The speeds at each param value.
    pub speeds: AtlasSpeeds,
    /// Step dτ.
    pub dt: f64,
    /// Longest run at each point, τ.
    pub tau_end: f64,
    /// Also balance every periodic point's orbit and compute its Floquet stability
    /// ([`AtlasOrbit`]): the columns of [`STABILITY_COLUMNS`] follow the motion's.
    pub stability: bool,
}

impl AtlasRequest {
    /// The grid with the default run settings (those of [`LcoOptions::default`]).
    pub fn at(param: (String, Vec<f64>), speeds: AtlasSpeeds) -> Self {
        let o = LcoOptions::default();
        Self { param, speeds, dt: o.dt, tau_end: o.tau_max, stability: false }
    }
}

/// The harmonics of an atlas point's balance: every harmonic 0..=H (the settled orbit may be
/// asymmetric), H that of [`Harmonics::default`].
pub fn atlas_harmonics() -> Harmonics {
    Harmonics { all: true, ..Harmonics::default() }
}

/// The balanced orbit of a periodic atlas point and its Floquet stability.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AtlasOrbit {
    /// The balance converged from the settled state.
    Solved {
        /// Half the peak-to-peak of θ of the balanced orbit, degrees.
        amplitude_deg: f64,
        /// Floquet-stable within [`STABILITY_TOL`].
        stable: bool,
        /// |μ| = exp(Re σ · T) of the largest multiplier besides the phase mode, T = 2π/ω.
        leading_multiplier: f64,
    },
    /// The balance or the stability computation failed at this point (the columns are null).
    Failed,
}

/// One grid point of an atlas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtlasPoint {
    /// The param's value.
    pub value: f64,
    /// U/U_L (`None` when the point's case has no flutter or divergence speed).
    pub speed_ratio: Option<f64>,
    /// Free-stream U* = U/(b ω_α) of the run (`None` when a ratio was asked for and the case
    /// has no flutter speed: nothing was run).
    pub speed: Option<f64>,
    /// What the motion settled into (`None`: no run, see `speed`).
    pub lco: Option<Lco>,
    /// The balanced orbit and its stability, for a periodic point when the request asked for
    /// stability (`None` otherwise).
    pub orbit: Option<AtlasOrbit>,
}

impl AtlasPoint {
    /// The reduced frequency ω b/U∞ of the oscillation: its angular frequency per unit
    /// free-stream reduced time U∞ t/b,
    ///
    /// ω b/U∞ = (ω/ω_α) · (b ω_α/U∞) = (ω/ω_α)/U*,
    ///
    /// with U* the free-stream speed (not the normal speed U_n = U∞ cos Λ that the model's
    /// reduced time τ = U_n t/b uses: per unit τ the frequency is (ω/ω_α)/U_n* = 2π/T_τ).
    /// `None` when there is no oscillation (rest, divergence, no run).
    pub fn reduced_frequency(&self) -> Option<f64> {
        Some(super::reduced_frequency(self.lco?.frequency_ratio?, self.speed?))
    }
}

/// One row per grid point, param outer and speed inner.
#[derive(Debug, Clone, PartialEq)]
pub struct AtlasRecord {
    /// The param's TOML key (`wing.sweep_deg`).
    pub param: &'static str,
    /// The points done, in grid order (all of them unless interrupted).
    pub points: Vec<AtlasPoint>,
    /// Points asked for.
    pub requested: usize,
    /// Whether the stability columns were asked for.
    pub stability: bool,
}

impl AtlasRecord {
    /// Periodic points whose balance or stability failed.
    pub fn orbits_failed(&self) -> usize {
        self.points.iter().filter(|p| p.orbit == Some(AtlasOrbit::Failed)).count()
    }
}

/// The columns after the param's: the speed, then the motion.
const MOTION: [Column; 11] = [
    col("speed_ratio", "", OptFloat, "U/U_L(param) (null when the point's case has no flutter point)"),
    col("speed", "U*", OptFloat, "free-stream speed U/(b ω_α) (null when not run: no flutter point)"),
    col(
        "kind",
        "",
        Text,
        "lco, equilibrium, aperiodic (not period-k; not classified in a sweep), divergent, or no-flutter (not run: no U_L)",
    ),
    MOTION_COLUMNS[1],
    MOTION_COLUMNS[2],
    MOTION_COLUMNS[3],
    MOTION_COLUMNS[4],
    col("reduced_frequency", "", OptFloat, "ω b/U∞ = (ω/ω_α)/U*: per unit free-stream reduced time U∞ t/b"),
    col("period_k", "", Int, "distinct pitch maxima per period: 1 for a period-1 LCO, 0 without oscillation"),
    col("converged", "", OptBool, "whether the transient settled before the τ limit (null when not run)"),
    col(
        "valid",
        "",
        OptBool,
        "peak pitch |mean| + amplitude within the model's validity, 15° (small angles, attached flow; null when not run)",
    ),
];

/// The generic statement: a param column named `param`. [`AtlasRecord::table`] names it after
/// the field ([`atlas_columns`]).
const COLUMNS: [Column; 12] = {
    let mut c = [col("param", "", Float, "the param's value"); 12];
    let mut i = 0;
    while i < MOTION.len() {
        c[i + 1] = MOTION[i];
        i += 1;
    }
    c
};

/// The columns `--stability` / `stability=True` adds after the motion's.
pub const STABILITY_COLUMNS: [Column; 3] = [
    col(
        "hb_amplitude_deg",
        "deg",
        OptFloat,
        "half the peak-to-peak of θ of the harmonic-balance orbit from the settled state (null: not periodic, or the balance failed)",
    ),
    col("stable", "", OptBool, "Floquet-stable (null: not periodic, or the balance failed)"),
    col(
        "leading_multiplier",
        "",
        OptFloat,
        "|μ| of the largest Floquet multiplier besides the phase mode: < 1 stable (null: not periodic, or the balance failed)",
    ),
];

/// The generic statement with the stability columns.
const STABILITY_TABLE: [Column; 15] = {
    let mut c = [COLUMNS[0]; 15];
    let mut i = 0;
    while i < COLUMNS.len() {
        c[i] = COLUMNS[i];
        i += 1;
    }
    let mut j = 0;
    while j < STABILITY_COLUMNS.len() {
        c[COLUMNS.len() + j] = STABILITY_COLUMNS[j];
        j += 1;
    }
    c
};

/// The kind of a point not run.
pub const NO_FLUTTER: &str = "no-flutter";

/// The columns of an atlas over the field with TOML key `key`: the field's keyword (`sweep_deg`),
/// unit and meaning first, then the speed and the motion; built once for all fields.
pub fn atlas_columns(key: &str) -> &'static [Column] {
    atlas_columns_for(key, false)
}

/// [`atlas_columns`], with the [`STABILITY_COLUMNS`] at the end when `stability` is set.
pub fn atlas_columns_for(key: &str, stability: bool) -> &'static [Column] {
    use std::sync::OnceLock;
    type Sets = Vec<(&'static str, [Column; 12], [Column; 15])>;
    static ALL: OnceLock<Sets> = OnceLock::new();
    let all = ALL.get_or_init(|| {
        crate::fields::FIELDS
            .iter()
            .map(|f| {
                let (mut c, mut s) = (COLUMNS, STABILITY_TABLE);
                c[0] = col(f.keyword, f.unit, Float, f.doc);
                s[0] = c[0];
                (f.key, c, s)
            })
            .collect()
    });
    match (all.iter().find(|(k, _, _)| *k == key), stability) {
        (Some((_, c, _)), false) => &c[..],
        (Some((_, _, s)), true) => &s[..],
        (None, false) => &COLUMNS[..],
        (None, true) => &STABILITY_TABLE[..],
    }
}

impl Record for AtlasRecord {
    const COLUMNS: &'static [Column] = &COLUMNS;
    fn rows(&self) -> Vec<Vec<Value>> {
        self.points
            .iter()
            .map(|p| {
                let mut row = std::vec![Value::float(p.value), Value::opt(p.speed_ratio), Value::opt(p.speed)];
                match &p.lco {
                    None => row.extend([
                        Value::text(NO_FLUTTER),
                        Value::Null,
                        Value::Null,
                        Value::Null,
                        Value::Null,
                        Value::Null,
                        Value::int(0),
                        Value::Null,
                        Value::Null,
                    ]),
                    Some(l) => {
                        let divergent = l.kind == LcoKind::Divergent;
                        let unless = |x: f64| if divergent { Value::Null } else { Value::float(x) };
                        row.extend([
                            Value::text(l.kind.as_str()),
                            unless(l.amplitude_deg),
                            unless(l.mean_deg),
                            unless(l.plunge_amplitude),
                            Value::opt(l.frequency_ratio),
                            Value::opt(p.reduced_frequency()),
                            Value::int(l.period_k),
                            Value::Bool(l.converged),
                            Value::Bool(crate::lco::within_validity(l.amplitude_deg, l.mean_deg)),
                        ]);
                    }
                }
                if self.stability {
                    match p.orbit {
                        Some(AtlasOrbit::Solved { amplitude_deg, stable, leading_multiplier }) => row.extend([
                            Value::float(amplitude_deg),
                            Value::Bool(stable),
                            Value::float(leading_multiplier),
                        ]),
                        _ => row.extend([Value::Null, Value::Null, Value::Null]),
                    }
                }
                row
            })
            .collect()
    }
    fn notes(&self) -> Vec<String> {
        let failed = self.orbits_failed();
        if failed == 0 {
            return Vec::new();
        }
        let periodic = self.points.iter().filter(|p| p.orbit.is_some()).count();
        std::vec![std::format!(
            "harmonic balance failed at {failed} of {periodic} periodic points: their hb_amplitude_deg, stable and \
             leading_multiplier are null"
        )]
    }
    fn warnings(&self) -> Vec<String> {
        super::schema::interrupted(self.points.len(), self.requested, "points").into_iter().collect()
    }
    /// The param column named after the field (its keyword, e.g. `sweep_deg`).
    fn table(&self) -> Table {
        Table {
            columns: atlas_columns_for(self.param, self.stability),
            single: false,
            rows: self.rows(),
            notes: self.notes(),
            warnings: self.warnings(),
        }
    }
}

/// A param value's single-mode system (`None` for several modes) and its linear flutter or
/// divergence point (`None` when stable up to the search limit).
type Solved = (Option<Aeroelastic>, Option<Flutter>);

/// A grid point's case: `case` with the param set, validated.
fn case_at(case: &Case, field: &crate::fields::Field, value: f64) -> Result<Case, Error> {
    let mut c = *case;
    c.set(field.key, value)?;
    c.validate()?;
    Ok(c)
}

/// The atlas: at each param value, the case's linear flutter (or divergence) speed U_L, then at
/// each speed the motion a run from the case's initial condition settles into, every point
/// [`super::lco`] at that case and speed bit for bit. The flutter solves run in parallel, the
/// runs on lockstep lanes ([`crate::settle`], lanes refilled across param values); rows come in
/// grid order (param outer, speed inner) whatever the thread count.
///
/// A param value whose case has no flutter point (stable up to the search limit) gives, for
/// speed ratios, rows of kind `no-flutter` with nulls (nothing is run there); for free speeds its
/// points run as usual with a null speed ratio. A stop leaves out the points not finished; an
/// error is the first failing point's in grid order.
///
/// With several modes a param value's boundary is the several-mode one and each point is the
/// measurement of [`super::lco`] with those modes bit for bit, one run per point in parallel
/// (the lockstep lanes take one mode of each); with `stability` the orbit columns are those of
/// [`super::hb`] for several modes (the condensed balance from the settled state, Hill's
/// method).
pub fn atlas(case: &Case, request: &AtlasRequest, control: &Control<'_>) -> Result<AtlasRecord, Error> {
    let r = request;
    let (name, values) = (&r.param.0, &r.param.1);
    let field = match crate::fields::field(name) {
        Some(f) if f.is_number() => f,
        _ => return Err(Error::UnknownField { field: "param" }),
    };
    if values.is_empty() {
        return Err(Error::InvalidArgument { name: "param", value: 0.0, allowed: "give at least one value" });
    }
    let speeds = r.speeds.values();
    check(
        "points",
        values.len() as f64 * speeds.len() as f64,
        MAX_SWEEP_POINTS as f64,
        "give fewer values in --param / param= or in --speed-ratio, --speed / speed_ratio=, speed=",
    )?;
    match &r.speeds {
        AtlasSpeeds::Ratios(v) => super::speed::check_speed_ratios(v)?,
        AtlasSpeeds::Free(v) => {
            if v.is_empty() {
                return Err(Error::InvalidArgument { name: "speed", value: 0.0, allowed: "give at least one speed" });
            }
            for &u in v {
                Speed::free_speed(u)?;
            }
        }
    }
    SimulateRequest { dt: r.dt, tau_end: r.tau_end, every: u64::MAX, ..SimulateRequest::default() }.size()?;
    // Every param value's case, checked before anything runs (the error names the field).
    let cases = values.iter().map(|&v| case_at(case, field, v)).collect::<Result<Vec<_>, _>>()?;
    // Each case's flutter point, in parallel; errors in param order. A case with several modes
    // has no single-mode system: its boundary is the several-mode one.
    let solved: Vec<Result<Solved, Error>> = cases
        .par_iter()
        .map(|c| {
            if !ModeCounts::of(c).single() {
                crate::multimode::ModalSystem::new(c)?;
                let f = crate::multimode::boundary(c, &FlutterOptions::default())?;
                return Ok((None, Some(f).filter(|f| f.kind != FlutterKind::Stable)));
            }
            let sys = Aeroelastic::new(c)?;
            let f = flutter_of(&sys, &FlutterOptions::default())?;
            Ok((Some(sys), Some(f).filter(|f| f.kind != FlutterKind::Stable)))
        })
        .collect();
    // The grid points and their runs, in grid order; each point's param index. One mode of
    // each runs on lockstep lanes (`work`), several modes one run per point (`several`).
    let mut points = Vec::with_capacity(values.len() * speeds.len());
    let mut at_param = Vec::with_capacity(values.len() * speeds.len());
    let mut systems = Vec::with_capacity(values.len());
    let mut flutters = Vec::with_capacity(values.len());
    let mut work = Vec::new();
    let mut several = Vec::new();
    for (j, ((&value, c), solved)) in values.iter().zip(&cases).zip(solved).enumerate() {
        let (sys, flutter) = solved?;
        let x0 = initial_state(c);
        for &s in speeds {
            // U* as `Speed::resolve` gives it for `ops::lco` (ratios and free speeds were
            // checked above).
            let (speed, speed_ratio) = match (&r.speeds, flutter) {
                (AtlasSpeeds::Ratios(_), None) => (None, None),
                (AtlasSpeeds::Ratios(_), Some(f)) => (Some(Speed::ratio_speed(s, &f)?), Some(s)),
                (AtlasSpeeds::Free(_), f) => (Some(s), f.map(|f| s / f.speed)),
            };
            if let Some(u) = speed {
                match &sys {
                    Some(sys) => work.push(crate::settle::Work { model: sys.at_speed(u)?, x0, forced: true }),
                    None => several.push((j, u)),
                }
            }
            points.push(AtlasPoint { value, speed_ratio, speed, lco: None, orbit: None });
            at_param.push(j);
        }
        systems.push(sys);
        flutters.push(flutter);
    }
    let options = LcoOptions { dt: r.dt, tau_max: r.tau_end, ..LcoOptions::default() };
    let mut done = crate::sweep::settle_all(&work, &options, None, control)?.into_iter();
    let several_runs: Vec<(&Case, f64)> = several.iter().map(|&(j, u)| (&cases[j], u)).collect();
    let mut done_several = super::time_domain::lco_several_all(&several_runs, &options, control)?.into_iter();
    let requested = points.len();
    let mut kept = Vec::with_capacity(requested);
    for (mut p, j) in points.into_iter().zip(at_param) {
        if p.speed.is_none() {
            // Not run: done at once.
            control.tick();
        } else {
            // Interrupted runs leave their points out.
            let next = if systems[j].is_some() { done.next().map(|d| d.map(|d| d.0)) } else { done_several.next() };
            let Some(Some(lco)) = next else { continue };
            p.lco = Some(lco);
        }
        kept.push((p, j));
    }
    if r.stability {
        // Every periodic point's orbit, in parallel; collected in grid order. `None`: not done
        // (a stop came first).
        let layout = atlas_harmonics().layout()?;
        let orbits: Vec<Option<Option<AtlasOrbit>>> = kept
            .par_iter()
            .map(|(p, j)| {
                let orbit = match (&p.lco, p.speed) {
                    (Some(l), Some(u)) if l.kind == LcoKind::Lco => {
                        if control.stopped() {
                            return None;
                        }
                        let orbit = match &systems[*j] {
                            Some(sys) => orbit_of(sys, u, l, layout),
                            None => orbit_several(&cases[*j], u, flutters[*j].as_ref(), l, layout),
                        };
                        Some(orbit.unwrap_or(AtlasOrbit::Failed))
                    }
                    _ => None,
                };
                control.tick();
                Some(orbit)
            })
            .collect();
        // A stop keeps the points before the first one not done.
        let first_missing = orbits.iter().position(Option::is_none).unwrap_or(kept.len());
        kept.truncate(first_missing);
        for ((p, _), o) in kept.iter_mut().zip(orbits) {
            p.orbit = o.flatten();
        }
    }
    let points = kept.into_iter().map(|(p, _)| p).collect();
    Ok(AtlasRecord { param: field.key, points, requested, stability: r.stability })
}

/// The orbit of a settled periodic point `lco` of a several-mode `case` at U* = `speed`: the
/// condensed balance and the monodromy matrix's stability that [`super::hb`] computes for
/// several modes ([`super::periodic::several_orbit`]), with the columns of [`orbit_of`].
fn orbit_several(
    case: &Case,
    speed: f64,
    flutter: Option<&Flutter>,
    lco: &Lco,
    layout: Layout,
) -> Result<AtlasOrbit, Error> {
    let (solution, exponents) = super::periodic::several_orbit(case, speed, flutter, lco, layout, Method::Monodromy)?;
    Ok(orbit_from(&solution, &exponents))
}

/// The orbit a settled periodic point `lco` of `sys` at U* = `speed` lies on, by harmonic
/// balance from its final state, and its Floquet stability by the monodromy matrix.
fn orbit_of(sys: &Aeroelastic, speed: f64, lco: &Lco, layout: Layout) -> Result<AtlasOrbit, Error> {
    use crate::harmonic_balance::{HbOptions, guess_from_state, solve};
    let model = sys.at_speed(speed)?;
    let ratio = lco.frequency_ratio.ok_or(Error::InvalidArgument {
        name: "frequency_ratio",
        value: f64::NAN,
        allowed: "a periodic point has a frequency",
    })?;
    let guess = guess_from_state(&model, layout, &lco.state, ratio / model.speed_normal())?;
    let solution = solve(&model, &guess, &HbOptions::default())?;
    let exponents = crate::continuation::stability(sys, &solution, Method::Monodromy)?;
    Ok(orbit_from(&solution, &exponents))
}

/// The atlas's columns of a balanced orbit with its Floquet exponents: the amplitude of θ, the
/// stability within [`STABILITY_TOL`] and |μ| = exp(Re σ · T) of the leading multiplier besides
/// the phase mode; [`AtlasOrbit::Failed`] when either is not finite.
fn orbit_from(solution: &crate::harmonic_balance::HarmonicBalance, exponents: &[num_complex::Complex64]) -> AtlasOrbit {
    let period = 2.0 * core::f64::consts::PI / solution.omega;
    let amplitude_deg = solution.extent().amplitude.to_degrees();
    let leading_multiplier = libm::exp(crate::floquet::leading_real_part(exponents) * period);
    if !(amplitude_deg.is_finite() && leading_multiplier.is_finite()) {
        return AtlasOrbit::Failed;
    }
    AtlasOrbit::Solved {
        amplitude_deg,
        stable: crate::floquet::is_stable(exponents, STABILITY_TOL),
        leading_multiplier,
    }
}
