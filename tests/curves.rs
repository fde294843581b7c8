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
