//! Criterion benchmarks of the harmonic balance (see BENCHMARKS.md, "Harmonic balance").
//!
//! - `hb_solve/lee-1997-H9-from-1.49`: one Newton solve of `lee-1997` (γ_α = 80) at U/U_L = 1.5
//!   with the odd harmonics up to 9, started from the converged solution at U/U_L = 1.49 (the
//!   step of a natural continuation).
//! - `hb_branch/lee-1997-H9-to-3`: a whole pseudo-arclength branch from the Hopf point (U_L) to
//!   3 U_L at H = 9 (odd), without stability; `hb_branch/lee-1997-H9-to-3-stability`: the same
//!   with the Floquet exponents of every point (Hill's method, N = 13, in parallel by rayon).
//!
//! Run with `cargo bench -p sweptwing-benches --bench harmonic_balance`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use sweptwing_core::Case;
use sweptwing_core::continuation::{BranchEnd, BranchOptions, Label, branch};
use sweptwing_core::flutter::Speed;
use sweptwing_core::harmonic_balance::{HarmonicBalance, HarmonicSet, HbOptions, Layout, guess_from_state, solve};
use sweptwing_core::integrate::initial_state;
use sweptwing_core::lco::{LcoKind, LcoOptions, measure};
use sweptwing_core::model::{Aeroelastic, Model};

/// Highest harmonic of every benchmark.
const HARMONICS: usize = 9;

fn model_at(sys: &Aeroelastic, ratio: f64) -> Model {
    let (u, _) = Speed::Ratio(ratio).resolve(sys).expect("the case flutters");
    sys.at_speed(u).expect("valid speed")
}

/// The converged balance at `ratio`, started from the settled RK4 LCO there.
fn converged_at(case: &Case, sys: &Aeroelastic, ratio: f64) -> HarmonicBalance {
    let model = model_at(sys, ratio);
    let lco = measure(&model, &initial_state(case), true, &LcoOptions::default()).expect("runs");
    assert_eq!(lco.kind, LcoKind::Lco, "{lco:?}");
    let omega = lco.frequency_ratio.expect("oscillates") / model.speed_normal();
    let layout = Layout::new(HarmonicSet::Odd, HARMONICS).expect("valid layout");
    let guess = guess_from_state(&model, layout, &lco.state, omega).expect("valid guess");
    solve(&model, &guess, &HbOptions::default()).expect("converges")
}

fn hb_solve(c: &mut Criterion) {
    let case = Case::lee_1997();
    let sys = Aeroelastic::new(&case).expect("valid case");
    let guess = converged_at(&case, &sys, 1.49);
    let model = model_at(&sys, 1.5);
    let options = HbOptions::default();
    let sol = solve(&model, &guess, &options).expect("converges");
    // The MODEL.md §6 value, so the benchmark times the right solve.
    assert!((sol.extent().amplitude.to_degrees() - 8.1353).abs() < 1e-3, "{sol:?}");
    eprintln!("hb_solve: {} Newton iterations, residual {:.1e}", sol.iterations, sol.residual);
    let mut g = c.benchmark_group("hb_solve");
    g.bench_function("lee-1997-H9-from-1.49", |b| {
        b.iter(|| solve(black_box(&model), black_box(&guess), black_box(&options)).expect("converges"))
    });
    g.finish();
}

fn hb_branch(c: &mut Criterion) {
    let case = Case::lee_1997();
    let base = BranchOptions { harmonics: HARMONICS, set: HarmonicSet::Odd, to: 3.0, ..BranchOptions::default() };
    let mut g = c.benchmark_group("hb_branch");
    g.sample_size(10).measurement_time(Duration::from_secs(15));
    for (name, stability) in [("lee-1997-H9-to-3", false), ("lee-1997-H9-to-3-stability", true)] {
        let o = BranchOptions { stability, ..base };
        let b = branch(&case, &o).expect("continues");
        assert_eq!(b.end, BranchEnd::Reached);
        let folds: Vec<f64> = b.points.iter().filter(|p| p.label == Some(Label::Fold)).map(|p| p.speed_ratio).collect();
        eprintln!("{name}: {} points, folds at {folds:.4?}", b.points.len());
        g.bench_function(name, |bch| bch.iter(|| branch(black_box(&case), black_box(&o)).expect("continues")));
    }
    g.finish();
}

criterion_group!(benches, hb_solve, hb_branch);
criterion_main!(benches);
