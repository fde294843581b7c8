//! The monodromy matrix of a balanced orbit of the several-mode system ([`crate::multimode`]).
//!
//! The variational equations Φ′ = A(τ) Φ, Φ(0) = I, with A = ∂F/∂X of the 4(N + M)-state
//! [`ModalModel`] ([`ModalModel::jacobian`]) along the orbit, are integrated over one period by
//! the method and the step rule of one mode of each ([`super::TABLEAU`], [`super::monodromy_steps`]:
//! T ω_max / [`super::MONODROMY_STEP_PHASE`] × g^(1/6) steps, redone with more when the orbit's
//! own leading multiplier g asks for them).
//!
//! A depends on the state only through ξ₁ and θ₁: the springs act on the first bending and the
//! first torsion coordinate and the higher modes are linear. So the orbit the equations are
//! taken along is the balance's series of ξ₁ and θ₁ ([`Orbit`] of [`HarmonicBalance`]); the
//! higher modes' harmonics (condensed out of the balance) need not be rebuilt. The matrix is
//! the one Hill's method on the full state approximates ([`crate::multimode::hill_exponents`];
//! the tests hold the two together), at a cost that grows as S³ per step instead of (S(2N+1))³.
//!
//! A is sparse in its kinematic and lag rows, so (AU)_r = Σ_c A_rc U_c runs over the nonzero
//! A_rc only. Piecewise springs split the period at the orbit's switching times, each piece on
//! its own region's tangent, as for one mode of each (the saltation matrix is the identity:
//! module [`mod@super::monodromy`]).

use super::monodromy::{EXTREME_SAMPLES, MAX_SWITCHES, Orbit, TABLEAU, leading, steps_for, trivial_index};
use crate::error::Error;
use crate::harmonic_balance::HarmonicBalance;
use crate::modal::{ForStateDim, ModalModel, for_state_dim};
use crate::multimode::ModalSystem;
use num_complex::Complex64;
use std::vec;
use std::vec::Vec;

/// The monodromy matrix of a several-mode orbit and what it says (the [`super::Monodromy`] of
/// 4(N + M) states).
#[derive(Debug, Clone, PartialEq)]
pub struct SeveralMonodromy {
    /// Φ(T), row-major, S × S.
    pub matrix: Vec<Vec<f64>>,
    /// Its eigenvalues, the Floquet multipliers.
    pub multipliers: Vec<Complex64>,
    /// σ = ln μ / T per unit τ (principal logarithm), largest real part first.
    pub exponents: Vec<Complex64>,
    /// Steps per period.
    pub steps: usize,
    /// |μ| of the leading nontrivial multiplier.
    pub growth: f64,
    /// |μ − 1| of the trivial (phase) multiplier: how well the truncated balance solves the
    /// equations of the full state.
    pub trivial_error: f64,
}

/// The Floquet exponents of the balanced orbit `sol` of the several-mode system `sys` by its
/// monodromy matrix, with the steps chosen for a leading multiplier near `growth` (a
/// neighbour's on a branch; 1 when not known), as [`super::monodromy_exponents_near`] does for
/// one mode of each.
pub fn monodromy_exponents_of_several(
    sys: &ModalSystem,
    sol: &HarmonicBalance,
    growth: f64,
) -> Result<SeveralMonodromy, Error> {
    for_state_dim(sys.counts(), Work { sys, sol, growth })
}

struct Work<'a> {
    sys: &'a ModalSystem,
    sol: &'a HarmonicBalance,
    growth: f64,
}

impl ForStateDim for Work<'_> {
    type Output = SeveralMonodromy;
    fn with<const S: usize>(self) -> Result<SeveralMonodromy, Error> {
        let (sol, period) = (self.sol, self.sol.period());
        if !(period.is_finite() && period > 0.0) {
            return Err(Error::InvalidArgument { name: "period", value: period, allowed: "must be > 0" });
        }
        let m = ModalModel::<S>::with_integrals(self.sys.case(), self.sys.integrals(), sol.speed_normal)?;
        let turns = period * fastest_frequency(&m, sol);
        let mut steps = steps_for(turns, self.growth)?;
        let mut matrix = monodromy(&m, sol, steps);
        let mut mults = multipliers(&matrix)?;
        let needed = steps_for(turns, leading(&mults).norm())?;
        if needed > steps {
            steps = needed;
            matrix = monodromy(&m, sol, steps);
            mults = multipliers(&matrix)?;
        }
        let exponents = exponents_of(&mults, period);
        let trivial = mults[trivial_index(&mults)];
        Ok(SeveralMonodromy {
            matrix: matrix.iter().map(|r| r.to_vec()).collect(),
            growth: leading(&mults).norm(),
            trivial_error: (trivial - 1.0).norm(),
            multipliers: mults,
            exponents,
            steps,
        })
    }
}

/// σ = ln μ / T of the multipliers, largest real part first.
fn exponents_of(mults: &[Complex64], period: f64) -> Vec<Complex64> {
    let mut exponents: Vec<Complex64> = mults.iter().map(|mu| mu.ln() / period).collect();
    exponents.sort_unstable_by(|a, b| b.re.total_cmp(&a.re));
    exponents
}

/// The full state the Jacobian sees at τ: ξ₁ and θ₁ of the orbit in their places (the first
/// eight components are the single-mode state, [`crate::galerkin::ModeCounts::slots`]).
fn state_at<const S: usize>(sol: &HarmonicBalance, tau: f64) -> [f64; S] {
    let x8 = sol.state(tau);
    let mut x = [0.0; S];
    x[..8].copy_from_slice(&x8);
    x
}

/// ω_max = max |Im λ| of the Jacobian at the orbit's largest deflections |ξ₁|, |θ₁| (sampled at
/// [`EXTREME_SAMPLES`] phases) and at rest ([`super::fastest_frequency`] for S states).
fn fastest_frequency<const S: usize>(m: &ModalModel<S>, sol: &HarmonicBalance) -> f64 {
    let t = sol.period();
    let mut x = [0.0; S];
    for i in 0..EXTREME_SAMPLES {
        let y = state_at::<S>(sol, t * i as f64 / EXTREME_SAMPLES as f64);
        for k in [0, 2] {
            x[k] = f64::max(x[k], y[k].abs());
        }
    }
    let radius = |x: &[f64; S]| {
        crate::modal::eigenvalues(&m.jacobian(x))
            .map_or(f64::INFINITY, |ev| ev.iter().fold(0.0, |a, l| a.max(l.im.abs())))
    };
    radius(&x).max(radius(&[0.0; S]))
}

/// The switching times τ ∈ (0, T) of the orbit on `m`'s piecewise springs, ascending.
fn switches<const S: usize>(m: &ModalModel<S>, sol: &HarmonicBalance, out: &mut [f64; MAX_SWITCHES]) -> usize {
    use crate::harmonic_balance::{MAX_CROSSINGS, crossings};
    use crate::integrate::Dynamics;
    if !m.piecewise() {
        return 0;
    }
    let mut n = 0;
    for (dof, levels) in m.surfaces_of().iter().enumerate() {
        if !levels.iter().all(|v| v.is_finite()) {
            continue;
        }
        let mut phases = [0.0; MAX_CROSSINGS];
        let k = crossings(&sol.fourier, dof, sol.layout.order(), levels, &mut phases);
        for p in &phases[..k] {
            if n < MAX_SWITCHES {
                out[n] = p / sol.omega;
                n += 1;
            }
        }
    }
    out[..n].sort_unstable_by(f64::total_cmp);
    n
}

/// Φ(T) by [`TABLEAU`] with `steps` steps per period, split at the switching times.
fn monodromy<const S: usize>(m: &ModalModel<S>, sol: &HarmonicBalance, steps: usize) -> Vec<[f64; S]> {
    let period = sol.period();
    let mut cuts = [0.0; MAX_SWITCHES];
    let n = switches(m, sol, &mut cuts);
    let tab = &TABLEAU;
    const STAGES: usize = 7;
    let mut phi: Vec<[f64; S]> = (0..S).map(|r| core::array::from_fn(|c| if r == c { 1.0 } else { 0.0 })).collect();
    let mut ks: Vec<Vec<[f64; S]>> = vec![vec![[0.0; S]; S]; STAGES];
    let mut u: Vec<[f64; S]> = vec![[0.0; S]; S];
    let mut start = 0.0;
    for piece in 0..=n {
        let end = if piece < n { cuts[piece].clamp(start, period) } else { period };
        let share = ((end - start) / period * steps as f64).ceil().max(1.0) as usize;
        let h = (end - start) / share as f64;
        let regions = (n > 0).then(|| m.regions(&state_at::<S>(sol, 0.5 * (start + end))));
        let jac = |t: f64| {
            let x = state_at::<S>(sol, t);
            match regions {
                Some(r) => m.jacobian_in(&x, r),
                None => m.jacobian(&x),
            }
        };
        let mut at_start = jac(start);
        for k in 0..share {
            let tau = start + k as f64 * h;
            let mut a = [at_start; STAGES];
            for i in 1..STAGES {
                let c = tab.c[i];
                a[i] = match (0..i).find(|&j| tab.c[j] == c) {
                    Some(j) => a[j],
                    None => jac(if c == 1.0 && k + 1 == share { end } else { tau + c * h }),
                };
                if c == 1.0 {
                    at_start = a[i];
                }
            }
            for i in 0..STAGES {
                u.copy_from_slice(&phi);
                for j in 0..i {
                    let s = h * tab.a[i][j];
                    if s != 0.0 {
                        for (ur, kr) in u.iter_mut().zip(&ks[j]) {
                            for (x, y) in ur.iter_mut().zip(kr) {
                                *x += s * y;
                            }
                        }
                    }
                }
                product(&a[i], &u, &mut ks[i]);
            }
            for i in 0..STAGES {
                let s = h * tab.b[i];
                if s != 0.0 {
                    for (pr, kr) in phi.iter_mut().zip(&ks[i]) {
                        for (x, y) in pr.iter_mut().zip(kr) {
                            *x += s * y;
                        }
                    }
                }
            }
        }
        start = end;
    }
    phi
}

/// out = A U over the nonzero entries of A (rows of U and out are components; columns are the
/// perturbations).
fn product<const S: usize>(a: &[[f64; S]; S], u: &[[f64; S]], out: &mut [[f64; S]]) {
    for (row, o) in a.iter().zip(out.iter_mut()) {
        *o = [0.0; S];
        for (c, &arc) in row.iter().enumerate() {
            if arc != 0.0 {
                for (x, y) in o.iter_mut().zip(&u[c]) {
                    *x += arc * y;
                }
            }
        }
    }
}

/// The eigenvalues of Φ(T); a matrix that is not finite (the orbit or its perturbations blew
/// up) is no stability verdict.
fn multipliers<const S: usize>(phi: &[[f64; S]]) -> Result<Vec<Complex64>, Error> {
    let m: [[f64; S]; S] = core::array::from_fn(|r| phi[r]);
    crate::modal::eigenvalues(&m).ok_or(Error::NoConvergence {
        what: "monodromy eigenvalues (several modes)",
        iterations: crate::flutter::SCHUR_MAX_ITERATIONS,
        residual: f64::NAN,
    })
}

/// The steps per period the rule of [`monodromy_exponents_of_several`] gives the orbit `sol`
/// whose leading multiplier is expected near `growth` (for a test function that fixes one
/// count along a curve).
pub fn monodromy_steps_of_several(sys: &ModalSystem, sol: &HarmonicBalance, growth: f64) -> Result<usize, Error> {
    for_state_dim(sys.counts(), StepsOf { sys, sol, growth })
}

/// The Floquet exponents (per τ, largest real part first) of `sol` by Φ(T) with exactly
/// `steps` steps per period (no convergence check: the count is the caller's).
pub fn monodromy_exponents_with_steps(
    sys: &ModalSystem,
    sol: &HarmonicBalance,
    steps: usize,
) -> Result<Vec<Complex64>, Error> {
    for_state_dim(sys.counts(), Fixed { sys, sol, steps })
}

struct StepsOf<'a> {
    sys: &'a ModalSystem,
    sol: &'a HarmonicBalance,
    growth: f64,
}

impl ForStateDim for StepsOf<'_> {
    type Output = usize;
    fn with<const S: usize>(self) -> Result<usize, Error> {
        let m = ModalModel::<S>::with_integrals(self.sys.case(), self.sys.integrals(), self.sol.speed_normal)?;
        steps_for(self.sol.period() * fastest_frequency(&m, self.sol), self.growth)
    }
}

struct Fixed<'a> {
    sys: &'a ModalSystem,
    sol: &'a HarmonicBalance,
    steps: usize,
}

impl ForStateDim for Fixed<'_> {
    type Output = Vec<Complex64>;
    fn with<const S: usize>(self) -> Result<Vec<Complex64>, Error> {
        let (sol, period) = (self.sol, self.sol.period());
        if !(period.is_finite() && period > 0.0) || self.steps == 0 {
            return Err(Error::InvalidArgument {
                name: "period",
                value: period,
                allowed: "must be > 0 with steps > 0",
            });
        }
        let m = ModalModel::<S>::with_integrals(self.sys.case(), self.sys.integrals(), sol.speed_normal)?;
        Ok(exponents_of(&multipliers(&monodromy(&m, sol, self.steps))?, period))
    }
}
