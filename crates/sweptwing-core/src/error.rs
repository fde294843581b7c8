//! The core's error type: every failure says what went wrong and where.

/// Errors of the core. Input errors name the offending field (as its TOML key, e.g.
/// `section.mu`) and the allowed range; computation errors say how far they got.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A case field is outside its physical range.
    #[error("{field} = {value}: {allowed}")]
    InvalidField {
        /// TOML key of the field, `table.key`.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// A field name that is not a numeric case field (see `Case::NUMERIC_FIELDS`).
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
    #[error("{name} = {value}: {allowed}")]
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
    #[error("no linear flutter or divergence up to U* = {up_to}: give a speed instead of a speed ratio")]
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
}
