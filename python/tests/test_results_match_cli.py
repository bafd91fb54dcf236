"""Python results equal the command line's to the last printed digit (the JSON files print the
shortest text that reads back exactly, so equal text means equal doubles): the case-1
simulation, the case-4 diagram (pitchforks, user points), the case-7 optimisation. Both run
the same library calls with the same settings; the examples' YAML files are the settings."""
import math

import numpy as np
import pytest

import swimcont
from conftest import read_json

HALF_PI = 1.5707963267948966


def case1():
    model = swimcont.load_model("nlink", links=3, omega=1, A_1=0.5, A_2=0.5, k_1=1, k_2=1, gamma_2=HALF_PI)
    return swimcont.simulate(model, initial_state=[2, 0], periods=200, until_converged=True, tolerance=1e-10,
                             samples_per_period=100,
                             integrator={"relative_tolerance": 1e-10, "absolute_tolerance": 1e-12})


def test_case1_simulation_equals_the_command_line(run_cli):
    summary = read_json(run_cli("simulate", "case1_simulate.yaml") / "summary.json")
    sim = case1()
    assert sim.converged and sim.stop is swimcont.SimulationStop.converged
    assert len(sim.periods) == summary["periods_run"]
    for key in ("d", "V_bar", "theta_bar", "delta_theta", "kappa", "map_change"):
        assert sim.last(key) == summary[key], key
    assert list(sim.periods.mean_phi_1[-1:]) == summary["mean_phi"][:1]
    assert [sim.last("amplitude_phi_1"), sim.last("amplitude_phi_2")] == summary["amplitude_phi"]
    assert sim.period == summary["period"]
    assert list(sim.final_state) == summary["final_state"]
    assert list(sim.final_pose) == [summary["final_pose"][k] for k in ("x", "y", "theta")]
    assert sim.last("mean_input_power") == summary["mean_observables"]["input_power"]
    # The trajectory: t = 0 and 100 samples per period.
    assert len(sim.trajectory) == 100 * len(sim.periods) + 1
    assert sim.trajectory.t[-1] == pytest.approx(summary["t_end"], rel=1e-15)


def case4_diagram(**extra):
    model = swimcont.load_model("nlink", links=3, omega=2, A_1=0.5, A_2=0, k_1=0.01, k_2=1)
    start = swimcont.solve_orbit(model, symmetry="symmetric", transient_periods=5, ntst=50, ncol=4)
    assert start.converged, start.message
    return swimcont.continuation(start, parameter="omega", range=(0.085, 10), scale="log", user_points=[2], **extra)


def test_case4_diagram_equals_the_command_line(run_cli, diagram4):
    folder = run_cli("continue", "case4_continue.yaml")
    summary = read_json(folder / "summary.json")
    d = diagram4
    assert len(d.branches) == summary["branches"] == 4
    assert d.complete and not d.interrupted
    manifest = read_json(folder / "manifest.json")
    assert [(b.id, b.parent, b.formulation, len(b), b.stop.value, b.stop_message) for b in d.branches] == \
        [(b["id"], b["parent"] if b["parent"] is not None else -1, b["formulation"], b["points"], b["stop"],
          b["stop_reason"]) for b in manifest["branches"]]
    assert summary["stop_reasons"] == d.messages
    # The counts of special points by type (the ends of asymmetric branches on a pitchfork are not counted).
    counts = {t.value: len(d.special_points_of(t)) for t in swimcont.SpecialPointType}
    counts["pitchfork"] = len(d.pitchforks())
    assert counts == summary["counts"]
    # Both pitchforks: label, branch, omega, criticality, stability, initial state, exactly.
    expected = {p["label"]: p for p in summary["pitchfork"]}
    got = {p.label: p for p in d.pitchforks()}
    assert set(got) == set(expected)
    for label, e in expected.items():
        p = got[label]
        assert p.type is swimcont.SpecialPointType.pitchfork
        assert (p.branch, p.parameter, p.criticality) == (e["branch"], e["omega"], e["criticality"])
        assert (p.stable_before, p.stable_after) == (e["stable_before"], e["stable_after"])
        assert [p.measures["d"], p.measures["V_bar"]] == [e["d"], e["V_bar"]]
        assert list(p.initial_state) == e["initial_state"]
    # The user points at omega = 2 on every branch.
    users = read_json(folder / "user_points.json")
    users = users if isinstance(users, list) else users["points"]
    got = {p.label: p for p in d.special_points_of("user")}
    assert len(got) == len(users) == summary["counts"]["user"]
    for u in users:
        p = got[u["label"]]
        assert p.parameter == u["parameters"]["omega"] == 2.0
        assert list(p.initial_state) == u["initial_state"]
        assert p.measures == u["measures"]
    # The branch table: every point's omega and V_bar, branch by branch.
    table = np.genfromtxt(folder / "branches.csv", delimiter=",", names=True, dtype=None, encoding="utf-8")
    for b in d.branches:
        rows = table[table["branch"] == b.id]
        assert len(rows) == len(b)
        assert np.array_equal(rows["omega"], b.parameter)
        assert np.array_equal(rows["V_bar"], b["V_bar"])
        assert np.array_equal(rows["max_multiplier"], b.max_multiplier)
        assert np.array_equal(rows["stable"].astype(bool), b.stable)


def test_case7_optimisation_equals_the_command_line(run_cli):
    summary = read_json(run_cli("optimise", "case7_optimise.yaml") / "summary.json")
    p = {"omega": 1, "psi": 1.2}
    p.update({f"A_{i}": 1 for i in range(1, 6)})
    p.update({f"k_{i}": 1 for i in range(1, 6)})
    model = swimcont.load_model("nlink", links=6, body_link=1, **p)
    start = swimcont.solve_orbit(model, transient_periods=30, ntst=30)
    best = swimcont.optimise(start, objective="V_bar", absolute=True,
                             variables={"omega": (0.2, 40), "psi": (0, math.pi)})
    assert best.termination is swimcont.OptimisationTermination(summary["status"])
    assert best.converged == summary["converged"]
    assert best.variables == summary["variables"]
    assert best.objective == summary["objective"]["value"]
    assert best.measures == summary["measures"]
    assert best.stable == summary["stable"]


def test_fig9_pitchfork_curves_equal_the_command_line(run_cli):
    # examples/fig9_continue.yaml: the symmetric branch's pitchforks followed in k_1.
    folder = run_cli("continue", "fig9_continue.yaml")
    model = swimcont.load_model("nlink", links=3, omega=2, A_1=0.5, A_2=0, k_1=0.01, k_2=1)
    start = swimcont.solve_orbit(model, symmetry="symmetric", transient_periods=5, ntst=50, ncol=4)
    d = swimcont.continuation(start, parameter="omega", range=(0.2, 100), scale="log", switch=False, zeros=[],
                              extrema=[], follow={"parameter": "k_1", "range": (0.0005, 0.03)})
    table = np.genfromtxt(folder / "pitchfork_curves.csv", delimiter=",", names=True)
    summary = read_json(folder / "summary.json")["pitchfork_curves"]
    assert len(d.curves) == len(summary) == 2
    for number, (curve, info) in enumerate(zip(d.curves, summary), start=1):
        rows = table[table["curve"] == number]
        assert (curve.from_label, curve.direction, curve.stop.value, curve.stop_reason) == \
            (info["from_label"], info["direction"], info["stop"], info["stop_reason"])
        assert np.array_equal(rows["omega"], curve.first) and np.array_equal(rows["k_1"], curve.second)
        assert np.array_equal(rows["test"], curve.test)
    # read() gives the same curves from the folder.
    read = swimcont.read(folder)
    for live, back in zip(d.curves, read.curves):
        assert np.array_equal(live.first, back.first) and np.array_equal(live.second, back.second)
        assert (live.from_label, live.direction, live.stop, live.stop_reason) == \
            (back.from_label, back.direction, back.stop, back.stop_reason)


def test_a_labelled_orbit_of_a_command_line_run_is_a_start(run_cli):
    """read_orbit: the user point omega = 2 on an asymmetric branch of the command line's case-4
    run, read back exactly (its measures equal the file's to the last digit), then continued from
    in Python."""
    folder = run_cli("continue", "case4_continue.yaml")
    user = read_json(folder / "user_points.json")[0]
    model = swimcont.load_model("nlink", links=3, omega=1, A_1=0.5, A_2=0, k_1=0.01, k_2=1)
    orbit = swimcont.read_orbit(model, folder, user["label"])
    assert orbit.parameters["omega"] == 2.0  # the label's, not the model's omega = 1
    assert orbit.formulation == user["formulation"] == "full"
    assert orbit.measures["d"] == user["d"]
    d = swimcont.continuation(orbit, parameter="omega", range=(1.5, 2.5), trace_down=False, switch="none")
    assert d.branches[0].parameter[0] == 2.0 and d.branches[0].parameter[-1] == pytest.approx(2.5, rel=1e-12)
    with pytest.raises(swimcont.SwimcontError, match="label"):
        swimcont.read_orbit(model, folder, 9999)
