//! Time-domain operations: a time history by RK4, and the motion it settles into.

use super::limits::{MAX_ROWS, MAX_STEPS, check};
use super::schema::{CONVERGED, Column, Kind::*, Record, SPEED, SPEED_RATIO, Table, VALID, Value, col};
use super::speed::{Speed, SpeedPoint, resolve_speed};
use crate::case::Case;
use crate::control::Control;
use crate::error::{Error, Shown};
use crate::galerkin::{ModeCounts, ModePairIntegrals};
use crate::integrate::{DecayStop, Dynamics, Rk4, RunOptions, Sink, StopReason, initial_state, run};
use crate::lco::{Lco, LcoKind, LcoOptions, measure_controlled, measure_of, within_validity};
use crate::modal::{ForStateDim, ModalModel, Tip, for_state_dim, tip_amplitudes};
use crate::model::{Aeroelastic, State};
use core::ops::ControlFlow;
use std::format;
use std::string::String;
use std::vec;
use std::vec::Vec;

/// The columns of a time history: τ, the eight states in state order (for several modes the
/// first bending and torsion modes' places), then the tip twist and tip deflection over all the
/// modes. This is the one list of state names.
pub const STATE_COLUMNS: &[Column] = &[
    col("tau", "τ", Float, "reduced time τ = U_n t/b"),
    col("xi", "b", Float, "plunge ξ = h/b"),
    col("xi_rate", "b/τ", Float, "plunge rate ξ′ = dξ/dτ"),
    col("theta", "rad", Float, "tip pitch θ"),
    col("theta_rate", "rad/τ", Float, "pitch rate θ′ = dθ/dτ"),
    col("w1", "", Float, "Wagner lag state w1"),
    col("w2", "", Float, "Wagner lag state w2"),
    col("w3", "", Float, "Wagner lag state w3"),
    col("w4", "", Float, "Wagner lag state w4"),
    col("tip_twist_deg", "deg", Float, "tip twist Σⱼ θⱼ φ_α,j(1) over the torsion modes"),
    col("tip_deflection", "b", Float, "tip deflection Σᵢ ξᵢ φ_h,i(1) over the bending modes"),
];

/// Where the rows of a time history go, one at a time (nothing is kept unless the sink keeps
/// it). Returning `Break` stops the run (e.g. a write failed).
pub trait RowSink {
    /// One sampled state at τ (the eight single-mode places) with `tip` = [tip twist in
    /// degrees, tip deflection in semichords].
    fn row(&mut self, tau: f64, state: &State, tip: [f64; 2]) -> ControlFlow<()>;
}

/// A time history by RK4 from the case's initial condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulateRequest {
    /// The speed.
    pub speed: Speed,
    /// Step dτ.
    pub dt: f64,
    /// End time τ.
    pub tau_end: f64,
    /// Keep every `every`-th step (≥ 1).
    pub every: u64,
    /// Stop once the motion has come to rest.
    pub decay_stop: bool,
    /// Cap on the rows kept or written.
    pub max_rows: u64,
    /// Cap on the steps.
    pub max_steps: u64,
    /// Start from this state (continuing a motion, no initial-value forcing) instead of the
    /// case's initial condition; with several modes the higher modes start at rest.
    pub start: Option<State>,
}

impl Default for SimulateRequest {
    fn default() -> Self {
        Self {
            speed: Speed::Ratio(1.0),
            dt: crate::integrate::DEFAULT_DT,
            tau_end: 1000.0,
            every: 1,
            decay_stop: true,
            max_rows: MAX_ROWS,
            max_steps: MAX_STEPS,
            start: None,
        }
    }
}

impl SimulateRequest {
    /// Steps and rows the run takes at most: (steps, rows).
    pub fn size(&self) -> Result<(u64, u64), Error> {
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(Error::InvalidArgument { name: "dt", value: self.dt, allowed: "must be a finite number > 0" });
        }
        if !(self.tau_end.is_finite() && self.tau_end >= 0.0) {
            return Err(Error::InvalidArgument {
                name: "tau_end",
                value: self.tau_end,
                allowed: "must be a finite number >= 0",
            });
        }
        if self.every == 0 {
            return Err(Error::InvalidArgument { name: "every", value: 0.0, allowed: "must be >= 1" });
        }
        let steps = libm::ceil(self.tau_end / self.dt - 1e-9).max(0.0);
        check(
            "steps",
            steps,
            self.max_steps as f64,
            "raise the cap with --max-steps / max_steps=, or end sooner, or take a larger step",
        )?;
        let rows = libm::floor(steps / self.every as f64) + 1.0;
        check(
            "rows",
            rows,
            self.max_rows as f64,
            "raise the cap with --max-rows / max_rows=, or keep every k-th row, or end sooner",
        )?;
        Ok((steps as u64, rows as u64))
    }
}

/// Why a time history ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SimulateStop {
    /// τ_end reached.
    EndTime,
    /// The motion came to rest.
    Decayed,
    /// The motion left the model's bounds (|θ| beyond 2π or |ξ| beyond 10³, or non-finite).
    Diverged,
    /// Ctrl-C.
    Interrupted,
    /// The row sink stopped it.
    Stopped,
}

impl SimulateStop {
    /// The name users see.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::EndTime => "end-time",
            Self::Decayed => "decayed",
            Self::Diverged => "diverged",
            Self::Interrupted => "interrupted",
            Self::Stopped => "stopped",
        }
    }
}

/// How a time history went (its rows went to the sink).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulateRecord {
    /// The speed of the run.
    pub speed: SpeedPoint,
    /// Why it ended.
    pub stop: SimulateStop,
    /// τ at the end.
    pub tau_end: f64,
    /// Steps taken.
    pub steps: u64,
    /// Rows handed to the sink.
    pub rows: u64,
}

impl Record for SimulateRecord {
    const COLUMNS: &'static [Column] = &[
        col("speed", "U*", Float, "free-stream speed U/(b ω_α) of the run"),
        SPEED_RATIO,
        col("reason", "", Text, "end-time, decayed, diverged, interrupted or stopped"),
        col("tau_end", "τ", Float, "τ at the end"),
        col("steps", "", Int, "RK4 steps taken"),
        col("rows", "", Int, "rows written"),
    ];
    const SINGLE: bool = true;
    fn rows(&self) -> Vec<Vec<Value>> {
        vec![vec![
            Value::float(self.speed.speed),
            Value::opt(self.speed.speed_ratio),
            Value::text(self.stop.as_str()),
            Value::float(self.tau_end),
            Value::int(self.steps),
            Value::int(self.rows),
        ]]
    }
    fn notes(&self) -> Vec<String> {
        let how = match self.stop {
            SimulateStop::EndTime => "reached the end time",
            SimulateStop::Decayed => "decayed to rest (use --no-decay-stop to keep going)",
            SimulateStop::Diverged => "diverged (|theta| beyond 2 pi or a non-finite state)",
            SimulateStop::Interrupted => "interrupted",
            SimulateStop::Stopped => "stopped",
        };
        vec![format!("U* = {}: {how} at tau = {:.6}, {} rows", Shown(self.speed.speed), self.tau_end, self.rows)]
    }
}

/// A [`RowSink`] that keeps every row: τ, the states and the tip values, in one flat buffer
/// each.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct History {
    /// τ of each row.
    pub tau: Vec<f64>,
    /// The states, 8 per row.
    pub states: Vec<f64>,
    /// Tip twist (degrees) and tip deflection, 2 per row.
    pub tips: Vec<f64>,
}

impl History {
    /// Room for `rows` rows (callers pass the request's row count, itself capped).
    pub fn with_capacity(rows: usize) -> Self {
        Self { tau: Vec::with_capacity(rows), states: Vec::with_capacity(8 * rows), tips: Vec::with_capacity(2 * rows) }
    }
    /// The rows, as (τ, state).
    pub fn rows(&self) -> impl Iterator<Item = (f64, &[f64])> {
        self.tau.iter().copied().zip(self.states.chunks_exact(8))
    }
}

impl RowSink for History {
    fn row(&mut self, tau: f64, state: &State, tip: [f64; 2]) -> ControlFlow<()> {
        self.tau.push(tau);
        self.states.extend_from_slice(state);
        self.tips.extend_from_slice(&tip);
        ControlFlow::Continue(())
    }
}

struct Rows<'a> {
    sink: &'a mut dyn RowSink,
    rows: u64,
    stopped: bool,
    tip: Tip,
}

impl<const S: usize> Sink<S> for Rows<'_> {
    fn sample(&mut self, tau: f64, x: &[f64; S]) -> ControlFlow<()> {
        self.rows += 1;
        let state: State = core::array::from_fn(|i| x[i]);
        let tip = [self.tip.twist(x).0.to_degrees(), self.tip.deflection(x).0];
        let r = self.sink.row(tau, &state, tip);
        self.stopped |= r.is_break();
        r
    }
}

/// One time history of `model` from `x0`, its rows to `rows`.
fn run_rows<M: Dynamics<S>, const S: usize>(
    model: M,
    x0: &[f64; S],
    forced: bool,
    request: &SimulateRequest,
    control: &Control<'_>,
    rows: &mut Rows<'_>,
) -> Result<(StopReason, f64, u64), Error> {
    let mut rk = Rk4::checked(model, request.dt, x0, forced)?;
    let options = RunOptions {
        dt: request.dt,
        tau_end: request.tau_end,
        every: request.every,
        decay: request.decay_stop.then(DecayStop::default),
        stop: control.stop_flag(),
        ..RunOptions::default()
    };
    let outcome = run(&mut rk, x0, &options, rows)?;
    Ok((outcome.reason, outcome.tau, outcome.steps))
}

/// A case with several modes at one normal speed: its mode-pair integrals and the speed, from
/// which [`for_state_dim`] builds the [`ModalModel`] of its state size.
#[derive(Clone, Copy)]
struct Several<'r> {
    case: &'r Case,
    integrals: &'r ModePairIntegrals,
    speed_normal: f64,
}

impl Several<'_> {
    fn model<const S: usize>(&self) -> Result<ModalModel<S>, Error> {
        ModalModel::with_integrals(self.case, self.integrals, self.speed_normal)
    }
}

/// A several-mode case checked for the time-domain operations (its mass matrix positive
/// definite) with its integrals and the speed resolved by [`super::speed::resolve_speed_of_case`].
pub(crate) fn several(case: &Case, speed: Speed) -> Result<(ModePairIntegrals, SpeedPoint), Error> {
    crate::multimode::ModalSystem::new(case)?;
    let point = super::speed::resolve_speed_of_case(case, speed)?;
    Ok((ModePairIntegrals::of(case), point))
}

struct SimulateSeveral<'r, 's> {
    at: Several<'r>,
    request: &'r SimulateRequest,
    control: &'r Control<'s>,
    rows: &'r mut Rows<'s>,
}

impl ForStateDim for SimulateSeveral<'_, '_> {
    type Output = (StopReason, f64, u64);
    fn with<const S: usize>(self) -> Result<Self::Output, Error> {
        let model = self.at.model::<S>()?;
        let (x0, forced) = match self.request.start {
            Some(x) => (core::array::from_fn(|i| x.get(i).copied().unwrap_or(0.0)), false),
            None => (crate::modal::initial_state::<S>(self.at.case), true),
        };
        run_rows(model, &x0, forced, self.request, self.control, self.rows)
    }
}

struct LcoSeveral<'r, 's> {
    at: Several<'r>,
    options: &'r LcoOptions,
    control: &'r Control<'s>,
    /// Also the largest Lyapunov exponent.
    lyapunov: bool,
}

impl ForStateDim for LcoSeveral<'_, '_> {
    type Output = (Lco, [f64; 2], Option<f64>);
    fn with<const S: usize>(self) -> Result<Self::Output, Error> {
        let model = self.at.model::<S>()?;
        let x0 = crate::modal::initial_state::<S>(self.at.case);
        let (mut lco, state) = measure_of(&model, &x0, true, self.options, self.control)?;
        let tips = tip_amplitudes(&model, &Tip::of(self.at.integrals), &lco, &state, self.options, self.control)?;
        // As for one mode: when asked for, and for an aperiodic motion with measured cycles.
        let exponent = if lco.kind != LcoKind::Divergent && (self.lyapunov || crate::lco::needs_exponent(&lco)) {
            let o = crate::lyapunov::LyapunovOptions {
                dt: self.options.dt,
                transient: crate::lyapunov::DEFAULT_TRANSIENT,
                duration: crate::lyapunov::DEFAULT_DURATION,
            };
            let l = crate::lyapunov::modal_exponent(&model, &state, &o)?;
            crate::lco::classify_by_exponent(&mut lco, l);
            Some(l)
        } else {
            None
        };
        Ok((lco, tips, exponent))
    }
}

/// The several-mode measurement [`lco`] makes of a checked case (see `several`) with its
/// mode-pair `integrals` at free-stream U* = `speed`: the [`crate::modal::ModalModel`] of its
/// state size run from the case's initial condition ([`measure_of`]), and the tip amplitudes
/// of the settled motion, with the largest Lyapunov exponent when `lyapunov` asks for it or an
/// aperiodic motion with measured cycles needs it (which it then classifies, as for one mode).
/// The atlas runs its several-mode points through this, so that each is `lco`'s bit for bit.
pub(crate) fn lco_several(
    case: &Case,
    integrals: &ModePairIntegrals,
    speed: f64,
    options: &LcoOptions,
    lyapunov: bool,
    control: &Control<'_>,
) -> Result<(Lco, [f64; 2], Option<f64>), Error> {
    let at = Several { case, integrals, speed_normal: speed * case.cos_sweep() };
    for_state_dim(ModeCounts::of(case), LcoSeveral { at, options, control, lyapunov })
}

/// [`lco_several`] at several points `(case, U*)` in parallel, one run per point (the lockstep
/// lanes take one mode of each): each the measurement of [`lco`] bit for bit, in input order;
/// `None` where a stop came first. The error is the first failing point's in input order. Each
/// finished point ticks the progress.
pub(crate) fn lco_several_all(
    points: &[(&Case, f64)],
    options: &LcoOptions,
    control: &Control<'_>,
) -> Result<Vec<Option<Lco>>, Error> {
    use rayon::prelude::*;
    let done: Vec<Result<Option<Lco>, Error>> = points
        .par_iter()
        .map(|&(c, u)| {
            if control.stopped() {
                return Ok(None);
            }
            match lco_several(c, &ModePairIntegrals::of(c), u, options, false, control) {
                Ok((lco, ..)) => {
                    control.tick();
                    Ok(Some(lco))
                }
                Err(Error::Interrupted) => Ok(None),
                Err(e) => Err(e),
            }
        })
        .collect();
    done.into_iter().collect()
}

/// Runs a time history, streaming every `every`-th state to `sink` (in whole rows, as they
/// come: a front end that writes them keeps what was done when the run stops). Any mode
/// counts: several modes march the [`crate::modal::ModalModel`] of their state size.
pub fn simulate(
    case: &Case,
    request: &SimulateRequest,
    control: &Control<'_>,
    sink: &mut dyn RowSink,
) -> Result<SimulateRecord, Error> {
    request.size()?;
    let counts = ModeCounts::of(case);
    let (speed, (reason, tau_end, steps), rows) = if counts.single() {
        let sys = Aeroelastic::new(case)?;
        let speed = resolve_speed(&sys, request.speed)?;
        let (x0, forced) = match request.start {
            Some(x) => (x, false),
            None => (initial_state(case), true),
        };
        let model = sys.at_speed(speed.speed)?;
        let mut rows = Rows { sink, rows: 0, stopped: false, tip: Tip::of(&ModePairIntegrals::of(case)) };
        let ran = run_rows(model, &x0, forced, request, control, &mut rows)?;
        (speed, ran, rows.rows)
    } else {
        case.validate()?;
        let (integrals, speed) = several(case, request.speed)?;
        let at = Several { case, integrals: &integrals, speed_normal: speed.speed * case.cos_sweep() };
        let mut rows = Rows { sink, rows: 0, stopped: false, tip: Tip::of(&integrals) };
        let ran = for_state_dim(counts, SimulateSeveral { at, request, control, rows: &mut rows })?;
        (speed, ran, rows.rows)
    };
    let stop = match reason {
        StopReason::EndTime => SimulateStop::EndTime,
        StopReason::Decayed => SimulateStop::Decayed,
        StopReason::Diverged => SimulateStop::Diverged,
        StopReason::Interrupted => SimulateStop::Interrupted,
        StopReason::Sink => SimulateStop::Stopped,
        StopReason::NumericalInstability { dt_max } => {
            return Err(Error::NumericalInstability { tau: tau_end, dt_max });
        }
    };
    Ok(SimulateRecord { speed, stop, tau_end, steps, rows })
}

/// The motion a run from the case's initial condition settles into.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LcoRequest {
    /// The speed.
    pub speed: Speed,
    /// Step dτ.
    pub dt: f64,
    /// Longest run, τ (the measurement stops once the transient has settled).
    pub tau_end: f64,
    /// Cap on the steps.
    pub max_steps: u64,
    /// Also the largest Lyapunov exponent of the settled motion ([`crate::lyapunov`]).
    pub lyapunov: bool,
}

impl Default for LcoRequest {
    fn default() -> Self {
        let o = LcoOptions::default();
        Self { speed: Speed::Ratio(1.0), dt: o.dt, tau_end: o.tau_max, max_steps: MAX_STEPS, lyapunov: false }
    }
}

/// A measured motion at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LcoRecord {
    /// The speed.
    pub speed: SpeedPoint,
    /// The measurement.
    pub lco: Lco,
    /// The longest run asked for, τ.
    pub tau_limit: f64,
    /// The largest Lyapunov exponent of the settled motion per unit τ, when asked for (`None` as
    /// well for a divergent run).
    pub lyapunov: Option<Option<f64>>,
    /// Half the peak-to-peak of the tip twist Σⱼ θⱼ φ_α,j(1), degrees, and of the tip
    /// deflection Σᵢ ξᵢ φ_h,i(1), semichords, over one further period run on from the final
    /// state ([`crate::modal::tip_amplitudes`]; 0 at rest, +∞ when divergent).
    pub tip: [f64; 2],
}

/// The tip columns of [`LcoRecord`].
pub const TIP_COLUMNS: [Column; 2] = [
    col(
        "tip_twist_deg",
        "deg",
        OptFloat,
        "half the peak-to-peak of the tip twist Σⱼ θⱼ φ_α,j(1) over one period (null when divergent)",
    ),
    col(
        "tip_deflection",
        "b",
        OptFloat,
        "half the peak-to-peak of the tip deflection Σᵢ ξᵢ φ_h,i(1) over one period (null when divergent)",
    ),
];

/// The `lyapunov` column of [`LcoRecord`] (present when asked for).
pub const LYAPUNOV: Column = col(
    "lyapunov",
    "1/τ",
    OptFloat,
    "largest Lyapunov exponent of the settled motion (Benettin): > 0 chaos, ≈ 0 a limit cycle or torus, < 0 rest",
);

/// The columns every LCO-like record starts with (`lco`, `hb`).
pub(crate) const MOTION_COLUMNS: [Column; 7] = [
    col("kind", "", Text, "lco, equilibrium, quasi-periodic, chaotic, aperiodic (not settled) or divergent"),
    col("amplitude_deg", "deg", OptFloat, "half the peak-to-peak of θ (0 at rest, null when divergent)"),
    col("mean_deg", "deg", OptFloat, "time-averaged θ (null when divergent)"),
    col("plunge_amplitude", "b", OptFloat, "half the peak-to-peak of ξ = h/b"),
    col("frequency_ratio", "", OptFloat, "ω/ω_α of the oscillation (null at rest or when divergent)"),
    col("period_k", "", Int, "distinct pitch maxima per period: 1 for a period-1 LCO"),
    col("tau_end", "τ", OptFloat, "τ at which the run stopped (null for harmonic balance)"),
];

impl Record for LcoRecord {
    const COLUMNS: &'static [Column] = &[
        MOTION_COLUMNS[0],
        MOTION_COLUMNS[1],
        MOTION_COLUMNS[2],
        MOTION_COLUMNS[3],
        MOTION_COLUMNS[4],
        MOTION_COLUMNS[5],
        MOTION_COLUMNS[6],
        TIP_COLUMNS[0],
        TIP_COLUMNS[1],
        CONVERGED,
        SPEED,
        SPEED_RATIO,
        VALID,
    ];
    const SINGLE: bool = true;
    fn table(&self) -> Table {
        const WITH_LYAPUNOV: [Column; 14] = {
            let mut c = [LYAPUNOV; 14];
            let mut i = 0;
            while i < 13 {
                c[i] = <LcoRecord as Record>::COLUMNS[i];
                i += 1;
            }
            c
        };
        Table {
            columns: if self.lyapunov.is_some() { &WITH_LYAPUNOV } else { Self::COLUMNS },
            single: true,
            rows: self.rows(),
            notes: self.notes(),
            warnings: self.warnings(),
        }
    }
    fn rows(&self) -> Vec<Vec<Value>> {
        let m = &self.lco;
        let divergent = m.kind == LcoKind::Divergent;
        let unless_divergent = |x: f64| if divergent { Value::Null } else { Value::float(x) };
        vec![
            vec![
                Value::text(m.kind.as_str()),
                unless_divergent(m.amplitude_deg),
                unless_divergent(m.mean_deg),
                unless_divergent(m.plunge_amplitude),
                Value::opt(m.frequency_ratio),
                Value::int(m.period_k),
                Value::float(m.tau_end),
                unless_divergent(self.tip[0]),
                unless_divergent(self.tip[1]),
                Value::Bool(m.converged),
                Value::float(self.speed.speed),
                Value::opt(self.speed.speed_ratio),
                Value::Bool(within_validity(m.amplitude_deg, m.mean_deg)),
            ]
            .into_iter()
            .chain(self.lyapunov.map(Value::opt))
            .collect(),
        ]
    }
    fn notes(&self) -> Vec<String> {
        if self.lco.converged {
            return Vec::new();
        }
        if self.lco.amplitude_deg.is_nan() {
            return vec![format!(
                "not settled by tau = {}: too few cycles to measure (a transient still growing or drifting); \
                 give a longer tau_end",
                Shown(self.tau_limit)
            )];
        }
        vec![format!("not settled by tau = {}: the figures are those of the last cycles", Shown(self.tau_limit))]
    }
}

/// Measures what the motion settles into at one speed. Several modes march the
/// [`crate::modal::ModalModel`] of their state size, and their Lyapunov exponent is Benettin's
/// on it with its Jacobian ([`crate::lyapunov::modal_exponent`]).
///
/// ```
/// use sweptwing_core::Case;
/// use sweptwing_core::lco::LcoKind;
/// use sweptwing_core::ops::{self, Control, LcoRequest, Speed};
///
/// let case = Case::eken_kaya_2015();
/// let at = |ratio| ops::lco(&case, &LcoRequest { speed: Speed::Ratio(ratio), ..LcoRequest::default() }, &Control::NONE);
/// // Below the flutter speed the motion decays to rest; above it, a limit cycle that grows with speed.
/// assert_eq!(at(0.9)?.lco.kind, LcoKind::Equilibrium);
/// let (slow, fast) = (at(1.05)?.lco, at(1.2)?.lco);
/// assert!(slow.kind == LcoKind::Lco && slow.converged && slow.period_k == 1);
/// assert!(fast.amplitude_deg > slow.amplitude_deg);
/// // Symmetric wing, symmetric orbit: no mean pitch.
/// assert!(fast.mean_deg.abs() < 1e-6);
/// # Ok::<(), sweptwing_core::Error>(())
/// ```
pub fn lco(case: &Case, request: &LcoRequest, control: &Control<'_>) -> Result<LcoRecord, Error> {
    let steps_request = SimulateRequest {
        dt: request.dt,
        tau_end: request.tau_end,
        every: u64::MAX,
        max_steps: request.max_steps,
        ..SimulateRequest::default()
    };
    steps_request.size()?;
    let options = LcoOptions { dt: request.dt, tau_max: request.tau_end, ..LcoOptions::default() };
    let counts = ModeCounts::of(case);
    if !counts.single() {
        case.validate()?;
        let (integrals, speed) = several(case, request.speed)?;
        let (lco, tip, exponent) = lco_several(case, &integrals, speed.speed, &options, request.lyapunov, control)?;
        let lyapunov = request.lyapunov.then_some(exponent);
        return Ok(LcoRecord { speed, lco, tau_limit: request.tau_end, lyapunov, tip });
    }
    let sys = Aeroelastic::new(case)?;
    let speed = resolve_speed(&sys, request.speed)?;
    let model = sys.at_speed(speed.speed)?;
    let mut lco = measure_controlled(&model, &initial_state(case), true, &options, control)?;
    let tip = tip_amplitudes(&model, &Tip::of(&ModePairIntegrals::of(case)), &lco, &lco.state, &options, control)?;
    // The exponent when asked for, and always for an aperiodic motion with measured cycles,
    // which it classifies (chaotic, quasi-periodic or still aperiodic).
    let exponent = if lco.kind != LcoKind::Divergent && (request.lyapunov || crate::lco::needs_exponent(&lco)) {
        let o = crate::lyapunov::LyapunovOptions {
            dt: request.dt,
            transient: crate::lyapunov::DEFAULT_TRANSIENT,
            duration: crate::lyapunov::DEFAULT_DURATION,
        };
        let l = crate::lyapunov::model_exponent(&model, &lco.state, &o)?;
        crate::lco::classify_by_exponent(&mut lco, l);
        Some(l)
    } else {
        None
    };
    let lyapunov = request.lyapunov.then_some(exponent);
    Ok(LcoRecord { speed, lco, tau_limit: request.tau_end, lyapunov, tip })
}

/// [`lco`] at each of `speeds` (the speed of `request` is ignored), in parallel: the motion a
/// run from the case's initial condition settles into at every speed, one record per speed in
/// input order, each equal to the single call's bit for bit (every point runs [`lco`] itself).
/// At least one speed and at most [`super::limits::MAX_SWEEP_POINTS`]; each
/// finished point ticks the progress of `control`, and a stop gives [`Error::Interrupted`].
pub fn lco_at_speeds(
    case: &Case,
    request: &LcoRequest,
    speeds: &[Speed],
    control: &Control<'_>,
) -> Result<Vec<LcoRecord>, Error> {
    super::at_speeds(speeds, control, |speed| lco(case, &LcoRequest { speed, ..*request }, control))
}

/// The motion settled into at each of several speed ratios, each run from the case's initial
/// condition, in parallel.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LcoSweepRequest {
    /// Speed ratios U/U_L (> 0).
    pub speed_ratios: Vec<f64>,
    /// Step dτ.
    pub dt: f64,
    /// Longest run at each speed, τ.
    pub tau_end: f64,
}

impl LcoSweepRequest {
    /// The given speeds with the default run settings.
    pub fn at(speed_ratios: Vec<f64>) -> Self {
        let o = LcoOptions::default();
        Self { speed_ratios, dt: o.dt, tau_end: o.tau_max }
    }
}

/// One measurement per speed, in input order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LcoSweepRecord {
    /// The speeds done (all unless interrupted).
    pub points: Vec<crate::sweep::SweepPoint>,
    /// The case's linear flutter speed U*_L the ratios refer to.
    pub flutter_speed: f64,
    /// Points asked for.
    pub requested: usize,
}

impl LcoSweepRecord {
    /// Jumps between neighbouring speeds: a relative change in amplitude or frequency above the
    /// jump threshold of [`crate::continuation::JumpOptions`].
    pub fn jumps(&self) -> Vec<f64> {
        crate::sweep::sweep_jumps(&self.points, crate::continuation::JumpOptions::default().threshold)
    }

    /// The reduced frequency ω b/U∞ of a point of this sweep ([`super::reduced_frequency`] at
    /// its free-stream speed U* = (U/U_L) U*_L); `None` without oscillation.
    pub fn reduced_frequency(&self, point: &crate::sweep::SweepPoint) -> Option<f64> {
        Some(super::reduced_frequency(point.lco.frequency_ratio?, point.speed_ratio * self.flutter_speed))
    }
}

impl Record for LcoSweepRecord {
    const COLUMNS: &'static [Column] = &[
        col("speed_ratio", "", Float, "U/U_L"),
        MOTION_COLUMNS[0],
        MOTION_COLUMNS[1],
        MOTION_COLUMNS[2],
        MOTION_COLUMNS[3],
        MOTION_COLUMNS[4],
        MOTION_COLUMNS[5],
        MOTION_COLUMNS[6],
        CONVERGED,
        SPEED,
        VALID,
    ];
    fn rows(&self) -> Vec<Vec<Value>> {
        self.points
            .iter()
            .map(|p| {
                let mut row = LcoRecord {
                    speed: SpeedPoint {
                        speed: p.speed_ratio * self.flutter_speed,
                        speed_ratio: Some(p.speed_ratio),
                        flutter: None,
                    },
                    lco: p.lco,
                    tau_limit: 0.0,
                    lyapunov: None,
                    tip: [f64::NAN; 2],
                }
                .rows()
                .remove(0);
                // [.., speed, speed_ratio, valid]: the speed ratio comes first here.
                let valid = row.pop().unwrap_or(Value::Null);
                row.pop();
                // No tip columns in a sweep.
                row.drain(7..9);
                row.insert(0, Value::float(p.speed_ratio));
                row.push(valid);
                row
            })
            .collect()
    }
    fn warnings(&self) -> Vec<String> {
        super::schema::interrupted(self.points.len(), self.requested, "speeds").into_iter().collect()
    }
}

/// The LCO measurement at each speed ratio, from rest, on lockstep lanes in parallel
/// ([`crate::settle`]), each [`measure_controlled`] bit for bit; results in input order whatever
/// the thread count, an error the first failing speed's.
pub fn lco_sweep(case: &Case, request: &LcoSweepRequest, control: &Control<'_>) -> Result<LcoSweepRecord, Error> {
    let r = request;
    super::speed::check_speed_ratios(&r.speed_ratios)?;
    SimulateRequest { dt: r.dt, tau_end: r.tau_end, every: u64::MAX, ..SimulateRequest::default() }.size()?;
    let sys = Aeroelastic::new(case)?;
    let flutter = resolve_speed(&sys, Speed::Ratio(1.0))?.speed;
    let options = LcoOptions { dt: r.dt, tau_max: r.tau_end, ..LcoOptions::default() };
    // Every speed on lockstep lanes, each `measure_controlled` bit for bit.
    let (work, unbuilt) =
        crate::sweep::work_at_speeds(&sys, r.speed_ratios.iter().map(|ratio| ratio * flutter), &initial_state(case));
    let done = crate::sweep::settle_all(&work, &options, None, control)?;
    if let Some(e) = unbuilt {
        return Err(e);
    }
    let points = r
        .speed_ratios
        .iter()
        .zip(done)
        .filter_map(|(&speed_ratio, d)| d.map(|(lco, _)| crate::sweep::SweepPoint { speed_ratio, lco }))
        .collect();
    Ok(LcoSweepRecord { points, flutter_speed: flutter, requested: r.speed_ratios.len() })
}
