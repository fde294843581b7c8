//! RK4 and the LCO measurement against independent results: an adaptive Dormand-Prince
//! reference, the matrix exponential of the linear system, the literature (Lee, Gong & Wong
//! 1997 via MODEL.md §6), exact scalings, and the paper's qualitative findings.

use nalgebra::{Complex, SMatrix, SVector};
use num_complex::Complex64;
use std::ops::ControlFlow;
use sweptwing_core::flutter::{Speed, eigenvalues, eigenvector, polish_eigenvalue};
use sweptwing_core::integrate::{
    Crossing, DEFAULT_DT, DecayStop, PoincareSection, Rk4, RunOptions, STEP_SAFETY, Sink, StopReason, check_step,
    initial_state, run, stable_step, stable_step_at, step_range,
};
use sweptwing_core::lco::{LcoKind, LcoOptions, measure};
use sweptwing_core::model::{Aeroelastic, Model, State, idx};
use sweptwing_core::{Case, Error};
use sweptwing_tests::dopri5;

fn model_at_ratio(case: &Case, ratio: f64) -> Model {
    let sys = Aeroelastic::new(case).unwrap();
    let (u, _) = Speed::Ratio(ratio).resolve(&sys).unwrap();
    sys.at_speed(u).unwrap()
}

fn rk4_to(model: &Model, x0: &State, dt: f64, tau: f64) -> State {
    let mut rk = Rk4::new(*model, dt, x0, true).unwrap();
    let n = (tau / dt).round() as u64;
    let mut x = *x0;
    for _ in 0..n {
        x = rk.step(&x);
    }
    x
}

fn reference(model: &Model, x0: &State, tau: f64) -> State {
    let (xi0, th0) = (x0[idx::XI], x0[idx::THETA]);
    dopri5(|t, x| model.rhs_at(t, x, xi0, th0), 0.0, *x0, tau, 1e-13, 1e-16)
}

fn max_err(a: &State, b: &State) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn rk4_converges_to_the_adaptive_reference_with_order_four() {
    let mut swept = Case::eken_kaya_2015();
    swept.wing.sweep_deg = 45.0;
    for (case, ratio) in [(Case::lee_1997(), 1.5), (swept, 1.2)] {
        let model = model_at_ratio(&case, ratio);
        let x0 = initial_state(&case);
        let tau = 60.0;
        let exact = reference(&model, &x0, tau);
        let errs: Vec<f64> =
            [0.1, 0.05, 0.025].iter().map(|&dt| max_err(&rk4_to(&model, &x0, dt, tau), &exact)).collect();
        for w in errs.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!((3.7..4.3).contains(&order), "observed order {order} from errors {errs:?}");
        }
        // Against itself at dτ/2: the Richardson estimate of the dτ = 0.05 error is close to the true one.
        let (a, b) = (rk4_to(&model, &x0, 0.05, tau), rk4_to(&model, &x0, 0.025, tau));
        let estimate = max_err(&a, &b) * 16.0 / 15.0;
        assert!((estimate / errs[1] - 1.0).abs() < 0.1, "estimate {estimate} vs {}", errs[1]);
        assert!(errs[1] < 1e-6 * exact.iter().fold(0.0f64, |m, v| m.max(v.abs())));
    }
}

/// exp(A τ) z0 for the linear system with the forcing's two exponentials as extra states
/// (z = [X, e^(−ε₁τ), e^(−ε₂τ)]), from the eigen-decomposition of A.
fn linear_exact(model: &Model, x0: &State, taus: &[f64]) -> Vec<State> {
    type M10 = SMatrix<Complex64, 10, 10>;
    let w = *model.wagner();
    let amp = model.initial_forcing(x0[idx::XI], x0[idx::THETA]);
    let j = model.linear_matrix();
    let mut v = M10::zeros();
    let mut lambdas = [Complex64::new(0.0, 0.0); 10];
    for (k, l) in eigenvalues(model).unwrap().iter().enumerate() {
        let l = polish_eigenvalue(model, *l);
        lambdas[k] = l;
        for (i, c) in eigenvector(model, l).iter().enumerate() {
            v[(i, k)] = *c;
        }
    }
    // Forcing modes: (J + εI) v_x = −b with b the forcing column.
    for (m, (psi, eps)) in [(w.psi1, w.eps1), (w.psi2, w.eps2)].iter().enumerate() {
        let mut b = SVector::<f64, 8>::zeros();
        b[1] = amp[0] * psi * eps;
        b[3] = amp[1] * psi * eps;
        let shifted = j + SMatrix::<f64, 8, 8>::identity() * *eps;
        let vx = shifted.lu().solve(&(-b)).unwrap();
        let k = 8 + m;
        lambdas[k] = Complex64::new(-eps, 0.0);
        for i in 0..8 {
            v[(i, k)] = Complex::new(vx[i], 0.0);
        }
        v[(k, k)] = Complex::new(1.0, 0.0);
    }
    let mut z0 = SVector::<Complex64, 10>::zeros();
    for i in 0..8 {
        z0[i] = Complex::new(x0[i], 0.0);
    }
    z0[8] = Complex::new(1.0, 0.0);
    z0[9] = Complex::new(1.0, 0.0);
    let c = v.lu().solve(&z0).unwrap();
    taus.iter()
        .map(|&t| {
            let mut x = [0.0; 8];
            for k in 0..10 {
                let e = c[k] * (lambdas[k] * t).exp();
                for i in 0..8 {
                    x[i] += (v[(i, k)] * e).re;
                }
            }
            x
        })
        .collect()
}

#[test]
fn linear_response_matches_the_matrix_exponential() {
    // Cantilever modes couple all eight states. (With section modes one combination of the lag
    // states per ε is unobservable and J has the eigenvalues −ε₁, −ε₂ exactly, which makes the
    // forcing resonant with them; that case is covered by the adaptive reference above.)
    let mut swept = Case::eken_kaya_2015();
    swept.wing.sweep_deg = 30.0;
    for mut case in [Case::eken_kaya_2015(), swept] {
        case.springs.gamma_alpha = 0.0;
        for ratio in [0.7, 1.05] {
            let model = model_at_ratio(&case, ratio);
            let x0 = initial_state(&case);
            let taus = [5.0, 50.0, 200.0];
            let exact = linear_exact(&model, &x0, &taus);
            for (t, e) in taus.iter().zip(&exact) {
                let x = rk4_to(&model, &x0, 0.01, *t);
                let scale = e.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                assert!(max_err(&x, e) < 1e-8 * scale, "τ = {t}, U/U_L = {ratio}: {x:?} vs {e:?}");
            }
        }
    }
}

fn lco_at(case: &Case, ratio: f64) -> sweptwing_core::lco::Lco {
    measure(&model_at_ratio(case, ratio), &initial_state(case), true, &LcoOptions::default()).unwrap()
}

#[test]
fn lee_1997_limit_cycle_at_one_and_a_half_times_flutter() {
    let l = lco_at(&Case::lee_1997(), 1.5);
    assert_eq!(l.kind, LcoKind::Lco);
    assert_eq!(l.period_k, 1);
    assert!(l.converged);
    assert!((l.amplitude_deg / 8.1357 - 1.0).abs() < 1e-3, "amplitude {}", l.amplitude_deg);
    let w = l.frequency_ratio.unwrap();
    assert!((w / 0.69199 - 1.0).abs() < 1e-3, "ω/ω_α {w}");
    assert!(l.mean_deg.abs() < 1e-6);
}

#[test]
fn amplitude_scales_as_one_over_root_gamma() {
    let mut a = Case::lee_1997();
    a.springs.gamma_alpha = 80.0;
    let mut b = a;
    b.springs.gamma_alpha = 20.0;
    let (la, lb) = (lco_at(&a, 1.5), lco_at(&b, 1.5));
    let ratio = lb.amplitude_deg / la.amplitude_deg;
    assert!((ratio - 2.0).abs() < 1e-5, "amplitude ratio {ratio}");
    assert!((lb.plunge_amplitude / la.plunge_amplitude - 2.0).abs() < 1e-5);
    assert!((lb.frequency_ratio.unwrap() - la.frequency_ratio.unwrap()).abs() < 1e-6);
}

#[test]
fn swept_wings_oscillate_about_a_shifted_mean_at_twice_flutter_speed() {
    for (sweep, asymmetric) in [(0.0, false), (30.0, false), (45.0, true), (60.0, true)] {
        let mut c = Case::eken_kaya_2015();
        c.wing.sweep_deg = sweep;
        let l = lco_at(&c, 2.0);
        assert_eq!(l.kind, LcoKind::Lco, "Λ = {sweep}°");
        if asymmetric {
            assert!(l.mean_deg.abs() > 1.0, "Λ = {sweep}°: mean {}°", l.mean_deg);
        } else {
            assert!(l.mean_deg.abs() < 1e-4 * l.amplitude_deg, "Λ = {sweep}°: mean {}°", l.mean_deg);
        }
    }
}

#[test]
fn default_step_is_converged() {
    // The LCO of lee-1997 at 1.5 U_L with dτ = 0.1, 0.05, 0.025, 0.0125: the default 0.05
    // is within 1e-5 of the Richardson-extrapolated amplitude and frequency.
    let case = Case::lee_1997();
    let model = model_at_ratio(&case, 1.5);
    let at = |dt: f64| {
        let o = LcoOptions { dt, rel_tol: 1e-9, ..LcoOptions::default() };
        let l = measure(&model, &initial_state(&case), true, &o).unwrap();
        (l.amplitude_deg, l.frequency_ratio.unwrap())
    };
    let rows: Vec<(f64, (f64, f64))> = [0.1, 0.05, 0.025, 0.0125].iter().map(|&dt| (dt, at(dt))).collect();
    let (a_fine, w_fine) = rows[3].1;
    let (a_mid, w_mid) = rows[2].1;
    let a_ext = a_fine + (a_fine - a_mid) / 15.0;
    let w_ext = w_fine + (w_fine - w_mid) / 15.0;
    for (dt, (a, w)) in &rows {
        println!(
            "dτ = {dt:<7} amplitude {a:.9}°  ω/ω_α {w:.9}  errors {:.2e} {:.2e}",
            a / a_ext - 1.0,
            w / w_ext - 1.0
        );
    }
    let (a, w) = rows[1].1;
    assert!((a / a_ext - 1.0).abs() < 1e-5 && (w / w_ext - 1.0).abs() < 1e-5);
}

/// Counts crossings and stops at the n-th.
struct StopAfter {
    n: usize,
    seen: Vec<Crossing>,
}
impl Sink for StopAfter {
    fn crossing(&mut self, c: &Crossing) -> ControlFlow<()> {
        self.seen.push(*c);
        if self.seen.len() >= self.n { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    }
}

#[test]
fn every_stop_condition_is_reported() {
    let case = Case::lee_1997();
    let x0 = initial_state(&case);
    // End time.
    let mut rk = Rk4::new(model_at_ratio(&case, 1.5), 0.05, &x0, true).unwrap();
    let o = RunOptions { tau_end: 100.0, ..RunOptions::default() };
    let out = run(&mut rk, &x0, &o, &mut ()).unwrap();
    assert_eq!((out.reason, out.steps), (StopReason::EndTime, 2000));
    assert!((out.tau - 100.0).abs() < 1e-12);
    // Decayed: below flutter the motion dies out, and the run stops long before τ_end.
    let mut rk = Rk4::new(model_at_ratio(&case, 0.5), 0.05, &x0, true).unwrap();
    let o = RunOptions { tau_end: 1e6, ..RunOptions::default() };
    let out = run(&mut rk, &x0, &o, &mut ()).unwrap();
    assert_eq!(out.reason, StopReason::Decayed);
    assert!(out.tau < 1e4, "{}", out.tau);
    assert!(out.state[idx::THETA].abs() < 1e-9);
    // Diverged: the linear wing above flutter grows without bound.
    let mut lin = case;
    lin.springs.gamma_alpha = 0.0;
    let mut rk = Rk4::new(model_at_ratio(&lin, 1.2), 0.05, &x0, true).unwrap();
    let o = RunOptions { tau_end: 1e6, ..RunOptions::default() };
    let out = run(&mut rk, &x0, &o, &mut ()).unwrap();
    assert_eq!(out.reason, StopReason::Diverged);
    assert!(out.state[idx::THETA].abs() > o.theta_bound && out.tau < 1e5);
    // And the measurement reports it.
    let l = lco_at(&lin, 1.2);
    assert_eq!(l.kind, LcoKind::Divergent);
    // The sink asks to stop.
    let mut rk = Rk4::new(model_at_ratio(&case, 1.5), 0.05, &x0, true).unwrap();
    let sections = [PoincareSection::PITCH_EXTREMA];
    let o = RunOptions { sections: &sections, decay: None, ..RunOptions::default() };
    let mut sink = StopAfter { n: 3, seen: Vec::new() };
    let out = run(&mut rk, &x0, &o, &mut sink).unwrap();
    assert_eq!(out.reason, StopReason::Sink);
    assert_eq!(sink.seen.len(), 3);
    let _ = DecayStop::default();
}

#[test]
fn poincare_crossings_are_located_inside_the_step() {
    // Pitch extrema found with dτ = 0.05 and Hermite interpolation agree with a run at
    // dτ = 0.0005, and the interpolated θ′ is zero there.
    let case = Case::lee_1997();
    let x0 = initial_state(&case);
    let model = model_at_ratio(&case, 1.5);
    let crossings = |dt: f64| {
        let mut rk = Rk4::new(model, dt, &x0, true).unwrap();
        let sections = [PoincareSection::PITCH_EXTREMA];
        let o =
            RunOptions { sections: &sections, decay: None, tau_end: 1500.0, every: u64::MAX, ..RunOptions::default() };
        let mut sink = StopAfter { n: usize::MAX, seen: Vec::new() };
        run(&mut rk, &x0, &o, &mut sink).unwrap();
        sink.seen
    };
    let (coarse, fine) = (crossings(0.05), crossings(0.0005));
    assert_eq!(coarse.len(), fine.len());
    assert!(coarse.len() > 20);
    for (c, f) in coarse.iter().zip(&fine) {
        assert_eq!(c.rising, f.rising);
        assert!((c.tau - f.tau).abs() < 1e-5, "τ {} vs {}", c.tau, f.tau);
        assert!((c.state[idx::THETA] - f.state[idx::THETA]).abs() < 1e-8);
        assert!(c.state[idx::THETA_RATE].abs() < 1e-12);
    }
    // Falling crossings of θ′ are maxima of θ, rising ones minima: they alternate, each maximum
    // above the minima beside it.
    for w in coarse.windows(2) {
        assert_ne!(w[0].rising, w[1].rising);
        let (max, min) = if w[0].rising { (w[1], w[0]) } else { (w[0], w[1]) };
        assert!(max.state[idx::THETA] > min.state[idx::THETA]);
    }
}

// ---- Step-size safety: RK4's stability region before and during a run. ----

/// `eken-kaya-2015` with a pitch spring a million times stiffer (β_α = 10⁶).
fn stiff_pitch() -> Case {
    let mut c = Case::eken_kaya_2015();
    c.springs.beta_alpha = 1e6;
    c
}

/// `eken-kaya-2015` with a very hard cubic pitch spring (γ_α = 10⁹) at 1.3 × its flutter speed.
fn hard_cubic() -> (Case, Model) {
    let mut c = Case::eken_kaya_2015();
    c.springs.gamma_alpha = 1e9;
    let sys = Aeroelastic::new(&c).unwrap();
    let f = sweptwing_core::flutter::flutter(&c, &sweptwing_core::FlutterOptions::default()).unwrap();
    (c, sys.at_speed(1.3 * f.speed).unwrap())
}

fn measure_dt(case: &Case, model: &Model, dt: f64) -> Result<sweptwing_core::lco::Lco, Error> {
    measure(model, &initial_state(case), true, &LcoOptions { dt, ..LcoOptions::default() })
}

#[test]
fn steps_outside_the_stability_region_or_below_rounding_are_refused_before_the_run() {
    let case = Case::lee_1997();
    let model = model_at_ratio(&case, 1.5);
    // dt_max is the safety fraction of the stability limit of J's fastest eigenvalue.
    let limit = STEP_SAFETY * stable_step(&eigenvalues(&model).unwrap());
    let (dt_min, dt_max) = step_range(&model).unwrap();
    assert_eq!(dt_max, limit);
    assert!(dt_max > 1.0 && dt_max < 10.0, "{dt_max}");
    for dt in [10.0, 1e300] {
        assert_eq!(check_step(&model, dt), Err(Error::StepUnstable { dt, dt_max }));
        assert_eq!(measure_dt(&case, &model, dt).unwrap_err(), Error::StepUnstable { dt, dt_max });
        assert!(Rk4::checked(model, dt, &initial_state(&case), true).is_err());
        let msg = Error::StepUnstable { dt, dt_max }.to_string();
        assert!(msg.contains(&format!("{}", sweptwing_core::Shown(dt_max))), "{msg}");
    }
    // A millionth of the fastest time scale (the Wagner lag 1/ε₂ = 3.3 here).
    assert!((dt_min / (1e-6 / 0.3) - 1.0).abs() < 1e-9, "{dt_min}");
    assert_eq!(check_step(&model, 1e-12), Err(Error::StepTooSmall { dt: 1e-12, dt_min }));
    assert!(matches!(measure_dt(&case, &model, 1e-12), Err(Error::StepTooSmall { .. })));
    for dt in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert!(matches!(check_step(&model, dt), Err(Error::InvalidArgument { name: "dt", .. })), "{dt}");
    }
    check_step(&model, 0.05).unwrap();
    check_step(&model, 0.9 * dt_max).unwrap();
    Rk4::checked(model, 0.05, &initial_state(&case), true).unwrap();
}

#[test]
fn a_vanishing_speed_is_refused_not_at_rest_after_zero_steps() {
    // U* = 1e-300 U_L: the eigenvalues per unit τ (∝ 1/U_n*) are beyond any step.
    let case = Case::lee_1997();
    let model = model_at_ratio(&case, 1e-300);
    assert!(matches!(measure_dt(&case, &model, 0.05), Err(Error::StepUnstable { dt_max, .. }) if dt_max == 0.0));
    // Merely tiny: finite, huge eigenvalues and a correspondingly tiny dt_max.
    let model = model_at_ratio(&case, 1e-30);
    match measure_dt(&case, &model, 0.05) {
        Err(Error::StepUnstable { dt_max, .. }) => assert!(dt_max > 0.0 && dt_max < 1e-20, "{dt_max}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_stiff_pitch_spring_refuses_the_default_step() {
    let case = stiff_pitch();
    case.validate().unwrap();
    let model = Aeroelastic::new(&case).unwrap().at_speed(50.0).unwrap();
    // The pitch mode at |λ| ≈ 20 per τ: dτ = 0.05 is inside RK4's region (dτ|λ| ≈ 1) but does
    // not resolve it (six steps a period), and the measurement came out "aperiodic" at an
    // amplitude 40 times that of a resolved run.
    let fastest = eigenvalues(&model).unwrap().iter().map(|l| l.norm()).fold(0.0, f64::max);
    assert!((19.0..22.0).contains(&fastest), "{fastest}");
    match measure_dt(&case, &model, DEFAULT_DT) {
        Err(Error::StepUnstable { dt, dt_max }) => {
            assert_eq!(dt, DEFAULT_DT);
            assert!(dt_max < DEFAULT_DT && dt_max > 0.02, "{dt_max}");
            // The step it names is accepted.
            measure_dt(&case, &model, 0.99 * dt_max).unwrap();
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_default_step_is_accepted_on_both_presets_at_their_usual_speeds() {
    for preset in ["eken-kaya-2015", "lee-1997"] {
        for sweep in [0.0, 15.0, 30.0, 45.0, 60.0] {
            let mut case = Case::preset(preset).unwrap();
            case.wing.sweep_deg = sweep;
            let sys = Aeroelastic::new(&case).unwrap();
            let (u_l, _) = Speed::Ratio(1.0).resolve(&sys).unwrap();
            for ratio in [0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0] {
                let model = sys.at_speed(ratio * u_l).unwrap();
                let (dt_min, dt_max) = step_range(&model).unwrap();
                assert!(
                    dt_min < DEFAULT_DT && DEFAULT_DT <= dt_max,
                    "{preset}, Λ = {sweep}°, U/U_L = {ratio}: {dt_min} .. {dt_max}"
                );
                check_step(&model, DEFAULT_DT).unwrap();
            }
        }
    }
}

#[test]
fn a_blow_up_of_the_stiffened_motion_is_numerical_instability() {
    // γ_α = 10⁹: at the initial 1° the local pitch frequency is ~10³ times the linear one and
    // dτ = 0.05 is far outside RK4's region there, though the linear system (at rest) accepts it.
    let (case, model) = hard_cubic();
    check_step(&model, DEFAULT_DT).unwrap();
    let x0 = initial_state(&case);
    let mut rk = Rk4::checked(model, DEFAULT_DT, &x0, true).unwrap();
    let out = run(&mut rk, &x0, &RunOptions::default(), &mut ()).unwrap();
    let StopReason::NumericalInstability { dt_max } = out.reason else { panic!("{out:?}") };
    assert!(dt_max > 0.0 && dt_max < 0.01, "{dt_max}");
    assert_eq!(dt_max, STEP_SAFETY * stable_step_at(&model, &x0));
    let err = measure_dt(&case, &model, DEFAULT_DT).unwrap_err();
    assert_eq!(err, Error::NumericalInstability { tau: out.tau, dt_max });
    assert!(err.to_string().contains("rerun with --dt below"), "{err}");
    // Below the step it names, the motion settles into the small physical LCO, converged in dτ.
    let at = |dt: f64| {
        let l = measure_dt(&case, &model, dt).unwrap();
        assert_eq!((l.kind, l.period_k), (LcoKind::Lco, 1), "dτ = {dt}: {l:?}");
        assert!(l.converged);
        l
    };
    let (coarse, fine) = (at(0.002), at(0.001));
    let named = at(0.9 * dt_max);
    assert!((coarse.amplitude_deg / fine.amplitude_deg - 1.0).abs() < 1e-6, "{coarse:?} vs {fine:?}");
    assert!((named.amplitude_deg / fine.amplitude_deg - 1.0).abs() < 1e-6, "{named:?} vs {fine:?}");
    assert!((1e-3..3e-3).contains(&fine.amplitude_deg), "{fine:?}");
}

#[test]
fn a_cycle_the_step_does_not_resolve_is_refused() {
    // The same wing at dτ = 0.01: no blow-up, but the 1° start is sustained as a spurious cycle at
    // ~500 ω_α, where the step is 3/4 of RK4's limit. Resolved steps (0.008, 0.012) agree on the
    // physical 0.0018° LCO at 0.65 ω_α.
    let (case, model) = hard_cubic();
    match measure_dt(&case, &model, 0.01) {
        Err(Error::NumericalInstability { dt_max, .. }) => assert!(dt_max < 0.005, "{dt_max}"),
        other => panic!("{other:?}"),
    }
    for dt in [0.008, 0.012] {
        let l = measure_dt(&case, &model, dt).unwrap();
        assert_eq!(l.kind, LcoKind::Lco);
        assert!((l.frequency_ratio.unwrap() - 0.6514).abs() < 1e-3, "{l:?}");
    }
}

#[test]
fn a_physical_divergence_stays_divergent_without_a_mean() {
    // The linear lee-1997 wing above flutter grows slowly with a well-resolved step.
    let mut lin = Case::lee_1997();
    lin.springs.gamma_alpha = 0.0;
    let model = model_at_ratio(&lin, 1.2);
    let x0 = initial_state(&lin);
    let mut rk = Rk4::checked(model, DEFAULT_DT, &x0, true).unwrap();
    let out = run(&mut rk, &x0, &RunOptions { tau_end: 1e6, ..RunOptions::default() }, &mut ()).unwrap();
    assert_eq!(out.reason, StopReason::Diverged);
    let l = measure_dt(&lin, &model, DEFAULT_DT).unwrap();
    assert_eq!(l.kind, LcoKind::Divergent);
    assert_eq!(l.amplitude_deg, f64::INFINITY);
    assert!(l.mean_deg.is_nan() && l.plunge_mean.is_nan(), "{l:?}");
}

/// `ops::lco_at_speeds` and `ops::hb_at_speeds`: every record the single call's exactly (on one
/// and two threads), one tick per point, a stop giving `Interrupted`, no speeds refused.
#[test]
fn point_operations_over_arrays_of_speeds_equal_the_single_calls() {
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    use sweptwing_core::ops::{self, Control, HbRequest, LcoRequest};
    let case = Case::lee_1997();
    let speeds: Vec<Speed> = [1.2, 1.5, 1.8].into_iter().map(Speed::Ratio).chain([Speed::Free(9.0)]).collect();
    let lco = LcoRequest { tau_end: 3000.0, ..LcoRequest::default() };
    let hb = HbRequest::default();
    let ticks = AtomicUsize::new(0);
    let tick = || {
        ticks.fetch_add(1, Ordering::Relaxed);
    };
    let counted = Control { progress: Some(&tick), stop: None };
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let (many, orbits) = pool.install(|| {
            (
                ops::lco_at_speeds(&case, &lco, &speeds, &counted).unwrap(),
                ops::hb_at_speeds(&case, &hb, &speeds, &counted).unwrap(),
            )
        });
        for ((r, o), &speed) in many.iter().zip(&orbits).zip(&speeds) {
            // By their Debug text: every number in its shortest round-trip form (NaN included,
            // which `==` would call unequal: the aperiodic point has NaN amplitudes).
            let one = ops::lco(&case, &LcoRequest { speed, ..lco }, &Control::NONE).unwrap();
            assert_eq!(format!("{r:?}"), format!("{one:?}"));
            let one = ops::hb(&case, &HbRequest { speed, ..hb }, &Control::NONE).unwrap();
            assert_eq!(format!("{o:?}"), format!("{one:?}"));
        }
    }
    assert_eq!(ticks.load(Ordering::Relaxed), 2 * 2 * speeds.len());
    let stop = AtomicBool::new(true);
    assert!(matches!(ops::lco_at_speeds(&case, &lco, &speeds, &Control::stop_on(&stop)), Err(Error::Interrupted)));
    assert!(matches!(ops::hb_at_speeds(&case, &hb, &[], &Control::NONE), Err(Error::InvalidArgument { .. })));
    // A failing point fails the call with its own error (the first one in input order).
    let bad = [Speed::Ratio(1.2), Speed::Ratio(-1.0), Speed::Ratio(1.5), Speed::Free(-2.0)];
    let one = ops::lco(&case, &LcoRequest { speed: bad[1], ..lco }, &Control::NONE).unwrap_err();
    let many = ops::lco_at_speeds(&case, &lco, &bad, &Control::NONE).unwrap_err();
    assert_eq!(format!("{many:?}"), format!("{one:?}"));
}
