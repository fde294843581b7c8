"""sweptwing quick start: a flutter speed, and a bifurcation diagram with its LCO branch.

Runs headless (matplotlib's Agg backend) and writes a PNG:

    python examples/quickstart.py [OUT.png]     # default: quickstart.png
"""

import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sweptwing as sw  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "quickstart.png"

# 1. The linear flutter speed of the Eken & Kaya (2015) wing swept back 30°.
wing = sw.Case.preset("eken-kaya-2015").replace(sweep_deg=30.0)
f = sw.flutter(wing)
print(f"Λ = 30°: {f.kind} at U* = {f.speed:.4f} ({f.velocity_m_s:.2f} m/s), ω/ω_α = {f.frequency_ratio:.4f}")

# Flutter speed against sweep for both lift slopes (paper Fig. 2).
fs = sw.flutter_sweep(wing, np.arange(0.0, 61.0, 2.0))

# 2. Limit cycles of the Lee, Gong & Wong (1997) section: the Poincaré points of a sweep up and
#    back down in speed show the hysteresis between the two folds of the LCO branch.
lee = sw.Case.preset("lee-1997")
diagram = sw.bifurcation(lee, np.linspace(0.9, 2.6, 60), direction="both")
branch = sw.branch(lee, to=2.6)
folds = [round(float(r), 3) for r, label in zip(branch.speed_ratio, branch.label) if label == "fold"]
print(f"lee-1997: {branch.criticality} onset at U*_L = {branch.flutter.speed:.6f}, folds at U/U_L = {folds}")

fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
sw.plot.flutter_sweep(fs, ax=left, y="velocity_m_s")
left.set_title("Eken & Kaya (2015) wing: flutter speed")
sw.plot.bifurcation(diagram, ax=right, color=None)
sw.plot.branch(branch, ax=right, color="k", lw=1.0)
right.set_ylim(0.0, None)
right.set_title("lee-1997: bifurcation diagram and LCO branch")
fig.savefig(out, dpi=110)
print(f"wrote {out}")
