"""Two-parameter maps over a case field and speed: the atlas and the bifurcation curves, as
labelled tables (xarray, pandas) built from the operation's record as the core states it."""

from __future__ import annotations

import os
from typing import Any, Dict, Optional, Tuple, Union

import numpy as np

from . import _core, distributed
from ._core import Atlas, Case, Curves

__all__ = ["atlas", "atlas_dataset", "curves", "table_frame"]

CaseLike = Union[Case, str, "os.PathLike[str]"]


def _values(column: Any, kind: str) -> "np.ndarray[Any, Any]":
    """A column as a numpy array: numbers as they are (NaN for null), names as str, optional
    flags as objects (True, False or None)."""
    if kind == "str":
        return np.asarray(column, dtype=str) if len(column) else np.zeros(0, dtype=str)
    if kind in ("str | None", "bool | None"):
        out = np.empty(len(column), dtype=object)
        out[:] = list(column)
        return out
    return np.asarray(column)


def _attrs(unit: str, doc: str) -> Dict[str, str]:
    named = {"long_name": doc, "description": doc}
    return {"units": unit, **named} if unit else named


def atlas_dataset(result: Atlas) -> Any:
    """An atlas result as an ``xarray.Dataset`` over the dims (param keyword, speed axis), the
    param values and speeds as asked for as coordinates and every other column a data variable,
    each with its ``units`` (when it has one) and ``description`` in attrs."""
    import xarray as xr

    n, m = len(np.asarray(result.param_values)), len(np.asarray(result.speeds))
    if len(result) != n * m:
        raise RuntimeError(f"atlas: {len(result)} rows for a grid of {n} x {m} points")
    dims = (result.param, result.speed_axis)
    stated = {name: (unit, kind, doc) for name, unit, kind, doc in result.schema}
    coords = {
        dim: (dim, np.asarray(values, dtype=np.float64), _attrs(stated[dim][0], stated[dim][2]))
        for dim, values in zip(dims, (result.param_values, result.speeds))
    }
    data = {
        name: (dims, _values(result.columns[name], kind).reshape(n, m), _attrs(unit, doc))
        for name, unit, kind, doc in result.schema
        if name not in dims
    }
    return xr.Dataset(data, coords=coords, attrs={"param": result.param, "speed_axis": result.speed_axis})


def table_frame(result: Union[Atlas, Curves]) -> Any:
    """An atlas or curves result as a pandas DataFrame, one row per table row and the record's
    columns in order; ``attrs`` holds the param keyword (for an atlas also its speed axis and
    ``grid``, the param values and speeds asked for) and each column's unit and meaning."""
    import pandas as pd  # type: ignore[import-untyped,unused-ignore]

    frame = pd.DataFrame({name: _values(result.columns[name], kind) for name, _, kind, _ in result.schema})
    frame.attrs["param"] = result.param
    if isinstance(result, Atlas):
        frame.attrs["speed_axis"] = result.speed_axis
        # The grid as asked for (a speed ratio column is NaN where a param value has no flutter
        # point).
        frame.attrs["grid"] = {
            result.param: np.asarray(result.param_values).tolist(),
            result.speed_axis: np.asarray(result.speeds).tolist(),
        }
    frame.attrs["units"] = {name: unit for name, unit, _, _ in result.schema}
    frame.attrs["descriptions"] = {name: doc for name, _, _, doc in result.schema}
    return frame


def _present_atlas(result: Atlas) -> Any:
    try:
        import xarray  # noqa: F401
    except ImportError:
        pass
    else:
        return atlas_dataset(result)
    try:
        import pandas  # type: ignore[import-untyped,unused-ignore] # noqa: F401
    except ImportError:
        return result
    return table_frame(result)


def atlas(
    case: CaseLike,
    param: Tuple[str, Any],
    *,
    speed_ratio: Any = None,
    speed: Any = None,
    dt: float = 0.05,
    tau_end: float = 10000.0,
    stability: bool = False,
    client: Any = None,
    chunk_size: Optional[int] = None,
    threads: Optional[int] = None,
    progress: bool = False,
) -> Any:
    """The atlas: what the motion from the case's initial condition settles into over a grid of
    one case field against speed (``sweptwing atlas``; every point equals :func:`sweptwing.lco`
    at that case and speed bit for bit).

    ``param`` is ``(field, values)``: a numeric case field by keyword or TOML key
    (``"sweep_deg"``, ``"mu"``, ``"springs.gamma_alpha"``, ...) and a 1-D array of its values.
    Give the speeds as ``speed_ratio`` (U/U_L, each relative to the flutter speed of its own param
    value; a value whose case has no flutter point gives kind ``"no-flutter"`` and NaN, nothing
    run) or as ``speed`` (free-stream U*, common to every value). ``dt`` and ``tau_end`` are the
    step and the longest run at each point, in τ. With ``stability``, each periodic point also
    gets its harmonic-balance orbit (all harmonics, H = 9) and Floquet stability (data variables
    ``hb_amplitude_deg``, ``stable``, ``leading_multiplier``).

    With a ``dask.distributed.Client`` as ``client`` the param values are split into chunks
    (``chunk_size`` values each; default four chunks per worker) that run on the workers, each
    on ``threads`` threads (see :func:`sweptwing.distributed.atlas`); the result equals the
    local run exactly. Without one it runs here on ``threads`` threads (None: all cores).

    Returns an ``xarray.Dataset`` with dims (the param keyword, ``"speed_ratio"`` or
    ``"speed"``) when xarray is installed: coordinates the values asked for, data variables the
    other columns (kind, amplitude_deg, mean_deg, plunge_amplitude, frequency_ratio,
    reduced_frequency, period_k, converged, and ``speed`` or ``speed_ratio``), units and
    meanings in their attrs. Else a pandas DataFrame with one row per point (param outer, speed
    inner) when pandas is, else the :class:`sweptwing.Atlas` result object. Releases the GIL;
    Ctrl-C stops it. ``progress=True`` shows a tqdm bar of the points done (a local run only:
    with a ``client``, Dask's dashboard shows the progress).

    Parameters
    ----------
    case : Case, str or os.PathLike
        A ``Case``, a preset name or a TOML file path.
    param : tuple
        ``(field, values)``: a numeric case field and a 1-D array of its values.
    speed_ratio : array_like, optional
        Speed ratios U/U_L (1-D).
    speed : array_like, optional
        Free-stream speeds U* (1-D; instead of ``speed_ratio``).
    dt : float
        RK4 step, τ.
    tau_end : float
        Longest run at each point, τ.
    stability : bool
        Also the harmonic-balance orbit and Floquet stability of each periodic point.
    client : dask.distributed.Client, optional
        Where the chunks run (None: here).
    chunk_size : int, optional
        Param values per chunk.
    threads : int, optional
        Threads of the local pool (or of each chunk's).
    progress : bool
        Show a tqdm progress bar (a local run only; needs ``sweptwing[progress]``).

    Returns
    -------
    xarray.Dataset, pandas.DataFrame or Atlas
        The atlas, as the installed libraries allow.

    Raises
    ------
    ValueError
        For a bad argument (the message names it).
    ImportError
        With ``progress=True`` and no tqdm.
    """
    if progress is not False:
        if progress is not True:
            raise ValueError(f"progress: expected True or False, got {type(progress).__name__} {progress!r}")
        if client is not None:
            raise ValueError("progress: a bar is shown for a local run only (with a client, see Dask's dashboard)")
        return _present_atlas(
            _core.atlas(
                case,
                param,
                speed_ratio=speed_ratio,
                speed=speed,
                dt=dt,
                tau_end=tau_end,
                stability=stability,
                threads=threads,
                progress=True,
            )
        )
    result = distributed.atlas(
        case,
        param,
        client,
        speed_ratio=speed_ratio,
        speed=speed,
        chunk_size=chunk_size,
        threads=threads,
        dt=dt,
        tau_end=tau_end,
        stability=stability,
    )
    return _present_atlas(result)


def curves(
    case: CaseLike,
    param: Tuple[str, Tuple[float, float]],
    *,
    harmonics: int = 9,
    to: float = 3.0,
    seeds: int = 5,
    max_points: int = 400,
) -> Any:
    """Bifurcation curves in a case field and speed: the Hopf curve (the flutter boundary, with
    the first Lyapunov coefficient l₁ and its Bautin points) and the curves of the LCO
    bifurcations (folds, branch points, period doubling, Neimark–Sacker), each continued by
    pseudo-arclength over ``param = (field, (lo, hi))``.

    ``harmonics`` is the highest harmonic H of the LCO curves, ``to`` the highest U/U_L of the
    one-parameter branches that seed them (and of the curves), ``seeds`` the param values
    (evenly spaced, ends included) whose branches seed them, ``max_points`` the most points per
    curve. Returns a pandas DataFrame when pandas is installed (columns curve, curve_id, the
    param keyword, speed_ratio, speed, frequency_ratio, amplitude_deg, mean_deg, lyapunov,
    label; the rows of one curve, grouped by (curve, curve_id), in arclength order), else the
    :class:`sweptwing.Curves` result object. Releases the GIL; Ctrl-C stops it.

    Parameters
    ----------
    case : Case, str or os.PathLike
        A ``Case``, a preset name or a TOML file path.
    param : tuple
        ``(field, (lo, hi))``: a numeric case field and its range.
    harmonics : int
        Highest harmonic H of the LCO curves.
    to : float
        Highest U/U_L of the seeding branches and the curves.
    seeds : int
        Param values whose branches seed the LCO curves.
    max_points : int
        Most points per curve.

    Returns
    -------
    pandas.DataFrame or Curves
        One row per curve point.

    Raises
    ------
    ValueError
        For a bad argument (the message names it).
    """
    result = _core.curves(case, param, harmonics=harmonics, to=to, seeds=seeds, max_points=max_points)
    try:
        import pandas  # type: ignore[import-untyped,unused-ignore] # noqa: F401
    except ImportError:
        return result
    return table_frame(result)
