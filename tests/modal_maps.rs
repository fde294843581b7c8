//! Several modes in the time-domain maps: the atlas, the bifurcation diagram, the continued
//! sweep and the grid sweep on the 4(N + M)-state model, each point the several-mode `lco`
//! (and, with stability, `hb`) at its speed.

use sweptwing_core::floquet::Method;
use sweptwing_core::flutter::Speed;
use sweptwing_core::lco::{Lco, LcoKind, LcoOptions};
use sweptwing_core::ops::{
    self, AtlasOrbit, AtlasRequest, AtlasSpeeds, BifurcationRequest, Control, Direction, HbRequest, LcoRequest, Record,
};
use sweptwing_core::sweep::{self, Quantity};
use sweptwing_core::{Case, FlutterOptions};

fn eken(sweep_deg: f64, n: u8, m: u8) -> Case {
    let mut c = Case::eken_kaya_2015();
    c.wing.sweep_deg = sweep_deg;
    c.wing.bending_modes = n;
    c.wing.torsion_modes = m;
    c
}

fn lco_at(case: &Case, ratio: f64) -> Lco {
    let request = LcoRequest { speed: Speed::Ratio(ratio), ..LcoRequest::default() };
    ops::lco(case, &request, &Control::NONE).unwrap().lco
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(f)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Every 2+2 atlas point is `ops::lco` with 2+2 modes at its case and speed, bit for bit,
/// whatever the thread count; and the higher modes change the answer (the 1+1 atlas differs).
#[test]
fn a_several_mode_atlas_point_is_the_several_mode_lco() {
    let case = eken(0.0, 2, 2);
    let request = AtlasRequest::at(("sweep_deg".into(), vec![30.0, 60.0]), AtlasSpeeds::Ratios(vec![0.9, 1.2]));
    let run = || ops::atlas(&case, &request, &Control::NONE).unwrap();
    let (one, two) = (in_pool(1, run), in_pool(2, run));
    assert_eq!(one, two);
    assert_eq!(one.points.len(), 4);
    let single = ops::atlas(&eken(0.0, 1, 1), &request, &Control::NONE).unwrap();
    for (p, q) in one.points.iter().zip(&single.points) {
        let at = eken(p.value, 2, 2);
        let ratio = p.speed_ratio.unwrap();
        let l = p.lco.unwrap();
        assert_eq!(l, lco_at(&at, ratio), "{p:?}");
        // The several-mode flutter speed is the ratio's reference.
        let f = sweptwing_core::multimode::flutter(&at, &FlutterOptions::default()).unwrap();
        assert_eq!(p.speed.unwrap(), Speed::ratio_speed(ratio, &f).unwrap());
        let expected = if ratio < 1.0 { LcoKind::Equilibrium } else { LcoKind::Lco };
        assert_eq!(l.kind, expected, "{p:?}");
        if l.kind == LcoKind::Lco {
            let a1 = q.lco.unwrap().amplitude_deg;
            assert!(rel(a1, l.amplitude_deg) > 1e-3, "1+1 {a1} and 2+2 {} deg", l.amplitude_deg);
            println!("2+2 atlas at {}° sweep, U/U_L = {ratio}: {:.6} deg (1+1: {a1:.6})", p.value, l.amplitude_deg);
        }
    }
}

/// With stability, a 2+2 atlas point's orbit is that of `ops::hb` with 2+2 modes (the condensed
/// balance from the settled state, the several-mode monodromy matrix) at the same speed and
/// harmonics, exactly.
#[test]
fn a_several_mode_atlas_orbit_is_the_several_mode_hb() {
    let case = eken(30.0, 2, 2);
    let request = AtlasRequest {
        stability: true,
        ..AtlasRequest::at(("sweep_deg".into(), vec![30.0]), AtlasSpeeds::Ratios(vec![0.9, 1.2]))
    };
    let record = ops::atlas(&case, &request, &Control::NONE).unwrap();
    assert!(record.table().notes.is_empty(), "{:?}", record.table().notes);
    assert_eq!(record.points[0].orbit, None, "no orbit at rest");
    let p = &record.points[1];
    let Some(AtlasOrbit::Solved { amplitude_deg, stable, leading_multiplier }) = p.orbit else {
        panic!("the balance failed at {p:?}");
    };
    let hb = HbRequest { speed: Speed::Ratio(1.2), harmonics: ops::atlas_harmonics(), floquet: Method::Monodromy };
    let hb = ops::hb(&case, &hb, &Control::NONE).unwrap();
    assert_eq!(amplitude_deg, hb.solution.extent().amplitude.to_degrees());
    assert_eq!(stable, hb.stable);
    let period = 2.0 * core::f64::consts::PI / hb.solution.omega;
    assert_eq!(leading_multiplier, (hb.leading_exponent * period).exp());
    // The run settled onto it: stable, and the RK4 amplitude.
    assert!(stable && leading_multiplier < 1.0, "{p:?}");
    let rk4 = p.lco.unwrap().amplitude_deg;
    assert!(rel(amplitude_deg, rk4) < 1e-3, "HB {amplitude_deg} vs RK4 {rk4} deg");
}

/// A 2+2 bifurcation diagram from rest: at each speed the measurement of `ops::lco` with 2+2
/// modes (kind, convergence and mean pitch exactly), its Poincaré point the pitch maximum
/// mean + amplitude of that LCO; the same up the speeds (one attractor), and in the batched
/// diagram (fixed-length runs, with the note that the lockstep lanes take one mode).
#[test]
fn a_several_mode_bifurcation_point_is_the_several_mode_lco() {
    let case = eken(30.0, 2, 2);
    let ratios = vec![1.1, 1.2];
    let diagram = |direction, batched| {
        let r = BifurcationRequest { speed_ratios: ratios.clone(), direction, batched, ..Default::default() };
        ops::bifurcation(&case, &r, &Control::NONE).unwrap()
    };
    let rest = diagram(Direction::FromRest, false);
    assert_eq!(rest, in_pool(1, || diagram(Direction::FromRest, false)));
    assert!(rest.table().notes.is_empty());
    let up = diagram(Direction::Up, false);
    let batched = diagram(Direction::FromRest, true);
    assert_eq!(batched.table().notes, [ops::SEVERAL_MODES_BATCHED]);
    for (i, &ratio) in ratios.iter().enumerate() {
        let l = lco_at(&case, ratio);
        let p = &rest.points[i];
        assert_eq!((p.speed_ratio, p.kind, p.converged, p.mean_deg), (ratio, l.kind, l.converged, Some(l.mean_deg)));
        assert_eq!(l.kind, LcoKind::Lco);
        assert_eq!(p.alpha_deg.len(), 1, "period 1: {p:?}");
        let peak = l.mean_deg + l.amplitude_deg;
        assert!(rel(p.alpha_deg[0], peak) < 1e-6, "{p:?} against {l:?}");
        let (u, b) = (&up.points[i], &batched.points[i]);
        assert_eq!((u.kind, b.kind), (LcoKind::Lco, LcoKind::Lco));
        assert!(rel(u.alpha_deg[0], peak) < 1e-6, "up {u:?}, lco peak {peak}");
        assert_eq!(b.alpha_deg.len(), 1, "{b:?}");
        assert!(rel(b.alpha_deg[0], peak) < 1e-3, "batched {b:?}, lco peak {peak}");
    }
    // The higher modes change the diagram.
    let r = BifurcationRequest { speed_ratios: ratios.clone(), direction: Direction::FromRest, ..Default::default() };
    let single = ops::bifurcation(&eken(30.0, 1, 1), &r, &Control::NONE).unwrap();
    assert!(rel(single.points[1].alpha_deg[0], rest.points[1].alpha_deg[0]) > 1e-3);
}

/// A 2+2 sweep up the speeds, each run from the previous one's whole final state: the first
/// point is `ops::lco` from rest exactly, the LCO grows with the speed above flutter, and each
/// continued point is the LCO reached from rest at that speed (one attractor).
#[test]
fn a_several_mode_continued_sweep_grows_above_flutter() {
    let case = eken(30.0, 2, 2);
    let ratios = [1.05, 1.1, 1.2, 1.3];
    let points = sweep::continued_sweep(&case, &ratios, &LcoOptions::default(), None).unwrap();
    assert_eq!(points.len(), ratios.len());
    assert_eq!(points[0].lco, lco_at(&case, ratios[0]));
    for w in points.windows(2) {
        let (a, b) = (&w[0].lco, &w[1].lco);
        assert_eq!((a.kind, b.kind), (LcoKind::Lco, LcoKind::Lco));
        assert!(
            b.amplitude_deg > a.amplitude_deg,
            "{} deg at {} then {} deg at {}",
            a.amplitude_deg,
            w[0].speed_ratio,
            b.amplitude_deg,
            w[1].speed_ratio
        );
    }
    for p in &points[1..] {
        let from_rest = lco_at(&case, p.speed_ratio);
        assert!(rel(p.lco.amplitude_deg, from_rest.amplitude_deg) < 1e-5, "{p:?} against {from_rest:?}");
        // Continued from a settled neighbour, it settles sooner than from rest.
        assert!(p.lco.tau_end < from_rest.tau_end, "{} vs {}", p.lco.tau_end, from_rest.tau_end);
    }
    // Below flutter it decays to rest (and the kick keeps the next speed honest).
    let down = sweep::continued_sweep(&case, &[0.9, 1.1], &LcoOptions::default(), None).unwrap();
    assert_eq!(down[0].lco.kind, LcoKind::Equilibrium);
    assert_eq!(down[1].lco.kind, LcoKind::Lco);
}

/// A grid sweep of 2+2 cases: each point's flutter is the several-mode boundary and its LCO the
/// several-mode `ops::lco` at the ratio, exactly.
#[test]
fn a_several_mode_grid_point_is_the_several_mode_lco() {
    let case = eken(0.0, 2, 2);
    let sweeps = [20.0, 45.0];
    let rows =
        sweep::grid_sweep(&case, &[("wing.sweep_deg", &sweeps)], Quantity::Lco { speed_ratio: 1.2 }, &Control::NONE)
            .unwrap();
    assert_eq!(rows.len(), 2);
    for (row, &s) in rows.iter().zip(&sweeps) {
        let at = eken(s, 2, 2);
        assert_eq!(row.flutter, sweptwing_core::multimode::flutter(&at, &FlutterOptions::default()).unwrap());
        assert_eq!(row.lco.unwrap(), lco_at(&at, 1.2));
    }
    let flutter = sweep::grid_sweep(&case, &[("wing.sweep_deg", &sweeps)], Quantity::Flutter, &Control::NONE).unwrap();
    assert!(flutter.iter().zip(&rows).all(|(a, b)| a.flutter == b.flutter && a.lco.is_none()));
}
