//! The batch kernels on every vector-instruction path this CPU runs ([`simd::supported`]): the
//! states of [`Batch::step`] and the maxima of [`poincare_batch`] are the same bits on every path
//! and those of the single-trajectory [`Rk4`] and [`integrate::run`]; and the path chosen by
//! `SWEPTWING_SIMD`.

use sweptwing_core::batch::{Batch, BatchOptions, LANES, poincare_batch};
use sweptwing_core::flutter;
use sweptwing_core::integrate::{self, DEFAULT_DT, Rk4};
use sweptwing_core::model::{Aeroelastic, Model, State};
use sweptwing_core::simd::{self, Choice, Path, PathError, Selection};
use sweptwing_core::{Case, FlutterOptions};
use sweptwing_tests::run_single;

/// `eken-kaya-2015` swept 45° (the cantilever case).
fn cantilever_45() -> Case {
    let mut case = Case::eken_kaya_2015();
    case.wing.sweep_deg = 45.0;
    case
}

/// The case's models at `ratios` × its linear flutter speed.
fn models_at(case: &Case, ratios: &[f64]) -> Vec<Model> {
    let sys = Aeroelastic::new(case).unwrap();
    let f = flutter::flutter_of(&sys, &FlutterOptions::default()).unwrap();
    ratios.iter().map(|r| sys.at_speed(r * f.speed).unwrap()).collect()
}

/// Speed ratios above flutter (nonlinear limit cycles), `n` of them over 1.1..=2.0.
fn above_flutter(n: usize) -> Vec<f64> {
    (0..n).map(|k| 1.1 + 0.9 * k as f64 / (n.max(2) - 1) as f64).collect()
}

fn same_bits(a: &State, b: &State) -> bool {
    a.iter().zip(b).all(|(p, q)| p.to_bits() == q.to_bits())
}

/// One batch per supported path and one `Rk4` per lane, stepped side by side: identical bits
/// after every step, all lanes (padding included) across the paths.
fn assert_paths_bitwise<const N: usize>(models: &[Model], x0s: &[State], forced: &[bool], steps: u64) {
    let paths = simd::supported();
    let mut batches: Vec<Batch<N>> = paths
        .iter()
        .map(|&p| {
            let mut b = Batch::<N>::new(models, DEFAULT_DT, x0s, forced).unwrap();
            b.set_simd(p).unwrap();
            assert_eq!(b.simd(), p);
            b
        })
        .collect();
    let pick = |v: &[State], k: usize| if v.len() == 1 { v[0] } else { v[k] };
    let mut single: Vec<(Rk4, State)> = (0..models.len())
        .map(|k| {
            let x0 = pick(x0s, k);
            let f = if forced.len() == 1 { forced[0] } else { forced[k] };
            (Rk4::new(models[k], DEFAULT_DT, &x0, f).unwrap(), x0)
        })
        .collect();
    for n in 1..=steps {
        for b in &mut batches {
            b.step();
        }
        for (k, (rk, x)) in single.iter_mut().enumerate() {
            *x = rk.step(x);
            for (b, p) in batches.iter().zip(paths) {
                let s = b.state(k);
                assert!(same_bits(x, &s), "{p}, lane {k}, step {n}: Rk4 {x:?} != batch {s:?}");
            }
        }
        for j in models.len()..N {
            for (b, p) in batches.iter().zip(paths) {
                assert!(same_bits(&b.state(j), &batches[0].state(j)), "{p}, padding lane {j}, step {n}");
            }
        }
    }
}

#[test]
fn the_portable_path_is_always_supported() {
    let s = simd::supported();
    assert_eq!(s[0], Path::Sse2);
    assert!(s.windows(2).all(|w| w[0] < w[1]), "{s:?}");
    assert_eq!(simd::detected(), *s.last().unwrap());
    eprintln!("supported paths: {s:?}, selected {:?}", simd::selection());
}

#[test]
fn every_path_is_bitwise_rk4_lee_1997_forced() {
    let case = Case::lee_1997();
    let x0 = integrate::initial_state(&case);
    let models = models_at(&case, &above_flutter(8));
    assert_paths_bitwise::<LANES>(&models, &[x0], &[true], 20_000);
    // A full 16-lane batch (two 512-bit vectors per component) and an odd one (a remainder).
    let models = models_at(&case, &above_flutter(16));
    assert_paths_bitwise::<16>(&models, &[x0], &[true], 5_000);
    assert_paths_bitwise::<5>(&models[..4], &[x0], &[true], 5_000);
}

#[test]
fn every_path_is_bitwise_rk4_cantilever_45_mixed() {
    let case = cantilever_45();
    let models = models_at(&case, &above_flutter(7));
    // Per-lane initial states (ξ(0) ≠ 0 too) and mixed forcing, one padding lane.
    let x0s: Vec<State> =
        (0..7).map(|k| [0.01 * k as f64, 0.0, 0.02 * (k + 1) as f64, 0.0, 0.0, 0.0, 0.0, 0.0]).collect();
    let forced: Vec<bool> = (0..7).map(|k| k % 3 != 1).collect();
    assert_paths_bitwise::<8>(&models, &x0s, &forced, 20_000);
    assert_paths_bitwise::<3>(&models[..3], &x0s[..3], &forced[..3], 5_000);
}

fn bits(v: &[(f64, f64)]) -> Vec<(u64, u64)> {
    v.iter().map(|(t, th)| (t.to_bits(), th.to_bits())).collect()
}

#[test]
fn poincare_maxima_are_the_same_bits_on_every_path() {
    for case in [Case::lee_1997(), cantilever_45()] {
        // Around flutter and well above it, up to the fast, large cycles (2.6 U_L).
        let ratios: Vec<f64> = (0..8).map(|k| 0.9 + 1.7 * k as f64 / 7.0).collect();
        let models = models_at(&case, &ratios);
        let x0 = integrate::initial_state(&case);
        let (tau_end, transient) = (1500.0, 300.0);
        let options = BatchOptions::<8>::new(tau_end, transient);
        let reference: Vec<_> =
            models.iter().map(|m| run_single(m, &x0, true, tau_end, transient, integrate::THETA_BOUND)).collect();
        for &p in simd::supported() {
            let mut batch = Batch::<8>::new(&models, DEFAULT_DT, &[x0], &[true]).unwrap();
            batch.set_simd(p).unwrap();
            let mut found: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 8];
            let out = poincare_batch(&mut batch, &options, |lane, tau, theta| found[lane].push((tau, theta))).unwrap();
            for (k, (single, so)) in reference.iter().enumerate() {
                assert_eq!(bits(&found[k]), bits(single), "{p}, lane {k}: maxima differ from run's");
                assert_eq!((out[k].reason, out[k].steps), (so.reason, so.steps), "{p}, lane {k}");
                assert_eq!(out[k].tau.to_bits(), so.tau.to_bits(), "{p}, lane {k}");
                assert!(same_bits(&out[k].state, &so.state), "{p}, lane {k}");
                if ratios[k] > 1.1 {
                    assert!(found[k].len() > 5, "{p}, lane {k}: {} maxima", found[k].len());
                }
            }
        }
    }
}

#[test]
fn names_parse_and_print() {
    for p in Path::ALL {
        assert_eq!(p.as_str().parse::<Path>(), Ok(p));
        assert_eq!(p.to_string(), p.as_str());
    }
    assert_eq!(" AVX512\n".parse::<Path>(), Ok(Path::Avx512));
    assert_eq!("avx".parse::<Path>(), Err(PathError::Unknown));
    assert_eq!("".parse::<Path>(), Err(PathError::Unknown));
}

#[test]
fn a_request_is_honoured_when_supported_and_otherwise_ignored() {
    let detected = Selection { path: simd::detected(), choice: Choice::Detected };
    assert_eq!(Selection::from_request(None), detected);
    assert_eq!(Selection::from_request(Some("  ")), detected);
    assert_eq!(
        Selection::from_request(Some("neon")),
        Selection { path: simd::detected(), choice: Choice::Ignored(PathError::Unknown) }
    );
    for p in Path::ALL {
        let s = Selection::from_request(Some(p.as_str()));
        if p.is_supported() {
            assert_eq!(s, Selection { path: p, choice: Choice::Forced });
        } else {
            assert_eq!(s, Selection { path: simd::detected(), choice: Choice::Ignored(PathError::Unsupported(p)) });
        }
    }
}

#[test]
fn an_unsupported_path_is_refused_and_the_batch_keeps_its_own() {
    let models = models_at(&Case::lee_1997(), &[1.5]);
    let mut b = Batch::<4>::new(&models, DEFAULT_DT, &[[0.0; 8]], &[true]).unwrap();
    assert_eq!(b.simd(), simd::selected());
    for p in Path::ALL {
        let before = b.simd();
        match b.set_simd(p) {
            Ok(()) => assert!(p.is_supported() && b.simd() == p),
            Err(e) => assert!(!p.is_supported() && e == PathError::Unsupported(p) && b.simd() == before),
        }
    }
    // `run` falls back to a path the CPU has rather than failing.
    for p in Path::ALL {
        assert_eq!(simd::run(p, || 2.0 * 3.0), 6.0);
    }
}

/// The selection this process made agrees with its `SWEPTWING_SIMD` (run below with each value).
#[test]
fn selection_follows_the_environment() {
    let var = std::env::var(simd::ENV_VAR).ok();
    assert_eq!(simd::selection(), Selection::from_request(var.as_deref()));
    if let Some(p) = var.as_deref().and_then(|v| v.parse::<Path>().ok()).filter(|p| p.is_supported()) {
        assert_eq!(simd::selected(), p);
        let models = models_at(&Case::lee_1997(), &[1.5]);
        assert_eq!(Batch::<8>::new(&models, DEFAULT_DT, &[[0.0; 8]], &[true]).unwrap().simd(), p);
    }
}

#[test]
fn sweptwing_simd_forces_a_path_and_bad_values_fall_back() {
    let exe = std::env::current_exe().unwrap();
    for value in ["sse2", "avx2", "avx512", "AVX2", "bogus", ""] {
        let out = std::process::Command::new(&exe)
            .args(["--exact", "selection_follows_the_environment", "--test-threads=1"])
            .env(simd::ENV_VAR, value)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "SWEPTWING_SIMD={value}: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(String::from_utf8_lossy(&out.stdout).contains("1 passed"), "SWEPTWING_SIMD={value}");
    }
}
