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
    assert isinstance(ax, Axes) and len(ax.lines) == 8 + 1  # eight roots and the zero line
    assert isinstance(sw.plot.vg(r, quantity="growth_rate"), Axes)
    fig, (a1, a2) = plt.subplots(1, 2)
    assert sw.plot.vg(r, ax=a1) is a1
    assert sw.plot.vf(r, ax=a2) is a2 and 1 <= len(a2.lines) <= 8
    fig.savefig(tmp_path / "vg.png")
    assert (tmp_path / "vg.png").stat().st_size > 1000
    with pytest.raises(ValueError, match="quantity"):
        sw.plot.vg(r, quantity="mass")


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
