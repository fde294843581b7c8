//! Several bending and torsion modes (MODEL.md §4b): the one-mode limit against the single-mode
//! path, the frequency-domain solve against the eigenvalues, V-g, the balance, its stability and
//! its branch against time marching, and the literature's wings (the eigenvalues against time
//! marching of the several-mode model are in tests/modal_time.rs).

use num_complex::Complex64;
use sweptwing_core::multimode::{self, ModalSystem};
use sweptwing_core::theodorsen::{flutter_theodorsen, jones};
use sweptwing_core::{Case, FlutterKind, FlutterOptions};

fn eken(sweep_deg: f64, n: u8, m: u8) -> Case {
    let mut c = Case::eken_kaya_2015();
    c.wing.sweep_deg = sweep_deg;
    c.wing.bending_modes = n;
    c.wing.torsion_modes = m;
    c
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// One mode of each through the several-mode system gives the single-mode boundary, with
/// Jones's lags and with Theodorsen's function.
#[test]
fn one_mode_each_is_the_single_mode_boundary() {
    let o = FlutterOptions::default();
    for case in [eken(0.0, 1, 1), eken(45.0, 1, 1), Case::lee_1997()] {
        let single = sweptwing_core::flutter::flutter(&case, &o).unwrap();
        let several = multimode::flutter(&case, &o).unwrap();
        assert_eq!(single.kind, several.kind);
        assert!(rel(several.speed, single.speed) < 1e-11, "{} vs {}", several.speed, single.speed);
        assert!(rel(several.frequency_ratio, single.frequency_ratio) < 1e-9);
        for (a, b) in several.eigenvector.iter().zip(single.eigenvector.iter()) {
            assert!((a - b).norm() < 1e-7 * (1.0 + b.norm()), "{a} vs {b}");
        }
        let t1 = flutter_theodorsen(&case, &o).unwrap();
        let t2 = multimode::flutter_theodorsen(&case, &o).unwrap();
        assert!(rel(t2.speed, t1.speed) < 1e-10 && rel(t2.frequency_ratio, t1.frequency_ratio) < 1e-9);
    }
}

/// With Jones's function in place of Theodorsen's, the frequency-domain solve of det D(ik) = 0
/// lands on the eigenvalue boundary, for several mode counts and sweeps.
#[test]
fn the_frequency_domain_solve_with_the_jones_function_is_the_eigenvalue_boundary() {
    let o = FlutterOptions::default();
    for (sweep, n, m) in [(0.0, 2, 2), (30.0, 3, 2), (60.0, 2, 3), (15.0, 4, 4)] {
        let case = eken(sweep, n, m);
        let w = case.aero.wagner;
        let eig = multimode::flutter(&case, &o).unwrap();
        let freq = multimode::flutter_with(&case, &o, &|k| jones(&w, k)).unwrap();
        assert_eq!(eig.kind, FlutterKind::Flutter);
        assert!(rel(freq.speed, eig.speed) < 1e-9, "{sweep}° {n}+{m}: {} vs {}", freq.speed, eig.speed);
        assert!(rel(freq.frequency_ratio, eig.frequency_ratio) < 1e-8, "{sweep}° {n}+{m}");
    }
}

/// V-g with 2 + 2 modes: sixteen roots tracked, and the one that crosses into the right half
/// plane does so between the speeds that bracket the eigenvalue flutter speed.
#[test]
fn vg_with_several_modes_crosses_at_the_flutter_speed() {
    let case = eken(30.0, 2, 2);
    let f = multimode::flutter(&case, &FlutterOptions::default()).unwrap();
    let speeds: Vec<f64> = (0..=40).map(|i| f.speed * (0.8 + 0.01 * i as f64)).collect();
    let pts = sweptwing_core::flutter::vg(&case, &speeds).unwrap();
    assert!(pts.iter().all(|p| p.roots.len() == 16));
    let crossing: Vec<usize> = (0..16)
        .filter(|&r| pts[0].roots[r].growth_rate < 0.0 && pts.last().unwrap().roots[r].growth_rate > 0.0)
        .collect();
    assert!(!crossing.is_empty());
    let r = crossing[0];
    let w = pts.windows(2).find(|w| w[0].roots[r].growth_rate < 0.0 && w[1].roots[r].growth_rate >= 0.0).unwrap();
    assert!(w[0].speed <= f.speed && f.speed <= w[1].speed, "{} .. {} vs {}", w[0].speed, w[1].speed, f.speed);
    let freq = w[0].roots[r].frequency_ratio.abs();
    assert!((freq - f.frequency_ratio).abs() < 0.02 * f.frequency_ratio, "{freq} vs {}", f.frequency_ratio);
}

/// The Goland wing (Goland 1945: 137.2 m/s, 70.7 rad/s, as the literature quotes it): with
/// Theodorsen's function and 2+2 modes or more within 1 % in speed and 1.5 % in frequency; with
/// Jones's lags within 1 % and 2.5 %; beside the independent strip-theory results of 137.3 m/s and
/// 70.1 rad/s (Theodorsen) and 137.6 m/s and 69.4 rad/s (Jones), to the digits quoted; and
/// converged: less than 0.1 % from 2+2 to 4+4.
#[test]
fn goland_wing_against_the_literature() {
    let o = FlutterOptions::default();
    let base = Case::preset("goland").unwrap();
    let at = |n: u8| {
        let mut c = base;
        c.wing.bending_modes = n;
        c.wing.torsion_modes = n;
        let j = multimode::boundary(&c, &o).unwrap();
        let t = multimode::boundary_theodorsen(&c, &o).unwrap();
        (j, t)
    };
    let figures = |f: &sweptwing_core::Flutter| (f.velocity_m_s.unwrap(), f.frequency_rad_s.unwrap());
    for n in 2..=4 {
        let (j, t) = at(n);
        let ((vj, wj), (vt, wt)) = (figures(&j), figures(&t));
        assert!(rel(vt, 137.2) < 0.01 && rel(wt, 70.7) < 0.015, "{n}+{n} Theodorsen: {vt} m/s, {wt} rad/s");
        assert!(rel(vj, 137.2) < 0.01 && rel(wj, 70.7) < 0.025, "{n}+{n} Jones: {vj} m/s, {wj} rad/s");
        assert!((vt - 137.3).abs() < 0.05 && (wt - 70.1).abs() < 0.05, "{n}+{n} Theodorsen: {vt}, {wt}");
        assert!((vj - 137.6).abs() < 0.05 && (wj - 69.4).abs() < 0.05, "{n}+{n} Jones: {vj}, {wj}");
    }
    let ((j2, t2), (j4, t4)) = (at(2), at(4));
    for (a, b) in [(j2, j4), (t2, t4)] {
        assert!(rel(a.speed, b.speed) < 1e-3 && rel(a.frequency_ratio, b.frequency_ratio) < 1e-3);
    }
}

/// The HALE wing of Patil, Hodges & Cesnik (2001), 32.21 m/s and 22.61 rad/s from their
/// geometrically exact beam with finite-state aerodynamics: strip theory with Theodorsen's
/// function and 4+4 modes comes within 1 % in speed and 1.5 % in frequency, untuned.
#[test]
fn hale_wing_against_patil_hodges_and_cesnik() {
    let mut c = Case::preset("hale-patil-2001").unwrap();
    c.wing.bending_modes = 4;
    c.wing.torsion_modes = 4;
    let t = multimode::boundary_theodorsen(&c, &FlutterOptions::default()).unwrap();
    let (v, w) = (t.velocity_m_s.unwrap(), t.frequency_rad_s.unwrap());
    assert!(rel(v, 32.21) < 0.01 && rel(w, 22.61) < 0.015, "{v} m/s, {w} rad/s");
}

/// Harmonic balance on the two spring coordinates with the linear higher modes condensed out
/// exactly, against RK4 on the full 4(N+M)-state system: the same agreement for 2+2 and 3+3 as
/// for 1+1 (nine odd harmonics, 1e-4 in amplitude and frequency, as tests/harmonic_balance.rs
/// holds the single-mode balance).
#[test]
fn harmonic_balance_with_several_modes_agrees_with_time_marching() {
    use sweptwing_core::flutter::Speed;
    use sweptwing_core::harmonic_balance::{HarmonicSet, HbOptions, Layout, guess_from_mode, solve};
    use sweptwing_core::multimode::CondensedSystem;
    use sweptwing_core::ops::{self, Control, LcoRequest};
    let mut amplitudes = Vec::new();
    for n in [1u8, 2, 3] {
        for ratio in [1.05, 1.2] {
            let case = eken(30.0, n, n);
            let request = LcoRequest { speed: Speed::Ratio(ratio), ..LcoRequest::default() };
            let l = ops::lco(&case, &request, &Control::NONE).unwrap().lco;
            assert!(l.converged && l.period_k == 1, "{n}+{n} at {ratio}: {l:?}");
            let sys = ModalSystem::new(&case).unwrap();
            let f = multimode::flutter_of(&sys, &FlutterOptions::default()).unwrap();
            let un = ratio * f.speed_normal;
            let condensed = CondensedSystem::new(&sys, un);
            let w = l.frequency_ratio.unwrap();
            let layout = Layout::new(HarmonicSet::Odd, 17).unwrap();
            let guess = guess_from_mode(layout, un, w / un, f.eigenvector[0], l.amplitude_deg.to_radians());
            let sol = solve(&condensed, &guess, &HbOptions::default()).unwrap();
            let (ea, ef) = (rel(sol.extent().amplitude.to_degrees(), l.amplitude_deg), rel(sol.frequency_ratio(), w));
            assert!(ea < 1e-4 && ef < 1e-4, "{n}+{n} at {ratio}: amplitude error {ea:.2e}, frequency error {ef:.2e}");
            amplitudes.push(l.amplitude_deg);
        }
    }
    // The higher modes change the answer (so the condensation carries something).
    assert!(rel(amplitudes[2], amplitudes[0]) > 1e-3, "{amplitudes:?}");
}

/// Floquet stability of a several-mode orbit, three ways: the monodromy matrix of the
/// variational equations along the balanced orbit (`hb`'s default), Hill's method on the full
/// 4(N+M)-state system, and the monodromy matrix by central differences of RK4 over one period
/// from the orbit (the state rebuilt from the condensed balance: the higher modes' harmonics
/// X_l = −D_ll⁻¹ D_ln X_n, the lag states X/(ikω + ε)).
#[test]
fn hill_exponents_of_several_modes_agree_with_the_monodromy_matrix() {
    use sweptwing_core::flutter::Speed;
    use sweptwing_core::integrate::Rk4;
    use sweptwing_core::modal::ModalModel;
    use sweptwing_core::ops::{self, Control, HbRequest};
    const S: usize = 16;
    let case = eken(30.0, 2, 2);
    let request = HbRequest { speed: Speed::Ratio(1.2), ..HbRequest::default() };
    let r = ops::hb(&case, &request, &Control::NONE).unwrap();
    let sol = &r.solution;
    let sys = ModalSystem::new(&case).unwrap();
    let un = sol.speed_normal;
    let condensed = multimode::CondensedSystem::new(&sys, un);
    let w = case.aero.wagner;
    let counts = sys.counts();
    // The full state at phase 0.
    let mut x = [0.0; S];
    for k in 0..=sol.layout.order() {
        if !sol.layout.contains(k) {
            continue;
        }
        let f = &sol.fourier;
        let lam = Complex64::new(0.0, k as f64 * sol.omega);
        let xn = |d: usize| Complex64::new(f.cos[d][k], -f.sin[d][k]);
        let q = condensed.expand(lam, xn(0), xn(1));
        for (c, &qc) in q.iter().enumerate() {
            let [a, v, w1, w2] = counts.slots(c);
            x[a] += qc.re;
            x[v] += (lam * qc).re;
            x[w1] += (qc / (lam + w.eps1)).re;
            x[w2] += (qc / (lam + w.eps2)).re;
        }
    }
    let model = ModalModel::<S>::new(&case, un).unwrap();
    let period = 2.0 * std::f64::consts::PI / sol.omega;
    let steps = 4000;
    let dt = period / steps as f64;
    let flow = |x0: [f64; S]| {
        let mut rk = Rk4::new(model, dt, &x0, false).unwrap();
        let mut y = x0;
        for _ in 0..steps {
            y = rk.step(&y);
        }
        y
    };
    // On the orbit: one period returns to the start (to the balance's truncation).
    let back = flow(x);
    let size = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let miss = x.iter().zip(&back).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(miss < 1e-4 * size, "one period misses the start by {miss:e} (size {size})");
    let h = 1e-6 * size;
    let mut mono = nalgebra::DMatrix::<f64>::zeros(S, S);
    for c in 0..S {
        let (mut p, mut m) = (x, x);
        p[c] += h;
        m[c] -= h;
        let (fp, fm) = (flow(p), flow(m));
        for r in 0..S {
            mono[(r, c)] = (fp[r] - fm[r]) / (2.0 * h);
        }
    }
    let mut exps: Vec<f64> = mono.complex_eigenvalues().iter().map(|mu| mu.norm().ln() / period).collect();
    exps.sort_by(|a, b| b.total_cmp(a));
    // The leading non-trivial exponent: skip the phase mode (multiplier 1, exponent ≈ 0).
    let phase = exps.iter().enumerate().min_by(|a, b| a.1.abs().total_cmp(&b.1.abs())).unwrap().0;
    let lead_mono = exps.iter().enumerate().find(|(i, _)| *i != phase).unwrap().1;
    let hill =
        sweptwing_core::continuation::stability_of_several(&sys, sol, sweptwing_core::floquet::Method::Hill).unwrap();
    let lead_hill = sweptwing_core::floquet::leading_real_part(&hill);
    let lead_var = r.leading_exponent;
    println!(
        "2+2 at 1.2 U_F: leading exponent, variational monodromy {lead_var:.9}, Hill {lead_hill:.9}, \
         monodromy by RK4 differences {lead_mono:.9}"
    );
    assert!(r.stable && lead_var < 0.0 && lead_hill < 0.0);
    for (name, other) in [("Hill", lead_hill), ("RK4 differences", *lead_mono)] {
        assert!(
            (lead_var - other).abs() < 1e-3 * lead_var.abs().max(1e-3),
            "variational monodromy {lead_var} vs {name} {other}"
        );
    }
    // The full spectrum: every one of the 16 exponents of the variational monodromy matrix
    // matches one of Hill's (Hill's truncation is the coarser of the two).
    let var = sweptwing_core::continuation::stability_of_several(&sys, sol, sweptwing_core::floquet::Method::Monodromy)
        .unwrap();
    assert_eq!(var.len(), S);
    for e in &var {
        let near = hill.iter().map(|h| (h - e).norm()).fold(f64::INFINITY, f64::min);
        assert!(near < 1e-4 * (1.0 + e.norm()), "exponent {e} has no partner in Hill's (nearest {near:e})");
    }
}

/// The several-mode monodromy matrix with one mode of each is the single-mode one: the same
/// exponents along the 30° branch, stable and unstable orbits alike.
#[test]
fn the_several_mode_monodromy_matrix_with_one_mode_each_is_the_single_mode_one() {
    use sweptwing_core::continuation::{BranchOptions, branch, stability};
    use sweptwing_core::floquet::{Method, monodromy_exponents_of_several};
    use sweptwing_core::model::Aeroelastic;
    for case in [eken(30.0, 1, 1), eken(60.0, 1, 1)] {
        let b = branch(&case, &BranchOptions { to: 1.4, stability: false, ..BranchOptions::default() }).unwrap();
        let (one, several) = (Aeroelastic::new(&case).unwrap(), ModalSystem::new(&case).unwrap());
        let mut checked = 0;
        for p in b.points.iter().step_by(3) {
            let Some(sol) = p.solution.as_ref() else { continue };
            let single = stability(&one, sol, Method::Monodromy).unwrap();
            let m = monodromy_exponents_of_several(&several, sol, 1.0).unwrap();
            assert_eq!(m.exponents.len(), 8);
            for (a, b) in m.exponents.iter().zip(&single) {
                assert!((a - b).norm() < 1e-9 * (1.0 + b.norm()), "{}: {a} vs {b}", p.speed_ratio);
            }
            checked += 1;
        }
        assert!(checked >= 4, "{checked}");
    }
}

/// Stability along a several-mode branch: at 30° (supercritical, no bifurcation up to
/// 1.25 U_F) every orbit of the 2+2 branch is stable, and those are the orbits RK4 on the full
/// state settles into (`a_several_mode_branch_agrees_with_time_marching`). At 60° the 2+2
/// branch with all harmonics breaks its symmetry: the branch point it labels lies between a
/// speed where RK4 from rest settles on a symmetric motion (mean pitch 0) and one where it
/// settles on an asymmetric one; the exponents of its unstable orbits are Hill's too.
#[test]
fn stability_along_several_mode_branches() {
    use sweptwing_core::continuation::{BranchOptions, Label, branch, stability_of_several};
    use sweptwing_core::floquet::{Method, leading_real_part};
    use sweptwing_core::flutter::Speed;
    use sweptwing_core::harmonic_balance::HarmonicSet;
    use sweptwing_core::ops::{self, Control, LcoRequest};
    let options = BranchOptions { to: 1.25, ..BranchOptions::default() };
    let b = branch(&eken(30.0, 2, 2), &options).unwrap();
    let with_stability: Vec<_> = b.points.iter().filter(|p| p.stable.is_some()).collect();
    assert!(with_stability.len() > 5);
    assert!(with_stability.iter().all(|p| p.stable == Some(true)), "every 30° orbit is stable");

    let case = eken(60.0, 2, 2);
    let options = BranchOptions { to: 1.24, set: HarmonicSet::All, ..BranchOptions::default() };
    let b = branch(&case, &options).unwrap();
    let bp = b
        .points
        .iter()
        .find(|p| p.label == Some(Label::BranchPoint))
        .and_then(|p| p.label_at)
        .expect("the 2+2 branch at 60° breaks its symmetry below 1.24 U_F");
    println!("60°, 2+2: symmetry-breaking branch point at {bp:.4} U_F");
    assert!(bp > 1.1 && bp < 1.24, "{bp}");
    let mean = |ratio: f64| {
        let l = ops::lco(&case, &LcoRequest { speed: Speed::Ratio(ratio), ..LcoRequest::default() }, &Control::NONE)
            .unwrap()
            .lco;
        assert!(l.converged, "{ratio}");
        l.mean_deg
    };
    let (below, above) = (mean(bp - 0.005), mean(bp + 0.015));
    println!("RK4 mean pitch: {below:.2e}° at {:.4}, {above:.3}° at {:.4}", bp - 0.005, bp + 0.015);
    assert!(below.abs() < 1e-4 && above.abs() > 1.0, "{below} {above}");
    // Each stability change carries a label placed between its two points.
    for w in b.points.windows(2) {
        if let (Some(a), Some(c)) = (w[0].stable, w[1].stable)
            && a != c
            && w[1].label.is_some()
        {
            let at = w[1].label_at.unwrap();
            let (lo, hi) = (w[0].speed_ratio.min(w[1].speed_ratio), w[0].speed_ratio.max(w[1].speed_ratio));
            assert!((lo - 1e-12..=hi + 1e-12).contains(&at), "{at} outside [{lo}, {hi}]");
        }
    }
    // The unstable orbits' leading exponents by Hill's method on the full state.
    let sys = ModalSystem::new(&case).unwrap();
    let mut unstable = 0;
    // Hill's truncation (H + 4 perturbation harmonics) is coarse on these large orbits; with
    // more it closes on the monodromy matrix's value.
    for p in b.points.iter().filter(|p| p.stable == Some(false)).step_by(3).take(3) {
        let sol = p.solution.as_ref().unwrap();
        let hill = leading_real_part(&stability_of_several(&sys, sol, Method::Hill).unwrap());
        let fine = leading_real_part(&multimode::hill_exponents_with(&sys, sol, 25).unwrap());
        let ours = p.leading_exponent.unwrap();
        println!("{:.4}: monodromy {ours:.9}, Hill (N = 13) {hill:.9}, Hill (N = 25) {fine:.9}", p.speed_ratio);
        assert!(fine > 0.0 && (ours - fine).abs() < 1e-4 * fine, "{}: monodromy {ours} vs Hill {fine}", p.speed_ratio);
        assert!((ours - fine).abs() <= (ours - hill).abs());
        unstable += 1;
    }
    assert!(unstable >= 2, "{unstable}");
}

/// The LCO branch of several modes from the flutter point (the condensed balance continued in
/// speed) against RK4 on the full state at points along it.
#[test]
fn a_several_mode_branch_agrees_with_time_marching() {
    use sweptwing_core::continuation::{BranchOptions, branch};
    use sweptwing_core::flutter::Speed;
    use sweptwing_core::ops::{self, Control, LcoRequest};
    let case = eken(30.0, 2, 2);
    let options = BranchOptions { to: 1.25, stability: false, ..BranchOptions::default() };
    let b = branch(&case, &options).unwrap();
    let single = branch(&eken(30.0, 1, 1), &options).unwrap();
    assert!(rel(b.flutter.speed, multimode::flutter(&case, &FlutterOptions::default()).unwrap().speed) < 1e-12);
    let mut checked = 0;
    for p in b.points.iter().filter(|p| p.speed_ratio > 1.05) {
        if checked == 3 || (checked > 0 && p.speed_ratio < 1.05 + 0.06 * checked as f64) {
            continue;
        }
        let request = LcoRequest { speed: Speed::Ratio(p.speed_ratio), ..LcoRequest::default() };
        let l = ops::lco(&case, &request, &Control::NONE).unwrap().lco;
        assert!(l.converged && l.period_k == 1);
        assert!(
            rel(p.amplitude_deg, l.amplitude_deg) < 1e-4,
            "{}: {} vs {}",
            p.speed_ratio,
            p.amplitude_deg,
            l.amplitude_deg
        );
        assert!(rel(p.frequency_ratio, l.frequency_ratio.unwrap()) < 1e-4);
        checked += 1;
    }
    assert_eq!(checked, 3);
    // And it is not the single-mode branch.
    let last = |b: &sweptwing_core::continuation::Branch| b.points.last().unwrap().amplitude_deg;
    assert!(rel(last(&b), last(&single)) > 1e-3);
}

/// The eken-kaya-2015 wing with ±0.25° pitch freeplay and no cubic terms, N + M modes.
fn eken_freeplay(n: u8, m: u8) -> Case {
    let mut c = eken(0.0, n, m);
    c.springs.gamma_alpha = 0.0;
    c.springs.gamma_xi = 0.0;
    c.springs.pitch = sweptwing_core::case::SpringLaw::freeplay(sweptwing_core::case::FREEPLAY_GAP_DEG);
    c
}

/// Piecewise springs with several modes: the condensed balance of a freeplay LCO converges in
/// its harmonics onto the RK4 LCO of the full state (located switches), its monodromy matrix is
/// split at the switches (with one mode of each it is the single-mode matrix), and the branch
/// from a speed follows RK4 down towards the gap.
#[test]
fn freeplay_with_several_modes_against_time_marching() {
    use sweptwing_core::continuation::{BranchOptions, branch, stability};
    use sweptwing_core::floquet::{Method, monodromy_exponents_of_several};
    use sweptwing_core::flutter::Speed;
    use sweptwing_core::ops::{self, Control, Harmonics, HbRequest, LcoRequest};
    let case = eken_freeplay(2, 2);
    let lco = |ratio: f64| {
        let l = ops::lco(&case, &LcoRequest { speed: Speed::Ratio(ratio), ..LcoRequest::default() }, &Control::NONE)
            .unwrap()
            .lco;
        assert!(l.converged && l.period_k == 1, "{ratio}: {l:?}");
        l
    };
    let hb = |h: usize| {
        let request = HbRequest {
            speed: Speed::Ratio(0.9),
            harmonics: Harmonics { harmonics: h, all: false },
            ..HbRequest::default()
        };
        ops::hb(&case, &request, &Control::NONE).unwrap()
    };
    let l = lco(0.9);
    let (coarse, fine) = (hb(9), hb(25));
    let err = |r: &ops::HbRecord| rel(r.solution.extent().amplitude.to_degrees(), l.amplitude_deg);
    println!(
        "2+2 freeplay at 0.9 U_L: RK4 {:.6}°, HB H=9 error {:.2e}, H=25 error {:.2e}",
        l.amplitude_deg,
        err(&coarse),
        err(&fine)
    );
    assert!(err(&fine) < err(&coarse) && err(&fine) < 1e-4, "{} {}", err(&coarse), err(&fine));
    assert!(rel(fine.solution.frequency_ratio(), l.frequency_ratio.unwrap()) < 1e-4);
    assert!(fine.stable, "RK4 settles on it, so it is stable");
    // Hill's method refuses piecewise springs here as for one mode of each.
    let hill = ops::hb(
        &case,
        &HbRequest { speed: Speed::Ratio(0.9), floquet: Method::Hill, ..HbRequest::default() },
        &Control::NONE,
    );
    assert!(matches!(hill, Err(sweptwing_core::Error::NonSmooth { .. })), "{hill:?}");

    // One mode of each through the split several-mode monodromy matrix.
    let one = eken_freeplay(1, 1);
    let b = branch(&one, &BranchOptions { from: Some(0.9), to: 0.6, stability: false, ..BranchOptions::default() })
        .unwrap();
    let (sys1, sys_n) = (sweptwing_core::model::Aeroelastic::new(&one).unwrap(), ModalSystem::new(&one).unwrap());
    let mut checked = 0;
    for p in b.points.iter().step_by(4) {
        let sol = p.solution.as_ref().unwrap();
        let single = stability(&sys1, sol, Method::Monodromy).unwrap();
        let several = monodromy_exponents_of_several(&sys_n, sol, 1.0).unwrap();
        for (a, c) in several.exponents.iter().zip(&single) {
            assert!((a - c).norm() < 1e-9 * (1.0 + c.norm()), "{}: {a} vs {c}", p.speed_ratio);
        }
        checked += 1;
    }
    assert!(checked >= 3, "{checked}");

    // The 2+2 branch from 0.9 U_L down: its stable points are RK4's LCOs.
    let b = branch(&case, &BranchOptions { from: Some(0.9), to: 0.7, ..BranchOptions::default() }).unwrap();
    let mut compared = 0;
    for p in b.points.iter().filter(|p| p.stable == Some(true) && p.speed_ratio < 0.85).step_by(3).take(2) {
        let l = lco(p.speed_ratio);
        // H = 9 odd harmonics: the balance's truncation error above (~3e-4).
        assert!(
            rel(p.amplitude_deg, l.amplitude_deg) < 1e-3,
            "{}: {} vs {}",
            p.speed_ratio,
            p.amplitude_deg,
            l.amplitude_deg
        );
        compared += 1;
    }
    assert_eq!(compared, 2);
}
