"""sweptwing: nonlinear aeroelastic analysis of swept wings.

Linear flutter boundaries and limit-cycle oscillations (LCO) of a two-degree-of-freedom
(plunge ξ = h/b, pitch θ) swept cantilever wing with nonlinear springs (cubic, fifth-order
polynomial, or piecewise-linear: freeplay, bilinear, preload) in Wagner unsteady aerodynamics,
after Eken & Kaya (2015), on a compiled Rust core.

Quick start::

    import numpy as np
    import sweptwing as sw

    case = sw.Case.preset("eken-kaya-2015").replace(sweep_deg=30.0)
    f = sw.flutter(case)                # f.speed = U* = U/(b ω_α), f.velocity_m_s in m/s
    b = sw.bifurcation("lee-1997", np.linspace(0.9, 2.0, 40))
    sw.plot.bifurcation(b)              # needs matplotlib

Units and symbols: speeds are nondimensional, U* = U/(b ω_α) free-stream and U_n* = U* cos Λ
normal to the elastic axis; a *speed ratio* is U/U_L, relative to the case's linear flutter
speed; time is reduced time τ = U_n t/b; angles are in degrees where the name ends in ``_deg``
and in radians in state vectors [ξ, ξ′, θ, θ′, w1, w2, w3, w4]; frequencies are ω/ω_α.

Every function takes a case as a :class:`Case`, a preset name (``"eken-kaya-2015"``,
``"lee-1997"``, ``"lee-1997-freeplay"``, ``"goland"``, ``"hale-patil-2001"``) or a TOML file path, plus the overrides ``sweep_deg=`` and ``lift_slope=``.
Results are small objects whose attribute names are the CLI's JSON keys, with ``to_dict()``;
arrays are numpy. Bad input raises ``ValueError`` naming the field; a computation that cannot
finish raises ``RuntimeError``. Long computations release the GIL and stop on Ctrl-C.

Maps over a case field and speed: :func:`atlas` (the settled motion on a grid, an xarray
Dataset) and :func:`curves` (the bifurcation curves, a pandas DataFrame), drawn together by
:func:`sweptwing.plot.atlas`. Springs with gaps: :func:`equilibria` (static equilibria, a
continuum across a freeplay gap, and the linear stability of each region's system).

Submodules: :mod:`sweptwing.plot` (matplotlib helpers) and :mod:`sweptwing.distributed`
(grid sweeps and atlases on a Dask cluster).
"""

from ._core import (
    MAX_VALID_PITCH_DEG,
    PRESETS,
    Atlas,
    Bifurcation,
    Branch,
    Case,
    Curves,
    Equilibria,
    Flutter,
    FlutterModes,
    FlutterSweep,
    HarmonicBalance,
    HarmonicBalanceTable,
    Jumps,
    Lco,
    LcoTable,
    Simulation,
    Vg,
    __version__,
    bifurcation,
    branch,
    equilibria,
    flutter,
    flutter_modes,
    flutter_sweep,
    harmonic_balance,
    jumps,
    lco,
    simulate,
    vg,
)
from . import distributed, plot
from ._maps import atlas, curves

#: Names of the eight states, the columns of ``Simulation.states``.
STATE_NAMES = ("xi", "xi_rate", "theta", "theta_rate", "w1", "w2", "w3", "w4")

__all__ = [
    "MAX_VALID_PITCH_DEG",
    "PRESETS",
    "STATE_NAMES",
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
    "Simulation",
    "Vg",
    "__version__",
    "atlas",
    "bifurcation",
    "branch",
    "curves",
    "distributed",
    "equilibria",
    "flutter",
    "flutter_modes",
    "flutter_sweep",
    "harmonic_balance",
    "jumps",
    "lco",
    "plot",
    "simulate",
    "vg",
]
