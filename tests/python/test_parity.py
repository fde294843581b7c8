"""The CLI and Python give the same numbers: for every operation, on a preset, on a swept TOML
case and (where the operation takes a speed) at an absolute speed, the CLI's ``--format json``
equals ``to_dict()`` key by key, values bit for bit, null as None (never NaN or inf).

The CLI binary is the one ``cargo test`` builds (``target/debug/sweptwing``), or
``$SWEPTWING_BIN``.
"""

import json
import math
import os
import struct
import subprocess
from pathlib import Path

import numpy as np
import pytest

import sweptwing as sw

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(os.environ.get("SWEPTWING_BIN", ROOT / "target" / "debug" / "sweptwing"))

pytestmark = pytest.mark.skipif(not BIN.is_file(), reason=f"no CLI binary at {BIN} (run cargo build first)")

SWEPT = """
[section]
mu = 37.8
[springs]
gamma_alpha = 40.0
gamma_xi = 2.0
[wing]
sweep_deg = 45.0
[aero]
lift_slope = "3d"
"""


@pytest.fixture(scope="module")
def swept(tmp_path_factory) -> str:
    p = tmp_path_factory.mktemp("parity") / "swept.toml"
    p.write_text(SWEPT)
    return str(p)


def cli(*args: str):
    r = subprocess.run([str(BIN), *args, "--format", "json"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def bits(x: float) -> bytes:
    return struct.pack("<d", float(x))


def same(a, b, where: str) -> None:
    """One JSON value against one Python value, exactly."""
    if a is None:
        assert b is None, f"{where}: JSON null, Python {b!r}"
        return
    assert b is not None, f"{where}: JSON {a!r}, Python None"
    if isinstance(a, bool) or isinstance(b, (bool, np.bool_)):
        assert bool(a) == bool(b) and isinstance(a, bool), f"{where}: {a!r} != {b!r}"
    elif isinstance(a, str):
        assert a == b, f"{where}: {a!r} != {b!r}"
    elif isinstance(a, int) and isinstance(b, (int, np.integer)):
        assert a == int(b), f"{where}: {a!r} != {b!r}"
    else:
        assert math.isfinite(float(b)), f"{where}: Python {b!r} is not finite"
        assert bits(a) == bits(b), f"{where}: JSON {a!r} != Python {float(b)!r}"


def assert_parity(json_value, py_dict: dict, what: str) -> None:
    if isinstance(json_value, dict):
        assert list(json_value) == list(py_dict), f"{what}: keys {list(json_value)} != {list(py_dict)}"
        for k, v in json_value.items():
            same(v, py_dict[k], f"{what}.{k}")
        return
    keys = list(py_dict)
    for row in json_value:
        assert list(row) == keys, f"{what}: keys {list(row)} != {keys}"
    for k in keys:
        col = list(py_dict[k])
        assert len(col) == len(json_value), f"{what}.{k}: {len(col)} values, {len(json_value)} rows"
        for i, (row, v) in enumerate(zip(json_value, col)):
            same(row[k], v, f"{what}[{i}].{k}")


def test_flutter(swept):
    for case in ["lee-1997", swept, "goland"]:
        assert_parity(cli("flutter", "--case", case), sw.flutter(case).to_dict(), f"flutter {case}")
        assert_parity(
            cli("flutter", "--case", case, "--aero", "theodorsen"),
            sw.flutter(case, aero="theodorsen").to_dict(),
            f"flutter --aero theodorsen {case}",
        )
    # A case that is stable up to the search limit.
    assert_parity(
        cli("flutter", "--case", "lee-1997", "--max-speed", "2"),
        sw.flutter("lee-1997", max_speed=2.0).to_dict(),
        "flutter stable",
    )


def test_flutter_sweep(swept):
    for case in ["lee-1997", swept, "hale-patil-2001"]:
        assert_parity(
            cli("flutter-sweep", "--case", case, "--sweep-deg=-30:60:15"),
            sw.flutter_sweep(case, np.arange(-30.0, 61.0, 15.0)).to_dict(),
            f"flutter-sweep {case}",
        )


def test_flutter_modes(swept):
    for case in [swept, "goland"]:
        assert_parity(
            cli("flutter-modes", "--case", case, "--max-modes", "3"),
            sw.flutter_modes(case, 3).to_dict(),
            f"flutter-modes {case}",
        )
    # Several modes through --modes and through the case's fields.
    several = sw.Case.preset("goland").replace(bending_modes=2, torsion_modes=3)
    for aero in ["jones", "theodorsen"]:
        assert_parity(
            cli("flutter", "--case", "goland", "--modes", "2+3", "--aero", aero),
            sw.flutter(several, aero=aero).to_dict(),
            f"flutter --modes 2+3 --aero {aero}",
        )
    assert_parity(
        cli("vg", "--case", "goland", "--modes", "2+3", "--speeds", "0.5:2:4"),
        sw.vg(several, np.linspace(0.5, 2.0, 4)).to_dict(),
        "vg --modes 2+3",
    )


def test_vg(swept):
    for case in ["lee-1997", swept]:
        assert_parity(
            cli("vg", "--case", case, "--speeds", "0.5:8:6"),
            sw.vg(case, np.linspace(0.5, 8.0, 6)).to_dict(),
            f"vg {case}",
        )


def test_simulate(swept):
    for case, speed in [("lee-1997", ["--speed-ratio", "1.5"]), (swept, ["--speed-ratio", "1.2"]), ("lee-1997", ["--speed", "7.5"])]:
        kw = {"speed_ratio": float(speed[1])} if speed[0] == "--speed-ratio" else {"speed": float(speed[1])}
        j = cli("simulate", "--case", case, *speed, "--tau-end", "20", "--every", "7")
        assert_parity(j, sw.simulate(case, tau_end=20.0, every=7, **kw).to_dict(), f"simulate {case} {speed}")
    # Several modes: the 16-state model, the tip columns.
    several = sw.Case(sweep_deg=30.0, bending_modes=2, torsion_modes=2)
    j = cli("simulate", "--sweep-deg", "30", "--modes", "2+2", "--speed-ratio", "1.2", "--tau-end", "20", "--every", "7")
    assert_parity(j, sw.simulate(several, speed_ratio=1.2, tau_end=20.0, every=7).to_dict(), "simulate --modes 2+2")


def test_lco(swept):
    for case, speed in [("lee-1997", ["--speed-ratio", "1.5"]), (swept, ["--speed-ratio", "1.2"]), ("lee-1997", ["--speed", "7.5"])]:
        kw = {"speed_ratio": float(speed[1])} if speed[0] == "--speed-ratio" else {"speed": float(speed[1])}
        assert_parity(cli("lco", "--case", case, *speed), sw.lco(case, **kw).to_dict(), f"lco {case} {speed}")
    # A divergent run: nulls, not inf.
    lin = {"gamma_alpha": 0.0, "gamma_xi": 0.0}
    case = sw.Case.preset("lee-1997").replace(**lin)
    d = case.to_toml()
    p = Path(swept).with_name("linear.toml")
    p.write_text(d)
    assert_parity(cli("lco", "--case", str(p), "--speed-ratio", "1.2"), sw.lco(case, 1.2).to_dict(), "lco divergent")
    several = sw.Case(sweep_deg=30.0, bending_modes=2, torsion_modes=2)
    j = cli("lco", "--sweep-deg", "30", "--modes", "2+2", "--speed-ratio", "1.2")
    assert_parity(j, sw.lco(several, speed_ratio=1.2).to_dict(), "lco --modes 2+2")


def test_hb(swept):
    for case, speed in [("lee-1997", ["--speed-ratio", "1.5"]), (swept, ["--speed-ratio", "1.2"]), ("lee-1997", ["--speed", "7.5"])]:
        kw = {"speed_ratio": float(speed[1])} if speed[0] == "--speed-ratio" else {"speed": float(speed[1])}
        j = cli("hb", "--case", case, *speed, "--harmonics", "5", "--all-harmonics")
        py = sw.harmonic_balance(case, harmonics=5, all_harmonics=True, **kw).to_dict()
        assert_parity(j, py, f"hb {case} {speed}")
    # Several modes: the condensed balance with Hill's stability.
    several = sw.Case(sweep_deg=30.0, bending_modes=2, torsion_modes=2)
    j = cli("hb", "--sweep-deg", "30", "--modes", "2+2", "--speed-ratio", "1.2")
    assert_parity(j, sw.harmonic_balance(several, speed_ratio=1.2).to_dict(), "hb --modes 2+2")


def test_branch(swept, tmp_path):
    # The Goland wing with a hardening pitch spring: a dimensional branch, frequencies in rad/s and Hz.
    goland = tmp_path / "goland-cubic.toml"
    goland.write_text(sw.Case.preset("goland").replace(gamma_alpha=3.0).to_toml())
    for case in ["lee-1997", swept, str(goland)]:
        j = cli("branch", "--case", case, "--to", "1.4", "--harmonics", "5")
        assert_parity(j, sw.branch(case, to=1.4, harmonics=5).to_dict(), f"branch {case}")
    assert all(row["frequency_rad_s"] is not None for row in j)
    # Several modes, with the stability of the full state.
    j = cli("branch", "--case", str(goland), "--modes", "2+2", "--to", "1.3", "--harmonics", "5")
    py = sw.branch(sw.Case.from_toml(str(goland)).replace(bending_modes=2, torsion_modes=2), to=1.3, harmonics=5)
    assert_parity(j, py.to_dict(), "branch --modes 2+2")
    assert any(row["stable"] is not None for row in j)
    # Several modes from a speed, with pitch freeplay.
    freeplay = tmp_path / "eken-freeplay.toml"
    freeplay.write_text(
        sw.Case.preset("eken-kaya-2015")
        .replace(gamma_alpha=0.0, gamma_xi=0.0, pitch_kind="piecewise", pitch_gap_start_deg=-0.25, pitch_gap_width_deg=0.5)
        .to_toml()
    )
    j = cli("branch", "--case", str(freeplay), "--modes", "2+2", "--from", "0.9", "--to", "0.7", "--harmonics", "5")
    py = sw.branch(
        sw.Case.from_toml(str(freeplay)).replace(bending_modes=2, torsion_modes=2), from_=0.9, to=0.7, harmonics=5
    )
    assert_parity(j, py.to_dict(), "branch --modes 2+2 --from 0.9")


def test_jumps(swept):
    for case in ["lee-1997", swept]:
        j = cli("jumps", "--case", case, "--to", "1.3", "--step", "0.1", "--harmonics", "5")
        assert_parity(j, sw.jumps(case, to=1.3, step=0.1, harmonics=5).to_dict(), f"jumps {case}")
    j = cli("jumps", "--sweep-deg", "30", "--modes", "2+2", "--to", "1.2", "--step", "0.1", "--harmonics", "5")
    py = sw.jumps(sw.Case.preset("eken-kaya-2015").replace(sweep_deg=30.0, bending_modes=2, torsion_modes=2),
                  to=1.2, step=0.1, harmonics=5)
    assert_parity(j, py.to_dict(), "jumps --modes 2+2")


def test_bifurcation(swept):
    ratios = np.linspace(1.1, 1.3, 3)
    for case in ["lee-1997", swept]:
        for direction in ["up", "from-rest"]:
            j = cli(
                "bifurcation", "--case", case, "--from", "1.1", "--to", "1.3", "--points", "3",
                "--direction", direction, "--tau-end", "600",
            )
            py = sw.bifurcation(case, ratios, direction, tau_end=600.0).to_dict()
            assert_parity(j, py, f"bifurcation {case} {direction}")


def test_maps_with_several_modes():
    """atlas --modes 2+2 (with and without --stability) and bifurcation --modes 2+2 (continued,
    from rest and batched) on tiny grids: the several-mode runs, the same through both."""
    several = sw.Case.preset("eken-kaya-2015").replace(bending_modes=2, torsion_modes=2)
    base = ["--case", "eken-kaya-2015", "--modes", "2+2"]
    args = ["atlas", *base, "--param", "sweep_deg=30,60", "--speed-ratio", "0.9,1.2", "--tau-end", "3000"]
    py = sw._core.atlas(several, ("sweep_deg", [30.0, 60.0]), speed_ratio=[0.9, 1.2], tau_end=3000.0).to_dict()
    assert py["kind"] == ["equilibrium", "lco", "equilibrium", "lco"]
    assert_parity(cli(*args), py, "atlas --modes 2+2")
    args = ["atlas", *base, "--param", "sweep_deg=30", "--speed-ratio", "1.2", "--stability"]
    py = sw._core.atlas(several, ("sweep_deg", [30.0]), speed_ratio=[1.2], stability=True).to_dict()
    assert py["stable"] == [True]
    assert_parity(cli(*args), py, "atlas --modes 2+2 --stability")
    ratios = np.linspace(1.1, 1.3, 3)
    for direction, batched in [("up", False), ("from-rest", False), ("from-rest", True)]:
        args = ["bifurcation", *base, "--from", "1.1", "--to", "1.3", "--points", "3", "--direction", direction,
                "--tau-end", "1200", *(["--batched"] if batched else [])]  # fmt: skip
        py = sw.bifurcation(several, ratios, direction, tau_end=1200.0, batched=batched).to_dict()
        assert len(py["alpha_deg"]) >= 3
        assert_parity(cli(*args), py, f"bifurcation --modes 2+2 {direction} batched={batched}")


def cli_csv(*args: str):
    r = subprocess.run([str(BIN), *args, "--format", "csv"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    import csv
    import io

    return list(csv.DictReader(io.StringIO(r.stdout)))


def same_cell(cell: str, value, where: str) -> None:
    """One CSV cell against one value of the DataFrame (or Dataset): empty for null (NaN or
    None), true/false, integers and names as written, numbers bit for bit."""
    if cell == "":
        assert value is None or (isinstance(value, float) and math.isnan(value)), f"{where}: CSV empty, {value!r}"
    elif cell in ("true", "false"):
        assert isinstance(value, (bool, np.bool_)) and bool(value) == (cell == "true"), f"{where}: {cell} != {value!r}"
    elif isinstance(value, str):
        assert cell == value, f"{where}: {cell!r} != {value!r}"
    elif isinstance(value, (int, np.integer)):
        assert int(cell) == int(value), f"{where}: {cell} != {value!r}"
    else:
        assert bits(float(cell)) == bits(value), f"{where}: CSV {cell} != Python {float(value)!r}"


@pytest.mark.parametrize("speeds", [("--speed-ratio", "speed_ratio", "1.1,1.5"), ("--speed", "speed", "7,9.5")])
def test_atlas(swept, speeds, monkeypatch):
    """The atlas as CSV and as Python's DataFrame (and Dataset): row by row, cell by cell; and
    its JSON against to_dict()."""
    pd = pytest.importorskip("pandas")
    option, keyword, values = speeds
    ratios = [float(v) for v in values.split(",")]
    for case, param in [("lee-1997", ("sweep_deg", "0,30")), (swept, ("gamma_alpha", "20,80"))]:
        args = ["atlas", "--case", case, "--param", f"{param[0]}={param[1]}", option, values, "--tau-end", "3000"]
        grid = (param[0], [float(v) for v in param[1].split(",")])
        kw = {keyword: ratios, "tau_end": 3000.0}
        assert_parity(cli(*args), sw._core.atlas(case, grid, **kw).to_dict(), f"atlas {case} {option}")
        rows = cli_csv(*args)
        with monkeypatch.context() as m:
            m.setitem(__import__("sys").modules, "xarray", None)
            df = sw.atlas(case, grid, **kw)
        assert isinstance(df, pd.DataFrame)
        assert list(rows[0]) == list(df.columns)
        assert len(rows) == len(df) == 4
        for i, row in enumerate(rows):
            for k, cell in row.items():
                same_cell(cell, df[k].iloc[i], f"atlas {case} {option} [{i}].{k}")
        xr = pytest.importorskip("xarray")
        ds = sw.atlas(case, grid, **kw)
        assert isinstance(ds, xr.Dataset)
        for i, row in enumerate(rows):
            point = ds.isel({param[0]: i // 2, keyword: i % 2})
            for k, cell in row.items():
                value = point[k].item()
                same_cell(cell, value, f"atlas dataset {case} {option} [{i}].{k}")


def test_curves():
    """The curves as JSON and as Python's result object, value for value."""
    args = ["curves", "--case", "eken-kaya-2015", "--param", "sweep_deg=40:60", "--seeds", "3"]
    py = sw._core.curves("eken-kaya-2015", ("sweep_deg", (40.0, 60.0)), seeds=3).to_dict()
    assert len(py["curve"]) > 0
    assert_parity(cli(*args), py, "curves")


def test_curves_with_several_modes():
    """curves --modes 2+2 and sw._core.curves on the 2+2 case: the Hopf, fold and
    symmetry-breaking curves of the condensed balance, value for value."""
    # 40 points a curve: the 2+2 torus curve alone would take 400 (most of the run) for nothing
    # more to compare.
    args = ["curves", "--case", "eken-kaya-2015", "--modes", "2+2", "--param", "sweep_deg=55:60", "--seeds", "2",
            "--to", "1.24", "--max-points", "40"]  # fmt: skip
    several = sw.Case.preset("eken-kaya-2015").replace(bending_modes=2, torsion_modes=2)
    py = sw._core.curves(several, ("sweep_deg", (55.0, 60.0)), seeds=2, to=1.24, max_points=40).to_dict()
    assert {"hopf", "fold", "branch-point"} <= set(py["curve"])
    assert_parity(cli(*args), py, "curves --modes 2+2")


def test_atlas_with_stability():
    args = ["atlas", "--case", "lee-1997", "--param", "sweep_deg=0,30", "--speed-ratio", "1.5,2", "--stability",
            "--tau-end", "5000"]  # fmt: skip
    py = sw._core.atlas("lee-1997", ("sweep_deg", [0.0, 30.0]), speed_ratio=[1.5, 2.0], stability=True, tau_end=5000.0)
    assert "leading_multiplier" in py.to_dict()
    assert_parity(cli(*args), py.to_dict(), "atlas --stability")


def test_lco_lyapunov():
    """lco --lyapunov and sw.lco(lyapunov=True): the same exponent, bit for bit."""
    j = cli("lco", "--case", "lee-1997", "--speed-ratio", "1.5", "--lyapunov")
    py = sw.lco("lee-1997", 1.5, lyapunov=True)
    same(j["lyapunov"], py.lyapunov, "lco --lyapunov")
    assert_parity({k: v for k, v in j.items() if k != "lyapunov"}, py.to_dict(), "lco --lyapunov (the rest)")
    # Several modes: Benettin on the 16-state model.
    several = sw.Case(sweep_deg=30.0, bending_modes=2, torsion_modes=2)
    j = cli("lco", "--sweep-deg", "30", "--modes", "2+2", "--speed-ratio", "1.2", "--lyapunov")
    py = sw.lco(several, speed_ratio=1.2, lyapunov=True)
    same(j["lyapunov"], py.lyapunov, "lco --modes 2+2 --lyapunov")
    assert_parity({k: v for k, v in j.items() if k != "lyapunov"}, py.to_dict(), "lco --modes 2+2 --lyapunov (the rest)")


def test_equilibria(tmp_path):
    """sweptwing equilibria and sw.equilibria: the same rows, on the freeplay preset (a
    continuum across the gap), on a preloaded bilinear case from a file (isolated points) and on
    a cubic case, by speed ratio and by speed."""
    bilinear = tmp_path / "bilinear.toml"
    bilinear.write_text(
        sw.Case.preset("lee-1997-freeplay")
        .replace(a=-0.3, pitch_inner_ratio=0.3, pitch_preload_deg=0.2)
        .to_toml()
    )
    for case, args, kwargs in [
        ("lee-1997-freeplay", ["--speed-ratio", "0.55"], {"speed_ratio": 0.55}),
        (str(bilinear), ["--speed-ratio", "0.8"], {"speed_ratio": 0.8}),
        ("lee-1997", ["--speed", "3"], {"speed": 3.0}),
    ]:
        py = sw.equilibria(case, **kwargs).to_dict()
        assert len(py["what"]) > 0
        assert_parity(cli("equilibria", "--case", case, *args), py, f"equilibria {case}")


def test_validity_flag():
    """A small orbit (1.03 U_L, about 9°) is within the model's 15° validity, a large one
    (1.2 U_L, about 26°) is not; the CLI and Python agree, record by record."""
    assert sw.MAX_VALID_PITCH_DEG == 15.0
    for ratio, valid in [(1.03, True), (1.2, False)]:
        r = sw.lco("eken-kaya-2015", speed_ratio=ratio)
        assert r.valid is valid and (abs(r.mean_deg) + r.amplitude_deg <= 15.0) is valid, ratio
        j = cli("lco", "--speed-ratio", str(ratio))
        assert j["valid"] is valid
        assert_parity(j, r.to_dict(), f"lco {ratio}")
        h = sw.harmonic_balance("eken-kaya-2015", speed_ratio=ratio)
        assert h.valid is valid and cli("hb", "--speed-ratio", str(ratio))["valid"] is valid
    b = sw.branch("eken-kaya-2015", to=1.5, stability=False)
    assert b.valid.dtype == np.bool_ and b.valid[0] and not b.valid[-1]
    np.testing.assert_array_equal(b.valid, np.abs(b.mean_deg) + b.amplitude_deg <= 15.0)
    assert [row["valid"] for row in cli("branch", "--to", "1.5", "--no-stability")] == b.valid.tolist()
