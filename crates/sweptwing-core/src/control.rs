//! Cancellation and progress of long computations, without allocation.
//!
//! Every operation takes a [`Control`]: a stop flag that a front end sets (Ctrl-C in the CLI,
//! `KeyboardInterrupt` in Python) and a progress callback. Sweeps look at the flag before every
//! point; time loops look at it every [`POLL_STEPS`] steps, so a single long run stops within
//! about a millisecond without slowing the step (one relaxed load per 1024 steps).

use core::sync::atomic::{AtomicBool, Ordering};

/// How often a time loop polls the stop flag, in steps. At ~50 ns a step a run notices a stop
/// within ~0.05 ms; the cost is one relaxed atomic load per 1024 steps.
pub const POLL_STEPS: u64 = 1024;

/// Progress reporting and cancellation of a computation.
#[derive(Clone, Copy, Default)]
pub struct Control<'a> {
    /// Called once per finished point of a sweep (from any thread).
    pub progress: Option<&'a (dyn Fn() + Sync)>,
    /// When set, the computation stops at its next poll: sweeps return the points done, single
    /// runs return [`crate::Error::Interrupted`] or their partial output.
    pub stop: Option<&'a AtomicBool>,
}

impl<'a> Control<'a> {
    /// No progress, no cancellation.
    pub const NONE: Control<'static> = Control { progress: None, stop: None };

    /// A control that only watches `stop`.
    pub fn stop_on(stop: &'a AtomicBool) -> Self {
        Control { progress: None, stop: Some(stop) }
    }

    /// Reports one finished point.
    pub fn tick(&self) {
        if let Some(p) = self.progress {
            p();
        }
    }

    /// Whether a stop was asked for.
    #[inline]
    pub fn stopped(&self) -> bool {
        self.stop.is_some_and(|s| s.load(Ordering::Relaxed))
    }

    /// The stop flag alone, for loops that poll it.
    pub fn stop_flag(&self) -> Option<&'a AtomicBool> {
        self.stop
    }
}

impl core::fmt::Debug for Control<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Control").field("progress", &self.progress.is_some()).field("stopped", &self.stopped()).finish()
    }
}
