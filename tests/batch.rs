//! The batched integrator against the single-trajectory one: every lane of a [`Batch`] gives
//! bit-for-bit the states of [`Rk4::step`], and the pitch maxima of [`poincare_batch`] are those
//! of [`integrate::run`] with [`PoincareSection::PITCH_EXTREMA`].

use sweptwing_core::batch::{Batch, BatchOptions, LANES, poincare_batch};
use sweptwing_core::flutter::{self, FlutterKind};
use sweptwing_core::integrate::{self, DEFAULT_DT, Rk4, StopReason};
use sweptwing_core::model::{Aeroelastic, Model, State};
use sweptwing_core::{Case, FlutterOptions};
use sweptwing_tests::run_single;

/// `eken-kaya-2015` swept 45° (the cantilever case).
fn cantilever_45() -> Case {
    let mut case = Case::eken_kaya_2015();
    case.wing.sweep_deg = 45.0;
    case
}

/// Eight speed ratios U/U_L evenly spaced over 0.8..=2.0.
fn ratios() -> [f64; 8] {
    core::array::from_fn(|k| 0.8 + 1.2 * k as f64 / 7.0)
}

/// The case's models at `ratios` × its linear flutter speed.
fn models_at(case: &Case, ratios: &[f64]) -> Vec<Model> {
    let sys = Aeroelastic::new(case).unwrap();
    let f = flutter::flutter_of(&sys, &FlutterOptions::default()).unwrap();
    assert_eq!(f.kind, FlutterKind::Flutter, "{f:?}");
    ratios.iter().map(|r| sys.at_speed(r * f.speed).unwrap()).collect()
}

/// Steps a batch and one `Rk4` per lane side by side and asserts identical bits after every step.
fn assert_bitwise<const N: usize>(models: &[Model], x0s: &[State], forced: &[bool], steps: u64) {
    let mut batch = Batch::<N>::new(models, DEFAULT_DT, x0s, forced).unwrap();
    assert_eq!(batch.active(), models.len());
    let lane_x0 = |k: usize| if x0s.len() == 1 { x0s[0] } else { x0s[k] };
    let lane_forced = |k: usize| if forced.len() == 1 { forced[0] } else { forced[k] };
    let mut single: Vec<(Rk4, State)> = (0..models.len())
        .map(|k| (Rk4::new(models[k], DEFAULT_DT, &lane_x0(k), lane_forced(k)).unwrap(), lane_x0(k)))
        .collect();
    for n in 1..=steps {
        batch.step();
        for (k, (rk, x)) in single.iter_mut().enumerate() {
            *x = rk.step(x);
            let b = batch.state(k);
            assert!(
                x.iter().zip(&b).all(|(p, q)| p.to_bits() == q.to_bits()),
                "lane {k}, step {n}: Rk4 {x:?} != batch {b:?}"
            );
        }
        assert_eq!(batch.tau().to_bits(), single[0].0.tau().to_bits());
    }
    // The padding lanes follow the last trajectory.
    let last = batch.state(models.len() - 1);
    for j in models.len()..N {
        assert!(batch.state(j).iter().zip(&last).all(|(p, q)| p.to_bits() == q.to_bits()));
    }
}

#[test]
fn lanes_are_bitwise_rk4_over_100k_steps_lee_1997() {
    let case = Case::lee_1997();
    let models = models_at(&case, &ratios());
    let x0 = integrate::initial_state(&case);
    for forced in [true, false] {
        assert_bitwise::<8>(&models, &[x0], &[forced], 100_000);
    }
}

#[test]
fn lanes_are_bitwise_rk4_over_100k_steps_cantilever_45() {
    let case = cantilever_45();
    let models = models_at(&case, &ratios());
    let x0 = integrate::initial_state(&case);
    for forced in [true, false] {
        assert_bitwise::<8>(&models, &[x0], &[forced], 100_000);
    }
}

#[test]
fn lanes_stay_bitwise_through_the_forcing_flush() {
    // With ε₁ = 0.0455 and ε₂ = 0.3, the forcing's exponentials fall below 1e-290 (and are
    // flushed to zero) at τ ≈ 14 700 and τ ≈ 2 230: run past both (320 000 steps, τ = 16 000).
    // Above flutter, so the motion stays O(1).
    let case = Case::lee_1997();
    let models = models_at(&case, &[1.2, 1.8]);
    let w = models[0].wagner();
    let flush_tau = |eps: f64, psi: f64| (psi * eps / 1e-290).ln() / eps;
    assert!(flush_tau(w.eps1, w.psi1).max(flush_tau(w.eps2, w.psi2)) < 320_000.0 * DEFAULT_DT);
    assert_bitwise::<2>(&models, &[integrate::initial_state(&case)], &[true], 320_000);
}

#[test]
fn other_lane_counts_padding_and_per_lane_initial_states() {
    let case = Case::lee_1997();
    let models = models_at(&case, &ratios()[..3]);
    // Different initial states, ξ(0) ≠ 0 too, and mixed forcing.
    let x0s: Vec<State> =
        (0..3).map(|k| [0.01 * k as f64, 0.0, 0.02 * (k + 1) as f64, 0.0, 0.0, 0.0, 0.0, 0.0]).collect();
    let forced = [true, false, true];
    assert_bitwise::<4>(&models, &x0s, &forced, 20_000);
    assert_bitwise::<8>(&models, &x0s, &forced, 20_000);
    assert_bitwise::<16>(&models, &x0s, &forced, 20_000);
    assert_bitwise::<3>(&models, &x0s, &forced, 20_000);
    assert_bitwise::<1>(&models[..1], &x0s[..1], &forced[..1], 20_000);
    // Mixed cases in one batch: each lane has its own Wagner rates and coefficients.
    let mixed = [models[0], models_at(&cantilever_45(), &[1.3])[0], models[2]];
    assert_bitwise::<LANES>(&mixed, &x0s, &forced, 20_000);
}

#[test]
fn from_speeds_matches_new() {
    let case = Case::lee_1997();
    let sys = Aeroelastic::new(&case).unwrap();
    let speeds = [5.0, 6.0, 7.0, 8.0, 9.0];
    let x0 = integrate::initial_state(&case);
    let mut a = Batch::<8>::from_speeds(&sys, &speeds, DEFAULT_DT, &x0, true).unwrap();
    let models: Vec<Model> = speeds.iter().map(|&u| sys.at_speed(u).unwrap()).collect();
    let mut b = Batch::<8>::new(&models, DEFAULT_DT, &[x0], &[true]).unwrap();
    for _ in 0..1000 {
        a.step();
        b.step();
    }
    assert_eq!(a.states(), b.states());
    assert_eq!(a.model(3).speed_normal(), models[3].speed_normal());
}

#[test]
fn invalid_batches_are_rejected() {
    let models = models_at(&Case::lee_1997(), &[1.0, 1.2]);
    let x0 = [0.0; 8];
    assert!(Batch::<4>::new(&[], DEFAULT_DT, &[x0], &[true]).is_err());
    assert!(Batch::<1>::new(&models, DEFAULT_DT, &[x0], &[true]).is_err());
    assert!(Batch::<4>::new(&models, 0.0, &[x0], &[true]).is_err());
    assert!(Batch::<4>::new(&models, f64::NAN, &[x0], &[true]).is_err());
    assert!(Batch::<4>::new(&models, DEFAULT_DT, &[x0, x0, x0], &[true]).is_err());
    assert!(Batch::<4>::new(&models, DEFAULT_DT, &[x0], &[true, false, true]).is_err());
    let mut b = Batch::<4>::new(&models, DEFAULT_DT, &[x0], &[true]).unwrap();
    let bad = BatchOptions { tau_end: f64::INFINITY, ..BatchOptions::new(10.0, 0.0) };
    assert!(poincare_batch(&mut b, &bad, |_, _, _| {}).is_err());
    let bad = BatchOptions { theta_bound: 0.0, ..BatchOptions::new(10.0, 0.0) };
    assert!(poincare_batch(&mut b, &bad, |_, _, _| {}).is_err());
}

/// Asserts the same maxima to 1e-12 (relative) and returns how many are bit-for-bit equal.
fn assert_same_maxima(lane: usize, batch: &[(f64, f64)], single: &[(f64, f64)]) -> usize {
    assert_eq!(batch.len(), single.len(), "lane {lane}: {} maxima against {}", batch.len(), single.len());
    for (i, (b, s)) in batch.iter().zip(single).enumerate() {
        assert!((b.0 - s.0).abs() <= 1e-12 * s.0.abs(), "lane {lane}, maximum {i}: τ {} vs {}", b.0, s.0);
        assert!((b.1 - s.1).abs() <= 1e-12 * s.1.abs(), "lane {lane}, maximum {i}: θ {} vs {}", b.1, s.1);
    }
    batch.iter().zip(single).filter(|(b, s)| b.0.to_bits() == s.0.to_bits() && b.1.to_bits() == s.1.to_bits()).count()
}

#[test]
fn poincare_maxima_equal_those_of_run() {
    for (name, case) in [("lee-1997", Case::lee_1997()), ("eken-kaya-2015-sweep45", cantilever_45())] {
        let rs = ratios();
        let models = models_at(&case, &rs);
        let x0 = integrate::initial_state(&case);
        let (tau_end, transient) = (3000.0, 500.0);
        // Lanes with different transients, to check they are per lane.
        let mut options = BatchOptions::<8>::new(tau_end, transient);
        options.tau_transient[1] = 0.0;
        options.tau_transient[6] = 2000.0;
        for forced in [true, false] {
            let mut batch = Batch::<8>::new(&models, DEFAULT_DT, &[x0], &[forced]).unwrap();
            let mut found: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 8];
            let out = poincare_batch(&mut batch, &options, |lane, tau, theta| found[lane].push((tau, theta))).unwrap();
            let (mut diverged, mut exact) = (0, 0);
            for (k, m) in models.iter().enumerate() {
                let (single, so) = run_single(m, &x0, forced, tau_end, options.tau_transient[k], options.theta_bound);
                exact += assert_same_maxima(k, &found[k], &single);
                assert_eq!(out[k].reason, so.reason, "lane {k}");
                assert_eq!(out[k].steps, so.steps, "lane {k}");
                assert_eq!(out[k].tau, so.tau, "lane {k}");
                assert_eq!(out[k].state, so.state, "lane {k}");
                // Above flutter the lanes oscillate: there is something to compare.
                if rs[k] > 1.1 && so.reason == StopReason::EndTime {
                    assert!(found[k].len() > 5, "lane {k} ratio {}: {} maxima", rs[k], found[k].len());
                }
                diverged += (so.reason == StopReason::Diverged) as usize;
            }
            let total: usize = found.iter().map(Vec::len).sum();
            eprintln!(
                "{name}: forced {forced}: maxima per lane {:?}, {exact} of {total} bit-for-bit equal, {diverged} diverged",
                found.iter().map(Vec::len).collect::<Vec<_>>()
            );
            // The same arithmetic as `run`: every maximum is in fact identical.
            assert_eq!(exact, total);
        }
    }
}

#[test]
fn diverging_lanes_stop_and_the_others_go_on() {
    let case = Case::lee_1997();
    let rs = [1.2, 1.5, 1.8, 2.0];
    let models = models_at(&case, &rs);
    let x0 = integrate::initial_state(&case);
    // A bound inside the larger cycles: those lanes "diverge" at their first large swing.
    let bound = 0.12;
    let mut options = BatchOptions::<8>::new(2000.0, 100.0);
    options.theta_bound = bound;
    let mut batch = Batch::<8>::new(&models, DEFAULT_DT, &[x0], &[true]).unwrap();
    let mut found: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 8];
    let out = poincare_batch(&mut batch, &options, |lane, tau, theta| found[lane].push((tau, theta))).unwrap();
    let mut reasons = Vec::new();
    for (k, m) in models.iter().enumerate() {
        let (single, so) = run_single(m, &x0, true, 2000.0, 100.0, bound);
        assert_eq!(assert_same_maxima(k, &found[k], &single), single.len());
        assert_eq!((out[k].reason, out[k].steps, out[k].tau, out[k].state), (so.reason, so.steps, so.tau, so.state));
        reasons.push(so.reason);
        if so.reason == StopReason::Diverged {
            // Parked at rest.
            assert_eq!(batch.state(k), [0.0; 8]);
        }
    }
    assert!(reasons.contains(&StopReason::Diverged) && reasons.contains(&StopReason::EndTime), "{reasons:?}");
    // The padding lanes copy the last one.
    assert_eq!(out[7].reason, out[3].reason);
}

#[test]
fn every_lane_s_step_is_checked_at_construction() {
    // eken-kaya-2015 with β_α = 10⁶: at U* = 50 the pitch mode is too fast for dτ = 0.05, at
    // U* = 500 it is not. One bad lane refuses the batch, naming its limit.
    let mut stiff = Case::eken_kaya_2015();
    stiff.springs.beta_alpha = 1e6;
    let sys = Aeroelastic::new(&stiff).unwrap();
    let x0 = integrate::initial_state(&stiff);
    let at_50 = integrate::step_range(&sys.at_speed(50.0).unwrap()).unwrap().1;
    let err = Batch::<8>::from_speeds(&sys, &[500.0, 50.0, 400.0], DEFAULT_DT, &x0, true).unwrap_err();
    assert_eq!(err, sweptwing_core::Error::StepUnstable { dt: DEFAULT_DT, dt_max: at_50 });
    Batch::<8>::from_speeds(&sys, &[500.0, 400.0], DEFAULT_DT, &x0, true).unwrap();
    let models = [sys.at_speed(500.0).unwrap()];
    assert!(matches!(Batch::<4>::new(&models, 1e-12, &[x0], &[true]), Err(sweptwing_core::Error::StepTooSmall { .. })));
    // The batched bifurcation diagram refuses a speed its default step cannot resolve.
    let err = sweptwing_core::sweep::bifurcation_batched(
        &Case::lee_1997(),
        &[1.5, 1e-6],
        100.0,
        50.0,
        1e-4,
        &sweptwing_core::Control::NONE,
    )
    .unwrap_err();
    assert!(matches!(err, sweptwing_core::Error::StepUnstable { .. }), "{err:?}");
}

#[test]
fn lanes_loaded_one_by_one_are_bitwise_rk4_from_their_load() {
    // An idle batch, lanes loaded at different steps with different models, states and forcing
    // (and one reloaded): each lane is the `Rk4` started at its load, the idle lanes stay at rest.
    let case = Case::lee_1997();
    let models = models_at(&case, &ratios());
    let x0 = integrate::initial_state(&case);
    let off: State = [0.01, 0.0, 0.05, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut batch = Batch::<8>::idle(&models[0], DEFAULT_DT);
    let mut single: Vec<Option<(Rk4, State)>> = vec![None; 8];
    let loads = [(0, 2, 0, true), (0, 5, 3, false), (700, 0, 7, true), (1500, 2, 5, true), (2100, 6, 1, false)];
    for n in 0..3000u64 {
        for &(at, lane, m, forced) in &loads {
            if at == n {
                let start = if forced { x0 } else { off };
                batch.load(lane, models[m], &start, forced).unwrap();
                single[lane] = Some((Rk4::new(models[m], DEFAULT_DT, &start, forced).unwrap(), start));
            }
        }
        batch.step();
        for (lane, s) in single.iter_mut().enumerate() {
            let b = batch.state(lane);
            match s {
                Some((rk, x)) => {
                    *x = rk.step(x);
                    assert!(x.iter().zip(&b).all(|(p, q)| p.to_bits() == q.to_bits()), "lane {lane}, step {n}");
                }
                None => assert_eq!(b, [0.0; 8], "idle lane {lane}"),
            }
        }
    }
    // A load is checked like `Rk4::checked`, and a refused one leaves the lane as it was.
    let mut stiff = Case::eken_kaya_2015();
    stiff.springs.beta_alpha = 1e6;
    let refused = Aeroelastic::new(&stiff).unwrap().at_speed(50.0).unwrap();
    let before = batch.state(2);
    let err = batch.load(2, refused, &x0, true).unwrap_err();
    assert_eq!(err, Rk4::checked(refused, DEFAULT_DT, &x0, true).unwrap_err());
    assert_eq!(batch.state(2), before);
    assert_eq!(batch.model(2), &models[5]);
}
