//! Caps on what user input can make grow: memory, disk and work. Physical time alone is never
//! capped (a long run is bounded by Ctrl-C); what would fill memory or disk is.
//!
//! Every cap is named in the message of the error that enforces it ([`crate::Error::Cap`]),
//! with the option that raises it.

/// Rows one run may write or keep (`--max-rows`, Python `max_rows=`): 10⁷ rows of 9 numbers
/// are about 1.5 GB of CSV or 720 MB in memory.
pub const MAX_ROWS: u64 = 10_000_000;

/// Rows reserved up front for a kept time history (4.7 MB of states): beyond this the buffers
/// grow with the rows actually produced, so a run that stops early never holds memory for rows
/// it did not make.
pub const PREALLOCATED_ROWS: u64 = 65_536;

/// Points of one sweep (speeds, angles, grid points): each is at least one eigen-solve or one
/// run, and each keeps a row.
pub const MAX_SWEEP_POINTS: usize = 1_000_000;

/// RK4 steps of one trajectory (`--max-steps`, Python `max_steps=`): about 10 minutes of CPU at
/// 50 ns a step, and a bound on the τ_end/dτ arithmetic long before it loses integer precision.
pub const MAX_STEPS: u64 = 10_000_000_000;

/// Points of one sampled orbit (`HarmonicBalance.orbit(points=...)`): 10⁷ × 9 numbers.
pub const MAX_ORBIT_POINTS: usize = 10_000_000;

/// Threads of a local pool: at most the machine's CPUs (more only add scheduling cost).
#[cfg(feature = "std")]
pub fn max_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Refuses `requested` above `cap`.
pub(crate) fn check(what: &'static str, requested: f64, cap: f64, how: &'static str) -> crate::Result<()> {
    if requested > cap || requested.is_nan() {
        return Err(crate::Error::Cap { what, requested, cap, how });
    }
    Ok(())
}
