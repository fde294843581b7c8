//! Time marching: classical fixed-step fourth-order Runge-Kutta on the 8-state system
//! X′ = F(X, τ) (paper §3.2, Eqs. 26-29), including the initial-value forcing d(τ) ∝ φ′(τ).
//!
//! - [`Rk4`] advances one step. The forcing's exponentials e^(−ε_j τ) are carried from step to
//!   step by multiplication with e^(−ε_j dτ/2) (no `exp` per stage) and flushed to zero once they
//!   can no longer change the state, so a long run never computes with subnormal numbers.
//! - [`run`] drives a whole simulation: it hands every k-th state and every Poincaré-section
//!   crossing to a caller-supplied [`Sink`] (the core keeps nothing), and stops at the end time,
//!   once the motion has decayed to an equilibrium, when it diverges, or when the sink asks.
//! - Crossings are located inside the step by cubic Hermite interpolation between the step's end
//!   points and slopes, which is O(dτ⁴) accurate like the step itself.
//!
//! Switching surfaces (piecewise-linear springs, [`crate::restoring`], issue 12): with
//! G(x) = βx + e(x) and e(x) = p_r + q_r x in region r of x (below, in or above the gap), the
//! field is X′ = F_r(X) = J_r X + c_r + d(τ) on each side of the surfaces ξ = ξ_s and
//! θ = θ_s, with J_r the outer J plus the region's slope q_r in the acceleration rows and c_r
//! its constant p_r ([`Model::region_system`]). F is continuous across a surface (so is G), but
//! its derivative jumps there, and so does X″: a classical RK4 step whose stages straddle a
//! surface has a local error O(dτ²) ([`Switching::Stepped`]: at most second order globally, an
//! erratic 1.6 measured on lee-1997-freeplay, tests/freeplay_time.rs). The
//! located step ([`located_step`], [`Switching::Located`], the default) keeps the fourth order:
//!
//! 1. the trial step integrates F_r of the region r the step starts in, at every stage
//!    ([`Model::rhs_in`], the smooth extension of that region's field beyond its surfaces);
//! 2. if ξ or θ ends in another region, the crossing time is the root t* ∈ (0, 1) of
//!    y(t) = y_s on the step's cubic Hermite interpolant of that coordinate, whose slopes are the
//!    rates ξ′, θ′ at both ends (the next state components: no extra evaluation), by Brent's
//!    method to [`CROSSING_TOL`]; its error O(dτ⁴) in t* costs only O(dτ⁸) in the state, as
//!    F_r and the neighbour's field agree on the surface;
//! 3. the step is re-taken from its start to t* dτ in the old region, that degree of freedom's
//!    region is switched to the neighbour in the direction of motion, and the rest of the step,
//!    (1 − t*) dτ, is a new trial in the new region; further crossings in the same step are
//!    found the same way, up to [`MAX_SWITCHES_PER_STEP`];
//! 4. the forcing's exponentials are carried over the partial step by e^(−ε t* dτ/2) per half
//!    step (`exp`, only on event steps) and over the rest by the quotient of e^(−ε dτ/2) and
//!    that; at the step's end they are the plain step's, and τ stays steps × dτ.
//!
//! Grazing (a coordinate that enters a region and leaves it again inside one step, the same
//! region at both ends) is found as well: when the coordinate's rate changes sign in the step,
//! the extremum of its Hermite interpolant is checked against the surfaces, and a crossing
//! before it is located on [0, t_e]. A graze that the interpolant itself misses (the true
//! extremum beyond a surface by less than the interpolant's O(dτ⁴) error) goes unlocated; its
//! effect on the state is of the same order. A step with no crossing costs one region lookup
//! and two compares more than a plain step; smooth springs take the plain step unchanged.
//! Section crossings ([`Watch`]) are still interpolated between the step's ends, with an error
//! O(dτ³) in a step that switched (the interpolant spans the jump of X″).
//!
//! Step-size safety (RK4's stability region, see [`crate::stability_region`]):
//! - before a run, [`check_step`] (and [`Rk4::checked`], which every user-given dτ goes through)
//!   refuses a step outside [`STEP_SAFETY`] × the stability limit of the linear system's fastest
//!   eigenvalue ([`Error::StepUnstable`]) or below [`MIN_STEP_FRACTION`] of its fastest period
//!   ([`Error::StepTooSmall`]);
//! - during a run, cubic springs stiffen with amplitude: when a run leaves its bounds, [`run`]
//!   looks at the eigenvalues of the local Jacobian at the last state before, and reports
//!   [`StopReason::NumericalInstability`] instead of [`StopReason::Diverged`] when dτ lies outside
//!   RK4's region there. [`lco::measure`](crate::lco::measure) turns it into
//!   [`Error::NumericalInstability`]; a front end that drives [`run`] itself should do the same.

use crate::error::Error;
use crate::math::{abs, brent, exp};
use crate::model::{Model, State, idx};
use crate::restoring::{Region, region_of};
use core::ops::ControlFlow;

/// What the stepper ([`Rk4`], [`located_step`]), [`run`] and the LCO measurement need of a model
/// whose first-order state has `S` components, the first eight in the single-mode layout
/// [ξ₁, ξ₁′, θ₁, θ₁′, w1..w4] ([`idx`]): the right-hand side with the initial-value forcing's
/// accelerations, the smooth field of one region of the piecewise laws (which act on ξ₁ and
/// θ₁), the switching surfaces, the Wagner lags, and the step checks. [`Model`] (S = 8) and
/// [`crate::modal::ModalModel`] (S = 4(N + M)) implement it.
pub trait Dynamics<const S: usize>: Copy {
    /// The accelerations per unit φ′(τ) of the initial-value forcing of a run from a given
    /// state (one per acceleration row).
    type Forcing: Copy + PartialEq;

    /// The forcing of a run that starts at `x0` with zero lag states.
    fn forcing_of(&self, x0: &[f64; S]) -> Self::Forcing;

    /// No forcing (a run that continues an earlier motion).
    fn no_forcing(&self) -> Self::Forcing;

    /// F(X) with the forcing `amp` × `s` (s = φ′(τ) at this τ), the piecewise laws evaluated in
    /// the regions X lies in.
    fn rhs_forced(&self, x: &[f64; S], amp: &Self::Forcing, s: f64) -> [f64; S];

    /// F(X) on the smooth field of `regions` of the piecewise laws (like [`Model::rhs_in`]).
    fn rhs_forced_in(&self, x: &[f64; S], amp: &Self::Forcing, s: f64, regions: [Region; 2]) -> [f64; S];

    /// The regions of ξ₁ and θ₁ relative to their laws' switching surfaces.
    fn regions_of(&self, x: &[f64; S]) -> [Region; 2];

    /// Per degree of freedom (ξ₁, θ₁), its switching surfaces (±∞ for a smooth law).
    fn surfaces_of(&self) -> &[[f64; 2]; 2];

    /// Whether a law is piecewise.
    fn piecewise(&self) -> bool;

    /// The Wagner coefficients.
    fn wagner_of(&self) -> &crate::case::Wagner;

    /// Wagner lag rates ε₁, ε₂.
    fn lags(&self) -> [f64; 2];

    /// U_n* of the model.
    fn normal_speed(&self) -> f64;

    /// ω̄ = ω_h/ω_α of the case.
    fn frequency_ratio(&self) -> f64;

    /// The range of steps a run accepts (`(dt_min, dt_max)`, see [`step_range`]).
    fn steps_accepted(&self) -> Result<(f64, f64), Error>;

    /// RK4's stability limit at state `x` ([`stable_step_at`]); `f64::INFINITY` for no claim.
    fn stable_step_of(&self, x: &[f64; S]) -> f64;
}

impl Dynamics<8> for Model {
    type Forcing = [f64; 2];

    #[inline(always)]
    fn forcing_of(&self, x0: &State) -> [f64; 2] {
        self.initial_forcing(x0[idx::XI], x0[idx::THETA])
    }

    #[inline(always)]
    fn no_forcing(&self) -> [f64; 2] {
        [0.0, 0.0]
    }

    #[inline(always)]
    fn rhs_forced(&self, x: &State, amp: &[f64; 2], s: f64) -> State {
        self.rhs(x, [amp[0] * s, amp[1] * s])
    }

    #[inline(always)]
    fn rhs_forced_in(&self, x: &State, amp: &[f64; 2], s: f64, regions: [Region; 2]) -> State {
        self.rhs_in(x, [amp[0] * s, amp[1] * s], regions)
    }

    #[inline(always)]
    fn regions_of(&self, x: &State) -> [Region; 2] {
        self.regions(x)
    }

    #[inline(always)]
    fn surfaces_of(&self) -> &[[f64; 2]; 2] {
        self.switching_surfaces()
    }

    #[inline(always)]
    fn piecewise(&self) -> bool {
        self.is_piecewise()
    }

    #[inline(always)]
    fn wagner_of(&self) -> &crate::case::Wagner {
        self.wagner()
    }

    #[inline(always)]
    fn lags(&self) -> [f64; 2] {
        self.lag_rates()
    }

    #[inline(always)]
    fn normal_speed(&self) -> f64 {
        self.speed_normal()
    }

    #[inline(always)]
    fn frequency_ratio(&self) -> f64 {
        self.omega_ratio()
    }

    fn steps_accepted(&self) -> Result<(f64, f64), Error> {
        step_range(self)
    }

    fn stable_step_of(&self, x: &State) -> f64 {
        stable_step_at(self, x)
    }
}

/// Below this the forcing's exponentials are flushed to zero: far under the rounding of any
/// state of size 1e-200 or more, and far above the subnormal range.
const FORCING_FLUSH: f64 = 1e-290;

/// Default step dτ (see the convergence study in BENCHMARKS.md and the tests).
pub const DEFAULT_DT: f64 = 0.05;

pub use crate::stability_region::stable_step;

/// The accepted step is at most this fraction of RK4's stability limit for the fastest
/// eigenvalue of the linear system (at rest). Two reasons: (1) the hardening cubic springs make
/// the motion's local frequencies faster than the ones at rest, and with a quarter of the limit
/// the step stays stable until the fastest local frequency has grown fourfold (3γθ² = 15β);
/// (2) at the limit itself RK4 is stable but no longer resolves the fastest mode: a lightly
/// damped mode at dτ|λ| ≈ 1 (a third of the limit, six steps a period) gets a numerical damping
/// ratio of ≈ 0.007 — for `eken-kaya-2015` with β_α = 10⁶ at U* = 50 and dτ = 0.05, nine times
/// its aerodynamic damping, and the measured motion is 40 times too large — while at a quarter
/// (≥ 8.9 steps a period) the added damping ratio is ≤ 0.0012 and the frequency error ≤ 0.2 %.
pub const STEP_SAFETY: f64 = 0.25;

/// The smallest accepted step as a fraction of the system's fastest period: below it a run
/// takes more than a million steps per period, each changing the state by less than a few
/// thousand ulps, so rounding (not the method, whose error is then ~1e-26 per step) sets the
/// accuracy and a run of useful length takes hours. Such a step is a typing error.
pub const MIN_STEP_FRACTION: f64 = 1e-6;

/// The range of steps [`check_step`] accepts for `model`: `(dt_min, dt_max)` with
/// dt_max = [`STEP_SAFETY`] × [`stable_step`] of the eigenvalues of J (the linear system at
/// rest, [`crate::flutter::eigenvalues`]) and dt_min = [`MIN_STEP_FRACTION`] × the fastest
/// period, the smallest of 2π/|Im λ| over the oscillatory eigenvalues and 1/|λ| over the real
/// ones. A model whose J is not finite (a speed so small that 1/U_n*² overflows) has
/// eigenvalues beyond any step: `(0, 0)`.
pub fn step_range(model: &Model) -> Result<(f64, f64), Error> {
    if !model.linear_matrix().iter().all(|v| v.is_finite()) {
        return Ok((0.0, 0.0));
    }
    let ev = crate::flutter::eigenvalues(model)?;
    Ok(step_range_of(&ev))
}

/// [`step_range`] from the eigenvalues of the linear system at rest: dt_max = [`STEP_SAFETY`]
/// × [`stable_step`], dt_min = [`MIN_STEP_FRACTION`] × the fastest period.
pub fn step_range_of(ev: &[num_complex::Complex64]) -> (f64, f64) {
    let dt_max = STEP_SAFETY * stable_step(ev);
    let mut period = f64::INFINITY;
    for l in ev {
        let t = if l.im != 0.0 { 2.0 * core::f64::consts::PI / abs(l.im) } else { 1.0 / abs(l.re) };
        period = period.min(t);
    }
    let dt_min = if period.is_finite() { MIN_STEP_FRACTION * period } else { 0.0 };
    (dt_min, dt_max)
}

/// Checks a user-given step dτ for `model` before a run: a finite number > 0
/// ([`Error::InvalidArgument`] naming `dt`), at most dt_max ([`Error::StepUnstable`]) and at
/// least dt_min ([`Error::StepTooSmall`]) of [`step_range`]. Costs one 8×8 eigenvalue
/// decomposition (~10 µs).
pub fn check_step(model: &Model, dt: f64) -> Result<(), Error> {
    check_step_of(model, dt)
}

/// [`check_step`] for any [`Dynamics`]: the range is its [`Dynamics::steps_accepted`].
pub fn check_step_of<M: Dynamics<S>, const S: usize>(model: &M, dt: f64) -> Result<(), Error> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::InvalidArgument { name: "dt", value: dt, allowed: "must be a finite number > 0" });
    }
    let (dt_min, dt_max) = model.steps_accepted()?;
    if dt > dt_max {
        return Err(Error::StepUnstable { dt, dt_max });
    }
    if dt < dt_min {
        return Err(Error::StepTooSmall { dt, dt_min });
    }
    Ok(())
}

/// Divergence bound on |θ|, radians: a full turn. The small-angle aerodynamics and the cubic
/// springs stopped meaning anything long before; a motion that gets there has diverged.
pub const THETA_BOUND: f64 = 2.0 * core::f64::consts::PI;

/// Divergence bound on |ξ|, semichords: a thousand semichords of plunge (LCO plunge amplitudes
/// are O(1)); a motion that gets there has diverged.
pub const XI_BOUND: f64 = 1e3;

/// How [`Rk4`] treats the switching surfaces of a piecewise-linear spring law (module docs,
/// "Switching surfaces"). Smooth springs have none: both give the same bits there.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Switching {
    /// Every step integrates the smooth field of the region it starts in and locates the
    /// crossings inside the step ([`located_step`]): fourth order across the switches. The
    /// default.
    #[default]
    Located,
    /// Every RK4 stage evaluates the laws in the region its own state lies in
    /// ([`Model::rhs`]), as if the law were smooth: no location, and a step that straddles a
    /// switch has a local error O(dτ²) (at most second order globally, and erratic: each crossing's
    /// error depends on where in its step it falls). For order studies and
    /// comparisons only.
    Stepped,
}

/// Most switching-surface crossings [`located_step`] locates inside one step. A coordinate
/// needs to travel at least the gap's width δ between two crossings of the same law (or to turn
/// round, a grazing pass, which takes two), so more than four in one step means a step far too
/// coarse for the gap or a coordinate chattering on a surface to rounding. At the cap the rest
/// of the step is integrated in the region reached so far (the last trial sub-step is taken as
/// it is) and the next step starts in the region its start state lies in, as a
/// [`Switching::Stepped`] step would.
pub const MAX_SWITCHES_PER_STEP: u32 = 4;

/// A classical RK4 stepper for one model at one speed: the single-mode [`Model`] by default,
/// any [`Dynamics`] of `S` states.
#[derive(Debug, Clone, Copy)]
pub struct Rk4<M: Dynamics<S> = Model, const S: usize = 8> {
    model: M,
    dt: f64,
    steps: u64,
    amp: M::Forcing,
    lag: [f64; 2],
    half: [f64; 2],
    /// The model is piecewise and the stepper locates its switches.
    located: bool,
    /// Steps that located at least one crossing.
    event_steps: u64,
    /// Crossings located.
    switches: u64,
}

impl<M: Dynamics<S>, const S: usize> Rk4<M, S> {
    /// A stepper with step `dt` (> 0, in τ) for a run that starts at τ = 0 from `x0`. With
    /// `forced`, the initial-value forcing of a run started at (ξ(0), θ(0)) with zero lag states
    /// is included (paper Eqs. 21-22); a run that continues an earlier motion (lag states already
    /// built up) passes `false`.
    pub fn new(model: M, dt: f64, x0: &[f64; S], forced: bool) -> Result<Self, Error> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::InvalidArgument { name: "dt", value: dt, allowed: "must be a finite number > 0" });
        }
        let w = *model.wagner_of();
        let amp = if forced { model.forcing_of(x0) } else { model.no_forcing() };
        let lag = if forced && amp != model.no_forcing() { [w.psi1 * w.eps1, w.psi2 * w.eps2] } else { [0.0, 0.0] };
        Ok(Self {
            located: model.piecewise(),
            model,
            dt,
            steps: 0,
            amp,
            lag,
            half: [exp(-0.5 * w.eps1 * dt), exp(-0.5 * w.eps2 * dt)],
            event_steps: 0,
            switches: 0,
        })
    }

    /// The stepper with switching treatment `switching` ([`Switching::Located`] by default;
    /// no effect on smooth springs).
    pub fn with_switching(mut self, switching: Switching) -> Self {
        self.located = self.model.piecewise() && switching == Switching::Located;
        self
    }

    /// How the stepper treats switching surfaces (`Located` for a smooth model).
    pub fn switching(&self) -> Switching {
        if self.located || !self.model.piecewise() { Switching::Located } else { Switching::Stepped }
    }

    /// Steps so far that located at least one switching-surface crossing, and the crossings
    /// located (both 0 for smooth springs or [`Switching::Stepped`]).
    pub fn switch_counts(&self) -> (u64, u64) {
        (self.event_steps, self.switches)
    }

    /// [`Rk4::new`] for a step the user chose: the step is first checked with [`check_step`]
    /// (one eigenvalue decomposition). Internal users whose step is derived from a resolved
    /// period (Floquet, harmonic-balance starts) or already checked use [`Rk4::new`].
    pub fn checked(model: M, dt: f64, x0: &[f64; S], forced: bool) -> Result<Self, Error> {
        check_step_of(&model, dt)?;
        Self::new(model, dt, x0, forced)
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The step dτ.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// τ reached: steps × dτ (not a running sum, so it carries no accumulated rounding).
    pub fn tau(&self) -> f64 {
        self.steps as f64 * self.dt
    }

    /// F(X) at the current τ.
    #[inline]
    pub fn slope(&self, x: &[f64; S]) -> [f64; S] {
        self.model.rhs_forced(x, &self.amp, self.lag[0] + self.lag[1])
    }

    /// One RK4 step from `x` at the current τ; advances τ by dτ and returns X(τ + dτ).
    #[inline]
    pub fn step(&mut self, x: &[f64; S]) -> [f64; S] {
        self.step_with_slope(x).0
    }

    /// One RK4 step, also returning F(X) at the start of the step (the first stage), which
    /// Hermite interpolation inside the step needs.
    #[inline]
    pub fn step_with_slope(&mut self, x: &[f64; S]) -> ([f64; S], [f64; S]) {
        if self.located {
            return self.step_located(x);
        }
        let h = self.dt;
        let m = &self.model;
        let amp = &self.amp;
        let [l0, l1] = self.lag;
        let [h0, h1] = self.half;
        let (m0, m1) = (l0 * h0, l1 * h1);
        let (e0, e1) = (m0 * h0, m1 * h1);
        let s_mid = m0 + m1;

        let k1 = m.rhs_forced(x, amp, l0 + l1);
        let t: [f64; S] = core::array::from_fn(|i| x[i] + 0.5 * h * k1[i]);
        let k2 = m.rhs_forced(&t, amp, s_mid);
        let t: [f64; S] = core::array::from_fn(|i| x[i] + 0.5 * h * k2[i]);
        let k3 = m.rhs_forced(&t, amp, s_mid);
        let t: [f64; S] = core::array::from_fn(|i| x[i] + h * k3[i]);
        let k4 = m.rhs_forced(&t, amp, e0 + e1);
        let sixth = h / 6.0;
        let out: [f64; S] = core::array::from_fn(|i| x[i] + sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));

        self.steps += 1;
        self.lag = [if e0 < FORCING_FLUSH { 0.0 } else { e0 }, if e1 < FORCING_FLUSH { 0.0 } else { e1 }];
        (out, k1)
    }

    /// [`Rk4::step_with_slope`] of a piecewise model with located switches ([`located_step`]).
    /// The forcing's exponentials at the step's end are the plain step's (l·h·h), whatever
    /// crossings the step located, so τ and the forcing stay on the grid of whole steps.
    #[inline(never)]
    fn step_located(&mut self, x: &[f64; S]) -> ([f64; S], [f64; S]) {
        let (out, k1, n) = located_step(&self.model, self.dt, x, self.lag, self.half, self.amp);
        if n > 0 {
            self.event_steps += 1;
            self.switches += n as u64;
        }
        let [l0, l1] = self.lag;
        let [h0, h1] = self.half;
        let (e0, e1) = (l0 * h0 * h0, l1 * h1 * h1);
        self.steps += 1;
        self.lag = [if e0 < FORCING_FLUSH { 0.0 } else { e0 }, if e1 < FORCING_FLUSH { 0.0 } else { e1 }];
        (out, k1)
    }
}

/// One classical RK4 step of length `h` from `x` with every stage on the smooth field of the
/// piecewise laws' `regions` ([`Model::rhs_in`]), the initial-value forcing's exponentials at
/// `lag` at the start and multiplied by `half` = e^(−ε h/2) per half step, `amp` its
/// accelerations per unit φ′. Returns the end state, the first stage k1 and the exponentials at
/// the end (not flushed). The operations of [`Rk4::step_with_slope`], with `rhs_in` for `rhs`.
#[inline(always)]
pub(crate) fn region_step<M: Dynamics<S>, const S: usize>(
    m: &M,
    x: &[f64; S],
    h: f64,
    lag: [f64; 2],
    half: [f64; 2],
    amp: M::Forcing,
    regions: [Region; 2],
) -> ([f64; S], [f64; S], [f64; 2]) {
    let [l0, l1] = lag;
    let [h0, h1] = half;
    let (m0, m1) = (l0 * h0, l1 * h1);
    let (e0, e1) = (m0 * h0, m1 * h1);
    let s_mid = m0 + m1;
    let k1 = m.rhs_forced_in(x, &amp, l0 + l1, regions);
    let t: [f64; S] = core::array::from_fn(|i| x[i] + 0.5 * h * k1[i]);
    let k2 = m.rhs_forced_in(&t, &amp, s_mid, regions);
    let t: [f64; S] = core::array::from_fn(|i| x[i] + 0.5 * h * k2[i]);
    let k3 = m.rhs_forced_in(&t, &amp, s_mid, regions);
    let t: [f64; S] = core::array::from_fn(|i| x[i] + h * k3[i]);
    let k4 = m.rhs_forced_in(&t, &amp, e0 + e1, regions);
    let sixth = h / 6.0;
    let out: [f64; S] = core::array::from_fn(|i| x[i] + sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));
    (out, k1, [e0, e1])
}

/// One event-located RK4 step of a piecewise model (module docs, "Switching surfaces"): the
/// trial step of length `h` on the field of the regions `x` lies in; while the trial's cubic
/// Hermite interpolant of ξ or θ (with ξ′, θ′ as its slopes) leaves its region, the step is
/// re-taken from its (sub-)start to the first crossing in the old region, that degree of
/// freedom's region is switched to the neighbour in the direction of motion, and the rest of
/// the step is a new trial in the new regions, up to [`MAX_SWITCHES_PER_STEP`] crossings. The
/// forcing's exponentials are carried over each partial step of length h₁ by e^(−ε h₁/2)
/// (`exp`, on event steps only) and over the remainder by the quotient of the step's factor and
/// that one. Returns the end state, F(X) at the start (the first stage of the first trial, equal
/// to [`Model::rhs`] at `x`) and the number of crossings located. A step without a crossing is
/// exactly its trial step (the same bits as the batch kernel's).
#[inline]
pub fn located_step<M: Dynamics<S>, const S: usize>(
    m: &M,
    h: f64,
    x: &[f64; S],
    lag: [f64; 2],
    half: [f64; 2],
    amp: M::Forcing,
) -> ([f64; S], [f64; S], u32) {
    let mut regions = m.regions_of(x);
    let (mut out, k1, _) = region_step(m, x, h, lag, half, amp, regions);
    let surfaces = m.surfaces_of();
    let Some(mut next) = next_switch(x, &out, h, regions, surfaces) else {
        return (out, k1, 0);
    };
    let eps = m.lags();
    let (mut xs, mut span, mut lag_s, mut half_s) = (*x, h, lag, half);
    let mut n = 0;
    loop {
        let (t, dof, to) = next;
        n += 1;
        let h1 = t * span;
        if h1 > 0.0 {
            let forced = lag_s != [0.0, 0.0];
            let half1 = if forced { [exp(-0.5 * eps[0] * h1), exp(-0.5 * eps[1] * h1)] } else { half_s };
            let (xe, _, le) = region_step(m, &xs, h1, lag_s, half1, amp, regions);
            xs = xe;
            lag_s = le;
            if forced {
                half_s = [half_s[0] / half1[0], half_s[1] / half1[1]];
            }
            span -= h1;
        }
        regions[dof] = to;
        if span <= 0.0 {
            out = xs;
            break;
        }
        out = region_step(m, &xs, span, lag_s, half_s, amp, regions).0;
        if n >= MAX_SWITCHES_PER_STEP {
            break;
        }
        match next_switch(&xs, &out, span, regions, surfaces) {
            Some(s) => next = s,
            None => break,
        }
    }
    (out, k1, n)
}

/// The first switch inside a (sub-)step of length `h` from `x0` to the trial end `x1` in
/// `regions`: (fraction of the step, degree of freedom, its new region), the earliest over the
/// piecewise degrees of freedom (surfaces ±∞ for a smooth law, never switched).
#[inline(always)]
pub(crate) fn next_switch<const S: usize>(
    x0: &[f64; S],
    x1: &[f64; S],
    h: f64,
    regions: [Region; 2],
    surfaces: &[[f64; 2]; 2],
) -> Option<(f64, usize, Region)> {
    let mut best: Option<(f64, usize, Region)> = None;
    for (d, c) in [idx::XI, idx::THETA].into_iter().enumerate() {
        let s = surfaces[d];
        if !s[0].is_finite() {
            continue;
        }
        if let Some((t, to)) = first_switch(x0[c], x1[c], x0[c + 1], x1[c + 1], h, regions[d], s)
            && best.is_none_or(|b| t < b.0)
        {
            best = Some((t, d, to));
        }
    }
    best
}

/// Where the cubic Hermite interpolant y(t) of one coordinate over a step of length `h`
/// ((y0, d0) → (y1, d1), d the coordinate's rate) first leaves region `r` of the surfaces `s`:
/// the fraction t and the neighbouring region it enters. When the rate changes sign inside the
/// step, the interpolant's extremum t_e is checked too, so that a grazing pass (in and out of
/// a region within the step, the same region at both ends) is found: the crossing lies in
/// [0, t_e] if the extremum is beyond `r`, else in [t_e, 1]; y is monotone on either, so the
/// root (Brent's method to [`CROSSING_TOL`]) is unique. `None` when y stays in `r`.
#[inline(always)]
fn first_switch(y0: f64, y1: f64, d0: f64, d1: f64, h: f64, r: Region, s: [f64; 2]) -> Option<(f64, Region)> {
    let r_end = region_of(y1, s);
    if r_end == r && d0 * d1 >= 0.0 {
        return None;
    }
    let y = |t: f64| hermite(y0, y1, d0, d1, h, t);
    let (a, b, target) = match (d0 * d1 < 0.0).then(|| extremum(y0, y1, d0, d1, h)) {
        Some(te) => {
            let r_ext = region_of(y(te), s);
            if r_ext != r {
                (0.0, te, r_ext)
            } else if r_end != r {
                (te, 1.0, r_end)
            } else {
                return None;
            }
        }
        None => (0.0, 1.0, r_end),
    };
    let up = target > r;
    let (level, to) = if up { (s[r as usize], r + 1) } else { (s[r as usize - 1], r - 1) };
    let beyond = |v: f64| if up { region_of(v, s) > r } else { region_of(v, s) < r };
    let (ya, yb) = (y(a), y(b));
    // Already beyond at the bracket's start (a coordinate on the surface to rounding): now.
    if beyond(ya) {
        return Some((a, to));
    }
    if !beyond(yb) {
        return Some((b, to));
    }
    let g = |t: f64| Ok::<f64, core::convert::Infallible>(y(t) - level);
    let t = match brent(g, a, b, ya - level, yb - level, CROSSING_TOL, CROSSING_MAX_ITERATIONS) {
        Ok(Some(t)) => t,
        _ => b,
    };
    Some((t, to))
}

/// The fraction t ∈ (0, 1) where the cubic Hermite interpolant of (y0, d0) → (y1, d1) on a
/// step of length `h` has its extremum, for rates d0, d1 of opposite signs: the one root of
/// y′(t) = c + 2b t + 3a t² in (0, 1), with y = y0 + c t + b t² + a t³.
#[inline]
pub(crate) fn extremum(y0: f64, y1: f64, d0: f64, d1: f64, h: f64) -> f64 {
    let c = h * d0;
    let b = 3.0 * (y1 - y0) - 2.0 * h * d0 - h * d1;
    let a = 2.0 * (y0 - y1) + h * d0 + h * d1;
    // 3a t² + 2b t + c = 0; p′(0) and p′(1) have opposite signs, so exactly one root in (0, 1).
    let (qa, qb) = (3.0 * a, 2.0 * b);
    let disc = (qb * qb - 4.0 * qa * c).max(0.0);
    let q = -0.5 * (qb + libm::copysign(crate::math::sqrt(disc), qb));
    let r1 = if qa != 0.0 { q / qa } else { f64::NAN };
    let r2 = if q != 0.0 { c / q } else { f64::NAN };
    let inside = |t: f64| (0.0..=1.0).contains(&t);
    let t = if inside(r1) {
        r1
    } else if inside(r2) {
        r2
    } else {
        0.5
    };
    t.clamp(0.0, 1.0)
}

/// The initial state of a case's run: θ(0) from `initial.alpha_deg`, everything else zero
/// (paper Eq. 29, with the lag states w1..w4 starting at zero).
pub fn initial_state(case: &crate::Case) -> State {
    let mut x = [0.0; 8];
    x[idx::THETA] = case.initial_pitch();
    x
}

/// A Poincaré section: state component `component` passing through `level`.
/// The extrema of θ are the section θ′ = 0 (`component = idx::THETA_RATE`, `level = 0`):
/// falling crossings are maxima, rising ones minima.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoincareSection {
    /// Index into the state (see [`idx`]).
    pub component: usize,
    /// The level crossed.
    pub level: f64,
}

impl PoincareSection {
    /// Extrema of the pitch angle θ (θ′ = 0).
    pub const PITCH_EXTREMA: Self = Self { component: idx::THETA_RATE, level: 0.0 };
    /// Extrema of the plunge ξ (ξ′ = 0).
    pub const PLUNGE_EXTREMA: Self = Self { component: idx::XI_RATE, level: 0.0 };
}

/// One crossing of a Poincaré section, located inside the step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing<const S: usize = 8> {
    /// Which of the run's sections (its index in [`RunOptions::sections`]).
    pub section: usize,
    /// Whether the component was increasing through the level.
    pub rising: bool,
    /// τ of the crossing.
    pub tau: f64,
    /// The interpolated state at the crossing.
    pub state: [f64; S],
}

/// What a run reports to its caller while it goes. Every method may stop the run by returning
/// `ControlFlow::Break(())`.
pub trait Sink<const S: usize = 8> {
    /// Every `every`-th state (and the initial one), with its τ.
    fn sample(&mut self, _tau: f64, _x: &[f64; S]) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    /// Every crossing of one of the run's Poincaré sections.
    fn crossing(&mut self, _c: &Crossing<S>) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    /// After every step, with the new state (for running measurements that need every step).
    fn step(&mut self, _tau: f64, _x: &[f64; S]) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

/// A sink that keeps nothing.
impl<const S: usize> Sink<S> for () {}

/// Stop once the motion has come to rest: over `windows` consecutive windows of `window` τ,
/// the peak-to-peak range of both ξ and θ stayed below `threshold`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecayStop {
    /// Largest peak-to-peak range (ξ in semichords, θ in radians) that counts as rest.
    pub threshold: f64,
    /// Window length in τ; `None` takes two periods of the slower uncoupled mode,
    /// 4π U_n*/min(ω̄, 1).
    pub window: Option<f64>,
    /// Consecutive quiet windows required.
    pub windows: u32,
}

impl Default for DecayStop {
    fn default() -> Self {
        Self { threshold: 1e-9, window: None, windows: 3 }
    }
}

/// Settings of [`run`].
#[derive(Debug, Clone, Copy)]
pub struct RunOptions<'a> {
    /// Step dτ.
    pub dt: f64,
    /// End time τ_end.
    pub tau_end: f64,
    /// Hand every `every`-th state to [`Sink::sample`] (≥ 1).
    pub every: u64,
    /// Poincaré sections whose crossings go to [`Sink::crossing`].
    pub sections: &'a [PoincareSection],
    /// Stop early once the motion has decayed (`None`: never).
    pub decay: Option<DecayStop>,
    /// Divergence bound on |θ| in radians (the run also stops on any non-finite state).
    pub theta_bound: f64,
    /// Divergence bound on |ξ| in semichords.
    pub xi_bound: f64,
    /// Stop flag, polled every [`crate::control::POLL_STEPS`] steps; a set flag ends the run with
    /// [`StopReason::Interrupted`].
    pub stop: Option<&'a core::sync::atomic::AtomicBool>,
}

impl Default for RunOptions<'_> {
    fn default() -> Self {
        Self {
            dt: DEFAULT_DT,
            tau_end: 10_000.0,
            every: 1,
            sections: &[],
            decay: Some(DecayStop::default()),
            theta_bound: THETA_BOUND,
            xi_bound: XI_BOUND,
            stop: None,
        }
    }
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StopReason {
    /// τ_end reached.
    EndTime,
    /// The motion decayed to an equilibrium (see [`DecayStop`]).
    Decayed,
    /// A state became non-finite or left the bounds, with the step inside RK4's stability region
    /// for the local Jacobian at the last state before: a physical divergence.
    Diverged,
    /// A state became non-finite or left the bounds, and the step lies outside RK4's stability
    /// region for the eigenvalues of the local Jacobian ([`Model::jacobian`]) at the last state
    /// before (the cubic springs had stiffened the motion past what the step resolves): the
    /// growth is numerical, not physical. Report it as [`Error::NumericalInstability`] with the
    /// outcome's τ.
    NumericalInstability {
        /// A step stable at the amplitude reached: [`STEP_SAFETY`] × [`stable_step`] of the
        /// local Jacobian's eigenvalues.
        dt_max: f64,
    },
    /// The sink asked to stop.
    Sink,
    /// The run's stop flag was set (Ctrl-C).
    Interrupted,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome<const S: usize = 8> {
    /// Why it stopped.
    pub reason: StopReason,
    /// τ at the stop (for divergence: where it happened).
    pub tau: f64,
    /// Steps taken.
    pub steps: u64,
    /// The last state.
    pub state: [f64; S],
}

/// Runs `rk` from `x0` (at the stepper's current τ) under `options`, reporting to `sink`.
///
/// Each step is watched by a [`Watch`] (bounds, section crossings, the sink, rest detection,
/// the stop flag), the same per-step code the lockstep runs of [`crate::settle`] use.
pub fn run<M: Dynamics<S>, K: Sink<S> + ?Sized, const S: usize>(
    rk: &mut Rk4<M, S>,
    x0: &[f64; S],
    options: &RunOptions<'_>,
    sink: &mut K,
) -> Result<Outcome<S>, Error> {
    let mut watch = Watch::new(options, rk.model(), rk.dt(), rk.tau())?;
    let mut x = *x0;
    if let Some(reason) = watch.begin(rk.tau(), &x, sink) {
        return Ok(Outcome { reason, tau: rk.tau(), steps: 0, state: x });
    }
    let n_steps = watch.steps();
    for n in 1..=n_steps {
        let tau0 = rk.tau();
        let (x1, f0) = rk.step_with_slope(&x);
        let tau1 = rk.tau();
        if let Some(reason) = watch.after_step(n, tau0, tau1, &x, &x1, &f0, |y| rk.slope(y), sink) {
            return Ok(ended(rk.model(), rk.dt(), reason, n, tau1, &x, &x1));
        }
        x = x1;
    }
    Ok(Outcome { reason: StopReason::EndTime, tau: rk.tau(), steps: n_steps, state: x })
}

/// The outcome of a run that stopped for `reason` after step `steps` (at τ = `tau`) from
/// `before` to `after`. A state outside the bounds ([`StopReason::Diverged`] from
/// [`Watch::after_step`]) is told from a numerical instability by the local Jacobian at
/// `before`, the last state inside ([`divergence`]); the outcome's state is `after` either way.
pub(crate) fn ended<M: Dynamics<S>, const S: usize>(
    model: &M,
    dt: f64,
    reason: StopReason,
    steps: u64,
    tau: f64,
    before: &[f64; S],
    after: &[f64; S],
) -> Outcome<S> {
    let reason = if reason == StopReason::Diverged { divergence(model, dt, *before) } else { reason };
    Outcome { reason, tau, steps, state: *after }
}

/// The per-step watch of one trajectory under [`RunOptions`]: everything [`run`] does after
/// each step, in this order: the divergence bounds, the Poincaré-section crossings (located
/// inside the step, handed to the sink), the sink's per-step and sampled states, rest detection
/// ([`DecayStop`]) and the stop flag every [`crate::control::POLL_STEPS`] steps. [`run`] and the
/// lockstep runs of [`crate::settle`] call the same methods, so a lane's run is the single
/// trajectory's run.
#[derive(Debug, Clone, Copy)]
pub struct Watch<'a> {
    dt: f64,
    steps: u64,
    sections: &'a [PoincareSection],
    every: u64,
    next_sample: u64,
    theta_bound: f64,
    xi_bound: f64,
    stop: Option<&'a core::sync::atomic::AtomicBool>,
    decay: Option<DecayWatch>,
}

impl<'a> Watch<'a> {
    /// The watch of a run of `model` with step `dt` from τ = `tau0` under `options`, which are
    /// checked first: τ_end finite and ≥ 0, `every` ≥ 1, bounds > 0, sections on a component
    /// 0..=7 at a finite level, and the decay stop's threshold and window > 0
    /// ([`Error::InvalidArgument`] naming the setting).
    pub fn new<M: Dynamics<S>, const S: usize>(
        options: &RunOptions<'a>,
        model: &M,
        dt: f64,
        tau0: f64,
    ) -> Result<Self, Error> {
        let o = options;
        check_tau_end(o.tau_end)?;
        if o.every == 0 {
            return Err(Error::InvalidArgument { name: "every", value: 0.0, allowed: "must be >= 1" });
        }
        if !(o.theta_bound > 0.0 && o.xi_bound > 0.0) {
            return Err(Error::InvalidArgument {
                name: "theta_bound",
                value: o.theta_bound,
                allowed: "bounds must be > 0",
            });
        }
        if let Some(s) = o.sections.iter().find(|s| s.component >= 8 || !s.level.is_finite()) {
            return Err(Error::InvalidArgument {
                name: "section",
                value: s.component as f64,
                allowed: "component must be 0..=7 with a finite level",
            });
        }
        let decay = match o.decay {
            Some(d) => Some(DecayWatch::new(&d, model.normal_speed(), model.frequency_ratio(), tau0)?),
            None => None,
        };
        Ok(Self {
            dt,
            steps: libm::ceil((o.tau_end - tau0) / dt - 1e-9).max(0.0) as u64,
            sections: o.sections,
            every: o.every,
            next_sample: o.every,
            theta_bound: o.theta_bound,
            xi_bound: o.xi_bound,
            stop: o.stop,
            decay,
        })
    }

    /// Steps the run takes to reach τ_end: ⌈(τ_end − τ0)/dτ − 10⁻⁹⌉, at least 0.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Whether the per-step test of the crossings and bounds can be left to a vectorised check
    /// that flags any sign change of ξ′ or θ′ and any state outside |θ| ≤ `theta_bound`,
    /// |ξ| ≤ `xi_bound` or not finite: the run's sections are ξ′ = 0 and θ′ = 0 only, with
    /// these bounds. Between flagged steps [`Watch::moved`] then does all that
    /// [`Watch::after_step`] would.
    pub fn extrema_only(&self, theta_bound: f64, xi_bound: f64) -> bool {
        self.theta_bound == theta_bound
            && self.xi_bound == xi_bound
            && self
                .sections
                .iter()
                .all(|s| *s == PoincareSection::PITCH_EXTREMA || *s == PoincareSection::PLUNGE_EXTREMA)
    }

    /// The start of the run at τ = `tau0` from `x0`: the first sample. `Some` when the sink
    /// stopped the run there ([`StopReason::Sink`], no step taken).
    #[inline]
    pub fn begin<K: Sink<S> + ?Sized, const S: usize>(
        &self,
        tau0: f64,
        x0: &[f64; S],
        sink: &mut K,
    ) -> Option<StopReason> {
        sink.sample(tau0, x0).is_break().then_some(StopReason::Sink)
    }

    /// Watches step `n` (1, 2, … from the run's start) from `x` at `tau0` to `x1` at `tau1`, with
    /// `f0` = F(X) at the start of the step (the step's first stage) and `slope` giving F at the
    /// step's end (called only when a section was crossed). Returns why the run stops after this
    /// step, if it does: [`StopReason::Diverged`] when `x1` is non-finite or outside the bounds
    /// (no crossing is reported for that step; tell it from a numerical instability with the
    /// run's outcome), [`StopReason::Sink`], [`StopReason::Decayed`] or
    /// [`StopReason::Interrupted`]. Crossings are located by cubic Hermite interpolation
    /// between the step's ends.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn after_step<K: Sink<S> + ?Sized, const S: usize>(
        &mut self,
        n: u64,
        tau0: f64,
        tau1: f64,
        x: &[f64; S],
        x1: &[f64; S],
        f0: &[f64; S],
        slope: impl Fn(&[f64; S]) -> [f64; S],
        sink: &mut K,
    ) -> Option<StopReason> {
        if !(abs(x1[idx::THETA]) <= self.theta_bound
            && abs(x1[idx::XI]) <= self.xi_bound
            && x1.iter().all(|v| v.is_finite()))
        {
            return Some(StopReason::Diverged);
        }
        for (si, s) in self.sections.iter().enumerate() {
            let (a, b) = (x[s.component] - s.level, x1[s.component] - s.level);
            // A crossing: strictly one side before, the other side (or on the level) after.
            if (a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0) {
                let f1 = slope(x1);
                let ends = StepEnds { x0: x, x1, f0, f1: &f1, h: self.dt, tau0 };
                let c = locate(&ends, s, si, a < 0.0);
                if sink.crossing(&c).is_break() {
                    return Some(StopReason::Sink);
                }
            }
        }
        self.moved(n, tau1, x1, sink)
    }

    /// The rest of [`Watch::after_step`] for a step whose new state `x1` (at `tau1`) is inside
    /// the bounds and crossed none of the sections: the sink's per-step and sampled states, rest
    /// detection and the stop flag.
    #[inline(always)]
    pub fn moved<K: Sink<S> + ?Sized, const S: usize>(
        &mut self,
        n: u64,
        tau1: f64,
        x1: &[f64; S],
        sink: &mut K,
    ) -> Option<StopReason> {
        if sink.step(tau1, x1).is_break() {
            return Some(StopReason::Sink);
        }
        // n is a multiple of `every` (a running target instead of a division per step).
        if n == self.next_sample {
            // Past u64::MAX no multiple is left (0 is never reached again).
            self.next_sample = self.next_sample.checked_add(self.every).unwrap_or(0);
            if sink.sample(tau1, x1).is_break() {
                return Some(StopReason::Sink);
            }
        }
        if let Some(d) = self.decay.as_mut()
            && d.quiet(tau1, x1)
        {
            return Some(StopReason::Decayed);
        }
        if n.is_multiple_of(crate::control::POLL_STEPS)
            && self.stop.is_some_and(|s| s.load(core::sync::atomic::Ordering::Relaxed))
        {
            return Some(StopReason::Interrupted);
        }
        None
    }
}

/// RK4's stability limit for the motion at state `x`: [`stable_step`] of the eigenvalues of the
/// local Jacobian [`Model::jacobian`] (the cubic springs linearised about `x`), which only depends
/// on ξ and θ. 0 when the Jacobian is not finite; `f64::INFINITY` (no claim) when its
/// eigenvalues cannot be computed or `x` is not finite. The step [`check_step`] would accept at
/// that amplitude is [`STEP_SAFETY`] times this.
pub fn stable_step_at(model: &Model, x: &State) -> f64 {
    if !(x[idx::XI].is_finite() && x[idx::THETA].is_finite()) {
        return f64::INFINITY;
    }
    let j = model.jacobian(x);
    if !j.iter().all(|v| v.is_finite()) {
        return 0.0;
    }
    crate::stability_region::eigenvalues_of(&j).map_or(f64::INFINITY, |ev| stable_step(&ev))
}

/// Why a run left its bounds after the in-bounds state `last`: numerical instability when the
/// step lies outside RK4's region for the local Jacobian there, physical divergence otherwise.
/// Only called after the step loop has ended, so it costs the loop nothing.
#[cold]
#[inline(never)]
fn divergence<M: Dynamics<S>, const S: usize>(model: &M, dt: f64, last: [f64; S]) -> StopReason {
    if !last.iter().all(|v| v.is_finite()) {
        return StopReason::Diverged;
    }
    let limit = model.stable_step_of(&last);
    if dt > limit { StopReason::NumericalInstability { dt_max: STEP_SAFETY * limit } } else { StopReason::Diverged }
}

/// Watches the peak-to-peak range of ξ and θ over consecutive windows.
#[derive(Debug, Clone, Copy)]
struct DecayWatch {
    threshold: f64,
    window: f64,
    needed: u32,
    start: f64,
    quiet_windows: u32,
    lo: [f64; 2],
    hi: [f64; 2],
}

impl DecayWatch {
    fn new(d: &DecayStop, speed_normal: f64, omega_ratio: f64, tau0: f64) -> Result<Self, Error> {
        if !(d.threshold.is_finite() && d.threshold > 0.0) {
            return Err(Error::InvalidArgument { name: "decay.threshold", value: d.threshold, allowed: "must be > 0" });
        }
        let window = d.window.unwrap_or(4.0 * core::f64::consts::PI * speed_normal / omega_ratio.min(1.0));
        if !(window.is_finite() && window > 0.0) {
            return Err(Error::InvalidArgument { name: "decay.window", value: window, allowed: "must be > 0" });
        }
        Ok(Self {
            threshold: d.threshold,
            window,
            needed: d.windows.max(1),
            start: tau0,
            quiet_windows: 0,
            lo: [f64::INFINITY; 2],
            hi: [f64::NEG_INFINITY; 2],
        })
    }

    #[inline]
    fn quiet<const S: usize>(&mut self, tau: f64, x: &[f64; S]) -> bool {
        for (k, &i) in [idx::XI, idx::THETA].iter().enumerate() {
            self.lo[k] = self.lo[k].min(x[i]);
            self.hi[k] = self.hi[k].max(x[i]);
        }
        if tau - self.start < self.window {
            return false;
        }
        let still = self.hi[0] - self.lo[0] < self.threshold && self.hi[1] - self.lo[1] < self.threshold;
        self.quiet_windows = if still { self.quiet_windows + 1 } else { 0 };
        self.start = tau;
        self.lo = [f64::INFINITY; 2];
        self.hi = [f64::NEG_INFINITY; 2];
        self.quiet_windows >= self.needed
    }
}

/// An end time τ_end of a run: finite and ≥ 0 ([`Error::InvalidArgument`] naming `tau_end`).
pub(crate) fn check_tau_end(tau_end: f64) -> Result<(), Error> {
    if tau_end.is_finite() && tau_end >= 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidArgument { name: "tau_end", value: tau_end, allowed: "must be a finite number >= 0" })
    }
}

/// Cubic Hermite interpolation of component data on a step of length `h`, at fraction s ∈ [0, 1].
#[inline]
pub fn hermite(y0: f64, y1: f64, d0: f64, d1: f64, h: f64, s: f64) -> f64 {
    let s2 = s * s;
    let s3 = s2 * s;
    (2.0 * s3 - 3.0 * s2 + 1.0) * y0 + (s3 - 2.0 * s2 + s) * h * d0 + (-2.0 * s3 + 3.0 * s2) * y1 + (s3 - s2) * h * d1
}

/// Tolerance on the crossing fraction t ∈ [0, 1] inside a step: a few ulp of 1, so a crossing
/// is located to rounding of τ.
pub const CROSSING_TOL: f64 = 1e-15;

/// Most iterations locating one crossing (Brent's method on a cubic needs under ten).
pub const CROSSING_MAX_ITERATIONS: usize = 60;

/// The fraction t ∈ [0, 1] of a step of length `h` at which the cubic Hermite interpolant of
/// (y0, d0) → (y1, d1) crosses `level`, by Brent's method. The caller has checked that y0 and
/// y1 lie on either side of (or y1 on) the level.
pub(crate) fn crossing_fraction(y0: f64, y1: f64, d0: f64, d1: f64, h: f64, level: f64) -> f64 {
    let g = |t: f64| hermite(y0, y1, d0, d1, h, t) - level;
    let f = |t: f64| Ok::<f64, core::convert::Infallible>(g(t));
    match brent(f, 0.0, 1.0, g(0.0), g(1.0), CROSSING_TOL, CROSSING_MAX_ITERATIONS) {
        Ok(Some(t)) => t,
        _ => 1.0,
    }
}

/// One RK4 step as its cubic Hermite interpolant sees it: the states and slopes at both ends.
struct StepEnds<'a, const S: usize> {
    x0: &'a [f64; S],
    x1: &'a [f64; S],
    f0: &'a [f64; S],
    f1: &'a [f64; S],
    h: f64,
    tau0: f64,
}

/// Locates the crossing of section `s` inside the step and interpolates the whole state there.
fn locate<const S: usize>(step: &StepEnds<'_, S>, s: &PoincareSection, section: usize, rising: bool) -> Crossing<S> {
    let StepEnds { x0, x1, f0, f1, h, tau0 } = *step;
    let c = s.component;
    let t = crossing_fraction(x0[c], x1[c], f0[c], f1[c], h, s.level);
    let state: [f64; S] = core::array::from_fn(|i| hermite(x0[i], x1[i], f0[i], f1[i], h, t));
    Crossing { section, rising, tau: tau0 + t * h, state }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::restoring::{ABOVE, INSIDE};

    /// A graze: y = t − t² on one step rises from inside the gap to 0.25 and falls back, so
    /// both ends are inside; the pass above the surface at 0.2 is found before the extremum, at
    /// t − t² = 0.2, and the way back after it.
    #[test]
    fn grazing_passes_are_located() {
        let s = [-1.0, 0.2];
        let (y0, y1, d0, d1, h) = (0.0, 0.0, 1.0, -1.0, 1.0);
        assert!((extremum(y0, y1, d0, d1, h) - 0.5).abs() < 1e-15);
        let (t, to) = first_switch(y0, y1, d0, d1, h, INSIDE, s).unwrap();
        assert_eq!(to, ABOVE);
        assert!((t - 0.5 * (1.0 - 0.2f64.sqrt())).abs() < 1e-14, "{t}");
        // From above, the same interpolant leaves again after its extremum.
        let (t2, back) = first_switch(y0, y1, d0, d1, h, ABOVE, s).unwrap();
        assert_eq!(back, INSIDE);
        assert!((t2 - 0.5 * (1.0 + 0.2f64.sqrt())).abs() < 1e-14, "{t2}");
        // Below the surface all the way: nothing to locate.
        assert_eq!(first_switch(y0, y1, d0, d1, h, INSIDE, [-1.0, 0.3]), None);
        // A plain crossing without a turn.
        let (t3, up) = first_switch(0.0, 1.0, 1.0, 1.0, 1.0, INSIDE, s).unwrap();
        assert_eq!(up, ABOVE);
        assert!((t3 - 0.2).abs() < 1e-14);
    }

    #[test]
    fn hermite_reproduces_cubics() {
        // y = 1 + 2t − t² + 0.5 t³ on [0.3, 0.3 + h].
        let y = |t: f64| 1.0 + 2.0 * t - t * t + 0.5 * t * t * t;
        let dy = |t: f64| 2.0 - 2.0 * t + 1.5 * t * t;
        let (t0, h) = (0.3, 0.7);
        for s in [0.0, 0.25, 0.5, 0.9, 1.0] {
            let v = hermite(y(t0), y(t0 + h), dy(t0), dy(t0 + h), h, s);
            assert!((v - y(t0 + s * h)).abs() < 1e-14);
        }
    }
}

#[cfg(feature = "std")]
mod history {
    use super::*;
    use std::vec::Vec;

    /// A sink that keeps every sampled state (τ and X).
    #[derive(Debug, Clone, Default, PartialEq)]
    pub struct History {
        /// Sample times τ.
        pub tau: Vec<f64>,
        /// Sampled states, one per τ.
        pub states: Vec<State>,
    }

    impl Sink for History {
        fn sample(&mut self, tau: f64, x: &State) -> ControlFlow<()> {
            self.tau.push(tau);
            self.states.push(*x);
            ControlFlow::Continue(())
        }
    }

    /// Runs `rk` from `x0` and keeps every `options.every`-th state.
    pub fn simulate(rk: &mut Rk4, x0: &State, options: &RunOptions<'_>) -> Result<(History, Outcome), Error> {
        let mut h = History::default();
        let expected = ((options.tau_end - rk.tau()) / rk.dt() / options.every.max(1) as f64).clamp(0.0, 1e7);
        h.tau.reserve(expected as usize + 2);
        h.states.reserve(expected as usize + 2);
        let out = run(rk, x0, options, &mut h)?;
        Ok((h, out))
    }
}
#[cfg(feature = "std")]
pub use history::{History, simulate};
