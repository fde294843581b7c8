"""Parameter-grid sweeps that outgrow one machine, on a Dask cluster.

:func:`sweep` splits the Cartesian product of case-field axes into chunks that are themselves
Cartesian products, runs each chunk's parallel sweep (the Rust core's ``grid_sweep`` on a local
thread pool) on a Dask worker — or in this process when no client is given — and gathers the
rows into one table in grid order. :func:`atlas` splits an atlas's param values the same way.

Example::

    from dask.distributed import Client
    import numpy as np
    import sweptwing as sw

    client = Client("scheduler:8786")
    table = sw.distributed.sweep(
        "eken-kaya-2015",
        {"sweep_deg": np.arange(0, 61), "mu": np.linspace(20, 60, 41)},
        client=client,
    )
"""

from __future__ import annotations

import math
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._core import PRESETS, Case

__all__ = ["atlas", "chunks", "sweep"]

Axis = Tuple[str, "np.ndarray[Any, np.dtype[np.float64]]"]
CaseLike = Union[Case, str, "os.PathLike[str]"]


def _as_case(case: CaseLike) -> Case:
    """A Case from a Case, preset name or TOML path (resolved here, so workers need no file)."""
    if isinstance(case, Case):
        return case
    if isinstance(case, str) and case in PRESETS:
        return Case.preset(case)
    if isinstance(case, (str, os.PathLike)):
        return Case.from_toml(case)
    raise ValueError(
        f"case: expected a sweptwing.Case, a preset name or a TOML file path, got {type(case).__name__}"
    )


def _axes(grid: Mapping[str, Any]) -> List[Axis]:
    if not isinstance(grid, Mapping):
        raise ValueError("grid: expected a mapping of case field names to 1-D arrays")
    axes: List[Axis] = []
    for name, values in grid.items():
        if not isinstance(name, str):
            raise ValueError(f"grid: field names must be str, got {type(name).__name__}")
        try:
            arr = np.asarray(values, dtype=np.float64)
        except (TypeError, ValueError) as e:
            raise ValueError(f"grid[{name!r}]: expected a 1-D array of numbers ({e})") from None
        if arr.ndim > 1:
            raise ValueError(f"grid[{name!r}]: expected a 1-D array, got shape {arr.shape}")
        axes.append((name, np.ascontiguousarray(np.atleast_1d(arr))))
    return axes


def chunks(axes: Sequence[Axis], size: int) -> List[List[Axis]]:
    """Splits the Cartesian product of ``axes`` into sub-products of at most ``size`` points
    (one point at least), whose concatenation in order is the whole product in C order.

    Parameters
    ----------
    axes : sequence of (str, array_like)
        The axes of the product, in order.
    size : int
        The most points per chunk (>= 1).

    Returns
    -------
    list of list of (str, array_like)
        The sub-products, in order.

    Raises
    ------
    ValueError
        For a ``size`` below 1.
    """
    if size < 1:
        raise ValueError(f"chunk_size = {size}: must be >= 1")
    axes = list(axes)
    out: List[List[Axis]] = []

    def count(part: Sequence[Axis]) -> int:
        return math.prod(len(v) for _, v in part)

    def split(prefix: List[Axis], k: int) -> None:
        rest = axes[k:]
        if k == len(axes) or count(rest) <= size:
            out.append(prefix + rest)
            return
        name, values = axes[k]
        inner = count(axes[k + 1 :])
        if inner <= size:
            step = max(1, size // inner)
            for i in range(0, len(values), step):
                out.append(prefix + [(name, values[i : i + step])] + axes[k + 1 :])
        else:
            for i in range(len(values)):
                split(prefix + [(name, values[i : i + 1])], k + 1)

    split([], 0)
    return out


def _run_chunk(
    case: Case, axes: List[Axis], what: str, speed_ratio: Optional[float], threads: Optional[int]
) -> Dict[str, np.ndarray]:
    """One chunk's parallel sweep (runs on a worker)."""
    table = _core.grid_sweep(case, axes, what, threads, speed_ratio=speed_ratio)
    return {k: np.asarray(v) for k, v in table.items()}


def _table(columns: Dict[str, np.ndarray]) -> Any:
    try:
        import pandas as pd  # type: ignore[import-untyped,unused-ignore]
    except ImportError:
        return columns
    return pd.DataFrame(columns)


def sweep(
    case: CaseLike,
    grid: Mapping[str, Any],
    client: Any = None,
    what: str = "flutter",
    *,
    speed_ratio: Optional[float] = None,
    chunk_size: Optional[int] = None,
    threads: Optional[int] = None,
) -> Any:
    """A sweep over the Cartesian product of ``grid`` (field name → 1-D array of values, the
    last field varying fastest: C order), one row per grid point in grid order.

    ``case`` is a :class:`~sweptwing.Case`, a preset name or a TOML file; ``grid`` keys are
    numeric case fields by keyword (``mu``, ``sweep_deg``, ``gamma_alpha``, ...) or TOML key
    (``section.mu``). ``what`` is ``"flutter"`` (the linear flutter point: kind, speed U*,
    speed_normal U_n*, frequency_ratio ω/ω_α, velocity_m_s) or ``"lco"`` (also the time-domain
    LCO at ``speed_ratio`` = U/U_L of each point's own flutter speed: lco_kind, amplitude_deg,
    mean_deg, plunge_amplitude, lco_frequency_ratio, period_k, converged).

    With a ``dask.distributed.Client`` the grid is split into chunks of ``chunk_size`` points
    (default: four chunks per worker) that run on the workers, each on a local pool of
    ``threads`` threads (default: the worker's thread count, so a worker never runs a pool as
    wide as its machine per task). Without a client the chunks run here, in parallel over all
    cores (or ``threads``).

    Returns a pandas DataFrame when pandas is installed, else a dict of numpy arrays.

    Parameters
    ----------
    case : Case, str or os.PathLike
        A ``Case``, a preset name or a TOML file path.
    grid : mapping of str to array_like
        Numeric case field → its values.
    client : dask.distributed.Client, optional
        Where the chunks run (None: here).
    what : {"flutter", "lco"}
        The quantity of each point.
    speed_ratio : float, optional
        U/U_L of the LCO of each point (``what="lco"``).
    chunk_size : int, optional
        Points per chunk.
    threads : int, optional
        Threads of each chunk's pool.

    Returns
    -------
    pandas.DataFrame or dict
        One row per grid point.

    Raises
    ------
    ValueError
        For an unknown field or a bad argument.
    """
    case = _as_case(case)
    axes = _axes(grid)
    # Field names, ``what`` and ``speed_ratio`` are checked here, before anything is sent.
    _core.grid_sweep(case, [(n, v[:0]) for n, v in axes], what, 1, speed_ratio=speed_ratio)
    if chunk_size is not None and chunk_size < 1:
        raise ValueError(f"chunk_size = {chunk_size}: must be >= 1")
    total = math.prod(len(v) for _, v in axes)
    if client is None:
        size = max(total, 1) if chunk_size is None else chunk_size
        parts = [_run_chunk(case, c, what, speed_ratio, threads) for c in chunks(axes, size)]
    else:
        nthreads = dict(client.nthreads())
        workers = max(len(nthreads), 1)
        if threads is None:
            threads = max(1, min(nthreads.values())) if nthreads else 1
        size = max(1, math.ceil(total / (4 * workers))) if chunk_size is None else chunk_size
        futures = [
            client.submit(_run_chunk, case, c, what, speed_ratio, threads, pure=False)
            for c in chunks(axes, size)
        ]
        try:
            parts = client.gather(futures)
        except BaseException:
            client.cancel(futures)
            raise
    if not parts:
        parts = [_run_chunk(case, [(n, v[:0]) for n, v in axes], what, speed_ratio, 1)]
    columns = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    return _table(columns)


def _run_atlas_chunk(
    case: Case, param: Axis, speeds: Dict[str, Any], options: Dict[str, Any], threads: Optional[int]
) -> _core.Atlas:
    """One chunk of param values of an atlas (runs on a worker)."""
    return _core.atlas(case, param, **speeds, **options, threads=threads)


def _concat_atlas(parts: Sequence[_core.Atlas]) -> _core.Atlas:
    """The atlas of consecutive chunks of param values: their rows one after the other."""
    first = parts[0]
    columns: Dict[str, Any] = {}
    for name, _, _, _ in first.schema:
        cols = [p.columns[name] for p in parts]
        columns[name] = sum(cols, []) if isinstance(cols[0], list) else np.concatenate(cols)
    values = np.concatenate([np.asarray(p.param_values) for p in parts])
    return _core.Atlas(first.param, first.speed_axis, values, first.speeds, columns, first.schema)


def atlas(
    case: CaseLike,
    param: Tuple[str, Any],
    client: Any = None,
    *,
    speed_ratio: Any = None,
    speed: Any = None,
    chunk_size: Optional[int] = None,
    threads: Optional[int] = None,
    **options: Any,
) -> _core.Atlas:
    """An atlas (:func:`sweptwing._core.atlas`, the arguments as there) with its param values
    split into chunks that run on the workers of ``client``, a ``dask.distributed.Client``:
    ``chunk_size`` param values per chunk (default: four chunks per worker), each chunk on a
    local pool of ``threads`` threads (default: the worker's thread count). Every grid point is
    computed independently, so the rows, concatenated in order, equal the local run's exactly.
    Without a client the atlas runs here. ``options`` are the run settings (``dt``,
    ``tau_end``, ``stability``), passed on unchanged. Returns the result object, :class:`sweptwing.Atlas`.

    Parameters
    ----------
    case : Case, str or os.PathLike
        A ``Case``, a preset name or a TOML file path.
    param : tuple
        ``(field, values)``: a numeric case field and a 1-D array of its values.
    client : dask.distributed.Client, optional
        Where the chunks run (None: here).
    speed_ratio : array_like, optional
        Speed ratios U/U_L.
    speed : array_like, optional
        Free-stream speeds U* (instead of ``speed_ratio``).
    chunk_size : int, optional
        Param values per chunk.
    threads : int, optional
        Threads of each chunk's pool.
    **options
        ``dt``, ``tau_end``, ``stability``, as for :func:`sweptwing.atlas`.

    Returns
    -------
    Atlas
        One row per grid point.

    Raises
    ------
    ValueError
        For a bad argument.
    """
    case = _as_case(case)
    # Every argument checked here, before anything is sent.
    keyword, values, axis, speeds = _core._atlas_grid(param, speed_ratio=speed_ratio, speed=speed, **options)
    if chunk_size is not None and (isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1):
        raise ValueError(f"chunk_size = {chunk_size!r}: must be an integer >= 1")
    on_axis: Dict[str, Any] = {axis: speeds}
    if client is None:
        return _run_atlas_chunk(case, (keyword, values), on_axis, options, threads)
    nthreads = dict(client.nthreads())
    workers = max(len(nthreads), 1)
    if threads is None:
        threads = max(1, min(nthreads.values())) if nthreads else 1
    size = max(1, math.ceil(len(values) / (4 * workers))) if chunk_size is None else chunk_size
    futures = [
        client.submit(_run_atlas_chunk, case, c[0], on_axis, options, threads, pure=False)
        for c in chunks([(keyword, values)], size)
    ]
    try:
        parts = client.gather(futures)
    except BaseException:
        client.cancel(futures)
        raise
    return _concat_atlas(parts)
