//! Criterion benchmarks of the time-domain engine and the flutter solve (see BENCHMARKS.md).
//!
//! - `rk4_step`: one [`Rk4::step`] of the 8-state `lee-1997` system at 1.5 × its flutter speed,
//!   started on its limit cycle (so every value stays O(1): no subnormal numbers, no decay);
//!   `rk4_step_cantilever`: the same for `eken-kaya-2015` swept 45°.
//! - `lco_measure`: a whole [`lco::measure`] of `lee-1997` at U/U_L = 1.5 from rest, default
//!   options (τ up to 10 000).
//! - `flutter`: [`flutter::flutter`] with default options for `lee-1997` and `eken-kaya-2015`
//!   swept 45°.
//!
//! Run with `cargo bench -p sweptwing-benches --bench core`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use sweptwing_core::flutter::{self, Speed};
use sweptwing_core::integrate::{self, DEFAULT_DT, Rk4};
use sweptwing_core::lco::{self, LcoKind, LcoOptions};
use sweptwing_core::model::Aeroelastic;
use sweptwing_core::{Case, FlutterOptions, Model, State};

/// Speed ratio U/U_L of the time-domain benchmarks.
const RATIO: f64 = 1.5;

/// `eken-kaya-2015` swept 45°.
fn cantilever_45() -> Case {
    let mut case = Case::eken_kaya_2015();
    case.wing.sweep_deg = 45.0;
    case
}

/// The case's model at `RATIO` × its flutter speed.
fn model_at_ratio(case: &Case) -> Model {
    let sys = Aeroelastic::new(case).expect("valid case");
    let (u, f) = Speed::Ratio(RATIO).resolve(&sys).expect("the case flutters");
    assert!(f.is_some());
    sys.at_speed(u).expect("valid speed")
}

/// The model at `RATIO` × flutter speed and a state on its limit cycle (the end of a settled
/// LCO measurement from the case's initial condition).
fn on_limit_cycle(case: &Case) -> (Model, State) {
    let model = model_at_ratio(case);
    let lco = lco::measure(&model, &integrate::initial_state(case), true, &LcoOptions::default()).expect("runs");
    assert_eq!(lco.kind, LcoKind::Lco, "{lco:?}");
    assert!(lco.converged, "{lco:?}");
    (model, lco.state)
}

/// One RK4 step per iteration, the state carried across iterations (continuing the motion on
/// the limit cycle, unforced).
fn bench_step(c: &mut Criterion, group: &str, name: &str, case: &Case) {
    let (model, x0) = on_limit_cycle(case);
    let mut rk = Rk4::new(model, DEFAULT_DT, &x0, false).expect("valid step");
    let mut x = x0;
    let mut g = c.benchmark_group(group);
    g.bench_function(name, |b| {
        b.iter(|| {
            x = rk.step(black_box(&x));
        })
    });
    g.finish();
    // Still on the (bounded) cycle after all the iterations.
    assert!(x.iter().all(|v| v.is_finite() && v.abs() < 10.0), "{x:?}");
}

fn rk4_step(c: &mut Criterion) {
    bench_step(c, "rk4_step", "lee-1997", &Case::lee_1997());
    bench_step(c, "rk4_step_cantilever", "eken-kaya-2015-sweep45", &cantilever_45());
}

fn lco_measure(c: &mut Criterion) {
    let case = Case::lee_1997();
    let model = model_at_ratio(&case);
    let x0 = integrate::initial_state(&case);
    let options = LcoOptions::default();
    let first = lco::measure(&model, &x0, true, &options).expect("runs");
    assert_eq!(first.kind, LcoKind::Lco, "{first:?}");
    let mut g = c.benchmark_group("lco_measure");
    g.bench_function("lee-1997-ratio1.5", |b| {
        b.iter(|| lco::measure(black_box(&model), black_box(&x0), true, black_box(&options)).expect("runs"))
    });
    g.finish();
}

fn flutter_solve(c: &mut Criterion) {
    let options = FlutterOptions::default();
    let mut g = c.benchmark_group("flutter");
    for (name, case) in [("lee-1997", Case::lee_1997()), ("eken-kaya-2015-sweep45", cantilever_45())] {
        g.bench_function(name, |b| b.iter(|| flutter::flutter(black_box(&case), black_box(&options)).expect("solves")));
    }
    g.finish();
}

criterion_group!(benches, rk4_step, lco_measure, flutter_solve);
criterion_main!(benches);
