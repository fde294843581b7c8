//! Bifurcation diagrams: the Poincaré points of θ against speed.

use super::limits::{MAX_STEPS, check};
use super::schema::{Column, Kind::*, Record, Value, col};
use crate::case::Case;
use crate::control::Control;
use crate::error::Error;
use crate::lco::LcoOptions;
use crate::sweep::{BifurcationOptions, BifurcationPoint};
use std::string::String;
use std::vec;
use std::vec::Vec;

pub use crate::sweep::Direction;

/// Maxima closer than this fraction of their spread are one Poincaré point in a batched
/// diagram (the fixed-length runs have not settled to the measurement's 1e-7).
pub const BATCHED_DISTINCT_TOL: f64 = 1e-4;

impl core::str::FromStr for Direction {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s {
            "up" => Ok(Direction::Up),
            "down" => Ok(Direction::Down),
            "both" => Ok(Direction::Both),
            "from-rest" | "from_rest" => Ok(Direction::FromRest),
            _ => Err(Error::InvalidArgument {
                name: "direction",
                value: f64::NAN,
                allowed: "must be up, down, both or from-rest",
            }),
        }
    }
}

/// A bifurcation diagram.
#[derive(Debug, Clone, PartialEq)]
pub struct BifurcationRequest {
    /// Speed ratios U/U_L (> 0).
    pub speed_ratios: Vec<f64>,
    /// Sweep direction.
    pub direction: Direction,
    /// Longest settling run at each speed, τ (batched: the length of every run).
    pub tau_end: f64,
    /// From rest only: lockstep batches on the vectorised integrator, each run to `tau_end`,
    /// the maxima after τ_end/2 (a fixed length instead of the settling test). The lockstep
    /// lanes take one mode of each: with several modes the same fixed-length runs go one per
    /// speed on RK4 (in parallel), and the record's note says so.
    pub batched: bool,
}

impl Default for BifurcationRequest {
    fn default() -> Self {
        Self {
            speed_ratios: Vec::new(),
            direction: Direction::Up,
            tau_end: LcoOptions::default().tau_max,
            batched: false,
        }
    }
}

/// The Poincaré points at each speed done.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BifurcationRecord {
    /// The speeds done, in sweep order.
    pub points: Vec<BifurcationPoint>,
    /// Speeds asked for (twice the ratios for `both`).
    pub requested: usize,
    /// How the diagram was run, when not as asked (a batched diagram of several modes:
    /// [`SEVERAL_MODES_BATCHED`]).
    pub note: Option<&'static str>,
}

/// The note of a batched diagram of several modes.
pub const SEVERAL_MODES_BATCHED: &str = "several modes: each speed ran on its own RK4 of the several-mode model \
     (the vectorised lockstep lanes take one mode of each), to the same fixed length";

impl Record for BifurcationRecord {
    const COLUMNS: &'static [Column] = &[
        col("speed_ratio", "", Float, "U/U_L"),
        col("direction", "", Text, "up, down or from-rest"),
        col("alpha_deg", "deg", Float, "a pitch maximum after the transient (the equilibrium pitch at rest)"),
        col("kind", "", Text, "what the motion settled into at that speed"),
        col("mean_deg", "deg", OptFloat, "time-averaged pitch (null from a batched diagram)"),
        col("converged", "", Bool, "whether the motion settled before the τ limit (batched: did not diverge)"),
        col(
            "valid",
            "",
            Bool,
            "the peak pitch, |mean| + |alpha − mean| (|alpha| without a mean), within the model's validity, 15°",
        ),
    ];
    fn rows(&self) -> Vec<Vec<Value>> {
        let mut out = Vec::new();
        for p in &self.points {
            for a in &p.alpha_deg {
                out.push(vec![
                    Value::float(p.speed_ratio),
                    Value::text(p.direction.as_str()),
                    Value::float(*a),
                    Value::text(p.kind.as_str()),
                    Value::opt(p.mean_deg),
                    Value::Bool(p.converged),
                    Value::Bool(point_valid(p.kind, *a, p.mean_deg)),
                ]);
            }
        }
        out
    }
    fn notes(&self) -> Vec<String> {
        self.note.map(String::from).into_iter().collect()
    }
    fn warnings(&self) -> Vec<String> {
        super::schema::interrupted(self.points.len(), self.requested, "speeds").into_iter().collect()
    }
}

/// Whether a Poincaré point (pitch maximum `alpha_deg`) of a motion about `mean_deg` lies within
/// the model's validity: as [`crate::lco::within_validity`] with the amplitude alpha − mean, so
/// the peak |θ| is the larger of |alpha| and the mirrored minimum |2 mean − alpha|; |alpha| alone
/// without a mean (a batched diagram). Never for a divergent motion.
fn point_valid(kind: crate::lco::LcoKind, alpha_deg: f64, mean_deg: Option<f64>) -> bool {
    kind != crate::lco::LcoKind::Divergent
        && match mean_deg {
            Some(m) => crate::lco::within_validity(alpha_deg - m, m),
            None => crate::lco::within_validity(alpha_deg, 0.0),
        }
}

/// A bifurcation diagram over `request.speed_ratios`.
pub fn bifurcation(
    case: &Case,
    request: &BifurcationRequest,
    control: &Control<'_>,
) -> Result<BifurcationRecord, Error> {
    let r = request;
    super::speed::check_speed_ratios(&r.speed_ratios)?;
    let o =
        BifurcationOptions { lco: LcoOptions { tau_max: r.tau_end, ..LcoOptions::default() }, ..Default::default() };
    if !(r.tau_end.is_finite() && r.tau_end > 0.0) {
        return Err(Error::InvalidArgument {
            name: "tau_end",
            value: r.tau_end,
            allowed: "must be a finite number > 0",
        });
    }
    check("steps", (r.tau_end + o.collect_tau) / o.lco.dt, MAX_STEPS as f64, "lower --tau-end")?;
    let requested = if r.direction == Direction::Both { 2 * r.speed_ratios.len() } else { r.speed_ratios.len() };
    let points = if r.batched {
        if r.direction != Direction::FromRest {
            return Err(Error::InvalidArgument {
                name: "batched",
                value: 1.0,
                allowed: "needs direction from-rest (lockstep runs are independent)",
            });
        }
        crate::sweep::bifurcation_batched(
            case,
            &r.speed_ratios,
            r.tau_end,
            0.5 * r.tau_end,
            BATCHED_DISTINCT_TOL,
            control,
        )?
    } else {
        crate::sweep::bifurcation(case, &r.speed_ratios, r.direction, &o, control)?
    };
    let several = !crate::galerkin::ModeCounts::of(case).single();
    let note = (r.batched && several).then_some(SEVERAL_MODES_BATCHED);
    Ok(BifurcationRecord { points, requested, note })
}
