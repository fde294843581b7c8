//! The largest Lyapunov exponent of the aeroelastic model: at rest it is the least-stable
//! eigenvalue's real part (an independent result: the Schur eigenvalues of the linear
//! system), on a limit cycle zero. (Lorenz, with its known 0.906, is tested in the core.)

use sweptwing_core::Case;
use sweptwing_core::flutter::{FlutterOptions, eigenvalues, flutter_of};
use sweptwing_core::model::Aeroelastic;
use sweptwing_core::ops::{self, Control, LcoRequest, Speed};

fn exponent(case: &Case, ratio: f64) -> (ops::LcoRecord, f64) {
    let r = LcoRequest { speed: Speed::Ratio(ratio), lyapunov: true, ..LcoRequest::default() };
    let record = ops::lco(case, &r, &Control::NONE).unwrap();
    let l = record.lyapunov.flatten().unwrap();
    (record, l)
}

#[test]
fn at_rest_the_exponent_is_the_least_stable_eigenvalue() {
    for (case, ratio) in [(Case::lee_1997(), 0.8), (Case::eken_kaya_2015(), 0.6)] {
        let (record, l) = exponent(&case, ratio);
        assert_eq!(record.lco.kind, sweptwing_core::lco::LcoKind::Equilibrium);
        let sys = Aeroelastic::new(&case).unwrap();
        let fl = flutter_of(&sys, &FlutterOptions::default()).unwrap();
        let model = sys.at_speed(ratio * fl.speed).unwrap();
        let lead = eigenvalues(&model).unwrap().iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max);
        eprintln!("at {ratio} U_L: Lyapunov {l:.6e}, least-stable Re λ {lead:.6e}");
        // Benettin's average over T errs by O(1/T): the tangent vector's log-size swings by a few
        // units as it turns in the plane of the least-stable complex pair.
        let bound = 2.0 / sweptwing_core::lyapunov::DEFAULT_DURATION;
        assert!(l < 0.0 && (l - lead).abs() < bound, "{l} vs {lead}");
    }
}

#[test]
fn on_a_limit_cycle_the_exponent_is_zero() {
    for ratio in [1.5, 2.0] {
        let (record, l) = exponent(&Case::lee_1997(), ratio);
        assert_eq!(record.lco.kind, sweptwing_core::lco::LcoKind::Lco);
        eprintln!("lee-1997 at {ratio} U_L: Lyapunov {l:.3e} per τ");
        assert!(l.abs() < 1e-3, "{l}");
    }
}

#[test]
fn the_column_appears_only_when_asked_for() {
    use sweptwing_core::ops::Record;
    let r = LcoRequest { speed: Speed::Ratio(1.5), ..LcoRequest::default() };
    let plain = ops::lco(&Case::lee_1997(), &r, &Control::NONE).unwrap();
    assert!(plain.lyapunov.is_none() && plain.table().index("lyapunov").is_none());
    let (with, _) = exponent(&Case::lee_1997(), 1.5);
    let t = with.table();
    assert_eq!(t.columns.len(), plain.table().columns.len() + 1);
    assert_eq!(t.rows[0].len(), t.columns.len());
    assert!(t.index("lyapunov").is_some());
}
