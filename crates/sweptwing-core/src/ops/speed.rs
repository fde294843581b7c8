//! A speed as users give it, resolved once: U* and U/U_L, each from the other.

use crate::Error;
use crate::flutter::{Flutter, FlutterKind, FlutterOptions, flutter_of};
use crate::model::Aeroelastic;

pub use crate::flutter::Speed;

/// A resolved speed: free-stream U* = U/(b ω_α), the ratio U/U_L to the linear flutter (or
/// divergence) speed of the case when it has one, and that boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedPoint {
    /// Free-stream U*.
    pub speed: f64,
    /// U*/U*_L (`None` when given as U* and the case has no crossing in the search range).
    pub speed_ratio: Option<f64>,
    /// The linear boundary the ratio refers to.
    pub flutter: Option<Flutter>,
}

/// Resolves `speed` for `sys`: a ratio needs the flutter speed (an error when there is none);
/// a free-stream speed gets its ratio when the case has a boundary.
pub fn resolve_speed(sys: &Aeroelastic, speed: Speed) -> Result<SpeedPoint, Error> {
    let (u, boundary) = speed.resolve(sys)?;
    let flutter = match boundary {
        Some(f) => Some(f),
        None => flutter_of(sys, &FlutterOptions::default()).ok().filter(|f| f.kind != FlutterKind::Stable),
    };
    let speed_ratio = match speed {
        Speed::Ratio(r) => Some(r),
        Speed::Free(_) => flutter.map(|f| u / f.speed),
    };
    Ok(SpeedPoint { speed: u, speed_ratio, flutter })
}

impl Default for Speed {
    /// The flutter speed itself.
    fn default() -> Self {
        Speed::Ratio(1.0)
    }
}

/// A list of speed ratios U/U_L for a sweep: one at least, at most the sweep cap, each finite
/// and > 0.
pub fn check_speed_ratios(ratios: &[f64]) -> Result<(), Error> {
    use super::limits::{MAX_SWEEP_POINTS, check};
    check("points", ratios.len() as f64, MAX_SWEEP_POINTS as f64, "give fewer speeds")?;
    if ratios.is_empty() {
        return Err(Error::InvalidArgument { name: "speed_ratios", value: 0.0, allowed: "give at least one speed" });
    }
    ratios.iter().try_for_each(|&r| crate::flutter::Speed::check_ratio(r))
}

/// [`resolve_speed`] for a case with any mode counts: the boundary is
/// [`crate::multimode::boundary`] (the single-mode path for one mode of each).
pub fn resolve_speed_of_case(case: &crate::Case, speed: Speed) -> Result<SpeedPoint, Error> {
    let boundary = || crate::multimode::boundary(case, &FlutterOptions::default());
    match speed {
        Speed::Free(u) => {
            let u = Speed::free_speed(u)?;
            let flutter = boundary().ok().filter(|f| f.kind != FlutterKind::Stable);
            Ok(SpeedPoint { speed: u, speed_ratio: flutter.map(|f| u / f.speed), flutter })
        }
        Speed::Ratio(r) => {
            Speed::check_ratio(r)?;
            let f = boundary()?;
            Ok(SpeedPoint { speed: Speed::ratio_speed(r, &f)?, speed_ratio: Some(r), flutter: Some(f) })
        }
    }
}
