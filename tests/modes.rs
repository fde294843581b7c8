//! Several bending and torsion modes (MODEL.md §4b): the one-mode limit against the single-mode
//! path, the frequency-domain solve against the eigenvalues, the eigenvalues against time
//! marching of X′ = J X, and convergence in the number of modes.

use num_complex::Complex64;
use sweptwing_core::multimode::{self, ModalSystem};
use sweptwing_core::theodorsen::{flutter_theodorsen, jones};
use sweptwing_core::{Case, FlutterKind, FlutterOptions};

fn eken(sweep_deg: f64, n: u8, m: u8) -> Case {
    let mut c = Case::eken_kaya_2015();
    c.wing.sweep_deg = sweep_deg;
    c.wing.bending_modes = n;
    c.wing.torsion_modes = m;
    c
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// One mode of each through the several-mode system gives the single-mode boundary, with
/// Jones's lags and with Theodorsen's function.
#[test]
fn one_mode_each_is_the_single_mode_boundary() {
    let o = FlutterOptions::default();
    for case in [eken(0.0, 1, 1), eken(45.0, 1, 1), Case::lee_1997()] {
        let single = sweptwing_core::flutter::flutter(&case, &o).unwrap();
        let several = multimode::flutter(&case, &o).unwrap();
        assert_eq!(single.kind, several.kind);
        assert!(rel(several.speed, single.speed) < 1e-11, "{} vs {}", several.speed, single.speed);
        assert!(rel(several.frequency_ratio, single.frequency_ratio) < 1e-9);
        for (a, b) in several.eigenvector.iter().zip(single.eigenvector.iter()) {
            assert!((a - b).norm() < 1e-7 * (1.0 + b.norm()), "{a} vs {b}");
        }
        let t1 = flutter_theodorsen(&case, &o).unwrap();
        let t2 = multimode::flutter_theodorsen(&case, &o).unwrap();
        assert!(rel(t2.speed, t1.speed) < 1e-10 && rel(t2.frequency_ratio, t1.frequency_ratio) < 1e-9);
    }
}

/// With Jones's function in place of Theodorsen's, the frequency-domain solve of det D(ik) = 0
/// lands on the eigenvalue boundary, for several mode counts and sweeps.
#[test]
fn the_frequency_domain_solve_with_the_jones_function_is_the_eigenvalue_boundary() {
    let o = FlutterOptions::default();
    for (sweep, n, m) in [(0.0, 2, 2), (30.0, 3, 2), (60.0, 2, 3), (15.0, 4, 4)] {
        let case = eken(sweep, n, m);
        let w = case.aero.wagner;
        let eig = multimode::flutter(&case, &o).unwrap();
        let freq = multimode::flutter_with(&case, &o, &|k| jones(&w, k)).unwrap();
        assert_eq!(eig.kind, FlutterKind::Flutter);
        assert!(rel(freq.speed, eig.speed) < 1e-9, "{sweep}° {n}+{m}: {} vs {}", freq.speed, eig.speed);
        assert!(rel(freq.frequency_ratio, eig.frequency_ratio) < 1e-8, "{sweep}° {n}+{m}");
    }
}

/// RK4 on X′ = J X (2 + 2 and 3 + 3 modes) from a random state: past the flutter speed the
/// motion grows at the least stable eigenvalue's rate, below it it decays at that rate.
#[test]
fn the_eigenvalues_agree_with_time_marching() {
    for (n, m) in [(2u8, 2u8), (3, 3)] {
        let case = eken(30.0, n, m);
        let sys = ModalSystem::new(&case).unwrap();
        let f = multimode::flutter_of(&sys, &FlutterOptions::default()).unwrap();
        for factor in [0.97, 1.03] {
            let un = f.speed_normal * factor;
            let j = sys.linear_matrix(un).unwrap();
            let ev = sys.eigenvalues(un).unwrap();
            let lead =
                ev.iter().cloned().fold(Complex64::new(f64::NEG_INFINITY, 0.0), |a, e| if e.re > a.re { e } else { a });
            let s = j.nrows();
            let mut x = nalgebra::DVector::from_fn(s, |i, _| ((i * 7919 % 13) as f64 - 6.0) * 1e-3);
            let dt = 0.02;
            let rk = |x: &nalgebra::DVector<f64>| {
                let k1 = &j * x;
                let k2 = &j * (x + &k1 * (0.5 * dt));
                let k3 = &j * (x + &k2 * (0.5 * dt));
                let k4 = &j * (x + &k3 * dt);
                x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0)
            };
            // Let the faster roots die out, then measure the growth of the envelope over many
            // periods of the flutter mode (norms at whole periods of its frequency).
            let period = 2.0 * std::f64::consts::PI / lead.im.abs();
            let steps_per_period = (period / dt).round() as usize;
            for _ in 0..(40 * steps_per_period) {
                x = rk(&x);
            }
            let n0 = x.norm();
            let periods = 40;
            for _ in 0..(periods * steps_per_period) {
                x = rk(&x);
            }
            let rate = (x.norm() / n0).ln() / (periods * steps_per_period) as f64 / dt;
            assert!(
                (rate - lead.re).abs() < 0.05 * lead.re.abs() + 1e-5,
                "{n}+{m} at {factor} U_F: {rate} vs {}",
                lead.re
            );
            assert_eq!(rate > 0.0, factor > 1.0);
        }
    }
}

/// V-g with 2 + 2 modes: sixteen roots tracked, and the one that crosses into the right half
/// plane does so between the speeds that bracket the eigenvalue flutter speed.
#[test]
fn vg_with_several_modes_crosses_at_the_flutter_speed() {
    let case = eken(30.0, 2, 2);
    let f = multimode::flutter(&case, &FlutterOptions::default()).unwrap();
    let speeds: Vec<f64> = (0..=40).map(|i| f.speed * (0.8 + 0.01 * i as f64)).collect();
    let pts = sweptwing_core::flutter::vg(&case, &speeds).unwrap();
    assert!(pts.iter().all(|p| p.roots.len() == 16));
    let crossing: Vec<usize> = (0..16)
        .filter(|&r| pts[0].roots[r].growth_rate < 0.0 && pts.last().unwrap().roots[r].growth_rate > 0.0)
        .collect();
    assert!(!crossing.is_empty());
    let r = crossing[0];
    let w = pts.windows(2).find(|w| w[0].roots[r].growth_rate < 0.0 && w[1].roots[r].growth_rate >= 0.0).unwrap();
    assert!(w[0].speed <= f.speed && f.speed <= w[1].speed, "{} .. {} vs {}", w[0].speed, w[1].speed, f.speed);
    let freq = w[0].roots[r].frequency_ratio.abs();
    assert!((freq - f.frequency_ratio).abs() < 0.02 * f.frequency_ratio, "{freq} vs {}", f.frequency_ratio);
}
