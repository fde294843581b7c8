//! Time marching of several modes ([`sweptwing_core::modal::ModalModel`]): the linear growth
//! rates against the eigenvalues of J, the LCO of a hardening pitch spring and its convergence
//! in the step, and the step check of the stiff higher modes.

use sweptwing_core::Case;
use sweptwing_core::Error;
use sweptwing_core::FlutterOptions;
use sweptwing_core::integrate::{Dynamics, Rk4};
use sweptwing_core::modal::{ModalModel, initial_state};
use sweptwing_core::multimode::{ModalSystem, flutter};
use sweptwing_core::ops::{self, Control, LcoRequest, SimulateRequest, Speed};

fn with_modes(mut case: Case, n: u8, m: u8) -> Case {
    case.wing.bending_modes = n;
    case.wing.torsion_modes = m;
    case
}

/// Growth rate per unit τ of θ₁ from successive peaks of an RK4 run of the several-mode model
/// (springs linear), over the second half of the run, once the least-stable mode dominates.
fn marched_growth_rate<const S: usize>(case: &Case, speed: f64) -> f64 {
    let model = ModalModel::<S>::new(case, speed * case.cos_sweep()).unwrap();
    let (_, dt_max) = model.steps_accepted().unwrap();
    let dt = (0.5 * dt_max).min(0.02);
    let x0 = initial_state::<S>(case);
    let mut rk = Rk4::checked(model, dt, &x0, true).unwrap();
    sweptwing_tests::peak_growth_rate(&mut rk, x0, 4000.0)
}

fn least_stable_rate(case: &Case, speed: f64) -> f64 {
    let ev = ModalSystem::new(case).unwrap().eigenvalues(speed * case.cos_sweep()).unwrap();
    ev.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max)
}

fn growth_against_eigenvalues<const S: usize>(n: u8, m: u8) {
    let mut case = with_modes(Case::eken_kaya_2015(), n, m);
    case.springs.gamma_alpha = 0.0;
    case.springs.gamma_xi = 0.0;
    let f = flutter(&case, &FlutterOptions::default()).unwrap();
    for ratio in [0.97, 1.03] {
        let u = ratio * f.speed;
        let (g, re) = (marched_growth_rate::<S>(&case, u), least_stable_rate(&case, u));
        assert_eq!(g > 0.0, ratio > 1.0, "{n}+{m} at {ratio} U_F: marched {g}, eigenvalue {re}");
        assert!((g - re).abs() < 1e-3 * re.abs(), "{n}+{m} at {ratio} U_F: marched {g}, eigenvalue {re}");
        println!("{n}+{m} at {ratio} U_F: marched growth {g:.6e}, Re λ {re:.6e}");
    }
}

#[test]
fn two_plus_two_growth_rates_are_the_eigenvalues() {
    growth_against_eigenvalues::<16>(2, 2);
}

#[test]
fn three_plus_three_growth_rates_are_the_eigenvalues() {
    growth_against_eigenvalues::<24>(3, 3);
}

fn lco_at(case: &Case, dt: f64) -> ops::LcoRecord {
    let request = LcoRequest { speed: Speed::Ratio(1.2), dt, ..LcoRequest::default() };
    ops::lco(case, &request, &Control::NONE).unwrap()
}

/// The hardening cubic pitch spring of eken-kaya-2015 above flutter with two modes of each: a
/// period-1 limit cycle, converged in the step (halving dτ changes the pitch amplitude by less
/// than 10⁻⁵ relative), and not the one-mode cycle.
#[test]
fn two_plus_two_lco_converges_in_the_step_and_differs_from_one_mode() {
    let case = with_modes(Case::eken_kaya_2015(), 2, 2);
    let (a, b) = (lco_at(&case, 0.05), lco_at(&case, 0.025));
    for r in [&a, &b] {
        assert_eq!(r.lco.kind, sweptwing_core::lco::LcoKind::Lco);
        assert_eq!(r.lco.period_k, 1);
        assert!(r.lco.converged);
    }
    let change = (a.lco.amplitude_deg / b.lco.amplitude_deg - 1.0).abs();
    let tip_change = (a.tip[0] / b.tip[0] - 1.0).abs();
    assert!(change < 1e-5 && tip_change < 1e-5, "dτ 0.05 → 0.025: amplitude {change:e}, tip twist {tip_change:e}");
    let one = lco_at(&Case::eken_kaya_2015(), 0.025);
    let differ = (b.lco.amplitude_deg / one.lco.amplitude_deg - 1.0).abs();
    assert!(differ > 100.0 * change, "2+2 {} vs 1+1 {}", b.lco.amplitude_deg, one.lco.amplitude_deg);
    let tip_differ = (b.tip[0] / one.tip[0] - 1.0).abs();
    assert!(tip_differ > 100.0 * tip_change, "tip twist 2+2 {} vs 1+1 {}", b.tip[0], one.tip[0]);
    println!(
        "eken-kaya-2015 at 1.2 U_F: 1+1 amplitude {:.6} deg, tip twist {:.6} deg, tip deflection {:.6}, ω/ω_α {:.6}; \
         2+2 (dτ 0.05 / 0.025) amplitude {:.7} / {:.7} deg, tip twist {:.7} / {:.7} deg, tip deflection {:.6}, ω/ω_α {:.6}",
        one.lco.amplitude_deg,
        one.tip[0],
        one.tip[1],
        one.lco.frequency_ratio.unwrap(),
        a.lco.amplitude_deg,
        b.lco.amplitude_deg,
        a.tip[0],
        b.tip[0],
        b.tip[1],
        b.lco.frequency_ratio.unwrap()
    );
}

/// The stiff higher modes of 4+4 need a smaller step: a step the single-mode model takes at
/// the same speed ratio is refused before the run, in one line, with the largest stable one,
/// and that one is accepted.
#[test]
fn four_plus_four_refuses_a_too_large_step() {
    let one = Case::eken_kaya_2015();
    let case = with_modes(one, 4, 4);
    let request = |dt| SimulateRequest { speed: Speed::Ratio(0.5), dt, tau_end: 2.0, ..SimulateRequest::default() };
    let mut rows = ops::History::default();
    assert!(ops::simulate(&one, &request(0.5), &Control::NONE, &mut rows).is_ok());
    let e = ops::simulate(&case, &request(0.5), &Control::NONE, &mut rows).unwrap_err();
    let Error::StepUnstable { dt_max, .. } = e else { panic!("{e}") };
    let text = e.to_string();
    assert_eq!(text.lines().count(), 1, "{text}");
    assert!(dt_max < 0.5 && dt_max > 0.0, "{text}");
    let r = ops::simulate(&case, &request(0.99 * dt_max), &Control::NONE, &mut rows).unwrap();
    assert!(r.rows > 1);
    let e = ops::lco(&case, &LcoRequest { speed: Speed::Ratio(1.2), dt: 0.5, ..LcoRequest::default() }, &Control::NONE);
    assert!(matches!(e, Err(Error::StepUnstable { .. })), "{e:?}");
}
