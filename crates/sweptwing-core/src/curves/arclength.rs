//! Pseudo-arclength continuation of the solution curve of F(z) = 0, F: ℝᴺ → ℝᴺ⁻¹.
//!
//! Each step predicts z + Δs t along the unit tangent t and corrects by Newton on
//!
//! ```text
//! F(z) = 0,   t·(z − z_pred) = 0,
//! ```
//!
//! the tangent solving [∂F/∂z; t_oldᵀ] t = [0; 1]. The step grows after a fast corrector,
//! shrinks after a slow one and is halved after a failure (or a tangent that turned by more than
//! [`MIN_TANGENT_COSINE`]), as in [`crate::continuation`]. The unknown `param` (a curve's
//! parameter, scaled to [0, 1] over its range, or a branch's speed) ends the walk where it
//! leaves its bounds: the last point is then solved with it fixed on the bound.

use super::CurveEnd;
use crate::continuation::{
    CORRECTOR_MAX_ITERATIONS, CORRECTOR_STEP_TOL, FAST_CORRECTOR_ITERATIONS, MIN_TANGENT_COSINE,
    SLOW_CORRECTOR_ITERATIONS, STEP_GROWTH, STEP_SHRINK,
};
use crate::control::Control;
use crate::error::Error;
use nalgebra::{DMatrix, DVector};
use std::vec::Vec;

/// Relative step of the central differences of [`System::jacobian`]'s default: about the cube
/// root of the machine epsilon, which balances truncation (∝ h²) against rounding (∝ ε/h).
pub const DIFFERENCE_STEP: f64 = 6e-6;

/// A system F(z) = 0 of N − 1 equations in N unknowns whose solutions form a curve.
pub(crate) trait System {
    /// N.
    fn unknowns(&self) -> usize;
    /// F(z) into `r` (N − 1 entries).
    fn residual(&self, z: &[f64], r: &mut [f64]) -> Result<(), Error>;
    /// ∂F/∂z into `j` ((N − 1) × N); central differences unless overridden.
    fn jacobian(&self, z: &[f64], j: &mut DMatrix<f64>) -> Result<(), Error> {
        difference_jacobian(self, z, j, 0..self.unknowns())
    }
    /// The corrector's convergence test: its Newton step below this fraction of the size of z.
    fn tolerance(&self) -> f64 {
        CORRECTOR_STEP_TOL
    }
    /// Called with each accepted point (to update the borders of a bordered test function).
    fn accepted(&mut self, _z: &[f64]) -> Result<(), Error> {
        Ok(())
    }
}

/// Columns `cols` of ∂F/∂z by central differences with steps [`DIFFERENCE_STEP`] · max(|z_j|, 1).
pub(crate) fn difference_jacobian<S: System + ?Sized>(
    sys: &S,
    z: &[f64],
    j: &mut DMatrix<f64>,
    cols: core::ops::Range<usize>,
) -> Result<(), Error> {
    let m = sys.unknowns() - 1;
    let (mut rp, mut rm) = (std::vec![0.0; m], std::vec![0.0; m]);
    let mut zz = z.to_vec();
    for c in cols {
        let h = DIFFERENCE_STEP * z[c].abs().max(1.0);
        zz[c] = z[c] + h;
        sys.residual(&zz, &mut rp)?;
        zz[c] = z[c] - h;
        sys.residual(&zz, &mut rm)?;
        zz[c] = z[c];
        for i in 0..m {
            j[(i, c)] = (rp[i] - rm[i]) / (2.0 * h);
        }
    }
    Ok(())
}

fn no_convergence(what: &'static str, iterations: usize, residual: f64) -> Error {
    Error::NoConvergence { what, iterations, residual }
}

/// Newton on F(z) = 0, c·z = value from `z`; returns the iterations used.
pub(crate) fn correct<S: System + ?Sized>(
    sys: &S,
    z: &mut DVector<f64>,
    c: &DVector<f64>,
    value: f64,
) -> Result<usize, Error> {
    let n = sys.unknowns();
    let mut r = std::vec![0.0; n - 1];
    let mut jac = DMatrix::zeros(n, n);
    let mut worst = f64::NAN;
    for it in 1..=CORRECTOR_MAX_ITERATIONS {
        sys.residual(z.as_slice(), &mut r)?;
        worst = r.iter().fold(0.0, |m: f64, x| m.max(x.abs()));
        sys.jacobian(z.as_slice(), &mut jac)?;
        jac.row_mut(n - 1).copy_from(&c.transpose());
        let mut rhs = DVector::from_iterator(n, r.iter().map(|x| -x).chain([value - c.dot(z)]));
        if !jac.clone().lu().solve_mut(&mut rhs) {
            return Err(no_convergence("curve corrector (singular Jacobian)", it, worst));
        }
        *z += &rhs;
        if !z.iter().all(|v| v.is_finite()) {
            break;
        }
        if rhs.amax() <= sys.tolerance() * (1.0 + z.amax()) {
            return Ok(it);
        }
    }
    Err(no_convergence("curve corrector", CORRECTOR_MAX_ITERATIONS, worst))
}

/// The unit tangent at z, oriented along `previous`.
pub(crate) fn tangent<S: System + ?Sized>(
    sys: &S,
    z: &DVector<f64>,
    previous: &DVector<f64>,
) -> Result<DVector<f64>, Error> {
    let n = sys.unknowns();
    let mut jac = DMatrix::zeros(n, n);
    sys.jacobian(z.as_slice(), &mut jac)?;
    jac.row_mut(n - 1).copy_from(&previous.transpose());
    let mut t = DVector::zeros(n);
    t[n - 1] = 1.0;
    if !jac.lu().solve_mut(&mut t) {
        return Err(no_convergence("curve tangent (singular Jacobian)", 1, f64::NAN));
    }
    let s = t.norm();
    Ok(t / s)
}

/// Steps of a walk along a curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Steps {
    /// First arclength step.
    pub first: f64,
    /// Largest step.
    pub max: f64,
    /// Smallest step before the walk gives up.
    pub min: f64,
    /// Most points.
    pub max_points: usize,
}

/// Solves the curve at the parameter value `at` from the point `z` (tangent `t`) nearby.
fn land<S: System + ?Sized>(
    sys: &S,
    z: &DVector<f64>,
    t: &DVector<f64>,
    param: usize,
    at: f64,
) -> Result<DVector<f64>, Error> {
    let mut e = DVector::zeros(sys.unknowns());
    e[param] = 1.0;
    let mut zl = z + t * ((at - z[param]) / t[param]);
    correct(sys, &mut zl, &e, at)?;
    Ok(zl)
}

/// Where a walk may go: the parameter's index among the unknowns and the bounds it is confined
/// to, the steps, and the parameter values where a point is solved exactly when a step passes
/// them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Route<'l> {
    pub param: usize,
    pub bounds: (f64, f64),
    pub steps: Steps,
    pub landmarks: &'l [f64],
}

/// A walk's points (the start first) and why it stopped.
pub(crate) struct Walk {
    pub points: Vec<DVector<f64>>,
    pub end: CurveEnd,
}

/// Walks from the solution `z0` along `t0` (any vector with a component along the curve) on
/// `route`. `domain` says after each accepted point whether the curve left its domain (and
/// why). A stop returns [`Error::Interrupted`].
pub(crate) fn walk<S: System + ?Sized>(
    sys: &mut S,
    z0: &DVector<f64>,
    t0: &DVector<f64>,
    route: &Route<'_>,
    mut domain: impl FnMut(&DVector<f64>) -> Option<CurveEnd>,
    control: &Control<'_>,
) -> Result<Walk, Error> {
    let (param, steps) = (route.param, &route.steps);
    let mut t = tangent(&*sys, z0, t0)?;
    let mut z = z0.clone();
    let mut points = std::vec![z.clone()];
    let mut ds = steps.first;
    let end = loop {
        if control.stopped() {
            return Err(Error::Interrupted);
        }
        if points.len() >= steps.max_points {
            break CurveEnd::MaxPoints;
        }
        let zp = &z + &t * ds;
        let mut zn = zp.clone();
        let step = correct(&*sys, &mut zn, &t, t.dot(&zp)).and_then(|it| {
            let tn = tangent(&*sys, &zn, &t)?;
            if tn.dot(&t) < MIN_TANGENT_COSINE {
                return Err(no_convergence("curve step", it, f64::NAN));
            }
            Ok((it, tn))
        });
        let Ok((it, tn)) = step else {
            ds *= 0.5;
            if ds < steps.min {
                break CurveEnd::StepTooSmall;
            }
            continue;
        };
        // Past an end of the range: land on it.
        let (lo, hi) = route.bounds;
        let out = zn[param] < lo || zn[param] > hi;
        let (a, b) = (z[param], zn[param].clamp(lo, hi));
        for &l in route.landmarks {
            if ((a < l && l < b) || (b < l && l < a))
                && let Ok(zl) = land(&*sys, &z, &t, param, l)
            {
                sys.accepted(zl.as_slice())?;
                points.push(zl);
            }
        }
        if out {
            // Start from the point inside, moved along the tangent onto the bound.
            let bound = if zn[param] < lo { lo } else { hi };
            if let Ok(zl) = land(&*sys, &z, &t, param, bound) {
                sys.accepted(zl.as_slice())?;
                points.push(zl);
            }
            break CurveEnd::Range;
        }
        sys.accepted(zn.as_slice())?;
        points.push(zn.clone());
        if let Some(end) = domain(&zn) {
            break end;
        }
        z = zn;
        t = tn;
        ds = if it <= FAST_CORRECTOR_ITERATIONS {
            (ds * STEP_GROWTH).min(steps.max)
        } else if it >= SLOW_CORRECTOR_ITERATIONS {
            ds * STEP_SHRINK
        } else {
            ds
        };
    };
    Ok(Walk { points, end })
}
