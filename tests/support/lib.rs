//! Shared helpers of the integration tests: an independent adaptive reference integrator.

/// Dormand-Prince 5(4) with adaptive steps (Hairer, Nørsett & Wanner, *Solving ODEs I*,
/// §II.5): integrates y′ = f(t, y) from `t0` to `t1` with mixed tolerance
/// `atol + rtol·|y|` per component, and returns y(t1).
pub fn dopri5<const N: usize>(
    f: impl Fn(f64, &[f64; N]) -> [f64; N],
    t0: f64,
    y0: [f64; N],
    t1: f64,
    rtol: f64,
    atol: f64,
) -> [f64; N] {
    const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
    const A: [[f64; 6]; 7] = [
        [0.0; 6],
        [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
        [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
        [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
    ];
    const B5: [f64; 7] = [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0];
    const B4: [f64; 7] =
        [5179.0 / 57600.0, 0.0, 7571.0 / 16695.0, 393.0 / 640.0, -92097.0 / 339200.0, 187.0 / 2100.0, 1.0 / 40.0];
    let (mut t, mut y) = (t0, y0);
    let mut h = 1e-3;
    while t < t1 {
        if t + h > t1 {
            h = t1 - t;
        }
        let mut k = [[0.0; N]; 7];
        for s in 0..7 {
            let mut ys = y;
            for (j, kj) in k.iter().enumerate().take(s) {
                for i in 0..N {
                    ys[i] += h * A[s][j] * kj[i];
                }
            }
            k[s] = f(t + C[s] * h, &ys);
        }
        let mut y5 = y;
        let mut err: f64 = 0.0;
        for i in 0..N {
            let (mut d5, mut d4) = (0.0, 0.0);
            for s in 0..7 {
                d5 += B5[s] * k[s][i];
                d4 += B4[s] * k[s][i];
            }
            y5[i] += h * d5;
            let sc = atol + rtol * y[i].abs().max(y5[i].abs());
            err = err.max((h * (d5 - d4)).abs() / sc);
        }
        if err <= 1.0 {
            t += h;
            y = y5;
        }
        h *= (0.9 * err.max(1e-10).powf(-0.2)).clamp(0.2, 5.0);
    }
    y
}

/// Keeps the pitch maxima (falling crossings of θ′ = 0) at τ ≥ `from`, as (τ, θ).
pub struct Maxima {
    /// Earliest τ kept.
    pub from: f64,
    /// The maxima found.
    pub found: Vec<(f64, f64)>,
}

impl sweptwing_core::integrate::Sink for Maxima {
    fn crossing(&mut self, c: &sweptwing_core::integrate::Crossing) -> std::ops::ControlFlow<()> {
        if !c.rising && c.tau >= self.from {
            self.found.push((c.tau, c.state[sweptwing_core::model::idx::THETA]));
        }
        std::ops::ControlFlow::Continue(())
    }
}

/// `integrate::run` of one trajectory at the default step with the pitch-extrema section, no
/// decay stop and the divergence bound `theta_bound` on |θ|: the maxima at τ ≥ `from` and the
/// outcome (the single-trajectory reference of the batched runs).
pub fn run_single(
    model: &sweptwing_core::Model,
    x0: &sweptwing_core::State,
    forced: bool,
    tau_end: f64,
    from: f64,
    theta_bound: f64,
) -> (Vec<(f64, f64)>, sweptwing_core::integrate::Outcome) {
    use sweptwing_core::integrate::{self, DEFAULT_DT, PoincareSection, Rk4, RunOptions};
    let mut rk = Rk4::new(*model, DEFAULT_DT, x0, forced).unwrap();
    let options = RunOptions {
        dt: DEFAULT_DT,
        tau_end,
        every: 1_000_000,
        sections: &[PoincareSection::PITCH_EXTREMA],
        decay: None,
        theta_bound,
        ..RunOptions::default()
    };
    let mut sink = Maxima { from, found: Vec::new() };
    let out = integrate::run(&mut rk, x0, &options, &mut sink).unwrap();
    (sink.found, out)
}

/// The growth rate per unit τ of a linear run: RK4 from its start state `x0` up to `tau_end`,
/// with ln(peak of θ) fitted against τ by least squares over the second half of the peaks, once
/// the least-stable mode dominates. For the eigenvalues-against-time-marching checks.
pub fn peak_growth_rate<M: sweptwing_core::integrate::Dynamics<S>, const S: usize>(
    rk: &mut sweptwing_core::integrate::Rk4<M, S>,
    x0: [f64; S],
    tau_end: f64,
) -> f64 {
    let mut x = x0;
    let mut peaks: Vec<(f64, f64)> = Vec::new();
    let (mut prev, mut prev2) = (f64::NAN, f64::NAN);
    while rk.tau() < tau_end {
        x = rk.step(&x);
        let th = x[sweptwing_core::model::idx::THETA];
        if prev > prev2 && prev >= th && prev > 0.0 {
            peaks.push((rk.tau() - rk.dt(), prev));
        }
        prev2 = prev;
        prev = th;
    }
    let tail = &peaks[peaks.len() / 2..];
    let n = tail.len() as f64;
    let (mt, ml) = tail.iter().fold((0.0, 0.0), |(a, b), &(t, p)| (a + t / n, b + p.ln() / n));
    let (num, den) =
        tail.iter().fold((0.0, 0.0), |(a, b), &(t, p)| (a + (t - mt) * (p.ln() - ml), b + (t - mt).powi(2)));
    num / den
}
