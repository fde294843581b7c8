"""sweptwing.atlas and sweptwing.curves: the labelled tables built from the records (an xarray
Dataset over (param, speed), pandas DataFrames), their fallbacks, argument errors, a Dask cluster
giving the same atlas as the local run, and sweptwing.plot.atlas."""

import pickle
import sys

import numpy as np
import pytest

import sweptwing as sw

LEE = "lee-1997"
PARAM = ("sweep_deg", [0.0, 30.0])
RATIOS = [1.1, 1.5]
# Long enough for the lee-1997 transients to settle into their LCOs at 1.1 and 1.5 U_L.
TAU = 5000.0


@pytest.fixture(scope="module")
def raw() -> sw.Atlas:
    return sw._core.atlas(LEE, PARAM, speed_ratio=RATIOS, tau_end=TAU)


@pytest.fixture(scope="module")
def ds():
    pytest.importorskip("xarray")
    return sw.atlas(LEE, param=PARAM, speed_ratio=RATIOS, tau_end=TAU)


def test_result_object_states_its_columns(raw):
    names = [c[0] for c in raw.schema]
    assert names == ["sweep_deg", "speed_ratio", "speed", "kind", "amplitude_deg", "mean_deg", "plunge_amplitude",
                     "frequency_ratio", "reduced_frequency", "period_k", "converged", "valid"]  # fmt: skip
    assert raw.param == "sweep_deg" and raw.speed_axis == "speed_ratio" and len(raw) == 4
    assert dict((c[0], c[1]) for c in raw.schema)["amplitude_deg"] == "deg"
    # Param outer, speed inner.
    np.testing.assert_array_equal(raw["sweep_deg"], [0.0, 0.0, 30.0, 30.0])
    np.testing.assert_array_equal(raw.speed_ratio, [1.1, 1.5, 1.1, 1.5])
    assert raw.kind == ["lco"] * 4 and raw.converged == [True] * 4
    assert list(raw.to_dict()) == names
    with pytest.raises(KeyError, match="no column 'alpha'"):
        raw["alpha"]
    with pytest.raises(AttributeError, match="alpha"):
        raw.alpha
    again = pickle.loads(pickle.dumps(raw))
    assert again.schema == raw.schema and again.kind == raw.kind
    np.testing.assert_array_equal(again.amplitude_deg, raw.amplitude_deg)


def test_every_point_is_the_lco_at_its_case_and_speed(raw):
    lee = sw.Case.preset(LEE)
    for i, (sweep, ratio) in enumerate(zip(raw.sweep_deg, raw.speed_ratio)):
        point = sw.lco(lee.replace(sweep_deg=float(sweep)), float(ratio), tau_end=TAU)
        assert raw.amplitude_deg[i] == point.amplitude_deg and raw.speed[i] == point.speed
        assert raw.frequency_ratio[i] == point.frequency_ratio
    # A supercritical onset: the LCO grows with the speed; the sweep (a typical section) only
    # rescales the speed U* = U_n*/cos Λ.
    assert 0.0 < raw.amplitude_deg[0] < raw.amplitude_deg[1]
    np.testing.assert_allclose(raw.speed[2] * np.cos(np.radians(30.0)), raw.speed[0], rtol=1e-12)


def test_dataset_dims_coords_and_values_are_the_table(ds, raw):
    xr = pytest.importorskip("xarray")
    assert isinstance(ds, xr.Dataset)
    assert tuple(ds.dims) == ("sweep_deg", "speed_ratio") and dict(ds.sizes) == {"sweep_deg": 2, "speed_ratio": 2}
    np.testing.assert_array_equal(ds["sweep_deg"], PARAM[1])
    np.testing.assert_array_equal(ds["speed_ratio"], RATIOS)
    data = [c[0] for c in raw.schema[2:]]
    assert list(ds.data_vars) == data
    for name in data:
        assert ds[name].dims == ("sweep_deg", "speed_ratio")
        if name == "kind":
            assert ds[name].dtype.kind == "U"
            assert ds[name].values.ravel().tolist() == raw.kind
        elif name in ("converged", "valid"):
            assert ds[name].values.ravel().tolist() == raw[name]
        else:
            np.testing.assert_array_equal(ds[name].values.ravel(), raw[name], err_msg=name)
    # Row k of the table is the point (k // 2, k % 2).
    assert ds["amplitude_deg"].sel(sweep_deg=30.0, speed_ratio=1.5).item() == raw.amplitude_deg[3]
    described = {c[0]: c[3] for c in raw.schema}
    assert ds["mean_deg"].attrs == {"units": "deg", "long_name": described["mean_deg"], "description": described["mean_deg"]}
    assert ds["speed"].attrs["units"] == "U*" and "description" in ds["speed"].attrs
    assert "units" not in ds["frequency_ratio"].attrs and ds["frequency_ratio"].attrs["description"]
    assert ds["sweep_deg"].attrs["units"] == "deg"
    assert ds.attrs == {"param": "sweep_deg", "speed_axis": "speed_ratio"}


def test_free_speeds_and_keys_give_the_speed_axis():
    xr = pytest.importorskip("xarray")
    ds = sw.atlas(sw.Case.preset(LEE), ("wing.sweep_deg", np.array([0.0, 30.0])), speed=[7.0, 8.0], tau_end=TAU)
    assert isinstance(ds, xr.Dataset) and tuple(ds.dims) == ("sweep_deg", "speed")
    assert "speed_ratio" in ds.data_vars and "speed" not in ds.data_vars
    # U/U_L of each param value's own flutter speed.
    u_l = [sw.flutter(LEE, sweep_deg=s).speed for s in (0.0, 30.0)]
    np.testing.assert_allclose(ds["speed_ratio"], np.array([[7.0, 8.0]]) / np.array(u_l)[:, None], rtol=1e-15)


def test_without_xarray_a_dataframe_without_pandas_the_result(monkeypatch, raw):
    pd = pytest.importorskip("pandas")
    monkeypatch.setitem(sys.modules, "xarray", None)
    df = sw.atlas(LEE, param=PARAM, speed_ratio=RATIOS, tau_end=TAU)
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == [c[0] for c in raw.schema] and len(df) == 4
    for name, _, _, _ in raw.schema:
        assert df[name].tolist() == list(raw[name]) or np.array_equal(df[name], raw[name], equal_nan=True), name
    assert df.attrs["param"] == "sweep_deg" and df.attrs["units"]["amplitude_deg"] == "deg"
    monkeypatch.setitem(sys.modules, "pandas", None)
    r = sw.atlas(LEE, param=PARAM, speed_ratio=RATIOS, tau_end=TAU)
    assert isinstance(r, sw.Atlas) and r.kind == raw.kind


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"param": "sweep_deg"}, r"param: expected a pair \(field, values\)"),
        ({"param": ("sweep_deg",)}, r"param: expected a pair"),
        ({"param": ("mass", [1.0])}, r"param: 'mass' is not a numeric case field \(give one of .*sweep_deg"),
        ({"param": ("modes", [1.0])}, r"param: 'modes' is not a numeric case field"),
        ({"param": (3, [1.0])}, r"param: the field name must be a str"),
        ({"param": ("sweep_deg", ["a"])}, r"param: expected a 1-D array of numbers"),
        ({"param": ("sweep_deg", [])}, r"param: give at least one value"),
        ({"param": ("sweep_deg", [0.0, 120.0])}, r"^param: wing\.sweep_deg"),
        ({"param": ("mu", [-1.0])}, r"^param: section\.mu"),
        ({"speed_ratio": None}, r"speed_ratio, speed: give speed_ratio \(U/U_L\) or speed \(U\*\)"),
        ({"speed": [7.0]}, r"speed_ratio, speed: give one of speed_ratio and speed, not both"),
        ({"speed_ratio": [-1.0]}, r"speed_ratio"),
        ({"speed_ratio": "fast"}, r"speed_ratio: expected a 1-D array of numbers, got str"),
        ({"speed_ratio": []}, r"speed_ratio: give at least one value"),
        ({"speed_ratio": None, "speed": [0.0]}, r"speed"),
        ({"dt": "small"}, r"dt: expected a number, got str"),
        ({"dt": -0.1}, r"dt"),
        ({"tau_end": [1.0]}, r"tau_end: expected a number"),
        ({"threads": 0}, r"threads = 0"),
        ({"chunk_size": 0}, r"chunk_size = 0: must be an integer >= 1"),
    ],
)
def test_atlas_errors_name_the_argument(kwargs, message):
    args = {"param": PARAM, "speed_ratio": [1.1], "tau_end": 10.0, **kwargs}
    with pytest.raises(ValueError, match=message):
        sw.atlas(LEE, **args)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"param": ("sweep_deg", 0.0)}, r"param: expected a pair \(field, \(lo, hi\)\)"),
        ({"param": ("sweep_deg", (0.0, 30.0, 60.0))}, r"param: expected a pair"),
        ({"param": ("sweep_deg", ("a", 1.0))}, r"param: expected a number, got str"),
        ({"param": ("sweep_deg", (30.0, 0.0))}, r"param"),
        ({"param": ("mass", (0.0, 1.0))}, r"param: 'mass' is not a numeric case field"),
        ({"param": ("sweep_deg", (0.0, 120.0))}, r"^param: wing\.sweep_deg"),
        ({"harmonics": 0}, r"harmonics = 0: must be between 1 and 25"),
        ({"to": "far"}, r"to: expected a number"),
        ({"seeds": 0}, r"seeds = 0: must be between 2 and 101"),
        ({"seeds": 1}, r"seeds = 1: must be between 2 and 101"),
        ({"seeds": 2.0}, r"seeds: expected an integer, got float"),
        ({"max_points": 2}, r"max_points = 2: must be between 3 and 100000"),
        ({"max_points": -1}, r"max_points = -1: must be between 3"),
    ],
)
def test_curves_errors_name_the_argument(kwargs, message):
    args = {"param": ("sweep_deg", (0.0, 30.0)), **kwargs}
    with pytest.raises(ValueError, match=message):
        sw.curves(LEE, **args)


def test_curves_are_a_dataframe_with_the_record_columns(monkeypatch):
    pd = pytest.importorskip("pandas")
    raw = sw._core.curves(LEE, ("sweep_deg", (0.0, 30.0)), harmonics=5, to=1.5, seeds=2, max_points=50)
    names = ["curve", "curve_id", "sweep_deg", "speed_ratio", "speed", "frequency_ratio", "amplitude_deg",
             "mean_deg", "lyapunov", "label", "valid"]  # fmt: skip
    assert [c[0] for c in raw.schema] == names and raw.param == "sweep_deg" and raw.range == (0.0, 30.0)
    df = sw.curves(LEE, param=("sweep_deg", (0.0, 30.0)), harmonics=5, to=1.5, seeds=2, max_points=50)
    assert isinstance(df, pd.DataFrame) and list(df.columns) == names and len(df) == len(raw)
    assert df.attrs["param"] == "sweep_deg" and df.attrs["units"]["amplitude_deg"] == "deg"
    assert list(raw.to_dict()) == names
    by_key = sw._core.curves(LEE, ("wing.sweep_deg", [0.0, 30.0]))
    assert by_key.param == "sweep_deg"
    assert pickle.loads(pickle.dumps(raw)).schema == raw.schema
    monkeypatch.setitem(sys.modules, "pandas", None)
    assert isinstance(sw.curves(LEE, ("sweep_deg", (0.0, 30.0)), seeds=2, max_points=10), sw.Curves)


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("dask.distributed")
    cluster = distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None, silence_logs=40
    )
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_cluster_atlas_equals_the_local_run(client, ds, raw):
    xr = pytest.importorskip("xarray")
    assert len(client.nthreads()) == 2
    # One param value per chunk, and the default (four chunks per worker).
    for chunk_size in (1, None):
        remote = sw.atlas(LEE, param=PARAM, speed_ratio=RATIOS, tau_end=TAU, client=client, chunk_size=chunk_size)
        xr.testing.assert_identical(remote, ds)
    merged = sw.distributed.atlas(LEE, PARAM, client, speed_ratio=RATIOS, tau_end=TAU, chunk_size=1)
    assert isinstance(merged, sw.Atlas) and merged.schema == raw.schema and len(merged) == len(raw)
    np.testing.assert_array_equal(merged.param_values, raw.param_values)
    for name, _, kind, _ in raw.schema:
        if kind in ("float", "float | None", "int"):
            np.testing.assert_array_equal(merged[name], raw[name], err_msg=name)
        else:
            assert merged[name] == raw[name], name


def test_cluster_atlas_over_more_values_and_free_speeds(client):
    xr = pytest.importorskip("xarray")
    grid = ("gamma_alpha", [20.0, 40.0, 80.0])
    local = sw.atlas(LEE, grid, speed=[7.0, 9.0], tau_end=TAU, threads=1)
    remote = sw.atlas(LEE, grid, speed=[7.0, 9.0], tau_end=TAU, client=client, chunk_size=2)
    xr.testing.assert_identical(remote, local)
    # Errors the workers find come back as they are.
    with pytest.raises(ValueError, match=r"^param: springs\.gamma_alpha"):
        sw.atlas(LEE, ("gamma_alpha", [20.0, float("nan")]), speed=[7.0], client=client, chunk_size=1)
    with pytest.raises(ValueError, match="speed_ratio, speed: give one"):
        sw.atlas(LEE, grid, speed=[7.0], speed_ratio=[1.2], client=client)
    # A stiffer cubic pitch spring, a smaller LCO.
    a = local["amplitude_deg"].sel(speed=9.0).values
    assert a[0] > a[1] > a[2] > 0.0


# --- plotting ---------------------------------------------------------------------------------


@pytest.fixture
def plt():
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    yield plt
    plt.close("all")


def synthetic_curves(pd):
    """Two Hopf-like and one fold-like curve over sweep_deg, as sweptwing.curves lays them out."""
    rows = []
    for kind, cid, level in [("hopf", 0, 1.0), ("fold", 0, 1.3), ("fold", 1, 1.4)]:
        for s in (0.0, 15.0, 30.0):
            rows.append({"curve": kind, "curve_id": cid, "sweep_deg": s, "speed_ratio": level + s / 100.0,
                         "speed": 6.0 * level, "frequency_ratio": 0.5, "amplitude_deg": 0.0, "mean_deg": 0.0,
                         "lyapunov": None, "label": None})  # fmt: skip
    return pd.DataFrame(rows)


def test_plot_atlas_heat_map_with_a_colour_bar(plt, ds, tmp_path):
    from matplotlib.axes import Axes
    from matplotlib.collections import QuadMesh

    ax = sw.plot.atlas(ds, "amplitude_deg")
    assert isinstance(ax, Axes)
    mesh = [c for c in ax.collections if isinstance(c, QuadMesh)]
    assert len(mesh) == 1
    np.testing.assert_array_equal(np.asarray(mesh[0].get_array()).reshape(2, 2), ds["amplitude_deg"].values.T)
    assert len(ax.figure.axes) == 2  # the map and its colour bar
    bar = ax.figure.axes[1]
    assert "deg" in bar.get_ylabel()
    assert ax.get_xlabel() == "sweep_deg (deg)" and "U/U_L" in ax.get_ylabel()
    assert ax.get_legend() is None
    ax.figure.savefig(tmp_path / "atlas.png")
    assert (tmp_path / "atlas.png").stat().st_size > 1000
    # Names get one colour each, labelled on the bar.
    ax = sw.plot.atlas(ds, "kind")
    assert [t.get_text() for t in ax.figure.axes[1].get_yticklabels()] == ["lco"]
    with pytest.raises(ValueError, match="var = 'alpha'"):
        sw.plot.atlas(ds, "alpha")


def test_plot_atlas_draws_the_curves_over_the_map(plt, ds):
    pd = pytest.importorskip("pandas")
    ax = sw.plot.atlas(ds, "mean_deg", curves=synthetic_curves(pd))
    assert len(ax.lines) == 3
    np.testing.assert_array_equal(ax.lines[1].get_xdata(), [0.0, 15.0, 30.0])
    np.testing.assert_allclose(ax.lines[2].get_ydata(), [1.4, 1.55, 1.7])
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["hopf", "fold"]
    # The curves sweptwing.curves returns (none yet from the core's continuation: no lines).
    empty = sw.curves(LEE, ("sweep_deg", (0.0, 30.0)), seeds=2, max_points=10)
    ax = sw.plot.atlas(ds, "mean_deg", curves=empty)
    assert len(ax.lines) == len(empty.groupby(["curve", "curve_id"]))
    with pytest.raises(ValueError, match="curves"):
        sw.plot.atlas(ds, "mean_deg", curves=synthetic_curves(pd).rename(columns={"sweep_deg": "mu"}))


def test_plot_atlas_from_a_dataframe_or_the_result(plt, raw, monkeypatch):
    pytest.importorskip("pandas")
    monkeypatch.setitem(sys.modules, "xarray", None)
    df = sw.atlas(LEE, param=PARAM, speed_ratio=RATIOS, tau_end=TAU)
    for data in (df, raw):
        ax = sw.plot.atlas(data, "amplitude_deg")
        mesh = ax.collections[0]
        np.testing.assert_array_equal(np.asarray(mesh.get_array()).reshape(2, 2),
                                      np.asarray(raw.amplitude_deg).reshape(2, 2).T)  # fmt: skip


def test_param_values_without_a_flutter_point(plt):
    """A centre of mass ahead of the elastic axis (x_α = −0.2): no flutter point up to the search
    limit, so a speed ratio means nothing there: kind "no-flutter", NaN, nothing run; at a free
    speed the point runs, with a NaN speed ratio."""
    xr = pytest.importorskip("xarray")
    grid = ("x_alpha", [-0.2, 0.25])
    assert sw.flutter(LEE, sweep_deg=0.0).kind == "flutter"
    assert sw.flutter(sw.Case.preset(LEE).replace(x_alpha=-0.2)).kind == "stable"
    ds = sw.atlas(LEE, grid, speed_ratio=[1.2], tau_end=TAU)
    assert isinstance(ds, xr.Dataset) and dict(ds.sizes) == {"x_alpha": 2, "speed_ratio": 1}
    assert ds["kind"].values[:, 0].tolist() == ["no-flutter", "lco"]
    assert np.isnan(ds["speed"].values[0, 0]) and np.isnan(ds["amplitude_deg"].values[0, 0])
    assert ds["converged"].values[:, 0].tolist() == [None, True] and ds["period_k"].values[:, 0].tolist() == [0, 1]
    free = sw.atlas(LEE, grid, speed=[7.0], tau_end=TAU)
    assert np.isnan(free["speed_ratio"].values[0, 0]) and free["kind"].values[0, 0] != "no-flutter"
    # One speed: the map is one cell high; names as categories.
    ax = sw.plot.atlas(ds, "kind")
    assert [t.get_text() for t in ax.figure.axes[1].get_yticklabels()] == ["lco", "no-flutter"]
    # The DataFrame keeps the grid asked for (its speed_ratio column is NaN at x_α = −0.2).
    raw = sw._core.atlas(LEE, grid, speed_ratio=[1.2], tau_end=TAU)
    df = sw._maps.table_frame(raw)
    assert np.isnan(df["speed_ratio"][0]) and df.attrs["grid"] == {"x_alpha": [-0.2, 0.25], "speed_ratio": [1.2]}
    ax = sw.plot.atlas(df, "amplitude_deg")
    assert np.isfinite(ax.collections[0].get_coordinates()).all()


def test_curves_have_the_hopf_and_branch_point_curves():
    """The real curves of eken-kaya-2015 over 40-60°: the Hopf curve is the flutter boundary
    (sw.flutter at each of its sweeps), and the symmetry-breaking curve passes the half-period
    shooting value at 60° (1.6855 within 2e-3)."""
    pytest.importorskip("pandas")
    df = sw.curves("eken-kaya-2015", param=("sweep_deg", (40.0, 60.0)), seeds=3)
    hopf = df[df.curve == "hopf"]
    assert len(hopf) > 5 and (hopf.speed_ratio == 1.0).all() and hopf.lyapunov.notna().all()
    for sweep, speed in zip(hopf.sweep_deg[::4], hopf.speed[::4]):
        f = sw.flutter("eken-kaya-2015", sweep_deg=float(sweep))
        assert abs(speed - f.speed) < 1e-8 * f.speed
    bp = df[(df.curve == "branch-point") & (df.sweep_deg == 60.0)]
    assert len(bp) == 1 and abs(bp.speed_ratio.iloc[0] - 1.6855) < 2e-3


def test_lco_lyapunov_exponent():
    """sw.lco(..., lyapunov=True): zero on a limit cycle, negative at rest, None unless asked."""
    assert sw.lco(LEE, 1.5).lyapunov is None
    assert abs(sw.lco(LEE, 1.5, lyapunov=True).lyapunov) < 1e-3
    assert sw.lco(LEE, 0.8, lyapunov=True).lyapunov < 0
    with pytest.raises(ValueError, match="lyapunov"):
        sw.lco(LEE, 1.5, lyapunov="yes")
