"""swimcont.read(folder): the result objects of a folder the command line wrote (docs/python.md).

One reader for Python and for `swimcont plot` (which draws what this returns): the branch table
through the library's output module (output/branch_table.hpp, the reader of `continue --resume`),
the other files (docs/user-guide.md, output files) by the strict readers of swimcont._files, so a
cut-short or edited file is an error naming the file and the line. The objects are the classes of
the live results; a read result also carries `run` (RunInfo: the folder, its manifest, the model's
body geometry) and its labelled orbits as arrays (Profile: profiles/label_<k>.csv), not the
collocation unknowns (SpecialPoint.orbit is None)."""
import pathlib

import numpy as np

from . import _swimcont
from ._files import DataError, numeric_columns, read_json, read_points
from .results import (Branch, Diagram, GaitOptimum, OptimisationTermination, PitchforkCurve, Profile, RunInfo,
                      SimulationStop, Simulation, SpecialPoint, SpecialPointTable, SpecialPointType, StopReason,
                      Sweep, Table)


class FolderError(ValueError):
    """A folder that is not a readable swimcont output folder (no manifest, a command without a reader)."""


def read(folder):
    """The results in `folder`: a Diagram (continue), a Simulation (simulate), a GaitOptimum
    (optimise), a Sweep (sweep)."""
    folder = pathlib.Path(folder)
    manifest = read_manifest(folder)
    readers = {"continue": _read_diagram, "simulate": _read_simulation, "optimise": _read_optimum,
               "sweep": _read_sweep}
    command = manifest["command"]
    if command not in readers:
        raise FolderError(f"'{folder}' was written by `swimcont {command}`, which has no reader (continue, simulate, "
                          "optimise, sweep)")
    return readers[command](folder, RunInfo(str(folder), manifest))


def read_manifest(folder):
    """manifest.json of `folder` (FileNotFoundError without one; FolderError naming no command)."""
    folder = pathlib.Path(folder)
    if not folder.is_dir():
        raise FileNotFoundError(f"no folder '{folder}'")
    path = folder / "manifest.json"
    if not path.is_file():
        raise FileNotFoundError(f"'{folder}' is not a swimcont output folder: it has no manifest.json")
    try:
        manifest = read_json(path)
    except (OSError, DataError) as error:
        raise FolderError(f"'{folder}' is not a swimcont output folder: manifest.json is unreadable ({error})")
    if not isinstance(manifest.get("command"), str):
        raise FolderError(f"'{folder}' is not a swimcont output folder: manifest.json names no command")
    return manifest


def _summary(folder):
    path = folder / "summary.json"
    return read_json(path) if path.is_file() else {}


def _special_point(j, parameter):
    parameters = j.get("parameters") or {}
    return SpecialPoint(label=j["label"], type=SpecialPointType(j["type"]), branch=j.get("branch", -1),
                        parameter=parameters.get(parameter, np.nan), parameters=dict(parameters),
                        measures=dict(j.get("measures", {})), stable=j.get("stable"),
                        stable_before=j.get("stable_before"), stable_after=j.get("stable_after"),
                        criticality=j.get("criticality", ""), observable=j.get("observable", ""),
                        note=j.get("note", ""), formulation=j.get("formulation", ""),
                        initial_state=np.asarray(j["initial_state"]) if "initial_state" in j else None,
                        multipliers=np.array([complex(*m) for m in j.get("multipliers", [])]),
                        max_multiplier=j.get("max_multiplier"), branch_parameter=parameter)


def read_profile(path, period=None):
    """The labelled orbit of profiles/label_<k>.csv as a Profile (s, t, the states; a symmetric
    half-period profile is completed to the whole period by z(t + T/2) = -z(t), docs/theory.md
    section 5, when the period is given)."""
    names, columns = numeric_columns(path)
    states = [n for n in names if n not in ("s", "t")]
    label = int(pathlib.Path(path).stem.rpartition("_")[2])
    # A rotating orbit's winding is in the orbit's JSON beside it (written only when nonzero).
    described = pathlib.Path(path).with_suffix(".json")
    winding = None
    if described.is_file():
        k = read_json(described).get("winding")
        winding = np.asarray(k, dtype=int) if k else None
    return Profile(label=label, s=columns["s"], t=columns["t"], z=np.column_stack([columns[s] for s in states]),
                   state_names=states, period=period, winding=winding)


def _profiles(folder, periods):
    """{label: Profile} of profiles/ (periods: {label: the orbit's period}, for the symmetric completion)."""
    where = folder / "profiles"
    if not where.is_dir():
        return {}
    out = {}
    for path in sorted(where.glob("label_*.csv")):
        if path.stem.rpartition("_")[2].isdigit():
            label = int(path.stem.rpartition("_")[2])
            out[label] = read_profile(path, periods.get(label))
    return out


def _read_diagram(folder, run):
    manifest = run.manifest
    # The output module's reader (output/branch_table.hpp): typed columns, and a truncated or foreign
    # table refused with its file and line.
    table = _swimcont.read_branch_table(folder / "branches.csv")
    names = list(table)
    parameter = run.config("continue").get("parameter") or names[4]
    points = []
    for name in ("special_points.json", "user_points.json"):
        if (folder / name).is_file():
            for k, j in enumerate(read_points(folder / name)):
                if j["type"] not in SpecialPointType.__members__:
                    raise DataError(folder / name, None, "point %d: type '%s' is not a special point type (%s)"
                                    % (k, j["type"], ", ".join(SpecialPointType.__members__)))
                points.append(_special_point(j, parameter))
    labelled = table["label"] > 0
    periods = dict(zip(table["label"][labelled].tolist(), table["period"][labelled].tolist())) \
        if "period" in table else {}
    profiles = _profiles(folder, periods)
    info = {b.get("id"): b for b in manifest.get("branches") or []}
    branches = []
    for branch_id in sorted(set(table["branch"].tolist())):
        b = info.get(branch_id, {"id": branch_id})
        rows = table["branch"] == branch_id
        columns = {k: v[rows] for k, v in table.items() if k != "branch"}
        columns["parameter"] = columns[parameter]
        columns["stable"] = columns["stable"].astype(bool)
        measure_names = [k for k in columns if k not in ("point", "label", "type", parameter, "parameter", "norm",
                                                        "max_multiplier", "stable", "newton_iterations", "step",
                                                        "formulation")]
        order = list(columns["label"])
        specials = SpecialPointTable(sorted((p for p in points if p.branch == branch_id),
                                            key=lambda p: order.index(p.label) if p.label in order else p.label))
        for p in specials:
            where = np.flatnonzero(columns["label"] == p.label)
            p.index = int(where[0]) if where.size else -1
            p.profile = profiles.get(p.label)
        formulation = b.get("formulation") or (columns["formulation"][0] if len(columns["formulation"]) else "")
        stop = StopReason(b["stop"]) if b.get("stop") else None
        branches.append(Branch(columns, id=branch_id, parent=b["parent"] if b.get("parent") is not None else -1,
                               parent_label=b["parent_label"] if b.get("parent_label") is not None else -1,
                               formulation=formulation, parameter_name=parameter, stop=stop,
                               stop_message=b.get("stop_reason", ""), special_points=specials,
                               measure_names=measure_names))
    curves = _read_curves(folder)
    complete = all(b.stop is not None and b.stop.is_regular_end for b in branches)
    return Diagram(parameter=parameter, branches=branches, curves=curves, complete=complete,
                   interrupted=bool(manifest.get("interrupted")), run=run, profiles=profiles)


def _read_simulation(folder, run):
    summary = _summary(folder)
    run.summary = summary
    states = run.state_names or summary.get("state_names") or []
    trajectory = None
    if (folder / "trajectory.csv").is_file():
        names, columns = numeric_columns(folder / "trajectory.csv", required=["t"])
        trajectory = Table({n: columns[n] for n in names})
        if not states:
            states = [n for n in names if n not in ("t", "x", "y", "theta")]
    periods = Table(numeric_columns(folder / "periods.csv")[1]) if (folder / "periods.csv").is_file() else Table({})
    pose = summary.get("final_pose") or {}
    stop = summary.get("stop_reason")
    period = summary.get("period")
    if not period:
        omega = (run.model.get("parameters") or {}).get("omega")
        period = 2 * np.pi / omega if omega else None
    return Simulation(periods=periods, period=period, converged=bool(summary.get("converged", False)),
                      stop=SimulationStop(stop) if stop else None,
                      final_state=np.asarray(summary.get("final_state", []), dtype=float),
                      final_pose=np.array([pose.get(k, 0.0) for k in ("x", "y", "theta")]), state_names=list(states),
                      trajectory=trajectory, run=run)


def _read_optimum(folder, run):
    s = _summary(folder)
    run.summary = s
    history = Table(numeric_columns(folder / "iterations.csv")[1]) if (folder / "iterations.csv").is_file() \
        else Table({})
    at_bound = {"lower": -1, "upper": 1, "none": 0}
    profile_path = folder / "profiles" / "label_1.csv"
    profile = read_profile(profile_path, s.get("period")) if profile_path.is_file() else None
    objective = s.get("objective") or {}
    status = s.get("status")
    return GaitOptimum(termination=OptimisationTermination(status) if status in OptimisationTermination.__members__
                       else None, message=s.get("message", ""),
                       converged=s.get("converged", False), parameters=dict(s.get("parameters", {})),
                       variables=dict(s.get("variables", {})), objective=objective.get("value", np.nan),
                       gradient=np.array(list((s.get("gradient") or {}).values())),
                       constraint_values=np.array([c.get("value", np.nan) for c in s.get("constraints", [])]),
                       variables_at_bound=[at_bound.get(v, 0) for v in (s.get("at_bound") or {}).values()],
                       measures=dict(s.get("measures", {})),
                       multipliers=np.array([complex(*m) for m in s.get("multipliers", [])]),
                       stable=s.get("stable", False), mesh_error=s.get("mesh_error", np.nan),
                       iterations=s.get("iterations", 0), orbits_solved=s.get("orbits_solved", 0), history=history,
                       run=run, profile=profile)


def _read_curves(folder):
    """pitchfork_curves.csv (and each curve's stop reason and turning points from summary.json):
    the parameters of a read curve are its two (first, second), so are its turning points."""
    path = folder / "pitchfork_curves.csv"
    if not path.is_file():
        return []
    names, columns = numeric_columns(path, text_columns=())
    first, second = names[4:6]
    summary = _summary(folder).get("pitchfork_curves", [])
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
                                     stop=StopReason(info["stop"]) if info.get("stop") else None,
                                     stop_reason=info.get("stop_reason", ""),
                                     from_label=int(columns["from_label"][rows][0]),
                                     direction=int(columns["direction"][rows][0])))
    return curves


# The text columns of cells.csv (apps/sweep_command.cpp writes them): the cell's status, its
# failure reason and how it started (cold, warm, cold_fallback); every other column is a number
# or, for the manifest's sweep.list_columns, a ';'-separated list.
SWEEP_TEXT_COLUMNS = ("status", "failure", "start")


def _read_sweep(folder, run):
    """cells.csv as a Table (outer values and measures as numbers; status, failure and the list
    columns, the manifest's sweep.list_columns, as text, a list column as an array per cell)."""
    about = run.manifest.get("sweep") or {}
    lists = list(about.get("list_columns") or [])
    names, columns = numeric_columns(folder / "cells.csv", text_columns=list(SWEEP_TEXT_COLUMNS) + lists,
                                     required=["cell", "status"])
    outer = names[1:names.index("status")]
    for name in lists:
        columns[name] = np.array([np.array([float(v) for v in text.split(";")]) if text else np.zeros(0)
                                  for text in columns[name]] + [None], dtype=object)[:-1]
    job = about.get("job") or run.config("sweep").get("job", "")
    return Sweep(cells=Table(columns), outer=outer, job=job, list_columns=lists, folder=str(folder), run=run)
