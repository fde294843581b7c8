#!/usr/bin/env python3
"""Peer baseline for the bifurcation-diagram benchmark (BENCHMARKS.md, "Bifurcation diagram
against scipy solve_ivp").

What it measures: the wall time of a from-rest bifurcation diagram of `lee-1997` (the 2-D
section of Lee, Gong & Wong 1997, gamma_alpha = 80) written the plain Python way -- scipy
`solve_ivp` (RK45, rtol 1e-8, atol 1e-10) in a Python loop over 100 speed ratios
U/U_L = 1.05 .. 3.0, each speed from rest (theta(0) = 1 deg, the other states 0) to tau = 5 000,
the Poincare points being the pitch maxima after tau = 2 500 (an event on theta' = 0, falling,
direction -1) -- against the same diagram from the installed package,
`sweptwing.bifurcation(case, speed_ratios, direction="from-rest", tau_end=5000)`, both
`batched=False` (settling test per speed, then 1 500 tau of points) and `batched=True` (8 speeds
in lockstep to tau_end, maxima after tau_end / 2), on all cores (the default) and on one thread.

The right-hand side is built from docs/MODEL.md section 4: the coefficients A1..A12, B1..B12
with section modes (c3 = c4 = c5 = 1, every spanwise constant zero, kappa = 0, sweep 0),
C_La = 2 pi, R. T. Jones's Wagner function (psi1 0.165, psi2 0.335, eps1 0.0455, eps2 0.3),
the initial-value forcing (A12xi xi0 + A12theta theta0) phi'(tau) (and B12), the 8 states
X = [xi, xi', theta, theta', w1, w2, w3, w4] with w1,2 the lags of theta (eps1, eps2) and w3,4
those of xi, and (xi'', theta'') from the 2x2 mass matrix. U_L = 6.285092 (MODEL.md section 6;
U* = U_n* at zero sweep).

It prints, in order:

  1. the model check: the pitch amplitude (half the peak-to-peak of theta over the last 500 tau of
     a tau = 5 000 run) at U/U_L = 1.5 against MODEL.md section 6 (8.1357 deg); it stops without
     timing anything if they differ by more than 1e-3 (relative);
  2. the agreement of the Poincare points of the scipy diagram with both sweptwing variants at
     every speed (and in detail at a few);
  3. the wall (and CPU) times, best of N runs (N = 3 by default, or the first argument), the
     runs alternating scipy and sweptwing, and the ratios scipy / sweptwing.

Run it from the repository root with a Python that has numpy, scipy and the installed sweptwing
package (`pip install --no-build-isolation ./crates/sweptwing-py` into it, see README.md):

    python benches/peers/bifurcation_solve_ivp.py        # best of 3
    python benches/peers/bifurcation_solve_ivp.py 5      # best of 5

One scipy diagram takes minutes; the sweptwing ones take a fraction of a second.
"""

import math
import sys
import time

import numpy as np
import scipy
from scipy.integrate import solve_ivp

import sweptwing as sw

# ---- lee-1997 (MODEL.md section 5): the shared peer model -----------------------------------
from lee1997 import (  # noqa: E402  (the shared peer model)
    BETA_ALPHA,
    BETA_XI,
    EPS1,
    EPS2,
    GAMMA_ALPHA,
    GAMMA_XI,
    PSI1,
    PSI2,
    coefficients,
)

U_L = 6.285092  # MODEL.md section 6 (U* = U_n* at zero sweep)
X0 = np.array([0.0, 0.0, math.radians(1.0), 0.0, 0.0, 0.0, 0.0, 0.0])

# ---- the diagram ----------------------------------------------------------------------------
RATIOS = np.linspace(1.05, 3.0, 100)
TAU_END = 5000.0
TAU_TRANSIENT = 2500.0
RTOL, ATOL = 1e-8, 1e-10
DISTINCT_TOL = 1e-4  # the same merging of equal points as sweptwing's batched diagram


def make_rhs(un, x0):
    """X' = F(tau, X) at U_n* for a run started at x0 (lags zero): MODEL.md section 4."""
    a, b, a12, b12 = coefficients(un)
    minv = np.linalg.inv(np.array([[a[0], a[1]], [b[0], b[1]]]))
    # Generalised forces per unit state, state order [xi, xi', theta, theta', w1, w2, w3, w4].
    fa = -np.array([a[4] + a[10] * BETA_XI, a[2], a[5], a[3], a[6], a[7], a[8], a[9]])
    fb = -np.array([b[4], b[2], b[5] + b[10] * BETA_ALPHA, b[3], b[6], b[7], b[8], b[9]])
    rows = minv @ np.vstack([fa, fb])  # (xi'', theta'') per unit state
    jac = np.zeros((8, 8))
    jac[0, 1] = jac[2, 3] = 1.0
    jac[1], jac[3] = rows
    jac[4, 2] = jac[5, 2] = jac[6, 0] = jac[7, 0] = 1.0
    jac[4, 4], jac[5, 5], jac[6, 6], jac[7, 7] = -EPS1, -EPS2, -EPS1, -EPS2
    cubic = minv @ np.diag([-a[10] * GAMMA_XI, -b[10] * GAMMA_ALPHA])  # per (xi^3, theta^3)
    drive = minv @ np.array([a12[0] * x0[0] + a12[1] * x0[2], b12[0] * x0[0] + b12[1] * x0[2]])
    c00, c01, c10, c11 = cubic[0, 0], cubic[0, 1], cubic[1, 0], cubic[1, 1]
    d0, d1 = drive

    def rhs(tau, x):
        dx = jac @ x
        xi3, th3 = x[0] ** 3, x[2] ** 3
        dphi = PSI1 * EPS1 * math.exp(-EPS1 * tau) + PSI2 * EPS2 * math.exp(-EPS2 * tau)
        dx[1] += c00 * xi3 + c01 * th3 + d0 * dphi
        dx[3] += c10 * xi3 + c11 * th3 + d1 * dphi
        return dx

    return rhs


def pitch_max(tau, x):
    return x[3]


pitch_max.direction = -1.0  # theta' = 0 falling: a pitch maximum


def pitch_min(tau, x):
    return x[3]


pitch_min.direction = 1.0


def run(ratio, events=(pitch_max,)):
    sol = solve_ivp(make_rhs(ratio * U_L, X0), (0.0, TAU_END), X0, method="RK45", rtol=RTOL,
                    atol=ATOL, events=list(events))
    if sol.status != 0:
        sys.exit(f"solve_ivp failed at U/U_L = {ratio}: {sol.message}")
    return sol


def poincare_points(sol):
    """Pitch maxima after the transient, degrees, equal ones merged (as sweptwing's batched)."""
    tau, y = sol.t_events[0], sol.y_events[0]
    pts = np.sort(np.degrees(y[tau >= TAU_TRANSIENT, 2]))
    if len(pts) == 0:
        return pts
    tol = DISTINCT_TOL * max(pts[-1] - pts[0], np.abs(pts).max(), 1e-12)
    out = [pts[0]]
    for v in pts[1:]:
        if abs(v - out[-1]) > tol:
            out.append(v)
    return np.array(out)


def diagram():
    """The scipy diagram: a plain loop over the speeds, each from rest (and its RHS calls, steps)."""
    points, nfev, steps = [], 0, 0
    for r in RATIOS:
        sol = run(r)
        points.append(poincare_points(sol))
        nfev, steps = nfev + sol.nfev, steps + len(sol.t) - 1
    return points, nfev, steps


def package_diagram(batched, threads=None):
    case = sw.Case.preset("lee-1997")
    return sw.bifurcation(case, RATIOS, direction="from-rest", tau_end=TAU_END, batched=batched,
                          threads=threads)


def by_speed(bif):
    sr, al = np.asarray(bif.speed_ratio), np.asarray(bif.alpha_deg)
    return [np.sort(al[sr == r]) for r in RATIOS]


def timed(fn):
    w, c = time.perf_counter(), time.process_time()
    out = fn()
    return time.perf_counter() - w, time.process_time() - c, out


def compare(name, ours, peer):
    """Largest difference of the Poincare points over the speeds with the same point count."""
    same, worst_abs, worst_rel, worst_at, differ = 0, 0.0, 0.0, None, []
    for r, o, p in zip(RATIOS, ours, peer):
        if len(o) != len(p):
            differ.append(f"{r:.4f} ({len(p)} scipy, {len(o)} sweptwing)")
            continue
        same += 1
        if len(o):
            d = np.abs(o - p).max()
            rel = d / np.abs(p).max()
            worst_abs = max(worst_abs, d)
            if rel > worst_rel:
                worst_rel, worst_at = rel, r
    print(f"  vs sweptwing {name}: same point count at {same}/100 speeds; there, largest |diff| "
          f"{worst_abs:.2e} deg, {worst_rel:.2e} of the largest |point| (at U/U_L {worst_at:.4f})")
    if differ:
        print(f"    point counts differ at: {', '.join(differ)}")


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    print(f"numpy {np.__version__}; scipy {scipy.__version__}; python {sys.version.split()[0]}; "
          f"sweptwing {sw.__version__}")

    # 1. The model check at U/U_L = 1.5 (MODEL.md section 6), before any timing.
    sol = run(1.5, events=(pitch_max, pitch_min))
    (t_hi, y_hi), (t_lo, y_lo) = zip(sol.t_events, sol.y_events)
    hi = y_hi[t_hi >= TAU_END - 500.0, 2]
    lo = y_lo[t_lo >= TAU_END - 500.0, 2]
    amp = math.degrees(0.5 * (hi.max() - lo.min()))
    print(f"check U/U_L 1.5: pitch amplitude {amp:.5f} deg over tau 4500..5000 ({len(hi)} maxima, "
          f"spread {math.degrees(np.ptp(hi)):.1e} deg; MODEL.md 8.1357 deg), {sol.nfev} RHS calls")
    if abs(amp / 8.1357 - 1.0) > 1e-3:
        sys.exit("does not reproduce MODEL.md: not timing")

    # 2. + 3. Alternate the scipy diagram and the package's, best of `repeats`.
    variants = {  # name: (batched, threads)
        "batched=False": (False, None),
        "batched=True": (True, None),
        "batched=False, threads=1": (False, 1),
        "batched=True, threads=1": (True, 1),
    }
    best = {k: (math.inf, math.inf) for k in ["scipy", *variants]}
    runs = {k: [] for k in best}
    results = {}
    for i in range(repeats):
        w, c, (peer, nfev, steps) = timed(diagram)
        runs["scipy"].append(w)
        best["scipy"] = min(best["scipy"], (w, c))
        results["scipy"] = peer
        print(f"  run {i + 1}/{repeats}: scipy diagram {w:.1f} s wall, {c:.1f} s CPU; {steps} RK45 steps, "
              f"{nfev} RHS calls ({w / nfev * 1e6:.1f} us per call, all in)", flush=True)
        for _ in range(5):
            for name, (batched, threads) in variants.items():
                w, c, bif = timed(lambda: package_diagram(batched, threads))
                runs[name].append(w)
                best[name] = min(best[name], (w, c))
                results[name] = by_speed(bif)

    peer = results["scipy"]
    print("Poincare points (pitch maxima after the transient), scipy against sweptwing:")
    for name in ("batched=False", "batched=True"):
        compare(name, results[name], peer)
    for i in (0, 25, 50, 75, 99):
        print(f"  U/U_L {RATIOS[i]:.4f}: scipy {np.array2string(peer[i], precision=6)}")
        for name in ("batched=False", "batched=True"):
            o = results[name][i]
            rel = (np.abs(o - peer[i]) / np.abs(peer[i])).max() if len(o) == len(peer[i]) else math.nan
            print(f"    sweptwing {name:14s} {np.array2string(o, precision=6)}  (largest relative "
                  f"diff per point {rel:.1e})")

    w_peer = best["scipy"][0]
    print(f"Wall times, best of {repeats} (scipy) / best of {5 * repeats} (sweptwing), spread over "
          f"the runs in brackets; CPU time of the best run:")
    for name, (w, c) in best.items():
        ratio = "" if name == "scipy" else f"   scipy / this = {w_peer / w:.0f}x"
        print(f"  {name:26s} {w:9.3f} s wall ({min(runs[name]):.3f}-{max(runs[name]):.3f}), "
              f"{c:8.3f} s CPU{ratio}")


if __name__ == "__main__":
    main()
