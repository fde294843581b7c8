//! The computations: each function converts its arguments into an operation's request, runs
//! the operation of `sweptwing_core::ops` with the GIL released, and builds the result object
//! from the operation's record (its columns as stated in the record's schema).

use crate::case::case_arg;
use crate::convert::{self, arg, float_array, lift_slope_of, py_shape};
use crate::results::{
    Atlas, Bifurcation, Branch, Curves, Equilibria, Flutter, FlutterModes, FlutterSweep, HarmonicBalance,
    HarmonicBalanceTable, Jumps, Lco, LcoTable, Simulation, Vg, schema_of, table_dict,
};
use crate::{PyCase, core_err, interruptible, progress_bar};
use num_complex::Complex64;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use sweptwing_core::case::LiftSlope;
use sweptwing_core::floquet::Method;
use sweptwing_core::ops::{self, Control, Record, Speed};

// ---------------------------------------------------------------------------------------------
// Conversions

fn arr1(py: Python<'_>, v: Vec<f64>) -> Py<PyAny> {
    PyArray1::from_vec(py, v).into_any().unbind()
}

/// A C-ordered (rows, cols) array that takes over `flat` (no copy).
fn arr2<T: numpy::Element>(py: Python<'_>, flat: Vec<T>, cols: usize) -> PyResult<Py<PyAny>> {
    let rows = flat.len().checked_div(cols).unwrap_or(0);
    let a = Array2::from_shape_vec((rows, cols), flat).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any().unbind())
}

fn speed_of(speed_ratio: Option<f64>, speed: Option<f64>) -> PyResult<Speed> {
    match (speed_ratio, speed) {
        (Some(r), None) => Ok(Speed::Ratio(r)),
        (None, Some(u)) => Ok(Speed::Free(u)),
        (None, None) => Err(PyValueError::new_err("give speed_ratio (U/U_L) or speed (U*)")),
        (Some(_), Some(_)) => Err(PyValueError::new_err("give one of speed_ratio and speed, not both")),
    }
}

/// Runs an operation on a worker thread with the GIL released, Ctrl-C reaching it through its
/// control (see [`interruptible`]).
fn run_op<T: Send + 'static>(
    py: Python<'_>,
    threads: Option<usize>,
    op: impl FnOnce(&Control<'_>) -> sweptwing_core::Result<T> + Send + 'static,
) -> PyResult<T> {
    interruptible(py, threads, move |stop| op(&Control::stop_on(stop)))?.map_err(core_err)
}

/// [`run_op`] with a progress bar (see [`crate::interruptible_with_progress`]): the operation's
/// control ticks a counter for every finished point, which moves `bar` from the calling thread.
fn run_op_progress<T: Send + 'static>(
    py: Python<'_>,
    threads: Option<usize>,
    bar: Option<Py<PyAny>>,
    op: impl FnOnce(&Control<'_>) -> sweptwing_core::Result<T> + Send + 'static,
) -> PyResult<T> {
    crate::interruptible_with_progress(py, threads, bar, move |stop, done| {
        let tick = || {
            done.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        };
        op(&Control { progress: Some(&tick), stop: Some(stop) })
    })?
    .map_err(core_err)
}

/// The speeds of a point operation: one (the scalar call) or many (a table), from the two speed
/// arguments, of which exactly one is given.
enum Speeds {
    One(Speed),
    Many(Vec<Speed>),
}

fn speeds_of(speed_ratio: Option<convert::Points>, speed: Option<convert::Points>) -> PyResult<Speeds> {
    use convert::Points::{Many, One};
    let to = |v: Vec<f64>, f: fn(f64) -> Speed| v.into_iter().map(f).collect();
    match (speed_ratio, speed) {
        (Some(One(r)), None) => Ok(Speeds::One(Speed::Ratio(r))),
        (None, Some(One(u))) => Ok(Speeds::One(Speed::Free(u))),
        (Some(Many(r)), None) => Ok(Speeds::Many(to(r, Speed::Ratio))),
        (None, Some(Many(u))) => Ok(Speeds::Many(to(u, Speed::Free))),
        (None, None) => Err(PyValueError::new_err("give speed_ratio (U/U_L) or speed (U*)")),
        (Some(_), Some(_)) => Err(PyValueError::new_err("give one of speed_ratio and speed, not both")),
    }
}

/// Warnings of a record as Python warnings (`UserWarning`).
fn warn(py: Python<'_>, record: &impl Record) -> PyResult<()> {
    for w in record.warnings() {
        PyErr::warn(py, &py.get_type::<pyo3::exceptions::PyUserWarning>(), &std::ffi::CString::new(w)?, 1)?;
    }
    Ok(())
}

/// The result object of a record: its columns from the schema, plus `extras`.
fn result<'py, T>(
    py: Python<'py>,
    record: &impl Record,
    extras: &[(&str, Bound<'py, PyAny>)],
    build: impl FnOnce(&Bound<'py, PyDict>) -> PyResult<T>,
) -> PyResult<T> {
    warn(py, record)?;
    let d = table_dict(py, &record.table())?;
    for (k, v) in extras {
        d.set_item(*k, v)?;
    }
    build(&d)
}

fn flutter_of(py: Python<'_>, r: &ops::FlutterRecord) -> PyResult<Flutter> {
    let extras = [
        ("eigenvalue", r.flutter.eigenvalue.into_pyobject(py)?.into_any()),
        ("eigenvector", PyArray1::from_slice(py, &r.flutter.eigenvector).into_any()),
    ];
    result(py, r, &extras, Flutter::from_dict)
}

// ---------------------------------------------------------------------------------------------
// Flutter

/// The linear flutter (or divergence) point of a case: the lowest free-stream speed U* at which
/// an eigenvalue of J(U_n*) crosses into the right half plane (``sweptwing flutter``).
///
/// ``case`` is a ``Case``, a preset name or a TOML file; ``sweep_deg`` (Λ, degrees) and
/// ``lift_slope`` (``"2pi"``, ``"3d"`` or C_Lα per radian) override the case's. The search
/// scans up to ``max_speed`` (U*); with no crossing below it the result's kind is ``"stable"``.
/// ``aero`` is ``"jones"`` (R. T. Jones's approximation of Wagner's function, the state-space
/// eigenvalues) or ``"theodorsen"`` (Theodorsen's exact C(k), in the frequency domain).
/// Releases the GIL.
///
/// Parameters
/// ----------
/// case : Case, str or os.PathLike
///     A ``Case``, a preset name or a TOML file path.
/// sweep_deg : float, optional
///     Sweep angle Λ override, degrees.
/// lift_slope : {"2pi", "3d"} or float, optional
///     Lift-slope override: a model or C_Lα per radian.
/// max_speed : float
///     Top of the search, U*.
/// aero : {"jones", "theodorsen"}
///     The unsteady aerodynamics.
///
/// Returns
/// -------
/// Flutter
///     The crossing (or ``kind="stable"``).
///
/// Raises
/// ------
/// ValueError
///     For a bad argument or case field (the message names it).
#[pyfunction]
#[pyo3(signature = (case, *, sweep_deg = None, lift_slope = None, max_speed = 100.0, aero = "jones"))]
fn flutter(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = arg::sweep_deg)] sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = arg::max_speed)] max_speed: f64,
    aero: &str,
) -> PyResult<Flutter> {
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let aero: ops::AeroMethod =
        aero.parse().map_err(|_| PyValueError::new_err(format!("aero = {aero:?}: must be 'jones' or 'theodorsen'")))?;
    let r =
        py.detach(|| ops::flutter(&c, &ops::FlutterRequest { max_speed, aero }, &Control::NONE)).map_err(core_err)?;
    flutter_of(py, &r)
}

/// The fastest of ``repeat`` flutter solves of ``case`` (with ``max_speed`` as in ``flutter``)
/// timed inside Rust, in seconds: for measuring the Python call overhead of ``flutter``.
#[pyfunction]
#[pyo3(signature = (case, repeat = 1, *, max_speed = 100.0))]
fn _flutter_timed(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = arg::repeat)] repeat: usize,
    #[pyo3(from_py_with = arg::max_speed)] max_speed: f64,
) -> PyResult<f64> {
    let c = case_arg(case, None, None)?;
    let request = ops::FlutterRequest { max_speed, ..Default::default() };
    py.detach(|| {
        let mut best = f64::INFINITY;
        for _ in 0..repeat.max(1) {
            let t = std::time::Instant::now();
            std::hint::black_box(ops::flutter(&c, &request, &Control::NONE)?);
            best = best.min(t.elapsed().as_secs_f64());
        }
        Ok(best)
    })
    .map_err(core_err)
}

fn slopes_of(lift_slope: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<LiftSlope>> {
    let Some(l) = lift_slope else { return Ok(Vec::new()) };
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
/// None for both ``"2pi"`` and ``"3d"`` as the CLI does. Angles where the search finds no
/// crossing (the wing is unstable from the lowest speed on) have kind ``"not-found"`` and NaN
/// speeds, with a warning. ``threads`` runs the sweep on a local pool of that many threads
/// (None: all cores); ``progress=True`` shows a tqdm bar of the points done. Releases the GIL;
/// Ctrl-C stops it between points.
///
/// Parameters
/// ----------
/// case : Case, str or os.PathLike
///     A ``Case``, a preset name or a TOML file path.
/// sweep_deg : array_like
///     Sweep angles Λ, degrees (1-D).
/// lift_slope : str, float or sequence of them, optional
///     The lift-slope models (None: ``"2pi"`` and ``"3d"``).
/// max_speed : float
///     Top of each search, U*.
/// threads : int, optional
///     Size of a local thread pool (None: all cores).
/// progress : bool
///     Show a tqdm progress bar of the points done (needs ``sweptwing[progress]``).
///
/// Returns
/// -------
/// FlutterSweep
///     One row per angle and model.
///
/// Raises
/// ------
/// ValueError
///     For a bad argument or case field (the message names it).
/// ImportError
///     With ``progress=True`` and no tqdm.
#[pyfunction]
#[pyo3(signature = (case, sweep_deg, lift_slope = None, *, max_speed = 100.0, threads = None, progress = false))]
fn flutter_sweep(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    sweep_deg: &Bound<'_, PyAny>,
    lift_slope: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = arg::max_speed)] max_speed: f64,
    #[pyo3(from_py_with = arg::threads)] threads: Option<usize>,
    #[pyo3(from_py_with = arg::progress)] progress: bool,
) -> PyResult<FlutterSweep> {
    let c = case_arg(case, None, None)?;
    let request = ops::FlutterSweepRequest {
        sweep_deg: float_array("sweep_deg", sweep_deg)?,
        lift_slopes: slopes_of(lift_slope)?,
        flutter: ops::FlutterRequest { max_speed, ..Default::default() },
    };
    // The CLI's two models when none is given.
    let models = if request.lift_slopes.is_empty() { 2 } else { request.lift_slopes.len() };
    let bar = progress_bar(py, progress, request.sweep_deg.len() * models, "flutter_sweep")?;
    let r = run_op_progress(py, threads, bar, move |control| ops::flutter_sweep(&c, &request, control))?;
    result(py, &r, &[], FlutterSweep::from_dict)
}

/// The flutter boundary with 1+1 up to N+N bending and torsion modes (``sweptwing
/// flutter-modes``), with R. T. Jones's lags and with Theodorsen's function: how far the
/// paper's single mode is from convergence. ``max_modes`` is N, 1 to 4. Releases the GIL.
///
/// Parameters
/// ----------
/// case : Case, str or os.PathLike
///     A ``Case``, a preset name or a TOML file path.
/// max_modes : int
///     The largest N of the N+N modes, 1 to 4.
/// sweep_deg : float, optional
///     Sweep angle Λ override, degrees.
/// lift_slope : {"2pi", "3d"} or float, optional
///     Lift-slope override: a model or C_Lα per radian.
///
/// Returns
/// -------
/// FlutterModes
///     One row per mode count.
///
/// Raises
/// ------
/// ValueError
///     For a bad argument or case field (the message names it).
#[pyfunction]
#[pyo3(signature = (case, max_modes = 4, *, sweep_deg = None, lift_slope = None))]
fn flutter_modes(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    max_modes: u8,
    #[pyo3(from_py_with = arg::sweep_deg)] sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
) -> PyResult<FlutterModes> {
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let request = ops::FlutterModesRequest { max_modes, ..Default::default() };
    let r = run_op(py, None, move |control| ops::flutter_modes(&c, &request, control))?;
    result(py, &r, &[], FlutterModes::from_dict)
}

/// Damping and frequency of every root of J against free-stream speed (``sweptwing vg``; V-g
/// and V-f data), each root followed by continuity through the speeds U* given (> 0, ascending
/// or descending). Releases the GIL.
///
/// Parameters
/// ----------
/// case : Case, str or os.PathLike
///     A ``Case``, a preset name or a TOML file path.
/// speeds : array_like
///     Free-stream speeds U* (> 0, monotonic, 1-D).
/// sweep_deg : float, optional
///     Sweep angle Λ override, degrees.
/// lift_slope : {"2pi", "3d"} or float, optional
///     Lift-slope override: a model or C_Lα per radian.
///
/// Returns
/// -------
/// Vg
///     The roots against speed.
///
/// Raises
/// ------
/// ValueError
///     For a bad argument or case field (the message names it).
#[pyfunction]
#[pyo3(signature = (case, speeds, *, sweep_deg = None, lift_slope = None))]
fn vg(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    speeds: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = arg::sweep_deg)] sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vg> {
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let request = ops::VgRequest { speeds: float_array("speeds", speeds)? };
    let r = run_op(py, None, move |control| ops::vg(&c, &request, control))?;
    // One row of the record per (speed, root): the (n, 8) arrays are its columns reshaped.
    let t = r.table();
    let column = |name: &str| -> Vec<f64> {
        t.column(name).map(|c| c.map(|v| v.as_f64().unwrap_or(f64::NAN)).collect()).unwrap_or_default()
    };
    let eig: Vec<Complex64> = r.points.iter().flat_map(|p| p.roots.iter().map(|x| x.eigenvalue)).collect();
    // Eight roots for one mode of each, 4(N + M) for several.
    let n = r
        .points
        .first()
        .map_or_else(|| 4 * usize::from(c.wing.bending_modes + c.wing.torsion_modes), |p| p.roots.len());
    Ok(Vg {
        speed: arr1(py, r.points.iter().map(|p| p.speed).collect()),
        root: PyArray1::from_vec(py, (0..n as i64).collect()).into_any().unbind(),
        real: arr2(py, column("real"), n)?,
        imag: arr2(py, column("imag"), n)?,
        growth_rate: arr2(py, column("growth_rate"), n)?,
        damping_ratio: arr2(py, column("damping_ratio"), n)?,
        frequency_ratio: arr2(py, column("frequency_ratio"), n)?,
        eigenvalue: arr2(py, eig, n)?,
    })
}

// ---------------------------------------------------------------------------------------------
// Time domain

/// A time history by fixed-step RK4 from the case's initial condition (θ(0) = ``alpha_deg``,
/// the rest zero, with the initial-value forcing), as ``sweptwing simulate``.
///
/// The speed is ``speed_ratio`` = U/U_L (to the case's linear flutter speed) or ``speed`` = U*.
/// ``tau_end`` and ``dt`` are in reduced time τ = U_n t/b; every ``every``-th step is kept.
/// With ``decay_stop`` the run ends once the motion has come to rest. Every kept row stays in
/// memory: a run that would keep more than ``max_rows`` rows (τ_end/dτ/every) or take more than
/// ``max_steps`` steps is refused before it starts. Returns numpy arrays ``tau`` (n,) and
/// ``states`` (n, 8). Releases the GIL; Ctrl-C stops it.
///
/// Parameters
/// ----------
/// case : Case, str or os.PathLike
///     A ``Case``, a preset name or a TOML file path.
/// speed_ratio : float, optional
///     U/U_L.
/// speed : float, optional
///     Free-stream U* (instead of ``speed_ratio``).
/// tau_end : float
///     End of the run, τ.
/// dt : float
///     RK4 step, τ.
/// every : int
///     Keep every ``every``-th step.
/// decay_stop : bool
///     End the run once the motion has come to rest.
/// sweep_deg : float, optional
///     Sweep angle Λ override, degrees.
/// lift_slope : {"2pi", "3d"} or float, optional
///     Lift-slope override: a model or C_Lα per radian.
/// max_rows : int
///     Cap on the rows kept.
/// max_steps : int
///     Cap on the steps.
///
/// Returns
/// -------
/// Simulation
///     The time history.
///
/// Raises
/// ------
/// ValueError
///     For a bad argument or case field (the message names it).
#[pyfunction]
#[pyo3(signature = (case, speed_ratio = None, *, speed = None, tau_end = 1000.0, dt = 0.05, every = 1,
                    decay_stop = true, sweep_deg = None, lift_slope = None, max_rows = 10_000_000,
                    max_steps = 10_000_000_000))]
#[allow(clippy::too_many_arguments)]
fn simulate(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = arg::speed_ratio)] speed_ratio: Option<f64>,
    #[pyo3(from_py_with = arg::speed)] speed: Option<f64>,
    #[pyo3(from_py_with = arg::tau_end)] tau_end: f64,
    #[pyo3(from_py_with = arg::dt)] dt: f64,
    #[pyo3(from_py_with = arg::every)] every: u64,
    #[pyo3(from_py_with = arg::decay_stop)] decay_stop: bool,
    #[pyo3(from_py_with = arg::sweep_deg)] sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = arg::max_rows)] max_rows: usize,
    #[pyo3(from_py_with = arg::max_steps)] max_steps: u64,
) -> PyResult<Simulation> {
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let request = ops::SimulateRequest {
        speed: speed_of(speed_ratio, speed)?,
        dt,
        tau_end,
        every,
        decay_stop,
        max_rows: max_rows as u64,
        max_steps,
        start: None,
    };
    let (_, rows) = request.size().map_err(core_err)?;
    let (r, h) = run_op(py, None, move |control| {
        // Room for the rows up front only as far as a run that stops early (at rest, on Ctrl-C)
        // would still use; past that the buffers grow with the rows actually produced.
        let mut h = ops::History::with_capacity(rows.min(ops::limits::PREALLOCATED_ROWS) as usize);
        let r = ops::simulate(&c, &request, control, &mut h)?;
        Ok((r, h))
    })?;
    let extras = [
        ("tau", arr1(py, h.tau).into_bound(py)),
        ("states", arr2(py, h.states, 8)?.into_bound(py)),
        ("tips", arr2(py, h.tips, 2)?.into_bound(py)),
    ];
    result(py, &r, &extras, Simulation::from_dict)
}

/// The motion a run from the case's initial condition settles into (``sweptwing lco``): kind,
/// θ amplitude and mean in degrees, ξ amplitude, ω/ω_α, period, measured once the transient has
/// settled (or at ``tau_end``, in τ). The speed is ``speed_ratio`` = U/U_L or ``speed`` = U*.
/// A divergent motion has None for its amplitudes and mean. With ``lyapunov``, also the largest
/// Lyapunov exponent of the settled motion per unit τ (``.lyapunov``: > 0 chaos, ≈ 0 a limit
/// cycle, < 0 rest); a motion without a short period is classified ``"chaotic"`` or
/// ``"quasi-periodic"`` by it either way.
///
/// A 1-D array (or list) of speeds runs every point in parallel (on ``threads`` threads; None:
/// all cores), each exactly the single call at that speed, and gives an ``LcoTable`` with one row
/// per speed; at most ``MAX_SWEEP_POINTS`` (10⁶) values, each finite. ``progress=True`` shows a
/// tqdm bar of the points done. Releases the GIL; Ctrl-C stops it.
///
/// Parameters
/// ----------
/// case : Case, str or os.PathLike
///     A ``Case``, a preset name or a TOML file path.
/// speed_ratio : float or array_like, optional
///     U/U_L: one value, or a 1-D array for a table.
/// speed : float or array_like, optional
///     Free-stream U* (instead of ``speed_ratio``): one value or a 1-D array.
/// dt : float
///     RK4 step, τ.
/// tau_end : float
///     Longest run, τ.
/// sweep_deg : float, optional
///     Sweep angle Λ override, degrees.
/// lift_slope : {"2pi", "3d"} or float, optional
///     Lift-slope override: a model or C_Lα per radian.
/// max_steps : int
///     Cap on the steps of each run.
/// lyapunov : bool
///     Also the largest Lyapunov exponent.
/// threads : int, optional
///     Size of a local thread pool (None: all cores).
/// progress : bool
///     Show a tqdm progress bar of the points done (needs ``sweptwing[progress]``).
///
/// Returns
/// -------
/// Lco or LcoTable
///     The record of one speed; for an array, a table with one row per speed.
///
/// Raises
/// ------
/// ValueError
///     For a bad argument or case field (the message names it).
/// ImportError
///     With ``progress=True`` and no tqdm.
#[pyfunction]
#[pyo3(signature = (case, speed_ratio = None, *, speed = None, dt = 0.05, tau_end = 10000.0,
                    sweep_deg = None, lift_slope = None, max_steps = 10_000_000_000, lyapunov = false,
                    threads = None, progress = false))]
#[allow(clippy::too_many_arguments)]
fn lco(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = arg::speed_ratio_points)] speed_ratio: Option<convert::Points>,
    #[pyo3(from_py_with = arg::speed_points)] speed: Option<convert::Points>,
    #[pyo3(from_py_with = arg::dt)] dt: f64,
    #[pyo3(from_py_with = arg::tau_end)] tau_end: f64,
    #[pyo3(from_py_with = arg::sweep_deg)] sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = arg::max_steps)] max_steps: u64,
    #[pyo3(from_py_with = arg::lyapunov)] lyapunov: bool,
    #[pyo3(from_py_with = arg::threads)] threads: Option<usize>,
    #[pyo3(from_py_with = arg::progress)] progress: bool,
) -> PyResult<Py<PyAny>> {
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let speeds = speeds_of(speed_ratio, speed)?;
    let request = ops::LcoRequest { speed: Speed::default(), dt, tau_end, max_steps, lyapunov };
    match speeds {
        Speeds::One(speed) => {
            let request = ops::LcoRequest { speed, ..request };
            let bar = progress_bar(py, progress, 1, "lco")?;
            let r = run_op_progress(py, threads, bar, move |control| {
                let r = ops::lco(&c, &request, control)?;
                control.tick();
                Ok(r)
            })?;
            Ok(Bound::new(py, lco_of(py, &r)?)?.into_any().unbind())
        }
        Speeds::Many(speeds) => {
            let bar = progress_bar(py, progress, speeds.len(), "lco")?;
            let rs =
                run_op_progress(py, threads, bar, move |control| ops::lco_at_speeds(&c, &request, &speeds, control))?;
            let rows = rs.iter().map(|r| Py::new(py, lco_of(py, r)?)).collect::<PyResult<Vec<_>>>()?;
            Ok(Bound::new(py, LcoTable { rows })?.into_any().unbind())
        }
    }
}

/// The result object of one `lco` record.
fn lco_of(py: Python<'_>, r: &ops::LcoRecord) -> PyResult<Lco> {
    let extras = [
        ("plunge_mean", r.lco.plunge_mean.into_pyobject(py)?.into_any()),
        ("state", PyArray1::from_slice(py, &r.lco.state).into_any()),
        ("lyapunov", r.lyapunov.flatten().into_pyobject(py)?.into_any()),
    ];
    result(py, r, &extras, Lco::from_dict)
}

// ---------------------------------------------------------------------------------------------
// Harmonic balance and continuation

/// The limit cycle at one speed by Newton harmonic balance with harmonics up to H =
/// ``harmonics`` (odd ones only unless ``all_harmonics``), started from the limit cycle a
/// time-domain run settles into (or from the flutter mode), with its Floquet stability by the
/// monodromy matrix (``floquet="monodromy"``, or None: the default) or Hill's method
/// (``floquet="hill"``) (``sweptwing hb``). The speed is ``speed_ratio`` = U/U_L or ``speed`` = U*.
///
/// A 1-D array (or list) of speeds solves every point in parallel (on ``threads`` threads; None:
/// all cores), each exactly the single call at that speed, and gives a ``HarmonicBalanceTable``
/// with one row per speed; at most ``MAX_SWEEP_POINTS`` (10⁶) values, each finite.
/// ``progress=True`` shows a tqdm bar of the points done. Raises ``RuntimeError`` when Newton
/// does not converge (at any of the speeds). Releases the GIL; Ctrl-C stops an array between
/// points.
///
/// Parameters
/// ----------
/// case : Case, str or os.PathLike
///     A ``Case``, a preset name or a TOML file path.
/// speed_ratio : float or array_like, optional
///     U/U_L: one value, or a 1-D array for a table.
/// harmonics : int
///     Highest harmonic H, 1 to 25.
/// all_harmonics : bool
///     Carry every harmonic 0..H (else the odd ones).
/// speed : float or array_like, optional
///     Free-stream U* (instead of ``speed_ratio``): one value or a 1-D array.
/// sweep_deg : float, optional
///     Sweep angle Λ override, degrees.
/// lift_slope : {"2pi", "3d"} or float, optional
///     Lift-slope override: a model or C_Lα per radian.
/// floquet : {"monodromy", "hill"}, optional
///     How the Floquet stability is computed (None: the monodromy matrix).
/// threads : int, optional
///     Size of a local thread pool (None: all cores).
/// progress : bool
///     Show a tqdm progress bar of the points done (needs ``sweptwing[progress]``).
///
/// Returns
/// -------
/// HarmonicBalance or HarmonicBalanceTable
///     The orbit of one speed; for an array, a table with one row per speed.
///
/// Raises
/// ------
/// ValueError
///     For a bad argument or case field (the message names it).
/// RuntimeError
///     When Newton does not converge.
/// ImportError
///     With ``progress=True`` and no tqdm.
#[pyfunction]
#[pyo3(signature = (case, speed_ratio = None, harmonics = 9, all_harmonics = false, *, speed = None,
                    sweep_deg = None, lift_slope = None, floquet = None, threads = None, progress = false))]
#[allow(clippy::too_many_arguments)]
fn harmonic_balance(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = arg::speed_ratio_points)] speed_ratio: Option<convert::Points>,
    #[pyo3(from_py_with = arg::harmonics)] harmonics: usize,
    #[pyo3(from_py_with = arg::all_harmonics)] all_harmonics: bool,
    #[pyo3(from_py_with = arg::speed_points)] speed: Option<convert::Points>,
    #[pyo3(from_py_with = arg::sweep_deg)] sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = arg::floquet)] floquet: Option<Method>,
    #[pyo3(from_py_with = arg::threads)] threads: Option<usize>,
    #[pyo3(from_py_with = arg::progress)] progress: bool,
) -> PyResult<Py<PyAny>> {
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let speeds = speeds_of(speed_ratio, speed)?;
    let request = ops::HbRequest {
        speed: Speed::default(),
        harmonics: ops::Harmonics { harmonics, all: all_harmonics },
        floquet: floquet.unwrap_or_default(),
    };
    let case_of = c;
    match speeds {
        Speeds::One(speed) => {
            let request = ops::HbRequest { speed, ..request };
            let bar = progress_bar(py, progress, 1, "harmonic_balance")?;
            let r = run_op_progress(py, threads, bar, move |control| {
                let r = ops::hb(&c, &request, control)?;
                control.tick();
                Ok(r)
            })?;
            Ok(Bound::new(py, hb_of(py, &r, &case_of)?)?.into_any().unbind())
        }
        Speeds::Many(speeds) => {
            let bar = progress_bar(py, progress, speeds.len(), "harmonic_balance")?;
            let rs =
                run_op_progress(py, threads, bar, move |control| ops::hb_at_speeds(&c, &request, &speeds, control))?;
            let rows = rs.iter().map(|r| Py::new(py, hb_of(py, r, &case_of)?)).collect::<PyResult<Vec<_>>>()?;
            Ok(Bound::new(py, HarmonicBalanceTable { rows })?.into_any().unbind())
        }
    }
}

/// The result object of one `harmonic_balance` record of case `c`.
fn hb_of(py: Python<'_>, r: &ops::HbRecord, c: &sweptwing_core::Case) -> PyResult<HarmonicBalance> {
    let sol = &r.solution;
    let e = sol.extent();
    let m = sol.layout.order();
    let mut cos = Vec::with_capacity(2 * (m + 1));
    let mut sin = Vec::with_capacity(2 * (m + 1));
    for d in 0..2 {
        cos.extend_from_slice(&sol.fourier.cos[d][..=m]);
        sin.extend_from_slice(&sol.fourier.sin[d][..=m]);
    }
    let extras = [
        ("plunge_mean", e.plunge_mean.into_pyobject(py)?.into_any()),
        ("omega", sol.omega.into_pyobject(py)?.into_any()),
        ("iterations", sol.iterations.into_pyobject(py)?.into_any()),
        ("exponents", PyArray1::from_slice(py, &r.exponents).into_any()),
        ("cos", arr2(py, cos, m + 1)?.into_bound(py)),
        ("sin", arr2(py, sin, m + 1)?.into_bound(py)),
        ("case", Bound::new(py, PyCase { inner: *c })?.into_any()),
    ];
    result(py, r, &extras, HarmonicBalance::from_dict)
}

/// `HarmonicBalance.orbit`: one period sampled from the stored coefficients.
pub(crate) fn hb_orbit<'py>(
    py: Python<'py>,
    hb: &HarmonicBalance,
    points: usize,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    use sweptwing_core::harmonic_balance::{Fourier, MAX_ORDER};
    let case = hb.case.get().inner;
    let harmonics = ops::Harmonics { harmonics: hb.harmonics, all: hb.all_harmonics };
    let order = harmonics.layout().map_err(core_err)?.order();
    let mut fourier = Fourier::default();
    for (src, dst) in [(&hb.cos, &mut fourier.cos), (&hb.sin, &mut fourier.sin)] {
        let a: PyReadonlyArray2<'_, f64> = src
            .bind(py)
            .extract()
            .map_err(|_| PyValueError::new_err("cos, sin: expected float arrays of shape (2, M + 1)"))?;
        let shape = a.shape();
        if shape[0] != 2 || shape[1] != order + 1 || shape[1] > MAX_ORDER + 1 {
            return Err(PyValueError::new_err(format!(
                "cos, sin: expected shape (2, {}), got {}",
                order + 1,
                py_shape(shape)
            )));
        }
        for ((d, k), v) in a.as_array().indexed_iter() {
            dst[d][k] = *v;
        }
    }
    let request = ops::OrbitRequest { speed: hb.speed, harmonics, fourier, omega: hb.omega, points };
    let h = py.detach(|| ops::orbit(&case, &request)).map_err(core_err)?;
    Ok((arr1(py, h.tau).into_bound(py), arr2(py, h.states, 8)?.into_bound(py)))
}

/// The LCO branch from the flutter (Hopf) point by pseudo-arclength continuation of the
/// harmonic balance up to U/U_L = ``to``, through folds, with the Floquet stability of every
/// point (skipped when ``stability`` is False; ``floquet`` as in :func:`harmonic_balance`) and
/// bifurcation labels (``sweptwing branch``). Releases the GIL.
///
/// Parameters
/// ----------
/// case : Case, str or os.PathLike
///     A ``Case``, a preset name or a TOML file path.
/// to : float
///     The end of the continuation, U/U_L.
/// harmonics : int
///     Highest harmonic H, 1 to 25.
/// all_harmonics : bool
///     Carry every harmonic 0..H (else the odd ones).
/// stability : bool
///     Compute the Floquet stability of every point.
/// sweep_deg : float, optional
///     Sweep angle Λ override, degrees.
/// lift_slope : {"2pi", "3d"} or float, optional
///     Lift-slope override: a model or C_Lα per radian.
/// floquet : {"monodromy", "hill"}, optional
///     How the Floquet stability is computed.
/// from_ : float, optional
///     Start from the LCO at this U/U_L instead of the Hopf point.
///
/// Returns
/// -------
/// Branch
///     The branch in arclength order.
///
/// Raises
/// ------
/// ValueError
///     For a bad argument or case field (the message names it).
/// RuntimeError
///     When the computation cannot finish.
#[pyfunction]
#[pyo3(signature = (case, to = 3.0, harmonics = 9, all_harmonics = false, *, stability = true,
                    sweep_deg = None, lift_slope = None, floquet = None, from_ = None))]
#[allow(clippy::too_many_arguments)]
fn branch(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = arg::to)] to: f64,
    #[pyo3(from_py_with = arg::harmonics)] harmonics: usize,
    #[pyo3(from_py_with = arg::all_harmonics)] all_harmonics: bool,
    #[pyo3(from_py_with = arg::stability)] stability: bool,
    #[pyo3(from_py_with = arg::sweep_deg)] sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = arg::floquet)] floquet: Option<Method>,
    #[pyo3(from_py_with = arg::from_)] from_: Option<f64>,
) -> PyResult<Branch> {
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let request = ops::BranchRequest {
        to,
        from: from_,
        harmonics: ops::Harmonics { harmonics, all: all_harmonics },
        stability,
        floquet: floquet.unwrap_or_default(),
        ..ops::BranchRequest::default()
    };
    let r = run_op(py, None, move |control| ops::branch(&c, &request, control))?;
    let b = &r.branch;
    let f = ops::FlutterRecord { flutter: b.flutter, sweep_deg: c.wing.sweep_deg, lift_slope: c.lift_slope_value() };
    let extras = [
        ("flutter", Bound::new(py, flutter_of(py, &f)?)?.into_any()),
        ("criticality", b.criticality.as_str().into_pyobject(py)?.into_any()),
        ("hopf_coefficient", b.hopf_coefficient.into_pyobject(py)?.into_any()),
        ("end", r.end().into_pyobject(py)?.into_any()),
    ];
    result(py, &r, &extras, Branch::from_dict)
}

/// A continued time-domain sweep as a dict of arrays: speed_ratio, kind, amplitude_deg,
/// mean_deg, frequency_ratio (NaN where there is none).
fn sweep_dict<'py>(py: Python<'py>, pts: &[sweptwing_core::sweep::SweepPoint]) -> PyResult<Bound<'py, PyAny>> {
    let d = PyDict::new(py);
    d.set_item("speed_ratio", arr1(py, pts.iter().map(|p| p.speed_ratio).collect()))?;
    d.set_item("kind", pts.iter().map(|p| p.lco.kind.as_str()).collect::<Vec<_>>())?;
    d.set_item("amplitude_deg", arr1(py, pts.iter().map(|p| p.lco.amplitude_deg).collect()))?;
    d.set_item("mean_deg", arr1(py, pts.iter().map(|p| p.lco.mean_deg).collect()))?;
    d.set_item("frequency_ratio", arr1(py, pts.iter().map(|p| p.lco.frequency_ratio.unwrap_or(f64::NAN)).collect()))?;
    Ok(d.into_any())
}

/// Jump speeds and bistable ranges up to U/U_L = ``to`` (``sweptwing jumps``): read off the
/// continued LCO branch and confirmed by time-domain sweeps up and back down in steps of
/// ``step`` (in U/U_L), each run continuing from the previous one; ``floquet`` as in
/// :func:`harmonic_balance`. Releases the GIL.
///
/// Parameters
/// ----------
/// case : Case, str or os.PathLike
///     A ``Case``, a preset name or a TOML file path.
/// to : float
///     The highest speed, U/U_L.
/// harmonics : int
///     Highest harmonic H, 1 to 25.
/// all_harmonics : bool
///     Carry every harmonic 0..H (else the odd ones).
/// step : float
///     Step of the time-domain sweeps, U/U_L.
/// sweep_deg : float, optional
///     Sweep angle Λ override, degrees.
/// lift_slope : {"2pi", "3d"} or float, optional
///     Lift-slope override: a model or C_Lα per radian.
/// floquet : {"monodromy", "hill"}, optional
///     How the Floquet stability is computed.
///
/// Returns
/// -------
/// Jumps
///     One row per event.
///
/// Raises
/// ------
/// ValueError
///     For a bad argument or case field (the message names it).
/// RuntimeError
///     When the computation cannot finish.
#[pyfunction]
#[pyo3(signature = (case, to = 3.0, harmonics = 9, all_harmonics = false, *, step = 0.01,
                    sweep_deg = None, lift_slope = None, floquet = None))]
#[allow(clippy::too_many_arguments)]
fn jumps(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = arg::to)] to: f64,
    #[pyo3(from_py_with = arg::harmonics)] harmonics: usize,
    #[pyo3(from_py_with = arg::all_harmonics)] all_harmonics: bool,
    #[pyo3(from_py_with = arg::step)] step: f64,
    #[pyo3(from_py_with = arg::sweep_deg)] sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = arg::floquet)] floquet: Option<Method>,
) -> PyResult<Jumps> {
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let request = ops::JumpsRequest {
        to,
        step,
        harmonics: ops::Harmonics { harmonics, all: all_harmonics },
        floquet: floquet.unwrap_or_default(),
    };
    let r = run_op(py, None, move |control| ops::jumps(&c, &request, control))?;
    let j = &r.jumps;
    let labelled: Vec<(String, f64)> = j.bifurcations.iter().map(|(l, a)| (l.as_str().to_string(), *a)).collect();
    let extras = [
        ("branch_up", j.branch.up.clone().into_pyobject(py)?.into_any()),
        ("branch_down", j.branch.down.clone().into_pyobject(py)?.into_any()),
        ("bistable", j.branch.bistable.clone().into_pyobject(py)?.into_any()),
        ("bifurcations", labelled.into_pyobject(py)?.into_any()),
        ("time_domain_up", j.up.clone().into_pyobject(py)?.into_any()),
        ("time_domain_down", j.down.clone().into_pyobject(py)?.into_any()),
        ("up_sweep", sweep_dict(py, &j.up_sweep)?),
        ("down_sweep", sweep_dict(py, &j.down_sweep)?),
    ];
    result(py, &r, &extras, Jumps::from_dict)
}

// ---------------------------------------------------------------------------------------------
// Sweeps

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
/// ``progress=True`` shows a tqdm bar of the speeds done. Ctrl-C stops it, keeping the speeds
/// done (with a warning).
///
/// Parameters
/// ----------
/// case : Case, str or os.PathLike
///     A ``Case``, a preset name or a TOML file path.
/// speed_ratios : array_like
///     Speed ratios U/U_L (1-D).
/// direction : {"up", "down", "both", "from-rest"}
///     The order of the runs.
/// tau_end : float
///     Longest run at each speed, τ.
/// threads : int, optional
///     Size of a local thread pool (None: all cores).
/// batched : bool
///     Lockstep batches of 8 (from rest only).
/// sweep_deg : float, optional
///     Sweep angle Λ override, degrees.
/// lift_slope : {"2pi", "3d"} or float, optional
///     Lift-slope override: a model or C_Lα per radian.
/// progress : bool
///     Show a tqdm progress bar of the points done (needs ``sweptwing[progress]``).
///
/// Returns
/// -------
/// Bifurcation
///     One row per Poincaré point.
///
/// Raises
/// ------
/// ValueError
///     For a bad argument or case field (the message names it).
/// ImportError
///     With ``progress=True`` and no tqdm.
#[pyfunction]
#[pyo3(signature = (case, speed_ratios, direction = "up", *, tau_end = 10000.0, threads = None,
                    batched = false, sweep_deg = None, lift_slope = None, progress = false))]
#[allow(clippy::too_many_arguments)]
fn bifurcation(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    speed_ratios: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = arg::direction)] direction: &str,
    #[pyo3(from_py_with = arg::tau_end)] tau_end: f64,
    #[pyo3(from_py_with = arg::threads)] threads: Option<usize>,
    #[pyo3(from_py_with = arg::batched)] batched: bool,
    #[pyo3(from_py_with = arg::sweep_deg)] sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = arg::progress)] progress: bool,
) -> PyResult<Bifurcation> {
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let request = ops::BifurcationRequest {
        speed_ratios: float_array("speed_ratios", speed_ratios)?,
        direction: direction.parse().map_err(core_err)?,
        tau_end,
        batched,
    };
    let runs = request.speed_ratios.len();
    let total = if request.direction == ops::Direction::Both { 2 * runs } else { runs };
    let bar = progress_bar(py, progress, total, "bifurcation")?;
    let r = run_op_progress(py, threads, bar, move |control| ops::bifurcation(&c, &request, control))?;
    result(py, &r, &[], Bifurcation::from_dict)
}

/// A parallel sweep over the Cartesian product of case-field axes (C order: the last axis varies
/// fastest), the engine of ``sweptwing.distributed.sweep``. ``axes`` is a dict or a sequence of
/// ``(field, values)`` pairs, fields by keyword or TOML key (numeric fields only). ``what`` is
/// ``"flutter"`` (the linear flutter point) or ``"lco"`` (the time-domain LCO at
/// ``speed_ratio`` = U/U_L of each point's own flutter speed). ``threads`` sizes a local thread
/// pool (None: all cores). Returns a dict of columns in grid order: one per axis, then kind,
/// speed, speed_normal, frequency_ratio, velocity_m_s, frequency_rad_s, frequency_hz, and for
/// ``"lco"`` lco_kind,
/// amplitude_deg, mean_deg, plunge_amplitude, lco_frequency_ratio, period_k, converged.
/// Releases the GIL; Ctrl-C stops it between points.
#[pyfunction]
#[pyo3(signature = (case, axes, what = "flutter", threads = None, *, speed_ratio = None))]
fn grid_sweep<'py>(
    py: Python<'py>,
    case: &Bound<'py, PyAny>,
    axes: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = arg::what)] what: &str,
    #[pyo3(from_py_with = arg::threads)] threads: Option<usize>,
    #[pyo3(from_py_with = arg::speed_ratio)] speed_ratio: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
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
        if !sweptwing_core::fields::field(&name).is_some_and(|f| f.is_number()) {
            let numeric: Vec<&str> =
                sweptwing_core::fields::FIELDS.iter().filter(|f| f.is_number()).map(|f| f.keyword).collect();
            return Err(PyValueError::new_err(format!(
                "axes: '{name}' is not a numeric case field (give one of {})",
                numeric.join(", ")
            )));
        }
        let v = float_array(&name, &values)?;
        named.push((name, v));
    }
    let quantity = match (what, speed_ratio) {
        ("flutter", _) => ops::Quantity::Flutter,
        ("lco", Some(r)) => ops::Quantity::Lco { speed_ratio: r },
        ("lco", None) => return Err(PyValueError::new_err("what = 'lco' needs speed_ratio (U/U_L)")),
        (other, _) => {
            return Err(PyValueError::new_err(format!("what = '{other}': must be 'flutter' or 'lco'")));
        }
    };
    let request = ops::GridRequest { axes: named, quantity };
    let r = run_op(py, threads, move |control| ops::grid(&c, &request, control))?;
    // The axis columns first, then the record's.
    let out = PyDict::new(py);
    for (k, name) in r.axes.iter().enumerate() {
        out.set_item(name, arr1(py, r.axis(k).collect()))?;
    }
    for (k, v) in table_dict(py, &r.table())?.iter() {
        out.set_item(k, v)?;
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------------------
// Two-parameter maps: the atlas and the bifurcation curves

/// A core error of an operation over `param`: a value of the field out of its range (the message
/// starts with the field's TOML key) is said to come from `param`.
fn param_err(key: &'static str) -> impl Fn(PyErr) -> PyErr {
    move |e| {
        Python::attach(|py| {
            let msg = e.value(py).to_string();
            if e.is_instance_of::<PyValueError>(py) && msg.starts_with(key) {
                PyValueError::new_err(format!("param: {msg}"))
            } else {
                e
            }
        })
    }
}

/// The atlas request of the Python arguments, and the name of its speed axis.
fn atlas_request(
    param: (convert::Field, Vec<f64>),
    speed_ratio: Option<&Bound<'_, PyAny>>,
    speed: Option<&Bound<'_, PyAny>>,
    dt: f64,
    tau_end: f64,
    stability: bool,
) -> PyResult<(&'static str, ops::AtlasRequest)> {
    let values = |name: &str, v: &Bound<'_, PyAny>| -> PyResult<Vec<f64>> {
        let v = float_array(name, v)?;
        if v.is_empty() {
            return Err(PyValueError::new_err(format!("{name}: give at least one value")));
        }
        Ok(v)
    };
    let (axis, speeds) = match (speed_ratio.filter(|v| !v.is_none()), speed.filter(|v| !v.is_none())) {
        (Some(r), None) => ("speed_ratio", ops::AtlasSpeeds::Ratios(values("speed_ratio", r)?)),
        (None, Some(u)) => ("speed", ops::AtlasSpeeds::Free(values("speed", u)?)),
        (None, None) => {
            return Err(PyValueError::new_err("speed_ratio, speed: give speed_ratio (U/U_L) or speed (U*) values"));
        }
        (Some(_), Some(_)) => {
            return Err(PyValueError::new_err("speed_ratio, speed: give one of speed_ratio and speed, not both"));
        }
    };
    if param.1.is_empty() {
        return Err(PyValueError::new_err("param: give at least one value"));
    }
    // The request's defaults, then the settings given (fields added to the request keep their
    // defaults here until Python exposes them).
    let mut request = ops::AtlasRequest::at((param.0.key.to_string(), param.1), speeds);
    request.dt = dt;
    request.tau_end = tau_end;
    request.stability = stability;
    Ok((axis, request))
}

/// The grid of an atlas as ``atlas`` reads its arguments, without running it: ``(param keyword,
/// param values, speed axis name, speeds)``. For splitting an atlas into chunks of param
/// values (``sweptwing.distributed.atlas``); raises what ``atlas`` raises for bad arguments.
#[pyfunction]
#[pyo3(signature = (param, *, speed_ratio = None, speed = None, dt = 0.05, tau_end = 10000.0, stability = false))]
fn _atlas_grid(
    py: Python<'_>,
    #[pyo3(from_py_with = convert::param_values)] param: (convert::Field, Vec<f64>),
    speed_ratio: Option<&Bound<'_, PyAny>>,
    speed: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = arg::dt)] dt: f64,
    #[pyo3(from_py_with = arg::tau_end)] tau_end: f64,
    #[pyo3(from_py_with = arg::stability)] stability: bool,
) -> PyResult<(&'static str, Py<PyAny>, &'static str, Py<PyAny>)> {
    let keyword = param.0.keyword;
    let (axis, r) = atlas_request(param, speed_ratio, speed, dt, tau_end, stability)?;
    Ok((keyword, arr1(py, r.param.1), axis, arr1(py, r.speeds.values().to_vec())))
}

/// The atlas (``sweptwing atlas``): what the motion from the case's initial condition settles
/// into at every point of the grid ``param`` × speed, the param outer and the speed inner.
///
/// ``param`` is ``(field, values)``: a numeric case field by keyword or TOML key (``"sweep_deg"``,
/// ``"mu"``, ``"section.mu"``, ...) and a 1-D array of its values. The speeds are either
/// ``speed_ratio`` (U/U_L, each relative to the flutter speed of its own param value; a value
/// whose case has no flutter point gives rows of kind ``"no-flutter"`` with NaN, nothing run) or
/// ``speed`` (free-stream U*, common to all values), a 1-D array; give one of them. ``dt`` and
/// ``tau_end`` are the step and the longest run at each point, in τ. Every point equals
/// :func:`lco` at that case and speed bit for bit. With ``stability``, each periodic point also
/// gets its harmonic-balance orbit (all harmonics, H = 9) and Floquet stability: columns
/// ``hb_amplitude_deg``, ``stable`` and ``leading_multiplier``. ``threads`` sizes a local pool
/// (None: all cores); ``progress=True`` shows a tqdm bar of the points done (with ``stability``
/// each point counts twice: its run and its orbit). Releases the GIL; Ctrl-C stops it.
/// :func:`sweptwing.atlas` presents the result as an xarray Dataset or a pandas DataFrame.
///
/// Parameters
/// ----------
/// case : Case, str or os.PathLike
///     A ``Case``, a preset name or a TOML file path.
/// param : tuple
///     ``(field, values)``: a numeric case field and a 1-D array of its values.
/// speed_ratio : array_like, optional
///     Speed ratios U/U_L (1-D).
/// speed : array_like, optional
///     Free-stream speeds U* (1-D; instead of ``speed_ratio``).
/// dt : float
///     RK4 step, τ.
/// tau_end : float
///     Longest run at each point, τ.
/// stability : bool
///     Also the harmonic-balance orbit and Floquet stability of each periodic point.
/// threads : int, optional
///     Size of a local thread pool (None: all cores).
/// progress : bool
///     Show a tqdm progress bar of the points done (needs ``sweptwing[progress]``).
///
/// Returns
/// -------
/// Atlas
///     One row per grid point.
///
/// Raises
/// ------
/// ValueError
///     For a bad argument or case field (the message names it).
/// ImportError
///     With ``progress=True`` and no tqdm.
#[pyfunction]
#[pyo3(signature = (case, param, *, speed_ratio = None, speed = None, dt = 0.05, tau_end = 10000.0,
                    stability = false, threads = None, progress = false))]
#[allow(clippy::too_many_arguments)]
fn atlas(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = convert::param_values)] param: (convert::Field, Vec<f64>),
    speed_ratio: Option<&Bound<'_, PyAny>>,
    speed: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = arg::dt)] dt: f64,
    #[pyo3(from_py_with = arg::tau_end)] tau_end: f64,
    #[pyo3(from_py_with = arg::stability)] stability: bool,
    #[pyo3(from_py_with = arg::threads)] threads: Option<usize>,
    #[pyo3(from_py_with = arg::progress)] progress: bool,
) -> PyResult<Atlas> {
    let c = case_arg(case, None, None)?;
    let field = param.0;
    let (axis, request) = atlas_request(param, speed_ratio, speed, dt, tau_end, stability)?;
    let param_values = arr1(py, request.param.1.clone());
    let speed_values = arr1(py, request.speeds.values().to_vec());
    let points = request.param.1.len() * request.speeds.values().len();
    let bar = progress_bar(py, progress, if stability { 2 * points } else { points }, "atlas")?;
    let r = run_op_progress(py, threads, bar, move |control| ops::atlas(&c, &request, control))
        .map_err(param_err(field.key))?;
    warn(py, &r)?;
    let t = r.table();
    Ok(Atlas {
        param: field.keyword.to_string(),
        speed_axis: axis.to_string(),
        param_values,
        speeds: speed_values,
        columns: table_dict(py, &t)?.unbind(),
        schema: schema_of(t.columns),
    })
}

/// Bifurcation curves in a case field and speed: the Hopf curve (the flutter boundary, with the
/// first Lyapunov coefficient and its Bautin points) and the curves of the LCO bifurcations
/// (folds, branch points, period doubling, Neimark–Sacker) seeded from one-parameter branches,
/// each continued by pseudo-arclength.
///
/// ``param`` is ``(field, (lo, hi))``: a numeric case field by keyword or TOML key and its range,
/// lo < hi. ``harmonics`` is the highest harmonic H of the LCO curves; ``to`` the highest speed
/// ratio U/U_L of the seeding branches and the curves; ``seeds`` the param values (evenly spaced,
/// ends included) whose branches seed the LCO curves; ``max_points`` the most points per curve.
/// Releases the GIL; Ctrl-C stops it. :func:`sweptwing.curves` presents the result as a pandas
/// DataFrame.
///
/// Parameters
/// ----------
/// case : Case, str or os.PathLike
///     A ``Case``, a preset name or a TOML file path.
/// param : tuple
///     ``(field, (lo, hi))``: a numeric case field and its range.
/// harmonics : int
///     Highest harmonic H of the LCO curves.
/// to : float
///     Highest U/U_L of the seeding branches and the curves.
/// seeds : int
///     Param values whose branches seed the LCO curves.
/// max_points : int
///     Most points per curve.
///
/// Returns
/// -------
/// Curves
///     One row per curve point.
///
/// Raises
/// ------
/// ValueError
///     For a bad argument or case field (the message names it).
#[pyfunction]
#[pyo3(signature = (case, param, *, harmonics = 9, to = 3.0, seeds = 5, max_points = 400))]
fn curves(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = convert::param_range)] param: (convert::Field, f64, f64),
    #[pyo3(from_py_with = arg::harmonics)] harmonics: usize,
    #[pyo3(from_py_with = arg::to)] to: f64,
    #[pyo3(from_py_with = arg::seeds)] seeds: usize,
    #[pyo3(from_py_with = arg::max_points)] max_points: usize,
) -> PyResult<Curves> {
    let c = case_arg(case, None, None)?;
    let (field, lo, hi) = param;
    let request = ops::CurvesRequest {
        param: (field.key.to_string(), lo, hi),
        options: sweptwing_core::curves::CurveOptions { harmonics, to, seeds, max_points },
    };
    let r = run_op(py, None, move |control| ops::curves(&c, &request, control)).map_err(param_err(field.key))?;
    warn(py, &r)?;
    let t = r.table();
    Ok(Curves {
        param: field.keyword.to_string(),
        range: (lo, hi),
        columns: table_dict(py, &t)?.unbind(),
        schema: schema_of(t.columns),
        notes: t.notes.clone(),
    })
}

/// Static equilibria of the case at one speed — isolated points, or a continuum across a
/// freeplay gap with no stiffness and no angle-dependent aerodynamic moment — and the linear
/// stability of each region of its piecewise springs (stable, flutter, divergence or neutral).
/// Give ``speed_ratio`` (U/U_L) or ``speed`` (U*) (``sweptwing equilibria``).
///
/// Parameters
/// ----------
/// case : Case, str or os.PathLike
///     A ``Case``, a preset name or a TOML file path.
/// speed_ratio : float, optional
///     U/U_L.
/// speed : float, optional
///     Free-stream U* (instead of ``speed_ratio``).
/// sweep_deg : float, optional
///     Sweep angle Λ override, degrees.
/// lift_slope : {"2pi", "3d"} or float, optional
///     Lift-slope override: a model or C_Lα per radian.
///
/// Returns
/// -------
/// Equilibria
///     One row per equilibrium and per region.
///
/// Raises
/// ------
/// ValueError
///     For a bad argument or case field (the message names it).
#[pyfunction]
#[pyo3(signature = (case, speed_ratio = None, *, speed = None, sweep_deg = None, lift_slope = None))]
fn equilibria(
    py: Python<'_>,
    case: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = arg::speed_ratio)] speed_ratio: Option<f64>,
    #[pyo3(from_py_with = arg::speed)] speed: Option<f64>,
    #[pyo3(from_py_with = arg::sweep_deg)] sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
) -> PyResult<Equilibria> {
    let c = case_arg(case, sweep_deg, lift_slope)?;
    let request = ops::EquilibriaRequest { speed: speed_of(speed_ratio, speed)? };
    let r = run_op(py, None, move |control| ops::equilibria(&c, &request, control))?;
    let t = r.table();
    Ok(Equilibria { columns: table_dict(py, &t)?.unbind(), schema: schema_of(t.columns), notes: t.notes.clone() })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(flutter, m)?)?;
    m.add_function(wrap_pyfunction!(_flutter_timed, m)?)?;
    m.add_function(wrap_pyfunction!(flutter_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(flutter_modes, m)?)?;
    m.add_function(wrap_pyfunction!(vg, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(lco, m)?)?;
    m.add_function(wrap_pyfunction!(harmonic_balance, m)?)?;
    m.add_function(wrap_pyfunction!(branch, m)?)?;
    m.add_function(wrap_pyfunction!(jumps, m)?)?;
    m.add_function(wrap_pyfunction!(bifurcation, m)?)?;
    m.add_function(wrap_pyfunction!(grid_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(atlas, m)?)?;
    m.add_function(wrap_pyfunction!(_atlas_grid, m)?)?;
    m.add_function(wrap_pyfunction!(curves, m)?)?;
    m.add_function(wrap_pyfunction!(equilibria, m)?)?;
    Ok(())
}
