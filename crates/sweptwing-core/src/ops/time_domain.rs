//! Time-domain operations: a time history by RK4, and the motion it settles into.

use super::limits::{MAX_ROWS, MAX_STEPS, check};
use super::schema::{CONVERGED, Column, Kind::*, Record, SPEED, SPEED_RATIO, Table, Value, col};
use super::speed::{Speed, SpeedPoint, resolve_speed};
use crate::case::Case;
use crate::control::Control;
use crate::error::{Error, Shown};
use crate::integrate::{DecayStop, Rk4, RunOptions, Sink, StopReason, initial_state, run};
use crate::lco::{Lco, LcoKind, LcoOptions, measure_controlled};
use crate::model::{Aeroelastic, State};
use core::ops::ControlFlow;
use std::format;
use std::string::String;
use std::vec;
use std::vec::Vec;

/// The columns of a time history: τ and the eight states, in state order. This is the one list
/// of state names.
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
];

/// Where the rows of a time history go, one at a time (nothing is kept unless the sink keeps
/// it). Returning `Break` stops the run (e.g. a write failed).
pub trait RowSink {
    /// One sampled state at τ.
    fn row(&mut self, tau: f64, state: &State) -> ControlFlow<()>;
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
    /// case's initial condition.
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

/// A [`RowSink`] that keeps every row: τ and the states, in one flat buffer each.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct History {
    /// τ of each row.
    pub tau: Vec<f64>,
    /// The states, 8 per row.
    pub states: Vec<f64>,
}

impl History {
    /// Room for `rows` rows (callers pass the request's row count, itself capped).
    pub fn with_capacity(rows: usize) -> Self {
        Self { tau: Vec::with_capacity(rows), states: Vec::with_capacity(8 * rows) }
    }
    /// The rows, as (τ, state).
    pub fn rows(&self) -> impl Iterator<Item = (f64, &[f64])> {
        self.tau.iter().copied().zip(self.states.chunks_exact(8))
    }
}

impl RowSink for History {
    fn row(&mut self, tau: f64, state: &State) -> ControlFlow<()> {
        self.tau.push(tau);
        self.states.extend_from_slice(state);
        ControlFlow::Continue(())
    }
}

struct Rows<'a> {
    sink: &'a mut dyn RowSink,
    rows: u64,
    stopped: bool,
}

impl Sink for Rows<'_> {
    fn sample(&mut self, tau: f64, x: &State) -> ControlFlow<()> {
        self.rows += 1;
        let r = self.sink.row(tau, x);
        self.stopped |= r.is_break();
        r
    }
}

/// Runs a time history, streaming every `every`-th state to `sink` (in whole rows, as they
/// come: a front end that writes them keeps what was done when the run stops).
pub fn simulate(
    case: &Case,
    request: &SimulateRequest,
    control: &Control<'_>,
    sink: &mut dyn RowSink,
) -> Result<SimulateRecord, Error> {
    request.size()?;
    let sys = Aeroelastic::new(case)?;
    let speed = resolve_speed(&sys, request.speed)?;
    let (x0, forced) = match request.start {
        Some(x) => (x, false),
        None => (initial_state(case), true),
    };
    let mut rk = Rk4::checked(sys.at_speed(speed.speed)?, request.dt, &x0, forced)?;
    let options = RunOptions {
        dt: request.dt,
        tau_end: request.tau_end,
        every: request.every,
        decay: request.decay_stop.then(DecayStop::default),
        stop: control.stop_flag(),
        ..RunOptions::default()
    };
    let mut rows = Rows { sink, rows: 0, stopped: false };
    let outcome = run(&mut rk, &x0, &options, &mut rows)?;
    let stop = match outcome.reason {
        StopReason::EndTime => SimulateStop::EndTime,
        StopReason::Decayed => SimulateStop::Decayed,
        StopReason::Diverged => SimulateStop::Diverged,
        StopReason::Interrupted => SimulateStop::Interrupted,
        StopReason::Sink => SimulateStop::Stopped,
        StopReason::NumericalInstability { dt_max } => {
            return Err(Error::NumericalInstability { tau: outcome.tau, dt_max });
        }
    };
    Ok(SimulateRecord { speed, stop, tau_end: outcome.tau, steps: outcome.steps, rows: rows.rows })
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
}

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
        CONVERGED,
        SPEED,
        SPEED_RATIO,
    ];
    const SINGLE: bool = true;
    fn table(&self) -> Table {
        const WITH_LYAPUNOV: [Column; 11] = {
            let mut c = [LYAPUNOV; 11];
            let mut i = 0;
            while i < 10 {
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
                Value::Bool(m.converged),
                Value::float(self.speed.speed),
                Value::opt(self.speed.speed_ratio),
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

/// Measures what the motion settles into at one speed.
pub fn lco(case: &Case, request: &LcoRequest, control: &Control<'_>) -> Result<LcoRecord, Error> {
    let steps_request = SimulateRequest {
        dt: request.dt,
        tau_end: request.tau_end,
        every: u64::MAX,
        max_steps: request.max_steps,
        ..SimulateRequest::default()
    };
    steps_request.size()?;
    let sys = Aeroelastic::new(case)?;
    let speed = resolve_speed(&sys, request.speed)?;
    let options = LcoOptions { dt: request.dt, tau_max: request.tau_end, ..LcoOptions::default() };
    let model = sys.at_speed(speed.speed)?;
    let mut lco = measure_controlled(&model, &initial_state(case), true, &options, control)?;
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
    Ok(LcoRecord { speed, lco, tau_limit: request.tau_end, lyapunov })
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
                }
                .rows()
                .remove(0);
                row.pop();
                row.insert(0, Value::float(p.speed_ratio));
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
