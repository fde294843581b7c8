"""Bad arguments raise ValueError naming the argument and what it expects (never an unnamed
TypeError or OverflowError, never a silent conversion, never a run the machine cannot hold), and
every class pickles at every protocol."""

import os
import pickle

import numpy as np
import pytest

import sweptwing as sw

LEE = "lee-1997"


# --- counts: ints only, in range -------------------------------------------------------------


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: sw.harmonic_balance(LEE, 1.5, harmonics=-1), r"harmonics = -1: must be between 1 and 25"),
        (lambda: sw.harmonic_balance(LEE, 1.5, harmonics=10**30), r"harmonics = 10{30}: must be between 1 and 25"),
        (lambda: sw.harmonic_balance(LEE, 1.5, harmonics=True), r"harmonics: expected an integer, got bool True"),
        (lambda: sw.harmonic_balance(LEE, 1.5, harmonics=9.0), r"harmonics: expected an integer, got float 9\.0"),
        (lambda: sw.branch(LEE, harmonics="9"), r"harmonics: expected an integer, got str '9'"),
        (lambda: sw.jumps(LEE, harmonics=-3), r"harmonics = -3: must be between 1 and 25"),
        (lambda: sw.simulate(LEE, 1.5, every=-1), r"every = -1: must be >= 1"),
        (lambda: sw.simulate(LEE, 1.5, every=2.5), r"every: expected an integer, got float 2\.5"),
        (lambda: sw.simulate(LEE, 1.5, every=False), r"every: expected an integer, got bool False"),
        (lambda: sw.flutter_sweep(LEE, [0.0], threads=-1), r"threads = -1: must be between 1 and \d+"),
        (lambda: sw.flutter_sweep(LEE, [0.0], threads=True), r"threads: expected an integer, got bool True"),
        (lambda: sw.bifurcation(LEE, [1.2], threads=1.0), r"threads: expected an integer, got float 1\.0"),
        (lambda: sw._core.grid_sweep(LEE, {"mu": [30.0]}, "flutter", -2), r"threads = -2: must be between 1"),
        (lambda: sw._core._flutter_timed(LEE, -1), r"repeat = -1: must be >= 1"),
    ],
)
def test_counts_are_ints_in_range(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_numpy_integers_are_counts(lee):
    a = sw.simulate(lee, 1.5, tau_end=10.0, every=np.int64(10))
    assert a.states.shape == (21, 8)
    b = sw.flutter_sweep(lee, [0.0], "2pi", threads=np.int32(1))
    assert len(b) == 1


def test_threads_above_the_cores_available_are_refused(lee):
    # 10 000 threads for two points took 210 s; the cap (the cores available) is in the message.
    with pytest.raises(ValueError, match=r"threads = 10000: must be between 1 and \d+, the cores available") as e:
        sw.flutter_sweep(lee, [0.0, 10.0], threads=10_000)
    cap = int(str(e.value).split(" and ")[1].split(",")[0])
    assert 1 <= cap <= (os.cpu_count() or 1)
    with pytest.raises(ValueError, match=rf"threads = {cap + 1}: must be between 1 and {cap}"):
        sw.bifurcation(lee, [1.2], "from-rest", threads=cap + 1)
    assert len(sw.flutter_sweep(lee, [0.0], "2pi", threads=cap)) == 1


def test_orbit_points(lee):
    hb = sw.harmonic_balance(lee, 1.5)
    with pytest.raises(ValueError, match="points = -1: must be between 2 and 10000000"):
        hb.orbit(points=-1)
    with pytest.raises(ValueError, match="points: expected an integer, got float"):
        hb.orbit(16.0)
    # Allocating 10**9 points aborted the interpreter: a named cap instead.
    with pytest.raises(ValueError, match=r"points = 1000000000: must be between 2 and 10000000 \(the cap"):
        hb.orbit(points=10**9)
    assert hb.orbit(np.int64(3))[0].shape == (3,)


# --- reals: a float or int, not bool, not str ------------------------------------------------


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: sw.flutter(LEE, max_speed="5"), r"max_speed: expected a number, got str '5'"),
        (lambda: sw.flutter(LEE, max_speed=None), r"max_speed: expected a number, got None"),
        (lambda: sw.flutter(LEE, max_speed=5 + 0j), r"max_speed: expected a number, got complex"),
        (lambda: sw.flutter(LEE, sweep_deg="thirty"), r"sweep_deg: expected a number, got str 'thirty'"),
        (lambda: sw.lco(LEE, speed_ratio=True), r"speed_ratio: expected a number, got bool True"),
        # (a list of speeds is an array of points: an LcoTable)
        (lambda: sw.lco(LEE, speed={"u": 6.0}), r"speed: expected a number, got dict"),
        (lambda: sw.simulate(LEE, 1.5, dt="small"), r"dt: expected a number, got str 'small'"),
        (lambda: sw.simulate(LEE, 1.5, tau_end=np.array([10.0])), r"tau_end: expected a number, got numpy"),
        (lambda: sw.branch(LEE, to="3"), r"to: expected a number, got str '3'"),
        (lambda: sw.jumps(LEE, step=False), r"step: expected a number, got bool False"),
        (lambda: sw.harmonic_balance(LEE, speed_ratio=np.True_), r"speed_ratio: expected a number, got numpy"),
        (lambda: sw._core.grid_sweep(LEE, {}, "lco", speed_ratio="1.5"), r"speed_ratio: expected a number"),
        (lambda: sw.flutter(LEE, max_speed=10**400), r"max_speed = int 1000.*: too large for a float"),
    ],
)
def test_reals_are_numbers(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_numpy_and_int_reals_are_accepted(lee):
    ref = sw.flutter(lee, max_speed=10.0)
    for x in (10, np.float32(10.0), np.int64(10), np.array(10.0)):
        assert sw.flutter(lee, max_speed=x).speed == ref.speed


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: sw.simulate(LEE, 1.5, decay_stop=1), r"decay_stop: expected True or False, got int 1"),
        (lambda: sw.branch(LEE, stability="no"), r"stability: expected True or False, got str 'no'"),
        (lambda: sw.harmonic_balance(LEE, 1.5, 9, 0), r"all_harmonics: expected True or False, got int 0"),
        (lambda: sw.bifurcation(LEE, [1.2], "from-rest", batched=None), r"batched: expected True or False"),
        (lambda: sw.bifurcation(LEE, [1.2], 1), r"direction: expected a str, one of 'up', 'down'"),
        (lambda: sw._core.grid_sweep(LEE, {}, None), r"what: expected a str, one of 'flutter', 'lco', got None"),
        (lambda: sw.branch(LEE, floquet="floquet"), r"floquet = 'floquet': must be one of 'monodromy', 'hill'"),
        (lambda: sw.harmonic_balance(LEE, 1.5, floquet=1), r"floquet: expected a str, one of 'monodromy', 'hill'"),
    ],
)
def test_flags_and_choices(call, message):
    with pytest.raises(ValueError, match=message):
        call()


# --- arrays: real numbers in one dimension ---------------------------------------------------


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: sw.bifurcation(LEE, None), r"^speed_ratios: expected a 1-D array of numbers, got None$"),
        (lambda: sw.vg(LEE, np.array([1 + 1j, 2])), r"speeds: expected a 1-D array of real numbers, got a complex128"),
        (lambda: sw.vg(LEE, [1.0, 2j]), r"speeds: expected a 1-D array of real numbers, got a complex128"),
        (lambda: sw.vg(LEE, np.array([1.0, 2.0], dtype=object)), r"speeds: .* got an array of dtype object"),
        (lambda: sw.vg(LEE, np.array(["1", "2"])), r"speeds: .* got an array of dtype <U1"),
        (lambda: sw.vg(LEE, [1.0, None]), r"speeds: expected a 1-D array of numbers, got list \[1\.0, None\]"),
        (lambda: sw.vg(LEE, np.array([True, False])), r"speeds: .* got an array of dtype bool"),
        (lambda: sw.flutter_sweep(LEE, "0:60"), r"sweep_deg: expected a 1-D array of numbers, got str '0:60'"),
        (lambda: sw.flutter_sweep(LEE, {"a": 1.0}), r"sweep_deg: expected a 1-D array of numbers, got dict"),
        (lambda: sw.vg(LEE, [[1.0], [2.0, 3.0]]), r"speeds: expected a 1-D array of numbers"),
        (lambda: sw._core.grid_sweep(LEE, {"mu": [30.0 + 1j]}), r"mu: expected a 1-D array of real numbers"),
    ],
)
def test_arrays_are_real_and_one_dimensional(call, message):
    with pytest.raises(ValueError, match=message):
        call()


# --- a time history's size is checked before it runs -----------------------------------------


def test_simulate_refuses_more_rows_than_max_rows(lee):
    # τ to 2e6 at dτ = 0.05 keeps 4e7 rows (2.6 GB of states): refused up front, not run.
    with pytest.raises(ValueError, match=r"rows = 40000001: above the cap of 10000000 .*max_rows="):
        sw.simulate(lee, 1.5, tau_end=2e6)
    assert sw.simulate(lee, 1.5, tau_end=100.0, max_rows=2001).states.shape == (2001, 8)
    with pytest.raises(ValueError, match=r"rows = 2001: above the cap of 2000 "):
        sw.simulate(lee, 1.5, tau_end=100.0, max_rows=2000)
    assert sw.simulate(lee, 1.5, tau_end=100.0, every=10, max_rows=201).states.shape == (201, 8)
    with pytest.raises(ValueError, match="max_rows = 0: must be >= 1"):
        sw.simulate(lee, 1.5, tau_end=10.0, max_rows=0)


# --- case files ---------------------------------------------------------------------------------


def test_a_directory_is_not_a_case_file(tmp_path):
    with pytest.raises(IsADirectoryError, match="a directory, not a case file"):
        sw.Case.from_toml(tmp_path)
    with pytest.raises(IsADirectoryError, match="a directory"):
        sw.flutter(tmp_path)
    with pytest.raises(ValueError, match=r"case = '.*': a directory, neither a preset"):
        sw.flutter(str(tmp_path))


# --- pickling at every protocol ---------------------------------------------------------------


def _results(lee, lee_branch):
    hb = sw.harmonic_balance(lee, 1.5)
    jumps = sw.Jumps(
        ["branch", "time-domain"], ["jump-up", "jump-down"], np.array([2.4, 1.9]), np.array([np.nan, np.nan]),
        [2.4], [1.9], [(1.9, 2.4)], [("period-doubling", 2.1)], [2.41], [1.89],
        {"speed_ratio": np.array([1.0])}, {"speed_ratio": np.array([2.0])},
    )  # fmt: skip
    return [
        sw.flutter(lee),
        sw.flutter_sweep("eken-kaya-2015", [0.0, 30.0], threads=1),
        sw.vg(lee, [1.0, 2.0]),
        sw.simulate(lee, 1.5, tau_end=10.0),
        sw.lco(lee, 1.5),
        hb,
        sw.HarmonicBalance(*hb.__reduce__()[1][:-1], sw.Case(sweep_deg=30.0, b_omega_alpha=None)),
        lee_branch,
        jumps,
        sw.bifurcation(lee, [1.2, 1.5], "from-rest", tau_end=2000.0, threads=1, batched=True),
    ]


def _same(a, b) -> None:
    """Equal field by field (result classes compare by their constructor arguments)."""
    assert type(a) is type(b)
    if isinstance(a, sw.Case):
        assert a == b
    elif type(a).__module__ == "sweptwing._core":
        for x, y in zip(a.__reduce__()[1], b.__reduce__()[1], strict=True):
            _same(x, y)
    else:
        np.testing.assert_equal(a, b)


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
def test_every_case_pickles_at_every_protocol(protocol, lee):
    for c in (lee, sw.Case(sweep_deg=45, lift_slope=5.0), sw.Case(b_omega_alpha=None), sw.Case(alpha_deg=0.1 + 0.2)):
        back = pickle.loads(pickle.dumps(c, protocol=protocol))
        assert type(back) is sw.Case and back == c and back.to_dict() == c.to_dict()


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
def test_every_result_pickles_at_every_protocol(protocol, lee, lee_branch):
    results = _results(lee, lee_branch)
    assert {type(r) for r in results} == {
        sw.Flutter, sw.FlutterSweep, sw.Vg, sw.Simulation, sw.Lco, sw.HarmonicBalance, sw.Branch, sw.Jumps,
        sw.Bifurcation,
    }  # fmt: skip
    for r in results:
        back = pickle.loads(pickle.dumps(r, protocol=protocol))
        assert type(back) is type(r)
        assert repr(back) == repr(r)
        _same(r, back)
        a, b = r.to_dict(), back.to_dict()
        assert list(a) == list(b)
        for k in a:
            np.testing.assert_equal(a[k], b[k], err_msg=f"{type(r).__name__}.{k}")
        if isinstance(r, sw.HarmonicBalance):
            assert back.case == r.case
            np.testing.assert_array_equal(back.orbit(9)[1], r.orbit(9)[1])


def test_floquet_methods_agree_on_a_branch():
    """Hill's method (the cross-check) and the monodromy matrix (the default, also None) give the
    same stability along the lee-1997 branch; their leading exponents agree to 1e-9 per τ on the
    small orbits near the Hopf point, and to 1e-3 on the large ones, where Hill's truncation
    (N = H + 4 = 13) no longer resolves the orbit."""
    mono = sw.branch(LEE, to=2.5, harmonics=9)
    none = sw.branch(LEE, to=2.5, harmonics=9, floquet=None)
    hill = sw.branch(LEE, to=2.5, harmonics=9, floquet="hill")
    assert list(mono.stable) == list(hill.stable) == list(none.stable)
    assert not all(mono.stable) and any(mono.stable)
    diff = np.abs(np.asarray(mono.leading_exponent) - np.asarray(hill.leading_exponent))
    assert np.nanmax(diff[:10]) < 1e-9 and np.nanmax(diff) < 1e-3, diff
