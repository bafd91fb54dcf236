"""swimcont from Python: continuation of periodic orbits of forced ODE models (docs/python.md).

    import swimcont
    model = swimcont.load_model("nlink", links=3, omega=2, A_1=0.5, A_2=0, k_1=0.01, k_2=1)
    start = swimcont.solve_orbit(model, symmetry="symmetric", transient_periods=5)
    diagram = swimcont.continuation(start, parameter="omega", range=(0.085, 10), scale="log", user_points=[2])
    swimcont.plot.diagram(diagram, "V_bar")

Every function calls the C++ library API (include/swimcont/swimcont.hpp) through the compiled
module swimcont._swimcont; the keyword settings are the fields of the library's settings structs,
with the library's defaults (docs/python.md lists them beside the YAML keys).
"""
import threading

import numpy as np

from . import _swimcont
from ._keywords import apply, renamed, set_field, unknown_keyword
from .errors import (ModelEvaluationError, NumericalError, PluginError, PluginInstanceError, SettingsError,
                     StepBudgetExceeded, SwimcontError, UnknownNameError, Violation)
from .results import (Branch, Diagram, GaitOptimum, Model, OptimisationTermination, Orbit, OrbitSolution,
                      OrbitStatus, PitchforkCurve, Profile, RunInfo, SimulationStop, Simulation, SpecialPoint,
                      SpecialPointTable, SpecialPointType, StopReason, Sweep, Table)

__all__ = ["load_model", "simulate", "solve_orbit", "read_orbit", "continuation", "switch", "follow_pitchfork", "optimise",
           "sweep", "read", "plot", "Model", "Profile", "RunInfo", "Sweep", "Orbit", "OrbitSolution", "Simulation", "Diagram", "Branch", "SpecialPoint",
           "PitchforkCurve", "GaitOptimum", "Table", "SpecialPointType", "StopReason", "OrbitStatus",
           "SimulationStop", "OptimisationTermination", "SwimcontError", "SettingsError", "UnknownNameError",
           "PluginError", "PluginInstanceError", "ModelEvaluationError", "NumericalError", "StepBudgetExceeded"]


def __getattr__(name):
    # swimcont.plot and swimcont.read load matplotlib / the readers only when used.
    if name == "plot":
        import importlib
        return importlib.import_module(".plot", __name__)
    raise AttributeError(f"module 'swimcont' has no attribute '{name}'")


# --- Models ----------------------------------------------------------------------------------------

def load_model(plugin=None, *, plugin_file=None, options=None, parameters=None, search_path=None, **values):
    """Loads a model plugin: load_model("nlink", links=3, omega=2) or with options={...}, parameters={...}.

    A keyword is a structural option of the plugin (an int) or a parameter (a float). Unknown names
    raise UnknownNameError (a TypeError) with "did you mean", values out of range SettingsError
    (a ValueError); a plugin that is not found PluginError."""
    options = dict(options or {})
    parameters = dict(parameters or {})
    search = [str(p) for p in (search_path or [])]
    file = str(plugin_file) if plugin_file else ""
    if values:
        probe = _swimcont.load_model(plugin or "", file, list(options.items()), [], search)
        option_names = {o["name"] for o in probe.option_infos}
        for name, value in values.items():
            (options if name in option_names else parameters)[name] = value
    for name, value in options.items():
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
            raise TypeError(f"load_model(): option '{name}' takes an int, not {type(value).__name__} {value!r}")
    return Model(_swimcont.load_model(plugin or "", file, list(options.items()),
                                      [(k, float(v)) for k, v in parameters.items()], search))


def _parameters(model, function, values, known):
    """The parameter vector of `model` with `values` (keywords that are not settings) set."""
    names = {p.name for p in model.parameters}
    for name in values:
        if name not in names:
            raise unknown_keyword(function, name, set(known) | names)
    return model._handle.parameters_with([(k, float(v)) for k, v in values.items()])


def _settings_error(function, error, keyword_of=lambda f: f):
    if isinstance(error, SettingsError):
        return renamed(error, keyword_of)
    return error


# --- Simulation --------------------------------------------------------------------------------------

_SIMULATION_ALIASES = {"periods": "max_periods", "tolerance": "convergence_tolerance"}


def simulate(model, *, initial_state=None, trajectory=True, progress=False, callback=None, parameters=None,
             **keywords):
    """Simulates `model` period by period (core/simulation.hpp): simulate(model, periods=200, initial_state=[2, 0]).

    Keywords: the fields of SimulationOptions (periods = max_periods, tolerance = convergence_tolerance,
    until_converged, samples_per_period, statistics_samples_per_period, integrator={...}) and
    parameter values. Returns a Simulation with the per-period table and (trajectory=True) the samples."""
    options = _swimcont.SimulationOptions()
    fields = set(type(options)._fields) | set(_SIMULATION_ALIASES)
    settings = {_SIMULATION_ALIASES.get(k, k): v for k, v in keywords.items() if k in fields}
    p = _parameters(model, "simulate", {**(parameters or {}), **{k: v for k, v in keywords.items() if k not in fields}},
                    fields)
    apply("simulate", options, settings, nested={"integrator": _swimcont.IntegratorOptions})
    n = len(model.state_names)
    z0 = np.zeros(n) if initial_state is None else np.asarray(initial_state, dtype=float).ravel()
    report = _progress_callback(callback, progress, "simulate", lambda r: (r["period"], r["max_periods"]))
    inverse = {v: k for k, v in _SIMULATION_ALIASES.items()}
    try:
        out = _swimcont.simulate(model._handle, p, z0, options, bool(trajectory), report)
    except SettingsError as e:
        raise _settings_error("simulate", e, lambda f: inverse.get(f, f)) from None
    finally:
        if hasattr(report, "close"):
            report.close()
    return _simulation(model, out)


def _simulation(model, out):
    states = model.state_names
    columns = {"period_index": out["index"], "t_start": out["t_start"], "t_end": out["t_end"],
               "map_change": out["map_change"]}
    if out["has_locomotion"]:
        for k in ("d", "V_bar", "theta_bar", "delta_theta", "kappa"):
            columns[k] = out[k]
    for i, s in enumerate(states):
        columns["mean_" + s] = out["state_mean"][:, i]
    for i, s in enumerate(states):
        columns["amplitude_" + s] = out["state_amplitude"][:, i]
    for i, o in enumerate(model.observables):
        columns[("observable_mean_" if "mean_" + o in columns else "mean_") + o] = out["observable_mean"][:, i]
    for i, s in enumerate(states):
        columns["start_" + s] = out["state_start"][:, i]
        columns["end_" + s] = out["state_end"][:, i]
    trajectory = None
    if "t" in out:
        samples = out["samples"]
        cols = {"t": out["t"]}
        for i, s in enumerate(states):
            cols[s] = samples[:, i]
        if out["has_locomotion"]:
            for i, k in enumerate(("x", "y", "theta")):
                cols[k] = samples[:, len(states) + i]
        trajectory = Table(cols)
    return Simulation(periods=Table(columns), period=out["period"], converged=out["converged"],
                      stop=SimulationStop(out["stop"]), final_state=out["final_state"],
                      final_pose=out["final_pose"], state_names=states, trajectory=trajectory, model=model)


# --- Periodic orbits ---------------------------------------------------------------------------------

def solve_orbit(model, *, parameters=None, **keywords):
    """A periodic orbit from a simulated transient refined by Newton (solve_orbit of the library).

    Keywords: the fields of OrbitSettings (initial_state, transient_periods, symmetry = "auto",
    "symmetric" or "full", ntst, ncol, mesh_tolerance, max_ntst, newton_max_iterations,
    integrator={...}) and parameter values. The converged orbit is re-solved on finer meshes until
    its estimated error is within mesh_tolerance (1e-7; 0: NTST stays ntst), NTST up to max_ntst.
    Returns an OrbitSolution: status (OrbitStatus), message, orbit (None unless converged),
    mesh_error (the orbit's estimated relative error; nan unless converged)."""
    settings = _swimcont.OrbitSettings()
    fields = set(type(settings)._fields)
    p = _parameters(model, "solve_orbit",
                    {**(parameters or {}), **{k: v for k, v in keywords.items() if k not in fields}}, fields)
    given = {k: v for k, v in keywords.items() if k in fields}
    if "initial_state" in given:
        given["initial_state"] = np.asarray(given["initial_state"], dtype=float).ravel()
    try:
        apply("solve_orbit", settings, given, nested={"integrator": _swimcont.IntegratorOptions})
        status, message, handle, mesh_error = _swimcont.solve_orbit(model._handle, p, settings)
    except SettingsError as e:
        raise _settings_error("solve_orbit", e) from None
    return OrbitSolution(OrbitStatus(status), message, Orbit(handle, model) if handle is not None else None,
                         mesh_error)


def read_orbit(model, folder, label):
    """The orbit at labelled point `label` of an output folder of `swimcont continue` or `optimise`
    (profiles/label_<k>.json: its exact discretisation), with that point's parameters: a start for
    continuation, switch or optimise, as `start: {run, label}` is on the command line. `model` must
    be the run's (plugin and options); SwimcontError says why a folder or label cannot give one."""
    return Orbit(_swimcont.read_orbit(model._handle, str(folder), int(label)), model)


def _orbit_handle(function, start):
    if isinstance(start, OrbitSolution):
        if not start.converged:
            raise ValueError(f"{function}(): the start orbit did not converge ({start.status.value}: {start.message})")
        start = start.orbit
    if isinstance(start, SpecialPoint):
        if start.orbit is None:
            raise ValueError(f"{function}(): special point {start.label} has no orbit (read from a folder)")
        start = start.orbit
    if not isinstance(start, Orbit):
        raise TypeError(f"{function}(): start must be an Orbit, an OrbitSolution or a SpecialPoint, "
                        f"not {type(start).__name__}")
    return start


# --- Continuation ------------------------------------------------------------------------------------

# Keywords beside the ContinuationSettings fields, as the YAML file of `swimcont continue` spells them.
_CONTINUATION_EXTRAS = {"range", "scale", "zeros", "extrema", "switch", "follow", "trace_up", "trace_down",
                        "switch_at_pitchforks"}
_FOLLOW_EXTRAS = {"parameter", "range", "scale"}


def continuation(start, *, progress=False, callback=None, **keywords):
    """The bifurcation diagram from `start` (continue_diagram of the library): the branch through it
    up and down, branch switching at every pitchfork of a symmetric branch, the pitchfork curves.

    Keywords: every field of ContinuationSettings (parameter, lower, upper, log_scale, ds, ds_min,
    ds_max, max_points, user_points, zero_observables, ...), and as in the YAML file range=(lower,
    upper), scale="log", zeros=[...], extrema=[...], direction="both"|"up"|"down", switch=True,
    follow={"parameter": "k_1", "range": (lo, hi), "scale": "log", ...PitchforkCurveSettings fields}.
    Defaults: the library's (continuation_defaults: zeros of d, delta_theta and extrema of d, V_bar
    for swimmers). progress=True shows a tqdm bar; callback(report) is called after every step.
    Ctrl-C stops after the current step and returns the diagram so far, interrupted=True."""
    orbit = _orbit_handle("continuation", start)
    model = orbit.model
    settings, trace_up, trace_down, switch, follow = _continuation_settings("continuation", model, keywords)
    lower, upper, log_scale = settings.lower, settings.upper, settings.log_scale
    bar = _progress_callback(callback, progress, "continuation",
                             lambda r: _progress_fraction(r, lower, upper, log_scale))
    try:
        out = _swimcont.continuation(orbit._handle, settings, bool(trace_up), bool(trace_down), bool(switch), follow, bar)
    except SettingsError as e:
        raise _settings_error("continuation", e, _continuation_keyword) from None
    finally:
        if hasattr(bar, "close"):
            bar.close()
    return _diagram(out, model)


def _continuation_settings(function, model, keywords, parameter=None):
    """(ContinuationSettings, trace_up, trace_down, switch, PitchforkCurveSettings or None) from the
    keywords of continuation() (the library's defaults for the model where not given)."""
    settings = _swimcont.continuation_defaults(model._handle)
    fields = set(type(settings)._fields)
    for name in keywords:
        if name not in fields and name not in _CONTINUATION_EXTRAS:
            raise unknown_keyword(function, name, fields | _CONTINUATION_EXTRAS)
    given = {k: v for k, v in keywords.items() if k in fields and k != "direction"}
    if parameter is not None:
        given.setdefault("parameter", parameter)
    direction = keywords.get("direction", "both")
    if "range" in keywords:
        given["lower"], given["upper"] = _pair(function, "range", keywords["range"])
    if "scale" in keywords:
        given["log_scale"] = _scale(function, "scale", keywords["scale"])
    if "zeros" in keywords:
        given["zero_observables"] = list(keywords["zeros"])
    if "extrema" in keywords:
        given["extremum_observables"] = list(keywords["extrema"])
    if "user_points" in given:
        given["user_points"] = [float(v) for v in given["user_points"]]
    if direction in (1, -1):
        trace_up, trace_down = direction == 1, direction == -1
    elif direction in ("both", "up", "down"):
        trace_up, trace_down = direction != "down", direction != "up"
    else:
        raise SettingsError(f"direction: is {direction!r}; it must be 'both', 'up' or 'down'",
                            [Violation("direction", "must be 'both', 'up' or 'down'", "invalid_value")])
    trace_up = keywords.get("trace_up", trace_up)
    trace_down = keywords.get("trace_down", trace_down)
    switch = keywords.get("switch", keywords.get("switch_at_pitchforks", True))
    apply(function, settings, given)
    follow = _follow_settings(function, keywords.get("follow"), settings)
    # Parameter names checked here, with "did you mean" (the library refuses them with a plain Error).
    names = [p.name for p in model.parameters]
    for keyword, name in (("parameter", settings.parameter), ("follow['parameter']", follow and follow.second)):
        if name and name not in names:
            raise UnknownNameError(f"{keyword}: model '{model.name}' has no parameter '{name}'"
                                   f"{_swimcont.did_you_mean(name, names)}",
                                   [Violation(keyword, f"model '{model.name}' has no parameter '{name}'",
                                              "unknown_name")])
    return settings, trace_up, trace_down, switch, follow


def switch(point, *, diagram=None, progress=False, callback=None, **keywords):
    """The two full-period branches born at a pitchfork of a symmetric branch (branch switching,
    ContinuationRun::switch_at; docs/theory.md section 8), traced in a run of their own:
    switch(d.pitchforks()[0], diagram=d, range=(0.085, 10), scale="log", user_points=[2]).

    point: a pitchfork (SpecialPoint) of a computed Diagram. diagram: that diagram, whose other
    pitchforks a switched branch ends on, as in the diagram's own run. Keywords: those of
    continuation() (the parameter is the point's branch's). Returns a Diagram of the new branches;
    Ctrl-C stops after the current step and returns what was traced, interrupted=True."""
    if not isinstance(point, SpecialPoint) or point._handle is None:
        raise TypeError("switch(): point must be a SpecialPoint of a computed Diagram (not one read from a folder)")
    model = point.orbit.model
    settings, _, _, _, follow = _continuation_settings("switch", model, keywords, parameter=point.branch_parameter)
    if follow is not None:
        raise unknown_keyword("switch", "follow", set(type(settings)._fields))
    known = [p._handle for p in (diagram.pitchforks() if diagram is not None else []) if p._handle is not None]
    lower, upper, log_scale = settings.lower, settings.upper, settings.log_scale
    bar = _progress_callback(callback, progress, "switch", lambda r: _progress_fraction(r, lower, upper, log_scale))
    try:
        out = _swimcont.switch_branches(point._handle, settings, known, bar)
    except SettingsError as e:
        raise _settings_error("switch", e, _continuation_keyword) from None
    finally:
        if hasattr(bar, "close"):
            bar.close()
    branches = [_branch(b, model) for b in out["branches"]]
    return Diagram(parameter=out["parameter"], branches=branches, curves=[],
                   complete=all(b.stop.is_regular_end for b in branches), interrupted=out["interrupted"], model=model)


def _continuation_keyword(field):
    if field.startswith("continuation."):
        return field[len("continuation."):]
    if field.startswith("follow."):
        return "follow['" + field[len("follow."):] + "']"
    return field


def _pair(function, keyword, value):
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError):
        raise TypeError(f"{function}(): keyword '{keyword}' takes two numbers (lower, upper), not {value!r}") from None
    return lo, hi


def _scale(function, keyword, value):
    if value not in ("linear", "log"):
        hint = _swimcont.did_you_mean(str(value), ["linear", "log"])
        raise SettingsError(f"{keyword}: is {value!r}; it must be 'linear' or 'log'{hint}",
                            [Violation(keyword, "must be 'linear' or 'log'", "invalid_value")])
    return value == "log"


def _follow_settings(function, follow, continuation_settings=None, point_parameter=None):
    if follow is None:
        return None
    if isinstance(follow, str):
        follow = {"parameter": follow}
    s = _swimcont.PitchforkCurveSettings()
    fields = set(type(s)._fields)
    given = {}
    for name, value in follow.items():
        if name == "parameter":
            given["second"] = value
        elif name == "range":
            given["second_lower"], given["second_upper"] = _pair(function, "follow['range']", value)
        elif name == "scale":
            given["second_log"] = _scale(function, "follow['scale']", value)
        elif name in fields:
            given[name] = value
        else:
            raise unknown_keyword(function, f"follow['{name}']",
                                  [f"follow['{f}']" for f in fields | _FOLLOW_EXTRAS])
    if continuation_settings is not None:
        # As `swimcont continue` does: the curves share the run's linear solver.
        given.setdefault("linear_solver", continuation_settings.linear_solver)
    for name, value in given.items():
        set_field(function, s, name, value, f"follow['{name}']")
    return s


def _progress_fraction(report, lower, upper, log_scale):
    """The branch's progress through the parameter range, for a bar (0..1)."""
    p = report["parameter"]
    if not (np.isfinite(lower) and np.isfinite(upper)):
        return None
    if log_scale and lower > 0 and p > 0:
        lower, upper, p = np.log(lower), np.log(upper), np.log(p)
    return min(max((p - lower) / (upper - lower), 0.0), 1.0)


def _progress_callback(callback, progress, what, position):
    """The callback handed to the library: the user's, and a tqdm bar when progress=True."""
    if not progress:
        return callback
    try:
        from tqdm.auto import tqdm
    except ImportError:
        tqdm = None
    if tqdm is None:
        return callback

    class Bar:
        def __init__(self):
            self.bar = tqdm(desc=what, leave=False)
            self.steps = 0

        def __call__(self, report):
            self.steps += 1
            self.bar.update(1)
            if "branch" in report:
                self.bar.set_postfix(branch=report["branch"], parameter=f"{report['parameter']:.6g}", refresh=False)
            if callback is not None:
                callback(report)

        def close(self):
            self.bar.close()

    return Bar()


def _special_point(d, model, branch_parameter):
    return SpecialPoint(label=d["label"], branch_parameter=branch_parameter, type=SpecialPointType(d["type"]), branch=d["branch"],
                        parameter=d["parameter"], parameters=dict(d["parameters"]), measures=dict(d["measures"]),
                        stable=d["stable"], stable_before=d["stable_before"], stable_after=d["stable_after"],
                        criticality=d["criticality"], observable=d["observable"], note=d["note"],
                        meets_symmetric_branch=d["meets_symmetric_branch"], formulation=d["formulation"],
                        index=d["index"], initial_state=np.asarray(d["initial_state"]),
                        multipliers=np.asarray(d["multipliers"]), max_multiplier=d["max_multiplier"],
                        orbit=Orbit(d["orbit"], model), _handle=d["handle"])


def _branch(b, model):
    columns = {"point": np.arange(len(b["parameter"])), "label": b["label"],
               "type": np.array(b["label_type"], dtype=object), b["parameter_name"]: b["parameter"],
               "parameter": b["parameter"], "norm": b["norm"]}
    for k, name in enumerate(b["measure_names"]):
        columns.setdefault(name, b["measures"][:, k])
    columns.update({"max_multiplier": b["max_multiplier"], "stable": b["stable"],
                    "newton_iterations": b["newton_iterations"], "step": b["step"],
                    "formulation": np.array(b["point_formulation"], dtype=object), "ntst": b["ntst"]})
    for k, p in enumerate(model.parameters):
        columns.setdefault("p_" + p.name, b["parameters"][:, k])
    return Branch(columns, id=b["id"], parent=b["parent"], parent_label=b["parent_label"],
                  formulation=b["formulation"], parameter_name=b["parameter_name"], stop=StopReason(b["stop"]),
                  stop_message=b["stop_message"],
                  special_points=SpecialPointTable(_special_point(s, model, b["parameter_name"])
                                                   for s in b["special_points"]),
                  measure_names=list(b["measure_names"]))


def _curve(c):
    return PitchforkCurve(first_name=c["first_name"], second_name=c["second_name"], first=c["first"],
                          second=c["second"], parameters=c["parameters"], test=c["test"],
                          turning_points=c["turning_points"], stop=StopReason(c["stop"]),
                          stop_reason=c["stop_reason"],
                          from_label=c["from_label"], direction=c["direction"])


def _diagram(out, model):
    return Diagram(parameter=out["parameter"], branches=[_branch(b, model) for b in out["branches"]],
                   curves=[_curve(c) for c in out["curves"]], complete=out["complete"],
                   interrupted=out["interrupted"], model=model)


def follow_pitchfork(point, second=None, *, direction=+1, **keywords):
    """The pitchfork curve through `point` (a pitchfork of a symmetric branch) in (its parameter,
    `second`): follow_pitchfork(p, "k_1", range=(0.001, 1), scale="log", direction=-1).

    Keywords: the fields of PitchforkCurveSettings (second, second_lower, ..., ds, max_points,
    tolerance, ...) and range/scale of the second parameter as in the YAML `follow` table."""
    if not isinstance(point, SpecialPoint) or point._handle is None:
        raise TypeError("follow_pitchfork(): point must be a SpecialPoint of a computed Diagram")
    follow = dict(keywords)
    if second is not None:
        follow["parameter"] = second
    settings = _follow_settings("follow_pitchfork", follow)
    # The pitchfork's own parameter is its branch's.
    if "first" not in keywords:
        settings.first = point.branch_parameter
    if direction not in (1, -1):
        raise SettingsError("direction: must be +1 or -1", [Violation("direction", "must be +1 or -1", "invalid_value")])
    try:
        return _curve(_swimcont.follow_pitchfork(point._handle, settings, int(direction)))
    except SettingsError as e:
        raise _settings_error("follow_pitchfork", e) from None


# --- Optimisation ------------------------------------------------------------------------------------

def optimise(start, *, variables, objective=None, maximise=None, absolute=None, constraints=None, goal=None,
             at_least=None, at_most=None, progress=False, callback=None, **keywords):
    """The gait that maximises (or minimises) a measure of the orbit over some parameters (Ipopt):
    optimise(start, objective="V_bar", absolute=True, variables={"omega": (0.2, 40), "psi": (0, 3.14)}).

    constraints={"measure": (lower, upper)} (or at_least={...}, at_most={...} as in the YAML file),
    goal="maximise"|"minimise" (or maximise=True|False); keywords: the fields of GaitOptimisationOptions
    (tolerance, max_iterations, mesh_tolerance, max_ntst, kkt_tolerance, max_restarts,
    newton={...}). Returns a GaitOptimum; Ctrl-C stops after the current iteration."""
    orbit = _orbit_handle("optimise", start)
    defaults = _swimcont.gait_problem_defaults()
    objective = defaults["objective"] if objective is None else objective
    absolute = defaults["absolute"] if absolute is None else absolute
    if goal is not None:
        if goal not in ("maximise", "minimise"):
            hint = _swimcont.did_you_mean(str(goal), ["maximise", "minimise"])
            raise SettingsError(f"goal: is {goal!r}; it must be 'maximise' or 'minimise'{hint}",
                                [Violation("goal", "must be 'maximise' or 'minimise'", "invalid_value")])
        if maximise is not None and maximise != (goal == "maximise"):
            raise TypeError("optimise(): goal and maximise disagree; give one of them")
        maximise = goal == "maximise"
    maximise = defaults["maximise"] if maximise is None else maximise
    # The YAML file's at_least / at_most tables: one (lower, upper) per measure.
    constraints = {k: tuple(v) for k, v in dict(constraints or {}).items()}
    for table, side in ((at_least, 0), (at_most, 1)):
        for name, bound in dict(table or {}).items():
            lo, hi = constraints.get(name, (-np.inf, np.inf))
            constraints[name] = (float(bound), hi) if side == 0 else (lo, float(bound))
    options = _swimcont.GaitOptimisationOptions()
    apply("optimise", options, keywords, nested={"newton": _swimcont.NewtonOptions})
    var = [(name, *_pair("optimise", f"variables['{name}']", bounds)) for name, bounds in dict(variables).items()]
    con = [(name, *_pair("optimise", f"constraints['{name}']", bounds)) for name, bounds in constraints.items()]
    report = _progress_callback(callback, progress, "optimise", None)
    try:
        out = _swimcont.optimise(orbit._handle, objective, bool(maximise), bool(absolute), var, con, options, report)
    finally:
        if hasattr(report, "close"):
            report.close()
    history = dict(out["history"])
    values = history.pop("variables")
    for k, (name, _, _) in enumerate(var):
        history[name] = values[:, k] if values.size else np.zeros(0)
    return GaitOptimum(termination=OptimisationTermination(out["termination"]), message=out["message"],
                       converged=out["converged"], parameters=dict(out["parameters"]),
                       variables={name: float(v) for (name, _, _), v in zip(var, out["variables"])},
                       objective=out["objective"], gradient=out["gradient"],
                       constraint_values=out["constraint_values"], variables_at_bound=list(out["variables_at_bound"]),
                       measures=dict(out["measures"]), multipliers=np.asarray(out["multipliers"]),
                       stable=out["stable"], mesh_error=out["mesh_error"], iterations=out["iterations"],
                       orbits_solved=out["orbits_solved"], history=Table(history),
                       orbit=Orbit(out["orbit"], orbit.model) if out["orbit"] is not None else None,
                       ipopt_status=out["ipopt_status"])


# --- Sweeps ------------------------------------------------------------------------------------------

def sweep(model, outer, *, job="orbit", zip=False, jobs=0, start=None, progress=False, callback=None, **keywords):
    """Many independent jobs over outer parameter values through the library's sweep engine
    (api/sweep.hpp; `swimcont sweep`, docs/user-guide.md): sweep(model, {"k_1": np.geomspace(1e-3, 0.1, 5)},
    job="continue", start={"symmetry": "symmetric"}, parameter="omega", range=(0.085, 10), scale="log").

    outer: {parameter: values}, combined as a grid (the first slowest) or, zip=True, pairwise.
    job: "orbit" (keywords: those of solve_orbit) or "continue" (start: the solve_orbit keywords of
    each cell's start orbit; keywords: those of continuation()). jobs: worker threads, one model
    each (0: all cores). Returns a Sweep: .cells a Table as cells.csv (outer values, status,
    failure, the job's summary measures; list columns as arrays), .to_dataframe(). progress=True
    shows a tqdm bar of the cells; Ctrl-C starts no new cell and returns when the running ones
    have finished (their cells "not_run")."""
    if not isinstance(model, Model):
        raise TypeError(f"sweep(): model must be a swimcont.Model, not {type(model).__name__}")
    names = [p.name for p in model.parameters]
    if not isinstance(outer, dict) or not outer:
        raise TypeError("sweep(): outer takes {parameter: values}, with at least one parameter")
    values = []
    for name, v in outer.items():
        if name not in names:
            raise UnknownNameError(f"outer: model '{model.name}' has no parameter '{name}'"
                                   f"{_swimcont.did_you_mean(name, names)}",
                                   [Violation("outer", f"model '{model.name}' has no parameter '{name}'",
                                              "unknown_name")])
        values.append((name, [float(x) for x in np.atleast_1d(v)]))
    if job not in ("orbit", "continue"):
        raise SettingsError(f"job: is {job!r}; swimcont.sweep runs 'orbit' or 'continue' cells"
                            f"{_swimcont.did_you_mean(str(job), ['orbit', 'continue'])}",
                            [Violation("job", "must be 'orbit' or 'continue'", "invalid_value")])
    orbit_keywords = dict(start or {}) if job == "continue" else dict(keywords)
    orbit_settings = _swimcont.OrbitSettings()
    fields = set(type(orbit_settings)._fields)
    for name in orbit_keywords:
        if name not in fields:
            raise unknown_keyword("sweep" if job == "orbit" else "sweep(start=...)", name, fields)
    if "initial_state" in orbit_keywords:
        orbit_keywords["initial_state"] = np.asarray(orbit_keywords["initial_state"], dtype=float).ravel()
    apply("sweep", orbit_settings, orbit_keywords, nested={"integrator": _swimcont.IntegratorOptions})
    continuation_settings, trace_up, trace_down, switch_at, follow = None, True, True, True, None
    if job == "continue":
        continuation_settings, trace_up, trace_down, switch_at, follow = _continuation_settings("sweep", model,
                                                                                                keywords)
    report = _progress_callback(callback, progress, "sweep", lambda r: (r["done"], r["cells"]))
    try:
        out = _swimcont.sweep(model._handle, job, values, bool(zip), orbit_settings, continuation_settings,
                              bool(trace_up), bool(trace_down), bool(switch_at), follow, int(jobs), report)
    except SettingsError as e:
        raise _settings_error("sweep", e, _continuation_keyword) from None
    finally:
        if hasattr(report, "close"):
            report.close()
    return _sweep_result(out)


def _sweep_result(out):
    rows, outer, measures, lists = out["cells"], list(out["outer"]), list(out["columns"]), list(out["lists"])
    columns = {"cell": np.array([r["cell"] for r in rows], dtype=int)}
    for i, name in enumerate(outer):
        columns[name] = np.array([r["values"][i] for r in rows])
    columns["status"] = np.array([r["status"] for r in rows], dtype=object)
    columns["failure"] = np.array([r.get("failure", "") for r in rows], dtype=object)
    for i, name in enumerate(measures):
        columns[name] = np.array([r["measures"][i] if "measures" in r else np.nan for r in rows])
    for i, name in enumerate(lists):
        cells = [np.asarray(r["lists"][i]) if "lists" in r else np.zeros(0) for r in rows]
        columns[name] = np.array(cells + [None], dtype=object)[:-1]
    columns["message"] = np.array([r.get("message", "") for r in rows], dtype=object)
    return Sweep(cells=Table(columns), outer=outer, job=out["job"], list_columns=lists,
                 interrupted=bool(out["interrupted"]))


def keywords(function):
    """The keyword arguments `function` (a name: "simulate", "solve_orbit", "continuation",
    "follow_pitchfork", "optimise") takes besides parameter values, sorted (docs/python.md)."""
    structs = {"simulate": (_swimcont.SimulationOptions, set(_SIMULATION_ALIASES) | {"initial_state", "trajectory",
                                                                                      "progress", "callback",
                                                                                      "parameters"}),
               "solve_orbit": (_swimcont.OrbitSettings, {"parameters"}),
               "continuation": (_swimcont.ContinuationSettings, _CONTINUATION_EXTRAS | {"progress", "callback"}),
               "follow_pitchfork": (_swimcont.PitchforkCurveSettings, _FOLLOW_EXTRAS | {"direction"}),
               "optimise": (_swimcont.GaitOptimisationOptions, {"variables", "objective", "maximise", "absolute",
                                                                "constraints", "goal", "at_least", "at_most",
                                                                "progress", "callback"})}
    struct, extras = structs[function]
    return sorted(set(struct._fields) | extras)


from .read import read  # noqa: E402  (the readers use the result classes above)
