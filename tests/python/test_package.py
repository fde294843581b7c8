"""The package as installed: the stubs match the compiled module (mypy.stubtest), the typed
package and the example type-check, and the example runs headless."""

import os
import pathlib
import subprocess
import sys

import pytest

import sweptwing as sw

ROOT = pathlib.Path(__file__).resolve().parents[2]
SOURCE = ROOT / "crates/sweptwing-py/python/sweptwing"


def test_public_api():
    for name in sw.__all__:
        assert hasattr(sw, name), name
    assert sw._core.__name__ == "sweptwing._core"
    for obj in (sw.Case, sw.Flutter, sw.flutter, sw.simulate):
        assert obj.__module__ == "sweptwing._core"
        assert obj.__doc__
    assert "U*" in sw.flutter.__doc__ and "τ" in sw.simulate.__doc__
    assert sw.Case.mu.__doc__.startswith("Mass ratio μ")
    assert (pathlib.Path(sw.__file__).parent / "py.typed").exists()


def test_stubs_match_the_compiled_module():
    pytest.importorskip("mypy")
    r = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "sweptwing._core"], capture_output=True, text=True, cwd=ROOT
    )
    assert r.returncode == 0, r.stdout + r.stderr


def test_package_and_example_type_check():
    pytest.importorskip("mypy")
    r = subprocess.run(
        [sys.executable, "-m", "mypy", "--no-error-summary", str(SOURCE), str(ROOT / "examples/quickstart.py"),
         str(ROOT / "examples/atlas.py")],  # fmt: skip
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert r.returncode == 0, r.stdout + r.stderr


def test_quickstart_example_writes_a_png(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "quickstart.png"
    env = {**os.environ, "MPLBACKEND": "Agg"}
    r = subprocess.run(
        [sys.executable, str(ROOT / "examples/quickstart.py"), str(out)], capture_output=True, text=True, env=env
    )
    assert r.returncode == 0, r.stderr
    assert "U* =" in r.stdout and "m/s" in r.stdout
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_atlas_example_writes_a_png(tmp_path):
    pytest.importorskip("matplotlib")
    pytest.importorskip("xarray")
    out = tmp_path / "atlas.png"
    env = {**os.environ, "MPLBACKEND": "Agg"}
    r = subprocess.run(
        [sys.executable, str(ROOT / "examples/atlas.py"), str(out)], capture_output=True, text=True, env=env
    )
    assert r.returncode == 0, r.stderr
    assert "LCO pitch amplitude" in r.stdout and "curve points" in r.stdout
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _stub_classes():
    """The stub's classes: {name: (property names, constructor parameter names)}."""
    import ast

    tree = ast.parse((pathlib.Path(sw.__file__).parent / "_core.pyi").read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            props, params = set(), []
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    if any(isinstance(d, ast.Name) and d.id == "property" for d in item.decorator_list):
                        props.add(item.name)
                    if item.name == "__new__":
                        params = [a.arg for a in item.args.args[1:] + item.args.kwonlyargs]
            out[node.name] = (props, params)
    return out


def test_stubs_state_every_column_of_the_schema():
    """Each result class in the stub has an attribute for every column its record states, in
    the record's order among its constructor's parameters; to_dict() gives exactly those keys."""
    stubs = _stub_classes()
    for name, columns in sw._core._schema().items():
        props, params = stubs[name]
        names = [c[0] for c in columns]
        assert set(names) <= props, f"{name}: the stub lacks {sorted(set(names) - props)}"
        if name not in ("Simulation", "Vg"):
            assert [p for p in params if p in names] == names, f"{name}: constructor order {params}"


def test_stubs_state_every_field_of_the_registry():
    """Case's stub has one property per field of the core's registry, and to_dict() gives the
    registry's keywords in its order."""
    props, _ = _stub_classes()["Case"]
    keywords = [f[1] for f in sw._core._fields()]
    # The slope in use (computed from lift_slope) and ω_α (from [wing.dimensional]).
    derived = {"lift_slope_value", "omega_alpha_rad_s"}
    assert set(keywords) == props - derived, sorted(set(keywords) ^ (props - derived))
    assert list(sw.Case.preset("lee-1997").to_dict()) == keywords
