"""Plotting helpers (matplotlib, an optional dependency: ``pip install sweptwing[plot]``).

Each function draws one result on ``ax`` (a new figure's axes when None) and returns the Axes:

- :func:`vg` and :func:`vf`: damping (or growth rate) and frequency of every structural root
  against speed, from :func:`sweptwing.vg` (the aerodynamic lag roots with
  ``show_lag_roots=True``; :func:`structural_roots` tells them apart);
- :func:`flutter_sweep`: flutter speed against sweep angle, from :func:`sweptwing.flutter_sweep`;
- :func:`bifurcation`: Poincaré points against speed ratio, from :func:`sweptwing.bifurcation`;
- :func:`branch`: an LCO branch, stable parts solid and unstable parts dashed, bifurcations
  marked, from :func:`sweptwing.branch`;
- :func:`phase_portrait`: θ′ against θ (or any two states) of a :func:`sweptwing.simulate` run
  or a :func:`sweptwing.harmonic_balance` orbit;
- :func:`atlas`: a heat map of one quantity of :func:`sweptwing.atlas` over the param and the
  speed, with the bifurcation curves of :func:`sweptwing.curves` drawn over it.
"""

from __future__ import annotations

from typing import Any, List, Optional, Tuple, Union

import numpy as np

from ._core import MAX_VALID_PITCH_DEG, Atlas, Bifurcation, Branch, Curves, FlutterSweep, HarmonicBalance, Simulation, Vg

__all__ = ["atlas", "bifurcation", "branch", "flutter_sweep", "phase_portrait", "structural_roots", "vf", "vg"]

STATES = ("xi", "xi_rate", "theta", "theta_rate", "w1", "w2", "w3", "w4")
_STATE_LABELS = {
    "xi": "ξ = h/b",
    "xi_rate": "ξ′",
    "theta": "θ",
    "theta_rate": "θ′",
    "w1": "w1",
    "w2": "w2",
    "w3": "w3",
    "w4": "w4",
}
_SPEED = "U* = U/(b ω_α)"
#: The legend entry of the region (or cells) beyond the model's validity, MAX_VALID_PITCH_DEG.
OUTSIDE_VALIDITY = "outside model validity"
_VEIL = {"color": "0.6", "alpha": 0.2, "lw": 0}


def _shade_outside_validity(ax: Any, both_signs: bool = False) -> None:
    """Shades the pitch range beyond MAX_VALID_PITCH_DEG (above it, and below minus it with
    ``both_signs``) lightly, behind the data, with one legend entry; the axis limits are kept."""
    lo, hi = ax.get_ylim()
    label: Optional[str] = OUTSIDE_VALIDITY
    if hi > MAX_VALID_PITCH_DEG:
        ax.axhspan(MAX_VALID_PITCH_DEG, hi, zorder=0, label=label, **_VEIL)
        label = None
    if both_signs and lo < -MAX_VALID_PITCH_DEG:
        ax.axhspan(lo, -MAX_VALID_PITCH_DEG, zorder=0, label=label, **_VEIL)
    ax.set_ylim(lo, hi)


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("sweptwing.plot needs matplotlib: pip install matplotlib") from e
    _, ax = plt.subplots()
    return ax


def structural_roots(result: Vg) -> "np.ndarray[Any, Any]":
    """Which tracked roots of a V-g result are structural (plunge and pitch modes) rather than
    aerodynamic lag roots.

    The state has four components per coordinate (deflection, rate and two Wagner lag states),
    so half of the 4(N + M) roots are structural: the complex pairs of the modes' oscillations.
    The lag roots stay on the real axis near −ε₁, −ε₂ (per unit τ), moving little with speed.
    The structural roots are taken as the half of the branches with the largest frequency
    |ω/ω_α| anywhere in the speed range (a mode that turns real past divergence still has its
    frequency at the lower speeds).

    Parameters
    ----------
    result : Vg
        The roots against speed, from :func:`sweptwing.vg`.

    Returns
    -------
    numpy.ndarray
        One bool per root (column of ``result.real``): True for a structural root.
    """
    f = np.abs(np.asarray(result.frequency_ratio))
    r = f.shape[1]
    peak = np.nanmax(f, axis=0) if f.shape[0] else np.zeros(r)
    out = np.zeros(r, dtype=bool)
    out[np.argsort(-peak, kind="stable")[: r // 2]] = True
    return out


def vg(
    result: Vg, ax: Any = None, *, quantity: str = "damping_ratio", show_lag_roots: bool = False, **style: Any
) -> Any:
    """V-g diagram: damping (or growth rate) of every tracked root against free-stream speed.

    A root crossing zero upward is flutter. The aerodynamic lag roots (see
    :func:`structural_roots`) are hidden unless ``show_lag_roots``.

    Parameters
    ----------
    result : Vg
        The roots against speed, from :func:`sweptwing.vg`.
    ax : matplotlib.axes.Axes, optional
        The axes to draw on (None: a new figure's).
    quantity : {"damping_ratio", "growth_rate", "real"}
        Damping ratio ζ, growth rate σ/ω_α or Re λ per unit τ.
    show_lag_roots : bool
        Also draw the aerodynamic lag roots (dotted, grey).
    **style
        Line properties for ``Axes.plot``.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    ValueError
        For an unknown ``quantity`` or a ``show_lag_roots`` that is not a bool.
    """
    if quantity not in ("damping_ratio", "growth_rate", "real"):
        raise ValueError(f"quantity = {quantity!r}: must be 'damping_ratio', 'growth_rate' or 'real'")
    _check_flag("show_lag_roots", show_lag_roots)
    ax = _axes(ax)
    y = np.asarray(getattr(result, quantity))
    structural = structural_roots(result)
    for k in range(y.shape[1]):
        if structural[k]:
            ax.plot(result.speed, y[:, k], label=f"root {k}", **style)
        elif show_lag_roots:
            ax.plot(result.speed, y[:, k], label=f"root {k} (lag)", **{"color": "0.6", "ls": ":", **style})
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set_xlabel(_SPEED)
    ax.set_ylabel({"damping_ratio": "damping ratio ζ", "growth_rate": "growth rate σ/ω_α", "real": "Re λ"}[quantity])
    return ax


def vf(result: Vg, ax: Any = None, *, show_lag_roots: bool = False, **style: Any) -> Any:
    """V-f diagram: the frequency ω/ω_α of every tracked root against free-stream speed U*.

    Only the positive-frequency member of each pair is drawn. The aerodynamic lag roots (see
    :func:`structural_roots`; their frequency is zero) are hidden unless ``show_lag_roots``.

    Parameters
    ----------
    result : Vg
        The roots against speed, from :func:`sweptwing.vg`.
    ax : matplotlib.axes.Axes, optional
        The axes to draw on (None: a new figure's).
    show_lag_roots : bool
        Also draw the aerodynamic lag roots (dotted, grey).
    **style
        Line properties for ``Axes.plot``.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    ValueError
        For a ``show_lag_roots`` that is not a bool.
    """
    _check_flag("show_lag_roots", show_lag_roots)
    ax = _axes(ax)
    f = np.asarray(result.frequency_ratio)
    structural = structural_roots(result)
    for k in range(f.shape[1]):
        if structural[k]:
            if np.all(f[:, k] >= 0.0) and np.any(f[:, k] > 0.0):
                ax.plot(result.speed, f[:, k], label=f"root {k}", **style)
        elif show_lag_roots:
            ax.plot(result.speed, f[:, k], label=f"root {k} (lag)", **{"color": "0.6", "ls": ":", **style})
    ax.set_xlabel(_SPEED)
    ax.set_ylabel("frequency ratio ω/ω_α")
    return ax


def _check_flag(name: str, value: Any) -> None:
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name}: expected True or False, got {type(value).__name__} {value!r}")


def flutter_sweep(result: FlutterSweep, ax: Any = None, *, y: str = "speed", **style: Any) -> Any:
    """Flutter speed against sweep angle Λ, one line per lift-slope model (paper Fig. 2).
    ``y`` is ``"speed"`` (U*), ``"speed_normal"`` (U_n*), ``"velocity_m_s"`` or
    ``"frequency_ratio"``.

    Parameters
    ----------
    result : FlutterSweep
        From :func:`sweptwing.flutter_sweep`.
    ax : matplotlib.axes.Axes, optional
        The axes to draw on (None: a new figure's).
    y : {"speed", "speed_normal", "velocity_m_s", "frequency_ratio"}
        The quantity drawn.
    **style
        Properties for the matplotlib call.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    ValueError
        For an unknown ``y``.
    """
    if y not in ("speed", "speed_normal", "velocity_m_s", "frequency_ratio"):
        raise ValueError(f"y = {y!r}: must be 'speed', 'speed_normal', 'velocity_m_s' or 'frequency_ratio'")
    ax = _axes(ax)
    models = np.asarray(result.lift_slope)
    sweep = np.asarray(result.sweep_deg)
    values = np.asarray(getattr(result, y))
    names = {"2pi": "C_Lα = 2π", "3d": "3-D C_Lα"}
    for m in dict.fromkeys(models.tolist()):
        sel = models == m
        ax.plot(sweep[sel], values[sel], label=names.get(m, f"C_Lα = {m}"), **style)
    ax.set_xlabel("sweep angle Λ (deg)")
    ax.set_ylabel({"speed": f"flutter speed {_SPEED}", "speed_normal": "U_n* = U* cos Λ",
                   "velocity_m_s": "flutter speed (m/s)", "frequency_ratio": "ω/ω_α"}[y])
    ax.legend()
    return ax


def bifurcation(result: Bifurcation, ax: Any = None, **style: Any) -> Any:
    """Bifurcation diagram: the Poincaré points θ_max (deg) against U/U_L, one colour per sweep
    direction (paper Fig. 5a).

    Parameters
    ----------
    result : Bifurcation
        From :func:`sweptwing.bifurcation`.
    ax : matplotlib.axes.Axes, optional
        The axes to draw on (None: a new figure's).
    **style
        Properties for the matplotlib call.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _axes(ax)
    direction = np.asarray(result.direction)
    x = np.asarray(result.speed_ratio)
    a = np.asarray(result.alpha_deg)
    kw = {"s": 6, **style}
    for d in dict.fromkeys(direction.tolist()):
        sel = direction == d
        ax.scatter(x[sel], a[sel], label=d, **kw)
    ax.set_xlabel("speed ratio U/U_L")
    ax.set_ylabel("pitch maxima θ_max (deg)")
    _shade_outside_validity(ax, both_signs=True)
    if len(set(direction.tolist())) > 1 or not all(np.asarray(result.valid)):
        ax.legend()
    return ax


def _runs(stable: List[Optional[bool]]) -> List[Tuple[int, int, Optional[bool]]]:
    """Maximal runs [i, j] (inclusive, overlapping by one point) of equal stability."""
    runs: List[Tuple[int, int, Optional[bool]]] = []
    i = 0
    n = len(stable)
    while i < n:
        j = i
        while j + 1 < n and stable[j + 1] == stable[i]:
            j += 1
        runs.append((max(i - 1, 0) if runs else i, j, stable[i]))
        i = j + 1
    return runs


def branch(result: Branch, ax: Any = None, *, y: str = "amplitude_deg", color: Any = "C0", **style: Any) -> Any:
    """An LCO branch against U/U_L: stable parts solid, unstable parts dashed (unknown
    stability dotted), bifurcations marked and labelled. ``y`` is any array column
    (``"amplitude_deg"``, ``"mean_deg"``, ``"plunge_amplitude"``, ``"frequency_ratio"``).

    Parameters
    ----------
    result : Branch
        From :func:`sweptwing.branch`.
    ax : matplotlib.axes.Axes, optional
        The axes to draw on (None: a new figure's).
    y : str
        The column drawn against U/U_L.
    color : matplotlib color
        The colour of the branch.
    **style
        Properties for the matplotlib call.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _axes(ax)
    x = np.asarray(result.speed_ratio)
    values = np.asarray(getattr(result, y))
    stable = list(result.stable)
    for i, j, s in _runs(stable):
        ls = "-" if s else ("--" if s is False else ":")
        ax.plot(x[i : j + 1], values[i : j + 1], ls=ls, color=color, **style)
    ax.plot([], [], "-", color=color, label="stable")
    ax.plot([], [], "--", color=color, label="unstable")
    if y == "amplitude_deg":
        _shade_outside_validity(ax)
    # Labels of nearby bifurcations (a fold next to a Neimark–Sacker point) are stacked instead
    # of drawn over each other, each on a light box so that it reads over the diagram's points.
    span = (float(np.ptp(x)) or 1.0, float(np.nanmax(values) - np.nanmin(values)) or 1.0) if len(x) else (1.0, 1.0)
    placed: List[Tuple[float, float]] = []
    for k, label in enumerate(result.label):
        if label is not None:
            ax.plot(x[k], values[k], "o", color="k", ms=4, zorder=5)
            here = (float(x[k]) / span[0], float(values[k]) / span[1])
            near = sum(abs(here[0] - p[0]) < 0.12 and abs(here[1] - p[1]) < 0.08 for p in placed)
            placed.append(here)
            ax.annotate(label, (x[k], values[k]), textcoords="offset points", xytext=(8, 6 + 13 * near),
                        fontsize=8, zorder=4, va="bottom",
                        bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.85},
                        arrowprops={"arrowstyle": "-", "lw": 0.5, "color": "0.3", "shrinkA": 0, "shrinkB": 2})
    ax.set_xlabel("speed ratio U/U_L")
    ax.set_ylabel({"amplitude_deg": "LCO pitch amplitude (deg)", "mean_deg": "mean pitch (deg)",
                   "plunge_amplitude": "plunge amplitude ξ", "frequency_ratio": "ω/ω_α"}.get(y, y))
    ax.legend()
    return ax


PhaseSource = Union[Simulation, HarmonicBalance, Tuple[Any, Any]]


def phase_portrait(
    result: PhaseSource,
    ax: Any = None,
    *,
    x: str = "theta",
    y: str = "theta_rate",
    skip_tau: float = 0.0,
    degrees: bool = True,
    **style: Any,
) -> Any:
    """Phase portrait: state ``y`` against state ``x`` (names as in ``sweptwing.STATE_NAMES``;
    θ and θ′ in degrees when ``degrees``). ``result`` is a :func:`sweptwing.simulate` run (the
    first ``skip_tau`` of reduced time dropped, to hide the transient), a
    :func:`sweptwing.harmonic_balance` solution (its orbit), or a ``(tau, states)`` pair.

    Parameters
    ----------
    result : Simulation, HarmonicBalance or tuple
        A run, an orbit, or ``(tau, states)``.
    ax : matplotlib.axes.Axes, optional
        The axes to draw on (None: a new figure's).
    x : str
        The state on the horizontal axis.
    y : str
        The state on the vertical axis.
    skip_tau : float
        Reduced time dropped from the start of a run, τ.
    degrees : bool
        θ and θ′ in degrees.
    **style
        Properties for the matplotlib call.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    ValueError
        For an unknown state name or a bad ``result``.
    """
    for name in (x, y):
        if name not in STATES:
            raise ValueError(f"{name!r} is not a state: give one of {', '.join(STATES)}")
    if isinstance(result, HarmonicBalance):
        tau, states = result.orbit(512)
    elif isinstance(result, Simulation):
        tau, states = result.tau, result.states
    else:
        tau, states = result
    tau = np.asarray(tau)
    states = np.asarray(states)
    keep = tau >= tau[0] + skip_tau if len(tau) else slice(None)
    ax = _axes(ax)

    def column(name: str) -> Any:
        v = states[keep, STATES.index(name)]
        return np.degrees(v) if degrees and name in ("theta", "theta_rate") else v

    ax.plot(column(x), column(y), **{"lw": 0.8, **style})
    unit = " (deg)" if degrees else ""
    ax.set_xlabel(_STATE_LABELS[x] + (unit if x in ("theta", "theta_rate") else ""))
    ax.set_ylabel(_STATE_LABELS[y] + (unit if y in ("theta", "theta_rate") else ""))
    return ax


_AXIS_LABELS = {"speed_ratio": "speed ratio U/U_L", "speed": _SPEED}
#: The colour of each curve kind over an atlas.
CURVE_COLORS = {
    "hopf": "k",
    "fold": "C3",
    "branch-point": "C2",
    "period-doubling": "C1",
    "neimark-sacker": "C4",
}


def _label(name: str, unit: str) -> str:
    base = _AXIS_LABELS.get(name, name)
    return f"{base} ({unit})" if unit and unit != "U*" else base


def _atlas_grid(data: Any, var: str) -> Tuple[str, Any, str, Any, Any, str, str]:
    """(param, param values, speed axis, speeds, values of ``var`` shaped (param, speed), the
    unit of ``var``, the unit of the param) from an atlas Dataset, DataFrame or result."""
    if isinstance(data, Atlas):
        stated = {name: (unit, kind) for name, unit, kind, _ in data.schema}
        if var not in stated or var in (data.param, data.speed_axis):
            raise ValueError(f"var = {var!r}: not a data column of the atlas (give one of "
                             f"{', '.join(n for n in stated if n not in (data.param, data.speed_axis))})")
        x, y = np.asarray(data.param_values), np.asarray(data.speeds)
        z = np.asarray(data.columns[var], dtype=object if stated[var][1].startswith(("str", "bool |")) else None)
        return data.param, x, data.speed_axis, y, z.reshape(len(x), len(y)), stated[var][0], stated[data.param][0]
    attrs = getattr(data, "attrs", {})
    param, axis = attrs.get("param"), attrs.get("speed_axis")
    if param is None or axis is None:
        raise ValueError("data: expected the Dataset or DataFrame that sweptwing.atlas returns (or a sweptwing.Atlas)")
    if hasattr(data, "data_vars"):  # an xarray Dataset
        if var not in data.data_vars:
            raise ValueError(f"var = {var!r}: not a data variable of the atlas (give one of {', '.join(data.data_vars)})")
        v = data[var].transpose(param, axis)
        return (param, np.asarray(data[param]), axis, np.asarray(data[axis]), np.asarray(v.values),
                v.attrs.get("units", ""), data[param].attrs.get("units", ""))
    # A pandas DataFrame, one row per point in grid order (param outer, speed inner).
    if var not in data.columns or var in (param, axis):
        raise ValueError(f"var = {var!r}: not a data column of the atlas")
    grid = attrs.get("grid", {})
    x = np.asarray(grid.get(param, list(dict.fromkeys(data[param].tolist()))), dtype=float)
    y = np.asarray(grid.get(axis, np.asarray(data[axis])[: len(data) // max(len(x), 1)]), dtype=float)
    units = attrs.get("units", {})
    return (param, x, axis, y, np.asarray(data[var]).reshape(len(x), len(y)), units.get(var, ""),
            units.get(param, ""))


def _veil_outside_validity(ax: Any, data: Any, x: Any, y: Any) -> None:
    """Lightens the atlas cells whose orbit lies outside the model's validity (``valid`` false),
    with one legend entry; nothing for data without the column."""
    try:
        valid = _atlas_grid(data, "valid")[4]
    except (ValueError, KeyError):
        return
    outside = np.array([[v is False or v is np.False_ for v in row] for row in valid.tolist()], dtype=bool)
    if not outside.any():
        return
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    veil = np.ma.masked_array(np.ones(outside.shape), mask=~outside)
    ax.pcolormesh(x, y, veil.T, shading="nearest", cmap=ListedColormap(["white"]), alpha=0.55, vmin=0, vmax=1)
    ax.add_artist(ax.legend(handles=[Patch(facecolor="white", edgecolor="0.5", label=OUTSIDE_VALIDITY)],
                            loc="upper left", fontsize="small"))


def _curve_groups(curves: Any) -> List[Tuple[str, Any]]:
    """The curves of a :func:`sweptwing.curves` DataFrame (or result) as (kind, columns) in
    order of appearance, one per (curve, curve_id)."""
    columns = curves.columns if isinstance(curves, Curves) else curves
    kinds = list(columns["curve"])
    ids = np.asarray(columns["curve_id"])
    out: List[Tuple[str, Any]] = []
    for key in dict.fromkeys(zip(kinds, ids.tolist())):
        sel = np.array([k == key[0] for k in kinds], dtype=bool) & (ids == key[1])
        out.append((key[0], sel))
    return out


def atlas(data: Any, var: str = "mean_deg", curves: Any = None, ax: Any = None, *, cmap: Any = None,
          **style: Any) -> Any:
    """A heat map of ``var`` (a data variable of :func:`sweptwing.atlas`: ``"mean_deg"``,
    ``"amplitude_deg"``, ``"frequency_ratio"``, ``"kind"``, ...) over the param (x) and the
    speed axis (y), with a colour bar labelled with its unit; names (``"kind"``) get one colour
    each, labelled on the bar. ``data`` is the Dataset (or DataFrame) :func:`sweptwing.atlas`
    returns, or its :class:`sweptwing.Atlas` result. With ``curves``, the DataFrame of
    :func:`sweptwing.curves` over the same param, each curve (one per curve, curve_id) is drawn
    over the map as a line against the same speed axis, with a legend by kind. ``style`` goes
    to ``pcolormesh``.

    Parameters
    ----------
    data : xarray.Dataset, pandas.DataFrame or Atlas
        The atlas of :func:`sweptwing.atlas`.
    var : str
        The data variable drawn.
    curves : pandas.DataFrame or Curves, optional
        The bifurcation curves of :func:`sweptwing.curves` over the same param.
    ax : matplotlib.axes.Axes, optional
        The axes to draw on (None: a new figure's).
    cmap : str or matplotlib colormap, optional
        The colour map.
    **style
        Properties for the matplotlib call.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    ValueError
        For an unknown ``var`` or curves over another param.
    """
    param, x, axis, y, z, unit, param_unit = _atlas_grid(data, var)
    ax = _axes(ax)
    categories: Optional[List[str]] = None
    if z.dtype.kind in "OUSb":
        values = ["-" if v is None else str(v) for v in z.ravel().tolist()]
        categories = sorted(set(values))
        z = np.asarray([categories.index(v) for v in values], dtype=float).reshape(z.shape)
    else:
        z = z.astype(float)
    kw = {"shading": "nearest", **style}
    if categories is not None:
        from matplotlib import colormaps
        from matplotlib.colors import BoundaryNorm, ListedColormap

        base = colormaps[cmap or "tab10"]
        kw["cmap"] = ListedColormap([base(i % base.N) for i in range(len(categories))])
        kw["norm"] = BoundaryNorm(np.arange(len(categories) + 1) - 0.5, len(categories))
    elif cmap is not None:
        kw["cmap"] = cmap
    mesh = ax.pcolormesh(x, y, z.T, **kw)
    bar = ax.figure.colorbar(mesh, ax=ax)
    if categories is not None:
        bar.set_ticks(np.arange(len(categories)))
        bar.set_ticklabels(categories)
    bar.set_label(_label(var, unit))
    _veil_outside_validity(ax, data, x, y)
    if curves is not None:
        columns = curves.columns if isinstance(curves, Curves) else curves
        if param not in columns or axis not in columns:
            raise ValueError(f"curves: expected the curves of sweptwing.curves over {param!r} (columns {param!r} "
                             f"and {axis!r})")
        cx, cy = np.asarray(columns[param], dtype=float), np.asarray(columns[axis], dtype=float)
        seen = set()
        for kind, sel in _curve_groups(curves):
            label = None if kind in seen else kind
            seen.add(kind)
            ax.plot(cx[sel], cy[sel], "-", color=CURVE_COLORS.get(kind, "w"), lw=1.5, label=label)
        if seen:
            ax.legend(title="curves")
    ax.set_xlabel(_label(param, param_unit))
    ax.set_ylabel(_label(axis, ""))
    return ax
