//! The Hopf curve (the linear flutter boundary) in (p, U*), and the first Lyapunov coefficient
//! along it.
//!
//! # Defining condition
//! λ = iω is an eigenvalue of the 8-state Jacobian exactly when det D(iω; U*, p) = 0, D the 2×2
//! dynamic matrix with the lag states eliminated ([`Model::dynamic_matrix`]). Its real and
//! imaginary parts are two equations in the three unknowns (ω, U*, s), s the parameter scaled
//! to [0, 1] over its range. With several modes D is the condensed D_red(iω) =
//! D_nn − D_nl D_ll⁻¹ D_ln on ξ₁, θ₁ ([`crate::multimode::CondensedSystem`]): det D =
//! det D_ll · det D_red, so its zeros are the eigenvalues iω of the 4(N + M)-state J wherever
//! D_ll(iω) is regular.
//!
//! # First Lyapunov coefficient (Kuznetsov, *Elements of Applied Bifurcation Theory*, §3.5)
//! With F(x) = A x + ½ B(x, x) + ⅙ C(x, x, x) + … about the equilibrium x = 0, A q = iω q,
//! Aᵀ p = −iω p, ⟨p, q⟩ = p̄ᵀ q = 1,
//!
//! ```text
//! l₁ = Re[ ⟨p, C(q,q,q̄)⟩ − 2⟨p, B(q, A⁻¹B(q,q̄))⟩ + ⟨p, B(q̄, (2iωI − A)⁻¹B(q,q))⟩ ] / (2ω).
//! ```
//!
//! q is normalised to θ = 1 (the eigenvector of [`crate::flutter::eigenvector`]), so l₁ is per
//! unit τ per rad² of the normal-form coordinate z, θ = 2 Re z + …. l₁ < 0: supercritical
//! (stable LCOs grow above U_L); l₁ > 0: subcritical. With σ′ = d Re λ/dρ, the LCO's pitch
//! amplitude a obeys ρ − 1 ≈ −ω l₁ a²/(4σ′), which the tests hold against the continued branch.
//!
//! B and C are the exact second and third derivatives of the right-hand side, by polarisation
//! of [`Model::rhs`] at the probe scale [`PROBE`]:
//! C(x, y, z) = Σ_{S ⊆ {x,y,z}} (−1)^{3−|S|} F(Σ S), exact for a cubic F, and
//! B(x, y) = [F(x+y) − F(x−y) − F(−x+y) + F(−x−y)]/4, exact for any F of degree ≤ 3.

use crate::error::Error;
use crate::model::{Model, STATE_DIM, State};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use num_complex::Complex64;

type CVector = SVector<Complex64, STATE_DIM>;

/// Size of the probe vectors of the polarisation formulas (each vector scaled to this max-norm):
/// exact at any scale for the cubic springs; small enough that terms of fifth order would enter
/// only as PROBE² ≈ 1e-4 relative, large enough that rounding stays ≈ ε/PROBE² ≈ 1e-12.
pub const PROBE: f64 = 1e-2;

/// det D(iω) of `model`: (Re, Im).
pub fn hopf_residual<B: crate::harmonic_balance::Balanced + ?Sized>(model: &B, omega: f64) -> [f64; 2] {
    let d = model.dynamic_matrix(Complex64::new(0.0, omega));
    let det = d[0][0] * d[1][1] - d[0][1] * d[1][0];
    [det.re, det.im]
}

fn rhs(model: &Model, x: &SVector<f64, STATE_DIM>) -> SVector<f64, STATE_DIM> {
    let s: State = (*x).into();
    SVector::from(model.rhs(&s, [0.0, 0.0]))
}

/// C(x, y, z) for real x, y, z, by polarisation (see the module docs).
fn trilinear(
    model: &Model,
    x: &SVector<f64, STATE_DIM>,
    y: &SVector<f64, STATE_DIM>,
    z: &SVector<f64, STATE_DIM>,
) -> SVector<f64, STATE_DIM> {
    let scale = |v: &SVector<f64, STATE_DIM>| {
        let m = v.amax();
        if m == 0.0 { (SVector::zeros(), 0.0) } else { (v * (PROBE / m), m / PROBE) }
    };
    let ((x, sx), (y, sy), (z, sz)) = (scale(x), scale(y), scale(z));
    let f = |v: SVector<f64, STATE_DIM>| rhs(model, &v);
    let e = f(x + y + z) - f(x + y) - f(x + z) - f(y + z) + f(x) + f(y) + f(z) - f(SVector::zeros());
    e * (sx * sy * sz)
}

/// B(x, y) for real x, y, by polarisation (see the module docs).
fn bilinear(model: &Model, x: &SVector<f64, STATE_DIM>, y: &SVector<f64, STATE_DIM>) -> SVector<f64, STATE_DIM> {
    let (mx, my) = (x.amax(), y.amax());
    if mx == 0.0 || my == 0.0 {
        return SVector::zeros();
    }
    let (x, y) = (x * (PROBE / mx), y * (PROBE / my));
    let f = |v: SVector<f64, STATE_DIM>| rhs(model, &v);
    (f(x + y) - f(x - y) - f(-x + y) + f(-x - y)) * (0.25 * mx * my / (PROBE * PROBE))
}

fn parts(v: &CVector) -> (SVector<f64, STATE_DIM>, SVector<f64, STATE_DIM>) {
    (v.map(|c| c.re), v.map(|c| c.im))
}

fn complex(re: SVector<f64, STATE_DIM>, im: SVector<f64, STATE_DIM>) -> CVector {
    CVector::from_fn(|i, _| Complex64::new(re[i], im[i]))
}

/// B(a, b) for complex a, b, by bilinearity.
fn bilinear_c(model: &Model, a: &CVector, b: &CVector) -> CVector {
    let ((ar, ai), (br, bi)) = (parts(a), parts(b));
    complex(
        bilinear(model, &ar, &br) - bilinear(model, &ai, &bi),
        bilinear(model, &ar, &bi) + bilinear(model, &ai, &br),
    )
}

/// The first Lyapunov coefficient l₁ of `model`'s equilibrium x = 0 at its Hopf frequency ω
/// (per τ), q normalised to θ = 1 (module docs).
/// Piecewise-linear springs have no normal form: [`Error::NonSmooth`].
pub fn lyapunov(model: &Model, omega: f64) -> Result<f64, Error> {
    if model.is_piecewise() {
        return Err(Error::NonSmooth {
            what: "the first Lyapunov coefficient",
            instead: "a freeplay LCO has no small-amplitude Hopf onset: use the describing function or hb/branch --from",
        });
    }
    let failed = || Error::NoConvergence {
        what: "first Lyapunov coefficient (singular system)",
        iterations: 1,
        residual: f64::NAN,
    };
    let lam = Complex64::new(0.0, omega);
    let a = model.jacobian(&[0.0; STATE_DIM]);
    let ac: SMatrix<Complex64, STATE_DIM, STATE_DIM> = a.map(|x| Complex64::new(x, 0.0));
    let q = CVector::from(crate::flutter::eigenvector(model, lam));
    // Left eigenvector: Aᵀ p = −iω p, by one step of inverse iteration with the exact shift from
    // a start with a component along it.
    let shifted = ac.transpose() + SMatrix::<Complex64, STATE_DIM, STATE_DIM>::identity() * lam;
    let start = q.map(|c| c.conj());
    let mut p = shifted.lu().solve(&start).ok_or_else(failed)?;
    p = shifted.lu().solve(&(p / Complex64::new(p.norm(), 0.0))).ok_or_else(failed)?;
    let pq = p.dotc(&q);
    if pq.norm() == 0.0 || !pq.is_finite() {
        return Err(failed());
    }
    let p = p / pq.conj();
    let (u, v) = parts(&q);
    let c = complex(
        trilinear(model, &u, &u, &u) + trilinear(model, &u, &v, &v),
        trilinear(model, &u, &u, &v) + trilinear(model, &v, &v, &v),
    );
    let qbar = q.map(|c| c.conj());
    let b_qqbar = bilinear_c(model, &q, &qbar).map(|c| c.re);
    let h11 = a.lu().solve(&b_qqbar).ok_or_else(failed)?;
    let b_qq = bilinear_c(model, &q, &q);
    let h20 = (SMatrix::<Complex64, STATE_DIM, STATE_DIM>::identity() * (lam * 2.0) - ac)
        .lu()
        .solve(&b_qq)
        .ok_or_else(failed)?;
    let h11c = h11.map(|x| Complex64::new(x, 0.0));
    let g = p.dotc(&c) - p.dotc(&bilinear_c(model, &q, &h11c)) * 2.0 + p.dotc(&bilinear_c(model, &qbar, &h20));
    let l1 = g.re / (2.0 * omega);
    if l1.is_finite() { Ok(l1) } else { Err(failed()) }
}

/// [`lyapunov`] of the case's system at free-stream U*: the single-mode model, or
/// [`lyapunov_several`].
pub(crate) fn lyapunov_of(wing: &super::Wing, speed: f64, omega: f64) -> Result<f64, Error> {
    match wing {
        super::Wing::One(s) => lyapunov(&s.at_speed(speed)?, omega),
        super::Wing::Several(m) => lyapunov_several(m, speed * m.case().cos_sweep(), omega),
    }
}

/// The first Lyapunov coefficient of several modes: the formula of the module docs on the
/// 4(N + M)-state right-hand side of [`crate::modal::ModalModel`] at U_n*, with A its
/// Jacobian at rest, q the eigenvector of [`crate::multimode::ModalSystem::eigenvector`] for
/// λ = iω (θ₁ = 1, so l₁ is per τ per rad² of θ₁'s normal-form coordinate), B and C by the
/// same polarisation. For one mode of each it is [`lyapunov`] to rounding.
pub fn lyapunov_several(sys: &crate::multimode::ModalSystem, speed_normal: f64, omega: f64) -> Result<f64, Error> {
    if !sys.case().springs.smooth() {
        return Err(Error::NonSmooth {
            what: "the first Lyapunov coefficient",
            instead: "a freeplay LCO has no small-amplitude Hopf onset: use the describing function or hb/branch --from",
        });
    }
    let q = sys.eigenvector(Complex64::new(0.0, omega), speed_normal);
    crate::modal::for_state_dim(sys.counts(), SeveralL1 { sys, speed_normal, omega, q })
}

/// [`lyapunov_several`] with `S` states.
struct SeveralL1<'a> {
    sys: &'a crate::multimode::ModalSystem,
    speed_normal: f64,
    omega: f64,
    q: std::vec::Vec<Complex64>,
}

impl crate::modal::ForStateDim for SeveralL1<'_> {
    type Output = f64;
    fn with<const S: usize>(self) -> Result<f64, Error> {
        let m =
            crate::modal::ModalModel::<S>::with_integrals(self.sys.case(), self.sys.integrals(), self.speed_normal)?;
        let none = [0.0; crate::galerkin::MAX_DOF];
        let f = |x: &DVector<f64>| {
            let mut y = [0.0; S];
            y.copy_from_slice(x.as_slice());
            DVector::from_row_slice(&m.rhs(&y, &none))
        };
        let j = m.jacobian(&[0.0; S]);
        let a = DMatrix::from_fn(S, S, |r, c| j[r][c]);
        first_lyapunov(&f, &a, &DVector::from_vec(self.q), self.omega)
    }
}

/// l₁ of the module docs for any state size: F the right-hand side (F(0) = 0), A = ∂F/∂x at 0,
/// q the eigenvector of A for iω.
fn first_lyapunov(
    f: &dyn Fn(&DVector<f64>) -> DVector<f64>,
    a: &DMatrix<f64>,
    q: &DVector<Complex64>,
    omega: f64,
) -> Result<f64, Error> {
    let failed = || Error::NoConvergence {
        what: "first Lyapunov coefficient (singular system)",
        iterations: 1,
        residual: f64::NAN,
    };
    let n = a.nrows();
    let lam = Complex64::new(0.0, omega);
    let ac = a.map(|x| Complex64::new(x, 0.0));
    let eye = DMatrix::<Complex64>::identity(n, n);
    let shifted = ac.transpose() + &eye * lam;
    let start = q.map(|c| c.conj());
    let lu = shifted.lu();
    let mut p = lu.solve(&start).ok_or_else(failed)?;
    p = lu.solve(&(&p / Complex64::new(p.norm(), 0.0))).ok_or_else(failed)?;
    let pq = p.dotc(q);
    if pq.norm() == 0.0 || !pq.is_finite() {
        return Err(failed());
    }
    let p = p / pq.conj();
    let trilinear = |x: &DVector<f64>, y: &DVector<f64>, z: &DVector<f64>| -> DVector<f64> {
        let scale = |v: &DVector<f64>| {
            let m = v.amax();
            if m == 0.0 { (DVector::zeros(n), 0.0) } else { (v * (PROBE / m), m / PROBE) }
        };
        let ((x, sx), (y, sy), (z, sz)) = (scale(x), scale(y), scale(z));
        let e = f(&(&x + &y + &z)) - f(&(&x + &y)) - f(&(&x + &z)) - f(&(&y + &z)) + f(&x) + f(&y) + f(&z)
            - f(&DVector::zeros(n));
        e * (sx * sy * sz)
    };
    let bilinear = |x: &DVector<f64>, y: &DVector<f64>| -> DVector<f64> {
        let (mx, my) = (x.amax(), y.amax());
        if mx == 0.0 || my == 0.0 {
            return DVector::zeros(n);
        }
        let (x, y) = (x * (PROBE / mx), y * (PROBE / my));
        (f(&(&x + &y)) - f(&(&x - &y)) - f(&(-&x + &y)) + f(&(-&x - &y))) * (0.25 * mx * my / (PROBE * PROBE))
    };
    let parts = |v: &DVector<Complex64>| (v.map(|c| c.re), v.map(|c| c.im));
    let complex = |re: DVector<f64>, im: DVector<f64>| DVector::from_fn(n, |i, _| Complex64::new(re[i], im[i]));
    let bilinear_c = |x: &DVector<Complex64>, y: &DVector<Complex64>| {
        let ((ar, ai), (br, bi)) = (parts(x), parts(y));
        complex(bilinear(&ar, &br) - bilinear(&ai, &bi), bilinear(&ar, &bi) + bilinear(&ai, &br))
    };
    let (u, v) = parts(q);
    let c = complex(trilinear(&u, &u, &u) + trilinear(&u, &v, &v), trilinear(&u, &u, &v) + trilinear(&v, &v, &v));
    let qbar = q.map(|c| c.conj());
    let b_qqbar = bilinear_c(q, &qbar).map(|c| c.re);
    let h11 = a.clone().lu().solve(&b_qqbar).ok_or_else(failed)?;
    let b_qq = bilinear_c(q, q);
    let h20 = (&eye * (lam * 2.0) - &ac).lu().solve(&b_qq).ok_or_else(failed)?;
    let h11c = h11.map(|x| Complex64::new(x, 0.0));
    let g = p.dotc(&c) - p.dotc(&bilinear_c(q, &h11c)) * 2.0 + p.dotc(&bilinear_c(&qbar, &h20));
    let l1 = g.re / (2.0 * omega);
    if l1.is_finite() { Ok(l1) } else { Err(failed()) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;
    use crate::model::Aeroelastic;

    #[test]
    fn polarisation_is_exact_for_the_cubic_springs() {
        // C(e, e, e) = 6 × the cubic part of F along e.
        let mut case = Case::lee_1997();
        case.springs.gamma_xi = 2.0;
        let model = Aeroelastic::new(&case).unwrap().at_speed(5.0).unwrap();
        let c = model.cubic();
        for (d, i) in [(0usize, 0usize), (1, 2)] {
            let mut e = SVector::<f64, STATE_DIM>::zeros();
            e[i] = 0.7;
            let t = trilinear(&model, &e, &e, &e);
            let want = [6.0 * c[0][d] * 0.343, 6.0 * c[1][d] * 0.343];
            assert!((t[1] - want[0]).abs() < 1e-9 * (1.0 + want[0].abs()), "{} vs {}", t[1], want[0]);
            assert!((t[3] - want[1]).abs() < 1e-9 * (1.0 + want[1].abs()), "{} vs {}", t[3], want[1]);
            // No quadratic terms about the equilibrium.
            assert!(bilinear(&model, &e, &e).amax() < 1e-9);
        }
    }

    /// Through the several-mode path, one mode of each gives the single-mode l₁.
    #[test]
    fn the_several_mode_coefficient_of_one_mode_each_is_the_single_mode_one() {
        use crate::flutter::{FlutterOptions, flutter_of};
        for (case, sweep) in [(Case::eken_kaya_2015(), 0.0), (Case::eken_kaya_2015(), 45.0), (Case::lee_1997(), 0.0)] {
            let mut case = case;
            case.wing.sweep_deg = sweep;
            let sys = Aeroelastic::new(&case).unwrap();
            let fl = flutter_of(&sys, &FlutterOptions::default()).unwrap();
            let one = lyapunov(&sys.at_speed_normal(fl.speed_normal).unwrap(), fl.eigenvalue.im).unwrap();
            let modal = crate::multimode::ModalSystem::new(&case).unwrap();
            let several = lyapunov_several(&modal, fl.speed_normal, fl.eigenvalue.im).unwrap();
            assert!((one - several).abs() < 1e-7 * one.abs(), "{sweep}°: {one} vs {several}");
        }
    }
}
