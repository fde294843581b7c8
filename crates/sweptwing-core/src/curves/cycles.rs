//! Curves of limit-cycle bifurcations in (p, U*), on the harmonic balance.
//!
//! Unknowns z = (u, U*, s): the balance unknowns u of [`crate::harmonic_balance`] (ω among
//! them, the phase fixed by b₁^θ = 0), the free-stream speed and the parameter scaled to
//! [0, 1]. Equations: the balance R(u; U*, p) = 0 and one test function g that vanishes on the
//! curve:
//!
//! - **fold**: g from the bordered system [J b; cᵀ 0][v; g] = [0; 1] with J = ∂R/∂u. J is
//!   singular exactly at a fold of the branch in speed, and the bordered g is a regular
//!   function there (Govaerts, *Numerical Methods for Bifurcations of Dynamical Equilibria*,
//!   2000, §3.3; the minimally augmented systems of MatCont).
//! - **symmetry-breaking branch point**: the orbit is symmetric, x(φ + π) = −x(φ), so it is
//!   solved on the odd harmonics; the all-harmonic linearisation about it splits into an odd
//!   block (∂R_odd/∂u) and an even block J_E (constant and even harmonics, which break the
//!   symmetry). A Floquet multiplier +1 with a symmetry-breaking eigenfunction is exactly a
//!   singular J_E; g is the bordered test of J_E.
//! - **period doubling, Neimark–Sacker**: g = Re σ, σ the leading Floquet exponent other than
//!   the phase mode, by the monodromy matrix along the balanced orbit.
//!
//! The borders b, c are the left and right singular vectors of the smallest singular value at
//! the start, then the last point's null vectors w, v (so g stays well scaled along the curve).

use super::Family;
use super::arclength::{System, difference_jacobian};
use crate::continuation::HILL_EXTRA_HARMONICS;
use crate::error::Error;
use crate::harmonic_balance::{
    Balanced, HarmonicBalance, HarmonicSet, Layout, MAX_UNKNOWNS, jacobian, residual, unpack,
};
use nalgebra::{DMatrix, DVector};
use std::cell::RefCell;
use std::vec::Vec;

/// The test function a limit-cycle curve holds at zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Test {
    /// ∂R/∂u singular.
    Fold,
    /// The even block of the all-harmonic linearisation about a symmetric orbit singular.
    Symmetry,
    /// The leading Floquet exponent on the imaginary axis.
    Floquet,
}

/// The tests that are bordered: of which matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Bordered {
    /// ∂R/∂u.
    Fold,
    /// The even block J_E.
    Symmetry,
}

impl Test {
    fn bordered(self) -> Option<Bordered> {
        match self {
            Test::Fold => Some(Bordered::Fold),
            Test::Symmetry => Some(Bordered::Symmetry),
            Test::Floquet => None,
        }
    }
}

/// Borders of a bordered test function.
#[derive(Debug, Clone)]
struct Borders {
    b: DVector<f64>,
    c: DVector<f64>,
}

/// g, v and w of the bordered systems [J b; cᵀ 0][v; g] = [0; 1], [Jᵀ c; bᵀ 0][w; g] = [0; 1].
fn bordered(j: &DMatrix<f64>, borders: &Borders) -> Option<(f64, DVector<f64>, DVector<f64>)> {
    let k = j.nrows();
    let mut m = DMatrix::zeros(k + 1, k + 1);
    m.view_mut((0, 0), (k, k)).copy_from(j);
    m.view_mut((0, k), (k, 1)).copy_from(&borders.b);
    m.view_mut((k, 0), (1, k)).copy_from(&borders.c.transpose());
    let lu = m.clone().lu();
    let mut e = DVector::zeros(k + 1);
    e[k] = 1.0;
    let x = lu.solve(&e)?;
    let y = m.transpose().lu().solve(&e)?;
    Some((x[k], x.rows(0, k).into_owned(), y.rows(0, k).into_owned()))
}

/// Borders from the singular vectors of J's smallest singular value.
fn initial_borders(j: &DMatrix<f64>) -> Borders {
    let svd = j.clone().svd(true, true);
    let (u, vt) = (svd.u.expect("asked for U"), svd.v_t.expect("asked for Vᵀ"));
    let i = svd.singular_values.imin();
    Borders { b: u.column(i).into_owned(), c: vt.row(i).transpose() }
}

/// Slots of the even harmonics (the constant included) in the all-harmonic layout.
pub(crate) fn even_slots(all: &Layout) -> Vec<usize> {
    let mut s = Vec::new();
    for k in (0..=all.order()).step_by(2) {
        for dof in 0..2 {
            s.push(all.slot(dof, k, false));
            if k > 0 {
                s.push(all.slot(dof, k, true));
            }
        }
    }
    s
}

/// The odd-harmonic unknowns `u` (layout `odd`) placed in the all-harmonic layout `all`.
pub(crate) fn embed_odd(odd: &Layout, all: &Layout, u: &[f64]) -> [f64; MAX_UNKNOWNS] {
    let (f, omega) = unpack(odd, u);
    let mut v = [0.0; MAX_UNKNOWNS];
    crate::harmonic_balance::pack(all, &f, omega, &mut v[..all.unknowns()]);
    v
}

/// The highest harmonic of the perturbations in `even_block`: the orbit's M plus
/// [`HILL_EXTRA_HARMONICS`], as in Hill's method. A perturbation of an orbit with harmonics up to
/// M needs a few more to resolve the multiplier: at 30° (3-D slope, H = 9, a 91° orbit) the
/// branch point moves by 6e-3 in U/U_L from M to M + 4, and by 2e-5 from M + 4 to M + 8.
pub fn perturbation_order(odd: &Layout) -> usize {
    (odd.order() + HILL_EXTRA_HARMONICS).min(crate::harmonic_balance::MAX_ORDER)
}

/// J_E: the even block of the all-harmonic Jacobian about the symmetric orbit `u` (odd layout),
/// the perturbation's even harmonics up to [`perturbation_order`] (the orbit's harmonics above
/// its own M are zero).
pub(crate) fn even_block<B: Balanced + ?Sized>(model: &B, odd: &Layout, u: &[f64]) -> Result<DMatrix<f64>, Error> {
    let all = Layout::new(HarmonicSet::All, perturbation_order(odd))?;
    let v = embed_odd(odd, &all, u);
    let mut jac = std::boxed::Box::new([[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS]);
    jacobian(model, &all, &v[..all.unknowns()], &mut jac);
    let e = even_slots(&all);
    Ok(DMatrix::from_fn(e.len(), e.len(), |r, c| jac[e[r]][e[c]]))
}

/// ∂R/∂u at `u`.
fn balance_jacobian<B: Balanced + ?Sized>(model: &B, layout: &Layout, u: &[f64]) -> DMatrix<f64> {
    let n = layout.unknowns();
    let mut jac = std::boxed::Box::new([[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS]);
    jacobian(model, layout, u, &mut jac);
    DMatrix::from_fn(n, n, |r, c| jac[r][c])
}

/// A limit-cycle curve's augmented system.
pub(crate) struct CycleSystem<'a> {
    pub family: &'a Family,
    pub layout: Layout,
    pub test: Test,
    borders: RefCell<Option<Borders>>,
    floquet_row: RefCell<Option<(Vec<f64>, DVector<f64>)>>,
    floquet_steps: core::cell::Cell<Option<usize>>,
}

impl<'a> CycleSystem<'a> {
    pub fn new(family: &'a Family, layout: Layout, test: Test) -> Self {
        Self {
            family,
            layout,
            test,
            borders: RefCell::new(None),
            floquet_row: RefCell::new(None),
            floquet_steps: core::cell::Cell::new(None),
        }
    }

    /// The orbit of z.
    pub fn orbit(&self, z: &[f64]) -> Result<HarmonicBalance, Error> {
        let n = self.layout.unknowns();
        let model = self.family.model(z[n + 1], z[n])?;
        let (fourier, omega) = unpack(&self.layout, &z[..n]);
        Ok(HarmonicBalance {
            layout: self.layout,
            fourier,
            omega,
            speed_normal: model.speed_normal(),
            residual: 0.0,
            iterations: 0,
        })
    }

    /// The matrix a bordered test is taken of.
    fn tested(&self, z: &[f64], kind: Bordered) -> Result<DMatrix<f64>, Error> {
        let n = self.layout.unknowns();
        let model = self.family.model(z[n + 1], z[n])?;
        match kind {
            Bordered::Fold => Ok(balance_jacobian(&model, &self.layout, &z[..n])),
            Bordered::Symmetry => even_block(&model, &self.layout, &z[..n]),
        }
    }

    /// wᵀ T(z; e): the residual whose derivative in e is the tested matrix, along the direction
    /// e, dotted with w. For a fold T = R(u + e), for the branch point the even rows of the
    /// all-harmonic residual about the symmetric orbit with the even perturbation e.
    fn projected(&self, z: &[f64], e: &DVector<f64>, w: &DVector<f64>, kind: Bordered) -> Result<f64, Error> {
        let n = self.layout.unknowns();
        let model = self.family.model(z[n + 1], z[n])?;
        let mut r = [0.0; MAX_UNKNOWNS];
        match kind {
            Bordered::Fold => {
                let mut u = [0.0; MAX_UNKNOWNS];
                for i in 0..n {
                    u[i] = z[i] + e[i];
                }
                residual(&model, &self.layout, &u[..n], &mut r[..n]);
                Ok((0..n).map(|i| w[i] * r[i]).sum())
            }
            Bordered::Symmetry => {
                let all = Layout::new(HarmonicSet::All, perturbation_order(&self.layout))?;
                let mut v = embed_odd(&self.layout, &all, &z[..n]);
                let slots = even_slots(&all);
                for (k, &i) in slots.iter().enumerate() {
                    v[i] += e[k];
                }
                residual(&model, &all, &v[..all.unknowns()], &mut r[..all.unknowns()]);
                Ok(slots.iter().enumerate().map(|(k, &i)| w[k] * r[i]).sum())
            }
        }
    }

    /// ∂g/∂z of a bordered test, g_z = −wᵀ (∂J/∂z) v (Govaerts 2000, §3.3), with wᵀ J(z) v a
    /// central difference of [`Self::projected`] along v, itself differenced in each z_j: four
    /// cheap residuals per unknown instead of a Jacobian.
    fn bordered_gradient(&self, z: &[f64], kind: Bordered) -> Result<DVector<f64>, Error> {
        let j = self.tested(z, kind)?;
        let (v, w) = {
            let mut borders = self.borders.borrow_mut();
            let b = borders.get_or_insert_with(|| initial_borders(&j));
            let (_, v, w) = bordered(&j, b).ok_or(Error::NoConvergence {
                what: "curve test function (singular bordered system)",
                iterations: 1,
                residual: f64::NAN,
            })?;
            (v, w)
        };
        let size = v.amax();
        let e = &v * (MIXED_STEP / size);
        let me = -&e;
        let mut zz = z.to_vec();
        let mut grad = DVector::zeros(z.len());
        for c in 0..z.len() {
            let h = MIXED_STEP * z[c].abs().max(1.0);
            zz[c] = z[c] + h;
            let plus = self.projected(&zz, &e, &w, kind)? - self.projected(&zz, &me, &w, kind)?;
            zz[c] = z[c] - h;
            let minus = self.projected(&zz, &e, &w, kind)? - self.projected(&zz, &me, &w, kind)?;
            zz[c] = z[c];
            grad[c] = -(plus - minus) / (4.0 * h * MIXED_STEP) * size;
        }
        Ok(grad)
    }

    /// ∂g/∂z of the Floquet test by forward differences, kept for the corrector's iterations
    /// while z stays within [`FLOQUET_ROW_REUSE`] of where it was taken (each entry costs a
    /// monodromy matrix).
    fn floquet_gradient(&self, z: &[f64]) -> Result<DVector<f64>, Error> {
        if let Some((at, row)) = self.floquet_row.borrow().as_ref() {
            let far = at.iter().zip(z).fold(0.0, |m: f64, (a, b)| m.max((a - b).abs()));
            if far <= FLOQUET_ROW_REUSE {
                return Ok(row.clone());
            }
        }
        let g0 = self.test_value(z)?;
        let mut zz = z.to_vec();
        let mut grad = DVector::zeros(z.len());
        for c in 0..z.len() {
            let h = FLOQUET_STEP * z[c].abs().max(1.0);
            zz[c] = z[c] + h;
            grad[c] = (self.test_value(&zz)? - g0) / h;
            zz[c] = z[c];
        }
        *self.floquet_row.borrow_mut() = Some((z.to_vec(), grad.clone()));
        Ok(grad)
    }

    /// The test function g at z.
    pub fn test_value(&self, z: &[f64]) -> Result<f64, Error> {
        let Some(kind) = self.test.bordered() else {
            let n = self.layout.unknowns();
            let at = self.family.model(z[n + 1], z[n])?;
            // One step count for the whole curve (twice the rule's at its first point), so that
            // g is a smooth function of z: the rule's count jumps as the orbit changes.
            let orbit = self.orbit(z)?;
            if let super::Wing::Several(m) = self.family.system(z[n + 1])? {
                // Several modes: the several-mode monodromy matrix, with the same fixed count.
                let steps = match self.floquet_steps.get() {
                    Some(s) => s,
                    None => {
                        let s = FLOQUET_STEP_MARGIN * crate::floquet::monodromy_steps_of_several(&m, &orbit, 1.0)?;
                        self.floquet_steps.set(Some(s));
                        s
                    }
                };
                let exponents = crate::floquet::monodromy_exponents_with_steps(&m, &orbit, steps)?;
                return Ok(crate::floquet::leading_real_part(&exponents));
            }
            let model = at.one().ok_or(Error::NoConvergence {
                what: "curve test function (no single-mode model)",
                iterations: 0,
                residual: f64::NAN,
            })?;
            let steps = match self.floquet_steps.get() {
                Some(s) => s,
                None => {
                    let s = FLOQUET_STEP_MARGIN * crate::floquet::monodromy_steps(model, &orbit, 1.0)?;
                    self.floquet_steps.set(Some(s));
                    s
                }
            };
            let phi = crate::floquet::monodromy(model, &orbit, steps)?;
            let period = 2.0 * core::f64::consts::PI / orbit.omega;
            let exponents = crate::floquet::multipliers(&phi)?.map(|mu| mu.ln() / period);
            return Ok(crate::floquet::leading_real_part(&exponents));
        };
        let j = self.tested(z, kind)?;
        let mut borders = self.borders.borrow_mut();
        let b = borders.get_or_insert_with(|| initial_borders(&j));
        bordered(&j, b).map(|(g, _, _)| g).ok_or(Error::NoConvergence {
            what: "curve test function (singular bordered system)",
            iterations: 1,
            residual: f64::NAN,
        })
    }
}

impl System for CycleSystem<'_> {
    fn unknowns(&self) -> usize {
        self.layout.unknowns() + 2
    }

    fn residual(&self, z: &[f64], r: &mut [f64]) -> Result<(), Error> {
        let n = self.layout.unknowns();
        let model = self.family.model(z[n + 1], z[n])?;
        residual(&model, &self.layout, &z[..n], &mut r[..n]);
        r[n] = self.test_value(z)?;
        Ok(())
    }

    /// ∂R/∂u analytic; ∂R/∂(U*, s) and the test function's row by central differences.
    fn jacobian(&self, z: &[f64], j: &mut DMatrix<f64>) -> Result<(), Error> {
        let n = self.layout.unknowns();
        let model = self.family.model(z[n + 1], z[n])?;
        let ju = balance_jacobian(&model, &self.layout, &z[..n]);
        j.view_mut((0, 0), (n, n)).copy_from(&ju);
        difference_jacobian(&Rows { sys: self }, z, j, n..n + 2)?;
        let row = match self.test.bordered() {
            Some(kind) => self.bordered_gradient(z, kind)?,
            None => self.floquet_gradient(z)?,
        };
        j.view_mut((n, 0), (1, n + 2)).copy_from(&row.transpose());
        Ok(())
    }

    fn tolerance(&self) -> f64 {
        match self.test {
            Test::Floquet => FLOQUET_CORRECTOR_TOL,
            _ => crate::continuation::CORRECTOR_STEP_TOL,
        }
    }

    fn accepted(&mut self, z: &[f64]) -> Result<(), Error> {
        let Some(kind) = self.test.bordered() else { return Ok(()) };
        let j = self.tested(z, kind)?;
        let mut borders = self.borders.borrow_mut();
        let b = borders.get_or_insert_with(|| initial_borders(&j));
        if let Some((_, v, w)) = bordered(&j, b) {
            let (nv, nw) = (v.norm(), w.norm());
            if nv > 0.0 && nw > 0.0 && nv.is_finite() && nw.is_finite() {
                *b = Borders { b: w / nw, c: v / nv };
            }
        }
        Ok(())
    }
}

/// The balance rows of a cycle system alone (its test row left 0), for differencing them in
/// the speed and the parameter.
struct Rows<'s, 'a> {
    sys: &'s CycleSystem<'a>,
}

impl System for Rows<'_, '_> {
    fn unknowns(&self) -> usize {
        self.sys.unknowns()
    }
    fn residual(&self, z: &[f64], r: &mut [f64]) -> Result<(), Error> {
        let n = self.sys.layout.unknowns();
        let model = self.sys.family.model(z[n + 1], z[n])?;
        residual(&model, &self.sys.layout, &z[..n], &mut r[..n]);
        r[n] = 0.0;
        Ok(())
    }
}

/// A Floquet-test curve integrates the monodromy matrix with this many times the step rule's
/// count at its first point ([`crate::floquet::monodromy_steps`]), fixed along the curve.
pub const FLOQUET_STEP_MARGIN: usize = 2;

/// Step of the forward differences of the Floquet test: the monodromy matrix's exponents are
/// accurate to ~1e-10, so a step of 1e-4 keeps their rounding in the gradient near 1e-6 while
/// its truncation (∝ h) stays below 1e-4 relative; enough for the corrector.
pub const FLOQUET_STEP: f64 = 1e-4;

/// The corrector's tolerance on a Floquet-test curve: the test function, an exponent of the
/// monodromy matrix, is smooth only to its integration error, far above rounding.
pub const FLOQUET_CORRECTOR_TOL: f64 = 1e-8;

/// Step of the mixed second differences of `CycleSystem::bordered_gradient`, in the direction
/// and in each unknown: about ε^¼, which balances truncation (∝ h²) against rounding (∝ ε/h²).
pub const MIXED_STEP: f64 = 1e-4;

/// The Floquet test's gradient is reused while the unknowns move less than this (a chord
/// Newton for that row: the corrector's steps within one arclength step are far smaller).
pub const FLOQUET_ROW_REUSE: f64 = 1e-3;
