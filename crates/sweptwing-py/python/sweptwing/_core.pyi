"""Type stubs of the compiled core ``sweptwing._core`` (hand-written; checked by mypy.stubtest)."""

import os
from typing import Any, Dict, Iterator, List, Literal, Mapping, Optional, Sequence, Tuple, Union, final, overload

import numpy as np
import numpy.typing as npt

__all__ = [
    "Atlas",
    "Bifurcation",
    "Branch",
    "Case",
    "Curves",
    "Equilibria",
    "Flutter",
    "FlutterModes",
    "FlutterSweep",
    "HarmonicBalance",
    "HarmonicBalanceTable",
    "Jumps",
    "Lco",
    "LcoTable",
    "MAX_VALID_PITCH_DEG",
    "PRESETS",
    "Simulation",
    "Vg",
    "_atlas_grid",
    "_fields",
    "_flutter_timed",
    "_schema",
    "__version__",
    "atlas",
    "bifurcation",
    "branch",
    "curves",
    "equilibria",
    "flutter",
    "flutter_modes",
    "flutter_sweep",
    "grid_sweep",
    "harmonic_balance",
    "jumps",
    "lco",
    "simulate",
    "vg",
]

__version__: str
PRESETS: Tuple[str, ...]
MAX_VALID_PITCH_DEG: float

_FloatArray = npt.NDArray[np.float64]
_ComplexArray = npt.NDArray[np.complex128]
_ArrayLike = Union[npt.ArrayLike, Sequence[float]]
_CaseLike = Union["Case", str, "os.PathLike[str]"]
_LiftSlopeLike = Union[Literal["2pi", "3d"], float]
_Direction = Literal["up", "down", "both", "from-rest", "from_rest"]

@final
class Case:
    """A wing case (TOML tables section, springs, wing, aero, reference, initial)."""

    def __new__(cls, **fields: Any) -> Case: ...
    @staticmethod
    def preset(name: str) -> Case: ...
    @staticmethod
    def from_toml(path: Union[str, os.PathLike[str]]) -> Case: ...
    @staticmethod
    def from_toml_str(text: str) -> Case: ...
    def to_toml(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def replace(self, **changes: Any) -> Case: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __reduce__(self) -> Tuple[Any, Tuple[type, Tuple[()], Dict[str, Any]]]: ...
    @property
    def mu(self) -> float:
        """Mass ratio μ = m/(π ρ b²)."""
    @property
    def a(self) -> float:
        """Elastic-axis position a, semichords aft of mid-chord."""
    @property
    def x_alpha(self) -> float:
        """Centre of mass x_α, semichords aft of the elastic axis."""
    @property
    def r_alpha(self) -> float:
        """Radius of gyration r_α about the elastic axis, semichords."""
    @property
    def omega_ratio(self) -> float:
        """Frequency ratio ω̄ = ω_ξ/ω_α."""
    @property
    def zeta_xi(self) -> float:
        """Viscous damping ratio in plunge ζ_ξ."""
    @property
    def zeta_alpha(self) -> float:
        """Viscous damping ratio in pitch ζ_α."""
    @property
    def beta_xi(self) -> float:
        """Linear plunge stiffness factor β_ξ."""
    @property
    def gamma_xi(self) -> float:
        """Cubic plunge stiffness γ_ξ."""
    @property
    def beta_alpha(self) -> float:
        """Linear pitch stiffness factor β_α."""
    @property
    def gamma_alpha(self) -> float:
        """Cubic pitch stiffness γ_α."""
    @property
    def pitch_kind(self) -> Literal["cubic", "polynomial", "piecewise"]:
        """Pitch restoring law."""
    @property
    def pitch_gamma5(self) -> float:
        """Quintic pitch stiffness γ₅ (polynomial law)."""
    @property
    def pitch_gap_start_deg(self) -> float:
        """Start α_f of the pitch gap, degrees (piecewise law)."""
    @property
    def pitch_gap_width_deg(self) -> float:
        """Width δ of the pitch gap, degrees (piecewise law)."""
    @property
    def pitch_inner_ratio(self) -> float:
        """Stiffness ratio M inside the pitch gap (piecewise law)."""
    @property
    def pitch_preload_deg(self) -> float:
        """Pitch preload M₀, degrees (piecewise law)."""
    @property
    def plunge_kind(self) -> Literal["cubic", "polynomial", "piecewise"]:
        """Plunge restoring law."""
    @property
    def plunge_gamma5(self) -> float:
        """Quintic plunge stiffness γ₅ (polynomial law)."""
    @property
    def plunge_gap_start(self) -> float:
        """Start of the plunge gap, semichords (piecewise law)."""
    @property
    def plunge_gap_width(self) -> float:
        """Width of the plunge gap, semichords (piecewise law)."""
    @property
    def plunge_inner_ratio(self) -> float:
        """Stiffness ratio inside the plunge gap (piecewise law)."""
    @property
    def plunge_preload(self) -> float:
        """Plunge preload, semichords (piecewise law)."""
    @property
    def modes(self) -> Literal["cantilever", "section"]:
        """Spanwise mode shapes."""
    @property
    def sweep_deg(self) -> float:
        """Sweep angle Λ, degrees."""
    @property
    def span_ratio(self) -> float:
        """Span ratio l/b."""
    @property
    def bending_root(self) -> float:
        """Bending-mode root β₁."""
    @property
    def bending_modes(self) -> int:
        """Cantilever bending modes N (1 to 4)."""
    @property
    def torsion_modes(self) -> int:
        """Torsion modes M (1 to 4)."""
    @property
    def lift_slope(self) -> Union[str, float]:
        """``"2pi"``, ``"3d"`` or C_Lα per radian."""
    @property
    def lift_slope_value(self) -> float:
        """C_Lα used at this sweep, per radian."""
    @property
    def section_lift_slope(self) -> float:
        """Section lift slope of the 3-D correction, per radian."""
    @property
    def aspect_ratio(self) -> float:
        """Unswept aspect ratio AR₀."""
    @property
    def psi1(self) -> float:
        """Wagner ψ₁."""
    @property
    def psi2(self) -> float:
        """Wagner ψ₂."""
    @property
    def eps1(self) -> float:
        """Wagner ε₁."""
    @property
    def eps2(self) -> float:
        """Wagner ε₂."""
    @property
    def b_omega_alpha(self) -> Optional[float]:
        """b·ω_α in m/s, or None."""
    @property
    def alpha_deg(self) -> float:
        """Initial pitch θ(0), degrees."""
    @property
    def semi_span_m(self) -> Optional[float]:
        """Semi-span l along the elastic axis, m ([wing.dimensional]), or None."""
    @property
    def chord_m(self) -> Optional[float]:
        """Chord c = 2b normal to the elastic axis, m ([wing.dimensional]), or None."""
    @property
    def elastic_axis(self) -> Optional[float]:
        """Elastic axis, fraction of the chord from the leading edge ([wing.dimensional]), or None."""
    @property
    def centre_of_gravity(self) -> Optional[float]:
        """Centre of gravity, fraction of the chord from the leading edge ([wing.dimensional]), or None."""
    @property
    def mass_per_length_kg_m(self) -> Optional[float]:
        """Mass per length m, kg/m ([wing.dimensional]), or None."""
    @property
    def inertia_per_length_kg_m(self) -> Optional[float]:
        """Pitch inertia per length I_α about the elastic axis, kg·m ([wing.dimensional]), or None."""
    @property
    def ei_n_m2(self) -> Optional[float]:
        """Bending stiffness EI, N·m² ([wing.dimensional]), or None."""
    @property
    def gj_n_m2(self) -> Optional[float]:
        """Torsional stiffness GJ, N·m² ([wing.dimensional]), or None."""
    @property
    def air_density_kg_m3(self) -> Optional[float]:
        """Air density ρ, kg/m³ ([wing.dimensional]), or None."""
    @property
    def omega_alpha_rad_s(self) -> Optional[float]:
        """ω_α in rad/s ([wing.dimensional]), or None."""

@final
class Flutter:
    """The linear flutter (or divergence) point."""

    def __new__(
        cls,
        kind: str,
        speed: float,
        speed_normal: float,
        frequency_ratio: float,
        velocity_m_s: Optional[float],
        frequency_rad_s: Optional[float],
        frequency_hz: Optional[float],
        sweep_deg: float,
        lift_slope: float,
        eigenvalue: complex,
        eigenvector: Any,
    ) -> Flutter: ...
    def __reduce__(self) -> Tuple[type, Tuple[Any, ...]]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    @property
    def kind(self) -> str: ...
    @property
    def speed(self) -> float: ...
    @property
    def speed_normal(self) -> float: ...
    @property
    def frequency_ratio(self) -> float: ...
    @property
    def velocity_m_s(self) -> Optional[float]: ...
    @property
    def frequency_rad_s(self) -> Optional[float]: ...
    @property
    def frequency_hz(self) -> Optional[float]: ...
    @property
    def sweep_deg(self) -> float: ...
    @property
    def lift_slope(self) -> float: ...
    @property
    def eigenvalue(self) -> complex: ...
    @property
    def eigenvector(self) -> _ComplexArray: ...

@final
class FlutterModes:
    """The flutter boundary against the number of modes: one row per N+N."""

    def __new__(
        cls,
        modes: List[str],
        kind: List[str],
        speed: Any,
        frequency_ratio: Any,
        velocity_m_s: Any,
        frequency_rad_s: Any,
        speed_change_pct: Any,
        speed_theodorsen: Any,
        frequency_ratio_theodorsen: Any,
        velocity_m_s_theodorsen: Any,
        frequency_rad_s_theodorsen: Any,
        speed_theodorsen_change_pct: Any,
    ) -> FlutterModes: ...
    def __reduce__(self) -> Tuple[type, Tuple[Any, ...]]: ...
    def __len__(self) -> int: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_pandas(self) -> Any: ...
    def to_xarray(self) -> Any: ...
    def _repr_html_(self) -> str: ...
    @property
    def modes(self) -> List[str]: ...
    @property
    def kind(self) -> List[str]: ...
    @property
    def speed(self) -> _FloatArray: ...
    @property
    def frequency_ratio(self) -> _FloatArray: ...
    @property
    def velocity_m_s(self) -> _FloatArray: ...
    @property
    def frequency_rad_s(self) -> _FloatArray: ...
    @property
    def speed_change_pct(self) -> _FloatArray: ...
    @property
    def speed_theodorsen(self) -> _FloatArray: ...
    @property
    def frequency_ratio_theodorsen(self) -> _FloatArray: ...
    @property
    def velocity_m_s_theodorsen(self) -> _FloatArray: ...
    @property
    def frequency_rad_s_theodorsen(self) -> _FloatArray: ...
    @property
    def speed_theodorsen_change_pct(self) -> _FloatArray: ...

@final
class FlutterSweep:
    """Flutter speed against sweep angle: one row per angle and lift-slope model."""

    def __new__(
        cls,
        sweep_deg: Any,
        lift_slope: List[str],
        lift_slope_value: Any,
        kind: List[str],
        speed: Any,
        speed_normal: Any,
        frequency_ratio: Any,
        velocity_m_s: Any,
        frequency_rad_s: Any,
        frequency_hz: Any,
        speed_theodorsen: Any,
    ) -> FlutterSweep: ...
    def __reduce__(self) -> Tuple[type, Tuple[Any, ...]]: ...
    def __len__(self) -> int: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_pandas(self) -> Any: ...
    def to_xarray(self) -> Any: ...
    def _repr_html_(self) -> str: ...
    @property
    def sweep_deg(self) -> _FloatArray: ...
    @property
    def lift_slope(self) -> List[str]: ...
    @property
    def lift_slope_value(self) -> _FloatArray: ...
    @property
    def kind(self) -> List[str]: ...
    @property
    def speed(self) -> _FloatArray: ...
    @property
    def speed_normal(self) -> _FloatArray: ...
    @property
    def frequency_ratio(self) -> _FloatArray: ...
    @property
    def velocity_m_s(self) -> _FloatArray: ...
    @property
    def frequency_rad_s(self) -> _FloatArray: ...
    @property
    def frequency_hz(self) -> _FloatArray: ...
    @property
    def speed_theodorsen(self) -> _FloatArray: ...

@final
class Vg:
    """Damping and frequency of every tracked root against speed, arrays of shape (n, r), r = 4(N + M) roots."""

    def __new__(
        cls,
        speed: Any,
        root: Any,
        real: Any,
        imag: Any,
        growth_rate: Any,
        damping_ratio: Any,
        frequency_ratio: Any,
        eigenvalue: Any,
    ) -> Vg: ...
    def __reduce__(self) -> Tuple[type, Tuple[Any, ...]]: ...
    def __len__(self) -> int: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_pandas(self) -> Any: ...
    def to_xarray(self) -> Any: ...
    def _repr_html_(self) -> str: ...
    @property
    def speed(self) -> _FloatArray: ...
    @property
    def root(self) -> npt.NDArray[np.int64]: ...
    @property
    def real(self) -> _FloatArray: ...
    @property
    def imag(self) -> _FloatArray: ...
    @property
    def growth_rate(self) -> _FloatArray: ...
    @property
    def damping_ratio(self) -> _FloatArray: ...
    @property
    def frequency_ratio(self) -> _FloatArray: ...
    @property
    def eigenvalue(self) -> _ComplexArray: ...

@final
class Simulation:
    """A time history: ``tau`` (n,), ``states`` (n, 8) and ``tips`` (n, 2)."""

    def __new__(
        cls,
        tau: Any,
        states: Any,
        speed: float,
        speed_ratio: Optional[float],
        reason: str,
        tau_end: float,
        steps: int,
        tips: Any,
    ) -> Simulation: ...
    def __reduce__(self) -> Tuple[type, Tuple[Any, ...]]: ...
    def __len__(self) -> int: ...
    def to_dict(self) -> Dict[str, _FloatArray]: ...
    def to_pandas(self) -> Any: ...
    def to_xarray(self) -> Any: ...
    def _repr_html_(self) -> str: ...
    @property
    def tau(self) -> _FloatArray: ...
    @property
    def states(self) -> _FloatArray: ...
    @property
    def speed(self) -> float: ...
    @property
    def speed_ratio(self) -> Optional[float]: ...
    @property
    def reason(self) -> str: ...
    @property
    def tau_end(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def xi(self) -> _FloatArray: ...
    @property
    def xi_rate(self) -> _FloatArray: ...
    @property
    def theta(self) -> _FloatArray: ...
    @property
    def theta_rate(self) -> _FloatArray: ...
    @property
    def w1(self) -> _FloatArray: ...
    @property
    def w2(self) -> _FloatArray: ...
    @property
    def w3(self) -> _FloatArray: ...
    @property
    def w4(self) -> _FloatArray: ...
    @property
    def tips(self) -> _FloatArray: ...
    @property
    def tip_twist_deg(self) -> _FloatArray: ...
    @property
    def tip_deflection(self) -> _FloatArray: ...

@final
class Lco:
    """The motion a time-domain run settles into."""

    def __new__(
        cls,
        kind: str,
        amplitude_deg: Optional[float],
        mean_deg: Optional[float],
        plunge_amplitude: Optional[float],
        frequency_ratio: Optional[float],
        period_k: int,
        tau_end: float,
        tip_twist_deg: Optional[float],
        tip_deflection: Optional[float],
        converged: bool,
        speed: float,
        speed_ratio: Optional[float],
        plunge_mean: float,
        state: Any,
        lyapunov: Optional[float],
        valid: bool,
    ) -> Lco: ...
    def __reduce__(self) -> Tuple[type, Tuple[Any, ...]]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    @property
    def kind(self) -> str: ...
    @property
    def amplitude_deg(self) -> Optional[float]: ...
    @property
    def mean_deg(self) -> Optional[float]: ...
    @property
    def plunge_amplitude(self) -> Optional[float]: ...
    @property
    def frequency_ratio(self) -> Optional[float]: ...
    @property
    def period_k(self) -> int: ...
    @property
    def tau_end(self) -> float: ...
    @property
    def converged(self) -> bool: ...
    @property
    def speed(self) -> float: ...
    @property
    def speed_ratio(self) -> Optional[float]: ...
    @property
    def plunge_mean(self) -> float: ...
    @property
    def state(self) -> _FloatArray: ...
    @property
    def lyapunov(self) -> Optional[float]: ...
    @property
    def valid(self) -> bool: ...
    @property
    def tip_twist_deg(self) -> Optional[float]: ...
    @property
    def tip_deflection(self) -> Optional[float]: ...

@final
class HarmonicBalance:
    """A limit cycle by harmonic balance, with its Floquet stability."""

    def __new__(
        cls,
        kind: str,
        amplitude_deg: float,
        mean_deg: float,
        plunge_amplitude: float,
        frequency_ratio: float,
        period_k: int,
        tau_end: Optional[float],
        harmonics: int,
        all_harmonics: bool,
        residual: float,
        truncation: float,
        stable: bool,
        leading_exponent: float,
        speed: float,
        speed_ratio: Optional[float],
        plunge_mean: float,
        omega: float,
        iterations: int,
        exponents: Any,
        cos: Any,
        sin: Any,
        valid: bool,
        case: Case,
    ) -> HarmonicBalance: ...
    def __reduce__(self) -> Tuple[type, Tuple[Any, ...]]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def orbit(self, points: int = 256) -> Tuple[_FloatArray, _FloatArray]: ...
    @property
    def kind(self) -> str: ...
    @property
    def amplitude_deg(self) -> float: ...
    @property
    def mean_deg(self) -> float: ...
    @property
    def plunge_amplitude(self) -> float: ...
    @property
    def frequency_ratio(self) -> float: ...
    @property
    def period_k(self) -> int: ...
    @property
    def tau_end(self) -> Optional[float]: ...
    @property
    def harmonics(self) -> int: ...
    @property
    def all_harmonics(self) -> bool: ...
    @property
    def residual(self) -> float: ...
    @property
    def truncation(self) -> float: ...
    @property
    def stable(self) -> bool: ...
    @property
    def leading_exponent(self) -> float: ...
    @property
    def speed(self) -> float: ...
    @property
    def speed_ratio(self) -> Optional[float]: ...
    @property
    def plunge_mean(self) -> float: ...
    @property
    def omega(self) -> float: ...
    @property
    def iterations(self) -> int: ...
    @property
    def exponents(self) -> _ComplexArray: ...
    @property
    def cos(self) -> _FloatArray: ...
    @property
    def sin(self) -> _FloatArray: ...
    @property
    def valid(self) -> bool: ...
    @property
    def case(self) -> Case: ...

@final
class Branch:
    """A continued LCO branch with stability and bifurcation labels."""

    def __new__(
        cls,
        speed_ratio: Any,
        speed: Any,
        velocity_m_s: Any,
        frequency_rad_s: Any,
        frequency_hz: Any,
        amplitude_deg: Any,
        mean_deg: Any,
        plunge_amplitude: Any,
        frequency_ratio: Any,
        stable: List[Optional[bool]],
        leading_exponent: Any,
        label: List[Optional[str]],
        label_at: Any,
        truncation: Any,
        flutter: Flutter,
        criticality: str,
        hopf_coefficient: float,
        end: str,
        valid: Any,
    ) -> Branch: ...
    def __reduce__(self) -> Tuple[type, Tuple[Any, ...]]: ...
    def __len__(self) -> int: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_pandas(self) -> Any: ...
    def to_xarray(self) -> Any: ...
    def _repr_html_(self) -> str: ...
    @property
    def speed_ratio(self) -> _FloatArray: ...
    @property
    def speed(self) -> _FloatArray: ...
    @property
    def velocity_m_s(self) -> _FloatArray: ...
    @property
    def frequency_rad_s(self) -> _FloatArray: ...
    @property
    def frequency_hz(self) -> _FloatArray: ...
    @property
    def amplitude_deg(self) -> _FloatArray: ...
    @property
    def mean_deg(self) -> _FloatArray: ...
    @property
    def plunge_amplitude(self) -> _FloatArray: ...
    @property
    def frequency_ratio(self) -> _FloatArray: ...
    @property
    def stable(self) -> List[Optional[bool]]: ...
    @property
    def leading_exponent(self) -> _FloatArray: ...
    @property
    def label(self) -> List[Optional[str]]: ...
    @property
    def label_at(self) -> _FloatArray: ...
    @property
    def truncation(self) -> _FloatArray: ...
    @property
    def flutter(self) -> Flutter: ...
    @property
    def criticality(self) -> str: ...
    @property
    def hopf_coefficient(self) -> float: ...
    @property
    def end(self) -> str: ...
    @property
    def valid(self) -> npt.NDArray[np.bool_]: ...

@final
class Jumps:
    """Jump speeds and bistable ranges, one table row per event."""

    def __new__(
        cls,
        source: List[str],
        event: List[str],
        speed_ratio: Any,
        speed_ratio_to: Any,
        branch_up: List[float],
        branch_down: List[float],
        bistable: List[Tuple[float, float]],
        bifurcations: List[Tuple[str, float]],
        time_domain_up: List[float],
        time_domain_down: List[float],
        up_sweep: Any,
        down_sweep: Any,
    ) -> Jumps: ...
    def __reduce__(self) -> Tuple[type, Tuple[Any, ...]]: ...
    def __len__(self) -> int: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_pandas(self) -> Any: ...
    def to_xarray(self) -> Any: ...
    def _repr_html_(self) -> str: ...
    @property
    def source(self) -> List[str]: ...
    @property
    def event(self) -> List[str]: ...
    @property
    def speed_ratio(self) -> _FloatArray: ...
    @property
    def speed_ratio_to(self) -> _FloatArray: ...
    @property
    def branch_up(self) -> List[float]: ...
    @property
    def branch_down(self) -> List[float]: ...
    @property
    def bistable(self) -> List[Tuple[float, float]]: ...
    @property
    def bifurcations(self) -> List[Tuple[str, float]]: ...
    @property
    def time_domain_up(self) -> List[float]: ...
    @property
    def time_domain_down(self) -> List[float]: ...
    @property
    def up_sweep(self) -> Dict[str, Any]: ...
    @property
    def down_sweep(self) -> Dict[str, Any]: ...

@final
class Bifurcation:
    """A bifurcation diagram: one row per Poincaré point."""

    def __new__(
        cls,
        speed_ratio: Any,
        direction: List[str],
        alpha_deg: Any,
        kind: List[str],
        mean_deg: Any,
        converged: Any,
        valid: Any,
    ) -> Bifurcation: ...
    def __reduce__(self) -> Tuple[type, Tuple[Any, ...]]: ...
    def __len__(self) -> int: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_pandas(self) -> Any: ...
    def to_xarray(self) -> Any: ...
    def _repr_html_(self) -> str: ...
    @property
    def speed_ratio(self) -> _FloatArray: ...
    @property
    def direction(self) -> List[str]: ...
    @property
    def alpha_deg(self) -> _FloatArray: ...
    @property
    def kind(self) -> List[str]: ...
    @property
    def mean_deg(self) -> _FloatArray: ...
    @property
    def converged(self) -> npt.NDArray[np.bool_]: ...
    @property
    def valid(self) -> npt.NDArray[np.bool_]: ...

@final
class LcoTable:
    """The motion settled into at each of an array of speeds, one Lco row per speed."""

    def __new__(cls, rows: List[Lco]) -> LcoTable: ...
    def __reduce__(self) -> Tuple[type, Tuple[Any, ...]]: ...
    def __len__(self) -> int: ...
    @overload
    def __getitem__(self, index: int, /) -> Lco: ...
    @overload
    def __getitem__(self, index: slice, /) -> LcoTable: ...
    def __iter__(self) -> Iterator[Lco]: ...
    def to_dict(self) -> Dict[str, List[Any]]: ...
    def to_pandas(self) -> Any: ...
    def to_xarray(self) -> Any: ...
    def _repr_html_(self) -> str: ...
    @property
    def kind(self) -> List[str]: ...
    @property
    def amplitude_deg(self) -> _FloatArray: ...
    @property
    def mean_deg(self) -> _FloatArray: ...
    @property
    def plunge_amplitude(self) -> _FloatArray: ...
    @property
    def frequency_ratio(self) -> _FloatArray: ...
    @property
    def period_k(self) -> npt.NDArray[np.int64]: ...
    @property
    def tau_end(self) -> _FloatArray: ...
    @property
    def tip_twist_deg(self) -> _FloatArray: ...
    @property
    def tip_deflection(self) -> _FloatArray: ...
    @property
    def converged(self) -> npt.NDArray[np.bool_]: ...
    @property
    def speed(self) -> _FloatArray: ...
    @property
    def speed_ratio(self) -> _FloatArray: ...
    @property
    def plunge_mean(self) -> _FloatArray: ...
    @property
    def state(self) -> _FloatArray: ...
    @property
    def lyapunov(self) -> _FloatArray: ...
    @property
    def valid(self) -> npt.NDArray[np.bool_]: ...

@final
class HarmonicBalanceTable:
    """Limit cycles by harmonic balance at each of an array of speeds, one row per speed."""

    def __new__(cls, rows: List[HarmonicBalance]) -> HarmonicBalanceTable: ...
    def __reduce__(self) -> Tuple[type, Tuple[Any, ...]]: ...
    def __len__(self) -> int: ...
    @overload
    def __getitem__(self, index: int, /) -> HarmonicBalance: ...
    @overload
    def __getitem__(self, index: slice, /) -> HarmonicBalanceTable: ...
    def __iter__(self) -> Iterator[HarmonicBalance]: ...
    def to_dict(self) -> Dict[str, List[Any]]: ...
    def to_pandas(self) -> Any: ...
    def to_xarray(self) -> Any: ...
    def _repr_html_(self) -> str: ...
    @property
    def kind(self) -> List[str]: ...
    @property
    def amplitude_deg(self) -> _FloatArray: ...
    @property
    def mean_deg(self) -> _FloatArray: ...
    @property
    def plunge_amplitude(self) -> _FloatArray: ...
    @property
    def frequency_ratio(self) -> _FloatArray: ...
    @property
    def period_k(self) -> npt.NDArray[np.int64]: ...
    @property
    def tau_end(self) -> _FloatArray: ...
    @property
    def harmonics(self) -> npt.NDArray[np.int64]: ...
    @property
    def all_harmonics(self) -> npt.NDArray[np.bool_]: ...
    @property
    def residual(self) -> _FloatArray: ...
    @property
    def truncation(self) -> _FloatArray: ...
    @property
    def stable(self) -> npt.NDArray[np.bool_]: ...
    @property
    def leading_exponent(self) -> _FloatArray: ...
    @property
    def speed(self) -> _FloatArray: ...
    @property
    def speed_ratio(self) -> _FloatArray: ...
    @property
    def plunge_mean(self) -> _FloatArray: ...
    @property
    def omega(self) -> _FloatArray: ...
    @property
    def iterations(self) -> npt.NDArray[np.int64]: ...
    @property
    def exponents(self) -> Any: ...
    @property
    def cos(self) -> _FloatArray: ...
    @property
    def sin(self) -> _FloatArray: ...
    @property
    def valid(self) -> npt.NDArray[np.bool_]: ...
    @property
    def case(self) -> List[Case]: ...

_Column = Tuple[str, str, str, str]

@final
class Atlas:
    """The atlas: the settled motion over a grid of one case field against speed, one row per
    grid point (param outer, speed inner), held as columns."""

    def __new__(
        cls,
        param: str,
        speed_axis: str,
        param_values: Any,
        speeds: Any,
        columns: Dict[str, Any],
        schema: List[_Column],
    ) -> Atlas: ...
    def __reduce__(self) -> Tuple[type, Tuple[Any, ...]]: ...
    def __len__(self) -> int: ...
    def __getitem__(self, name: str, /) -> Any: ...
    def __getattribute__(self, name: str, /) -> Any: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_pandas(self) -> Any: ...
    def to_xarray(self) -> Any: ...
    def _repr_html_(self) -> str: ...
    @property
    def param(self) -> str: ...
    @property
    def speed_axis(self) -> Literal["speed_ratio", "speed"]: ...
    @property
    def param_values(self) -> _FloatArray: ...
    @property
    def speeds(self) -> _FloatArray: ...
    @property
    def columns(self) -> Dict[str, Any]: ...
    @property
    def schema(self) -> List[_Column]: ...

@final
class Curves:
    """Bifurcation curves in a case field and speed, one row per curve point, held as columns."""

    def __new__(
        cls,
        param: str,
        range: Tuple[float, float],
        columns: Dict[str, Any],
        schema: List[_Column],
        notes: List[str],
    ) -> Curves: ...
    def __reduce__(self) -> Tuple[type, Tuple[Any, ...]]: ...
    def __len__(self) -> int: ...
    def __getitem__(self, name: str, /) -> Any: ...
    def __getattribute__(self, name: str, /) -> Any: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_pandas(self) -> Any: ...
    def to_xarray(self) -> Any: ...
    def _repr_html_(self) -> str: ...
    @property
    def param(self) -> str: ...
    @property
    def range(self) -> Tuple[float, float]: ...
    @property
    def columns(self) -> Dict[str, Any]: ...
    @property
    def schema(self) -> List[_Column]: ...
    @property
    def notes(self) -> List[str]: ...

@final
class Equilibria:
    """Static equilibria and the springs' region systems, one row each, held as columns."""

    def __new__(
        cls,
        columns: Dict[str, Any],
        schema: List[_Column],
        notes: List[str],
    ) -> Equilibria: ...
    def __reduce__(self) -> Tuple[type, Tuple[Any, ...]]: ...
    def __len__(self) -> int: ...
    def __getitem__(self, name: str, /) -> Any: ...
    def __getattribute__(self, name: str, /) -> Any: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_pandas(self) -> Any: ...
    def to_xarray(self) -> Any: ...
    def _repr_html_(self) -> str: ...
    @property
    def columns(self) -> Dict[str, Any]: ...
    @property
    def schema(self) -> List[_Column]: ...
    @property
    def notes(self) -> List[str]: ...

def flutter(
    case: _CaseLike,
    *,
    sweep_deg: Optional[float] = None,
    lift_slope: Optional[_LiftSlopeLike] = None,
    max_speed: float = 100.0,
    aero: Literal["jones", "theodorsen"] = "jones",
) -> Flutter: ...
def _flutter_timed(case: _CaseLike, repeat: int = 1, *, max_speed: float = 100.0) -> float: ...
def flutter_sweep(
    case: _CaseLike,
    sweep_deg: _ArrayLike,
    lift_slope: Union[None, _LiftSlopeLike, Sequence[_LiftSlopeLike]] = None,
    *,
    max_speed: float = 100.0,
    threads: Optional[int] = None,
    progress: bool = False,
) -> FlutterSweep: ...
def flutter_modes(
    case: _CaseLike,
    max_modes: int = 4,
    *,
    sweep_deg: Optional[float] = None,
    lift_slope: Optional[_LiftSlopeLike] = None,
) -> FlutterModes: ...
def vg(
    case: _CaseLike,
    speeds: _ArrayLike,
    *,
    sweep_deg: Optional[float] = None,
    lift_slope: Optional[_LiftSlopeLike] = None,
) -> Vg: ...
def simulate(
    case: _CaseLike,
    speed_ratio: Optional[float] = None,
    *,
    speed: Optional[float] = None,
    tau_end: float = 1000.0,
    dt: float = 0.05,
    every: int = 1,
    decay_stop: bool = True,
    sweep_deg: Optional[float] = None,
    lift_slope: Optional[_LiftSlopeLike] = None,
    max_rows: int = 10000000,
    max_steps: int = 10000000000,
) -> Simulation: ...
@overload
def lco(
    case: _CaseLike,
    speed_ratio: Optional[float] = None,
    *,
    speed: Optional[float] = None,
    dt: float = 0.05,
    tau_end: float = 10000.0,
    sweep_deg: Optional[float] = None,
    lift_slope: Optional[_LiftSlopeLike] = None,
    max_steps: int = 10000000000,
    lyapunov: bool = False,
    threads: Optional[int] = None,
    progress: bool = False,
) -> Lco: ...
@overload
def lco(
    case: _CaseLike,
    speed_ratio: Union[Sequence[float], npt.NDArray[Any], None] = None,
    *,
    speed: Union[Sequence[float], npt.NDArray[Any], None] = None,
    dt: float = 0.05,
    tau_end: float = 10000.0,
    sweep_deg: Optional[float] = None,
    lift_slope: Optional[_LiftSlopeLike] = None,
    max_steps: int = 10000000000,
    lyapunov: bool = False,
    threads: Optional[int] = None,
    progress: bool = False,
) -> LcoTable: ...
@overload
def harmonic_balance(
    case: _CaseLike,
    speed_ratio: Optional[float] = None,
    harmonics: int = 9,
    all_harmonics: bool = False,
    *,
    speed: Optional[float] = None,
    sweep_deg: Optional[float] = None,
    lift_slope: Optional[_LiftSlopeLike] = None,
    floquet: Optional[Literal["monodromy", "hill"]] = None,
    threads: Optional[int] = None,
    progress: bool = False,
) -> HarmonicBalance: ...
@overload
def harmonic_balance(
    case: _CaseLike,
    speed_ratio: Union[Sequence[float], npt.NDArray[Any], None] = None,
    harmonics: int = 9,
    all_harmonics: bool = False,
    *,
    speed: Union[Sequence[float], npt.NDArray[Any], None] = None,
    sweep_deg: Optional[float] = None,
    lift_slope: Optional[_LiftSlopeLike] = None,
    floquet: Optional[Literal["monodromy", "hill"]] = None,
    threads: Optional[int] = None,
    progress: bool = False,
) -> HarmonicBalanceTable: ...
def branch(
    case: _CaseLike,
    to: float = 3.0,
    harmonics: int = 9,
    all_harmonics: bool = False,
    *,
    stability: bool = True,
    sweep_deg: Optional[float] = None,
    lift_slope: Optional[_LiftSlopeLike] = None,
    floquet: Optional[Literal["monodromy", "hill"]] = None,
    from_: Optional[float] = None,
) -> Branch: ...
def jumps(
    case: _CaseLike,
    to: float = 3.0,
    harmonics: int = 9,
    all_harmonics: bool = False,
    *,
    step: float = 0.01,
    sweep_deg: Optional[float] = None,
    lift_slope: Optional[_LiftSlopeLike] = None,
    floquet: Optional[Literal["monodromy", "hill"]] = None,
) -> Jumps: ...
def bifurcation(
    case: _CaseLike,
    speed_ratios: _ArrayLike,
    direction: _Direction = "up",
    *,
    tau_end: float = 10000.0,
    threads: Optional[int] = None,
    batched: bool = False,
    sweep_deg: Optional[float] = None,
    lift_slope: Optional[_LiftSlopeLike] = None,
    progress: bool = False,
) -> Bifurcation: ...
def grid_sweep(
    case: _CaseLike,
    axes: Union[Mapping[str, _ArrayLike], Sequence[Tuple[str, _ArrayLike]]],
    what: str = "flutter",
    threads: Optional[int] = None,
    *,
    speed_ratio: Optional[float] = None,
) -> Dict[str, Any]: ...
def atlas(
    case: _CaseLike,
    param: Tuple[str, _ArrayLike],
    *,
    speed_ratio: Optional[_ArrayLike] = None,
    speed: Optional[_ArrayLike] = None,
    dt: float = 0.05,
    tau_end: float = 10000.0,
    stability: bool = False,
    threads: Optional[int] = None,
    progress: bool = False,
) -> Atlas: ...
def _atlas_grid(
    param: Tuple[str, _ArrayLike],
    *,
    speed_ratio: Optional[_ArrayLike] = None,
    speed: Optional[_ArrayLike] = None,
    dt: float = 0.05,
    tau_end: float = 10000.0,
    stability: bool = False,
) -> Tuple[str, _FloatArray, Literal["speed_ratio", "speed"], _FloatArray]: ...
def curves(
    case: _CaseLike,
    param: Tuple[str, Tuple[float, float]],
    *,
    harmonics: int = 9,
    to: float = 3.0,
    seeds: int = 5,
    max_points: int = 400,
) -> Curves: ...
def equilibria(
    case: _CaseLike,
    speed_ratio: Optional[float] = None,
    *,
    speed: Optional[float] = None,
    sweep_deg: Optional[float] = None,
    lift_slope: Optional[Union[float, str]] = None,
) -> Equilibria: ...
def _schema() -> Dict[str, List[Tuple[str, str, str, str]]]: ...
def _fields() -> List[Tuple[str, str, str, str, str]]: ...
