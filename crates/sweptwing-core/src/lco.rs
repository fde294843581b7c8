//! Limit-cycle measurement from a time-marching run (paper §4.2, Figs. 3-5).
//!
//! The run is watched through two Poincaré sections, θ′ = 0 (pitch extrema) and ξ′ = 0 (plunge
//! extrema), each crossing located inside its step. Every pitch maximum closes a *cycle* whose
//! record holds the maximum (θ and ξ there), the cycle's pitch and plunge extremes, its length,
//! and the running integrals of θ and ξ. The Poincaré points are the pitch maxima.
//!
//! The transient is over when the sequence of cycles has become periodic: for the smallest lag
//! k ≤ block/2, every one of the last 2·block cycles matches the one k cycles earlier (its
//! maximum, the plunge there and its length) to `rel_tol`. The measurement is then taken over
//! the newest whole periods (k·⌊block/k⌋ cycles):
//!
//! - amplitude: half the peak-to-peak of θ (and of ξ);
//! - mean: the time average of θ over whole periods (the paper's shifted equilibria);
//! - frequency: ω/ω_α = 2π U_n* / T with T the period in τ (the fundamental, as harmonic
//!   balance gives it);
//! - period k: the number of distinct Poincaré points per period (1 for a period-1 LCO; a
//!   period-1 orbit whose pitch has a secondary maximum also shows 2).
//!
//! Classification: `equilibrium` (the run decayed to rest), `lco` (periodic with k ≤ block/2, to
//! `rel_tol` when converged or to `distinct_tol` when the run ended first), `aperiodic` (no such
//! period), `divergent` (left the bounds with a stable step: a physical divergence; a blow-up
//! of the step itself is [`Error::NumericalInstability`]). An aperiodic motion whose cycles were
//! measured is then told apart by its largest Lyapunov exponent ([`classify_by_exponent`], which
//! [`crate::ops::lco`] applies): `chaotic` (λ > [`NEUTRAL_EXPONENT`]), `quasi-periodic`
//! (|λ| ≤ it) or still `aperiodic` (contracting, not settled).

use crate::control::Control;
use crate::error::Error;
use crate::integrate::{
    Crossing, DecayStop, Dynamics, Outcome, PoincareSection, Rk4, RunOptions, STEP_SAFETY, Sink, StopReason, run,
};
use crate::math::abs;
use crate::model::{Model, State, idx};
use core::ops::ControlFlow;

/// Most cycles a comparison block can hold.
pub const MAX_BLOCK: usize = 32;
const RING: usize = 3 * MAX_BLOCK + 2;

/// What the motion settled into.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum LcoKind {
    /// Decayed to rest (at zero or at a shifted static equilibrium).
    Equilibrium,
    /// A limit cycle of period k (k pitch maxima per period).
    Lco,
    /// Bounded motion without a period of at most block/2 cycles, not (yet) classified by its
    /// Lyapunov exponent: a run that ended before it settled, a measurement made without the
    /// exponent (the lockstep sweeps), or one whose exponent is clearly negative (still
    /// decaying onto an attractor at the end of the run). See [`classify_by_exponent`].
    Aperiodic,
    /// Bounded, not period-k, with a neutral largest Lyapunov exponent (|λ| ≤
    /// [`NEUTRAL_EXPONENT`]): motion on a torus.
    QuasiPeriodic,
    /// Bounded, not period-k, with a positive largest Lyapunov exponent (λ >
    /// [`NEUTRAL_EXPONENT`]): a strange attractor.
    Chaotic,
    /// Left the bounds or became non-finite.
    Divergent,
}

/// The largest |λ| (per unit τ) taken as zero when an aperiodic motion is classified by its
/// largest Lyapunov exponent ([`classify_by_exponent`]).
///
/// Benettin's finite-time average on a neutral attractor (a limit cycle or a torus) is not 0
/// but ≈ ln(S)/T, S the swing of the tangent vector's length along the orbit and T the
/// averaging time ([`crate::lyapunov::DEFAULT_DURATION`] = 2·10⁴ τ): on the presets' limit
/// cycles, cubic and freeplay, |λ| ≤ 6·10⁻⁵ (ln S ≈ 1), and on the freeplay cycles of
/// lee-1997-freeplay from 0.2 to 0.7 U_L as well. 10⁻³ is 15 times that, ln S = 20 over T,
/// while the chaotic windows of lee-1997-freeplay (0.26-0.32 and 0.48 U_L, tests/freeplay_time.rs)
/// give λ = 2.6·10⁻³ to 10⁻² per τ, above it. A shorter average widens the neutral band in
/// proportion (20/T); the default is the one this is chosen for.
pub const NEUTRAL_EXPONENT: f64 = 1e-3;

/// The kind of a bounded motion without a short period from its largest Lyapunov exponent
/// `lambda` per unit τ: [`LcoKind::Chaotic`] above [`NEUTRAL_EXPONENT`],
/// [`LcoKind::QuasiPeriodic`] within ±[`NEUTRAL_EXPONENT`], [`LcoKind::Aperiodic`] below
/// (contracting: a transient not yet settled) or when `lambda` is not finite.
pub fn kind_of_exponent(lambda: f64) -> LcoKind {
    if lambda > NEUTRAL_EXPONENT {
        LcoKind::Chaotic
    } else if lambda.abs() <= NEUTRAL_EXPONENT {
        LcoKind::QuasiPeriodic
    } else {
        LcoKind::Aperiodic
    }
}

/// Classifies a measurement `lco` of kind [`LcoKind::Aperiodic`] whose cycles were measured
/// (a finite amplitude: enough cycles, no short period) by the largest Lyapunov exponent
/// `lambda` of its motion ([`kind_of_exponent`]); every other measurement keeps its kind.
pub fn classify_by_exponent(lco: &mut Lco, lambda: f64) {
    if lco.kind == LcoKind::Aperiodic && lco.amplitude_deg.is_finite() {
        lco.kind = kind_of_exponent(lambda);
    }
}

/// Whether `lco` is worth an exponent for its classification ([`classify_by_exponent`]):
/// aperiodic with its cycles measured.
pub fn needs_exponent(lco: &Lco) -> bool {
    lco.kind == LcoKind::Aperiodic && lco.amplitude_deg.is_finite()
}

impl LcoKind {
    /// The name users see.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Equilibrium => "equilibrium",
            Self::Lco => "lco",
            Self::Aperiodic => "aperiodic",
            Self::QuasiPeriodic => "quasi-periodic",
            Self::Chaotic => "chaotic",
            Self::Divergent => "divergent",
        }
    }
}

/// Settings of [`measure`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LcoOptions {
    /// RK4 step dτ.
    pub dt: f64,
    /// Longest run, τ.
    pub tau_max: f64,
    /// Relative tolerance of the settling test.
    pub rel_tol: f64,
    /// Cycles per comparison block (2..=32).
    pub block: usize,
    /// When the run ends before settling: Poincaré points that repeat to this fraction of the
    /// amplitude still count as periodic (a slowly settling LCO) rather than aperiodic.
    pub distinct_tol: f64,
    /// Rest detection (the run stops early once the motion has decayed).
    pub decay: DecayStop,
    /// Divergence bound on |θ|, radians.
    pub theta_bound: f64,
}

impl Default for LcoOptions {
    fn default() -> Self {
        Self {
            dt: crate::integrate::DEFAULT_DT,
            tau_max: 10_000.0,
            rel_tol: 1e-7,
            block: 16,
            distinct_tol: 1e-3,
            decay: DecayStop::default(),
            theta_bound: crate::integrate::THETA_BOUND,
        }
    }
}

/// The largest pitch |θ| (degrees) at which the model holds: the limit of its validity, against
/// which every LCO record's `valid` flag ([`within_validity`]) is taken.
///
/// Two assumptions of the model end near 15°:
/// - **small angles**: the kinematics and the aerodynamic loads take sin θ ≈ θ and cos θ ≈ 1;
///   at 15° (0.2618 rad) sin θ is 1.1 % below θ and cos θ is 3.4 % below 1, so the neglected
///   terms reach about 1–3.5 % there and grow quadratically beyond;
/// - **attached flow**: thin-airfoil lift, Wagner's indicial function, R. T. Jones's
///   approximation of it and Theodorsen's function all assume attached flow and small
///   disturbances; the lift is linear in θ only below static stall, typically 12–16° for the
///   airfoils of this class of wing, and above it the real wing stalls (dynamic stall, not
///   modelled).
///
/// An orbit beyond it is the model's answer, not the wing's: its amplitude is still computed and
/// shown, flagged `valid = false`.
pub const MAX_VALID_PITCH_DEG: f64 = 15.0;

/// Whether a motion of pitch amplitude `amplitude_deg` (half the peak-to-peak of θ) about the
/// mean `mean_deg` lies within the model's validity: its peak pitch |mean| + amplitude is at most
/// [`MAX_VALID_PITCH_DEG`]. False when either is not finite (a divergent motion).
///
/// ```
/// use sweptwing_core::lco::{MAX_VALID_PITCH_DEG, within_validity};
/// assert!(within_validity(5.0, 2.0));
/// assert!(within_validity(MAX_VALID_PITCH_DEG, 0.0));
/// assert!(!within_validity(14.0, -2.0)); // the peak |θ| is 16°
/// assert!(!within_validity(f64::INFINITY, f64::NAN));
/// ```
pub fn within_validity(amplitude_deg: f64, mean_deg: f64) -> bool {
    let peak = amplitude_deg.abs() + mean_deg.abs();
    peak.is_finite() && peak <= MAX_VALID_PITCH_DEG
}

/// The measured motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lco {
    /// Classification.
    pub kind: LcoKind,
    /// Half the peak-to-peak of θ, degrees (0 at an equilibrium, +∞ when divergent).
    pub amplitude_deg: f64,
    /// Time-averaged θ, degrees (the equilibrium itself when at rest); NaN when divergent, where
    /// no average exists (the front ends show NaN as null / `None`).
    pub mean_deg: f64,
    /// Half the peak-to-peak of ξ = h/b (+∞ when divergent).
    pub plunge_amplitude: f64,
    /// Time-averaged ξ; NaN when divergent, like `mean_deg`.
    pub plunge_mean: f64,
    /// ω/ω_α of the oscillation (`None` at rest or when divergent).
    pub frequency_ratio: Option<f64>,
    /// Distinct Poincaré points (pitch maxima) per period: 1 for a period-1 LCO, 0 when there is
    /// no oscillation.
    pub period_k: usize,
    /// Whether the transient settled (or the motion decayed) before `tau_max`.
    pub converged: bool,
    /// τ at which the run stopped.
    pub tau_end: f64,
    /// The final state (to continue from, e.g. in a speed sweep).
    pub state: State,
}

#[derive(Debug, Clone, Copy, Default)]
struct Cycle {
    tau: f64,
    length: f64,
    xi_at_max: f64,
    theta_max: f64,
    theta_min: f64,
    xi_max: f64,
    xi_min: f64,
    int_theta: f64,
    int_xi: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct BlockStats {
    amplitude: f64,
    mean: f64,
    xi_amplitude: f64,
    xi_mean: f64,
    cycle: f64,
}

/// The running measurement: a [`Sink`] over a fixed ring of cycle records (no allocation),
/// fed by the sections θ′ = 0 (index 0) and ξ′ = 0 (index 1) of [`SECTIONS`]. It asks the run
/// to stop at the pitch maximum that makes the cycles periodic to `rel_tol` (the settling test).
#[derive(Debug, Clone)]
pub(crate) struct Meter {
    block: usize,
    rel_tol: f64,
    ring: [Cycle; RING],
    count: usize,
    open: Cycle,
    started: bool,
    last_tau: f64,
    /// θ and ξ of the last state (all the running integrals need of it).
    last: [f64; 2],
    int_theta: f64,
    int_xi: f64,
    settled: bool,
}

impl Meter {
    /// A meter for a run from `x0` at `tau0` under `options`.
    pub(crate) fn new<const S: usize>(options: &LcoOptions, tau0: f64, x0: &[f64; S]) -> Self {
        Self {
            block: options.block,
            rel_tol: options.rel_tol,
            ring: [Cycle::default(); RING],
            count: 0,
            open: Cycle::default(),
            started: false,
            last_tau: tau0,
            last: [x0[idx::THETA], x0[idx::XI]],
            int_theta: 0.0,
            int_xi: 0.0,
            settled: false,
        }
    }

    /// The i-th most recent closed cycle (0 = newest).
    fn recent(&self, i: usize) -> &Cycle {
        &self.ring[(self.count - 1 - i) % RING]
    }

    /// Statistics of the newest `n` cycles (`n` < records held).
    fn stats(&self, n: usize) -> BlockStats {
        let end = self.recent(0);
        let start = self.recent(n);
        let (mut th_hi, mut th_lo, mut xi_hi, mut xi_lo) =
            (f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY);
        for i in 0..n {
            let c = self.recent(i);
            th_hi = th_hi.max(c.theta_max);
            th_lo = th_lo.min(c.theta_min);
            xi_hi = xi_hi.max(c.xi_max);
            xi_lo = xi_lo.min(c.xi_min);
        }
        let span = end.tau - start.tau;
        BlockStats {
            amplitude: 0.5 * (th_hi - th_lo),
            mean: (end.int_theta - start.int_theta) / span,
            xi_amplitude: 0.5 * (xi_hi - xi_lo),
            xi_mean: (end.int_xi - start.int_xi) / span,
            cycle: span / n as f64,
        }
    }

    /// The smallest lag k ≤ block/2 at which each of the newest `n` cycles repeats the one k
    /// cycles before it, to `tol` relative to the motion's size.
    fn period(&self, n: usize, tol: f64) -> Option<usize> {
        if self.count < n + self.block / 2 {
            return None;
        }
        let s = self.stats(n);
        let (th, xi) = (s.amplitude.max(1e-300), s.xi_amplitude + s.amplitude);
        (1..=self.block / 2).find(|&k| {
            (0..n).all(|i| {
                let (a, b) = (self.recent(i), self.recent(i + k));
                abs(a.theta_max - b.theta_max) <= tol * th
                    && abs(a.xi_at_max - b.xi_at_max) <= tol * xi
                    && abs(a.length - b.length) <= tol * s.cycle
            })
        })
    }

    fn check_settled(&mut self) {
        if self.count > 2 * self.block + self.block / 2 {
            self.settled = self.period(2 * self.block, self.rel_tol).is_some();
        }
    }
}

impl<const S: usize> Sink<S> for Meter {
    fn crossing(&mut self, c: &Crossing<S>) -> ControlFlow<()> {
        // Running integrals up to the crossing (trapezoid on the partial step).
        let dtau = c.tau - self.last_tau;
        let int_theta = self.int_theta + 0.5 * dtau * (self.last[0] + c.state[idx::THETA]);
        let int_xi = self.int_xi + 0.5 * dtau * (self.last[1] + c.state[idx::XI]);
        let (th, xi) = (c.state[idx::THETA], c.state[idx::XI]);
        match (c.section, c.rising) {
            // θ′ falling through 0: a pitch maximum closes the open cycle.
            (0, false) => {
                if self.started {
                    let o = &self.open;
                    self.ring[self.count % RING] = Cycle {
                        tau: c.tau,
                        length: c.tau - o.tau,
                        xi_at_max: xi,
                        theta_max: th,
                        theta_min: o.theta_min.min(th),
                        xi_max: o.xi_max.max(xi),
                        xi_min: o.xi_min.min(xi),
                        int_theta,
                        int_xi,
                    };
                    self.count += 1;
                    self.check_settled();
                }
                self.started = true;
                self.open = Cycle {
                    tau: c.tau,
                    length: 0.0,
                    xi_at_max: xi,
                    theta_max: th,
                    theta_min: th,
                    xi_max: xi,
                    xi_min: xi,
                    int_theta,
                    int_xi,
                };
                if self.settled {
                    return ControlFlow::Break(());
                }
            }
            (0, true) => self.open.theta_min = self.open.theta_min.min(th),
            _ => {
                self.open.xi_max = self.open.xi_max.max(xi);
                self.open.xi_min = self.open.xi_min.min(xi);
            }
        }
        ControlFlow::Continue(())
    }

    fn step(&mut self, tau: f64, x: &[f64; S]) -> ControlFlow<()> {
        let h = tau - self.last_tau;
        self.int_theta += 0.5 * h * (self.last[0] + x[idx::THETA]);
        self.int_xi += 0.5 * h * (self.last[1] + x[idx::XI]);
        self.last_tau = tau;
        self.last = [x[idx::THETA], x[idx::XI]];
        ControlFlow::Continue(())
    }
}

/// Runs the model from `x0` and measures what the motion settles into. `forced` includes the
/// initial-value forcing of a run from rest (see [`Rk4::new`]).
pub fn measure(model: &Model, x0: &State, forced: bool, options: &LcoOptions) -> Result<Lco, Error> {
    measure_controlled(model, x0, forced, options, &Control::NONE)
}

/// [`measure`] under a [`Control`]: a stop ends it with [`Error::Interrupted`].
///
/// The step is checked first ([`crate::integrate::check_step`]: [`Error::StepUnstable`],
/// [`Error::StepTooSmall`]). [`Error::NumericalInstability`] is a run that blew up because the
/// stiffened motion left RK4's stability region (not a divergent motion), or a measured cycle
/// or aperiodic motion whose extremes (|mean| + amplitude in ξ and θ together) the step does
/// not resolve: dτ above [`STEP_SAFETY`] × [`crate::integrate::stable_step_at`] there.
///
/// The lockstep measurement of many runs, [`crate::settle::measure_all`], is made of the same
/// pieces (options check, cycle meter, run settings, final classification) and gives the same
/// bits.
pub fn measure_controlled(
    model: &Model,
    x0: &State,
    forced: bool,
    options: &LcoOptions,
    control: &Control<'_>,
) -> Result<Lco, Error> {
    Ok(measure_of(model, x0, forced, options, control)?.0)
}

/// [`measure_controlled`] of any [`Dynamics`] of `S` states (several modes,
/// [`crate::modal::ModalModel`]): the measurement, whose `state` holds the first eight
/// components (the single-mode places), and the whole final state.
pub fn measure_of<M: Dynamics<S>, const S: usize>(
    model: &M,
    x0: &[f64; S],
    forced: bool,
    options: &LcoOptions,
    control: &Control<'_>,
) -> Result<(Lco, [f64; S]), Error> {
    check_options(options)?;
    let mut rk = Rk4::checked(*model, options.dt, x0, forced)?;
    let mut meter = Meter::new(options, 0.0, x0);
    let out = run(&mut rk, x0, &run_options(options, control.stop_flag()), &mut meter)?;
    Ok((finish(&meter, &out, model, options)?, out.state))
}

/// The sections a measurement watches: θ′ = 0 (pitch extrema, index 0) and ξ′ = 0 (plunge
/// extrema, index 1), as [`Meter`] reads them.
pub(crate) static SECTIONS: [PoincareSection; 2] = [PoincareSection::PITCH_EXTREMA, PoincareSection::PLUNGE_EXTREMA];

/// Checks the settings of a measurement that do not depend on the model: `block` 2..=32,
/// `rel_tol` > 0, `tau_max` finite and > 0 ([`Error::InvalidArgument`]).
pub(crate) fn check_options(o: &LcoOptions) -> Result<(), Error> {
    if !(2..=MAX_BLOCK).contains(&o.block) {
        return Err(Error::InvalidArgument { name: "block", value: o.block as f64, allowed: "must be 2..=32" });
    }
    if !(o.rel_tol.is_finite() && o.rel_tol > 0.0) {
        return Err(Error::InvalidArgument { name: "rel_tol", value: o.rel_tol, allowed: "must be > 0" });
    }
    if !(o.tau_max.is_finite() && o.tau_max > 0.0) {
        return Err(Error::InvalidArgument {
            name: "tau_end",
            value: o.tau_max,
            allowed: "must be a finite number > 0",
        });
    }
    Ok(())
}

/// The run of a measurement: up to `tau_max` through [`SECTIONS`], no samples, the decay stop
/// and divergence bounds of `o`, polling `stop`.
pub(crate) fn run_options<'a>(o: &LcoOptions, stop: Option<&'a core::sync::atomic::AtomicBool>) -> RunOptions<'a> {
    RunOptions {
        dt: o.dt,
        tau_end: o.tau_max,
        every: u64::MAX,
        sections: &SECTIONS,
        decay: Some(o.decay),
        theta_bound: o.theta_bound,
        xi_bound: crate::integrate::XI_BOUND,
        stop,
    }
}

/// The measurement from a finished run: its outcome `out` and the [`Meter`] that watched it.
/// Interrupted → [`Error::Interrupted`]; numerical instability → [`Error::NumericalInstability`];
/// out of bounds → divergent; decayed → equilibrium; settled or at τ_max → the LCO (or aperiodic
/// motion) over the newest whole periods, refused as [`Error::NumericalInstability`] when the
/// step does not resolve its extremes (see [`measure_controlled`]).
pub(crate) fn finish<M: Dynamics<S>, const S: usize>(
    meter: &Meter,
    out: &Outcome<S>,
    model: &M,
    options: &LcoOptions,
) -> Result<Lco, Error> {
    let o = options;
    let un = model.normal_speed();
    let state: State = core::array::from_fn(|i| out.state[i]);
    let at_rest = |converged| Lco {
        kind: LcoKind::Equilibrium,
        amplitude_deg: 0.0,
        mean_deg: state[idx::THETA].to_degrees(),
        plunge_amplitude: 0.0,
        plunge_mean: state[idx::XI],
        frequency_ratio: None,
        period_k: 0,
        converged,
        tau_end: out.tau,
        state,
    };
    match out.reason {
        StopReason::Interrupted => Err(Error::Interrupted),
        StopReason::NumericalInstability { dt_max } => Err(Error::NumericalInstability { tau: out.tau, dt_max }),
        StopReason::Diverged => Ok(Lco {
            kind: LcoKind::Divergent,
            amplitude_deg: f64::INFINITY,
            mean_deg: f64::NAN,
            plunge_amplitude: f64::INFINITY,
            plunge_mean: f64::NAN,
            frequency_ratio: None,
            period_k: 0,
            converged: true,
            tau_end: out.tau,
            state,
        }),
        StopReason::Decayed => Ok(at_rest(true)),
        StopReason::Sink | StopReason::EndTime => {
            if meter.count < 2 * o.block {
                // Too few cycles to measure. At the τ limit the motion neither decayed to rest nor
                // settled: a transient still growing or drifting, reported as such (aperiodic, not
                // converged, nothing measured), never as rest.
                if out.reason == StopReason::EndTime {
                    return Ok(Lco {
                        kind: LcoKind::Aperiodic,
                        amplitude_deg: f64::NAN,
                        mean_deg: f64::NAN,
                        plunge_amplitude: f64::NAN,
                        plunge_mean: f64::NAN,
                        frequency_ratio: None,
                        period_k: 0,
                        converged: false,
                        tau_end: out.tau,
                        state,
                    });
                }
                // The caller's sink stopped the run first: the motion is (nearly) at rest.
                return Ok(at_rest(false));
            }
            let tol = if meter.settled { o.rel_tol } else { o.distinct_tol };
            let k = meter.period(o.block, tol);
            let n = k.map_or(o.block, |k| k * (o.block / k));
            let s = meter.stats(n);
            let period = k.map_or(s.cycle, |k| k as f64 * s.cycle);
            // The step must resolve the motion it measured, as `check_step` asks of the system at
            // rest: a hardening spring's cycle is faster than the linear system, and a step too
            // coarse for it can sustain a spurious, numerical cycle.
            let mut extreme = [0.0; S];
            extreme[idx::XI] = abs(s.xi_mean) + s.xi_amplitude;
            extreme[idx::THETA] = abs(s.mean) + s.amplitude;
            let limit = model.stable_step_of(&extreme);
            if o.dt > STEP_SAFETY * limit {
                return Err(Error::NumericalInstability { tau: out.tau, dt_max: STEP_SAFETY * limit });
            }
            Ok(Lco {
                kind: if k.is_some() { LcoKind::Lco } else { LcoKind::Aperiodic },
                amplitude_deg: s.amplitude.to_degrees(),
                mean_deg: s.mean.to_degrees(),
                plunge_amplitude: s.xi_amplitude,
                plunge_mean: s.xi_mean,
                frequency_ratio: Some(2.0 * core::f64::consts::PI * un / period),
                period_k: k.unwrap_or(0),
                converged: meter.settled,
                tau_end: out.tau,
                state,
            })
        }
    }
}
