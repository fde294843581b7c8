//! Harmonic balance, Floquet stability and continuation for piecewise-linear (freeplay)
//! springs, against independent results: the describing function (a closed form, and the
//! linear flutter solver with the equivalent stiffness), small-step RK4 time marching, and a
//! finite-difference monodromy matrix of a time integration that locates the switches.
//!
//! Run with `cargo test --release -p sweptwing-tests --test freeplay -- --nocapture`.

use sweptwing_core::Case;
use sweptwing_core::flutter::{FlutterOptions, Speed, flutter_of};
use sweptwing_core::harmonic_balance::{
    HarmonicBalance, HarmonicSet, HbOptions, Layout, PITCH, guess_from_mode, guess_from_state, solve,
};
use sweptwing_core::lco::{Lco, LcoKind, LcoOptions, measure};
use sweptwing_core::harmonic_balance::PLUNGE;
use sweptwing_core::model::{Aeroelastic, Model};

/// The speed ratio and frequency ratio of the first-harmonic (describing-function) freeplay LCO
/// with A/(δ/2) = 2.033091, where the equivalent stiffness is 0.4 β_α (the acceptance values of
/// issue 12).
const DF_SPEED_RATIO: f64 = 0.5719562;
const DF_AMPLITUDE_OVER_HALF_GAP: f64 = 2.033091;
const DF_FREQUENCY_RATIO: f64 = 0.3653424;
/// Small RK4 step for the time-domain references while the RK4 does not locate the switches:
/// its error at a kink is O(dτ²) per crossing.
const SMALL_DT: f64 = 0.005;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Half the gap of lee-1997-freeplay, radians.
fn half_gap() -> f64 {
    (0.5 * sweptwing_core::case::FREEPLAY_GAP_DEG).to_radians()
}

fn model_at(case: &Case, ratio: f64) -> Model {
    let sys = Aeroelastic::new(case).unwrap();
    let (u, _) = Speed::Ratio(ratio).resolve(&sys).unwrap();
    sys.at_speed(u).unwrap()
}

/// Small-step RK4 from the case's initial condition, required to settle on a period-1 LCO.
fn rk4_lco(case: &Case, ratio: f64) -> (Model, Lco) {
    let model = model_at(case, ratio);
    let x0 = sweptwing_core::integrate::initial_state(case);
    let o = LcoOptions { dt: SMALL_DT, tau_max: 20_000.0, ..LcoOptions::default() };
    let l = measure(&model, &x0, true, &o).unwrap();
    assert!(l.kind == LcoKind::Lco && l.converged && l.period_k == 1, "RK4 at {ratio}: {l:?}");
    (model, l)
}

fn hb_from(model: &Model, l: &Lco, set: HarmonicSet, h: usize) -> HarmonicBalance {
    let layout = Layout::new(set, h).unwrap();
    let w = l.frequency_ratio.unwrap() / model.speed_normal();
    let guess = guess_from_state(model, layout, &l.state, w).unwrap();
    solve(model, &guess, &HbOptions::default()).unwrap()
}

/// Issue 12 acceptance: the first-harmonic balance (H = 1) at U/U_L = 0.5719562 is the
/// describing-function LCO, A/(δ/2) = 2.033091 and ω/ω_α = 0.3653424, and independently the
/// linear system with the equivalent stiffness 0.4 β_α flutters there at that frequency, and
/// the describing function is 0.4 at that amplitude.
#[test]
fn first_harmonic_balance_is_the_describing_function() {
    let case = Case::lee_1997_freeplay();
    // The independent linear computation: β_α = 0.4, no gap.
    let mut linear = Case::lee_1997();
    linear.springs.gamma_alpha = 0.0;
    let outer = flutter_of(&Aeroelastic::new(&linear).unwrap(), &FlutterOptions::default()).unwrap();
    linear.springs.beta_alpha = 0.4;
    let soft = flutter_of(&Aeroelastic::new(&linear).unwrap(), &FlutterOptions::default()).unwrap();
    let (ratio, freq) = (soft.speed / outer.speed, soft.frequency_ratio);
    println!("β_α = 0.4: U_F/U_L = {ratio:.7}, ω/ω_α = {freq:.7}");
    assert!(rel(ratio, DF_SPEED_RATIO) < 1e-6, "{ratio}");
    assert!(rel(freq, DF_FREQUENCY_RATIO) < 1e-6, "{freq}");
    let law = Aeroelastic::new(&case).unwrap().at_speed(1.0).unwrap().laws()[1];
    let k = law.describing_stiffness(DF_AMPLITUDE_OVER_HALF_GAP * half_gap()).unwrap();
    println!("describing stiffness at A/(δ/2) = {DF_AMPLITUDE_OVER_HALF_GAP}: {k:.7}");
    assert!((k - 0.4).abs() < 1e-6, "{k}");

    // The balance, from the β = 0.4 flutter mode at the describing-function amplitude (with one
    // harmonic the odd set has another solution, the smaller-amplitude branch; this start is
    // in the basin of the one the describing function names).
    let model = model_at(&case, DF_SPEED_RATIO);
    let layout = Layout::new(HarmonicSet::Odd, 1).unwrap();
    let w = DF_FREQUENCY_RATIO / model.speed_normal();
    let guess = guess_from_mode(layout, model.speed_normal(), w, soft.eigenvector[0], 2.0 * half_gap());
    let sol = solve(&model, &guess, &HbOptions::default()).unwrap();
    let a = sol.fourier.cos[PITCH][1] / half_gap();
    println!("H = 1 balance: A/(δ/2) = {a:.7}, ω/ω_α = {:.7}", sol.frequency_ratio());
    assert!(rel(a, DF_AMPLITUDE_OVER_HALF_GAP) < 1e-4, "{a}");
    assert!(rel(sol.frequency_ratio(), DF_FREQUENCY_RATIO) < 1e-4, "{}", sol.frequency_ratio());
}

/// Issue 12: the balance with H = 15 (odd harmonics; and all of them, whose even ones vanish:
/// the freeplay LCO of a centred gap is symmetric) against small-step RK4 at 0.75, 0.80 and
/// 0.85 U_L: amplitude and frequency within 1e-3.
#[test]
fn balance_matches_small_step_rk4() {
    let case = Case::lee_1997_freeplay();
    println!("U/U_L | RK4 A/(δ/2)  ω/ω_α     | HB15 A/(δ/2)  ω/ω_α     | Δamp     Δω       | even/odd   trunc");
    for ratio in [0.75, 0.80, 0.85] {
        let (model, l) = rk4_lco(&case, ratio);
        let odd = hb_from(&model, &l, HarmonicSet::Odd, 15);
        let all = hb_from(&model, &l, HarmonicSet::All, 15);
        let (a_td, w_td) = (l.amplitude_deg.to_radians() / half_gap(), l.frequency_ratio.unwrap());
        let a_hb = odd.extent().amplitude / half_gap();
        let (da, dw) = (rel(a_hb, a_td), rel(odd.frequency_ratio(), w_td));
        // The even harmonics of the all-harmonic balance against its odd ones.
        let (mut even, mut oddsum) = (0.0f64, 0.0f64);
        for d in [PLUNGE, PITCH] {
            for k in 0..=15 {
                let c = all.fourier.cos[d][k].hypot(all.fourier.sin[d][k]);
                if k % 2 == 0 {
                    even = even.max(c);
                } else {
                    oddsum = oddsum.max(c);
                }
            }
        }
        println!(
            "{ratio:.2}  | {a_td:.7}  {w_td:.7} | {a_hb:.7}    {:.7} | {da:.1e}  {dw:.1e}  | {:.1e}    {:.1e}",
            odd.frequency_ratio(),
            even / oddsum,
            odd.truncation()
        );
        assert!(da < 1e-3 && dw < 1e-3, "at {ratio}: {da} {dw}");
        assert!(even < 1e-9 * oddsum, "asymmetric at {ratio}: {even}");
        assert!(rel(all.extent().amplitude, odd.extent().amplitude) < 1e-9);
    }
}

/// Issue 12: convergence in H at 0.8 U_L: the change of amplitude and frequency from one H to
/// the next falls, and the truncation estimate with it.
#[test]
fn balance_converges_in_the_harmonics() {
    let case = Case::lee_1997_freeplay();
    let (model, l) = rk4_lco(&case, 0.8);
    let mut prev: Option<(f64, f64)> = None;
    let mut changes = Vec::new();
    let mut truncations = Vec::new();
    println!("  H | A/(δ/2)        ω/ω_α          | ΔA         Δω         | truncation");
    for h in [5, 9, 15, 21, 25] {
        let sol = hb_from(&model, &l, HarmonicSet::Odd, h);
        let (a, w) = (sol.extent().amplitude / half_gap(), sol.frequency_ratio());
        let change = prev.map(|(pa, pw)| (rel(a, pa), rel(w, pw)));
        println!(
            " {h:2} | {a:.12} {w:.12} | {:9.2e}  {:9.2e}  | {:.2e}",
            change.map_or(f64::NAN, |c| c.0),
            change.map_or(f64::NAN, |c| c.1),
            sol.truncation()
        );
        if let Some(c) = change {
            changes.push(c);
        }
        truncations.push(sol.truncation());
        prev = Some((a, w));
    }
    // The frequency converges monotonically; the amplitude (a peak of the series, whose error
    // changes sign from one H to the next) within a falling envelope: every change below the
    // first, the last two below 1e-5. The truncation estimate falls at every step.
    for pair in changes.windows(2) {
        assert!(pair[1].1 < pair[0].1, "the frequency change does not fall with H: {changes:?}");
    }
    assert!(changes[1..].iter().all(|c| c.0 < changes[0].0), "{changes:?}");
    assert!(changes[2..].iter().all(|c| c.0 < 1e-5), "{changes:?}");
    for pair in truncations.windows(2) {
        assert!(pair[1] < pair[0], "truncation does not fall: {truncations:?}");
    }
}

/// Issue 12: homogeneity. With M₀ = 0 and a centred gap, the equations are invariant under
/// x → c x, δ → c δ: the LCO with δ = 0.1° is the one with δ = 1° scaled by 1/10.
#[test]
fn balance_amplitude_scales_with_the_gap() {
    let mut amplitudes = Vec::new();
    for width in [1.0, 0.1] {
        let mut case = Case::lee_1997_freeplay();
        case.springs.pitch = sweptwing_core::case::SpringLaw::freeplay(width);
        case.initial.alpha_deg = 4.0 * width;
        let (model, l) = rk4_lco(&case, 0.8);
        let sol = hb_from(&model, &l, HarmonicSet::Odd, 15);
        amplitudes.push((sol.extent().amplitude, sol.frequency_ratio()));
    }
    let ratio = amplitudes[0].0 / amplitudes[1].0;
    println!("δ = 1° vs 0.1°: amplitude ratio {ratio:.12}, ω/ω_α {} vs {}", amplitudes[0].1, amplitudes[1].1);
    assert!(rel(ratio, 10.0) < 1e-6, "{ratio}");
    assert!(rel(amplitudes[0].1, amplitudes[1].1) < 1e-9);
}
