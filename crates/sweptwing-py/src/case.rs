//! `Case`: the wing plus everything a computation needs, as an immutable Python value.

use crate::convert::{lift_slope_of, real, type_name};
use crate::core_err;
use pyo3::exceptions::{PyFileNotFoundError, PyIsADirectoryError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple};
use std::hash::{Hash, Hasher};
use sweptwing_core::case::{Case, DETERMINED_BY_DIMENSIONAL, DETERMINED_RULE, Dimensional, LiftSlope, PRESETS};

use sweptwing_core::fields::{FIELDS, Kind};

/// The keyword of a field given by keyword or by full TOML key (the core's field registry).
pub fn field_keyword(key: &str) -> Option<&'static str> {
    sweptwing_core::fields::field(key).map(|f| f.keyword)
}

/// The keywords as one comma-separated list, for error messages.
pub fn keyword_list() -> String {
    FIELDS.iter().map(|f| f.keyword).collect::<Vec<_>>().join(", ")
}

/// A field's value, as Python sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Value {
    Num(f64),
    Int(u8),
    Str(&'static str),
    None,
}

/// Whether `[wing.dimensional]` determines the field on this case (it is then not an input).
fn determined(case: &Case, key: &str) -> bool {
    case.wing.dimensional.is_some() && DETERMINED_BY_DIMENSIONAL.contains(&key)
}

/// A field's value as an input: None for a dimensional field without the table and for a field
/// the table determines (as the TOML leaves them out), so `Case(**case.to_dict()) == case`.
fn value_of(case: &Case, keyword: &str) -> Value {
    let Some(f) = sweptwing_core::fields::field(keyword) else {
        unreachable!("value_of is only called with keywords from the registry")
    };
    if (f.is_dimensional() && case.wing.dimensional.is_none()) || determined(case, f.key) {
        return Value::None;
    }
    match f.kind {
        Kind::Number { get, .. } => Value::Num(get(case)),
        Kind::Choice { get, .. } => Value::Str(get(case)),
        Kind::LiftSlope => match case.aero.lift_slope {
            LiftSlope::TwoPi => Value::Str("2pi"),
            LiftSlope::ThreeD => Value::Str("3d"),
            LiftSlope::Value(v) => Value::Num(v),
        },
        Kind::Reference => case.reference.b_omega_alpha.map_or(Value::None, Value::Num),
        Kind::Count { get, .. } => Value::Int(get(case)),
    }
}

fn value_py<'py>(py: Python<'py>, v: Value) -> PyResult<Bound<'py, PyAny>> {
    use pyo3::IntoPyObjectExt;
    match v {
        Value::Num(x) => x.into_bound_py_any(py),
        Value::Int(n) => n.into_bound_py_any(py),
        Value::Str(s) => s.into_bound_py_any(py),
        Value::None => Ok(py.None().into_bound(py)),
    }
}

/// Sets one field by keyword or TOML key (not validated here).
pub fn set_field(case: &mut Case, key: &str, v: &Bound<'_, PyAny>) -> PyResult<()> {
    let Some(keyword) = field_keyword(key) else {
        return Err(PyValueError::new_err(format!("unknown case field '{key}': expected one of {}", keyword_list())));
    };
    let kind = sweptwing_core::fields::field(keyword).map(|f| f.kind);
    match (keyword, kind) {
        (_, Some(Kind::Choice { set, choices, .. })) => {
            let s: Option<String> =
                v.cast::<PyString>().ok().map(|s| s.to_cow().map(|c| c.into_owned())).transpose()?;
            if !s.is_some_and(|w| set(case, &w)) {
                return Err(PyValueError::new_err(format!("{keyword} = {}: {choices}", v.repr()?)));
            }
        }
        (_, Some(Kind::LiftSlope)) => case.aero.lift_slope = lift_slope_of(v)?,
        (_, Some(Kind::Count { set, allowed, .. })) => {
            let n: Option<i64> = if v.is_instance_of::<pyo3::types::PyBool>() { None } else { v.extract().ok() };
            match n.and_then(|n| u8::try_from(n).ok()) {
                Some(n) => set(case, n),
                None => return Err(PyValueError::new_err(format!("{keyword} = {}: {allowed}", v.repr()?))),
            }
        }
        (_, Some(Kind::Reference)) => {
            let none = v.is_none() || v.cast::<PyString>().is_ok_and(|s| s.to_cow().is_ok_and(|c| c == "none"));
            case.reference.b_omega_alpha = if none { None } else { Some(real("b_omega_alpha", v)?) };
        }
        (numeric, _) => {
            let x = real(numeric, v)?;
            case.set(numeric, x).map_err(core_err)?;
        }
    }
    Ok(())
}

/// `case` with `fields` set, validated. Dimensional keywords (``semi_span_m``, ...) on a case
/// without ``[wing.dimensional]`` must come all nine together; beside the table, the keywords it
/// determines (``mu``, ``a``, ``x_alpha``, ``r_alpha``, ``omega_ratio``, ``span_ratio``,
/// ``b_omega_alpha``) are refused unless None (as ``to_dict`` gives them).
fn apply(mut case: Case, fields: Option<&Bound<'_, PyDict>>) -> PyResult<Case> {
    let mut items = Vec::new();
    if let Some(d) = fields {
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            let Some(f) = sweptwing_core::fields::field(&key) else {
                return Err(PyValueError::new_err(format!(
                    "unknown case field '{key}': expected one of {}",
                    keyword_list()
                )));
            };
            items.push((f, v));
        }
    }
    let given = |f: &sweptwing_core::fields::Field| items.iter().any(|(g, v)| g.key == f.key && !v.is_none());
    if case.wing.dimensional.is_none() && items.iter().any(|(f, v)| f.is_dimensional() && !v.is_none()) {
        let missing: Vec<&str> = FIELDS.iter().filter(|f| f.is_dimensional() && !given(f)).map(|f| f.keyword).collect();
        if !missing.is_empty() {
            return Err(PyValueError::new_err(format!(
                "[wing.dimensional] needs all nine keywords together: missing {}",
                missing.join(", ")
            )));
        }
        let nan = f64::NAN;
        case.wing.dimensional = Some(Dimensional {
            semi_span_m: nan,
            chord_m: nan,
            elastic_axis: nan,
            centre_of_gravity: nan,
            mass_per_length_kg_m: nan,
            inertia_per_length_kg_m: nan,
            ei_n_m2: nan,
            gj_n_m2: nan,
            air_density_kg_m3: nan,
        });
    }
    for (f, v) in &items {
        if v.is_none() && (f.is_dimensional() || determined(&case, f.key)) {
            continue;
        }
        if determined(&case, f.key) {
            return Err(PyValueError::new_err(format!("{}: {DETERMINED_RULE}", f.keyword)));
        }
        set_field(&mut case, f.key, v)?;
    }
    case.rederive();
    case.validate().map_err(core_err)?;
    Ok(case)
}

/// A field's value as Python source.
fn fmt_value(v: Value) -> String {
    match v {
        Value::Num(x) => format!("{x:?}"),
        Value::Int(n) => format!("{n}"),
        Value::Str(s) => format!("'{s}'"),
        Value::None => "None".into(),
    }
}

/// A wing case: section, springs, wing geometry, aerodynamics, reference and initial condition
/// (the TOML tables `[section]`, `[springs]`, `[wing]`, `[aero]`, `[reference]`, `[initial]`).
///
/// ``Case(**fields)`` starts from the ``eken-kaya-2015`` case and sets the given fields, by
/// keyword (the TOML key's last part: ``mu``, ``sweep_deg``, ``gamma_alpha``, ...) or by full
/// TOML key (``Case(**{"section.mu": 20.0})``). ``lift_slope`` is ``"2pi"``, ``"3d"`` or C_Lα
/// per radian; ``modes`` is ``"cantilever"`` or ``"section"``; ``b_omega_alpha`` is b·ω_α in m/s
/// or None. The case is validated: a bad value raises ``ValueError`` naming the field.
///
/// Cases are immutable; ``replace(**changes)`` returns a changed copy. They compare by value,
/// hash, and pickle.
///
/// Parameters
/// ----------
/// **fields
///     Case fields by keyword or full TOML key, each set on the ``eken-kaya-2015`` case.
///
/// Raises
/// ------
/// ValueError
///     For an unknown field or a bad value (the message names the field).
#[pyclass(module = "sweptwing._core", name = "Case", frozen)]
#[derive(Debug, Clone, PartialEq)]
pub struct PyCase {
    pub inner: Case,
}

#[pymethods]
impl PyCase {
    #[new]
    #[pyo3(signature = (**fields))]
    fn new(fields: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Ok(Self { inner: apply(Case::eken_kaya_2015(), fields)? })
    }

    /// A built-in case by name: ``"eken-kaya-2015"`` (Eken & Kaya 2015, Table 1, Λ = 0, 3-D lift
    /// slope, b·ω_α = 28.1587 m/s), ``"lee-1997"`` (Lee, Gong & Wong 1997 typical section,
    /// γ_α = 80), ``"lee-1997-freeplay"``, or the dimensional ``"goland"`` (Goland 1945) and
    /// ``"hale-patil-2001"`` (Patil, Hodges & Cesnik 2001) wings.
    ///
    /// Parameters
    /// ----------
    /// name : str
    ///     One of ``sweptwing.PRESETS``.
    ///
    /// Returns
    /// -------
    /// Case
    ///     The preset case.
    ///
    /// Raises
    /// ------
    /// ValueError
    ///     For an unknown name.
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        Case::preset(name).map(|inner| Self { inner }).ok_or_else(|| {
            PyValueError::new_err(format!("unknown preset '{name}': give one of {}", PRESETS.join(", ")))
        })
    }

    /// Reads a TOML case file (str or path-like). Omitted keys take the ``eken-kaya-2015``
    /// values; unknown keys and bad values raise ``ValueError`` naming the file, line and key.
    ///
    /// Parameters
    /// ----------
    /// path : str or os.PathLike
    ///     The TOML file.
    ///
    /// Returns
    /// -------
    /// Case
    ///     The case the file describes.
    ///
    /// Raises
    /// ------
    /// ValueError
    ///     For a file that cannot be read, unknown keys or bad values.
    #[staticmethod]
    fn from_toml(path: &Bound<'_, PyAny>) -> PyResult<Self> {
        let path: std::path::PathBuf = path.extract().map_err(|_| {
            PyValueError::new_err(format!("path: expected a str or path-like, got {}", type_name(path)))
        })?;
        load_file(&path).map(|inner| Self { inner })
    }

    /// Parses a case from TOML text (see ``from_toml``).
    ///
    /// Parameters
    /// ----------
    /// text : str
    ///     The TOML text of a case.
    ///
    /// Returns
    /// -------
    /// Case
    ///     The case the text describes.
    ///
    /// Raises
    /// ------
    /// ValueError
    ///     For unknown keys or bad values.
    #[staticmethod]
    fn from_toml_str(text: &str) -> PyResult<Self> {
        Case::from_toml_str(text).map(|inner| Self { inner }).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The case as complete TOML (every key), as ``sweptwing case show`` prints it.
    ///
    /// Returns
    /// -------
    /// str
    ///     The TOML text.
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// Every field by keyword, in TOML order: ``Case(**case.to_dict()) == case``.
    ///
    /// Returns
    /// -------
    /// dict
    ///     Keyword to value.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for f in &FIELDS {
            d.set_item(f.keyword, value_py(py, value_of(&self.inner, f.keyword))?)?;
        }
        Ok(d)
    }

    /// A copy with the given fields changed (same keywords as the constructor), validated.
    ///
    /// Parameters
    /// ----------
    /// **changes
    ///     Case fields by keyword or full TOML key, with their new values.
    ///
    /// Returns
    /// -------
    /// Case
    ///     The changed copy.
    ///
    /// Raises
    /// ------
    /// ValueError
    ///     For an unknown field or a bad value (the message names the field).
    #[pyo3(signature = (**changes))]
    fn replace(&self, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Ok(Self { inner: apply(self.inner, changes)? })
    }

    fn __repr__(&self) -> String {
        // The nearest preset and the fields that differ from it.
        let best = PRESETS
            .iter()
            .map(|name| {
                let base = Case::preset(name).expect("listed presets exist");
                let diff: Vec<String> = FIELDS
                    .iter()
                    .map(|f| f.keyword)
                    .filter(|k| value_of(&base, k) != value_of(&self.inner, k))
                    .map(|k| format!("{k}={}", fmt_value(value_of(&self.inner, k))))
                    .collect();
                (name, diff)
            })
            .min_by_key(|(_, d)| d.len())
            .expect("there are presets");
        if best.1.is_empty() {
            format!("Case.preset('{}')", best.0)
        } else {
            format!("Case.preset('{}').replace({})", best.0, best.1.join(", "))
        }
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyCase>().is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __hash__(&self) -> u64 {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        for f in &FIELDS {
            match value_of(&self.inner, f.keyword) {
                Value::Num(x) => (if x == 0.0 { 0.0f64 } else { x }).to_bits().hash(&mut h),
                Value::Int(n) => n.hash(&mut h),
                Value::Str(s) => s.hash(&mut h),
                Value::None => 0u8.hash(&mut h),
            }
        }
        h.finish()
    }

    /// Pickling, at every protocol: ``copyreg.__newobj_ex__(Case, (), self.to_dict())``, that is
    /// ``Case(**self.to_dict())``. (``__getnewargs_ex__`` alone served protocols 2 to 5 only:
    /// for 0 and 1 ``copyreg._reduce_ex`` finds no Python base class to rebuild a native class
    /// without ``__dict__`` from, and refuses.)
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let newobj_ex = py.import("copyreg")?.getattr("__newobj_ex__")?;
        let args = (slf.get_type(), PyTuple::empty(py), slf.get().to_dict(py)?);
        Ok((newobj_ex, args.into_pyobject(py)?))
    }

    /// Mass ratio μ = m/(π ρ b²).
    #[getter]
    fn mu(&self) -> f64 {
        self.inner.section.mu
    }
    /// Elastic-axis position a, semichords aft of mid-chord.
    #[getter]
    fn a(&self) -> f64 {
        self.inner.section.a
    }
    /// Centre of mass x_α, semichords aft of the elastic axis.
    #[getter]
    fn x_alpha(&self) -> f64 {
        self.inner.section.x_alpha
    }
    /// Radius of gyration about the elastic axis r_α = √(I_α/(m b²)), semichords.
    #[getter]
    fn r_alpha(&self) -> f64 {
        self.inner.section.r_alpha
    }
    /// Frequency ratio ω̄ = ω_ξ/ω_α (uncoupled plunge over pitch).
    #[getter]
    fn omega_ratio(&self) -> f64 {
        self.inner.section.omega_ratio
    }
    /// Viscous damping ratio in plunge ζ_ξ.
    #[getter]
    fn zeta_xi(&self) -> f64 {
        self.inner.section.zeta_xi
    }
    /// Viscous damping ratio in pitch ζ_α.
    #[getter]
    fn zeta_alpha(&self) -> f64 {
        self.inner.section.zeta_alpha
    }
    /// Linear plunge stiffness factor β_ξ in G_ξ(ξ) = β_ξ ξ + γ_ξ ξ³.
    #[getter]
    fn beta_xi(&self) -> f64 {
        self.inner.springs.beta_xi
    }
    /// Cubic plunge stiffness γ_ξ (positive hardens).
    #[getter]
    fn gamma_xi(&self) -> f64 {
        self.inner.springs.gamma_xi
    }
    /// Linear pitch stiffness factor β_α in G_α(θ) = β_α θ + γ_α θ³.
    #[getter]
    fn beta_alpha(&self) -> f64 {
        self.inner.springs.beta_alpha
    }
    /// Cubic pitch stiffness γ_α (positive hardens).
    #[getter]
    fn gamma_alpha(&self) -> f64 {
        self.inner.springs.gamma_alpha
    }
    /// Pitch restoring law: ``"cubic"`` (β θ + γ θ³, the paper's), ``"polynomial"`` (adds
    /// ``pitch_gamma5``) or ``"piecewise"`` (freeplay, bilinear, preload: Price, Alighanbari &
    /// Lee 1995).
    #[getter]
    fn pitch_kind(&self) -> &'static str {
        self.inner.springs.pitch.kind.as_str()
    }
    /// Quintic pitch stiffness γ₅ (polynomial law).
    #[getter]
    fn pitch_gamma5(&self) -> f64 {
        self.inner.springs.pitch.gamma5
    }
    /// Start α_f of the pitch gap, degrees (piecewise law).
    #[getter]
    fn pitch_gap_start_deg(&self) -> f64 {
        self.inner.springs.pitch.gap_start
    }
    /// Width δ of the pitch gap, degrees (piecewise law).
    #[getter]
    fn pitch_gap_width_deg(&self) -> f64 {
        self.inner.springs.pitch.gap_width
    }
    /// Stiffness ratio M inside the pitch gap: 0 freeplay, 0 < M < 1 bilinear (piecewise law).
    #[getter]
    fn pitch_inner_ratio(&self) -> f64 {
        self.inner.springs.pitch.inner_ratio
    }
    /// Pitch preload M₀ as a deflection of the outer spring, degrees (piecewise law).
    #[getter]
    fn pitch_preload_deg(&self) -> f64 {
        self.inner.springs.pitch.preload
    }
    /// Plunge restoring law: ``"cubic"``, ``"polynomial"`` or ``"piecewise"``.
    #[getter]
    fn plunge_kind(&self) -> &'static str {
        self.inner.springs.plunge.kind.as_str()
    }
    /// Quintic plunge stiffness γ₅ (polynomial law).
    #[getter]
    fn plunge_gamma5(&self) -> f64 {
        self.inner.springs.plunge.gamma5
    }
    /// Start of the plunge gap, semichords (piecewise law).
    #[getter]
    fn plunge_gap_start(&self) -> f64 {
        self.inner.springs.plunge.gap_start
    }
    /// Width of the plunge gap, semichords (piecewise law).
    #[getter]
    fn plunge_gap_width(&self) -> f64 {
        self.inner.springs.plunge.gap_width
    }
    /// Stiffness ratio inside the plunge gap (piecewise law).
    #[getter]
    fn plunge_inner_ratio(&self) -> f64 {
        self.inner.springs.plunge.inner_ratio
    }
    /// Plunge preload as a deflection of the outer spring, semichords (piecewise law).
    #[getter]
    fn plunge_preload(&self) -> f64 {
        self.inner.springs.plunge.preload
    }
    /// Spanwise mode shapes: ``"cantilever"`` (first bending and torsion modes) or ``"section"``
    /// (2-D typical section).
    #[getter]
    fn modes(&self) -> &'static str {
        self.inner.wing.modes.as_str()
    }
    /// Sweep angle Λ of the elastic axis, degrees (positive swept back).
    #[getter]
    fn sweep_deg(&self) -> f64 {
        self.inner.wing.sweep_deg
    }
    /// Span ratio l/b: span along the elastic axis over the normal semichord.
    #[getter]
    fn span_ratio(&self) -> f64 {
        self.inner.wing.span_ratio
    }
    /// Root β₁ of the bending mode (0.5969π in the paper).
    #[getter]
    fn bending_root(&self) -> f64 {
        self.inner.wing.bending_root
    }
    /// Cantilever bending modes N (1 to 4; 1 is the paper's single mode).
    #[getter]
    fn bending_modes(&self) -> u8 {
        self.inner.wing.bending_modes
    }
    /// Torsion modes M (1 to 4).
    #[getter]
    fn torsion_modes(&self) -> u8 {
        self.inner.wing.torsion_modes
    }
    /// Lift-curve slope model: ``"2pi"``, ``"3d"`` (swept Helmbold correction) or C_Lα per radian.
    #[getter]
    fn lift_slope<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        value_py(py, value_of(&self.inner, "lift_slope"))
    }
    /// The lift slope C_Lα used in the equations at this sweep, per radian.
    #[getter]
    fn lift_slope_value(&self) -> f64 {
        self.inner.lift_slope_value()
    }
    /// Section lift slope entering the 3-D correction, per radian (2π for thin aerofoils).
    #[getter]
    fn section_lift_slope(&self) -> f64 {
        self.inner.aero.section_lift_slope
    }
    /// Unswept aspect ratio AR₀ of the 3-D correction (AR = AR₀ cos²Λ).
    #[getter]
    fn aspect_ratio(&self) -> f64 {
        self.inner.aero.aspect_ratio
    }
    /// Wagner coefficient ψ₁ in φ(τ) = 1 − ψ₁e^(−ε₁τ) − ψ₂e^(−ε₂τ).
    #[getter]
    fn psi1(&self) -> f64 {
        self.inner.aero.wagner.psi1
    }
    /// Wagner coefficient ψ₂.
    #[getter]
    fn psi2(&self) -> f64 {
        self.inner.aero.wagner.psi2
    }
    /// Wagner exponent ε₁, per unit τ.
    #[getter]
    fn eps1(&self) -> f64 {
        self.inner.aero.wagner.eps1
    }
    /// Wagner exponent ε₂, per unit τ.
    #[getter]
    fn eps2(&self) -> f64 {
        self.inner.aero.wagner.eps2
    }
    /// Dimensional reference b·ω_α in m/s (V = U*·b·ω_α), or None.
    #[getter]
    fn b_omega_alpha(&self) -> Option<f64> {
        self.inner.reference.b_omega_alpha
    }
    /// Initial pitch θ(0), degrees (every other state starts at zero).
    #[getter]
    fn alpha_deg(&self) -> f64 {
        self.inner.initial.alpha_deg
    }
    /// Semi-span l along the elastic axis, m (``[wing.dimensional]``), or None for a nondimensional case.
    #[getter]
    fn semi_span_m(&self) -> Option<f64> {
        self.inner.wing.dimensional.map(|d| d.semi_span_m)
    }
    /// Chord c = 2b normal to the elastic axis, m (``[wing.dimensional]``), or None for a nondimensional case.
    #[getter]
    fn chord_m(&self) -> Option<f64> {
        self.inner.wing.dimensional.map(|d| d.chord_m)
    }
    /// Elastic axis, fraction of the chord from the leading edge (``[wing.dimensional]``), or None for a nondimensional case.
    #[getter]
    fn elastic_axis(&self) -> Option<f64> {
        self.inner.wing.dimensional.map(|d| d.elastic_axis)
    }
    /// Centre of gravity, fraction of the chord from the leading edge (``[wing.dimensional]``), or None for a nondimensional case.
    #[getter]
    fn centre_of_gravity(&self) -> Option<f64> {
        self.inner.wing.dimensional.map(|d| d.centre_of_gravity)
    }
    /// Mass per length m, kg/m (``[wing.dimensional]``), or None for a nondimensional case.
    #[getter]
    fn mass_per_length_kg_m(&self) -> Option<f64> {
        self.inner.wing.dimensional.map(|d| d.mass_per_length_kg_m)
    }
    /// Pitch inertia per length I_α about the elastic axis, kg·m (``[wing.dimensional]``), or None for a nondimensional case.
    #[getter]
    fn inertia_per_length_kg_m(&self) -> Option<f64> {
        self.inner.wing.dimensional.map(|d| d.inertia_per_length_kg_m)
    }
    /// Bending stiffness EI, N·m² (``[wing.dimensional]``), or None for a nondimensional case.
    #[getter]
    fn ei_n_m2(&self) -> Option<f64> {
        self.inner.wing.dimensional.map(|d| d.ei_n_m2)
    }
    /// Torsional stiffness GJ, N·m² (``[wing.dimensional]``), or None for a nondimensional case.
    #[getter]
    fn gj_n_m2(&self) -> Option<f64> {
        self.inner.wing.dimensional.map(|d| d.gj_n_m2)
    }
    /// Air density ρ, kg/m³ (``[wing.dimensional]``), or None for a nondimensional case.
    #[getter]
    fn air_density_kg_m3(&self) -> Option<f64> {
        self.inner.wing.dimensional.map(|d| d.air_density_kg_m3)
    }
    /// ω_α in rad/s (``[wing.dimensional]``), or None for a nondimensional case.
    #[getter]
    fn omega_alpha_rad_s(&self) -> Option<f64> {
        self.inner.omega_alpha_rad_s()
    }
}

/// Reads a case file; a missing file is `FileNotFoundError`, bad contents `ValueError`.
fn load_file(path: &std::path::Path) -> PyResult<Case> {
    if path.is_dir() {
        return Err(PyIsADirectoryError::new_err(format!("{}: a directory, not a case file", path.display())));
    }
    if !path.is_file() {
        return Err(PyFileNotFoundError::new_err(format!("{}: no such case file", path.display())));
    }
    let mut name = path.to_string_lossy().into_owned();
    // `load_case` takes preset names first: make a file that happens to be called so a path.
    if Case::preset(&name).is_some() {
        name = format!("./{name}");
    }
    sweptwing_core::io::load_case(&name).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// The case of a function call: a `Case`, a preset name or a TOML file path, with the common
/// overrides applied and the result validated.
pub fn case_arg(
    obj: &Bound<'_, PyAny>,
    sweep_deg: Option<f64>,
    lift_slope: Option<&Bound<'_, PyAny>>,
) -> PyResult<Case> {
    let case = if let Ok(c) = obj.cast::<PyCase>() {
        c.get().inner
    } else if let Ok(s) = obj.cast::<PyString>() {
        let s = s.to_cow()?;
        match Case::preset(&s) {
            Some(c) => c,
            None if std::path::Path::new(s.as_ref()).is_file() => load_file(std::path::Path::new(s.as_ref()))?,
            None if std::path::Path::new(s.as_ref()).is_dir() => {
                return Err(PyValueError::new_err(format!(
                    "case = '{s}': a directory, neither a preset ({}) nor a TOML file",
                    PRESETS.join(", ")
                )));
            }
            None => {
                return Err(PyValueError::new_err(format!(
                    "case = '{s}': neither a preset ({}) nor a TOML file",
                    PRESETS.join(", ")
                )));
            }
        }
    } else if let Ok(p) = obj.extract::<std::path::PathBuf>() {
        load_file(&p)?
    } else {
        return Err(PyValueError::new_err(format!(
            "case: expected a sweptwing.Case, a preset name or a TOML file path, got {}",
            type_name(obj)
        )));
    };
    let overrides = sweptwing_core::ops::Overrides {
        sweep_deg,
        lift_slope: lift_slope.map(lift_slope_of).transpose()?,
        modes: None,
    };
    sweptwing_core::ops::prepare(case, &overrides).map_err(core_err)
}

#[cfg(test)]
mod tests {
    //! Pure-Rust checks only: nothing here starts an interpreter (RUST-PYTHON.md pitfall 2); the
    //! Python behaviour is tested by pytest against the installed module.
    use super::*;

    #[test]
    fn every_field_has_an_unambiguous_keyword_from_its_key() {
        for f in &FIELDS {
            // The key's last part; in a spring law's table, prefixed by the degree of freedom
            // (`springs.pitch.kind` is `pitch_kind`), since both tables have the same keys.
            let parts: Vec<&str> = f.key.split('.').collect();
            let expected = match parts[..] {
                ["springs", dof @ ("pitch" | "plunge"), key] => format!("{dof}_{key}"),
                _ => parts[parts.len() - 1].to_string(),
            };
            assert_eq!(f.keyword, expected, "{}", f.key);
            assert_eq!(field_keyword(f.keyword), Some(f.keyword));
            assert_eq!(field_keyword(f.key), Some(f.keyword));
        }
        let mut keywords: Vec<&str> = FIELDS.iter().map(|f| f.keyword).collect();
        keywords.sort_unstable();
        keywords.dedup();
        assert_eq!(keywords.len(), FIELDS.len(), "keywords must be unambiguous");
    }

    #[test]
    fn values_follow_the_case() {
        let mut c = Case::lee_1997();
        assert_eq!(value_of(&c, "lift_slope"), Value::Str("2pi"));
        assert_eq!(value_of(&c, "b_omega_alpha"), Value::None);
        assert_eq!(value_of(&c, "modes"), Value::Str("section"));
        for key in sweptwing_core::fields::numeric_keys() {
            let keyword = field_keyword(key).unwrap();
            if key.starts_with("wing.dimensional.") {
                assert!(c.set(key, 0.123).is_err() && value_of(&c, keyword) == Value::None, "{key}");
                continue;
            }
            c.set(key, 0.123).unwrap();
            assert_eq!(value_of(&c, keyword), Value::Num(0.123), "{key}");
        }
        // Beside [wing.dimensional], its inputs are values and the keys it determines are not.
        let g = Case::goland();
        assert_eq!(value_of(&g, "chord_m"), Value::Num(1.8288));
        assert_eq!((value_of(&g, "mu"), value_of(&g, "b_omega_alpha")), (Value::None, Value::None));
    }
}
