//! Linear flutter against the literature (Lee, Gong & Wong 1997; Eken & Kaya 2015 Table 2),
//! against closed forms (static divergence) and against time marching.

use std::f64::consts::PI;
use sweptwing_core::flutter::{eigenvalues, flutter, vg};
use sweptwing_core::integrate::{Rk4, initial_state};
use sweptwing_core::model::Aeroelastic;
use sweptwing_core::paper::TABLE2;
use sweptwing_core::sweep::table2;
use sweptwing_core::{Case, FlutterKind, FlutterOptions, LiftSlope, ModeShapes};

fn opts() -> FlutterOptions {
    FlutterOptions::default()
}

fn eken(sweep_deg: f64, slope: LiftSlope) -> Case {
    let mut c = Case::eken_kaya_2015();
    c.wing.sweep_deg = sweep_deg;
    c.aero.lift_slope = slope;
    c
}

#[test]
fn lee_1997_flutter_speed_and_frequency() {
    let f = flutter(&Case::lee_1997(), &opts()).unwrap();
    assert_eq!(f.kind, FlutterKind::Flutter);
    assert!((f.speed - 6.285092).abs() < 2e-6, "U*_L = {}", f.speed);
    assert!((f.frequency_ratio - 0.528225).abs() < 2e-6, "ω/ω_α = {}", f.frequency_ratio);
}

#[test]
fn table1_as_a_two_dimensional_section() {
    // a = −0.2 exercises the (½ + a) and a² terms that a = −0.5 zeroes.
    let mut c = eken(0.0, LiftSlope::TwoPi);
    c.wing.modes = ModeShapes::Section;
    let f = flutter(&c, &opts()).unwrap();
    assert!((f.speed - 3.336900).abs() < 2e-6, "U*_L = {}", f.speed);
    assert!((f.frequency_ratio - 0.53883).abs() < 1e-5, "ω/ω_α = {}", f.frequency_ratio);
}

#[test]
fn eken_kaya_unswept_row_of_table2() {
    let two_pi = flutter(&eken(0.0, LiftSlope::TwoPi), &opts()).unwrap();
    let three_d = flutter(&eken(0.0, LiftSlope::ThreeD), &opts()).unwrap();
    let v2 = two_pi.velocity_m_s.unwrap();
    let v3 = three_d.velocity_m_s.unwrap();
    assert!((v2 / 95.745 - 1.0).abs() < 1e-4, "2π: {v2} m/s");
    assert!((v3 / 103.42 - 1.0).abs() < 1e-4, "3-D: {v3} m/s");
    assert!((two_pi.speed - 3.400186).abs() < 2e-6);
}

#[test]
fn eken_kaya_swept_rows_within_three_percent_of_table2() {
    let rows = table2(&Case::eken_kaya_2015(), &opts()).unwrap();
    assert_eq!(rows.len(), TABLE2.len());
    for r in &rows[1..] {
        for (ours, theirs) in [(r.two_pi, r.paper.two_pi_m_s), (r.three_d, r.paper.three_d_m_s)] {
            assert_eq!(ours.kind, FlutterKind::Flutter);
            let v = ours.velocity_m_s.unwrap();
            let pct = 100.0 * (v - theirs) / theirs;
            assert!(pct.abs() < 3.0, "Λ = {}°: {v:.3} vs paper {theirs} ({pct:+.2}%)", r.paper.sweep_deg);
        }
    }
}

#[test]
fn two_pi_flutter_speed_has_its_minimum_between_10_and_20_degrees() {
    let speeds: Vec<(f64, f64)> = (0..=40)
        .map(|s| {
            let s = s as f64;
            (s, flutter(&eken(s, LiftSlope::TwoPi), &opts()).unwrap().speed)
        })
        .collect();
    let (s_min, _) = speeds.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
    assert!((10.0..=20.0).contains(&s_min), "minimum at {s_min}°");
    // And it rises again beyond: the 60° speed exceeds the 0° one (Table 2).
    let v60 = flutter(&eken(60.0, LiftSlope::TwoPi), &opts()).unwrap().speed;
    assert!(v60 > speeds[0].1);
}

#[test]
fn crossing_is_located_to_1e9_relative() {
    for case in [Case::lee_1997(), eken(45.0, LiftSlope::ThreeD), eken(60.0, LiftSlope::TwoPi)] {
        let f = flutter(&case, &opts()).unwrap();
        let sys = Aeroelastic::new(&case).unwrap();
        let growth = |u: f64| {
            eigenvalues(&sys.at_speed(u).unwrap()).unwrap().iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max)
        };
        assert!(growth(f.speed * (1.0 - 1e-9)) < 0.0, "stable just below");
        assert!(growth(f.speed * (1.0 + 1e-9)) > 0.0, "unstable just above");
        // The critical eigenvalue is on the imaginary axis and its vector is an eigenvector.
        assert!(f.eigenvalue.re.abs() < 1e-9);
        assert!((f.eigenvalue.im * f.speed_normal - f.frequency_ratio).abs() < 1e-12);
    }
}

#[test]
fn static_divergence_matches_the_closed_form() {
    // Typical section with the centre of mass ahead of the elastic axis and a stiff plunge
    // spring: torsional divergence at U_D*² = π μ r_α² β_α / (C (½ + a)) comes first.
    for a in [0.0, 0.2, 0.4] {
        let mut c = Case::lee_1997();
        c.section.a = a;
        c.section.x_alpha = -0.1;
        c.section.omega_ratio = 0.8;
        let f = flutter(&c, &opts()).unwrap();
        let s = &c.section;
        let ud = (PI * s.mu * s.r_alpha * s.r_alpha / (2.0 * PI * (0.5 + a))).sqrt();
        assert_eq!(f.kind, FlutterKind::Divergence, "a = {a}");
        assert!((f.speed / ud - 1.0).abs() < 1e-9, "a = {a}: {} vs {ud}", f.speed);
        assert_eq!(f.frequency_ratio, 0.0);
    }
}

#[test]
fn no_crossing_is_reported_as_stable_up_to_the_limit() {
    let o = FlutterOptions { max_speed: 5.0, ..opts() };
    let f = flutter(&Case::lee_1997(), &o).unwrap();
    assert_eq!(f.kind, FlutterKind::Stable);
    assert_eq!(f.speed, 5.0);
    assert!(f.eigenvalue.re < 0.0);
}

/// Growth rate per unit τ of the linear response at speed U*, measured from successive pitch
/// peaks of an RK4 run once the least-stable mode dominates.
fn marched_growth_rate(case: &Case, speed: f64) -> f64 {
    let mut lin = *case;
    lin.springs.gamma_alpha = 0.0;
    lin.springs.gamma_xi = 0.0;
    let model = Aeroelastic::new(&lin).unwrap().at_speed(speed).unwrap();
    let x0 = initial_state(&lin);
    let mut rk = Rk4::new(model, 0.02, &x0, true).unwrap();
    sweptwing_tests::peak_growth_rate(&mut rk, x0, 3000.0)
}

#[test]
fn eigenvalue_flutter_speed_agrees_with_time_marching() {
    for case in [Case::lee_1997(), eken(30.0, LiftSlope::ThreeD)] {
        let f = flutter(&case, &opts()).unwrap();
        let (u1, u2) = (f.speed * 0.99, f.speed * 1.01);
        let (g1, g2) = (marched_growth_rate(&case, u1), marched_growth_rate(&case, u2));
        assert!(g1 < 0.0 && g2 > 0.0, "growth {g1} at {u1}, {g2} at {u2}");
        let zero = u1 - g1 * (u2 - u1) / (g2 - g1);
        assert!((zero / f.speed - 1.0).abs() < 1e-3, "time marching {zero} vs eigenvalues {}", f.speed);
    }
}

#[test]
fn vg_tracks_the_flutter_mode_through_the_crossing() {
    let case = Case::lee_1997();
    let f = flutter(&case, &opts()).unwrap();
    let speeds: Vec<f64> = (1..=40).map(|i| 0.2 * i as f64).collect();
    let pts = vg(&case, &speeds).unwrap();
    assert_eq!(pts.len(), speeds.len());
    // Exactly one tracked root of positive frequency (and its conjugate) changes the sign of its
    // growth rate, between the speeds either side of U_L, and it keeps its identity (a
    // continuous frequency) along the way.
    let crossing: Vec<usize> = (0..8)
        .filter(|&r| pts.first().unwrap().roots[r].growth_rate < 0.0 && pts.last().unwrap().roots[r].growth_rate > 0.0)
        .collect();
    assert_eq!(crossing.len(), 2, "{crossing:?}");
    let crossing: Vec<usize> = crossing.into_iter().filter(|&r| pts[0].roots[r].frequency_ratio > 0.0).collect();
    assert_eq!(crossing.len(), 1, "{crossing:?}");
    let r = crossing[0];
    for w in pts.windows(2) {
        let (a, b) = (w[0].roots[r], w[1].roots[r]);
        if a.growth_rate < 0.0 && b.growth_rate >= 0.0 {
            assert!(w[0].speed < f.speed && f.speed <= w[1].speed);
            assert!((a.frequency_ratio - f.frequency_ratio).abs() < 0.05);
        }
        assert!((a.frequency_ratio - b.frequency_ratio).abs() < 0.1, "jump at U* = {}", w[1].speed);
    }
}

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| a + (b - a) * i as f64 / (n - 1) as f64).collect()
}

/// V-g tracking through coalescences of roots (the flutter pair meeting on the real axis above
/// U_L), which used to march on at 2⁻³⁰ of the interval forever: it ends within a bounded number
/// of eigen-solves, and the flutter root keeps its identity (its growth rate changes sign once,
/// across the linear flutter speed).
#[test]
fn vg_through_coalescences_ends_and_keeps_the_flutter_root() {
    use sweptwing_core::Control;
    use sweptwing_core::flutter::{VG_MAX_HALVINGS, VG_MAX_SOLVES_PER_INTERVAL, vg_tracked};
    let runs = [
        (Case::eken_kaya_2015(), linspace(0.5, 8.0, 3)),
        (Case::eken_kaya_2015(), linspace(0.5, 8.0, 76)),
        (Case::lee_1997(), linspace(0.1, 10.0, 2)),
    ];
    for (case, speeds) in runs {
        let f = flutter(&case, &opts()).unwrap();
        let t = vg_tracked(&case, &speeds, &Control::NONE).unwrap();
        let n = speeds.len();
        assert_eq!(t.points.iter().map(|p| p.speed).collect::<Vec<_>>(), speeds);
        // Bounded by the caps, and in practice a few dozen solves per coalescence.
        assert!(t.eigen_solves <= 1 + (n - 1) * (VG_MAX_SOLVES_PER_INTERVAL + VG_MAX_HALVINGS as usize + 1));
        assert!(t.eigen_solves < 400 + n, "{n} speeds: {} eigen-solves", t.eigen_solves);
        let pts = &t.points;
        let sign_changes = |r: usize| {
            pts.windows(2).filter(|w| (w[0].roots[r].growth_rate < 0.0) != (w[1].roots[r].growth_rate < 0.0)).count()
        };
        // Of the roots with a positive frequency at the lowest speed, exactly one destabilises.
        let flutter_roots: Vec<usize> =
            (0..8).filter(|&r| pts[0].roots[r].frequency_ratio > 0.0 && sign_changes(r) > 0).collect();
        assert_eq!(flutter_roots.len(), 1, "{n} speeds: {flutter_roots:?}");
        let r = flutter_roots[0];
        assert_eq!(sign_changes(r), 1, "{n} speeds");
        let w = pts.windows(2).find(|w| w[0].roots[r].growth_rate < 0.0 && w[1].roots[r].growth_rate >= 0.0).unwrap();
        assert!(
            w[0].speed < f.speed && f.speed <= w[1].speed,
            "{n} speeds: crossing in [{}, {}]",
            w[0].speed,
            w[1].speed
        );
        // Below the coalescence the tracked frequency stays on its side of the real axis.
        for p in pts.iter().filter(|p| p.speed <= f.speed * 1.3) {
            assert!(p.roots[r].frequency_ratio > 0.0, "{n} speeds: frequency sign flipped at U* = {}", p.speed);
        }
    }
}

/// Where the step-by-step tracking was already clear (the CLI's default grid below the
/// coalescence at U* ≈ 5.67, the 40-point Lee grid) it still gives the order it always gave,
/// without an ambiguous step, and that order is the one a ten times finer grid tracks.
#[test]
fn vg_on_clear_grids_agrees_with_a_finer_grid() {
    use sweptwing_core::Control;
    use sweptwing_core::flutter::vg_tracked;
    let default_grid = linspace(0.5, 8.0, 76);
    for (case, speeds) in
        [(Case::eken_kaya_2015(), default_grid[..52].to_vec()), (Case::lee_1997(), linspace(0.2, 8.0, 40))]
    {
        let n = speeds.len();
        let t = vg_tracked(&case, &speeds, &Control::NONE).unwrap();
        assert_eq!(t.unresolved, 0);
        assert_eq!(t.points, vg(&case, &speeds).unwrap());
        let fine = vg(&case, &linspace(speeds[0], speeds[n - 1], 10 * (n - 1) + 1)).unwrap();
        for (k, p) in t.points.iter().enumerate() {
            let q = &fine[10 * k];
            assert!((p.speed - q.speed).abs() < 1e-12);
            for r in 0..8 {
                let (a, b) = (p.roots[r].eigenvalue, q.roots[r].eigenvalue);
                assert!((a - b).norm() < 1e-9 * (1.0 + a.norm()), "U* = {}: root {r} is {a} coarse, {b} fine", p.speed);
            }
        }
    }
}

/// Theodorsen's exact function against Jones's approximation on the lee-1997 section: the
/// flutter points of independent strip-theory computations, U* = 6.25662 and ω/ω_α = 0.52326
/// with Theodorsen, 6.28509 and 0.52823 with Jones, within 1e-4 (relative); the CLI's
/// `flutter --aero theodorsen` goes through the same operation.
#[test]
fn lee_1997_flutter_with_theodorsen_and_with_jones() {
    use sweptwing_core::ops::{AeroMethod, FlutterRequest, flutter};
    let case = sweptwing_core::Case::lee_1997();
    let at = |aero| {
        flutter(&case, &FlutterRequest { aero, ..Default::default() }, &sweptwing_core::Control::NONE).unwrap().flutter
    };
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    let (t, j) = (at(AeroMethod::Theodorsen), at(AeroMethod::Jones));
    assert!(rel(t.speed, 6.25662) < 1e-4 && rel(t.frequency_ratio, 0.52326) < 1e-4, "{t:?}");
    assert!(rel(j.speed, 6.28509) < 1e-4 && rel(j.frequency_ratio, 0.52823) < 1e-4, "{j:?}");
    // With Theodorsen's function the flutter speed is 0.45 % lower.
    assert!(t.speed < j.speed);
}
