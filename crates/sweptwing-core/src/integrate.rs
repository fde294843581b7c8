//! Time marching: classical fixed-step fourth-order Runge-Kutta on the 8-state system
//! X′ = F(X, τ) (paper §3.2, Eq. 26), including the initial-value forcing d(τ) ∝ φ′(τ).
//!
//! The forcing's exponentials e^(−ε_j τ) are carried from step to step by multiplication with
//! e^(−ε_j dτ/2) (no `exp` per stage) and flushed to zero once they can no longer change the
//! state, so a long run never computes with subnormal numbers from them.

use crate::error::Error;
use crate::math::exp;
use crate::model::{Model, State};

/// Below this the forcing's exponentials are flushed to zero: far under the rounding of any
/// state of size 1e-200 or more, and far above the subnormal range.
const FORCING_FLUSH: f64 = 1e-290;

/// A classical RK4 stepper for one model at one speed.
#[derive(Debug, Clone, Copy)]
pub struct Rk4 {
    model: Model,
    dt: f64,
    tau: f64,
    amp: [f64; 2],
    lag: [f64; 2],
    half: [f64; 2],
}

impl Rk4 {
    /// A stepper with step `dt` (> 0, in τ) for a run that starts at τ = 0 from `x0`. With
    /// `forced`, the initial-value forcing of a run started from rest at (ξ(0), θ(0)) with zero
    /// lag states is included (paper Eqs. 21-22); a run that continues an earlier motion (lag
    /// states already built up) passes `false`.
    pub fn new(model: Model, dt: f64, x0: &State, forced: bool) -> Result<Self, Error> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::InvalidArgument { name: "dt", value: dt, allowed: "must be a finite number > 0" });
        }
        let w = *model.wagner();
        let amp = if forced { model.initial_forcing(x0[0], x0[2]) } else { [0.0, 0.0] };
        let lag = if forced { [w.psi1 * w.eps1, w.psi2 * w.eps2] } else { [0.0, 0.0] };
        Ok(Self { model, dt, tau: 0.0, amp, lag, half: [exp(-0.5 * w.eps1 * dt), exp(-0.5 * w.eps2 * dt)] })
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The step dτ.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// τ reached.
    pub fn tau(&self) -> f64 {
        self.tau
    }

    /// Forcing accelerations at the current τ plus `half_steps` × dτ/2.
    #[inline(always)]
    fn drive(&self, l0: f64, l1: f64) -> [f64; 2] {
        let s = l0 + l1;
        [self.amp[0] * s, self.amp[1] * s]
    }

    /// One RK4 step from `x` at the current τ; advances τ by dτ and returns X(τ + dτ).
    #[inline]
    pub fn step(&mut self, x: &State) -> State {
        let h = self.dt;
        let m = &self.model;
        let [l0, l1] = self.lag;
        let [h0, h1] = self.half;
        let (m0, m1) = (l0 * h0, l1 * h1);
        let (e0, e1) = (m0 * h0, m1 * h1);
        let d_start = self.drive(l0, l1);
        let d_mid = self.drive(m0, m1);
        let d_end = self.drive(e0, e1);

        let k1 = m.rhs(x, d_start);
        let t: State = core::array::from_fn(|i| x[i] + 0.5 * h * k1[i]);
        let k2 = m.rhs(&t, d_mid);
        let t: State = core::array::from_fn(|i| x[i] + 0.5 * h * k2[i]);
        let k3 = m.rhs(&t, d_mid);
        let t: State = core::array::from_fn(|i| x[i] + h * k3[i]);
        let k4 = m.rhs(&t, d_end);
        let sixth = h / 6.0;
        let out: State = core::array::from_fn(|i| x[i] + sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));

        self.tau += h;
        self.lag = [if e0 < FORCING_FLUSH { 0.0 } else { e0 }, if e1 < FORCING_FLUSH { 0.0 } else { e1 }];
        out
    }
}

/// The initial state of a case's run: θ(0) from `initial.alpha_deg`, everything else zero
/// (paper Eq. 29).
pub fn initial_state(case: &crate::Case) -> State {
    let mut x = [0.0; 8];
    x[crate::model::idx::THETA] = case.initial_pitch();
    x
}
