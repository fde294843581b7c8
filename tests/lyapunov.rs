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

fn with_modes(case: &Case, n: u8) -> Case {
    let mut c = *case;
    c.wing.bending_modes = n;
    c.wing.torsion_modes = n;
    c
}

/// Two modes of each (the 16-state model and its Jacobian): at rest the exponent is the
/// least-stable eigenvalue of the several-mode J, on eken-kaya-2015's period-1 LCO at 1.2 U_L
/// it is neutral.
#[test]
fn with_several_modes_the_exponent_is_the_eigenvalue_at_rest_and_zero_on_a_cycle() {
    use sweptwing_core::multimode::{ModalSystem, flutter_of as flutter_several};
    let case = with_modes(&Case::eken_kaya_2015(), 2);
    let (record, l) = exponent(&case, 0.6);
    assert_eq!(record.lco.kind, sweptwing_core::lco::LcoKind::Equilibrium);
    let sys = ModalSystem::new(&case).unwrap();
    let fl = flutter_several(&sys, &FlutterOptions::default()).unwrap();
    let lead = sys.eigenvalues(0.6 * fl.speed_normal).unwrap().iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max);
    eprintln!("2+2 at 0.6 U_L: Lyapunov {l:.6e}, least-stable Re λ {lead:.6e}");
    let bound = 2.0 / sweptwing_core::lyapunov::DEFAULT_DURATION;
    assert!(l < 0.0 && (l - lead).abs() < bound, "{l} vs {lead}");
    let (record, l) = exponent(&case, 1.2);
    assert_eq!(record.lco.kind, sweptwing_core::lco::LcoKind::Lco);
    assert_eq!(record.lco.period_k, 1);
    eprintln!("2+2 at 1.2 U_L: Lyapunov {l:.3e} per τ");
    assert!(l.abs() < sweptwing_core::lco::NEUTRAL_EXPONENT, "{l}");
}

/// One mode of each through the several-mode path (ModalModel<8>) gives the single-mode
/// exponent, at rest, on a cycle and with freeplay, from the same state.
#[test]
fn one_mode_each_through_the_several_mode_path_is_the_single_mode_exponent() {
    use sweptwing_core::lyapunov::{LyapunovOptions, modal_exponent, model_exponent};
    use sweptwing_core::modal::ModalModel;
    let o = LyapunovOptions { dt: 0.05, transient: 500.0, duration: 5000.0 };
    let cases = [
        (Case::lee_1997(), 0.8),
        (Case::lee_1997(), 1.5),
        (Case::eken_kaya_2015(), 1.2),
        // Freeplay: the event-located steps carry the tangent through the gap's edges.
        (Case::lee_1997_freeplay(), 0.8),
    ];
    for (case, ratio) in cases {
        let sys = Aeroelastic::new(&case).unwrap();
        let fl = flutter_of(&sys, &FlutterOptions::default()).unwrap();
        let model = sys.at_speed_normal(ratio * fl.speed_normal).unwrap();
        let mut x0 = [0.0; 8];
        x0[2] = 3f64.to_radians();
        x0[0] = 0.01;
        let one = model_exponent(&model, &x0, &o).unwrap();
        let several = modal_exponent(&ModalModel::<8>::new(&case, ratio * fl.speed_normal).unwrap(), &x0, &o).unwrap();
        eprintln!("at {ratio} U_L: single {one:.9e}, several-mode path {several:.9e}");
        assert!((one - several).abs() < 1e-9 * (1.0 + one.abs()), "{one} vs {several}");
    }
}
