//! The linear system of several modes (MODEL.md §4b), std: its first-order matrix J(U_n*) of
//! dimension 4(N + M), its harmonic operator D(λ), and linear flutter with R. T. Jones's lags
//! (the eigenvalues of J) and with Theodorsen's function (det D_T(ik) = 0).
//!
//! For one mode of each the single-mode path ([`crate::model`], [`crate::flutter`],
//! [`crate::theodorsen`]) is used unchanged; this module serves N + M > 2, and its 1 + 1 form
//! is tested against that path.

use crate::case::Case;
use crate::error::Error;
use crate::flutter::{Flutter, FlutterKind, FlutterOptions, SCHUR_MAX_ITERATIONS, crossing, kind_of, least_stable};
use crate::galerkin::{ModeCounts, ModePairIntegrals, Projected};
use crate::math::abs;
use crate::theodorsen::{SMALLEST_K, jones, theodorsen};
use nalgebra::{DMatrix, Schur};
use num_complex::Complex64;

/// A validated case with several modes: its mode-pair integrals and lift slope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModalSystem {
    case: Case,
    integrals: ModePairIntegrals,
    lift_slope: f64,
}

impl ModalSystem {
    /// Validates the case (and that its aero-augmented mass matrix is positive definite) and
    /// computes its mode-pair integrals.
    pub fn new(case: &Case) -> Result<Self, Error> {
        case.validate()?;
        let sys = Self { case: *case, integrals: ModePairIntegrals::of(case), lift_slope: case.lift_slope_value() };
        let d = sys.counts().dof();
        let p = sys.projected(1.0);
        let mass = DMatrix::from_fn(d, d, |r, c| 0.5 * (p.mass[r][c] + p.mass[c][r]));
        if mass.cholesky().is_none() {
            let lu = DMatrix::from_fn(d, d, |r, c| p.mass[r][c]).determinant();
            return Err(Error::MassMatrixNotPositiveDefinite { determinant: lu });
        }
        Ok(sys)
    }

    /// The case.
    pub fn case(&self) -> &Case {
        &self.case
    }

    /// The mode counts.
    pub fn counts(&self) -> ModeCounts {
        self.integrals.counts
    }

    /// The mode-pair integrals.
    pub fn integrals(&self) -> &ModePairIntegrals {
        &self.integrals
    }

    /// The projected matrices at normal speed U_n*.
    pub fn projected(&self, speed_normal: f64) -> Projected {
        Projected::new(&self.case, &self.integrals, self.lift_slope, speed_normal)
    }

    /// J(U_n*): X′ = J X for the linear system in the state layout of
    /// [`ModeCounts::slots`]: q′ = rate, w_e′ = q − ε_e w_e, and
    /// q″ = −M⁻¹(C q′ + (K + K_s) q + L₁w₁ + L₂w₂).
    pub fn linear_matrix(&self, speed_normal: f64) -> Result<DMatrix<f64>, Error> {
        let counts = self.counts();
        let (d, s) = (counts.dof(), counts.state_dim());
        let p = self.projected(speed_normal);
        let ks = p.structural_with_springs(&self.case);
        let mass = DMatrix::from_fn(d, d, |r, c| p.mass[r][c]);
        let inv = mass.try_inverse().ok_or(Error::MassMatrixNotPositiveDefinite { determinant: 0.0 })?;
        let eps = [self.case.aero.wagner.eps1, self.case.aero.wagner.eps2];
        let mut j = DMatrix::zeros(s, s);
        for q in 0..d {
            let [x, v, w1, w2] = counts.slots(q);
            j[(x, v)] = 1.0;
            for (e, w) in [w1, w2].into_iter().enumerate() {
                j[(w, x)] = 1.0;
                j[(w, w)] = -eps[e];
            }
        }
        for r in 0..d {
            let row = counts.slots(r)[1];
            for eq in 0..d {
                let m = inv[(r, eq)];
                if m == 0.0 {
                    continue;
                }
                for q in 0..d {
                    let [x, v, w1, w2] = counts.slots(q);
                    j[(row, v)] -= m * p.damping[eq][q];
                    j[(row, x)] -= m * (p.stiffness[eq][q] + ks[eq][q]);
                    j[(row, w1)] -= m * p.lag[0][eq][q];
                    j[(row, w2)] -= m * p.lag[1][eq][q];
                }
            }
        }
        Ok(j)
    }

    /// D(λ) = λ²M + λC + K + K_s + L₁/(λ + ε₁) + L₂/(λ + ε₂): the operator on q ∝ e^(λτ) with
    /// the lag states eliminated (w_e = q/(λ + ε_e)); λ is an eigenvalue of J exactly when
    /// det D(λ) = 0.
    pub fn dynamic_matrix(&self, lambda: Complex64, speed_normal: f64) -> DMatrix<Complex64> {
        let d = self.counts().dof();
        let p = self.projected(speed_normal);
        let ks = p.structural_with_springs(&self.case);
        let w = &self.case.aero.wagner;
        let one = Complex64::new(1.0, 0.0);
        let (l1, l2) = (one / (lambda + w.eps1), one / (lambda + w.eps2));
        DMatrix::from_fn(d, d, |r, c| {
            lambda * lambda * p.mass[r][c]
                + lambda * p.damping[r][c]
                + (p.stiffness[r][c] + ks[r][c])
                + l1 * p.lag[0][r][c]
                + l2 * p.lag[1][r][c]
        })
    }

    /// The 4(N + M) eigenvalues of J(U_n*), per unit τ. J is balanced first (Parlett &
    /// Reinsch 1969, a diagonal similarity): the higher modes' frequencies reach hundreds per
    /// unit τ at low speed beside lag rates of 0.05, a spread the unbalanced QR does not
    /// resolve.
    pub fn eigenvalues(&self, speed_normal: f64) -> Result<Vec<Complex64>, Error> {
        let mut j = self.linear_matrix(speed_normal)?;
        nalgebra::linalg::balancing::balance_parlett_reinsch(&mut j);
        let schur = Schur::try_new(j, f64::EPSILON, SCHUR_MAX_ITERATIONS).ok_or(Error::EigenFailed { speed_normal })?;
        Ok(schur.complex_eigenvalues().iter().map(|e| Complex64::new(e.re, e.im)).collect())
    }

    /// The null vector q of D(λ) (its smallest singular vector), normalised to θ₁ = 1.
    pub fn null_vector(&self, lambda: Complex64, speed_normal: f64) -> Vec<Complex64> {
        null_vector(&self.dynamic_matrix(lambda, speed_normal), self.counts().bending)
    }

    /// The state eigenvector of J for eigenvalue λ from q: X[slots(q)] = [q, λq, q/(λ+ε₁), q/(λ+ε₂)].
    pub fn eigenvector(&self, lambda: Complex64, speed_normal: f64) -> Vec<Complex64> {
        let counts = self.counts();
        let q = self.null_vector(lambda, speed_normal);
        let w = &self.case.aero.wagner;
        let mut x = vec![Complex64::new(0.0, 0.0); counts.state_dim()];
        for (k, &qk) in q.iter().enumerate() {
            let [a, b, c, d] = counts.slots(k);
            x[a] = qk;
            x[b] = lambda * qk;
            x[c] = qk / (lambda + w.eps1);
            x[d] = qk / (lambda + w.eps2);
        }
        x
    }
}

/// The several-mode system at one speed seen from the two coordinates the springs act on
/// (ξ₁, θ₁), for the harmonic balance: the higher modes are linear, so on every harmonic their
/// amplitudes follow from (ξ₁, θ₁) exactly, X_l = −D_ll⁻¹ D_ln X_n, and the balance of the two
/// spring coordinates is that of the Schur complement
///
/// ```text
/// D_red(λ) = D_nn − D_nl D_ll⁻¹ D_ln,   dD_red = dD_nn − dD_nl Y − D_nl D_ll⁻¹ (dD_ln − dD_ll Y),  Y = D_ll⁻¹ D_ln,
/// ```
///
/// with n = {ξ₁, θ₁} and l the other coordinates (a condensation without approximation; for
/// one mode of each D_red = D).
#[derive(Debug, Clone)]
pub struct CondensedSystem {
    projected: Projected,
    structural: crate::galerkin::DofMatrix,
    counts: ModeCounts,
    eps: [f64; 2],
    laws: [crate::restoring::Law; 2],
    cubic: [f64; 2],
    speed_normal: f64,
}

impl CondensedSystem {
    /// The system at normal speed U_n*.
    pub fn new(sys: &ModalSystem, speed_normal: f64) -> Self {
        let case = sys.case();
        let projected = sys.projected(speed_normal);
        Self {
            structural: projected.structural_with_springs(case),
            projected,
            counts: sys.counts(),
            eps: [case.aero.wagner.eps1, case.aero.wagner.eps2],
            laws: case.springs.laws(),
            cubic: [case.springs.gamma_xi, case.springs.gamma_alpha],
            speed_normal,
        }
    }

    /// The amplitudes of every coordinate q (order [ξ₁..ξ_N, θ₁..θ_M]) on harmonic λ = ikω
    /// from those of ξ₁ and θ₁: X_l = −D_ll⁻¹ D_ln X_n.
    pub fn expand(&self, lambda: Complex64, xi1: Complex64, theta1: Complex64) -> Vec<Complex64> {
        let (n, l) = self.split();
        let d = self.full(lambda, false);
        let mut out = vec![Complex64::new(0.0, 0.0); self.counts.dof()];
        out[n[0]] = xi1;
        out[n[1]] = theta1;
        if l.is_empty() {
            return out;
        }
        let dll = DMatrix::from_fn(l.len(), l.len(), |r, c| d[(l[r], l[c])]);
        let rhs = nalgebra::DVector::from_fn(l.len(), |r, _| -(d[(l[r], n[0])] * xi1 + d[(l[r], n[1])] * theta1));
        let nan = Complex64::new(f64::NAN, f64::NAN);
        let xl = dll.lu().solve(&rhs).unwrap_or_else(|| nalgebra::DVector::from_element(l.len(), nan));
        for (k, &q) in l.iter().enumerate() {
            out[q] = xl[k];
        }
        out
    }

    /// (n, l): the places of ξ₁ and θ₁ in q, and the others.
    fn split(&self) -> ([usize; 2], Vec<usize>) {
        let n = [0, self.counts.bending];
        (n, (0..self.counts.dof()).filter(|q| !n.contains(q)).collect())
    }

    /// D(λ) (or dD/dλ with `rate`) of every coordinate.
    fn full(&self, lambda: Complex64, rate: bool) -> DMatrix<Complex64> {
        let d = self.counts.dof();
        let p = &self.projected;
        let one = Complex64::new(1.0, 0.0);
        let (l1, l2) = (one / (lambda + self.eps[0]), one / (lambda + self.eps[1]));
        DMatrix::from_fn(d, d, |r, c| {
            if rate {
                lambda * (2.0 * p.mass[r][c]) + p.damping[r][c] - l1 * l1 * p.lag[0][r][c] - l2 * l2 * p.lag[1][r][c]
            } else {
                lambda * lambda * p.mass[r][c]
                    + lambda * p.damping[r][c]
                    + (p.stiffness[r][c] + self.structural[r][c])
                    + l1 * p.lag[0][r][c]
                    + l2 * p.lag[1][r][c]
            }
        })
    }

    /// D_red and, with `rate`, dD_red/dλ.
    fn condensed(&self, lambda: Complex64, rate: bool) -> [[Complex64; 2]; 2] {
        let (n, l) = self.split();
        let d = self.full(lambda, false);
        let pick = |m: &DMatrix<Complex64>, r: usize, c: usize| m[(r, c)];
        let nan = Complex64::new(f64::NAN, f64::NAN);
        if l.is_empty() {
            let m = if rate { self.full(lambda, true) } else { d };
            return [[pick(&m, n[0], n[0]), pick(&m, n[0], n[1])], [pick(&m, n[1], n[0]), pick(&m, n[1], n[1])]];
        }
        let block = |m: &DMatrix<Complex64>, rows: &[usize], cols: &[usize]| {
            DMatrix::from_fn(rows.len(), cols.len(), |r, c| m[(rows[r], cols[c])])
        };
        let lu = block(&d, &l, &l).lu();
        let dln = block(&d, &l, &n);
        let Some(y) = lu.solve(&dln) else { return [[nan; 2]; 2] };
        let dnl = block(&d, &n, &l);
        let out = if rate {
            let dd = self.full(lambda, true);
            let inner = block(&dd, &l, &n) - block(&dd, &l, &l) * &y;
            let Some(z) = lu.solve(&inner) else { return [[nan; 2]; 2] };
            block(&dd, &n, &n) - block(&dd, &n, &l) * &y - &dnl * z
        } else {
            block(&d, &n, &n) - &dnl * &y
        };
        [[out[(0, 0)], out[(0, 1)]], [out[(1, 0)], out[(1, 1)]]]
    }
}

impl crate::harmonic_balance::Balanced for CondensedSystem {
    fn dynamic_matrix(&self, lambda: Complex64) -> [[Complex64; 2]; 2] {
        self.condensed(lambda, false)
    }
    fn dynamic_matrix_rate(&self, lambda: Complex64) -> [[Complex64; 2]; 2] {
        self.condensed(lambda, true)
    }
    fn laws(&self) -> &[crate::restoring::Law; 2] {
        &self.laws
    }
    fn restoring_gains(&self) -> [f64; 2] {
        // The unit-spring structural stiffness of ξ₁ and θ₁: A11 and B11 for one mode.
        let n = self.counts.bending;
        [self.projected.structural[0][0], self.projected.structural[n][n]]
    }
    fn cubic_stiffness(&self) -> [f64; 2] {
        self.cubic
    }
    fn speed_normal(&self) -> f64 {
        self.speed_normal
    }
}

/// The 4(N + M) Floquet exponents (per unit τ, largest real part first) of a balanced orbit of
/// the several-mode system by Hill's method on the full state ([`crate::floquet::HillSystem`]:
/// J of [`crate::modal::ModalModel`], the springs' tangent of ξ₁ and θ₁ in every acceleration
/// row), with the perturbation harmonics of [`crate::continuation::hill_harmonics`].
pub fn hill_exponents(
    sys: &ModalSystem,
    sol: &crate::harmonic_balance::HarmonicBalance,
) -> Result<Vec<Complex64>, Error> {
    if !sys.case().springs.smooth() {
        return Err(Error::NonSmooth {
            what: "Hill's method",
            instead: "use the monodromy matrix (--floquet monodromy, the default)",
        });
    }
    hill_exponents_with(sys, sol, crate::continuation::hill_harmonics(sol.layout.order()))
}

/// [`hill_exponents`] with perturbation harmonics 0..=`harmonics` (for its convergence).
pub fn hill_exponents_with(
    sys: &ModalSystem,
    sol: &crate::harmonic_balance::HarmonicBalance,
    harmonics: usize,
) -> Result<Vec<Complex64>, Error> {
    if !sys.case().springs.smooth() {
        return Err(Error::NonSmooth {
            what: "Hill's method",
            instead: "use the monodromy matrix (--floquet monodromy, the default)",
        });
    }
    let work = HillOfSeveral {
        case: sys.case(),
        integrals: sys.integrals(),
        speed_normal: sol.speed_normal,
        solution: sol,
        harmonics,
    };
    crate::modal::for_state_dim(sys.counts(), work)
}

/// Hill's exponents of an orbit of the several-mode system with `S` states.
struct HillOfSeveral<'a> {
    case: &'a Case,
    integrals: &'a crate::galerkin::ModePairIntegrals,
    speed_normal: f64,
    solution: &'a crate::harmonic_balance::HarmonicBalance,
    harmonics: usize,
}

impl crate::modal::ForStateDim for HillOfSeveral<'_> {
    type Output = Vec<Complex64>;
    fn with<const S: usize>(self) -> Result<Vec<Complex64>, Error> {
        let m = crate::modal::ModalModel::<S>::with_integrals(self.case, self.integrals, self.speed_normal)?;
        let d = m.counts().dof();
        let j = m.linear_matrix();
        let (gamma, gamma5) = m.spring_constants();
        let map = m.excess_map();
        let cubic: Vec<[f64; 2]> = (0..d).map(|r| [map[r][0] * gamma[0], map[r][1] * gamma[1]]).collect();
        let system = crate::floquet::HillSystem {
            linear: nalgebra::DMatrix::from_fn(S, S, |r, c| j[r][c]),
            rate_rows: &m.rate_rows()[..d],
            cubic: &cubic,
            excess_map: &map[..d],
            gamma5,
        };
        crate::floquet::hill_exponents_of(&system, self.solution, self.harmonics)
    }
}

/// The right singular vector of `d` with the smallest singular value, scaled to 1 at index
/// `theta1` (θ₁'s place in q), or to unit largest entry when θ₁ does not move.
fn null_vector(d: &DMatrix<Complex64>, theta1: usize) -> Vec<Complex64> {
    let svd = d.clone().svd(false, true);
    let (mut best, mut smallest) = (0, f64::INFINITY);
    for (i, &s) in svd.singular_values.iter().enumerate() {
        if s < smallest {
            smallest = s;
            best = i;
        }
    }
    let vt = svd.v_t.expect("the SVD was asked for V");
    let v: Vec<Complex64> = (0..d.ncols()).map(|c| vt[(best, c)].conj()).collect();
    let (mut big, mut scale) = (0.0, v[theta1]);
    if scale.norm() < 1e-12 {
        for &e in &v {
            if e.norm() > big {
                big = e.norm();
                scale = e;
            }
        }
    }
    v.iter().map(|e| e / scale).collect()
}

/// The single-mode places of the state eigenvector (its first eight components, module
/// [`crate::galerkin`]'s layout), for [`Flutter::eigenvector`].
fn leading(x: &[Complex64]) -> [Complex64; 8] {
    let mut out = [Complex64::new(0.0, 0.0); 8];
    out.copy_from_slice(&x[..8]);
    out
}

/// Linear flutter (or divergence) of a case with several modes, with R. T. Jones's lags: the
/// lowest speed at which an eigenvalue of J crosses into the right half plane, located as in
/// [`crate::flutter::flutter_of`] (the same scan and Brent's method). The eigenvector holds
/// the single-mode places of the state (θ₁ = 1).
pub fn flutter(case: &Case, options: &FlutterOptions) -> Result<Flutter, Error> {
    flutter_of(&ModalSystem::new(case)?, options)
}

/// [`flutter`] on a validated system.
pub fn flutter_of(sys: &ModalSystem, options: &FlutterOptions) -> Result<Flutter, Error> {
    let cos = sys.case().cos_sweep();
    let growth = |un: f64| -> Result<f64, Error> { Ok(least_stable(&sys.eigenvalues(un)?).re) };
    let (kind, un, lam) = match crossing(options, cos, growth)? {
        None => {
            let un = options.max_speed * cos;
            (FlutterKind::Stable, un, least_stable(&sys.eigenvalues(un)?))
        }
        Some(un) => {
            let (kind, lam) = kind_of(least_stable(&sys.eigenvalues(un)?));
            (kind, un, lam)
        }
    };
    let lam = if lam.im < 0.0 { lam.conj() } else { lam };
    let speed = un / cos;
    let frequency_ratio = abs(lam.im) * un;
    Ok(Flutter {
        kind,
        speed,
        speed_normal: un,
        frequency_ratio,
        frequency_rad_s: sys.case().frequency_rad_s(frequency_ratio),
        frequency_hz: sys.case().frequency_hz(frequency_ratio),
        eigenvalue: lam,
        eigenvector: leading(&sys.eigenvector(lam, un)),
        velocity_m_s: sys.case().velocity_m_s(speed),
    })
}

/// The case's system with its Wagner coefficients and quasi-steady (ψ₁ = ψ₂ = 0), for the
/// harmonic operator with any lag function: D_C = D_qs − (1 − C(k))/(1 − C_J(k)) (D_qs − D_J)
/// (module [`crate::theodorsen`]).
#[derive(Debug, Clone, Copy)]
pub struct ModalTheodorsen {
    jones: ModalSystem,
    steady: ModalSystem,
}

impl ModalTheodorsen {
    /// Validates the case.
    pub fn new(case: &Case) -> Result<Self, Error> {
        let mut qs = *case;
        qs.aero.wagner.psi1 = 0.0;
        qs.aero.wagner.psi2 = 0.0;
        Ok(Self { jones: ModalSystem::new(case)?, steady: ModalSystem::new(&qs)? })
    }

    /// The system with the case's Jones coefficients.
    pub fn jones(&self) -> &ModalSystem {
        &self.jones
    }

    /// D(ik) at U_n* with the circulatory lag function `c`.
    pub fn dynamic_matrix(&self, k: f64, speed_normal: f64, c: &impl Fn(f64) -> Complex64) -> DMatrix<Complex64> {
        let lambda = Complex64::new(0.0, k);
        let dj = self.jones.dynamic_matrix(lambda, speed_normal);
        let dq = self.steady.dynamic_matrix(lambda, speed_normal);
        let kk = k.max(SMALLEST_K);
        let one = Complex64::new(1.0, 0.0);
        let ratio = (one - c(kk)) / (one - jones(&self.jones.case().aero.wagner, kk));
        &dq - (&dq - dj) * ratio
    }
}

/// Flutter with Theodorsen's function for several modes: the Jones result of [`flutter_of`]
/// when it is divergence or stable, else the zero of det D_T(ik; U_n*) reached by Newton
/// from the Jones flutter point (as [`crate::theodorsen::flutter_theodorsen`]).
pub fn flutter_theodorsen(case: &Case, options: &FlutterOptions) -> Result<Flutter, Error> {
    flutter_with(case, options, &theodorsen)
}

/// [`flutter_theodorsen`] with any lag function `c(k)` (with [`jones`], the eigenvalue
/// problem again, which the tests hold to [`flutter_of`]).
pub fn flutter_with(case: &Case, options: &FlutterOptions, c: &impl Fn(f64) -> Complex64) -> Result<Flutter, Error> {
    let ts = ModalTheodorsen::new(case)?;
    let fj = flutter_of(ts.jones(), options)?;
    flutter_from(&ts, &fj, c)
}

/// [`flutter_theodorsen`] from the case's Jones result.
pub fn flutter_theodorsen_from(case: &Case, jones_result: &Flutter) -> Result<Flutter, Error> {
    flutter_from(&ModalTheodorsen::new(case)?, jones_result, &theodorsen)
}

fn flutter_from(ts: &ModalTheodorsen, fj: &Flutter, c: &impl Fn(f64) -> Complex64) -> Result<Flutter, Error> {
    if fj.kind != FlutterKind::Flutter {
        return Ok(*fj);
    }
    let case = ts.jones().case();
    let det = |k: f64, un: f64| ts.dynamic_matrix(k, un, c).determinant();
    let [k, un] = crate::theodorsen::newton_on_determinant(&det, [fj.eigenvalue.im, fj.speed_normal])?;
    let q = null_vector(&ts.dynamic_matrix(k, un, c), ts.jones().counts().bending);
    let counts = ts.jones().counts();
    let mut eigenvector = [Complex64::new(0.0, 0.0); 8];
    for (i, &qi) in q.iter().enumerate() {
        let slot = counts.slots(i)[0];
        if slot < 8 {
            eigenvector[slot] = qi;
        }
    }
    let speed = un / case.cos_sweep();
    Ok(Flutter {
        kind: FlutterKind::Flutter,
        speed,
        speed_normal: un,
        frequency_ratio: k * un,
        frequency_rad_s: case.frequency_rad_s(k * un),
        frequency_hz: case.frequency_hz(k * un),
        eigenvalue: Complex64::new(0.0, k),
        eigenvector,
        velocity_m_s: case.velocity_m_s(speed),
    })
}

/// Linear flutter of any case with R. T. Jones's lags: the single-mode path
/// ([`crate::flutter::flutter`]) for one mode of each, [`flutter`] for more. Every operation
/// that reports a flutter boundary comes here.
pub fn boundary(case: &Case, options: &FlutterOptions) -> Result<Flutter, Error> {
    if ModeCounts::of(case).single() { crate::flutter::flutter(case, options) } else { flutter(case, options) }
}

/// [`boundary`] with Theodorsen's function.
pub fn boundary_theodorsen(case: &Case, options: &FlutterOptions) -> Result<Flutter, Error> {
    if ModeCounts::of(case).single() {
        crate::theodorsen::flutter_theodorsen(case, options)
    } else {
        flutter_theodorsen(case, options)
    }
}

/// [`boundary_theodorsen`] from the case's Jones boundary.
pub fn boundary_theodorsen_from(case: &Case, jones_result: &Flutter) -> Result<Flutter, Error> {
    if ModeCounts::of(case).single() {
        crate::theodorsen::flutter_theodorsen_from(case, jones_result)
    } else {
        flutter_theodorsen_from(case, jones_result)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Aeroelastic;

    /// With one mode of each the several-mode J is the single-mode J, entry by entry.
    #[test]
    fn one_mode_each_gives_the_single_mode_linear_matrix() {
        for (mut case, sweep) in [(Case::eken_kaya_2015(), 35.0), (Case::lee_1997(), 0.0)] {
            case.wing.sweep_deg = sweep;
            case.section.zeta_alpha = 0.01;
            case.springs.beta_xi = 1.3;
            let m = Aeroelastic::new(&case).unwrap().at_speed_normal(2.2).unwrap().linear_matrix();
            let j = ModalSystem::new(&case).unwrap().linear_matrix(2.2).unwrap();
            for r in 0..8 {
                for c in 0..8 {
                    assert!((m[(r, c)] - j[(r, c)]).abs() <= 1e-13 * (1.0 + m[(r, c)].abs()), "[{r}][{c}]");
                }
            }
        }
    }

    /// The condensed operator: for one mode of each the model's D(λ); for several, singular at
    /// the flutter eigenvalue of J (det D = det D_ll · det D_red), with its rate the derivative.
    #[test]
    fn the_condensed_operator_is_exact() {
        use crate::harmonic_balance::Balanced;
        let mut case = Case::eken_kaya_2015();
        case.wing.sweep_deg = 30.0;
        let lam = Complex64::new(0.01, 0.4);
        let m = Aeroelastic::new(&case).unwrap().at_speed_normal(2.0).unwrap();
        let c = CondensedSystem::new(&ModalSystem::new(&case).unwrap(), 2.0);
        let (a, b) = (m.dynamic_matrix(lam), Balanced::dynamic_matrix(&c, lam));
        for r in 0..2 {
            for k in 0..2 {
                assert!((a[r][k] - b[r][k]).norm() < 1e-13 * (1.0 + a[r][k].norm()));
            }
        }
        for (n, mm) in [(2u8, 2u8), (3, 1), (1, 3)] {
            case.wing.bending_modes = n;
            case.wing.torsion_modes = mm;
            let sys = ModalSystem::new(&case).unwrap();
            let f = flutter_of(&sys, &FlutterOptions::default()).unwrap();
            let c = CondensedSystem::new(&sys, f.speed_normal);
            let det = |l: Complex64| {
                let d = Balanced::dynamic_matrix(&c, l);
                d[0][0] * d[1][1] - d[0][1] * d[1][0]
            };
            let d = Balanced::dynamic_matrix(&c, f.eigenvalue);
            let scale = d[0][0].norm() * d[1][1].norm() + d[0][1].norm() * d[1][0].norm();
            assert!(det(f.eigenvalue).norm() < 1e-9 * scale, "{n}+{mm}: {}", det(f.eigenvalue));
            let h = 1e-6;
            let fd = |r: usize, k: usize| {
                let (p, q) = (Balanced::dynamic_matrix(&c, lam + h), Balanced::dynamic_matrix(&c, lam - h));
                (p[r][k] - q[r][k]) / (2.0 * h)
            };
            let rate = Balanced::dynamic_matrix_rate(&c, lam);
            for r in 0..2 {
                for k in 0..2 {
                    assert!((fd(r, k) - rate[r][k]).norm() < 1e-6 * (1.0 + rate[r][k].norm()), "{n}+{mm} [{r}][{k}]");
                }
            }
        }
    }

    /// D(λ) is singular at the eigenvalues of J, for 2 + 2 and 3 + 1 modes.
    #[test]
    fn the_harmonic_operator_is_singular_at_the_eigenvalues() {
        for (n, m) in [(2, 2), (3, 1), (1, 3)] {
            let mut case = Case::eken_kaya_2015();
            case.wing.sweep_deg = 20.0;
            case.wing.bending_modes = n;
            case.wing.torsion_modes = m;
            let sys = ModalSystem::new(&case).unwrap();
            let ev = sys.eigenvalues(1.7).unwrap();
            assert_eq!(ev.len(), 4 * usize::from(n + m));
            for &l in &ev {
                let d = sys.dynamic_matrix(l, 1.7);
                let s = d.clone().svd(false, false).singular_values;
                let (lo, hi) = (s.min(), s.max());
                assert!(lo <= 1e-9 * hi, "{n}+{m}: λ = {l}: σ_min/σ_max = {}", lo / hi);
            }
        }
    }
}
