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
        [sys.executable, "-m", "mypy", "--no-error-summary", str(SOURCE), str(ROOT / "examples/quickstart.py")],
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
