//! CPU-time harness: the same set-up and iteration bodies as benches/{core,batch,harmonic_balance}.rs,
//! a fixed iteration count, process CPU time (user+sys, all threads, from /proc/self/stat in
//! clock ticks: give iteration counts that run for seconds).
//! Usage: cpu_harness <benchmark> <iters> [reps]   -> prints min over reps of CPU ns per iteration.
//! The batch benchmarks run on the SIMD path `sweptwing_core::simd` selects; set
//! `SWEPTWING_SIMD=sse2|avx2|avx512` to force one.
use std::hint::black_box;
use std::time::Duration;
use sweptwing_benches::{batch_of, lanes};
use sweptwing_core::batch::{BatchOptions, poincare_batch};
use sweptwing_core::continuation::{BranchEnd, BranchOptions, branch};
use sweptwing_core::flutter::{self, Speed};
use sweptwing_core::harmonic_balance::{HarmonicBalance, HarmonicSet, HbOptions, Layout, guess_from_state, solve};
use sweptwing_core::integrate::{self, DEFAULT_DT, Rk4, initial_state};
use sweptwing_core::lco::{self, LcoKind, LcoOptions};
use sweptwing_core::model::{Aeroelastic, Model, State};
use sweptwing_core::ops::Control;
use sweptwing_core::{Case, FlutterOptions};

/// Clock ticks per second of /proc's CPU times (USER_HZ, 100 on Linux).
const TICKS_PER_SECOND: f64 = 100.0;

/// The process's CPU time so far: utime + stime of /proc/self/stat (fields 14 and 15).
fn cpu() -> Duration {
    let stat = std::fs::read_to_string("/proc/self/stat").expect("Linux /proc");
    let fields: Vec<&str> = stat.rsplit(')').next().unwrap_or("").split_whitespace().collect();
    let ticks: f64 = fields[11].parse::<f64>().unwrap_or(0.0) + fields[12].parse::<f64>().unwrap_or(0.0);
    Duration::from_secs_f64(ticks / TICKS_PER_SECOND)
}

const RATIO: f64 = 1.5;
fn cantilever_45() -> Case {
    let mut c = Case::eken_kaya_2015();
    c.wing.sweep_deg = 45.0;
    c
}
fn model_at_ratio(case: &Case, r: f64) -> Model {
    let sys = Aeroelastic::new(case).expect("valid case");
    let (u, _) = Speed::Ratio(r).resolve(&sys).expect("flutters");
    sys.at_speed(u).expect("valid speed")
}
fn on_limit_cycle(case: &Case) -> (Model, State) {
    let model = model_at_ratio(case, RATIO);
    let l = lco::measure(&model, &initial_state(case), true, &LcoOptions::default()).expect("runs");
    assert_eq!(l.kind, LcoKind::Lco);
    (model, l.state)
}
fn hb_guess(case: &Case, sys: &Aeroelastic, ratio: f64) -> HarmonicBalance {
    let model = model_at_ratio(case, ratio);
    let _ = sys;
    let l = lco::measure(&model, &initial_state(case), true, &LcoOptions::default()).expect("runs");
    let omega = l.frequency_ratio.expect("osc") / model.speed_normal();
    let layout = Layout::new(HarmonicSet::Odd, 9).expect("layout");
    let guess = guess_from_state(&model, layout, &l.state, omega).expect("guess");
    solve(&model, &guess, &HbOptions::default()).expect("converges")
}

/// Runs `body` `iters` times `reps` times after a warm-up of iters/4; min CPU ns per iteration.
fn measure(iters: u64, reps: u32, mut body: impl FnMut()) -> f64 {
    for _ in 0..(iters / 4).max(1) {
        body();
    }
    let mut best = f64::INFINITY;
    for _ in 0..reps {
        let t0 = cpu();
        for _ in 0..iters {
            body();
        }
        best = best.min((cpu() - t0).as_nanos() as f64 / iters as f64);
    }
    best
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let name = a[1].as_str();
    let iters: u64 = a[2].parse().unwrap();
    let reps: u32 = a.get(3).map_or(3, |s| s.parse().unwrap());
    let ns = match name {
        "rk4_step/lee-1997" | "rk4_step_cantilever/eken-kaya-2015-sweep45" => {
            let case = if name.starts_with("rk4_step/") { Case::lee_1997() } else { cantilever_45() };
            let (model, x0) = on_limit_cycle(&case);
            let mut rk = Rk4::new(model, DEFAULT_DT, &x0, false).expect("valid");
            let mut x = x0;
            let r = measure(iters, reps, || x = rk.step(black_box(&x)));
            assert!(x.iter().all(|v| v.is_finite() && v.abs() < 10.0));
            r
        }
        "rk4_step/lee-1997-freeplay-0.8-located" | "rk4_step/lee-1997-freeplay-0.8-stepped" => {
            // One step on the freeplay LCO at 0.8 U_L, averaged over the cycle: located (the
            // default) or without location (every stage in its own region, as a smooth law).
            let case = Case::lee_1997_freeplay();
            let model = model_at_ratio(&case, 0.8);
            let l = lco::measure(&model, &initial_state(&case), true, &LcoOptions::default()).expect("runs");
            assert_eq!(l.kind, LcoKind::Lco);
            let switching =
                if name.ends_with("located") { integrate::Switching::Located } else { integrate::Switching::Stepped };
            let mut rk = Rk4::new(model, DEFAULT_DT, &l.state, false).expect("valid").with_switching(switching);
            let mut x = l.state;
            let r = measure(iters, reps, || x = rk.step(black_box(&x)));
            assert!(x.iter().all(|v| v.is_finite() && v.abs() < 10.0));
            let (events, crossings) = rk.switch_counts();
            let steps = (rk.tau() / rk.dt()).round();
            eprintln!(
                "{name}: {steps} steps, {events} with a located crossing ({:.2} %), {crossings} crossings",
                100.0 * events as f64 / steps
            );
            r
        }
        "batch_step/freeplay-lanes8" => {
            // Eight lanes of lee-1997-freeplay at 0.55-0.9 U_L (the kernel with switching), from
            // their oscillations after τ = 2000; per batch step (eight trajectory steps).
            let case = Case::lee_1997_freeplay();
            let models: Vec<Model> = (0..8).map(|k| model_at_ratio(&case, 0.55 + 0.05 * k as f64)).collect();
            let mut b = sweptwing_core::batch::Batch::<8>::new(&models, DEFAULT_DT, &[initial_state(&case)], &[true])
                .expect("valid");
            for _ in 0..40_000 {
                b.step();
            }
            measure(iters, reps, || black_box(&mut b).step())
        }
        "lco_measure/lee-1997-freeplay-0.8" => {
            let case = Case::lee_1997_freeplay();
            let model = model_at_ratio(&case, 0.8);
            let x0 = integrate::initial_state(&case);
            let o = LcoOptions::default();
            measure(iters, reps, || {
                black_box(lco::measure(black_box(&model), black_box(&x0), true, black_box(&o)).expect("runs"));
            })
        }
        "lco_measure/lee-1997-ratio1.5" => {
            let case = Case::lee_1997();
            let model = model_at_ratio(&case, RATIO);
            let x0 = integrate::initial_state(&case);
            let o = LcoOptions::default();
            measure(iters, reps, || {
                black_box(lco::measure(black_box(&model), black_box(&x0), true, black_box(&o)).expect("runs"));
            })
        }
        "flutter/lee-1997" | "flutter/eken-kaya-2015-sweep45" => {
            let case = if name == "flutter/lee-1997" { Case::lee_1997() } else { cantilever_45() };
            let o = FlutterOptions::default();
            measure(iters, reps, || {
                black_box(flutter::flutter(black_box(&case), black_box(&o)).expect("solves"));
            })
        }
        modes if modes.starts_with("flutter/goland-") => {
            // flutter/goland-N+N: the Goland wing with N bending and N torsion modes.
            let n: u8 = modes["flutter/goland-".len()..].split('+').next().and_then(|n| n.parse().ok()).expect("N+N");
            let mut case = Case::preset("goland").expect("preset");
            case.wing.bending_modes = n;
            case.wing.torsion_modes = n;
            let o = FlutterOptions::default();
            measure(iters, reps, || {
                black_box(sweptwing_core::multimode::boundary(black_box(&case), black_box(&o)).expect("solves"));
            })
        }
        modes if modes.starts_with("monodromy/eken-kaya-2015-sweep30-1.2-") => {
            // monodromy/eken-kaya-2015-sweep30-1.2-N+N: the Floquet exponents of the N+N orbit
            // at 30°, 1.2 U_F by the several-mode monodromy matrix (and, for comparison, Hill's).
            let tail = &modes["monodromy/eken-kaya-2015-sweep30-1.2-".len()..];
            let (n, hill) = match tail.strip_suffix("-hill") {
                Some(t) => (t, true),
                None => (tail, false),
            };
            let n: u8 = n.split('+').next().and_then(|n| n.parse().ok()).expect("N+N");
            let mut case = Case::eken_kaya_2015();
            case.wing.sweep_deg = 30.0;
            case.wing.bending_modes = n;
            case.wing.torsion_modes = n;
            let request = sweptwing_core::ops::HbRequest { speed: Speed::Ratio(1.2), ..Default::default() };
            let sol = sweptwing_core::ops::hb(&case, &request, &Control::NONE).expect("balances").solution;
            let sys = sweptwing_core::multimode::ModalSystem::new(&case).expect("valid case");
            let method =
                if hill { sweptwing_core::floquet::Method::Hill } else { sweptwing_core::floquet::Method::Monodromy };
            measure(iters, reps, || {
                black_box(
                    sweptwing_core::continuation::stability_of_several(black_box(&sys), black_box(&sol), method)
                        .expect("exponents"),
                );
            })
        }
        "batch_step/lanes4" => {
            let mut b = batch_of::<4>();
            measure(iters, reps, || black_box(&mut b).step())
        }
        "batch_step/lanes8" => {
            let mut b = batch_of::<8>();
            measure(iters, reps, || black_box(&mut b).step())
        }
        "batch_step/lanes16" => {
            let mut b = batch_of::<16>();
            measure(iters, reps, || black_box(&mut b).step())
        }
        "batch_step/single-rk4" => {
            let (m, s) = lanes(1);
            let mut rk = Rk4::new(m[0], DEFAULT_DT, &s[0], false).expect("valid");
            let mut x = s[0];
            measure(iters, reps, || x = rk.step(black_box(&x)))
        }
        "batch_step_2threads/lanes8" | "batch_step_2threads/lanes16" => {
            // one "iteration" as criterion's iter_custom: both threads take `inner` steps; per step.
            let inner = 1000u64;
            macro_rules! two {
                ($n:literal) => {{
                    let mut pair = [batch_of::<$n>(), batch_of::<$n>()];
                    measure(iters / inner, reps, || {
                        std::thread::scope(|s| {
                            for b in pair.iter_mut() {
                                s.spawn(move || {
                                    for _ in 0..inner {
                                        black_box(&mut *b).step();
                                    }
                                });
                            }
                        })
                    }) / inner as f64
                }};
            }
            if name.ends_with("lanes8") { two!(8) } else { two!(16) }
        }
        "poincare_batch/lanes8" => {
            let mut b = batch_of::<8>();
            let mut count = 0u64;
            let r = measure(iters, reps, || {
                let o = BatchOptions::<8>::new(b.tau() + 100.0, 0.0);
                black_box(poincare_batch(black_box(&mut b), &o, |_, _, th| count += (th > 0.0) as u64).expect("runs"));
            });
            assert!(count > 0);
            r
        }
        "hb_solve/lee-1997-H9-from-1.49" => {
            let case = Case::lee_1997();
            let sys = Aeroelastic::new(&case).expect("valid");
            let guess = hb_guess(&case, &sys, 1.49);
            let model = model_at_ratio(&case, 1.5);
            let o = HbOptions::default();
            measure(iters, reps, || {
                black_box(solve(black_box(&model), black_box(&guess), black_box(&o)).expect("converges"));
            })
        }
        "hb_branch/lee-1997-H9-to-3" | "hb_branch/lee-1997-H9-to-3-stability" => {
            let case = Case::lee_1997();
            let o = BranchOptions {
                harmonics: 9,
                set: HarmonicSet::Odd,
                to: 3.0,
                stability: name.ends_with("stability"),
                ..BranchOptions::default()
            };
            let b = branch(&case, &o).expect("continues");
            assert_eq!(b.end, BranchEnd::Reached);
            measure(iters, reps, || {
                black_box(branch(black_box(&case), black_box(&o)).expect("continues"));
            })
        }
        grid if grid.starts_with("atlas/") => {
            // atlas/<sweeps>x<ratios>: the eken-kaya-2015 atlas from rest over 0–60° × 1–3.
            let (ns, nr) = grid["atlas/".len()..].split_once('x').expect("atlas/NxM");
            let request = sweptwing_benches::atlas_request(ns.parse().expect("N"), nr.parse().expect("M"));
            let case = Case::eken_kaya_2015();
            measure(iters, reps, || {
                black_box(sweptwing_core::ops::atlas(&case, black_box(&request), &Control::NONE).expect("runs"));
            })
        }
        "curves/eken-kaya-2015-sweep0-60" => {
            let request = sweptwing_benches::curves_request();
            let case = Case::eken_kaya_2015();
            measure(iters, reps, || {
                black_box(sweptwing_core::ops::curves(&case, black_box(&request), &Control::NONE).expect("continues"));
            })
        }
        _ => panic!("unknown benchmark {name}"),
    };
    println!("{name}\t{ns:.3}\tns/iter(cpu)");
}
