//! Criterion benchmarks of the batched integrator (see BENCHMARKS.md, "Batched integrator").
//!
//! All groups step `lee-1997` (U*_L = 6.285) at speeds spread over 1.2–2.0 × U_L, every lane
//! started on its own bounded motion (the end of a 5 000 τ run), unforced, so every value stays
//! O(1) for however many steps criterion takes (no decay to subnormal numbers).
//!
//! - `batch_step/lanes{4,8,16}`: one [`Batch::step`] of a `Batch<N>`. The throughput is N
//!   trajectory steps per iteration, so criterion's "thrpt" is trajectory steps per second and
//!   the time per iteration divided by N is ns per step per trajectory.
//! - `batch_step/single-rk4`: one [`Rk4::step`] of the same case at 1.5 × U_L (one trajectory).
//! - `batch_step_2threads/lanes{8,16}`: two batches, each on its own std thread, each taking the
//!   same number of steps; wall time, throughput 2N trajectory steps per iteration.
//! - `poincare_batch/lanes8`: [`poincare_batch`] over 2 000 steps (τ = 100) with the maxima
//!   callback, per trajectory step as above.
//!
//! Run with `cargo bench -p sweptwing-benches --bench batch`. The batches run on the vector
//! instructions `sweptwing_core::simd` selects (AVX-512, AVX2 or SSE2); `SWEPTWING_SIMD=sse2`,
//! `avx2` or `avx512` in the environment forces one.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Instant;
use sweptwing_benches::{batch_of, lanes};
use sweptwing_core::batch::{Batch, BatchOptions, poincare_batch};
use sweptwing_core::integrate::{DEFAULT_DT, Rk4};

fn assert_bounded<const N: usize>(b: &Batch<N>) {
    for j in 0..N {
        let x = b.state(j);
        assert!(x.iter().all(|v| v.is_finite() && v.abs() < 1e3), "lane {j}: {x:?}");
    }
}

fn bench_lanes<const N: usize>(g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>) {
    let mut b = batch_of::<N>();
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function(format!("lanes{N}"), |bch| bch.iter(|| black_box(&mut b).step()));
    assert_bounded(&b);
}

fn bench_two_threads<const N: usize>(g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>) {
    let mut pair = [batch_of::<N>(), batch_of::<N>()];
    g.throughput(Throughput::Elements(2 * N as u64));
    g.bench_function(format!("lanes{N}"), |bch| {
        bch.iter_custom(|iters| {
            let start = Instant::now();
            std::thread::scope(|s| {
                for b in pair.iter_mut() {
                    s.spawn(move || {
                        for _ in 0..iters {
                            black_box(&mut *b).step();
                        }
                    });
                }
            });
            start.elapsed()
        })
    });
    pair.iter().for_each(assert_bounded);
}

fn batch_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("batch_step");
    bench_lanes::<4>(&mut g);
    bench_lanes::<8>(&mut g);
    bench_lanes::<16>(&mut g);
    let (models, states) = lanes(1);
    let mut rk = Rk4::new(models[0], DEFAULT_DT, &states[0], false).expect("valid step");
    let mut x = states[0];
    g.throughput(Throughput::Elements(1));
    g.bench_function("single-rk4", |bch| bch.iter(|| x = rk.step(black_box(&x))));
    assert!(x.iter().all(|v| v.is_finite() && v.abs() < 10.0), "{x:?}");
    g.finish();

    let mut g = c.benchmark_group("batch_step_2threads");
    bench_two_threads::<8>(&mut g);
    bench_two_threads::<16>(&mut g);
    g.finish();
}

fn poincare(c: &mut Criterion) {
    let start = batch_of::<8>();
    let mut g = c.benchmark_group("poincare_batch");
    g.throughput(Throughput::Elements(8 * 2000));
    g.bench_function("lanes8", |bch| {
        let mut b = start;
        let mut count = 0u64;
        bch.iter(|| {
            // 2 000 more steps from wherever the batch is.
            let options = BatchOptions::<8>::new(b.tau() + 100.0, 0.0);
            poincare_batch(black_box(&mut b), &options, |_, _, theta| count += (theta > 0.0) as u64).expect("runs")
        });
        assert!(count > 0);
        assert_bounded(&b);
    });
    g.finish();
}

criterion_group!(benches, batch_step, poincare);
criterion_main!(benches);
