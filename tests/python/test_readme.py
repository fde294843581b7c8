"""The README's numbers agree with each other and with what sweptwing computes.

Every decimal number in README.md (and every percentage) must be accounted for here, one of:
- computed: sweptwing computes it now, and it must equal the README's figure to the digits the
  README quotes (``CLAIMS``);
- a case value: a number of a TOML example, equal to the built-in case's field (``CASE_VALUES``);
- quoted from a file: a measured figure of a test or of BENCHMARKS.md, which must contain it
  (``QUOTED``);
- an input: an argument or setting of a command shown, a version, a licence (``INPUTS``).
A number added to the README without an entry here fails ``test_every_readme_number_is_accounted_for``.
"""

import csv
import json
import os
import re
import subprocess
import tempfile
import tomllib
from functools import lru_cache
from pathlib import Path
from typing import Callable, Dict, List

import numpy as np
import pytest

import sweptwing as sw

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()
BIN = Path(os.environ.get("SWEPTWING_BIN", ROOT / "target" / "debug" / "sweptwing"))

#: A decimal number, or any number followed by a percent sign (not part of a word, a version
#: such as 0.1.0, a path or a date).
NUMBER = re.compile(r"(?<![\w.\-/])(?:\d+\.\d+(?: ?%)?|\d+ ?%)(?![\w%]|\.\d)")


def readme_numbers() -> List[str]:
    return sorted({m.group(0).replace(" %", "%") for m in NUMBER.finditer(README)})


def rounds_to(value: float, shown: str) -> bool:
    """Whether ``value`` printed with as many decimals as ``shown`` gives ``shown``."""
    text = shown.rstrip("%")
    decimals = len(text.split(".")[1]) if "." in text else 0
    return f"{value:.{decimals}f}" == text


# ---- what sweptwing computes -----------------------------------------------------------------


@lru_cache(maxsize=None)
def lee_folds() -> List[float]:
    """The lee-1997 branch's folds with 21 odd harmonics (converged to 1e-4), lowest first."""
    b = sw.branch("lee-1997", to=3.0, harmonics=21, stability=False)
    return sorted(float(r) for r, l in zip(b.speed_ratio, b.label) if l == "fold")


@lru_cache(maxsize=None)
def freeplay_branch() -> Dict[str, List[float]]:
    """`sweptwing branch --case lee-1997-freeplay --from 0.85 --to 0.02 --harmonics 15`."""
    b = sw.branch("lee-1997-freeplay", from_=0.85, to=0.02, harmonics=15)
    labels: Dict[str, List[float]] = {}
    for r, l in zip(b.speed_ratio, b.label):
        if l is not None:
            labels.setdefault(l, []).append(float(r))
    labels["end"] = [float(b.speed_ratio[-1])]
    assert b.end == "grazing"
    return labels


@lru_cache(maxsize=None)
def modes(case: str) -> Dict[str, List[float]]:
    return sw.flutter_modes(case, max_modes=4).to_dict()


@lru_cache(maxsize=None)
def validation() -> List[dict]:
    if not BIN.is_file():
        pytest.skip(f"no CLI binary at {BIN} (run cargo build first)")
    r = subprocess.run([str(BIN), "validate", "--format", "json"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def compared(source: str, case: str, quantity: str, setting: str, column: str) -> float:
    rows = [r for r in validation() if r["source"].startswith(source) and r["case"] == case
            and r["quantity"] == quantity and setting in r["setting"]]
    assert len(rows) == 1, (source, case, quantity, setting, rows)
    return float(rows[0][column])


@lru_cache(maxsize=None)
def quick_reproduce() -> Path:
    """`sweptwing reproduce --quick` into a temporary directory, once."""
    if not BIN.is_file():
        pytest.skip(f"no CLI binary at {BIN} (run cargo build first)")
    out = Path(tempfile.mkdtemp(prefix="sweptwing-readme-"))
    r = subprocess.run([str(BIN), "reproduce", "--quick", "--out", str(out)], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    return out


def csv_rows(name: str) -> List[Dict[str, str]]:
    with open(quick_reproduce() / name, newline="") as f:
        return list(csv.DictReader(f))


def symmetry_breaking(modes_: str) -> float:
    (row,) = [r for r in csv_rows("symmetry_breaking_modes.csv") if r["modes"] == modes_]
    return float(row["branch_point_ratio"])


def table2_modes_60_3d(column: str) -> float:
    (row,) = [r for r in csv_rows("table2_modes.csv") if float(r["sweep_deg"]) == 60.0 and r["lift_slope"] == "3d"]
    return float(row[column])


#: The speed of sound at sea level in the International Standard Atmosphere, m/s (ISO 2533).
SEA_LEVEL_SPEED_OF_SOUND_M_S = 340.294


@lru_cache(maxsize=None)
def validity_crossing(sweep: float) -> tuple:
    """`sweptwing branch --to 1.3 --no-stability [--sweep-deg S]`: the last point within 15° of
    peak pitch and the first beyond it, (speed ratio, peak) each."""
    b = sw.branch("eken-kaya-2015", to=1.3, stability=False, sweep_deg=sweep)
    peak = np.asarray(b.amplitude_deg) + np.abs(np.asarray(b.mean_deg))
    i = int(np.argmax(peak > sw.MAX_VALID_PITCH_DEG))
    assert i > 0 and not b.valid[i] and b.valid[i - 1]
    return (float(b.speed_ratio[i - 1]), float(peak[i - 1])), (float(b.speed_ratio[i]), float(peak[i]))


def eken(sweep: float, slope: str, **kw) -> sw.Flutter:
    return sw.flutter("eken-kaya-2015", sweep_deg=sweep, lift_slope=slope, **kw)


def table(case: str, modes_: str, column: str) -> float:
    m = modes(case)
    return float(m[column][m["modes"].index(modes_)])


#: README figure -> the computations it must equal (each to the README's digits). A figure that
#: appears in several places lists each meaning.
CLAIMS: Dict[str, List[Callable[[], float]]] = {
    # The Python example and the flutter table.
    "3.6958": [lambda: sw.flutter("eken-kaya-2015", sweep_deg=30.0).speed],
    "104.07": [lambda: sw.flutter("eken-kaya-2015", sweep_deg=30.0).velocity_m_s],
    "1.85": [lambda: lee_folds()[0]],
    "2.35": [lambda: lee_folds()[-1]],
    "6.25662": [lambda: sw.flutter("lee-1997", aero="theodorsen").speed],
    "0.52326": [lambda: sw.flutter("lee-1997", aero="theodorsen").frequency_ratio],
    "6.28509": [lambda: sw.flutter("lee-1997").speed],
    "0.52823": [lambda: sw.flutter("lee-1997").frequency_ratio],
    "6.285092": [lambda: sw.flutter("lee-1997").speed],
    "0.528225": [lambda: sw.flutter("lee-1997").frequency_ratio],
    "95.745": [lambda: eken(0.0, "2pi").velocity_m_s],
    "103.42": [lambda: eken(0.0, "3d").velocity_m_s],
    "8.1357": [lambda: sw.lco("lee-1997", speed_ratio=1.5).amplitude_deg],
    "0.69199": [lambda: sw.lco("lee-1997", speed_ratio=1.5).frequency_ratio],
    # "the known 6 % first-harmonic frequency error at H = 1"
    "6%": [lambda: 100 * (sw.harmonic_balance("lee-1997", speed_ratio=1.5, harmonics=1).frequency_ratio
                          / sw.lco("lee-1997", speed_ratio=1.5).frequency_ratio - 1)],
    # The freeplay branch's labels.
    "0.683": [lambda: freeplay_branch()["branch-point"][0]],
    "0.194": [lambda: freeplay_branch()["branch-point"][1]],
    "0.133": [lambda: freeplay_branch()["neimark-sacker"][0]],
    "0.1310": [lambda: freeplay_branch()["fold"][0]],
    "0.1691": [lambda: freeplay_branch()["end"][0]],
    # The Goland wing by `flutter` and the modes table.
    "137.5": [lambda: table("goland", "1+1", "velocity_m_s")],
    "69.4": [lambda: table("goland", "1+1", "frequency_rad_s")],
    "137.1": [lambda: table("goland", "1+1", "velocity_m_s_theodorsen")],
    "137.51": [lambda: table("goland", "1+1", "velocity_m_s")],
    "69.35": [lambda: table("goland", "1+1", "frequency_rad_s")],
    "137.11": [lambda: table("goland", "1+1", "velocity_m_s_theodorsen")],
    "70.03": [lambda: table("goland", "1+1", "frequency_rad_s_theodorsen")],
    "137.63": [lambda: table("goland", "2+2", "velocity_m_s")],
    "69.40": [lambda: table("goland", "2+2", "frequency_rad_s"), lambda: table("goland", "4+4", "frequency_rad_s")],
    "137.26": [lambda: table("goland", "2+2", "velocity_m_s_theodorsen"),
               lambda: table("goland", "4+4", "velocity_m_s_theodorsen")],
    "70.07": [lambda: table("goland", "2+2", "frequency_rad_s_theodorsen"),
              lambda: table("goland", "4+4", "frequency_rad_s_theodorsen")],
    "137.64": [lambda: table("goland", "4+4", "velocity_m_s")],
    "33.59": [lambda: table("hale-patil-2001", "1+1", "velocity_m_s")],
    "21.18": [lambda: table("hale-patil-2001", "1+1", "frequency_rad_s")],
    "33.54": [lambda: table("hale-patil-2001", "1+1", "velocity_m_s_theodorsen")],
    "21.46": [lambda: table("hale-patil-2001", "1+1", "frequency_rad_s_theodorsen")],
    "32.64": [lambda: table("hale-patil-2001", "2+2", "velocity_m_s")],
    "22.08": [lambda: table("hale-patil-2001", "2+2", "frequency_rad_s")],
    "32.49": [lambda: table("hale-patil-2001", "2+2", "velocity_m_s_theodorsen")],
    "22.39": [lambda: table("hale-patil-2001", "2+2", "frequency_rad_s_theodorsen")],
    "32.66": [lambda: table("hale-patil-2001", "4+4", "velocity_m_s")],
    "22.07": [lambda: table("hale-patil-2001", "4+4", "frequency_rad_s")],
    "32.51": [lambda: table("hale-patil-2001", "4+4", "velocity_m_s_theodorsen")],
    "22.37": [lambda: table("hale-patil-2001", "4+4", "frequency_rad_s_theodorsen")],
    # The literature, as `sweptwing validate` states it.
    "137.2": [lambda: compared("Goland", "goland", "flutter speed", "Theodorsen", "theirs")],
    "70.7": [lambda: compared("Goland", "goland", "flutter frequency", "Theodorsen", "theirs")],
    "32.21": [lambda: compared("Patil", "hale-patil-2001", "flutter speed", "Theodorsen", "theirs")],
    "22.61": [lambda: compared("Patil", "hale-patil-2001", "flutter frequency", "Theodorsen", "theirs")],
    # "within 0.04 % (Goland) and 0.9 % (HALE) of the literature's speeds and 0.9 % and 1.0 % of
    # their frequencies"
    "0.04%": [lambda: compared("Goland", "goland", "flutter speed", "Theodorsen", "difference_pct")],
    "0.9%": [lambda: compared("Patil", "hale-patil-2001", "flutter speed", "Theodorsen", "difference_pct"),
             lambda: -compared("Goland", "goland", "flutter frequency", "Theodorsen", "difference_pct")],
    "1.0%": [lambda: -compared("Patil", "hale-patil-2001", "flutter frequency", "Theodorsen", "difference_pct")],
    # Table 2's swept rows "within 3 %": the largest difference, rounded up.
    "3%": [lambda: float(np.ceil(max(abs(r["difference_pct"]) for r in validation()
                                     if r["source"].startswith("Eken")))),
           ],
    # "the paper's agreement with Barmby's experiment (2 % with one mode) does not survive the
    # converged model (15 %)"; "three modes of each lower the flutter speed by 15 %"; and the
    # Lorenz exponent "within 2 %" (a test's bound, in QUOTED too).
    "2%": [lambda: max(abs(r["difference_pct"]) for r in validation() if r["source"].startswith("Barmby"))],
    "15%": [lambda: -table2_modes_60_3d("change_3_3_pct"),
            lambda: 100 * (1 - table2_modes_60_3d("modes_3_3_m_s")
                           / compared("Barmby", "eken-kaya-2015", "flutter speed", "60°", "theirs"))],
    # Limitations: Mach numbers at sea level, the paper's wing normal to the elastic axis, the
    # small-angle errors at the 15° limit, where the paper's LCOs pass it.
    "0.40": [lambda: table("goland", "1+1", "velocity_m_s") / SEA_LEVEL_SPEED_OF_SOUND_M_S],
    "0.30": [lambda: eken(0.0, "3d").velocity_m_s / SEA_LEVEL_SPEED_OF_SOUND_M_S],
    "103.4": [lambda: eken(0.0, "3d").velocity_m_s],
    "156.1": [lambda: eken(60.0, "3d").velocity_m_s],
    "78.0": [lambda: eken(60.0, "3d").velocity_m_s * np.cos(np.radians(60.0))],
    "1.1%": [lambda: 100 * (1 - np.sin(np.radians(15.0)) / np.radians(15.0))],
    "3.4%": [lambda: 100 * (1 - np.cos(np.radians(15.0)))],
    "1.075": [lambda: validity_crossing(0.0)[0][0]],
    "14.9": [lambda: validity_crossing(0.0)[0][1]],
    "1.103": [lambda: validity_crossing(0.0)[1][0]],
    "17.7": [lambda: validity_crossing(0.0)[1][1]],
    "1.055": [lambda: validity_crossing(60.0)[0][0]],
    "1.079": [lambda: validity_crossing(60.0)[1][0]],
    # The 60° symmetry breaking with 1+1, 2+2, 3+3 modes (reproduce --quick; H = 7 and 9 agree to
    # these digits).
    "1.22": [lambda: symmetry_breaking("2+2")],
    "1.68": [lambda: symmetry_breaking("1+1")],
    "1.23": [lambda: symmetry_breaking("3+3")],
}


def _case(name: str) -> dict:
    return sw.Case.preset(name).to_dict()


#: A value of a TOML example -> (built-in case, keyword) it shows.
CASE_VALUES = {
    "37.8": ("eken-kaya-2015", "mu"),
    "28.1587": ("eken-kaya-2015", "b_omega_alpha"),
    "1.875104068711961": ("goland", "bending_root"),
    "6.096": ("goland", "semi_span_m"),
    "1.8288": ("goland", "chord_m"),
    "0.33": ("goland", "elastic_axis"),
    "0.43": ("goland", "centre_of_gravity"),
    "35.71": ("goland", "mass_per_length_kg_m"),
    "8.64": ("goland", "inertia_per_length_kg_m"),
    "1.225": ("goland", "air_density_kg_m3"),
}

#: A measured figure -> the files (tests or BENCHMARKS.md) that hold it.
QUOTED = {
    "3.97": ["BENCHMARKS.md"],  # observed order of the located RK4
    "4.00": ["BENCHMARKS.md"],
    "0.08": ["BENCHMARKS.md"],  # the orders when stepping over the switches
    "3.15": ["BENCHMARKS.md"],
    "2.033091": ["tests/freeplay.rs"],  # the describing function
    "0.3653424": ["tests/freeplay.rs"],
    "0.5719562": ["tests/freeplay.rs"],
    "0.906": ["tests/lyapunov.rs"],  # Lorenz
    "2%": ["tests/lyapunov.rs"],
    "2.17": ["scripts/wheel"],  # the wheel's glibc, the manylinux policy auditwheel checks
}

#: Figures of the freeplay diagram's description, held by
#: ``test_freeplay_diagram_as_the_readme_describes_it`` (0.25 and 0.33 too, listed as inputs).
DESCRIBED = {"0.69", "0.48"}

#: Inputs: settings of the commands and examples shown, versions, the licence.
INPUTS = {
    "1.89",  # Rust version (checked against Cargo.toml below)
    "3.9",  # Python version (checked against pyproject.toml below)
    "2.0",  # Apache License 2.0
    "30.0", "45.0", "1.0", "0.0", "0.5", "0.25",  # sweep, initial pitch, freeplay gap of the TOML examples
    "0.9", "2.6", "0.05", "3.0", "0.85", "0.02", "1.5", "0.4", "0.75", "0.80", "0.2", "0.99", "0.55",
    "0.72",  # a figure's speed range
    "1.1", "1.2", "1.3",  # speed ratios of the examples shown
    "0.3",  # the Mach number below which incompressible flow holds, the usual engineering rule
}


def test_every_readme_number_is_accounted_for():
    known = set(CLAIMS) | set(CASE_VALUES) | set(QUOTED) | INPUTS | DESCRIBED
    missing = [n for n in readme_numbers() if n not in known]
    assert not missing, f"README numbers with no entry in tests/python/test_readme.py: {missing}"
    stale = sorted(n for n in known if n not in readme_numbers())
    assert not stale, f"entries for numbers the README no longer has: {stale}"


@pytest.mark.parametrize("shown", sorted(CLAIMS))
def test_readme_figure_is_what_sweptwing_computes(shown):
    for compute in CLAIMS[shown]:
        value = float(compute())
        if shown.endswith("%"):
            value = abs(value)
        assert rounds_to(value, shown), f"README says {shown}, sweptwing computes {value!r}"


def test_readme_toml_examples_are_the_built_in_cases():
    for shown, (case, keyword) in CASE_VALUES.items():
        value = _case(case)[keyword]
        assert float(shown) == value, f"README's {shown} for {case}.{keyword}, the case has {value}"


def test_readme_quoted_figures_are_in_their_files():
    for shown, files in QUOTED.items():
        text = shown.replace("%", "")
        for f in files:
            assert text in (ROOT / f).read_text(), f"README quotes {shown} from {f}, which does not contain it"


def test_readme_versions():
    cargo = tomllib.loads((ROOT / "Cargo.toml").read_text())
    assert cargo["workspace"]["package"]["rust-version"] == "1.89"
    project = tomllib.loads((ROOT / "crates/sweptwing-py/pyproject.toml").read_text())["project"]
    assert project["requires-python"] == ">=3.9"


def test_freeplay_diagram_as_the_readme_describes_it():
    """period-1 above 0.69 U_L, chaos near 0.48 U_L and a chaotic window from 0.25 to 0.33 U_L."""
    speeds = np.array([0.24, 0.26, 0.30, 0.32, 0.34, 0.48, 0.68, 0.70, 0.80, 0.95])
    d = sw.bifurcation("lee-1997-freeplay", speeds, direction="from-rest", tau_end=12000.0)
    kinds: Dict[float, set] = {}
    points: Dict[float, set] = {}
    for r, k, a in zip(d.speed_ratio, d.kind, d.alpha_deg):
        kinds.setdefault(round(float(r), 2), set()).add(k)
        points.setdefault(round(float(r), 2), set()).add(round(float(a), 6))
    for r in (0.26, 0.30, 0.32, 0.48):
        assert kinds[r] == {"chaotic"}, (r, kinds[r])
    for r in (0.24, 0.34):
        assert "chaotic" not in kinds[r], (r, kinds[r])
    for r in (0.70, 0.80, 0.95):
        assert kinds[r] == {"lco"} and len(points[r]) == 1, (r, kinds[r], points[r])
    # Below 0.69 U_L the orbits have more than one Poincaré point (period 2 and 4).
    assert len(points[0.68]) > 1, points[0.68]
