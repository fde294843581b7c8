"""Every computation: values against the literature and the CLI's keys, numpy in and out, and
the error paths (bad values, wrong types, wrong shapes)."""

import math
import pickle

import numpy as np
import pytest

import sweptwing as sw

# The CLI's JSON keys of each command (crates/sweptwing-cli/src/commands.rs).
CLI_KEYS = {
    "flutter": ["kind", "speed", "speed_normal", "frequency_ratio", "velocity_m_s", "frequency_rad_s",
                "frequency_hz", "sweep_deg", "lift_slope"],
    "flutter-sweep": ["sweep_deg", "lift_slope", "lift_slope_value", "kind", "speed", "speed_normal",
                      "frequency_ratio", "velocity_m_s", "frequency_rad_s", "frequency_hz", "speed_theodorsen"],
    "vg": ["speed", "root", "real", "imag", "growth_rate", "damping_ratio", "frequency_ratio"],
    "simulate": ["tau", "xi", "xi_rate", "theta", "theta_rate", "w1", "w2", "w3", "w4", "tip_twist_deg",
                 "tip_deflection"],
    "lco": ["kind", "amplitude_deg", "mean_deg", "plunge_amplitude", "frequency_ratio", "period_k", "tau_end",
            "tip_twist_deg", "tip_deflection", "converged", "speed", "speed_ratio", "valid"],
    "hb": ["kind", "amplitude_deg", "mean_deg", "plunge_amplitude", "frequency_ratio", "period_k", "tau_end",
           "harmonics", "all_harmonics", "residual", "truncation", "stable", "leading_exponent", "speed",
           "speed_ratio", "valid"],
    "branch": ["speed_ratio", "speed", "velocity_m_s", "frequency_rad_s", "frequency_hz", "amplitude_deg",
               "mean_deg", "plunge_amplitude", "frequency_ratio", "stable", "leading_exponent", "label",
               "label_at", "truncation", "valid"],
    "jumps": ["source", "event", "speed_ratio", "speed_ratio_to"],
    "bifurcation": ["speed_ratio", "direction", "alpha_deg", "kind", "mean_deg", "converged", "valid"],
}  # fmt: skip


def roundtrip(obj):
    """Pickles and unpickles, and checks the table survives."""
    back = pickle.loads(pickle.dumps(obj))
    assert type(back) is type(obj)
    a, b = obj.to_dict(), back.to_dict()
    assert list(a) == list(b)
    for k in a:
        np.testing.assert_equal(a[k], b[k], err_msg=k)
    assert repr(back) == repr(obj)
    return back


# --- flutter ----------------------------------------------------------------------------------


def test_flutter_lee_1997(lee):
    f = sw.flutter(lee)
    assert isinstance(f, sw.Flutter)
    assert f.kind == "flutter"
    assert abs(f.speed - 6.285092) < 5e-6 and abs(f.frequency_ratio - 0.528225) < 5e-6
    assert f.velocity_m_s is None and f.sweep_deg == 0.0
    assert list(f.to_dict()) == CLI_KEYS["flutter"]
    assert f.eigenvector.shape == (8,) and f.eigenvector.dtype == np.complex128
    assert abs(f.eigenvector[2] - 1.0) < 1e-12
    assert abs(f.eigenvalue.real) < 1e-9 and f.eigenvalue.imag > 0
    assert math.isclose(f.frequency_ratio, f.eigenvalue.imag * f.speed_normal, rel_tol=1e-12)
    back = roundtrip(f)
    assert back.eigenvalue == f.eigenvalue
    np.testing.assert_array_equal(back.eigenvector, f.eigenvector)


def test_flutter_eken_kaya_table2_zero_sweep(eken):
    # Paper Table 2 at 0°: 95.745 m/s (2π) and 103.42 m/s (3-D slope).
    assert abs(sw.flutter(eken, lift_slope="2pi").velocity_m_s - 95.745) < 0.01
    f = sw.flutter(eken)
    assert abs(f.velocity_m_s - 103.42) < 0.01
    assert math.isclose(f.velocity_m_s, f.speed * eken.b_omega_alpha)
    s = sw.flutter(eken, sweep_deg=45.0)
    assert math.isclose(s.speed_normal, s.speed * math.cos(math.radians(45.0)))


def test_flutter_stable_up_to_max_speed_and_bad_options(lee):
    f = sw.flutter(lee, max_speed=3.0)
    assert f.kind == "stable" and f.speed == 3.0
    with pytest.raises(ValueError, match="max_speed"):
        sw.flutter(lee, max_speed=-1.0)
    with pytest.raises(TypeError):
        sw.flutter(lee, 3.0)  # type: ignore[misc]


# --- flutter_sweep ----------------------------------------------------------------------------


def test_flutter_sweep_rows_in_order(eken):
    r = sw.flutter_sweep(eken, np.array([0.0, 30.0, 45.0]))
    assert isinstance(r, sw.FlutterSweep) and len(r) == 6
    assert list(r.to_dict()) == CLI_KEYS["flutter-sweep"]
    np.testing.assert_array_equal(r.sweep_deg, [0, 0, 30, 30, 45, 45])
    assert r.lift_slope == ["2pi", "3d"] * 3
    assert r.kind == ["flutter"] * 6
    for i, (s, l) in enumerate(zip(r.sweep_deg, r.lift_slope)):
        one = sw.flutter(eken, sweep_deg=float(s), lift_slope=l)
        assert r.speed[i] == one.speed and r.velocity_m_s[i] == one.velocity_m_s
        assert r.lift_slope_value[i] == one.lift_slope
        assert r.speed_theodorsen[i] == sw.flutter(eken, sweep_deg=float(s), lift_slope=l, aero="theodorsen").speed
    roundtrip(r)


def test_flutter_sweep_takes_any_1d_numbers(eken):
    base = sw.flutter_sweep(eken, np.array([0.0, 20.0, 40.0]), "2pi")
    wide = np.arange(0.0, 50.0, 10.0)
    for x in ([0, 20, 40], (0.0, 20.0, 40.0), np.array([0, 20, 40]), wide[::2], np.asfortranarray(wide)[::2]):
        r = sw.flutter_sweep(eken, x, "2pi")
        np.testing.assert_array_equal(r.speed, base.speed)
    one = sw.flutter_sweep(eken, 30.0, "2pi")
    assert len(one) == 1 and one.speed[0] == sw.flutter(eken, sweep_deg=30.0, lift_slope="2pi").speed
    assert len(sw.flutter_sweep(eken, [], "2pi")) == 0
    several = sw.flutter_sweep(eken, [10.0], ["2pi", "3d", 5.0])
    assert several.lift_slope == ["2pi", "3d", "5"]
    np.testing.assert_array_equal(several.lift_slope_value[2], 5.0)
    assert np.isnan(sw.flutter_sweep("lee-1997", [0.0], "2pi").velocity_m_s).all()


def test_flutter_sweep_errors(eken):
    with pytest.raises(ValueError, match=r"sweep_deg: expected a 1-D array, got shape \(2, 2\)"):
        sw.flutter_sweep(eken, np.zeros((2, 2)))
    with pytest.raises(ValueError, match="sweep_deg: expected a 1-D array of numbers, got str '0:60:1'"):
        sw.flutter_sweep(eken, "0:60:1")
    with pytest.raises(ValueError, match="sweep_deg"):
        sw.flutter_sweep(eken, ["a", "b"])
    with pytest.raises(ValueError, match="sweep_deg"):
        sw.flutter_sweep(eken, {"x": 1})
    with pytest.raises(ValueError, match="wing.sweep_deg"):
        sw.flutter_sweep(eken, [0.0, 91.0])
    with pytest.raises(ValueError, match="lift_slope"):
        sw.flutter_sweep(eken, [0.0], "flat")
    with pytest.raises(ValueError, match="lift_slope"):
        sw.flutter_sweep(eken, [0.0], object())
    with pytest.raises(ValueError, match="threads"):
        sw.flutter_sweep(eken, [0.0], threads=0)


# --- vg ---------------------------------------------------------------------------------------


def test_vg_tracks_the_crossing_at_the_flutter_speed(lee):
    speeds = np.linspace(5.5, 7.0, 16)
    r = sw.vg(lee, speeds)
    assert isinstance(r, sw.Vg) and len(r) == 16
    np.testing.assert_array_equal(r.speed, speeds)
    np.testing.assert_array_equal(r.root, np.arange(8))
    for k in ("real", "imag", "growth_rate", "damping_ratio", "frequency_ratio", "eigenvalue"):
        assert getattr(r, k).shape == (16, 8), k
    np.testing.assert_array_equal(r.eigenvalue.real, r.real)
    # One complex pair's growth rate changes sign between the speeds around U*_L = 6.285.
    below = r.growth_rate[speeds < 6.28].max(axis=0)
    above = r.growth_rate[speeds > 6.29].max(axis=0)
    crossing = (below < 0) & (above > 0)
    assert crossing.sum() == 2
    f = r.frequency_ratio[:, crossing]
    np.testing.assert_allclose(f[:, 0], -f[:, 1])
    d = r.to_dict()
    assert list(d) == CLI_KEYS["vg"]
    assert all(len(v) == 16 * 8 for v in d.values())
    np.testing.assert_array_equal(d["root"][:9], [0, 1, 2, 3, 4, 5, 6, 7, 0])
    assert d["speed"][8] == speeds[1] and d["damping_ratio"][9] == r.damping_ratio[1, 1]
    roundtrip(r)


def test_vg_errors(lee):
    with pytest.raises(ValueError, match="speeds"):
        sw.vg(lee, [1.0, -2.0])
    with pytest.raises(ValueError, match=r"speeds: expected a 1-D array, got shape \(1, 3\)"):
        sw.vg(lee, [[1.0, 2.0, 3.0]])
    with pytest.raises(ValueError, match="speeds"):
        sw.vg(lee, "fast")


# --- simulate ---------------------------------------------------------------------------------


def test_simulate_arrays(lee):
    r = sw.simulate(lee, speed_ratio=1.5, tau_end=100.0, dt=0.05)
    assert isinstance(r, sw.Simulation)
    assert r.tau.shape == (2001,) and r.states.shape == (2001, 8)
    assert r.tau.dtype == np.float64 and r.states.dtype == np.float64
    assert r.states.flags["C_CONTIGUOUS"] and r.tau.flags["C_CONTIGUOUS"]
    # The arrays own Rust buffers handed over without copying.
    assert r.states.base is not None and r.tau.base is not None
    assert r.reason == "end-time" and r.tau_end == 100.0 and r.steps == 2000 and len(r) == 2001
    assert r.speed_ratio == 1.5 and math.isclose(r.speed, 1.5 * sw.flutter(lee).speed)
    np.testing.assert_allclose(r.tau, np.arange(2001) * 0.05, rtol=0, atol=1e-12)
    assert r.theta[0] == math.radians(lee.alpha_deg) and r.xi[0] == 0.0
    np.testing.assert_array_equal(r.theta, r.states[:, 2])
    d = r.to_dict()
    assert list(d) == CLI_KEYS["simulate"]
    for i, k in enumerate(sw.STATE_NAMES):
        np.testing.assert_array_equal(d[k], r.states[:, i])
        np.testing.assert_array_equal(getattr(r, k), r.states[:, i])
    back = roundtrip(r)
    np.testing.assert_array_equal(back.states, r.states)


def test_simulate_every_speed_and_decay(lee):
    a = sw.simulate(lee, 1.5, tau_end=100.0)
    b = sw.simulate(lee, 1.5, tau_end=100.0, every=10)
    assert b.states.shape == (201, 8)
    np.testing.assert_array_equal(b.states, a.states[::10])
    u = sw.simulate(lee, speed=a.speed, tau_end=100.0)
    # Given as U*, the run still reports U/U_L, as the CLI does.
    assert u.speed_ratio == a.speed / sw.flutter(lee).speed
    np.testing.assert_array_equal(u.states, a.states)
    rest = sw.simulate(lee, 0.5, tau_end=20000.0, every=100)
    assert rest.reason == "decayed" and rest.tau_end < 20000.0
    kept = sw.simulate(lee, 0.5, tau_end=3000.0, every=100, decay_stop=False)
    assert kept.reason == "end-time"


def test_simulate_errors(lee):
    with pytest.raises(ValueError, match="speed_ratio"):
        sw.simulate(lee)
    with pytest.raises(ValueError, match="not both"):
        sw.simulate(lee, 1.5, speed=6.0)
    with pytest.raises(ValueError, match="speed_ratio"):
        sw.simulate(lee, -1.0)
    with pytest.raises(ValueError, match="speed"):
        sw.simulate(lee, speed=0.0)
    with pytest.raises(ValueError, match="dt"):
        sw.simulate(lee, 1.5, dt=0.0)
    with pytest.raises(ValueError, match="tau_end"):
        sw.simulate(lee, 1.5, tau_end=float("nan"))
    with pytest.raises(ValueError, match="every"):
        sw.simulate(lee, 1.5, every=0)
    with pytest.raises(ValueError, match="dt: expected a number, got str 'small'"):
        sw.simulate(lee, 1.5, dt="small")  # type: ignore[arg-type]
    with pytest.raises(RuntimeError, match="no linear flutter"):
        sw.simulate(sw.Case.preset("lee-1997"), 1.5, tau_end=10.0, sweep_deg=0.0, lift_slope=0.01)


# --- lco and harmonic balance -----------------------------------------------------------------


def test_lco_lee_1997(lee):
    r = sw.lco(lee, 1.5)
    assert isinstance(r, sw.Lco)
    assert r.kind == "lco" and r.period_k == 1 and r.converged
    assert abs(r.amplitude_deg - 8.14) < 0.01  # BENCHMARKS.md: θ amplitude 8.14° at 1.5 U_L
    assert r.speed_ratio == 1.5 and r.state.shape == (8,)
    assert list(r.to_dict()) == CLI_KEYS["lco"]
    roundtrip(r)
    rest = sw.lco(lee, 0.8)
    assert rest.kind == "equilibrium" and rest.frequency_ratio is None
    with pytest.raises(ValueError, match="tau_end"):
        sw.lco(lee, 1.5, tau_end=0.0)


def test_harmonic_balance_agrees_with_the_time_domain(lee):
    td = sw.lco(lee, 1.5)
    hb = sw.harmonic_balance(lee, 1.5)
    assert isinstance(hb, sw.HarmonicBalance)
    assert hb.kind == "lco" and hb.stable and hb.leading_exponent < 0 and hb.tau_end is None
    assert hb.harmonics == 9 and not hb.all_harmonics and hb.residual < 1e-10 and hb.truncation < 1e-3
    assert abs(hb.amplitude_deg - td.amplitude_deg) < 1e-3 * td.amplitude_deg
    assert abs(hb.frequency_ratio - td.frequency_ratio) < 1e-4
    assert math.isclose(hb.frequency_ratio, hb.omega * hb.speed * math.cos(0.0))
    assert hb.cos.shape == (2, 10) and hb.sin.shape == (2, 10) and hb.exponents.shape == (8,)
    assert hb.sin[1, 1] == 0.0  # phase fixed by b_1^θ = 0
    assert np.all(hb.cos[:, 0::2] == 0.0)  # odd harmonics only
    assert list(hb.to_dict()) == CLI_KEYS["hb"]
    assert hb.case == lee
    tau, states = hb.orbit(129)
    assert tau.shape == (129,) and states.shape == (129, 8)
    assert math.isclose(tau[-1], 2 * math.pi / hb.omega)
    assert abs(np.degrees(states[:, 2]).max() - hb.amplitude_deg) < 1e-2
    np.testing.assert_allclose(states[0], states[-1], atol=1e-12)
    back = roundtrip(hb)
    np.testing.assert_array_equal(back.orbit(17)[1], hb.orbit(17)[1])
    full = sw.harmonic_balance(lee, 1.5, 9, True)
    assert full.all_harmonics and full.cos.shape == (2, 10)
    assert abs(full.amplitude_deg - hb.amplitude_deg) < 1e-2


def test_harmonic_balance_errors(lee):
    with pytest.raises(ValueError, match="harmonics"):
        sw.harmonic_balance(lee, 1.5, harmonics=0)
    with pytest.raises(ValueError, match="harmonics"):
        sw.harmonic_balance(lee, 1.5, harmonics=40)
    with pytest.raises(ValueError, match="harmonics = -1"):
        sw.harmonic_balance(lee, 1.5, harmonics=-1)
    with pytest.raises(ValueError, match="speed_ratio"):
        sw.harmonic_balance(lee)
    hb = sw.harmonic_balance(lee, 1.5)
    with pytest.raises(ValueError, match="points"):
        hb.orbit(1)


# --- branch, jumps, bifurcation ---------------------------------------------------------------


def test_branch_lee_1997(lee_branch):
    b = lee_branch
    assert isinstance(b, sw.Branch)
    assert b.criticality == "supercritical" and b.end == "reached" and b.hopf_coefficient > 0
    assert b.flutter.kind == "flutter" and abs(b.flutter.speed - 6.285092) < 5e-6
    assert list(b.to_dict()) == CLI_KEYS["branch"]
    n = len(b)
    for k in ("speed_ratio", "speed", "amplitude_deg", "mean_deg", "frequency_ratio", "truncation"):
        assert getattr(b, k).shape == (n,)
    assert len(b.stable) == len(b.label) == n
    assert b.label[0] == "hopf" and b.speed_ratio[0] == 1.0 and b.amplitude_deg[0] == 0.0
    folds = [r for r, l in zip(b.speed_ratio, b.label) if l == "fold"]
    assert len(folds) == 2 and 2.30 < folds[0] < 2.45 and 1.80 < folds[1] < 1.95
    assert b.stable[1] is True and False in b.stable
    assert np.isnan(b.velocity_m_s).all()  # no reference b ω_α
    roundtrip(b)


def test_branch_errors(lee):
    with pytest.raises(ValueError, match="to"):
        sw.branch(lee, to=0.5)
    with pytest.raises(ValueError, match="harmonics"):
        sw.branch(lee, harmonics=30)
    quick = sw.branch(lee, to=1.3, harmonics=5, stability=False)
    assert set(quick.stable) == {None} and np.isnan(quick.leading_exponent).all()


def test_jumps_lee_1997_bistable(lee):
    j = sw.jumps(lee, to=2.6, step=0.05)
    assert isinstance(j, sw.Jumps)
    assert list(j.to_dict()) == CLI_KEYS["jumps"]
    assert len(j) == len(j.event) == len(j.speed_ratio)
    assert len(j.bistable) == 1
    lo, hi = j.bistable[0]
    assert 1.8 < lo < 1.95 and 2.3 < hi < 2.45
    assert j.time_domain_up and j.time_domain_down
    rows = list(zip(j.source, j.event))
    assert ("branch", "bistable") in rows and ("time-domain", "jump-up") in rows
    i = rows.index(("branch", "bistable"))
    assert (j.speed_ratio[i], j.speed_ratio_to[i]) == (lo, hi)
    up = j.up_sweep
    assert set(up) == {"speed_ratio", "kind", "amplitude_deg", "mean_deg", "frequency_ratio"}
    assert up["speed_ratio"][0] == pytest.approx(1.02) and up["speed_ratio"][-1] == pytest.approx(2.6)
    roundtrip(j)
    with pytest.raises(ValueError, match="step"):
        sw.jumps(lee, to=2.0, step=0.0)


def test_bifurcation_directions(lee):
    ratios = np.array([0.9, 1.1, 1.25, 1.4, 1.6])
    up = sw.bifurcation(lee, ratios)
    assert isinstance(up, sw.Bifurcation)
    assert list(up.to_dict()) == CLI_KEYS["bifurcation"]
    assert set(up.direction) == {"up"} and len(up) == len(up.alpha_deg) == len(up.kind)
    assert up.converged.dtype == np.bool_
    # One point per speed here (rest below flutter, period-1 LCOs above).
    np.testing.assert_array_equal(up.speed_ratio, ratios)
    assert up.kind[0] == "equilibrium" and up.kind[-1] == "lco"
    assert abs(up.alpha_deg[list(ratios).index(ratios[-1])] - sw.lco(lee, ratios[-1]).amplitude_deg) < 0.05
    down = sw.bifurcation(lee, ratios, "down")
    np.testing.assert_array_equal(down.speed_ratio, ratios[::-1])
    both = sw.bifurcation(lee, ratios, direction="both")
    assert both.direction == ["up"] * 5 + ["down"] * 5
    rest1 = sw.bifurcation(lee, ratios, "from-rest", threads=1)
    rest2 = sw.bifurcation(lee, ratios, "from-rest", threads=2)
    np.testing.assert_array_equal(rest1.alpha_deg, rest2.alpha_deg)
    assert set(rest1.direction) == {"from-rest"}
    roundtrip(both)


def test_bifurcation_batched(lee):
    ratios = np.linspace(1.1, 1.6, 10)
    fast = sw.bifurcation(lee, ratios, "from-rest", tau_end=5000.0, batched=True)
    assert set(fast.direction) == {"from-rest"} and np.isnan(fast.mean_deg).all()
    np.testing.assert_array_equal(np.unique(fast.speed_ratio), ratios)
    settled = sw.bifurcation(lee, ratios, "from-rest", tau_end=5000.0)
    # Period-1 LCOs: one point per speed, the same amplitude as the settling runs.
    np.testing.assert_allclose(fast.alpha_deg, settled.alpha_deg, rtol=1e-3)
    with pytest.raises(ValueError, match="from-rest"):
        sw.bifurcation(lee, ratios, "up", batched=True)


def test_bifurcation_errors(lee):
    with pytest.raises(ValueError, match="direction = 'sideways'"):
        sw.bifurcation(lee, [1.2], "sideways")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="speed_ratio"):
        sw.bifurcation(lee, [1.2, -1.0])
    with pytest.raises(ValueError, match=r"speed_ratios: expected a 1-D array, got shape \(2, 1\)"):
        sw.bifurcation(lee, [[1.2], [1.3]])
    with pytest.raises(ValueError, match="tau_end"):
        sw.bifurcation(lee, [1.2], tau_end=-5.0)


def test_strided_speed_ratios_are_copied(lee):
    ratios = np.linspace(1.1, 1.5, 10)
    a = sw.bifurcation(lee, ratios[::3], tau_end=3000.0)
    b = sw.bifurcation(lee, np.ascontiguousarray(ratios[::3]), tau_end=3000.0)
    np.testing.assert_array_equal(a.alpha_deg, b.alpha_deg)


# --- grid_sweep (the engine of sweptwing.distributed) -----------------------------------------


def test_grid_sweep_core(eken):
    t = sw._core.grid_sweep(eken, {"sweep_deg": [0.0, 30.0], "mu": [30.0, 40.0, 50.0]}, "flutter", 1)
    assert list(t) == ["sweep_deg", "mu", "kind", "speed", "speed_normal", "frequency_ratio", "velocity_m_s",
                       "frequency_rad_s", "frequency_hz"]
    np.testing.assert_array_equal(t["sweep_deg"], [0, 0, 0, 30, 30, 30])
    np.testing.assert_array_equal(t["mu"], [30, 40, 50] * 2)
    assert t["speed"][4] == sw.flutter(eken.replace(sweep_deg=30.0, mu=40.0)).speed
    pairs = sw._core.grid_sweep(eken, [("wing.sweep_deg", np.array([0.0, 30.0])), ("section.mu", [30, 40, 50])])
    np.testing.assert_array_equal(pairs["speed"], t["speed"])
    lco = sw._core.grid_sweep("lee-1997", {"gamma_alpha": [40.0, 80.0]}, "lco", speed_ratio=1.5)
    assert lco["lco_kind"] == ["lco", "lco"]
    # The LCO amplitude scales as 1/√γ_α.
    assert lco["amplitude_deg"][0] / lco["amplitude_deg"][1] == pytest.approx(math.sqrt(2), rel=1e-3)
    for bad, message in [
        ({"mass": [1.0]}, "'mass' is not a numeric case field"),
        ({"modes": [1.0]}, "'modes' is not a numeric case field"),
        ({"mu": [[1.0]]}, "mu: expected a 1-D array"),
        ({"mu": [-1.0]}, "section.mu"),
        (42, "axes"),
    ]:
        with pytest.raises(ValueError, match=message):
            sw._core.grid_sweep(eken, bad)
    with pytest.raises(ValueError, match="speed_ratio"):
        sw._core.grid_sweep(eken, {"mu": [30.0]}, "lco")
    with pytest.raises(ValueError, match="what = 'vg'"):
        sw._core.grid_sweep(eken, {"mu": [30.0]}, "vg")  # type: ignore[arg-type]


def test_flutter_modes_converges_and_its_first_row_is_the_single_mode_boundary(eken):
    r = sw.flutter_modes(eken, max_modes=3)
    assert isinstance(r, sw.FlutterModes) and len(r) == 3 and r.modes == ["1+1", "2+2", "3+3"]
    single = sw.flutter(eken)
    assert r.speed[0] == single.speed and r.frequency_ratio[0] == single.frequency_ratio
    assert math.isnan(r.speed_change_pct[0]) and abs(r.speed_change_pct[2]) < abs(r.speed_change_pct[1])
    several = sw.flutter(eken.replace(bending_modes=2, torsion_modes=2))
    assert several.speed == r.speed[1]
    theodorsen = sw.flutter(eken.replace(bending_modes=2, torsion_modes=2), aero="theodorsen")
    assert theodorsen.speed == r.speed_theodorsen[1]


def test_several_modes_everywhere(eken):
    # equilibria takes several modes: the origin, stable below flutter.
    rest = sw.equilibria(eken.replace(bending_modes=2), speed_ratio=0.5).to_dict()
    assert rest["what"][0] == "point" and rest["stability"][0] == "stable"
    b = sw.branch(eken.replace(bending_modes=2), to=1.2)
    assert len(b.speed_ratio) > 3 and all(s is None or s for s in b.stable)
    # jumps: the branch's stability and the continued sweeps of the 4(N + M)-state model.
    j = sw.jumps(eken.replace(bending_modes=2), to=1.2, step=0.05)
    assert j.branch_up == [] and j.bistable == []
    several = sw.harmonic_balance(eken.replace(bending_modes=2), speed_ratio=1.2)
    assert several.stable and several.amplitude_deg != sw.harmonic_balance(eken, speed_ratio=1.2).amplitude_deg
    with pytest.raises(ValueError, match="bending_modes"):
        eken.replace(bending_modes=5)
    with pytest.raises(ValueError, match="bending_modes"):
        eken.replace(bending_modes=1.5)


def test_maps_with_several_modes(eken):
    """The grid sweep, the atlas and the diagram with 2+2 modes: each point the 2+2 lco."""
    two = eken.replace(bending_modes=2, torsion_modes=2)
    lco = [sw.lco(two.replace(sweep_deg=s), speed_ratio=1.2) for s in (30.0, 45.0)]
    grid = sw._core.grid_sweep(two, {"sweep_deg": [30.0, 45.0]}, what="lco", speed_ratio=1.2)
    assert list(grid["amplitude_deg"]) == [l.amplitude_deg for l in lco]
    atlas = sw._core.atlas(two, ("sweep_deg", [30.0, 45.0]), speed_ratio=[1.2]).to_dict()
    assert atlas["amplitude_deg"] == [l.amplitude_deg for l in lco]
    diagram = sw.bifurcation(two.replace(sweep_deg=30.0), [1.2], "from-rest")
    assert list(diagram.mean_deg) == [lco[0].mean_deg]
    single = sw.lco(eken.replace(sweep_deg=30.0), speed_ratio=1.2)
    assert abs(single.amplitude_deg - lco[0].amplitude_deg) > 1e-3 * lco[0].amplitude_deg


def test_lco_and_simulate_with_several_modes(eken):
    one = sw.lco(eken, speed_ratio=1.2)
    assert abs(one.tip_twist_deg / one.amplitude_deg - 1.0) < 1e-6
    two = sw.lco(eken.replace(bending_modes=2, torsion_modes=2), speed_ratio=1.2)
    assert two.kind == "lco" and two.period_k == 1
    assert two.tip_twist_deg != two.amplitude_deg and two.tip_twist_deg > 0.0
    r = sw.simulate(eken.replace(bending_modes=2, torsion_modes=2), speed_ratio=1.2, tau_end=10.0)
    assert r.states.shape[1] == 8 and r.tips.shape == (len(r), 2)
    assert list(r.to_dict())[-2:] == ["tip_twist_deg", "tip_deflection"]
