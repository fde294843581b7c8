//! The monodromy matrix of a limit cycle and its Floquet multipliers.
//!
//! The variational equations Φ′ = A(τ) Φ, Φ(0) = I, with A = ∂F/∂X ([`Model::jacobian`]) taken
//! *along the given orbit* x*(τ), are integrated over one period T by Butcher's sixth-order
//! Runge–Kutta method ([`RK6`]): K_i = A(τ + c_i h)(Φ + h Σ_j a_ij K_j), Φ ← Φ + h Σ b_i K_i,
//! the eight columns of Φ side by side ([`Model::variational_rhs`] on eight numbers at once).
//!
//! The orbit is not integrated with it: it is evaluated where a stage needs it ([`Orbit`]), so a
//! harmonic-balance orbit is periodic by construction and its monodromy matrix is exactly the
//! one Hill's method approximates, on unstable orbits too (integrating the true flow from the
//! orbit's state instead would amplify the orbit's truncation error by e^(σT) over the period).
//!
//! The steps per period follow the orbit's fastest oscillation ([`monodromy_steps`]): enough that
//! the leading nontrivial multiplier moves by less than [`MONODROMY_TOL`] (relative to its size
//! on an unstable orbit) when they are doubled, with a margin, as the tests show along whole
//! branches. The cost is a few hundred steps, independent of the number of harmonics.
//!
//! A Jacobian that jumps on a switching surface (freeplay, bilinear springs: the restoring force
//! is continuous, its slope is not) needs no saltation matrix, since F itself is continuous,
//! but the integration keeps its order only if no step straddles the jump: an [`Orbit`] lists
//! the times where its Jacobian switches ([`Orbit::switches_in`]; a harmonic-balance orbit finds
//! them where its series ξ(φ) or θ(φ) crosses a surface, bracketed and refined by Brent's method,
//! [`crate::harmonic_balance::crossings`]) and the integration splits the period there, each
//! piece with the tangent of its own region (the region at the piece's middle) at every stage.
//!
//! # Why the saltation matrix is the identity
//! Where the orbit crosses a switching surface h(x) = x_d − s = 0 (normal n = ∇h = e_d) at
//! time t_s, a perturbation is mapped across by the saltation matrix
//! S = I + (f⁺ − f⁻) nᵀ / (nᵀ f⁻), with f^∓ the vector fields on either side at the crossing
//! point (Aizerman & Gantmakher 1958; Leine & Nijmeijer 2004). The two fields differ only in
//! the restoring force of that degree of freedom, f⁺ − f⁻ = M⁻¹ (0, …, e⁺(s) − e⁻(s), …), and
//! e⁺(s) = e⁻(s) because G is continuous at the surface (p_r + q_r s agree on both sides,
//! [`crate::restoring`]). So f⁺ = f⁻ and S = I (provided nᵀ f⁻ = ẋ_d ≠ 0, a transversal
//! crossing; a grazing orbit is the limit of the branch). The monodromy matrix is the plain
//! product of the pieces' fundamental matrices.

use super::Error;
use crate::model::{LinearMatrix, Model, State};
use num_complex::Complex64;

/// A periodic orbit as the variational equations see it.
pub trait Orbit {
    /// The period T in τ.
    fn period(&self) -> f64;

    /// The state on the orbit at τ ∈ [0, T]. Only the components [`Model::jacobian`] depends on
    /// (the spring deflections ξ and θ) need to be exact; the others may be zero.
    fn state(&self, tau: f64) -> State;

    /// For an orbit given as a Fourier series in the phase ωτ: ω. The integration then hands
    /// [`Orbit::state_on_circle`] the point (cos ωτ, sin ωτ), carried from step to step by
    /// rotation, instead of asking [`Orbit::state`] (two trigonometric calls per node). The
    /// default, `None`: not such a series.
    fn phase_rate(&self) -> Option<f64> {
        None
    }

    /// The state at τ, whose phase point (cos ωτ, sin ωτ) is `circle` (see
    /// [`Orbit::phase_rate`]). The default ignores the point and calls [`Orbit::state`].
    fn state_on_circle(&self, tau: f64, circle: (f64, f64)) -> State {
        let _ = circle;
        self.state(tau)
    }

    /// The times τ ∈ (0, T) where the Jacobian along the orbit is discontinuous (switching
    /// surfaces of piecewise springs), ascending, written to the front of `out`; returns how
    /// many. The default, for smooth springs: none.
    fn switches(&self, out: &mut [f64; MAX_SWITCHES]) -> usize {
        let _ = out;
        0
    }

    /// [`Orbit::switches`] for the switching surfaces of `model`'s piecewise springs. The
    /// default: [`Orbit::switches`], which knows no model.
    fn switches_in(&self, model: &Model, out: &mut [f64; MAX_SWITCHES]) -> usize {
        let _ = model;
        self.switches(out)
    }
}

/// Most switching times per period an [`Orbit`] can list: a freeplay gap crossed in and out at
/// both of its edges gives four; a series up to harmonic H crosses each of a degree of
/// freedom's two surfaces at most 2H times, for both degrees of freedom.
pub const MAX_SWITCHES: usize = 2 * crate::harmonic_balance::MAX_CROSSINGS;

/// Steps after which the rotated phase point of a Fourier orbit is computed afresh.
const REANCHOR_STEPS: usize = 64;

/// Fewest steps per period of a monodromy integration.
pub const MONODROMY_MIN_STEPS: usize = 64;

/// Most steps per period: an orbit whose rule asks for more (a far too stiff orbit) is an
/// [`Error::NoConvergence`], not a stability verdict.
pub const MONODROMY_MAX_STEPS: usize = 1 << 16;

/// Phase of the orbit's fastest oscillation per step, radians: the step rule of
/// [`monodromy_steps`]. Chosen so that the leading nontrivial multiplier changes by less than
/// [`MONODROMY_TOL`] (times its size g where g > 1, on an unstable orbit) when the steps are
/// doubled, on every orbit of the lee-1997 and 60° branches at H = 9 to 25, stable and
/// unstable, with a margin of 1.5 on the steps (the tests show it).
pub const MONODROMY_STEP_PHASE: f64 = 0.065;

/// Convergence of the multipliers: the leading nontrivial multiplier changes by less than this
/// (relative to its size where that is above 1) when the steps per period are doubled (10⁻⁸ in
/// μ is 10⁻⁸/T in Re σ, far below [`super::STABILITY_TOL`]).
pub const MONODROMY_TOL: f64 = 1e-8;

/// The monodromy matrix of an orbit and what it says.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Monodromy {
    /// Φ(T).
    pub matrix: LinearMatrix,
    /// Its eigenvalues, the Floquet multipliers.
    pub multipliers: [Complex64; 8],
    /// The exponents σ = ln μ / T (per unit τ, principal logarithm), sorted by real part, largest
    /// first.
    pub exponents: [Complex64; 8],
    /// Steps per period ([`monodromy_steps`]).
    pub steps: usize,
    /// |μ| of the leading nontrivial multiplier (above 1: unstable), the hint for a neighbouring
    /// orbit ([`monodromy_exponents_near`]).
    pub growth: f64,
    /// |μ − 1| of the trivial (phase) multiplier: zero for an exact periodic orbit of the flow,
    /// so it measures how well the orbit (e.g. a truncated harmonic balance) solves the equations.
    pub trivial_error: f64,
}

/// Φ(T) along `orbit` with `steps` steps per period of [`TABLEAU`], split at the orbit's
/// switching times (each piece gets its share of the steps, at least one).
pub fn monodromy(model: &Model, orbit: &impl Orbit, steps: usize) -> Result<LinearMatrix, Error> {
    monodromy_with(model, orbit, steps, &TABLEAU)
}

/// [`monodromy`] with another explicit Runge–Kutta tableau (for the order tests). Inlined, so
/// that a constant tableau's zero coefficients drop out of the step.
#[inline(always)]
pub fn monodromy_with<const S: usize>(
    model: &Model,
    orbit: &impl Orbit,
    steps: usize,
    tableau: &Tableau<S>,
) -> Result<LinearMatrix, Error> {
    let period = orbit.period();
    if !(period.is_finite() && period > 0.0) || steps == 0 {
        return Err(Error::InvalidArgument { name: "period", value: period, allowed: "must be > 0 with steps > 0" });
    }
    let mut cuts = [0.0; MAX_SWITCHES];
    let n = orbit.switches_in(model, &mut cuts).min(MAX_SWITCHES);
    // Each piece on its region's tangent only where the orbit lists its switches: an orbit of
    // a piecewise model that lists none is evaluated node by node in the regions it is in.
    let piecewise = model.is_piecewise() && n > 0;
    // Φ by rows: row r holds component r of the eight columns (perturbations), so that every
    // operation of the step acts on eight numbers at once.
    // The steps run on the batch kernels' SIMD path (`crate::simd`): the eight columns are
    // eight lanes, so AVX-512 holds a row of Φ in one register. Every path gives the same bits.
    let phi = crate::simd::run(
        crate::simd::selected(),
        #[inline(always)]
        move || {
            let mut phi: [Cols; 8] =
                core::array::from_fn(|r| Cols(core::array::from_fn(|c| if r == c { 1.0 } else { 0.0 })));
            let mut start = 0.0;
            // The stages, overwritten by every step.
            let mut ks = [[Cols::ZERO; 8]; S];
            for piece in 0..=n {
                let end = if piece < n { cuts[piece].clamp(start, period) } else { period };
                let share = libm::ceil((end - start) / period * steps as f64).max(1.0) as usize;
                let h = (end - start) / share as f64;
                // The phase point e^(iωτ) of a Fourier orbit, rotated from node to node and from
                // step to step, and anchored anew every `REANCHOR_STEPS` steps (its rounding
                // then stays below 10⁻¹⁴).
                let rate = orbit.phase_rate();
                let circle = |t: f64| rate.map_or((1.0, 0.0), |w| (libm::cos(w * t), libm::sin(w * t)));
                let turn = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
                let (step_turn, node_turn) = (circle(h), tableau.c.map(|c| circle(c * h)));
                let mut at = circle(start);
                // A piecewise spring's tangent is the one of the piece's region throughout it,
                // also at its ends, which lie on a switching surface.
                let regions = piecewise.then(|| model.regions(&orbit.state(0.5 * (start + end))));
                let eval = |t: f64, point: (f64, f64)| {
                    let x = orbit.state_on_circle(t, point);
                    match regions {
                        Some(r) => model.spring_tangent_in(&x, r),
                        None => model.spring_tangent(&x),
                    }
                };
                // The tangent at the step's start is the previous step's at its end (node c = 1),
                // and repeated nodes are evaluated once.
                let mut at_start = eval(start, at);
                for k in 0..share {
                    let tau = start + k as f64 * h;
                    let mut tangents = [at_start; S];
                    for i in 1..S {
                        let c = tableau.c[i];
                        tangents[i] = match (0..i).find(|&j| tableau.c[j] == c) {
                            Some(j) => tangents[j],
                            None => {
                                let t = if c == 1.0 && k + 1 == share { end } else { tau + c * h };
                                eval(t, turn(at, node_turn[i]))
                            }
                        };
                        if c == 1.0 {
                            at_start = tangents[i];
                        }
                    }
                    at = if (k + 1) % REANCHOR_STEPS == 0 { circle(tau + h) } else { turn(at, step_turn) };
                    rk_step(model, tableau, &tangents, h, &mut phi, &mut ks);
                }
                start = end;
            }
            phi
        },
    );
    Ok(LinearMatrix::from_fn(|r, c| phi[r].0[c]))
}

/// One explicit Runge–Kutta step of Φ (by rows), with the springs' tangent at each stage's node.
#[inline(always)]
fn rk_step<const S: usize>(
    model: &Model,
    tableau: &Tableau<S>,
    tangents: &[[[f64; 2]; 2]; S],
    h: f64,
    phi: &mut [Cols; 8],
    ks: &mut [[Cols; 8]; S],
) {
    let (a, b) = (&tableau.a, &tableau.b);
    for i in 0..S {
        let mut u = *phi;
        for j in 0..i {
            if a[i][j] != 0.0 {
                let s = h * a[i][j];
                for q in 0..8 {
                    u[q] = u[q] + s * ks[j][q];
                }
            }
        }
        ks[i] = model.variational_rhs(&u, &tangents[i]);
    }
    for i in 0..S {
        if b[i] != 0.0 {
            let s = h * b[i];
            for q in 0..8 {
                phi[q] = phi[q] + s * ks[i][q];
            }
        }
    }
}

/// One component of the eight columns of Φ: the element type of [`Model::variational_rhs`]
/// when it advances all eight perturbations at once.
#[derive(Debug, Clone, Copy)]
struct Cols([f64; 8]);

impl Cols {
    const ZERO: Self = Self([0.0; 8]);
}

impl core::ops::Add for Cols {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self(core::array::from_fn(|k| self.0[k] + o.0[k]))
    }
}

impl core::ops::Sub for Cols {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self(core::array::from_fn(|k| self.0[k] - o.0[k]))
    }
}

impl core::ops::Mul<Cols> for f64 {
    type Output = Cols;
    #[inline(always)]
    fn mul(self, c: Cols) -> Cols {
        Cols(core::array::from_fn(|k| self * c.0[k]))
    }
}

/// An explicit Runge–Kutta method: nodes `c`, coefficients `a` (strictly lower triangular) and
/// weights `b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tableau<const S: usize> {
    /// Nodes c_i.
    pub c: [f64; S],
    /// Coefficients a_ij, j < i.
    pub a: [[f64; S]; S],
    /// Weights b_i.
    pub b: [f64; S],
}

/// The classical fourth-order Runge–Kutta method.
pub const RK4: Tableau<4> = Tableau {
    c: [0.0, 0.5, 0.5, 1.0],
    a: [[0.0; 4], [0.5, 0.0, 0.0, 0.0], [0.0, 0.5, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]],
    b: [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
};

/// Butcher's seven-stage sixth-order method (J. C. Butcher, "On Runge–Kutta processes of high
/// order", J. Austral. Math. Soc. 4, 1964; Butcher, *Numerical Methods for Ordinary
/// Differential Equations*, 2016, §324). Its order is checked in the tests (the error falls
/// 64-fold per halving of the step).
pub const RK6: Tableau<7> = Tableau {
    c: [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0 / 3.0, 0.5, 0.5, 1.0],
    a: [
        [0.0; 7],
        [1.0 / 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 2.0 / 3.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1.0 / 12.0, 1.0 / 3.0, -1.0 / 12.0, 0.0, 0.0, 0.0, 0.0],
        [-1.0 / 16.0, 9.0 / 8.0, -3.0 / 16.0, -3.0 / 8.0, 0.0, 0.0, 0.0],
        [0.0, 9.0 / 8.0, -3.0 / 8.0, -3.0 / 4.0, 0.5, 0.0, 0.0],
        [9.0 / 44.0, -9.0 / 11.0, 63.0 / 44.0, 18.0 / 11.0, 0.0, -16.0 / 11.0, 0.0],
    ],
    b: [11.0 / 120.0, 0.0, 27.0 / 40.0, 27.0 / 40.0, -4.0 / 15.0, -4.0 / 15.0, 11.0 / 120.0],
};

/// The method the monodromy matrix is integrated with.
pub const TABLEAU: Tableau<7> = RK6;

/// Φ(T) of the variational equations integrated together with the flow itself, by RK4 with
/// `steps` steps from `x0` over `period` (the orbit is the one the integration traces, not a
/// given one). The check of [`monodromy`] against an orbit found by time marching; on an
/// unstable orbit the error of `x0` grows by e^(σT) over the period.
pub fn flow_monodromy(model: &Model, x0: &State, period: f64, steps: usize) -> Result<LinearMatrix, Error> {
    if !(period.is_finite() && period > 0.0) || steps == 0 {
        return Err(Error::InvalidArgument { name: "period", value: period, allowed: "must be > 0 with steps > 0" });
    }
    let h = period / steps as f64;
    let mut x = *x0;
    let mut phi = LinearMatrix::identity();
    let f = |x: &State| model.rhs(x, [0.0, 0.0]);
    let add = |x: &State, k: &State, s: f64| -> State { core::array::from_fn(|i| x[i] + s * k[i]) };
    for _ in 0..steps {
        let j1 = model.jacobian(&x);
        let k1 = f(&x);
        let x2 = add(&x, &k1, 0.5 * h);
        let j2 = model.jacobian(&x2);
        let k2 = f(&x2);
        let x3 = add(&x, &k2, 0.5 * h);
        let j3 = model.jacobian(&x3);
        let k3 = f(&x3);
        let x4 = add(&x, &k3, h);
        let j4 = model.jacobian(&x4);
        let k4 = f(&x4);
        let p1 = j1 * phi;
        let p2 = j2 * (phi + p1 * (0.5 * h));
        let p3 = j3 * (phi + p2 * (0.5 * h));
        let p4 = j4 * (phi + p3 * h);
        phi += (p1 + (p2 + p3) * 2.0 + p4) * (h / 6.0);
        x = core::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));
    }
    Ok(phi)
}

/// Samples per period in which [`fastest_frequency`] looks for the orbit's largest deflections.
pub(crate) const EXTREME_SAMPLES: usize = 256;

/// The fastest oscillation ω_max = max |Im λ| of the Jacobian along `orbit`, per τ: at the
/// orbit's largest deflections |ξ|, |θ| (sampled at `EXTREME_SAMPLES` phases), where hardening
/// springs are stiffest, and at rest, where softening ones are.
pub fn fastest_frequency(model: &Model, orbit: &impl Orbit) -> f64 {
    use crate::model::idx;
    let t = orbit.period();
    let mut x = [0.0; 8];
    // The phase point turns by 2π/EXTREME_SAMPLES per sample (for a Fourier orbit).
    let turn = core::f64::consts::TAU / EXTREME_SAMPLES as f64;
    let (c, s) = (libm::cos(turn), libm::sin(turn));
    let mut at = (1.0, 0.0);
    for i in 0..EXTREME_SAMPLES {
        let state = orbit.state_on_circle(t * i as f64 / EXTREME_SAMPLES as f64, at);
        at = (at.0 * c - at.1 * s, at.0 * s + at.1 * c);
        for k in [idx::XI, idx::THETA] {
            x[k] = f64::max(x[k], libm::fabs(state[k]));
        }
    }
    let radius = |x: &State| {
        crate::stability_region::eigenvalues_of(&model.jacobian(x))
            .map_or(f64::INFINITY, |ev| ev.iter().fold(0.0, |m: f64, l| m.max(libm::fabs(l.im))))
    };
    radius(&x).max(radius(&[0.0; 8]))
}

/// Floquet multipliers: the eigenvalues of a monodromy matrix.
pub fn multipliers(phi: &LinearMatrix) -> Result<[Complex64; 8], Error> {
    let schur = nalgebra::Schur::try_new(*phi, f64::EPSILON, 10_000).ok_or(Error::NoConvergence {
        what: "monodromy eigenvalues",
        iterations: 10_000,
        residual: f64::NAN,
    })?;
    let ev = schur.complex_eigenvalues();
    Ok(core::array::from_fn(|i| Complex64::new(ev[i].re, ev[i].im)))
}

/// Steps per period for `orbit`: T ω_max / [`MONODROMY_STEP_PHASE`] × g^(1/6), at least
/// [`MONODROMY_MIN_STEPS`], where ω_max is the fastest oscillation of the Jacobian at the orbit's
/// largest deflections ([`fastest_frequency`]) and g ≥ 1 the size of the leading multiplier of
/// an unstable orbit (1 when not known): the sixth-order method's error over a period scales as
/// (ω_max h)⁶, and on an unstable orbit it grows faster than the multiplier itself.
pub fn monodromy_steps(model: &Model, orbit: &impl Orbit, growth: f64) -> Result<usize, Error> {
    steps_for(orbit.period() * fastest_frequency(model, orbit), growth)
}

/// [`monodromy_steps`] from the phase T ω_max the orbit's fastest oscillation turns through.
pub(crate) fn steps_for(turns: f64, growth: f64) -> Result<usize, Error> {
    let want = turns / MONODROMY_STEP_PHASE * libm::pow(growth.max(1.0), 1.0 / 6.0);
    if want.is_nan() || want > MONODROMY_MAX_STEPS as f64 {
        return Err(Error::NoConvergence {
            what: "monodromy matrix (steps per period)",
            iterations: MONODROMY_MAX_STEPS,
            residual: want,
        });
    }
    Ok((libm::ceil(want) as usize).max(MONODROMY_MIN_STEPS))
}

/// The Floquet exponents of `orbit` by the monodromy matrix with [`monodromy_steps`] steps per
/// period ([`monodromy_exponents_near`] without a hint).
pub fn monodromy_exponents(model: &Model, orbit: &impl Orbit) -> Result<Monodromy, Error> {
    monodromy_exponents_near(model, orbit, 1.0)
}

/// [`monodromy_exponents`] for an orbit whose leading multiplier is expected near `growth` (a
/// neighbour's on a branch): the steps are chosen for max(1, `growth`) first, and an orbit whose
/// own leading multiplier asks for more is integrated again with those.
pub fn monodromy_exponents_near(model: &Model, orbit: &impl Orbit, growth: f64) -> Result<Monodromy, Error> {
    let period = orbit.period();
    let turns = period * fastest_frequency(model, orbit);
    let mut steps = steps_for(turns, growth)?;
    let mut matrix = monodromy(model, orbit, steps)?;
    let mut mults = multipliers(&matrix)?;
    let needed = steps_for(turns, leading(&mults).norm())?;
    if needed > steps {
        steps = needed;
        matrix = monodromy(model, orbit, steps)?;
        mults = multipliers(&matrix)?;
    }
    let mut exponents = mults.map(|mu| mu.ln() / period);
    exponents.sort_unstable_by(|a, b| b.re.total_cmp(&a.re));
    let trivial = mults[trivial_index(&mults)];
    Ok(Monodromy {
        matrix,
        multipliers: mults,
        exponents,
        steps,
        trivial_error: (trivial - 1.0).norm(),
        growth: leading(&mults).norm(),
    })
}

/// The index of the trivial multiplier: the one closest to 1.
pub(crate) fn trivial_index(mults: &[Complex64]) -> usize {
    let mut best = 0;
    for (i, m) in mults.iter().enumerate() {
        if (m - 1.0).norm() < (mults[best] - 1.0).norm() {
            best = i;
        }
    }
    best
}

/// The leading nontrivial multiplier: the largest in modulus besides the trivial one, with
/// Im ≥ 0 (of a complex pair, the upper one).
pub(crate) fn leading(mults: &[Complex64]) -> Complex64 {
    let t = trivial_index(mults);
    let mut best = Complex64::new(0.0, 0.0);
    for (i, m) in mults.iter().enumerate() {
        if i != t && m.norm() > best.norm() {
            best = *m;
        }
    }
    if best.im < 0.0 { best.conj() } else { best }
}

/// A harmonic-balance solution as an orbit: the Fourier series of ξ and θ at τ (phase ωτ).
impl Orbit for crate::harmonic_balance::HarmonicBalance {
    fn period(&self) -> f64 {
        2.0 * core::f64::consts::PI / self.omega
    }

    fn state(&self, tau: f64) -> State {
        let p = self.omega * tau;
        self.state_on_circle(tau, (crate::math::cos(p), crate::math::sin(p)))
    }

    fn phase_rate(&self) -> Option<f64> {
        Some(self.omega)
    }

    /// Where the series ξ(φ) or θ(φ) crosses a switching surface of `model`, τ = φ/ω.
    fn switches_in(&self, model: &Model, out: &mut [f64; MAX_SWITCHES]) -> usize {
        use crate::harmonic_balance::{MAX_CROSSINGS, crossings};
        let mut n = 0;
        for dof in 0..2 {
            if let Some(s) = model.surfaces(dof) {
                let mut phases = [0.0; MAX_CROSSINGS];
                let k = crossings(&self.fourier, dof, self.layout.order(), &s, &mut phases);
                for p in &phases[..k] {
                    if n < MAX_SWITCHES {
                        out[n] = p / self.omega;
                        n += 1;
                    }
                }
            }
        }
        out[..n].sort_unstable_by(f64::total_cmp);
        n
    }

    /// ξ and θ from their series, with cos kφ, sin kφ by the angle-addition recurrence from
    /// `circle` = (cos φ, sin φ) (its rounding grows as k·ε, below 10⁻¹⁴ for k ≤ 50).
    fn state_on_circle(&self, _tau: f64, circle: (f64, f64)) -> State {
        use crate::harmonic_balance::{PITCH, PLUNGE};
        use crate::model::idx;
        let m = self.layout.order();
        let f = &self.fourier;
        let (c1, s1) = circle;
        let (mut c, mut s) = (1.0, 0.0);
        let (mut xi, mut th) = (f.cos[PLUNGE][0], f.cos[PITCH][0]);
        for k in 1..=m {
            (c, s) = (c * c1 - s * s1, s * c1 + c * s1);
            xi += f.cos[PLUNGE][k] * c + f.sin[PLUNGE][k] * s;
            th += f.cos[PITCH][k] * c + f.sin[PITCH][k] * s;
        }
        let mut x = [0.0; 8];
        x[idx::XI] = xi;
        x[idx::THETA] = th;
        x
    }
}
