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

/// One speed of a continued time-domain sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// U/U_L.
    pub speed_ratio: f64,
    /// What the motion settled into at this speed.
    pub lco: crate::lco::Lco,
}

/// A time-domain speed sweep in which each run starts from the previous run's final state (the
/// first from the case's initial condition), as a wind-tunnel test raises or lowers the speed.
/// Sequential by nature: each point depends on the one before.
pub fn continued_sweep(
    case: &Case,
    speed_ratios: &[f64],
    options: &crate::lco::LcoOptions,
    start: Option<crate::model::State>,
) -> Result<Vec<SweepPoint>, Error> {
    let sys = crate::model::Aeroelastic::new(case)?;
    let fl = crate::flutter::flutter_of(&sys, &FlutterOptions::default())?;
    if fl.kind == crate::flutter::FlutterKind::Stable {
        return Err(Error::NoFlutter { up_to: fl.speed });
    }
    let (mut x, mut forced) = match start {
        Some(x) => (x, false),
        None => (crate::integrate::initial_state(case), true),
    };
    let mut out = Vec::with_capacity(speed_ratios.len());
    for &r in speed_ratios {
        if !(r.is_finite() && r > 0.0) {
            return Err(Error::InvalidArgument {
                name: "speed_ratio",
                value: r,
                allowed: "must be a finite number > 0",
            });
        }
        let model = sys.at_speed(r * fl.speed)?;
        let l = crate::lco::measure(&model, &x, forced, options)?;
        // A run that decayed keeps a tiny disturbance for the next speed, so that an instability
        // there can grow from it (a wind tunnel is never perfectly quiet).
        x = l.state;
        if l.kind == crate::lco::LcoKind::Equilibrium {
            x[crate::model::idx::THETA] += 1e-4;
        }
        forced = false;
        out.push(SweepPoint { speed_ratio: r, lco: l });
    }
    Ok(out)
}

/// Speed ratios (midpoints) where a continued sweep jumps: the relative change of amplitude or
/// frequency from one speed to the next exceeds `threshold` and is more than three times the
/// change on either side (a discontinuity, not the steep √(U − U_L) growth above flutter), or
/// the motion changes kind.
pub fn sweep_jumps(points: &[SweepPoint], threshold: f64) -> Vec<f64> {
    let rel = |x: f64, y: f64| (x - y).abs() / x.abs().max(y.abs()).max(1e-300);
    let change: Vec<(f64, bool)> = points
        .windows(2)
        .map(|w| {
            let (a, b) = (&w[0].lco, &w[1].lco);
            let freq = match (a.frequency_ratio, b.frequency_ratio) {
                (Some(x), Some(y)) => rel(x, y),
                _ => 0.0,
            };
            (rel(a.amplitude_deg, b.amplitude_deg).max(freq), a.kind != b.kind)
        })
        .collect();
    (0..change.len())
        .filter(|&i| {
            let (d, kind) = change[i];
            let before = if i > 0 { change[i - 1].0 } else { 0.0 };
            let after = change.get(i + 1).map_or(0.0, |c| c.0);
            kind || (d > threshold && d > 3.0 * before && d > 3.0 * after)
        })
        .map(|i| 0.5 * (points[i].speed_ratio + points[i + 1].speed_ratio))
        .collect()
}
