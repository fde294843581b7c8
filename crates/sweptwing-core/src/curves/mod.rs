//! Bifurcation curves in two parameters: a case field p (the sweep angle, a stiffness, ...) and
//! the free-stream speed U*, each continued by pseudo-arclength on an augmented system that
//! states its defining condition.
//!
//! | curve | unknowns | defining condition |
//! |---|---|---|
//! | Hopf (flutter boundary) | (Re v, Im v, ω, U*, p) | det D(iω; U*, p) = 0, D the 2×2 dynamic matrix with the lags eliminated |
//! | fold of LCOs | (u, U*, p) | R(u) = 0, and the bordered test g of ∂R/∂u is 0 |
//! | symmetry-breaking branch point | (u_odd, U*, p) | R_odd(u) = 0, and the bordered test of the even-harmonic block of the all-harmonic Jacobian is 0 |
//! | period doubling, Neimark–Sacker | (u, U*, p) | R(u) = 0, and the leading Floquet exponent's real part is 0 |
//!
//! Along the Hopf curve the first Lyapunov coefficient l₁ gives the criticality, and its sign
//! changes locate the Bautin (generalised Hopf) points.
//!
//! Several modes: the balance is the condensed one on ξ₁, θ₁ (exact for the linear higher
//! modes, [`crate::multimode::CondensedSystem`]), D its 2 × 2 D_red, l₁ is taken on the
//! 4(N + M)-state right-hand side ([`hopf::lyapunov_several`]), and the Floquet test is the
//! several-mode monodromy matrix ([`crate::floquet::several`]).

mod arclength;
pub mod cycles;
pub mod hopf;

use crate::case::Case;
use crate::continuation::{BranchOptions, Label, TURNED_BACK_RATIO};
use crate::control::Control;
use crate::error::Error;
use crate::fields::Field;
use crate::flutter::{FlutterKind, FlutterOptions, flutter_of};
use crate::harmonic_balance::{Balanced, HarmonicSet, Layout, PITCH, pack};
use crate::model::{Aeroelastic, Model};
use arclength::{Route, Steps, System, Walk, correct, walk};
use cycles::{CycleSystem, Test};
use nalgebra::DVector;
use num_complex::Complex64;
use std::cell::RefCell;
use std::vec::Vec;

/// Which bifurcation a curve continues.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CurveKind {
    /// The lowest Hopf curve: the linear flutter boundary.
    Hopf,
    /// Folds (saddle-nodes) of limit cycles.
    Fold,
    /// The symmetry-breaking branch point of the symmetric LCO (a multiplier +1, its null
    /// vector in the even harmonics).
    BranchPoint,
    /// A Floquet multiplier at −1.
    PeriodDoubling,
    /// A complex pair of multipliers on the unit circle.
    NeimarkSacker,
}

impl CurveKind {
    /// The name users see.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Hopf => "hopf",
            Self::Fold => "fold",
            Self::BranchPoint => "branch-point",
            Self::PeriodDoubling => "period-doubling",
            Self::NeimarkSacker => "neimark-sacker",
        }
    }
}

/// A special point on a curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CurveLabel {
    /// The point the curve was started from (a bifurcation of a one-parameter branch).
    Seed,
    /// Generalised Hopf: the first Lyapunov coefficient changes sign on the Hopf curve.
    Bautin,
    /// The curve turns back in p.
    Turn,
    /// An end of the curve (the row's curve end says why).
    End,
}

impl CurveLabel {
    /// The name users see.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Seed => "seed",
            Self::Bautin => "bautin",
            Self::Turn => "turn",
            Self::End => "end",
        }
    }
}

/// Why one end of a curve stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CurveEnd {
    /// Reached an end of the parameter range.
    Range,
    /// Left the speed range (U/U_L outside its bounds).
    Speed,
    /// The limit cycle shrank to zero amplitude (the curve met the Hopf curve).
    Amplitude,
    /// The step fell below its minimum (the corrector kept failing).
    StepTooSmall,
    /// Point limit.
    MaxPoints,
    /// Another mode's flutter speed fell below this Hopf curve's: it is no longer the lowest.
    Superseded,
    /// The asymmetric orbits merged into the symmetric one (the curve met the branch-point
    /// curve).
    Symmetric,
}

impl CurveEnd {
    /// The name users see.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Range => "range",
            Self::Speed => "speed",
            Self::Amplitude => "amplitude",
            Self::StepTooSmall => "step-too-small",
            Self::MaxPoints => "max-points",
            Self::Superseded => "superseded",
            Self::Symmetric => "symmetric",
        }
    }

    /// The label of the end row of a curve that stopped for this reason.
    pub fn label(&self) -> &'static str {
        match self {
            Self::Range => "end-range",
            Self::Speed => "end-speed",
            Self::Amplitude => "end-amplitude",
            Self::StepTooSmall => "end-step-too-small",
            Self::MaxPoints => "end-max-points",
            Self::Superseded => "end-superseded",
            Self::Symmetric => "end-symmetric",
        }
    }
}

/// One point of a curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// The parameter's value.
    pub value: f64,
    /// U/U_L(p): the speed over the linear flutter speed at this p.
    pub speed_ratio: f64,
    /// Free-stream U*.
    pub speed: f64,
    /// ω/ω_α of the oscillation (the flutter frequency on the Hopf curve).
    pub frequency_ratio: f64,
    /// Half the peak-to-peak of θ, degrees (0 on the Hopf curve).
    pub amplitude_deg: f64,
    /// Mean of θ, degrees.
    pub mean_deg: f64,
    /// First Lyapunov coefficient l₁ (Hopf curve only), per τ per rad² of pitch.
    pub lyapunov: Option<f64>,
    /// A special point.
    pub label: Option<CurveLabel>,
}

/// A continued curve: its points in arclength order, and why each end stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// What it continues.
    pub kind: CurveKind,
    /// Points in arclength order.
    pub points: Vec<CurvePoint>,
    /// Why the start and the end of the list stopped.
    pub ends: [CurveEnd; 2],
}

/// Settings of [`curves`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveOptions {
    /// Highest harmonic H of the limit-cycle curves (all harmonics for the branch point).
    pub harmonics: usize,
    /// Highest speed ratio U/U_L of the one-parameter branches that seed the LCO curves, and
    /// the speed bound of those curves.
    pub to: f64,
    /// Parameter values (evenly spaced, ends included) whose one-parameter branches seed LCO
    /// curves.
    pub seeds: usize,
    /// Most points per curve.
    pub max_points: usize,
}

impl Default for CurveOptions {
    fn default() -> Self {
        Self { harmonics: 9, to: 3.0, seeds: 5, max_points: 400 }
    }
}

/// First arclength step of a curve (the parameter scaled to [0, 1] over its range).
pub const FIRST_STEP: f64 = 0.01;

/// Largest arclength step: at least 25 points over the range, for a curve drawn over a map.
pub const MAX_STEP: f64 = 0.04;

/// Smallest arclength step before a curve gives up.
pub const MIN_STEP: f64 = 1e-7;

/// A limit-cycle curve ends at the Hopf curve when its first-harmonic pitch amplitude falls
/// below this (radians): the orbit has shrunk onto the equilibrium.
pub const AMPLITUDE_END: f64 = 1e-4;

/// A Bautin point is located to this in s (the parameter over its range): ~1e-12 of the range.
pub const BAUTIN_TOL: f64 = 1e-12;

/// Most Brent iterations locating a Bautin point (each a Hopf point and its l₁; ~10 suffice).
pub const BAUTIN_MAX_ITERATIONS: usize = 60;

/// A Hopf point is superseded when the case's flutter speed lies below it by more than this
/// fraction: another mode has become the lowest.
pub const SUPERSEDED_TOL: f64 = 1e-7;

/// A seed lies on a curve already continued when its speed ratio is within this of the curve's
/// at the same parameter value.
pub const SAME_CURVE_TOL: f64 = 1e-3;

/// The validated system of one case: the single-mode model, or several modes (condensed
/// exactly onto ξ₁ and θ₁ for the balance, [`crate::multimode::CondensedSystem`]).
#[derive(Debug, Clone, Copy)]
#[allow(clippy::large_enum_variant)]
pub(crate) enum Wing {
    One(Aeroelastic),
    Several(crate::multimode::ModalSystem),
}

impl Wing {
    /// The case's system: one mode of each by [`Aeroelastic`], more by
    /// [`crate::multimode::ModalSystem`].
    pub(crate) fn new(case: &Case) -> Result<Self, Error> {
        if crate::galerkin::ModeCounts::of(case).single() {
            Ok(Self::One(Aeroelastic::new(case)?))
        } else {
            Ok(Self::Several(crate::multimode::ModalSystem::new(case)?))
        }
    }

    /// The case.
    pub(crate) fn case(&self) -> &Case {
        match self {
            Self::One(s) => s.case(),
            Self::Several(m) => m.case(),
        }
    }

    /// The linear flutter point (R. T. Jones's lags).
    pub(crate) fn flutter(&self) -> Result<crate::flutter::Flutter, Error> {
        match self {
            Self::One(s) => flutter_of(s, &FlutterOptions::default()),
            Self::Several(m) => crate::multimode::flutter_of(m, &FlutterOptions::default()),
        }
    }

    /// The balanced system at free-stream U*.
    pub(crate) fn at_speed(&self, speed: f64) -> Result<At, Error> {
        match self {
            Self::One(s) => Ok(At::One(s.at_speed(speed)?)),
            Self::Several(m) => {
                if !(speed.is_finite() && speed > 0.0) {
                    return Err(Error::InvalidArgument {
                        name: "speed",
                        value: speed,
                        allowed: "must be a finite number > 0",
                    });
                }
                let un = speed * m.case().cos_sweep();
                Ok(At::Several(std::boxed::Box::new(crate::multimode::CondensedSystem::new(m, un))))
            }
        }
    }
}

/// A [`Wing`] at one speed, for the harmonic balance ([`Balanced`]).
#[allow(clippy::large_enum_variant)]
pub(crate) enum At {
    One(Model),
    Several(std::boxed::Box<crate::multimode::CondensedSystem>),
}

impl At {
    /// The single-mode model (the monodromy matrix and the normal form take it).
    pub(crate) fn one(&self) -> Option<&Model> {
        match self {
            Self::One(m) => Some(m),
            Self::Several(_) => None,
        }
    }
}

impl Balanced for At {
    fn dynamic_matrix(&self, lambda: Complex64) -> [[Complex64; 2]; 2] {
        match self {
            At::One(m) => Balanced::dynamic_matrix(m, lambda),
            At::Several(c) => Balanced::dynamic_matrix(c.as_ref(), lambda),
        }
    }
    fn dynamic_matrix_rate(&self, lambda: Complex64) -> [[Complex64; 2]; 2] {
        match self {
            At::One(m) => Balanced::dynamic_matrix_rate(m, lambda),
            At::Several(c) => Balanced::dynamic_matrix_rate(c.as_ref(), lambda),
        }
    }
    fn laws(&self) -> &[crate::restoring::Law; 2] {
        match self {
            At::One(m) => Balanced::laws(m),
            At::Several(c) => Balanced::laws(c.as_ref()),
        }
    }
    fn restoring_gains(&self) -> [f64; 2] {
        match self {
            At::One(m) => Balanced::restoring_gains(m),
            At::Several(c) => Balanced::restoring_gains(c.as_ref()),
        }
    }
    fn cubic_stiffness(&self) -> [f64; 2] {
        match self {
            At::One(m) => Balanced::cubic_stiffness(m),
            At::Several(c) => Balanced::cubic_stiffness(c.as_ref()),
        }
    }
    fn speed_normal(&self) -> f64 {
        match self {
            At::One(m) => Balanced::speed_normal(m),
            At::Several(c) => Balanced::speed_normal(c.as_ref()),
        }
    }
}

/// A one-parameter family of cases: `case` with `field` = lo + s (hi − lo), s ∈ [0, 1].
pub(crate) struct Family {
    case: Case,
    field: Option<&'static Field>,
    lo: f64,
    hi: f64,
    /// The unknowns hold U*/scale (a flutter speed of the family), so that speed and the
    /// parameter, scaled to [0, 1], weigh alike in the arclength.
    scale: f64,
    cache: RefCell<Option<(f64, Wing)>>,
}

impl Family {
    /// Over `field` ∈ [lo, hi].
    pub(crate) fn new(case: &Case, field: &'static Field, lo: f64, hi: f64, scale: f64) -> Self {
        Self { case: *case, field: Some(field), lo, hi, scale, cache: RefCell::new(None) }
    }

    /// The case alone (s has no effect): for solves at one parameter value.
    pub(crate) fn fixed(case: &Case) -> Self {
        Self { case: *case, field: None, lo: 0.0, hi: 1.0, scale: 1.0, cache: RefCell::new(None) }
    }

    /// The parameter's value at s.
    pub(crate) fn value(&self, s: f64) -> f64 {
        self.lo + s * (self.hi - self.lo)
    }

    /// The validated system at s.
    pub(crate) fn system(&self, s: f64) -> Result<Wing, Error> {
        if let Some((at, sys)) = self.cache.borrow().as_ref()
            && at.to_bits() == s.to_bits()
        {
            return Ok(*sys);
        }
        let mut c = self.case;
        if let Some(f) = self.field {
            c.set(f.key, self.value(s))?;
        }
        let sys = Wing::new(&c)?;
        *self.cache.borrow_mut() = Some((s, sys));
        Ok(sys)
    }

    /// The balanced system at s and scaled speed v (U* = v × scale).
    pub(crate) fn model(&self, s: f64, v: f64) -> Result<At, Error> {
        self.system(s)?.at_speed(self.speed(v))
    }

    /// U* of the scaled speed v.
    pub(crate) fn speed(&self, v: f64) -> f64 {
        v * self.scale
    }

    /// The scaled speed of U*.
    pub(crate) fn scaled(&self, speed: f64) -> f64 {
        speed / self.scale
    }
}

/// The Hopf system in z = (ω, U*, s).
struct HopfSystem<'a> {
    family: &'a Family,
}

impl System for HopfSystem<'_> {
    fn unknowns(&self) -> usize {
        3
    }
    fn residual(&self, z: &[f64], r: &mut [f64]) -> Result<(), Error> {
        let model = self.family.model(z[2], z[1])?;
        r[..2].copy_from_slice(&hopf::hopf_residual(&model, z[0]));
        Ok(())
    }
}

fn unit(n: usize, i: usize, sign: f64) -> DVector<f64> {
    let mut e = DVector::zeros(n);
    e[i] = sign;
    e
}

/// A curve's points in arclength order, the index of the one it was started from, and why its
/// two ends stopped.
struct Traced {
    points: Vec<DVector<f64>>,
    seed: usize,
    ends: [CurveEnd; 2],
}

/// Walks both ways from the solution `z0` on `route`, as one list in arclength order; a start
/// on a bound walks inwards only.
fn both_ways<S: System>(
    sys: &mut S,
    z0: &DVector<f64>,
    route: &Route<'_>,
    mut domain: impl FnMut(&DVector<f64>) -> Option<CurveEnd>,
    control: &Control<'_>,
) -> Result<Traced, Error> {
    let n = sys.unknowns();
    let s0 = z0[route.param];
    let back = if s0 > route.bounds.0 {
        walk(sys, z0, &unit(n, route.param, -1.0), route, &mut domain, control)?
    } else {
        Walk { points: std::vec![z0.clone()], end: CurveEnd::Range }
    };
    let ahead = if s0 < route.bounds.1 {
        walk(sys, z0, &unit(n, route.param, 1.0), route, &mut domain, control)?
    } else {
        Walk { points: std::vec![z0.clone()], end: CurveEnd::Range }
    };
    let seed = back.points.len() - 1;
    let mut points: Vec<_> = back.points.into_iter().rev().collect();
    points.extend(ahead.points.into_iter().skip(1));
    Ok(Traced { points, seed, ends: [back.end, ahead.end] })
}

/// Indices where a list of points turns back in the parameter.
fn turns(points: &[DVector<f64>], param: usize) -> Vec<usize> {
    (1..points.len().saturating_sub(1))
        .filter(|&i| (points[i][param] - points[i - 1][param]) * (points[i + 1][param] - points[i][param]) < 0.0)
        .collect()
}

/// The computed Hopf curve, for the flutter speed U_L(s) at any s of its range.
struct Boundary<'a> {
    family: &'a Family,
    /// (s, ω, U*) along the curve.
    points: Vec<[f64; 3]>,
}

impl Boundary<'_> {
    /// U_L(s): Newton at fixed s from the nearest point of the curve; the case's flutter search
    /// where that fails.
    fn speed(&self, s: f64) -> Result<f64, Error> {
        if let Some(near) = self.points.iter().min_by(|a, b| (a[0] - s).abs().total_cmp(&(b[0] - s).abs())) {
            let sys = HopfSystem { family: self.family };
            let mut z = DVector::from_vec(std::vec![near[1], self.family.scaled(near[2]), s]);
            if correct(&sys, &mut z, &unit(3, 2, 1.0), s).is_ok() && z[1] > 0.0 {
                return Ok(self.family.speed(z[1]));
            }
        }
        Ok(self.family.system(s)?.flutter()?.speed)
    }
}

/// The Hopf curve from the flutter point at s = 0 (or, where the case at s = 0 has none, the
/// first of the seeds that has one).
fn hopf_curve(family: &Family, seeds: &[f64], steps: Steps, control: &Control<'_>) -> Result<Option<Curve>, Error> {
    let Some((s0, fl)) = seeds.iter().find_map(|&s| {
        let fl = family.system(s).ok()?.flutter().ok()?;
        (fl.kind == FlutterKind::Flutter).then_some((s, fl))
    }) else {
        return Ok(None);
    };
    let mut sys = HopfSystem { family };
    let z0 = DVector::from_vec(std::vec![fl.eigenvalue.im, family.scaled(fl.speed), s0]);
    let mut superseded = |z: &DVector<f64>| -> Option<CurveEnd> {
        let fl = family.system(z[2]).ok()?.flutter().ok()?;
        (fl.speed < family.speed(z[1]) * (1.0 - SUPERSEDED_TOL)).then_some(CurveEnd::Superseded)
    };
    let route = Route { param: 2, bounds: (0.0, 1.0), steps, landmarks: seeds };
    let Traced { points: zs, seed, ends } = both_ways(&mut sys, &z0, &route, &mut superseded, control)?;
    // A Hopf point of z = (ω, v, s), its l₁ and label.
    let point = |z: &DVector<f64>, lyapunov: Option<f64>, label: Option<CurveLabel>| -> Result<CurvePoint, Error> {
        let model = family.model(z[2], z[1])?;
        Ok(CurvePoint {
            value: family.value(z[2]),
            speed_ratio: 1.0,
            speed: family.speed(z[1]),
            frequency_ratio: z[0] * model.speed_normal(),
            amplitude_deg: 0.0,
            mean_deg: 0.0,
            lyapunov,
            label,
        })
    };
    let l1_at =
        |z: &DVector<f64>| -> Result<f64, Error> { hopf::lyapunov_of(&family.system(z[2])?, family.speed(z[1]), z[0]) };
    let l1s: Vec<Option<f64>> = zs.iter().map(|z| l1_at(z).ok()).collect();
    // Bautin points: l₁ changes sign between neighbours; located by Brent's method on s, each
    // trial a Hopf point at fixed s.
    let mut out = Vec::with_capacity(zs.len());
    for i in 0..zs.len() {
        if i > 0
            && let (Some(a), Some(b)) = (l1s[i - 1], l1s[i])
            && a * b < 0.0
        {
            let at = |s: f64| -> Result<(DVector<f64>, f64), Error> {
                let mut z = &zs[i - 1] + (&zs[i] - &zs[i - 1]) * ((s - zs[i - 1][2]) / (zs[i][2] - zs[i - 1][2]));
                correct(&sys, &mut z, &unit(3, 2, 1.0), s)?;
                let l1 = l1_at(&z)?;
                Ok((z, l1))
            };
            let (sa, sb) = (zs[i - 1][2], zs[i][2]);
            if let Some(s) =
                crate::math::brent(|s| Ok::<_, Error>(at(s)?.1), sa, sb, a, b, BAUTIN_TOL, BAUTIN_MAX_ITERATIONS)?
            {
                let (z, l1) = at(s)?;
                out.push(point(&z, Some(l1), Some(CurveLabel::Bautin))?);
            }
        }
        out.push(point(&zs[i], l1s[i], None)?);
    }
    label_points(&mut out, &zs, seed, 2);
    Ok(Some(Curve { kind: CurveKind::Hopf, points: out, ends }))
}

/// Seed, turn and end labels. `points` are those of `zs` in order, with Bautin points
/// inserted among them.
fn label_points(points: &mut [CurvePoint], zs: &[DVector<f64>], seed: usize, param: usize) {
    let n = points.len();
    let map: Vec<usize> = (0..n).filter(|&k| points[k].label != Some(CurveLabel::Bautin)).collect();
    debug_assert_eq!(map.len(), zs.len());
    for i in turns(zs, param) {
        points[map[i]].label.get_or_insert(CurveLabel::Turn);
    }
    if let Some(&k) = map.get(seed) {
        points[k].label.get_or_insert(CurveLabel::Seed);
    }
    if n > 0 {
        points[0].label.get_or_insert(CurveLabel::End);
        points[n - 1].label.get_or_insert(CurveLabel::End);
    }
}

/// A bifurcation of a one-parameter branch that starts a curve: the curve's kind, its test,
/// and the guess z = (u, U*, s) on the branch's layout.
struct Seed {
    kind: CurveKind,
    test: Test,
    layout: Layout,
    z: DVector<f64>,
}

/// The seeds on the one-parameter branch at s: its folds, its period-doubling and torus
/// points (from the stability labels) and its symmetry-breaking points (sign changes of the
/// even-block test between neighbouring points).
fn seeds_at(family: &Family, s: f64, options: &CurveOptions, control: &Control<'_>) -> Result<Vec<Seed>, Error> {
    let sys = family.system(s)?;
    let layout = Layout::new(HarmonicSet::Odd, options.harmonics)?;
    let bo = BranchOptions {
        harmonics: options.harmonics,
        set: HarmonicSet::Odd,
        to: options.to,
        stability: true,
        ..BranchOptions::default()
    };
    let branch = match crate::continuation::branch_with(sys.case(), &bo, control) {
        Ok(b) => b,
        Err(Error::Interrupted) => return Err(Error::Interrupted),
        // No branch here (divergence, no flutter, linear springs): nothing to seed.
        Err(_) => return Ok(Vec::new()),
    };
    let n = layout.unknowns();
    let guess = |p: &crate::continuation::BranchPoint| -> Option<DVector<f64>> {
        let sol = p.solution.as_ref()?;
        let mut u = [0.0; crate::harmonic_balance::MAX_UNKNOWNS];
        pack(&layout, &sol.fourier, sol.omega, &mut u[..n]);
        Some(DVector::from_iterator(n + 2, u[..n].iter().copied().chain([family.scaled(p.speed), s])))
    };
    let mut seeds = Vec::new();
    let mut last_sign: Option<(f64, usize)> = None;
    for (i, p) in branch.points.iter().enumerate() {
        let kind = match p.label {
            Some(Label::Fold) => Some((CurveKind::Fold, Test::Fold)),
            Some(Label::PeriodDoubling) => Some((CurveKind::PeriodDoubling, Test::Floquet)),
            Some(Label::NeimarkSacker) => Some((CurveKind::NeimarkSacker, Test::Floquet)),
            _ => None,
        };
        if let (Some((kind, test)), Some(z)) = (kind, guess(p)) {
            seeds.push(Seed { kind, test, layout, z });
        }
        // The even-block determinant's sign: its changes bracket the symmetry-breaking points.
        if let Some(sol) = p.solution.as_ref() {
            let mut u = [0.0; crate::harmonic_balance::MAX_UNKNOWNS];
            pack(&layout, &sol.fourier, sol.omega, &mut u[..n]);
            let model = sys.at_speed(p.speed)?;
            let det = cycles::even_block(&model, &layout, &u[..n])?.lu().determinant();
            if let Some((prev, j)) = last_sign
                && prev * det < 0.0
                && let (Some(za), Some(zb)) = (guess(&branch.points[j]), guess(p))
            {
                // Start between the two, weighted by the determinant's values.
                let w = prev.abs() / (prev.abs() + det.abs());
                seeds.push(Seed {
                    kind: CurveKind::BranchPoint,
                    test: Test::Symmetry,
                    layout,
                    z: &za + (zb - &za) * w,
                });
            }
            if det != 0.0 && det.is_finite() {
                last_sign = Some((det, i));
            }
        }
    }
    Ok(seeds)
}

/// The largest even-harmonic coefficient (the constant included) of all-harmonic unknowns: zero
/// for a symmetric orbit.
fn even_content(layout: &Layout, u: &[f64]) -> f64 {
    cycles::even_slots(layout).iter().fold(0.0, |m: f64, &i| m.max(u[i].abs()))
}

/// Relative size of the first step off the symmetric orbit onto the asymmetric branch, along
/// the even block's null vector.
pub const SWITCH_STEP: f64 = 1e-2;

/// The balance at one parameter value in z = (u, v), u all-harmonic, v the scaled speed: a
/// branch in speed.
struct SpeedBranch<'a> {
    family: &'a Family,
    layout: Layout,
    s: f64,
}

impl System for SpeedBranch<'_> {
    fn unknowns(&self) -> usize {
        self.layout.unknowns() + 1
    }
    fn residual(&self, z: &[f64], r: &mut [f64]) -> Result<(), Error> {
        let n = self.layout.unknowns();
        let model = self.family.model(self.s, z[n])?;
        crate::harmonic_balance::residual(&model, &self.layout, &z[..n], &mut r[..n]);
        Ok(())
    }
}

/// Branch switching at a symmetry-breaking point `bp` (solved, odd layout): the asymmetric
/// branch leaves the symmetric one along the null vector v_E of the even block (at a pitchfork
/// the speed is stationary), so it is started at u + δ v_E with δ = [`SWITCH_STEP`] × |u| and
/// the projection on v_E fixed, then continued in speed on all harmonics up to the same H at
/// the same parameter value. Its turning points in speed are folds of asymmetric LCOs: each
/// becomes a fold seed on all harmonics.
fn asymmetric_folds(
    family: &Family,
    boundary: &Boundary<'_>,
    bp: &Seed,
    options: &CurveOptions,
    control: &Control<'_>,
) -> Result<Vec<Seed>, Error> {
    let odd = bp.layout;
    let n = odd.unknowns();
    let s = bp.z[n + 1];
    let all = Layout::new(HarmonicSet::All, odd.order())?;
    let na = all.unknowns();
    let model = family.model(s, bp.z[n])?;
    let base = cycles::embed_odd(&odd, &all, &bp.z.as_slice()[..n]);
    let mut jac =
        std::boxed::Box::new([[0.0; crate::harmonic_balance::MAX_UNKNOWNS]; crate::harmonic_balance::MAX_UNKNOWNS]);
    crate::harmonic_balance::jacobian(&model, &all, &base[..na], &mut jac);
    let evens = cycles::even_slots(&all);
    let je = nalgebra::DMatrix::from_fn(evens.len(), evens.len(), |r, c| jac[evens[r]][evens[c]]);
    let svd = je.svd(false, true);
    let vt =
        svd.v_t.ok_or(Error::NoConvergence { what: "even-block null vector", iterations: 1, residual: f64::NAN })?;
    let null = vt.row(svd.singular_values.imin()).transpose();
    let mut direction = DVector::zeros(na + 1);
    for (k, &i) in evens.iter().enumerate() {
        direction[i] = null[k];
    }
    let size = bp.z.rows(0, n).amax();
    let delta = SWITCH_STEP * size;
    let mut z0 = DVector::from_iterator(na + 1, base[..na].iter().copied().chain([bp.z[n]]));
    z0 += &direction * delta;
    let mut sys = SpeedBranch { family, layout: all, s };
    let fixed = direction.dot(&z0);
    correct(&sys, &mut z0, &direction, fixed)?;
    let ul = family.scaled(boundary.speed(s)?);
    let route = Route {
        param: na,
        bounds: (TURNED_BACK_RATIO * ul, options.to * ul),
        steps: Steps { first: SWITCH_STEP, max: MAX_STEP, min: MIN_STEP, max_points: options.max_points },
        landmarks: &[],
    };
    let small =
        |z: &DVector<f64>| (even_content(&all, &z.as_slice()[..na]) < AMPLITUDE_END).then_some(CurveEnd::Symmetric);
    // Away from the symmetric orbit (the other way leads through it onto the mirror image, the
    // same orbits half a period apart).
    let mut folds = Vec::new();
    let seed_of = |kind, test, z: &DVector<f64>| Seed {
        kind,
        test,
        layout: all,
        z: DVector::from_iterator(na + 2, z.iter().copied().chain([s])),
    };
    {
        let w = walk(&mut sys, &z0, &direction, &route, small, control)?;
        let turning = turns(&w.points, na);
        for &i in &turning {
            folds.push(seed_of(CurveKind::Fold, Test::Fold, &w.points[i]));
        }
        // Period doubling and torus bifurcations of the asymmetric LCOs: the leading Floquet
        // exponent's real part changes sign away from the folds.
        let mut last: Option<(f64, usize)> = None;
        for (i, z) in w.points.iter().enumerate() {
            let (fourier, omega) = crate::harmonic_balance::unpack(&all, &z.as_slice()[..na]);
            let at = family.model(s, z[na])?;
            let orbit = crate::harmonic_balance::HarmonicBalance {
                layout: all,
                fourier,
                omega,
                speed_normal: crate::harmonic_balance::Balanced::speed_normal(&at),
                residual: 0.0,
                iterations: 0,
            };
            let exponents = match (at.one(), family.system(s)?) {
                (Some(model), _) => match crate::floquet::monodromy_exponents(model, &orbit) {
                    Ok(m) => m.exponents.to_vec(),
                    Err(_) => continue,
                },
                (None, Wing::Several(m)) => match crate::floquet::monodromy_exponents_of_several(&m, &orbit, 1.0) {
                    Ok(m) => m.exponents,
                    Err(_) => continue,
                },
                (None, Wing::One(_)) => continue,
            };
            let lead = crate::floquet::leading_real_part(&exponents);
            if let Some((prev, j)) = last
                && prev * lead < 0.0
                && !turning.iter().any(|&t| t.abs_diff(i) <= crate::continuation::NEAR_FOLD_POINTS)
            {
                let ph = crate::floquet::phase_mode(&exponents);
                let im = exponents
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| *k != ph)
                    .max_by(|a, b| a.1.re.total_cmp(&b.1.re))
                    .map_or(0.0, |(_, e)| e.im.abs());
                let tol = crate::continuation::CLASSIFY_FREQUENCY_TOL * omega;
                let kind = if (im - 0.5 * omega).abs() < tol {
                    Some(CurveKind::PeriodDoubling)
                } else if im >= tol {
                    Some(CurveKind::NeimarkSacker)
                } else {
                    None
                };
                if let Some(kind) = kind {
                    let (ga, gb) = (prev.abs(), lead.abs());
                    let zg = &w.points[j] + (z - &w.points[j]) * (ga / (ga + gb));
                    folds.push(seed_of(kind, Test::Floquet, &zg));
                }
            }
            last = Some((lead, i));
        }
    }
    Ok(folds)
}

/// Whether `curve` passes through (value, speed ratio) within [`SAME_CURVE_TOL`].
fn covers(curve: &Curve, value: f64, ratio: f64) -> bool {
    curve.points.windows(2).any(|w| {
        let (a, b) = (&w[0], &w[1]);
        let (lo, hi) = if a.value <= b.value { (a, b) } else { (b, a) };
        if !(lo.value <= value && value <= hi.value) {
            return false;
        }
        let t = if hi.value > lo.value { (value - lo.value) / (hi.value - lo.value) } else { 0.0 };
        (lo.speed_ratio + t * (hi.speed_ratio - lo.speed_ratio) - ratio).abs() < SAME_CURVE_TOL
    })
}

/// What every limit-cycle curve of a range shares.
struct Context<'a> {
    family: &'a Family,
    boundary: &'a Boundary<'a>,
    options: &'a CurveOptions,
    steps: Steps,
    landmarks: &'a [f64],
}

/// The curve through a seed solved at its parameter value (its system `sys`), walked both ways.
fn cycle_curve(
    ctx: &Context<'_>,
    mut sys: CycleSystem<'_>,
    seed: &Seed,
    control: &Control<'_>,
) -> Result<Curve, Error> {
    let (family, boundary) = (ctx.family, ctx.boundary);
    let n = seed.layout.unknowns();
    let param = n + 1;
    let a_slot = seed.layout.slot(PITCH, 1, false);
    let to = ctx.options.to;
    let domain = |z: &DVector<f64>| -> Option<CurveEnd> {
        // θ's first harmonic is a positive cosine by the phase condition: through zero the
        // curve would retrace the same orbits half a period apart.
        if z[a_slot] < AMPLITUDE_END {
            return Some(CurveEnd::Amplitude);
        }
        if seed.layout.set() == HarmonicSet::All && even_content(&seed.layout, &z.as_slice()[..n]) < AMPLITUDE_END {
            return Some(CurveEnd::Symmetric);
        }
        let ratio = family.speed(z[n]) / boundary.speed(z[param]).ok()?;
        (!(TURNED_BACK_RATIO..=to).contains(&ratio)).then_some(CurveEnd::Speed)
    };
    let route = Route { param, bounds: (0.0, 1.0), steps: ctx.steps, landmarks: ctx.landmarks };
    let Traced { points: zs, seed: seed_at, ends } = both_ways(&mut sys, &seed.z, &route, domain, control)?;
    let mut points = Vec::with_capacity(zs.len());
    for z in &zs {
        let orbit = sys.orbit(z.as_slice())?;
        let ext = orbit.extent();
        let ul = boundary.speed(z[param])?;
        points.push(CurvePoint {
            value: family.value(z[param]),
            speed_ratio: family.speed(z[n]) / ul,
            speed: family.speed(z[n]),
            frequency_ratio: orbit.frequency_ratio(),
            amplitude_deg: ext.amplitude.to_degrees(),
            mean_deg: ext.mean.to_degrees(),
            lyapunov: None,
            label: None,
        });
    }
    label_points(&mut points, &zs, seed_at, param);
    Ok(Curve { kind: seed.kind, points, ends })
}

/// All curves of `case` over `field` ∈ [lo, hi]: the Hopf curve with its first Lyapunov
/// coefficient and Bautin points, then the limit-cycle curves seeded by the one-parameter
/// branches (odd harmonics up to H) at `options.seeds` evenly spaced values: folds,
/// symmetry-breaking branch points, period doublings and torus bifurcations. A seed on a curve
/// already continued is skipped; a seed where the curve's system cannot be solved is listed
/// in [`Curves::skipped`] with the reason. The control ticks once per seed value; a stop during
/// the Hopf curve returns [`Error::Interrupted`], a later one the curves finished so far
/// ([`Curves::interrupted`]).
pub fn curves(
    case: &Case,
    field: &'static Field,
    range: (f64, f64),
    options: &CurveOptions,
    control: &Control<'_>,
) -> Result<Curves, Error> {
    check_options(options)?;
    if !case.springs.smooth() {
        return Err(Error::NonSmooth {
            what: "bifurcation curves (the Hopf curve and its Lyapunov coefficient, branches seeded at the Hopf point)",
            instead: "continue a freeplay branch with branch --from",
        });
    }
    let mut skipped = Vec::new();
    let ss = crate::ops::linspace(0.0, 1.0, options.seeds);
    // The speed scale: the flutter speed at the first seed that has one.
    let scale = {
        let f = Family::new(case, field, range.0, range.1, 1.0);
        ss.iter().find_map(|&s| f.system(s).ok()?.flutter().ok()).map_or(1.0, |fl| fl.speed)
    };
    let family = Family::new(case, field, range.0, range.1, scale);
    let steps = Steps { first: FIRST_STEP, max: MAX_STEP, min: MIN_STEP, max_points: options.max_points };
    let mut out = Vec::new();
    let hopf = hopf_curve(&family, &ss, steps, control)?;
    let boundary = Boundary {
        family: &family,
        points: hopf.as_ref().map_or(Vec::new(), |c| {
            c.points
                .iter()
                .map(|p| {
                    let s = (p.value - range.0) / (range.1 - range.0);
                    let w = p.frequency_ratio / family.model(s, p.speed).map_or(1.0, |m| m.speed_normal());
                    [s, w, p.speed]
                })
                .collect()
        }),
    };
    if let Some(h) = hopf {
        out.push(h);
    }
    let mut interrupted = false;
    'seeds: for &s in &ss {
        // The branch's seeds, then the folds of the asymmetric branches they lead to.
        let mut queue: std::collections::VecDeque<Seed> = match seeds_at(&family, s, options, control) {
            Ok(seeds) => seeds.into(),
            Err(Error::Interrupted) => {
                interrupted = true;
                break 'seeds;
            }
            Err(e) => return Err(e),
        };
        while let Some(mut seed) = queue.pop_front() {
            // The seed solved at its parameter value, then checked against the curves so far.
            let param = seed.layout.unknowns() + 1;
            let mut sys = CycleSystem::new(&family, seed.layout, seed.test);
            let at = seed.z[param];
            if let Err(e) = correct(&sys, &mut seed.z, &unit(param + 1, param, 1.0), at) {
                skipped.push(Skipped { kind: seed.kind, value: family.value(at), reason: std::format!("{e}") });
                continue;
            }
            sys.accepted(seed.z.as_slice())?;
            if seed.kind == CurveKind::BranchPoint {
                // The asymmetric branch born here: its folds seed fold curves of asymmetric LCOs.
                match asymmetric_folds(&family, &boundary, &seed, options, control) {
                    Ok(folds) => queue.extend(folds),
                    Err(Error::Interrupted) => {
                        interrupted = true;
                        break 'seeds;
                    }
                    Err(e) => skipped.push(Skipped {
                        kind: CurveKind::Fold,
                        value: family.value(at),
                        reason: std::format!("switching onto the asymmetric branch: {e}"),
                    }),
                }
            }
            let value = family.value(seed.z[param]);
            let ratio = family.speed(seed.z[param - 1]) / boundary.speed(seed.z[param])?;
            if out.iter().any(|c: &Curve| c.kind == seed.kind && covers(c, value, ratio)) {
                continue;
            }
            let ctx = Context { family: &family, boundary: &boundary, options, steps, landmarks: &ss };
            match cycle_curve(&ctx, sys, &seed, control) {
                Ok(c) => out.push(c),
                Err(Error::Interrupted) => {
                    interrupted = true;
                    break 'seeds;
                }
                Err(e) => skipped.push(Skipped { kind: seed.kind, value, reason: std::format!("{e}") }),
            }
        }
        // Progress: one tick per seed value.
        control.tick();
    }
    Ok(Curves { curves: out, skipped, interrupted })
}

/// The curves of a range, and the seeds that started none.
#[derive(Debug, Clone, PartialEq)]
pub struct Curves {
    /// The Hopf curve first, then the limit-cycle curves in the order their seeds were found.
    pub curves: Vec<Curve>,
    /// Seeds whose curve could not be solved.
    pub skipped: Vec<Skipped>,
    /// A stop came after the Hopf curve: the curves finished before it are kept, the curve being
    /// continued and the seeds not reached are not.
    pub interrupted: bool,
}

/// A bifurcation of a one-parameter branch that started no curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Skipped {
    /// The curve it would have started.
    pub kind: CurveKind,
    /// The parameter value of its branch.
    pub value: f64,
    /// Why.
    pub reason: std::string::String,
}

fn check_options(o: &CurveOptions) -> Result<(), Error> {
    Layout::new(HarmonicSet::Odd, o.harmonics)?;
    if !(o.to.is_finite() && o.to > 1.0 && o.to <= crate::continuation::MAX_SPEED_RATIO) {
        return Err(Error::InvalidArgument {
            name: "to",
            value: o.to,
            allowed: "must be a speed ratio within 1 < to <= 100",
        });
    }
    if !(MIN_SEEDS..=MAX_SEEDS).contains(&o.seeds) {
        return Err(Error::InvalidArgument { name: "seeds", value: o.seeds as f64, allowed: "must be 2..=101" });
    }
    if !(MIN_CURVE_POINTS..=MAX_CURVE_POINTS).contains(&o.max_points) {
        return Err(Error::InvalidArgument {
            name: "max_points",
            value: o.max_points as f64,
            allowed: "must be 3..=100000",
        });
    }
    Ok(())
}

/// Fewest seed values: the two ends of the range.
pub const MIN_SEEDS: usize = 2;

/// Fewest points per curve: a start and a step each way.
pub const MIN_CURVE_POINTS: usize = 3;

/// Most seed values: one branch each, so a hundred is a dense sampling of any range.
pub const MAX_SEEDS: usize = 101;

/// Most points per curve (each a Newton solve; the cap bounds the work and the output).
pub const MAX_CURVE_POINTS: usize = 100_000;

/// Largest share of the motion the even harmonics of an all-harmonic orbit may carry for it to
/// count as the symmetric orbit (rounding leaves ~1e-13 on a symmetric branch).
pub const SYMMETRIC_TOL: f64 = 1e-9;

/// The symmetry-breaking point of the symmetric limit cycle of `case` near the orbit `guess`
/// (odd harmonics, or all harmonics with vanishing even ones) at free-stream speed `speed`:
/// the speed U* where the even block of the all-harmonic linearisation about the symmetric orbit
/// is singular, and that orbit (odd harmonics up to the guess's M). `None` when the guess is not
/// symmetric.
pub fn symmetry_breaking_at(
    case: &Case,
    guess: &crate::harmonic_balance::HarmonicBalance,
    speed: f64,
) -> Result<Option<(f64, crate::harmonic_balance::HarmonicBalance)>, Error> {
    let m = guess.layout.order();
    let f = &guess.fourier;
    let size = (0..=m).map(|k| f.cos[1][k].abs().max(f.sin[1][k].abs())).fold(0.0, f64::max);
    let even = (0..=m)
        .step_by(2)
        .flat_map(|k| [f.cos[0][k], f.sin[0][k], f.cos[1][k], f.sin[1][k]])
        .fold(0.0, |a: f64, x| a.max(x.abs()));
    if guess.layout.set() == HarmonicSet::All && even > SYMMETRIC_TOL * size {
        return Ok(None);
    }
    let layout = Layout::new(HarmonicSet::Odd, m)?;
    let family = Family::fixed(case);
    let sys = CycleSystem::new(&family, layout, Test::Symmetry);
    let n = layout.unknowns();
    let mut u = [0.0; crate::harmonic_balance::MAX_UNKNOWNS];
    pack(&layout, &guess.fourier, guess.omega, &mut u[..n]);
    let mut z = DVector::from_iterator(n + 2, u[..n].iter().copied().chain([family.scaled(speed), 0.0]));
    correct(&sys, &mut z, &unit(n + 2, n + 1, 1.0), 0.0)?;
    let orbit = sys.orbit(z.as_slice())?;
    Ok(Some((family.speed(z[n]), orbit)))
}

/// The signed smallest singular value sign(det J_E) σ_min(J_E) of the even block J_E of the
/// all-harmonic Jacobian about the symmetric orbit `orbit` (odd harmonics) of `case` at
/// free-stream speed `speed` (the even block of `cycles`; several modes through the condensed
/// balance): it changes sign where the orbit breaks its symmetry.
pub fn even_block_test(
    case: &Case,
    orbit: &crate::harmonic_balance::HarmonicBalance,
    speed: f64,
) -> Result<f64, Error> {
    let layout = Layout::new(HarmonicSet::Odd, orbit.layout.order())?;
    let n = layout.unknowns();
    let mut u = [0.0; crate::harmonic_balance::MAX_UNKNOWNS];
    pack(&layout, &orbit.fourier, orbit.omega, &mut u[..n]);
    let model = Wing::new(case)?.at_speed(speed)?;
    let je = cycles::even_block(&model, &layout, &u[..n])?;
    let det = je.clone().lu().determinant();
    let smallest = je.singular_values().min();
    Ok(if det < 0.0 { -smallest } else { smallest })
}
