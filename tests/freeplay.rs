//! Harmonic balance, Floquet stability and continuation for piecewise-linear (freeplay)
//! springs, against independent results: the describing function (a closed form, and the
//! linear flutter solver with the equivalent stiffness), small-step RK4 time marching, and a
//! finite-difference monodromy matrix of a time integration that locates the switches.
//!
//! Run with `cargo test --release -p sweptwing-tests --test freeplay -- --nocapture`.

use sweptwing_core::Case;
use sweptwing_core::flutter::{FlutterOptions, Speed, flutter_of};
use sweptwing_core::harmonic_balance::PLUNGE;
use sweptwing_core::harmonic_balance::{
    HarmonicBalance, HarmonicSet, HbOptions, Layout, PITCH, guess_from_mode, guess_from_state, solve,
};
use sweptwing_core::lco::{Lco, LcoKind, LcoOptions, measure};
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

/// One RK4 step of length `h` in the smooth extension of the field of `regions`.
fn rk4_in(model: &Model, x: &[f64; 8], h: f64, regions: [u8; 2]) -> [f64; 8] {
    let f = |y: &[f64; 8]| model.rhs_in(y, [0.0; 2], regions);
    let add = |y: &[f64; 8], k: &[f64; 8], s: f64| -> [f64; 8] { core::array::from_fn(|i| y[i] + s * k[i]) };
    let k1 = f(x);
    let k2 = f(&add(x, &k1, 0.5 * h));
    let k3 = f(&add(x, &k2, 0.5 * h));
    let k4 = f(&add(x, &k3, h));
    core::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]))
}

/// The nodes (τ, X) of a time integration.
type Nodes = Vec<(f64, [f64; 8])>;

/// The unforced flow over `t_end` by RK4 with steps of at most `h` that locates the switches:
/// a step that ends in other regions is shortened, by bisection on its length, to end at the
/// crossing, where the regions switch (the test's own event location, independent of the
/// library's integrators). Returns the end state; `record` receives every node (τ, X) and the
/// switching times.
fn located_flow_recorded(
    model: &Model,
    x0: &[f64; 8],
    t_end: f64,
    h: f64,
    mut record: Option<(&mut Nodes, &mut Vec<f64>)>,
) -> [f64; 8] {
    let (mut x, mut t) = (*x0, 0.0);
    let mut reg = model.regions(&x);
    if let Some((nodes, _)) = record.as_mut() {
        nodes.push((t, x));
    }
    while t < t_end {
        let dt = h.min(t_end - t);
        let y = rk4_in(model, &x, dt, reg);
        if model.regions(&y) == reg {
            (x, t) = (y, t + dt);
            if let Some((nodes, _)) = record.as_mut() {
                nodes.push((t, x));
            }
            continue;
        }
        let (mut lo, mut hi) = (0.0, dt);
        for _ in 0..64 {
            let mid = 0.5 * (lo + hi);
            if model.regions(&rk4_in(model, &x, mid, reg)) == reg {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        x = rk4_in(model, &x, hi, reg);
        t += hi;
        reg = model.regions(&x);
        if let Some((nodes, events)) = record.as_mut() {
            nodes.push((t, x));
            events.push(t);
        }
    }
    x
}

fn located_flow(model: &Model, x0: &[f64; 8], t_end: f64, h: f64) -> [f64; 8] {
    located_flow_recorded(model, x0, t_end, h, None)
}

/// A time-domain periodic orbit as the monodromy integration sees it: its nodes, interpolated
/// by cubic Hermite on (ξ, ξ′) and (θ, θ′) (no node interval straddles a switch), and its
/// located switching times.
struct TableOrbit {
    nodes: Nodes,
    events: Vec<f64>,
    period: f64,
}

impl sweptwing_core::floquet::Orbit for TableOrbit {
    fn period(&self) -> f64 {
        self.period
    }
    fn state(&self, tau: f64) -> [f64; 8] {
        let i = self.nodes.partition_point(|n| n.0 <= tau).clamp(1, self.nodes.len() - 1);
        let ((t0, x0), (t1, x1)) = (self.nodes[i - 1], self.nodes[i]);
        let h = t1 - t0;
        let s = if h > 0.0 { (tau - t0) / h } else { 0.0 };
        let mut x = [0.0; 8];
        for (p, v) in [(0, 1), (2, 3)] {
            x[p] = sweptwing_core::integrate::hermite(x0[p], x1[p], x0[v], x1[v], h, s);
        }
        x
    }
    fn switches(&self, out: &mut [f64; sweptwing_core::floquet::MAX_SWITCHES]) -> usize {
        let n = self.events.len().min(out.len());
        out[..n].copy_from_slice(&self.events[..n]);
        n
    }
}

/// The periodic orbit of the located flow through (near) `x0` with period near `period`, by
/// Newton shooting (θ′(0) held), and its monodromy matrix by central differences of the flow
/// over one period.
fn shooting_monodromy(
    model: &Model,
    x0: &[f64; 8],
    period: f64,
    h: f64,
) -> ([f64; 8], f64, nalgebra::SMatrix<f64, 8, 8>) {
    use nalgebra::{SMatrix, SVector};
    let (mut x0, mut period) = (*x0, period);
    let fd = |x0: &[f64; 8], period: f64| {
        let mut phi = SMatrix::<f64, 8, 8>::zeros();
        for c in 0..8 {
            let eps = 1e-6 * (1.0 + x0[c].abs());
            let (mut xp, mut xm) = (*x0, *x0);
            xp[c] += eps;
            xm[c] -= eps;
            let (fp, fm) = (located_flow(model, &xp, period, h), located_flow(model, &xm, period, h));
            for r in 0..8 {
                phi[(r, c)] = (fp[r] - fm[r]) / (2.0 * eps);
            }
        }
        phi
    };
    for _ in 0..4 {
        let end = located_flow(model, &x0, period, h);
        let phi = fd(&x0, period);
        let f_end = model.rhs(&end, [0.0; 2]);
        // Unknowns: x0 except θ′ (the phase condition), and the period.
        let mut a = SMatrix::<f64, 8, 8>::zeros();
        let mut b = SVector::<f64, 8>::zeros();
        for r in 0..8 {
            for (col, c) in [0, 1, 2, 4, 5, 6, 7].into_iter().enumerate() {
                a[(r, col)] = phi[(r, c)] - if r == c { 1.0 } else { 0.0 };
            }
            a[(r, 7)] = f_end[r];
            b[r] = x0[r] - end[r];
        }
        let step = a.lu().solve(&b).unwrap();
        for (col, c) in [0, 1, 2, 4, 5, 6, 7].into_iter().enumerate() {
            x0[c] += step[col];
        }
        period += step[7];
        if step.amax() < 1e-13 {
            break;
        }
    }
    (x0, period, fd(&x0, period))
}

/// Matches two sets of multipliers nearest first; the largest distance.
fn multiplier_distance(a: &[num_complex::Complex64; 8], b: &[num_complex::Complex64; 8], show: bool) -> f64 {
    let mut worst: f64 = 0.0;
    let mut used = [false; 8];
    for m in a {
        let (j, d) = b
            .iter()
            .enumerate()
            .filter(|(j, _)| !used[*j])
            .map(|(j, f)| (j, (f - m).norm()))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        used[j] = true;
        if show {
            println!("  μ = {:+.9} {:+.9}i   FD μ = {:+.9} {:+.9}i   |Δ| = {d:.1e}", m.re, m.im, b[j].re, b[j].im);
        }
        worst = worst.max(d);
    }
    worst
}

/// Issue 12: the monodromy matrix integrated piece by piece between the switching times, each
/// piece with its region's tangent (saltation = identity, see `floquet::monodromy`), against
/// the finite-difference monodromy matrix of a time integration that locates the switches, on
/// the freeplay LCO at 0.8 U_L found by shooting. Along the time-domain orbit itself they agree
/// to 1e-5 with the trivial multiplier at 1; along the balanced orbit the difference is the
/// balance's truncation (the excess e(θ(φ)) is kinked, its series decays as 1/k², the orbit's
/// as 1/k⁴), and falls with H.
#[test]
fn monodromy_across_the_switches_matches_finite_differences() {
    use sweptwing_core::floquet::{Orbit, monodromy_exponents, multipliers};
    let case = Case::lee_1997_freeplay();
    let (model, l) = rk4_lco(&case, 0.8);
    let sol25 = hb_from(&model, &l, HarmonicSet::Odd, 25);
    let mut cuts = [0.0; sweptwing_core::floquet::MAX_SWITCHES];
    let n = sol25.switches_in(&model, &mut cuts);
    println!("HB switching times over T = {:.6}: {:?}", sol25.period(), &cuts[..n]);
    assert_eq!(n, 4, "a freeplay LCO enters and leaves the gap at both edges");
    let h = sol25.period() / 4000.0;
    let (x0, period, phi) = shooting_monodromy(&model, &sol25.state_at(&model, 0.0), sol25.period(), h);
    let fd = multipliers(&phi).unwrap();
    println!("period: HB {:.10}, shooting {period:.10}", sol25.period());

    // The library's monodromy along the located time-domain orbit.
    let (mut nodes, mut events) = (Vec::new(), Vec::new());
    located_flow_recorded(&model, &x0, period, h / 4.0, Some((&mut nodes, &mut events)));
    let table = TableOrbit { nodes, events, period };
    println!("time-domain switching times: {:?}", table.events);
    let td = monodromy_exponents(&model, &table).unwrap();
    let worst = multiplier_distance(&td.multipliers, &fd, true);
    let trivial = fd.iter().map(|m| (m - 1.0).norm()).fold(f64::INFINITY, f64::min);
    println!(
        "along the time-domain orbit: largest |Δμ| {worst:.1e}; |μ_trivial − 1|: FD {trivial:.1e}, monodromy {:.1e}",
        td.trivial_error
    );
    assert!(worst < 1e-5, "{worst}");
    assert!(trivial < 1e-5 && td.trivial_error < 1e-5);

    // Along the balanced orbits.
    let mut errors = Vec::new();
    for hh in [9, 15, 25] {
        let sol = hb_from(&model, &l, HarmonicSet::Odd, hh);
        let m = monodromy_exponents(&model, &sol).unwrap();
        let d = multiplier_distance(&m.multipliers, &fd, false);
        println!("along the H = {hh} balance: largest |Δμ| {d:.1e}, |μ_trivial − 1| {:.1e}", m.trivial_error);
        errors.push(d);
    }
    assert!(errors.windows(2).all(|w| w[1] < w[0]), "{errors:?}");
    assert!(errors[2] < 2e-3, "{errors:?}");
}

/// Issue 12: the freeplay branch continued from 0.85 U_L down in speed. It has no Hopf start;
/// it passes a fold and ends where its amplitude shrinks onto the gap's edge (grazing,
/// A → δ/2), which is the flutter point of the linear system inside the gap (β_α = 0: the
/// describing function is 0 at A = δ/2). Its stability agrees with small-step RK4 started on
/// the balanced orbit: on three stable points RK4 stays on it (amplitude within 1e-3), on an
/// unstable one it leaves.
#[test]
fn freeplay_branch_from_a_speed_down_to_grazing() {
    use sweptwing_core::continuation::{BranchEnd, BranchOptions, Label, branch};
    let case = Case::lee_1997_freeplay();
    let o =
        BranchOptions { harmonics: 15, set: HarmonicSet::Odd, from: Some(0.85), to: 0.02, ..BranchOptions::default() };
    let b = branch(&case, &o).unwrap();
    let last = b.points.last().unwrap();
    let folds: Vec<f64> = b.points.iter().filter(|p| p.label == Some(Label::Fold)).map(|p| p.speed_ratio).collect();
    let labels: Vec<_> = b.points.iter().filter_map(|p| p.label.map(|l| (l.as_str(), p.label_at.unwrap()))).collect();
    println!(
        "{} points; end {:?} at U/U_L = {:.7}, A = {:.7}° (δ/2 = 0.25°); labels {labels:?}",
        b.points.len(),
        b.end,
        last.speed_ratio,
        last.amplitude_deg
    );
    assert_eq!(b.end, BranchEnd::Grazing);
    assert!(rel(last.amplitude_deg, 0.25) < 1e-4, "{}", last.amplitude_deg);
    assert!(!folds.is_empty(), "no fold");

    // The grazing point is the flutter point of the linear system in the gap.
    let mut inner = Case::lee_1997();
    inner.springs.gamma_alpha = 0.0;
    let outer = flutter_of(&Aeroelastic::new(&inner).unwrap(), &FlutterOptions::default()).unwrap();
    // β_α = 0 itself is outside the case's range: Richardson-extrapolated (to second order)
    // from 0.001, 0.002 and 0.004.
    let mut at = |beta: f64| {
        inner.springs.beta_alpha = beta;
        let f = flutter_of(&Aeroelastic::new(&inner).unwrap(), &FlutterOptions::default()).unwrap();
        (f.speed / outer.speed, f.frequency_ratio)
    };
    let (f1, f2, f4) = (at(1e-3), at(2e-3), at(4e-3));
    let richardson = |a: f64, b: f64, c: f64| (4.0 * (2.0 * a - b) - (2.0 * b - c)) / 3.0;
    let gap = (richardson(f1.0, f2.0, f4.0), richardson(f1.1, f2.1, f4.1));
    println!(
        "inner linear system (β_α → 0): U_F/U_L = {:.7}, ω/ω_α = {:.7}; branch's grazing: {:.7}, {:.7}",
        gap.0, gap.1, last.speed_ratio, last.frequency_ratio
    );
    assert!(rel(last.speed_ratio, gap.0) < 1e-4);
    assert!(rel(last.frequency_ratio, gap.1) < 1e-4);

    // Stability against the time domain: RK4 started on the balanced orbit.
    let sys = Aeroelastic::new(&case).unwrap();
    let td = |p: &sweptwing_core::continuation::BranchPoint| {
        let sol = p.solution.as_ref().unwrap();
        let model = sys.at_speed_normal(sol.speed_normal).unwrap();
        let o = LcoOptions { dt: SMALL_DT, tau_max: 20_000.0, ..LcoOptions::default() };
        measure(&model, &sol.state_at(&model, 0.0), false, &o).unwrap()
    };
    let nearest = |pts: &[sweptwing_core::continuation::BranchPoint], r: f64| {
        pts.iter()
            .filter(|p| p.label.is_none())
            .min_by(|x, y| (x.speed_ratio - r).abs().total_cmp(&(y.speed_ratio - r).abs()))
            .unwrap()
            .clone()
    };
    // Before the fold: the upper stable stretch (0.75-0.85), the unstable one (0.5), the lower
    // stable window (0.17); after the fold, on the way up to the grazing point (0.15).
    let fold_at = b.points.iter().position(|p| p.label == Some(Label::Fold)).unwrap();
    let (before, after) = b.points.split_at(fold_at + 1);
    let checks = [
        (nearest(before, 0.85), true),
        (nearest(before, 0.8), true),
        (nearest(before, 0.75), true),
        (nearest(before, 0.17), true),
        (nearest(before, 0.5), false),
        (nearest(after, 0.15), false),
    ];
    for (p, stable) in &checks {
        assert_eq!(p.stable, Some(*stable), "at {}", p.speed_ratio);
        let l = td(p);
        let d = rel(l.amplitude_deg, p.amplitude_deg);
        println!(
            "{} at {:.4}: branch A = {:.7}°, ω/ω_α {:.7}; RK4 from the orbit: {:?} period {} A = {:.7}° mean {:.2e}° \
             ω/ω_α {:.7} (ΔA {d:.1e})",
            if *stable { "stable  " } else { "unstable" },
            p.speed_ratio,
            p.amplitude_deg,
            p.frequency_ratio,
            l.kind,
            l.period_k,
            l.amplitude_deg,
            l.mean_deg,
            l.frequency_ratio.unwrap_or(f64::NAN)
        );
        if *stable {
            assert!(l.kind == LcoKind::Lco && l.period_k == 1 && d < 1e-3, "{l:?}");
        } else {
            assert!(l.kind != LcoKind::Lco || l.period_k != 1 || d > 1e-2, "RK4 stayed on the unstable orbit: {l:?}");
        }
    }
}

/// Issue 12: what needs smooth springs refuses piecewise ones with a typed error rather than
/// wrong numbers: the branch from the Hopf point, Hill's method, the first Lyapunov
/// coefficient and the bifurcation curves (through the ops layer, as the front ends call them).
#[test]
fn smooth_only_methods_refuse_piecewise_springs() {
    use sweptwing_core::Error;
    use sweptwing_core::continuation::{BranchOptions, branch};
    use sweptwing_core::floquet::hill_exponents;
    use sweptwing_core::ops::{self, Control, CurvesRequest};
    let case = Case::lee_1997_freeplay();
    let non_smooth = |r: Result<(), Error>, what: &str| match r {
        Err(e @ Error::NonSmooth { .. }) => {
            assert!(e.is_input());
            println!("{what}: {e}");
        }
        other => panic!("{what}: {other:?}"),
    };
    non_smooth(branch(&case, &BranchOptions::default()).map(|_| ()), "branch from the Hopf point");
    let (model, l) = rk4_lco(&case, 0.8);
    let sol = hb_from(&model, &l, HarmonicSet::Odd, 9);
    non_smooth(hill_exponents(&model, &sol, 13).map(|_| ()), "Hill");
    non_smooth(sweptwing_core::curves::hopf::lyapunov(&model, sol.omega).map(|_| ()), "Lyapunov coefficient");
    let request = CurvesRequest { param: ("wing.sweep_deg".into(), 0.0, 10.0), options: Default::default() };
    non_smooth(ops::curves(&case, &request, &Control::NONE).map(|_| ()), "curves");
    let hb = ops::HbRequest {
        speed: ops::Speed::Ratio(0.8),
        floquet: sweptwing_core::floquet::Method::Hill,
        ..ops::HbRequest::default()
    };
    non_smooth(ops::hb(&case, &hb, &Control::NONE).map(|_| ()), "hb --floquet hill");
    // The monodromy matrix is the default and works.
    let ok =
        ops::hb(&case, &ops::HbRequest { speed: ops::Speed::Ratio(0.8), ..ops::HbRequest::default() }, &Control::NONE)
            .unwrap();
    assert!(ok.stable);
}

/// The quintic law in the balance and in Hill's method: lee-1997 with γ₅ = 300 added to the
/// cubic pitch spring at 1.5 U_L, HB (H = 15) against RK4 at its default step (a smooth law),
/// and Hill's exponents against the monodromy matrix.
#[test]
fn quintic_law_balance_and_hill_match_rk4_and_monodromy() {
    use sweptwing_core::case::{SpringKind, SpringLaw};
    use sweptwing_core::floquet::{hill_exponents, leading_real_part, monodromy_exponents};
    let mut case = Case::lee_1997();
    case.springs.pitch = SpringLaw { kind: SpringKind::Polynomial, gamma5: 300.0, ..SpringLaw::default() };
    let model = model_at(&case, 1.5);
    let x0 = sweptwing_core::integrate::initial_state(&case);
    let l = measure(&model, &x0, true, &LcoOptions::default()).unwrap();
    assert!(l.kind == LcoKind::Lco && l.period_k == 1, "{l:?}");
    let sol = hb_from(&model, &l, HarmonicSet::Odd, 15);
    let (da, dw) = (
        rel(sol.extent().amplitude.to_degrees(), l.amplitude_deg),
        rel(sol.frequency_ratio(), l.frequency_ratio.unwrap()),
    );
    let hill = leading_real_part(&hill_exponents(&model, &sol, 19).unwrap());
    let mono = leading_real_part(&monodromy_exponents(&model, &sol).unwrap().exponents);
    println!(
        "quintic: RK4 A = {:.7}°, HB A = {:.7}° (Δ {da:.1e}, Δω {dw:.1e}); leading exponent Hill {hill:.9}, monodromy {mono:.9}",
        l.amplitude_deg,
        sol.extent().amplitude.to_degrees()
    );
    assert!(da < 1e-6 && dw < 1e-6);
    assert!((hill - mono).abs() < 1e-6);
}

/// The describing-function start of a branch from a speed: at 0.5719562 U_L its amplitude is
/// A/(δ/2) = 2.033091 (issue 12's value); a branch from 0.5, where RK4 from α(0) = 1° settles
/// on no period-1 LCO (the symmetric orbit is unstable there), starts from it and ends at the
/// same grazing point as the branch from 0.85.
#[test]
fn describing_function_start_reaches_the_same_branch() {
    use sweptwing_core::continuation::{BranchEnd, BranchOptions, branch};
    use sweptwing_core::harmonic_balance::guess_from_describing_function;
    let case = Case::lee_1997_freeplay();
    let sys = Aeroelastic::new(&case).unwrap();
    let (u, _) = Speed::Ratio(DF_SPEED_RATIO).resolve(&sys).unwrap();
    let layout = Layout::new(HarmonicSet::Odd, 1).unwrap();
    let g = guess_from_describing_function(&sys, u, layout).unwrap().unwrap();
    let model = sys.at_speed(u).unwrap();
    let a = g.fourier.cos[PITCH][1] / half_gap();
    println!(
        "describing-function start at {DF_SPEED_RATIO}: A/(δ/2) = {a:.7}, ω/ω_α = {:.7}",
        g.omega * model.speed_normal()
    );
    assert!(rel(a, DF_AMPLITUDE_OVER_HALF_GAP) < 1e-6);
    assert!(rel(g.omega * model.speed_normal(), DF_FREQUENCY_RATIO) < 1e-6);

    let o = BranchOptions { harmonics: 15, stability: false, to: 0.02, ..BranchOptions::default() };
    let ends: Vec<(BranchEnd, f64, f64)> = [0.85, 0.5]
        .iter()
        .map(|&from| {
            let b = branch(&case, &BranchOptions { from: Some(from), ..o }).unwrap();
            let last = b.points.last().unwrap();
            println!("from {from}: {:?} at {:.9}, A = {:.9}°", b.end, last.speed_ratio, last.amplitude_deg);
            (b.end, last.speed_ratio, last.amplitude_deg)
        })
        .collect();
    assert!(ends.iter().all(|e| e.0 == BranchEnd::Grazing));
    assert!(rel(ends[0].1, ends[1].1) < 1e-8 && rel(ends[0].2, ends[1].2) < 1e-6, "{ends:?}");
}
