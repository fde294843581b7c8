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


def _legend_texts(ax) -> list:
    from matplotlib.legend import Legend

    legends = [ax.get_legend(), *(a for a in ax.artists if isinstance(a, Legend))]
    return [t.get_text() for leg in legends if leg is not None for t in leg.get_texts()]


def test_amplitude_plots_shade_beyond_the_model_validity(eken):
    # Up to 1.5 U_L the amplitude passes 15°: the region above is shaded, with a legend entry.
    r = sw.branch(eken, to=1.5, stability=False)
    ax = sw.plot.branch(r)
    assert sw.plot.OUTSIDE_VALIDITY in _legend_texts(ax)
    lo, hi = ax.get_ylim()
    spans = [p for p in ax.patches if p.get_label() == sw.plot.OUTSIDE_VALIDITY]
    assert len(spans) == 1 and hi > sw.MAX_VALID_PITCH_DEG
    # Below 15° throughout: nothing shaded.
    small = sw.branch(eken, to=1.03, stability=False)
    assert sw.plot.OUTSIDE_VALIDITY not in _legend_texts(sw.plot.branch(small))
    diagram = sw.bifurcation(eken, np.array([1.02, 1.5]), "from-rest")
    assert sw.plot.OUTSIDE_VALIDITY in _legend_texts(sw.plot.bifurcation(diagram))


def test_atlas_map_veils_the_points_beyond_the_model_validity(eken):
    raw = sw._core.atlas(eken, ("sweep_deg", [0.0, 60.0]), speed_ratio=[1.02, 1.5])
    assert list(raw.valid) == [True, False, True, False]
    for data in (raw, sw.atlas(eken, ("sweep_deg", [0.0, 60.0]), speed_ratio=[1.02, 1.5])):
        ax = sw.plot.atlas(data, "amplitude_deg")
        assert sw.plot.OUTSIDE_VALIDITY in _legend_texts(ax)
        assert len(ax.collections) == 2  # the map and its veil
    # All valid: no veil.
    ax = sw.plot.atlas(sw._core.atlas(eken, ("sweep_deg", [0.0, 60.0]), speed_ratio=[1.02]), "amplitude_deg")
    assert len(ax.collections) == 1 and sw.plot.OUTSIDE_VALIDITY not in _legend_texts(ax)
