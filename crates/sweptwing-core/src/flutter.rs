//! Linear flutter and divergence (MODEL.md §4): the lowest speed at which an eigenvalue of
//! J(U_n*) crosses into the right half plane, and the roots' damping and frequency against
//! speed (V-g / V-f data) with the roots tracked by continuity.
//!
//! The crossing is bracketed by a geometric scan in speed (with a golden-section look at every
//! local maximum of the growth rate, so a "hump" mode that dips into the right half plane between
//! scan points is not missed) and then located by Brent's method on the real part of the
//! critical eigenvalue, to `rel_tol` in speed. The critical eigenvalue is polished by Newton's
//! method on det D(λ) = 0 (see [`Model::dynamic_matrix`]), which also gives the eigenvector.

use crate::Case;
use crate::error::Error;
use crate::math::{abs, brent, sqrt};
use crate::model::{Aeroelastic, Model};
use nalgebra::Schur;
use num_complex::Complex64;

/// What happens at the critical speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum FlutterKind {
    /// A complex pair crosses the imaginary axis (Hopf point): dynamic instability.
    Flutter,
    /// A real eigenvalue crosses zero: static divergence.
    Divergence,
    /// No crossing up to the search limit: the wing is stable up to `speed`.
    Stable,
}

impl FlutterKind {
    /// The name users see: `flutter`, `divergence`, `stable`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Flutter => "flutter",
            Self::Divergence => "divergence",
            Self::Stable => "stable",
        }
    }
}

/// Search settings of [`flutter`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlutterOptions {
    /// Lowest free-stream speed U* scanned (> 0).
    pub min_speed: f64,
    /// Search limit in U*: no crossing below it is reported as [`FlutterKind::Stable`].
    pub max_speed: f64,
    /// Ratio between successive scan speeds (> 1).
    pub step_ratio: f64,
    /// Relative tolerance on the crossing speed.
    pub rel_tol: f64,
}

impl Default for FlutterOptions {
    fn default() -> Self {
        Self { min_speed: 0.05, max_speed: 100.0, step_ratio: 1.02, rel_tol: 1e-13 }
    }
}

/// The linear stability boundary of a case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flutter {
    /// Flutter, divergence, or stable up to the search limit.
    pub kind: FlutterKind,
    /// Free-stream speed U* = U/(b ω_α) at the crossing (the search limit when stable).
    pub speed: f64,
    /// Normal speed U_n* = U* cos Λ.
    pub speed_normal: f64,
    /// ω/ω_α = Im λ · U_n* of the critical root (0 for divergence).
    pub frequency_ratio: f64,
    /// The critical eigenvalue λ per unit τ (the least stable one at the limit when stable).
    pub eigenvalue: Complex64,
    /// Its eigenvector [ξ, ξ′, θ, θ′, w1..w4], normalised to θ = 1.
    pub eigenvector: [Complex64; 8],
    /// The speed in m/s when the case has a reference b ω_α.
    pub velocity_m_s: Option<f64>,
}

/// The eight eigenvalues of J at a model's speed, per unit τ.
pub fn eigenvalues(model: &Model) -> Result<[Complex64; 8], Error> {
    let j = model.linear_matrix();
    let schur =
        Schur::try_new(j, f64::EPSILON, 10_000).ok_or(Error::EigenFailed { speed_normal: model.speed_normal() })?;
    let ev = schur.complex_eigenvalues();
    let mut out = [Complex64::new(0.0, 0.0); 8];
    for (o, e) in out.iter_mut().zip(ev.iter()) {
        *o = Complex64::new(e.re, e.im);
    }
    Ok(out)
}

/// The eigenvalue with the largest real part.
fn least_stable(ev: &[Complex64; 8]) -> Complex64 {
    let mut best = ev[0];
    for &e in &ev[1..] {
        // Among a conjugate pair, report the one with positive frequency.
        if e.re > best.re || (e.re == best.re && e.im > best.im) {
            best = e;
        }
    }
    best
}

/// det D(λ) and its derivative, for Newton's method on the characteristic equation.
fn det_and_derivative(model: &Model, lambda: Complex64) -> (Complex64, Complex64) {
    let d = model.dynamic_matrix(lambda);
    let r = model.dynamic_matrix_rate(lambda);
    let det = d[0][0] * d[1][1] - d[0][1] * d[1][0];
    let ddet = r[0][0] * d[1][1] + d[0][0] * r[1][1] - r[0][1] * d[1][0] - d[0][1] * r[1][0];
    (det, ddet)
}

/// Polishes an eigenvalue of J by Newton's method on det D(λ) = 0.
pub fn polish_eigenvalue(model: &Model, guess: Complex64) -> Complex64 {
    let mut l = guess;
    for _ in 0..8 {
        let (f, df) = det_and_derivative(model, l);
        if df.norm() == 0.0 {
            break;
        }
        let step = f / df;
        if !(step.re.is_finite() && step.im.is_finite()) {
            break;
        }
        l -= step;
        if step.norm() <= 4.0 * f64::EPSILON * l.norm() {
            break;
        }
    }
    // Keep the Schur value if Newton wandered off to a different root.
    if (l - guess).norm() <= 1e-6 * (1.0 + guess.norm()) { l } else { guess }
}

/// The eigenvector of J for eigenvalue λ, normalised to θ = 1, from the null vector of D(λ):
/// X = [ξ, λξ, θ, λθ, θ/(λ+ε₁), θ/(λ+ε₂), ξ/(λ+ε₁), ξ/(λ+ε₂)].
pub fn eigenvector(model: &Model, lambda: Complex64) -> [Complex64; 8] {
    let d = model.dynamic_matrix(lambda);
    // Take ξ/θ from the better-conditioned row.
    let xi = if d[0][0].norm() >= d[1][0].norm() { -d[0][1] / d[0][0] } else { -d[1][1] / d[1][0] };
    let th = Complex64::new(1.0, 0.0);
    let [e1, e2] = model.lag_rates();
    [xi, lambda * xi, th, lambda * th, th / (lambda + e1), th / (lambda + e2), xi / (lambda + e1), xi / (lambda + e2)]
}

/// The linear flutter (or divergence) point of a case.
pub fn flutter(case: &Case, options: &FlutterOptions) -> Result<Flutter, Error> {
    let sys = Aeroelastic::new(case)?;
    flutter_of(&sys, options)
}

/// [`flutter`] on an already validated system.
pub fn flutter_of(sys: &Aeroelastic, options: &FlutterOptions) -> Result<Flutter, Error> {
    let o = options;
    if !(o.min_speed.is_finite() && o.min_speed > 0.0) {
        return Err(Error::InvalidArgument { name: "min_speed", value: o.min_speed, allowed: "must be > 0" });
    }
    if !(o.max_speed.is_finite() && o.max_speed > o.min_speed) {
        return Err(Error::InvalidArgument { name: "max_speed", value: o.max_speed, allowed: "must exceed min_speed" });
    }
    if !(o.step_ratio.is_finite() && o.step_ratio > 1.0) {
        return Err(Error::InvalidArgument { name: "step_ratio", value: o.step_ratio, allowed: "must be > 1" });
    }
    if !(o.rel_tol.is_finite() && o.rel_tol > 0.0) {
        return Err(Error::InvalidArgument { name: "rel_tol", value: o.rel_tol, allowed: "must be > 0" });
    }
    let cos = sys.case().cos_sweep();
    let growth = |un: f64| -> Result<f64, Error> { Ok(least_stable(&eigenvalues(&sys.at_speed_normal(un)?)?).re) };

    let un_max = o.max_speed * cos;
    let mut u0 = o.min_speed * cos;
    let mut g0 = growth(u0)?;
    if g0 >= 0.0 {
        return Err(Error::InvalidArgument {
            name: "min_speed",
            value: o.min_speed,
            allowed: "the wing is already unstable at the lowest speed scanned; lower min_speed",
        });
    }
    // Scan with a window of three points to catch local maxima of the growth rate.
    let mut prev: Option<(f64, f64)> = None;
    let mut bracket = None;
    while u0 < un_max {
        let u1 = (u0 * o.step_ratio).min(un_max);
        let g1 = growth(u1)?;
        if g1 >= 0.0 {
            bracket = Some((u0, g0, u1, g1));
            break;
        }
        // A local maximum of the growth rate below zero: look closer for a hump mode.
        if let Some((um, gm)) = prev
            && g0 > gm
            && g0 >= g1
        {
            let (up, gp) = golden_max(&growth, um, u1)?;
            if gp >= 0.0 {
                bracket = Some((um, gm, up, gp));
                break;
            }
        }
        prev = Some((u0, g0));
        u0 = u1;
        g0 = g1;
    }

    let Some((a, ga, b, gb)) = bracket else {
        let model = sys.at_speed_normal(un_max)?;
        let lam = least_stable(&eigenvalues(&model)?);
        return Ok(result(sys, &model, FlutterKind::Stable, lam));
    };
    let root = brent(growth, a, b, ga, gb, o.rel_tol * b, 200)?.unwrap_or(b);
    let model = sys.at_speed_normal(root)?;
    let ev = eigenvalues(&model)?;
    let lam = polish_eigenvalue(&model, least_stable(&ev));
    let kind = if abs(lam.im) > 1e-9 * (1.0 + lam.norm()) { FlutterKind::Flutter } else { FlutterKind::Divergence };
    let lam = if kind == FlutterKind::Divergence { Complex64::new(lam.re, 0.0) } else { lam };
    Ok(result(sys, &model, kind, lam))
}

fn result(sys: &Aeroelastic, model: &Model, kind: FlutterKind, lam: Complex64) -> Flutter {
    let un = model.speed_normal();
    let speed = un / sys.case().cos_sweep();
    Flutter {
        kind,
        speed,
        speed_normal: un,
        frequency_ratio: abs(lam.im) * un,
        eigenvalue: if lam.im < 0.0 { lam.conj() } else { lam },
        eigenvector: eigenvector(model, if lam.im < 0.0 { lam.conj() } else { lam }),
        velocity_m_s: sys.case().velocity_m_s(speed),
    }
}

/// Golden-section search for the maximum of `f` on [a, b]; returns (x, f(x)).
fn golden_max(f: &impl Fn(f64) -> Result<f64, Error>, mut a: f64, mut b: f64) -> Result<(f64, f64), Error> {
    let r = 0.5 * (sqrt(5.0) - 1.0);
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c)?, f(d)?);
    for _ in 0..60 {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d)?;
        }
        if fc >= 0.0 {
            return Ok((c, fc));
        }
        if fd >= 0.0 {
            return Ok((d, fd));
        }
        if b - a < 1e-10 * b {
            break;
        }
    }
    Ok(if fc > fd { (c, fc) } else { (d, fd) })
}

/// One tracked root of the V-g / V-f analysis at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// Eigenvalue λ per unit τ.
    pub eigenvalue: Complex64,
    /// Growth rate σ/ω_α = Re λ · U_n* (positive is unstable).
    pub growth_rate: f64,
    /// Damping ratio ζ = −Re λ / |λ|.
    pub damping_ratio: f64,
    /// ω/ω_α = Im λ · U_n*.
    pub frequency_ratio: f64,
}

impl Root {
    /// The root's figures at normal speed `speed_normal`.
    pub fn new(eigenvalue: Complex64, speed_normal: f64) -> Self {
        let n = eigenvalue.norm();
        Self {
            eigenvalue,
            growth_rate: eigenvalue.re * speed_normal,
            damping_ratio: if n > 0.0 { -eigenvalue.re / n } else { 0.0 },
            frequency_ratio: eigenvalue.im * speed_normal,
        }
    }
}

/// Matches the roots `new` to the `predicted` ones by greedy smallest-distance assignment
/// (each pair taken in order of distance). Returns `new` permuted into the predicted order and
/// the ambiguity of the match: the largest ratio, over the assignments, of the chosen distance
/// to the next-best free candidate (near 0: clear; near 1: ambiguous, take a smaller step).
pub fn match_roots(predicted: &[Complex64; 8], new: &[Complex64; 8]) -> ([Complex64; 8], f64) {
    let mut used_p = [false; 8];
    let mut used_n = [false; 8];
    let mut out = [Complex64::new(0.0, 0.0); 8];
    let mut ambiguity: f64 = 0.0;
    for _ in 0..8 {
        let mut best = (f64::INFINITY, 0, 0);
        for (i, p) in predicted.iter().enumerate() {
            if used_p[i] {
                continue;
            }
            for (k, n) in new.iter().enumerate() {
                if !used_n[k] {
                    let d = (p - n).norm();
                    if d < best.0 {
                        best = (d, i, k);
                    }
                }
            }
        }
        let (d, i, k) = best;
        // Next-best free candidate for predicted root i.
        let mut second = f64::INFINITY;
        for (kk, n) in new.iter().enumerate() {
            if !used_n[kk] && kk != k {
                second = second.min((predicted[i] - n).norm());
            }
        }
        if second.is_finite() && second > 0.0 {
            ambiguity = ambiguity.max(d / second);
        }
        used_p[i] = true;
        used_n[k] = true;
        out[i] = new[k];
    }
    (out, ambiguity)
}

#[cfg(feature = "std")]
mod vg_table {
    use super::*;
    use std::vec::Vec;

    /// The tracked roots at one speed of a V-g / V-f analysis.
    #[derive(Debug, Clone, PartialEq)]
    pub struct VgPoint {
        /// Free-stream speed U*.
        pub speed: f64,
        /// The eight roots, in a fixed order along the speed range.
        pub roots: [Root; 8],
    }

    /// Damping and frequency of every root at the given free-stream speeds (ascending or
    /// descending, > 0), each root followed by continuity: between two requested speeds the
    /// step is halved until every root's match is unambiguous (linear prediction from the two
    /// previous points, greedy nearest assignment).
    pub fn vg(case: &Case, speeds: &[f64]) -> Result<Vec<VgPoint>, Error> {
        let sys = Aeroelastic::new(case)?;
        for &s in speeds {
            if !(s.is_finite() && s > 0.0) {
                return Err(Error::InvalidArgument { name: "speeds", value: s, allowed: "every speed must be > 0" });
            }
        }
        let cos = case.cos_sweep();
        let at = |u: f64| -> Result<[Complex64; 8], Error> { eigenvalues(&sys.at_speed(u)?) };
        let mut out = Vec::with_capacity(speeds.len());
        let Some(&first) = speeds.first() else { return Ok(out) };
        let mut cur = sort_for_start(at(first)?);
        let mut history: Option<(f64, [Complex64; 8])> = None;
        let mut u_cur = first;
        out.push(VgPoint { speed: first, roots: cur.map(|l| Root::new(l, first * cos)) });
        for &target in &speeds[1..] {
            let mut step = target - u_cur;
            let mut depth = 0;
            while u_cur != target {
                let u_next = if (target - u_cur).abs() <= step.abs() { target } else { u_cur + step };
                let predicted = match history {
                    Some((u_prev, prev)) if u_prev != u_cur => {
                        let t = (u_next - u_cur) / (u_cur - u_prev);
                        core::array::from_fn(|i| cur[i] + (cur[i] - prev[i]) * t)
                    }
                    _ => cur,
                };
                let (matched, amb) = match_roots(&predicted, &at(u_next)?);
                if amb > 0.5 && depth < 30 {
                    step *= 0.5;
                    depth += 1;
                    continue;
                }
                history = Some((u_cur, cur));
                cur = matched;
                u_cur = u_next;
            }
            out.push(VgPoint { speed: target, roots: cur.map(|l| Root::new(l, target * cos)) });
        }
        Ok(out)
    }

    /// A stable starting order: by frequency, then real part.
    fn sort_for_start(mut ev: [Complex64; 8]) -> [Complex64; 8] {
        ev.sort_by(|a, b| b.im.total_cmp(&a.im).then(b.re.total_cmp(&a.re)));
        ev
    }
}
#[cfg(feature = "std")]
pub use vg_table::{VgPoint, vg};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;
    use nalgebra::SVector;

    #[test]
    fn eigenvector_satisfies_j() {
        let mut case = Case::eken_kaya_2015();
        case.wing.sweep_deg = 45.0;
        let sys = Aeroelastic::new(&case).unwrap();
        let m = sys.at_speed(4.0).unwrap();
        let j = m.linear_matrix();
        for l in eigenvalues(&m).unwrap() {
            let lam = polish_eigenvalue(&m, l);
            let v = eigenvector(&m, lam);
            let jc = j.map(|x| Complex64::new(x, 0.0));
            let vv = SVector::<Complex64, 8>::from(v);
            let r = jc * vv - vv * lam;
            assert!(r.norm() < 1e-9 * vv.norm() * (1.0 + lam.norm()), "λ = {lam}: residual {}", r.norm());
        }
    }

    #[test]
    fn polished_eigenvalue_is_a_root_of_the_determinant() {
        let sys = Aeroelastic::new(&Case::lee_1997()).unwrap();
        let m = sys.at_speed(5.0).unwrap();
        for l in eigenvalues(&m).unwrap() {
            let p = polish_eigenvalue(&m, l);
            assert!((p - l).norm() < 1e-9 * (1.0 + l.norm()));
        }
    }
}

/// A speed as users give it: free-stream U* = U/(b ω_α), or a ratio U*/U*_L to the case's
/// linear flutter (or divergence) speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Speed {
    /// Free-stream U*.
    Free(f64),
    /// U*/U*_L.
    Ratio(f64),
}

impl Speed {
    /// The free-stream U* for a system, and the linear boundary when a ratio needed it.
    pub fn resolve(&self, sys: &Aeroelastic) -> Result<(f64, Option<Flutter>), Error> {
        match *self {
            Speed::Free(u) => {
                if !(u.is_finite() && u > 0.0) {
                    return Err(Error::InvalidArgument {
                        name: "speed",
                        value: u,
                        allowed: "must be a finite number > 0",
                    });
                }
                Ok((u, None))
            }
            Speed::Ratio(r) => {
                if !(r.is_finite() && r > 0.0) {
                    return Err(Error::InvalidArgument {
                        name: "speed_ratio",
                        value: r,
                        allowed: "must be a finite number > 0",
                    });
                }
                let f = flutter_of(sys, &FlutterOptions::default())?;
                if f.kind == FlutterKind::Stable {
                    return Err(Error::NoFlutter { up_to: f.speed });
                }
                Ok((r * f.speed, Some(f)))
            }
        }
    }
}
