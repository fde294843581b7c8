//! Harmonic balance (paper §3.1), generalised: any number of harmonics, odd-only or all
//! (constant and even terms for the asymmetric oscillations of swept wings), Newton's method
//! with the analytic Jacobian, no allocation.
//!
//! # Formulation
//! Each degree of freedom is a truncated Fourier series in the phase φ = ωτ,
//!
//! ```text
//! ξ(τ) = Σ_k a_k^ξ cos kωτ + b_k^ξ sin kωτ,   θ(τ) = Σ_k a_k^θ cos kωτ + b_k^θ sin kωτ,
//! ```
//!
//! up to harmonic H, over the harmonic set k ∈ {1, 3, …, H} (odd: symmetric LCOs,
//! x(φ+π) = −x(φ)) or k ∈ {0, 1, …, H} (all). The lag states are eliminated exactly in the frequency domain,
//! w = x/(ikω + ε), so the linear part of harmonic k is the 2×2 matrix D(ikω) of
//! [`Model::dynamic_matrix`], and with X_k = a_k − i b_k the balance of harmonic k reads
//!
//! ```text
//! R_k = D(ikω) X_k + N_k = 0,   N_k the k-th Fourier coefficient of [A11 γ_ξ ξ³, B11 γ_α θ³].
//! ```
//!
//! The phase is fixed by b_1^θ = 0 (θ's first harmonic is a pure cosine) and ω takes its place
//! among the unknowns: four real equations and unknowns per harmonic, two for the constant.
//!
//! # Cubic terms
//! By alternating frequency and time (AFT) on N = 4M + 4 equally spaced phases, M the highest
//! harmonic: a cube of a series with harmonics up to M has harmonics up to 3M, and with more than
//! 4M samples none of them aliases onto a retained harmonic ≤ M, so the AFT coefficients equal
//! the exact convolution. AFT costs O(N M) per residual against O(M²)–O(M³) for writing out the
//! triple convolution, is simpler to differentiate, and extends to other nonlinearities unchanged.
//! A quintic law (γ₅ x⁵) reaches 5M, and takes N = 6M + 4 samples.
//!
//! # Piecewise-linear laws
//! Sampled, a kinked e(x(φ)) would converge only as 1/N². Instead the period is split at the
//! phases where the series crosses the switching surfaces ([`crossings`]); on each piece
//! e = p_r + q_r x is affine and its Fourier integrals are closed-form, so N_k is exact at any H,
//! and so is its Jacobian (1/π) Σ_r q_r ∫_r basis·basis: the pieces' moving ends contribute
//! nothing because e is continuous there. No allocation: the crossings live in a fixed array of
//! [`MAX_CROSSINGS`].

use crate::error::Error;
use crate::math::{abs, brent, cos, sin, sqrt};
use crate::model::{Model, State, idx};
use core::f64::consts::PI;
use num_complex::Complex64;

/// What the balance needs of a system at one speed: the harmonic operator D(λ) on the two
/// coordinates the springs act on (ξ, θ; with several modes ξ₁, θ₁, the linear higher modes
/// eliminated exactly, [`crate::multimode::CondensedSystem`]), its rate dD/dλ, the restoring
/// laws and the factors of the restoring force in the two equations (A11, B11).
pub trait Balanced {
    /// D(λ).
    fn dynamic_matrix(&self, lambda: Complex64) -> [[Complex64; 2]; 2];
    /// dD/dλ.
    fn dynamic_matrix_rate(&self, lambda: Complex64) -> [[Complex64; 2]; 2];
    /// The laws of the plunge and pitch springs.
    fn laws(&self) -> &[crate::restoring::Law; 2];
    /// The factors of the restoring force in the plunge and pitch equations (A11, B11).
    fn restoring_gains(&self) -> [f64; 2];
    /// Cubic spring constants (γ_ξ, γ_α).
    fn cubic_stiffness(&self) -> [f64; 2];
    /// U_n*.
    fn speed_normal(&self) -> f64;
}

impl Balanced for Model {
    #[inline]
    fn dynamic_matrix(&self, lambda: Complex64) -> [[Complex64; 2]; 2] {
        Model::dynamic_matrix(self, lambda)
    }
    #[inline]
    fn dynamic_matrix_rate(&self, lambda: Complex64) -> [[Complex64; 2]; 2] {
        Model::dynamic_matrix_rate(self, lambda)
    }
    #[inline]
    fn laws(&self) -> &[crate::restoring::Law; 2] {
        Model::laws(self)
    }
    #[inline]
    fn restoring_gains(&self) -> [f64; 2] {
        [self.coefficients.a[10], self.coefficients.b[10]]
    }
    #[inline]
    fn cubic_stiffness(&self) -> [f64; 2] {
        Model::cubic_stiffness(self)
    }
    #[inline]
    fn speed_normal(&self) -> f64 {
        Model::speed_normal(self)
    }
}

/// Highest harmonic H a solution can carry.
pub const MAX_ORDER: usize = 25;
/// Most unknowns of the balance (full set: 2 + 4H) plus one continuation parameter.
pub const MAX_UNKNOWNS: usize = 2 * (2 * MAX_ORDER + 1) + 1;

/// Default convergence test of the Newton solve: the step below this fraction of the size of
/// the solution, ~4500 ulp, where quadratic convergence has reached rounding.
pub const DEFAULT_STEP_TOL: f64 = 1e-12;

/// Default iteration limit of the Newton solve: from a time-domain start it converges in a
/// handful; fifty leaves room for the damped steps from a linear-mode start.
pub const DEFAULT_MAX_ITERATIONS: usize = 50;

/// Most halvings of a damped Newton step (down to 2⁻¹² of the full step) before the direction
/// is given up.
pub const LINE_SEARCH_HALVINGS: usize = 12;

/// A damped step must keep at least this share of the motion's size: the equilibrium (all
/// coefficients zero) also solves the balance, and a step that more than halves the motion is
/// heading for it.
pub const MIN_MOTION_KEPT: f64 = 0.5;

/// After the iteration limit, a residual below this fraction of the solution's size still counts
/// as converged (the steps stalled at rounding, not the residual).
pub const RESIDUAL_TOL: f64 = 1e-10;

/// An unconverged solve whose motion shrank below this share of its start slid towards the
/// equilibrium (and says so).
pub const SLIDE_FRACTION: f64 = 0.01;

/// A converged motion below this share of its start is the equilibrium, not a limit cycle: the
/// residual tests are relative to the motion's size, so a motion that has shrunk a millionfold
/// (cubic terms 10¹² times weaker) satisfies them trivially. Genuine small orbits near the Hopf
/// point are found by the continuation, not from a large start.
pub const EQUILIBRIUM_FRACTION: f64 = 1e-6;

/// A converged first harmonic below this (radians, semichords) in both pitch and plunge is the
/// equilibrium whatever the start: rounding noise on zero.
pub const EQUILIBRIUM_AMPLITUDE: f64 = 1e-12;

/// The `what` of the [`Error::NoConvergence`] a solve returns when Newton converged onto the
/// equilibrium (see [`EQUILIBRIUM_FRACTION`]).
pub const FELL_ONTO_EQUILIBRIUM: &str = "harmonic balance fell onto the equilibrium (no limit cycle found)";

/// Pitch amplitude (radians) of the linear-mode start of [`solve_at`] where the time domain
/// settles on no limit cycle: 0.1 rad (6°), the size of the LCOs of the presets a little above
/// flutter, so Newton starts on the cubic springs' scale rather than near the equilibrium.
pub const MODE_START_AMPLITUDE: f64 = 0.1;

/// RK4 steps over the one period integrated by [`guess_from_state`]: its Fourier coefficients
/// need only be a start for Newton, and 1024 steps resolve harmonics up to 25 to ~1e-6.
pub const GUESS_STEPS: usize = 1024;

/// Samples per period of the highest harmonic with which [`HarmonicBalance::extent`] brackets
/// each extremum before refining it: the derivative then changes sign once between neighbours.
pub const EXTENT_SAMPLES_PER_PERIOD: usize = 16;

/// Phase tolerance (radians) of an extremum in [`HarmonicBalance::extent`]: the value there
/// errs by the square of it, far below rounding.
pub const EXTENT_PHASE_TOL: f64 = 1e-14;

/// Most Brent iterations locating one extremum (it needs about ten).
pub const EXTENT_MAX_ITERATIONS: usize = 100;

/// Which harmonics the series carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum HarmonicSet {
    /// 1, 3, …, 2H−1: symmetric oscillations about zero.
    Odd,
    /// 0, 1, 2, …, H: any periodic oscillation, including a mean offset.
    All,
}

/// The harmonic set up to harmonic H, and the packing of the unknowns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    set: HarmonicSet,
    order: usize,
}

/// Degree-of-freedom indices in [`Fourier`].
pub const PLUNGE: usize = 0;
/// Pitch.
pub const PITCH: usize = 1;

impl Layout {
    /// The harmonics of `set` up to H = `harmonics` (1..=25; the odd set keeps the odd ones ≤ H).
    pub fn new(set: HarmonicSet, harmonics: usize) -> Result<Self, Error> {
        if !(1..=MAX_ORDER).contains(&harmonics) {
            return Err(Error::InvalidArgument {
                name: "harmonics",
                value: harmonics as f64,
                allowed: "must be 1..=25",
            });
        }
        let order = match set {
            HarmonicSet::Odd => harmonics - (1 - harmonics % 2),
            HarmonicSet::All => harmonics,
        };
        Ok(Self { set, order })
    }

    /// The harmonic set.
    pub fn set(&self) -> HarmonicSet {
        self.set
    }

    /// The highest harmonic carried, M (H, or the largest odd number ≤ H).
    pub fn order(&self) -> usize {
        self.order
    }

    /// Number of harmonics in the set, the constant term included.
    pub fn terms(&self) -> usize {
        match self.set {
            HarmonicSet::Odd => self.order.div_ceil(2),
            HarmonicSet::All => self.order + 1,
        }
    }

    /// The i-th harmonic of the set.
    fn harmonic(&self, i: usize) -> usize {
        match self.set {
            HarmonicSet::Odd => 2 * i + 1,
            HarmonicSet::All => i,
        }
    }

    /// Whether harmonic k belongs to the set.
    pub fn contains(&self, k: usize) -> bool {
        k <= self.order && (self.set == HarmonicSet::All || k % 2 == 1)
    }

    /// Real unknowns (and equations) of the balance.
    pub fn unknowns(&self) -> usize {
        match self.set {
            HarmonicSet::Odd => 4 * self.terms(),
            HarmonicSet::All => 2 + 4 * self.order,
        }
    }

    /// AFT samples per period: N = 4M + 4 > 4M, so no harmonic of a cube aliases.
    pub fn samples(&self) -> usize {
        4 * self.order() + 4
    }

    /// Position of the cosine (`sine = false`) or sine coefficient of harmonic k (in the set) of
    /// a degree of freedom in the unknown vector. The slot of θ's first sine holds ω.
    pub fn slot(&self, dof: usize, k: usize, sine: bool) -> usize {
        let (base, k0) = match self.set {
            HarmonicSet::Odd => (4 * (k / 2), false),
            HarmonicSet::All if k == 0 => (0, true),
            HarmonicSet::All => (2 + 4 * (k - 1), false),
        };
        if k0 { dof } else { base + 2 * dof + usize::from(sine) }
    }

    /// The slot of ω.
    pub fn omega_slot(&self) -> usize {
        self.slot(PITCH, 1, true)
    }
}

/// Fourier coefficients of ξ and θ by harmonic index: `cos[dof][k]`, `sin[dof][k]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fourier {
    /// Cosine coefficients a_k (a_0 is the mean).
    pub cos: [[f64; MAX_ORDER + 1]; 2],
    /// Sine coefficients b_k.
    pub sin: [[f64; MAX_ORDER + 1]; 2],
}

impl Default for Fourier {
    fn default() -> Self {
        Self { cos: [[0.0; MAX_ORDER + 1]; 2], sin: [[0.0; MAX_ORDER + 1]; 2] }
    }
}

impl Fourier {
    /// The series of one degree of freedom at phase φ.
    pub fn value(&self, dof: usize, phase: f64, order: usize) -> f64 {
        let mut v = self.cos[dof][0];
        for k in 1..=order {
            let kp = k as f64 * phase;
            v += self.cos[dof][k] * cos(kp) + self.sin[dof][k] * sin(kp);
        }
        v
    }

    /// d/dφ of the series.
    pub fn slope(&self, dof: usize, phase: f64, order: usize) -> f64 {
        let mut v = 0.0;
        for k in 1..=order {
            let kp = k as f64 * phase;
            v += k as f64 * (self.sin[dof][k] * cos(kp) - self.cos[dof][k] * sin(kp));
        }
        v
    }

    /// The coefficients rotated to start at phase φ0 later: x(φ) ← x(φ + φ0).
    pub fn shifted(&self, phase: f64, order: usize) -> Self {
        let mut out = *self;
        for d in 0..2 {
            for k in 1..=order {
                let (c, s) = (cos(k as f64 * phase), sin(k as f64 * phase));
                let (a, b) = (self.cos[d][k], self.sin[d][k]);
                out.cos[d][k] = a * c + b * s;
                out.sin[d][k] = b * c - a * s;
            }
        }
        out
    }
}

/// Settings of the Newton solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HbOptions {
    /// Converged when the Newton step is below `step_tol` × (size of the solution).
    pub step_tol: f64,
    /// Iteration limit.
    pub max_iterations: usize,
}

impl Default for HbOptions {
    fn default() -> Self {
        Self { step_tol: DEFAULT_STEP_TOL, max_iterations: DEFAULT_MAX_ITERATIONS }
    }
}

/// A harmonic-balance solution: a periodic orbit of the model at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicBalance {
    /// The harmonics carried.
    pub layout: Layout,
    /// The Fourier coefficients, phase fixed by b_1^θ = 0.
    pub fourier: Fourier,
    /// Frequency ω per unit τ.
    pub omega: f64,
    /// U_n* of the model it solves.
    pub speed_normal: f64,
    /// Largest equation residual |R| at the solution.
    pub residual: f64,
    /// Newton iterations spent.
    pub iterations: usize,
}

/// Amplitudes of an orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extent {
    /// Half the peak-to-peak of θ, radians.
    pub amplitude: f64,
    /// Mean of θ (a_0), radians.
    pub mean: f64,
    /// Half the peak-to-peak of ξ.
    pub plunge_amplitude: f64,
    /// Mean of ξ.
    pub plunge_mean: f64,
}

impl HarmonicBalance {
    /// ω/ω_α = ω U_n*.
    pub fn frequency_ratio(&self) -> f64 {
        self.omega * self.speed_normal
    }

    /// Peak-to-peak extent of θ and ξ, by sampling the series finely
    /// ([`EXTENT_SAMPLES_PER_PERIOD`] points per period of the highest harmonic) and locating
    /// each extremum as the root of the derivative by Brent's method between the neighbouring
    /// samples.
    pub fn extent(&self) -> Extent {
        let m = self.layout.order();
        let f = &self.fourier;
        let mut out = [(0.0, 0.0); 2];
        for (d, slot) in out.iter_mut().enumerate() {
            let n = EXTENT_SAMPLES_PER_PERIOD * (m + 1);
            let (mut hi, mut lo) = ((f64::NEG_INFINITY, 0.0), (f64::INFINITY, 0.0));
            for i in 0..n {
                let p = 2.0 * PI * i as f64 / n as f64;
                let v = f.value(d, p, m);
                if v > hi.0 {
                    hi = (v, p);
                }
                if v < lo.0 {
                    lo = (v, p);
                }
            }
            // The extremum lies within one sample of the sampled one, where the slope changes sign.
            let spacing = 2.0 * PI / n as f64;
            let refine = |p: f64, sampled: f64| {
                let (a, b) = (p - spacing, p + spacing);
                let slope = |x: f64| Ok::<_, ()>(f.slope(d, x, m));
                match brent(slope, a, b, f.slope(d, a, m), f.slope(d, b, m), EXTENT_PHASE_TOL, EXTENT_MAX_ITERATIONS) {
                    Ok(Some(x)) => f.value(d, x, m),
                    _ => sampled,
                }
            };
            let (vmax, vmin) = (refine(hi.1, hi.0).max(hi.0), refine(lo.1, lo.0).min(lo.0));
            *slot = (0.5 * (vmax - vmin), f.cos[d][0]);
        }
        Extent { amplitude: out[1].0, mean: out[1].1, plunge_amplitude: out[0].0, plunge_mean: out[0].1 }
    }

    /// Truncation estimate: the share of the top retained harmonic in the motion,
    /// |X_M| / (Σ_k |X_k|²)^½, the larger of ξ and θ. Small (≪ 1e-3) when H suffices.
    pub fn truncation(&self) -> f64 {
        let m = self.layout.order();
        let mut worst: f64 = 0.0;
        for d in 0..2 {
            let mut total = 0.0;
            for k in 1..=m {
                let (a, b) = (self.fourier.cos[d][k], self.fourier.sin[d][k]);
                total += a * a + b * b;
            }
            let (a, b) = (self.fourier.cos[d][m], self.fourier.sin[d][m]);
            let top = a * a + b * b;
            if total > 0.0 {
                worst = worst.max(sqrt(top / total));
            }
        }
        worst
    }

    /// The full 8-state X at phase φ of the orbit, lag states from w = x/(ikω + ε).
    pub fn state_at(&self, model: &Model, phase: f64) -> State {
        let m = self.layout.order();
        let f = &self.fourier;
        let w = self.omega;
        let [e1, e2] = model.lag_rates();
        let mut x = [0.0; 8];
        for (d, (pos, rate, l1, l2)) in
            [(idx::XI, idx::XI_RATE, idx::W3, idx::W4), (idx::THETA, idx::THETA_RATE, idx::W1, idx::W2)]
                .into_iter()
                .enumerate()
        {
            x[pos] = f.value(d, phase, m);
            x[rate] = w * f.slope(d, phase, m);
            x[l1] = f.cos[d][0] / e1;
            x[l2] = f.cos[d][0] / e2;
            for k in 1..=m {
                let xk = Complex64::new(f.cos[d][k], -f.sin[d][k]);
                let e = Complex64::from_polar(1.0, k as f64 * phase);
                let s = Complex64::new(0.0, k as f64 * w);
                x[l1] += (xk / (s + e1) * e).re;
                x[l2] += (xk / (s + e2) * e).re;
            }
        }
        x
    }
}

/// Residual R(u) of the balance at model `model` (see the module docs), for the unknowns `u`
/// (coefficients with ω in θ's first-sine slot). Writes `layout.unknowns()` entries.
pub fn residual<B: Balanced + ?Sized>(model: &B, layout: &Layout, u: &[f64], r: &mut [f64]) {
    let (f, omega) = unpack(layout, u);
    let nl = nonlinear_coefficients(model, layout, &f);
    for i in 0..layout.terms() {
        let k = layout.harmonic(i);
        let d = model.dynamic_matrix(Complex64::new(0.0, k as f64 * omega));
        for eq in 0..2 {
            let mut acc = Complex64::new(nl.cos[eq][k], -nl.sin[eq][k]);
            for dof in 0..2 {
                acc += d[eq][dof] * Complex64::new(f.cos[dof][k], -f.sin[dof][k]);
            }
            r[layout.slot(eq, k, false)] = acc.re;
            if k > 0 {
                r[layout.slot(eq, k, true)] = -acc.im;
            }
        }
    }
}

/// The Jacobian ∂R/∂u (row-major into `jac`, `layout.unknowns()` square).
pub fn jacobian<B: Balanced + ?Sized>(
    model: &B,
    layout: &Layout,
    u: &[f64],
    jac: &mut [[f64; MAX_UNKNOWNS]; MAX_UNKNOWNS],
) {
    let n = layout.unknowns();
    let (f, omega) = unpack(layout, u);
    for row in jac.iter_mut().take(n) {
        row[..n].fill(0.0);
    }
    let ws = layout.omega_slot();
    // Linear part, harmonic by harmonic, and the ω column.
    for i in 0..layout.terms() {
        let k = layout.harmonic(i);
        let lam = Complex64::new(0.0, k as f64 * omega);
        let d = model.dynamic_matrix(lam);
        let dd = model.dynamic_matrix_rate(lam);
        for eq in 0..2 {
            let rc = layout.slot(eq, k, false);
            let mut dr = Complex64::new(0.0, 0.0);
            for dof in 0..2 {
                let ca = layout.slot(dof, k, false);
                jac[rc][ca] += d[eq][dof].re;
                if k > 0 {
                    let cb = layout.slot(dof, k, true);
                    let rs = layout.slot(eq, k, true);
                    jac[rs][ca] += -d[eq][dof].im;
                    jac[rc][cb] += d[eq][dof].im;
                    jac[rs][cb] += d[eq][dof].re;
                    dr += Complex64::new(0.0, k as f64) * dd[eq][dof] * Complex64::new(f.cos[dof][k], -f.sin[dof][k]);
                }
            }
            if k > 0 {
                jac[rc][ws] = dr.re;
                jac[layout.slot(eq, k, true)][ws] = -dr.im;
            }
        }
    }
    // Piecewise laws: exactly, piece by piece.
    for (dof, law) in model.laws().iter().enumerate() {
        if let Some(p) = law.piecewise() {
            let mut unused = Fourier::default();
            piecewise_coefficients(
                p,
                excess_gain(model, dof),
                layout.order(),
                &f,
                dof,
                &mut unused,
                Some((layout, jac)),
            );
        }
    }
    // Cubic part by AFT: ∂N_k/∂(a_j, b_j) = (2/N) Σ_n 3 g x_n² (cos, sin)(kφ_n) (cos, sin)(jφ_n)
    // (and 5 g₅ x_n⁴ for a quintic).
    let gains = cubic_gains(model);
    let quintic = quintic_gains(model);
    let ns = aft_samples(model, layout);
    let m = layout.order();
    let mut cs = [0.0; MAX_ORDER + 1];
    let mut sn = [0.0; MAX_ORDER + 1];
    for dof in 0..2 {
        let (g, g5) = (gains[dof], quintic[dof]);
        if g == 0.0 && g5 == 0.0 {
            continue;
        }
        for s in 0..ns {
            let p = 2.0 * PI * s as f64 / ns as f64;
            trig_table(p, m, &mut cs, &mut sn);
            let mut x = f.cos[dof][0];
            for k in 1..=m {
                x += f.cos[dof][k] * cs[k] + f.sin[dof][k] * sn[k];
            }
            let mut dn = 3.0 * g * x * x / ns as f64;
            if g5 != 0.0 {
                dn += 5.0 * g5 * x * x * x * x / ns as f64;
            }
            for i in 0..layout.terms() {
                let k = layout.harmonic(i);
                let wk = if k == 0 { 1.0 } else { 2.0 };
                let (rc, rs) = (layout.slot(dof, k, false), layout.slot(dof, k, true));
                for jj in 0..layout.terms() {
                    let j = layout.harmonic(jj);
                    let ca = layout.slot(dof, j, false);
                    jac[rc][ca] += wk * dn * cs[k] * cs[j];
                    if k > 0 {
                        jac[rs][ca] += wk * dn * sn[k] * cs[j];
                    }
                    if j > 0 {
                        let cb = layout.slot(dof, j, true);
                        if cb == ws {
                            continue;
                        }
                        jac[rc][cb] += wk * dn * cs[k] * sn[j];
                        if k > 0 {
                            jac[rs][cb] += wk * dn * sn[k] * sn[j];
                        }
                    }
                }
            }
        }
    }
}

/// Gains of the cubic terms in the equations: A11 γ_ξ (plunge) and B11 γ_α (pitch).
fn cubic_gains<B: Balanced + ?Sized>(model: &B) -> [f64; 2] {
    let gain = model.restoring_gains();
    let g = model.cubic_stiffness();
    [gain[0] * g[0], gain[1] * g[1]]
}

/// cos kφ, sin kφ for k = 0..=m by the angle-addition recurrence.
fn trig_table(p: f64, m: usize, c: &mut [f64], s: &mut [f64]) {
    let (c1, s1) = (cos(p), sin(p));
    c[0] = 1.0;
    s[0] = 0.0;
    for k in 1..=m {
        c[k] = c[k - 1] * c1 - s[k - 1] * s1;
        s[k] = s[k - 1] * c1 + c[k - 1] * s1;
    }
}

/// Fourier coefficients of the restoring excess [A11 e_ξ(ξ), B11 e_α(θ)]: the cubic and
/// quintic terms by AFT, the piecewise laws exactly piece by piece ([`piecewise_coefficients`]).
fn nonlinear_coefficients<B: Balanced + ?Sized>(model: &B, layout: &Layout, f: &Fourier) -> Fourier {
    let gains = cubic_gains(model);
    let quintic = quintic_gains(model);
    let mut out = Fourier::default();
    for (dof, law) in model.laws().iter().enumerate() {
        if let Some(p) = law.piecewise() {
            piecewise_coefficients(p, excess_gain(model, dof), layout.order(), f, dof, &mut out, None);
        }
    }
    if gains == [0.0, 0.0] && quintic == [0.0, 0.0] {
        return out;
    }
    let ns = aft_samples(model, layout);
    let m = layout.order();
    let mut cs = [0.0; MAX_ORDER + 1];
    let mut sn = [0.0; MAX_ORDER + 1];
    for s in 0..ns {
        let p = 2.0 * PI * s as f64 / ns as f64;
        trig_table(p, m, &mut cs, &mut sn);
        for dof in 0..2 {
            if gains[dof] == 0.0 && quintic[dof] == 0.0 {
                continue;
            }
            let mut x = f.cos[dof][0];
            for k in 1..=m {
                x += f.cos[dof][k] * cs[k] + f.sin[dof][k] * sn[k];
            }
            let mut v = gains[dof] * x * x * x / ns as f64;
            if quintic[dof] != 0.0 {
                v += quintic[dof] * x * x * x * x * x / ns as f64;
            }
            out.cos[dof][0] += v;
            for k in 1..=m {
                out.cos[dof][k] += 2.0 * v * cs[k];
                out.sin[dof][k] += 2.0 * v * sn[k];
            }
        }
    }
    out
}

/// AFT samples of the smooth laws: [`Layout::samples`] (4M + 4, exact for the cube), or 6M + 4
/// when a law is quintic (x⁵ of a series up to M reaches 5M, which must not alias onto ≤ M).
fn aft_samples<B: Balanced + ?Sized>(model: &B, layout: &Layout) -> usize {
    if quintic_gains(model) == [0.0, 0.0] { layout.samples() } else { 6 * layout.order() + 4 }
}

/// Gains of the quintic terms in the equations: A11 γ₅ (plunge) and B11 γ₅ (pitch), zero for
/// the other laws.
fn quintic_gains<B: Balanced + ?Sized>(model: &B) -> [f64; 2] {
    let gain = model.restoring_gains();
    let laws = model.laws();
    core::array::from_fn(|d| match laws[d] {
        crate::restoring::Law::Polynomial { gamma5, .. } => gain[d] * gamma5,
        _ => 0.0,
    })
}

/// A11 (plunge) or B11 (pitch): the factor of the restoring force in its equation.
fn excess_gain<B: Balanced + ?Sized>(model: &B, dof: usize) -> f64 {
    model.restoring_gains()[if dof == PLUNGE { 0 } else { 1 }]
}

/// Most crossings of the switching surfaces per period and degree of freedom: a series up to
/// harmonic M crosses a level at most 2M times, and a piecewise law has two levels.
pub const MAX_CROSSINGS: usize = 4 * MAX_ORDER;

/// Samples per period of the highest harmonic with which [`crossings`] brackets the phases
/// where a series crosses a level: between neighbours it then crosses at most once, except
/// where it grazes the level (two crossings within one sample spacing, whose piece is too short
/// to matter: its contribution is of the order of its length cubed).
pub const CROSSING_SAMPLES_PER_PERIOD: usize = 32;

/// Phase tolerance (radians) of a crossing located by [`crossings`].
pub const CROSSING_PHASE_TOL: f64 = 1e-15;

/// The phases φ ∈ [0, 2π) where the series of `dof` crosses any of `levels`, ascending, written
/// to `out`; returns how many (at most [`MAX_CROSSINGS`]). Bracketed on
/// [`CROSSING_SAMPLES_PER_PERIOD`] samples per period of the highest harmonic and refined by
/// Brent's method.
pub fn crossings(f: &Fourier, dof: usize, order: usize, levels: &[f64], out: &mut [f64; MAX_CROSSINGS]) -> usize {
    let n = CROSSING_SAMPLES_PER_PERIOD * (order.max(1) + 1);
    let h = 2.0 * PI / n as f64;
    let mut count = 0;
    let mut prev = f.value(dof, 0.0, order);
    for i in 1..=n {
        let (a, b) = ((i - 1) as f64 * h, if i == n { 2.0 * PI } else { i as f64 * h });
        let now = if i == n { f.value(dof, 0.0, order) } else { f.value(dof, b, order) };
        for &s in levels {
            let (ga, gb) = (prev - s, now - s);
            if (ga < 0.0) != (gb < 0.0) && count < MAX_CROSSINGS {
                let g = |p: f64| Ok::<_, ()>(f.value(dof, p, order) - s);
                let root = match brent(g, a, b, ga, gb, CROSSING_PHASE_TOL, EXTENT_MAX_ITERATIONS) {
                    Ok(Some(r)) => r,
                    _ => 0.5 * (a + b),
                };
                out[count] = if root >= 2.0 * PI { 0.0 } else { root };
                count += 1;
            }
        }
        prev = now;
    }
    out[..count].sort_unstable_by(f64::total_cmp);
    count
}

/// The Fourier coefficients of A11 e(ξ) or B11 e(θ) (`gain`) for a piecewise law, exactly: the
/// period splits at the phases where the series crosses the switching surfaces ([`crossings`]),
/// e = p_r + q_r x is affine on each piece, and the integrals of 1, cos jφ cos kφ, sin jφ cos kφ,
/// … over each piece are closed-form. (Sampling instead, the AFT error of a kinked function
/// falls only as 1/N²: 10⁻⁴ of the describing function needs thousands of samples, where this
/// is exact at any H.) Adds to `out`; with `jac` = (layout, matrix), adds instead the
/// derivatives ∂N/∂u = (1/π) Σ_r q_r ∫_r (basis × basis) — exact, because e is continuous, so
/// the moving ends of the pieces contribute nothing (Leibniz: e⁺ − e⁻ = 0 there).
fn piecewise_coefficients(
    law: &crate::restoring::Piecewise,
    gain: f64,
    m: usize,
    f: &Fourier,
    dof: usize,
    out: &mut Fourier,
    jac: Option<(&Layout, &mut [[f64; MAX_UNKNOWNS]; MAX_UNKNOWNS])>,
) {
    let mut cut = [0.0; MAX_CROSSINGS];
    let n = crossings(f, dof, m, &law.surfaces(), &mut cut);
    let mut jac = jac;
    // The pieces: [cut_i, cut_{i+1}], the last one wrapping round to cut_0 + 2π; no crossing:
    // the whole period in one region.
    let pieces = n.max(1);
    for i in 0..pieces {
        let (a, b) = if n == 0 {
            (0.0, 2.0 * PI)
        } else if i + 1 < n {
            (cut[i], cut[i + 1])
        } else {
            (cut[n - 1], cut[0] + 2.0 * PI)
        };
        if b <= a {
            continue;
        }
        let region = law.region(f.value(dof, 0.5 * (a + b), m));
        let (p, q) = law.affine(region);
        let (p, q) = (gain * p, gain * q);
        // C(l) = ∫ cos lφ, S(l) = ∫ sin lφ over [a, b], l = 0..=2m.
        let mut c = [0.0; 2 * MAX_ORDER + 1];
        let mut s = [0.0; 2 * MAX_ORDER + 1];
        let (mut ca, mut sa) = ([0.0; 2 * MAX_ORDER + 1], [0.0; 2 * MAX_ORDER + 1]);
        let (mut cb, mut sb) = ([0.0; 2 * MAX_ORDER + 1], [0.0; 2 * MAX_ORDER + 1]);
        trig_table(a, 2 * m, &mut ca, &mut sa);
        trig_table(b, 2 * m, &mut cb, &mut sb);
        c[0] = b - a;
        for l in 1..=2 * m {
            c[l] = (sb[l] - sa[l]) / l as f64;
            s[l] = (ca[l] - cb[l]) / l as f64;
        }
        // ∫ cos j cos k, ∫ sin j cos k, ∫ cos j sin k, ∫ sin j sin k.
        let diff = |j: usize, k: usize| if j >= k { (j - k, 1.0) } else { (k - j, -1.0) };
        let cc = |j: usize, k: usize| 0.5 * (c[diff(j, k).0] + c[j + k]);
        let sc = |j: usize, k: usize| {
            let (d, sign) = diff(j, k);
            0.5 * (s[j + k] + sign * s[d])
        };
        let ss = |j: usize, k: usize| 0.5 * (c[diff(j, k).0] - c[j + k]);
        match jac.as_mut() {
            None => {
                for k in 0..=m {
                    let wk = if k == 0 { 0.5 / PI } else { 1.0 / PI };
                    let mut xc = f.cos[dof][0] * c[k];
                    let mut xs = f.cos[dof][0] * s[k];
                    for j in 1..=m {
                        let (aj, bj) = (f.cos[dof][j], f.sin[dof][j]);
                        if aj == 0.0 && bj == 0.0 {
                            continue;
                        }
                        xc += aj * cc(j, k) + bj * sc(j, k);
                        xs += aj * sc(k, j) + bj * ss(j, k);
                    }
                    out.cos[dof][k] += wk * (p * c[k] + q * xc);
                    if k > 0 {
                        out.sin[dof][k] += wk * (p * s[k] + q * xs);
                    }
                }
            }
            Some((layout, jm)) => {
                if q == 0.0 {
                    continue;
                }
                let ws = layout.omega_slot();
                for ii in 0..layout.terms() {
                    let k = layout.harmonic(ii);
                    let wk = q * if k == 0 { 0.5 / PI } else { 1.0 / PI };
                    let (rc, rs) = (layout.slot(dof, k, false), layout.slot(dof, k, true));
                    for jj in 0..layout.terms() {
                        let j = layout.harmonic(jj);
                        let ca = layout.slot(dof, j, false);
                        jm[rc][ca] += wk * cc(j, k);
                        if k > 0 {
                            jm[rs][ca] += wk * sc(k, j);
                        }
                        if j > 0 {
                            let cb = layout.slot(dof, j, true);
                            if cb == ws {
                                continue;
                            }
                            jm[rc][cb] += wk * sc(j, k);
                            if k > 0 {
                                jm[rs][cb] += wk * ss(j, k);
                            }
                        }
                    }
                }
            }
        }
    }
}

/// The unknowns of a solution.
pub fn pack(layout: &Layout, f: &Fourier, omega: f64, u: &mut [f64]) {
    for i in 0..layout.terms() {
        let k = layout.harmonic(i);
        for dof in 0..2 {
            u[layout.slot(dof, k, false)] = f.cos[dof][k];
            if k > 0 {
                u[layout.slot(dof, k, true)] = f.sin[dof][k];
            }
        }
    }
    u[layout.omega_slot()] = omega;
}

/// The coefficients and ω of an unknown vector (θ's first sine is zero by the phase condition).
pub fn unpack(layout: &Layout, u: &[f64]) -> (Fourier, f64) {
    let mut f = Fourier::default();
    for i in 0..layout.terms() {
        let k = layout.harmonic(i);
        for dof in 0..2 {
            f.cos[dof][k] = u[layout.slot(dof, k, false)];
            if k > 0 {
                f.sin[dof][k] = u[layout.slot(dof, k, true)];
            }
        }
    }
    f.sin[PITCH][1] = 0.0;
    (f, u[layout.omega_slot()])
}

/// Dense LU with partial pivoting on the leading n×n block; solves in place. `Err` if singular.
pub(crate) fn lu_solve<const C: usize>(a: &mut [[f64; C]; C], n: usize, b: &mut [f64]) -> Result<(), ()> {
    for col in 0..n {
        let mut piv = col;
        let mut best = abs(a[col][col]);
        for (r, row) in a.iter().enumerate().take(n).skip(col + 1) {
            if abs(row[col]) > best {
                best = abs(row[col]);
                piv = r;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return Err(());
        }
        if piv != col {
            a.swap(piv, col);
            b.swap(piv, col);
        }
        let inv = 1.0 / a[col][col];
        for r in col + 1..n {
            let factor = a[r][col] * inv;
            if factor != 0.0 {
                let (top, bottom) = a.split_at_mut(r);
                let pivot_row = &top[col];
                let row = &mut bottom[0];
                for c in col..n {
                    row[c] -= factor * pivot_row[c];
                }
                b[r] -= factor * b[col];
            }
        }
    }
    for col in (0..n).rev() {
        let mut v = b[col];
        for c in col + 1..n {
            v -= a[col][c] * b[c];
        }
        b[col] = v / a[col][col];
    }
    Ok(())
}

/// The size of the oscillation in an unknown vector: the largest coefficient other than ω.
fn motion_size(layout: &Layout, u: &[f64]) -> f64 {
    let w = layout.omega_slot();
    u.iter().enumerate().filter(|(i, _)| *i != w).fold(0.0, |m, (_, x)| m.max(abs(*x)))
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(abs(*x)))
}

/// Solves the balance at `model` by damped Newton from `guess` (its layout and coefficients).
pub fn solve<B: Balanced + ?Sized>(
    model: &B,
    guess: &HarmonicBalance,
    options: &HbOptions,
) -> Result<HarmonicBalance, Error> {
    let layout = guess.layout;
    let n = layout.unknowns();
    let mut u = [0.0; MAX_UNKNOWNS];
    pack(&layout, &guess.fourier, guess.omega, &mut u);
    let mut r = [0.0; MAX_UNKNOWNS];
    let mut jac = [[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS];
    residual(model, &layout, &u[..n], &mut r[..n]);
    let mut norm = max_abs(&r[..n]);
    let start_size = motion_size(&layout, &u[..n]);
    for it in 1..=options.max_iterations {
        jacobian(model, &layout, &u[..n], &mut jac);
        let mut step = [0.0; MAX_UNKNOWNS];
        for i in 0..n {
            step[i] = -r[i];
        }
        if lu_solve(&mut jac, n, &mut step[..n]).is_err() {
            return Err(Error::NoConvergence {
                what: "harmonic balance (singular Jacobian)",
                iterations: it,
                residual: norm,
            });
        }
        // Damped step: halve until the residual decreases without the motion collapsing. The
        // equilibrium (all coefficients zero) also has zero residual, and a Newton step from a
        // start whose amplitude is too small heads for it; a step that more than halves the
        // motion's size is not taken in one go.
        let size_now = motion_size(&layout, &u[..n]);
        let mut alpha = 1.0;
        let mut trial = [0.0; MAX_UNKNOWNS];
        let mut rt = [0.0; MAX_UNKNOWNS];
        let mut accepted = false;
        for _ in 0..LINE_SEARCH_HALVINGS {
            for i in 0..n {
                trial[i] = u[i] + alpha * step[i];
            }
            residual(model, &layout, &trial[..n], &mut rt[..n]);
            let nt = max_abs(&rt[..n]);
            let keeps_motion = motion_size(&layout, &trial[..n]) >= MIN_MOTION_KEPT * size_now;
            if nt.is_finite() && keeps_motion && (nt < norm || nt <= f64::EPSILON * max_abs(&trial[..n])) {
                accepted = true;
                break;
            }
            alpha *= 0.5;
        }
        if !accepted {
            // No decrease along the Newton direction: take the full step if we are at rounding.
            if alpha * max_abs(&step[..n]) <= options.step_tol * max_abs(&u[..n]) {
                break;
            }
            return Err(Error::NoConvergence { what: "harmonic balance", iterations: it, residual: norm });
        }
        u = trial;
        r = rt;
        norm = max_abs(&r[..n]);
        let size = max_abs(&u[..n]);
        if alpha * max_abs(&step[..n]) <= options.step_tol * size {
            return finish(model, &layout, &u[..n], norm, it, start_size);
        }
    }
    let size = max_abs(&u[..n]);
    if norm <= RESIDUAL_TOL * size {
        return finish(model, &layout, &u[..n], norm, options.max_iterations, start_size);
    }
    let what = if motion_size(&layout, &u[..n]) < SLIDE_FRACTION * start_size {
        "harmonic balance (Newton slid towards the equilibrium: start from a larger amplitude, a \
         time-domain run, or use the continuation near the flutter speed)"
    } else {
        "harmonic balance"
    };
    Err(Error::NoConvergence { what, iterations: options.max_iterations, residual: norm })
}

/// A converged balance is an orbit, unless it is (nearly) the equilibrium: refuses motions below
/// [`EQUILIBRIUM_AMPLITUDE`] or below [`EQUILIBRIUM_FRACTION`] of the start's size `start_size`.
fn finish<B: Balanced + ?Sized>(
    model: &B,
    layout: &Layout,
    u: &[f64],
    residual: f64,
    iterations: usize,
    start_size: f64,
) -> Result<HarmonicBalance, Error> {
    let (fourier, omega) = unpack(layout, u);
    if !(omega.is_finite() && omega > 0.0) {
        return Err(Error::NoConvergence { what: "harmonic balance (non-positive frequency)", iterations, residual });
    }
    let sol =
        HarmonicBalance { layout: *layout, fourier, omega, speed_normal: model.speed_normal(), residual, iterations };
    let size = motion_size(layout, u);
    let flat = sol.fourier.cos[PITCH][1].abs() < EQUILIBRIUM_AMPLITUDE
        && sol.fourier.cos[PLUNGE][1].abs() < EQUILIBRIUM_AMPLITUDE;
    if flat || size < EQUILIBRIUM_FRACTION * start_size {
        return Err(Error::NoConvergence { what: FELL_ONTO_EQUILIBRIUM, iterations, residual });
    }
    Ok(sol)
}

/// A first-harmonic start from a linear flutter mode: θ = A cos ωτ, ξ = A Re(v_ξ e^(iωτ)),
/// with v the flutter eigenvector (θ-normalised) and ω its frequency per τ.
pub fn guess_from_mode(
    layout: Layout,
    speed_normal: f64,
    omega: f64,
    xi_over_theta: Complex64,
    amplitude: f64,
) -> HarmonicBalance {
    let mut f = Fourier::default();
    f.cos[PITCH][1] = amplitude;
    f.cos[PLUNGE][1] = amplitude * xi_over_theta.re;
    f.sin[PLUNGE][1] = -amplitude * xi_over_theta.im;
    HarmonicBalance { layout, fourier: f, omega, speed_normal, residual: f64::INFINITY, iterations: 0 }
}

/// A start from a state on (or near) a limit cycle: one period 2π/ω_guess is integrated by RK4
/// (unforced) from `x`, its ξ and θ are Fourier-analysed on the fly, and the phase is rotated so
/// that b_1^θ = 0. `omega_guess` is per unit τ.
pub fn guess_from_state(model: &Model, layout: Layout, x: &State, omega_guess: f64) -> Result<HarmonicBalance, Error> {
    guess_from_state_of(model, layout, x, omega_guess)
}

/// [`guess_from_state`] for any [`crate::integrate::Dynamics`] of `S` states whose ξ₁ and θ₁
/// are components 0 and 2 (several modes, [`crate::modal::ModalModel`]).
pub fn guess_from_state_of<M: crate::integrate::Dynamics<S>, const S: usize>(
    model: &M,
    layout: Layout,
    x: &[f64; S],
    omega_guess: f64,
) -> Result<HarmonicBalance, Error> {
    if !(omega_guess.is_finite() && omega_guess > 0.0) {
        return Err(Error::InvalidArgument { name: "omega", value: omega_guess, allowed: "must be > 0" });
    }
    let steps = GUESS_STEPS;
    let period = 2.0 * PI / omega_guess;
    let dt = period / steps as f64;
    let mut rk = crate::integrate::Rk4::<M, S>::new(*model, dt, x, false)?;
    let m = layout.order();
    let mut f = Fourier::default();
    let mut cs = [0.0; MAX_ORDER + 1];
    let mut sn = [0.0; MAX_ORDER + 1];
    let mut xs = *x;
    for s in 0..steps {
        let p = 2.0 * PI * s as f64 / steps as f64;
        trig_table(p, m, &mut cs, &mut sn);
        for (d, i) in [(PLUNGE, idx::XI), (PITCH, idx::THETA)] {
            let v = xs[i] / steps as f64;
            f.cos[d][0] += v;
            for k in 1..=m {
                f.cos[d][k] += 2.0 * v * cs[k];
                f.sin[d][k] += 2.0 * v * sn[k];
            }
        }
        xs = rk.step(&xs);
    }
    for d in 0..2 {
        for k in 0..=m {
            if !layout.contains(k) {
                f.cos[d][k] = 0.0;
                f.sin[d][k] = 0.0;
            }
        }
    }
    // θ(φ) = A cos(φ − φ1) + …: shift by φ1 so that θ's first harmonic is a pure cosine.
    let phase = libm::atan2(f.sin[PITCH][1], f.cos[PITCH][1]);
    let f = f.shifted(phase, m);
    Ok(HarmonicBalance {
        layout,
        fourier: f,
        omega: omega_guess,
        speed_normal: model.normal_speed(),
        residual: f64::INFINITY,
        iterations: 0,
    })
}

/// Grid of equivalent stiffness ratios k (from 1 down) on which
/// [`guess_from_describing_function`] brackets the speed equation U_F(k β) = U*: the flutter
/// speed of the equivalent linear system need not be monotone in k (a freeplay branch folds),
/// and the largest-k root, the largest amplitude, is taken.
pub const DESCRIBING_GRID: usize = 40;

/// A first-harmonic start from the describing function, for a case whose only nonlinear
/// spring is a centred piecewise law without preload ([`crate::restoring::Law::describing_stiffness`]):
/// the equivalent stiffness ratio k whose linear system (β → k β) flutters at free-stream
/// speed `speed`, the amplitude A where the describing function is k, and that flutter mode
/// with amplitude A in the piecewise degree of freedom. `None` when the case has no such law or
/// no k in (0, 1] puts the flutter speed at `speed`.
pub fn guess_from_describing_function(
    sys: &crate::model::Aeroelastic,
    speed: f64,
    layout: Layout,
) -> Result<Option<HarmonicBalance>, Error> {
    use crate::flutter::{FlutterKind, FlutterOptions, flutter_of};
    let case = *sys.case();
    let laws = case.springs.laws();
    let Some(dof) = (0..2).find(|&d| laws[d].describing_stiffness(1.0).is_some()) else { return Ok(None) };
    if !laws[1 - dof].is_linear() {
        return Ok(None);
    }
    let beta = if dof == PITCH { case.springs.beta_alpha } else { case.springs.beta_xi };
    let linear = |k: f64| -> Result<Option<crate::flutter::Flutter>, Error> {
        let mut c = case;
        if dof == PITCH {
            c.springs.pitch = crate::case::SpringLaw::default();
            c.springs.beta_alpha = k * beta;
        } else {
            c.springs.plunge = crate::case::SpringLaw::default();
            c.springs.beta_xi = k * beta;
        }
        let f = flutter_of(&crate::model::Aeroelastic::new(&c)?, &FlutterOptions::default())?;
        Ok((f.kind == FlutterKind::Flutter).then_some(f))
    };
    let gap = |k: f64| -> Result<f64, Error> { Ok(linear(k)?.map_or(f64::NAN, |f| f.speed - speed)) };
    let k_min = crate::case::MIN_LINEAR_STIFFNESS / beta;
    let mut hi = (1.0, gap(1.0)?);
    let mut root = None;
    for i in 1..=DESCRIBING_GRID {
        let k = 1.0 - (1.0 - k_min) * i as f64 / DESCRIBING_GRID as f64;
        let lo = (k, gap(k)?);
        if lo.1.is_finite() && hi.1.is_finite() && (lo.1 < 0.0) != (hi.1 < 0.0) {
            root = brent(gap, lo.0, hi.0, lo.1, hi.1, 1e-13, EXTENT_MAX_ITERATIONS)?;
            break;
        }
        hi = lo;
    }
    let Some(k) = root else { return Ok(None) };
    let Some(f) = linear(k)? else { return Ok(None) };
    let law = laws[dof];
    let width = law.piecewise().map_or(0.0, |p| p.width);
    let df = |a: f64| Ok::<_, Error>(law.describing_stiffness(a).unwrap_or(f64::NAN) - k);
    let (a0, a1) = (0.5 * width * (1.0 + 1e-12), 0.5 * width * 1e6);
    let Some(amplitude) = brent(df, a0, a1, df(a0)?, df(a1)?, 1e-15 * width, EXTENT_MAX_ITERATIONS)? else {
        return Ok(None);
    };
    let model = sys.at_speed(speed)?;
    let ratio = f.eigenvector[0];
    let theta = if dof == PITCH { amplitude } else { amplitude / ratio.norm() };
    Ok(Some(guess_from_mode(layout, model.speed_normal(), f.eigenvalue.im, ratio, theta)))
}

/// The limit cycle of a case at free-stream speed U* by harmonic balance, started from the
/// motion a time-domain run from the case's initial condition settles into; where it settles on
/// no limit cycle (below flutter, or divergent), from the linear flutter mode with
/// [`MODE_START_AMPLITUDE`] of pitch. A solve that converges onto the equilibrium (far above
/// flutter, where no limit cycle exists) is an [`Error::NoConvergence`] with `what` =
/// [`FELL_ONTO_EQUILIBRIUM`]. `flutter` is the case's linear boundary when the caller has it (it is computed
/// otherwise, when needed).
pub fn solve_at(
    sys: &crate::model::Aeroelastic,
    speed: f64,
    layout: Layout,
    flutter: Option<&crate::flutter::Flutter>,
    options: &HbOptions,
) -> Result<HarmonicBalance, Error> {
    let model = sys.at_speed(speed)?;
    let case = sys.case();
    let run =
        crate::lco::measure(&model, &crate::integrate::initial_state(case), true, &crate::lco::LcoOptions::default())?;
    let guess = match run.frequency_ratio {
        Some(w) if run.kind == crate::lco::LcoKind::Lco => {
            guess_from_state(&model, layout, &run.state, w / model.speed_normal())?
        }
        _ => {
            let computed;
            let f = match flutter {
                Some(f) => f,
                None => {
                    computed = crate::flutter::flutter_of(sys, &crate::flutter::FlutterOptions::default())?;
                    &computed
                }
            };
            guess_from_mode(layout, model.speed_normal(), f.eigenvalue.im, f.eigenvector[0], MODE_START_AMPLITUDE)
        }
    };
    solve(&model, &guess, options)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Case;
    use crate::model::Aeroelastic;

    #[test]
    fn jacobian_matches_finite_differences() {
        let mut case = Case::eken_kaya_2015();
        case.wing.sweep_deg = 45.0;
        case.springs.gamma_xi = 1.5;
        let model = Aeroelastic::new(&case).unwrap().at_speed(6.0).unwrap();
        for set in [HarmonicSet::Odd, HarmonicSet::All] {
            let layout = Layout::new(set, 3).unwrap();
            let n = layout.unknowns();
            let mut u = [0.0; MAX_UNKNOWNS];
            for (i, v) in u.iter_mut().enumerate().take(n) {
                *v = 0.1 * libm::sin(1.0 + 1.7 * i as f64);
            }
            u[layout.omega_slot()] = 0.2;
            assert_jacobian_is_central_differences(&model, &layout, &u, 1e-6, 1e-7);
        }
    }

    /// The analytic Jacobian at `u` against central differences of the residual with step `h`,
    /// entry by entry within `tol` (relative, absolute below 1).
    fn assert_jacobian_is_central_differences(
        model: &Model,
        layout: &Layout,
        u: &[f64; MAX_UNKNOWNS],
        h: f64,
        tol: f64,
    ) {
        let n = layout.unknowns();
        let mut jac = [[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS];
        jacobian(model, layout, &u[..n], &mut jac);
        for c in 0..n {
            let (mut up, mut um) = (*u, *u);
            up[c] += h;
            um[c] -= h;
            let (mut rp, mut rm) = ([0.0; MAX_UNKNOWNS], [0.0; MAX_UNKNOWNS]);
            residual(model, layout, &up[..n], &mut rp[..n]);
            residual(model, layout, &um[..n], &mut rm[..n]);
            for r in 0..n {
                let fd = (rp[r] - rm[r]) / (2.0 * h);
                assert!(
                    (fd - jac[r][c]).abs() < tol * (1.0 + fd.abs()),
                    "{:?} J[{r}][{c}] = {} vs {fd}",
                    layout.set(),
                    jac[r][c]
                );
            }
        }
    }

    /// The analytic Jacobian of the piecewise balance (the sampled slope q_r on each piece)
    /// against central differences, at a motion that crosses both surfaces of a freeplay gap
    /// and a bilinear plunge law, with all harmonics and with the odd ones; and a quintic law.
    #[test]
    fn piecewise_and_quintic_jacobians_match_finite_differences() {
        use crate::case::{SpringKind, SpringLaw};
        let mut fp = Case::lee_1997_freeplay();
        fp.springs.plunge = SpringLaw {
            kind: SpringKind::Piecewise,
            gap_start: -0.02,
            gap_width: 0.05,
            inner_ratio: 0.3,
            preload: 0.01,
            ..SpringLaw::default()
        };
        let mut quintic = Case::lee_1997();
        quintic.springs.pitch = SpringLaw { kind: SpringKind::Polynomial, gamma5: -300.0, ..SpringLaw::default() };
        for case in [fp, quintic] {
            let model = Aeroelastic::new(&case).unwrap().at_speed(3.0).unwrap();
            for set in [HarmonicSet::Odd, HarmonicSet::All] {
                let layout = Layout::new(set, 5).unwrap();
                let n = layout.unknowns();
                let mut u = [0.0; MAX_UNKNOWNS];
                for (i, v) in u.iter_mut().enumerate().take(n) {
                    *v = 0.004 * libm::sin(1.0 + 1.7 * i as f64) / (1.0 + i as f64 / 4.0);
                }
                u[layout.slot(PITCH, 1, false)] = 0.02;
                u[layout.slot(PLUNGE, 1, false)] = 0.06;
                u[layout.omega_slot()] = 0.2;
                assert_jacobian_is_central_differences(&model, &layout, &u, 1e-7, 1e-6);
            }
        }
    }

    /// The piecewise coefficients are the exact integrals: a fine AFT of e(θ(φ)) converges to
    /// them as 1/N² (the kinks), and with 2¹⁶ samples agrees to 1e-8 of the largest.
    #[test]
    fn piecewise_coefficients_are_the_limit_of_fine_sampling() {
        let case = Case::lee_1997_freeplay();
        let model = Aeroelastic::new(&case).unwrap().at_speed(3.0).unwrap();
        let layout = Layout::new(HarmonicSet::All, 7).unwrap();
        let mut f = Fourier::default();
        f.cos[PITCH][0] = 0.001;
        f.cos[PITCH][1] = 0.012;
        f.sin[PITCH][2] = 0.003;
        f.cos[PITCH][3] = -0.002;
        let exact = nonlinear_coefficients(&model, &layout, &f);
        let law = model.laws()[PITCH];
        let g = model.coefficients.b[10];
        let ns = 1 << 16;
        let mut sampled = Fourier::default();
        for s in 0..ns {
            let p = 2.0 * PI * s as f64 / ns as f64;
            let v = g * law.excess(f.value(PITCH, p, 7)) / ns as f64;
            sampled.cos[PITCH][0] += v;
            for k in 1..=7 {
                sampled.cos[PITCH][k] += 2.0 * v * cos(k as f64 * p);
                sampled.sin[PITCH][k] += 2.0 * v * sin(k as f64 * p);
            }
        }
        let size = exact.cos[PITCH].iter().chain(&exact.sin[PITCH]).fold(0.0f64, |m, v| m.max(v.abs()));
        for k in 0..=7 {
            assert!((exact.cos[PITCH][k] - sampled.cos[PITCH][k]).abs() < 1e-8 * size, "cos {k}");
            assert!((exact.sin[PITCH][k] - sampled.sin[PITCH][k]).abs() < 1e-8 * size, "sin {k}");
        }
    }

    #[test]
    fn aft_equals_the_exact_cube() {
        // (a cos φ)³ = a³ (3 cos φ + cos 3φ)/4: the AFT coefficients are exact.
        let mut case = Case::lee_1997();
        case.springs.gamma_alpha = 1.0;
        let model = Aeroelastic::new(&case).unwrap().at_speed(3.0).unwrap();
        let layout = Layout::new(HarmonicSet::Odd, 3).unwrap();
        let mut f = Fourier::default();
        f.cos[PITCH][1] = 0.3;
        let nl = nonlinear_coefficients(&model, &layout, &f);
        let g = model.coefficients.b[10];
        assert!((nl.cos[PITCH][1] - g * 0.75 * 0.027).abs() < 1e-15);
        assert!((nl.cos[PITCH][3] - g * 0.25 * 0.027).abs() < 1e-15);
        assert!(nl.sin[PITCH][1].abs() < 1e-15 && nl.cos[PLUNGE][1] == 0.0);
    }
}
