//! Time marching with piecewise-linear springs (freeplay, Price, Alighanbari & Lee 1995): the
//! event-located RK4 step against the same step without location, exact limits and scalings
//! of the piecewise law, the freeplay LCOs of lee-1997-freeplay, and their Lyapunov exponents.

use sweptwing_core::Case;
use sweptwing_core::batch::{Batch, BatchOptions, poincare_batch};
use sweptwing_core::case::{SpringKind, SpringLaw};
use sweptwing_core::flutter::Speed;
use sweptwing_core::integrate::DEFAULT_DT;
use sweptwing_core::integrate::{Rk4, Switching, initial_state};
use sweptwing_core::lco::{Lco, LcoKind, LcoOptions, measure};
use sweptwing_core::lyapunov::{DEFAULT_DURATION, DEFAULT_TRANSIENT, LyapunovOptions, model_exponent};
use sweptwing_core::model::{Aeroelastic, Model, State, idx};
use sweptwing_core::ops::{self, Control, LcoRequest};
use sweptwing_core::settle::{Work, measure_all};
use sweptwing_tests::run_single;

fn model_at_ratio(case: &Case, ratio: f64) -> Model {
    let sys = Aeroelastic::new(case).unwrap();
    let (u, _) = Speed::Ratio(ratio).resolve(&sys).unwrap();
    sys.at_speed(u).unwrap()
}

/// The states of a forced run from `x0` with step `dt` to τ (a whole number of steps), every step.
fn run(model: &Model, x0: &State, dt: f64, tau: f64, switching: Switching) -> Vec<State> {
    let mut rk = Rk4::new(*model, dt, x0, true).unwrap().with_switching(switching);
    let n = (tau / dt).round() as u64;
    let mut x = *x0;
    let mut out = vec![x];
    for _ in 0..n {
        x = rk.step(&x);
        out.push(x);
    }
    out
}

fn max_err(a: &State, b: &State) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

fn freeplay_case(width_deg: f64, alpha0_deg: f64) -> Case {
    let mut case = Case::lee_1997_freeplay();
    case.springs.pitch = SpringLaw::freeplay(width_deg);
    case.initial.alpha_deg = alpha0_deg;
    case
}

/// Observed orders log₂(e(dτ)/e(dτ/2)) on lee-1997-freeplay at 0.8 U_L over a few periods
/// (τ = 160, about five, with the pitch through the gap eight times a period), e the largest
/// error over the states at the coarsest step's times, against a located run at 1/64 of the
/// finest step. A crossing's error depends on where in its step it falls: the largest over
/// the run is steadier than the end state's alone.
fn orders(switching: Switching) -> (Vec<f64>, Vec<f64>) {
    let case = Case::lee_1997_freeplay();
    let model = model_at_ratio(&case, 0.8);
    let x0 = initial_state(&case);
    let tau = 160.0;
    let dts = [0.1, 0.05, 0.025];
    let exact = run(&model, &x0, dts[2] / 64.0, tau, Switching::Located);
    let errs: Vec<f64> = dts
        .iter()
        .enumerate()
        .map(|(i, &dt)| {
            let r = run(&model, &x0, dt, tau, switching);
            // Every 2^i-th state of this run is at the coarsest step's times; state k is at
            // the fine run's state k · 2^(2−i) · 64.
            let (stride, scale) = (1 << i, (1 << (2 - i)) * 64);
            (0..r.len()).step_by(stride).map(|k| max_err(&r[k], &exact[k * scale])).fold(0.0, f64::max)
        })
        .collect();
    let orders = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    (errs, orders)
}

#[test]
fn located_steps_are_fourth_order_and_plain_steps_are_not() {
    let (errs, located) = orders(Switching::Located);
    eprintln!("located: errors {errs:?}, orders {located:.3?}");
    let (errs_s, stepped) = orders(Switching::Stepped);
    eprintln!("stepped: errors {errs_s:?}, orders {stepped:.3?}");
    for o in &located {
        assert!((3.8..4.2).contains(o), "located order {o} ({located:?})");
    }
    // Without location the order is erratic (each crossing's error depends on where in its
    // step it falls) and low: over the whole range of steps it is below 3.
    let overall = (errs_s[0] / errs_s[2]).log2() / 2.0;
    eprintln!("stepped: overall order {overall:.3}");
    assert!(overall < 3.0, "stepped orders {stepped:?}, overall {overall}");
    // And location is what makes the difference: at the finest step it is far more accurate.
    assert!(errs[2] < 1e-2 * errs_s[2], "{errs:?} vs {errs_s:?}");
}

#[test]
fn unit_inner_ratio_without_offsets_is_the_linear_spring() {
    let mut linear = Case::lee_1997();
    linear.springs.gamma_alpha = 0.0;
    let mut unit = linear;
    unit.springs.pitch = SpringLaw {
        kind: SpringKind::Piecewise,
        gap_start: 0.0,
        gap_width: 0.7,
        inner_ratio: 1.0,
        ..SpringLaw::default()
    };
    for ratio in [0.8, 1.2] {
        let (a, b) = (model_at_ratio(&linear, ratio), model_at_ratio(&unit, ratio));
        assert!(b.is_piecewise());
        let x0 = initial_state(&linear);
        let (ra, rb) = (run(&a, &x0, 0.05, 300.0, Switching::Located), run(&b, &x0, 0.05, 300.0, Switching::Located));
        let scale = ra.iter().map(|x| x[idx::THETA].abs()).fold(0.0, f64::max);
        let worst = ra.iter().zip(&rb).map(|(x, y)| max_err(x, y)).fold(0.0, f64::max);
        eprintln!("M = 1 at {ratio} U_L: largest difference {worst:.3e} of max |θ| {scale:.3e}");
        assert!(worst <= 1e-10 * scale, "{worst}");
    }
}

#[test]
fn quintic_law_without_quintic_term_is_the_cubic_law_bit_for_bit() {
    let mut cubic = Case::eken_kaya_2015();
    cubic.springs.gamma_alpha = 3.0;
    let mut poly = cubic;
    poly.springs.pitch = SpringLaw { kind: SpringKind::Polynomial, gamma5: 0.0, ..SpringLaw::default() };
    for ratio in [1.3, 2.0] {
        let (a, b) = (model_at_ratio(&cubic, ratio), model_at_ratio(&poly, ratio));
        let x0 = initial_state(&cubic);
        let (ra, rb) = (run(&a, &x0, 0.05, 300.0, Switching::Located), run(&b, &x0, 0.05, 300.0, Switching::Located));
        assert!(ra.last().unwrap()[idx::THETA].abs() > 1e-3, "the run must move");
        for (x, y) in ra.iter().zip(&rb) {
            assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits));
        }
    }
}

#[test]
fn a_vanishing_gap_recovers_the_linear_system_in_proportion_to_its_width() {
    let mut linear = Case::lee_1997();
    linear.springs.gamma_alpha = 0.0;
    let ratio = 0.8;
    let lin = model_at_ratio(&linear, ratio);
    let x0 = initial_state(&linear);
    let (dt, tau) = (0.01, 100.0);
    let reference = run(&lin, &x0, dt, tau, Switching::Located);
    let mut per_width = Vec::new();
    for width in [1e-2, 1e-4, 1e-6] {
        let case = freeplay_case(width, linear.initial.alpha_deg);
        let m = model_at_ratio(&case, ratio);
        let r = run(&m, &x0, dt, tau, Switching::Located);
        let worst = reference.iter().zip(&r).map(|(x, y)| max_err(x, y)).fold(0.0, f64::max);
        let delta = width.to_radians();
        eprintln!("δ = {width:e}°: largest difference {worst:.4e}, per unit δ {:.6}", worst / delta);
        per_width.push(worst / delta);
    }
    // The difference is O(δ): its ratio to δ is the same at every width (to a few per cent,
    // the O(δ²) part and the steps' differing rounding), and it is not zero.
    for p in &per_width {
        assert!(*p > 0.0 && (p / per_width[0] - 1.0).abs() < 0.05, "{per_width:?}");
    }
}

fn measure_at(case: &Case, ratio: f64, options: &LcoOptions) -> (Model, Lco) {
    let m = model_at_ratio(case, ratio);
    let l = measure(&m, &initial_state(case), true, options).unwrap();
    (m, l)
}

#[test]
fn zero_preload_centred_gap_is_homogeneous() {
    // G(λx; λδ) = λ G(x; δ) for every region (no preload, the gap centred on zero), and the
    // rest of the system and the initial-value forcing are linear: the motion from λ X(0)
    // with gap λδ is λ times the motion from X(0) with gap δ, crossing for crossing. The
    // measurement's settling tolerance (1e-9 here) bounds the difference of the two amplitudes.
    let o = LcoOptions { rel_tol: 1e-9, tau_max: 40_000.0, ..LcoOptions::default() };
    let (_, small) = measure_at(&freeplay_case(0.1, 0.2), 0.8, &o);
    let (_, large) = measure_at(&freeplay_case(1.0, 2.0), 0.8, &o);
    eprintln!("amplitudes {:.12} and {:.12} degrees", small.amplitude_deg, large.amplitude_deg);
    assert_eq!(small.kind, LcoKind::Lco);
    assert_eq!(large.kind, LcoKind::Lco);
    assert!(small.converged && large.converged);
    let ratio = large.amplitude_deg / small.amplitude_deg;
    assert!((ratio / 10.0 - 1.0).abs() < 1e-6, "ratio {ratio}");
    assert!((large.frequency_ratio.unwrap() / small.frequency_ratio.unwrap() - 1.0).abs() < 1e-6);
}

#[test]
fn below_flutter_freeplay_sustains_an_oscillation() {
    let case = Case::lee_1997_freeplay();
    let (_, l) = measure_at(&case, 0.55, &LcoOptions::default());
    eprintln!("lee-1997-freeplay at 0.55 U_L: {l:?}");
    assert_eq!(l.kind, LcoKind::Lco);
    assert!(l.amplitude_deg > 0.25, "{}", l.amplitude_deg);
}

fn exponent_of(model: &Model, state: &State) -> f64 {
    let o = LyapunovOptions { dt: 0.05, transient: DEFAULT_TRANSIENT, duration: DEFAULT_DURATION };
    model_exponent(model, state, &o).unwrap()
}

#[test]
fn period_one_freeplay_cycles_have_a_zero_exponent() {
    let case = Case::lee_1997_freeplay();
    for ratio in [0.75, 0.8] {
        let (m, l) = measure_at(&case, ratio, &LcoOptions::default());
        assert_eq!((l.kind, l.period_k), (LcoKind::Lco, 1), "at {ratio}: {l:?}");
        let lambda = exponent_of(&m, &l.state);
        eprintln!("lee-1997-freeplay at {ratio} U_L: amplitude {:.4}°, λ = {lambda:.3e} per τ", l.amplitude_deg);
        assert!(lambda.abs() < 1e-3, "{lambda}");
    }
}

#[test]
fn a_chaotic_window_below_flutter_is_classified_chaotic() {
    // The scan below (0.2-0.7 U_L) finds lee-1997-freeplay aperiodic from 0.26 to 0.32 U_L
    // (and at 0.48), with λ of 3·10⁻³ to 10⁻² per τ against |λ| ≤ 6·10⁻⁵ on its limit cycles.
    let case = Case::lee_1997_freeplay();
    for ratio in [0.28, 0.30] {
        let r = LcoRequest { speed: ops::Speed::Ratio(ratio), lyapunov: true, ..LcoRequest::default() };
        let rec = ops::lco(&case, &r, &Control::NONE).unwrap();
        let lambda = rec.lyapunov.flatten().unwrap();
        eprintln!(
            "lee-1997-freeplay at {ratio} U_L: {:?}, amplitude {:.4}°, λ = {lambda:.3e}",
            rec.lco.kind, rec.lco.amplitude_deg
        );
        assert!(lambda > 2.0 * sweptwing_core::lco::NEUTRAL_EXPONENT, "{lambda}");
        assert_eq!(rec.lco.kind, LcoKind::Chaotic);
        assert_eq!(rec.lco.kind.as_str(), "chaotic");
        assert!(rec.lco.amplitude_deg.is_finite() && rec.lco.amplitude_deg > 0.25);
        // Without the column asked for, the exponent is still computed to classify it.
        let plain = ops::lco(&case, &LcoRequest { lyapunov: false, ..r }, &Control::NONE).unwrap();
        assert_eq!(plain.lco.kind, LcoKind::Chaotic);
        assert!(plain.lyapunov.is_none());
    }
}

#[test]
fn exponent_thresholds() {
    use sweptwing_core::lco::{NEUTRAL_EXPONENT, kind_of_exponent};
    assert_eq!(kind_of_exponent(10.0 * NEUTRAL_EXPONENT), LcoKind::Chaotic);
    assert_eq!(kind_of_exponent(0.5 * NEUTRAL_EXPONENT), LcoKind::QuasiPeriodic);
    assert_eq!(kind_of_exponent(-0.5 * NEUTRAL_EXPONENT), LcoKind::QuasiPeriodic);
    assert_eq!(kind_of_exponent(-10.0 * NEUTRAL_EXPONENT), LcoKind::Aperiodic);
    assert_eq!(kind_of_exponent(f64::NAN), LcoKind::Aperiodic);
    assert_eq!(LcoKind::QuasiPeriodic.as_str(), "quasi-periodic");
}

/// lee-1997 with a quintic pitch term γ₅θ⁵ beside the cubic.
fn quintic_case() -> Case {
    let mut c = Case::lee_1997();
    c.springs.pitch.kind = sweptwing_core::case::SpringKind::Polynomial;
    c.springs.pitch.gamma5 = 400.0;
    c
}

/// Lanes of lee-1997-freeplay at 0.55, 0.75 and 0.85 U_L (LCOs), 0.3 (chaotic) and 1.1, with
/// lee-1997 (cubic), freeplay in plunge (eken-kaya-2015) and a quintic law mixed in.
fn mixed_models() -> Vec<Model> {
    let fp = Case::lee_1997_freeplay();
    let mut plunge = Case::eken_kaya_2015();
    plunge.springs.plunge = SpringLaw::freeplay(0.004);
    vec![
        model_at_ratio(&quintic_case(), 1.5),
        model_at_ratio(&fp, 0.55),
        model_at_ratio(&fp, 0.75),
        model_at_ratio(&Case::lee_1997(), 1.5),
        model_at_ratio(&fp, 0.85),
        model_at_ratio(&fp, 0.3),
        model_at_ratio(&plunge, 1.2),
        model_at_ratio(&fp, 1.1),
    ]
}

fn bits(x: &State) -> [u64; 8] {
    x.map(f64::to_bits)
}

/// A batch whose only nonlinearity beyond the cubic is a quintic term runs the extended kernel
/// too: each lane is the `Rk4` run bit for bit (a kernel without the quintic term would drift
/// off it within a few steps).
#[test]
fn batch_lanes_with_quintic_terms_are_the_rk4_bit_for_bit() {
    let q = quintic_case();
    let models: Vec<Model> = [1.2, 1.5, 2.0]
        .iter()
        .map(|&r| model_at_ratio(&q, r))
        .chain([model_at_ratio(&Case::lee_1997(), 1.5)])
        .collect();
    let x0 = initial_state(&q);
    let mut batch = Batch::<4>::new(&models, DEFAULT_DT, &[x0], &[true]).unwrap();
    let mut single: Vec<(Rk4, State)> =
        models.iter().map(|m| (Rk4::new(*m, DEFAULT_DT, &x0, true).unwrap(), x0)).collect();
    for n in 1..=20_000u64 {
        batch.step();
        for (k, (rk, x)) in single.iter_mut().enumerate() {
            *x = rk.step(x);
            assert_eq!(bits(x), bits(&batch.state(k)), "lane {k}, step {n}");
        }
    }
    // The quintic term matters at these amplitudes: the lanes differ from the cubic law's run.
    let cubic = model_at_ratio(&Case::lee_1997(), 1.5);
    let mut rk = Rk4::new(cubic, DEFAULT_DT, &x0, true).unwrap();
    let mut x = x0;
    for _ in 0..20_000 {
        x = rk.step(&x);
    }
    assert!((x[2] - batch.state(1)[2]).abs() > 1e-3, "{} {}", x[2], batch.state(1)[2]);
}

#[test]
fn batch_lanes_that_switch_are_the_located_rk4_bit_for_bit() {
    let models = mixed_models();
    let x0 = initial_state(&Case::lee_1997_freeplay());
    let paths: Vec<_> = sweptwing_core::simd::Path::ALL.into_iter().filter(|p| p.is_supported()).collect();
    // Every SIMD path the CPU has gives the same bits.
    for (path, forced) in paths.iter().flat_map(|&p| [(p, true), (p, false)]) {
        let mut batch = Batch::<8>::new(&models, DEFAULT_DT, &[x0], &[forced]).unwrap();
        batch.set_simd(path).unwrap();
        let mut single: Vec<(Rk4, State)> =
            models.iter().map(|m| (Rk4::new(*m, DEFAULT_DT, &x0, forced).unwrap(), x0)).collect();
        for n in 1..=40_000u64 {
            batch.step();
            for (k, (rk, x)) in single.iter_mut().enumerate() {
                *x = rk.step(x);
                assert_eq!(bits(x), bits(&batch.state(k)), "lane {k}, step {n}");
            }
        }
        let switched: Vec<u64> = single.iter().map(|(rk, _)| rk.switch_counts().1).collect();
        eprintln!("forced {forced}, {path:?}: crossings located per lane {switched:?}");
        assert!(switched.iter().filter(|&&c| c > 100).count() >= 5, "{switched:?}");
    }
}

#[test]
fn poincare_batch_on_switching_lanes_is_run_bit_for_bit() {
    let models = mixed_models();
    let x0 = initial_state(&Case::lee_1997_freeplay());
    let (tau_end, transient) = (3000.0, 500.0);
    let options = BatchOptions::<8>::new(tau_end, transient);
    let mut batch = Batch::<8>::new(&models, DEFAULT_DT, &[x0], &[true]).unwrap();
    let mut found: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 8];
    let out = poincare_batch(&mut batch, &options, |lane, tau, theta| found[lane].push((tau, theta))).unwrap();
    for (k, m) in models.iter().enumerate() {
        let (single, so) = run_single(m, &x0, true, tau_end, transient, options.theta_bound);
        assert_eq!(found[k].len(), single.len(), "lane {k}");
        for (a, b) in found[k].iter().zip(&single) {
            assert_eq!((a.0.to_bits(), a.1.to_bits()), (b.0.to_bits(), b.1.to_bits()), "lane {k}");
        }
        assert_eq!((out[k].reason, out[k].steps, bits(&out[k].state)), (so.reason, so.steps, bits(&so.state)));
        assert!(so.reason != sweptwing_core::integrate::StopReason::EndTime || !single.is_empty(), "lane {k}");
    }
}

#[test]
fn lockstep_settling_of_switching_lanes_is_the_single_measurement_bit_for_bit() {
    let models = mixed_models();
    let x0 = initial_state(&Case::lee_1997_freeplay());
    let work: Vec<Work> = models.iter().map(|&model| Work { model, x0, forced: true }).collect();
    let o = LcoOptions::default();
    let mut got: Vec<Option<Lco>> = vec![None; work.len()];
    measure_all::<4>(&work, &o, &Control::NONE, |k, r| got[k] = Some(r.unwrap()));
    for (k, w) in work.iter().enumerate() {
        let a = got[k].unwrap();
        let b = measure(&w.model, &w.x0, w.forced, &o).unwrap();
        eprintln!("item {k}: {:?} k={} amplitude {:.4}°", a.kind, a.period_k, a.amplitude_deg);
        assert_eq!(a.kind, b.kind, "item {k}");
        assert_eq!(a.period_k, b.period_k, "item {k}");
        assert_eq!(a.amplitude_deg.to_bits(), b.amplitude_deg.to_bits(), "item {k}");
        assert_eq!(a.tau_end.to_bits(), b.tau_end.to_bits(), "item {k}");
        assert_eq!(bits(&a.state), bits(&b.state), "item {k}");
    }
}

/// Scan of lee-1997-freeplay from 0.2 to 0.7 U_L: kind, period and exponent (for the report).
#[test]
#[ignore]
fn scan() {
    let case = Case::lee_1997_freeplay();
    for i in 0..=25 {
        let ratio = 0.2 + 0.02 * i as f64;
        let r = LcoRequest { speed: ops::Speed::Ratio(ratio), lyapunov: true, ..LcoRequest::default() };
        let rec = ops::lco(&case, &r, &Control::NONE).unwrap();
        let l = rec.lco;
        eprintln!(
            "{ratio:.2}: {:?} k={} amp={:.4} conv={} λ={:?}",
            l.kind, l.period_k, l.amplitude_deg, l.converged, rec.lyapunov
        );
    }
}
