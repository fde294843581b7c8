//! Shared setup of the criterion benchmarks and of the CPU-time harness
//! (`examples/cpu_harness.rs`), so that both time the same bodies.
use sweptwing_core::batch::Batch;
use sweptwing_core::flutter::flutter_of;
use sweptwing_core::integrate::{DEFAULT_DT, Rk4, RunOptions, StopReason, initial_state, run};
use sweptwing_core::model::{Aeroelastic, Model, State};
use sweptwing_core::{Case, FlutterOptions};

/// `lee-1997` models at `n` speed ratios evenly spaced over 1.2..=2.0 × U_L, each with a state
/// on its bounded motion.
pub fn lanes(n: usize) -> (Vec<Model>, Vec<State>) {
    let case = Case::lee_1997();
    let sys = Aeroelastic::new(&case).expect("valid case");
    let u_l = flutter_of(&sys, &FlutterOptions::default()).expect("flutters").speed;
    let x0 = initial_state(&case);
    let options = RunOptions { tau_end: 5000.0, decay: None, ..RunOptions::default() };
    (0..n)
        .map(|k| {
            let ratio = if n == 1 { 1.5 } else { 1.2 + 0.8 * k as f64 / (n - 1) as f64 };
            let model = sys.at_speed(ratio * u_l).expect("valid speed");
            let mut rk = Rk4::new(model, DEFAULT_DT, &x0, true).expect("valid step");
            let out = run(&mut rk, &x0, &options, &mut ()).expect("runs");
            assert_eq!(out.reason, StopReason::EndTime, "ratio {ratio}: {out:?}");
            (model, out.state)
        })
        .unzip()
}

/// A batch of `N` lanes from [`lanes`], unforced.
pub fn batch_of<const N: usize>() -> Batch<N> {
    let (models, states) = lanes(N);
    Batch::<N>::new(&models, DEFAULT_DT, &states, &[false]).expect("valid batch")
}

/// The default atlas grid of `sweptwing atlas` and `reproduce`, coarsened: `n_sweep` sweep angles
/// over 0–60° by `n_ratio` speed ratios over 1–3 (61 × 101 is the default).
pub fn atlas_request(n_sweep: usize, n_ratio: usize) -> sweptwing_core::ops::AtlasRequest {
    use sweptwing_core::ops::{AtlasRequest, AtlasSpeeds, linspace};
    AtlasRequest::at(
        ("sweep_deg".into(), linspace(0.0, 60.0, n_sweep)),
        AtlasSpeeds::Ratios(linspace(1.0, 3.0, n_ratio)),
    )
}

/// All curves of `eken-kaya-2015` over the sweep range 0–60° with the default settings.
pub fn curves_request() -> sweptwing_core::ops::CurvesRequest {
    sweptwing_core::ops::CurvesRequest {
        param: ("sweep_deg".into(), 0.0, 60.0),
        options: sweptwing_core::curves::CurveOptions::default(),
    }
}
