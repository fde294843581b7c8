//! Every bad case field is rejected with an error that names it.

use sweptwing_core::{Case, Error, LiftSlope};

fn field_of(case: &Case) -> &'static str {
    match case.validate() {
        Err(Error::InvalidField { field, .. }) => field,
        other => panic!("expected an invalid field, got {other:?}"),
    }
}

#[test]
fn each_bad_field_is_named() {
    type Edit = fn(&mut Case);
    let cases: &[(&str, Edit)] = &[
        ("section.mu", |c| c.section.mu = 0.0),
        ("section.mu", |c| c.section.mu = f64::NAN),
        ("section.a", |c| c.section.a = 1.5),
        ("section.x_alpha", |c| c.section.x_alpha = f64::INFINITY),
        ("section.r_alpha", |c| c.section.r_alpha = -0.5),
        ("section.omega_ratio", |c| c.section.omega_ratio = 0.0),
        ("section.zeta_xi", |c| c.section.zeta_xi = -0.01),
        ("section.zeta_alpha", |c| c.section.zeta_alpha = f64::NAN),
        ("springs.beta_xi", |c| c.springs.beta_xi = 0.0),
        ("springs.gamma_xi", |c| c.springs.gamma_xi = f64::NAN),
        ("springs.beta_alpha", |c| c.springs.beta_alpha = -1.0),
        ("springs.gamma_alpha", |c| c.springs.gamma_alpha = f64::INFINITY),
        ("wing.sweep_deg", |c| c.wing.sweep_deg = 90.0),
        ("wing.sweep_deg", |c| c.wing.sweep_deg = -91.0),
        ("wing.span_ratio", |c| c.wing.span_ratio = 0.0),
        ("wing.bending_root", |c| c.wing.bending_root = -1.0),
        ("aero.lift_slope", |c| c.aero.lift_slope = LiftSlope::Value(0.0)),
        ("aero.section_lift_slope", |c| c.aero.section_lift_slope = f64::NAN),
        ("aero.aspect_ratio", |c| c.aero.aspect_ratio = 0.0),
        ("aero.wagner.psi1", |c| c.aero.wagner.psi1 = -0.1),
        ("aero.wagner.psi2", |c| c.aero.wagner.psi2 = 0.9),
        ("aero.wagner.eps1", |c| c.aero.wagner.eps1 = 0.0),
        ("aero.wagner.eps2", |c| c.aero.wagner.eps2 = -0.3),
        ("reference.b_omega_alpha", |c| c.reference.b_omega_alpha = Some(0.0)),
        ("initial.alpha_deg", |c| c.initial.alpha_deg = f64::NAN),
    ];
    for (want, edit) in cases {
        let mut c = Case::eken_kaya_2015();
        edit(&mut c);
        assert_eq!(field_of(&c), *want);
        let msg = c.validate().unwrap_err().to_string();
        assert!(msg.starts_with(want) && msg.contains("must"), "{msg}");
    }
}

#[test]
fn presets_are_valid() {
    for name in sweptwing_core::case::PRESETS {
        Case::preset(name).unwrap().validate().unwrap();
    }
}

#[test]
fn mass_matrix_must_be_positive_definite() {
    // Section modes: r_α² ≤ x_α² means a negative inertia about the centre of mass.
    let mut c = Case::lee_1997();
    c.section.x_alpha = 0.6;
    assert!(matches!(c.validate(), Err(Error::MassMatrixNotPositiveDefinite { .. })));
    c.section.x_alpha = 0.49;
    c.validate().unwrap();
}

#[test]
fn bad_speeds_and_steps_are_errors_not_nan() {
    let sys = sweptwing_core::model::Aeroelastic::new(&Case::lee_1997()).unwrap();
    for u in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(sys.at_speed(u), Err(Error::InvalidArgument { name: "speed", .. })));
    }
    let m = sys.at_speed(3.0).unwrap();
    let x0 = [0.0; 8];
    for dt in [0.0, -0.1, f64::NAN] {
        assert!(sweptwing_core::integrate::Rk4::new(m, dt, &x0, true).is_err());
    }
}
