//! LCO settling in lockstep: many limit-cycle measurements ([`crate::lco::measure`]) on the
//! batched integrator, each lane refilled from a queue of work items as soon as its run ends.
//!
//! - [`Lockstep`] is [`integrate::run`](crate::integrate::run) for the `N` lanes of a
//!   [`Batch`]: every lane has its own run (model, initial state, forcing, [`RunOptions`], step
//!   count and τ from 0), watched after every vectorised step by the same
//!   [`Watch`] methods `run` calls, so a lane's run is the single
//!   trajectory's run bit for bit: states, crossings, stop reason, τ and steps. The kernel flags
//!   the steps on which some lane left its bounds or crossed ξ′ = 0 or θ′ = 0; on the other
//!   steps a lane only does the watch's per-step part ([`Watch::moved`]: the sink's running
//!   integrals, rest detection, the stop flag), a handful of compares and adds.
//! - [`settle`] measures a queue of [`Work`] items on one [`Lockstep`]: each lane runs the
//!   measurement's settling run (the measurement's cycle meter, the sections θ′ = 0 and ξ′ = 0, the decay stop,
//!   the divergence bounds), classified by the measurement's own final step, so every result equals
//!   [`crate::lco::measure_controlled`] on that item bit for bit; optionally a bifurcation
//!   diagram's collection run follows on the same lane, as from a new
//!   [`Rk4`](crate::integrate::Rk4) at the settled state. A lane whose item is done takes the
//!   next item, so every lane stays busy until the queue is empty.
//!
//! Piecewise-linear springs need nothing here: the batch re-takes a switching lane's step with
//! the located step itself ([`crate::batch`]) and flags it, so its watch sees the located state.
//!
//! Nothing here allocates: the per-lane state is in fixed arrays, the queue is a callback, and
//! results go to callbacks. Parallelism over several lockstep runs lives in the std layer
//! ([`crate::sweep`]).

use crate::batch::{Batch, LANES};
use crate::control::Control;
use crate::error::Error;
use crate::integrate::{Crossing, Outcome, PoincareSection, RunOptions, Sink, StopReason, Watch, XI_BOUND, ended};
use crate::lco::{Lco, LcoKind, LcoOptions, Meter, check_options, finish, run_options};
use crate::model::{Model, State, idx};
use core::ops::ControlFlow;

/// What the lanes of a [`Lockstep`] report to: [`Sink`] with the lane's index.
pub trait LaneSinks {
    /// A crossing of one of the lane's run's sections (see [`Sink::crossing`]).
    fn crossing(&mut self, _lane: usize, _c: &Crossing) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    /// The lane's state after every step (see [`Sink::step`]).
    fn step(&mut self, _lane: usize, _tau: f64, _x: &State) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    /// Every `every`-th state of the lane's run and its initial one (see [`Sink::sample`]).
    fn sample(&mut self, _lane: usize, _tau: f64, _x: &State) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

/// One lane's view of the [`LaneSinks`], as the [`Watch`] sees it.
struct LaneSink<'s, L: ?Sized> {
    lane: usize,
    sinks: &'s mut L,
}

impl<L: LaneSinks + ?Sized> Sink for LaneSink<'_, L> {
    #[inline(always)]
    fn crossing(&mut self, c: &Crossing) -> ControlFlow<()> {
        self.sinks.crossing(self.lane, c)
    }
    #[inline(always)]
    fn step(&mut self, tau: f64, x: &State) -> ControlFlow<()> {
        self.sinks.step(self.lane, tau, x)
    }
    #[inline(always)]
    fn sample(&mut self, tau: f64, x: &State) -> ControlFlow<()> {
        self.sinks.sample(self.lane, tau, x)
    }
}

/// The run of one lane: its watch, the steps taken (also as an `f64`, exact below 2⁵³, to
/// spare a conversion per step), and whether the kernel's flag may stand in for the watch's
/// bounds and crossing tests ([`Watch::extrema_only`]).
#[derive(Debug, Clone, Copy)]
struct LaneRun<'a> {
    watch: Watch<'a>,
    n: u64,
    n_f64: f64,
    flagged: bool,
}

/// [`integrate::run`](crate::integrate::run) on `N` lanes in lockstep, each lane with its own
/// run from τ = 0, started with [`Lockstep::start`] whenever the lane is free.
#[derive(Debug, Clone)]
pub struct Lockstep<'a, const N: usize = LANES> {
    batch: Batch<N>,
    bounds: [f64; 2],
    runs: [Option<LaneRun<'a>>; N],
    outcomes: [Outcome; N],
}

impl<'a, const N: usize> Lockstep<'a, N> {
    /// Lockstep runs with step `dt`, every lane free (parked at rest on `model`). The kernel
    /// flags states outside |θ| ≤ `bounds[0]`, |ξ| ≤ `bounds[1]`: runs with these bounds and the
    /// sections ξ′ = 0, θ′ = 0 (or fewer) are watched in full only on flagged steps; other runs
    /// on every step.
    pub fn new(model: &Model, dt: f64, bounds: [f64; 2]) -> Self {
        const { assert!(N <= 64, "a lockstep run reports its lanes in a 64-bit mask") };
        let idle = Outcome { reason: StopReason::EndTime, tau: 0.0, steps: 0, state: [0.0; 8] };
        Self { batch: Batch::idle(model, dt), bounds, runs: [None; N], outcomes: [idle; N] }
    }

    /// Starts a run on the free `lane`: `model` from `x0` at τ = 0, with the initial-value
    /// forcing when `forced`, under `options` — what
    /// `run(&mut Rk4::checked(model, dt, x0, forced)?, x0, options, sink)` does, or with
    /// `checked = false` `Rk4::new` (no step check, for a model checked before). Errors are
    /// those of `Rk4::checked` and `run`, in that order, and leave the lane free. A run that
    /// ends before its first step (no step to τ_end, or the sink stopped it at the first
    /// sample) returns its outcome and leaves the lane free; otherwise `None`.
    #[allow(clippy::too_many_arguments)]
    pub fn start<L: LaneSinks + ?Sized>(
        &mut self,
        lane: usize,
        model: Model,
        x0: &State,
        forced: bool,
        checked: bool,
        options: &RunOptions<'a>,
        sinks: &mut L,
    ) -> Result<Option<Outcome>, Error> {
        let dt = self.batch.dt();
        if checked {
            self.batch.load(lane, model, x0, forced)?;
        } else {
            self.batch.set_lane(lane, model, x0, forced);
        }
        let watch = match Watch::new(options, &model, dt, 0.0) {
            Ok(w) => w,
            Err(e) => {
                self.batch.stop_lane(lane);
                return Err(e);
            }
        };
        let first = watch.begin(0.0, x0, &mut LaneSink { lane, sinks });
        if let Some(reason) = first.or((watch.steps() == 0).then_some(StopReason::EndTime)) {
            self.batch.stop_lane(lane);
            return Ok(Some(Outcome { reason, tau: 0.0, steps: 0, state: *x0 }));
        }
        let flagged = watch.extrema_only(self.bounds[0], self.bounds[1]);
        self.runs[lane] = Some(LaneRun { watch, n: 0, n_f64: 0.0, flagged });
        Ok(None)
    }

    /// Ends the run of `lane` without an outcome and parks the lane.
    pub fn abandon(&mut self, lane: usize) {
        self.runs[lane] = None;
        self.batch.stop_lane(lane);
    }

    /// Whether any lane has a run.
    pub fn busy(&self) -> bool {
        self.runs.iter().any(Option::is_some)
    }

    /// The model of `lane` (of its current or last run).
    pub fn model(&self, lane: usize) -> &Model {
        self.batch.model(lane)
    }

    /// The outcome of the last run that ended on `lane` in [`Lockstep::step`].
    pub fn outcome(&self, lane: usize) -> &Outcome {
        &self.outcomes[lane]
    }

    /// One RK4 step of every lane, each run watched as `run` watches its step. Returns the
    /// lanes whose runs ended on this step (bit `j` for lane `j`); their outcomes are in
    /// [`Lockstep::outcome`] and the lanes are free (parked at rest).
    #[inline]
    pub fn step<L: LaneSinks + ?Sized>(&mut self, sinks: &mut L) -> u64 {
        let flag = self.batch.step_settle(self.bounds);
        let dt = self.batch.dt();
        let mut done = 0;
        for j in 0..N {
            let Some(run) = self.runs[j].as_mut() else { continue };
            // τ as `Rk4::tau`: steps × dτ.
            let tau0 = run.n_f64 * dt;
            run.n += 1;
            run.n_f64 += 1.0;
            let (n, tau1) = (run.n, run.n_f64 * dt);
            let mut sink = LaneSink { lane: j, sinks: &mut *sinks };
            let stop = if (flag && self.batch.flagged(j)) || !run.flagged {
                let (x0, x1, f0) = (self.batch.start_state(j), self.batch.state(j), self.batch.start_slope(j));
                let batch = &self.batch;
                run.watch.after_step(n, tau0, tau1, &x0, &x1, &f0, |y| batch.slope(j, y), &mut sink)
            } else {
                run.watch.moved(n, tau1, &self.batch.state(j), &mut sink)
            };
            let reason = match stop {
                Some(r) => r,
                None if n == run.watch.steps() => StopReason::EndTime,
                None => continue,
            };
            let (before, after) = (self.batch.start_state(j), self.batch.state(j));
            self.outcomes[j] = ended(self.batch.model(j), dt, reason, n, tau1, &before, &after);
            self.abandon(j);
            done |= 1 << j;
        }
        done
    }
}

/// One work item of [`settle`]: a run of `model` from `x0`, with the initial-value forcing when
/// `forced` (see [`Rk4::new`](crate::integrate::Rk4::new)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Work {
    /// The model (one case at one speed).
    pub model: Model,
    /// The initial state.
    pub x0: State,
    /// Whether the run starts from rest with the initial-value forcing.
    pub forced: bool,
}

/// What a lane is doing for its item.
#[derive(Debug, Clone, Copy)]
enum Phase {
    /// Nothing.
    Free,
    /// The settling run of item `item`, watched by the lane's meter.
    Settle { item: usize },
    /// The collection run of item `item`, after it settled into `lco`.
    Collect { item: usize, lco: Lco },
}

/// The lanes' sinks: a [`Meter`] per lane for the settling runs; the pitch maxima of the
/// collection runs go to `on_max`.
struct Phases<const N: usize, M> {
    meters: [Meter; N],
    phase: [Phase; N],
    on_max: M,
}

impl<const N: usize, M: FnMut(usize, f64)> LaneSinks for Phases<N, M> {
    #[inline]
    fn crossing(&mut self, lane: usize, c: &Crossing) -> ControlFlow<()> {
        match self.phase[lane] {
            Phase::Settle { .. } => self.meters[lane].crossing(c),
            Phase::Collect { item, .. } => {
                if !c.rising {
                    (self.on_max)(item, c.state[idx::THETA]);
                }
                ControlFlow::Continue(())
            }
            Phase::Free => ControlFlow::Continue(()),
        }
    }
    #[inline(always)]
    fn step(&mut self, lane: usize, tau: f64, x: &State) -> ControlFlow<()> {
        match self.phase[lane] {
            Phase::Settle { .. } => self.meters[lane].step(tau, x),
            _ => ControlFlow::Continue(()),
        }
    }
}

/// The section of a collection run: θ′ = 0 (its falling crossings are the pitch maxima).
static COLLECT_SECTIONS: [PoincareSection; 1] = [PoincareSection::PITCH_EXTREMA];

/// The measurement of a queue of work items on one [`Lockstep`] of `N` lanes.
struct Settler<'a, 'c, const N: usize, Q, M, D> {
    lanes: Lockstep<'a, N>,
    sinks: Phases<N, M>,
    options: &'c LcoOptions,
    settle: RunOptions<'a>,
    collect: Option<RunOptions<'a>>,
    control: &'c Control<'a>,
    next: Q,
    pending: Option<(usize, Work)>,
    failed: Option<usize>,
    on_done: D,
}

impl<'a, const N: usize, Q, M, D> Settler<'a, '_, N, Q, M, D>
where
    Q: FnMut() -> Option<(usize, Work)>,
    M: FnMut(usize, f64),
    D: FnMut(usize, Result<Lco, Error>),
{
    /// The next item to start, unless a stop was asked for or an item failed (items come in
    /// increasing order, so every later one is after the failed one).
    fn pull(&mut self) -> Option<(usize, Work)> {
        if self.control.stopped() || self.failed.is_some() {
            return None;
        }
        self.pending.take().or_else(|| (self.next)())
    }

    /// Hands item `item`'s result on. A failure (other than an interruption) abandons the items
    /// after it that are still running.
    fn report(&mut self, item: usize, result: Result<Lco, Error>) {
        if matches!(result, Err(ref e) if !matches!(e, Error::Interrupted)) {
            self.failed = Some(self.failed.map_or(item, |f| f.min(item)));
            for k in 0..N {
                if let Phase::Settle { item: i } | Phase::Collect { item: i, .. } = self.sinks.phase[k]
                    && i > item
                {
                    self.lanes.abandon(k);
                    self.sinks.phase[k] = Phase::Free;
                }
            }
        }
        (self.on_done)(item, result);
    }

    /// Moves `lane` on: `ended` is the outcome of its run that just ended (`None`: the lane is
    /// free). A settling run is classified; an LCO or aperiodic motion goes on to its collection
    /// run when the diagram asks for one; a finished item is reported and the lane takes the
    /// next item, until one is running or the queue is empty.
    fn feed(&mut self, lane: usize, mut ended: Option<Outcome>) {
        loop {
            let out = match ended.take() {
                Some(out) => out,
                None => {
                    self.sinks.phase[lane] = Phase::Free;
                    let Some((item, w)) = self.pull() else { return };
                    self.sinks.meters[lane] = Meter::new(self.options, 0.0, &w.x0);
                    self.sinks.phase[lane] = Phase::Settle { item };
                    match self.lanes.start(lane, w.model, &w.x0, w.forced, true, &self.settle, &mut self.sinks) {
                        Ok(None) => return,
                        Ok(Some(out)) => out,
                        Err(e) => {
                            self.report(item, Err(e));
                            continue;
                        }
                    }
                }
            };
            match self.sinks.phase[lane] {
                Phase::Free => {}
                Phase::Settle { item } => {
                    let model = *self.lanes.model(lane);
                    let result = finish(&self.sinks.meters[lane], &out, &model, self.options);
                    match (result, self.collect) {
                        (Ok(lco), Some(collect)) if !matches!(lco.kind, LcoKind::Equilibrium | LcoKind::Divergent) => {
                            // As `sweep::poincare_at`: a new stepper at the settled state, unforced.
                            self.sinks.phase[lane] = Phase::Collect { item, lco };
                            match self.lanes.start(lane, model, &lco.state, false, false, &collect, &mut self.sinks) {
                                Ok(None) => return,
                                Ok(Some(out)) => {
                                    ended = Some(out);
                                    continue;
                                }
                                Err(e) => self.report(item, Err(e)),
                            }
                        }
                        (result, _) => self.report(item, result),
                    }
                }
                Phase::Collect { item, lco } => {
                    let result = match out.reason {
                        StopReason::Interrupted => Err(Error::Interrupted),
                        StopReason::NumericalInstability { dt_max } => {
                            Err(Error::NumericalInstability { tau: lco.tau_end + out.tau, dt_max })
                        }
                        _ => Ok(lco),
                    };
                    self.report(item, result);
                }
            }
        }
    }
}

/// Measures the work items that `next` hands out (as `(index, item)`, indices increasing) on
/// `N` lanes in lockstep, each lane taking the next item as soon as its own is done, and calls
/// `on_done(index, result)` as each item finishes (in completion order). Each result is
/// [`measure_controlled`](crate::lco::measure_controlled)`(&item.model, &item.x0, item.forced,
/// options, control)` bit for bit, errors included.
///
/// With `collect_tau`, an item that settled into an LCO or aperiodic motion then runs a
/// bifurcation diagram's collection: `collect_tau` of τ from the settled state (a new run from
/// τ = 0, unforced, no decay stop, the section θ′ = 0), calling `on_max(index, θ)` at every pitch
/// maximum in time order; an interruption or numerical instability there is the item's error
/// (the latter at τ = settling τ + collection τ). Its result follows the collection.
///
/// A stop (`control`) starts no further item; the running ones end with
/// [`Error::Interrupted`]. After an item fails with any other error, no further item is started
/// and the running items after it are abandoned without a result, so the first failing item in
/// input order is among the results. Errors of `options` come as the first item's.
pub fn settle<const N: usize>(
    options: &LcoOptions,
    collect_tau: Option<f64>,
    control: &Control<'_>,
    mut next: impl FnMut() -> Option<(usize, Work)>,
    on_max: impl FnMut(usize, f64),
    mut on_done: impl FnMut(usize, Result<Lco, Error>),
) {
    if control.stopped() {
        return;
    }
    let Some((first, w)) = next() else { return };
    if let Err(e) = check_options(options) {
        on_done(first, Err(e));
        return;
    }
    let stop = control.stop_flag();
    let settle = run_options(options, stop);
    let collect = collect_tau.map(|tau_end| RunOptions {
        dt: options.dt,
        tau_end,
        every: u64::MAX,
        sections: &COLLECT_SECTIONS,
        decay: None,
        theta_bound: options.theta_bound,
        xi_bound: XI_BOUND,
        stop,
    });
    let idle = Meter::new(options, 0.0, &[0.0; 8]);
    let mut s = Settler {
        lanes: Lockstep::<N>::new(&w.model, options.dt, [options.theta_bound, XI_BOUND]),
        sinks: Phases { meters: core::array::from_fn(|_| idle.clone()), phase: [Phase::Free; N], on_max },
        options,
        settle,
        collect,
        control,
        next,
        pending: Some((first, w)),
        failed: None,
        on_done,
    };
    for lane in 0..N {
        s.feed(lane, None);
    }
    while s.lanes.busy() {
        let mut done = s.lanes.step(&mut s.sinks);
        while done != 0 {
            let lane = done.trailing_zeros() as usize;
            done &= done - 1;
            let out = *s.lanes.outcome(lane);
            s.feed(lane, Some(out));
        }
    }
}

/// [`settle`] without collection over the slice `work` in order: `on_done(k, result)` with
/// `result` = [`measure_controlled`](crate::lco::measure_controlled) of `work[k]`.
pub fn measure_all<const N: usize>(
    work: &[Work],
    options: &LcoOptions,
    control: &Control<'_>,
    on_done: impl FnMut(usize, Result<Lco, Error>),
) {
    let mut items = work.iter().copied().enumerate();
    settle::<N>(options, None, control, || items.next(), |_, _| {}, on_done);
}
