//! The core's error type: every failure says what went wrong and where.

use core::fmt;

/// A number as error messages show it: short (`1e308`, not 309 digits), `inf` and `NaN` as such.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shown(pub f64);

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let a = libm::fabs(x);
        if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&a) {
            // Shortest round-trip form, without a trailing `.0` on whole numbers.
            if x.is_finite() && x == libm::trunc(x) && a < 1e15 { write!(f, "{}", x as i64) } else { write!(f, "{x}") }
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// Errors of the core. Input errors name the offending field (as its TOML key, e.g.
/// `section.mu`) and the allowed range; computation errors say how far they got.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A case field is outside its physical range.
    #[error("{field} = {}: {allowed}", Shown(*.value))]
    InvalidField {
        /// TOML key of the field, `table.key`.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// A rule between a case's tables: a field that needs `[wing.dimensional]`, one that the
    /// dimensional table determines and so cannot be given or set, or modes it cannot use.
    #[error("{field}: {rule}")]
    CaseRule {
        /// TOML key of the field.
        field: &'static str,
        /// The rule, in words.
        rule: &'static str,
    },
    /// A nondimensional value derived from `[wing.dimensional]` is outside its range; `from` is
    /// the dimensional input most directly responsible.
    #[error("{from}: gives {field} = {} (derived from [wing.dimensional]), which {allowed}", Shown(*.value))]
    DerivedField {
        /// The dimensional input (`wing.dimensional.<name>`).
        from: &'static str,
        /// TOML key of the derived field.
        field: &'static str,
        /// The derived value.
        value: f64,
        /// Its allowed range, in words.
        allowed: &'static str,
    },
    /// A field name that is not a numeric case field (see `fields::FIELDS`).
    #[error("unknown {field} field: give a numeric TOML key such as section.mu or wing.sweep_deg")]
    UnknownField {
        /// What kind of field.
        field: &'static str,
    },
    /// The structural (or aero-augmented) mass matrix is not positive definite.
    #[error(
        "mass matrix is not positive definite (determinant {determinant:.6e}): the wing needs \
         r_alpha^2 c3 c4 > x_alpha^2 c5^2, i.e. a positive moment of inertia about the centre of mass"
    )]
    MassMatrixNotPositiveDefinite {
        /// Determinant of the symmetric 2×2 mass matrix.
        determinant: f64,
    },
    /// A run-time argument (not a case field) is outside its range.
    #[error("{name} = {}: {allowed}", Shown(*.value))]
    InvalidArgument {
        /// Name of the argument as users spell it (`speed`, `dt`, ...).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// An eigenvalue computation did not converge.
    #[error("eigenvalue solver did not converge at U_n* = {speed_normal}")]
    EigenFailed {
        /// Normal speed at which it failed.
        speed_normal: f64,
    },
    /// A speed ratio needs a linear flutter speed, and the case has none in the search range.
    #[error("no linear flutter or divergence up to U* = {}: give a speed instead of a speed ratio", Shown(*.up_to))]
    NoFlutter {
        /// The search limit.
        up_to: f64,
    },
    /// No Hopf point to start an LCO branch from.
    #[error("no limit-cycle branch: {what}")]
    NoHopf {
        /// Why.
        what: &'static str,
    },
    /// An iterative solve stopped without meeting its tolerance.
    #[error("{what} did not converge after {iterations} iterations (residual {residual:.3e})")]
    NoConvergence {
        /// What was being solved.
        what: &'static str,
        /// Iterations spent.
        iterations: usize,
        /// The residual reached.
        residual: f64,
    },
    /// The step dτ lies beyond the safe fraction of RK4's region of absolute stability for the
    /// fastest linear eigenvalue of the system (refused before the run; see
    /// [`crate::integrate::STEP_SAFETY`]).
    #[error("dt = {}: above {}, the largest step that keeps RK4 stable and resolves this system's fastest mode; use a dt below that", Shown(*.dt), Shown(*.dt_max))]
    StepUnstable {
        /// The step asked for.
        dt: f64,
        /// The largest stable step (see [`crate::integrate::stable_step`]).
        dt_max: f64,
    },
    /// The step dτ is so small against the system's fastest period that rounding swamps the
    /// integration (refused before the run).
    #[error("dt = {}: below {} (a millionth of the fastest period of the system); use a larger dt", Shown(*.dt), Shown(*.dt_min))]
    StepTooSmall {
        /// The step asked for.
        dt: f64,
        /// The smallest accepted step.
        dt_min: f64,
    },
    /// During a run, the motion reached amplitudes where the stiffening springs' local frequency
    /// puts the step outside RK4's stability region: the growth that followed is numerical,
    /// not physical. (Also a measured cycle too fast for the step to resolve, see
    /// [`crate::lco::measure_controlled`].)
    #[error("numerical instability at tau = {}: rerun with --dt below {}", Shown(*.tau), Shown(*.dt_max))]
    NumericalInstability {
        /// τ where the run stopped.
        tau: f64,
        /// A step that is stable at the amplitude reached.
        dt_max: f64,
    },
    /// A request would grow past a named cap on memory, disk or work.
    #[error("{what} = {}: above the cap of {} ({how})", Shown(*.requested), Shown(*.cap))]
    Cap {
        /// What is counted, as users spell it (`rows`, `steps`, `points`, ...).
        what: &'static str,
        /// How many the request needs.
        requested: f64,
        /// The cap.
        cap: f64,
        /// How to raise the cap or shrink the request.
        how: &'static str,
    },
    /// A method that needs smooth springs was asked of piecewise-linear ones (freeplay,
    /// bilinear, preload), whose restoring force has no derivatives at the switching surfaces:
    /// the Hopf point's normal form (first Lyapunov coefficient), a branch from the Hopf point,
    /// Hill's method.
    #[error("{what}: not defined for piecewise-linear (non-smooth) springs; {instead}")]
    NonSmooth {
        /// What was asked.
        what: &'static str,
        /// What to do instead.
        instead: &'static str,
    },
    /// A computation that takes one bending and one torsion mode so far was asked of a case with
    /// more (`wing.bending_modes`, `wing.torsion_modes`).
    #[error(
        "wing.bending_modes = {bending}, wing.torsion_modes = {torsion}: this computation takes one mode of each so far (flutter, flutter-sweep, vg, flutter-modes, simulate, lco, hb, branch, jumps, bifurcation, atlas, grid, curves and equilibria take up to 4 of each)"
    )]
    SeveralModes {
        /// N.
        bending: u8,
        /// M.
        torsion: u8,
    },
    /// A several-mode model was built with a state size that is not 4(N + M) of the case.
    #[error("a model of {state} states was asked for {bending} bending and {torsion} torsion modes, which have {}", 4 * (*.bending as usize + *.torsion as usize))]
    StateDimension {
        /// The state size asked for.
        state: usize,
        /// N.
        bending: u8,
        /// M.
        torsion: u8,
    },
    /// The computation was interrupted (Ctrl-C, `KeyboardInterrupt`) before it had a result.
    #[error("interrupted")]
    Interrupted,
}

impl Error {
    /// Whether the error is the user's input (exit 2, `ValueError`) rather than a computation
    /// that could not finish (exit 1, `RuntimeError`).
    pub fn is_input(&self) -> bool {
        matches!(
            self,
            Error::InvalidField { .. }
                | Error::CaseRule { .. }
                | Error::DerivedField { .. }
                | Error::InvalidArgument { .. }
                | Error::UnknownField { .. }
                | Error::MassMatrixNotPositiveDefinite { .. }
                | Error::StepUnstable { .. }
                | Error::StepTooSmall { .. }
                | Error::Cap { .. }
                | Error::NonSmooth { .. }
                | Error::SeveralModes { .. }
        )
    }
}
