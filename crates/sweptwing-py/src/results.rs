//! Result objects: small, frozen, picklable; attribute names are the CLI's JSON keys.
//!
//! Each class is declared once by `result_class!`, which writes the struct (every field a
//! read-only attribute), a constructor taking every field (so that `__reduce__` can rebuild the
//! object: pickling for Dask and multiprocessing), `__repr__`, and `to_dict()` over the class's
//! table columns (the CLI's keys; scalar results give one row, sweeps one array per column).

use num_complex::Complex64;
use numpy::PyArray1;
use pyo3::IntoPyObjectExt;
use pyo3::exceptions::{PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple, PyType};
use sweptwing_core::ops::{self, Column, Kind, Record, Table, Value};

/// `repr` of one attribute, arrays and long lists summarised.
fn short_repr(v: &Bound<'_, PyAny>) -> PyResult<String> {
    if v.hasattr("shape")? && v.hasattr("dtype")? {
        return Ok(format!("array(shape={}, dtype={})", v.getattr("shape")?.repr()?, v.getattr("dtype")?.str()?));
    }
    if let Ok(l) = v.cast::<PyList>()
        && l.len() > 6
    {
        return Ok(format!("[...{} items]", l.len()));
    }
    Ok(v.repr()?.to_string())
}

pub(crate) fn repr_of(name: &str, fields: &[&str], values: &[Bound<'_, PyAny>]) -> PyResult<String> {
    let parts: PyResult<Vec<String>> =
        fields.iter().zip(values).map(|(k, v)| Ok(format!("{k}={}", short_repr(v)?))).collect();
    Ok(format!("{name}({})", parts?.join(", ")))
}

/// One attribute from a dict of attributes.
fn field<'py, T: FromPyObjectOwned<'py>>(d: &Bound<'py, PyDict>, name: &str) -> PyResult<T> {
    let v = d.get_item(name)?.ok_or_else(|| PyKeyError::new_err(format!("no value for {name}")))?;
    v.extract().map_err(|e| PyValueError::new_err(format!("{name}: {}", Into::<PyErr>::into(e))))
}

/// A record's table as attributes: for a one-row record each column's value (None for null);
/// for a table, numbers as numpy arrays (float columns with NaN where the table has null, so
/// that they plot), counts as int64 and flags as bool arrays, names and optional flags as lists.
pub(crate) fn table_dict<'py>(py: Python<'py>, t: &Table) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (i, c) in t.columns.iter().enumerate() {
        let cells = t.rows.iter().map(|r| &r[i]);
        let v: Bound<'py, PyAny> = if t.single {
            cell(py, t.rows.first().map_or(&Value::Null, |r| &r[i]))?
        } else {
            match c.kind {
                Kind::Float | Kind::OptFloat => {
                    PyArray1::from_vec(py, cells.map(|v| v.as_f64().unwrap_or(f64::NAN)).collect()).into_any()
                }
                Kind::Int => {
                    PyArray1::from_vec(py, cells.map(|v| v.as_f64().map_or(0, |x| x as i64)).collect()).into_any()
                }
                Kind::Bool => {
                    PyArray1::from_vec(py, cells.map(|v| matches!(v, Value::Bool(true))).collect()).into_any()
                }
                Kind::OptBool | Kind::Text | Kind::OptText => {
                    PyList::new(py, cells.map(|v| cell(py, v)).collect::<PyResult<Vec<_>>>()?)?.into_any()
                }
            }
        };
        d.set_item(c.name, v)?;
    }
    Ok(d)
}

fn cell<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    match v {
        Value::Float(x) => x.into_bound_py_any(py),
        Value::Int(n) => n.into_bound_py_any(py),
        Value::Bool(b) => b.into_bound_py_any(py),
        Value::Text(s) => s.as_ref().into_bound_py_any(py),
        Value::Null => Ok(py.None().into_bound(py)),
    }
}

/// `to_dict()`: the record's columns, as the CLI's JSON has them: a one-row record's values
/// (None for null); a table's columns, numbers as numpy arrays except optional ones, which are
/// lists with None where the JSON has null (never NaN).
fn schema_dict<'py>(obj: &Bound<'py, PyAny>, schema: &[Column], single: bool) -> PyResult<Bound<'py, PyDict>> {
    let py = obj.py();
    let d = PyDict::new(py);
    for c in schema {
        let v = obj.getattr(c.name)?;
        let v = if !single && c.kind == Kind::OptFloat {
            let xs: Vec<f64> = v.extract()?;
            PyList::new(py, xs.into_iter().map(|x| if x.is_finite() { Some(x) } else { None }))?.into_any()
        } else {
            v
        };
        d.set_item(c.name, v)?;
    }
    Ok(d)
}

macro_rules! result_class {
    (
        $(#[doc = $doc:literal])*
        $name:ident <$record:ty> {
            $( $(#[doc = $fdoc:literal])* $field:ident : $ty:ty ),* $(,)?
        }
        methods { $($methods:tt)* }
        $($tabular:ident)?
    ) => {
        $(#[doc = $doc])*
        ///
        /// Parameters
        /// ----------
        $( #[doc = stringify!($field)] $(#[doc = concat!("   ", $fdoc)])* )*
        #[pyclass(module = "sweptwing._core", frozen, get_all)]
        pub struct $name {
            $( $(#[doc = $fdoc])* pub $field: $ty, )*
        }

        impl $name {
            /// Attribute names, in constructor order.
            pub const FIELDS: &'static [&'static str] = &[$(stringify!($field)),*];
            /// The record whose columns `to_dict` returns (the CLI's JSON keys).
            pub const SCHEMA: &'static [Column] = <$record as Record>::COLUMNS;
            /// One row (scalars) rather than rows (arrays).
            pub const SINGLE: bool = <$record as Record>::SINGLE;

            /// Builds the object from a dict holding every attribute by name (the record's
            /// columns as [`table_dict`] gives them, and the extras).
            pub fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Self> {
                Ok(Self { $( $field: field(d, stringify!($field))?, )* })
            }

            fn values<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyAny>>> {
                Ok(vec![$( (&self.$field).into_bound_py_any(py)? ),*])
            }
        }

        #[pymethods]
        impl $name {
            #[new]
            #[pyo3(signature = ($($field),*))]
            #[allow(clippy::too_many_arguments)]
            fn __new__($($field: $ty),*) -> Self {
                Self { $($field),* }
            }

            fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyType>, Bound<'py, PyTuple>)> {
                let py = slf.py();
                Ok((slf.get_type(), PyTuple::new(py, slf.get().values(py)?)?))
            }

            fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
                repr_of(stringify!($name), Self::FIELDS, &self.values(py)?)
            }

            $($methods)*

            $(
                /// The table as a pandas DataFrame, one row per table row, each column's unit
                /// and meaning (from the operation's column schema) in ``attrs["units"]`` and
                /// ``attrs["descriptions"]``.
                ///
                /// Returns
                /// -------
                /// pandas.DataFrame
                ///     The columns of ``to_dict()``, null as NaN (numbers) or None.
                ///
                /// Raises
                /// ------
                /// ImportError
                ///     Without pandas (``pip install 'sweptwing[pandas]'``).
                fn to_pandas<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
                    let _ = stringify!($tabular);
                    frames(slf.as_any(), "to_pandas")
                }

                /// The table as an xarray Dataset, one data variable per column, each with
                /// ``attrs["units"]`` and ``attrs["long_name"]`` from the operation's column
                /// schema.
                ///
                /// Returns
                /// -------
                /// xarray.Dataset
                ///     The columns over the dimension ``row`` (a V-g result: over ``speed`` and
                ///     ``root``).
                ///
                /// Raises
                /// ------
                /// ImportError
                ///     Without xarray (``pip install 'sweptwing[xarray]'``).
                fn to_xarray<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
                    frames(slf.as_any(), "to_xarray")
                }

                /// A small HTML table of the leading rows with the units, for notebooks.
                ///
                /// Returns
                /// -------
                /// str
                ///     The HTML, every text escaped.
                fn _repr_html_<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
                    frames(slf.as_any(), "repr_html")
                }
            )?
        }
    };
}

/// `sweptwing._frames.<function>(obj)`: the presentation of a table as pandas, xarray or HTML
/// (in Python, where the optional libraries are imported lazily).
fn frames<'py>(obj: &Bound<'py, PyAny>, function: &str) -> PyResult<Bound<'py, PyAny>> {
    obj.py().import("sweptwing._frames")?.getattr(function)?.call1((obj,))
}

result_class! {
    /// The linear stability boundary of a case (``sweptwing flutter``).
    ///
    /// Speeds are nondimensional: U* = U/(b ω_α) free-stream, U_n* = U* cos Λ normal to the
    /// elastic axis. ``eigenvalue`` is the critical root λ of J(U_n*) per unit τ and
    /// ``eigenvector`` its eigenvector [ξ, ξ′, θ, θ′, w1..w4] normalised to θ = 1.
    Flutter <ops::FlutterRecord> {
        /// ``"flutter"`` (a complex pair crosses), ``"divergence"`` (a real root crosses zero) or
        /// ``"stable"`` (no crossing up to ``max_speed``; ``speed`` is then that limit).
        kind: String,
        /// Free-stream speed U* = U/(b ω_α) at the crossing.
        speed: f64,
        /// Normal speed U_n* = U* cos Λ.
        speed_normal: f64,
        /// ω/ω_α of the critical root (0 for divergence).
        frequency_ratio: f64,
        /// The speed in m/s (U*·b ω_α), or None when the case has no reference.
        velocity_m_s: Option<f64>,
        /// The frequency ω in rad/s, or None when the case has no ``[wing.dimensional]``.
        frequency_rad_s: Option<f64>,
        /// The frequency ω/(2π) in Hz, or None when the case has no ``[wing.dimensional]``.
        frequency_hz: Option<f64>,
        /// Sweep angle Λ, degrees.
        sweep_deg: f64,
        /// The lift slope C_Lα used, per radian.
        lift_slope: f64,
        /// The critical eigenvalue λ, per unit τ (positive frequency of a pair).
        eigenvalue: Complex64,
        /// Its eigenvector [ξ, ξ′, θ, θ′, w1, w2, w3, w4], complex, normalised to θ = 1.
        eigenvector: Py<PyAny>,
    }
    methods {
        /// The CLI's keys: kind, speed, speed_normal, frequency_ratio, velocity_m_s,
        /// frequency_rad_s, frequency_hz, sweep_deg, lift_slope.
        ///
        /// Returns
        /// -------
        /// dict
        ///     Column name (the CLI's JSON key) → value.
        fn to_dict<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
            schema_dict(slf.as_any(), Self::SCHEMA, Self::SINGLE)
        }
    }
}

result_class! {
    /// Flutter speed against sweep (``sweptwing flutter-sweep``, paper Fig. 2): one row per
    /// sweep angle and lift-slope model, ordered by sweep angle, then by lift slope.
    FlutterSweep <ops::FlutterSweepRecord> {
        /// Sweep angle Λ, degrees.
        sweep_deg: Py<PyAny>,
        /// Lift-slope model of each row: ``"2pi"``, ``"3d"`` or the number given.
        lift_slope: Vec<String>,
        /// C_Lα of each row at its sweep, per radian.
        lift_slope_value: Py<PyAny>,
        /// ``"flutter"``, ``"divergence"`` or ``"stable"``.
        kind: Vec<String>,
        /// Flutter speed U* = U/(b ω_α).
        speed: Py<PyAny>,
        /// U_n* = U* cos Λ.
        speed_normal: Py<PyAny>,
        /// ω/ω_α at flutter.
        frequency_ratio: Py<PyAny>,
        /// Flutter speed in m/s (NaN when the case has no reference).
        velocity_m_s: Py<PyAny>,
        /// Flutter frequency in rad/s (NaN when the case has no ``[wing.dimensional]``).
        frequency_rad_s: Py<PyAny>,
        /// Flutter frequency in Hz (NaN when the case has no ``[wing.dimensional]``).
        frequency_hz: Py<PyAny>,
        /// The flutter (or divergence) speed U* with Theodorsen's exact C(k).
        speed_theodorsen: Py<PyAny>,
    }
    methods {
        /// One array per column.
        ///
        /// Returns
        /// -------
        /// dict
        ///     Column name (the CLI's JSON key) → value.
        fn to_dict<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
            schema_dict(slf.as_any(), Self::SCHEMA, Self::SINGLE)
        }
        fn __len__(&self) -> usize {
            self.kind.len()
        }
    }
    tabular
}

result_class! {
    /// The flutter boundary with 1+1, 2+2, ... bending and torsion modes
    /// (``sweptwing flutter-modes``): the convergence of the boundary in the modes, with
    /// R. T. Jones's lags and with Theodorsen's function, one row per mode count.
    FlutterModes <ops::FlutterModesRecord> {
        /// ``"N+M"`` of each row.
        modes: Vec<String>,
        /// ``"flutter"``, ``"divergence"`` or ``"stable"`` (Jones).
        kind: Vec<String>,
        /// Flutter speed U* = U/(b ω_α), Jones.
        speed: Py<PyAny>,
        /// ω/ω_α at flutter, Jones.
        frequency_ratio: Py<PyAny>,
        /// Flutter speed in m/s, Jones (NaN without a reference).
        velocity_m_s: Py<PyAny>,
        /// Flutter frequency in rad/s, Jones (NaN without a dimensional wing).
        frequency_rad_s: Py<PyAny>,
        /// The Jones speed against the row before, percent (NaN for the first row).
        speed_change_pct: Py<PyAny>,
        /// Flutter speed U* with Theodorsen's function.
        speed_theodorsen: Py<PyAny>,
        /// ω/ω_α at flutter with Theodorsen's function.
        frequency_ratio_theodorsen: Py<PyAny>,
        /// Flutter speed in m/s with Theodorsen's function.
        velocity_m_s_theodorsen: Py<PyAny>,
        /// Flutter frequency in rad/s with Theodorsen's function.
        frequency_rad_s_theodorsen: Py<PyAny>,
        /// The Theodorsen speed against the row before, percent.
        speed_theodorsen_change_pct: Py<PyAny>,
    }
    methods {
        /// One array per column.
        ///
        /// Returns
        /// -------
        /// dict
        ///     Column name (the CLI's JSON key) → value.
        fn to_dict<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
            schema_dict(slf.as_any(), Self::SCHEMA, Self::SINGLE)
        }
        fn __len__(&self) -> usize {
            self.kind.len()
        }
    }
    tabular
}

result_class! {
    /// Damping and frequency of every root against speed (``sweptwing vg``), the roots tracked by
    /// continuity: arrays of shape (n, r), one column per root (r = 8 for one bending and one
    /// torsion mode, 4(N + M) for several), so that ``plt.plot(r.speed, r.damping_ratio)`` draws
    /// the V-g diagram.
    Vg <ops::VgRecord> {
        /// Free-stream speeds U*, shape (n,).
        speed: Py<PyAny>,
        /// Root numbers 0..r−1, shape (r,).
        root: Py<PyAny>,
        /// Re λ per unit τ, shape (n, r).
        real: Py<PyAny>,
        /// Im λ per unit τ, shape (n, r).
        imag: Py<PyAny>,
        /// Growth rate σ/ω_α = Re λ · U_n* (positive is unstable), shape (n, r).
        growth_rate: Py<PyAny>,
        /// Damping ratio ζ = −Re λ/|λ|, shape (n, r).
        damping_ratio: Py<PyAny>,
        /// ω/ω_α = Im λ · U_n*, shape (n, r).
        frequency_ratio: Py<PyAny>,
        /// λ per unit τ, complex, shape (n, r).
        eigenvalue: Py<PyAny>,
    }
    methods {
        /// The CLI's rows (one per speed and root, r·n rows): speed, root, real, imag,
        /// growth_rate, damping_ratio, frequency_ratio.
        ///
        /// Returns
        /// -------
        /// dict
        ///     Column name (the CLI's JSON key) → value.
        fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
            let np = py.import("numpy")?;
            let n: usize = self.speed.bind(py).len()?;
            let d = PyDict::new(py);
            let roots: usize = self.root.bind(py).len()?;
            d.set_item("speed", np.call_method1("repeat", (self.speed.bind(py), roots))?)?;
            d.set_item("root", np.call_method1("tile", (self.root.bind(py), n))?)?;
            for (k, v) in [
                ("real", &self.real),
                ("imag", &self.imag),
                ("growth_rate", &self.growth_rate),
                ("damping_ratio", &self.damping_ratio),
                ("frequency_ratio", &self.frequency_ratio),
            ] {
                d.set_item(k, v.bind(py).call_method0("ravel")?)?;
            }
            Ok(d)
        }
        fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
            self.speed.bind(py).len()
        }
    }
    tabular
}

fn column<'py>(states: &Bound<'py, PyAny>, i: usize) -> PyResult<Bound<'py, PyAny>> {
    let py = states.py();
    states.get_item((pyo3::types::PySlice::full(py), i))
}

result_class! {
    /// A time history by RK4 (``sweptwing simulate``): τ and the eight states
    /// [ξ, ξ′, θ, θ′, w1, w2, w3, w4] (ξ = h/b plunge, θ tip pitch in radians, primes d/dτ,
    /// w the Wagner lag states), every ``every``-th step.
    Simulation <ops::SimulateRecord> {
        /// Reduced time τ = U_n t / b of each sample, shape (n,).
        tau: Py<PyAny>,
        /// The states, shape (n, 8), C order: row k is the state at ``tau[k]``.
        states: Py<PyAny>,
        /// Free-stream speed U* of the run.
        speed: f64,
        /// U/U_L when the run was given as a speed ratio, else None.
        speed_ratio: Option<f64>,
        /// Why it stopped: ``"end-time"``, ``"decayed"`` (came to rest; ``decay_stop=False``
        /// keeps going) or ``"diverged"`` (|θ| beyond 2π or a non-finite state).
        reason: String,
        /// τ at the stop.
        tau_end: f64,
        /// RK4 steps taken.
        steps: u64,
        /// Tip twist Σⱼ θⱼ φ_α,j(1) in degrees and tip deflection Σᵢ ξᵢ φ_h,i(1) in semichords,
        /// shape (n, 2), over all the modes (the states hold the first modes' places).
        tips: Py<PyAny>,
    }
    methods {
        /// Plunge ξ = h/b, shape (n,) (a view of ``states[:, 0]``).
        #[getter]
        fn xi<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
            column(self.states.bind(py), 0)
        }
        /// Plunge rate ξ′ = dξ/dτ, shape (n,).
        #[getter]
        fn xi_rate<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
            column(self.states.bind(py), 1)
        }
        /// Pitch θ, radians, shape (n,).
        #[getter]
        fn theta<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
            column(self.states.bind(py), 2)
        }
        /// Pitch rate θ′ = dθ/dτ, radians per unit τ, shape (n,).
        #[getter]
        fn theta_rate<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
            column(self.states.bind(py), 3)
        }
        /// Wagner lag state w1, shape (n,).
        #[getter]
        fn w1<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
            column(self.states.bind(py), 4)
        }
        /// Wagner lag state w2, shape (n,).
        #[getter]
        fn w2<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
            column(self.states.bind(py), 5)
        }
        /// Wagner lag state w3, shape (n,).
        #[getter]
        fn w3<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
            column(self.states.bind(py), 6)
        }
        /// Wagner lag state w4, shape (n,).
        #[getter]
        fn w4<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
            column(self.states.bind(py), 7)
        }
        /// Tip twist in degrees, shape (n,) (a view of ``tips[:, 0]``).
        #[getter]
        fn tip_twist_deg<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
            column(self.tips.bind(py), 0)
        }
        /// Tip deflection in semichords, shape (n,) (a view of ``tips[:, 1]``).
        #[getter]
        fn tip_deflection<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
            column(self.tips.bind(py), 1)
        }
        /// The CLI's columns: tau, the eight states and the tip values by name (views, no
        /// copies).
        ///
        /// Returns
        /// -------
        /// dict
        ///     Column name (the CLI's JSON key) → value.
        fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
            let d = PyDict::new(py);
            d.set_item("tau", self.tau.bind(py))?;
            for (i, c) in ops::STATE_COLUMNS[1..].iter().enumerate() {
                let (array, k) = if i < 8 { (&self.states, i) } else { (&self.tips, i - 8) };
                d.set_item(c.name, column(array.bind(py), k)?)?;
            }
            Ok(d)
        }
        fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
            self.tau.bind(py).len()
        }
    }
    tabular
}

result_class! {
    /// The motion a time-domain run settles into (``sweptwing lco``): limit cycle, rest,
    /// quasi-periodic, chaotic or aperiodic motion, or divergence, measured from the Poincaré
    /// section θ′ = 0 (aperiodic motion classified by its largest Lyapunov exponent).
    Lco <ops::LcoRecord> {
        /// ``"lco"``, ``"equilibrium"``, ``"quasi-periodic"``, ``"chaotic"``, ``"aperiodic"``
        /// (bounded, not settled) or ``"divergent"``.
        kind: String,
        /// Half the peak-to-peak of θ, degrees (0 at rest, None when divergent).
        amplitude_deg: Option<f64>,
        /// Time-averaged θ, degrees (the shifted equilibrium of a swept wing; None when
        /// divergent).
        mean_deg: Option<f64>,
        /// Half the peak-to-peak of ξ = h/b (None when divergent).
        plunge_amplitude: Option<f64>,
        /// ω/ω_α of the oscillation (None at rest or when divergent).
        frequency_ratio: Option<f64>,
        /// Distinct Poincaré points (pitch maxima) per period: 1 for a period-1 LCO.
        period_k: usize,
        /// τ at which the run stopped.
        tau_end: f64,
        /// Half the peak-to-peak of the tip twist Σⱼ θⱼ φ_α,j(1) over one period, degrees (None
        /// when divergent).
        tip_twist_deg: Option<f64>,
        /// Half the peak-to-peak of the tip deflection Σᵢ ξᵢ φ_h,i(1), semichords (None when
        /// divergent).
        tip_deflection: Option<f64>,
        /// Whether the transient settled before ``tau_end``.
        converged: bool,
        /// Free-stream speed U*.
        speed: f64,
        /// U/U_L (None when given as a speed and the case has no flutter point).
        speed_ratio: Option<f64>,
        /// Time-averaged ξ.
        plunge_mean: f64,
        /// The final state [ξ, ξ′, θ, θ′, w1..w4], shape (8,).
        state: Py<PyAny>,
        /// The largest Lyapunov exponent of the settled motion per unit τ (Benettin): > 0 chaos,
        /// ≈ 0 a limit cycle or torus, < 0 rest. None unless asked for (``lyapunov=True``) and
        /// when divergent.
        lyapunov: Option<f64>,
        /// Whether the orbit lies within the model's validity: peak pitch |mean| + amplitude at
        /// most ``MAX_VALID_PITCH_DEG`` = 15° (small angles, attached flow); False when divergent.
        valid: bool,
    }
    methods {
        /// The CLI's keys.
        ///
        /// Returns
        /// -------
        /// dict
        ///     Column name (the CLI's JSON key) → value.
        fn to_dict<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
            schema_dict(slf.as_any(), Self::SCHEMA, Self::SINGLE)
        }
    }
}

result_class! {
    /// A limit cycle by Newton harmonic balance, with its Floquet stability (``sweptwing hb``).
    ///
    /// ξ(τ) = Σ a_k^ξ cos kωτ + b_k^ξ sin kωτ and likewise θ, phase fixed by b_1^θ = 0;
    /// ``cos`` and ``sin`` hold a_k and b_k, row 0 plunge ξ, row 1 pitch θ (radians), column k
    /// harmonic k. ``orbit()`` samples one period.
    HarmonicBalance <ops::HbRecord> {
        /// Always ``"lco"``.
        kind: String,
        /// Half the peak-to-peak of θ, degrees.
        amplitude_deg: f64,
        /// Mean of θ (a_0^θ), degrees.
        mean_deg: f64,
        /// Half the peak-to-peak of ξ.
        plunge_amplitude: f64,
        /// ω/ω_α = ω U_n*.
        frequency_ratio: f64,
        /// 1.
        period_k: usize,
        /// None (no time marching).
        tau_end: Option<f64>,
        /// Highest harmonic H requested.
        harmonics: usize,
        /// Whether all harmonics 0..H were carried (else the odd ones only).
        all_harmonics: bool,
        /// Largest equation residual at the solution.
        residual: f64,
        /// Share of the top retained harmonic in the motion (≪ 1e-3 when H suffices).
        truncation: f64,
        /// Floquet-stable (Hill's method).
        stable: bool,
        /// Largest real part of the Floquet exponents other than the phase mode, per unit τ.
        leading_exponent: f64,
        /// Free-stream speed U*.
        speed: f64,
        /// U/U_L (None when the case has no flutter point).
        speed_ratio: Option<f64>,
        /// Mean of ξ.
        plunge_mean: f64,
        /// Frequency ω per unit τ.
        omega: f64,
        /// Newton iterations spent.
        iterations: usize,
        /// The Floquet exponents, complex, per unit τ, shape (8,).
        exponents: Py<PyAny>,
        /// Cosine coefficients a_k, shape (2, M + 1): row 0 ξ, row 1 θ (radians).
        cos: Py<PyAny>,
        /// Sine coefficients b_k, shape (2, M + 1).
        sin: Py<PyAny>,
        /// Whether the orbit lies within the model's validity: peak pitch |mean| + amplitude at
        /// most ``MAX_VALID_PITCH_DEG`` = 15° (small angles, attached flow).
        valid: bool,
        /// The case solved.
        case: Py<crate::PyCase>,
    }
    methods {
        /// The CLI's keys.
        ///
        /// Returns
        /// -------
        /// dict
        ///     Column name (the CLI's JSON key) → value.
        fn to_dict<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
            schema_dict(slf.as_any(), Self::SCHEMA, Self::SINGLE)
        }
        /// One period of the orbit at ``points`` equally spaced phases (both ends included):
        /// ``(tau, states)`` with ``tau`` of shape (points,) from 0 to 2π/ω and ``states`` of shape
        /// (points, 8), the lag states from w = x/(ikω + ε).
        ///
        /// Parameters
        /// ----------
        /// points : int
        ///     Samples of the period, 2 up to 10⁷.
        ///
        /// Returns
        /// -------
        /// tuple of numpy.ndarray
        ///     ``(tau, states)``.
        #[pyo3(signature = (points = 256))]
        fn orbit<'py>(
            &self,
            py: Python<'py>,
            #[pyo3(from_py_with = crate::convert::arg::points)] points: usize,
        ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
            crate::compute::hb_orbit(py, self, points)
        }
    }
}

result_class! {
    /// A continued LCO branch from the flutter (Hopf) point (``sweptwing branch``), in arclength
    /// order, with the Floquet stability of every point and bifurcation labels.
    Branch <ops::BranchRecord> {
        /// U/U_L.
        speed_ratio: Py<PyAny>,
        /// Free-stream speed U*.
        speed: Py<PyAny>,
        /// Speed in m/s (NaN without a reference).
        velocity_m_s: Py<PyAny>,
        /// ω in rad/s (NaN without ``[wing.dimensional]``).
        frequency_rad_s: Py<PyAny>,
        /// ω/(2π) in Hz (NaN without ``[wing.dimensional]``).
        frequency_hz: Py<PyAny>,
        /// Half the peak-to-peak of θ, degrees.
        amplitude_deg: Py<PyAny>,
        /// Mean of θ, degrees.
        mean_deg: Py<PyAny>,
        /// Half the peak-to-peak of ξ.
        plunge_amplitude: Py<PyAny>,
        /// ω/ω_α.
        frequency_ratio: Py<PyAny>,
        /// Floquet stability of each point (None where not computed).
        stable: Vec<Option<bool>>,
        /// Largest real part of the Floquet exponents besides the phase mode, per τ (NaN where
        /// not computed).
        leading_exponent: Py<PyAny>,
        /// Bifurcation at each point: ``"hopf"``, ``"fold"``, ``"period-doubling"``,
        /// ``"neimark-sacker"``, ``"branch-point"`` or None.
        label: Vec<Option<String>>,
        /// For a labelled stability change, the interpolated U/U_L of the crossing (else NaN).
        label_at: Py<PyAny>,
        /// Truncation estimate of each balance.
        truncation: Py<PyAny>,
        /// The flutter point the branch starts from.
        flutter: Py<Flutter>,
        /// ``"supercritical"`` or ``"subcritical"`` onset.
        criticality: String,
        /// ρ − 1 ≈ c (a₁^θ)² near the Hopf point: its sign gives the criticality.
        hopf_coefficient: f64,
        /// Why the continuation stopped: ``"reached"``, ``"turned-back"``, ``"step-too-small"``,
        /// ``"max-points"``, or for a branch started with ``from_``: ``"grazing"`` (the orbit
        /// shrank onto a gap's edge), ``"unbounded"`` or ``"equilibrium"`` (the Hopf point).
        end: String,
        /// Whether each orbit lies within the model's validity (peak pitch |mean| + amplitude at
        /// most 15°), bool array.
        valid: Py<PyAny>,
    }
    methods {
        /// One array (or list) per CLI column.
        ///
        /// Returns
        /// -------
        /// dict
        ///     Column name (the CLI's JSON key) → value.
        fn to_dict<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
            schema_dict(slf.as_any(), Self::SCHEMA, Self::SINGLE)
        }
        fn __len__(&self) -> usize {
            self.stable.len()
        }
    }
    tabular
}

result_class! {
    /// Jump speeds and bistable ranges (``sweptwing jumps``): read off the continued branch and
    /// confirmed by time-domain sweeps up and down in speed. The table has one row per event.
    Jumps <ops::JumpsRecord> {
        /// ``"branch"`` or ``"time-domain"``.
        source: Vec<String>,
        /// ``"jump-up"``, ``"jump-down"``, ``"bistable"`` or a bifurcation label.
        event: Vec<String>,
        /// U/U_L of the event (the start of a bistable range).
        speed_ratio: Py<PyAny>,
        /// End of a bistable range (NaN otherwise).
        speed_ratio_to: Py<PyAny>,
        /// U/U_L where a stable branch segment ends on increasing speed.
        branch_up: Vec<f64>,
        /// U/U_L where a stable branch segment ends on decreasing speed.
        branch_down: Vec<f64>,
        /// Ranges (lo, hi) of U/U_L where two stable LCOs coexist.
        bistable: Vec<(f64, f64)>,
        /// Bifurcations other than folds: (label, U/U_L).
        bifurcations: Vec<(String, f64)>,
        /// Jumps seen in the time domain raising the speed (midpoints, U/U_L).
        time_domain_up: Vec<f64>,
        /// Jumps seen in the time domain lowering the speed.
        time_domain_down: Vec<f64>,
        /// The up sweep: dict of arrays speed_ratio, kind, amplitude_deg, mean_deg, frequency_ratio.
        up_sweep: Py<PyAny>,
        /// The down sweep, likewise.
        down_sweep: Py<PyAny>,
    }
    methods {
        /// The CLI's rows as columns.
        ///
        /// Returns
        /// -------
        /// dict
        ///     Column name (the CLI's JSON key) → value.
        fn to_dict<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
            schema_dict(slf.as_any(), Self::SCHEMA, Self::SINGLE)
        }
        fn __len__(&self) -> usize {
            self.source.len()
        }
    }
    tabular
}

result_class! {
    /// A bifurcation diagram (``sweptwing bifurcation``, paper Fig. 5a): the Poincaré points
    /// (pitch maxima after the transient) at each speed, one row per point, so that
    /// ``plt.plot(r.speed_ratio, r.alpha_deg, ".")`` draws it.
    Bifurcation <ops::BifurcationRecord> {
        /// U/U_L of each point.
        speed_ratio: Py<PyAny>,
        /// ``"up"``, ``"down"`` or ``"from-rest"``.
        direction: Vec<String>,
        /// The pitch maximum θ_max, degrees (the equilibrium pitch itself at rest).
        alpha_deg: Py<PyAny>,
        /// What the motion settled into at that speed.
        kind: Vec<String>,
        /// Time-averaged pitch, degrees (NaN from a batched diagram, which does not measure it).
        mean_deg: Py<PyAny>,
        /// Whether the motion settled before ``tau_end`` (batched: did not diverge).
        converged: Py<PyAny>,
        /// Whether each point lies within the model's validity (peak pitch at most 15°), bool
        /// array.
        valid: Py<PyAny>,
    }
    methods {
        /// One array (or list) per CLI column.
        ///
        /// Returns
        /// -------
        /// dict
        ///     Column name (the CLI's JSON key) → value.
        fn to_dict<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
            schema_dict(slf.as_any(), Self::SCHEMA, Self::SINGLE)
        }
        fn __len__(&self) -> usize {
            self.kind.len()
        }
    }
    tabular
}

// ---------------------------------------------------------------------------------------------
// Tables of point results (an array of speeds): one scalar record per row

/// One column of a row table from the rows' values of one attribute: numbers as numpy arrays
/// (optional ones with NaN for None), counts as int64, flags as bool, arrays stacked along a new
/// first axis (one per row), names and cases as lists.
trait ColumnOf {
    fn column<'py>(py: Python<'py>, values: Vec<&Self>) -> PyResult<Bound<'py, PyAny>>;
}

impl ColumnOf for f64 {
    fn column<'py>(py: Python<'py>, values: Vec<&Self>) -> PyResult<Bound<'py, PyAny>> {
        Ok(PyArray1::from_vec(py, values.into_iter().copied().collect()).into_any())
    }
}

impl ColumnOf for Option<f64> {
    fn column<'py>(py: Python<'py>, values: Vec<&Self>) -> PyResult<Bound<'py, PyAny>> {
        Ok(PyArray1::from_vec(py, values.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect()).into_any())
    }
}

impl ColumnOf for usize {
    fn column<'py>(py: Python<'py>, values: Vec<&Self>) -> PyResult<Bound<'py, PyAny>> {
        Ok(PyArray1::from_vec(py, values.into_iter().map(|&v| v as i64).collect()).into_any())
    }
}

impl ColumnOf for bool {
    fn column<'py>(py: Python<'py>, values: Vec<&Self>) -> PyResult<Bound<'py, PyAny>> {
        Ok(PyArray1::from_vec(py, values.into_iter().copied().collect()).into_any())
    }
}

impl ColumnOf for String {
    fn column<'py>(py: Python<'py>, values: Vec<&Self>) -> PyResult<Bound<'py, PyAny>> {
        Ok(PyList::new(py, values)?.into_any())
    }
}

impl ColumnOf for Py<PyAny> {
    fn column<'py>(py: Python<'py>, values: Vec<&Self>) -> PyResult<Bound<'py, PyAny>> {
        let list = PyList::new(py, values.into_iter().map(|v| v.bind(py)))?;
        py.import("numpy")?.call_method1("stack", (list,))
    }
}

impl ColumnOf for Py<crate::PyCase> {
    fn column<'py>(py: Python<'py>, values: Vec<&Self>) -> PyResult<Bound<'py, PyAny>> {
        Ok(PyList::new(py, values.into_iter().map(|v| v.bind(py)))?.into_any())
    }
}

/// A table of scalar records of `$row`, one per point of an array argument (`lco`,
/// `harmonic_balance` at an array of speeds): rows by index as the records themselves, columns
/// as attributes (the row class's attributes, as [`ColumnOf`] stacks them).
macro_rules! row_table {
    (
        $(#[doc = $doc:literal])*
        $name:ident <$row:ident> { $( $(#[doc = $fdoc:literal])* $field:ident : $ty:ty ),* $(,)? }
    ) => {
        $(#[doc = $doc])*
        ///
        /// Parameters
        /// ----------
        /// rows : list
        ///     The row records, one per point (what ``list(table)`` gives back).
        #[pyclass(module = "sweptwing._core", frozen, sequence)]
        pub struct $name {
            /// The records, one per point, in the order of the speeds given.
            pub rows: Vec<Py<$row>>,
        }

        impl $name {
            fn column_of<'py, T: ColumnOf>(&self, py: Python<'py>, get: impl Fn(&$row) -> &T) -> PyResult<Bound<'py, PyAny>> {
                T::column(py, self.rows.iter().map(|r| get(r.get())).collect())
            }
        }

        #[pymethods]
        impl $name {
            #[new]
            fn __new__(rows: Vec<Py<$row>>) -> Self {
                Self { rows }
            }

            fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyType>, (Vec<Py<$row>>,))> {
                let py = slf.py();
                Ok((slf.get_type(), (slf.get().rows.iter().map(|r| r.clone_ref(py)).collect(),)))
            }

            fn __repr__(&self) -> String {
                format!("{}(rows={}, columns=[{}])", stringify!($name), self.rows.len(), $row::FIELDS.join(", "))
            }

            fn __len__(&self) -> usize {
                self.rows.len()
            }

            fn __getitem__<'py>(&self, py: Python<'py>, index: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
                if let Ok(slice) = index.cast::<pyo3::types::PySlice>() {
                    let ix = slice.indices(self.rows.len() as isize)?;
                    let rows = (0..ix.slicelength)
                        .map(|k| self.rows[(ix.start + k as isize * ix.step) as usize].clone_ref(py))
                        .collect();
                    return Ok(Bound::new(py, Self { rows })?.into_any());
                }
                let i: isize = if index.is_instance_of::<pyo3::types::PyBool>() {
                    None
                } else {
                    index.call_method0("__index__").ok().and_then(|v| v.extract::<isize>().ok())
                }
                .ok_or_else(|| {
                    PyValueError::new_err(format!(
                        "index: expected an integer or a slice, got {}",
                        crate::convert::describe(index)
                    ))
                })?;
                let n = self.rows.len() as isize;
                let k = if i < 0 { i + n } else { i };
                if !(0..n).contains(&k) {
                    return Err(pyo3::exceptions::PyIndexError::new_err(format!("index {i}: the table has {n} rows")));
                }
                Ok(self.rows[k as usize].bind(py).clone().into_any())
            }

            fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyIterator>> {
                PyList::new(py, self.rows.iter().map(|r| r.bind(py)))?.try_iter()
            }

            /// The record's columns (the CLI's JSON keys of one point), one list per column with
            /// a value per row (None where the JSON has null).
            ///
            /// Returns
            /// -------
            /// dict
            ///     Column name to list.
            fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
                let d = PyDict::new(py);
                for c in $row::SCHEMA {
                    let values = self.rows.iter().map(|r| r.bind(py).getattr(c.name)).collect::<PyResult<Vec<_>>>()?;
                    d.set_item(c.name, PyList::new(py, values)?)?;
                }
                Ok(d)
            }

            /// The table as a pandas DataFrame, one row per point, each column's unit and
            /// meaning (from the operation's column schema) in ``attrs["units"]`` and
            /// ``attrs["descriptions"]``.
            ///
            /// Returns
            /// -------
            /// pandas.DataFrame
            ///     The columns of ``to_dict()``, null as NaN (numbers) or None.
            ///
            /// Raises
            /// ------
            /// ImportError
            ///     Without pandas (``pip install 'sweptwing[pandas]'``).
            fn to_pandas<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
                frames(slf.as_any(), "to_pandas")
            }

            /// The table as an xarray Dataset over the dimension ``row``, each data variable
            /// with ``attrs["units"]`` and ``attrs["long_name"]`` from the column schema.
            ///
            /// Returns
            /// -------
            /// xarray.Dataset
            ///     One data variable per column of ``to_dict()``.
            ///
            /// Raises
            /// ------
            /// ImportError
            ///     Without xarray (``pip install 'sweptwing[xarray]'``).
            fn to_xarray<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
                frames(slf.as_any(), "to_xarray")
            }

            /// A small HTML table of the leading rows with the units, for notebooks.
            ///
            /// Returns
            /// -------
            /// str
            ///     The HTML, every text escaped.
            fn _repr_html_<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
                frames(slf.as_any(), "repr_html")
            }

            $(
                $(#[doc = $fdoc])*
                #[getter]
                fn $field<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
                    self.column_of::<$ty>(py, |r| &r.$field)
                }
            )*
        }
    };
}

row_table! {
    /// The motion settled into at each of an array of speeds (:func:`lco` with an array): one row
    /// per speed, in the order given, each row the ``Lco`` record of that speed (bit for bit the
    /// single call's). Columns are the ``Lco`` attributes over the rows: numbers as numpy arrays
    /// (NaN for None), ``period_k`` int64, ``converged`` bool, ``state`` of shape (n, 8),
    /// ``kind`` a list.
    LcoTable <Lco> {
        /// Kind of motion of each row.
        kind: String,
        /// Half the peak-to-peak of θ, degrees (NaN when divergent).
        amplitude_deg: Option<f64>,
        /// Time-averaged θ, degrees (NaN when divergent).
        mean_deg: Option<f64>,
        /// Half the peak-to-peak of ξ = h/b (NaN when divergent).
        plunge_amplitude: Option<f64>,
        /// ω/ω_α of the oscillation (NaN at rest or when divergent).
        frequency_ratio: Option<f64>,
        /// Distinct Poincaré points per period.
        period_k: usize,
        /// τ at which each run stopped.
        tau_end: f64,
        /// Half the peak-to-peak of the tip twist, degrees (NaN when divergent).
        tip_twist_deg: Option<f64>,
        /// Half the peak-to-peak of the tip deflection, semichords (NaN when divergent).
        tip_deflection: Option<f64>,
        /// Whether each transient settled before ``tau_end``.
        converged: bool,
        /// Free-stream speed U*.
        speed: f64,
        /// U/U_L (NaN when given as a speed and the case has no flutter point).
        speed_ratio: Option<f64>,
        /// Time-averaged ξ.
        plunge_mean: f64,
        /// The final states, shape (n, 8).
        state: Py<PyAny>,
        /// The largest Lyapunov exponent per unit τ (NaN unless asked for).
        lyapunov: Option<f64>,
        /// Whether each orbit lies within the model's validity (peak pitch |mean| + amplitude at
        /// most ``MAX_VALID_PITCH_DEG``).
        valid: bool,
    }
}

row_table! {
    /// Limit cycles by harmonic balance at each of an array of speeds (:func:`harmonic_balance`
    /// with an array): one row per speed, in the order given, each row the ``HarmonicBalance``
    /// record of that speed (bit for bit the single call's). Columns are its attributes over the
    /// rows: numbers as numpy arrays, ``exponents`` of shape (n, 8), ``cos`` and ``sin`` of shape
    /// (n, 2, M + 1), ``kind`` and ``case`` lists.
    HarmonicBalanceTable <HarmonicBalance> {
        /// Always ``"lco"``.
        kind: String,
        /// Half the peak-to-peak of θ, degrees.
        amplitude_deg: f64,
        /// Mean of θ, degrees.
        mean_deg: f64,
        /// Half the peak-to-peak of ξ.
        plunge_amplitude: f64,
        /// ω/ω_α.
        frequency_ratio: f64,
        /// 1.
        period_k: usize,
        /// NaN (no time marching).
        tau_end: Option<f64>,
        /// Highest harmonic H requested.
        harmonics: usize,
        /// Whether all harmonics 0..H were carried.
        all_harmonics: bool,
        /// Largest equation residual at each solution.
        residual: f64,
        /// Share of the top retained harmonic in the motion.
        truncation: f64,
        /// Floquet-stable.
        stable: bool,
        /// Largest real part of the Floquet exponents other than the phase mode, per unit τ.
        leading_exponent: f64,
        /// Free-stream speed U*.
        speed: f64,
        /// U/U_L (NaN when the case has no flutter point).
        speed_ratio: Option<f64>,
        /// Mean of ξ.
        plunge_mean: f64,
        /// Frequency ω per unit τ.
        omega: f64,
        /// Newton iterations spent.
        iterations: usize,
        /// The Floquet exponents, complex, per unit τ, shape (n, 8).
        exponents: Py<PyAny>,
        /// Cosine coefficients a_k, shape (n, 2, M + 1).
        cos: Py<PyAny>,
        /// Sine coefficients b_k, shape (n, 2, M + 1).
        sin: Py<PyAny>,
        /// Whether each orbit lies within the model's validity (peak pitch |mean| + amplitude at
        /// most ``MAX_VALID_PITCH_DEG``).
        valid: bool,
        /// The case solved at each row.
        case: Py<crate::PyCase>,
    }
}

// ---------------------------------------------------------------------------------------------
// Tables whose first columns depend on the request (atlas, curves)

/// `to_dict()` of a table held as columns: the CLI's JSON values, optional numbers as lists with
/// None where the JSON has null (never NaN), everything else as held.
fn json_columns<'py>(
    py: Python<'py>,
    columns: &Bound<'py, PyDict>,
    schema: &[(String, String, String, String)],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, _, kind, _) in schema {
        let v = columns.get_item(name)?.ok_or_else(|| PyKeyError::new_err(format!("no column {name}")))?;
        let v = if kind == kind_name(Kind::OptFloat) {
            let xs: Vec<f64> = v.extract()?;
            PyList::new(py, xs.into_iter().map(|x| if x.is_finite() { Some(x) } else { None }))?.into_any()
        } else {
            v
        };
        d.set_item(name, v)?;
    }
    Ok(d)
}

/// A record's column statement as `(name, unit, kind, meaning)` tuples.
pub(crate) fn schema_of(columns: &[Column]) -> Vec<(String, String, String, String)> {
    columns.iter().map(|c| (c.name.into(), c.unit.into(), kind_name(c.kind).into(), c.doc.into())).collect()
}

/// A table result whose columns are named by the request (the param column is named after the
/// case field): the columns in a dict, the statement of each beside them. Rows are read by
/// column (`r["sweep_deg"]`, `r.kind`); `to_dict()` gives the CLI's JSON values.
macro_rules! table_class {
    (
        $(#[doc = $doc:literal])*
        $name:ident {
            $( $(#[doc = $fdoc:literal])* $field:ident : $ty:ty ),* $(,)?
        }
    ) => {
        $(#[doc = $doc])*
        ///
        /// Parameters
        /// ----------
        $( #[doc = stringify!($field)] $(#[doc = concat!("   ", $fdoc)])* )*
        #[pyclass(module = "sweptwing._core", frozen, get_all)]
        pub struct $name {
            $( $(#[doc = $fdoc])* pub $field: $ty, )*
        }

        impl $name {
            /// Attribute names, in constructor order.
            pub const FIELDS: &'static [&'static str] = &[$(stringify!($field)),*];

            fn values<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyAny>>> {
                Ok(vec![$( (&self.$field).into_bound_py_any(py)? ),*])
            }
        }

        #[pymethods]
        impl $name {
            #[new]
            #[pyo3(signature = ($($field),*))]
            #[allow(clippy::too_many_arguments)]
            fn __new__($($field: $ty),*) -> Self {
                Self { $($field),* }
            }

            fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyType>, Bound<'py, PyTuple>)> {
                let py = slf.py();
                Ok((slf.get_type(), PyTuple::new(py, slf.get().values(py)?)?))
            }

            fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
                let names: Vec<&str> = self.schema.iter().map(|c| c.0.as_str()).collect();
                Ok(format!("{}(rows={}, columns=[{}])", stringify!($name), self.__len__(py)?, names.join(", ")))
            }

            /// Rows (points).
            fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
                match self.schema.first() {
                    Some(c) => self.columns.bind(py).as_any().get_item(&c.0)?.len(),
                    None => Ok(0),
                }
            }

            /// One column by name.
            fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
                self.columns.bind(py).get_item(name)?.ok_or_else(|| {
                    let names: Vec<&str> = self.schema.iter().map(|c| c.0.as_str()).collect();
                    PyKeyError::new_err(format!("no column '{name}' (columns: {})", names.join(", ")))
                })
            }

            /// A column as an attribute.
            fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
                self.columns.bind(py).get_item(name)?.ok_or_else(|| {
                    pyo3::exceptions::PyAttributeError::new_err(format!(
                        "'{}' has no attribute or column '{name}'",
                        stringify!($name)
                    ))
                })
            }

            /// The CLI's JSON keys and values: one list or array per column.
            ///
            /// Returns
            /// -------
            /// dict
            ///     Column name (the CLI's JSON key) → value.
            fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
                json_columns(py, self.columns.bind(py), &self.schema)
            }

            /// The table as a pandas DataFrame, one row per table row, each column's unit and
            /// meaning in ``attrs["units"]`` and ``attrs["descriptions"]``.
            ///
            /// Returns
            /// -------
            /// pandas.DataFrame
            ///     The columns of ``schema``, in order.
            ///
            /// Raises
            /// ------
            /// ImportError
            ///     Without pandas (``pip install 'sweptwing[pandas]'``).
            fn to_pandas<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
                frames(slf.as_any(), "to_pandas")
            }

            /// The table as an xarray Dataset, each data variable with ``attrs["units"]`` and
            /// ``attrs["long_name"]`` from ``schema``.
            ///
            /// Returns
            /// -------
            /// xarray.Dataset
            ///     An atlas over its grid (param, speed axis); other tables over ``row``.
            ///
            /// Raises
            /// ------
            /// ImportError
            ///     Without xarray (``pip install 'sweptwing[xarray]'``).
            fn to_xarray<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
                frames(slf.as_any(), "to_xarray")
            }

            /// A small HTML table of the leading rows with the units, for notebooks.
            ///
            /// Returns
            /// -------
            /// str
            ///     The HTML, every text escaped.
            fn _repr_html_<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
                frames(slf.as_any(), "repr_html")
            }
        }
    };
}

table_class! {
    /// The atlas (``sweptwing atlas``): the motion a run from the case's initial condition
    /// settles into over a grid of one case field against speed, one row per grid point, the
    /// param outer and the speed inner. Columns as :func:`sweptwing.atlas` presents them:
    /// ``columns[name]`` numbers as numpy arrays (NaN where the CLI has null), counts as int64,
    /// names and optional flags as lists; ``schema`` states each column's unit and meaning.
    Atlas {
        /// The param's keyword, the first column's name (``"sweep_deg"``, ``"mu"``, ...).
        param: String,
        /// The speed axis: ``"speed_ratio"`` (U/U_L of each param value's own flutter speed) or
        /// ``"speed"`` (free-stream U*).
        speed_axis: String,
        /// The param values asked for, shape (n,).
        param_values: Py<PyAny>,
        /// The speeds asked for (on the speed axis), shape (m,).
        speeds: Py<PyAny>,
        /// The columns by name, in the order of ``schema``; each holds n·m rows.
        columns: Py<PyDict>,
        /// Each column as ``(name, unit, kind, meaning)``, in table order.
        schema: Vec<(String, String, String, String)>,
    }
}

table_class! {
    /// Bifurcation curves in a case field and speed (:func:`sweptwing.curves`): one row per curve
    /// point, the curves one after the other (Hopf first), each in arclength order.
    Curves {
        /// The param's keyword, the name of the third column (``"sweep_deg"``, ...).
        param: String,
        /// The param's range (lo, hi).
        range: (f64, f64),
        /// The columns by name, in the order of ``schema``.
        columns: Py<PyDict>,
        /// Each column as ``(name, unit, kind, meaning)``, in table order.
        schema: Vec<(String, String, String, String)>,
        /// One line per curve: its kind, points, and why each end stopped.
        notes: Vec<String>,
    }
}

table_class! {
    /// Static equilibria and the linear systems of the springs' regions
    /// (:func:`sweptwing.equilibria`, ``sweptwing equilibria``): one row per equilibrium (a
    /// ``point``, or a ``continuum`` with both ends), then one per ``region``, with the
    /// stability of its linearisation. ``columns[name]`` as numpy arrays or lists; ``schema``
    /// states each column's unit and meaning.
    Equilibria {
        /// The columns by name, in the order of ``schema``.
        columns: Py<PyDict>,
        /// Each column as ``(name, unit, kind, meaning)``, in table order.
        schema: Vec<(String, String, String, String)>,
        /// What the rows mean (continua, unstable regions).
        notes: Vec<String>,
    }
}

fn kind_name(k: Kind) -> &'static str {
    match k {
        Kind::Float => "float",
        Kind::OptFloat => "float | None",
        Kind::Int => "int",
        Kind::Bool => "bool",
        Kind::OptBool => "bool | None",
        Kind::Text => "str",
        Kind::OptText => "str | None",
    }
}

/// The columns of every result class, as the operations layer states them: ``{class name:
/// [(column, unit, kind, meaning), ...]}`` (``Simulation``: the time-history columns). For
/// checking the stubs and for documentation.
#[pyfunction]
fn _schema(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    let cols = |c: &[Column]| -> Vec<(&str, &str, &str, &str)> {
        c.iter().map(|c| (c.name, c.unit, kind_name(c.kind), c.doc)).collect()
    };
    d.set_item("Flutter", cols(Flutter::SCHEMA))?;
    d.set_item("FlutterSweep", cols(FlutterSweep::SCHEMA))?;
    d.set_item("FlutterModes", cols(FlutterModes::SCHEMA))?;
    d.set_item("Vg", cols(Vg::SCHEMA))?;
    d.set_item("Simulation", cols(ops::STATE_COLUMNS))?;
    d.set_item("Lco", cols(Lco::SCHEMA))?;
    d.set_item("HarmonicBalance", cols(HarmonicBalance::SCHEMA))?;
    d.set_item("Branch", cols(Branch::SCHEMA))?;
    d.set_item("Jumps", cols(Jumps::SCHEMA))?;
    d.set_item("Bifurcation", cols(Bifurcation::SCHEMA))?;
    Ok(d)
}

/// The case's fields as the core's registry states them: ``[(TOML key, keyword, unit,
/// meaning, allowed values), ...]`` in TOML order.
#[pyfunction]
fn _fields() -> Vec<(&'static str, &'static str, &'static str, &'static str, &'static str)> {
    sweptwing_core::fields::FIELDS.iter().map(|f| (f.key, f.keyword, f.unit, f.doc, f.allowed())).collect()
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_schema, m)?)?;
    m.add_function(wrap_pyfunction!(_fields, m)?)?;
    m.add_class::<Flutter>()?;
    m.add_class::<FlutterSweep>()?;
    m.add_class::<FlutterModes>()?;
    m.add_class::<Vg>()?;
    m.add_class::<Simulation>()?;
    m.add_class::<Lco>()?;
    m.add_class::<HarmonicBalance>()?;
    m.add_class::<Branch>()?;
    m.add_class::<Jumps>()?;
    m.add_class::<Bifurcation>()?;
    m.add_class::<LcoTable>()?;
    m.add_class::<HarmonicBalanceTable>()?;
    m.add_class::<Atlas>()?;
    m.add_class::<Curves>()?;
    m.add_class::<Equilibria>()?;
    Ok(())
}
