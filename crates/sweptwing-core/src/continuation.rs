//! LCO branches by pseudo-arclength continuation of the harmonic balance in speed, from the
//! Hopf (linear flutter) point through folds, with the stability of every point (monodromy
//! matrix, or Hill's method)
//! and bifurcation labels; and the jumps and bistable ranges those branches imply.
//!
//! Unknowns z = (u, ρ): the balance unknowns u (see [`crate::harmonic_balance`]) and the speed
//! ratio ρ = U/U_L. The branch leaves the Hopf point with amplitude ~0, where the speed is not a
//! good parameter, so its first two points fix θ's first-harmonic amplitude a₁^θ instead and solve
//! for (the rest of u, ρ). Then each step predicts z + Δs·t along the unit tangent t and corrects
//! with Newton on R(z) = 0, t·(z − z_pred) = 0; the tangent solves [∂R/∂z; t_oldᵀ] t = [0; 1].
//! Folds are where the tangent's ρ-component changes sign, located by the Illinois method on the
//! arclength. Stability changes are classified by the crossing Floquet exponent: real (multiplier
//! +1: a fold, or else a branch point such as the symmetry-breaking pitchfork of swept wings),
//! Im σ = ω/2 (multiplier −1: period doubling), otherwise Neimark-Sacker (torus).

use crate::case::Case;
use crate::control::Control;
use crate::error::Error;
use crate::floquet::{Method, STABILITY_TOL, hill_exponents, is_stable, leading_real_part, phase_mode};
use crate::flutter::{Flutter, FlutterKind, FlutterOptions, flutter_of};
use crate::harmonic_balance::{
    EQUILIBRIUM_FRACTION, HarmonicBalance, HarmonicSet, Layout, MAX_UNKNOWNS, PITCH, guess_from_mode, jacobian,
    lu_solve, pack, residual, unpack,
};
use crate::math::brent;
use crate::model::Aeroelastic;
use num_complex::Complex64;
use std::vec::Vec;

/// A bifurcation along a branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Label {
    /// The Hopf point the branch starts from (the linear flutter speed, amplitude 0).
    Hopf,
    /// A turning point in speed (saddle-node of limit cycles).
    Fold,
    /// A Floquet multiplier crosses −1.
    PeriodDoubling,
    /// A complex pair of multipliers crosses the unit circle.
    NeimarkSacker,
    /// A real multiplier crosses +1 without a fold (symmetry breaking or transcritical).
    BranchPoint,
}

impl Label {
    /// The name users see.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Hopf => "hopf",
            Self::Fold => "fold",
            Self::PeriodDoubling => "period-doubling",
            Self::NeimarkSacker => "neimark-sacker",
            Self::BranchPoint => "branch-point",
        }
    }
}

/// Onset of the limit cycles at the flutter point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Criticality {
    /// Small stable LCOs grow above the flutter speed.
    Supercritical,
    /// Unstable LCOs exist below the flutter speed (a dangerous, hysteretic onset).
    Subcritical,
}

impl Criticality {
    /// The name users see.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Supercritical => "supercritical",
            Self::Subcritical => "subcritical",
        }
    }
}

/// Settings of [`branch`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchOptions {
    /// Highest harmonic H.
    pub harmonics: usize,
    /// Odd harmonics only, or all (with the constant).
    pub set: HarmonicSet,
    /// Continue up to this speed ratio U/U_L.
    pub to: f64,
    /// θ's first-harmonic amplitude of the first point, radians.
    pub start_amplitude: f64,
    /// First arclength step.
    pub step: f64,
    /// Largest arclength step.
    pub max_step: f64,
    /// Smallest arclength step before the continuation gives up.
    pub min_step: f64,
    /// Most points.
    pub max_points: usize,
    /// Compute the stability of every point (in parallel once the branch is done).
    pub stability: bool,
    /// How the stability is computed.
    pub floquet: Method,
    /// Start from a limit cycle at this speed ratio instead of the Hopf point, and continue
    /// towards `to` (above or below it): for piecewise-linear springs, whose LCOs have no
    /// small-amplitude Hopf onset ([`branch_with`]).
    pub from: Option<f64>,
}

impl Default for BranchOptions {
    fn default() -> Self {
        Self {
            harmonics: 9,
            set: HarmonicSet::Odd,
            to: 3.0,
            start_amplitude: 5e-3,
            step: 0.02,
            max_step: 0.1,
            min_step: 1e-6,
            max_points: 2000,
            stability: true,
            floquet: Method::Monodromy,
            from: None,
        }
    }
}

/// One point of a branch.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPoint {
    /// U/U_L.
    pub speed_ratio: f64,
    /// Free-stream U*.
    pub speed: f64,
    /// Half the peak-to-peak of θ, degrees.
    pub amplitude_deg: f64,
    /// Mean of θ, degrees.
    pub mean_deg: f64,
    /// Half the peak-to-peak of ξ.
    pub plunge_amplitude: f64,
    /// ω/ω_α.
    pub frequency_ratio: f64,
    /// Stability (`None` when not computed).
    pub stable: Option<bool>,
    /// The largest real part of the Floquet exponents other than the phase mode (per τ).
    pub leading_exponent: Option<f64>,
    /// A bifurcation at this point.
    pub label: Option<Label>,
    /// For a labelled stability change: the speed ratio where the leading Floquet exponent
    /// crosses zero, interpolated between this point and the one before (a fold's own ρ).
    pub label_at: Option<f64>,
    /// Truncation estimate of the balance (see [`HarmonicBalance::truncation`]).
    pub truncation: f64,
    /// The solution (none at the Hopf point).
    pub solution: Option<HarmonicBalance>,
}

/// A continued LCO branch.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// The flutter point it starts from.
    pub flutter: Flutter,
    /// Onset at the Hopf point.
    pub criticality: Criticality,
    /// ρ − 1 ≈ c (a₁^θ)² near the Hopf point: the sign gives the criticality.
    pub hopf_coefficient: f64,
    /// The points, in arclength order, labelled points included.
    pub points: Vec<BranchPoint>,
    /// Why the continuation stopped.
    pub end: BranchEnd,
}

/// Why a continuation stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BranchEnd {
    /// Reached the requested speed ratio.
    Reached,
    /// The branch turned back below the flutter speed.
    TurnedBack,
    /// The step fell below the minimum (the corrector kept failing).
    StepTooSmall,
    /// Point limit.
    MaxPoints,
    /// The orbit stopped crossing a switching surface of a piecewise spring it crossed at the
    /// start (located): its amplitude shrank onto the edge of the gap (grazing, A → δ/2 for a centred
    /// freeplay). Below, the motion stays on one linear piece, where no isolated LCO exists.
    Grazing,
    /// The amplitude shrank to zero: a branch of smooth springs started from a speed reached
    /// its Hopf point.
    Equilibrium,
    /// The pitch amplitude grew past 2π rad ([`crate::integrate::THETA_BOUND`]): for freeplay,
    /// the branch approaching the outer linear flutter speed, where it is unbounded.
    Unbounded,
}

/// The wing a branch is continued on: the single-mode model, or several modes condensed
/// exactly onto ξ₁ and θ₁ ([`crate::multimode::CondensedSystem`]).
#[derive(Clone, Copy)]
enum Wing<'a> {
    One(&'a Aeroelastic),
    Several(&'a crate::multimode::ModalSystem),
}

impl Wing<'_> {
    /// The balanced system at U_n*.
    fn at(&self, speed_normal: f64) -> Result<AtSpeed, Error> {
        match self {
            Wing::One(s) => Ok(AtSpeed::One(s.at_speed_normal(speed_normal)?)),
            Wing::Several(m) => {
                if !(speed_normal.is_finite() && speed_normal > 0.0) {
                    return Err(Error::InvalidArgument {
                        name: "speed",
                        value: speed_normal,
                        allowed: "must be a finite number > 0",
                    });
                }
                Ok(AtSpeed::Several(Box::new(crate::multimode::CondensedSystem::new(m, speed_normal))))
            }
        }
    }

    /// The case.
    fn case(&self) -> &Case {
        match self {
            Wing::One(s) => s.case(),
            Wing::Several(m) => m.case(),
        }
    }

    fn flutter(&self) -> Result<Flutter, Error> {
        match self {
            Wing::One(s) => flutter_of(s, &FlutterOptions::default()),
            Wing::Several(m) => crate::multimode::flutter_of(m, &FlutterOptions::default()),
        }
    }
}

/// A [`Wing`] at one speed. The single-mode model stays unboxed: the corrector builds one per
/// residual, and the several-mode system is the large one.
#[allow(clippy::large_enum_variant)]
enum AtSpeed {
    One(crate::model::Model),
    Several(Box<crate::multimode::CondensedSystem>),
}

impl crate::harmonic_balance::Balanced for AtSpeed {
    fn dynamic_matrix(&self, lambda: Complex64) -> [[Complex64; 2]; 2] {
        match self {
            AtSpeed::One(m) => m.dynamic_matrix(lambda),
            AtSpeed::Several(c) => crate::harmonic_balance::Balanced::dynamic_matrix(c.as_ref(), lambda),
        }
    }
    fn dynamic_matrix_rate(&self, lambda: Complex64) -> [[Complex64; 2]; 2] {
        match self {
            AtSpeed::One(m) => m.dynamic_matrix_rate(lambda),
            AtSpeed::Several(c) => crate::harmonic_balance::Balanced::dynamic_matrix_rate(c.as_ref(), lambda),
        }
    }
    fn laws(&self) -> &[crate::restoring::Law; 2] {
        match self {
            AtSpeed::One(m) => m.laws(),
            AtSpeed::Several(c) => crate::harmonic_balance::Balanced::laws(c.as_ref()),
        }
    }
    fn restoring_gains(&self) -> [f64; 2] {
        match self {
            AtSpeed::One(m) => crate::harmonic_balance::Balanced::restoring_gains(m),
            AtSpeed::Several(c) => crate::harmonic_balance::Balanced::restoring_gains(c.as_ref()),
        }
    }
    fn cubic_stiffness(&self) -> [f64; 2] {
        match self {
            AtSpeed::One(m) => m.cubic_stiffness(),
            AtSpeed::Several(c) => crate::harmonic_balance::Balanced::cubic_stiffness(c.as_ref()),
        }
    }
    fn speed_normal(&self) -> f64 {
        match self {
            AtSpeed::One(m) => m.speed_normal(),
            AtSpeed::Several(c) => crate::harmonic_balance::Balanced::speed_normal(c.as_ref()),
        }
    }
}

/// The continuation state: a validated system, its flutter point and the harmonic layout.
struct Continuer<'a> {
    sys: Wing<'a>,
    layout: Layout,
    un_l: f64,
    n: usize,
}

type Vector = [f64; MAX_UNKNOWNS];
type Matrix = [[f64; MAX_UNKNOWNS]; MAX_UNKNOWNS];

/// Highest speed ratio U/U_L a branch or a jump sweep may reach. The model is incompressible
/// strip theory with a linear aerodynamic lag (Wagner): flutter speeds of real wings are
/// O(100 m/s), so a hundred times that is far beyond the Mach ~0.3 where incompressible flow
/// holds, and leaves a wide margin for nondimensional studies.
pub const MAX_SPEED_RATIO: f64 = 100.0;

/// Most Newton iterations of the continuation corrector: from a predictor a fraction of the
/// local radius of curvature away, Newton converges quadratically in a handful; a dozen failing
/// means the step was too long (it is then halved).
pub const CORRECTOR_MAX_ITERATIONS: usize = 12;

/// The corrector has converged when its Newton step falls below this fraction of the size of
/// the unknowns: three orders above rounding of the 2 + 4H balance equations.
pub const CORRECTOR_STEP_TOL: f64 = 1e-11;

/// Relative step of the central difference for ∂R/∂ρ: about the cube root of the machine
/// epsilon, which balances truncation (∝ h²) against rounding (∝ ε/h).
pub const SPEED_DERIVATIVE_STEP: f64 = 1e-6;

/// A step is rejected when the new tangent makes an angle with the old one whose cosine is
/// below this (about 37°): the predictor jumped to another part of the branch or the corrector
/// crossed a fold unnoticed.
pub const MIN_TANGENT_COSINE: f64 = 0.8;

/// A corrector that converged in at most this many iterations lengthens the next step by
/// [`STEP_GROWTH`] (the predictor was close: the branch is nearly straight there).
pub const FAST_CORRECTOR_ITERATIONS: usize = 3;

/// A corrector that needed at least this many iterations shortens the next step by
/// [`STEP_SHRINK`] (the branch bends: keep the predictor inside Newton's basin).
pub const SLOW_CORRECTOR_ITERATIONS: usize = 7;

/// Growth of the arclength step after a fast corrector.
pub const STEP_GROWTH: f64 = 1.5;

/// Shrink of the arclength step after a slow corrector.
pub const STEP_SHRINK: f64 = 0.6;

/// The branch is reported as turned back once its speed ratio falls below this: half the
/// flutter speed is well below any fold of a subcritical branch that still matters.
pub const TURNED_BACK_RATIO: f64 = 0.5;

/// A fold is located when the ρ-component of the unit tangent is below this: ten digits of
/// the tangent, so the fold speed is exact to ~1e-10 relative.
pub const FOLD_TANGENT_TOL: f64 = 1e-10;

/// The fold search also ends when its arclength bracket is below this fraction of the step.
pub const FOLD_ARCLENGTH_TOL: f64 = 1e-12;

/// Most root-finding iterations locating one fold (each costs a corrector and a tangent);
/// Brent's method converges superlinearly and needs ~10.
pub const FOLD_MAX_ITERATIONS: usize = 30;

/// A stability change within this many points of a fold is the fold itself (a real multiplier
/// passes +1 there, and the exponents are least accurate next to it).
pub const NEAR_FOLD_POINTS: usize = 3;

/// The crossing exponent of a stability change is real (a branch point) when its imaginary part
/// is below this fraction of ω, and half of ω (period doubling, multiplier −1) when within this
/// fraction of ω/2; else a torus bifurcation. Hill's method resolves Im σ to well within 5 %.
pub const CLASSIFY_FREQUENCY_TOL: f64 = 0.05;

impl Continuer<'_> {
    fn model(&self, rho: f64) -> Result<AtSpeed, Error> {
        self.sys.at(rho * self.un_l)
    }

    /// R(z) into r (n entries).
    fn residual(&self, z: &Vector, r: &mut Vector) -> Result<(), Error> {
        let model = self.model(z[self.n])?;
        residual(&model, &self.layout, &z[..self.n], &mut r[..self.n]);
        Ok(())
    }

    /// ∂R/∂z into the first n rows and n + 1 columns of `jac`.
    fn jacobian(&self, z: &Vector, jac: &mut Matrix) -> Result<(), Error> {
        let n = self.n;
        let rho = z[n];
        let model = self.model(rho)?;
        jacobian(&model, &self.layout, &z[..n], jac);
        let h = SPEED_DERIVATIVE_STEP * rho;
        let (mut rp, mut rm) = ([0.0; MAX_UNKNOWNS], [0.0; MAX_UNKNOWNS]);
        residual(&self.model(rho + h)?, &self.layout, &z[..n], &mut rp[..n]);
        residual(&self.model(rho - h)?, &self.layout, &z[..n], &mut rm[..n]);
        for i in 0..n {
            jac[i][n] = (rp[i] - rm[i]) / (2.0 * h);
        }
        Ok(())
    }

    /// Newton on R(z) = 0, c·z = value from `z`. Returns the iterations used.
    fn correct(&self, z: &mut Vector, c: &Vector, value: f64) -> Result<usize, Error> {
        let n = self.n;
        let mut r = [0.0; MAX_UNKNOWNS];
        let mut jac = Box::new([[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS]);
        for it in 1..=CORRECTOR_MAX_ITERATIONS {
            self.residual(z, &mut r)?;
            r[n] = dot(c, z, n + 1) - value;
            self.jacobian(z, &mut jac)?;
            jac[n][..=n].copy_from_slice(&c[..=n]);
            let mut step = [0.0; MAX_UNKNOWNS];
            for i in 0..=n {
                step[i] = -r[i];
            }
            lu_solve(&mut jac, n + 1, &mut step[..=n]).map_err(|_| Error::NoConvergence {
                what: "continuation corrector (singular Jacobian)",
                iterations: it,
                residual: norm(&r, n + 1),
            })?;
            for i in 0..=n {
                z[i] += step[i];
            }
            if !z[..=n].iter().all(|v| v.is_finite()) {
                break;
            }
            if norm(&step, n + 1) <= CORRECTOR_STEP_TOL * (1.0 + norm(z, n + 1)) {
                return Ok(it);
            }
        }
        Err(Error::NoConvergence {
            what: "continuation corrector",
            iterations: CORRECTOR_MAX_ITERATIONS,
            residual: norm(&r, n + 1),
        })
    }

    /// The unit tangent at z, oriented along `previous`.
    fn tangent(&self, z: &Vector, previous: &Vector) -> Result<Vector, Error> {
        let n = self.n;
        let mut jac = Box::new([[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS]);
        self.jacobian(z, &mut jac)?;
        jac[n][..=n].copy_from_slice(&previous[..=n]);
        let mut t = [0.0; MAX_UNKNOWNS];
        t[n] = 1.0;
        lu_solve(&mut jac, n + 1, &mut t[..=n]).map_err(|_| Error::NoConvergence {
            what: "continuation tangent (singular Jacobian)",
            iterations: 1,
            residual: f64::NAN,
        })?;
        let s = norm2(&t, n + 1);
        for v in t.iter_mut().take(n + 1) {
            *v /= s;
        }
        Ok(t)
    }

    /// The branch point at z (stability not yet computed), with U* = z_ρ × `flutter_speed`.
    fn point(&self, z: &Vector, flutter_speed: f64, label: Option<Label>) -> Result<BranchPoint, Error> {
        let n = self.n;
        let sol = self.solution(z)?;
        let ext = sol.extent();
        Ok(BranchPoint {
            speed_ratio: z[n],
            speed: z[n] * flutter_speed,
            amplitude_deg: ext.amplitude.to_degrees(),
            mean_deg: ext.mean.to_degrees(),
            plunge_amplitude: ext.plunge_amplitude,
            frequency_ratio: sol.frequency_ratio(),
            stable: None,
            leading_exponent: None,
            label,
            label_at: label.map(|_| z[n]),
            truncation: sol.truncation(),
            solution: Some(sol),
        })
    }

    fn solution(&self, z: &Vector) -> Result<HarmonicBalance, Error> {
        let (fourier, omega) = unpack(&self.layout, &z[..self.n]);
        Ok(HarmonicBalance {
            layout: self.layout,
            fourier,
            omega,
            speed_normal: z[self.n] * self.un_l,
            residual: 0.0,
            iterations: 0,
        })
    }
}

fn dot(a: &Vector, b: &Vector, n: usize) -> f64 {
    a[..n].iter().zip(&b[..n]).map(|(x, y)| x * y).sum()
}
fn norm(a: &Vector, n: usize) -> f64 {
    a[..n].iter().fold(0.0, |m, x| m.max(x.abs()))
}
fn norm2(a: &Vector, n: usize) -> f64 {
    a[..n].iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Floquet exponents (per τ, largest real part first) of a harmonic-balance solution: by the
/// monodromy matrix along the balanced orbit ([`crate::floquet::monodromy_exponents`], converged in its steps),
/// or by Hill's method with perturbation harmonics up to N = H + 4, at least 8
/// ([`hill_harmonics`]): a perturbation of an orbit carrying harmonics up to H needs a few more
/// than H to resolve the physical exponents (checked against the monodromy matrix in the tests).
pub fn stability(sys: &Aeroelastic, sol: &HarmonicBalance, method: Method) -> Result<[Complex64; 8], Error> {
    let (ex, _) = stability_near(Wing::One(sys), sol, method, 1.0)?;
    Ok(core::array::from_fn(|i| ex[i]))
}

/// The 4(N + M) Floquet exponents (per τ, largest real part first) of a balanced orbit of the
/// several-mode system: by its monodromy matrix ([`crate::floquet::monodromy_exponents_of_several`])
/// or by Hill's method on the full state ([`crate::multimode::hill_exponents`]).
pub fn stability_of_several(
    sys: &crate::multimode::ModalSystem,
    sol: &HarmonicBalance,
    method: Method,
) -> Result<Vec<Complex64>, Error> {
    Ok(stability_near(Wing::Several(sys), sol, method, 1.0)?.0)
}

/// [`stability`] with the leading multiplier's size expected near `growth` (a neighbour's on the
/// branch, for the monodromy matrix's steps: [`crate::floquet::monodromy_exponents_near`]);
/// returns the exponents (8, or 4(N + M) for several modes) and this orbit's leading multiplier
/// size.
fn stability_near(
    sys: Wing<'_>,
    sol: &HarmonicBalance,
    method: Method,
    growth: f64,
) -> Result<(Vec<Complex64>, f64), Error> {
    match (sys, method) {
        (Wing::One(s), Method::Monodromy) => {
            let m = crate::floquet::monodromy_exponents_near(&s.at_speed_normal(sol.speed_normal)?, sol, growth)?;
            Ok((m.exponents.to_vec(), m.growth))
        }
        (Wing::One(s), Method::Hill) => {
            let model = s.at_speed_normal(sol.speed_normal)?;
            Ok((hill_exponents(&model, sol, hill_harmonics(sol.layout.order()))?.to_vec(), 1.0))
        }
        (Wing::Several(m), Method::Monodromy) => {
            let r = crate::floquet::monodromy_exponents_of_several(m, sol, growth)?;
            Ok((r.exponents, r.growth))
        }
        (Wing::Several(m), Method::Hill) => Ok((crate::multimode::hill_exponents(m, sol)?, 1.0)),
    }
}

/// Perturbation harmonics Hill's method carries beyond the orbit's highest harmonic H: a
/// perturbation of an orbit with harmonics up to H needs a few more to resolve the physical
/// exponents (four, checked against the monodromy matrix in the tests).
pub const HILL_EXTRA_HARMONICS: usize = 4;

/// The Hill truncation used for an orbit with highest harmonic `order`.
pub fn hill_harmonics(order: usize) -> usize {
    (order + HILL_EXTRA_HARMONICS).max(crate::floquet::DEFAULT_HILL_HARMONICS)
}

/// Continues the LCO branch of `case` from its flutter (Hopf) point up to `options.to`.
pub fn branch(case: &Case, options: &BranchOptions) -> Result<Branch, Error> {
    branch_with(case, options, &Control::NONE)
}

/// Checks the settings of a branch: every loop of the continuation is bounded by them
/// (`max_points` points, each after at most log₂(`max_step`/`min_step`) halvings).
fn check_branch_options(o: &BranchOptions) -> Result<(), Error> {
    match o.from {
        None => check_to(o.to)?,
        Some(from) => {
            for (name, v) in [("from", from), ("to", o.to)] {
                if !(v.is_finite() && v > 0.0 && v <= MAX_SPEED_RATIO) {
                    return Err(Error::InvalidArgument {
                        name,
                        value: v,
                        allowed: "must be a speed ratio > 0 and <= 100 (a branch started with from)",
                    });
                }
            }
            if o.to == from {
                return Err(Error::InvalidArgument { name: "to", value: o.to, allowed: "must differ from from" });
            }
        }
    }
    let positive = |name: &'static str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(Error::InvalidArgument { name, value: v, allowed: "must be a finite number > 0" })
        }
    };
    positive("start_amplitude", o.start_amplitude)?;
    if o.start_amplitude > crate::integrate::THETA_BOUND {
        return Err(Error::InvalidArgument {
            name: "start_amplitude",
            value: o.start_amplitude,
            allowed: "must be a pitch amplitude <= 2 pi rad (small: the branch starts at the Hopf point)",
        });
    }
    positive("step", o.step)?;
    positive("min_step", o.min_step)?;
    positive("max_step", o.max_step)?;
    if !(o.min_step <= o.step && o.step <= o.max_step) {
        return Err(Error::InvalidArgument {
            name: "step",
            value: o.step,
            allowed: "must lie within min_step <= step <= max_step",
        });
    }
    if o.max_points < 3 {
        return Err(Error::InvalidArgument {
            name: "max_points",
            value: o.max_points as f64,
            allowed: "must be >= 3 (the Hopf point and the two starting points)",
        });
    }
    crate::sweep::check_points(o.max_points as f64, "lower max_points")
}

/// A speed ratio to continue or sweep up to: finite, above 1 and at most [`MAX_SPEED_RATIO`].
fn check_to(to: f64) -> Result<(), Error> {
    if !(to.is_finite() && to > 1.0) {
        return Err(Error::InvalidArgument { name: "to", value: to, allowed: "must be a finite speed ratio > 1" });
    }
    if to > MAX_SPEED_RATIO {
        return Err(Error::InvalidArgument {
            name: "to",
            value: to,
            allowed: "must be a speed ratio <= 100: far above flutter the incompressible strip model means nothing",
        });
    }
    Ok(())
}

/// [`branch`] under a [`Control`]: the stop flag is polled before every continuation step and
/// every stability point; a stop returns [`Error::Interrupted`].
pub fn branch_with(case: &Case, options: &BranchOptions, control: &Control<'_>) -> Result<Branch, Error> {
    let (one, several);
    let sys = if crate::galerkin::ModeCounts::of(case).single() {
        one = Aeroelastic::new(case)?;
        Wing::One(&one)
    } else {
        several = crate::multimode::ModalSystem::new(case)?;
        Wing::Several(&several)
    };
    let o = options;
    check_branch_options(o)?;
    let layout = Layout::new(o.set, o.harmonics)?;
    if let Some(from) = o.from {
        return branch_from(sys, o, layout, from, control);
    }
    if !case.springs.smooth() {
        return Err(Error::NonSmooth {
            what: "a branch from the Hopf point",
            instead: "a freeplay LCO has no small-amplitude onset: start the branch from a speed (from, --from)",
        });
    }
    if case.springs.laws().iter().all(|l| l.is_linear()) {
        return Err(Error::NoHopf {
            what: "the springs are linear (gamma_alpha = gamma_xi = 0): at the flutter speed the amplitude is \
                   unbounded and no limit cycle exists; give a cubic stiffness",
        });
    }
    let fl = sys.flutter()?;
    match fl.kind {
        FlutterKind::Flutter => {}
        FlutterKind::Divergence => {
            return Err(Error::NoHopf { what: "the linear boundary is divergence, not flutter" });
        }
        FlutterKind::Stable => return Err(Error::NoFlutter { up_to: fl.speed }),
    }
    let n = layout.unknowns();
    let c = Continuer { sys, layout, un_l: fl.speed_normal, n };
    let omega0 = fl.eigenvalue.im;
    let a_slot = layout.slot(PITCH, 1, false);

    // First two points at fixed first-harmonic pitch amplitude.
    let mut e = [0.0; MAX_UNKNOWNS];
    e[a_slot] = 1.0;
    let start = |amp: f64, guess: Option<&Vector>| -> Result<Vector, Error> {
        let mut z = match guess {
            Some(g) => {
                let mut z = *g;
                let s = amp / g[a_slot];
                for i in 0..n {
                    if i != layout.omega_slot() {
                        z[i] *= s;
                    }
                }
                z
            }
            None => {
                let g = guess_from_mode(layout, fl.speed_normal, omega0, fl.eigenvector[0], amp);
                let mut z = [0.0; MAX_UNKNOWNS];
                pack(&layout, &g.fourier, g.omega, &mut z[..n]);
                z[n] = 1.0;
                z
            }
        };
        c.correct(&mut z, &e, amp)?;
        Ok(z)
    };
    let a0 = o.start_amplitude;
    let z0 = start(a0, None)?;
    let z1 = start(2.0 * a0, Some(&z0))?;
    let hopf_coefficient = (z1[n] - 1.0) / (4.0 * a0 * a0);
    let criticality = if z1[n] >= z0[n] { Criticality::Supercritical } else { Criticality::Subcritical };

    let mut points = vec![BranchPoint {
        speed_ratio: 1.0,
        speed: fl.speed,
        amplitude_deg: 0.0,
        mean_deg: 0.0,
        plunge_amplitude: 0.0,
        frequency_ratio: fl.frequency_ratio,
        stable: None,
        leading_exponent: None,
        label: Some(Label::Hopf),
        label_at: Some(1.0),
        truncation: 0.0,
        solution: None,
    }];
    let make_point = |z: &Vector, label: Option<Label>| c.point(z, fl.speed, label);
    points.push(make_point(&z0, None)?);
    points.push(make_point(&z1, None)?);

    let mut t = [0.0; MAX_UNKNOWNS];
    for i in 0..=n {
        t[i] = z1[i] - z0[i];
    }
    let s = norm2(&t, n + 1);
    t.iter_mut().take(n + 1).for_each(|v| *v /= s);
    let t = c.tangent(&z1, &t)?;
    let end = follow(
        &c,
        o,
        control,
        &mut points,
        z1,
        t,
        &make_point,
        &|z: &Vector| {
            if z[n] >= o.to {
                Some(BranchEnd::Reached)
            } else if z[n] < TURNED_BACK_RATIO {
                Some(BranchEnd::TurnedBack)
            } else {
                None
            }
        },
        None,
    )?;
    if o.stability {
        label_stability(sys, &mut points, o.floquet, control)?;
    }
    Ok(Branch { flutter: fl, criticality, hopf_coefficient, points, end })
}

/// Bisections of the arclength locating where a branch meets a boundary it ends at (the
/// grazing of a gap's edge): 2⁻⁴⁰ of the step.
pub const BOUNDARY_BISECTIONS: usize = 40;

/// A boundary a branch from a speed ends at: `past` says a point lies beyond it, `on` that a
/// point lies on it (within [`GRAZING_TOL`]).
struct Boundary<'a> {
    past: &'a dyn Fn(&Vector) -> bool,
    on: &'a dyn Fn(&Vector) -> bool,
}

/// A located grazing point lies on the gap's edge when the orbit overshoots the surface by
/// less than this fraction of the gap's width (the crossings are bracketed on
/// [`crate::harmonic_balance::CROSSING_SAMPLES_PER_PERIOD`] samples per period of the top
/// harmonic, so an orbit overshooting by less than ~1e-5 of its amplitude already counts as
/// not crossing).
pub const GRAZING_TOL: f64 = 1e-3;

/// Builds a branch point from the unknowns and a label.
type MakePoint<'a> = dyn Fn(&Vector, Option<Label>) -> Result<BranchPoint, Error> + 'a;

/// Pseudo-arclength continuation from z (unit tangent t) until `stop` names an end, or the
/// branch passes the boundary `past` (located, [`BranchEnd::Grazing`]), the
/// step falls below its minimum or the point limit is reached; folds on the way are located
/// and labelled. Appends the points.
#[allow(clippy::too_many_arguments)]
fn follow(
    c: &Continuer<'_>,
    o: &BranchOptions,
    control: &Control<'_>,
    points: &mut Vec<BranchPoint>,
    mut z: Vector,
    mut t: Vector,
    make_point: &MakePoint<'_>,
    stop: &dyn Fn(&Vector) -> Option<BranchEnd>,
    boundary: Option<&Boundary<'_>>,
) -> Result<BranchEnd, Error> {
    let n = c.n;
    let layout = c.layout;
    let motion = |z: &Vector| {
        let w = layout.omega_slot();
        z[..n].iter().enumerate().filter(|(i, _)| *i != w).fold(0.0f64, |m, (_, v)| m.max(v.abs()))
    };
    let mut ds = o.step;
    let end = loop {
        if control.stopped() {
            return Err(Error::Interrupted);
        }
        if points.len() >= o.max_points {
            break BranchEnd::MaxPoints;
        }
        let mut zp = z;
        for i in 0..=n {
            zp[i] += ds * t[i];
        }
        let value = dot(&t, &zp, n + 1);
        let mut zn = zp;
        let corrected = c.correct(&mut zn, &t, value);
        // The boundary a branch from a speed ends at (grazing), passed by this step when the
        // corrected point is past it or collapsed onto the equilibrium (which for freeplay
        // solves the balance everywhere: no motion inside the gap): located by bisection on the
        // arclength, and the end if the last point inside lies on it; otherwise the step is
        // too long (it jumped onto the equilibrium) and is halved.
        if let (Ok(_), Some(b)) = (&corrected, boundary) {
            let size = motion(&z);
            let beyond = |zm: &Vector| motion(zm) < EQUILIBRIUM_FRACTION * size || (b.past)(zm);
            if beyond(&zn) {
                let (mut lo, mut hi, mut last) = (0.0, ds, z);
                for _ in 0..BOUNDARY_BISECTIONS {
                    let mid = 0.5 * (lo + hi);
                    let mut zm = z;
                    for i in 0..=n {
                        zm[i] += mid * t[i];
                    }
                    let value = dot(&t, &zm, n + 1);
                    match c.correct(&mut zm, &t, value) {
                        Ok(_) if !beyond(&zm) => {
                            lo = mid;
                            last = zm;
                        }
                        _ => hi = mid,
                    }
                }
                if lo > 0.0 && (b.on)(&last) {
                    points.push(make_point(&last, None)?);
                    break BranchEnd::Grazing;
                }
                ds *= 0.5;
                if ds < o.min_step {
                    break BranchEnd::StepTooSmall;
                }
                continue;
            }
        }
        let ok = corrected.and_then(|it| {
            let sol_ok = zn[layout.omega_slot()] > 0.0;
            let tn = c.tangent(&zn, &t)?;
            // Reject steps that turn the tangent by more than ~35°: the predictor jumped.
            if !sol_ok || dot(&tn, &t, n + 1) < MIN_TANGENT_COSINE {
                return Err(Error::NoConvergence { what: "continuation step", iterations: it, residual: f64::NAN });
            }
            Ok((it, tn))
        });
        match ok {
            Err(_) => {
                ds *= 0.5;
                if ds < o.min_step {
                    break BranchEnd::StepTooSmall;
                }
            }
            Ok((it, tn)) => {
                if t[n] * tn[n] < 0.0 {
                    let zf = locate_fold(c, &z, &t, ds)?;
                    // A branch from a speed also ends at a located turning point that is an
                    // end (the Hopf point, where the amplitude passes zero and the speed turns).
                    if boundary.is_some()
                        && let Some(end) = stop(&zf)
                    {
                        if end != BranchEnd::Equilibrium {
                            points.push(make_point(&zf, None)?);
                        }
                        break end;
                    }
                    points.push(make_point(&zf, Some(Label::Fold))?);
                }
                // The equilibrium a branch from a speed may shrink onto is no point of it.
                let end = stop(&zn);
                if end != Some(BranchEnd::Equilibrium) {
                    points.push(make_point(&zn, None)?);
                }
                z = zn;
                t = tn;
                ds = if it <= FAST_CORRECTOR_ITERATIONS {
                    (ds * STEP_GROWTH).min(o.max_step)
                } else if it >= SLOW_CORRECTOR_ITERATIONS {
                    ds * STEP_SHRINK
                } else {
                    ds
                };
                if let Some(end) = end {
                    break end;
                }
            }
        }
    };
    Ok(end)
}

/// The least and greatest value of the series of degree of freedom `dof` over a period, on
/// [`crate::harmonic_balance::EXTENT_SAMPLES_PER_PERIOD`] samples per period of the top
/// harmonic (for the grazing test: its error, the square of the spacing, is far below it).
fn series_range(sol: &HarmonicBalance, dof: usize) -> (f64, f64) {
    let m = sol.layout.order();
    let ns = 4 * crate::harmonic_balance::EXTENT_SAMPLES_PER_PERIOD * (m + 1);
    (0..ns).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), i| {
        let v = sol.fourier.value(dof, core::f64::consts::TAU * i as f64 / ns as f64, m);
        (lo.min(v), hi.max(v))
    })
}

/// The switching surfaces of degree of freedom `dof` (0 plunge ξ₁, 1 pitch θ₁) of the restoring
/// laws, in the state's units; `None` for a smooth law.
fn surfaces(laws: &[crate::restoring::Law; 2], dof: usize) -> Option<[f64; 2]> {
    laws[dof].piecewise().map(|p| p.surfaces())
}

/// Which switching surfaces of the piecewise springs `laws` the orbit of `sol` crosses:
/// `[dof][surface]`.
fn surfaces_crossed(laws: &[crate::restoring::Law; 2], sol: &HarmonicBalance) -> [[bool; 2]; 2] {
    let mut out = [[false; 2]; 2];
    let mut buf = [0.0; crate::harmonic_balance::MAX_CROSSINGS];
    for (dof, row) in out.iter_mut().enumerate() {
        if let Some(levels) = surfaces(laws, dof) {
            for (slot, level) in row.iter_mut().zip(levels) {
                *slot =
                    crate::harmonic_balance::crossings(&sol.fourier, dof, sol.layout.order(), &[level], &mut buf) > 0;
            }
        }
    }
    out
}

/// The limit cycle a branch from U/U_L = `from` starts on: the harmonic balance seeded, in this
/// order until one converges, from the period-1 LCO a time-domain run from the case's initial
/// condition settles into, from the describing function (a centred piecewise law:
/// [`crate::harmonic_balance::guess_from_describing_function`]), and from the linear flutter
/// mode with [`crate::harmonic_balance::MODE_START_AMPLITUDE`] of pitch.
fn start_at(sys: &Aeroelastic, fl: &Flutter, from: f64, layout: Layout) -> Result<HarmonicBalance, Error> {
    use crate::harmonic_balance::{
        HbOptions, MODE_START_AMPLITUDE, guess_from_describing_function, guess_from_state, solve,
    };
    let speed = from * fl.speed;
    let model = sys.at_speed(speed)?;
    let options = HbOptions::default();
    let run = crate::lco::measure(&model, &crate::integrate::initial_state(sys.case()), true, &Default::default())?;
    let mut last = None;
    if let (crate::lco::LcoKind::Lco, 1, Some(w)) = (run.kind, run.period_k, run.frequency_ratio) {
        match solve(&model, &guess_from_state(&model, layout, &run.state, w / model.speed_normal())?, &options) {
            Ok(s) => return Ok(s),
            Err(e) => last = Some(e),
        }
    }
    if let Some(g) = guess_from_describing_function(sys, speed, layout)? {
        match solve(&model, &g, &options) {
            Ok(s) => return Ok(s),
            Err(e) => last = Some(e),
        }
    }
    let g = guess_from_mode(layout, model.speed_normal(), fl.eigenvalue.im, fl.eigenvector[0], MODE_START_AMPLITUDE);
    solve(&model, &g, &options).map_err(|e| last.unwrap_or(e))
}

/// [`start_at`] for several modes: the condensed balance seeded from the period-1 LCO the
/// time-domain run of the full state from the case's initial condition settles into (its ξ₁
/// and θ₁ over one period), else from the linear flutter mode with
/// [`crate::harmonic_balance::MODE_START_AMPLITUDE`] of pitch.
fn start_at_several(
    m: &crate::multimode::ModalSystem,
    fl: &Flutter,
    from: f64,
    layout: Layout,
) -> Result<HarmonicBalance, Error> {
    crate::modal::for_state_dim(m.counts(), StartSeveral { m, fl, from, layout })
}

struct StartSeveral<'a> {
    m: &'a crate::multimode::ModalSystem,
    fl: &'a Flutter,
    from: f64,
    layout: Layout,
}

impl crate::modal::ForStateDim for StartSeveral<'_> {
    type Output = HarmonicBalance;
    fn with<const S: usize>(self) -> Result<HarmonicBalance, Error> {
        use crate::harmonic_balance::{HbOptions, MODE_START_AMPLITUDE, guess_from_state_of, solve};
        let (m, fl, layout) = (self.m, self.fl, self.layout);
        let un = self.from * fl.speed_normal;
        let model = crate::modal::ModalModel::<S>::with_integrals(m.case(), m.integrals(), un)?;
        let condensed = crate::multimode::CondensedSystem::new(m, un);
        let options = HbOptions::default();
        let x0 = crate::modal::initial_state::<S>(m.case());
        let (run, state) = crate::lco::measure_of(&model, &x0, true, &Default::default(), &Control::NONE)?;
        let mut last = None;
        if let (crate::lco::LcoKind::Lco, 1, Some(w)) = (run.kind, run.period_k, run.frequency_ratio) {
            match solve(&condensed, &guess_from_state_of(&model, layout, &state, w / un)?, &options) {
                Ok(s) => return Ok(s),
                Err(e) => last = Some(e),
            }
        }
        let g = guess_from_mode(layout, un, fl.eigenvalue.im, fl.eigenvector[0], MODE_START_AMPLITUDE);
        solve(&condensed, &g, &options).map_err(|e| last.unwrap_or(e))
    }
}

/// A branch started from the limit cycle at U/U_L = `from` ([`start_at`]) and continued towards `options.to`, through folds, until it reaches
/// `to`, grazes a switching surface ([`BranchEnd::Grazing`]) or grows unbounded
/// ([`BranchEnd::Unbounded`]). The start for piecewise-linear springs, whose LCOs exist below
/// the outer linear flutter speed U_L and have no small-amplitude Hopf onset: the branch's
/// `criticality` is then [`Criticality::Subcritical`] (LCOs below U_L) and its
/// `hopf_coefficient` NaN. Smooth springs may start here too.
fn branch_from(
    wing: Wing<'_>,
    o: &BranchOptions,
    layout: Layout,
    from: f64,
    control: &Control<'_>,
) -> Result<Branch, Error> {
    let fl = wing.flutter()?;
    if fl.kind == FlutterKind::Stable {
        return Err(Error::NoFlutter { up_to: fl.speed });
    }
    let n = layout.unknowns();
    let c = Continuer { sys: wing, layout, un_l: fl.speed_normal, n };
    let first = match wing {
        Wing::One(sys) => start_at(sys, &fl, from, layout)?,
        Wing::Several(m) => start_at_several(m, &fl, from, layout)?,
    };
    let laws = wing.case().springs.laws();
    let mut z0 = [0.0; MAX_UNKNOWNS];
    pack(&layout, &first.fourier, first.omega, &mut z0[..n]);
    z0[n] = from;
    let start_crossed = surfaces_crossed(&laws, &first);
    let start_size = {
        let e = first.extent();
        e.amplitude.max(e.plunge_amplitude)
    };
    let make_point = |z: &Vector, label: Option<Label>| c.point(z, fl.speed, label);
    let mut points = vec![make_point(&z0, None)?];
    let down = o.to < from;
    let mut toward = [0.0; MAX_UNKNOWNS];
    toward[n] = if down { -1.0 } else { 1.0 };
    let t0 = c.tangent(&z0, &toward)?;
    let stop = |z: &Vector| -> Option<BranchEnd> {
        if (down && z[n] <= o.to) || (!down && z[n] >= o.to) {
            return Some(BranchEnd::Reached);
        }
        let sol = c.solution(z).ok()?;
        let size = sol.extent();
        if size.amplitude > crate::integrate::THETA_BOUND {
            return Some(BranchEnd::Unbounded);
        }
        if size.amplitude.max(size.plunge_amplitude) < crate::harmonic_balance::EQUILIBRIUM_FRACTION * start_size {
            return Some(BranchEnd::Equilibrium);
        }
        None
    };
    // Past the grazing point: the orbit no longer crosses a switching surface it crossed at
    // the start.
    let grazed = |z: &Vector| -> bool {
        match c.solution(z) {
            Ok(sol) => {
                let now = surfaces_crossed(&laws, &sol);
                (0..2).any(|d| (0..2).any(|k| start_crossed[d][k] && !now[d][k]))
            }
            _ => false,
        }
    };
    // On the gap's edge: the orbit overshoots every surface it crossed at the start by less
    // than GRAZING_TOL of the gap, or no longer reaches one.
    let on_edge = |z: &Vector| -> bool {
        let Ok(sol) = c.solution(z) else { return false };
        (0..2).any(|d| {
            let Some([s1, s2]) = surfaces(&laws, d) else { return false };
            let (lo, hi) = series_range(&sol, d);
            let tol = GRAZING_TOL * (s2 - s1).max(f64::MIN_POSITIVE);
            (start_crossed[d][0] && lo - s1 > -tol) || (start_crossed[d][1] && hi - s2 < tol)
        })
    };
    let boundary = Boundary { past: &grazed, on: &on_edge };
    let end = follow(&c, o, control, &mut points, z0, t0, &make_point, &stop, Some(&boundary))?;
    if o.stability {
        label_stability(wing, &mut points, o.floquet, control)?;
    }
    Ok(Branch { flutter: fl, criticality: Criticality::Subcritical, hopf_coefficient: f64::NAN, points, end })
}

/// Floquet exponents of every point (in parallel: each point is independent), then labels
/// where the stability changes away from a fold.
fn label_stability(
    sys: Wing<'_>,
    points: &mut [BranchPoint],
    method: Method,
    control: &Control<'_>,
) -> Result<(), Error> {
    use rayon::prelude::*;
    // Contiguous runs of points, one per thread, each in order along the arclength so that a
    // point's steps start from its neighbour's multiplier (an unstable stretch is then
    // integrated once per point, not twice).
    let run = points.len().div_ceil(rayon::current_num_threads().max(1)).max(1);
    let exponents: Vec<Option<Vec<Complex64>>> = points
        .par_chunks(run)
        .map(|chunk| {
            let mut growth = 1.0;
            let mut out = Vec::with_capacity(chunk.len());
            for p in chunk {
                if control.stopped() {
                    return Err(Error::Interrupted);
                }
                out.push(match p.solution.as_ref() {
                    Some(s) => {
                        let (ex, g) = stability_near(sys, s, method, growth)?;
                        growth = g;
                        Some(ex)
                    }
                    None => None,
                });
            }
            Ok(out)
        })
        .collect::<Result<Vec<_>, Error>>()?
        .into_iter()
        .flatten()
        .collect();
    for (p, ex) in points.iter_mut().zip(&exponents) {
        if let Some(ex) = ex {
            p.stable = Some(is_stable(ex, STABILITY_TOL));
            p.leading_exponent = Some(leading_real_part(ex));
        }
    }
    for i in 1..points.len() {
        let (prev, now) = (points[i - 1].stable, points[i].stable);
        if let (Some(a), Some(b), Some(ex)) = (prev, now, exponents[i].as_ref()) {
            // A real multiplier passes +1 at every fold: a stability change within three points of
            // one is the fold itself (the exponents are least accurate there).
            let near_fold = points[i.saturating_sub(NEAR_FOLD_POINTS)..(i + NEAR_FOLD_POINTS).min(points.len())]
                .iter()
                .any(|q| q.label == Some(Label::Fold));
            if a != b && !near_fold && points[i].label.is_none() {
                let w = points[i].solution.as_ref().map_or(0.0, |s| s.omega);
                points[i].label = Some(classify(ex, w));
                let (ga, gb) =
                    (points[i - 1].leading_exponent.unwrap_or(0.0), points[i].leading_exponent.unwrap_or(0.0));
                let (ra, rb) = (points[i - 1].speed_ratio, points[i].speed_ratio);
                points[i].label_at = Some(if gb != ga { ra + (rb - ra) * (-ga) / (gb - ga) } else { rb });
                if points[i].label == Some(Label::BranchPoint) {
                    refine_branch_point(sys, points, i);
                }
            }
        }
    }
    Ok(())
}

/// A branch point of the symmetric orbit between points i − 1 and i, located exactly: the
/// speed where the even-harmonic block of the linearisation about the symmetric orbit is
/// singular ([`crate::curves::symmetry_breaking_at`]). Kept as interpolated from the exponents
/// where the orbits are not symmetric or the solve lands outside the pair.
fn refine_branch_point(sys: Wing<'_>, points: &mut [BranchPoint], i: usize) {
    let (Some(guess), Some(at)) = (points[i].solution.as_ref(), points[i].label_at) else { return };
    let flutter_speed = points[i].speed / points[i].speed_ratio;
    let (lo, hi) = {
        let (a, b) = (points[i - 1].speed_ratio, points[i].speed_ratio);
        (a.min(b), a.max(b))
    };
    if let Ok(Some((speed, _))) = crate::curves::symmetry_breaking_at(sys.case(), guess, at * flutter_speed) {
        let ratio = speed / flutter_speed;
        if (lo..=hi).contains(&ratio) {
            points[i].label_at = Some(ratio);
        }
    }
}

/// Locates a fold between z (tangent t) and the point at arclength ds: Brent's method on the
/// ρ-component of the tangent against the arclength (flushed to zero below [`FOLD_TANGENT_TOL`],
/// which ends the search there).
fn locate_fold(c: &Continuer<'_>, z: &Vector, t: &Vector, ds: f64) -> Result<Vector, Error> {
    let n = c.n;
    let at = |s: f64| -> Result<(Vector, f64), Error> {
        let mut zp = *z;
        for i in 0..=n {
            zp[i] += s * t[i];
        }
        let value = dot(t, &zp, n + 1);
        let mut zc = zp;
        c.correct(&mut zc, t, value)?;
        let tc = c.tangent(&zc, t)?;
        Ok((zc, tc[n]))
    };
    let flushed = |v: f64| if v.abs() < FOLD_TANGENT_TOL { 0.0 } else { v };
    let (z_end, t_end) = at(ds)?;
    let root = brent(
        |s| Ok::<_, Error>(flushed(at(s)?.1)),
        0.0,
        ds,
        flushed(t[n]),
        flushed(t_end),
        FOLD_ARCLENGTH_TOL * ds.abs(),
        FOLD_MAX_ITERATIONS,
    )?;
    match root {
        Some(s) if s == ds => Ok(z_end),
        Some(s) => Ok(at(s)?.0),
        None => Ok(z_end),
    }
}

/// Classifies a stability change by the crossing exponent (the leading one besides the phase
/// mode) at the point past it; `w` is the orbit's ω per τ.
fn classify(ex: &[Complex64], w: f64) -> Label {
    let ph = phase_mode(ex);
    let (_, lead) = ex
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != ph)
        .max_by(|a, b| a.1.re.total_cmp(&b.1.re))
        .expect("at least eight exponents");
    let im = lead.im.abs();
    if im < CLASSIFY_FREQUENCY_TOL * w {
        Label::BranchPoint
    } else if (im - 0.5 * w).abs() < CLASSIFY_FREQUENCY_TOL * w {
        Label::PeriodDoubling
    } else {
        Label::NeimarkSacker
    }
}

/// Jump speeds and bistable ranges implied by a branch's stable segments. A stable segment
/// that ends at a fold (or a period-doubling or torus bifurcation) forces a jump; one that ends
/// at a branch point hands over to the bifurcating branch (for the supercritical pitchfork of
/// symmetric LCOs, continuously), so it is listed among the bifurcations, not the jumps.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchJumps {
    /// Speed ratios where a stable segment ends on increasing speed (the response must jump).
    pub up: Vec<f64>,
    /// Speed ratios where a stable segment ends on decreasing speed.
    pub down: Vec<f64>,
    /// Ranges of speed ratio where two stable LCOs coexist.
    pub bistable: Vec<(f64, f64)>,
}

/// Reads the jumps off a branch: its stable segments, their ends, and their overlaps.
pub fn jumps_of(branch: &Branch, to: f64) -> BranchJumps {
    // (lo, hi, starts at the Hopf point, reaches the end, ends at a branch point)
    let mut segments: Vec<(f64, f64, bool, bool, bool)> = Vec::new();
    let pts = &branch.points;
    let mut i = 0;
    while i < pts.len() {
        if pts[i].stable == Some(true) {
            let start = i;
            while i + 1 < pts.len() && pts[i + 1].stable == Some(true) {
                i += 1;
            }
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for p in &pts[start..=i] {
                lo = lo.min(p.speed_ratio);
                hi = hi.max(p.speed_ratio);
            }
            let from_hopf = start <= 1 || pts[start - 1].label == Some(Label::Hopf);
            if from_hopf {
                lo = 1.0;
            }
            let to_end = i + 1 == pts.len() && hi >= to;
            let at_branch_point = pts.get(i + 1).is_some_and(|q| q.label == Some(Label::BranchPoint));
            segments.push((lo, hi, from_hopf, to_end, at_branch_point));
        }
        i += 1;
    }
    let up = segments.iter().filter(|s| !s.3 && !s.4).map(|s| s.1).collect();
    let down = segments.iter().filter(|s| !s.2).map(|s| s.0).collect();
    let mut bistable = Vec::new();
    for (a, sa) in segments.iter().enumerate() {
        for sb in &segments[a + 1..] {
            let (lo, hi) = (sa.0.max(sb.0), sa.1.min(sb.1));
            if lo < hi {
                bistable.push((lo, hi));
            }
        }
    }
    BranchJumps { up, down, bistable }
}

/// Jumps and hysteresis of a case: read off the continued branch and confirmed by continued
/// time-domain sweeps up and down in speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Jumps {
    /// The branch's reading.
    pub branch: BranchJumps,
    /// Bifurcations along the branch other than folds: (label, speed ratio).
    pub bifurcations: Vec<(Label, f64)>,
    /// Jumps seen in the time domain raising the speed.
    pub up: Vec<f64>,
    /// Jumps seen in the time domain lowering the speed.
    pub down: Vec<f64>,
    /// The up sweep.
    pub up_sweep: Vec<crate::sweep::SweepPoint>,
    /// The down sweep.
    pub down_sweep: Vec<crate::sweep::SweepPoint>,
}

/// Settings of [`jumps`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JumpOptions {
    /// The branch to read jumps from.
    pub branch: BranchOptions,
    /// Speed-ratio step of the time-domain sweeps.
    pub step: f64,
    /// Lowest speed ratio of the sweeps.
    pub from: f64,
    /// Relative change in amplitude or frequency that counts as a jump.
    pub threshold: f64,
    /// Measurement settings of each time-domain run.
    pub lco: crate::lco::LcoOptions,
}

impl Default for JumpOptions {
    fn default() -> Self {
        Self {
            branch: BranchOptions::default(),
            step: 0.01,
            from: 1.02,
            threshold: 0.05,
            lco: crate::lco::LcoOptions::default(),
        }
    }
}

/// Finds the jump speeds and bistable ranges of a case from its continued branch, and confirms
/// them with time-domain sweeps up to `options.branch.to` and back down.
///
/// The sweeps' size is checked before anything runs: at most
/// [`MAX_SWEEP_POINTS`](crate::sweep::MAX_SWEEP_POINTS) speeds, `to` at most
/// [`MAX_SPEED_RATIO`], and at most [`MAX_SWEEP_STEPS`](crate::sweep::MAX_SWEEP_STEPS) RK4 steps
/// over both sweeps.
pub fn jumps(case: &Case, options: &JumpOptions) -> Result<Jumps, Error> {
    jumps_with(case, options, &Control::NONE)
}

/// [`jumps`] under a [`Control`]: the branch and every time-domain run poll the stop flag (a
/// stop returns [`Error::Interrupted`]); each finished sweep speed ticks the progress.
pub fn jumps_with(case: &Case, options: &JumpOptions, control: &Control<'_>) -> Result<Jumps, Error> {
    let o = options;
    let to = o.branch.to;
    if !(o.step.is_finite() && o.step > 0.0) {
        return Err(Error::InvalidArgument { name: "step", value: o.step, allowed: "must be a finite number > 0" });
    }
    if !(to.is_finite() && to > 1.0) {
        return Err(Error::InvalidArgument { name: "to", value: to, allowed: "must be a finite speed ratio > 1" });
    }
    if !(o.from.is_finite() && o.from > 0.0 && o.from < to) {
        return Err(Error::InvalidArgument {
            name: "from",
            value: o.from,
            allowed: "must be a speed ratio > 0 below to",
        });
    }
    if !(o.threshold.is_finite() && o.threshold > 0.0) {
        return Err(Error::InvalidArgument {
            name: "threshold",
            value: o.threshold,
            allowed: "must be a finite number > 0",
        });
    }
    let how = "raise --step or lower --to";
    let intervals = ((to - o.from) / o.step).round().max(1.0);
    crate::sweep::check_points(intervals + 1.0, how)?;
    check_to(to)?;
    crate::sweep::check_steps(2.0 * (intervals + 1.0), &o.lco, how)?;
    let b = branch_with(case, &o.branch, control)?;
    let read = jumps_of(&b, to);
    let bifurcations = b
        .points
        .iter()
        .filter_map(|p| {
            p.label
                .filter(|l| !matches!(l, Label::Hopf | Label::Fold))
                .map(|l| (l, p.label_at.unwrap_or(p.speed_ratio)))
        })
        .collect();
    let n = intervals as usize;
    let ratios: Vec<f64> = (0..=n).map(|i| o.from + (to - o.from) * i as f64 / n as f64).collect();
    let down_ratios: Vec<f64> = ratios.iter().rev().copied().collect();
    let (up_sweep, down_sweep) = crate::sweep::up_and_down_sweeps(case, &ratios, &down_ratios, &o.lco, control)?;
    Ok(Jumps {
        branch: read,
        bifurcations,
        up: crate::sweep::sweep_jumps(&up_sweep, o.threshold),
        down: crate::sweep::sweep_jumps(&down_sweep, o.threshold),
        up_sweep,
        down_sweep,
    })
}
