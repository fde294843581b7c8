//! Harmonic balance, its stability (Hill's method) and its continuation against independent
//! results: RK4 time marching (`lco::measure`), the monodromy matrix integrated along the orbit,
//! the check values of MODEL.md §6 and the literature (Lee, Gong & Wong 1997; Eken & Kaya 2015).
//! No expected value below is an output of our own code: every assertion compares two methods
//! or one method with a published number.
//!
//! Run with `cargo test --release -p sweptwing-tests --test harmonic_balance` (add
//! `-- --nocapture` for the tables).

use num_complex::Complex64;
use std::sync::OnceLock;
use sweptwing_core::Case;
use sweptwing_core::continuation::{
    Branch, BranchOptions, Criticality, JumpOptions, Label, branch, jumps, jumps_of, stability,
};
use sweptwing_core::floquet::{
    MONODROMY_TOL, Method, Orbit, fastest_frequency, flow_monodromy, hill_exponents, is_stable, leading_real_part,
    monodromy, monodromy_exponents, multipliers, phase_mode,
};
use sweptwing_core::flutter::Speed;
use sweptwing_core::harmonic_balance::{HarmonicBalance, HarmonicSet, HbOptions, Layout, guess_from_state, solve};
use sweptwing_core::integrate::initial_state;
use sweptwing_core::lco::{Lco, LcoKind, LcoOptions, measure};
use sweptwing_core::model::{Aeroelastic, Model, idx};

/// MODEL.md §6: lee-1997 (γ_α = 80) at U/U_L = 1.5, "HB with 9 odd harmonics" (up to 9).
const MODEL_MD_HB9_AMPLITUDE_DEG: f64 = 8.1353;
/// Lee, Gong & Wong (1997) as the brief quotes them: two stable LCOs coexist roughly between these.
const LEE_BISTABLE_LITERATURE: (f64, f64) = (1.85, 2.35);
/// Eken & Kaya (2015), Fig. 3 and text: frequency jumps of the 60° wing.
const PAPER_60_DEG_JUMPS: [f64; 2] = [1.55, 1.75];
/// Relative accuracy of the RK4 LCO measurement at the default dτ = 0.05 (BENCHMARKS.md,
/// "dτ convergence": 2.5e-11 in amplitude), with margin: below it, differences are noise.
const RK4_FLOOR: f64 = 1e-9;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn swept(sweep_deg: f64) -> Case {
    let mut case = Case::eken_kaya_2015();
    case.wing.sweep_deg = sweep_deg;
    case
}

/// The model of `case` at U/U_L = `ratio`.
fn model_at(case: &Case, ratio: f64) -> Model {
    let sys = Aeroelastic::new(case).unwrap();
    let (u, flutter) = Speed::Ratio(ratio).resolve(&sys).unwrap();
    assert!(flutter.is_some());
    sys.at_speed(u).unwrap()
}

/// RK4 from `x0` (forced: a run from rest at that initial condition), default options, and the
/// requirement that it settled on a period-1 LCO.
fn rk4_lco(model: &Model, x0: &[f64; 8], tau_max: f64) -> Lco {
    let l = measure(model, x0, true, &LcoOptions { tau_max, ..LcoOptions::default() }).unwrap();
    assert!(l.kind == LcoKind::Lco && l.converged && l.period_k == 1, "RK4 did not settle on a period-1 LCO: {l:?}");
    l
}

/// RK4 from the case's own initial condition (θ(0) = 1°).
fn rk4(case: &Case, ratio: f64) -> (Model, Lco) {
    let model = model_at(case, ratio);
    let l = rk4_lco(&model, &initial_state(case), 10_000.0);
    (model, l)
}

/// Harmonic balance started from a state on the time-domain LCO (one period sampled), at the
/// RK4 frequency.
fn hb_from(model: &Model, l: &Lco, set: HarmonicSet, harmonics: usize) -> HarmonicBalance {
    let omega = l.frequency_ratio.unwrap() / model.speed_normal();
    let guess = guess_from_state(model, Layout::new(set, harmonics).unwrap(), &l.state, omega).unwrap();
    let sol = solve(model, &guess, &HbOptions::default()).unwrap();
    assert!(sol.residual < 1e-10, "{sol:?}");
    sol
}

fn amplitude_deg(sol: &HarmonicBalance) -> f64 {
    sol.extent().amplitude.to_degrees()
}

// ---------------------------------------------------------------------------------------------
// 1. lee-1997: harmonic balance against RK4 and MODEL.md.
// ---------------------------------------------------------------------------------------------

#[test]
fn nine_odd_harmonics_match_rk4_on_lee_1997() {
    let case = Case::lee_1997();
    for ratio in [1.1, 1.5, 1.8] {
        let (model, l) = rk4(&case, ratio);
        // Odd harmonics 1, 3, …, 17: nine of them.
        let sol = hb_from(&model, &l, HarmonicSet::Odd, 17);
        assert_eq!(sol.layout.terms(), 9);
        let (ea, ef) =
            (rel(amplitude_deg(&sol), l.amplitude_deg), rel(sol.frequency_ratio(), l.frequency_ratio.unwrap()));
        println!(
            "U/U_L {ratio}: RK4 {:.7}° {:.7}, HB H=17 {:.7}° {:.7}: errors {ea:.1e} {ef:.1e}",
            l.amplitude_deg,
            l.frequency_ratio.unwrap(),
            amplitude_deg(&sol),
            sol.frequency_ratio()
        );
        assert!(ea < 1e-4 && ef < 1e-4, "U/U_L {ratio}: amplitude error {ea:.2e}, frequency error {ef:.2e}");
    }
}

#[test]
fn harmonics_up_to_9_reproduce_model_md_at_1_5() {
    let (model, l) = rk4(&Case::lee_1997(), 1.5);
    let sol = hb_from(&model, &l, HarmonicSet::Odd, 9);
    let a = amplitude_deg(&sol);
    println!("HB H=9 at 1.5: {a:.6}° (MODEL.md {MODEL_MD_HB9_AMPLITUDE_DEG}°), ω/ω_α {:.6}", sol.frequency_ratio());
    assert!(rel(a, MODEL_MD_HB9_AMPLITUDE_DEG) < 1e-4, "{a}");
}

#[test]
fn one_harmonic_overestimates_the_frequency_by_5_to_7_5_percent_at_1_5() {
    let (model, l) = rk4(&Case::lee_1997(), 1.5);
    let sol = hb_from(&model, &l, HarmonicSet::Odd, 1);
    let err = sol.frequency_ratio() / l.frequency_ratio.unwrap() - 1.0;
    println!(
        "HB H=1 at 1.5: ω/ω_α {:.5} vs RK4 {:.5}: {:+.2} %",
        sol.frequency_ratio(),
        l.frequency_ratio.unwrap(),
        100.0 * err
    );
    assert!((0.05..0.075).contains(&err), "frequency error {err}");
}

#[test]
fn amplitude_error_and_truncation_estimate_fall_with_the_number_of_harmonics() {
    let case = Case::lee_1997();
    for ratio in [1.5, 1.8] {
        let (model, l) = rk4(&case, ratio);
        let rows: Vec<(usize, f64, f64)> = (1..=15)
            .step_by(2)
            .map(|h| {
                let sol = hb_from(&model, &l, HarmonicSet::Odd, h);
                (h, rel(amplitude_deg(&sol), l.amplitude_deg), sol.truncation())
            })
            .collect();
        for (h, err, trunc) in &rows {
            println!("U/U_L {ratio} H {h:2}: amplitude error {err:.3e}, truncation estimate {trunc:.3e}");
            // The estimate is conservative: the true error never exceeds it.
            assert!(err <= trunc, "U/U_L {ratio} H {h}: error {err:.2e} above the estimate {trunc:.2e}");
        }
        for w in rows.windows(2) {
            let ((h0, e0, t0), (h1, e1, t1)) = (w[0], w[1]);
            if e1 > RK4_FLOOR {
                assert!(e1 < e0, "U/U_L {ratio}: amplitude error grows from H={h0} ({e0:.2e}) to H={h1} ({e1:.2e})");
            }
            assert!(t1 < t0, "U/U_L {ratio}: truncation estimate grows from H={h0} ({t0:.2e}) to H={h1} ({t1:.2e})");
        }
        // The floor was not reached before H = 15: the monotonic check covered every step.
        assert!(rows.last().unwrap().1 > RK4_FLOOR);
    }
}

// ---------------------------------------------------------------------------------------------
// 2. The all-harmonics set: symmetric and asymmetric LCOs.
// ---------------------------------------------------------------------------------------------

#[test]
fn all_harmonics_set_reproduces_the_odd_set_on_a_symmetric_lco() {
    let (model, l) = rk4(&Case::lee_1997(), 1.5);
    let odd = hb_from(&model, &l, HarmonicSet::Odd, 9);
    let all = hb_from(&model, &l, HarmonicSet::All, 9);
    let scale = odd.fourier.cos[1][1].abs();
    let mut worst_even: f64 = 0.0;
    let mut worst_odd: f64 = 0.0;
    for d in 0..2 {
        for k in 0..=9 {
            let (ca, sa) = (all.fourier.cos[d][k], all.fourier.sin[d][k]);
            if k % 2 == 0 {
                worst_even = worst_even.max(ca.abs()).max(sa.abs());
            } else {
                worst_odd = worst_odd.max((ca - odd.fourier.cos[d][k]).abs()).max((sa - odd.fourier.sin[d][k]).abs());
            }
        }
    }
    println!(
        "all vs odd set, H = 9: even coefficients ≤ {:.1e}, odd ones differ by ≤ {:.1e} (θ₁ = {scale:.4})",
        worst_even / scale,
        worst_odd / scale
    );
    assert!(worst_even < 1e-10 * scale, "even harmonics {worst_even:.2e}");
    assert!(worst_odd < 1e-10 * scale, "odd harmonics differ by {worst_odd:.2e}");
    assert!(rel(all.omega, odd.omega) < 1e-12);
}

#[test]
fn all_harmonics_set_finds_the_asymmetric_lco_of_the_60_degree_wing() {
    let case = swept(60.0);
    let (model, l) = rk4(&case, 2.0);
    // The time-domain LCO is asymmetric (the paper's shifted equilibrium).
    assert!(l.mean_deg.abs() > 0.05 * l.amplitude_deg, "{l:?}");
    let sol = hb_from(&model, &l, HarmonicSet::All, 15);
    let e = sol.extent();
    let (a, m) = (e.amplitude.to_degrees(), e.mean.to_degrees());
    println!(
        "60°, U/U_L 2: RK4 {:.5}° mean {:.5}° ω/ω_α {:.6}; HB all H=15 {a:.5}° mean {m:.5}° ω/ω_α {:.6} (truncation {:.1e})",
        l.amplitude_deg,
        l.mean_deg,
        l.frequency_ratio.unwrap(),
        sol.frequency_ratio(),
        sol.truncation()
    );
    assert!(rel(a, l.amplitude_deg) < 1e-3, "amplitude {a} vs {}", l.amplitude_deg);
    assert!(rel(m, l.mean_deg) < 1e-3, "mean {m} vs {}", l.mean_deg);
    assert!(rel(sol.frequency_ratio(), l.frequency_ratio.unwrap()) < 1e-3);
    // The odd set cannot carry it: from the same start it finds the symmetric orbit instead,
    // with zero mean and a different amplitude.
    let sym = hb_from(&model, &l, HarmonicSet::Odd, 15);
    println!("   odd set from the same start: {:.5}° mean {:.1e}", amplitude_deg(&sym), sym.extent().mean);
    assert_eq!(sym.extent().mean, 0.0);
    assert!(rel(amplitude_deg(&sym), l.amplitude_deg) > 1e-2);
}

// ---------------------------------------------------------------------------------------------
// 3. Continuation: folds, stability, bistability, criticality.
// ---------------------------------------------------------------------------------------------

/// The lee-1997 branch, H = 21 (odd), up to 3 U_L, with stability: shared by several tests.
fn lee_branch() -> &'static Branch {
    static BRANCH: OnceLock<Branch> = OnceLock::new();
    BRANCH.get_or_init(|| {
        let o = BranchOptions { harmonics: 21, set: HarmonicSet::Odd, to: 3.0, ..BranchOptions::default() };
        branch(&Case::lee_1997(), &o).unwrap()
    })
}

/// Indices of the fold points of a branch.
fn folds(b: &Branch) -> Vec<usize> {
    b.points.iter().enumerate().filter(|(_, p)| p.label == Some(Label::Fold)).map(|(i, _)| i).collect()
}

#[test]
fn lee_1997_branch_has_two_folds_around_an_unstable_middle_part() {
    let b = lee_branch();
    let f = folds(b);
    assert_eq!(f.len(), 2, "folds at {:?}", f.iter().map(|&i| b.points[i].speed_ratio).collect::<Vec<_>>());
    let (upper, lower) = (b.points[f[0]].speed_ratio, b.points[f[1]].speed_ratio);
    println!("folds at U/U_L = {upper:.4} and {lower:.4} (literature: bistable roughly {:?})", LEE_BISTABLE_LITERATURE);
    assert!((2.30..=2.40).contains(&upper), "upper fold {upper}");
    assert!((1.80..=1.90).contains(&lower), "lower fold {lower}");
    // Along the arclength: stable up to the upper fold, unstable back down to the lower one,
    // stable again after it.
    let before_upper = &b.points[f[0] - 1];
    let after_lower = &b.points[f[1] + 1];
    assert_eq!(before_upper.stable, Some(true), "{before_upper:?}");
    assert_eq!(after_lower.stable, Some(true), "{after_lower:?}");
    assert!(before_upper.speed_ratio < upper && after_lower.speed_ratio > lower);
    let middle = &b.points[f[0] + 1..f[1]];
    assert!(middle.len() >= 5);
    for p in middle {
        assert_eq!(p.stable, Some(false), "middle branch at {}: {p:?}", p.speed_ratio);
        assert!(p.speed_ratio > lower && p.speed_ratio < upper);
    }
    // Every point between the Hopf point and the upper fold, and after the lower fold, is stable.
    for p in b.points[1..f[0]].iter().chain(&b.points[f[1] + 1..]) {
        assert_eq!(p.stable, Some(true), "{p:?}");
    }
    // At 2.2 the three LCOs are ordered in amplitude: stable (before the upper fold) < unstable
    // (middle) < stable (after the lower fold).
    let amp_at = |pts: &[sweptwing_core::continuation::BranchPoint], r: f64| -> f64 {
        let w = pts.windows(2).find(|w| (w[0].speed_ratio - r) * (w[1].speed_ratio - r) <= 0.0).unwrap();
        let s = (r - w[0].speed_ratio) / (w[1].speed_ratio - w[0].speed_ratio);
        w[0].amplitude_deg + s * (w[1].amplitude_deg - w[0].amplitude_deg)
    };
    let (a_low, a_mid, a_up) =
        (amp_at(&b.points[1..=f[0]], 2.2), amp_at(&b.points[f[0]..=f[1]], 2.2), amp_at(&b.points[f[1]..], 2.2));
    println!("at 2.2: stable {a_low:.3}°, unstable {a_mid:.3}°, stable {a_up:.3}°");
    assert!(a_low < a_mid && a_mid < a_up);
}

#[test]
fn lee_1997_branch_gives_one_bistable_range_between_its_folds() {
    let b = lee_branch();
    let f = folds(b);
    let (upper, lower) = (b.points[f[0]].speed_ratio, b.points[f[1]].speed_ratio);
    let j = jumps_of(b, 3.0);
    println!("jumps_of: {j:?}");
    assert_eq!(j.bistable.len(), 1, "{j:?}");
    let (lo, hi) = j.bistable[0];
    // The range ends at the last stable points sampled before the folds.
    assert!((lo - lower).abs() < 0.01 && (hi - upper).abs() < 0.01, "bistable {lo}..{hi}, folds {lower}, {upper}");
    assert_eq!(j.up.len(), 1);
    assert_eq!(j.down.len(), 1);
    assert!((j.up[0] - upper).abs() < 0.01 && (j.down[0] - lower).abs() < 0.01);
}

#[test]
fn lee_1997_onset_is_supercritical_as_in_the_time_domain() {
    let b = lee_branch();
    assert_eq!(b.criticality, Criticality::Supercritical);
    assert!(b.hopf_coefficient > 0.0, "{}", b.hopf_coefficient);
    // RK4 just above flutter from a small disturbance (θ(0) = 0.05°): a small LCO, whose size
    // the Hopf coefficient predicts, ρ − 1 ≈ c a².
    let case = Case::lee_1997();
    let model = model_at(&case, 1.01);
    let mut x0 = initial_state(&case);
    x0[idx::THETA] = 0.05_f64.to_radians();
    let l = rk4_lco(&model, &x0, 100_000.0);
    let predicted = (0.01 / b.hopf_coefficient).sqrt().to_degrees();
    println!(
        "U/U_L 1.01: RK4 LCO {:.4}°; Hopf coefficient {:.3} predicts {predicted:.4}°",
        l.amplitude_deg, b.hopf_coefficient
    );
    assert!(l.amplitude_deg < 2.0);
    assert!(rel(predicted, l.amplitude_deg) < 0.02, "{predicted} vs {}", l.amplitude_deg);
}

#[test]
fn plunge_hardening_makes_the_onset_subcritical_with_an_lco_below_flutter() {
    // lee-1997 with a hardening plunge spring as well (γ_ξ = 300, γ_α = 80). A stiffer plunge
    // lowers this section's flutter speed (a linear β_ξ of 1.5 instead of 1 takes U*_L from 6.285
    // to 6.065), so the plunge hardening destabilises at small amplitude: the LCOs start
    // backwards from the Hopf point, turn at a fold below U_L, and the pitch hardening then
    // stabilises them.
    let mut case = Case::lee_1997();
    case.springs.gamma_xi = 300.0;
    let o = BranchOptions { harmonics: 15, set: HarmonicSet::Odd, to: 1.3, ..BranchOptions::default() };
    let b = branch(&case, &o).unwrap();
    assert_eq!(b.criticality, Criticality::Subcritical);
    assert!(b.hopf_coefficient < 0.0, "{}", b.hopf_coefficient);
    let f = folds(&b);
    assert_eq!(f.len(), 1);
    let fold = b.points[f[0]].speed_ratio;
    assert!(fold < 1.0);
    assert!(b.points[1..f[0]].iter().all(|p| p.stable == Some(false)), "the backward part is unstable");
    assert!(b.points[f[0] + 1..].iter().all(|p| p.stable == Some(true)), "the part after the fold is stable");
    // Time domain between the fold and U_L: a small disturbance decays, a large one settles on
    // the LCO that harmonic balance finds there.
    let ratio = 0.5 * (fold + 1.0);
    let model = model_at(&case, ratio);
    let mut small = initial_state(&case);
    small[idx::THETA] = 0.5_f64.to_radians();
    let quiet = measure(&model, &small, true, &LcoOptions::default()).unwrap();
    assert_eq!(quiet.kind, LcoKind::Equilibrium, "{quiet:?}");
    let mut large = initial_state(&case);
    large[idx::THETA] = 10_f64.to_radians();
    let l = rk4_lco(&model, &large, 10_000.0);
    let sol = hb_from(&model, &l, HarmonicSet::Odd, 15);
    let ex = stability(&Aeroelastic::new(&case).unwrap(), &sol, Method::Monodromy).unwrap();
    println!(
        "γ_ξ 300: Hopf coefficient {:.2}, fold at {fold:.4}; at {ratio:.4}: θ(0) 0.5° decays, θ(0) 10° gives RK4 {:.5}° ω/ω_α {:.5}, HB {:.5}° {:.5}",
        b.hopf_coefficient,
        l.amplitude_deg,
        l.frequency_ratio.unwrap(),
        amplitude_deg(&sol),
        sol.frequency_ratio()
    );
    assert!(is_stable(&ex, 0.0));
    assert!(rel(amplitude_deg(&sol), l.amplitude_deg) < 1e-4);
    assert!(rel(sol.frequency_ratio(), l.frequency_ratio.unwrap()) < 1e-4);
}

#[test]
fn pitch_softening_makes_the_onset_subcritical_and_large_motions_grow_below_flutter() {
    // γ_α = −80: the unstable LCO branch bends back below U_L without a fold. Below U_L a
    // motion inside it decays, one outside it does not.
    let mut case = Case::lee_1997();
    case.springs.gamma_alpha = -80.0;
    let o = BranchOptions { harmonics: 9, set: HarmonicSet::Odd, to: 1.5, ..BranchOptions::default() };
    let b = branch(&case, &o).unwrap();
    assert_eq!(b.criticality, Criticality::Subcritical);
    assert!(b.hopf_coefficient < 0.0);
    assert!(folds(&b).is_empty());
    let ratio = 0.95;
    let w = b.points.windows(2).find(|w| w[1].speed_ratio <= ratio && w[0].speed_ratio > ratio).unwrap();
    let unstable_amp = 0.5 * (w[0].amplitude_deg + w[1].amplitude_deg);
    assert!(w.iter().all(|p| p.stable == Some(false)));
    let model = model_at(&case, ratio);
    let run = |theta0_deg: f64| {
        let mut x0 = initial_state(&case);
        x0[idx::THETA] = theta0_deg.to_radians();
        measure(&model, &x0, true, &LcoOptions::default()).unwrap()
    };
    let (inside, outside) = (run(0.5 * unstable_amp), run(2.0 * unstable_amp));
    println!(
        "γ_α −80 at 0.95: unstable LCO ≈ {unstable_amp:.3}°; θ(0) half of it: {:?}, twice: {:?}",
        inside.kind, outside.kind
    );
    assert_eq!(inside.kind, LcoKind::Equilibrium);
    assert_eq!(outside.kind, LcoKind::Divergent);
}

// ---------------------------------------------------------------------------------------------
// 4. Hill's method against the monodromy matrix.
// ---------------------------------------------------------------------------------------------

/// Floquet exponents (per τ) from the monodromy matrix of the flow integrated from the orbit's
/// state at phase 0 (the orbit the integration traces, not the balanced one).
fn flow_exponents(model: &Model, sol: &HarmonicBalance, steps: usize) -> [Complex64; 8] {
    let period = 2.0 * std::f64::consts::PI / sol.omega;
    let phi = flow_monodromy(model, &sol.state_at(model, 0.0), period, steps).unwrap();
    multipliers(&phi).unwrap().map(|mu| mu.ln() / period)
}

#[test]
fn hill_exponents_agree_with_the_monodromy_matrix() {
    let lee = Case::lee_1997();
    let mut cases: Vec<(String, Model, HarmonicBalance)> = Vec::new();
    // Stable symmetric LCO of lee-1997 at 1.5.
    let (model, l) = rk4(&lee, 1.5);
    cases.push(("lee-1997 1.5, H 17".into(), model, hb_from(&model, &l, HarmonicSet::Odd, 17)));
    // The unstable middle part of the lee-1997 branch, nearest 2.2. Its H = 21 orbit (truncation
    // estimate 1.7e-4) is not accurate enough for the monodromy matrix, which integrates the true
    // flow from the orbit's state: on an unstable orbit that state's error grows by e^(σT) ≈ 12
    // over the period. Re-solved at H = 25 (estimate 3e-5) the period closes ten times better.
    let b = lee_branch();
    let f = folds(b);
    let p = b.points[f[0] + 1..f[1]]
        .iter()
        .min_by(|x, y| (x.speed_ratio - 2.2).abs().total_cmp(&(y.speed_ratio - 2.2).abs()))
        .unwrap();
    let mut guess = p.solution.unwrap();
    let model = Aeroelastic::new(&lee).unwrap().at_speed_normal(guess.speed_normal).unwrap();
    guess.layout = Layout::new(HarmonicSet::Odd, 25).unwrap();
    let sol = solve(&model, &guess, &HbOptions::default()).unwrap();
    cases.push((format!("lee-1997 middle branch {:.4}, H 25", p.speed_ratio), model, sol));
    // eken-kaya-2015 at 60°, U/U_L 2: the symmetric orbit (odd set), unstable to symmetry
    // breaking, and the asymmetric one (all set), stable.
    let (model, l) = rk4(&swept(60.0), 2.0);
    cases.push(("60° 2.0 symmetric, H 15".into(), model, hb_from(&model, &l, HarmonicSet::Odd, 15)));
    cases.push(("60° 2.0 asymmetric, H 15".into(), model, hb_from(&model, &l, HarmonicSet::All, 15)));

    let mut verdicts = Vec::new();
    for (name, model, sol) in &cases {
        let n_hill = sol.layout.order() + 4;
        let hill = hill_exponents(model, sol, n_hill).unwrap();
        let mono = flow_exponents(model, sol, 8000);
        let (gh, gm) = (leading_real_part(&hill), leading_real_part(&mono));
        let (sh, sm) = (is_stable(&hill, 0.0), is_stable(&mono, 0.0));
        println!(
            "{name}: leading Re σ Hill(N={n_hill}) {gh:+.6e}, monodromy {gm:+.6e} (diff {:.1e}); phase mode {:.1e} / {:.1e}; stable {sh} / {sm}",
            (gh - gm).abs(),
            hill[phase_mode(&hill)].norm(),
            mono[phase_mode(&mono)].norm()
        );
        assert!((gh - gm).abs() < 5e-4, "{name}: {gh} vs {gm}");
        assert_eq!(sh, sm, "{name}");
        // Both see the phase mode, σ = 0, to the same accuracy.
        assert!(hill[phase_mode(&hill)].norm() < 5e-4 && mono[phase_mode(&mono)].norm() < 5e-4, "{name}");
        verdicts.push(sh);
    }
    assert_eq!(verdicts, [true, false, false, true]);
}

/// The leading nontrivial multiplier: the largest in modulus besides the one nearest 1, upper
/// member of a complex pair.
fn leading_multiplier(mults: &[Complex64; 8]) -> Complex64 {
    let one = Complex64::new(1.0, 0.0);
    let t = (0..8).min_by(|&a, &b| (mults[a] - one).norm().total_cmp(&(mults[b] - one).norm())).unwrap();
    let m = (0..8).filter(|&i| i != t).map(|i| mults[i]).max_by(|a, b| a.norm().total_cmp(&b.norm())).unwrap();
    if m.im < 0.0 { m.conj() } else { m }
}

/// The leading nontrivial multiplier's change when the steps per period are doubled from `steps`.
fn doubling_change(model: &Model, sol: &HarmonicBalance, steps: usize) -> f64 {
    let a = multipliers(&monodromy(model, sol, steps).unwrap()).unwrap();
    let b = multipliers(&monodromy(model, sol, 2 * steps).unwrap()).unwrap();
    (leading_multiplier(&b) - leading_multiplier(&a)).norm()
}

/// The default stability method, the monodromy matrix along the balanced orbit, against Hill's
/// method on the same orbit from H = 9 to 25, with its convergence criterion shown: the leading
/// nontrivial multiplier moves by less than MONODROMY_TOL (times its size where above 1) when the
/// rule's steps are doubled, and
/// the trivial multiplier is 1 within 1e-8 wherever the orbit itself is that accurate.
#[test]
fn orbit_monodromy_agrees_with_hill_and_converges_in_its_steps() {
    let cases: Vec<(String, Model, Lco, HarmonicSet)> = {
        let (lee, lee_lco) = rk4(&Case::lee_1997(), 1.5);
        let (sw, sw_lco) = rk4(&swept(60.0), 2.0);
        vec![
            ("lee-1997 1.5".into(), lee, lee_lco, HarmonicSet::Odd),
            ("60° 2.0 symmetric".into(), sw, sw_lco, HarmonicSet::Odd),
            ("60° 2.0 asymmetric".into(), sw, sw_lco, HarmonicSet::All),
        ]
    };
    for (name, model, l, set) in &cases {
        for h in [9, 13, 17, 21, 25] {
            let sol = hb_from(model, l, *set, h);
            let hill = hill_exponents(model, &sol, h + 4).unwrap();
            let m = monodromy_exponents(model, &sol).unwrap();
            let moved = doubling_change(model, &sol, m.steps);
            let (gh, gm) = (leading_real_part(&hill), leading_real_part(&m.exponents));
            println!(
                "{name}, H {h:2}: steps {:4}, doubled {moved:.1e}, |μ₀ − 1| {:.1e}, truncation {:.1e}; leading Re σ Hill {gh:+.9e} monodromy {gm:+.9e} (diff {:.1e})",
                m.steps,
                m.trivial_error,
                sol.truncation(),
                (gh - gm).abs()
            );
            let g = leading_multiplier(&m.multipliers).norm().max(1.0);
            assert!(moved < MONODROMY_TOL * g, "{name} H {h}: {moved:e} at {} steps", m.steps);
            assert_eq!(is_stable(&hill, 0.0), is_stable(&m.exponents, 0.0), "{name} H {h}");
            // Both methods see the same linear periodic system: they differ by less than 1e-8 once
            // the orbit is resolved; while the balance is truncated (H = 9) Hill's finite N
            // resolves its top harmonics differently, by a small part of the truncation.
            let agree = if sol.truncation() < 1e-5 { 1e-8 } else { 1e-2 * sol.truncation() };
            assert!((gh - gm).abs() < agree, "{name} H {h}: Hill {gh} monodromy {gm}");
            // The trivial multiplier is 1 to the orbit's accuracy (the balance's truncation),
            // and within 1e-8 once the orbit is that accurate.
            assert!(m.trivial_error < 10.0 * sol.truncation().max(1e-9), "{name} H {h}: {m:?}");
            if sol.truncation() < 1e-9 {
                assert!(m.trivial_error < 1e-8, "{name} H {h}: {m:?}");
            }
        }
    }
}

/// The step rule against the criterion along whole branches, stable and unstable orbits and a
/// branch point: at two thirds of the rule's steps, doubling them still moves the leading
/// nontrivial multiplier by less than MONODROMY_TOL (a margin of 1.5 on the rule). Points next
/// to a fold are left out: there the nontrivial multiplier meets the trivial one at 1 in a
/// Jordan block, whose eigenvalues move as the square root of any perturbation (1e-12 in Φ is
/// 1e-6 in μ), whatever the steps; the branch labels a stability change there as the fold.
#[test]
fn the_monodromy_step_rule_converges_the_multipliers_along_branches() {
    let mut orbits: Vec<(String, Model, HarmonicBalance)> = Vec::new();
    let sys = Aeroelastic::new(&Case::lee_1997()).unwrap();
    let lee = lee_branch();
    let near_fold = |b: &Branch, i: usize| {
        b.points[i.saturating_sub(3)..(i + 4).min(b.points.len())].iter().any(|q| q.label == Some(Label::Fold))
    };
    for (i, p) in lee.points.iter().enumerate().step_by(3) {
        if let Some(s) = p.solution.filter(|_| !near_fold(lee, i)) {
            orbits.push((
                format!("lee-1997 {:.3} stable {:?}", p.speed_ratio, p.stable),
                sys.at_speed_normal(s.speed_normal).unwrap(),
                s,
            ));
        }
    }
    let case = swept(60.0);
    let sys = Aeroelastic::new(&case).unwrap();
    let o = BranchOptions { harmonics: 15, set: HarmonicSet::All, to: 3.0, ..BranchOptions::default() };
    let b = branch(&case, &o).unwrap();
    for (i, p) in b.points.iter().enumerate().step_by(3) {
        if let Some(s) = p.solution.filter(|_| !near_fold(&b, i)) {
            orbits.push((
                format!("60° {:.3} stable {:?}", p.speed_ratio, p.stable),
                sys.at_speed_normal(s.speed_normal).unwrap(),
                s,
            ));
        }
    }
    let mut unstable = 0;
    for (name, model, sol) in &orbits {
        let m = monodromy_exponents(model, sol).unwrap();
        let fewer = (2 * m.steps).div_ceil(3);
        // On an unstable orbit the criterion is relative to the multiplier's size g > 1.
        let g = leading_multiplier(&m.multipliers).norm().max(1.0);
        let moved = doubling_change(model, sol, fewer);
        println!(
            "{name}: steps {} (ω_max T {:.1}), |μ| {g:.3}; doubled from {fewer}: {moved:.1e}",
            m.steps,
            fastest_frequency(model, sol) * sol.period()
        );
        assert!(moved < MONODROMY_TOL * g, "{name}: {moved:e}");
        unstable += usize::from(!is_stable(&m.exponents, 0.0));
    }
    assert!(unstable >= 3, "the unstable middle branch of lee-1997 is covered");
}

/// The variational right-hand side is the Jacobian times the perturbation, at a deflected state.
#[test]
fn variational_rhs_is_the_jacobian_times_the_perturbation() {
    for case in [Case::lee_1997(), swept(60.0)] {
        let model = model_at(&case, 1.7);
        let x = [0.03, -0.01, 0.2, 0.05, 0.1, -0.2, 0.01, 0.02];
        let y = [0.3, -1.2, 0.7, 0.4, -0.5, 0.9, -0.8, 0.6];
        let got = model.variational_rhs(&y, &model.spring_tangent(&x));
        let want = model.jacobian(&x) * nalgebra::SVector::<f64, 8>::from(y);
        for i in 0..8 {
            assert!((got[i] - want[i]).abs() <= 1e-14 * (1.0 + want[i].abs()), "{i}: {} vs {}", got[i], want[i]);
        }
    }
}

/// The monodromy integrator's order, on the linear system (A = J, Φ(T) = e^(JT) from the matrix
/// exponential): halving the step divides the error by about 2^4 with RK4 and 2^6 with RK6.
#[test]
fn monodromy_integrators_have_their_order() {
    use sweptwing_core::floquet::{RK4, RK6, monodromy_with};
    struct Rest(f64);
    impl Orbit for Rest {
        fn period(&self) -> f64 {
            self.0
        }
        fn state(&self, _tau: f64) -> [f64; 8] {
            [0.0; 8]
        }
    }
    let model = model_at(&Case::lee_1997(), 1.5);
    let orbit = Rest(80.0);
    let exact = (model.linear_matrix() * orbit.0).exp();
    let error4 = |s| (monodromy_with(&model, &orbit, s, &RK4).unwrap() - exact).abs().max();
    let error6 = |s| (monodromy_with(&model, &orbit, s, &RK6).unwrap() - exact).abs().max();
    let (o4, o6) = ((error4(128) / error4(256)).log2(), (error6(64) / error6(128)).log2());
    println!("observed order: RK4 {o4:.2}, RK6 {o6:.2}");
    assert!((3.8..4.3).contains(&o4), "{o4}");
    assert!((5.7..6.4).contains(&o6), "{o6}");
}

/// An orbit whose Jacobian switches (here: a smooth orbit with invented switching times) is
/// integrated piece by piece; on a smooth orbit the pieces must give the same multipliers.
#[test]
fn monodromy_split_at_switching_times_gives_the_same_multipliers() {
    struct Switched<'a>(&'a HarmonicBalance);
    impl Orbit for Switched<'_> {
        fn period(&self) -> f64 {
            self.0.period()
        }
        fn state(&self, tau: f64) -> [f64; 8] {
            self.0.state(tau)
        }
        fn switches(&self, out: &mut [f64; sweptwing_core::floquet::MAX_SWITCHES]) -> usize {
            let t = self.period();
            for (o, f) in out.iter_mut().zip([0.1, 0.37, 0.5, 0.93]) {
                *o = f * t;
            }
            4
        }
    }
    let (model, l) = rk4(&Case::lee_1997(), 1.5);
    let sol = hb_from(&model, &l, HarmonicSet::Odd, 13);
    let whole = monodromy_exponents(&model, &sol).unwrap();
    let split = monodromy_exponents(&model, &Switched(&sol)).unwrap();
    let moved = (leading_multiplier(&split.multipliers) - leading_multiplier(&whole.multipliers)).norm();
    println!("whole and split in 5 pieces: {} steps; leading multipliers differ by {moved:.1e}", whole.steps);
    assert!(moved < 2.0 * MONODROMY_TOL, "{moved}");
}

/// The stability labels along a branch do not depend on the method: the lee-1997 branch (folds)
/// and the 60° wing's (a branch point), point by point, with Hill's method and the monodromy
/// matrix.
#[test]
fn branch_stability_and_labels_are_the_same_with_hill_and_monodromy() {
    for (name, case, set) in [("lee-1997", Case::lee_1997(), HarmonicSet::Odd), ("60°", swept(60.0), HarmonicSet::All)]
    {
        let o = BranchOptions { harmonics: 9, set, to: 2.5, ..BranchOptions::default() };
        let mono = branch(&case, &BranchOptions { floquet: Method::Monodromy, ..o }).unwrap();
        let hill = branch(&case, &BranchOptions { floquet: Method::Hill, ..o }).unwrap();
        assert_eq!(mono.points.len(), hill.points.len());
        let mut worst: f64 = 0.0;
        for (a, b) in mono.points.iter().zip(&hill.points) {
            assert_eq!((a.stable, a.label), (b.stable, b.label), "{name} at {}", a.speed_ratio);
            if let (Some(x), Some(y)) = (a.leading_exponent, b.leading_exponent) {
                worst = worst.max((x - y).abs());
            }
        }
        let labels: Vec<_> = mono.points.iter().filter_map(|p| p.label.map(|l| (l.as_str(), p.speed_ratio))).collect();
        println!(
            "{name}: {} points, labels {labels:?}, leading exponents differ by at most {worst:.1e}",
            mono.points.len()
        );
        assert!(labels.len() >= 2, "{name}: {labels:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// 5. Eken & Kaya 2015, Fig. 3: HB against RK4 over sweep and speed.
// ---------------------------------------------------------------------------------------------

#[test]
fn fig3_harmonic_balance_matches_rk4() {
    let mut checked = 0;
    let mut skipped = Vec::new();
    println!(
        "  Λ   U/U_L | RK4 amp°   mean°     ω/ω_α   | HB(all, H 9) amp°  mean°     ω/ω_α   | Δamp     Δω       trunc"
    );
    for sweep in [0.0, 30.0, 45.0, 60.0] {
        let case = swept(sweep);
        for ratio in [1.02, 1.2, 1.4, 1.6, 1.8, 2.0] {
            let (model, l) = rk4(&case, ratio);
            let sol = hb_from(&model, &l, HarmonicSet::All, 9);
            let e = sol.extent();
            let (a, m, f) = (e.amplitude.to_degrees(), e.mean.to_degrees(), sol.frequency_ratio());
            let (da, df, tr) = (rel(a, l.amplitude_deg), rel(f, l.frequency_ratio.unwrap()), sol.truncation());
            let verdict = if tr < 1e-3 { "checked" } else { "skipped: truncation estimate ≥ 1e-3" };
            println!(
                "{sweep:4} {ratio:5}  | {:8.4} {:8.4} {:9.6} | {a:8.4}          {m:8.4} {f:9.6} | {da:.1e}  {df:.1e}  {tr:.1e} {verdict}",
                l.amplitude_deg,
                l.mean_deg,
                l.frequency_ratio.unwrap()
            );
            if tr < 1e-3 {
                assert!(df < 1e-3, "Λ {sweep} U/U_L {ratio}: frequency error {df}");
                assert!(da < 5e-3, "Λ {sweep} U/U_L {ratio}: amplitude error {da}");
                checked += 1;
            } else {
                skipped.push((sweep, ratio));
            }
        }
    }
    println!("{checked} points checked, skipped (truncation): {skipped:?}");
    // Most of the figure is resolved by nine harmonics; the skips are the large asymmetric LCOs.
    assert!(checked >= 20, "{checked}");
}

// ---------------------------------------------------------------------------------------------
// 6. Jumps: the 60° wing and lee-1997.
// ---------------------------------------------------------------------------------------------

#[test]
fn jumps_of_the_60_degree_wing_find_one_branch_point_and_no_bistable_range() {
    let o = JumpOptions {
        branch: BranchOptions { harmonics: 9, set: HarmonicSet::All, to: 2.0, ..BranchOptions::default() },
        ..JumpOptions::default()
    };
    let j = jumps(&swept(60.0), &o).unwrap();
    println!("branch: {:?}; bifurcations {:?}; time domain up {:?} down {:?}", j.branch, j.bifurcations, j.up, j.down);
    assert!(j.branch.bistable.is_empty(), "{:?}", j.branch.bistable);
    assert_eq!(j.bifurcations.len(), 1, "{:?}", j.bifurcations);
    let (label, at) = j.bifurcations[0];
    assert_eq!(label, Label::BranchPoint);
    assert!((1.6..=1.8).contains(&at), "{at}");
    // Onset of the mean offset in the time-domain sweeps: the first speed from which on every
    // LCO has |mean| above 1 % of its amplitude (raising the speed), and the last one before it
    // falls below (lowering it).
    let asym = |p: &sweptwing_core::sweep::SweepPoint| p.lco.mean_deg.abs() > 0.01 * p.lco.amplitude_deg;
    let up_onset = j.up_sweep.iter().rposition(|p| !asym(p)).map(|i| j.up_sweep[i + 1].speed_ratio).unwrap();
    let down_onset = j.down_sweep.iter().position(|p| !asym(p)).map(|i| j.down_sweep[i - 1].speed_ratio).unwrap();
    for p in j.up_sweep.iter().filter(|p| (p.speed_ratio - at).abs() < 0.06) {
        println!(
            "   up {:.2}: amplitude {:.4}° mean {:+.4}° ω/ω_α {:.5}",
            p.speed_ratio,
            p.lco.amplitude_deg,
            p.lco.mean_deg,
            p.lco.frequency_ratio.unwrap_or(f64::NAN)
        );
    }
    println!(
        "branch point {at:.4}; mean appears at {up_onset:.2} (up) and vanishes below {down_onset:.2} (down); paper's frequency jumps {PAPER_60_DEG_JUMPS:?}"
    );
    assert!((up_onset - at).abs() <= 0.05, "up onset {up_onset} vs branch point {at}");
    assert!((down_onset - at).abs() <= 0.05, "down onset {down_onset} vs branch point {at}");
    // The two sweeps differ by a step or two (1.70 up, 1.68 down at H = 9): the runs near the
    // bifurcation end at τ = 10 000 before the slow symmetry-breaking mode has settled, and a
    // stable asymmetric LCO exists a little below the branch point (next test).
}

#[test]
fn the_60_degree_pitchfork_is_slightly_subcritical() {
    // Just below the branch point (≈ 1.6847 at H = 15) both the symmetric LCO and an asymmetric
    // one are stable: the symmetry-breaking pitchfork is subcritical, with a bistable window of a
    // few thousandths in U/U_L that the symmetric branch's continuation cannot see (it does not
    // switch onto the bifurcating branch) and a 0.01-step sweep does not resolve.
    let case = swept(60.0);
    let ratio = 1.683;
    let model = model_at(&case, ratio);
    // Asymmetric: RK4 from the asymmetric LCO at 1.70 keeps its mean offset at 1.683.
    let (_, above) = rk4(&case, 1.70);
    assert!(above.mean_deg.abs() > 1.0, "{above:?}");
    let l = measure(&model, &above.state, false, &LcoOptions { tau_max: 100_000.0, ..LcoOptions::default() }).unwrap();
    assert!(l.kind == LcoKind::Lco && l.converged, "{l:?}");
    let asym = hb_from(&model, &l, HarmonicSet::All, 15);
    // Symmetric: the odd-set orbit at the same speed.
    let from_rest = measure(&model, &initial_state(&case), true, &LcoOptions::default()).unwrap();
    let omega = from_rest.frequency_ratio.unwrap() / model.speed_normal();
    let guess = guess_from_state(&model, Layout::new(HarmonicSet::Odd, 15).unwrap(), &from_rest.state, omega).unwrap();
    let sym = solve(&model, &guess, &HbOptions::default()).unwrap();
    println!(
        "60° at {ratio}: RK4 from the 1.70 LCO: {:.5}° mean {:+.5}°; HB all H=15 {:.5}° mean {:+.5}°; symmetric HB {:.5}°",
        l.amplitude_deg,
        l.mean_deg,
        amplitude_deg(&asym),
        asym.extent().mean.to_degrees(),
        amplitude_deg(&sym)
    );
    assert!(l.mean_deg.abs() > 1.0, "the run lost its offset: {l:?}");
    assert!(
        rel(amplitude_deg(&asym), l.amplitude_deg) < 1e-3 && rel(asym.extent().mean.to_degrees(), l.mean_deg) < 1e-3
    );
    for (name, sol) in [("asymmetric", &asym), ("symmetric", &sym)] {
        let hill = hill_exponents(&model, sol, sol.layout.order() + 4).unwrap();
        let mono = flow_exponents(&model, sol, 8000);
        let (gh, gm) = (leading_real_part(&hill), leading_real_part(&mono));
        println!("   {name}: leading Re σ Hill {gh:+.4e}, monodromy {gm:+.4e}");
        assert!(gh < 0.0 && gm < 0.0, "{name} orbit not stable: {gh} {gm}");
        assert!((gh - gm).abs() < 0.1 * gh.abs(), "{name}: {gh} vs {gm}");
    }
}

#[test]
fn lee_1997_time_domain_jumps_sit_at_the_folds() {
    let b = lee_branch();
    let f = folds(b);
    let (upper, lower) = (b.points[f[0]].speed_ratio, b.points[f[1]].speed_ratio);
    // The branch is already continued with stability above; the sweeps are what is checked here.
    let o = JumpOptions {
        branch: BranchOptions {
            harmonics: 21,
            set: HarmonicSet::Odd,
            to: 3.0,
            stability: false,
            ..BranchOptions::default()
        },
        step: 0.01,
        ..JumpOptions::default()
    };
    let j = jumps(&Case::lee_1997(), &o).unwrap();
    println!("lee-1997 sweeps: up jumps {:?}, down jumps {:?}; folds {upper:.4} {lower:.4}", j.up, j.down);
    assert_eq!(j.up.len(), 1, "{:?}", j.up);
    assert_eq!(j.down.len(), 1, "{:?}", j.down);
    assert!((j.up[0] - upper).abs() < 0.02, "up jump {} vs fold {upper}", j.up[0]);
    assert!((j.down[0] - lower).abs() < 0.02, "down jump {} vs fold {lower}", j.down[0]);
}

// ---------------------------------------------------------------------------------------------
// 7. Limits: settings that used to loop or allocate without bound.
// ---------------------------------------------------------------------------------------------

#[test]
fn a_linear_case_has_no_branch_and_says_so() {
    // Linear springs: at U_L the amplitude is unbounded; the continuation used to climb the
    // vertical "branch" at ρ = 1 up to the point limit (thousands of degrees).
    let mut case = Case::lee_1997();
    case.springs.gamma_alpha = 0.0;
    case.springs.gamma_xi = 0.0;
    let e = branch(&case, &BranchOptions::default()).unwrap_err();
    assert!(matches!(e, sweptwing_core::Error::NoHopf { what } if what.contains("linear")), "{e}");
    let e = jumps(&case, &JumpOptions::default()).unwrap_err();
    assert!(matches!(e, sweptwing_core::Error::NoHopf { .. }), "{e}");
    // One cubic spring is enough for a branch.
    case.springs.gamma_xi = 300.0;
    let o = BranchOptions { harmonics: 3, max_points: 5, stability: false, ..BranchOptions::default() };
    assert!(branch(&case, &o).is_ok());
}

#[test]
fn branch_settings_that_would_not_end_are_refused() {
    use sweptwing_core::Error;
    let case = Case::lee_1997();
    let d = BranchOptions::default();
    let bad: [(&str, BranchOptions); 9] = [
        ("min_step", BranchOptions { min_step: 0.0, ..d }),
        ("step", BranchOptions { step: f64::NAN, ..d }),
        ("step", BranchOptions { step: 1.0, ..d }),
        ("max_step", BranchOptions { max_step: f64::INFINITY, ..d }),
        ("start_amplitude", BranchOptions { start_amplitude: 0.0, ..d }),
        ("start_amplitude", BranchOptions { start_amplitude: 10.0, ..d }),
        ("to", BranchOptions { to: f64::NAN, ..d }),
        ("to", BranchOptions { to: 1e6, ..d }),
        ("max_points", BranchOptions { max_points: 2, ..d }),
    ];
    for (name, o) in bad {
        match branch(&case, &o) {
            Err(Error::InvalidArgument { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{name}: {other:?}"),
        }
    }
    let o = BranchOptions { max_points: usize::MAX, ..d };
    assert!(matches!(branch(&case, &o), Err(Error::Cap { what: "points", .. })));
}

#[test]
fn stopped_branches_jumps_and_vg_return_interrupted() {
    use std::sync::atomic::AtomicBool;
    use sweptwing_core::Control;
    let stop = AtomicBool::new(true);
    let r = sweptwing_core::continuation::branch_with(
        &Case::lee_1997(),
        &BranchOptions::default(),
        &Control::stop_on(&stop),
    );
    assert_eq!(r.unwrap_err(), sweptwing_core::Error::Interrupted);
    let r =
        sweptwing_core::continuation::jumps_with(&Case::lee_1997(), &JumpOptions::default(), &Control::stop_on(&stop));
    assert_eq!(r.unwrap_err(), sweptwing_core::Error::Interrupted);
    let r = sweptwing_core::flutter::vg_tracked(&Case::lee_1997(), &[1.0, 2.0], &Control::stop_on(&stop));
    assert_eq!(r.unwrap_err(), sweptwing_core::Error::Interrupted);
}

#[test]
fn jump_sweeps_too_large_to_run_are_refused_before_they_start() {
    use sweptwing_core::Error;
    use sweptwing_core::sweep::{MAX_SWEEP_POINTS, MAX_SWEEP_STEPS};
    let case = Case::lee_1997();
    let with = |to: f64, step: f64| JumpOptions {
        branch: BranchOptions { to, ..BranchOptions::default() },
        step,
        ..JumpOptions::default()
    };
    // 0.18/1e-9 = 1.8e8 speeds (26 GB of sweep points) and 1e6/0.01 = 1e8: the point cap.
    for (to, step, want) in [(1.2, 1e-9, 0.18 / 1e-9), (1e6, 0.01, (1e6 - 1.02) / 0.01)] {
        match jumps(&case, &with(to, step)) {
            Err(Error::Cap { what, requested, cap, how }) => {
                assert_eq!((what, cap, how), ("points", MAX_SWEEP_POINTS as f64, "raise --step or lower --to"));
                assert!((requested / want - 1.0).abs() < 1e-6, "{requested} vs {want}");
            }
            other => panic!("to {to}, step {step}: {other:?}"),
        }
    }
    assert_eq!(MAX_SWEEP_POINTS, 1_000_000);
    // 2e5 speeds pass the point cap but two sweeps of runs up to τ = 10⁴ would take ~7e10 steps.
    match jumps(&case, &with(1.2, 1e-6)) {
        Err(Error::Cap { what: "time steps", requested, cap, .. }) => {
            assert_eq!(cap, MAX_SWEEP_STEPS);
            assert!(requested > MAX_SWEEP_STEPS);
        }
        other => panic!("{other:?}"),
    }
    // Under both caps but beyond where the model means anything.
    assert!(matches!(jumps(&case, &with(150.0, 1.0)), Err(Error::InvalidArgument { name: "to", .. })));
    for step in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        assert!(matches!(jumps(&case, &with(3.0, step)), Err(Error::InvalidArgument { name: "step", .. })), "{step}");
    }
    for to in [1.0, 0.5, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(matches!(jumps(&case, &with(to, 0.01)), Err(Error::InvalidArgument { name: "to", .. })), "{to}");
    }
}

#[test]
fn harmonic_balance_far_above_flutter_says_it_fell_onto_the_equilibrium() {
    // At 1000 U_L the time domain diverges, Newton starts from the flutter mode at 0.1 rad and
    // halves the motion step after step; it used to "converge" on a 2e-9° orbit (the
    // equilibrium, with a positive Floquet exponent).
    use sweptwing_core::Error;
    use sweptwing_core::harmonic_balance::{
        EQUILIBRIUM_FRACTION, FELL_ONTO_EQUILIBRIUM, MODE_START_AMPLITUDE, solve_at,
    };
    let sys = Aeroelastic::new(&Case::eken_kaya_2015()).unwrap();
    let f = sweptwing_core::flutter::flutter_of(&sys, &Default::default()).unwrap();
    for h in [1, 9] {
        let layout = Layout::new(HarmonicSet::Odd, h).unwrap();
        match solve_at(&sys, 1000.0 * f.speed, layout, Some(&f), &HbOptions::default()) {
            Err(Error::NoConvergence { what, .. }) => assert_eq!(what, FELL_ONTO_EQUILIBRIUM),
            other => panic!("H = {h}: {other:?}"),
        }
        // Where there is an orbit, solve_at still finds it, far above the threshold.
        let sol = solve_at(&sys, 1.5 * f.speed, layout, Some(&f), &HbOptions::default()).unwrap();
        assert!(sol.extent().amplitude > 1e3 * EQUILIBRIUM_FRACTION * MODE_START_AMPLITUDE);
    }
}
