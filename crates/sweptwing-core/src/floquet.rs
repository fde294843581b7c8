//! Stability of periodic orbits: Floquet exponents by Hill's method on the harmonic-balance
//! solution, and the monodromy matrix by time integration as the independent check.
//!
//! A perturbation y of the orbit obeys y′ = A(τ) y with A = ∂F/∂X along the orbit, periodic with
//! period T = 2π/ω. Floquet: y = e^(στ) p(τ), p periodic. Hill's method expands p in a real
//! Fourier basis up to harmonic N (cos kφ, sin kφ, φ = ωτ) and turns y′ = A y into the
//! eigenproblem σ P = (G − Ω) P, with G the Galerkin matrix of A(τ) (the linear J plus the
//! cubic springs' 3γx(τ)² terms) and Ω the derivative operator (cos kφ)′ = −kω sin kφ. Each
//! exponent appears with copies σ + imω; the physical ones are the eight of smallest |Im σ|
//! ("imaginary-part sorting"). One of them is the phase mode, σ = 0; the orbit is stable when the
//! other seven have negative real parts.

use crate::error::Error;
use crate::model::{LinearMatrix, Model, State};
use num_complex::Complex64;

/// Floquet multipliers μ = e^(σT) from the monodromy matrix Φ(T) of the variational equations
/// integrated by RK4 with `steps` steps along the orbit through `x0` with period `period`.
/// Returns Φ(T); its eigenvalues are the multipliers.
pub fn monodromy(model: &Model, x0: &State, period: f64, steps: usize) -> Result<LinearMatrix, Error> {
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

/// The index of the phase mode among exponents: the one closest to zero.
pub fn phase_mode(exponents: &[Complex64; 8]) -> usize {
    let mut best = 0;
    for (i, e) in exponents.iter().enumerate() {
        if e.norm() < exponents[best].norm() {
            best = i;
        }
    }
    best
}

/// Largest real part of a Floquet exponent (per unit τ, besides the phase mode) that still
/// counts as stable: the phase mode's neighbours are zero only to the accuracy of the orbit and
/// of the stability method, so a strict `< 0` would flicker at neutral points. Every stability
/// label of `branch`, `hb` and `jumps` is computed with this one value.
pub const STABILITY_TOL: f64 = 1e-7;

/// Whether an orbit with these exponents (per τ) is stable: every exponent but the phase mode
/// has a real part below `-tol`... or at most `tol` (a tolerance for the phase mode's neighbours
/// at bifurcations).
pub fn is_stable(exponents: &[Complex64; 8], tol: f64) -> bool {
    let p = phase_mode(exponents);
    exponents.iter().enumerate().all(|(i, e)| i == p || e.re < tol)
}

/// The largest real part among the exponents other than the phase mode.
pub fn leading_real_part(exponents: &[Complex64; 8]) -> f64 {
    let p = phase_mode(exponents);
    exponents.iter().enumerate().filter(|(i, _)| *i != p).map(|(_, e)| e.re).fold(f64::NEG_INFINITY, f64::max)
}

#[cfg(feature = "std")]
mod hill {
    use super::*;
    use crate::harmonic_balance::{HarmonicBalance, PITCH, PLUNGE};
    use crate::model::idx;
    use core::f64::consts::PI;
    use nalgebra::{DMatrix, Schur};
    use std::vec::Vec;

    /// Default Hill truncation: perturbation harmonics 0..=N.
    pub const DEFAULT_HILL_HARMONICS: usize = 8;

    /// The eight physical Floquet exponents (per unit τ) of a harmonic-balance orbit by Hill's
    /// method with perturbation harmonics 0..=`harmonics`, sorted by real part, largest first.
    pub fn hill_exponents(model: &Model, sol: &HarmonicBalance, harmonics: usize) -> Result<[Complex64; 8], Error> {
        let nh = harmonics.max(1);
        let nb = 2 * nh + 1;
        let n = 8 * nb;
        let w = sol.omega;
        let m = sol.layout.order();
        // Samples enough to integrate basis × x² × basis exactly: degree ≤ 2·nh + 2m.
        let ns = 2 * (2 * nh + 2 * m) + 4;
        let c = model.cubic();
        let j = model.linear_matrix();
        // basis(b, φ): b = 0 → 1, b = 2k−1 → cos kφ, b = 2k → sin kφ.
        let basis = |b: usize, p: f64| -> f64 {
            if b == 0 {
                1.0
            } else {
                let k = b.div_ceil(2) as f64;
                if b % 2 == 1 { (k * p).cos() } else { (k * p).sin() }
            }
        };
        let norm = |b: usize| if b == 0 { 1.0 } else { 0.5 };
        // Galerkin integrals of ξ² and θ² between basis functions.
        let mut gx = vec![0.0; nb * nb];
        let mut gt = vec![0.0; nb * nb];
        let mut bv = vec![0.0; nb];
        for s in 0..ns {
            let p = 2.0 * PI * s as f64 / ns as f64;
            let xi = sol.fourier.value(PLUNGE, p, m);
            let th = sol.fourier.value(PITCH, p, m);
            for (b, v) in bv.iter_mut().enumerate() {
                *v = basis(b, p);
            }
            for r in 0..nb {
                for q in 0..nb {
                    let v = bv[r] * bv[q] / (ns as f64 * norm(r));
                    gx[r * nb + q] += v * xi * xi;
                    gt[r * nb + q] += v * th * th;
                }
            }
        }
        let mut h = DMatrix::<f64>::zeros(n, n);
        let at = |b: usize, i: usize| b * 8 + i;
        for b in 0..nb {
            for r in 0..8 {
                for q in 0..8 {
                    h[(at(b, r), at(b, q))] = j[(r, q)];
                }
            }
            // −Ω: (Ω P)_cos k = kω P_sin k, (Ω P)_sin k = −kω P_cos k.
            if b > 0 && b % 2 == 1 {
                let k = b.div_ceil(2) as f64;
                for i in 0..8 {
                    h[(at(b, i), at(b + 1, i))] -= k * w;
                    h[(at(b + 1, i), at(b, i))] += k * w;
                }
            }
            for q in 0..nb {
                let (vx, vt) = (gx[b * nb + q], gt[b * nb + q]);
                for (row, acc) in [(idx::XI_RATE, 0), (idx::THETA_RATE, 1)] {
                    h[(at(b, row), at(q, idx::XI))] += 3.0 * c[acc][0] * vx;
                    h[(at(b, row), at(q, idx::THETA))] += 3.0 * c[acc][1] * vt;
                }
            }
        }
        let schur = Schur::try_new(h, f64::EPSILON, 100_000).ok_or(Error::NoConvergence {
            what: "Hill matrix eigenvalues",
            iterations: 100_000,
            residual: f64::NAN,
        })?;
        let ev = schur.complex_eigenvalues();
        let mut all: Vec<Complex64> = ev.iter().map(|e| Complex64::new(e.re, e.im)).collect();
        // Imaginary-part sorting; among equal |Im| prefer the positive copy (a −1 multiplier
        // shows as the pair σ ± iω/2).
        all.sort_by(|a, b| a.im.abs().total_cmp(&b.im.abs()).then(b.im.total_cmp(&a.im)));
        let mut out: [Complex64; 8] = core::array::from_fn(|i| all[i]);
        out.sort_by(|a, b| b.re.total_cmp(&a.re));
        Ok(out)
    }
}
#[cfg(feature = "std")]
pub use hill::{DEFAULT_HILL_HARMONICS, hill_exponents};
