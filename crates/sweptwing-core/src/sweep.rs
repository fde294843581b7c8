//! Parameter sweeps above the core: they allocate their results and run in parallel (rayon),
//! each point independent of scheduling, results in input order.

use crate::case::{Case, LiftSlope};
use crate::error::Error;
use crate::flutter::{Flutter, FlutterOptions};
use crate::galerkin::{ModeCounts, ModePairIntegrals};
use crate::modal::{ForStateDim, for_state_dim};
use crate::multimode::boundary as flutter;
use crate::paper::{TABLE2, Table2Row};
use rayon::prelude::*;
use std::vec::Vec;

/// Most points of any sweep (speeds, speed ratios, sweep angles, grid points), defined with the
/// other caps in [`crate::ops::limits`].
pub use crate::ops::limits::MAX_SWEEP_POINTS;

/// Pitch disturbance (radians, ~0.006°) a continued sweep adds to a run that decayed to rest,
/// so that an instability at the next speed can grow from it: a wind tunnel is never perfectly
/// quiet. Small enough not to select an LCO, large enough to grow out of rounding within a run.
pub const EQUILIBRIUM_KICK: f64 = 1e-4;

/// A speed-to-speed change counts as a jump when it is also more than this many times the
/// change on either side: a discontinuity, not the steep √(U − U_L) growth above flutter.
pub const JUMP_CONTRAST: f64 = 3.0;

/// Default τ over which a bifurcation diagram collects Poincaré points after settling: some
/// thirty periods of the presets' LCOs (period ~ 2π U*/ω ≈ 50 τ), enough to show a period-8
/// orbit's points several times.
pub const DEFAULT_COLLECT_TAU: f64 = 1500.0;

/// Default distance, relative to the amplitude, below which two pitch maxima are one Poincaré
/// point: a thousand times the settling test's 1e-7 (`LcoOptions::rel_tol`), so the maxima of a
/// settled LCO merge, and fine enough to keep the points of a period-doubled orbit apart.
pub const DEFAULT_DISTINCT_TOL: f64 = 1e-4;

/// Amplitude floor (degrees) of the distinctness tolerance of Poincaré points, so that an orbit
/// of vanishing amplitude still has a positive tolerance.
pub const AMPLITUDE_FLOOR_DEG: f64 = 1e-12;

/// A batched run whose maxima spread over at most this (degrees) and sit at its final pitch is
/// at rest: a micro-degree is far below any LCO and above the rounding of a decayed motion.
pub const REST_SPREAD_DEG: f64 = 1e-6;

/// More distinct pitch maxima than this after the transient make a batched run aperiodic: the
/// time-domain measurement calls motions periodic up to period k = block/2 = 8 at its default
/// block of 16 cycles, and a period-k orbit shows up to 2k distinct maxima (each cycle may have a
/// secondary maximum).
pub const MAX_PERIODIC_POINTS: usize = 16;

/// Most RK4 steps a sweep of time-domain runs may need (points × τ_max/dτ, the worst case of
/// runs that never settle): the budget of one trajectory,
/// [`MAX_STEPS`](crate::ops::limits::MAX_STEPS) = 10¹⁰ steps, about ten minutes of one core at
/// ~50 ns a step. It bounds the sweeps that cannot be interrupted from a front end.
pub const MAX_SWEEP_STEPS: f64 = crate::ops::limits::MAX_STEPS as f64;

/// Refuses a sweep of time-domain runs that could take more than [`MAX_SWEEP_STEPS`] steps.
/// (Bad `dt` or `tau_max` are left to the runs, which name them.)
pub fn check_steps(runs: f64, options: &crate::lco::LcoOptions, how: &'static str) -> Result<(), Error> {
    let (dt, tau) = (options.dt, options.tau_max);
    if !(dt.is_finite() && dt > 0.0 && tau.is_finite() && tau > 0.0) {
        return Ok(());
    }
    crate::ops::limits::check("time steps", runs * (tau / dt), MAX_SWEEP_STEPS, how)
}

/// Refuses a sweep of `requested` points above [`MAX_SWEEP_POINTS`] (before anything is
/// allocated); `how` tells the user how to shrink it.
pub fn check_points(requested: f64, how: &'static str) -> Result<(), Error> {
    crate::ops::limits::check("points", requested, MAX_SWEEP_POINTS as f64, how)
}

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
    check_points(sweeps_deg.len() as f64 * slopes.len() as f64, "give fewer sweep angles")?;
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
    continued_sweep_with(case, speed_ratios, options, start, &Control::NONE)
}

/// [`continued_sweep`] under a [`Control`]: every run polls the stop flag (a stop returns
/// [`Error::Interrupted`]) and each finished speed ticks the progress. With several modes each
/// speed runs on the [`crate::modal::ModalModel`] of 4(N + M) states from the previous run's
/// whole final state (a given `start` sets the first eight places, the higher modes at rest).
pub fn continued_sweep_with(
    case: &Case,
    speed_ratios: &[f64],
    options: &crate::lco::LcoOptions,
    start: Option<crate::model::State>,
    control: &Control<'_>,
) -> Result<Vec<SweepPoint>, Error> {
    if !ModeCounts::of(case).single() {
        let (integrals, fl) = several_setup(case, speed_ratios.len(), Some(options))?;
        let work = ContinuedSeveral {
            case,
            integrals: &integrals,
            flutter: &fl,
            speed_ratios,
            down: &[],
            options,
            start,
            control,
        };
        return Ok(for_state_dim(ModeCounts::of(case), work)?.0);
    }
    let sys = crate::model::Aeroelastic::new(case)?;
    check_points(speed_ratios.len() as f64, "give fewer speed ratios")?;
    check_steps(speed_ratios.len() as f64, options, "give fewer speed ratios or a shorter tau_max")?;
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
        let l = crate::lco::measure_controlled(&model, &x, forced, options, control)?;
        control.tick();
        // A run that decayed keeps a tiny disturbance for the next speed, so that an instability
        // there can grow from it (a wind tunnel is never perfectly quiet).
        x = l.state;
        if l.kind == crate::lco::LcoKind::Equilibrium {
            x[crate::model::idx::THETA] += EQUILIBRIUM_KICK;
        }
        forced = false;
        out.push(SweepPoint { speed_ratio: r, lco: l });
    }
    Ok(out)
}

/// A several-mode case checked for a sweep of `points` time-domain runs (validated, its mass
/// matrix positive definite, the points and, with `steps`, the steps within their caps), with
/// its mode-pair integrals and its linear flutter point ([`Error::NoFlutter`] when stable).
fn several_setup(
    case: &Case,
    points: usize,
    steps: Option<&crate::lco::LcoOptions>,
) -> Result<(ModePairIntegrals, Flutter), Error> {
    case.validate()?;
    crate::multimode::ModalSystem::new(case)?;
    check_points(points as f64, "give fewer speed ratios")?;
    if let Some(options) = steps {
        check_steps(points as f64, options, "give fewer speed ratios or a shorter tau_max")?;
    }
    let fl = crate::multimode::flutter(case, &FlutterOptions::default())?;
    if fl.kind == crate::flutter::FlutterKind::Stable {
        return Err(Error::NoFlutter { up_to: fl.speed });
    }
    Ok((ModePairIntegrals::of(case), fl))
}

/// The several-mode model of `case` at U/U_L = `r` of its flutter point `fl`: U* as
/// [`crate::flutter::Speed::ratio_speed`] gives it for `ops::lco` (an invalid ratio refused).
fn modal_at<const S: usize>(
    case: &Case,
    integrals: &ModePairIntegrals,
    fl: &Flutter,
    r: f64,
) -> Result<crate::modal::ModalModel<S>, Error> {
    crate::flutter::Speed::check_ratio(r)?;
    let u = crate::flutter::Speed::ratio_speed(r, fl)?;
    crate::modal::ModalModel::with_integrals(case, integrals, u * case.cos_sweep())
}

/// The start of a several-mode continued run: the given eight single-mode places (the higher
/// modes at rest, no initial-value forcing), else the case's initial condition (forced).
fn start_of<const S: usize>(case: &Case, start: Option<crate::model::State>) -> ([f64; S], bool) {
    match start {
        Some(x) => (core::array::from_fn(|i| x.get(i).copied().unwrap_or(0.0)), false),
        None => (crate::modal::initial_state::<S>(case), true),
    }
}

/// [`continued_sweep_with`] for several modes: each speed's run on the
/// [`crate::modal::ModalModel`] of `S` states from the previous run's whole final state.
struct ContinuedSeveral<'r, 's> {
    case: &'r Case,
    integrals: &'r ModePairIntegrals,
    flutter: &'r Flutter,
    speed_ratios: &'r [f64],
    /// A second sweep started from the first one's last final state, the whole 4(N + M)-state
    /// one (empty: none).
    down: &'r [f64],
    options: &'r crate::lco::LcoOptions,
    start: Option<crate::model::State>,
    control: &'r Control<'s>,
}

impl ForStateDim for ContinuedSeveral<'_, '_> {
    type Output = (Vec<SweepPoint>, Vec<SweepPoint>);
    fn with<const S: usize>(self) -> Result<Self::Output, Error> {
        let (x, forced) = start_of::<S>(self.case, self.start);
        let sweep = |ratios: &[f64], mut x: [f64; S], mut forced: bool| -> Result<_, Error> {
            let mut out = Vec::with_capacity(ratios.len());
            let mut last = x;
            for &r in ratios {
                let model = modal_at::<S>(self.case, self.integrals, self.flutter, r)?;
                let (l, end) = crate::lco::measure_of(&model, &x, forced, self.options, self.control)?;
                self.control.tick();
                // As for one mode: a run that decayed keeps a tiny pitch disturbance.
                (x, last) = (end, end);
                if l.kind == crate::lco::LcoKind::Equilibrium {
                    x[crate::model::idx::THETA] += EQUILIBRIUM_KICK;
                }
                forced = false;
                out.push(SweepPoint { speed_ratio: r, lco: l });
            }
            Ok((out, last))
        };
        let (up, top) = sweep(self.speed_ratios, x, forced)?;
        let down = if self.down.is_empty() { Vec::new() } else { sweep(self.down, top, false)?.0 };
        Ok((up, down))
    }
}

/// Two continued sweeps, the second (`down`) started from the first one's last final state, as
/// [`continued_sweep_with`] twice with the first's last `lco.state` as the second's start; with
/// several modes the whole 4(N + M)-state final state is carried across (`lco.state` holds its
/// first eight places).
pub fn up_and_down_sweeps(
    case: &Case,
    up: &[f64],
    down: &[f64],
    options: &crate::lco::LcoOptions,
    control: &Control<'_>,
) -> Result<(Vec<SweepPoint>, Vec<SweepPoint>), Error> {
    if !ModeCounts::of(case).single() {
        let (integrals, fl) = several_setup(case, up.len() + down.len(), Some(options))?;
        let work = ContinuedSeveral {
            case,
            integrals: &integrals,
            flutter: &fl,
            speed_ratios: up,
            down,
            options,
            start: None,
            control,
        };
        return for_state_dim(ModeCounts::of(case), work);
    }
    let up_sweep = continued_sweep_with(case, up, options, None, control)?;
    let top = up_sweep.last().map(|p| p.lco.state);
    let down_sweep = continued_sweep_with(case, down, options, top, control)?;
    Ok((up_sweep, down_sweep))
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
            kind || (d > threshold && d > JUMP_CONTRAST * before && d > JUMP_CONTRAST * after)
        })
        .map(|i| 0.5 * (points[i].speed_ratio + points[i + 1].speed_ratio))
        .collect()
}

/// How a bifurcation diagram moves through its speeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// Increasing speed, each run from the previous run's final state.
    Up,
    /// Decreasing speed, likewise (starting from the top speed's motion reached from rest).
    Down,
    /// Up, then down.
    Both,
    /// Every speed from the case's initial condition, independently (in lockstep batches, in
    /// parallel).
    FromRest,
}

impl Direction {
    /// The name users see.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Up => "up",
            Self::Down => "down",
            Self::Both => "both",
            Self::FromRest => "from-rest",
        }
    }
}

/// Settings of [`bifurcation`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BifurcationOptions {
    /// The settling run at each speed.
    pub lco: crate::lco::LcoOptions,
    /// After settling, Poincaré points are collected over this many τ.
    pub collect_tau: f64,
    /// Maxima closer than this fraction of the amplitude are one point (periodic motion).
    pub distinct_tol: f64,
}

impl Default for BifurcationOptions {
    fn default() -> Self {
        Self {
            lco: crate::lco::LcoOptions::default(),
            collect_tau: DEFAULT_COLLECT_TAU,
            distinct_tol: DEFAULT_DISTINCT_TOL,
        }
    }
}

/// The Poincaré points of θ at one speed of a bifurcation diagram.
#[derive(Debug, Clone, PartialEq)]
pub struct BifurcationPoint {
    /// U/U_L.
    pub speed_ratio: f64,
    /// `Up`, `Down` or `FromRest`.
    pub direction: Direction,
    /// What the motion settled into.
    pub kind: crate::lco::LcoKind,
    /// Whether it settled before the measurement's τ limit.
    pub converged: bool,
    /// Pitch maxima after the transient, degrees (distinct values for periodic motion; all of
    /// them for aperiodic motion; the equilibrium pitch itself at rest).
    pub alpha_deg: Vec<f64>,
    /// Time-averaged pitch, degrees (`None` when divergent, and not measured by
    /// [`bifurcation_batched`]).
    pub mean_deg: Option<f64>,
}

/// Collects pitch maxima.
struct Maxima(Vec<f64>);
impl<const S: usize> crate::integrate::Sink<S> for Maxima {
    fn crossing(&mut self, c: &crate::integrate::Crossing<S>) -> core::ops::ControlFlow<()> {
        if !c.rising {
            self.0.push(c.state[crate::model::idx::THETA].to_degrees());
        }
        core::ops::ControlFlow::Continue(())
    }
}

/// Settles the motion at one model from `x0` on one trajectory
/// ([`crate::lco::measure_controlled`]), then collects its Poincaré points over
/// `o.collect_tau` from the settled state (a new unforced stepper from τ = 0): the pitch maxima,
/// distinct to `o.distinct_tol` of the amplitude for an LCO, all of them for aperiodic motion,
/// the equilibrium pitch at rest, none when divergent. [`bifurcation`] from rest computes the
/// same on lockstep lanes ([`crate::settle::settle`]), bit for bit; the continued directions
/// call this.
pub fn poincare_at(
    model: &crate::model::Model,
    x0: &crate::model::State,
    forced: bool,
    o: &BifurcationOptions,
    control: &Control<'_>,
) -> Result<(crate::lco::Lco, Vec<f64>), Error> {
    let (l, points, _) = poincare_of(model, x0, forced, o, control)?;
    Ok((l, points))
}

/// [`poincare_at`] for any [`crate::integrate::Dynamics`] of `S` states (several modes,
/// [`crate::modal::ModalModel`]): the measurement ([`crate::lco::measure_of`]), the Poincaré
/// points of θ₁ collected from the whole settled state, and that state (where a continued
/// diagram goes on from).
pub fn poincare_of<M: crate::integrate::Dynamics<S>, const S: usize>(
    model: &M,
    x0: &[f64; S],
    forced: bool,
    o: &BifurcationOptions,
    control: &Control<'_>,
) -> Result<(crate::lco::Lco, Vec<f64>, [f64; S]), Error> {
    use crate::lco::LcoKind;
    let (l, state) = crate::lco::measure_of(model, x0, forced, &o.lco, control)?;
    if matches!(l.kind, LcoKind::Equilibrium | LcoKind::Divergent) {
        return Ok((l, poincare_points(&l, Vec::new(), o), state));
    }
    let mut rk = crate::integrate::Rk4::new(*model, o.lco.dt, &state, false)?;
    let sections = [crate::integrate::PoincareSection::PITCH_EXTREMA];
    let run = crate::integrate::RunOptions {
        dt: o.lco.dt,
        tau_end: o.collect_tau,
        every: u64::MAX,
        sections: &sections,
        decay: None,
        theta_bound: o.lco.theta_bound,
        xi_bound: crate::integrate::XI_BOUND,
        stop: control.stop_flag(),
    };
    let mut maxima = Maxima(Vec::new());
    let out = crate::integrate::run(&mut rk, &state, &run, &mut maxima)?;
    match out.reason {
        crate::integrate::StopReason::Interrupted => return Err(Error::Interrupted),
        crate::integrate::StopReason::NumericalInstability { dt_max } => {
            return Err(Error::NumericalInstability { tau: l.tau_end + out.tau, dt_max });
        }
        _ => {}
    }
    Ok((l, poincare_points(&l, maxima.0, o), state))
}

/// The Poincaré points of a diagram's speed from its measurement `l` and the pitch maxima
/// (degrees, in time order) of its collection run: the equilibrium pitch at rest, none when
/// divergent, the maxima distinct to `o.distinct_tol` of the amplitude (sorted) for an LCO, all
/// of them for aperiodic motion.
fn poincare_points(l: &crate::lco::Lco, mut maxima: Vec<f64>, o: &BifurcationOptions) -> Vec<f64> {
    use crate::lco::LcoKind;
    match l.kind {
        LcoKind::Equilibrium => vec![l.mean_deg],
        LcoKind::Divergent => Vec::new(),
        LcoKind::Lco => {
            maxima.sort_by(f64::total_cmp);
            let tol = o.distinct_tol * l.amplitude_deg.max(AMPLITUDE_FLOOR_DEG);
            maxima.dedup_by(|a, b| (*a - *b).abs() <= tol);
            maxima
        }
        LcoKind::Aperiodic | LcoKind::QuasiPeriodic | LcoKind::Chaotic => maxima,
    }
}

/// A settled item of [`settle_all`]: its measurement and its collection's pitch maxima, degrees.
type Settled = (crate::lco::Lco, Vec<f64>);

/// The measurement of every work item on lockstep lanes ([`crate::settle::settle`] on batches of
/// [`crate::batch::LANES`]), one lockstep run per rayon thread, all pulling from one queue. Per
/// item in input order: the result of [`crate::lco::measure_controlled`] (bit for bit) and, with
/// `collect_tau`, the pitch maxima (degrees) of the diagram's collection run after it, or `None`
/// when a stop came before it finished. The error is the first failing item's in input order
/// (the items after it are not finished). Each finished item ticks the progress. What each
/// item gives does not depend on the lane, the run or the thread count.
pub(crate) fn settle_all(
    work: &[crate::settle::Work],
    options: &crate::lco::LcoOptions,
    collect_tau: Option<f64>,
    control: &Control<'_>,
) -> Result<Vec<Option<Settled>>, Error> {
    use core::sync::atomic::{AtomicUsize, Ordering::Relaxed};
    type Done = Vec<(usize, Result<Settled, Error>)>;
    let len = work.len();
    let next = AtomicUsize::new(0);
    let failed = AtomicUsize::new(usize::MAX);
    let runs = rayon::current_num_threads().min(len.div_ceil(crate::batch::LANES)).max(1);
    let parts: Vec<Done> = (0..runs)
        .into_par_iter()
        .map(|_| {
            // Maxima of the items in collection on this run's lanes.
            let open = core::cell::RefCell::new(Vec::<(usize, Vec<f64>)>::new());
            let mut done: Done = Vec::new();
            crate::settle::settle::<{ crate::batch::LANES }>(
                options,
                collect_tau,
                control,
                || {
                    let first_failed = failed.load(Relaxed);
                    let i = next.fetch_add(1, Relaxed);
                    (i < len && i < first_failed).then(|| (i, work[i]))
                },
                |i, theta| {
                    let mut open = open.borrow_mut();
                    match open.iter_mut().find(|(k, _)| *k == i) {
                        Some((_, v)) => v.push(theta.to_degrees()),
                        None => open.push((i, vec![theta.to_degrees()])),
                    }
                },
                |i, result| {
                    let mut open = open.borrow_mut();
                    let maxima =
                        open.iter().position(|(k, _)| *k == i).map_or_else(Vec::new, |p| open.swap_remove(p).1);
                    match &result {
                        Ok(_) => control.tick(),
                        Err(Error::Interrupted) => {}
                        Err(_) => {
                            failed.fetch_min(i, Relaxed);
                        }
                    }
                    done.push((i, result.map(|l| (l, maxima))));
                },
            );
            done
        })
        .collect();
    let mut slots: Vec<Option<Result<Settled, Error>>> = (0..len).map(|_| None).collect();
    for (i, r) in parts.into_iter().flatten() {
        slots[i] = Some(r);
    }
    let mut out = Vec::with_capacity(len);
    for slot in slots {
        match slot {
            None | Some(Err(Error::Interrupted)) => out.push(None),
            Some(Err(e)) => return Err(e),
            Some(Ok(v)) => out.push(Some(v)),
        }
    }
    Ok(out)
}

/// The work items of runs from `x0` (forced) at `speeds`, up to the first speed whose model
/// cannot be built, with that error: the items and the error come out in input order.
pub(crate) fn work_at_speeds(
    sys: &crate::model::Aeroelastic,
    speeds: impl Iterator<Item = f64>,
    x0: &crate::model::State,
) -> (Vec<crate::settle::Work>, Option<Error>) {
    let mut work = Vec::new();
    for u in speeds {
        match sys.at_speed(u) {
            Ok(model) => work.push(crate::settle::Work { model, x0: *x0, forced: true }),
            Err(e) => return (work, Some(e)),
        }
    }
    (work, None)
}

/// An aperiodic motion with measured cycles classified by its largest Lyapunov exponent from
/// its final state (chaotic, quasi-periodic or still aperiodic), as `ops::lco` does
/// ([`crate::lco::classify_by_exponent`]).
fn classify_aperiodic(
    model: &crate::model::Model,
    l: &mut crate::lco::Lco,
    options: &BifurcationOptions,
) -> Result<(), Error> {
    if crate::lco::needs_exponent(l) {
        let o = crate::lyapunov::LyapunovOptions {
            dt: options.lco.dt,
            transient: crate::lyapunov::DEFAULT_TRANSIENT,
            duration: crate::lyapunov::DEFAULT_DURATION,
        };
        let lambda = crate::lyapunov::model_exponent(model, &l.state, &o)?;
        crate::lco::classify_by_exponent(l, lambda);
    }
    Ok(())
}

/// A bifurcation diagram: the Poincaré points (pitch maxima) after transients at each speed
/// ratio (paper Fig. 5a). `Up`/`Down` continue each run from the previous one's final state
/// (hysteresis shows as different points up and down); `FromRest` runs every speed from the
/// case's initial condition on lockstep lanes ([`crate::settle::settle`], lanes refilled from
/// the queue of speeds, one lockstep run per thread), each point bit for bit [`poincare_at`]'s,
/// and returns them in input order whatever the thread count; an error is the first failing
/// speed's. An aperiodic point with measured cycles is classified by its largest Lyapunov
/// exponent (chaotic, quasi-periodic or aperiodic). `stop` (e.g. set by Ctrl-C) ends the sweep
/// early with the points done so far;
/// `progress` is called once per finished speed.
///
/// With several modes every speed runs on the [`crate::modal::ModalModel`] of its state size
/// ([`poincare_of`]: the Poincaré points on θ₁), from rest one run per speed in parallel (the
/// lockstep lanes take one mode of each), continued from the whole final state; aperiodic
/// motion is not classified by a Lyapunov exponent (as in `ops::lco`).
pub fn bifurcation(
    case: &Case,
    speed_ratios: &[f64],
    direction: Direction,
    options: &BifurcationOptions,
    control: &Control<'_>,
) -> Result<Vec<BifurcationPoint>, Error> {
    if !ModeCounts::of(case).single() {
        speed_ratios.iter().try_for_each(|&r| crate::flutter::Speed::check_ratio(r))?;
        let (integrals, fl) = several_setup(case, speed_ratios.len(), None)?;
        let work =
            DiagramSeveral { case, integrals: &integrals, flutter: &fl, speed_ratios, direction, options, control };
        return for_state_dim(ModeCounts::of(case), work);
    }
    let sys = crate::model::Aeroelastic::new(case)?;
    check_points(speed_ratios.len() as f64, "give fewer speed ratios")?;
    let fl = crate::flutter::flutter_of(&sys, &FlutterOptions::default())?;
    if fl.kind == crate::flutter::FlutterKind::Stable {
        return Err(Error::NoFlutter { up_to: fl.speed });
    }
    for &r in speed_ratios {
        if !(r.is_finite() && r > 0.0) {
            return Err(Error::InvalidArgument {
                name: "speed_ratio",
                value: r,
                allowed: "must be a finite number > 0",
            });
        }
    }
    let point = |r: f64, x0: &crate::model::State, forced: bool, dir: Direction| -> Result<_, Error> {
        let model = sys.at_speed(r * fl.speed)?;
        let (mut l, alpha_deg) = poincare_at(&model, x0, forced, options, control)?;
        classify_aperiodic(&model, &mut l, options)?;
        control.tick();
        Ok((diagram_point(r, dir, &l, alpha_deg), l.state))
    };
    let x_rest = crate::integrate::initial_state(case);
    let continued = |ratios: &[f64], dir: Direction, start: Option<crate::model::State>| {
        continued_diagram(ratios, dir, start.map_or((x_rest, true), |x| (x, false)), control, point)
    };
    match direction {
        Direction::FromRest => {
            // Every speed on lockstep lanes: the points of `poincare_at`, bit for bit.
            let (work, unbuilt) = work_at_speeds(&sys, speed_ratios.iter().map(|r| r * fl.speed), &x_rest);
            let mut done = settle_all(&work, &options.lco, Some(options.collect_tau), control)?;
            if let Some(e) = unbuilt {
                return Err(e);
            }
            // Aperiodic motion told apart by its exponent, in parallel as the runs were.
            done.par_iter_mut()
                .zip(work.par_iter())
                .try_for_each(|(d, w)| d.as_mut().map_or(Ok(()), |(l, _)| classify_aperiodic(&w.model, l, options)))?;
            Ok(speed_ratios
                .iter()
                .zip(done)
                .filter_map(|(&r, d)| d.map(|(l, maxima)| (r, l, maxima)))
                .map(|(speed_ratio, l, maxima)| {
                    diagram_point(speed_ratio, direction, &l, poincare_points(&l, maxima, options))
                })
                .collect())
        }
        _ => diagram_directions(direction, speed_ratios, control, continued),
    }
}

/// The diagram's point at U/U_L = `r` from its measurement `l` and its Poincaré points.
fn diagram_point(r: f64, direction: Direction, l: &crate::lco::Lco, alpha_deg: Vec<f64>) -> BifurcationPoint {
    BifurcationPoint {
        speed_ratio: r,
        direction,
        kind: l.kind,
        converged: l.converged,
        alpha_deg,
        mean_deg: Some(l.mean_deg).filter(|m| !m.is_nan()),
    }
}

/// The continued directions of a diagram over `ratios` in order, each speed's `point` (its
/// diagram point and final state from a start state, forced or not) run from the previous
/// speed's final state, the first from `start`; a run that decayed to rest keeps a pitch
/// disturbance of [`EQUILIBRIUM_KICK`]. A stop ends it with the points done; the last state is
/// returned for the way back down.
fn continued_diagram<const S: usize>(
    ratios: &[f64],
    dir: Direction,
    start: ([f64; S], bool),
    control: &Control<'_>,
    point: impl Fn(f64, &[f64; S], bool, Direction) -> Result<(BifurcationPoint, [f64; S]), Error>,
) -> Result<(Vec<BifurcationPoint>, [f64; S]), Error> {
    let mut out = Vec::with_capacity(ratios.len());
    let (mut x, mut forced) = start;
    for &r in ratios {
        if control.stopped() {
            break;
        }
        let (p, mut xn) = match point(r, &x, forced, dir) {
            Err(Error::Interrupted) => break,
            other => other?,
        };
        if p.kind == crate::lco::LcoKind::Equilibrium {
            xn[crate::model::idx::THETA] += EQUILIBRIUM_KICK;
        }
        out.push(p);
        x = xn;
        forced = false;
    }
    Ok((out, x))
}

/// [`bifurcation`] for several modes: every speed on the [`crate::modal::ModalModel`] of `S`
/// states with [`poincare_of`] (the Poincaré points on θ₁ as for one mode), the continued
/// directions from the previous speed's whole final state, from rest one run per speed in
/// parallel (rayon; the lockstep lanes take one mode of each). An aperiodic point with
/// measured cycles is classified by its largest Lyapunov exponent
/// ([`crate::lyapunov::modal_exponent`]), as in `ops::lco`.
struct DiagramSeveral<'r, 's> {
    case: &'r Case,
    integrals: &'r ModePairIntegrals,
    flutter: &'r Flutter,
    speed_ratios: &'r [f64],
    direction: Direction,
    options: &'r BifurcationOptions,
    control: &'r Control<'s>,
}

impl ForStateDim for DiagramSeveral<'_, '_> {
    type Output = Vec<BifurcationPoint>;
    fn with<const S: usize>(self) -> Result<Self::Output, Error> {
        let Self { case, integrals, flutter, speed_ratios, direction, options, control } = self;
        let point = |r: f64, x0: &[f64; S], forced: bool, dir: Direction| {
            let model = modal_at::<S>(case, integrals, flutter, r)?;
            let (mut l, alpha_deg, state) = poincare_of(&model, x0, forced, options, control)?;
            if crate::lco::needs_exponent(&l) {
                let o = crate::lyapunov::LyapunovOptions {
                    dt: options.lco.dt,
                    transient: crate::lyapunov::DEFAULT_TRANSIENT,
                    duration: crate::lyapunov::DEFAULT_DURATION,
                };
                let lambda = crate::lyapunov::modal_exponent(&model, &state, &o)?;
                crate::lco::classify_by_exponent(&mut l, lambda);
            }
            control.tick();
            Ok((diagram_point(r, dir, &l, alpha_deg), state))
        };
        let x_rest = crate::modal::initial_state::<S>(case);
        let continued = |ratios: &[f64], dir: Direction, start: Option<[f64; S]>| {
            continued_diagram(ratios, dir, start.map_or((x_rest, true), |x| (x, false)), control, point)
        };
        match direction {
            Direction::FromRest => {
                let done: Vec<Result<Option<BifurcationPoint>, Error>> = speed_ratios
                    .par_iter()
                    .map(|&r| {
                        if control.stopped() {
                            return Ok(None);
                        }
                        match point(r, &x_rest, true, direction) {
                            Ok((p, _)) => Ok(Some(p)),
                            Err(Error::Interrupted) => Ok(None),
                            Err(e) => Err(e),
                        }
                    })
                    .collect();
                // In input order, the first error that of the first failing speed; a stop leaves
                // out the speeds not finished.
                let done: Vec<Option<BifurcationPoint>> = done.into_iter().collect::<Result<_, _>>()?;
                Ok(done.into_iter().flatten().collect())
            }
            _ => diagram_directions(direction, speed_ratios, control, continued),
        }
    }
}

/// The continued directions of a diagram (`Up`, `Down`, `Both`) by `continued` (the speeds in
/// order from a start state, `None`: from rest), the way down of `Both` from the top speed's
/// final state.
fn diagram_directions<X>(
    direction: Direction,
    speed_ratios: &[f64],
    control: &Control<'_>,
    continued: impl Fn(&[f64], Direction, Option<X>) -> Result<(Vec<BifurcationPoint>, X), Error>,
) -> Result<Vec<BifurcationPoint>, Error> {
    match direction {
        Direction::Down => {
            let mut down: Vec<f64> = speed_ratios.to_vec();
            down.sort_by(|a, b| b.total_cmp(a));
            Ok(continued(&down, Direction::Down, None)?.0)
        }
        Direction::Both => {
            let mut up: Vec<f64> = speed_ratios.to_vec();
            up.sort_by(f64::total_cmp);
            let (mut out, top) = continued(&up, Direction::Up, None)?;
            let down: Vec<f64> = up.iter().rev().copied().collect();
            if !control.stopped() {
                out.extend(continued(&down, Direction::Down, Some(top))?.0);
            }
            Ok(out)
        }
        Direction::Up | Direction::FromRest => Ok(continued(speed_ratios, Direction::Up, None)?.0),
    }
}

pub use crate::control::Control;

/// What a grid sweep computes at each point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Quantity {
    /// The linear flutter point.
    Flutter,
    /// The time-domain LCO measurement at this speed ratio to the point's own flutter speed.
    Lco {
        /// U/U_L.
        speed_ratio: f64,
    },
}

/// One point of a grid sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct GridRow {
    /// The axis values of this point, in axis order.
    pub values: Vec<f64>,
    /// The flutter result (always computed: the LCO speed is relative to it).
    pub flutter: Flutter,
    /// The LCO measurement, for [`Quantity::Lco`].
    pub lco: Option<crate::lco::Lco>,
}

/// How a grid point's LCO is run: on lockstep lanes (one mode of each), or on its own (several
/// modes: the point's case and U*).
enum GridRun {
    Lanes(Box<crate::settle::Work>),
    Several(Box<Case>, f64),
}

/// A parallel sweep over the Cartesian product of case-parameter axes (C order: the last axis
/// varies fastest), each point independent; rows come back in grid order whatever the thread
/// count. Axis names are TOML keys (see [`Case::set`]). [`Quantity::Lco`] measures every point
/// from rest on lockstep lanes, each [`crate::lco::measure`] bit for bit; a stop leaves out
/// the points not finished, and an error is the first failing point's in grid order. A point
/// with several modes has the several-mode flutter point and the run of `ops::lco` (one run per
/// point, in parallel: the lockstep lanes take one mode of each).
pub fn grid_sweep(
    case: &Case,
    axes: &[(&str, &[f64])],
    what: Quantity,
    control: &Control<'_>,
) -> Result<Vec<GridRow>, Error> {
    use rayon::prelude::*;
    for (name, _) in axes {
        let mut probe = *case;
        probe.set(name, 0.0)?;
    }
    check_points(axes.iter().map(|(_, v)| v.len() as f64).product(), "give fewer values per axis")?;
    let total: usize = axes.iter().map(|(_, v)| v.len()).product();
    // Each point's flutter solve (in parallel); an LCO grid's runs follow on lockstep lanes.
    let point = |i: usize| -> Result<Option<(GridRow, Option<GridRun>)>, Error> {
        if control.stopped() {
            return Ok(None);
        }
        let mut c = *case;
        let mut values = Vec::with_capacity(axes.len());
        let mut rest = i;
        let mut idx = vec![0; axes.len()];
        for (k, (_, v)) in axes.iter().enumerate().rev() {
            idx[k] = rest % v.len();
            rest /= v.len();
        }
        for (k, (name, v)) in axes.iter().enumerate() {
            c.set(name, v[idx[k]])?;
            values.push(v[idx[k]]);
        }
        if !ModeCounts::of(&c).single() {
            // Several modes: the several-mode boundary, and the run of `ops::lco` at the point.
            c.validate()?;
            crate::multimode::ModalSystem::new(&c)?;
            let f = crate::multimode::flutter(&c, &FlutterOptions::default())?;
            let run = match what {
                Quantity::Flutter => {
                    control.tick();
                    None
                }
                Quantity::Lco { speed_ratio } => {
                    Some(GridRun::Several(Box::new(c), crate::flutter::Speed::ratio_speed(speed_ratio, &f)?))
                }
            };
            return Ok(Some((GridRow { values, flutter: f, lco: None }, run)));
        }
        let sys = crate::model::Aeroelastic::new(&c)?;
        let f = crate::flutter::flutter_of(&sys, &FlutterOptions::default())?;
        let work = match what {
            Quantity::Flutter => {
                control.tick();
                None
            }
            Quantity::Lco { speed_ratio } => {
                if f.kind == crate::flutter::FlutterKind::Stable {
                    return Err(Error::NoFlutter { up_to: f.speed });
                }
                let model = sys.at_speed(speed_ratio * f.speed)?;
                Some(GridRun::Lanes(Box::new(crate::settle::Work {
                    model,
                    x0: crate::integrate::initial_state(&c),
                    forced: true,
                })))
            }
        };
        Ok(Some((GridRow { values, flutter: f, lco: None }, work)))
    };
    let prepared: Vec<_> = (0..total).into_par_iter().map(point).collect();
    // The runs of the points before the first that failed, each `lco::measure` bit for bit
    // (ticking the progress as each finishes); errors in grid order.
    let failed = prepared.iter().position(Result::is_err).unwrap_or(total);
    let runs = || prepared[..failed].iter().filter_map(|p| p.as_ref().ok()?.as_ref()?.1.as_ref());
    let work: Vec<crate::settle::Work> = runs()
        .filter_map(|r| match r {
            GridRun::Lanes(w) => Some(**w),
            GridRun::Several(..) => None,
        })
        .collect();
    let several: Vec<(&Case, f64)> = runs()
        .filter_map(|r| match r {
            GridRun::Several(c, u) => Some((&**c, *u)),
            GridRun::Lanes(_) => None,
        })
        .collect();
    let options = crate::lco::LcoOptions::default();
    let mut done = settle_all(&work, &options, None, control)?.into_iter();
    // The several-mode runs in parallel, one per point (the lockstep lanes take one mode).
    let done_several = crate::ops::lco_several_all(&several, &options, control)?;
    let mut done_several = done_several.into_iter();
    let mut rows = Vec::new();
    for p in prepared {
        let Some((mut row, run)) = p? else { continue };
        match run {
            None => {}
            Some(GridRun::Lanes(_)) => {
                // Interrupted runs leave their rows out.
                let Some(Some((lco, _))) = done.next() else { continue };
                row.lco = Some(lco);
            }
            Some(GridRun::Several(..)) => {
                let Some(Some(lco)) = done_several.next() else { continue };
                row.lco = Some(lco);
            }
        }
        rows.push(row);
    }
    Ok(rows)
}

/// A from-rest bifurcation diagram on the batched integrator: the speeds run in lockstep
/// batches of [`crate::batch::LANES`] (batches in parallel), each to `tau_end` from the case's
/// initial condition, and the pitch maxima after `tau_transient` are the Poincaré points
/// (distinct to `distinct_tol` of their spread). The fixed-length counterpart of
/// [`bifurcation`] with [`Direction::FromRest`], for dense diagrams where the throughput
/// matters; results are in input order and independent of the thread count. The lockstep
/// batch takes one mode of each: with several modes the same fixed-length runs go one per speed
/// on RK4 of the [`crate::modal::ModalModel`] (in parallel), with the same points.
pub fn bifurcation_batched(
    case: &Case,
    speed_ratios: &[f64],
    tau_end: f64,
    tau_transient: f64,
    distinct_tol: f64,
    control: &Control<'_>,
) -> Result<Vec<BifurcationPoint>, Error> {
    use crate::batch::{Batch, BatchOptions, LANES, poincare_batch};
    use rayon::prelude::*;
    if !(tau_transient.is_finite() && tau_transient >= 0.0 && tau_transient < tau_end) {
        return Err(Error::InvalidArgument {
            name: "tau_transient",
            value: tau_transient,
            allowed: "must be >= 0 and below tau_end",
        });
    }
    if !ModeCounts::of(case).single() {
        speed_ratios.iter().try_for_each(|&r| crate::flutter::Speed::check_ratio(r))?;
        let (integrals, fl) = several_setup(case, speed_ratios.len(), None)?;
        let work = BatchedSeveral {
            case,
            integrals: &integrals,
            flutter: &fl,
            speed_ratios,
            tau_end,
            tau_transient,
            distinct_tol,
            control,
        };
        return for_state_dim(ModeCounts::of(case), work);
    }
    let sys = crate::model::Aeroelastic::new(case)?;
    check_points(speed_ratios.len() as f64, "give fewer speed ratios")?;
    let fl = crate::flutter::flutter_of(&sys, &FlutterOptions::default())?;
    if fl.kind == crate::flutter::FlutterKind::Stable {
        return Err(Error::NoFlutter { up_to: fl.speed });
    }
    let x0 = crate::integrate::initial_state(case);
    let chunks: Vec<&[f64]> = speed_ratios.chunks(LANES).collect();
    let done: Vec<Vec<BifurcationPoint>> = chunks
        .par_iter()
        .map(|ratios| {
            let speeds: Vec<f64> = ratios.iter().map(|r| r * fl.speed).collect();
            let mut batch: Batch = Batch::from_speeds(&sys, &speeds, crate::integrate::DEFAULT_DT, &x0, true)?;
            let mut maxima: Vec<Vec<f64>> = vec![Vec::new(); ratios.len()];
            if control.stopped() {
                return Ok(Vec::new());
            }
            let options = BatchOptions { stop: control.stop_flag(), ..BatchOptions::new(tau_end, tau_transient) };
            let outcomes = poincare_batch(&mut batch, &options, |lane, _tau, theta| {
                if lane < maxima.len() {
                    maxima[lane].push(theta.to_degrees());
                }
            })?;
            if outcomes.iter().any(|o| o.reason == crate::integrate::StopReason::Interrupted) {
                return Ok(Vec::new());
            }
            control.tick();
            Ok(ratios
                .iter()
                .enumerate()
                .map(|(lane, &r)| {
                    let end = &outcomes[lane];
                    let theta_end = end.state[crate::model::idx::THETA].to_degrees();
                    let diverged = end.reason == crate::integrate::StopReason::Diverged;
                    batched_point(r, core::mem::take(&mut maxima[lane]), theta_end, diverged, distinct_tol)
                })
                .collect())
        })
        .collect::<Result<_, Error>>()?;
    Ok(done.into_iter().flatten().collect())
}

/// The point of a fixed-length run of [`bifurcation_batched`] at U/U_L = `r` from its pitch
/// maxima after the transient (degrees, in time order), its final pitch (degrees) and whether
/// it diverged: the maxima distinct to `distinct_tol` of their spread; at rest when there are
/// none or they sit within [`REST_SPREAD_DEG`] at the final pitch; aperiodic beyond
/// [`MAX_PERIODIC_POINTS`].
fn batched_point(r: f64, mut pts: Vec<f64>, theta_end: f64, diverged: bool, distinct_tol: f64) -> BifurcationPoint {
    use crate::lco::LcoKind;
    pts.sort_by(f64::total_cmp);
    let size = pts.iter().fold(0.0f64, |m, p| m.max(p.abs()));
    let spread = pts.last().zip(pts.first()).map_or(0.0, |(a, b)| a - b);
    let tol = distinct_tol * spread.max(size).max(AMPLITUDE_FLOOR_DEG);
    pts.dedup_by(|a, b| (*a - *b).abs() <= tol);
    let (kind, alpha_deg) = if diverged {
        (LcoKind::Divergent, Vec::new())
    } else if pts.is_empty() || spread <= REST_SPREAD_DEG && (size - theta_end.abs()).abs() <= REST_SPREAD_DEG {
        // No oscillation left after the transient: at rest.
        (LcoKind::Equilibrium, vec![theta_end])
    } else if pts.len() <= MAX_PERIODIC_POINTS {
        (LcoKind::Lco, pts)
    } else {
        (LcoKind::Aperiodic, pts)
    };
    BifurcationPoint {
        speed_ratio: r,
        direction: Direction::FromRest,
        kind,
        converged: !diverged,
        alpha_deg,
        mean_deg: None,
    }
}

/// Pitch maxima (falling crossings of θ′ = 0) at τ ≥ the transient, degrees.
struct MaximaAfter {
    after: f64,
    maxima: Vec<f64>,
}

impl<const S: usize> crate::integrate::Sink<S> for MaximaAfter {
    fn crossing(&mut self, c: &crate::integrate::Crossing<S>) -> core::ops::ControlFlow<()> {
        if !c.rising && c.tau >= self.after {
            self.maxima.push(c.state[crate::model::idx::THETA].to_degrees());
        }
        core::ops::ControlFlow::Continue(())
    }
}

/// [`bifurcation_batched`] for several modes: the same fixed-length runs from the case's
/// initial condition and the same points ([`batched_point`]), each speed on its own RK4 of the
/// [`crate::modal::ModalModel`] of `S` states (the SIMD lockstep lanes take one mode of each),
/// the speeds in parallel (rayon), in input order; a stop leaves out the speeds not finished.
struct BatchedSeveral<'r, 's> {
    case: &'r Case,
    integrals: &'r ModePairIntegrals,
    flutter: &'r Flutter,
    speed_ratios: &'r [f64],
    tau_end: f64,
    tau_transient: f64,
    distinct_tol: f64,
    control: &'r Control<'s>,
}

impl ForStateDim for BatchedSeveral<'_, '_> {
    type Output = Vec<BifurcationPoint>;
    fn with<const S: usize>(self) -> Result<Self::Output, Error> {
        use crate::integrate::{PoincareSection, RunOptions, StopReason};
        let x0 = crate::modal::initial_state::<S>(self.case);
        let sections = [PoincareSection::PITCH_EXTREMA];
        let run = RunOptions {
            dt: crate::integrate::DEFAULT_DT,
            tau_end: self.tau_end,
            every: u64::MAX,
            sections: &sections,
            decay: None,
            stop: self.control.stop_flag(),
            ..RunOptions::default()
        };
        let done: Vec<Result<Option<BifurcationPoint>, Error>> = self
            .speed_ratios
            .par_iter()
            .map(|&r| {
                if self.control.stopped() {
                    return Ok(None);
                }
                let model = modal_at::<S>(self.case, self.integrals, self.flutter, r)?;
                let mut rk = crate::integrate::Rk4::checked(model, run.dt, &x0, true)?;
                let mut sink = MaximaAfter { after: self.tau_transient, maxima: Vec::new() };
                let out = crate::integrate::run(&mut rk, &x0, &run, &mut sink)?;
                match out.reason {
                    StopReason::Interrupted => return Ok(None),
                    StopReason::NumericalInstability { dt_max } => {
                        return Err(Error::NumericalInstability { tau: out.tau, dt_max });
                    }
                    _ => {}
                }
                self.control.tick();
                let theta_end = out.state[crate::model::idx::THETA].to_degrees();
                let diverged = out.reason == StopReason::Diverged;
                Ok(Some(batched_point(r, sink.maxima, theta_end, diverged, self.distinct_tol)))
            })
            .collect();
        let done: Vec<Option<BifurcationPoint>> = done.into_iter().collect::<Result<_, _>>()?;
        Ok(done.into_iter().flatten().collect())
    }
}
