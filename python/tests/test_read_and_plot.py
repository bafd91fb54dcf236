"""swimcont.read on folders the command line wrote gives the live results' arrays; the plot
functions return matplotlib figures of live and read results alike."""
import math

import matplotlib
import numpy as np
import pytest

import swimcont
from test_results_match_cli import case1


@pytest.fixture
def live4(diagram4):
    return diagram4


def test_read_continue_folder_gives_the_live_arrays(run_cli, live4):
    d = swimcont.read(run_cli("continue", "case4_continue.yaml"))
    assert isinstance(d, swimcont.Diagram) and d.parameter == "omega" and d.complete
    assert [b.id for b in d.branches] == [b.id for b in live4.branches]
    for read_branch, live_branch in zip(d.branches, live4.branches):
        assert read_branch.stop is live_branch.stop
        for column in ("parameter", "norm", "V_bar", "d", "max_multiplier", "stable", "label"):
            assert np.array_equal(read_branch[column], live_branch[column]), column
        assert [p.label for p in read_branch.special_points] == [p.label for p in live_branch.special_points]
    live_points = {p.label: p for p in live4.special_points}
    for p in d.special_points:
        q = live_points[p.label]
        assert (p.type, p.branch, p.parameter, p.criticality) == (q.type, q.branch, q.parameter, q.criticality)
        assert p.measures == q.measures
        assert np.array_equal(p.initial_state, q.initial_state)
    assert [p.label for p in d.pitchforks()] == [p.label for p in live4.pitchforks()]


def test_read_simulate_folder_gives_the_live_table(run_cli):
    s = swimcont.read(run_cli("simulate", "case1_simulate.yaml"))
    live = case1()
    assert isinstance(s, swimcont.Simulation) and s.stop is live.stop and s.converged
    for column in s.periods.columns:
        assert np.array_equal(s.periods[column], live.periods[column]), column
    assert np.array_equal(s.final_state, live.final_state)
    for column in ("t", "phi_1", "phi_2", "x", "y", "theta"):
        assert np.array_equal(s.trajectory[column], live.trajectory[column]), column


def test_read_optimise_folder(run_cli):
    o = swimcont.read(run_cli("optimise", "case7_optimise.yaml"))
    assert o.termination is swimcont.OptimisationTermination.optimal
    assert o.variables["omega"] == pytest.approx(10.543, abs=1e-3)
    assert o.variables["psi"] == pytest.approx(2.0114, abs=1e-4)


def test_read_refuses_a_folder_that_is_not_an_output_folder(tmp_path):
    with pytest.raises(FileNotFoundError, match="manifest.json"):
        swimcont.read(tmp_path)


def test_plots_return_figures(run_cli, live4):
    from matplotlib.figure import Figure
    fig = swimcont.plot.diagram(live4, ["V_bar", "max_multiplier"])
    assert isinstance(fig, Figure) and len(fig.axes) == 2
    # Both branches drawn: at least one line per branch and the two pitchfork markers.
    assert len(fig.axes[0].lines) >= len(live4.branches)
    fig = swimcont.plot.diagram(swimcont.read(run_cli("continue", "case4_continue.yaml")), "d")
    assert fig.axes[0].get_xscale() == "log"
    sim = case1()
    assert isinstance(swimcont.plot.time_series(sim, periods=2), Figure)
    assert isinstance(swimcont.plot.phase_portrait(sim), Figure)
    assert isinstance(swimcont.plot.phase_portrait(live4.pitchforks()[0].orbit), Figure)
    with pytest.raises(ValueError, match="did you mean 'V_bar'"):
        swimcont.plot.diagram(live4, "V_bra")
    matplotlib.pyplot.close("all")
