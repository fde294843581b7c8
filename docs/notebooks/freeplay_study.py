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
# # A freeplay study
#
# Freeplay in the pitch spring produces limit cycles far below the linear flutter speed.
# This notebook takes the `lee-1997-freeplay` section (±0.25° of freeplay), finds its LCOs
# by time marching, continues their branch by harmonic balance, and checks how the amplitude
# scales with the gap.

# %%
import matplotlib.pyplot as plt
import numpy as np

import sweptwing as sw

case = sw.Case.preset("lee-1997-freeplay")
print(case.pitch_kind, "gap start", case.pitch_gap_start_deg, "deg, width", case.pitch_gap_width_deg, "deg")

# %% [markdown]
# ## Time marching below flutter

# %% [markdown]
# An array of speeds runs the points in parallel and gives one table, a row per speed (each row
# equal to the single call); in a notebook it shows as a table with units.

# %%
table = sw.lco(case, speed_ratio=np.array([0.6, 0.7, 0.8, 0.9]))
table

# %% [markdown]
# ## The branch from 0.8 U_L
#
# Freeplay cycles have no Hopf onset: the branch starts from the time-domain cycle at a speed
# and is continued both ways.

# %%
down = sw.branch(case, from_=0.8, to=0.5, harmonics=15)
up = sw.branch(case, from_=0.8, to=0.95, harmonics=15)
fig, ax = plt.subplots(figsize=(6, 3.5))
sw.plot.branch(down, ax=ax)
sw.plot.branch(up, ax=ax)
plt.show()

# %% [markdown]
# ## Amplitude in proportion to the gap
#
# A piecewise-linear system has no scale of its own: doubling the gap (and the initial
# condition) doubles the cycle.

# %%
a1 = sw.lco(case, speed_ratio=0.8).amplitude_deg
wide = case.replace(pitch_gap_start_deg=2 * case.pitch_gap_start_deg,
                    pitch_gap_width_deg=2 * case.pitch_gap_width_deg,
                    alpha_deg=2 * case.alpha_deg)
a2 = sw.lco(wide, speed_ratio=0.8).amplitude_deg
print(f"{a1:.6f} deg, {a2:.6f} deg with twice the gap: ratio {a2 / a1:.6f}")
