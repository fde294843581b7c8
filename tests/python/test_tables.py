"""Issue 14: point operations over arrays of speeds (LcoTable, HarmonicBalanceTable), the
tabular results as pandas / xarray / notebook HTML, and progress bars.

The table rows must equal single calls bit for bit (every field, ``==``), on one and on two
threads; the units of every frame must be the operations' column schema (one place)."""

import inspect
import math
import pickle
import struct
import sys
import types

import numpy as np
import pytest

import sweptwing as sw

SPEEDS = np.linspace(1.1, 2.0, 10)
HB_SPEEDS = np.linspace(1.1, 2.0, 6)


def fields(record):
    """Every field of a record, in constructor order (what pickling rebuilds it from)."""
    return record.__reduce__()[1]


def assert_same(a, b):
    """Two records equal field by field, bit for bit: floats by their bytes (stricter than
    ``==``, and NaN equals itself), arrays by shape, dtype and bytes, the rest by ``==``."""
    assert type(a) is type(b)
    for x, y in zip(fields(a), fields(b), strict=True):
        if isinstance(x, np.ndarray):
            assert x.shape == y.shape and x.dtype == y.dtype
            assert x.tobytes() == y.tobytes(), (x, y)
        elif isinstance(x, float):
            assert isinstance(y, float) and struct.pack("<d", x) == struct.pack("<d", y), (x, y)
        else:
            assert x == y, (x, y)


# --- arrays of speeds ----------------------------------------------------------------------------


@pytest.mark.parametrize("threads", [1, 2])
def test_lco_array_rows_equal_single_calls_bit_for_bit(lee, threads):
    table = sw.lco(lee, speed_ratio=SPEEDS, threads=threads)
    assert isinstance(table, sw.LcoTable) and len(table) == len(SPEEDS)
    singles = [sw.lco(lee, speed_ratio=float(r)) for r in SPEEDS]
    for row, single in zip(table, singles, strict=True):
        assert_same(row, single)
    # Columns are the rows' values, exactly.
    for name in inspect.signature(sw.Lco).parameters:
        column = getattr(table, name)
        for i, single in enumerate(singles):
            v = getattr(single, name)
            if v is None:
                assert math.isnan(column[i]), name
            elif isinstance(v, np.ndarray):
                assert np.array_equal(column[i], v), name
            else:
                assert column[i] == v, name
    assert table.state.shape == (len(SPEEDS), 8) and table.period_k.dtype == np.int64
    assert table.converged.dtype == np.bool_ and isinstance(table.kind, list)


def test_lco_array_of_free_speeds_and_a_list(lee):
    u = [7.0, 8.5, 10.0]
    table = sw.lco(lee, speed=u)
    for row, x in zip(table, u, strict=True):
        assert_same(row, sw.lco(lee, speed=x))
    assert_same(sw.lco(lee, [1.2, 1.4])[1], sw.lco(lee, 1.4))


@pytest.mark.parametrize("threads", [1, 2])
def test_harmonic_balance_array_rows_equal_single_calls_bit_for_bit(lee, threads):
    table = sw.harmonic_balance(lee, speed_ratio=HB_SPEEDS, threads=threads)
    assert isinstance(table, sw.HarmonicBalanceTable) and len(table) == len(HB_SPEEDS)
    for row, r in zip(table, HB_SPEEDS, strict=True):
        assert_same(row, sw.harmonic_balance(lee, speed_ratio=float(r)))
    assert table.exponents.shape == (len(HB_SPEEDS), 8)
    assert table.cos.shape == (len(HB_SPEEDS), 2, table[0].cos.shape[1])
    assert np.array_equal(table.amplitude_deg, [row.amplitude_deg for row in table])


def test_a_scalar_keeps_the_scalar_result(lee):
    assert type(sw.lco(lee, 1.5)) is sw.Lco
    assert type(sw.lco(lee, np.float64(1.5))) is sw.Lco
    assert type(sw.lco(lee, np.array(1.5))) is sw.Lco
    assert type(sw.harmonic_balance(lee, 1.5)) is sw.HarmonicBalance
    # A one-element array is a table of one row.
    assert type(sw.lco(lee, [1.5])) is sw.LcoTable


def test_table_sequence_protocol_and_pickle(lee):
    table = sw.lco(lee, SPEEDS[:4])
    rows = list(table)
    assert len(rows) == 4 and all(type(r) is sw.Lco for r in rows)
    assert_same(table[-1], rows[3])
    part = table[1:3]
    assert type(part) is sw.LcoTable and len(part) == 2
    assert_same(part[0], rows[1])
    with pytest.raises(IndexError):
        table[4]
    with pytest.raises(ValueError, match="index"):
        table["kind"]
    d = table.to_dict()
    assert list(d) == [c[0] for c in sw._core._schema()["Lco"]]
    assert all(isinstance(v, list) and len(v) == 4 for v in d.values())
    assert d["speed"] == [r.speed for r in rows]
    back = pickle.loads(pickle.dumps(table))
    assert type(back) is sw.LcoTable and len(back) == 4
    for a, b in zip(back, table, strict=True):
        assert_same(a, b)
    assert "LcoTable(rows=4" in repr(table)


@pytest.mark.parametrize("fn", [sw.lco, sw.harmonic_balance])
@pytest.mark.parametrize("kw", ["speed_ratio", "speed"])
def test_bad_speed_arrays_raise_value_error_naming_the_argument(lee, fn, kw):
    bad = [
        [],
        np.zeros(0),
        np.ones((2, 2)) * 1.5,
        [1.2, math.nan],
        np.array([1.2, math.inf]),
        ["1.2"],
        np.full(1_000_001, 1.5),  # over MAX_SWEEP_POINTS = 10⁶
    ]
    for value in bad:
        with pytest.raises(ValueError, match=kw):
            fn(lee, **{kw: value})
    with pytest.raises(ValueError, match="MAX_SWEEP_POINTS"):
        fn(lee, **{kw: np.full(1_000_001, 1.5)})
    with pytest.raises(ValueError, match="not both"):
        fn(lee, speed_ratio=[1.2], speed=[8.0])


def test_a_failing_point_fails_the_array_as_the_single_call(lee):
    # U/U_L must be > 0: the core's message names the field, as for one speed.
    with pytest.raises(ValueError) as one:
        sw.lco(lee, -1.0)
    with pytest.raises(ValueError) as many:
        sw.lco(lee, [1.2, -1.0])
    assert str(many.value) == str(one.value)


# --- pandas, xarray, HTML ----------------------------------------------------------------------


@pytest.fixture(scope="module")
def tabular(lee_branch):
    lee = sw.Case.preset("lee-1997")
    return {
        "FlutterSweep": sw.flutter_sweep("eken-kaya-2015", [0.0, 30.0]),
        "FlutterModes": sw.flutter_modes("goland", 2),
        "Vg": sw.vg(lee, np.linspace(2.0, 7.0, 6)),
        "Simulation": sw.simulate(lee, 1.2, tau_end=20.0),
        "Branch": lee_branch,
        "Bifurcation": sw.bifurcation(lee, [1.2, 1.5], tau_end=3000.0),
        "Atlas": sw._core.atlas(lee, ("sweep_deg", [0.0, 10.0]), speed_ratio=[1.2, 1.5], tau_end=3000.0),
        "Equilibria": sw.equilibria("lee-1997-freeplay", 0.5),
        "LcoTable": sw.lco(lee, [1.2, 1.5], tau_end=3000.0),
        "HarmonicBalanceTable": sw.harmonic_balance(lee, [1.2, 1.5]),
    }


def stated(result):
    """The schema of a result: its own ``schema`` or the core's statement of its row class."""
    if hasattr(type(result), "schema"):
        return [tuple(c) for c in result.schema]
    name = {"LcoTable": "Lco", "HarmonicBalanceTable": "HarmonicBalance"}.get(type(result).__name__)
    return sw._core._schema()[name or type(result).__name__]


def test_to_pandas_has_the_schema_units_and_descriptions(tabular):
    pytest.importorskip("pandas")
    for name, result in tabular.items():
        frame = result.to_pandas()
        schema = stated(result)
        assert list(frame.columns) == [c[0] for c in schema], name
        assert frame.attrs["units"] == {c[0]: c[1] for c in schema}, name
        assert frame.attrs["descriptions"] == {c[0]: c[3] for c in schema}, name
        if name not in ("Vg",):
            assert len(frame) == len(result), name
    lco = tabular["LcoTable"]
    frame = lco.to_pandas()
    np.testing.assert_array_equal(frame["amplitude_deg"].to_numpy(), lco.amplitude_deg)
    assert list(frame["kind"]) == lco.kind
    vg = tabular["Vg"]
    assert len(vg.to_pandas()) == vg.real.size


def test_to_xarray_has_units_and_long_names(tabular):
    pytest.importorskip("xarray")
    for name, result in tabular.items():
        ds = result.to_xarray()
        for col, unit, _, doc in stated(result):
            v = ds[col]
            # (an atlas leaves out an empty unit, as it always has)
            assert v.attrs.get("units", "") == unit and v.attrs["long_name"] == doc, (name, col)
    ds = tabular["Vg"].to_xarray()
    assert ds["damping_ratio"].dims == ("speed", "root")
    ds = tabular["HarmonicBalanceTable"].to_xarray()
    np.testing.assert_array_equal(ds["speed"].values, tabular["HarmonicBalanceTable"].speed)


def test_missing_pandas_or_xarray_names_the_extra(tabular, monkeypatch):
    result = tabular["LcoTable"]
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match=r"sweptwing\[pandas\]"):
        result.to_pandas()
    monkeypatch.setitem(sys.modules, "xarray", None)
    with pytest.raises(ImportError, match=r"sweptwing\[xarray\]"):
        result.to_xarray()


def test_repr_html_shows_leading_rows_and_units_escaped(tabular):
    for name, result in tabular.items():
        h = result._repr_html_()
        assert h.count("<table>") == 1 and name in h
        for col, unit, _, _ in stated(result):
            assert f">{col}<" in h and f"<i>{unit}</i>" in h
    table = sw.Equilibria({"a<b": [1.0] * 12}, [("a<b", "m&s", "float", "x > y")], [])
    h = table._repr_html_()
    assert "a&lt;b" in h and "m&amp;s" in h and "x &gt; y" in h and "a<b" not in h
    assert h.count("<tr>") == 2 + 10 and "12 rows" in h


# --- progress ----------------------------------------------------------------------------------


class FakeBar:
    bars: list = []

    def __init__(self, total=None, desc=None, unit=None):
        self.total, self.desc, self.n, self.updates, self.closed = total, desc, 0, 0, False
        FakeBar.bars.append(self)

    def update(self, n=1):
        self.n += n
        self.updates += 1

    def close(self):
        self.closed = True


@pytest.fixture
def fake_tqdm(monkeypatch):
    module = types.ModuleType("tqdm.auto")
    module.tqdm = FakeBar
    monkeypatch.setitem(sys.modules, "tqdm.auto", module)
    FakeBar.bars = []
    return FakeBar


def same_table(a, b):
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        assert_same(x, y)


def test_progress_counts_every_point_and_changes_nothing(lee, fake_tqdm):
    runs = [
        (lambda p: sw.lco(lee, SPEEDS, progress=p), len(SPEEDS), same_table),
        (lambda p: sw.harmonic_balance(lee, HB_SPEEDS, progress=p), len(HB_SPEEDS), same_table),
        (lambda p: sw.flutter_sweep("eken-kaya-2015", [0.0, 20.0, 40.0], progress=p), 6, None),
        (lambda p: sw.bifurcation(lee, [1.2, 1.5], "both", tau_end=3000.0, progress=p), 4, None),
        (lambda p: sw._core.atlas(lee, ("sweep_deg", [0.0, 10.0]), speed_ratio=[1.2, 1.5, 1.8],
                                  tau_end=3000.0, progress=p), 6, None),
        (lambda p: sw._core.atlas(lee, ("sweep_deg", [0.0]), speed_ratio=[1.2, 1.5], tau_end=3000.0,
                                  stability=True, progress=p), 4, None),
        (lambda p: sw.lco(lee, 1.3, progress=p), 1, assert_same),
    ]  # fmt: skip
    for run, total, compare in runs:
        FakeBar.bars = []
        with_bar = run(True)
        assert len(FakeBar.bars) == 1
        bar = FakeBar.bars[0]
        assert bar.total == total and bar.n == total and bar.closed and bar.updates >= 1
        FakeBar.bars = []
        without = run(False)
        assert FakeBar.bars == []
        if compare is not None:
            compare(with_bar, without)
        else:
            a, b = with_bar.to_dict(), without.to_dict()
            assert list(a) == list(b)
            for k in a:
                np.testing.assert_array_equal(np.asarray(a[k], dtype=object), np.asarray(b[k], dtype=object))


def test_sweptwing_atlas_passes_progress(lee, fake_tqdm):
    pytest.importorskip("xarray")
    sw.atlas(lee, ("sweep_deg", [0.0]), speed_ratio=[1.2, 1.5], tau_end=3000.0, progress=True)
    assert [b.n for b in FakeBar.bars] == [2]
    with pytest.raises(ValueError, match="progress"):
        sw.atlas(lee, ("sweep_deg", [0.0]), speed_ratio=[1.2], progress="yes")


def test_progress_without_tqdm_names_the_extra(lee, monkeypatch):
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    monkeypatch.setitem(sys.modules, "tqdm", None)
    with pytest.raises(ImportError, match=r"sweptwing\[progress\]"):
        sw.lco(lee, SPEEDS, progress=True)
    with pytest.raises(ValueError, match="progress"):
        sw.lco(lee, SPEEDS, progress=1)
