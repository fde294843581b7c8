"""The GIL is released during computations, Ctrl-C stops them, and the Python call overhead of
``flutter`` is small."""

import _thread
import os
import threading
import time

import numpy as np
import pytest

import sweptwing as sw

ANGLES = np.arange(0.0, 61.0)  # 61 flutter solves, about 50 ms on one core


def _sweep() -> None:
    sw.flutter_sweep("eken-kaya-2015", ANGLES, "2pi", threads=1)


def _serial() -> float:
    t = time.perf_counter()
    _sweep()
    _sweep()
    return time.perf_counter() - t


def _rust_threads() -> float:
    """The same work as one call on a two-thread Rust pool: what the machine allows now."""
    t = time.perf_counter()
    sw.flutter_sweep("eken-kaya-2015", np.concatenate([ANGLES, ANGLES]), "2pi", threads=2)
    return time.perf_counter() - t


def _threaded() -> float:
    workers = [threading.Thread(target=_sweep) for _ in range(2)]
    t = time.perf_counter()
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    return time.perf_counter() - t


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs two cores to run two sweeps at once")
def test_two_threads_run_two_sweeps_in_parallel():
    _sweep()  # warm up
    serial, threaded, rust = [], [], []
    # Best times over up to ten alternating rounds (stopping once the speed-up shows), so that a
    # moment when another process holds a core hurts no side alone.
    for _ in range(10):
        serial.append(_serial())
        threaded.append(_threaded())
        rust.append(_rust_threads())
        speedup = min(serial) / min(threaded)
        available = min(serial) / min(rust)
        if len(serial) >= 3 and speedup > 1.3:
            break
    print(f"\nGIL release: two flutter_sweep calls serial {min(serial) * 1e3:.1f} ms, "
          f"in two Python threads {min(threaded) * 1e3:.1f} ms: speed-up {speedup:.2f} "
          f"(two Rust threads: {available:.2f}; {len(serial)} rounds)")  # fmt: skip
    if available < 1.4 and speedup <= 1.3:
        pytest.skip(f"the machine is busy: even two Rust threads only gave {available:.2f}x")
    assert speedup > 1.3


def _best_times(case, max_speed: float, rounds: int = 10, calls: int = 20):
    """Best Rust-side and best Python-side time of one flutter call, interleaved."""
    rust, python = [], []
    for _ in range(rounds):
        rust.append(sw._core._flutter_timed(case, calls, max_speed=max_speed))
        for _ in range(calls):
            t = time.perf_counter()
            sw.flutter(case, max_speed=max_speed)
            python.append(time.perf_counter() - t)
    return min(rust), min(python)


def test_flutter_call_overhead_is_under_20_us(lee):
    """Python-side cost of ``sw.flutter(case)`` beyond the Rust solve (best of many each).

    On the full solve (about 0.8 ms) the difference drowns in run-to-run noise of ~10 µs, so
    the bound is checked on a search that stops after the first scan step (a few µs in Rust,
    the same conversions, GIL release and result object on the Python side)."""
    sw.flutter(lee)
    rust, python = _best_times(lee, 100.0)
    print(f"\nflutter(case), full solve: Rust {rust * 1e6:.1f} µs, from Python {python * 1e6:.1f} µs "
          f"(difference {(python - rust) * 1e6:+.1f} µs)")  # fmt: skip
    rust, python = _best_times(lee, 0.051, rounds=20, calls=100)
    overhead = python - rust
    print(f"flutter(case), one scan step: Rust {rust * 1e6:.2f} µs, from Python {python * 1e6:.2f} µs: "
          f"overhead {overhead * 1e6:.2f} µs")  # fmt: skip
    assert sw.flutter(lee, max_speed=0.051).kind == "stable"
    assert overhead < 20e-6


def _interrupt_after(seconds: float) -> threading.Timer:
    timer = threading.Timer(seconds, _thread.interrupt_main)
    timer.start()
    return timer


def test_ctrl_c_stops_a_long_simulation(lee):
    # τ to 4e6 at dτ = 0.05 is 8e7 RK4 steps: several seconds uninterrupted.
    timer = _interrupt_after(0.3)
    t = time.perf_counter()
    try:
        with pytest.raises(KeyboardInterrupt):
            sw.simulate(lee, 1.5, tau_end=4e6, every=10_000)
    finally:
        timer.cancel()
    elapsed = time.perf_counter() - t
    assert elapsed < 1.5, elapsed
    assert sw.flutter(lee).kind == "flutter"  # still usable


def test_ctrl_c_stops_a_sweep_between_points(lee):
    ratios = np.linspace(1.05, 2.0, 400)
    timer = _interrupt_after(0.3)
    t = time.perf_counter()
    try:
        with pytest.raises(KeyboardInterrupt):
            sw.bifurcation(lee, ratios, "from-rest", threads=1)
    finally:
        timer.cancel()
    assert time.perf_counter() - t < 1.5


def test_calls_from_threads_give_the_same_results(eken):
    ref = sw.flutter_sweep(eken, [0.0, 20.0, 40.0]).speed
    out: list = [None] * 4

    def work(i: int) -> None:
        out[i] = sw.flutter_sweep(eken, [0.0, 20.0, 40.0], threads=1).speed

    ts = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for x in ts:
        x.start()
    for x in ts:
        x.join()
    for o in out:
        np.testing.assert_array_equal(o, ref)
