//! Parameter sweeps above the core: they allocate their results and run in parallel (rayon),
//! each point independent of scheduling, results in input order.

use crate::case::{Case, LiftSlope};
use crate::error::Error;
use crate::flutter::{Flutter, FlutterOptions, flutter};
use crate::paper::{TABLE2, Table2Row};
use rayon::prelude::*;
use std::vec::Vec;

/// One point of a flutter-speed-against-sweep curve.
#[derive(Debug, Clone, PartialEq)]
pub struct FlutterSweepRow {
    /// Sweep angle Λ, degrees.
    pub sweep_deg: f64,
    /// The lift-slope model.
    pub lift_slope: LiftSlope,
    /// Its value C_Lα at this sweep.
    pub lift_slope_value: f64,
    /// The flutter result.
    pub flutter: Flutter,
}

/// Flutter speed against sweep (paper Fig. 2) for each lift-slope model: rows ordered by
/// sweep angle, then by the order of `slopes`.
pub fn flutter_sweep(
    case: &Case,
    sweeps_deg: &[f64],
    slopes: &[LiftSlope],
    options: &FlutterOptions,
) -> Result<Vec<FlutterSweepRow>, Error> {
    let points: Vec<(f64, LiftSlope)> = sweeps_deg.iter().flat_map(|&s| slopes.iter().map(move |&l| (s, l))).collect();
    points
        .par_iter()
        .map(|&(sweep_deg, lift_slope)| {
            let mut c = *case;
            c.wing.sweep_deg = sweep_deg;
            c.aero.lift_slope = lift_slope;
            let f = flutter(&c, options)?;
            Ok(FlutterSweepRow { sweep_deg, lift_slope, lift_slope_value: c.lift_slope_value(), flutter: f })
        })
        .collect()
}

/// Our flutter speeds beside one row of the paper's Table 2.
#[derive(Debug, Clone, PartialEq)]
pub struct Table2Comparison {
    /// The paper's row.
    pub paper: Table2Row,
    /// Ours with C_Lα = 2π.
    pub two_pi: Flutter,
    /// Ours with the 3-D slope.
    pub three_d: Flutter,
}

impl Table2Comparison {
    /// Relative difference in percent, ours against theirs.
    pub fn percent(ours: Option<f64>, theirs: f64) -> Option<f64> {
        ours.map(|o| 100.0 * (o - theirs) / theirs)
    }
}

/// The paper's Table 2 recomputed for `case` (its sweep and lift slope are overridden per row).
pub fn table2(case: &Case, options: &FlutterOptions) -> Result<Vec<Table2Comparison>, Error> {
    let sweeps: Vec<f64> = TABLE2.iter().map(|r| r.sweep_deg).collect();
    let rows = flutter_sweep(case, &sweeps, &[LiftSlope::TwoPi, LiftSlope::ThreeD], options)?;
    Ok(TABLE2
        .iter()
        .zip(rows.chunks(2))
        .map(|(paper, pair)| Table2Comparison { paper: *paper, two_pi: pair[0].flutter, three_d: pair[1].flutter })
        .collect())
}
