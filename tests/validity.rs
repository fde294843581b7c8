//! The validity flag of every LCO record: an orbit whose peak pitch |mean| + amplitude is within
//! `MAX_VALID_PITCH_DEG` (15°) is valid, one beyond it is not, and every record says so alike.

use sweptwing_core::Case;
use sweptwing_core::lco::{MAX_VALID_PITCH_DEG, within_validity};
use sweptwing_core::ops::{self, Control, Record, Speed, Table, Value};

/// The `valid` column of a table, checked against the amplitude and mean columns of each row.
fn valid_column(t: &Table) -> Vec<bool> {
    let (a, m, v) = (t.index("amplitude_deg").unwrap(), t.index("mean_deg").unwrap(), t.index("valid").unwrap());
    t.rows
        .iter()
        .map(|r| {
            let Value::Bool(valid) = r[v] else { panic!("valid is not a flag: {:?}", r[v]) };
            let (amp, mean) = (r[a].as_f64().unwrap_or(f64::NAN), r[m].as_f64().unwrap_or(f64::NAN));
            assert_eq!(valid, amp.abs() + mean.abs() <= MAX_VALID_PITCH_DEG, "amplitude {amp}, mean {mean}");
            valid
        })
        .collect()
}

#[test]
fn the_limit_is_fifteen_degrees_of_peak_pitch() {
    assert_eq!(MAX_VALID_PITCH_DEG, 15.0);
    assert!(within_validity(15.0, 0.0) && within_validity(10.0, -5.0));
    assert!(!within_validity(15.0 + 1e-9, 0.0) && !within_validity(10.0, 5.5));
    assert!(!within_validity(f64::INFINITY, 0.0) && !within_validity(1.0, f64::NAN));
}

#[test]
fn a_small_orbit_is_valid_and_a_large_one_is_not() {
    let case = Case::eken_kaya_2015();
    let at = |ratio: f64| {
        let request = ops::LcoRequest { speed: Speed::Ratio(ratio), ..Default::default() };
        ops::lco(&case, &request, &Control::NONE).unwrap()
    };
    let (small, large) = (at(1.03), at(1.2));
    assert!(small.lco.amplitude_deg < 10.0, "{}", small.lco.amplitude_deg);
    assert!(large.lco.amplitude_deg > 20.0, "{}", large.lco.amplitude_deg);
    assert_eq!(valid_column(&small.table()), [true]);
    assert_eq!(valid_column(&large.table()), [false]);
}

#[test]
fn harmonic_balance_and_the_branch_flag_their_orbits() {
    let case = Case::eken_kaya_2015();
    for (ratio, valid) in [(1.03, true), (1.2, false)] {
        let request = ops::HbRequest { speed: Speed::Ratio(ratio), ..Default::default() };
        let hb = ops::hb(&case, &request, &Control::NONE).unwrap();
        assert_eq!(valid_column(&hb.table()), [valid], "U/U_L = {ratio}");
    }
    let request = ops::BranchRequest { to: 1.5, stability: false, ..Default::default() };
    let branch = ops::branch(&case, &request, &Control::NONE).unwrap();
    let flags = valid_column(&branch.table());
    // From the Hopf point (zero amplitude) up to 1.5 U_L (about 45°): valid, then not, once.
    assert!(flags[0] && !flags[flags.len() - 1], "{flags:?}");
    assert_eq!(flags.windows(2).filter(|w| w[0] != w[1]).count(), 1, "{flags:?}");
}

#[test]
fn the_atlas_flags_its_points_and_leaves_unrun_ones_null() {
    let case = Case::eken_kaya_2015();
    let request =
        ops::AtlasRequest::at(("sweep_deg".into(), vec![0.0, 60.0]), ops::AtlasSpeeds::Ratios(vec![1.02, 1.5]));
    let t = ops::atlas(&case, &request, &Control::NONE).unwrap().table();
    assert_eq!(valid_column(&t), [true, false, true, false]);
    // A point not run (no flutter speed) has no orbit to judge: null, not false.
    let mut record = ops::atlas(&case, &request, &Control::NONE).unwrap();
    record.points[0].lco = None;
    let v = record.table().index("valid").unwrap();
    assert_eq!(record.rows()[0][v], Value::Null);
}

#[test]
fn the_bifurcation_diagram_judges_each_maximum() {
    let mut case = Case::eken_kaya_2015();
    case.wing.sweep_deg = 60.0;
    let request = ops::BifurcationRequest {
        speed_ratios: vec![1.02, 1.5],
        direction: ops::Direction::FromRest,
        tau_end: 10_000.0,
        batched: false,
    };
    let t = ops::bifurcation(&case, &request, &Control::NONE).unwrap().table();
    let (r, a, m, v) = (
        t.index("speed_ratio").unwrap(),
        t.index("alpha_deg").unwrap(),
        t.index("mean_deg").unwrap(),
        t.index("valid").unwrap(),
    );
    let mut seen = [false; 2];
    for row in &t.rows {
        let (alpha, mean) = (row[a].as_f64().unwrap(), row[m].as_f64().unwrap());
        let expected = within_validity(alpha - mean, mean);
        assert_eq!(row[v], Value::Bool(expected));
        seen[usize::from(row[r].as_f64().unwrap() > 1.2)] = true;
        assert_eq!(expected, row[r].as_f64().unwrap() < 1.2, "{row:?}");
    }
    assert_eq!(seen, [true, true]);
}

#[test]
fn the_curves_flag_their_orbits() {
    let case = Case::eken_kaya_2015();
    let options = sweptwing_core::curves::CurveOptions { harmonics: 5, to: 2.0, seeds: 2, max_points: 20 };
    let request = ops::CurvesRequest { param: ("sweep_deg".into(), 50.0, 60.0), options };
    let t = ops::curves(&case, &request, &Control::NONE).unwrap().table();
    let flags = valid_column(&t);
    // The Hopf curve (zero amplitude) is valid; the symmetry-breaking curve near 1.7 U_L is not.
    let kind = t.index("curve").unwrap();
    let of = |name: &'static str| {
        t.rows.iter().zip(&flags).filter(move |(r, _)| r[kind] == Value::text(name)).map(|(_, v)| *v)
    };
    assert!(of("hopf").count() > 0 && of("hopf").all(|v| v));
    assert!(of("branch-point").count() > 0 && of("branch-point").all(|v| !v));
}
