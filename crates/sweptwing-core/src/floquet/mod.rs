//! Stability of periodic orbits: Floquet exponents of a limit cycle, by the monodromy matrix
//! (the default, [`monodromy`](mod@monodromy)) or by Hill's method (the cross-check, [`hill`], std only).
//!
//! A perturbation y of the orbit obeys the variational equations y′ = A(τ) y with A = ∂F/∂X
//! along the orbit, periodic with period T = 2π/ω. Floquet: y = e^(στ) p(τ), p periodic; the
//! multipliers μ = e^(σT) are the eigenvalues of the monodromy matrix Φ(T) (Φ′ = A Φ, Φ(0) = I).
//! One of them is the phase mode, μ = 1 (σ = 0); the orbit is stable when the other seven have
//! |μ| < 1 (Re σ < 0).
//!
//! Exponents are reported per unit τ with the principal logarithm, σ = ln μ / T, so
//! |Im σ| ≤ ω/2: a multiplier −1 (period doubling) shows as Im σ = ω/2, the same convention as
//! Hill's imaginary-part sorting, so both methods give the same eight numbers.

use crate::error::Error;
use num_complex::Complex64;

#[cfg(feature = "std")]
pub mod hill;
pub mod monodromy;
#[cfg(feature = "std")]
pub mod several;

#[cfg(feature = "std")]
pub use hill::{DEFAULT_HILL_HARMONICS, HillSystem, hill_exponents, hill_exponents_of};
pub use monodromy::{
    MAX_SWITCHES, MONODROMY_MAX_STEPS, MONODROMY_MIN_STEPS, MONODROMY_STEP_PHASE, MONODROMY_TOL, Monodromy, Orbit, RK4,
    RK6, TABLEAU, Tableau, fastest_frequency, flow_monodromy, monodromy, monodromy_exponents, monodromy_exponents_near,
    monodromy_steps, monodromy_with, multipliers,
};
#[cfg(feature = "std")]
pub use several::{
    SeveralMonodromy, monodromy_exponents_of_several, monodromy_exponents_with_steps, monodromy_steps_of_several,
};

/// How the Floquet exponents of a limit cycle are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// The monodromy matrix of the variational equations along the orbit, integrated with
    /// enough steps for the multipliers to converge ([`monodromy_exponents`]): a few hundred
    /// steps per orbit at any number of harmonics. The default.
    #[default]
    Monodromy,
    /// Hill's method on the harmonic-balance solution ([`hill_exponents`]): an eigenproblem of
    /// size 8(2N + 1), N = H + 4, whose cost grows as the cube of the harmonics. The
    /// independent cross-check.
    Hill,
}

impl Method {
    /// Every method, in the order users see them.
    pub const ALL: [Self; 2] = [Self::Monodromy, Self::Hill];

    /// The names users see, in the order of [`Method::ALL`].
    pub const NAMES: [&'static str; 2] = [Self::Monodromy.as_str(), Self::Hill.as_str()];

    /// The name users see (`--floquet`, `floquet=`).
    pub const fn as_str(&self) -> &'static str {
        match self {
            Self::Monodromy => "monodromy",
            Self::Hill => "hill",
        }
    }
}

impl core::str::FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        Self::ALL.into_iter().find(|m| m.as_str() == s).ok_or(Error::InvalidArgument {
            name: "floquet",
            value: f64::NAN,
            allowed: "must be monodromy or hill",
        })
    }
}

/// The index of the phase mode among exponents: the one closest to zero.
pub fn phase_mode(exponents: &[Complex64]) -> usize {
    let mut best = 0;
    for (i, e) in exponents.iter().enumerate() {
        if e.norm() < exponents[best].norm() {
            best = i;
        }
    }
    best
}

/// Largest real part of a Floquet exponent (per unit τ, besides the phase mode) that still
/// counts as stable: the phase mode's neighbours are zero only to the accuracy of the orbit and
/// of the stability method, so a strict `< 0` would flicker at neutral points. Every stability
/// label of `branch`, `hb` and `jumps` is computed with this one value.
pub const STABILITY_TOL: f64 = 1e-7;

/// Whether an orbit with these exponents (per τ) is stable: every exponent but the phase mode
/// has a real part below `-tol`... or at most `tol` (a tolerance for the phase mode's neighbours
/// at bifurcations).
pub fn is_stable(exponents: &[Complex64], tol: f64) -> bool {
    let p = phase_mode(exponents);
    exponents.iter().enumerate().all(|(i, e)| i == p || e.re < tol)
}

/// The largest real part among the exponents other than the phase mode.
pub fn leading_real_part(exponents: &[Complex64]) -> f64 {
    let p = phase_mode(exponents);
    exponents.iter().enumerate().filter(|(i, _)| *i != p).map(|(_, e)| e.re).fold(f64::NEG_INFINITY, f64::max)
}
