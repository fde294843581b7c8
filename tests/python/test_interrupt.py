"""Ctrl-C (KeyboardInterrupt) stops the Rust work itself, not only the Python call: over the 2 s
after the interrupt the process spends under 0.2 s of CPU, and a second interrupted call leaves
no more threads than the first.

Each call runs in a fresh interpreter, so that nothing else in the process uses the CPU.
"""

import json
import subprocess
import sys

import pytest

SCRIPT = r"""
import _thread, json, os, threading, time
import numpy as np
import sweptwing as sw

def threads():
    return len(os.listdir("/proc/self/task"))

call = eval("lambda: " + CALL)

def once():
    threading.Timer(0.5, _thread.interrupt_main).start()
    try:
        call()
        outcome = "finished"
    except KeyboardInterrupt:
        outcome = "interrupted"
    c0 = time.process_time()
    time.sleep(2.0)
    return outcome, time.process_time() - c0, threads()

# Twice: the first call may start a pool that stays (rayon's, as wide as the machine); the
# second must not add threads.
first = once()
second = once()
print(json.dumps({"outcome": [first[0], second[0]], "cpu": max(first[1], second[1]), "before": first[2], "after": second[2]}))
"""

# Each of these runs for many seconds if nothing stops it.
CALLS = {
    "simulate": "sw.simulate('lee-1997', 1.5, tau_end=4e6, every=1000, decay_stop=False)",
    "lco": "sw.lco('lee-1997', 1.0001, dt=0.01, tau_end=1e6)",
    "vg": "sw.vg('lee-1997', np.linspace(0.5, 8.0, 400000))",
    # With Hill's method at H = 9 (2.4 s; each point's eigenproblem, which cannot stop half-way,
    # takes a few ms): the default monodromy matrix finishes this branch in 40 ms.
    "branch": "sw.branch('lee-1997', to=3.0, harmonics=9, floquet='hill')",
    "jumps": "sw.jumps('lee-1997', to=3.0, step=0.001)",
    "flutter_sweep": "sw.flutter_sweep('eken-kaya-2015', np.linspace(0.0, 60.0, 400000))",
    # A chaotic motion never settles, so the measurement runs to its τ limit (at 0.9999 U_L of
    # lee-1997 the motion comes to rest within a second, too soon for the timer).
    "bifurcation": "sw.bifurcation('lee-1997-freeplay', [0.28], tau_end=1e7)",
    "bifurcation_batched": "sw.bifurcation('lee-1997', [1.2, 1.3], 'from-rest', tau_end=1e7, batched=True)",
    # Lockstep lanes (the settling integrator) across the param values.
    # Arrays of speeds (issue 14): long runs stopped inside, and many short points stopped between.
    "lco_array": "sw.lco('lee-1997', np.linspace(1.0001, 1.0002, 64), dt=0.01, tau_end=1e6)",
    "harmonic_balance_array": "sw.harmonic_balance('lee-1997', np.linspace(1.1, 2.0, 200000))",
    # With a progress bar (a fake tqdm: the bar is moved from the calling thread while it polls).
    "lco_array_progress": "__import__('sys').modules.__setitem__('tqdm.auto', type('m', (), {'tqdm': "
    "type('b', (), {'__init__': lambda s, **k: None, 'update': lambda s, n: None, 'close': lambda s: None})})) "
    "or sw.lco('lee-1997', np.linspace(1.0001, 1.0002, 64), dt=0.01, tau_end=1e6, progress=True)",
    "atlas": "sw.atlas('lee-1997', ('sweep_deg', [0.0, 10.0]), speed_ratio=[1.0001], dt=0.01, tau_end=1e7)",
}


@pytest.mark.parametrize("name", sorted(CALLS))
def test_keyboard_interrupt_stops_the_rust_work(name):
    r = subprocess.run(
        [sys.executable, "-c", f"CALL = {CALLS[name]!r}\n" + SCRIPT],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert out["outcome"] == ["interrupted", "interrupted"], out
    assert out["cpu"] < 0.2, f"{name}: {out['cpu']:.3f} s of CPU in the 2 s after the interrupt"
    assert out["after"] <= out["before"], f"{name}: threads {out['before']} after one call, {out['after']} after two"
