//! `sweptwing._core`: the compiled half of the `sweptwing` Python package.
//!
//! Every function here wraps one computation of `sweptwing-core` the way the CLI composes it
//! (`crates/sweptwing-cli/src/commands.rs`), and returns a small frozen result object whose
//! attribute names are the CLI's JSON keys. The pure-Python package `sweptwing` re-exports them.
//!
//! Conventions:
//! - a case argument is a `Case`, a preset name or a TOML file path, with the common overrides
//!   `sweep_deg=` and `lift_slope=`;
//! - bad input raises `ValueError` naming the field or argument (every argument's rule is in
//!   `convert`: ints only for counts, real numbers not bools or strings, real 1-D arrays, thread
//!   counts up to the cores available, caps on what would not fit in memory); a computation that
//!   cannot finish (non-convergence, no flutter point where one is needed) raises `RuntimeError`;
//! - long computations run on a worker thread with the GIL released while the calling thread
//!   polls for Ctrl-C (`KeyboardInterrupt`) every 20 ms; sweeps stop between points;
//! - arrays in are any 1-D sequence of numbers (strided views are copied), arrays out are numpy
//!   arrays built from one contiguous buffer without element-by-element copies.
#![forbid(unsafe_code)]

mod case;
mod compute;
mod convert;
mod results;

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

pub use case::PyCase;

/// The core's errors as Python exceptions: input errors (`Error::is_input`: bad fields and
/// arguments, unusable steps, caps) are `ValueError`, the rest `RuntimeError`.
pub(crate) fn core_err(e: sweptwing_core::Error) -> PyErr {
    if e.is_input() { PyValueError::new_err(e.to_string()) } else { PyRuntimeError::new_err(e.to_string()) }
}

/// A local rayon pool of `n` threads (pitfall 11: a Dask worker must not start a pool as wide as
/// its machine for every task).
pub(crate) fn thread_pool(threads: Option<usize>) -> PyResult<Option<rayon::ThreadPool>> {
    match threads {
        None => Ok(None),
        Some(0) => Err(PyValueError::new_err("threads = 0: must be >= 1 (or None for all cores)")),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .thread_name(|i| format!("sweptwing-{i}"))
            .build()
            .map(Some)
            .map_err(|e| PyRuntimeError::new_err(format!("cannot start {n} threads: {e}"))),
    }
}

/// Runs `work` on a worker thread (inside a local pool of `threads` when given) with the GIL
/// released, while the calling thread checks for signals every 20 ms. On `KeyboardInterrupt`
/// (or any exception a signal handler raises) the stop flag is set — sweeps that watch it end
/// at the next point — and the exception is raised at once; the worker's result is dropped.
pub(crate) fn interruptible<T, F>(py: Python<'_>, threads: Option<usize>, work: F) -> PyResult<T>
where
    F: FnOnce(&AtomicBool) -> T + Send + 'static,
    T: Send + 'static,
{
    interruptible_with_progress(py, threads, None, move |stop, _| work(stop))
}

/// A progress bar (`tqdm.auto.tqdm`) over `total` points, or None when `progress` is False.
/// tqdm is optional: without it `progress=True` raises `ImportError` naming the extra.
pub(crate) fn progress_bar(py: Python<'_>, progress: bool, total: usize, desc: &str) -> PyResult<Option<Py<PyAny>>> {
    if !progress {
        return Ok(None);
    }
    let tqdm = py.import("tqdm.auto").map_err(|_| {
        pyo3::exceptions::PyImportError::new_err(
            "progress=True needs tqdm: pip install 'sweptwing[progress]' (or pip install tqdm)",
        )
    })?;
    let kwargs = pyo3::types::PyDict::new(py);
    kwargs.set_item("total", total)?;
    kwargs.set_item("desc", desc)?;
    kwargs.set_item("unit", "point")?;
    Ok(Some(tqdm.getattr("tqdm")?.call((), Some(&kwargs))?.unbind()))
}

/// [`interruptible`] with a progress bar: `work` gets a counter of finished points besides the
/// stop flag (the operation's control ticks it), and every 20 ms the calling thread moves `bar`
/// (a tqdm bar, with the GIL) by the points finished since; the bar is closed at the end, on
/// success, error or interrupt alike. The computation is the same with and without a bar.
pub(crate) fn interruptible_with_progress<T, F>(
    py: Python<'_>,
    threads: Option<usize>,
    bar: Option<Py<PyAny>>,
    work: F,
) -> PyResult<T>
where
    F: FnOnce(&AtomicBool, &AtomicUsize) -> T + Send + 'static,
    T: Send + 'static,
{
    let pool = thread_pool(threads)?;
    let stop = Arc::new(AtomicBool::new(false));
    let done = Arc::new(AtomicUsize::new(0));
    let (tx, rx) = std::sync::mpsc::channel();
    let flag = Arc::clone(&stop);
    let count = Arc::clone(&done);
    std::thread::Builder::new()
        .name("sweptwing-call".into())
        .spawn(move || {
            let out = match pool {
                Some(p) => p.install(|| work(&flag, &count)),
                None => work(&flag, &count),
            };
            let _ = tx.send(out);
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start a worker thread: {e}")))?;
    let mut shown = 0usize;
    // Moves the bar to the points finished so far (with the GIL).
    let mut advance = |py: Python<'_>| -> PyResult<()> {
        if let Some(b) = &bar {
            let now = done.load(Ordering::Relaxed);
            if now > shown {
                b.call_method1(py, "update", (now - shown,))?;
                shown = now;
            }
        }
        Ok(())
    };
    let step = &mut advance;
    let out = py.detach(move || {
        loop {
            match rx.recv_timeout(Duration::from_millis(20)) {
                Ok(v) => return Ok(v),
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                    if let Err(e) = Python::attach(|py| {
                        py.check_signals()?;
                        step(py)
                    }) {
                        stop.store(true, Ordering::Relaxed);
                        return Err(e);
                    }
                }
                Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                    return Err(PyRuntimeError::new_err("the computation panicked (a bug: please report it)"));
                }
            }
        }
    });
    if let Some(b) = &bar {
        if out.is_ok() {
            advance(py)?;
        }
        b.call_method0(py, "close")?;
    }
    out
}

/// Nonlinear aeroelastic analysis of swept wings (Eken & Kaya 2015): the compiled core.
///
/// Import `sweptwing` rather than this module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("PRESETS", pyo3::types::PyTuple::new(m.py(), sweptwing_core::case::PRESETS)?)?;
    m.add("MAX_VALID_PITCH_DEG", sweptwing_core::lco::MAX_VALID_PITCH_DEG)?;
    m.add_class::<PyCase>()?;
    results::register(m)?;
    compute::register(m)?;
    Ok(())
}
