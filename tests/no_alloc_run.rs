//! The time-domain engine and the flutter solve do not touch the heap: a counting global
//! allocator sees zero allocations during a 200 000-step run with Poincaré sections, a whole
//! LCO measurement, eleven measurements in lockstep (with lane refills and the collection
//! runs of a bifurcation diagram), a flutter solve, and a freeplay harmonic balance with its
//! monodromy matrix.
//!
//! This binary holds one test on purpose. The allocator counts only on a thread that has
//! switched counting on, so the test harness's own threads (its reporting, its timers) cannot
//! add to the count either way.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicUsize, Ordering};
use sweptwing_core::flutter::{self, Speed};
use sweptwing_core::harmonic_balance as hb;
use sweptwing_core::integrate::{self, Crossing, PoincareSection, Rk4, RunOptions, Sink, StopReason};
use sweptwing_core::lco::{self, LcoKind, LcoOptions};
use sweptwing_core::model::Aeroelastic;
use sweptwing_core::settle::{Work, settle};
use sweptwing_core::{Case, FlutterKind, FlutterOptions, State};

/// `System`, counting allocations (alloc, alloc_zeroed and realloc) made while counting is on
/// for the allocating thread.
struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // `const` with a plain `Cell<bool>`: no lazy initialisation and no destructor, so reading
    // it from inside the allocator cannot allocate or recurse.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

fn note() {
    if COUNTING.try_with(Cell::get).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

// SAFETY: every call is forwarded unchanged to `System`; the counter has no effect on memory.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made on this thread while `f` runs.
fn allocations_during<T>(f: impl FnOnce() -> T) -> (usize, T) {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
    let out = f();
    COUNTING.with(|c| c.set(false));
    (ALLOCATIONS.load(Ordering::SeqCst) - before, out)
}

/// A sink that keeps running figures in fixed-size fields only.
#[derive(Default)]
struct Tally {
    samples: u64,
    steps: u64,
    maxima: u64,
    theta_max: f64,
    last: State,
}

impl Sink for Tally {
    fn sample(&mut self, _tau: f64, x: &State) -> ControlFlow<()> {
        self.samples += 1;
        self.last = *x;
        ControlFlow::Continue(())
    }
    fn crossing(&mut self, c: &Crossing) -> ControlFlow<()> {
        if c.section == 0 && !c.rising {
            self.maxima += 1;
            self.theta_max = self.theta_max.max(c.state[2]);
        }
        ControlFlow::Continue(())
    }
    fn step(&mut self, _tau: f64, _x: &State) -> ControlFlow<()> {
        self.steps += 1;
        ControlFlow::Continue(())
    }
}

const STEPS: u64 = 200_000;

/// The one test of this binary: its parts run one after another on one thread, so that a lazy
/// initialisation (the SIMD path, the thread pool) that a part's counted region triggers first
/// is not counted by chance of which parallel test gets there first.
#[test]
fn the_core_runs_do_not_allocate() {
    time_domain_run_lco_and_flutter_do_not_allocate();
    freeplay_located_runs_batches_and_exponents_do_not_allocate();
    several_mode_model_and_run_do_not_allocate();
}

fn time_domain_run_lco_and_flutter_do_not_allocate() {
    let case = Case::lee_1997();
    let (count, (outcome, tally, lco, fl, settled, _, _)) = allocations_during(|| {
        let sys = Aeroelastic::new(&case).unwrap();
        let (u, _) = Speed::Ratio(1.5).resolve(&sys).unwrap();
        let model = sys.at_speed(u).unwrap();
        let x0 = integrate::initial_state(&case);

        // A long run, forced from rest, with both Poincaré sections and a sample every 100 steps.
        let mut rk = Rk4::new(model, integrate::DEFAULT_DT, &x0, true).unwrap();
        let sections = [PoincareSection::PITCH_EXTREMA, PoincareSection::PLUNGE_EXTREMA];
        let options = RunOptions {
            tau_end: STEPS as f64 * integrate::DEFAULT_DT,
            every: 100,
            sections: &sections,
            ..RunOptions::default()
        };
        let mut tally = Tally::default();
        let outcome = integrate::run(&mut rk, &x0, &options, &mut tally).unwrap();

        // A whole limit-cycle measurement and a flutter solve.
        let lco = lco::measure(&model, &x0, true, &LcoOptions::default()).unwrap();
        let fl = flutter::flutter(&Case::lee_1997(), &FlutterOptions::default()).unwrap();

        // Eleven measurements on four lanes from a fixed queue, then collecting Poincaré points.
        let speeds = [0.9, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8, 2.0, 2.2];
        let work: [Work; 11] =
            core::array::from_fn(|k| Work { model: sys.at_speed(speeds[k] * u / 1.5).unwrap(), x0, forced: true });
        let mut settled = [None; 11];
        let mut maxima = 0usize;
        let mut items = work.iter().copied().enumerate();
        settle::<4>(
            &LcoOptions::default(),
            Some(500.0),
            &sweptwing_core::Control::NONE,
            || items.next(),
            |_, _| maxima += 1,
            |k, r| settled[k] = Some(r.unwrap().kind),
        );
        assert!(maxima > 50, "{maxima} maxima collected");

        // A freeplay harmonic balance (its pieces between the switching phases) and the
        // monodromy matrix split at the switches.
        let fp = Case::lee_1997_freeplay();
        let fsys = Aeroelastic::new(&fp).unwrap();
        let (fu, _) = Speed::Ratio(0.8).resolve(&fsys).unwrap();
        let fmodel = fsys.at_speed(fu).unwrap();
        let run = lco::measure(&fmodel, &integrate::initial_state(&fp), true, &LcoOptions::default()).unwrap();
        let layout = hb::Layout::new(hb::HarmonicSet::Odd, 15).unwrap();
        let w = run.frequency_ratio.unwrap() / fmodel.speed_normal();
        let guess = hb::guess_from_state(&fmodel, layout, &run.state, w).unwrap();
        let sol = hb::solve(&fmodel, &guess, &hb::HbOptions::default()).unwrap();
        let mono = sweptwing_core::floquet::monodromy_exponents(&fmodel, &sol).unwrap();
        assert!(sol.truncation() < 1e-3 && mono.growth < 1.0, "{sol:?}");
        black_box((outcome, tally, lco, fl, settled, sol, mono))
    });

    // The work was really done...
    assert_eq!(outcome.reason, StopReason::EndTime, "{outcome:?}");
    assert_eq!(outcome.steps, STEPS);
    assert_eq!(tally.steps, STEPS);
    assert_eq!(tally.samples, STEPS / 100 + 1);
    assert!(tally.maxima > 100, "{} pitch maxima", tally.maxima);
    assert!(tally.theta_max > 0.1 && tally.theta_max < 0.2, "θ_max = {}", tally.theta_max);
    assert_eq!(lco.kind, LcoKind::Lco, "{lco:?}");
    assert_eq!(fl.kind, FlutterKind::Flutter);
    assert_eq!(settled[0], Some(LcoKind::Equilibrium));
    assert!(settled[1..].iter().all(|k| *k == Some(LcoKind::Lco)), "{settled:?}");
    // ...without a single allocation.
    assert_eq!(count, 0, "allocations during the run");

    // And the counter does see allocations on this thread (the check above is not vacuous).
    let (count, v) = allocations_during(|| black_box(Vec::<f64>::with_capacity(16)));
    drop(v);
    assert!(count >= 1, "the counting allocator missed an allocation");
}

fn freeplay_located_runs_batches_and_exponents_do_not_allocate() {
    let case = Case::lee_1997_freeplay();
    let (count, (switches, lco, settled, lambda)) = allocations_during(|| {
        let sys = Aeroelastic::new(&case).unwrap();
        let (u, _) = Speed::Ratio(0.8).resolve(&sys).unwrap();
        let model = sys.at_speed(u).unwrap();
        let x0 = integrate::initial_state(&case);
        // A located run through the gap, with both sections.
        let mut rk = Rk4::new(model, integrate::DEFAULT_DT, &x0, true).unwrap();
        let sections = [PoincareSection::PITCH_EXTREMA, PoincareSection::PLUNGE_EXTREMA];
        let options = RunOptions { tau_end: 5000.0, every: 100, sections: &sections, ..RunOptions::default() };
        let mut tally = Tally::default();
        integrate::run(&mut rk, &x0, &options, &mut tally).unwrap();
        let lco = lco::measure(&model, &x0, true, &LcoOptions::default()).unwrap();
        // Switching lanes in lockstep.
        let speeds = [0.55, 0.6, 0.7, 0.75, 0.8, 0.85];
        let work: [Work; 6] =
            core::array::from_fn(|k| Work { model: sys.at_speed(speeds[k] * u / 0.8).unwrap(), x0, forced: true });
        let mut settled = [None; 6];
        let mut items = work.iter().copied().enumerate();
        settle::<4>(
            &LcoOptions::default(),
            None,
            &sweptwing_core::Control::NONE,
            || items.next(),
            |_, _| {},
            |k, r| settled[k] = Some(r.unwrap().kind),
        );
        let o = sweptwing_core::lyapunov::LyapunovOptions { dt: 0.05, transient: 100.0, duration: 2000.0 };
        let lambda = sweptwing_core::lyapunov::model_exponent(&model, &lco.state, &o).unwrap();
        black_box((rk.switch_counts().1, lco, settled, lambda))
    });
    assert!(switches > 100, "{switches} crossings located");
    assert_eq!(lco.kind, LcoKind::Lco);
    assert!(settled.iter().all(|k| *k == Some(LcoKind::Lco)), "{settled:?}");
    assert!(lambda.is_finite());
    assert_eq!(count, 0, "allocations during the freeplay runs");
}

fn several_mode_model_and_run_do_not_allocate() {
    let mut case = Case::eken_kaya_2015();
    case.wing.bending_modes = 2;
    case.wing.torsion_modes = 2;
    let (count, (outcome, tally, amplitudes)) = allocations_during(|| {
        // The model of 2+2 at a speed above flutter, built and marched with both sections.
        let model = sweptwing_core::modal::ModalModel::<16>::new(&case, 4.4 * case.cos_sweep()).unwrap();
        let x0 = sweptwing_core::modal::initial_state::<16>(&case);
        let mut rk = Rk4::new(model, integrate::DEFAULT_DT, &x0, true).unwrap();
        let sections = [PoincareSection::PITCH_EXTREMA, PoincareSection::PLUNGE_EXTREMA];
        let options = RunOptions { tau_end: 5000.0, every: 100, sections: &sections, ..RunOptions::default() };
        let mut tally = Tally16::default();
        let outcome = integrate::run(&mut rk, &x0, &options, &mut tally).unwrap();
        // The tip range over a further stretch.
        let integrals = sweptwing_core::galerkin::ModePairIntegrals::of(&case);
        let tip = sweptwing_core::modal::Tip::of(&integrals);
        let mut range = sweptwing_core::modal::TipRange::new(tip, integrate::DEFAULT_DT, &outcome.state);
        let mut rk = Rk4::new(model, integrate::DEFAULT_DT, &outcome.state, false).unwrap();
        let more = RunOptions { tau_end: 100.0, decay: None, ..RunOptions::default() };
        integrate::run(&mut rk, &outcome.state, &more, &mut range).unwrap();
        black_box((outcome, tally, range.amplitudes()))
    });
    assert_eq!(outcome.reason, StopReason::EndTime, "{outcome:?}");
    assert!(tally.maxima > 100, "{} pitch maxima", tally.maxima);
    assert!(amplitudes[0] > 0.1, "{amplitudes:?}");
    assert_eq!(count, 0, "allocations during the several-mode run");
}

/// [`Tally`] of a 16-state run.
#[derive(Default)]
struct Tally16 {
    maxima: u64,
}

impl Sink<16> for Tally16 {
    fn crossing(&mut self, c: &Crossing<16>) -> ControlFlow<()> {
        if c.section == 0 && !c.rising {
            self.maxima += 1;
        }
        ControlFlow::Continue(())
    }
}
