//! The bifurcation curves in (param, speed): the Hopf curve against the flutter sweep, the
//! first Lyapunov coefficient against the continued branch, the symmetry-breaking curve against
//! an independent half-period shooting solution, against `branch` and against the monodromy
//! matrix, and a Bautin point confirmed by time-domain runs.

use sweptwing_core::case::LiftSlope;
use sweptwing_core::continuation::{BranchOptions, Label, branch};
use sweptwing_core::curves::{Curve, CurveKind, CurveLabel, CurveOptions, Curves};
use sweptwing_core::flutter::{FlutterOptions, flutter_of, polish_eigenvalue};
use sweptwing_core::harmonic_balance::{HarmonicSet, HbOptions, Layout, solve};
use sweptwing_core::model::Aeroelastic;
use sweptwing_core::ops::{self, Control, FlutterRequest, FlutterSweepRequest};
use sweptwing_core::{Case, Error};

fn run(case: &Case, key: &str, lo: f64, hi: f64) -> Curves {
    let field = sweptwing_core::fields::field(key).unwrap();
    sweptwing_core::curves::curves(case, field, (lo, hi), &CurveOptions::default(), &Control::NONE).unwrap()
}

fn only(curves: &Curves, kind: CurveKind) -> Vec<&Curve> {
    curves.curves.iter().filter(|c| c.kind == kind).collect()
}

fn swept(case: &Case, sweep: f64) -> Case {
    let mut c = *case;
    c.wing.sweep_deg = sweep;
    c
}

#[test]
fn the_hopf_curve_is_the_flutter_sweep() {
    let case = Case::eken_kaya_2015();
    let curves = run(&case, "sweep_deg", 0.0, 60.0);
    let hopf = only(&curves, CurveKind::Hopf);
    assert_eq!(hopf.len(), 1);
    let points = &hopf[0].points;
    assert!(points.len() >= 25, "{} points", points.len());
    assert_eq!((points[0].value, points.last().unwrap().value), (0.0, 60.0));
    let sweeps: Vec<f64> = points.iter().map(|p| p.value).collect();
    let request = FlutterSweepRequest {
        sweep_deg: sweeps.clone(),
        lift_slopes: vec![LiftSlope::ThreeD],
        flutter: FlutterRequest::default(),
    };
    let sweep = ops::flutter_sweep(&case, &request, &Control::NONE).unwrap();
    let mut worst: f64 = 0.0;
    for (p, row) in points.iter().zip(&sweep.rows) {
        let f = row.flutter.unwrap();
        assert_eq!(row.sweep_deg, p.value);
        let rel = (p.speed - f.speed).abs() / f.speed;
        worst = worst.max(rel);
        assert!(rel < 1e-8, "at {}°: curve {} vs flutter-sweep {}", p.value, p.speed, f.speed);
        assert!((p.frequency_ratio - f.frequency_ratio).abs() < 1e-7 * f.frequency_ratio);
    }
    eprintln!("Hopf curve: {} points, largest relative difference in speed {worst:.2e}", points.len());
}

/// ρ − 1 ≈ c a² near the Hopf point, with c = −ω l₁/(4σ′): the Lyapunov coefficient predicts
/// the slope the harmonic-balance branch finds.
#[test]
fn the_lyapunov_coefficient_predicts_the_branch() {
    for (case, sweep) in [(Case::eken_kaya_2015(), 0.0), (Case::eken_kaya_2015(), 45.0), (Case::lee_1997(), 0.0)] {
        let case = swept(&case, sweep);
        let sys = Aeroelastic::new(&case).unwrap();
        let fl = flutter_of(&sys, &FlutterOptions::default()).unwrap();
        let model = sys.at_speed_normal(fl.speed_normal).unwrap();
        let omega = fl.eigenvalue.im;
        let l1 = sweptwing_core::curves::hopf::lyapunov(&model, omega).unwrap();
        // σ′ = d Re λ/dρ by central differences of the polished eigenvalue.
        let h = 1e-7;
        let re = |r: f64| polish_eigenvalue(&sys.at_speed_normal(r * fl.speed_normal).unwrap(), fl.eigenvalue).re;
        let sigma = (re(1.0 + h) - re(1.0 - h)) / (2.0 * h);
        let predicted = -omega * l1 / (4.0 * sigma);
        let b = branch(&case, &BranchOptions { stability: false, to: 1.2, ..BranchOptions::default() }).unwrap();
        let rel = (predicted - b.hopf_coefficient).abs() / b.hopf_coefficient.abs();
        eprintln!(
            "{sweep}°: l1 {l1:.6e}, predicted c {predicted:.6e}, branch {:.6e}, rel {rel:.1e}",
            b.hopf_coefficient
        );
        assert!(rel < 1e-3, "predicted {predicted} vs branch {}", b.hopf_coefficient);
    }
}

/// The symmetry-breaking curve at 30°, 45° and 60°: the half-period shooting values within
/// 2e-3, `branch` (H = 9, all harmonics) within 1e-4 at every tenth point, and the monodromy
/// matrix of the symmetric orbit changing stability across it.
#[test]
fn the_branch_point_curve() {
    let reference = [
        (LiftSlope::ThreeD, 30.0, 2.393),
        (LiftSlope::ThreeD, 45.0, 1.931),
        (LiftSlope::ThreeD, 60.0, 1.6855),
        (LiftSlope::TwoPi, 60.0, 2.419),
    ];
    for slope in [LiftSlope::ThreeD, LiftSlope::TwoPi] {
        let mut case = Case::eken_kaya_2015();
        case.aero.lift_slope = slope;
        let curves = run(&case, "sweep_deg", 0.0, 60.0);
        let bp = only(&curves, CurveKind::BranchPoint);
        assert_eq!(bp.len(), 1, "{slope:?}: one symmetry-breaking curve, skipped {:?}", curves.skipped);
        let points = &bp[0].points;
        for &(s, sweep, want) in reference.iter().filter(|r| r.0 == slope) {
            let p = points.iter().find(|p| p.value == sweep).expect("a point at each seed value");
            eprintln!("{slope:?} {sweep}°: branch point at U/U_L = {:.5} (shooting {want})", p.speed_ratio);
            assert!((p.speed_ratio - want).abs() < 2e-3, "{s:?} {sweep}°: {} vs {want}", p.speed_ratio);
            assert!(p.mean_deg.abs() < 1e-9, "the orbit at the branch point is symmetric");
        }
        for p in points.iter().step_by(10) {
            let c = swept(&case, p.value);
            let options = BranchOptions { set: HarmonicSet::All, to: p.speed_ratio + 0.2, ..BranchOptions::default() };
            let b = branch(&c, &options).unwrap();
            let at = b.points.iter().find(|q| q.label == Some(Label::BranchPoint)).and_then(|q| q.label_at);
            let at = at.unwrap_or_else(|| panic!("{}°: branch finds no branch point", p.value));
            assert!((at - p.speed_ratio).abs() < 1e-4, "{}°: branch {at} vs curve {}", p.value, p.speed_ratio);
        }
        // The monodromy matrix, which does not use the even block: the symmetric orbit's leading
        // Floquet exponent changes sign across the curve.
        let p = points[points.len() / 2];
        let c = swept(&case, p.value);
        let sys = Aeroelastic::new(&c).unwrap();
        let layout = Layout::new(HarmonicSet::Odd, 9).unwrap();
        let lead = |speed: f64| {
            let guess =
                sweptwing_core::harmonic_balance::solve_at(&sys, p.speed, layout, None, &HbOptions::default()).unwrap();
            let model = sys.at_speed(speed).unwrap();
            let sol = solve(&model, &guess, &HbOptions::default()).unwrap();
            let m = sweptwing_core::floquet::monodromy_exponents(&model, &sol).unwrap();
            sweptwing_core::floquet::leading_real_part(&m.exponents)
        };
        let (below, above) = (lead(p.speed * (1.0 - 2e-3)), lead(p.speed * (1.0 + 2e-3)));
        assert!(below < 0.0 && above > 0.0, "{}°: exponents {below} below, {above} above", p.value);
    }
}

/// lee-1997 with the plunge cubic γ_ξ: supercritical at 0, subcritical at 300; the Bautin point
/// between them, the fold curve of LCOs born there, and time-domain runs on both sides.
#[test]
fn a_bautin_point_and_its_fold_curve() {
    let case = Case::lee_1997();
    let curves = run(&case, "gamma_xi", 0.0, 300.0);
    let hopf = only(&curves, CurveKind::Hopf)[0];
    let l1 = |i: usize| hopf.points[i].lyapunov.unwrap();
    assert!(l1(0) < 0.0 && l1(hopf.points.len() - 1) > 0.0);
    let bautin: Vec<_> = hopf.points.iter().filter(|p| p.label == Some(CurveLabel::Bautin)).collect();
    assert_eq!(bautin.len(), 1);
    let gb = bautin[0].value;
    assert!(bautin[0].lyapunov.unwrap().abs() < 1e-6 * l1(0).abs());
    // The fold curve that ends on the Hopf curve ends at the Bautin point.
    let fold = only(&curves, CurveKind::Fold)
        .into_iter()
        .find(|c| c.ends.contains(&sweptwing_core::curves::CurveEnd::Amplitude))
        .expect("a fold curve that shrinks onto the Hopf curve");
    let end = if fold.ends[0] == sweptwing_core::curves::CurveEnd::Amplitude {
        fold.points[0]
    } else {
        *fold.points.last().unwrap()
    };
    eprintln!(
        "Bautin at gamma_xi = {gb:.4}; the fold curve ends at {:.4} with amplitude {:.3}°",
        end.value, end.amplitude_deg
    );
    assert!((end.value - gb).abs() < 1.0 && end.speed_ratio < 1.0 && end.speed_ratio > 0.999);
    // Below U_L, between the fold and the Hopf speed: an LCO only on the subcritical side.
    let lco_below = |gamma_xi: f64| -> Result<Option<f64>, Error> {
        let mut c = case;
        c.springs.gamma_xi = gamma_xi;
        let sys = Aeroelastic::new(&c)?;
        let fl = flutter_of(&sys, &FlutterOptions::default())?;
        let model = sys.at_speed(0.995 * fl.speed)?;
        let mut x0 = [0.0; 8];
        x0[2] = 5f64.to_radians();
        let run = sweptwing_core::lco::measure(&model, &x0, false, &sweptwing_core::lco::LcoOptions::default())?;
        Ok((run.kind == sweptwing_core::lco::LcoKind::Lco).then_some(run.amplitude_deg))
    };
    let (sub, sup) = (lco_below(gb + 100.0).unwrap(), lco_below(gb - 50.0).unwrap());
    eprintln!("at 0.995 U_L from 5°: gamma_xi {:.1}: {sub:?}; {:.1}: {sup:?}", gb + 100.0, gb - 50.0);
    assert!(sub.is_some() && sup.is_none());
}

#[test]
fn a_bad_range_or_setting_is_refused() {
    let case = Case::eken_kaya_2015();
    let field = sweptwing_core::fields::field("sweep_deg").unwrap();
    let bad = [
        CurveOptions { seeds: 1, ..CurveOptions::default() },
        CurveOptions { to: 0.5, ..CurveOptions::default() },
        CurveOptions { harmonics: 0, ..CurveOptions::default() },
        CurveOptions { max_points: 2, ..CurveOptions::default() },
    ];
    for o in bad {
        assert!(matches!(
            sweptwing_core::curves::curves(&case, field, (0.0, 60.0), &o, &Control::NONE),
            Err(Error::InvalidArgument { .. })
        ));
    }
    for (lo, hi) in [(10.0, 10.0), (f64::NAN, 1.0), (0.0, 1e9)] {
        let r = ops::CurvesRequest { param: ("sweep_deg".into(), lo, hi), options: CurveOptions::default() };
        assert!(ops::curves(&case, &r, &Control::NONE).is_err(), "{lo}..{hi}");
    }
    let r = ops::CurvesRequest { param: ("no_such_field".into(), 0.0, 1.0), options: CurveOptions::default() };
    assert!(matches!(ops::curves(&case, &r, &Control::NONE), Err(Error::UnknownField { .. })));
}

#[test]
fn a_stop_interrupts_the_curves() {
    let stop = std::sync::atomic::AtomicBool::new(true);
    let r = ops::CurvesRequest { param: ("sweep_deg".into(), 0.0, 60.0), options: CurveOptions::default() };
    assert!(matches!(ops::curves(&Case::eken_kaya_2015(), &r, &Control::stop_on(&stop)), Err(Error::Interrupted)));
}

/// Distance from (x, y) to the polyline `line`, in grid cells (`dx`, `dy` one cell).
fn cells_to(line: &[(f64, f64)], (x, y): (f64, f64), (dx, dy): (f64, f64)) -> f64 {
    let p = (x / dx, y / dy);
    let mut best = f64::INFINITY;
    for w in line.windows(2) {
        let (a, b) = ((w[0].0 / dx, w[0].1 / dy), (w[1].0 / dx, w[1].1 / dy));
        let (ux, uy) = (b.0 - a.0, b.1 - a.1);
        let len2 = ux * ux + uy * uy;
        let t = if len2 > 0.0 { (((p.0 - a.0) * ux + (p.1 - a.1) * uy) / len2).clamp(0.0, 1.0) } else { 0.0 };
        let (cx, cy) = (a.0 + t * ux - p.0, a.1 + t * uy - p.1);
        best = best.min((cx * cx + cy * cy).sqrt());
    }
    best
}

/// Grid against curves: every change of kind, or of symmetry (|mean| from below 0.01° to
/// above 0.5°), between neighbouring points of an atlas from rest lies within one grid cell of
/// a computed curve, except where the continuation shows two stable attractors: the symmetric
/// orbit stable on its branch while the run from rest settled on an asymmetric one. Those
/// cells are listed.
fn grid_against_curves(sweep_step: f64, ratio_step: f64) {
    use sweptwing_core::ops::{AtlasRequest, AtlasSpeeds};
    let case = Case::eken_kaya_2015();
    let ns = (60.0 / sweep_step).round() as usize;
    let nr = (2.0 / ratio_step).round() as usize;
    let sweeps = ops::linspace(0.0, 60.0, ns + 1);
    let ratios = ops::linspace(1.0, 3.0, nr + 1);
    let request = AtlasRequest::at(("sweep_deg".into(), sweeps.clone()), AtlasSpeeds::Ratios(ratios.clone()));
    let atlas = ops::atlas(&case, &request, &Control::NONE).unwrap();
    let curves = run(&case, "sweep_deg", 0.0, 60.0);
    let lines: Vec<Vec<(f64, f64)>> =
        curves.curves.iter().map(|c| c.points.iter().map(|p| (p.value, p.speed_ratio)).collect()).collect();
    // The symmetric orbit's leading Floquet exponent along its branch (odd harmonics) at each
    // sweep, interpolated between the branch's points.
    let leading: Vec<Vec<(f64, f64)>> = sweeps
        .iter()
        .map(|&s| {
            let b = branch(&swept(&case, s), &BranchOptions { to: 3.0, ..BranchOptions::default() }).unwrap();
            b.points.iter().filter_map(|p| Some((p.speed_ratio, p.leading_exponent?))).collect()
        })
        .collect();
    let symmetric_stable_at = |i: usize, r: f64| -> bool {
        leading[i].windows(2).any(|w| {
            let ((ra, ga), (rb, gb)) = (w[0], w[1]);
            ra <= r && r <= rb && ga + (gb - ga) * (r - ra) / (rb - ra) < 0.0
        })
    };
    let at = |i: usize, j: usize| &atlas.points[i * ratios.len() + j];
    let state = |i: usize, j: usize| -> (&'static str, Option<bool>) {
        let l = at(i, j).lco.unwrap();
        let m = l.mean_deg.abs();
        let symmetric = if m < 0.01 {
            Some(true)
        } else if m > 0.5 {
            Some(false)
        } else {
            None
        };
        (l.kind.as_str(), if l.kind == sweptwing_core::lco::LcoKind::Lco { symmetric } else { None })
    };
    let cell = (sweep_step, ratio_step);
    let (mut changes, mut coexisting, mut far) = (0, Vec::new(), Vec::new());
    for i in 0..sweeps.len() {
        for j in 0..ratios.len() {
            for (k, l) in [(i + 1, j), (i, j + 1)] {
                if k >= sweeps.len() || l >= ratios.len() {
                    continue;
                }
                let (a, b) = (state(i, j), state(k, l));
                let symmetry_changed = matches!((a.1, b.1), (Some(x), Some(y)) if x != y);
                if a.0 == b.0 && !symmetry_changed {
                    continue;
                }
                changes += 1;
                let mid = (0.5 * (sweeps[i] + sweeps[k]), 0.5 * (ratios[j] + ratios[l]));
                let d = lines.iter().map(|line| cells_to(line, mid, cell)).fold(f64::INFINITY, f64::min);
                if d <= 1.0 {
                    continue;
                }
                let asymmetric_from_rest = [(i, j), (k, l)].into_iter().any(|(p, q)| state(p, q).1 == Some(false));
                let both_stable = [(i, j), (k, l)]
                    .into_iter()
                    .filter(|&(p, q)| state(p, q).1 == Some(false))
                    .all(|(p, q)| symmetric_stable_at(p, ratios[q]));
                if symmetry_changed && asymmetric_from_rest && both_stable {
                    coexisting.push(mid);
                } else {
                    far.push((mid, a, b, d));
                }
            }
        }
    }
    eprintln!(
        "{} × {} atlas: {changes} changes between neighbours, {} where a stable symmetric and an asymmetric \
         attractor coexist: {coexisting:?}",
        sweeps.len(),
        ratios.len(),
        coexisting.len()
    );
    assert!(changes > 0);
    assert!(far.is_empty(), "changes more than one cell from every curve: {far:?}");
    // The coexistence cells lie in the bistable band between the asymmetric fold curve and the
    // symmetry-breaking curve.
    let ratio_at = |kind: CurveKind, p: f64| -> Vec<f64> {
        curves
            .curves
            .iter()
            .filter(|c| c.kind == kind)
            .flat_map(|c| c.points.windows(2))
            .filter(|w| (w[0].value - p) * (w[1].value - p) <= 0.0 && w[0].value != w[1].value)
            .map(|w| {
                w[0].speed_ratio + (w[1].speed_ratio - w[0].speed_ratio) * (p - w[0].value) / (w[1].value - w[0].value)
            })
            .collect()
    };
    for &(p, r) in &coexisting {
        let folds = ratio_at(CurveKind::Fold, p);
        let bps = ratio_at(CurveKind::BranchPoint, p);
        assert!(
            folds.iter().any(|&f| f - ratio_step <= r) && bps.iter().any(|&b| r <= b + ratio_step),
            "({p}, {r}): not between a fold {folds:?} and the branch point {bps:?}"
        );
    }
}

#[test]
fn a_coarse_grid_against_the_curves() {
    grid_against_curves(10.0, 0.1);
}

#[test]
fn the_default_grid_against_the_curves() {
    grid_against_curves(1.0, 0.02);
}

/// `CurvesRecord::speed_ratios_at`: the curve's own point at a seed or range end, linear between
/// points elsewhere, nothing where no curve of the kind reaches.
#[test]
fn the_curves_record_reads_a_curve_at_a_param_value() {
    let request = ops::CurvesRequest { param: ("sweep_deg".into(), 0.0, 60.0), options: CurveOptions::default() };
    let record = ops::curves(&Case::eken_kaya_2015(), &request, &Control::NONE).unwrap();
    let bp = record.curves.iter().find(|c| c.kind == CurveKind::BranchPoint).unwrap();
    let end = bp.points.iter().find(|p| p.value == 60.0).unwrap();
    assert_eq!(record.speed_ratios_at(CurveKind::BranchPoint, 60.0), vec![end.speed_ratio]);
    assert!((end.speed_ratio - 1.6847).abs() < 1e-3, "{}", end.speed_ratio);
    // Between two points: between their speed ratios.
    let (p, q) = (bp.points[bp.points.len() / 2], bp.points[bp.points.len() / 2 + 1]);
    let mid = 0.5 * (p.value + q.value);
    let at = record.speed_ratios_at(CurveKind::BranchPoint, mid);
    assert_eq!(at.len(), 1, "{at:?}");
    assert!((at[0] - 0.5 * (p.speed_ratio + q.speed_ratio)).abs() < 1e-12);
    // The curve starts near 20.7° (at U/U_L = 3): nothing at 0°; the Hopf curve is at 1.
    assert!(record.speed_ratios_at(CurveKind::BranchPoint, 0.0).is_empty());
    let hopf = record.speed_ratios_at(CurveKind::Hopf, 30.0);
    assert!(hopf.len() == 1 && (hopf[0] - 1.0).abs() < 1e-9, "{hopf:?}");
}

/// A stop after the Hopf curve and the first seed value keeps the curves finished.
#[test]
fn a_later_stop_keeps_the_curves_done() {
    use std::sync::atomic::{AtomicBool, Ordering};
    let stop = AtomicBool::new(false);
    let tick = || stop.store(true, Ordering::Relaxed);
    let control = Control { progress: Some(&tick), stop: Some(&stop) };
    let r = ops::CurvesRequest { param: ("sweep_deg".into(), 0.0, 60.0), options: CurveOptions::default() };
    let record = ops::curves(&Case::eken_kaya_2015(), &r, &control).unwrap();
    assert!(record.interrupted);
    assert!(record.curves.iter().any(|c| c.kind == CurveKind::Hopf));
    let full = ops::curves(&Case::eken_kaya_2015(), &r, &Control::NONE).unwrap();
    assert!(!full.interrupted && record.curves.len() < full.curves.len());
    assert_eq!(record.curves[0], full.curves[0], "the Hopf curve is kept whole");
    assert!(ops::Record::table(&record).warnings[0].starts_with("interrupted"));
}

fn with_modes(case: &Case, n: u8) -> Case {
    let mut c = *case;
    c.wing.bending_modes = n;
    c.wing.torsion_modes = n;
    c
}

/// The full 4(N + M)-state point at phase 0 of an orbit of the condensed several-mode balance:
/// every coordinate's harmonics X_l = −D_ll⁻¹ D_ln X_n, the rates ikω X, the lag states
/// X/(ikω + ε_e).
fn full_state<const S: usize>(case: &Case, sol: &sweptwing_core::harmonic_balance::HarmonicBalance) -> [f64; S] {
    use num_complex::Complex64;
    let sys = sweptwing_core::multimode::ModalSystem::new(case).unwrap();
    let condensed = sweptwing_core::multimode::CondensedSystem::new(&sys, sol.speed_normal);
    let w = case.aero.wagner;
    let counts = sys.counts();
    let mut x = [0.0; S];
    for k in (0..=sol.layout.order()).filter(|&k| sol.layout.contains(k)) {
        let f = &sol.fourier;
        let lam = Complex64::new(0.0, k as f64 * sol.omega);
        let xn = |d: usize| Complex64::new(f.cos[d][k], -f.sin[d][k]);
        for (c, &qc) in condensed.expand(lam, xn(0), xn(1)).iter().enumerate() {
            let [a, v, w1, w2] = counts.slots(c);
            x[a] += qc.re;
            x[v] += (lam * qc).re;
            x[w1] += (qc / (lam + w.eps1)).re;
            x[w2] += (qc / (lam + w.eps2)).re;
        }
    }
    x
}

/// The real eigenvalue nearest +1 of the half-period map's Jacobian P, and det(P − I), = ∂φ_{T/2}/∂x about the
/// symmetric orbit of the 2+2 model (RK4 on the full state, central differences). The orbit
/// satisfies x(T/2) = −x(0), so M = (−P)²: the phase mode is P's eigenvalue −1, and a
/// symmetry-breaking multiplier of M at +1 is P's eigenvalue +1 (independent of the even
/// block of the balance): det(P − I) = Π(μ − 1) changes sign exactly where a real μ crosses +1.
fn half_period_multiplier(case: &Case, sol: &sweptwing_core::harmonic_balance::HarmonicBalance) -> (f64, f64) {
    use sweptwing_core::integrate::Rk4;
    use sweptwing_core::modal::ModalModel;
    const S: usize = 16;
    let x = full_state::<S>(case, sol);
    let model = ModalModel::<S>::new(case, sol.speed_normal).unwrap();
    let half = std::f64::consts::PI / sol.omega;
    let steps = 4000;
    let dt = half / steps as f64;
    let flow = |x0: [f64; S]| {
        let mut rk = Rk4::new(model, dt, &x0, false).unwrap();
        let mut y = x0;
        for _ in 0..steps {
            y = rk.step(&y);
        }
        y
    };
    // On the symmetric orbit: half a period lands on −x(0) (to the balance's truncation).
    let size = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let miss = x.iter().zip(&flow(x)).fold(0.0f64, |m, (a, b)| m.max((a + b).abs()));
    assert!(miss < 1e-4 * size, "half a period misses −x(0) by {miss:e} (size {size})");
    let h = 1e-6 * size;
    let mut p = nalgebra::DMatrix::<f64>::zeros(S, S);
    for c in 0..S {
        let (mut a, mut b) = (x, x);
        a[c] += h;
        b[c] -= h;
        let (fa, fb) = (flow(a), flow(b));
        for r in 0..S {
            p[(r, c)] = (fa[r] - fb[r]) / (2.0 * h);
        }
    }
    let near = p
        .complex_eigenvalues()
        .iter()
        .filter(|mu| mu.im.abs() < 1e-9)
        .map(|mu| mu.re)
        .min_by(|a, b| (a - 1.0).abs().total_cmp(&(b - 1.0).abs()))
        .unwrap();
    let det = (p - nalgebra::DMatrix::<f64>::identity(S, S)).determinant();
    (near, det)
}

/// `symmetry_breaking_at` with two modes of each at 60°: the first sign change of the even
/// block's signed smallest singular value along the 2+2 branch brackets the speed it finds,
/// and the half-period map of the full 16-state model (RK4) has its symmetry-breaking
/// multiplier cross +1 there; 1+1 is the single-mode answer, 3+3 lies near 2+2.
#[test]
fn symmetry_breaking_with_several_modes() {
    use sweptwing_core::curves::{even_block_test, symmetry_breaking_at};
    let base = swept(&Case::eken_kaya_2015(), 60.0);
    let options = BranchOptions { stability: false, set: HarmonicSet::Odd, to: 1.8, ..BranchOptions::default() };
    let mut found = Vec::new();
    for n in [1u8, 2, 3] {
        let case = with_modes(&base, n);
        let b = branch(&case, &options).unwrap();
        let fl = b.flutter.speed;
        let mut last: Option<(f64, f64)> = None;
        let mut at = None;
        for p in &b.points {
            let Some(sol) = p.solution.as_ref() else { continue };
            let g = even_block_test(&case, sol, p.speed).unwrap();
            if let Some((prev, ratio)) = last
                && prev * g < 0.0
            {
                let (speed, orbit) = symmetry_breaking_at(&case, sol, p.speed).unwrap().expect("a symmetric orbit");
                let r = speed / fl;
                let (lo, hi) = (ratio.min(p.speed_ratio), ratio.max(p.speed_ratio));
                assert!((lo..=hi).contains(&r), "{n}+{n}: {r} outside the sign change {lo}..{hi}");
                assert!(orbit.extent().mean.abs() < 1e-9);
                at = Some((speed, orbit));
                break;
            }
            last = Some((g, p.speed_ratio));
        }
        let (speed, orbit) = at.unwrap_or_else(|| panic!("{n}+{n}: no sign change of the even block"));
        eprintln!("{n}+{n} at 60°: symmetry breaking at U/U_L = {:.6}", speed / fl);
        found.push((speed / fl, speed, orbit));
    }
    // The single-mode value (the_branch_point_curve's shooting reference 1.6855).
    assert!((found[0].0 - 1.6855).abs() < 2e-3, "1+1: {}", found[0].0);
    // 2+2 against the half-period map: P's multiplier crosses +1 across the speed.
    // The orbit to H = 17 (at H = 9 its 66° pitch misses −x(0) by ~1e-4 of its size), then
    // the point again.
    let case = with_modes(&base, 2);
    let mut guess = found[1].2;
    guess.layout = Layout::new(HarmonicSet::Odd, 17).unwrap();
    let (speed, ref orbit) = symmetry_breaking_at(&case, &guess, found[1].1).unwrap().unwrap();
    eprintln!("2+2 at 60°, H = 17: U/U_L = {:.6}", speed / found[1].1 * found[1].0);
    assert!((speed / found[1].1 - 1.0).abs() < 2e-3, "H = 9 → 17 moves it by {}", speed / found[1].1 - 1.0);
    let sys = sweptwing_core::multimode::ModalSystem::new(&case).unwrap();
    let multiplier = |factor: f64| {
        let un = speed * factor * case.cos_sweep();
        let condensed = sweptwing_core::multimode::CondensedSystem::new(&sys, un);
        let sol = solve(&condensed, orbit, &HbOptions::default()).unwrap();
        half_period_multiplier(&case, &sol)
    };
    let ((_, below), (at, _), (_, above)) = (multiplier(1.0 - 2e-3), multiplier(1.0), multiplier(1.0 + 2e-3));
    eprintln!("2+2: half-period multiplier {at:.6} at the point; det(P − I) {below:.3e} below, {above:.3e} above");
    assert!((at - 1.0).abs() < 1e-3, "2+2: multiplier {at} at the point");
    assert!(below * above < 0.0, "2+2: det(P − I) {below} below, {above} above");
    // The higher modes move it (so the condensation carries something), 3+3 less than 2+2 did.
    assert!((found[1].0 - found[0].0).abs() > 1e-2);
    assert!((found[2].0 - found[1].0).abs() < (found[1].0 - found[0].0).abs());
}

/// With two modes of each the Hopf curve over 0°–60° is the several-mode flutter point at
/// every sweep (det of the condensed dynamic matrix at iω against the eigenvalues of the
/// 16-state J), and its first Lyapunov coefficient at 30° predicts the slope of the 2+2
/// branch, ρ − 1 ≈ −ω l₁ a²/(4σ′).
#[test]
fn the_several_mode_hopf_curve_is_the_several_mode_flutter() {
    use sweptwing_core::multimode::{ModalSystem, flutter_of as flutter_several};
    let case = with_modes(&Case::eken_kaya_2015(), 2);
    let field = sweptwing_core::fields::field("sweep_deg").unwrap();
    let options = CurveOptions { seeds: 2, to: 1.05, ..CurveOptions::default() };
    let curves = sweptwing_core::curves::curves(&case, field, (0.0, 60.0), &options, &Control::NONE).unwrap();
    let hopf = only(&curves, CurveKind::Hopf);
    assert_eq!(hopf.len(), 1);
    let points = &hopf[0].points;
    assert!(points.len() >= 25, "{} points", points.len());
    assert_eq!((points[0].value, points.last().unwrap().value), (0.0, 60.0));
    let mut worst: f64 = 0.0;
    for p in points {
        let c = swept(&case, p.value);
        let f = flutter_several(&ModalSystem::new(&c).unwrap(), &FlutterOptions::default()).unwrap();
        let rel = (p.speed - f.speed).abs() / f.speed;
        worst = worst.max(rel);
        assert!(rel < 1e-8, "at {}°: curve {} vs 2+2 flutter {}", p.value, p.speed, f.speed);
        assert!((p.frequency_ratio - f.frequency_ratio).abs() < 1e-7 * f.frequency_ratio);
        assert!(p.lyapunov.is_some_and(|l| l < 0.0), "at {}°: l1 {:?}", p.value, p.lyapunov);
    }
    // 1+1 differs (the higher modes carry something).
    let one = flutter_of(&Aeroelastic::new(&swept(&Case::eken_kaya_2015(), 60.0)).unwrap(), &FlutterOptions::default());
    let last = points.last().unwrap();
    assert!((last.speed / one.unwrap().speed - 1.0).abs() > 1e-3);
    eprintln!("2+2 Hopf curve: {} points, largest relative difference in speed {worst:.2e}", points.len());
    // l₁ against the branch at 30°.
    let c = swept(&case, 30.0);
    let sys = ModalSystem::new(&c).unwrap();
    let fl = flutter_several(&sys, &FlutterOptions::default()).unwrap();
    let omega = fl.eigenvalue.im;
    let l1 = sweptwing_core::curves::hopf::lyapunov_several(&sys, fl.speed_normal, omega).unwrap();
    let h = 1e-5;
    let re = |r: f64| {
        let ev = sys.eigenvalues(r * fl.speed_normal).unwrap();
        ev.iter().min_by(|a, b| (*a - fl.eigenvalue).norm().total_cmp(&(*b - fl.eigenvalue).norm())).unwrap().re
    };
    let sigma = (re(1.0 + h) - re(1.0 - h)) / (2.0 * h);
    let predicted = -omega * l1 / (4.0 * sigma);
    let b = branch(&c, &BranchOptions { stability: false, to: 1.2, ..BranchOptions::default() }).unwrap();
    let rel = (predicted - b.hopf_coefficient).abs() / b.hopf_coefficient.abs();
    eprintln!("2+2 at 30°: l1 {l1:.6e}, predicted c {predicted:.6e}, branch {:.6e}, rel {rel:.1e}", b.hopf_coefficient);
    assert!(rel < 1e-3, "predicted {predicted} vs branch {}", b.hopf_coefficient);
}

/// The 2+2 limit-cycle curves over 55°–60°: at 60° the fold curves pass through the folds of
/// the 2+2 branch (stability off) and the symmetry-breaking curve through
/// `symmetry_breaking_at`'s point.
#[test]
fn several_mode_fold_and_branch_point_curves_agree_with_the_branch() {
    let case = with_modes(&Case::eken_kaya_2015(), 2);
    let field = sweptwing_core::fields::field("sweep_deg").unwrap();
    let options = CurveOptions { seeds: 2, to: 1.24, ..CurveOptions::default() };
    let curves = sweptwing_core::curves::curves(&case, field, (55.0, 60.0), &options, &Control::NONE).unwrap();
    let at60 = |c: &Curve| c.points.iter().find(|p| p.value == 60.0).map(|p| p.speed_ratio);
    let c60 = swept(&case, 60.0);
    let b = branch(&c60, &BranchOptions { stability: false, to: 1.24, ..BranchOptions::default() }).unwrap();
    let folds: Vec<f64> = b.points.iter().filter(|p| p.label == Some(Label::Fold)).map(|p| p.speed_ratio).collect();
    assert!(folds.len() >= 2, "folds of the 2+2 branch: {folds:?}");
    let symmetric_folds: Vec<f64> = only(&curves, CurveKind::Fold)
        .into_iter()
        .filter(|c| c.points.iter().all(|p| p.mean_deg.abs() < 1e-9))
        .filter_map(at60)
        .collect();
    for f in &folds {
        let near = symmetric_folds.iter().map(|r| (r - f).abs()).fold(f64::INFINITY, f64::min);
        eprintln!("2+2 at 60°: branch fold at U/U_L = {f:.6}, nearest fold curve {near:.1e} away");
        assert!(near < 1e-6, "branch fold {f} vs fold curves {symmetric_folds:?}");
    }
    // Inside the range, away from the seeds: the fold curves' points are folds of the branch
    // at their own sweep.
    for c in only(&curves, CurveKind::Fold).into_iter().filter(|c| c.points.iter().all(|p| p.mean_deg.abs() < 1e-9)) {
        let p = c.points.iter().min_by(|p, q| (p.value - 57.5).abs().total_cmp(&(q.value - 57.5).abs())).unwrap();
        assert!(p.value > 55.5 && p.value < 59.5, "{}", p.value);
        let options = BranchOptions { stability: false, to: 1.3, ..BranchOptions::default() };
        let bb = branch(&swept(&case, p.value), &options).unwrap();
        let near = bb
            .points
            .iter()
            .filter(|q| q.label == Some(Label::Fold))
            .map(|q| (q.speed_ratio - p.speed_ratio).abs())
            .fold(f64::INFINITY, f64::min);
        eprintln!("2+2 at {:.4}°: fold curve at U/U_L = {:.6}, branch fold {near:.1e} away", p.value, p.speed_ratio);
        assert!(near < 1e-5, "{}°: fold curve {} vs the branch's folds", p.value, p.speed_ratio);
    }
    let bp: Vec<f64> = only(&curves, CurveKind::BranchPoint).into_iter().filter_map(at60).collect();
    assert_eq!(bp.len(), 1, "{bp:?}");
    let near = b
        .points
        .iter()
        .filter(|p| p.solution.is_some())
        .min_by(|p, q| (p.speed_ratio - bp[0]).abs().total_cmp(&(q.speed_ratio - bp[0]).abs()));
    let p = near.unwrap();
    let (speed, _) =
        sweptwing_core::curves::symmetry_breaking_at(&c60, p.solution.as_ref().unwrap(), p.speed).unwrap().unwrap();
    let want = speed / b.flutter.speed;
    eprintln!("2+2 at 60°: branch-point curve {:.8}, symmetry_breaking_at {want:.8}", bp[0]);
    assert!((bp[0] - want).abs() < 1e-8);
}

/// With 2+2 modes the torus (Neimark–Sacker) point of the 60° branch continues in sweep, its
/// Floquet test on the several-mode monodromy matrix: the curve passes through the label of
/// the branch (with its stability) at 60° and at an interior sweep.
#[test]
fn several_mode_torus_curve_agrees_with_the_branch() {
    let case = with_modes(&Case::eken_kaya_2015(), 2);
    let field = sweptwing_core::fields::field("sweep_deg").unwrap();
    let options = CurveOptions { seeds: 2, to: 1.22, ..CurveOptions::default() };
    let curves = sweptwing_core::curves::curves(&case, field, (59.5, 60.0), &options, &Control::NONE).unwrap();
    let torus = only(&curves, CurveKind::NeimarkSacker);
    assert!(!torus.is_empty(), "no torus curve with 2+2 modes at 59.5°–60°");
    let labels = |sweep: f64| -> Vec<f64> {
        let b = branch(&swept(&case, sweep), &BranchOptions { to: 1.22, ..BranchOptions::default() }).unwrap();
        b.points.iter().filter(|p| p.label == Some(Label::NeimarkSacker)).filter_map(|p| p.label_at).collect()
    };
    let mut checked = 0;
    for target in [60.0, 59.75] {
        let p = torus
            .iter()
            .flat_map(|c| c.points.iter())
            .min_by(|p, q| (p.value - target).abs().total_cmp(&(q.value - target).abs()))
            .unwrap();
        assert!((p.value - target).abs() < 0.1, "no torus point near {target}°: nearest {}", p.value);
        let near = labels(p.value).iter().map(|r| (r - p.speed_ratio).abs()).fold(f64::INFINITY, f64::min);
        eprintln!("2+2 at {:.4}°: torus curve at U/U_L = {:.6}, branch label {near:.1e} away", p.value, p.speed_ratio);
        assert!(near < 1e-3, "{}°: torus curve {} vs the branch's labels", p.value, p.speed_ratio);
        checked += 1;
    }
    assert_eq!(checked, 2);
}
