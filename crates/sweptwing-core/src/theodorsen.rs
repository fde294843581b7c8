//! Linear flutter with Theodorsen's exact function C(k), beside the state-space eigenvalues with
//! R. T. Jones's approximation of Wagner's function ([`crate::flutter`]).
//!
//! Theodorsen's function, with the Hankel functions H_n⁽²⁾ = J_n − i Y_n (Bessel functions from
//! `libm`):
//!
//! ```text
//! C(k) = H₁⁽²⁾(k) / (H₁⁽²⁾(k) + i H₀⁽²⁾(k)),   C → 1 as k → 0,
//! ```
//!
//! and Jones's approximation, the Laplace transform λΦ(λ) of the Wagner function at λ = ik:
//!
//! ```text
//! C_J(k) = 1 − ψ₁ ik/(ik + ε₁) − ψ₂ ik/(ik + ε₂).
//! ```
//!
//! The model's loads are the non-circulatory part plus λΦ(λ) times the quasi-steady circulatory
//! part Q(λ) (MODEL.md §3-4), so that its harmonic operator ([`Model::dynamic_matrix`]) is
//! D_J(ik) = D_nc + C_J(k) Q and, with ψ₁ = ψ₂ = 0 (φ ≡ 1), D_qs = D_nc + Q. Eliminating D_nc
//! and Q,
//!
//! ```text
//! D_T(ik) = D_qs − (1 − C(k))/(1 − C_J(k)) · (D_qs − D_J(ik)),
//! ```
//!
//! the same loads with Theodorsen's function (the decomposition is checked in the tests). The
//! flutter point is a zero of det D_T(ik; U_n*) in (k, U_n*), by Newton from the Jones flutter
//! point of the same mode; k is the reduced frequency per unit τ (ω b/U_n) and ω/ω_α = k U_n*.
//! At k = 0 both functions are 1, so the static problem, divergence, is the same with either.
//! For linear flutter only: time marching and harmonic balance keep the Jones lag states.

use crate::case::{Case, Wagner};
use crate::error::Error;
use crate::flutter::{Flutter, FlutterKind, FlutterOptions, flutter_of};
use crate::math::abs;
use crate::model::{Aeroelastic, Model};
use num_complex::Complex64;

/// Newton on det D_T stops at this relative step in k and U_n*.
pub const NEWTON_TOL: f64 = 1e-12;

/// Newton iterations at most.
pub const NEWTON_ITERATIONS: usize = 50;

/// Below this reduced frequency, (1 − C)/(1 − C_J) is evaluated at it instead: both vanish at
/// k = 0 (their ratio tends to infinity only logarithmically, and D_qs − D_J vanishes as k).
pub(crate) const SMALLEST_K: f64 = 1e-9;

/// Theodorsen's function C(k) for k ≥ 0 (C(0) = 1).
pub fn theodorsen(k: f64) -> Complex64 {
    if k <= 0.0 {
        return Complex64::new(1.0, 0.0);
    }
    let h1 = Complex64::new(libm::j1(k), -libm::y1(k));
    let h0 = Complex64::new(libm::j0(k), -libm::y0(k));
    h1 / (h1 + Complex64::new(0.0, 1.0) * h0)
}

/// R. T. Jones's approximation C_J(k) = λΦ(λ) at λ = ik, for the Wagner coefficients `w`.
pub fn jones(w: &Wagner, k: f64) -> Complex64 {
    let ik = Complex64::new(0.0, k);
    Complex64::new(1.0, 0.0) - w.psi1 * ik / (ik + w.eps1) - w.psi2 * ik / (ik + w.eps2)
}

/// The case's aeroelastic system twice: with its Wagner coefficients and quasi-steady
/// (ψ₁ = ψ₂ = 0, φ ≡ 1), to build D_T at any speed.
#[derive(Debug, Clone, Copy)]
pub struct TheodorsenSystem {
    jones: Aeroelastic,
    steady: Aeroelastic,
}

impl TheodorsenSystem {
    /// Validates the case.
    pub fn new(case: &Case) -> Result<Self, Error> {
        let mut qs = *case;
        qs.aero.wagner.psi1 = 0.0;
        qs.aero.wagner.psi2 = 0.0;
        Ok(Self { jones: Aeroelastic::new(case)?, steady: Aeroelastic::new(&qs)? })
    }

    /// The system with the case's Jones coefficients.
    pub fn jones(&self) -> &Aeroelastic {
        &self.jones
    }

    /// The harmonic operator at ik and normal speed U_n* with the circulatory lag function
    /// `c` (module docs: D_T for [`theodorsen`]; [`jones`] gives back the model's own D).
    pub fn dynamic_matrix(
        &self,
        k: f64,
        speed_normal: f64,
        c: &impl Fn(f64) -> Complex64,
    ) -> Result<[[Complex64; 2]; 2], Error> {
        let (mj, mq) = (self.jones.at_speed_normal(speed_normal)?, self.steady.at_speed_normal(speed_normal)?);
        Ok(lag_function_matrix(&mj, &mq, k, c))
    }
}

/// D(ik) with the lag function `c` from the Jones model `mj` and the quasi-steady one `mq` at
/// the same speed.
fn lag_function_matrix(mj: &Model, mq: &Model, k: f64, c: &impl Fn(f64) -> Complex64) -> [[Complex64; 2]; 2] {
    let lambda = Complex64::new(0.0, k);
    let (dj, dq) = (mj.dynamic_matrix(lambda), mq.dynamic_matrix(lambda));
    let kk = k.max(SMALLEST_K);
    let one = Complex64::new(1.0, 0.0);
    let ratio = (one - c(kk)) / (one - jones(mj.wagner(), kk));
    let mut d = dq;
    for r in 0..2 {
        for c in 0..2 {
            d[r][c] = dq[r][c] - ratio * (dq[r][c] - dj[r][c]);
        }
    }
    d
}

fn det(d: &[[Complex64; 2]; 2]) -> Complex64 {
    d[0][0] * d[1][1] - d[0][1] * d[1][0]
}

/// The flutter (or divergence) point with Theodorsen's function: the Jones result of
/// [`flutter_of`] when it is divergence or stable (the static problem is the same), else the
/// zero of det D_T(ik; U_n*) reached by Newton from the Jones flutter point
/// ([`Error::NoConvergence`] if it is not). The eigenvalue is ik per unit τ; the eigenvector
/// holds (ξ, θ) of D_T's null vector in its first and third places, θ = 1.
pub fn flutter_theodorsen(case: &Case, options: &FlutterOptions) -> Result<Flutter, Error> {
    flutter_with(case, options, &theodorsen)
}

/// [`flutter_theodorsen`] with any circulatory lag function `c(k)` in place of Theodorsen's:
/// with [`jones`] (the case's own), it is a frequency-domain solve of the model's eigenvalue
/// problem, which the tests hold to [`flutter_of`].
pub fn flutter_with(case: &Case, options: &FlutterOptions, c: &impl Fn(f64) -> Complex64) -> Result<Flutter, Error> {
    let ts = TheodorsenSystem::new(case)?;
    let fj = flutter_of(ts.jones(), options)?;
    from_jones_with(case, &ts, &fj, c)
}

/// [`flutter_theodorsen`] from the case's Jones result `jones` (of [`flutter_of`]), when it is
/// at hand (a flutter sweep computes both).
pub fn flutter_theodorsen_from(case: &Case, jones: &Flutter) -> Result<Flutter, Error> {
    from_jones_with(case, &TheodorsenSystem::new(case)?, jones, &theodorsen)
}

fn from_jones_with(
    case: &Case,
    ts: &TheodorsenSystem,
    fj: &Flutter,
    c: &impl Fn(f64) -> Complex64,
) -> Result<Flutter, Error> {
    if fj.kind != FlutterKind::Flutter {
        return Ok(*fj);
    }
    solve_from(case, ts, c, [fj.eigenvalue.im, fj.speed_normal])
}

/// Newton on det D(ik; U_n*) = 0 from z = (k, U_n*).
fn solve_from(
    case: &Case,
    ts: &TheodorsenSystem,
    c: &impl Fn(f64) -> Complex64,
    start: [f64; 2],
) -> Result<Flutter, Error> {
    let cos = case.cos_sweep();
    let f = |k: f64, un: f64| -> Result<Complex64, Error> { Ok(det(&ts.dynamic_matrix(k, un, c)?)) };
    let [k, un] = newton_on(&f, start)?;
    let d = ts.dynamic_matrix(k, un, c)?;
    // (ξ, θ) with θ = 1 from the first row: D11 ξ + D12 = 0.
    let xi = -d[0][1] / d[0][0];
    let mut eigenvector = [Complex64::new(0.0, 0.0); 8];
    eigenvector[crate::model::idx::XI] = xi;
    eigenvector[crate::model::idx::THETA] = Complex64::new(1.0, 0.0);
    let speed = un / cos;
    Ok(Flutter {
        kind: FlutterKind::Flutter,
        speed,
        speed_normal: un,
        frequency_ratio: k * un,
        eigenvalue: Complex64::new(0.0, k),
        eigenvector,
        velocity_m_s: case.velocity_m_s(speed),
    })
}

/// Newton's method on a determinant det(k, U_n*) = 0 (complex, so two real equations in the
/// two unknowns) from `start` = (k, U_n*), with central-difference derivatives, to
/// [`NEWTON_TOL`] in relative step ([`Error::NoConvergence`] if not within
/// [`NEWTON_ITERATIONS`]).
#[cfg_attr(not(feature = "std"), allow(dead_code))]
pub(crate) fn newton_on_determinant(det: &impl Fn(f64, f64) -> Complex64, start: [f64; 2]) -> Result<[f64; 2], Error> {
    newton_on(&|k, un| Ok::<_, Error>(det(k, un)), start)
}

fn newton_on(f: &impl Fn(f64, f64) -> Result<Complex64, Error>, start: [f64; 2]) -> Result<[f64; 2], Error> {
    let mut z = start;
    let mut last = f64::INFINITY;
    for _ in 0..NEWTON_ITERATIONS {
        let r = f(z[0], z[1])?;
        let h = [1e-7 * z[0].max(1e-3), 1e-7 * z[1]];
        let dk = (f(z[0] + h[0], z[1])? - f(z[0] - h[0], z[1])?) / (2.0 * h[0]);
        let du = (f(z[0], z[1] + h[1])? - f(z[0], z[1] - h[1])?) / (2.0 * h[1]);
        // [Re dk, Re du; Im dk, Im du] · step = −[Re r, Im r].
        let a = [[dk.re, du.re], [dk.im, du.im]];
        let dt = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        if dt == 0.0 || !dt.is_finite() {
            break;
        }
        let s = [(-r.re * a[1][1] + r.im * a[0][1]) / dt, (-r.im * a[0][0] + r.re * a[1][0]) / dt];
        z = [z[0] + s[0], z[1] + s[1]];
        last = abs(s[0]) / z[0].max(1e-300) + abs(s[1]) / z[1];
        if !(z[0].is_finite() && z[1].is_finite() && z[1] > 0.0) {
            break;
        }
        if last <= NEWTON_TOL {
            return Ok(z);
        }
    }
    Err(Error::NoConvergence {
        what: "the Theodorsen flutter point (Newton from the Jones flutter point)",
        iterations: NEWTON_ITERATIONS,
        residual: last,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Theodorsen's function at tabulated points (Bisplinghoff, Ashley & Halfman 1955, Table
    /// 5-1: F and G at k = 0.1, 0.5, 1.0).
    #[test]
    fn theodorsen_function_at_tabulated_points() {
        for (k, f, g) in [(0.1, 0.8319, -0.1723), (0.5, 0.5979, -0.1507), (1.0, 0.5394, -0.1003)] {
            let c = theodorsen(k);
            assert!(abs(c.re - f) < 2e-4 && abs(c.im - g) < 2e-4, "k = {k}: {c}");
        }
        assert_eq!(theodorsen(0.0), Complex64::new(1.0, 0.0));
        assert!((theodorsen(1e-8) - Complex64::new(1.0, 0.0)).norm() < 1e-6);
        // C → 1/2 as k → ∞.
        assert!((theodorsen(1e4) - Complex64::new(0.5, 0.0)).norm() < 1e-4);
    }

    /// With Jones's function in place of Theodorsen's the frequency-domain solve is the model's
    /// own eigenvalue problem: it lands on the eigenvalue flutter point, started 2 % off it.
    #[test]
    fn with_the_jones_function_the_solve_is_the_eigenvalue_flutter_point() {
        for sweep in [0.0, 30.0, 60.0] {
            let mut case = Case::eken_kaya_2015();
            case.wing.sweep_deg = sweep;
            let w = case.aero.wagner;
            let o = FlutterOptions::default();
            let f = flutter_of(&Aeroelastic::new(&case).unwrap(), &o).unwrap();
            let ts = TheodorsenSystem::new(&case).unwrap();
            let start = [0.98 * f.eigenvalue.im, 1.02 * f.speed_normal];
            let g = solve_from(&case, &ts, &|k| jones(&w, k), start).unwrap();
            assert!(abs(g.speed - f.speed) < 1e-9 * f.speed, "{sweep}: {} vs {}", g.speed, f.speed);
            assert!(abs(g.frequency_ratio - f.frequency_ratio) < 1e-9, "{sweep}");
        }
    }

    /// Jones's approximation lies within 0.02 of Theodorsen's function for k in [0, 2].
    #[test]
    fn jones_approximation_is_within_two_hundredths() {
        let w = Wagner::default();
        let worst = (0..=2000)
            .map(|i| 2.0 * i as f64 / 2000.0)
            .fold(0.0f64, |m, k| m.max((theodorsen(k) - jones(&w, k)).norm()));
        assert!(worst <= 0.02, "{worst}");
        assert!(worst > 1e-3, "the two are not the same function: {worst}");
    }

    /// The model's harmonic operator is D_nc + λΦ(λ) Q: its derivative in ψ_j is
    /// −λ/(λ + ε_j) times one and the same Q, so that replacing λΦ by C(k) is exact.
    #[test]
    fn the_loads_are_non_circulatory_plus_wagner_times_quasi_steady() {
        let mut case = Case::eken_kaya_2015();
        case.wing.sweep_deg = 30.0;
        let d_at = |psi1: f64, psi2: f64, lambda: Complex64| {
            let mut c = case;
            c.aero.wagner.psi1 = psi1;
            c.aero.wagner.psi2 = psi2;
            Aeroelastic::new(&c).unwrap().at_speed(3.0).unwrap().dynamic_matrix(lambda)
        };
        let w = case.aero.wagner;
        for lambda in [Complex64::new(0.0, 0.3), Complex64::new(0.02, 0.7), Complex64::new(-0.1, 1.5)] {
            let d0 = d_at(0.0, 0.0, lambda);
            let d1 = d_at(0.2, 0.0, lambda);
            let d2 = d_at(0.0, 0.2, lambda);
            for r in 0..2 {
                for c in 0..2 {
                    let q1 = (d0[r][c] - d1[r][c]) / 0.2 * (lambda + w.eps1) / lambda;
                    let q2 = (d0[r][c] - d2[r][c]) / 0.2 * (lambda + w.eps2) / lambda;
                    assert!((q1 - q2).norm() <= 1e-12 * (1.0 + q1.norm()), "{lambda} [{r}][{c}]: {q1} vs {q2}");
                }
            }
        }
    }
}
