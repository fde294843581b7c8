# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # The paper in ten minutes
#
# Eken & Kaya (2015) ask how the sweep angle changes the flutter boundary and the limit-cycle
# oscillations (LCO) of a wing with a cubic pitch spring. This notebook recomputes their
# answer with sweptwing: the flutter speed against sweep (their Fig. 2 and Table 2), the LCO
# branch with its stability at 30°, and the 60° bifurcation diagram (Fig. 5a), where the
# cycles lose their symmetry.

# %%
import matplotlib.pyplot as plt
import numpy as np

import sweptwing as sw

wing = sw.Case.preset("eken-kaya-2015")
print(f"mu = {wing.mu}, a = {wing.a}, x_alpha = {wing.x_alpha}, r_alpha = {wing.r_alpha}")

# %% [markdown]
# ## Flutter against sweep (Fig. 2, Table 2)
#
# With the 2π lift slope the flutter speed first falls, to a minimum near 15°, then rises;
# with the 3-D slope it rises from the start.

# %%
fs = sw.flutter_sweep(wing, np.arange(0.0, 61.0, 2.0))
ax = sw.plot.flutter_sweep(fs, y="velocity_m_s")
ax.figure.set_size_inches(6, 3.5)
plt.show()

# %% [markdown]
# The rows of Table 2, as a pandas DataFrame (the units in its `attrs`):

# %%
t2 = sw.flutter_sweep(wing, [0.0, 30.0, 45.0, 60.0]).to_pandas()
t2[["sweep_deg", "lift_slope", "velocity_m_s", "frequency_ratio"]]

# %% [markdown]
# ## The LCO branch at 30°
#
# Above the flutter speed the cubic spring limits the motion. Harmonic balance, continued in
# speed, gives the branch; the monodromy matrix gives each orbit's stability.

# %%
b = sw.branch(wing, to=2.0, sweep_deg=30.0)
ax = sw.plot.branch(b)
ax.figure.set_size_inches(6, 3.5)
plt.show()
print("onset:", b.criticality, "| labels:", [l for l in b.label if l is not None])

# %% [markdown]
# ## The 60° bifurcation diagram (Fig. 5a)
#
# Swept back 60°, the wing's cycles gain a mean (they become asymmetric) past a
# symmetry-breaking point, and the diagram's Poincaré points split.

# %%
d = sw.bifurcation(wing, np.linspace(1.0, 2.2, 25), direction="up", sweep_deg=60.0)
ax = sw.plot.bifurcation(d)
ax.figure.set_size_inches(6, 3.5)
plt.show()

# %% [markdown]
# The paper's 60° amplitudes reach far beyond the model's small-angle range (about 15° of
# pitch, see the Limitations page): the diagram is the model's, not a wing's.
