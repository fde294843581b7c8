//! Periodic-orbit operations: one limit cycle by harmonic balance, the continued branch, and
//! the jumps it implies.

use super::schema::{Column, Kind::*, Record, SPEED, SPEED_RATIO, VALID, Value, col};
use super::speed::{Speed, SpeedPoint, resolve_speed};
use super::time_domain::MOTION_COLUMNS;
use crate::case::Case;
use crate::continuation::{Branch, BranchEnd, BranchOptions, JumpOptions, Jumps, Label};
use crate::control::Control;
use crate::error::{Error, Shown};
use crate::harmonic_balance::{HarmonicBalance, HarmonicSet, HbOptions, Layout};
use crate::lco::within_validity;
use crate::model::Aeroelastic;
use num_complex::Complex64;
use std::borrow::Cow;
use std::format;
use std::string::String;
use std::vec;
use std::vec::Vec;

pub use crate::floquet::{Method, STABILITY_TOL};

/// Share of the top retained harmonic in the motion above which a balance is flagged as not
/// converged in H: the error of a truncated Fourier series is of the order of its first dropped
/// term, and the top retained one bounds it for the geometric decay of smooth orbits.
pub const TRUNCATION_WARN: f64 = 1e-3;

/// The harmonics a balance carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Harmonics {
    /// Highest harmonic H (1..=25).
    pub harmonics: usize,
    /// Every harmonic 0..=H (the constant and even terms: asymmetric LCOs), not only the odd
    /// ones.
    pub all: bool,
}

impl Default for Harmonics {
    fn default() -> Self {
        Self { harmonics: 9, all: false }
    }
}

impl Harmonics {
    /// The harmonic set.
    pub fn set(&self) -> HarmonicSet {
        if self.all { HarmonicSet::All } else { HarmonicSet::Odd }
    }
    /// The validated layout.
    pub fn layout(&self) -> Result<Layout, Error> {
        Layout::new(self.set(), self.harmonics).map_err(|_| Error::InvalidArgument {
            name: "harmonics",
            value: self.harmonics as f64,
            allowed: "must be 1..=25",
        })
    }
}

/// One limit cycle by Newton harmonic balance.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HbRequest {
    /// The speed.
    pub speed: Speed,
    /// The harmonics.
    pub harmonics: Harmonics,
    /// How the Floquet stability is computed.
    pub floquet: Method,
}

/// A limit cycle by harmonic balance, with its Floquet stability.
#[derive(Debug, Clone, PartialEq)]
pub struct HbRecord {
    /// The speed.
    pub speed: SpeedPoint,
    /// The harmonics asked for.
    pub harmonics: Harmonics,
    /// The balance.
    pub solution: HarmonicBalance,
    /// Floquet exponents per unit τ (with several modes: the eight of largest real part).
    pub exponents: [Complex64; 8],
    /// Stable within [`STABILITY_TOL`].
    pub stable: bool,
    /// Largest real part of the exponents besides the phase mode.
    pub leading_exponent: f64,
}

impl Record for HbRecord {
    const COLUMNS: &'static [Column] = &[
        MOTION_COLUMNS[0],
        MOTION_COLUMNS[1],
        MOTION_COLUMNS[2],
        MOTION_COLUMNS[3],
        MOTION_COLUMNS[4],
        MOTION_COLUMNS[5],
        MOTION_COLUMNS[6],
        col("harmonics", "", Int, "highest harmonic H"),
        col("all_harmonics", "", Bool, "all harmonics 0..H carried (else the odd ones)"),
        col("residual", "", Float, "largest equation residual at the solution"),
        col("truncation", "", Float, "share of the top retained harmonic in the motion"),
        col("stable", "", Bool, "Floquet-stable"),
        col("leading_exponent", "1/τ", Float, "largest real part of the Floquet exponents besides the phase mode"),
        SPEED,
        SPEED_RATIO,
        VALID,
    ];
    const SINGLE: bool = true;
    fn rows(&self) -> Vec<Vec<Value>> {
        let s = &self.solution;
        let e = s.extent();
        vec![vec![
            Value::text("lco"),
            Value::float(e.amplitude.to_degrees()),
            Value::float(e.mean.to_degrees()),
            Value::float(e.plunge_amplitude),
            Value::float(s.frequency_ratio()),
            Value::Int(1),
            Value::Null,
            Value::int(self.harmonics.harmonics),
            Value::Bool(self.harmonics.all),
            Value::float(s.residual),
            Value::float(s.truncation()),
            Value::Bool(self.stable),
            Value::float(self.leading_exponent),
            Value::float(self.speed.speed),
            Value::opt(self.speed.speed_ratio),
            Value::Bool(within_validity(e.amplitude.to_degrees(), e.mean.to_degrees())),
        ]]
    }
    fn notes(&self) -> Vec<String> {
        let mut notes = Vec::new();
        let t = self.solution.truncation();
        if t > TRUNCATION_WARN {
            notes.push(format!(
                "the top harmonic carries {t:.1e} of the motion: raise --harmonics for a converged answer"
            ));
        }
        notes
    }
}

/// The limit cycle at one speed, started from the motion a time-domain run settles into, with
/// its Floquet stability.
///
/// ```
/// use sweptwing_core::Case;
/// use sweptwing_core::ops::{self, Control, HbRequest, LcoRequest, Speed};
///
/// let case = Case::eken_kaya_2015();
/// let speed = Speed::Ratio(1.2);
/// let hb = ops::hb(&case, &HbRequest { speed, ..HbRequest::default() }, &Control::NONE)?;
/// assert!(hb.stable && hb.solution.residual < 1e-10);
/// // The balanced orbit is the one time marching settles into.
/// let rk4 = ops::lco(&case, &LcoRequest { speed, ..LcoRequest::default() }, &Control::NONE)?.lco;
/// let amplitude = hb.solution.extent().amplitude.to_degrees();
/// assert!((amplitude - rk4.amplitude_deg).abs() < 1e-3 * rk4.amplitude_deg);
/// # Ok::<(), sweptwing_core::Error>(())
/// ```
pub fn hb(case: &Case, request: &HbRequest, control: &Control<'_>) -> Result<HbRecord, Error> {
    let layout = request.harmonics.layout()?;
    if !crate::galerkin::ModeCounts::of(case).single() {
        return hb_several(case, request, layout, control);
    }
    let sys = Aeroelastic::new(case)?;
    let speed = resolve_speed(&sys, request.speed)?;
    let solution =
        crate::harmonic_balance::solve_at(&sys, speed.speed, layout, speed.flutter.as_ref(), &HbOptions::default())?;
    let exponents = crate::continuation::stability(&sys, &solution, request.floquet)?;
    Ok(HbRecord::new(speed, request.harmonics, solution, &exponents))
}

/// [`hb`] at each of `speeds` (the speed of `request` is ignored), in parallel: the limit cycle
/// by harmonic balance and its Floquet stability at every speed, one record per speed in input
/// order, each equal to the single call's bit for bit (every point runs [`hb`] itself). At least
/// one speed and at most [`super::limits::MAX_SWEEP_POINTS`]; each finished point ticks the
/// progress of `control`, and a stop gives [`Error::Interrupted`]. A point whose Newton iteration
/// does not converge fails the whole call (the first such point in input order).
pub fn hb_at_speeds(
    case: &Case,
    request: &HbRequest,
    speeds: &[Speed],
    control: &Control<'_>,
) -> Result<Vec<HbRecord>, Error> {
    super::at_speeds(speeds, control, |speed| hb(case, &HbRequest { speed, ..*request }, control))
}

impl HbRecord {
    /// The record of an orbit with its exponents: stable within [`STABILITY_TOL`], and the
    /// leading real part besides the phase mode.
    fn new(speed: SpeedPoint, harmonics: Harmonics, solution: HarmonicBalance, exponents: &[Complex64]) -> Self {
        Self {
            speed,
            harmonics,
            stable: crate::floquet::is_stable(exponents, STABILITY_TOL),
            leading_exponent: crate::floquet::leading_real_part(exponents),
            solution,
            exponents: core::array::from_fn(|i| exponents[i]),
        }
    }
}

/// [`hb`] with several modes: the balance on ξ₁ and θ₁ with the linear higher modes condensed
/// out exactly, started from the time-domain LCO at the speed, with the stability of the full
/// 4(N + M)-state system by the method asked for ([`several_orbit`], which the atlas's
/// stability columns call as well). The record keeps the eight exponents of largest real part.
fn hb_several(case: &Case, request: &HbRequest, layout: Layout, control: &Control<'_>) -> Result<HbRecord, Error> {
    case.validate()?;
    let speed = super::speed::resolve_speed_of_case(case, request.speed)?;
    let run = super::time_domain::lco(
        case,
        &super::time_domain::LcoRequest { speed: Speed::Free(speed.speed), ..Default::default() },
        control,
    )?
    .lco;
    let (solution, exponents) =
        several_orbit(case, speed.speed, speed.flutter.as_ref(), &run, layout, request.floquet)?;
    Ok(HbRecord::new(speed, request.harmonics, solution, &exponents))
}

/// The limit cycle of a several-mode `case` at free-stream U* = `speed` and its stability: the
/// balance on ξ₁ and θ₁ with the linear higher modes condensed out exactly
/// ([`crate::multimode::CondensedSystem`]), started from the time-domain measurement `run` at
/// that speed (its amplitude and frequency on the flutter mode's shape) when it is an LCO, else
/// from the flutter mode itself; the 4(N + M) Floquet exponents of the full state by `method`
/// ([`crate::continuation::stability_of_several`]), largest real part first. `flutter` is the
/// case's linear boundary when it has one (`None`: computed here for its mode shape).
pub(crate) fn several_orbit(
    case: &Case,
    speed: f64,
    flutter: Option<&crate::flutter::Flutter>,
    run: &crate::lco::Lco,
    layout: Layout,
    method: Method,
) -> Result<(HarmonicBalance, Vec<Complex64>), Error> {
    use crate::harmonic_balance::{MODE_START_AMPLITUDE, guess_from_mode, solve};
    let flutter = match flutter {
        Some(f) => *f,
        None => crate::multimode::boundary(case, &crate::flutter::FlutterOptions::default())?,
    };
    let sys = crate::multimode::ModalSystem::new(case)?;
    let un = speed * case.cos_sweep();
    let (omega, amplitude) = match run.frequency_ratio {
        Some(w) if run.kind == crate::lco::LcoKind::Lco => (w / un, run.amplitude_deg.to_radians()),
        _ => (flutter.eigenvalue.im, MODE_START_AMPLITUDE),
    };
    let guess = guess_from_mode(layout, un, omega, flutter.eigenvector[0], amplitude);
    let solution = solve(&crate::multimode::CondensedSystem::new(&sys, un), &guess, &HbOptions::default())?;
    let exponents = crate::continuation::stability_of_several(&sys, &solution, method)?;
    Ok((solution, exponents))
}

/// The LCO branch from the flutter point (or from a given speed) by continuation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchRequest {
    /// Continue up to this speed ratio U/U_L (with `from`: towards it, above or below).
    pub to: f64,
    /// Start from the limit cycle at this speed ratio instead of the Hopf point (needed for
    /// piecewise-linear springs: freeplay LCOs have no Hopf onset).
    pub from: Option<f64>,
    /// The harmonics.
    pub harmonics: Harmonics,
    /// Compute the Floquet stability of every point.
    pub stability: bool,
    /// How the Floquet stability is computed.
    pub floquet: Method,
    /// Most points of the branch (ends with `max-points`; at least 3).
    pub max_points: usize,
}

impl Default for BranchRequest {
    fn default() -> Self {
        Self {
            to: BranchOptions::default().to,
            from: None,
            harmonics: Harmonics::default(),
            stability: true,
            floquet: Method::default(),
            max_points: BranchOptions::default().max_points,
        }
    }
}

impl BranchRequest {
    fn options(&self) -> Result<BranchOptions, Error> {
        let layout = self.harmonics.layout()?;
        if self.from.is_none() && !(self.to.is_finite() && self.to > 1.0) {
            return Err(Error::InvalidArgument { name: "to", value: self.to, allowed: "must be a speed ratio > 1" });
        }
        Ok(BranchOptions {
            harmonics: self.harmonics.harmonics,
            set: layout.set(),
            to: self.to,
            stability: self.stability,
            floquet: self.floquet,
            from: self.from,
            max_points: self.max_points,
            ..BranchOptions::default()
        })
    }
}

/// The name users see for why a continuation stopped.
pub fn branch_end_name(end: BranchEnd) -> &'static str {
    match end {
        BranchEnd::Reached => "reached",
        BranchEnd::TurnedBack => "turned-back",
        BranchEnd::StepTooSmall => "step-too-small",
        BranchEnd::MaxPoints => "max-points",
        BranchEnd::Grazing => "grazing",
        BranchEnd::Unbounded => "unbounded",
        BranchEnd::Equilibrium => "equilibrium",
    }
}

fn branch_end_sentence(end: BranchEnd) -> &'static str {
    match end {
        BranchEnd::Reached => "reached the requested speed",
        BranchEnd::TurnedBack => "stopped: the branch turned back below flutter",
        BranchEnd::StepTooSmall => "stopped: the step fell below its minimum",
        BranchEnd::MaxPoints => "stopped at the point limit",
        BranchEnd::Grazing => {
            "stopped: the orbit grazes the edge of the gap (below, it no longer leaves one linear piece)"
        }
        BranchEnd::Unbounded => "stopped: the amplitude grew past 2 pi rad (the outer linear flutter speed)",
        BranchEnd::Equilibrium => "stopped: the amplitude shrank to zero (the Hopf point)",
    }
}

/// A continued branch and the case it belongs to.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchRecord {
    /// The branch.
    pub branch: Branch,
    /// The case (for speeds in m/s).
    pub case: Case,
}

impl BranchRecord {
    /// Why the continuation stopped, as users see it.
    pub fn end(&self) -> &'static str {
        branch_end_name(self.branch.end)
    }
}

impl Record for BranchRecord {
    const COLUMNS: &'static [Column] = &[
        col("speed_ratio", "", Float, "U/U_L"),
        SPEED,
        col("velocity_m_s", "m/s", OptFloat, "the speed in m/s (null without a reference)"),
        col("frequency_rad_s", "rad/s", OptFloat, "the frequency ω in rad/s (null without [wing.dimensional])"),
        col("frequency_hz", "Hz", OptFloat, "the frequency ω/(2π) in Hz (null without [wing.dimensional])"),
        col("amplitude_deg", "deg", Float, "half the peak-to-peak of θ"),
        col("mean_deg", "deg", Float, "mean of θ"),
        col("plunge_amplitude", "b", Float, "half the peak-to-peak of ξ"),
        col("frequency_ratio", "", Float, "ω/ω_α"),
        col("stable", "", OptBool, "Floquet stability (null where not computed)"),
        col("leading_exponent", "1/τ", OptFloat, "largest real part of the Floquet exponents besides the phase mode"),
        col("label", "", OptText, "hopf, fold, period-doubling, neimark-sacker, branch-point"),
        col("label_at", "", OptFloat, "for a labelled stability change, the interpolated U/U_L of the crossing"),
        col("truncation", "", Float, "share of the top retained harmonic"),
        VALID,
    ];
    fn rows(&self) -> Vec<Vec<Value>> {
        self.branch
            .points
            .iter()
            .map(|p| {
                vec![
                    Value::float(p.speed_ratio),
                    Value::float(p.speed),
                    Value::opt(self.case.velocity_m_s(p.speed)),
                    Value::opt(self.case.frequency_rad_s(p.frequency_ratio)),
                    Value::opt(self.case.frequency_hz(p.frequency_ratio)),
                    Value::float(p.amplitude_deg),
                    Value::float(p.mean_deg),
                    Value::float(p.plunge_amplitude),
                    Value::float(p.frequency_ratio),
                    Value::opt_bool(p.stable),
                    Value::opt(p.leading_exponent),
                    p.label.map_or(Value::Null, |l| Value::text(l.as_str())),
                    Value::opt(p.label_at),
                    Value::float(p.truncation),
                    Value::Bool(within_validity(p.amplitude_deg, p.mean_deg)),
                ]
            })
            .collect()
    }
    fn notes(&self) -> Vec<String> {
        let b = &self.branch;
        if b.hopf_coefficient.is_nan() {
            let (first, last) = (b.points.first(), b.points.last());
            return vec![format!(
                "branch started at U/U_L = {} (outer linear flutter U*_L = {}); continuation {} at U/U_L = {}, \
                 amplitude {} deg; {} fold(s)",
                first.map_or(f64::NAN, |p| p.speed_ratio),
                Shown(b.flutter.speed),
                branch_end_sentence(b.end),
                last.map_or(f64::NAN, |p| p.speed_ratio),
                last.map_or(f64::NAN, |p| p.amplitude_deg),
                b.points.iter().filter(|p| p.label == Some(Label::Fold)).count()
            )];
        }
        vec![format!(
            "{} onset at U*_L = {} (hopf coefficient {:.4}); continuation {}",
            b.criticality.as_str(),
            Shown(b.flutter.speed),
            b.hopf_coefficient,
            branch_end_sentence(b.end)
        )]
    }
}

/// The LCO branch from the flutter point up to `request.to`.
///
/// ```
/// use sweptwing_core::Case;
/// use sweptwing_core::continuation::Criticality;
/// use sweptwing_core::ops::{self, BranchRequest, Control};
///
/// let request = BranchRequest { to: 1.3, stability: false, ..BranchRequest::default() };
/// let b = ops::branch(&Case::eken_kaya_2015(), &request, &Control::NONE)?.branch;
/// // The hardening cubic spring: small stable LCOs grow from the flutter (Hopf) point.
/// assert_eq!(b.criticality, Criticality::Supercritical);
/// let (first, last) = (&b.points[0], &b.points[b.points.len() - 1]);
/// assert!((first.speed_ratio - 1.0).abs() < 0.05 && first.amplitude_deg < 5.0);
/// assert!(last.speed_ratio >= 1.29 && last.amplitude_deg > first.amplitude_deg);
/// # Ok::<(), sweptwing_core::Error>(())
/// ```
pub fn branch(case: &Case, request: &BranchRequest, control: &Control<'_>) -> Result<BranchRecord, Error> {
    let options = request.options()?;
    Ok(BranchRecord { branch: crate::continuation::branch_with(case, &options, control)?, case: *case })
}

/// Jumps and bistable ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JumpsRequest {
    /// Sweep up to this speed ratio U/U_L.
    pub to: f64,
    /// Speed-ratio step of the time-domain sweeps.
    pub step: f64,
    /// The harmonics of the branch.
    pub harmonics: Harmonics,
    /// How the branch's Floquet stability is computed.
    pub floquet: Method,
}

impl Default for JumpsRequest {
    fn default() -> Self {
        let o = JumpOptions::default();
        Self { to: o.branch.to, step: o.step, harmonics: Harmonics::default(), floquet: o.branch.floquet }
    }
}

/// One event: a jump, a bistable range or a bifurcation, from the branch or the time domain.
#[derive(Debug, Clone, PartialEq)]
pub struct JumpEvent {
    /// `branch` or `time-domain`.
    pub source: &'static str,
    /// `jump-up`, `jump-down`, `bistable` or a bifurcation label.
    pub event: &'static str,
    /// U/U_L of the event (the start of a bistable range).
    pub speed_ratio: f64,
    /// The end of a bistable range.
    pub speed_ratio_to: Option<f64>,
}

/// Jumps of a case, with the sweeps behind them.
#[derive(Debug, Clone, PartialEq)]
pub struct JumpsRecord {
    /// Everything found.
    pub jumps: Jumps,
    /// The sweep's upper end.
    pub to: f64,
}

impl JumpsRecord {
    /// The events, one per row.
    pub fn events(&self) -> Vec<JumpEvent> {
        let j = &self.jumps;
        let ev = |source, event, speed_ratio, speed_ratio_to| JumpEvent { source, event, speed_ratio, speed_ratio_to };
        let mut out = Vec::new();
        out.extend(j.branch.up.iter().map(|&u| ev("branch", "jump-up", u, None)));
        out.extend(j.branch.down.iter().map(|&d| ev("branch", "jump-down", d, None)));
        out.extend(j.branch.bistable.iter().map(|&(a, b)| ev("branch", "bistable", a, Some(b))));
        out.extend(j.bifurcations.iter().map(|(l, at): &(Label, f64)| ev("branch", l.as_str(), *at, None)));
        out.extend(j.up.iter().map(|&u| ev("time-domain", "jump-up", u, None)));
        out.extend(j.down.iter().map(|&d| ev("time-domain", "jump-down", d, None)));
        out
    }
}

impl Record for JumpsRecord {
    const COLUMNS: &'static [Column] = &[
        col("source", "", Text, "branch or time-domain"),
        col("event", "", Text, "jump-up, jump-down, bistable or a bifurcation label"),
        col("speed_ratio", "", Float, "U/U_L of the event (the start of a bistable range)"),
        col("speed_ratio_to", "", OptFloat, "the end of a bistable range"),
    ];
    fn rows(&self) -> Vec<Vec<Value>> {
        self.events()
            .into_iter()
            .map(|e| {
                vec![
                    Value::Text(Cow::Borrowed(e.source)),
                    Value::Text(Cow::Borrowed(e.event)),
                    Value::float(e.speed_ratio),
                    Value::opt(e.speed_ratio_to),
                ]
            })
            .collect()
    }
    fn notes(&self) -> Vec<String> {
        if self.events().is_empty() {
            return vec![format!("no jumps and no bistable range up to U/U_L = {}", Shown(self.to))];
        }
        Vec::new()
    }
}

/// Jump speeds and bistable ranges from the branch and from time-domain sweeps up and down.
pub fn jumps(case: &Case, request: &JumpsRequest, control: &Control<'_>) -> Result<JumpsRecord, Error> {
    let branch = BranchRequest {
        to: request.to,
        from: None,
        harmonics: request.harmonics,
        stability: true,
        floquet: request.floquet,
        ..BranchRequest::default()
    }
    .options()?;
    let options = JumpOptions { branch, step: request.step, ..JumpOptions::default() };
    Ok(JumpsRecord { jumps: crate::continuation::jumps_with(case, &options, control)?, to: request.to })
}

/// A balanced orbit to sample, as a result object stores it: the speed, the harmonics, the
/// Fourier coefficients and the frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitRequest {
    /// Free-stream U* of the balance.
    pub speed: f64,
    /// The harmonics it carries.
    pub harmonics: Harmonics,
    /// Its Fourier coefficients.
    pub fourier: crate::harmonic_balance::Fourier,
    /// Its frequency ω per unit τ.
    pub omega: f64,
    /// Phases to sample (2..=[`MAX_ORBIT_POINTS`](super::limits::MAX_ORBIT_POINTS)).
    pub points: usize,
}

/// One period of a balanced orbit sampled at `points` equally spaced phases, both ends
/// included: τ from 0 to 2π/ω and the eight states, the lag states from w = x/(ikω + ε).
pub fn orbit(case: &Case, request: &OrbitRequest) -> Result<super::History, Error> {
    use super::limits::MAX_ORBIT_POINTS;
    let points = request.points;
    super::limits::check("points", points as f64, MAX_ORBIT_POINTS as f64, "sample fewer points")?;
    if points < 2 {
        return Err(Error::InvalidArgument { name: "points", value: points as f64, allowed: "must be >= 2" });
    }
    if !(request.omega.is_finite() && request.omega > 0.0) {
        return Err(Error::InvalidArgument { name: "omega", value: request.omega, allowed: "must be > 0" });
    }
    let model = Aeroelastic::new(case)?.at_speed(request.speed)?;
    let solution = HarmonicBalance {
        layout: request.harmonics.layout()?,
        fourier: request.fourier,
        omega: request.omega,
        speed_normal: model.speed_normal(),
        residual: 0.0,
        iterations: 0,
    };
    let mut h = super::History::with_capacity(points);
    for i in 0..points {
        let phase = 2.0 * core::f64::consts::PI * i as f64 / (points - 1) as f64;
        h.tau.push(phase / solution.omega);
        h.states.extend_from_slice(&solution.state_at(&model, phase));
    }
    Ok(h)
}
