"""The tabular results as pandas DataFrames, xarray Datasets and notebook HTML.

Every result with rows (``FlutterSweep``, ``FlutterModes``, ``Vg``, ``Simulation``, ``Branch``,
``Jumps``, ``Bifurcation``, ``Atlas``, ``Curves``, ``Equilibria``, ``LcoTable``,
``HarmonicBalanceTable``) has ``to_pandas()``, ``to_xarray()`` and ``_repr_html_()``, which call
the functions here. The units and meanings of the columns come from one place, the column
schema of the core's operations (``Atlas.schema`` and the like, or ``sweptwing._core._schema()``
for the classes whose columns are fixed); nothing here restates a unit. pandas and xarray are
imported only when asked for.
"""

from __future__ import annotations

import html
import math
from typing import Any, Dict, List, Tuple

import numpy as np

from . import _core

__all__ = ["repr_html", "to_pandas", "to_xarray"]

#: Rows shown by ``_repr_html_`` (the leading ones; the count of the rest follows).
HTML_ROWS = 10

Schema = List[Tuple[str, str, str, str]]


def _schema(result: Any) -> Schema:
    """The column statement ``(name, unit, kind, meaning)`` of a result, in table order."""
    stated = getattr(result, "schema", None)
    if isinstance(stated, list):
        return [tuple(c) for c in stated]  # type: ignore[misc]
    name = type(result).__name__
    # A table of point records has the columns of its row class.
    row = {"LcoTable": "Lco", "HarmonicBalanceTable": "HarmonicBalance"}.get(name, name)
    return [tuple(c) for c in _core._schema()[row]]  # type: ignore[misc]


def _array(values: Any, kind: str) -> "np.ndarray[Any, Any]":
    """One column as a numpy array: numbers with NaN for null, names as str, optional flags and
    optional names as objects (with None)."""
    if kind == "float | None":
        return np.array([math.nan if v is None else v for v in values], dtype=np.float64)
    if kind in ("str | None", "bool | None"):
        out = np.empty(len(values), dtype=object)
        out[:] = list(values)
        return out
    if kind == "str":
        return np.asarray(values, dtype=str) if len(values) else np.zeros(0, dtype=str)
    return np.asarray(values)


def _columns(result: Any) -> Tuple[Dict[str, "np.ndarray[Any, Any]"], Schema]:
    """The columns of a result by name as numpy arrays, and the statement of each."""
    schema = _schema(result)
    held = getattr(result, "columns", None)
    data = held if isinstance(held, dict) else result.to_dict()
    kinds = {name: kind for name, _, kind, _ in schema}
    columns = {name: _array(data[name], kinds[name]) for name, _, _, _ in schema if name in data}
    return columns, [c for c in schema if c[0] in columns]


def _missing(library: str, extra: str) -> ImportError:
    return ImportError(f"this needs {library}: pip install 'sweptwing[{extra}]' (or pip install {library})")


def to_pandas(result: Any) -> Any:
    """A tabular result as a ``pandas.DataFrame``.

    Parameters
    ----------
    result : object
        A result with rows (``FlutterSweep``, ``Vg``, ``LcoTable``, ``Atlas``, ...).

    Returns
    -------
    pandas.DataFrame
        One row per table row, the columns of the record in order; ``attrs["units"]`` and
        ``attrs["descriptions"]`` map each column to its unit and meaning.

    Raises
    ------
    ImportError
        When pandas is not installed.
    """
    try:
        import pandas as pd  # type: ignore[import-untyped,unused-ignore]
    except ImportError:
        raise _missing("pandas", "pandas") from None
    from ._maps import table_frame

    if isinstance(result, (_core.Atlas, _core.Curves)):
        return table_frame(result)
    columns, schema = _columns(result)
    frame = pd.DataFrame(columns)
    frame.attrs["units"] = {name: unit for name, unit, _, _ in schema}
    frame.attrs["descriptions"] = {name: doc for name, _, _, doc in schema}
    return frame


def _attrs(unit: str, doc: str) -> Dict[str, str]:
    return {"units": unit, "long_name": doc}


def to_xarray(result: Any) -> Any:
    """A tabular result as an ``xarray.Dataset``.

    Parameters
    ----------
    result : object
        A result with rows (``FlutterSweep``, ``Vg``, ``LcoTable``, ``Atlas``, ...).

    Returns
    -------
    xarray.Dataset
        One data variable per column, each with ``attrs["units"]`` and ``attrs["long_name"]``:
        an atlas over its grid (param, speed axis), a V-g result over (``speed``, ``root``), any
        other table over ``row``.

    Raises
    ------
    ImportError
        When xarray is not installed.
    """
    try:
        import xarray as xr
    except ImportError:
        raise _missing("xarray", "xarray") from None
    if isinstance(result, _core.Atlas):
        from ._maps import atlas_dataset

        return atlas_dataset(result)
    schema = _schema(result)
    if isinstance(result, _core.Vg):
        stated = {name: (unit, doc) for name, unit, _, doc in schema}
        dims = ("speed", "root")
        coords = {d: (d, np.asarray(getattr(result, d)), _attrs(*stated[d])) for d in dims}
        data: Dict[str, Any] = {
            name: (dims, np.asarray(getattr(result, name)), _attrs(unit, doc))
            for name, unit, _, doc in schema
            if name not in dims
        }
        return xr.Dataset(data, coords=coords)
    columns, schema = _columns(result)
    n = len(next(iter(columns.values()))) if columns else 0
    rows: Dict[str, Any] = {name: ("row", columns[name], _attrs(unit, doc)) for name, unit, _, doc in schema}
    return xr.Dataset(rows, coords={"row": np.arange(n)})


def _cell(v: Any) -> str:
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.6g}"
    if isinstance(v, np.ndarray):
        return f"array{v.shape}"
    return str(v)


def repr_html(result: Any) -> str:
    """A small HTML table of a result's leading rows, with the units under the column names.

    Parameters
    ----------
    result : object
        A result with rows.

    Returns
    -------
    str
        An HTML ``<table>`` of the first ``HTML_ROWS`` rows (every text escaped), and how many
        rows there are in all.
    """
    columns, schema = _columns(result)
    names = [name for name, _, _, _ in schema]
    n = len(columns[names[0]]) if names else 0
    e = html.escape
    head = "".join(f"<th title='{e(doc, quote=True)}'>{e(name)}</th>" for name, _, _, doc in schema)
    units = "".join(f"<td><i>{e(unit)}</i></td>" for _, unit, _, _ in schema)
    body = "".join(
        "<tr>" + "".join(f"<td>{e(_cell(columns[name][i]))}</td>" for name in names) + "</tr>"
        for i in range(min(n, HTML_ROWS))
    )
    more = f"<p>{n} rows{' (the first ' + str(HTML_ROWS) + ' shown)' if n > HTML_ROWS else ''}</p>"
    title = f"<p><b>{e(type(result).__name__)}</b></p>"
    return f"{title}<table><thead><tr>{head}</tr><tr>{units}</tr></thead><tbody>{body}</tbody></table>{more}"
