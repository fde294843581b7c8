"""sweptwing.distributed.sweep: chunking, the local run, and a two-process Dask cluster giving the
same table."""

import itertools
import pickle
import sys

import numpy as np
import pytest

import sweptwing as sw
from sweptwing.distributed import chunks, sweep

pd = pytest.importorskip("pandas")

GRID = {"sweep_deg": np.arange(0.0, 50.0, 5.0), "mu": [30.0, 40.0, 50.0]}


def product(axes):
    return list(itertools.product(*[list(v) for _, v in axes]))


@pytest.mark.parametrize("sizes", [(3,), (4, 5), (2, 3, 4), (1, 7, 2), (5, 1, 1), (0, 3)])
@pytest.mark.parametrize("size", [1, 2, 3, 5, 7, 12, 100])
def test_chunks_are_products_in_c_order(sizes, size):
    axes = [(f"a{i}", np.arange(n, dtype=float) + 10 * i) for i, n in enumerate(sizes)]
    parts = chunks(axes, size)
    assert all([n for n, _ in p] == [n for n, _ in axes] for p in parts)
    total = int(np.prod(sizes))
    if total:
        assert all(1 <= len(product(p)) <= size for p in parts)
    assert sum((product(p) for p in parts), []) == product(axes)


def test_local_sweep_matches_single_flutter_calls(eken):
    table = sweep(eken, GRID)
    assert isinstance(table, pd.DataFrame)
    assert list(table.columns) == ["sweep_deg", "mu", "kind", "speed", "speed_normal", "frequency_ratio",
                                   "velocity_m_s", "frequency_rad_s", "frequency_hz"]  # fmt: skip
    assert len(table) == 30
    np.testing.assert_array_equal(table["sweep_deg"], np.repeat(GRID["sweep_deg"], 3))
    np.testing.assert_array_equal(table["mu"], np.tile(GRID["mu"], 10))
    row = table.iloc[7]
    assert row["speed"] == sw.flutter(eken.replace(sweep_deg=row["sweep_deg"], mu=row["mu"])).speed
    chunked = sweep(eken, GRID, chunk_size=4, threads=1)
    pd.testing.assert_frame_equal(chunked, table, check_exact=True)
    assert (table["kind"] == "flutter").all()


def test_sweep_without_pandas_returns_a_dict_of_arrays(monkeypatch, eken):
    monkeypatch.setitem(sys.modules, "pandas", None)
    table = sweep("eken-kaya-2015", {"sweep_deg": [0.0, 30.0]})
    assert isinstance(table, dict)
    assert all(isinstance(v, np.ndarray) for v in table.values())
    np.testing.assert_array_equal(table["speed"], [sw.flutter(eken, sweep_deg=s).speed for s in (0.0, 30.0)])


def test_sweep_errors(eken, tmp_path):
    with pytest.raises(ValueError, match="grid"):
        sweep(eken, [("mu", [1.0])])  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"grid\['mu'\]: expected a 1-D array, got shape \(2, 2\)"):
        sweep(eken, {"mu": np.ones((2, 2))})
    with pytest.raises(ValueError, match=r"grid\['mu'\]"):
        sweep(eken, {"mu": ["heavy"]})
    with pytest.raises(ValueError, match="'mass' is not a numeric case field"):
        sweep(eken, {"mass": [1.0]})
    with pytest.raises(ValueError, match="section.mu"):
        sweep(eken, {"mu": [-1.0]})
    with pytest.raises(ValueError, match="what"):
        sweep(eken, {"mu": [30.0]}, what="vg")
    with pytest.raises(ValueError, match="speed_ratio"):
        sweep(eken, {"mu": [30.0]}, what="lco")
    with pytest.raises(ValueError, match="chunk_size"):
        sweep(eken, {"mu": [30.0]}, chunk_size=0)
    with pytest.raises(ValueError, match="case"):
        sweep(3.0, {"mu": [30.0]})  # type: ignore[arg-type]
    path = tmp_path / "c.toml"
    path.write_text(eken.replace(sweep_deg=10.0).to_toml())
    by_file = sweep(path, {"mu": [30.0]})
    assert by_file["speed"][0] == sw.flutter(eken.replace(sweep_deg=10.0, mu=30.0)).speed
    empty = sweep(eken, {"mu": []})
    assert len(empty) == 0 and "speed" in empty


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


def test_results_pickle_for_workers(lee):
    assert pickle.loads(pickle.dumps(lee)) == lee
    f = sw.flutter(lee)
    assert pickle.loads(pickle.dumps(f)).speed == f.speed


def test_cluster_sweep_equals_the_local_run(client, eken):
    assert len(client.nthreads()) == 2
    local = sweep(eken, GRID)
    remote = sweep(eken, GRID, client=client, chunk_size=4)
    pd.testing.assert_frame_equal(remote, local, check_exact=True)
    # The default chunking: four chunks per worker.
    by_default = sweep("eken-kaya-2015", GRID, client=client)
    pd.testing.assert_frame_equal(by_default, local, check_exact=True)


def test_cluster_lco_sweep_equals_the_local_run(client, lee):
    grid = {"gamma_alpha": [20.0, 40.0, 80.0], "sweep_deg": [0.0, 10.0]}
    local = sweep(lee, grid, what="lco", speed_ratio=1.5)
    remote = sweep(lee, grid, client=client, what="lco", speed_ratio=1.5, chunk_size=1)
    pd.testing.assert_frame_equal(remote, local, check_exact=True)
    assert (local["lco_kind"] == "lco").all()
    assert list(local.columns)[-8:] == ["lco_kind", "amplitude_deg", "mean_deg", "plunge_amplitude",
                                        "lco_frequency_ratio", "period_k", "converged", "valid"]  # fmt: skip


def test_cluster_runs_computations_on_workers(client, lee):
    f = client.submit(sw.flutter, lee).result()
    assert isinstance(f, sw.Flutter) and f.speed == sw.flutter(lee).speed
    r = client.submit(sw.bifurcation, lee, np.array([1.2, 1.4])).result()
    np.testing.assert_array_equal(r.alpha_deg, sw.bifurcation(lee, [1.2, 1.4]).alpha_deg)
