//! The computations, composed as the CLI composes them (`crates/sweptwing-cli/src/commands.rs`).

use crate::case::{case_arg, field_keyword, lift_slope_of};
use crate::results::{Bifurcation, Branch, Flutter, FlutterSweep, HarmonicBalance, Jumps, Lco, Simulation, Vg};
use crate::{PyCase, core_err, interruptible};
use num_complex::Complex64;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use rayon::prelude::*;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};
use sweptwing_core::case::{Case, LiftSlope};
use sweptwing_core::flutter::{FlutterOptions, Speed};
use sweptwing_core::integrate::{DecayStop, Rk4, RunOptions, Sink, StopReason, initial_state, run};
use sweptwing_core::lco::{LcoOptions, measure};
use sweptwing_core::model::{Aeroelastic, State};
use sweptwing_core::{Error, FlutterKind};

// ---------------------------------------------------------------------------------------------
// Conversions

/// A 1-D float array argument: numpy float64 arrays are read directly (strided views copied);
/// anything else numpy can turn into floats (lists, int arrays, a scalar) is converted. Wrong
/// types and shapes raise `ValueError` naming the argument.
pub fn float_array(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    if let Ok(a) = obj.extract::<PyReadonlyArray1<'_, f64>>() {
        return Ok(match a.as_slice() {
            Ok(s) => s.to_vec(),
            Err(_) => a.as_array().iter().copied().collect(),
        });
    }
    if obj.is_instance_of::<PyString>() {
        return Err(PyValueError::new_err(format!("{name}: expected an array of numbers, got a str")));
    }
    let py = obj.py();
    let np = py.import("numpy")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    let arr = np
        .call_method("asarray", (obj,), Some(&kwargs))
        .map_err(|e| PyValueError::new_err(format!("{name}: expected a 1-D array of numbers ({})", e.value(py))))?;
    let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
    if shape.len() > 1 {
        return Err(PyValueError::new_err(format!("{name}: expected a 1-D array, got shape {}", py_shape(&shape))));
    }
    let arr = np.call_method1("atleast_1d", (arr,))?;
    let a: PyReadonlyArray1<'_, f64> = arr.extract()?;
    Ok(a.as_array().iter().copied().collect())
}

/// A shape as Python prints it: `(5,)`, `(2, 3)`.
fn py_shape(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!("({})", shape.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

fn arr1(py: Python<'_>, v: Vec<f64>) -> Py<PyAny> {
    PyArray1::from_vec(py, v).into_any().unbind()
}

/// A C-ordered (rows, cols) array that takes over `flat` (no copy).
fn arr2<T: numpy::Element>(py: Python<'_>, flat: Vec<T>, cols: usize) -> PyResult<Py<PyAny>> {
    let rows = flat.len().checked_div(cols).unwrap_or(0);
    let a = Array2::from_shape_vec((rows, cols), flat).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any().unbind())
}

fn nan(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

fn speed_of(speed_ratio: Option<f64>, speed: Option<f64>) -> PyResult<Speed> {
    match (speed_ratio, speed) {
        (Some(r), None) => Ok(Speed::Ratio(r)),
        (None, Some(u)) => Ok(Speed::Free(u)),
        (None, None) => Err(PyValueError::new_err("give speed_ratio (U/U_L) or speed (U*)")),
        (Some(_), Some(_)) => Err(PyValueError::new_err("give one of speed_ratio and speed, not both")),
    }
}

fn layout_of(harmonics: usize, all: bool) -> PyResult<sweptwing_core::harmonic_balance::Layout> {
    use sweptwing_core::harmonic_balance::{HarmonicSet, Layout};
    let set = if all { HarmonicSet::All } else { HarmonicSet::Odd };
    Layout::new(set, harmonics).map_err(core_err)
}

// ---------------------------------------------------------------------------------------------
// Flutter

fn flutter_result(py: Python<'_>, case: &Case, f: &sweptwing_core::Flutter) -> Flutter {
    Flutter {
        kind: f.kind.as_str().to_string(),
        speed: f.speed,
        speed_normal: f.speed_normal,
        frequency_ratio: f.frequency_ratio,
        velocity_m_s: f.velocity_m_s,
        sweep_deg: case.wing.sweep_deg,
        lift_slope: case.lift_slope_value(),
        eigenvalue: f.eigenvalue,
        eigenvector: PyArray1::from_slice(py, &f.eigenvector).into_any().unbind(),
    }
}

/// The linear flutter (or divergence) point of a case: the lowest free-stream speed U* at which
/// an eigenvalue of J(U_n*) crosses into the right half plane (``sweptwing flutter``).
///
/// ``case`` is a ``Case``, a preset name or a TOML file; ``sweep_deg`` (Λ, degrees) and
/// ``lift_slope`` (``"2pi"``, ``"3d"`` or C_Lα per radian) override the case's. The search
/// scans up to ``max_speed`` (U*); with no crossing below it the result's kind is ``"stable"``.
/// Releases the GIL.
#[pyfunction]
#[pyo3(signature = (case, *, sweep_deg = None, lift_slope = None, max_speed = 100.0))]
fn flutter(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
    max_speed: f64,
) -> PyResult<Flutter> {
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let options = FlutterOptions { max_speed, ..FlutterOptions::default() };
    let f = py.detach(|| sweptwing_core::flutter::flutter(&c, &options)).map_err(core_err)?;
    Ok(flutter_result(py, &c, &f))
}

/// The fastest of ``repeat`` flutter solves of ``case`` (with ``max_speed`` as in ``flutter``)
/// timed inside Rust, in seconds: for measuring the Python call overhead of ``flutter``.
#[pyfunction]
#[pyo3(signature = (case, repeat = 1, *, max_speed = 100.0))]
fn _flutter_timed(py: Python<'_>, case: &Bound<'_, PyAny>, repeat: usize, max_speed: f64) -> PyResult<f64> {
    let c = case_arg(case, None, None)?;
    let options = FlutterOptions { max_speed, ..FlutterOptions::default() };
    py.detach(|| {
        let mut best = f64::INFINITY;
        for _ in 0..repeat.max(1) {
            let t = std::time::Instant::now();
            let f = sweptwing_core::flutter::flutter(&c, &options)?;
            std::hint::black_box(f);
            best = best.min(t.elapsed().as_secs_f64());
        }
        Ok(best)
    })
    .map_err(core_err)
}

/// One row of a flutter sweep: sweep angle, lift-slope model, its value, the flutter point.
type SweepRow = (f64, LiftSlope, f64, sweptwing_core::Flutter);

fn slopes_of(lift_slope: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<LiftSlope>> {
    let Some(l) = lift_slope else { return Ok(vec![LiftSlope::TwoPi, LiftSlope::ThreeD]) };
    if l.is_instance_of::<PyString>() || l.extract::<f64>().is_ok() {
        return Ok(vec![lift_slope_of(l)?]);
    }
    let items = l.try_iter().map_err(|_| {
        PyValueError::new_err("lift_slope: expected '2pi', '3d', a number per radian or a sequence of them")
    })?;
    items.map(|x| lift_slope_of(&x?)).collect()
}

/// Flutter speed against sweep angle (``sweptwing flutter-sweep``, paper Fig. 2): one row per
/// angle in ``sweep_deg`` (Λ, degrees; any 1-D array) and lift-slope model, in parallel.
///
/// ``lift_slope`` is one model (``"2pi"``, ``"3d"`` or C_Lα per radian), a sequence of them, or
/// None for both ``"2pi"`` and ``"3d"`` as the CLI does. ``threads`` runs the sweep on a local
/// pool of that many threads (None: all cores). Releases the GIL; Ctrl-C stops it between
/// points.
#[pyfunction]
#[pyo3(signature = (case, sweep_deg, lift_slope = None, *, max_speed = 100.0, threads = None))]
fn flutter_sweep(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    sweep_deg: &Bound<'_, PyAny>,
    lift_slope: Option<&Bound<'_, PyAny>>,
    max_speed: f64,
    threads: Option<usize>,
) -> PyResult<FlutterSweep> {
    let c = case_arg(case, None, None)?;
    let angles = float_array("sweep_deg", sweep_deg)?;
    let slopes = slopes_of(lift_slope)?;
    let options = FlutterOptions { max_speed, ..FlutterOptions::default() };
    let points: Vec<(f64, LiftSlope)> = angles.iter().flat_map(|&s| slopes.iter().map(move |&l| (s, l))).collect();
    let rows = interruptible(py, threads, move |stop| {
        points
            .par_iter()
            .map(|&(s, l)| {
                if stop.load(Ordering::Relaxed) {
                    return Ok(None);
                }
                let mut cc = c;
                cc.wing.sweep_deg = s;
                cc.aero.lift_slope = l;
                let f = sweptwing_core::flutter::flutter(&cc, &options)?;
                Ok(Some((s, l, cc.lift_slope_value(), f)))
            })
            .collect::<Result<Vec<_>, Error>>()
    })?
    .map_err(core_err)?;
    let rows: Vec<_> = rows.into_iter().flatten().collect();
    let col = |f: &dyn Fn(&SweepRow) -> f64| -> Vec<f64> { rows.iter().map(f).collect() };
    Ok(FlutterSweep {
        sweep_deg: arr1(py, col(&|r| r.0)),
        lift_slope: rows.iter().map(|r| r.1.to_string()).collect(),
        lift_slope_value: arr1(py, col(&|r| r.2)),
        kind: rows.iter().map(|r| r.3.kind.as_str().to_string()).collect(),
        speed: arr1(py, col(&|r| r.3.speed)),
        speed_normal: arr1(py, col(&|r| r.3.speed_normal)),
        frequency_ratio: arr1(py, col(&|r| r.3.frequency_ratio)),
        velocity_m_s: arr1(py, col(&|r| nan(r.3.velocity_m_s))),
    })
}

/// Damping and frequency of every root of J against free-stream speed (``sweptwing vg``; V-g
/// and V-f data), each root followed by continuity through the speeds U* given (> 0, ascending
/// or descending). Releases the GIL.
#[pyfunction]
#[pyo3(signature = (case, speeds, *, sweep_deg = None, lift_slope = None))]
fn vg(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    speeds: &Bound<'_, PyAny>,
    sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vg> {
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let speeds = float_array("speeds", speeds)?;
    let pts = interruptible(py, None, move |_| sweptwing_core::flutter::vg(&c, &speeds))?.map_err(core_err)?;
    let n = pts.len();
    let mut cols: [Vec<f64>; 5] = std::array::from_fn(|_| Vec::with_capacity(8 * n));
    let mut eig: Vec<Complex64> = Vec::with_capacity(8 * n);
    for p in &pts {
        for r in &p.roots {
            cols[0].push(r.eigenvalue.re);
            cols[1].push(r.eigenvalue.im);
            cols[2].push(r.growth_rate);
            cols[3].push(r.damping_ratio);
            cols[4].push(r.frequency_ratio);
            eig.push(r.eigenvalue);
        }
    }
    let [real, imag, growth, damping, freq] = cols;
    Ok(Vg {
        speed: arr1(py, pts.iter().map(|p| p.speed).collect()),
        root: PyArray1::from_vec(py, (0..8i64).collect()).into_any().unbind(),
        real: arr2(py, real, 8)?,
        imag: arr2(py, imag, 8)?,
        growth_rate: arr2(py, growth, 8)?,
        damping_ratio: arr2(py, damping, 8)?,
        frequency_ratio: arr2(py, freq, 8)?,
        eigenvalue: arr2(py, eig, 8)?,
    })
}

// ---------------------------------------------------------------------------------------------
// Time domain

/// Keeps every sampled state in one flat buffer (8 per row) and stops when asked.
struct FlatSink<'a> {
    tau: Vec<f64>,
    states: Vec<f64>,
    stop: &'a AtomicBool,
    steps: u64,
}

impl Sink for FlatSink<'_> {
    fn sample(&mut self, tau: f64, x: &State) -> ControlFlow<()> {
        self.tau.push(tau);
        self.states.extend_from_slice(x);
        ControlFlow::Continue(())
    }
    fn step(&mut self, _tau: f64, _x: &State) -> ControlFlow<()> {
        self.steps += 1;
        if self.steps.is_multiple_of(4096) && self.stop.load(Ordering::Relaxed) {
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    }
}

/// A time history by fixed-step RK4 from the case's initial condition (θ(0) = ``alpha_deg``,
/// the rest zero, with the initial-value forcing), as ``sweptwing simulate``.
///
/// The speed is ``speed_ratio`` = U/U_L (to the case's linear flutter speed) or ``speed`` = U*.
/// ``tau_end`` and ``dt`` are in reduced time τ = U_n t/b; every ``every``-th step is kept.
/// With ``decay_stop`` the run ends once the motion has come to rest. Returns numpy arrays
/// ``tau`` (n,) and ``states`` (n, 8). Releases the GIL; Ctrl-C stops it.
#[pyfunction]
#[pyo3(signature = (case, speed_ratio = None, *, speed = None, tau_end = 1000.0, dt = 0.05, every = 1,
                    decay_stop = true, sweep_deg = None, lift_slope = None))]
#[allow(clippy::too_many_arguments)]
fn simulate(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    speed_ratio: Option<f64>,
    speed: Option<f64>,
    tau_end: f64,
    dt: f64,
    every: u64,
    decay_stop: bool,
    sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
) -> PyResult<Simulation> {
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let sp = speed_of(speed_ratio, speed)?;
    if every == 0 {
        return Err(PyValueError::new_err("every = 0: must be >= 1"));
    }
    let out = interruptible(py, None, move |stop| -> Result<_, Error> {
        let sys = Aeroelastic::new(&c)?;
        let (u, boundary) = sp.resolve(&sys)?;
        let x0 = initial_state(&c);
        let mut rk = Rk4::new(sys.at_speed(u)?, dt, &x0, true)?;
        let options =
            RunOptions { dt, tau_end, every, decay: decay_stop.then(DecayStop::default), ..RunOptions::default() };
        let expected = (tau_end / dt / every as f64).clamp(0.0, 1e7) as usize + 2;
        let mut sink =
            FlatSink { tau: Vec::with_capacity(expected), states: Vec::with_capacity(8 * expected), stop, steps: 0 };
        let outcome = run(&mut rk, &x0, &options, &mut sink)?;
        Ok((u, boundary.map(|f| u / f.speed), sink.tau, sink.states, outcome))
    })?
    .map_err(core_err)?;
    let (u, ratio, tau, states, outcome) = out;
    let reason = match outcome.reason {
        StopReason::EndTime => "end-time",
        StopReason::Decayed => "decayed",
        StopReason::Diverged | StopReason::NumericalInstability { .. } => "diverged",
        StopReason::Sink | StopReason::Interrupted => "stopped",
    };
    Ok(Simulation {
        tau: arr1(py, tau),
        states: arr2(py, states, 8)?,
        speed: u,
        speed_ratio: ratio,
        reason: reason.to_string(),
        tau_end: outcome.tau,
        steps: outcome.steps,
    })
}

/// The motion a run from the case's initial condition settles into (``sweptwing lco``): kind,
/// θ amplitude and mean in degrees, ξ amplitude, ω/ω_α, period, measured once the transient has
/// settled (or at ``tau_end``, in τ). The speed is ``speed_ratio`` = U/U_L or ``speed`` = U*.
/// Releases the GIL.
#[pyfunction]
#[pyo3(signature = (case, speed_ratio = None, *, speed = None, dt = 0.05, tau_end = 10000.0,
                    sweep_deg = None, lift_slope = None))]
#[allow(clippy::too_many_arguments)]
fn lco(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    speed_ratio: Option<f64>,
    speed: Option<f64>,
    dt: f64,
    tau_end: f64,
    sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
) -> PyResult<Lco> {
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let sp = speed_of(speed_ratio, speed)?;
    let (u, ratio, m) = interruptible(py, None, move |_| -> Result<_, Error> {
        let sys = Aeroelastic::new(&c)?;
        let (u, boundary) = sp.resolve(&sys)?;
        let options = LcoOptions { dt, tau_max: tau_end, ..LcoOptions::default() };
        let m = measure(&sys.at_speed(u)?, &initial_state(&c), true, &options)?;
        Ok((u, boundary.map(|f| u / f.speed), m))
    })?
    .map_err(core_err)?;
    Ok(Lco {
        kind: m.kind.as_str().to_string(),
        amplitude_deg: m.amplitude_deg,
        mean_deg: m.mean_deg,
        plunge_amplitude: m.plunge_amplitude,
        frequency_ratio: m.frequency_ratio,
        period_k: m.period_k,
        tau_end: m.tau_end,
        converged: m.converged,
        speed: u,
        speed_ratio: ratio,
        plunge_mean: m.plunge_mean,
        state: PyArray1::from_slice(py, &m.state).into_any().unbind(),
    })
}

// ---------------------------------------------------------------------------------------------
// Harmonic balance and continuation

/// The limit cycle at one speed by Newton harmonic balance with harmonics up to H =
/// ``harmonics`` (odd ones only unless ``all_harmonics``), started from the limit cycle a
/// time-domain run settles into (or from the flutter mode), with its Floquet stability by
/// Hill's method (``sweptwing hb``). Raises ``RuntimeError`` when Newton does not converge.
/// Releases the GIL.
#[pyfunction]
#[pyo3(signature = (case, speed_ratio = None, harmonics = 9, all_harmonics = false, *, speed = None,
                    sweep_deg = None, lift_slope = None))]
#[allow(clippy::too_many_arguments)]
fn harmonic_balance(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    speed_ratio: Option<f64>,
    harmonics: usize,
    all_harmonics: bool,
    speed: Option<f64>,
    sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
) -> PyResult<HarmonicBalance> {
    use sweptwing_core::harmonic_balance::HbOptions;
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let sp = speed_of(speed_ratio, speed)?;
    let layout = layout_of(harmonics, all_harmonics)?;
    let (u, ratio, sol, ex) = interruptible(py, None, move |_| -> Result<_, Error> {
        let sys = Aeroelastic::new(&c)?;
        let (u, boundary) = sp.resolve(&sys)?;
        let sol =
            sweptwing_core::harmonic_balance::solve_at(&sys, u, layout, boundary.as_ref(), &HbOptions::default())?;
        let ex = sweptwing_core::continuation::stability(&sys, &sol)?;
        let ratio = match boundary {
            Some(f) => Some(u / f.speed),
            None => sweptwing_core::flutter::flutter_of(&sys, &FlutterOptions::default())
                .ok()
                .filter(|f| f.kind != FlutterKind::Stable)
                .map(|f| u / f.speed),
        };
        Ok((u, ratio, sol, ex))
    })?
    .map_err(core_err)?;
    let e = sol.extent();
    let m = sol.layout.order();
    let mut cos = Vec::with_capacity(2 * (m + 1));
    let mut sin = Vec::with_capacity(2 * (m + 1));
    for d in 0..2 {
        cos.extend_from_slice(&sol.fourier.cos[d][..=m]);
        sin.extend_from_slice(&sol.fourier.sin[d][..=m]);
    }
    Ok(HarmonicBalance {
        kind: "lco".to_string(),
        amplitude_deg: e.amplitude.to_degrees(),
        mean_deg: e.mean.to_degrees(),
        plunge_amplitude: e.plunge_amplitude,
        frequency_ratio: sol.frequency_ratio(),
        period_k: 1,
        tau_end: None,
        harmonics,
        all_harmonics,
        residual: sol.residual,
        truncation: sol.truncation(),
        stable: sweptwing_core::floquet::is_stable(&ex, 1e-7),
        leading_exponent: sweptwing_core::floquet::leading_real_part(&ex),
        speed: u,
        speed_ratio: ratio,
        plunge_mean: e.plunge_mean,
        omega: sol.omega,
        iterations: sol.iterations,
        exponents: PyArray1::from_slice(py, &ex).into_any().unbind(),
        cos: arr2(py, cos, m + 1)?,
        sin: arr2(py, sin, m + 1)?,
        case: Py::new(py, PyCase { inner: c })?,
    })
}

/// `HarmonicBalance.orbit`: one period sampled from the stored coefficients.
pub(crate) fn hb_orbit<'py>(
    py: Python<'py>,
    hb: &HarmonicBalance,
    points: usize,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    use sweptwing_core::harmonic_balance::{Fourier, HarmonicBalance as Hb, MAX_ORDER};
    if points < 2 {
        return Err(PyValueError::new_err(format!("points = {points}: must be >= 2")));
    }
    let case = hb.case.get().inner;
    let model = Aeroelastic::new(&case).and_then(|s| s.at_speed(hb.speed)).map_err(core_err)?;
    let layout = layout_of(hb.harmonics, hb.all_harmonics)?;
    let mut fourier = Fourier::default();
    for (src, dst) in [(&hb.cos, &mut fourier.cos), (&hb.sin, &mut fourier.sin)] {
        let a: PyReadonlyArray2<'_, f64> = src
            .bind(py)
            .extract()
            .map_err(|_| PyValueError::new_err("cos, sin: expected float arrays of shape (2, M + 1)"))?;
        let shape = a.shape();
        if shape[0] != 2 || shape[1] != layout.order() + 1 || shape[1] > MAX_ORDER + 1 {
            return Err(PyValueError::new_err(format!(
                "cos, sin: expected shape (2, {}), got {}",
                layout.order() + 1,
                py_shape(shape)
            )));
        }
        for ((d, k), v) in a.as_array().indexed_iter() {
            dst[d][k] = *v;
        }
    }
    let sol = Hb {
        layout,
        fourier,
        omega: hb.omega,
        speed_normal: model.speed_normal(),
        residual: hb.residual,
        iterations: hb.iterations,
    };
    let mut tau = Vec::with_capacity(points);
    let mut states = Vec::with_capacity(8 * points);
    for i in 0..points {
        let phase = 2.0 * std::f64::consts::PI * i as f64 / (points - 1) as f64;
        tau.push(phase / hb.omega);
        states.extend_from_slice(&sol.state_at(&model, phase));
    }
    Ok((arr1(py, tau).into_bound(py), arr2(py, states, 8)?.into_bound(py)))
}

/// The LCO branch from the flutter (Hopf) point by pseudo-arclength continuation of the
/// harmonic balance up to U/U_L = ``to``, through folds, with the Floquet stability of every
/// point (skipped when ``stability`` is False) and bifurcation labels (``sweptwing branch``).
/// Releases the GIL.
#[pyfunction]
#[pyo3(signature = (case, to = 3.0, harmonics = 9, all_harmonics = false, *, stability = true,
                    sweep_deg = None, lift_slope = None))]
#[allow(clippy::too_many_arguments)]
fn branch(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    to: f64,
    harmonics: usize,
    all_harmonics: bool,
    stability: bool,
    sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
) -> PyResult<Branch> {
    use sweptwing_core::continuation::{BranchEnd, BranchOptions};
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let layout = layout_of(harmonics, all_harmonics)?;
    let options = BranchOptions { harmonics, set: layout.set(), to, stability, ..BranchOptions::default() };
    let b = interruptible(py, None, move |_| sweptwing_core::continuation::branch(&c, &options))?.map_err(core_err)?;
    let col =
        |f: &dyn Fn(&sweptwing_core::continuation::BranchPoint) -> f64| arr1(py, b.points.iter().map(f).collect());
    Ok(Branch {
        speed_ratio: col(&|p| p.speed_ratio),
        speed: col(&|p| p.speed),
        velocity_m_s: col(&|p| nan(c.velocity_m_s(p.speed))),
        amplitude_deg: col(&|p| p.amplitude_deg),
        mean_deg: col(&|p| p.mean_deg),
        plunge_amplitude: col(&|p| p.plunge_amplitude),
        frequency_ratio: col(&|p| p.frequency_ratio),
        stable: b.points.iter().map(|p| p.stable).collect(),
        leading_exponent: col(&|p| nan(p.leading_exponent)),
        label: b.points.iter().map(|p| p.label.map(|l| l.as_str().to_string())).collect(),
        label_at: col(&|p| nan(p.label_at)),
        truncation: col(&|p| p.truncation),
        flutter: Py::new(py, flutter_result(py, &c, &b.flutter))?,
        criticality: b.criticality.as_str().to_string(),
        hopf_coefficient: b.hopf_coefficient,
        end: match b.end {
            BranchEnd::Reached => "reached",
            BranchEnd::TurnedBack => "turned-back",
            BranchEnd::StepTooSmall => "step-too-small",
            BranchEnd::MaxPoints => "max-points",
        }
        .to_string(),
    })
}

fn sweep_dict(py: Python<'_>, pts: &[sweptwing_core::sweep::SweepPoint]) -> PyResult<Py<PyAny>> {
    let d = PyDict::new(py);
    d.set_item("speed_ratio", arr1(py, pts.iter().map(|p| p.speed_ratio).collect()))?;
    d.set_item("kind", pts.iter().map(|p| p.lco.kind.as_str()).collect::<Vec<_>>())?;
    d.set_item("amplitude_deg", arr1(py, pts.iter().map(|p| p.lco.amplitude_deg).collect()))?;
    d.set_item("mean_deg", arr1(py, pts.iter().map(|p| p.lco.mean_deg).collect()))?;
    d.set_item("frequency_ratio", arr1(py, pts.iter().map(|p| nan(p.lco.frequency_ratio)).collect()))?;
    Ok(d.into_any().unbind())
}

/// Jump speeds and bistable ranges up to U/U_L = ``to`` (``sweptwing jumps``): read off the
/// continued LCO branch and confirmed by time-domain sweeps up and back down in steps of
/// ``step`` (in U/U_L), each run continuing from the previous one. Releases the GIL.
#[pyfunction]
#[pyo3(signature = (case, to = 3.0, harmonics = 9, all_harmonics = false, *, step = 0.01,
                    sweep_deg = None, lift_slope = None))]
#[allow(clippy::too_many_arguments)]
fn jumps(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    to: f64,
    harmonics: usize,
    all_harmonics: bool,
    step: f64,
    sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
) -> PyResult<Jumps> {
    use sweptwing_core::continuation::{BranchOptions, JumpOptions};
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let layout = layout_of(harmonics, all_harmonics)?;
    if !(step.is_finite() && step > 0.0 && step < to) {
        return Err(PyValueError::new_err(format!("step = {step}: must be > 0 and below to = {to}")));
    }
    let options = JumpOptions {
        branch: BranchOptions { harmonics, set: layout.set(), to, ..BranchOptions::default() },
        step,
        ..JumpOptions::default()
    };
    let j = interruptible(py, None, move |_| sweptwing_core::continuation::jumps(&c, &options))?.map_err(core_err)?;
    let mut rows: Vec<(&str, String, f64, f64)> = Vec::new();
    for &u in &j.branch.up {
        rows.push(("branch", "jump-up".into(), u, f64::NAN));
    }
    for &d in &j.branch.down {
        rows.push(("branch", "jump-down".into(), d, f64::NAN));
    }
    for &(a, b) in &j.branch.bistable {
        rows.push(("branch", "bistable".into(), a, b));
    }
    for (label, at) in &j.bifurcations {
        rows.push(("branch", label.as_str().into(), *at, f64::NAN));
    }
    for &u in &j.up {
        rows.push(("time-domain", "jump-up".into(), u, f64::NAN));
    }
    for &d in &j.down {
        rows.push(("time-domain", "jump-down".into(), d, f64::NAN));
    }
    Ok(Jumps {
        source: rows.iter().map(|r| r.0.to_string()).collect(),
        event: rows.iter().map(|r| r.1.clone()).collect(),
        speed_ratio: arr1(py, rows.iter().map(|r| r.2).collect()),
        speed_ratio_to: arr1(py, rows.iter().map(|r| r.3).collect()),
        branch_up: j.branch.up.clone(),
        branch_down: j.branch.down.clone(),
        bistable: j.branch.bistable.clone(),
        bifurcations: j.bifurcations.iter().map(|(l, a)| (l.as_str().to_string(), *a)).collect(),
        time_domain_up: j.up.clone(),
        time_domain_down: j.down.clone(),
        up_sweep: sweep_dict(py, &j.up_sweep)?,
        down_sweep: sweep_dict(py, &j.down_sweep)?,
    })
}

// ---------------------------------------------------------------------------------------------
// Sweeps with stop control

/// A bifurcation diagram (``sweptwing bifurcation``, paper Fig. 5a): the Poincaré points of θ
/// (pitch maxima after the transient, degrees) at each speed ratio U/U_L in ``speed_ratios``.
///
/// ``direction``: ``"up"`` or ``"down"`` continue each run from the previous one's final state
/// (hysteresis shows as different points up and down), ``"both"`` goes up then down,
/// ``"from-rest"`` runs every speed from the initial condition in parallel (on ``threads``
/// threads; None: all cores). ``tau_end`` bounds each settling run, in τ. With ``batched``
/// (from rest only) the speeds run in lockstep batches of 8 on the vectorised integrator, each
/// to ``tau_end``, and the maxima after τ_end/2 are the points (a fixed length instead of the
/// settling test: faster for dense diagrams; ``mean_deg`` is then NaN). Releases the GIL;
/// Ctrl-C stops it between speeds.
#[pyfunction]
#[pyo3(signature = (case, speed_ratios, direction = "up", *, tau_end = 10000.0, threads = None,
                    batched = false, sweep_deg = None, lift_slope = None))]
#[allow(clippy::too_many_arguments)]
fn bifurcation(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    speed_ratios: &Bound<'_, PyAny>,
    direction: &str,
    tau_end: f64,
    threads: Option<usize>,
    batched: bool,
    sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
) -> PyResult<Bifurcation> {
    use sweptwing_core::sweep::{BifurcationOptions, Control, Direction};
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let ratios = float_array("speed_ratios", speed_ratios)?;
    let dir = match direction {
        "up" => Direction::Up,
        "down" => Direction::Down,
        "both" => Direction::Both,
        "from-rest" | "from_rest" => Direction::FromRest,
        other => {
            return Err(PyValueError::new_err(format!(
                "direction = '{other}': must be 'up', 'down', 'both' or 'from-rest'"
            )));
        }
    };
    let options = BifurcationOptions {
        lco: LcoOptions { tau_max: tau_end, ..LcoOptions::default() },
        ..BifurcationOptions::default()
    };
    if batched && dir != Direction::FromRest {
        return Err(PyValueError::new_err(
            "batched=True needs direction='from-rest' (the lockstep runs are independent)",
        ));
    }
    let pts = interruptible(py, threads, move |stop| {
        if batched {
            return sweptwing_core::sweep::bifurcation_batched(&c, &ratios, tau_end, 0.5 * tau_end, 1e-4, &sweptwing_core::Control::stop_on(stop));
        }
        let control = Control { progress: None, stop: Some(stop) };
        sweptwing_core::sweep::bifurcation(&c, &ratios, dir, &options, &control)
    })?
    .map_err(core_err)?;
    let rows: Vec<(&sweptwing_core::sweep::BifurcationPoint, f64)> =
        pts.iter().flat_map(|p| p.alpha_deg.iter().map(move |&a| (p, a))).collect();
    Ok(Bifurcation {
        speed_ratio: arr1(py, rows.iter().map(|r| r.0.speed_ratio).collect()),
        direction: rows.iter().map(|r| r.0.direction.as_str().to_string()).collect(),
        alpha_deg: arr1(py, rows.iter().map(|r| r.1).collect()),
        kind: rows.iter().map(|r| r.0.kind.as_str().to_string()).collect(),
        mean_deg: arr1(py, rows.iter().map(|r| nan(r.0.mean_deg)).collect()),
        converged: PyArray1::from_vec(py, rows.iter().map(|r| r.0.converged).collect()).into_any().unbind(),
    })
}

/// A parallel sweep over the Cartesian product of case-field axes (C order: the last axis varies
/// fastest), the engine of ``sweptwing.distributed.sweep``. ``axes`` is a dict or a sequence of
/// ``(field, values)`` pairs, fields by keyword or TOML key (numeric fields only). ``what`` is
/// ``"flutter"`` (the linear flutter point) or ``"lco"`` (the time-domain LCO at
/// ``speed_ratio`` = U/U_L of each point's own flutter speed). ``threads`` sizes a local thread
/// pool (None: all cores). Returns a dict of columns in grid order: one per axis, then kind,
/// speed, speed_normal, frequency_ratio, velocity_m_s, and for ``"lco"`` lco_kind,
/// amplitude_deg, mean_deg, plunge_amplitude, lco_frequency_ratio, period_k, converged.
/// Releases the GIL; Ctrl-C stops it between points.
#[pyfunction]
#[pyo3(signature = (case, axes, what = "flutter", threads = None, *, speed_ratio = None))]
fn grid_sweep<'py>(
    py: Python<'py>,
    case: &Bound<'py, PyAny>,
    axes: &Bound<'py, PyAny>,
    what: &str,
    threads: Option<usize>,
    speed_ratio: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    use sweptwing_core::sweep::{Control, Quantity};
    let c = case_arg(case, None, None)?;
    let pairs: Vec<Bound<'py, PyAny>> = if let Ok(d) = axes.cast::<PyDict>() {
        d.items().iter().collect()
    } else {
        axes.try_iter()
            .map_err(|_| PyValueError::new_err("axes: expected a dict or a sequence of (field, values) pairs"))?
            .collect::<PyResult<_>>()?
    };
    let mut named: Vec<(String, Vec<f64>)> = Vec::with_capacity(pairs.len());
    for p in &pairs {
        let (name, values): (String, Bound<'py, PyAny>) = p
            .extract()
            .map_err(|_| PyValueError::new_err("axes: expected a dict or a sequence of (field, values) pairs"))?;
        match field_keyword(&name) {
            Some("modes" | "b_omega_alpha") | None => {
                return Err(PyValueError::new_err(format!(
                    "axes: '{name}' is not a numeric case field (give one of {})",
                    Case::NUMERIC_FIELDS.map(|k| k.rsplit('.').next().unwrap_or(k)).join(", ")
                )));
            }
            Some(_) => {}
        }
        let v = float_array(&name, &values)?;
        named.push((name, v));
    }
    let quantity = match (what, speed_ratio) {
        ("flutter", _) => Quantity::Flutter,
        ("lco", Some(r)) => Quantity::Lco { speed_ratio: r },
        ("lco", None) => return Err(PyValueError::new_err("what = 'lco' needs speed_ratio (U/U_L)")),
        (other, _) => {
            return Err(PyValueError::new_err(format!("what = '{other}': must be 'flutter' or 'lco'")));
        }
    };
    let axes_owned = named.clone();
    let rows = interruptible(py, threads, move |stop| {
        let axes: Vec<(&str, &[f64])> = axes_owned.iter().map(|(n, v)| (n.as_str(), v.as_slice())).collect();
        sweptwing_core::sweep::grid_sweep(&c, &axes, quantity, &Control { progress: None, stop: Some(stop) })
    })?
    .map_err(core_err)?;
    let out = PyDict::new(py);
    for (k, (name, _)) in named.iter().enumerate() {
        out.set_item(name, arr1(py, rows.iter().map(|r| r.values[k]).collect()))?;
    }
    let f = |g: &dyn Fn(&sweptwing_core::Flutter) -> f64| arr1(py, rows.iter().map(|r| g(&r.flutter)).collect());
    out.set_item("kind", rows.iter().map(|r| r.flutter.kind.as_str()).collect::<Vec<_>>())?;
    out.set_item("speed", f(&|x| x.speed))?;
    out.set_item("speed_normal", f(&|x| x.speed_normal))?;
    out.set_item("frequency_ratio", f(&|x| x.frequency_ratio))?;
    out.set_item("velocity_m_s", f(&|x| nan(x.velocity_m_s)))?;
    if let Quantity::Lco { .. } = quantity {
        let lco: Vec<&sweptwing_core::lco::Lco> = rows.iter().filter_map(|r| r.lco.as_ref()).collect();
        let l = |g: &dyn Fn(&sweptwing_core::lco::Lco) -> f64| arr1(py, lco.iter().map(|x| g(x)).collect());
        out.set_item("lco_kind", lco.iter().map(|x| x.kind.as_str()).collect::<Vec<_>>())?;
        out.set_item("amplitude_deg", l(&|x| x.amplitude_deg))?;
        out.set_item("mean_deg", l(&|x| x.mean_deg))?;
        out.set_item("plunge_amplitude", l(&|x| x.plunge_amplitude))?;
        out.set_item("lco_frequency_ratio", l(&|x| nan(x.frequency_ratio)))?;
        out.set_item("period_k", PyArray1::from_vec(py, lco.iter().map(|x| x.period_k as i64).collect()))?;
        out.set_item("converged", PyArray1::from_vec(py, lco.iter().map(|x| x.converged).collect()))?;
    }
    Ok(out)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(flutter, m)?)?;
    m.add_function(wrap_pyfunction!(_flutter_timed, m)?)?;
    m.add_function(wrap_pyfunction!(flutter_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(vg, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(lco, m)?)?;
    m.add_function(wrap_pyfunction!(harmonic_balance, m)?)?;
    m.add_function(wrap_pyfunction!(branch, m)?)?;
    m.add_function(wrap_pyfunction!(jumps, m)?)?;
    m.add_function(wrap_pyfunction!(bifurcation, m)?)?;
    m.add_function(wrap_pyfunction!(grid_sweep, m)?)?;
    Ok(())
}
