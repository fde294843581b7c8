"""sweptwing.plot: every helper draws on (and returns) matplotlib Axes, headless."""

import numpy as np
import pytest

import sweptwing as sw

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def test_vg_and_vf(lee, tmp_path):
    r = sw.vg(lee, np.linspace(0.5, 8.0, 30))
    ax = sw.plot.vg(r)
    # The four structural roots and the zero line; the four lag roots are hidden by default.
    assert isinstance(ax, Axes) and len(ax.lines) == 4 + 1
    assert isinstance(sw.plot.vg(r, quantity="growth_rate"), Axes)
    fig, (a1, a2) = plt.subplots(1, 2)
    assert sw.plot.vg(r, ax=a1) is a1
    assert sw.plot.vf(r, ax=a2) is a2 and 1 <= len(a2.lines) <= 8
    fig.savefig(tmp_path / "vg.png")
    assert (tmp_path / "vg.png").stat().st_size > 1000
    with pytest.raises(ValueError, match="quantity"):
        sw.plot.vg(r, quantity="mass")


def test_vg_and_vf_hide_the_aerodynamic_lag_roots_by_default(lee):
    r = sw.vg(lee, np.linspace(0.5, 8.0, 30))
    structural = sw.plot.structural_roots(r)
    # Half the roots are structural; the lag roots never oscillate and sit near -ε₁, -ε₂ < 0.
    assert structural.sum() == 4
    assert np.all(np.abs(r.imag[:, ~structural]) < 1e-9) and np.all(r.real[:, ~structural] < 0)
    assert np.all(np.abs(r.imag[0, structural]) > 1e-3)
    drawn = [ln.get_label() for ln in sw.plot.vg(r).lines if ln.get_label().startswith("root")]
    assert drawn == [f"root {k}" for k in np.flatnonzero(structural)]
    shown = [ln.get_label() for ln in sw.plot.vg(r, show_lag_roots=True).lines if ln.get_label().startswith("root")]
    assert len(shown) == 8 and sum("(lag)" in x for x in shown) == 4
    _, ax = plt.subplots()
    hidden = len(sw.plot.vf(r, ax=ax).lines)
    _, ax = plt.subplots()
    assert len(sw.plot.vf(r, ax=ax, show_lag_roots=True).lines) == hidden + 4
    with pytest.raises(ValueError, match="show_lag_roots"):
        sw.plot.vg(r, show_lag_roots="yes")


def test_flutter_sweep_plot(eken):
    r = sw.flutter_sweep(eken, np.arange(0.0, 61.0, 15.0))
    ax = sw.plot.flutter_sweep(r)
    assert isinstance(ax, Axes) and len(ax.lines) == 2
    np.testing.assert_array_equal(ax.lines[0].get_xdata(), np.arange(0.0, 61.0, 15.0))
    assert isinstance(sw.plot.flutter_sweep(r, y="velocity_m_s"), Axes)
    with pytest.raises(ValueError, match="y ="):
        sw.plot.flutter_sweep(r, y="mass")


def test_bifurcation_plot(lee):
    r = sw.bifurcation(lee, np.linspace(0.9, 1.6, 6), "both", tau_end=3000.0)
    ax = sw.plot.bifurcation(r)
    assert isinstance(ax, Axes) and len(ax.collections) == 2  # up and down
    assert ax.get_legend() is not None


def test_branch_plot_solid_stable_dashed_unstable(lee_branch):
    ax = sw.plot.branch(lee_branch)
    assert isinstance(ax, Axes)
    styles = {line.get_linestyle() for line in ax.lines if len(line.get_xdata()) > 1}
    assert styles == {"-", "--"}
    labelled = [t.get_text() for t in ax.texts]
    assert labelled.count("fold") == 2 and "hopf" in labelled
    assert isinstance(sw.plot.branch(lee_branch, y="frequency_ratio"), Axes)


def test_phase_portraits(lee):
    sim = sw.simulate(lee, 1.5, tau_end=400.0)
    ax = sw.plot.phase_portrait(sim, skip_tau=200.0)
    assert isinstance(ax, Axes)
    x = ax.lines[0].get_xdata()
    assert len(x) == (sim.tau >= 200.0).sum()
    hb = sw.harmonic_balance(lee, 1.5)
    ax = sw.plot.phase_portrait(hb, x="xi", y="theta", degrees=False)
    assert len(ax.lines[0].get_xdata()) == 512
    assert isinstance(sw.plot.phase_portrait((sim.tau, sim.states)), Axes)
    with pytest.raises(ValueError, match="not a state"):
        sw.plot.phase_portrait(sim, x="alpha")
