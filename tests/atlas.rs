//! The atlas: every grid point is the single-point LCO measurement bit for bit, in grid order,
//! identical on one and two threads; its reduced frequency is (ω/ω_α)/U*.

use sweptwing_core::ops::{
    self, AtlasRecord, AtlasRequest, AtlasSpeeds, Control, LcoRequest, NO_FLUTTER, Record, Speed,
};
use sweptwing_core::{Case, Error};

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(f)
}

const SWEEPS: [f64; 3] = [0.0, 30.0, 60.0];
const RATIOS: [f64; 3] = [0.9, 1.5, 2.0];

fn coarse(speeds: AtlasSpeeds) -> AtlasRequest {
    AtlasRequest::at(("sweep_deg".into(), SWEEPS.to_vec()), speeds)
}

/// Every motion field of two measurements, bit for bit (NaN included).
fn assert_same_lco(a: &sweptwing_core::lco::Lco, b: &sweptwing_core::lco::Lco, at: &str) {
    assert_eq!(a.kind, b.kind, "{at}");
    assert_eq!(a.amplitude_deg.to_bits(), b.amplitude_deg.to_bits(), "{at}");
    assert_eq!(a.mean_deg.to_bits(), b.mean_deg.to_bits(), "{at}");
    assert_eq!(a.plunge_amplitude.to_bits(), b.plunge_amplitude.to_bits(), "{at}");
    assert_eq!(a.frequency_ratio.map(f64::to_bits), b.frequency_ratio.map(f64::to_bits), "{at}");
    assert_eq!(a.period_k, b.period_k, "{at}");
    assert_eq!(a.converged, b.converged, "{at}");
    assert_eq!(a.tau_end.to_bits(), b.tau_end.to_bits(), "{at}");
}

fn check_against_lco(case: &Case, record: &AtlasRecord, speeds: &[f64], free: bool) {
    assert_eq!(record.points.len(), SWEEPS.len() * speeds.len());
    assert_eq!(record.requested, record.points.len());
    for (i, p) in record.points.iter().enumerate() {
        // Grid order: the param outer, the speed inner.
        let (sweep, s) = (SWEEPS[i / speeds.len()], speeds[i % speeds.len()]);
        assert_eq!(p.value, sweep);
        let mut c = *case;
        c.wing.sweep_deg = sweep;
        let speed = if free { Speed::Free(s) } else { Speed::Ratio(s) };
        let single = ops::lco(&c, &LcoRequest { speed, ..LcoRequest::default() }, &Control::NONE).unwrap();
        let at = format!("sweep {sweep}, speed {s}");
        assert_eq!(p.speed, Some(single.speed.speed), "{at}");
        assert_eq!(p.speed_ratio, single.speed.speed_ratio, "{at}");
        assert_same_lco(p.lco.as_ref().unwrap(), &single.lco, &at);
    }
}

#[test]
fn atlas_points_are_the_lco_measurement_bit_for_bit_on_one_and_two_threads() {
    let case = Case::eken_kaya_2015();
    let request = coarse(AtlasSpeeds::Ratios(RATIOS.to_vec()));
    let run = || ops::atlas(&case, &request, &Control::NONE);
    let (one, two) = (in_pool(1, run).unwrap(), in_pool(2, run).unwrap());
    assert_eq!(one.rows(), two.rows());
    assert_eq!(one.points.len(), two.points.len());
    for (a, b) in one.points.iter().zip(&two.points) {
        assert_eq!((a.value, a.speed, a.speed_ratio), (b.value, b.speed, b.speed_ratio));
        assert_same_lco(a.lco.as_ref().unwrap(), b.lco.as_ref().unwrap(), "threads");
    }
    check_against_lco(&case, &one, &RATIOS, false);
    // The grid holds rest below flutter and LCOs above it.
    let kinds: Vec<_> = one.points.iter().map(|p| p.lco.unwrap().kind.as_str()).collect();
    assert_eq!(kinds.iter().filter(|k| **k == "equilibrium").count(), 3, "{kinds:?}");
    assert_eq!(kinds.iter().filter(|k| **k == "lco").count(), 6, "{kinds:?}");
}

#[test]
fn atlas_at_free_speeds_is_the_lco_measurement_at_those_speeds() {
    let case = Case::eken_kaya_2015();
    let speeds = [3.0, 6.0, 9.0];
    let record = ops::atlas(&case, &coarse(AtlasSpeeds::Free(speeds.to_vec())), &Control::NONE).unwrap();
    check_against_lco(&case, &record, &speeds, true);
}

#[test]
fn reduced_frequency_is_the_frequency_ratio_per_free_stream_speed() {
    let case = Case::eken_kaya_2015();
    let record = ops::atlas(&case, &coarse(AtlasSpeeds::Ratios(RATIOS.to_vec())), &Control::NONE).unwrap();
    let table = record.table();
    let col = |name: &str| table.column(name).unwrap().map(|v| v.as_f64()).collect::<Vec<_>>();
    let (fr, k, u) = (col("frequency_ratio"), col("reduced_frequency"), col("speed"));
    let mut oscillating = 0;
    for i in 0..table.rows.len() {
        match fr[i] {
            // ω b/U∞ = (ω/ω_α) · b ω_α/U∞ = (ω/ω_α)/U*.
            Some(f) => {
                assert_eq!(k[i], Some(f / u[i].unwrap()), "row {i}");
                oscillating += 1;
            }
            None => assert_eq!(k[i], None, "row {i}: no oscillation, no reduced frequency"),
        }
    }
    assert_eq!(oscillating, 6);
}

#[test]
fn atlas_columns_are_named_after_the_param_in_grid_order() {
    let case = Case::eken_kaya_2015();
    let request = AtlasRequest {
        tau_end: 200.0,
        ..AtlasRequest::at(("wing.sweep_deg".into(), vec![0.0, 45.0]), AtlasSpeeds::Ratios(vec![0.5]))
    };
    let table = ops::atlas(&case, &request, &Control::NONE).unwrap().table();
    let names: Vec<_> = table.columns.iter().map(|c| c.name).collect();
    assert_eq!(
        names,
        [
            "sweep_deg",
            "speed_ratio",
            "speed",
            "kind",
            "amplitude_deg",
            "mean_deg",
            "plunge_amplitude",
            "frequency_ratio",
            "reduced_frequency",
            "period_k",
            "converged",
            "valid"
        ]
    );
    assert_eq!(table.columns[0].unit, "deg");
    assert_eq!(table.rows.len(), 2);
    for row in &table.rows {
        assert_eq!(row.len(), names.len());
    }
    assert_eq!(table.column("sweep_deg").unwrap().map(|v| v.as_f64().unwrap()).collect::<Vec<_>>(), [0.0, 45.0]);
}

#[test]
fn points_without_a_flutter_speed_are_no_flutter_rows_for_ratios_and_run_for_free_speeds() {
    // The Lee section with its centre of mass ahead of the elastic axis has no flutter point.
    let case = Case::lee_1997();
    let param = ("x_alpha".to_string(), vec![-0.1, 0.25]);
    let ratios = AtlasRequest::at(param.clone(), AtlasSpeeds::Ratios(vec![1.2]));
    let record = ops::atlas(&case, &ratios, &Control::NONE).unwrap();
    assert_eq!(record.points.len(), 2);
    let none = &record.points[0];
    assert_eq!((none.speed, none.speed_ratio, none.lco), (None, None, None));
    let row = &record.rows()[0];
    assert_eq!(row[3], ops::Value::text(NO_FLUTTER));
    assert!(row.iter().enumerate().all(|(i, v)| i == 0 || i == 3 || i == 9 || *v == ops::Value::Null), "{row:?}");
    assert_eq!(record.points[1].lco.unwrap().kind.as_str(), "lco");
    // At a free-stream speed the point runs, without a speed ratio.
    let free = AtlasRequest { tau_end: 500.0, ..AtlasRequest::at(param, AtlasSpeeds::Free(vec![5.0])) };
    let record = ops::atlas(&case, &free, &Control::NONE).unwrap();
    assert_eq!(record.points[0].speed_ratio, None);
    assert!(record.points[0].lco.is_some());
    assert!(record.points[1].speed_ratio.is_some());
}

#[test]
fn bad_atlas_requests_are_input_errors() {
    let case = Case::eken_kaya_2015();
    let at = |name: &str, values: Vec<f64>, speeds: AtlasSpeeds| {
        ops::atlas(&case, &AtlasRequest::at((name.into(), values), speeds), &Control::NONE).unwrap_err()
    };
    let e = at("no_such_field", vec![1.0], AtlasSpeeds::Ratios(vec![1.0]));
    assert!(matches!(e, Error::UnknownField { .. }), "{e}");
    let e = at("sweep_deg", vec![0.0, 95.0], AtlasSpeeds::Ratios(vec![1.0]));
    assert!(matches!(e, Error::InvalidField { field: "wing.sweep_deg", .. }), "{e}");
    let many: Vec<f64> = (0..2_000).map(f64::from).collect();
    let e = at("mu", many.clone(), AtlasSpeeds::Ratios(many.iter().map(|x| 1.0 + x).collect()));
    assert!(matches!(e, Error::Cap { what: "points", .. }), "{e}");
    let e = at("sweep_deg", vec![0.0], AtlasSpeeds::Ratios(vec![-1.0]));
    assert!(matches!(e, Error::InvalidArgument { name: "speed_ratio", .. }), "{e}");
    let e = at("sweep_deg", vec![0.0], AtlasSpeeds::Free(vec![0.0]));
    assert!(matches!(e, Error::InvalidArgument { name: "speed", .. }), "{e}");
    let e = at("sweep_deg", vec![], AtlasSpeeds::Ratios(vec![1.0]));
    assert!(matches!(e, Error::InvalidArgument { name: "param", .. }), "{e}");
    assert!(e.is_input());
}

/// A 2×2 grid with rest below flutter and a limit cycle above it, with the balanced orbits.
fn with_stability() -> AtlasRequest {
    AtlasRequest {
        stability: true,
        ..AtlasRequest::at(("sweep_deg".into(), vec![0.0, 30.0]), AtlasSpeeds::Ratios(vec![0.9, 1.5]))
    }
}

#[test]
fn stability_columns_give_the_balanced_orbit_of_each_settled_lco() {
    let case = Case::eken_kaya_2015();
    let request = with_stability();
    let run = || ops::atlas(&case, &request, &Control::NONE).unwrap();
    let (one, two) = (in_pool(1, run), in_pool(2, run));
    // Deterministic for any thread count.
    assert_eq!(one.rows(), two.rows());
    let table = one.table();
    let names: Vec<_> = table.columns.iter().map(|c| c.name).collect();
    assert_eq!(names.len(), 15);
    assert_eq!(names[..12], atlas_names()[..]);
    assert_eq!(names[12..], ["hb_amplitude_deg", "stable", "leading_multiplier"]);
    assert_eq!(table.columns[12].unit, "deg");
    assert!(table.notes.is_empty(), "{:?}", table.notes);
    let mut periodic = 0;
    for (p, row) in one.points.iter().zip(&table.rows) {
        assert_eq!(row.len(), 15);
        let lco = p.lco.unwrap();
        if lco.kind.as_str() != "lco" {
            // No oscillation: nothing to balance.
            assert_eq!(p.orbit, None);
            assert_eq!(row[12..], [ops::Value::Null, ops::Value::Null, ops::Value::Null]);
            continue;
        }
        periodic += 1;
        let Some(ops::AtlasOrbit::Solved { amplitude_deg, stable, leading_multiplier }) = p.orbit else {
            panic!("the balance failed at {p:?}");
        };
        // The run settled onto this orbit: it is stable, its multipliers inside the unit circle,
        // and the balance has the RK4 amplitude.
        assert!(stable, "{p:?}");
        assert!(leading_multiplier < 1.0 && leading_multiplier > 0.0, "{leading_multiplier}");
        let rel = (amplitude_deg - lco.amplitude_deg).abs() / lco.amplitude_deg;
        assert!(rel < 1e-3, "HB {amplitude_deg} vs RK4 {} deg ({rel:e})", lco.amplitude_deg);
        assert_eq!(row[12], ops::Value::Float(amplitude_deg));
        assert_eq!(row[13], ops::Value::Bool(true));
        assert_eq!(row[14], ops::Value::Float(leading_multiplier));
    }
    assert_eq!(periodic, 2);
    // The motion columns are those of the atlas without stability.
    let plain = ops::atlas(&case, &AtlasRequest { stability: false, ..request }, &Control::NONE).unwrap();
    assert_eq!(plain.table().columns.len(), 12);
    for (a, b) in plain.rows().iter().zip(one.rows()) {
        assert_eq!(a[..], b[..12]);
    }
}

#[test]
fn a_failed_balance_is_a_null_row_and_a_note() {
    let case = Case::eken_kaya_2015();
    let mut record = ops::atlas(&case, &with_stability(), &Control::NONE).unwrap();
    let i = record.points.iter().position(|p| p.orbit.is_some()).unwrap();
    record.points[i].orbit = Some(ops::AtlasOrbit::Failed);
    assert_eq!(record.orbits_failed(), 1);
    let table = record.table();
    assert_eq!(table.rows[i][12..], [ops::Value::Null, ops::Value::Null, ops::Value::Null]);
    assert_eq!(table.notes.len(), 1);
    assert!(table.notes[0].contains("1 of 2 periodic points"), "{:?}", table.notes);
}

fn atlas_names() -> Vec<&'static str> {
    ops::atlas_columns("wing.sweep_deg").iter().map(|c| c.name).collect()
}
