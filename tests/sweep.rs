//! Parallel sweeps: independent of the thread count, in input order, and the hysteresis of the
//! Lee, Gong & Wong (1997) section's secondary bifurcation in continued sweeps.

use sweptwing_core::Case;
use sweptwing_core::sweep::{BifurcationOptions, Control, Direction, Quantity, bifurcation, grid_sweep};

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(f)
}

#[test]
fn grid_sweeps_are_bit_identical_on_one_and_two_threads() {
    let case = Case::eken_kaya_2015();
    let sweeps = [0.0, 15.0, 30.0, 45.0, 60.0];
    let mus = [20.0, 37.8, 60.0];
    let run =
        || grid_sweep(&case, &[("wing.sweep_deg", &sweeps), ("mu", &mus)], Quantity::Flutter, &Control::default());
    let (one, two) = (in_pool(1, run).unwrap(), in_pool(2, run).unwrap());
    assert_eq!(one.len(), 15);
    assert_eq!(one, two);
    // C order: the last axis varies fastest.
    assert_eq!(one[1].values, vec![0.0, 37.8]);
    assert_eq!(one[3].values, vec![15.0, 20.0]);
    // And each point equals a serial computation of the same case.
    let mut c = case;
    c.wing.sweep_deg = 45.0;
    c.section.mu = 60.0;
    let serial = sweptwing_core::flutter::flutter(&c, &Default::default()).unwrap();
    assert_eq!(one[3 * 3 + 2].flutter, serial);
}

#[test]
fn lco_grid_and_bifurcation_from_rest_are_bit_identical_on_one_and_two_threads() {
    let case = Case::lee_1997();
    let gammas = [20.0, 80.0];
    let run =
        || grid_sweep(&case, &[("gamma_alpha", &gammas)], Quantity::Lco { speed_ratio: 1.5 }, &Control::default());
    let (one, two) = (in_pool(1, run).unwrap(), in_pool(2, run).unwrap());
    assert_eq!(one, two);
    let ratios: Vec<f64> = (0..12).map(|i| 1.1 + 0.1 * i as f64).collect();
    let o = BifurcationOptions::default();
    let run = || bifurcation(&case, &ratios, Direction::FromRest, &o, &Control::default());
    let (one, two) = (in_pool(1, run).unwrap(), in_pool(2, run).unwrap());
    assert_eq!(one, two);
    assert_eq!(one.iter().map(|p| p.speed_ratio).collect::<Vec<_>>(), ratios);
}

#[test]
fn continued_sweeps_show_the_secondary_bifurcation_hysteresis() {
    // Up the primary LCO persists past the speed where a run from rest already lands on the
    // secondary one; down the secondary persists below it. The band is about 1.85 to 2.35.
    let case = Case::lee_1997();
    let ratios: Vec<f64> = (0..=80).map(|i| 1.6 + 0.01 * i as f64).collect();
    let pts =
        bifurcation(&case, &ratios, Direction::Both, &BifurcationOptions::default(), &Control::default()).unwrap();
    let (up, down): (Vec<_>, Vec<_>) = pts.iter().partition(|p| p.direction == Direction::Up);
    // The primary LCO has one pitch maximum per period, the secondary more (its third
    // harmonic makes a second maximum).
    let secondary = |p: &&sweptwing_core::sweep::BifurcationPoint| p.alpha_deg.len() > 1;
    let up_jump = up.iter().find(|p| secondary(p)).map(|p| p.speed_ratio).unwrap();
    let down_jump = down.iter().find(|p| !secondary(p)).map(|p| p.speed_ratio).unwrap();
    assert!((2.30..=2.40).contains(&up_jump), "up sweep leaves the primary LCO at {up_jump}");
    assert!((1.80..=1.90).contains(&down_jump), "down sweep returns to the primary LCO at {down_jump}");
    // Inside the band the two sweeps sit on different LCOs at the same speed.
    let at = |v: &[&sweptwing_core::sweep::BifurcationPoint], r: f64| {
        v.iter().find(|p| (p.speed_ratio - r).abs() < 1e-9).map(|p| p.alpha_deg.len()).unwrap()
    };
    assert_eq!(at(&up, 2.1), 1);
    assert!(at(&down, 2.1) > 1);
}

#[test]
fn batched_diagram_is_thread_independent_and_matches_the_settled_one() {
    use sweptwing_core::sweep::bifurcation_batched;
    let case = Case::lee_1997();
    let ratios: Vec<f64> = (0..10).map(|i| 1.1 + 0.08 * i as f64).collect();
    let run = || bifurcation_batched(&case, &ratios, 8000.0, 4000.0, 1e-4, &sweptwing_core::Control::NONE);
    let (one, two) = (in_pool(1, run).unwrap(), in_pool(2, run).unwrap());
    assert_eq!(one, two);
    assert_eq!(one.iter().map(|p| p.speed_ratio).collect::<Vec<_>>(), ratios);
    // On the primary, period-1 LCO both diagrams have one Poincaré point, the same one.
    let settled =
        bifurcation(&case, &ratios, Direction::FromRest, &BifurcationOptions::default(), &Control::default()).unwrap();
    for (b, s) in one.iter().zip(&settled) {
        assert_eq!(b.alpha_deg.len(), 1, "U/U_L = {}: {:?}", b.speed_ratio, b.alpha_deg);
        assert!((b.alpha_deg[0] - s.alpha_deg[0]).abs() < 1e-6 * s.alpha_deg[0], "U/U_L = {}", b.speed_ratio);
    }
}

#[test]
fn every_sweep_refuses_more_than_the_point_cap() {
    use sweptwing_core::Error;
    use sweptwing_core::sweep::{MAX_SWEEP_POINTS, bifurcation_batched, continued_sweep, flutter_sweep};
    let case = Case::lee_1997();
    let too_many: Vec<f64> = (0..=MAX_SWEEP_POINTS).map(|i| 1.0 + i as f64 * 1e-6).collect();
    let is_cap = |r: Result<(), Error>| matches!(r, Err(Error::Cap { what: "points", .. }));
    let c = Control::default();
    assert!(is_cap(bifurcation(&case, &too_many, Direction::Up, &BifurcationOptions::default(), &c).map(drop)));
    assert!(is_cap(bifurcation_batched(&case, &too_many, 10.0, 5.0, 1e-4, &c).map(drop)));
    assert!(is_cap(continued_sweep(&case, &too_many, &Default::default(), None).map(drop)));
    assert!(is_cap(sweptwing_core::flutter::vg(&case, &too_many).map(drop)));
    let slopes = [sweptwing_core::LiftSlope::TwoPi; 2];
    assert!(is_cap(
        flutter_sweep(&case, &too_many[..MAX_SWEEP_POINTS / 2 + 1], &slopes, &Default::default()).map(drop)
    ));
    let axis: Vec<f64> = vec![20.0; 1001];
    assert!(is_cap(grid_sweep(&case, &[("mu", &axis), ("mu", &axis)], Quantity::Flutter, &c).map(drop)));
}
