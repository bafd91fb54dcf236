"""Figures from Python result objects, returning matplotlib figures (docs/python.md, "Plotting").

The figure code is that of `swimcont plot` (scripts/swimcont_plot.py, copied beside this file):
the bifurcation panel (stable solid, unstable dashed, special points marked and labelled), its
axis labels and colours. The swimmer sketches and the stroke animation are left to `swimcont
plot` on an output folder (swimcont.read gives the same objects back from it).

    fig = swimcont.plot.diagram(diagram, "V_bar")
    fig = swimcont.plot.time_series(simulation)
    fig = swimcont.plot.phase_portrait(simulation)    # or an Orbit
"""
import numpy as np

import matplotlib

_backend = matplotlib.get_backend()
from . import swimcont_plot as _figures  # noqa: E402  (selects Agg: the backend in use is put back)

try:
    matplotlib.use(_backend)
except Exception:  # a backend that cannot be switched back to (no display): Agg stays
    pass
import matplotlib.pyplot as plt  # noqa: E402

from .results import Diagram, Orbit, Simulation  # noqa: E402


class _DiagramBranches:
    """A Diagram in the shape swimcont_plot.Branches has (one column table, branch ids, colours)."""

    def __init__(self, diagram, model_is_swimmer):
        table = diagram.branch_table()
        self.parameter = diagram.parameter
        self.columns = {k: table[k] for k in table.columns}
        self.columns["stable"] = self.columns["stable"].astype(float)
        self.branch_ids = [b.id for b in diagram.branches]
        self.info = {b.id: {"id": b.id, "parent": None if b.parent < 0 else b.parent,
                            "parent_label": None if b.parent_label < 0 else b.parent_label,
                            "formulation": b.formulation} for b in diagram.branches}
        self.swimmer = model_is_swimmer
        children = iter(_figures.CHILD_COLOURS * 10)
        self.colours = {b: _figures.ROOT_COLOUR if self.info[b]["parent"] is None else next(children)
                        for b in self.branch_ids}

    def rows(self, branch):
        idx = np.nonzero(self.columns["branch"] == branch)[0]
        return idx[np.argsort(self.columns["point"][idx], kind="stable")]

    legend_groups = _figures.Branches.legend_groups
    formulation = _figures.Branches.formulation


def diagram(d, y="V_bar", *, logx=None, ax=None):
    """The bifurcation diagram: the free parameter against `y` (a measure, "norm" or
    "max_multiplier"), one panel per name when `y` is a list."""
    if not isinstance(d, Diagram):
        raise TypeError(f"diagram() takes a swimcont.Diagram, not {type(d).__name__}")
    names = [y] if isinstance(y, str) else list(y)
    model = d.model
    branches = _DiagramBranches(d, model.is_swimmer if model is not None else True)
    for name in names:
        if name not in branches.columns:
            raise ValueError(f"diagram(): no column '{name}'{_hint(name, branches.columns)}")
    points = {p.label: {"type": p.type.value, "observable": p.observable or None} for p in d.special_points}
    if logx is None:
        x = branches.columns[d.parameter]
        logx = bool(len(x)) and np.nanmin(x) > 0 and np.nanmax(x) / np.nanmin(x) > 50
    if ax is None:
        fig, axes = plt.subplots(len(names), 1, figsize=(6.4, 3.6 * len(names)), squeeze=False)
        axes = axes[:, 0]
    else:
        fig, axes = ax.figure, [ax]
    for a, name in zip(axes, names):
        _figures.bifurcation_panel(a, branches, name, points, logx)
    handles = [matplotlib.lines.Line2D([], [], color=c, label=label) for c, label in branches.legend_groups()]
    axes[0].legend(handles=handles, fontsize=7, loc="best")
    fig.tight_layout()
    return fig


def _hint(name, columns):
    from . import _swimcont
    return _swimcont.did_you_mean(name, sorted(columns))


def time_series(sim, states=None, *, periods=None, ax=None):
    """The states against time from a Simulation's trajectory (the last `periods` periods, or all)."""
    t, z, names = _trajectory(sim, states)
    if periods is not None and isinstance(sim, Simulation):
        keep = t >= t[-1] - periods * sim.period - 1e-12
        t, z = t[keep], z[keep]
    fig, ax = _axes(ax)
    for k, name in enumerate(names):
        ax.plot(t, z[:, k], lw=1.2, label=_figures.state_label(name))
    ax.set_xlabel("time $t$")
    ax.set_ylabel("state")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def phase_portrait(sim, x=None, y=None, *, ax=None):
    """Two states against each other (the first two by default) of a Simulation or an Orbit."""
    t, z, names = _trajectory(sim, None)
    x = x or names[0]
    y = y or names[1 if len(names) > 1 else 0]
    fig, ax = _axes(ax)
    i, j = names.index(x), names.index(y)
    ax.plot(z[:, i], z[:, j], color=_figures.MAROON, lw=1.2)
    ax.plot(z[0, i], z[0, j], "o", color="black", ms=4)
    ax.set_xlabel(_figures.state_label(x))
    ax.set_ylabel(_figures.state_label(y))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def pitchfork_curves(curves, *, ax=None, logx=False, logy=False):
    """Pitchfork curves (Diagram.curves, or follow_pitchfork results) in their two parameters."""
    curves = curves.curves if isinstance(curves, Diagram) else list(curves)
    fig, ax = _axes(ax)
    for c in curves:
        ax.plot(c.first, c.second, color="tab:red", lw=1.4)
    if curves:
        ax.set_xlabel(_figures.parameter_label(curves[0].first_name))
        ax.set_ylabel(_figures.parameter_label(curves[0].second_name))
    if logx:
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def _trajectory(source, states):
    if isinstance(source, Orbit):
        t, z = source.sample(400)
        names = source.model.state_names
    elif isinstance(source, Simulation):
        if source.trajectory is None:
            raise ValueError("this Simulation has no trajectory: simulate(..., trajectory=True)")
        names = list(source.state_names)
        t = source.trajectory.t
        z = np.column_stack([source.trajectory[s] for s in names])
    else:
        raise TypeError(f"takes a swimcont.Simulation or Orbit, not {type(source).__name__}")
    if states is not None:
        idx = [names.index(s) for s in states]
        z, names = z[:, idx], [names[i] for i in idx]
    return t, z, names


def _axes(ax):
    if ax is None:
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        return fig, ax
    return ax.figure, ax
