//! Python arguments to Rust values, in one place.
//!
//! Every converter takes the argument's name and the object and raises `ValueError` naming the
//! argument and saying what it expects (`harmonics = -1: must be between 1 and 25`,
//! `max_speed: expected a number, got str '5'`), never pyo3's unnamed `TypeError` or
//! `OverflowError`. Ranges that depend on the case are left to the core, which names the field.
//!
//! The pyfunctions take these arguments through `#[pyo3(from_py_with = arg::NAME)]`, so that
//! their bodies see plain `f64`/`usize`/`bool` values and their defaults stay visible in the
//! Python signatures (`max_speed=100.0`); [`arg`] holds one converter per argument name.

use numpy::{PyReadonlyArray1, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::{PyOverflowError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyComplex, PyDict, PyFloat, PyInt, PyString};
use sweptwing_core::case::LiftSlope;

pub use sweptwing_core::ops::limits::{MAX_ORBIT_POINTS, MAX_SWEEP_POINTS};

fn bad(msg: String) -> PyErr {
    PyValueError::new_err(msg)
}

/// The type of `obj` as users know it: `float`, `str`, `numpy.float32`.
pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    let t = obj.get_type();
    let name = t.name().map(|n| n.to_string()).unwrap_or_else(|_| "object".into());
    match t.module().map(|m| m.to_string()) {
        Ok(m) if m != "builtins" => format!("{m}.{name}"),
        _ => name,
    }
}

/// `obj` for an error message: its type and a short repr (`str '5'`, `bool True`), or `None`.
pub fn describe(obj: &Bound<'_, PyAny>) -> String {
    if obj.is_none() {
        return "None".into();
    }
    let mut shown = obj.repr().map(|r| r.to_string()).unwrap_or_default();
    if shown.chars().count() > 60 {
        shown = shown.chars().take(57).collect::<String>() + "...";
    }
    format!("{} {shown}", type_name(obj))
}

/// A shape as Python prints it: `(5,)`, `(2, 3)`.
pub fn py_shape(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!("({})", shape.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

/// An integer argument: `Ok(n)` for one in `0..=usize::MAX`, `Err(repr)` for any other int
/// (negative or huge), and a `ValueError` for what is not an int: a Python int or anything with
/// `__index__` (numpy integers) is; bools, floats (even `9.0`) and strings are not.
fn integer(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Result<usize, String>> {
    let expected = || bad(format!("{name}: expected an integer, got {}", describe(obj)));
    if obj.is_instance_of::<PyBool>() || obj.is_instance_of::<PyFloat>() || obj.is_instance_of::<PyString>() {
        return Err(expected());
    }
    let shown = || obj.repr().map(|r| r.to_string()).unwrap_or_default();
    match obj.extract::<i64>() {
        Ok(v) => Ok(usize::try_from(v).map_err(|_| shown())),
        Err(e) if e.is_instance_of::<PyOverflowError>(obj.py()) => Ok(Err(shown())),
        Err(_) => Err(expected()),
    }
}

/// A whole number in `min..=max` (see [`integer`] for what counts as one); anything else raises
/// `ValueError` naming `name` and the range.
pub fn count(name: &str, obj: &Bound<'_, PyAny>, min: usize, max: usize) -> PyResult<usize> {
    let range =
        if max == usize::MAX { format!("must be >= {min}") } else { format!("must be between {min} and {max}") };
    match integer(name, obj)? {
        Ok(n) if (min..=max).contains(&n) => Ok(n),
        Ok(n) => Err(bad(format!("{name} = {n}: {range}"))),
        Err(shown) => Err(bad(format!("{name} = {shown}: {range}"))),
    }
}

/// A real number: a float, an int or any `numbers.Real` (numpy floats and integers), or a 0-d
/// numpy array of one; bools, strings, complex numbers and sequences are refused with
/// `ValueError` naming `name`. Not checked for finiteness: the core's checks name the field.
pub fn real(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<f64> {
    use pyo3::types::PyFloatMethods;
    if let Ok(f) = obj.cast::<PyFloat>() {
        return Ok(f.value()); // float and its subclasses (numpy.float64)
    }
    let expected = || bad(format!("{name}: expected a number, got {}", describe(obj)));
    if obj.is_instance_of::<PyBool>()
        || obj.is_instance_of::<PyString>()
        || obj.is_instance_of::<PyBytes>()
        || obj.is_instance_of::<PyComplex>()
    {
        return Err(expected());
    }
    let py = obj.py();
    let too_large = |_| bad(format!("{name} = {}: too large for a float", describe(obj)));
    if obj.is_instance_of::<PyInt>() {
        return obj.extract::<f64>().map_err(too_large);
    }
    if let Ok(a) = obj.cast::<PyUntypedArray>() {
        // A 0-d array of real numbers (what `np.asarray(x)` or a reduction can give).
        let kind = a.dtype().getattr("kind")?.extract::<String>()?;
        return if a.ndim() == 0 && matches!(kind.as_str(), "f" | "i" | "u") {
            real(name, &a.call_method0("item")?)
        } else {
            Err(expected())
        };
    }
    let numbers_real = py.import("numbers")?.getattr("Real")?;
    if obj.is_instance(&numbers_real)? {
        return obj.extract::<f64>().map_err(|_| expected());
    }
    Err(expected())
}

/// [`real`], or `None` for `None`.
pub fn opt_real(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Option<f64>> {
    if obj.is_none() { Ok(None) } else { real(name, obj).map(Some) }
}

/// `True` or `False` (a Python or numpy bool); `0`, `1` and other truthy objects are refused.
pub fn flag(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<bool> {
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(b.is_true());
    }
    if type_name(obj) == "numpy.bool" || type_name(obj) == "numpy.bool_" {
        return obj.extract::<bool>();
    }
    Err(bad(format!("{name}: expected True or False, got {}", describe(obj))))
}

/// One of `options` (a str, compared exactly), as the matching `'static` option.
pub fn choice(name: &str, obj: &Bound<'_, PyAny>, options: &[&'static str]) -> PyResult<&'static str> {
    let listed = options.iter().map(|o| format!("'{o}'")).collect::<Vec<_>>().join(", ");
    let Ok(s) = obj.cast::<PyString>() else {
        return Err(bad(format!("{name}: expected a str, one of {listed}, got {}", describe(obj))));
    };
    let s = s.to_cow()?;
    options.iter().find(|o| **o == s).copied().ok_or_else(|| bad(format!("{name} = '{s}': must be one of {listed}")))
}

/// A 1-D array of real numbers as floats: numpy float64 arrays are read directly (strided views
/// copied); anything else numpy turns into an integer or float array (lists, tuples, int arrays,
/// a scalar) is converted. `None`, strings, complex arrays (whose imaginary parts a conversion
/// would drop), bool, object and str arrays and more than one dimension raise `ValueError`
/// naming the argument.
pub fn float_array(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    if let Ok(a) = obj.extract::<PyReadonlyArray1<'_, f64>>() {
        return Ok(match a.as_slice() {
            Ok(s) => s.to_vec(),
            Err(_) => a.as_array().iter().copied().collect(),
        });
    }
    let expected = |got: String| bad(format!("{name}: expected a 1-D array of numbers, got {got}"));
    if obj.is_none()
        || obj.is_instance_of::<PyString>()
        || obj.is_instance_of::<PyBytes>()
        || obj.is_instance_of::<PyBool>()
        || obj.is_instance_of::<PyDict>()
    {
        return Err(expected(describe(obj)));
    }
    let py = obj.py();
    let np = py.import("numpy")?;
    let arr =
        np.call_method1("asarray", (obj,)).map_err(|e| expected(format!("{} ({})", describe(obj), e.value(py))))?;
    let arr = arr.cast_into::<PyUntypedArray>().map_err(|_| expected(describe(obj)))?;
    let dtype = arr.dtype();
    match dtype.getattr("kind")?.extract::<String>()?.as_str() {
        "f" | "i" | "u" => {}
        "c" => {
            return Err(bad(format!(
                "{name}: expected a 1-D array of real numbers, got a {dtype} array (take .real or abs() of it)"
            )));
        }
        _ if obj.is_instance_of::<PyUntypedArray>() => return Err(expected(format!("an array of dtype {dtype}"))),
        _ => return Err(expected(describe(obj))),
    }
    if arr.ndim() > 1 {
        return Err(bad(format!("{name}: expected a 1-D array, got shape {}", py_shape(arr.shape()))));
    }
    let arr = np.call_method1("atleast_1d", (arr,))?.call_method1("astype", ("float64",))?;
    let a: PyReadonlyArray1<'_, f64> = arr.extract()?;
    Ok(a.as_array().iter().copied().collect())
}

/// A speed argument of a point operation (`lco`, `harmonic_balance`): one number, or a 1-D
/// array of them (one point per value).
#[derive(Debug, Clone, PartialEq)]
pub enum Points {
    /// A scalar: the single-point call, with its result type.
    One(f64),
    /// A 1-D array: one point per value, a table result.
    Many(Vec<f64>),
}

/// [`Points`] from `obj`, or `None` for `None`: a real number (as [`real`]; a 0-d array is one)
/// is one point; a list, tuple or 1-D array of numbers (as [`float_array`]) is many, each finite,
/// at least one and at most [`MAX_SWEEP_POINTS`]. Strings, bools, complex numbers, 2-D arrays,
/// an empty array and NaN or infinite values raise `ValueError` naming `name`.
pub fn points(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Option<Points>> {
    if obj.is_none() {
        return Ok(None);
    }
    let scalar = real(name, obj);
    let many = !(obj.is_instance_of::<PyString>()
        || obj.is_instance_of::<PyBytes>()
        || obj.is_instance_of::<PyBool>()
        || obj.is_instance_of::<PyComplex>()
        || obj.is_instance_of::<PyDict>()
        || matches!(type_name(obj).as_str(), "numpy.bool" | "numpy.bool_"));
    let v = match scalar {
        Ok(x) => return Ok(Some(Points::One(x))),
        Err(e) if !many => return Err(e),
        Err(_) => float_array(name, obj)?,
    };
    if v.is_empty() {
        return Err(bad(format!("{name}: got an empty array, give at least one value")));
    }
    if v.len() > MAX_SWEEP_POINTS {
        return Err(bad(format!(
            "{name}: {} values, more than {MAX_SWEEP_POINTS} (MAX_SWEEP_POINTS, the cap on the points of one \
             call; each is a run and keeps a row): split the array",
            v.len()
        )));
    }
    if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(bad(format!("{name}[{i}] = {x}: every value must be finite")));
    }
    Ok(Some(Points::Many(v)))
}

/// The cores a local pool may use: `std::thread::available_parallelism()` (which honours CPU
/// affinity and cgroup quotas).
pub fn available_threads() -> usize {
    sweptwing_core::ops::limits::max_threads()
}

/// A thread count: `None` (all cores) or 1 up to the cores available. More threads than cores
/// only slow a sweep down (10 000 threads took 210 s for two points), so they are refused.
pub fn threads(obj: &Bound<'_, PyAny>) -> PyResult<Option<usize>> {
    if obj.is_none() {
        return Ok(None);
    }
    let cap = available_threads();
    match integer("threads", obj)? {
        Ok(n) if (1..=cap).contains(&n) => Ok(Some(n)),
        Ok(n) => Err(bad(format!("threads = {n}: {}", threads_range(cap)))),
        Err(shown) => Err(bad(format!("threads = {shown}: {}", threads_range(cap)))),
    }
}

fn threads_range(cap: usize) -> String {
    format!("must be between 1 and {cap}, the cores available here (or None for all of them)")
}

/// `"2pi"`, `"3d"` or a number per radian (checked > 0 by the case's validation).
pub fn lift_slope_of(v: &Bound<'_, PyAny>) -> PyResult<LiftSlope> {
    if let Ok(s) = v.cast::<PyString>() {
        let s = s.to_cow()?;
        return s
            .parse::<LiftSlope>()
            .map_err(|_| bad(format!("lift_slope = '{s}': must be '2pi', '3d' or a number > 0 (per radian)")));
    }
    real("lift_slope", v).map(LiftSlope::Value)
}

/// The case field of a `param=` pair: a numeric field by keyword or TOML key, else `ValueError`
/// naming `param` and listing the numeric keywords.
fn param_field(obj: &Bound<'_, PyAny>) -> PyResult<Field> {
    let Ok(name) = obj.cast::<PyString>() else {
        return Err(bad(format!("param: the field name must be a str, got {}", describe(obj))));
    };
    let name = name.to_cow()?;
    sweptwing_core::fields::field(&name).filter(|f| f.is_number()).ok_or_else(|| {
        let numeric: Vec<&str> =
            sweptwing_core::fields::FIELDS.iter().filter(|f| f.is_number()).map(|f| f.keyword).collect();
        bad(format!("param: '{name}' is not a numeric case field (give one of {})", numeric.join(", ")))
    })
}

/// A `(field, second)` pair (a tuple or list of two), else `ValueError` naming `param` with
/// `example`.
fn pair<'py>(obj: &Bound<'py, PyAny>, example: &str) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let expected = || bad(format!("param: expected a pair {example}, got {}", describe(obj)));
    if obj.is_instance_of::<PyString>() || obj.is_instance_of::<PyDict>() {
        return Err(expected());
    }
    let items: Vec<Bound<'py, PyAny>> =
        obj.try_iter().map_err(|_| expected())?.collect::<PyResult<_>>().map_err(|_| expected())?;
    match <[_; 2]>::try_from(items) {
        Ok([a, b]) => Ok((a, b)),
        Err(_) => Err(expected()),
    }
}

/// A case field as the registry states it.
pub type Field = &'static sweptwing_core::fields::Field;

/// `param=(field, values)`: a numeric case field and a 1-D array of its values.
pub fn param_values(obj: &Bound<'_, PyAny>) -> PyResult<(Field, Vec<f64>)> {
    let (name, values) = pair(obj, "(field, values) such as ('sweep_deg', [0, 30, 60])")?;
    let field = param_field(&name)?;
    Ok((field, float_array("param", &values)?))
}

/// `param=(field, (lo, hi))`: a numeric case field and a range of it (checked by the core).
pub fn param_range(obj: &Bound<'_, PyAny>) -> PyResult<(Field, f64, f64)> {
    let example = "(field, (lo, hi)) such as ('sweep_deg', (0, 60))";
    let (name, range) = pair(obj, example)?;
    let field = param_field(&name)?;
    let (lo, hi) = pair(&range, example)?;
    Ok((field, real("param", &lo)?, real("param", &hi)?))
}

/// One converter per argument name, for `#[pyo3(from_py_with = convert::arg::NAME)]`: the rule
/// for each argument of the module, written once.
pub mod arg {
    use super::*;

    macro_rules! args {
        ($($(#[doc = $doc:literal])* $name:ident -> $ty:ty = $conv:ident($($extra:expr),*);)*) => {
            $(
                $(#[doc = $doc])*
                pub fn $name(obj: &Bound<'_, PyAny>) -> PyResult<$ty> {
                    super::$conv(stringify!($name), obj $(, $extra)*)
                }
            )*
        };
    }

    args! {
        /// The top of the flutter search, U*.
        max_speed -> f64 = real();
        /// RK4 step in τ.
        dt -> f64 = real();
        /// End of a run in τ.
        tau_end -> f64 = real();
        /// Continuation end, U/U_L.
        to -> f64 = real();
        /// Jump-sweep step, U/U_L.
        step -> f64 = real();
        /// U/U_L, or None.
        speed_ratio -> Option<f64> = opt_real();
        /// The start of a branch from a speed, U/U_L, or None (from the Hopf point).
        from_ -> Option<f64> = opt_real();
        /// U*, or None.
        speed -> Option<f64> = opt_real();
        /// The sweep-angle override, degrees, or None.
        sweep_deg -> Option<f64> = opt_real();
        /// Highest harmonic H (the core's 1..=25).
        harmonics -> usize = count(1, sweptwing_core::harmonic_balance::MAX_ORDER);
        /// Repetitions of a timing loop.
        repeat -> usize = count(1, usize::MAX);
        /// Rows `simulate` may keep.
        max_rows -> usize = count(1, usize::MAX);
        /// Odd and even harmonics.
        all_harmonics -> bool = flag();
        /// Floquet stability of branch points.
        stability -> bool = flag();
        /// Stop a run once at rest.
        decay_stop -> bool = flag();
        /// The largest Lyapunov exponent of the settled motion.
        lyapunov -> bool = flag();
        /// Lockstep batches.
        batched -> bool = flag();
        /// Parameter values that seed the LCO curves.
        seeds -> usize = count(sweptwing_core::curves::MIN_SEEDS, sweptwing_core::curves::MAX_SEEDS);
        /// Most points per curve (a curve has two ends).
        max_points -> usize = count(sweptwing_core::curves::MIN_CURVE_POINTS, sweptwing_core::curves::MAX_CURVE_POINTS);
        /// The sweep direction of a bifurcation diagram.
        direction -> &'static str = choice(&["up", "down", "both", "from-rest", "from_rest"]);
        /// What a grid sweep computes.
        what -> &'static str = choice(&["flutter", "lco"]);
    }

    /// How Floquet stability is computed: `"monodromy"`, `"hill"`, or None for the default
    /// (the monodromy matrix).
    pub fn floquet(obj: &Bound<'_, PyAny>) -> PyResult<Option<sweptwing_core::floquet::Method>> {
        if obj.is_none() {
            return Ok(None);
        }
        let name = choice("floquet", obj, &sweptwing_core::floquet::Method::NAMES)?;
        Ok(Some(name.parse().unwrap_or_default()))
    }

    /// Steps a run may take.
    pub fn max_steps(obj: &Bound<'_, PyAny>) -> PyResult<u64> {
        count("max_steps", obj, 1, usize::MAX).map(|n| n as u64)
    }

    /// Keep every `every`-th step (>= 1).
    pub fn every(obj: &Bound<'_, PyAny>) -> PyResult<u64> {
        count("every", obj, 1, usize::MAX).map(|n| n as u64)
    }

    /// A thread count (see [`super::threads`]).
    pub fn threads(obj: &Bound<'_, PyAny>) -> PyResult<Option<usize>> {
        super::threads(obj)
    }

    /// U/U_L: one number, an array of them, or None.
    pub fn speed_ratio_points(obj: &Bound<'_, PyAny>) -> PyResult<Option<Points>> {
        super::points("speed_ratio", obj)
    }

    /// U*: one number, an array of them, or None.
    pub fn speed_points(obj: &Bound<'_, PyAny>) -> PyResult<Option<Points>> {
        super::points("speed", obj)
    }

    /// Show a progress bar (tqdm).
    pub fn progress(obj: &Bound<'_, PyAny>) -> PyResult<bool> {
        flag("progress", obj)
    }

    /// Points of an orbit: 2 up to [`MAX_ORBIT_POINTS`].
    pub fn points(obj: &Bound<'_, PyAny>) -> PyResult<usize> {
        let range = format!("must be between 2 and {MAX_ORBIT_POINTS} (the cap on orbit samples, 8 floats each)");
        match integer("points", obj)? {
            Ok(n) if (2..=MAX_ORBIT_POINTS).contains(&n) => Ok(n),
            Ok(n) => Err(bad(format!("points = {n}: {range}"))),
            Err(shown) => Err(bad(format!("points = {shown}: {range}"))),
        }
    }
}
