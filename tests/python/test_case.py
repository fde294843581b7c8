"""Case: construction, presets, TOML, replace, repr, equality, pickling, and the error paths."""

import copy
import math
import pathlib
import pickle

import numpy as np
import pytest

import sweptwing as sw

KEYWORDS = [
    "mu", "a", "x_alpha", "r_alpha", "omega_ratio", "zeta_xi", "zeta_alpha",
    "beta_xi", "gamma_xi", "beta_alpha", "gamma_alpha",
    "pitch_kind", "pitch_gamma5", "pitch_gap_start_deg", "pitch_gap_width_deg", "pitch_inner_ratio",
    "pitch_preload_deg",
    "plunge_kind", "plunge_gamma5", "plunge_gap_start", "plunge_gap_width", "plunge_inner_ratio", "plunge_preload",
    "modes", "sweep_deg", "span_ratio", "bending_root", "bending_modes", "torsion_modes",
    "semi_span_m", "chord_m", "elastic_axis", "centre_of_gravity", "mass_per_length_kg_m",
    "inertia_per_length_kg_m", "ei_n_m2", "gj_n_m2", "air_density_kg_m3",
    "lift_slope", "section_lift_slope", "aspect_ratio", "psi1", "psi2", "eps1", "eps2",
    "b_omega_alpha", "alpha_deg",
]  # fmt: skip


def test_presets_and_defaults(eken, lee):
    assert sw.PRESETS == ("eken-kaya-2015", "lee-1997", "lee-1997-freeplay", "goland", "hale-patil-2001")
    assert sw.Case() == eken
    assert eken.mu == 37.8 and eken.a == -0.2 and eken.x_alpha == 0.12 and eken.r_alpha == 0.526
    assert eken.omega_ratio == 0.136 and eken.gamma_alpha == 3.0 and eken.sweep_deg == 0.0
    assert eken.lift_slope == "3d" and eken.modes == "cantilever" and eken.b_omega_alpha == 28.1587
    assert math.isclose(eken.bending_root, 0.5969 * math.pi)
    assert lee.mu == 100.0 and lee.gamma_alpha == 80.0 and lee.lift_slope == "2pi" and lee.modes == "section"
    assert lee.b_omega_alpha is None
    assert math.isclose(lee.lift_slope_value, 2 * math.pi)


def test_keywords_and_toml_keys():
    c = sw.Case(mu=20, sweep_deg=45.0, gamma_alpha=40, lift_slope="2pi", modes="section", b_omega_alpha=None)
    assert (c.mu, c.sweep_deg, c.gamma_alpha, c.lift_slope, c.modes, c.b_omega_alpha) == (
        20.0, 45.0, 40.0, "2pi", "section", None,
    )  # fmt: skip
    assert sw.Case(**{"section.mu": 20.0, "wing.sweep_deg": 45.0}) == sw.Case(mu=20, sweep_deg=45)
    assert sw.Case(lift_slope=5.5).lift_slope == 5.5
    assert sw.Case(lift_slope=5.5).lift_slope_value == 5.5
    assert sw.Case(b_omega_alpha="none").b_omega_alpha is None
    # numpy scalars are numbers too
    assert sw.Case(mu=np.float64(25.0), sweep_deg=np.int64(10)).mu == 25.0


def test_to_dict_round_trips(eken, lee):
    for c in (eken, lee, sw.Case.preset("lee-1997-freeplay"), sw.Case(sweep_deg=30, lift_slope=6.0, zeta_alpha=0.01)):
        d = c.to_dict()
        assert list(d) == KEYWORDS
        assert sw.Case(**d) == c
        for k, v in d.items():
            assert getattr(c, k) == v
        assert c.semi_span_m is None and c.omega_alpha_rad_s is None


GOLAND = dict(semi_span_m=6.096, chord_m=1.8288, elastic_axis=0.33, centre_of_gravity=0.43,
              mass_per_length_kg_m=35.71, inertia_per_length_kg_m=8.64, ei_n_m2=9.77e6, gj_n_m2=0.99e6,
              air_density_kg_m3=1.225)  # fmt: skip


def test_dimensional_keywords_determine_the_section():
    g = sw.Case.preset("goland")
    # The nine keywords on the eken-kaya-2015 defaults, with the preset's other fields, give the preset.
    c = sw.Case(**GOLAND, bending_root=g.bending_root, lift_slope="2pi", gamma_alpha=0.0,
                aspect_ratio=g.aspect_ratio)  # fmt: skip
    assert c == g
    b = 1.8288 / 2
    assert math.isclose(g.mu, 35.71 / (math.pi * 1.225 * b * b), rel_tol=1e-14)
    assert math.isclose(g.a, -0.34, rel_tol=1e-14) and math.isclose(g.x_alpha, 0.2, rel_tol=1e-14)
    assert math.isclose(g.omega_alpha_rad_s, math.pi / 2 / 6.096 * math.sqrt(0.99e6 / 8.64), rel_tol=1e-13)
    assert math.isclose(g.b_omega_alpha, b * g.omega_alpha_rad_s, rel_tol=1e-15)
    # to_dict states the inputs: the determined keys are None, and it round trips.
    d = g.to_dict()
    assert list(d) == KEYWORDS and d["mu"] is None and d["b_omega_alpha"] is None and d["chord_m"] == 1.8288
    assert sw.Case(**d) == g and pickle.loads(pickle.dumps(g)) == g
    assert sw.Case.from_toml_str(g.to_toml()) == g
    # replace re-derives: four times GJ doubles ω_α.
    h = g.replace(gj_n_m2=4 * 0.99e6)
    assert math.isclose(h.omega_alpha_rad_s, 2 * g.omega_alpha_rad_s, rel_tol=1e-14)
    assert math.isclose(h.omega_ratio, g.omega_ratio / 2, rel_tol=1e-14)
    f = sw.flutter(g)
    assert math.isclose(f.frequency_rad_s, f.frequency_ratio * g.omega_alpha_rad_s, rel_tol=1e-14)
    assert math.isclose(f.frequency_hz, f.frequency_rad_s / (2 * math.pi), rel_tol=1e-14)
    assert sw.flutter("lee-1997").frequency_rad_s is None


@pytest.mark.parametrize(
    ("fields", "needle"),
    [
        ({k: v for k, v in GOLAND.items() if k not in ("gj_n_m2", "chord_m")}, "missing chord_m, gj_n_m2"),
        ({**GOLAND, "ei_n_m2": -1.0}, "wing.dimensional.ei_n_m2"),
        ({**GOLAND, "elastic_axis": 1.5}, "wing.dimensional.elastic_axis = 1.5: outside the chord"),
        ({**GOLAND, "mu": 11.0}, "mu: determined by [wing.dimensional]"),
        ({**GOLAND, "b_omega_alpha": 80.0}, "b_omega_alpha: determined by [wing.dimensional]"),
        ({**GOLAND, "modes": "section"}, "wing.modes"),
    ],
)
def test_bad_dimensional_keywords_name_the_field(fields, needle):
    with pytest.raises(ValueError) as e:
        sw.Case(**fields)
    assert needle in str(e.value) and "\n" not in str(e.value)


def test_dimensional_fields_need_the_table(eken):
    with pytest.raises(ValueError, match=r"missing"):
        eken.replace(gj_n_m2=1e6)
    with pytest.raises(ValueError, match=r"span_ratio: determined by \[wing.dimensional\]"):
        sw.Case.preset("goland").replace(span_ratio=5.0)


def test_replace_is_a_validated_copy(eken):
    c = eken.replace(sweep_deg=30.0, gamma_alpha=10)
    assert c.sweep_deg == 30.0 and c.gamma_alpha == 10.0 and eken.sweep_deg == 0.0
    assert eken.replace() == eken
    with pytest.raises(ValueError, match="section.mu"):
        eken.replace(mu=-1)


def test_toml_round_trip(tmp_path: pathlib.Path, lee):
    c = lee.replace(sweep_deg=12.5, lift_slope=5.9)
    text = c.to_toml()
    assert "[section]" in text and "[aero.wagner]" in text and "b_omega_alpha" in text
    assert sw.Case.from_toml_str(text) == c
    path = tmp_path / "case.toml"
    path.write_text(text)
    assert sw.Case.from_toml(path) == c
    assert sw.Case.from_toml(str(path)) == c
    # omitted keys take the eken-kaya-2015 values
    assert sw.Case.from_toml_str("[wing]\nsweep_deg = 30\n") == sw.Case(sweep_deg=30)


def test_toml_errors_name_file_line_and_key(tmp_path: pathlib.Path):
    path = tmp_path / "bad.toml"
    path.write_text("[section]\nmu = 20\nmass = 3\n")
    with pytest.raises(ValueError, match=r"bad\.toml:3:.*mass"):
        sw.Case.from_toml(path)
    path.write_text("[section]\nmu = -5\n")
    with pytest.raises(ValueError, match="section.mu"):
        sw.Case.from_toml(path)
    with pytest.raises(FileNotFoundError, match="missing.toml"):
        sw.Case.from_toml(tmp_path / "missing.toml")
    with pytest.raises(ValueError, match="path"):
        sw.Case.from_toml(3.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=":1:"):
        sw.Case.from_toml_str("[section\nmu = 1")


def test_repr_is_readable_and_evaluates(eken, lee):
    assert repr(eken) == "Case.preset('eken-kaya-2015')"
    assert repr(lee) == "Case.preset('lee-1997')"
    c = lee.replace(gamma_alpha=40.0, sweep_deg=15.0)
    assert repr(c) == "Case.preset('lee-1997').replace(gamma_alpha=40.0, sweep_deg=15.0)"
    for x in (eken, lee, c, sw.Case(lift_slope="2pi", b_omega_alpha=None, alpha_deg=2.5)):
        assert eval(repr(x), {"Case": sw.Case}) == x


def test_equality_and_hash(eken):
    a = sw.Case(sweep_deg=30)
    b = eken.replace(sweep_deg=30.0)
    assert a == b and hash(a) == hash(b) and a != eken
    assert len({a, b, eken}) == 2
    assert a != "eken-kaya-2015"
    with pytest.raises(AttributeError):
        a.mu = 3.0  # type: ignore[misc]


@pytest.mark.parametrize("protocol", range(2, pickle.HIGHEST_PROTOCOL + 1))
def test_case_pickles(protocol, lee):
    for c in (lee, sw.Case(sweep_deg=45, lift_slope=5.0), sw.Case(b_omega_alpha=None)):
        assert pickle.loads(pickle.dumps(c, protocol=protocol)) == c
    assert copy.deepcopy(lee) == lee and copy.copy(lee) == lee


@pytest.mark.parametrize(
    "fields, message",
    [
        ({"mu": -1.0}, "section.mu"),
        ({"mu": float("nan")}, "section.mu"),
        ({"r_alpha": 0.0}, "section.r_alpha"),
        ({"sweep_deg": 95.0}, "wing.sweep_deg"),
        ({"zeta_alpha": -0.1}, "section.zeta_alpha"),
        ({"psi1": 0.7, "psi2": 0.5}, "psi"),
        ({"lift_slope": -2.0}, "aero.lift_slope"),
        ({"lift_slope": "4d"}, "lift_slope"),
        ({"modes": "plate"}, "modes"),
        ({"alpha_deg": 120.0}, "initial.alpha_deg"),
        ({"b_omega_alpha": 0.0}, "reference.b_omega_alpha"),
        ({"x_alpha": 1.9, "r_alpha": 0.1}, "mass matrix"),
    ],
)
def test_bad_values_raise_value_error_naming_the_field(fields, message):
    with pytest.raises(ValueError, match=message):
        sw.Case(**fields)


@pytest.mark.parametrize(
    "fields, message",
    [
        ({"mu": "heavy"}, "mu: expected a number, got str"),
        ({"mu": True}, "mu: expected a number, got bool"),
        ({"mu": [1.0]}, "mu: expected a number, got list"),
        ({"sweep_deg": None}, "sweep_deg: expected a number"),
        ({"lift_slope": [2.0]}, "lift_slope: expected a number"),
        ({"modes": 1}, "modes"),
        ({"b_omega_alpha": "fast"}, "b_omega_alpha: expected a number"),
    ],
)
def test_wrong_types_raise_value_error_naming_the_field(fields, message):
    with pytest.raises(ValueError, match=message):
        sw.Case(**fields)


def test_unknown_field_and_preset():
    with pytest.raises(ValueError, match="unknown case field 'mass'"):
        sw.Case(mass=3.0)
    with pytest.raises(ValueError, match="unknown case field"):
        sw.Case.preset("lee-1997").replace(**{"section.mass": 1.0})
    with pytest.raises(ValueError, match="unknown preset 'boeing'.*eken-kaya-2015"):
        sw.Case.preset("boeing")


def test_functions_take_presets_files_and_overrides(tmp_path: pathlib.Path, eken):
    path = tmp_path / "w.toml"
    path.write_text(eken.replace(sweep_deg=30.0).to_toml())
    by_case = sw.flutter(eken.replace(sweep_deg=30.0))
    assert sw.flutter("eken-kaya-2015", sweep_deg=30.0).speed == by_case.speed
    assert sw.flutter(path).speed == by_case.speed
    assert sw.flutter(str(path)).speed == by_case.speed
    two_pi = sw.flutter("eken-kaya-2015", lift_slope="2pi")
    assert math.isclose(two_pi.lift_slope, 2 * math.pi)
    with pytest.raises(ValueError, match="neither a preset"):
        sw.flutter("no-such-case")
    with pytest.raises(ValueError, match="case: expected a sweptwing.Case"):
        sw.flutter(42)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="wing.sweep_deg"):
        sw.flutter(eken, sweep_deg=90.0)
    with pytest.raises(ValueError, match="lift_slope"):
        sw.flutter(eken, lift_slope="flat")
    with pytest.raises(ValueError, match="sweep_deg: expected a number, got str 'thirty'"):
        sw.flutter(eken, sweep_deg="thirty")  # type: ignore[arg-type]


def test_spring_laws_by_keyword_and_in_toml(tmp_path):
    """The spring laws' keywords set the [springs.pitch] / [springs.plunge] tables; the TOML
    round trip keeps them; contradictions and bad values name the key."""
    c = sw.Case.preset("lee-1997").replace(
        gamma_alpha=0.0, pitch_kind="piecewise", pitch_gap_start_deg=-0.5, pitch_gap_width_deg=1.0
    )
    assert (c.pitch_kind, c.pitch_gap_start_deg, c.pitch_gap_width_deg, c.pitch_inner_ratio) == (
        "piecewise",
        -0.5,
        1.0,
        0.0,
    )
    assert "[springs.pitch]" in c.to_toml() and "[springs.plunge]" not in c.to_toml()
    p = tmp_path / "c.toml"
    p.write_text(c.to_toml())
    assert sw.Case.from_toml(p) == c
    poly = sw.Case.preset("eken-kaya-2015").replace(pitch_kind="polynomial", pitch_gamma5=-2.0)
    assert (poly.pitch_gamma5, poly.gamma_alpha) == (-2.0, 3.0)
    fp = sw.Case.preset("lee-1997-freeplay")
    assert (fp.pitch_kind, fp.pitch_gap_start_deg, fp.pitch_gap_width_deg, fp.gamma_alpha) == ("piecewise", -0.25, 0.5, 0.0)
    for bad, key in [
        ({"pitch_kind": "freeplay"}, "pitch_kind"),
        ({"gamma_alpha": 0.0, "pitch_kind": "piecewise", "pitch_gap_width_deg": -1.0}, "gap_width_deg"),
        ({"pitch_kind": "piecewise", "pitch_gap_width_deg": 0.5}, "gamma_alpha"),
        ({"pitch_gap_width_deg": 0.5}, "pitch.gap_width_deg"),
        ({"plunge_gamma5": 1.0}, "plunge.gamma5"),
    ]:
        with pytest.raises(ValueError, match=key):
            sw.Case.preset("lee-1997").replace(**bad)
