#!/usr/bin/env python3
"""Peer baseline for the harmonic-balance benchmarks (BENCHMARKS.md, "Harmonic balance").

What it measures: a plain scipy harmonic-balance solver on the same problem as
`benches/harmonic_balance.rs` -- `lee-1997` (the 2-D section of Lee, Gong & Wong 1997,
gamma_alpha = 80), odd harmonics 1, 3, ..., 9, the same equations:

  * the coefficients A1..A11, B1..B11 of MODEL.md section 4 with section modes
    (c3 = c4 = c5 = 1, every spanwise constant zero, kappa = 0), C = 2 pi, R. T. Jones's Wagner
    function;
  * the lag states eliminated in the frequency domain, w = x / (i k omega + eps), giving the 2x2
    operator D(i k omega) per harmonic;
  * the cubic pitch spring B11 gamma_alpha theta^3 by alternating frequency and time (AFT) on
    4M + 4 samples (M = 9, no aliasing);
  * the phase fixed by b_1^theta = 0, with omega (per unit reduced time) taking its place.

It is solved with `scipy.optimize.fsolve` (MINPACK hybrd, finite-difference Jacobian, xtol 1e-12),
the way one would write it in Python without deriving a Jacobian. It prints:

  1. the linear flutter speed U*_L (MODEL.md: 6.285092) and the check of the LCO at U/U_L = 1.5
     against MODEL.md section 6 ("HB with 9 odd harmonics: 8.1353 deg, 0.69199"); the script
     stops if it does not reproduce them;
  2. the time of one solve at U/U_L = 1.5 started from the converged solution at 1.49 (best of
     several repeats, each timing a loop of solves);
  3. the time of a natural-continuation loop over 100 speeds U/U_L = 1.01 .. 3 (each solve
     started from the last converged solution, the first from the flutter mode with a 1 deg
     pitch amplitude), how many of those solves converged and the time spent in each kind.

Run it from the repository root with any Python 3 that has numpy and scipy, e.g.

    python3 -m venv /tmp/peervenv && /tmp/peervenv/bin/pip install numpy scipy
    /tmp/peervenv/bin/python benches/peers/hb_fsolve.py

(or `python benches/peers/hb_fsolve.py` where numpy and scipy are installed).
"""

import math
import sys
import time

import numpy as np
from scipy.optimize import fsolve

# ---- lee-1997 (MODEL.md section 5) ----------------------------------------------------------
from lee1997 import (  # noqa: E402  (the shared peer model)
    BETA_ALPHA,
    BETA_XI,
    EPS1,
    EPS2,
    GAMMA_ALPHA,
    GAMMA_XI,
    coefficients,
)

H = 9  # highest harmonic
HARMONICS = list(range(1, H + 1, 2))  # 1, 3, 5, 7, 9
NSAMP = 4 * H + 4  # AFT samples: a cube of harmonics <= H has harmonics <= 3H < NSAMP - H


def dynamic_matrix(a, b, lam):
    """D(lambda) for (xi, theta) ~ exp(lambda tau), lag states eliminated: w = x / (lambda + eps)."""
    l1, l2 = 1.0 / (lam + EPS1), 1.0 / (lam + EPS2)
    lam2 = lam * lam
    return np.array(
        [
            [lam2 * a[0] + lam * a[2] + a[4] + a[10] * BETA_XI + l1 * a[8] + l2 * a[9],
             lam2 * a[1] + lam * a[3] + a[5] + l1 * a[6] + l2 * a[7]],
            [lam2 * b[0] + lam * b[2] + b[4] + l1 * b[8] + l2 * b[9],
             lam2 * b[1] + lam * b[3] + b[5] + b[10] * BETA_ALPHA + l1 * b[6] + l2 * b[7]],
        ]
    )


def flutter_speed():
    """U*_L and omega per tau where det D(i omega) = 0 (Lambda = 0, so U* = U_n*)."""

    def f(z):
        un, w = z
        a, b, _, _ = coefficients(un)
        d = np.linalg.det(dynamic_matrix(a, b, 1j * w))
        return [d.real, d.imag]

    (un, w), _, ier, msg = fsolve(f, [6.3, 0.53 / 6.3], xtol=1e-13, full_output=True)
    if ier != 1 and max(abs(v) for v in f([un, w])) > 1e-12:
        sys.exit(f"flutter solve failed: {msg}")
    return un, w


# ---- the balance ----------------------------------------------------------------------------
# Unknowns u (20): per odd harmonic k: a_k^xi, b_k^xi, a_k^theta, b_k^theta; the slot of
# b_1^theta holds omega (the phase condition b_1^theta = 0).
PHASES = 2.0 * math.pi * np.arange(NSAMP) / NSAMP
KS = np.array(HARMONICS)
COS = np.cos(np.outer(KS, PHASES))  # (harmonics, samples)
SIN = np.sin(np.outer(KS, PHASES))
OMEGA_SLOT = 3


def unpack(u):
    c = u.reshape(len(HARMONICS), 4)
    omega = c[0, 3]
    axi, bxi, ath, bth = c[:, 0], c[:, 1], c[:, 2], c[:, 3].copy()
    bth[0] = 0.0
    return axi, bxi, ath, bth, omega


def make_residual(un):
    a, b, _, _ = coefficients(un)
    gx, ga = a[10] * GAMMA_XI, b[10] * GAMMA_ALPHA

    def residual(u):
        axi, bxi, ath, bth, omega = unpack(u)
        # AFT: the cubic terms sampled in time, back to Fourier coefficients.
        xi = axi @ COS + bxi @ SIN
        th = ath @ COS + bth @ SIN
        nx, nt = gx * xi**3, ga * th**3
        nxc, nxs = 2.0 / NSAMP * (COS @ nx), 2.0 / NSAMP * (SIN @ nx)
        ntc, nts = 2.0 / NSAMP * (COS @ nt), 2.0 / NSAMP * (SIN @ nt)
        r = np.empty(4 * len(HARMONICS))
        for i, k in enumerate(HARMONICS):
            d = dynamic_matrix(a, b, 1j * k * omega)
            x = np.array([axi[i] - 1j * bxi[i], ath[i] - 1j * bth[i]])
            nl = np.array([nxc[i] - 1j * nxs[i], ntc[i] - 1j * nts[i]])
            rk = d @ x + nl
            r[4 * i:4 * i + 4] = [rk[0].real, -rk[0].imag, rk[1].real, -rk[1].imag]
        return r

    return residual


def solve(un, guess):
    u, info, ier, msg = fsolve(make_residual(un), guess, xtol=1e-12, full_output=True)
    return u, ier == 1, info["nfev"]


def pitch_amplitude_deg(u):
    """Half the peak-to-peak of theta, sampled on 2^16 phases."""
    _, _, ath, bth, _ = unpack(u)
    ph = np.linspace(0.0, 2.0 * math.pi, 1 << 16, endpoint=False)
    th = ath @ np.cos(np.outer(KS, ph)) + bth @ np.sin(np.outer(KS, ph))
    return math.degrees(0.5 * (th.max() - th.min()))


def first_guess(un_l, w_l, un, amplitude):
    """First-harmonic start from the flutter mode, theta = amplitude cos(omega tau)."""
    a, b, _, _ = coefficients(un_l)
    d = dynamic_matrix(a, b, 1j * w_l)
    v = -d[0, 1] / d[0, 0]  # xi / theta of the flutter mode
    u = np.zeros(4 * len(HARMONICS))
    u[0], u[1], u[2] = amplitude * v.real, -amplitude * v.imag, amplitude
    u[OMEGA_SLOT] = w_l * un_l / un  # omega/omega_alpha kept, per tau scaled
    return u


def best_time(fn, repeats, number):
    best = math.inf
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - t) / number)
    return best


def main():
    un_l, w_l = flutter_speed()
    print(f"numpy {np.__version__}; scipy {__import__('scipy').__version__}; python {sys.version.split()[0]}")
    print(f"U*_L = {un_l:.6f} (MODEL.md 6.285092), omega/omega_alpha = {w_l * un_l:.6f} (0.528225)")

    # Check at 1.5 (reached by natural continuation from 1.01 in steps of 0.01).
    sol = first_guess(un_l, w_l, 1.01 * un_l, math.radians(1.0))
    for i in range(101, 151):
        sol, ok, _ = solve(i / 100 * un_l, sol)
        if not ok:
            sys.exit(f"no convergence at U/U_L = {i / 100}")
        if i == 149:
            at_149 = sol.copy()
    amp, freq = pitch_amplitude_deg(sol), sol[OMEGA_SLOT] * 1.5 * un_l
    print(f"U/U_L 1.5, H = 9 (odd): pitch amplitude {amp:.5f} deg, omega/omega_alpha {freq:.5f} "
          f"(MODEL.md 8.1353 deg, 0.69199)")
    if abs(amp / 8.1353 - 1) > 1e-4 or abs(freq / 0.69199 - 1) > 1e-4:
        sys.exit("does not reproduce MODEL.md: not timing")

    # 2. One solve from the converged solution at 1.49.
    un = 1.5 * un_l
    _, ok, nfev = solve(un, at_149)
    assert ok
    t_one = best_time(lambda: solve(un, at_149), repeats=7, number=50)
    print(f"one fsolve from the 1.49 solution: {t_one * 1e3:.3f} ms (best of 7 x 50; {nfev} residual calls)")

    # 3. Natural continuation over 100 speeds 1.01 .. 3.
    ratios = np.linspace(1.01, 3.0, 100)
    start = first_guess(un_l, w_l, ratios[0] * un_l, math.radians(1.0))

    def sweep():
        # Each solve starts from the last converged solution (a failed one is not a start).
        u, good, calls, sols, t_ok, t_fail = start, 0, 0, [], 0.0, 0.0
        for r in ratios:
            t = time.perf_counter()
            v, ok, nfev = solve(r * un_l, u)
            dt = time.perf_counter() - t
            calls += nfev
            if ok:
                good, u, t_ok = good + 1, v, t_ok + dt
            else:
                t_fail += dt
            sols.append(v if ok else None)
        return good, calls, sols, t_ok, t_fail

    runs = []
    for _ in range(5):
        t = time.perf_counter()
        out = sweep()
        runs.append((time.perf_counter() - t, out))
    t_loop, (good, calls, sols, t_ok, t_fail) = min(runs, key=lambda x: x[0])
    last = max(i for i, u in enumerate(sols) if u is not None)
    failed = [f"{r:.3f}" for r, u in zip(ratios, sols) if u is None]
    print(f"100-speed loop 1.01..3: {t_loop * 1e3:.1f} ms (best of 5), {good}/100 converged "
          f"({t_ok * 1e3:.1f} ms in them, {t_ok / good * 1e3:.3f} ms each; {t_fail * 1e3:.1f} ms in the failures), "
          f"{calls} residual calls; last converged U/U_L {ratios[last]:.3f} ({pitch_amplitude_deg(sols[last]):.4f} deg)")
    if failed:
        print(f"  not converged (ier != 1) at U/U_L = {failed[0]} .. {failed[-1]} ({len(failed)} speeds): "
              f"natural continuation cannot pass the fold of the branch")


if __name__ == "__main__":
    main()
