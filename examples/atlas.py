"""sweptwing atlas: what the Eken & Kaya (2015) wing settles into over sweep angle and speed, as an
xarray Dataset, with the bifurcation curves drawn over the map.

Runs headless (matplotlib's Agg backend) and writes a PNG:

    python examples/atlas.py [OUT.png]     # default: atlas.png
"""

import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sweptwing as sw  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "atlas.png"

# The grid: sweep angle Λ against U/U_L, each angle relative to its own flutter speed. Every
# point is a run from the case's initial condition until its transient settles (sw.lco).
ds = sw.atlas(
    "eken-kaya-2015",
    param=("sweep_deg", np.arange(0.0, 61.0, 5.0)),
    speed_ratio=np.round(np.arange(1.02, 2.01, 0.04), 2),
)
print(ds)
lco = ds["amplitude_deg"].where(ds["kind"] == "lco")
print(f"LCO pitch amplitude {float(lco.min()):.2f} to {float(lco.max()):.2f} deg")

# The bifurcation curves over the same sweep range (Hopf, folds, ...): a DataFrame.
curves = sw.curves("eken-kaya-2015", param=("sweep_deg", (0.0, 60.0)))
print(f"{len(curves)} curve points")

fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
sw.plot.atlas(ds, "amplitude_deg", curves=curves, ax=left)
left.set_title("LCO pitch amplitude")
sw.plot.atlas(ds, "frequency_ratio", ax=right, cmap="viridis")
right.set_title("LCO frequency ω/ω_α")
fig.savefig(out, dpi=110)
print(f"wrote {out}")
