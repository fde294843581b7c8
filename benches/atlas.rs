//! Criterion benchmarks of the sweep atlas and the bifurcation curves (see BENCHMARKS.md,
//! "The sweep atlas and the curves").
//!
//! - `atlas/eken-kaya-2015-16x26`: the atlas from rest of `eken-kaya-2015` over 16 sweep angles
//!   (0–60°) × 26 speed ratios (1–3), on all threads (the default 61 × 101 grid is measured in
//!   CPU time by `cpu_harness atlas/61x101`: one iteration takes seconds).
//! - `curves/eken-kaya-2015-sweep0-60`: every curve of the sweep range 0–60° (Hopf, the
//!   symmetry-breaking branch point, the asymmetric fold), default settings.
//!
//! Run with `cargo bench -p sweptwing-benches --bench atlas`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use sweptwing_benches::{atlas_request, curves_request};
use sweptwing_core::Case;
use sweptwing_core::ops::{Control, atlas, curves};

fn bench(c: &mut Criterion) {
    let case = Case::eken_kaya_2015();
    let mut g = c.benchmark_group("atlas");
    g.sample_size(10);
    let request = atlas_request(16, 26);
    g.bench_function("eken-kaya-2015-16x26", |b| {
        b.iter(|| black_box(atlas(black_box(&case), black_box(&request), &Control::NONE).expect("runs")))
    });
    g.finish();
    let mut g = c.benchmark_group("curves");
    g.sample_size(10);
    let request = curves_request();
    g.bench_function("eken-kaya-2015-sweep0-60", |b| {
        b.iter(|| black_box(curves(black_box(&case), black_box(&request), &Control::NONE).expect("continues")))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
