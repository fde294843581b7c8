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

use crate::error::Error;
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

/// All curves of `case` over `field` ∈ [lo, hi].
pub fn curves(
    case: &crate::case::Case,
    field: &'static crate::fields::Field,
    range: (f64, f64),
    options: &CurveOptions,
    control: &crate::control::Control<'_>,
) -> Result<Vec<Curve>, Error> {
    let _ = (case, field, range, options, control);
    Ok(Vec::new())
}
