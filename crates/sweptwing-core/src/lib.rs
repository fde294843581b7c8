//! # sweptwing-core
//!
//! The no-alloc numerical core of **sweptwing**: the two-degree-of-freedom (plunge ξ, pitch α)
//! swept cantilever wing of Eken & Kaya (2015) with strip theory normal to the elastic axis,
//! single-mode Galerkin projection, Wagner unsteady aerodynamics (R. T. Jones approximation,
//! four lag states) and nonlinear springs: cubic, fifth-order polynomial, and piecewise-linear
//! (freeplay, bilinear, preload).
//!
//! The equations follow the project's model spec (`docs/MODEL.md`): section numbers below (§)
//! refer to it, equation numbers (Eq.) to the paper.
//!
//! Module map, one piece of physics each:
//! - [`case`]: the wing and everything a computation needs, with validation;
//! - [`control`]: cancellation and progress of long computations;
//! - [`fields`]: the registry of the case's fields (key, keyword, unit, range, meaning);
//! - [`modes`]: cantilever mode shapes and the modal constants c1..c13 (§2);
//! - [`aero`]: the Wagner function and the 3-D lift slope (§3);
//! - [`restoring`]: the springs' restoring laws: cubic, polynomial, piecewise-linear (freeplay,
//!   bilinear, preload);
//! - [`galerkin`]: several bending and torsion modes: the mode-pair integrals and the projected
//!   matrices (§4b);
//! - [`model`]: the coefficients A1..A12, B1..B12, the 8-state right-hand side and the
//!   linear matrix J(U_n*) (§4);
//! - [`integrate`]: fixed-step RK4 on the 8-state system, stop conditions, Poincaré sections,
//!   step-size checks;
//! - [`stability_region`]: RK4's region of absolute stability and the largest stable step;
//! - [`batch`]: several trajectories stepped in lockstep (vectorised across them), pitch maxima per lane;
//! - [`simd`]: run-time choice of SSE2, AVX2 or AVX-512 for the batch kernels
//!   (`SWEPTWING_SIMD`);
//! - [`lco`]: limit-cycle measurement and classification from a run;
//! - [`settle`]: many limit-cycle measurements in lockstep on the batched integrator, lanes
//!   refilled from a queue;
//! - [`equilibria`]: static equilibria (isolated or a continuum in a gap) and the linear
//!   stability of each region's system;
//! - [`flutter`]: linear flutter and divergence, root tracking for V-g data;
//! - [`theodorsen`]: linear flutter with Theodorsen's exact function (a second method beside the
//!   eigenvalues with Jones's approximation);
//! - [`harmonic_balance`]: periodic orbits by Newton harmonic balance;
//! - [`floquet`]: their stability (Hill's method, monodromy matrix);
//! - [`continuation`] (std): LCO branches through folds, bifurcation labels, jumps;
//! - [`sweep`] (std): parallel parameter sweeps and bifurcation diagrams;
//! - [`io`] (std): TOML case files;
//! - [`ops`] (std): the operations layer under the CLI, Python and `reproduce`: one request,
//!   one function and one record per computation, with caps and cancellation;
//! - [`paper`]: the published numbers we compare against.
//!
//! Without the default `std` feature the crate is `#![no_std]` and does not link `alloc`:
//! every hot path works on fixed-size arrays. The `std` feature adds the layers that need the
//! heap or threads: TOML case files, tables of results and parallel sweeps.
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]
// Numerical kernels index several arrays (states, harmonics, matrix rows) by one index.
#![allow(clippy::needless_range_loop)]

pub mod aero;
pub mod batch;
pub mod case;
#[cfg(feature = "std")]
pub mod continuation;
pub mod control;
#[cfg(feature = "std")]
pub mod curves;
pub mod equilibria;
mod error;
pub mod fields;
pub mod floquet;
pub mod flutter;
pub mod galerkin;
pub mod harmonic_balance;
pub mod integrate;
#[cfg(feature = "std")]
pub mod io;
pub mod lco;
pub mod lyapunov;
mod math;
pub mod modal;
pub mod model;
pub mod modes;
#[cfg(feature = "std")]
pub mod multimode;
#[cfg(feature = "std")]
pub mod ops;
pub mod paper;
pub mod restoring;
pub mod settle;
pub mod simd;
pub mod stability_region;
#[cfg(feature = "std")]
pub mod sweep;
pub mod theodorsen;

pub use case::{Aero, Case, Dimensional, Initial, LiftSlope, ModeShapes, Reference, Section, Springs, Wagner, Wing};
pub use control::Control;
pub use error::{Error, Shown};
pub use flutter::{Flutter, FlutterKind, FlutterOptions};
pub use model::{Coefficients, Model, State};

/// Result type of the core.
pub type Result<T> = core::result::Result<T, Error>;
