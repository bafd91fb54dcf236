"""Atlas figures of a sweep (swimcont sweep, swimcont.sweep; docs/plotting.md, "Atlases"): maps of
a measure over two parameters, the stability region, the zero curves d = 0 (direction reversal)
and delta_theta = 0 (steering), the special points of continue cells and the pitchfork curves of
their `follow`.

The two axes: for cells that solve an orbit (or optimise), the sweep's two outer parameters
(the first on the y axis) and each cell's value from cells.csv; for continue cells over one outer
parameter, the continuation parameter (x) and the outer one (y), each cell's branches from the
start point drawn by their points (cells/<k>/branches.csv)."""
import numpy as np

import matplotlib.pyplot as plt
import matplotlib.tri as mtri
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..results import Sweep
from ._style import observable_label, parameter_label, title_of

ZERO_CURVES = (("d", "tab:blue", "d = 0 (direction reversal)"),
               ("delta_theta", "tab:green", r"$\Delta\theta$ = 0 (steering)"))
BIFURCATION_LISTS = (("pitchfork", "o", "pitchfork"), ("fold", "s", "fold"),
                     ("period_doubling", "D", "period doubling"), ("torus", "h", "torus"))


class AtlasData:
    """The points of an atlas: x, y, and per point each measure and the stability (NaN where none)."""

    def __init__(self, sweep, measure):
        if not isinstance(sweep, Sweep):
            raise TypeError(f"takes a swimcont.Sweep, not {type(sweep).__name__}")
        self.sweep, self.measure = sweep, measure
        self.curves, self.marks = [], []
        cells = sweep.cells
        if sweep.job == "continue":
            self._from_branches(sweep)
        else:
            if len(sweep.outer) != 2 and len(sweep.outer) != 1:
                raise ValueError(f"an atlas needs one or two outer parameters; this sweep has {len(sweep.outer)}: "
                                 f"{', '.join(sweep.outer)}")
            if measure not in cells:
                raise ValueError(f"cells.csv has no column '{measure}' (it has: {', '.join(cells.columns)})")
            done = sweep.completed
            self.y_name = sweep.outer[0]
            self.x_name = sweep.outer[1] if len(sweep.outer) == 2 else None
            self.y = np.asarray(cells[self.y_name], dtype=float)[done]
            self.x = np.asarray(cells[self.x_name], dtype=float)[done] if self.x_name else None
            self.values = {n: np.asarray(cells[n], dtype=float)[done] for n in cells.columns
                           if n not in ("status", "failure", *sweep.list_columns)}

    def _from_branches(self, sweep):
        if len(sweep.outer) != 1:
            raise ValueError("an atlas of continue cells needs one outer parameter (with the continuation "
                             f"parameter as the other axis); this sweep has {len(sweep.outer)}: {', '.join(sweep.outer)}")
        self.y_name = sweep.outer[0]
        xs, ys, values = [], [], {}
        self.x_name = None
        for k, done in zip(sweep.cells["cell"], sweep.completed):
            if not done:
                continue
            d = sweep.cell(k)
            if d is None:
                continue
            self.x_name = d.parameter
            outer = float(sweep.cells[self.y_name][list(sweep.cells["cell"]).index(k)])
            for b in d.branches:
                if b.parent >= 0:
                    continue  # the branches from the start point: one value per (x, y)
                xs.append(np.asarray(b.parameter, dtype=float))
                ys.append(np.full(len(b), outer))
                for name in set(b.columns) | {"stable"}:
                    if name in b:
                        values.setdefault(name, []).append(np.asarray(b[name], dtype=float))
            self.curves += list(d.curves)
        if self.x_name is None:
            raise ValueError("no completed continue cell with a saved diagram (cells/<k>/branches.csv)")
        if self.measure not in values:
            raise ValueError(f"the cells' branches have no column '{self.measure}' (they have: "
                             f"{', '.join(sorted(values))})")
        self.x, self.y = np.concatenate(xs), np.concatenate(ys)
        self.values = {n: np.concatenate(v) for n, v in values.items() if sum(map(len, v)) == len(self.x)}
        # The special points of each cell (cells.csv's list columns: <type>_<parameter>).
        for kind, marker, name in BIFURCATION_LISTS:
            column = f"{kind}_{self.x_name}"
            if column in sweep.list_columns:
                px, py = [], []
                for values_of_cell, outer in zip(sweep.cells[column], sweep.cells[self.y_name]):
                    px += list(values_of_cell)
                    py += [float(outer)] * len(values_of_cell)
                if px:
                    self.marks.append((np.array(px), np.array(py), marker, name))


def _triangulation(x, y, logx, logy):
    """A Delaunay triangulation in the axes' coordinates (the logarithm on a log axis)."""
    tx = np.log10(x) if logx else x
    ty = np.log10(y) if logy else y
    return mtri.Triangulation(x, y, triangles=mtri.Triangulation(tx, ty).triangles)


def _positive_spread(v):
    v = v[np.isfinite(v)]
    return len(v) > 1 and v.min() > 0 and v.max() / v.min() > 20


def _changes_sign(v):
    v = v[np.isfinite(v)]
    if not len(v):
        return False
    tolerance = 1e-9 * np.max(np.abs(v))
    return v.min() < -tolerance and v.max() > tolerance


def atlas(sweep, measure="V_bar", *, logx=None, logy=None, ax=None):
    """The map of `measure` (a column of cells.csv, or of the cells' branches for continue cells:
    V_bar, d, max_multiplier, delta_theta, ...) over the two parameters, with the stability region
    (hatched where unstable, its boundary black), the zero curves d = 0 and delta_theta = 0 where
    they change sign, the special points of continue cells and the pitchfork curves of `follow`."""
    a = AtlasData(sweep, measure)
    if a.x is None:
        return _line(a, ax, logy)
    x, y, v = a.x, a.y, a.values[measure]
    logx = _positive_spread(x) if logx is None else logx
    logy = _positive_spread(y) if logy is None else logy
    fig, ax = _axes(ax)
    finite = np.isfinite(v)
    handles = []
    if finite.sum() >= 3 and len(np.unique(x[finite])) > 1 and len(np.unique(y[finite])) > 1:
        tri = _triangulation(x[finite], y[finite], logx, logy)
        fill = ax.tricontourf(tri, v[finite], levels=14, cmap="viridis")
        fig.colorbar(fill, ax=ax, label=observable_label(measure), shrink=0.9)
        stable = a.values.get("stable")
        if stable is not None and np.all(np.isfinite(stable[finite])) and 0 < np.mean(stable[finite]) < 1:
            ax.tricontourf(tri, stable[finite], levels=[-0.5, 0.5], colors="none", hatches=["//"])
            ax.tricontour(tri, stable[finite], levels=[0.5], colors="black", linewidths=1.2)
            handles += [Patch(facecolor="none", edgecolor="0.2", hatch="//", label="unstable"),
                        Line2D([0], [0], color="black", lw=1.2, label="stability boundary")]
        for name, colour, label in ZERO_CURVES:
            field = a.values.get(name)
            if field is not None and np.all(np.isfinite(field[finite])) and _changes_sign(field[finite]):
                ax.tricontour(tri, field[finite], levels=[0.0], colors=colour, linewidths=1.6, linestyles="--")
                handles.append(Line2D([0], [0], color=colour, lw=1.6, ls="--", label=label))
    else:
        points = ax.scatter(x[finite], y[finite], c=v[finite], cmap="viridis", s=30)
        fig.colorbar(points, ax=ax, label=observable_label(measure), shrink=0.9)
    ax.plot(x, y, ".", color="0.5", ms=1.5, zorder=2)  # where the values are
    for px, py, marker, name in a.marks:
        ax.plot(px, py, ls="", marker=marker, ms=6, color="tab:red", mec="white", zorder=4)
        handles.append(Line2D([0], [0], ls="", marker=marker, color="tab:red", label=name + " of a cell"))
    drawn_curve = False
    for c in a.curves:
        if {c.first_name, c.second_name} == {a.x_name, a.y_name}:
            cx, cy = (c.first, c.second) if c.first_name == a.x_name else (c.second, c.first)
            ax.plot(cx, cy, color="tab:red", lw=1.8, zorder=3)
            drawn_curve = True
    if drawn_curve:
        handles.append(Line2D([0], [0], color="tab:red", lw=1.8, label="pitchfork curve (follow)"))
    if logx:
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(parameter_label(a.x_name))
    ax.set_ylabel(parameter_label(a.y_name))
    if handles:
        ax.legend(handles=handles, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2,
                  frameon=False)
    what = "branches from the start point of each cell" if sweep.job == "continue" else "one value per cell"
    ax.set_title("%s\n%s (%s)" % (title_of(sweep, "sweep"), observable_label(measure), what), fontsize=9)
    fig.tight_layout()
    return fig


def _line(a, ax, logy):
    """One outer parameter and a value per cell: the measure against it."""
    fig, ax = _axes(ax)
    v = a.values[a.measure]
    ax.plot(a.y, v, "o-", color="C0", ms=4)
    stable = a.values.get("stable")
    if stable is not None:
        unstable = stable == 0
        ax.plot(a.y[unstable], v[unstable], "o", mfc="white", color="C0", ms=6, label="unstable")
    if (_positive_spread(a.y) if logy is None else logy):
        ax.set_xscale("log")
    ax.set_xlabel(parameter_label(a.y_name))
    ax.set_ylabel(observable_label(a.measure))
    ax.grid(alpha=0.3)
    ax.set_title(title_of(a.sweep, "sweep"), fontsize=9)
    fig.tight_layout()
    return fig


def points(sweep, column, outer=None, *, logx=False, logy=False, ax=None):
    """Every value of a list column of cells.csv (e.g. pitchfork_omega: the special points of each
    continue cell) against the cell's outer parameter (default the first)."""
    if column not in sweep.list_columns:
        raise ValueError(f"cells.csv has no list column '{column}' (its list columns: "
                         f"{', '.join(sweep.list_columns) or 'none'})")
    outer = outer or sweep.outer[0]
    xs, ys = [], []
    for values, y, done in zip(sweep.cells[column], sweep.cells[outer], sweep.completed):
        if done:
            xs += list(values)
            ys += [float(y)] * len(values)
    fig, ax = _axes(ax, (5.5, 4))
    ax.plot(xs, ys, "o", ms=4)
    parameter = next((column[len(kind) + 1:] for kind, _, _ in BIFURCATION_LISTS if column.startswith(kind + "_")),
                     column)
    ax.set_xlabel(parameter_label(parameter))
    ax.set_ylabel(parameter_label(outer))
    ax.set_title(f"{column} of each cell")
    if logx:
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def _axes(ax, size=(6.6, 5.4)):
    if ax is None:
        fig, ax = plt.subplots(figsize=size)
        return fig, ax
    return ax.figure, ax
