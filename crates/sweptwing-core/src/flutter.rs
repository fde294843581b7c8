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

/// Default lowest scan speed U*: far below the flutter speeds of real wings (U*_L ~ 1-10),
/// where every root is damped.
pub const DEFAULT_MIN_SPEED: f64 = 0.05;

/// Default search limit in U*: ten times the flutter speeds of the presets; beyond it a wing is
/// reported stable.
pub const DEFAULT_MAX_SPEED: f64 = 100.0;

/// Default ratio between scan speeds: 2 % steps resolve the hump modes the golden-section look
/// is for (some 350 eigen-solves from 0.05 to 100).
pub const DEFAULT_STEP_RATIO: f64 = 1.02;

/// Default relative tolerance on the crossing speed: ~500 ulp, the accuracy the Schur
/// eigenvalues support.
pub const DEFAULT_REL_TOL: f64 = 1e-13;

/// Most QR sweeps of the 8×8 Schur decomposition: it converges in a few dozen; the limit only
/// stops a stall (reported as [`Error::EigenFailed`]).
pub const SCHUR_MAX_ITERATIONS: usize = 10_000;

/// Most Brent iterations locating the crossing speed (it needs ~40 to 1e-13).
pub const CROSSING_MAX_ITERATIONS: usize = 200;

/// Most Newton iterations polishing an eigenvalue on det D(λ) = 0 (quadratic from the Schur
/// value: two or three).
pub const POLISH_MAX_ITERATIONS: usize = 8;

/// Newton on det D(λ) stops when its step is below this many ulp of |λ|.
pub const POLISH_STEP_ULPS: f64 = 4.0;

/// The polished eigenvalue is kept only within this relative distance of the Schur value;
/// farther, Newton converged to another root.
pub const POLISH_MAX_MOVE: f64 = 1e-6;

/// A critical root with |Im λ| below this relative size is real: the crossing is divergence,
/// not flutter.
pub const DIVERGENCE_IMAG_TOL: f64 = 1e-9;

/// Most golden-section steps at a local maximum of the growth rate (each shrinks the bracket
/// by 0.618: sixty take it to 1e-13 of its width).
pub const GOLDEN_MAX_ITERATIONS: usize = 60;

/// The golden-section search stops when its bracket is below this fraction of the speed.
pub const GOLDEN_REL_TOL: f64 = 1e-10;

impl Default for FlutterOptions {
    fn default() -> Self {
        Self {
            min_speed: DEFAULT_MIN_SPEED,
            max_speed: DEFAULT_MAX_SPEED,
            step_ratio: DEFAULT_STEP_RATIO,
            rel_tol: DEFAULT_REL_TOL,
        }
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
    /// The frequency ω in rad/s when the case is dimensional (it knows ω_α).
    pub frequency_rad_s: Option<f64>,
    /// The frequency ω/(2π) in Hz when the case is dimensional.
    pub frequency_hz: Option<f64>,
}

/// The eight eigenvalues of J at a model's speed, per unit τ.
pub fn eigenvalues(model: &Model) -> Result<[Complex64; 8], Error> {
    let j = model.linear_matrix();
    let schur = Schur::try_new(j, f64::EPSILON, SCHUR_MAX_ITERATIONS)
        .ok_or(Error::EigenFailed { speed_normal: model.speed_normal() })?;
    let ev = schur.complex_eigenvalues();
    let mut out = [Complex64::new(0.0, 0.0); 8];
    for (o, e) in out.iter_mut().zip(ev.iter()) {
        *o = Complex64::new(e.re, e.im);
    }
    Ok(out)
}

/// The eigenvalue with the largest real part (of any spectrum: one mode of each or several).
pub(crate) fn least_stable(ev: &[Complex64]) -> Complex64 {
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
    for _ in 0..POLISH_MAX_ITERATIONS {
        let (f, df) = det_and_derivative(model, l);
        if df.norm() == 0.0 {
            break;
        }
        let step = f / df;
        if !(step.re.is_finite() && step.im.is_finite()) {
            break;
        }
        l -= step;
        if step.norm() <= POLISH_STEP_ULPS * f64::EPSILON * l.norm() {
            break;
        }
    }
    // Keep the Schur value if Newton wandered off to a different root.
    if (l - guess).norm() <= POLISH_MAX_MOVE * (1.0 + guess.norm()) { l } else { guess }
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
    let growth = |un: f64| -> Result<f64, Error> { Ok(least_stable(&eigenvalues(&sys.at_speed_normal(un)?)?).re) };
    let Some(root) = crossing(options, sys.case().cos_sweep(), growth)? else {
        let model = sys.at_speed_normal(options.max_speed * sys.case().cos_sweep())?;
        let lam = least_stable(&eigenvalues(&model)?);
        return Ok(result(sys, &model, FlutterKind::Stable, lam));
    };
    let model = sys.at_speed_normal(root)?;
    let ev = eigenvalues(&model)?;
    let lam = polish_eigenvalue(&model, least_stable(&ev));
    let (kind, lam) = kind_of(lam);
    Ok(result(sys, &model, kind, lam))
}

/// Flutter or divergence by the critical root's frequency ([`DIVERGENCE_IMAG_TOL`]); a
/// divergence root is made real.
pub(crate) fn kind_of(lam: Complex64) -> (FlutterKind, Complex64) {
    if abs(lam.im) > DIVERGENCE_IMAG_TOL * (1.0 + lam.norm()) {
        (FlutterKind::Flutter, lam)
    } else {
        (FlutterKind::Divergence, Complex64::new(lam.re, 0.0))
    }
}

/// The lowest normal speed U_n* at which `growth` (the largest real part of the eigenvalues
/// at U_n*) reaches zero, scanning U* from `min_speed` to `max_speed` (U_n* = U* · `cos`)
/// geometrically with a golden-section look at every local maximum, then Brent's method to
/// `rel_tol`; `None` when the system is stable up to `max_speed`. The options are checked
/// here.
pub(crate) fn crossing(
    options: &FlutterOptions,
    cos: f64,
    growth: impl Fn(f64) -> Result<f64, Error>,
) -> Result<Option<f64>, Error> {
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
        return Ok(None);
    };
    Ok(Some(brent(growth, a, b, ga, gb, o.rel_tol * b, CROSSING_MAX_ITERATIONS)?.unwrap_or(b)))
}

fn result(sys: &Aeroelastic, model: &Model, kind: FlutterKind, lam: Complex64) -> Flutter {
    let un = model.speed_normal();
    let speed = un / sys.case().cos_sweep();
    let frequency_ratio = abs(lam.im) * un;
    Flutter {
        kind,
        speed,
        speed_normal: un,
        frequency_ratio,
        eigenvalue: if lam.im < 0.0 { lam.conj() } else { lam },
        eigenvector: eigenvector(model, if lam.im < 0.0 { lam.conj() } else { lam }),
        velocity_m_s: sys.case().velocity_m_s(speed),
        frequency_rad_s: sys.case().frequency_rad_s(frequency_ratio),
        frequency_hz: sys.case().frequency_hz(frequency_ratio),
    }
}

/// Golden-section search for the maximum of `f` on [a, b]; returns (x, f(x)).
fn golden_max(f: &impl Fn(f64) -> Result<f64, Error>, mut a: f64, mut b: f64) -> Result<(f64, f64), Error> {
    let r = 0.5 * (sqrt(5.0) - 1.0);
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c)?, f(d)?);
    for _ in 0..GOLDEN_MAX_ITERATIONS {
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
        if b - a < GOLDEN_REL_TOL * b {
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
    let mut out = [Complex64::new(0.0, 0.0); 8];
    let ambiguity = match_roots_into(predicted, new, &mut out);
    (out, ambiguity)
}

/// [`match_roots`] for spectra of any size up to [`crate::galerkin::MAX_STATE`] (several
/// modes): `new` permuted into `out` in the predicted order; returns the ambiguity. The three
/// slices have one length.
pub fn match_roots_into(predicted: &[Complex64], new: &[Complex64], out: &mut [Complex64]) -> f64 {
    const CAP: usize = crate::galerkin::MAX_STATE;
    let n = predicted.len().min(new.len()).min(out.len()).min(CAP);
    let mut used_p = [false; CAP];
    let mut used_n = [false; CAP];
    let mut ambiguity: f64 = 0.0;
    for _ in 0..n {
        let mut best = (f64::INFINITY, 0, 0);
        for (i, p) in predicted[..n].iter().enumerate() {
            if used_p[i] {
                continue;
            }
            for (k, c) in new[..n].iter().enumerate() {
                if !used_n[k] {
                    let d = (p - c).norm();
                    if d < best.0 {
                        best = (d, i, k);
                    }
                }
            }
        }
        let (d, i, k) = best;
        // Next-best free candidate for predicted root i.
        let mut second = f64::INFINITY;
        for (kk, c) in new[..n].iter().enumerate() {
            if !used_n[kk] && kk != k {
                second = second.min((predicted[i] - c).norm());
            }
        }
        if second.is_finite() && second > 0.0 {
            ambiguity = ambiguity.max(d / second);
        }
        used_p[i] = true;
        used_n[k] = true;
        out[i] = new[k];
    }
    ambiguity
}

/// Ambiguity of a root match (see [`match_roots`]) above which a V-g step is retried at half
/// the size: every root must lie at most half as far from its prediction as from the
/// next-nearest candidate, so that the nearest candidate is its continuation.
pub const VG_AMBIGUITY: f64 = 0.5;

/// Most halvings of a V-g step below the interval between two requested speeds: the smallest
/// step is 2⁻³⁰ (~1e-9) of the interval. There the linear prediction errs by ~(step)², at rounding
/// level, so a match that is still ambiguous is a genuine coalescence of two roots (a double
/// root), across which either assignment is continuous: it is accepted.
pub const VG_MAX_HALVINGS: i32 = 30;

/// Largest V-g step relative to the speed: the eigenvalues per unit τ of the structural modes
/// vary as 1/U*, so a linear prediction over a step h errs by about 2(h/U*)² of their size
/// (1/8 at a quarter), well inside half the distance to their complex conjugates.
pub const VG_MAX_RELATIVE_STEP: f64 = 0.25;

/// Most eigen-solves spent between two requested speeds. Crossing a coalescence of roots costs
/// about 2·[`VG_MAX_HALVINGS`] solves, so this allows some thirty of them; once it is spent, the
/// interval's remaining steps take the best match found (the nearest candidates) instead of
/// retrying, and count as unresolved.
pub const VG_MAX_SOLVES_PER_INTERVAL: usize = 1000;

/// Most eigen-solves of a whole V-g analysis beyond one per requested speed (about a second of
/// 8×8 Schur decompositions); once spent, every remaining step takes its best match.
pub const VG_MAX_SOLVES: usize = 100_000;

#[cfg(feature = "std")]
mod vg_table {
    use super::*;
    use crate::control::Control;
    use std::vec::Vec;

    /// The tracked roots at one speed of a V-g / V-f analysis.
    #[derive(Debug, Clone, PartialEq)]
    pub struct VgPoint {
        /// Free-stream speed U*.
        pub speed: f64,
        /// Every root (eight for one mode of each, 4(N + M) for several), in a fixed order along
        /// the speed range.
        pub roots: Vec<Root>,
    }

    /// A V-g analysis with the work it took.
    #[derive(Debug, Clone, PartialEq)]
    pub struct VgTable {
        /// One point per requested speed, in the order given.
        pub points: Vec<VgPoint>,
        /// Eigenvalue problems solved (requested and intermediate speeds).
        pub eigen_solves: usize,
        /// Steps whose match was still ambiguous when taken: at coalescences of roots (where
        /// either order is continuous) or once [`VG_MAX_SOLVES_PER_INTERVAL`] or
        /// [`VG_MAX_SOLVES`] was spent.
        pub unresolved: usize,
    }

    /// Damping and frequency of every root at the given free-stream speeds (ascending or
    /// descending, > 0), each root followed by continuity: between two requested speeds the
    /// roots are predicted linearly from the two previous points and matched greedily to the
    /// nearest new ones; an ambiguous match (above [`VG_AMBIGUITY`]) is retried at half the
    /// step, and after each accepted match the step doubles again (up to the remaining
    /// interval and [`VG_MAX_RELATIVE_STEP`] of the speed).
    pub fn vg(case: &Case, speeds: &[f64]) -> Result<Vec<VgPoint>, Error> {
        Ok(vg_tracked(case, speeds, &Control::NONE)?.points)
    }

    /// [`vg`] with its work counted, under a [`Control`] (polled at every eigen-solve; a stop
    /// returns [`Error::Interrupted`]).
    /// With several modes ([`crate::galerkin`]) the spectrum is that of
    /// [`crate::multimode::ModalSystem`].
    pub fn vg_tracked(case: &Case, speeds: &[f64], control: &Control<'_>) -> Result<VgTable, Error> {
        let several = !crate::galerkin::ModeCounts::of(case).single();
        let (single, modal) = if several {
            (None, Some(crate::multimode::ModalSystem::new(case)?))
        } else {
            (Some(Aeroelastic::new(case)?), None)
        };
        crate::sweep::check_points(speeds.len() as f64, "give fewer speeds")?;
        for &s in speeds {
            if !(s.is_finite() && s > 0.0) {
                return Err(Error::InvalidArgument { name: "speeds", value: s, allowed: "every speed must be > 0" });
            }
        }
        let cos = case.cos_sweep();
        let at = |u: f64| -> Result<Vec<Complex64>, Error> {
            if control.stopped() {
                return Err(Error::Interrupted);
            }
            match (&single, &modal) {
                (Some(sys), _) => Ok(eigenvalues(&sys.at_speed(u)?)?.to_vec()),
                (_, Some(m)) => m.eigenvalues(Speed::free_speed(u)? * cos),
                _ => unreachable!("one of the two systems is built"),
            }
        };
        let (tracked, eigen_solves, unresolved) = track(speeds, at)?;
        let points = tracked
            .into_iter()
            .map(|(speed, roots)| VgPoint {
                speed,
                roots: roots.into_iter().map(|l| Root::new(l, speed * cos)).collect(),
            })
            .collect();
        Ok(VgTable { points, eigen_solves, unresolved })
    }

    /// The roots at every requested speed, the eigen-solves spent and the steps left unresolved.
    pub(super) type Tracked = (Vec<(f64, Vec<Complex64>)>, usize, usize);

    /// The tracking of [`vg`] on any spectrum `at(u)` (of one size at every speed): the roots at
    /// every requested speed, the eigen-solves spent and the steps taken unresolved.
    pub(super) fn track(
        speeds: &[f64],
        mut at: impl FnMut(f64) -> Result<Vec<Complex64>, Error>,
    ) -> Result<Tracked, Error> {
        let mut out = Vec::with_capacity(speeds.len());
        let Some(&first) = speeds.first() else { return Ok((out, 0, 0)) };
        let mut cur = sort_for_start(at(first)?);
        let mut solves = 1;
        let mut unresolved = 0;
        let budget = speeds.len().saturating_add(VG_MAX_SOLVES);
        let mut history: Option<(f64, Vec<Complex64>)> = None;
        let mut u_cur = first;
        out.push((first, cur.clone()));
        for &target in &speeds[1..] {
            let span = target - u_cur;
            // The smallest step: 2^-30 of the interval, and never below rounding of the speed.
            let min_step = (libm::ldexp(abs(span), -VG_MAX_HALVINGS)).max(4.0 * f64::EPSILON * abs(target));
            let mut step = span;
            let mut here = 0;
            while u_cur != target {
                let remaining = target - u_cur;
                let limit = abs(step).min(VG_MAX_RELATIVE_STEP * abs(u_cur)).max(min_step);
                let (h, u_next) = if abs(remaining) <= limit {
                    (remaining, target)
                } else {
                    let h = libm::copysign(limit, span);
                    (h, u_cur + h)
                };
                let predicted: Vec<Complex64> = match &history {
                    Some((u_prev, prev)) if *u_prev != u_cur => {
                        let t = (u_next - u_cur) / (u_cur - u_prev);
                        cur.iter().zip(prev).map(|(c, p)| c + (c - p) * t).collect()
                    }
                    _ => cur.clone(),
                };
                let new = at(u_next)?;
                let mut matched = vec![Complex64::new(0.0, 0.0); new.len()];
                let amb = match_roots_into(&predicted, &new, &mut matched);
                solves += 1;
                here += 1;
                if amb > VG_AMBIGUITY {
                    let may_retry = 0.5 * abs(h) >= min_step && here < VG_MAX_SOLVES_PER_INTERVAL && solves < budget;
                    if may_retry {
                        step = 0.5 * h;
                        continue;
                    }
                    unresolved += 1;
                }
                history = Some((u_cur, core::mem::replace(&mut cur, matched)));
                u_cur = u_next;
                step = 2.0 * h;
            }
            out.push((target, cur.clone()));
        }
        Ok((out, solves, unresolved))
    }

    /// A stable starting order: by frequency, then real part.
    fn sort_for_start(mut ev: Vec<Complex64>) -> Vec<Complex64> {
        ev.sort_by(|a, b| b.im.total_cmp(&a.im).then(b.re.total_cmp(&a.re)));
        ev
    }
}
#[cfg(feature = "std")]
pub use vg_table::{VgPoint, VgTable, vg, vg_tracked};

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

    /// A spectrum with no continuity at all: eight pseudo-random roots per speed, so that every
    /// match is ambiguous at every step size.
    #[cfg(feature = "std")]
    fn scrambled(u: f64) -> Result<std::vec::Vec<Complex64>, Error> {
        let mut z = u.to_bits();
        Ok((0..8)
            .map(|_| {
                let mut next = || {
                    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
                    let mut x = z;
                    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
                    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
                    (x ^ (x >> 31)) as f64 / u64::MAX as f64
                };
                Complex64::new(next(), next())
            })
            .collect())
    }

    #[cfg(feature = "std")]
    #[test]
    fn vg_tracking_of_a_hopeless_spectrum_stops_at_the_interval_cap() {
        let speeds = [1.0, 1.1, 1.2];
        let (points, solves, unresolved) = vg_table::track(&speeds, scrambled).unwrap();
        assert_eq!(points.iter().map(|p| p.0).collect::<std::vec::Vec<_>>(), speeds);
        // Each interval spends its cap, then climbs back to the interval by doubling.
        let per_interval = VG_MAX_SOLVES_PER_INTERVAL + VG_MAX_HALVINGS as usize + 1;
        assert!(solves > 2 * VG_MAX_SOLVES_PER_INTERVAL, "{solves} solves");
        assert!(solves <= 1 + 2 * per_interval, "{solves} solves");
        assert!(unresolved > 0);
    }

    #[cfg(feature = "std")]
    #[test]
    fn vg_tracking_of_a_hopeless_spectrum_stops_at_the_overall_cap() {
        let speeds: std::vec::Vec<f64> = (0..150).map(|i| 1.0 + 0.01 * i as f64).collect();
        let (points, solves, _) = vg_table::track(&speeds, scrambled).unwrap();
        assert_eq!(points.len(), speeds.len());
        let n = speeds.len();
        // Without the overall cap the intervals would spend ~149 000 solves.
        assert!(solves >= VG_MAX_SOLVES, "{solves} solves");
        assert!(solves <= n + VG_MAX_SOLVES + (n - 1) * (VG_MAX_HALVINGS as usize + 1), "{solves} solves");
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

/// Largest free-stream speed U* = U/(b ω_α) a run accepts: wings flutter at U* of a few to a
/// few tens in incompressible flow (b ω_α is tens of m/s), so 10⁴ is far beyond any flow the
/// model describes; past it the reduced-time scaling (τ per unit t grows as U*) overflows the
/// run's rest and period estimates.
pub const MAX_FREE_SPEED: f64 = 1e4;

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
            Speed::Free(u) => Ok((Self::free_speed(u)?, None)),
            Speed::Ratio(r) => {
                Self::check_ratio(r)?;
                let f = flutter_of(sys, &FlutterOptions::default())?;
                Ok((Self::ratio_speed(r, &f)?, Some(f)))
            }
        }
    }

    /// A free-stream U* as given: finite, within 0 < U* ≤ [`MAX_FREE_SPEED`].
    pub fn free_speed(u: f64) -> Result<f64, Error> {
        if !(u.is_finite() && u > 0.0 && u <= MAX_FREE_SPEED) {
            return Err(Error::InvalidArgument {
                name: "speed",
                value: u,
                allowed: "must be within 0 < speed <= 1e4 (U* = U/(b omega_alpha))",
            });
        }
        Ok(u)
    }

    /// A speed ratio as given: finite and > 0.
    pub fn check_ratio(r: f64) -> Result<(), Error> {
        if !(r.is_finite() && r > 0.0) {
            return Err(Error::InvalidArgument {
                name: "speed_ratio",
                value: r,
                allowed: "must be a finite number > 0",
            });
        }
        Ok(())
    }

    /// U* = r U*_L for the linear boundary `f`: [`Error::NoFlutter`] when the case has none,
    /// and refused above [`MAX_FREE_SPEED`].
    pub fn ratio_speed(r: f64, f: &Flutter) -> Result<f64, Error> {
        if f.kind == FlutterKind::Stable {
            return Err(Error::NoFlutter { up_to: f.speed });
        }
        if r * f.speed > MAX_FREE_SPEED {
            return Err(Error::InvalidArgument {
                name: "speed_ratio",
                value: r,
                allowed: "gives a speed above U* = 1e4 (U/(b omega_alpha)), beyond any flow the model describes",
            });
        }
        Ok(r * f.speed)
    }
}
