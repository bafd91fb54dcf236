"""swimcont.read(folder): the result objects of a folder the command line wrote (docs/python.md).

The branch table is read by the library's output module (the one reader of branches.csv, as for
`continue --resume`); the JSON files and the other tables as the command line writes them (docs/user-guide.md, output files):
manifest.json (the command, each branch's stop), branches.csv, special_points.json,
user_points.json, summary.json, periods.csv, trajectory.csv, iterations.csv. The objects are the
classes of the live results, without orbits (a folder holds no collocation unknowns to compute
with; SpecialPoint.orbit is None)."""
import csv
import json
import pathlib

import numpy as np

from . import _swimcont

from .results import (Branch, Diagram, GaitOptimum, OptimisationTermination, PitchforkCurve, SimulationStop,
                      Simulation,
                      SpecialPoint, SpecialPointTable, SpecialPointType, StopReason, Table)


def read(folder):
    """The results in `folder`: a Diagram (continue), a Simulation (simulate), a GaitOptimum (optimise)."""
    folder = pathlib.Path(folder)
    manifest_file = folder / "manifest.json"
    if not manifest_file.is_file():
        raise FileNotFoundError(f"{folder}: no manifest.json; not an output folder of swimcont")
    manifest = _json(manifest_file)
    command = manifest.get("command")
    if command == "continue":
        return _read_diagram(folder, manifest)
    if command == "simulate":
        return _read_simulation(folder, manifest)
    if command == "optimise":
        return _read_optimum(folder, manifest)
    raise ValueError(f"{manifest_file}: command '{command}' has no reader (continue, simulate, optimise)")


def _json(path):
    with open(path) as f:
        return json.load(f)


def _number(text):
    if text == "":
        return np.nan
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def _csv_columns(path):
    """{column: array}: numbers as int or float arrays, other text as object arrays."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    columns = {}
    for k, name in enumerate(header):
        values = [_number(r[k]) if k < len(r) else np.nan for r in body]
        if all(isinstance(v, int) for v in values):
            columns[name] = np.array(values, dtype=int)
        elif all(isinstance(v, (int, float)) for v in values):
            columns[name] = np.array(values, dtype=float)
        else:
            columns[name] = np.array(["" if isinstance(v, float) and np.isnan(v) else str(v) for v in values],
                                     dtype=object)
    return columns


def _special_point(j, parameter):
    return SpecialPoint(label=j["label"], type=SpecialPointType(j["type"]), branch=j["branch"],
                        parameter=j["parameters"][parameter], parameters=dict(j["parameters"]),
                        measures=dict(j.get("measures", {})), stable=j.get("stable"),
                        stable_before=j.get("stable_before"), stable_after=j.get("stable_after"),
                        criticality=j.get("criticality", ""), observable=j.get("observable", ""),
                        note=j.get("note", ""), formulation=j.get("formulation", ""),
                        initial_state=np.asarray(j["initial_state"]) if "initial_state" in j else None,
                        multipliers=np.array([complex(*m) for m in j.get("multipliers", [])]),
                        max_multiplier=j.get("max_multiplier"), branch_parameter=parameter)


def _read_diagram(folder, manifest):
    parameter = manifest["resolved_config"]["continue"]["parameter"]
    # The output module's reader (output/branch_table.hpp): typed columns, and a truncated or foreign
    # table refused with its file and line.
    table = _swimcont.read_branch_table(folder / "branches.csv")
    points = []
    for name in ("special_points.json", "user_points.json"):
        if (folder / name).is_file():
            points += [_special_point(j, parameter) for j in _json(folder / name)]
    # Ends of asymmetric branches on a pitchfork are recorded as pitchforks of those branches.
    branches = []
    for b in manifest["branches"]:
        rows = table["branch"] == b["id"]
        columns = {k: v[rows] for k, v in table.items() if k != "branch"}
        columns["parameter"] = columns[parameter]
        columns["stable"] = columns["stable"].astype(bool)
        measure_names = [k for k in columns if k not in ("point", "label", "type", parameter, "parameter", "norm",
                                                        "max_multiplier", "stable", "newton_iterations", "step",
                                                        "formulation")]
        specials = SpecialPointTable(sorted((p for p in points if p.branch == b["id"]),
                                            key=lambda p: list(columns["label"]).index(p.label)
                                            if p.label in columns["label"] else p.label))
        for p in specials:
            where = np.flatnonzero(columns["label"] == p.label)
            p.index = int(where[0]) if where.size else -1
        branches.append(Branch(columns, id=b["id"], parent=b["parent"] if b["parent"] is not None else -1,
                               parent_label=b["parent_label"] if b["parent_label"] is not None else -1,
                               formulation=b["formulation"], parameter_name=parameter, stop=StopReason(b["stop"]),
                               stop_message=b["stop_reason"], special_points=specials, measure_names=measure_names))
    curves = _read_curves(folder, manifest)
    complete = all(b.stop.is_regular_end for b in branches)
    return Diagram(parameter=parameter, branches=branches, curves=curves, complete=complete,
                   interrupted=bool(manifest.get("interrupted")))


def _read_simulation(folder, manifest):
    summary = _json(folder / "summary.json")
    periods = _csv_columns(folder / "periods.csv")
    states = summary["state_names"]
    trajectory = Table(_csv_columns(folder / "trajectory.csv")) if (folder / "trajectory.csv").is_file() else None
    pose = summary.get("final_pose") or {}
    return Simulation(periods=Table(periods), period=summary["period"], converged=summary["converged"],
                      stop=SimulationStop(summary["stop_reason"]), final_state=np.asarray(summary["final_state"]),
                      final_pose=np.array([pose.get(k, 0.0) for k in ("x", "y", "theta")]), state_names=states,
                      trajectory=trajectory)


def _read_optimum(folder, manifest):
    s = _json(folder / "summary.json")
    history = Table(_csv_columns(folder / "iterations.csv")) if (folder / "iterations.csv").is_file() else Table({})
    at_bound = {"lower": -1, "upper": 1, "none": 0}
    return GaitOptimum(termination=OptimisationTermination(s["status"]), message=s["message"],
                       converged=s["converged"], parameters=dict(s["parameters"]), variables=dict(s["variables"]),
                       objective=s["objective"]["value"], gradient=np.array(list(s["gradient"].values())),
                       constraint_values=np.array([c.get("value", np.nan) for c in s.get("constraints", [])]),
                       variables_at_bound=[at_bound.get(v, 0) for v in s["at_bound"].values()],
                       measures=dict(s["measures"]),
                       multipliers=np.array([complex(*m) for m in s.get("multipliers", [])]), stable=s["stable"],
                       mesh_error=s.get("mesh_error", np.nan), iterations=s.get("iterations", 0),
                       orbits_solved=s.get("orbits_solved", 0), history=history)


def _read_curves(folder, manifest):
    """pitchfork_curves.csv (and each curve's stop reason and turning points from summary.json):
    the parameters of a read curve are its two (first, second), so are its turning points."""
    path = folder / "pitchfork_curves.csv"
    if not path.is_file():
        return []
    columns = _csv_columns(path)
    first, second = list(columns)[4:6]
    summary = _json(folder / "summary.json").get("pitchfork_curves", []) if (folder / "summary.json").is_file() else []
    about = {c["curve"]: c for c in summary}
    curves = []
    for number in sorted(set(columns["curve"].tolist())):
        rows = columns["curve"] == number
        info = about.get(number, {})
        turning = np.array([[t[first], t[second]] for t in info.get("turning_points", [])]).reshape(-1, 2)
        curves.append(PitchforkCurve(first_name=first, second_name=second, first=columns[first][rows],
                                     second=columns[second][rows],
                                     parameters=np.column_stack([columns[first][rows], columns[second][rows]]),
                                     test=columns["test"][rows], turning_points=turning,
                                     stop_reason=info.get("stop_reason", ""),
                                     from_label=int(columns["from_label"][rows][0]),
                                     direction=int(columns["direction"][rows][0])))
    return curves
