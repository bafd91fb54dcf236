"""Result objects of the swimcont package: NumPy arrays and typed enums (docs/python.md).

The enums mirror the library's (continuation/branch.hpp and the others): their members and
values are the identifiers the library's to_string gives, which are also those of the output
folders' files (manifest.json, special_points.json), so files and live results compare equal.
"""
import enum
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from . import _swimcont

SpecialPointType = enum.Enum("SpecialPointType", [(n, n) for n in _swimcont.special_point_types()])
SpecialPointType.__doc__ = "Kind of a special point (SpecialPointType of continuation/branch.hpp)."
StopReason = enum.Enum("StopReason", [(n, n) for n in _swimcont.stop_reasons()])
StopReason.__doc__ = "Why a branch ended (StopReason of continuation/branch.hpp)."
StopReason.is_regular_end = property(lambda self: _swimcont.is_regular_end(self.value))
OrbitStatus = enum.Enum("OrbitStatus", [(n, n) for n in _swimcont.orbit_statuses()])
OrbitStatus.__doc__ = "How solve_orbit ended (OrbitStatus of include/swimcont/swimcont.hpp)."
SimulationStop = enum.Enum("SimulationStop", [(n, n) for n in _swimcont.simulation_stops()])
SimulationStop.__doc__ = "Why a simulation ended (SimulationStop of core/simulation.hpp)."
OptimisationTermination = enum.Enum("OptimisationTermination",
                                     [(n, n) for n in _swimcont.optimisation_terminations()])
OptimisationTermination.__doc__ = "How an optimisation ended (continuation/gait_optimisation.hpp)."


def _pandas():
    try:
        import pandas
    except ImportError as e:
        raise ImportError("to_dataframe() needs pandas (Debian: apt-get install python3-pandas)") from e
    return pandas


@dataclass(frozen=True)
class Parameter:
    name: str
    doc: str
    default: float
    lower: float
    upper: float
    lower_open: bool
    upper_open: bool
    value: float  # in this model instance
    range: str    # "(0, inf)"


@dataclass(frozen=True)
class Option:
    name: str
    doc: str
    default: int
    min: int
    max: int
    value: int


class Model:
    """A loaded model plugin with its options and parameter values (load_model)."""

    def __init__(self, handle):
        self._handle = handle

    name = property(lambda self: self._handle.name)
    description = property(lambda self: self._handle.description)
    library_path = property(lambda self: self._handle.library_path)
    state_names = property(lambda self: list(self._handle.state_names))
    observables = property(lambda self: [o["name"] for o in self._handle.observable_infos])
    observable_docs = property(lambda self: {o["name"]: o["doc"] for o in self._handle.observable_infos})
    measure_names = property(lambda self: list(self._handle.measure_names))
    has_symmetry = property(lambda self: self._handle.has_symmetry)
    is_swimmer = property(lambda self: self._handle.is_swimmer)
    frequency_parameter = property(lambda self: self._handle.frequency_parameter)

    @property
    def parameters(self):
        """Every parameter: name, doc, default, bounds and this model's value."""
        return [Parameter(**p) for p in self._handle.parameter_infos]

    @property
    def parameter_values(self):
        """{name: value} of this model instance."""
        return self._handle.parameter_dict(self._handle.parameter_values)

    @property
    def options(self):
        """{name: value} of the structural options."""
        return {o["name"]: o["value"] for o in self._handle.option_infos}

    @property
    def option_infos(self):
        return [Option(**o) for o in self._handle.option_infos]

    def period(self, **parameters):
        return self._handle.period(self._vector(parameters))

    def _vector(self, parameters):
        return self._handle.parameters_with(list(parameters.items()))

    def __repr__(self):
        options = ", ".join(f"{k}={v}" for k, v in self.options.items())
        return f"<swimcont.Model {self.name}({options}) states {self.state_names}>"


class Table:
    """Columns of equal length as NumPy arrays: attribute and item access, to_dataframe()."""

    def __init__(self, columns):
        self._columns = dict(columns)

    def __getitem__(self, name):
        return self._columns[name]

    def __getattr__(self, name):
        try:
            return self.__dict__["_columns"][name]
        except KeyError:
            raise AttributeError(name) from None

    def __contains__(self, name):
        return name in self._columns

    def __len__(self):
        return len(next(iter(self._columns.values()))) if self._columns else 0

    @property
    def columns(self):
        return list(self._columns)

    def to_dataframe(self):
        return _pandas().DataFrame(self._columns)


class Orbit:
    """A periodic orbit (collocation): parameters, measures, multipliers, the state in time."""

    def __init__(self, handle, model=None):
        self._handle = handle
        self._model = model or Model(handle.model)
        self._measures = None
        self._multipliers = None

    model = property(lambda self: self._model)
    formulation = property(lambda self: self._handle.formulation)  # "symmetric" (half period) or "full"
    ntst = property(lambda self: self._handle.ntst)
    ncol = property(lambda self: self._handle.ncol)
    period = property(lambda self: self._handle.period)
    # Laps per period of each state: z(T) = z(0) + k * (the state's angle period) on a rotating
    # orbit (an angle that winds, docs/theory.md section 12); zeros on an ordinary periodic orbit.
    winding = property(lambda self: self._handle.winding)

    @property
    def parameters(self):
        return self._handle.model.parameter_dict(self._handle.parameters)

    @property
    def measures(self):
        if self._measures is None:
            self._measures = dict(self._handle.measures())
        return self._measures

    @property
    def multipliers(self):
        if self._multipliers is None:
            self._multipliers = np.asarray(self._handle.multipliers())
        return self._multipliers

    @property
    def max_multiplier(self):
        return float(np.max(np.abs(self.multipliers))) if self.multipliers.size else 0.0

    @property
    def initial_state(self):
        return self.sample(np.array([0.0]))[1][0]

    def sample(self, s=200):
        """(t, z): the orbit at normalised times s (an array in [0, 1], or a count over one period)."""
        s = np.linspace(0.0, 1.0, int(s)) if np.isscalar(s) else np.asarray(s, dtype=float)
        return s * self.period, np.asarray(self._handle.evaluate(s))

    def __repr__(self):
        return f"<swimcont.Orbit {self.formulation}, NTST {self.ntst}, NCOL {self.ncol}, T = {self.period:.6g}>"


@dataclass
class OrbitSolution:
    status: OrbitStatus
    message: str
    orbit: Optional[Orbit]
    mesh_error: float = float("nan")  # the orbit's estimated relative error (docs/theory.md section 2)

    @property
    def converged(self):
        return self.status is OrbitStatus.converged


@dataclass
class Simulation:
    """A simulation: the per-period table (periods.csv's numbers) and the trajectory samples."""
    periods: Table
    period: float
    converged: bool
    stop: SimulationStop
    final_state: np.ndarray
    final_pose: np.ndarray
    state_names: list
    trajectory: Optional[Table] = None
    run: Optional["RunInfo"] = field(default=None, repr=False)
    model: Optional[Model] = field(default=None, repr=False)  # the live model (its body geometry)

    def last(self, name):
        """The last period's value of a column ("d", "V_bar", "mean_phi_1", ...)."""
        return self.periods[name][-1]

    @property
    def interrupted(self):
        return self.stop is SimulationStop.interrupted


@dataclass
class SpecialPoint:
    label: int
    type: SpecialPointType
    branch: int
    parameter: float
    parameters: dict
    measures: dict
    stable: Optional[bool] = None
    stable_before: Optional[bool] = None
    stable_after: Optional[bool] = None
    criticality: str = ""
    observable: str = ""
    note: str = ""
    meets_symmetric_branch: bool = False
    formulation: str = ""
    index: int = -1
    initial_state: Optional[np.ndarray] = None
    multipliers: Optional[np.ndarray] = None
    max_multiplier: Optional[float] = None
    branch_parameter: str = ""  # the free parameter of its branch
    orbit: Optional[Orbit] = field(default=None, repr=False)
    _handle: object = field(default=None, repr=False)
    profile: Optional["Profile"] = field(default=None, repr=False)  # a read point's orbit (profiles/)


class Branch(Table):
    """One branch: per point parameter, norm, max_multiplier, stable, label, ... and measures."""

    def __init__(self, columns, *, id, parent, parent_label, formulation, parameter_name, stop, stop_message,
                 special_points, measure_names, _diagram=None):
        super().__init__(columns)
        self.id, self.parent, self.parent_label = id, parent, parent_label
        self.formulation, self.parameter_name = formulation, parameter_name
        self.stop, self.stop_message = stop, stop_message
        self.special_points = special_points
        self.measure_names = measure_names

    @property
    def measures(self):
        return {n: self._columns[n] for n in self.measure_names if n in self._columns}

    def __repr__(self):
        return (f"<swimcont.Branch {self.id} ({self.formulation}) {len(self)} points, "
                f"{self.parameter_name} {self.parameter.min():.6g}..{self.parameter.max():.6g}, "
                f"stop {self.stop.value}>")


SPECIAL_POINT_COLUMNS = ["label", "type", "branch", "parameter", "stable", "stable_before", "stable_after",
                         "criticality", "observable", "meets_symmetric_branch"]


class SpecialPointTable(list):
    """A list of SpecialPoint with to_dataframe() (one row each, their measures as columns)."""

    def of_type(self, kind):
        kind = SpecialPointType(kind) if not isinstance(kind, SpecialPointType) else kind
        return SpecialPointTable(p for p in self if p.type is kind)

    def to_dataframe(self):
        rows = []
        for p in self:
            row = {c: getattr(p, c) for c in SPECIAL_POINT_COLUMNS}
            row["type"] = p.type.value
            row.update(p.measures)
            rows.append(row)
        return _pandas().DataFrame(rows)


@dataclass
class PitchforkCurve:
    first_name: str
    second_name: str
    first: np.ndarray
    second: np.ndarray
    parameters: np.ndarray
    test: np.ndarray
    turning_points: np.ndarray
    stop: Optional[StopReason]  # why the curve ends (None when read from a folder written before it was recorded)
    stop_reason: str            # the same in words
    from_label: int
    direction: int

    def to_dataframe(self):
        return _pandas().DataFrame({self.first_name: self.first, self.second_name: self.second, "test": self.test})


@dataclass
class Diagram:
    """A bifurcation diagram (continue_diagram): branches, special points, pitchfork curves."""
    parameter: str
    branches: list
    curves: list
    complete: bool
    interrupted: bool = False
    model: Optional[Model] = field(default=None, repr=False)
    run: Optional["RunInfo"] = field(default=None, repr=False)
    profiles: dict = field(default_factory=dict, repr=False)  # {label: Profile}, read from profiles/

    @property
    def special_points(self):
        """Every special point, branch by branch (user points have type SpecialPointType.user)."""
        return SpecialPointTable(p for b in self.branches for p in b.special_points)

    def special_points_of(self, kind):
        return self.special_points.of_type(kind)

    def pitchforks(self, include_meeting_points=False):
        """The located pitchforks (not the ends of asymmetric branches on them, unless asked)."""
        return SpecialPointTable(p for p in self.special_points_of(SpecialPointType.pitchfork)
                                 if include_meeting_points or not p.meets_symmetric_branch)

    @property
    def stop_reasons(self):
        return [b.stop for b in self.branches]

    @property
    def messages(self):
        return [b.stop_message for b in self.branches]

    def labelled(self, label):
        for p in self.special_points:
            if p.label == label:
                return p
        return None

    def branch_table(self):
        """All branches in one Table (a `branch` column first), as branches.csv has them."""
        columns = {}
        for b in self.branches:
            for name in ["branch"] + b.columns:
                values = np.full(len(b), b.id) if name == "branch" else b[name]
                columns.setdefault(name, []).append(np.asarray(values))
        return Table({k: np.concatenate(v) for k, v in columns.items()})

    def __repr__(self):
        return (f"<swimcont.Diagram in {self.parameter}: {len(self.branches)} branches, "
                f"{len(self.special_points)} special points, {len(self.curves)} curves"
                f"{', interrupted' if self.interrupted else ''}>")


@dataclass
class GaitOptimum:
    termination: OptimisationTermination
    message: str
    converged: bool
    parameters: dict
    variables: dict
    objective: float
    gradient: np.ndarray
    constraint_values: np.ndarray
    variables_at_bound: list
    measures: dict
    multipliers: np.ndarray
    stable: bool
    mesh_error: float
    iterations: int
    orbits_solved: int
    history: Table
    orbit: Optional[Orbit] = field(default=None, repr=False)
    ipopt_status: str = ""
    run: Optional["RunInfo"] = field(default=None, repr=False)
    profile: Optional["Profile"] = field(default=None, repr=False)  # the optimal orbit, read from profiles/


class RunInfo:
    """Where a read result comes from: the folder and its manifest.json (the model's description,
    its body geometry for the swimmer sketches, the resolved configuration), and summary.json."""

    def __init__(self, folder, manifest, summary=None):
        self.folder, self.manifest, self.summary = folder, manifest, summary or {}

    command = property(lambda self: self.manifest.get("command", ""))
    model = property(lambda self: self.manifest.get("model") or {})
    status = property(lambda self: self.manifest.get("status"))

    @property
    def body(self):
        """The manifest's model.body (links head first: length, pose, angle terms), or None."""
        body = self.model.get("body")
        return body if isinstance(body, dict) and body.get("links") else None

    @property
    def state_names(self):
        return list(self.model.get("state_names") or [])

    def config(self, section):
        """A section of the run's resolved configuration (its YAML with every default), or {}."""
        return (self.manifest.get("resolved_config") or self.manifest.get("config") or {}).get(section) or {}

    def __repr__(self):
        return f"<swimcont.RunInfo {self.command} {self.folder}>"


@dataclass
class Profile:
    """A labelled orbit as arrays: s in [0, 1] (the half period of a symmetric orbit), t, the states z."""
    label: int
    s: np.ndarray
    t: np.ndarray
    z: np.ndarray
    state_names: list
    period: Optional[float] = None
    winding: Optional[np.ndarray] = None  # per state, as Orbit.winding; None: not rotating

    def whole_period(self):
        """(t, z) over one whole period: a symmetric (half-period) profile is completed by
        z(t + T/2) = -z(t) (docs/theory.md section 5)."""
        t, z, period = self.t, self.z, self.period
        if period and len(t) > 1 and abs(t[-1] - period / 2) < 1e-6 * period:
            return np.concatenate([t, t[1:] + period / 2]), np.vstack([z, -z[1:]])
        return t, z

    @classmethod
    def of_orbit(cls, orbit, label=0, samples=200):
        """The Profile of a live Orbit (sampled over its whole period)."""
        t, z = orbit.sample(samples)
        k = orbit.winding
        return cls(label=label, s=t / orbit.period, t=t, z=z, state_names=orbit.model.state_names,
                   period=orbit.period, winding=k if k.any() else None)

    def to_dataframe(self):
        return _pandas().DataFrame({"s": self.s, "t": self.t, **{n: self.z[:, i] for i, n in enumerate(self.state_names)}})


@dataclass
class Sweep:
    """A sweep (swimcont sweep, swimcont.sweep): cells.csv as a Table, one row per cell: the outer
    values, status, failure, the job's summary measures, and list columns (arrays per cell)."""
    cells: Table
    outer: list
    job: str
    list_columns: list
    folder: Optional[str] = None
    run: Optional[RunInfo] = field(default=None, repr=False)
    interrupted: bool = False  # Ctrl-C: the cells not started are "not_run"

    def cell_folder(self, k):
        """The output folder of cell k (cells/<k>/), or None for a sweep not read from a folder."""
        import pathlib
        return None if self.folder is None else pathlib.Path(self.folder) / "cells" / str(int(k))

    def cell(self, k):
        """The result of cell k read from its folder (a Diagram for continue cells), or None when it
        saved none."""
        from .read import read
        where = self.cell_folder(k)
        return read(where) if where is not None and (where / "manifest.json").is_file() else None

    @property
    def completed(self):
        return np.asarray(self.cells["status"]) == "completed"

    def to_dataframe(self):
        return self.cells.to_dataframe()

    def __repr__(self):
        return f"<swimcont.Sweep {self.job} over {', '.join(self.outer)}: {len(self.cells)} cells>"
