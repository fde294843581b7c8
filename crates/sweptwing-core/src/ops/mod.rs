//! The operations layer: one path per computation for the CLI, Python and `reproduce`.
//!
//! Each operation is a function `(&Case, &Request, &Control) -> Result<Record>`:
//! - the **request** type holds every setting of the operation and is validated here, in one
//!   place, with the caps of [`limits`] named in their messages;
//! - the **record** type owns the derived quantities (speed ratio and speed, stability with its
//!   tolerance, labels) and states its columns once ([`schema::Record`]);
//! - the [`Control`] carries cancellation and progress into every loop.
//!
//! Front ends only convert their input into a request and present the record: the CLI renders
//! [`schema::Table`] as a table, CSV or JSON, Python turns it into attributes and arrays.
//!
//! | operation | request | record |
//! |---|---|---|
//! | [`flutter()`] | [`FlutterRequest`] | [`FlutterRecord`] |
//! | [`flutter_sweep()`] | [`FlutterSweepRequest`] | [`FlutterSweepRecord`] |
//! | [`table2()`] | [`FlutterRequest`] | [`Table2Record`] |
//! | [`vg()`] | [`VgRequest`] | [`VgRecord`] |
//! | [`simulate()`] | [`SimulateRequest`] | [`SimulateRecord`] (rows streamed to a [`RowSink`]) |
//! | [`lco()`] | [`LcoRequest`] | [`LcoRecord`] |
//! | [`lco_at_speeds()`] | [`LcoRequest`] and speeds | one [`LcoRecord`] per speed |
//! | [`lco_sweep()`] | [`LcoSweepRequest`] | [`LcoSweepRecord`] |
//! | [`hb()`] | [`HbRequest`] | [`HbRecord`] |
//! | [`hb_at_speeds()`] | [`HbRequest`] and speeds | one [`HbRecord`] per speed |
//! | [`branch()`] | [`BranchRequest`] | [`BranchRecord`] |
//! | [`jumps()`] | [`JumpsRequest`] | [`JumpsRecord`] |
//! | [`bifurcation()`] | [`BifurcationRequest`] | [`BifurcationRecord`] |
//! | [`grid()`] | [`GridRequest`] | [`GridRecord`] |
//! | [`atlas()`] | [`AtlasRequest`] | [`AtlasRecord`] |
//! | [`curves()`] | [`CurvesRequest`] | [`CurvesRecord`] |
//! | [`equilibria()`] | [`EquilibriaRequest`] | [`EquilibriaRecord`] |
//! | [`validation()`] | (none: [`COMPARISONS`]) | [`ValidationRecord`] |

pub mod limits;
pub mod schema;

mod atlas;
mod case;
mod curves;
mod diagram;
mod equilibria;
mod grid;
mod linear;
mod periodic;
mod speed;
mod time_domain;
mod validation;

pub use crate::control::Control;
pub use crate::sweep::Quantity;
pub use atlas::{
    AtlasOrbit, AtlasPoint, AtlasRecord, AtlasRequest, AtlasSpeeds, NO_FLUTTER, STABILITY_COLUMNS, atlas,
    atlas_columns, atlas_columns_for, atlas_harmonics,
};
pub use case::{DerivedRecord, Overrides, PresetsRecord, derived, prepare, preset_description, presets};
pub use curves::{CurvesRecord, CurvesRequest, curves, curves_columns};
pub use diagram::{BifurcationRecord, BifurcationRequest, Direction, SEVERAL_MODES_BATCHED, bifurcation};
pub use equilibria::{EquilibriaRecord, EquilibriaRequest, equilibria};
pub use grid::{GridRecord, GridRequest, grid};
pub use linear::{
    AeroMethod, FlutterModesRecord, FlutterModesRequest, FlutterModesRow, FlutterRecord, FlutterRequest,
    FlutterSweepRecord, FlutterSweepRequest, FlutterSweepRow, Table2Record, VgRecord, VgRequest, flutter,
    flutter_modes, flutter_sweep, percent, table2, vg,
};
pub use periodic::{
    BranchRecord, BranchRequest, Harmonics, HbRecord, HbRequest, JumpEvent, JumpsRecord, JumpsRequest, OrbitRequest,
    STABILITY_TOL, branch, hb, hb_at_speeds, jumps, orbit,
};
pub use schema::{Column, Kind, Record, Table, Value};
pub use speed::{Speed, SpeedPoint, resolve_speed};
pub(crate) use time_domain::lco_several_all;
pub use time_domain::{
    History, LcoRecord, LcoRequest, LcoSweepRecord, LcoSweepRequest, RowSink, STATE_COLUMNS, SimulateRecord,
    SimulateRequest, SimulateStop, lco, lco_at_speeds, lco_sweep, simulate,
};
pub use validation::{
    Agreement, COMPARISONS, Comparison, Measure, ValidationRecord, ValidationRow, compare, validation,
};

/// The reduced frequency ω b/U∞ of an oscillation of frequency ratio ω/ω_α at free-stream speed
/// U* = U∞/(b ω_α): its angular frequency per unit free-stream reduced time U∞ t/b,
/// ω b/U∞ = (ω/ω_α)/U* (not per unit of the model's τ = U_n t/b, U_n = U∞ cos Λ).
pub fn reduced_frequency(frequency_ratio: f64, speed: f64) -> f64 {
    frequency_ratio / speed
}

/// `n` points from `a` to `b`, both included (`a + (b − a) i/(n − 1)`); one point is `a`.
pub fn linspace(a: f64, b: f64, n: usize) -> std::vec::Vec<f64> {
    match n {
        0 => std::vec::Vec::new(),
        1 => std::vec![a],
        _ => (0..n).map(|i| a + (b - a) * i as f64 / (n - 1) as f64).collect(),
    }
}

/// `run` at each of `speeds` in parallel (rayon, on the current pool), one independent point
/// each, in input order: the point operations of one speed ([`lco`], [`hb`]) run over an array
/// of speeds, each point exactly the single call's. At least one speed and at most
/// [`limits::MAX_SWEEP_POINTS`]. Each finished point ticks the progress of `control`; a stop
/// ends the points not yet started and gives [`crate::Error::Interrupted`]. A failing point
/// fails the call with its error (the first failing point in input order; the points after it
/// are skipped).
pub(crate) fn at_speeds<T: Send>(
    speeds: &[Speed],
    control: &Control<'_>,
    run: impl Fn(Speed) -> crate::Result<T> + Sync,
) -> crate::Result<std::vec::Vec<T>> {
    use rayon::prelude::*;
    limits::check("points", speeds.len() as f64, limits::MAX_SWEEP_POINTS as f64, "give fewer speeds")?;
    if speeds.is_empty() {
        return Err(crate::Error::InvalidArgument { name: "speeds", value: 0.0, allowed: "give at least one speed" });
    }
    // Only the points run are kept (a stop leaves the rest out without holding room for them:
    // a record can be a few kB); rayon keeps them in input order. After a failing point the
    // points beyond it are skipped: the error reported is the first in input order, and every
    // point before it still runs.
    let first_error = core::sync::atomic::AtomicUsize::new(usize::MAX);
    let done: std::vec::Vec<crate::Result<T>> = speeds
        .par_iter()
        .enumerate()
        .filter_map(|(i, &s)| {
            if control.stopped() || i > first_error.load(core::sync::atomic::Ordering::Relaxed) {
                return None;
            }
            match run(s) {
                Ok(v) => {
                    control.tick();
                    Some(Ok(v))
                }
                Err(crate::Error::Interrupted) => None,
                Err(e) => {
                    first_error.fetch_min(i, core::sync::atomic::Ordering::Relaxed);
                    Some(Err(e))
                }
            }
        })
        .collect();
    let complete = done.len() == speeds.len();
    let mut out = std::vec::Vec::with_capacity(done.len());
    for d in done {
        out.push(d?);
    }
    if !complete {
        return Err(crate::Error::Interrupted);
    }
    Ok(out)
}
