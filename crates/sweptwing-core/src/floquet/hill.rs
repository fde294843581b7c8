//! Hill's method: the Floquet exponents of a harmonic-balance orbit from one eigenproblem.
//!
//! The periodic part p of a perturbation y = e^(στ) p(τ) is expanded in a real Fourier basis up
//! to harmonic N (cos kφ, sin kφ, φ = ωτ), which turns y′ = A y into σ P = (G − Ω) P, with G the
//! Galerkin matrix of A(τ) (the linear J plus the cubic springs' 3γx(τ)² terms, and 5γ₅x(τ)⁴
//! of quintic ones; piecewise springs are refused) and Ω the
//! derivative operator (cos kφ)′ = −kω sin kφ. Each exponent appears with copies σ + imω; the
//! physical ones are the eight of smallest |Im σ| ("imaginary-part sorting").

use super::Error;
use crate::harmonic_balance::{HarmonicBalance, PITCH, PLUNGE};
use crate::model::Model;
use crate::model::idx;
use core::f64::consts::PI;
use nalgebra::{DMatrix, Schur};
use num_complex::Complex64;
use std::vec::Vec;

/// Most rows of a Hill matrix (states × perturbation harmonics): its real Schur decomposition
/// costs ~n³, about two seconds at 1024 (4 + 4 modes with nine harmonics); one mode of each
/// stays below 500 at the largest harmonic count, 25.
pub const MAX_HILL_ROWS: usize = 1024;

/// Default Hill truncation: perturbation harmonics 0..=N.
pub const DEFAULT_HILL_HARMONICS: usize = 8;

/// The eight physical Floquet exponents (per unit τ) of a harmonic-balance orbit by Hill's
/// method with perturbation harmonics 0..=`harmonics`, sorted by real part, largest first.
///
/// For piecewise-linear springs the tangent is an indicator function of the switching phases,
/// whose Galerkin matrix converges slowly; Hill's method refuses them ([`Error::NonSmooth`]):
/// the monodromy matrix, integrated piece by piece between the switches, is the method there.
pub fn hill_exponents(model: &Model, sol: &HarmonicBalance, harmonics: usize) -> Result<[Complex64; 8], Error> {
    if model.is_piecewise() {
        return Err(Error::NonSmooth {
            what: "Hill's method",
            instead: "use the monodromy matrix (--floquet monodromy, the default)",
        });
    }
    let map = model.excess_map();
    let g5: [f64; 2] = core::array::from_fn(|d| match model.laws()[d] {
        crate::restoring::Law::Polynomial { gamma5, .. } => gamma5,
        _ => 0.0,
    });
    let j = model.linear_matrix();
    let system = HillSystem {
        linear: DMatrix::from_fn(8, 8, |r, c| j[(r, c)]),
        rate_rows: &[idx::XI_RATE, idx::THETA_RATE],
        cubic: &model.cubic(),
        excess_map: &map,
        gamma5: g5,
    };
    let all = hill_exponents_of(&system, sol, harmonics)?;
    Ok(core::array::from_fn(|i| all[i]))
}

/// What Hill's method needs of a smooth system: its linear matrix J (S × S, the state layout
/// of [`crate::galerkin::ModeCounts::slots`], so that ξ₁ and θ₁ are components 0 and 2), the
/// acceleration row of every coordinate, and per coordinate the cubic coefficients of ξ₁³ and
/// θ₁³ in its acceleration and its acceleration per unit restoring excess of ξ₁ and θ₁ (for
/// the quintic terms γ₅ of polynomial laws).
pub struct HillSystem<'a> {
    /// J.
    pub linear: DMatrix<f64>,
    /// The acceleration rows of the coordinates.
    pub rate_rows: &'a [usize],
    /// Per coordinate: the coefficients of ξ₁³ and θ₁³ in its acceleration.
    pub cubic: &'a [[f64; 2]],
    /// Per coordinate: its acceleration per unit excess of ξ₁ and θ₁.
    pub excess_map: &'a [[f64; 2]],
    /// γ₅ of ξ₁ and θ₁ (0 unless polynomial).
    pub gamma5: [f64; 2],
}

/// The S physical Floquet exponents (per unit τ) of a harmonic-balance orbit of `system` by
/// Hill's method, sorted by real part, largest first (module docs; [`hill_exponents`] for one
/// mode of each).
pub fn hill_exponents_of(
    system: &HillSystem<'_>,
    sol: &HarmonicBalance,
    harmonics: usize,
) -> Result<Vec<Complex64>, Error> {
    let dim = system.linear.nrows();
    let nh = harmonics.max(1);
    let nb = 2 * nh + 1;
    let n = dim * nb;
    if n > MAX_HILL_ROWS {
        return Err(Error::Cap {
            what: "Hill matrix rows",
            requested: n as f64,
            cap: MAX_HILL_ROWS as f64,
            how: "use fewer harmonics or fewer modes",
        });
    }
    let w = sol.omega;
    let m = sol.layout.order();
    // Quintic terms c⁽⁵⁾ x⁵ of polynomial laws: tangent 5 c⁽⁵⁾ x⁴.
    let (map, g5) = (system.excess_map, system.gamma5);
    let quintic = g5 != [0.0, 0.0];
    // Samples enough to integrate basis × x² × basis exactly: degree ≤ 2·nh + 2m (x⁴: + 4m).
    let ns = if quintic { 2 * (2 * nh + 4 * m) + 4 } else { 2 * (2 * nh + 2 * m) + 4 };
    let c = system.cubic;
    let j = &system.linear;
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
    let (mut gx4, mut gt4) = (vec![0.0; nb * nb], vec![0.0; nb * nb]);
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
                if quintic {
                    gx4[r * nb + q] += v * xi * xi * xi * xi;
                    gt4[r * nb + q] += v * th * th * th * th;
                }
            }
        }
    }
    let mut h = DMatrix::<f64>::zeros(n, n);
    let at = |b: usize, i: usize| b * dim + i;
    for b in 0..nb {
        for r in 0..dim {
            for q in 0..dim {
                h[(at(b, r), at(b, q))] = j[(r, q)];
            }
        }
        // −Ω: (Ω P)_cos k = kω P_sin k, (Ω P)_sin k = −kω P_cos k.
        if b > 0 && b % 2 == 1 {
            let k = b.div_ceil(2) as f64;
            for i in 0..dim {
                h[(at(b, i), at(b + 1, i))] -= k * w;
                h[(at(b + 1, i), at(b, i))] += k * w;
            }
        }
        for q in 0..nb {
            let (vx, vt) = (gx[b * nb + q], gt[b * nb + q]);
            for (acc, &row) in system.rate_rows.iter().enumerate() {
                h[(at(b, row), at(q, idx::XI))] += 3.0 * c[acc][0] * vx;
                h[(at(b, row), at(q, idx::THETA))] += 3.0 * c[acc][1] * vt;
                if quintic {
                    h[(at(b, row), at(q, idx::XI))] += 5.0 * map[acc][0] * g5[0] * gx4[b * nb + q];
                    h[(at(b, row), at(q, idx::THETA))] += 5.0 * map[acc][1] * g5[1] * gt4[b * nb + q];
                }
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
    all.truncate(dim);
    all.sort_by(|a, b| b.re.total_cmp(&a.re));
    Ok(all)
}
