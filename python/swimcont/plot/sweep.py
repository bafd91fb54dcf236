"""Atlas figures of a sweep (swimcont sweep, swimcont.sweep; docs/plotting.md, "Atlases").

- Two outer parameters (a grid): a map of a measure of cells.csv (V_bar, d, max_multiplier,
  delta_theta, a count of special points, ...) over them, the first on the y axis, with the
  stability region (the `stable` column: hatched where unstable, its boundary black) and the zero
  curves d = 0 (direction reversal) and delta_theta = 0 (steering) where those change sign.
- One outer parameter, continue cells: the special points of each cell (cells.csv's list columns
  <type>_<parameter>) in (the continuation parameter, the outer one), the i-th point of equal
  counts joined from cell to cell: for case 4 the pitchfork curve of Fig. 9 traced by the sweep.
- One outer parameter, a value per cell: the measure against it.
A cell folder holds its summary only (cells/<k>/summary.json), so the atlas is drawn from
cells.csv; failed cells are left out (blank in a map)."""
import numpy as np

import matplotlib.pyplot as plt
import matplotlib.tri as mtri
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..read import SWEEP_TEXT_COLUMNS
from ..results import Sweep
from ._style import log_axes, observable_label, parameter_label, title_of

ZERO_CURVES = (("d", "tab:blue", "d = 0 (direction reversal)"),
               ("delta_theta", "tab:green", r"$\Delta\theta$ = 0 (steering)"))
BIFURCATION_LISTS = (("pitchfork", "o", "pitchfork"), ("fold", "s", "fold"),
                     ("period_doubling", "D", "period doubling"), ("torus", "h", "torus"))


def _check(sweep):
    if not isinstance(sweep, Sweep):
        raise TypeError(f"takes a swimcont.Sweep, not {type(sweep).__name__}")


def is_special_point_atlas(sweep):
    """One outer parameter and continue cells: the atlas of their special points (no measure)."""
    return len(sweep.outer) == 1 and sweep.job == "continue"


def check_measure(sweep, measure):
    """ValueError when `measure` is no numeric column of cells.csv (or the sweep has no map)."""
    _check(sweep)
    if len(sweep.outer) > 2:
        raise ValueError(f"an atlas needs one or two outer parameters; this sweep has {len(sweep.outer)}: "
                         f"{', '.join(sweep.outer)}")
    numeric = [n for n in sweep.cells.columns if n not in ("cell", "message", *SWEEP_TEXT_COLUMNS, *sweep.outer,
                                                           *sweep.list_columns)]
    if measure not in numeric:
        raise ValueError(f"cells.csv has no measure '{measure}' (it has: {', '.join(numeric)})")


def _log_axes(sweep, x_name, y_name):
    """(log x, log y) as the run chose: an outer parameter of the sweep's `log` ranges, the
    continuation parameter of continue.scale: log; None where the run does not say."""
    if sweep.run is None:
        return None, None
    logs = sweep.run.config("sweep").get("log") or {}
    scale = sweep.run.config("continue").get("scale")

    def log_of(name):
        if name in sweep.outer:
            return name in logs
        return scale == "log" if scale else None
    return log_of(x_name), log_of(y_name)


def _triangulation(x, y, logx, logy):
    """A Delaunay triangulation in the axes' coordinates (the logarithm on a log axis)."""
    tx = np.log10(x) if logx else x
    ty = np.log10(y) if logy else y
    return mtri.Triangulation(x, y, triangles=mtri.Triangulation(tx, ty).triangles)


def _positive_spread(v):
    v = v[np.isfinite(v)]
    return len(v) > 1 and v.min() > 0 and v.max() / v.min() > 20


# d (link lengths) and delta_theta (rad) below this are zero: a gait that is symmetric has
# delta_theta = 0 to round-off (1e-16), which is no steering curve.
ZERO_TOLERANCE = 1e-10


def _changes_sign(v):
    v = v[np.isfinite(v)]
    return bool(len(v)) and v.min() < -ZERO_TOLERANCE and v.max() > ZERO_TOLERANCE


def atlas(sweep, measure=None, *, logx=None, logy=None, ax=None, contours=(), ridge=None, curves=None):
    """The atlas of a sweep (see the module's description): a map of `measure` over two outer
    parameters, the measure against one, or, for continue cells over one outer parameter, their
    special points (`measure` not used). ValueError for a measure cells.csv does not have.
    On a map: `contours`, pairs (column, level), draws where a column crosses a level
    (max_multiplier = 1: the stability boundary); `ridge`, a column, marks in each row of the
    grid the x of its maximum (a parabola through the best cell and its two neighbours, in log x
    on a log axis); `curves`, a pitchfork_curves.csv of a `continue` run whose `follow` is in
    the map's two parameters, overlays those curves."""
    _check(sweep)
    if is_special_point_atlas(sweep):
        return _special_points(sweep, logx, logy, ax)
    check_measure(sweep, measure)
    cells, done = sweep.cells, sweep.completed
    column = {n: np.asarray(cells[n], dtype=float)[done] for n in cells.columns
              if n not in ("message", *SWEEP_TEXT_COLUMNS, *sweep.list_columns)}
    if len(sweep.outer) == 1:
        return _line(sweep, column, measure, ax, logx)
    y_name, x_name = sweep.outer
    x, y, v = column[x_name], column[y_name], column[measure]
    run_logx, run_logy = _log_axes(sweep, x_name, y_name)
    logx = (run_logx if run_logx is not None else _positive_spread(x)) if logx is None else logx
    logy = (run_logy if run_logy is not None else _positive_spread(y)) if logy is None else logy
    fig, ax = _axes(ax)
    finite = np.isfinite(v)
    handles = []
    if finite.sum() >= 3 and len(np.unique(x[finite])) > 1 and len(np.unique(y[finite])) > 1:
        tri = _triangulation(x[finite], y[finite], logx, logy)
        fill = ax.tricontourf(tri, v[finite], levels=14, cmap="viridis")
        fig.colorbar(fill, ax=ax, label=observable_label(measure), shrink=0.9)
        stable = column.get("stable")
        if stable is not None and np.all(np.isfinite(stable[finite])) and 0 < np.mean(stable[finite]) < 1:
            ax.tricontourf(tri, stable[finite], levels=[-0.5, 0.5], colors="none", hatches=["//"])
            ax.tricontour(tri, stable[finite], levels=[0.5], colors="black", linewidths=1.2)
            handles += [Patch(facecolor="none", edgecolor="0.2", hatch="//", label="unstable"),
                        Line2D([0], [0], color="black", lw=1.2, label="stability boundary")]
        for name, colour, label in ZERO_CURVES:
            field = column.get(name)
            if field is not None and np.all(np.isfinite(field[finite])) and _changes_sign(field[finite]):
                ax.tricontour(tri, field[finite], levels=[0.0], colors=colour, linewidths=1.6, linestyles="--")
                handles.append(Line2D([0], [0], color=colour, lw=1.6, ls="--", label=label))
        drawn = {name for name, _, _ in ZERO_CURVES}  # their level 0 is drawn above
        asked = [(name, level) for name, level in contours if not (name in drawn and level == 0)]
        for (name, level), colour in zip(asked, ("white", "tab:red", "black", "tab:purple")):
            check_measure(sweep, name)
            field = column[name][finite]
            if np.all(np.isfinite(field)) and _changes_sign(field - level):
                ax.tricontour(tri, field, levels=[level], colors=colour, linewidths=1.5)
                handles.append(Line2D([0], [0], color=colour, lw=1.5, label=f"{name} = {level:g}"))
    else:
        mesh = ax.scatter(x[finite], y[finite], c=v[finite], cmap="viridis", s=30)
        fig.colorbar(mesh, ax=ax, label=observable_label(measure), shrink=0.9)
    if ridge is not None:
        check_measure(sweep, ridge)
        handles += _ridge(sweep, ridge, logx, ax, y_name)
    if curves is not None:
        handles += _pitchfork_curves(curves, x_name, y_name, ax)
    ax.plot(x, y, ".", color="0.5", ms=2, zorder=2)  # the cells
    log_axes(ax, logx, logy)
    ax.set_xlabel(parameter_label(x_name))
    ax.set_ylabel(parameter_label(y_name))
    if handles:
        ax.legend(handles=handles, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2,
                  frameon=False)
    ax.set_title("%s\n%s (%d of %d cells)" % (title_of(sweep, "sweep"), observable_label(measure), done.sum(),
                                              len(done)), fontsize=9)
    fig.tight_layout()
    return fig


def _ridge_of(xs, row, logx):
    """The x of a row's maximum: the vertex of the parabola through the best cell and its two
    neighbours (in log x on a log axis); the best cell itself at the row's ends."""
    i = int(np.argmax(row))
    if i == 0 or i == len(row) - 1:
        return xs[i]
    t = np.log(xs[i - 1:i + 2]) if logx else xs[i - 1:i + 2]
    f = row[i - 1:i + 2]
    d = (t[1] - t[0]) * (f[1] - f[2]) - (t[1] - t[2]) * (f[1] - f[0])
    if d == 0:
        return xs[i]
    top = t[1] - 0.5 * ((t[1] - t[0]) ** 2 * (f[1] - f[2]) - (t[1] - t[2]) ** 2 * (f[1] - f[0])) / d
    return float(np.exp(top)) if logx else float(top)


def ridge_points(sweep, column, logx):
    """Per value of the first outer parameter (y), the second's value (x) where `column` is
    largest: [(x, y), ...], the ridge the atlas draws with `ridge=column`."""
    cells, done = sweep.cells, sweep.completed
    y_name, x_name = sweep.outer
    x, y, v = (np.asarray(cells[n], dtype=float)[done] for n in (x_name, y_name, column))
    points = []
    for row_y in np.unique(y):
        row = (y == row_y) & np.isfinite(v)
        if row.sum() == 0:
            continue
        order = np.argsort(x[row])
        points.append((_ridge_of(x[row][order], v[row][order], logx), float(row_y)))
    return points


def _ridge(sweep, name, logx, ax, y_name):
    points = ridge_points(sweep, name, logx)
    ax.plot([p[0] for p in points], [p[1] for p in points], "k^-", ms=4)
    return [Line2D([0], [0], color="black", marker="^", ms=4, label=f"max {name} per {parameter_label(y_name)}")]


def _pitchfork_curves(path, x_name, y_name, ax):
    """The curves of a pitchfork_curves.csv (`follow` in the map's two parameters)."""
    import csv
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if rows and not (x_name in rows[0] and y_name in rows[0] and "curve" in rows[0]):
        raise ValueError(f"{path}: no columns curve, {x_name}, {y_name} (a pitchfork_curves.csv of a "
                         f"`follow` in ({x_name}, {y_name}))")
    by_curve = {}
    for r in rows:
        by_curve.setdefault(r["curve"], []).append((float(r[x_name]), float(r[y_name])))
    for c in by_curve.values():
        ax.plot([p[0] for p in c], [p[1] for p in c], "r-", lw=1.2)
    return [Line2D([0], [0], color="red", lw=1.2, label="pitchfork curves (follow)")] if by_curve else []


def _special_points(sweep, logx, logy, ax):
    """The special points of continue cells over one outer parameter; the i-th of each type joined
    across consecutive cells that have the same number of them."""
    y_name = sweep.outer[0]
    y = np.asarray(sweep.cells[y_name], dtype=float)
    done = sweep.completed
    fig, ax = _axes(ax)
    handles, x_name, xs = [], None, []
    for kind, marker, name in BIFURCATION_LISTS:
        columns = [c for c in sweep.list_columns if c.startswith(kind + "_")]
        for column in columns:
            x_name = column[len(kind) + 1:]
            values = [v if ok else np.zeros(0) for v, ok in zip(sweep.cells[column], done)]
            px = np.concatenate(values) if values else np.zeros(0)
            if not len(px):
                continue
            xs.append(px)
            py = np.concatenate([np.full(len(v), yk) for v, yk in zip(values, y)])
            ax.plot(px, py, ls="", marker=marker, ms=6, color="tab:red", mec="white", zorder=4)
            # The i-th point of consecutive cells (in the outer value) joined, the line broken at a
            # cell with fewer: where the type's points move with the outer parameter.
            order = [k for k in np.argsort(y, kind="stable") if done[k]]
            for i in range(max(len(v) for v in values)):
                run = []
                for k in order + [None]:
                    if k is not None and len(values[k]) > i:
                        run.append((values[k][i], y[k]))
                        continue
                    if len(run) > 1:
                        ax.plot(*np.array(run).T, "-", color="tab:red", lw=1.2, alpha=0.7, zorder=3)
                    run = []
            handles.append(Line2D([0], [0], ls="-", marker=marker, color="tab:red", label=name + "s of the cells"))
    if x_name is None:
        raise ValueError("the continue cells list no special points (cells.csv has no <type>_<parameter> column)")
    every = np.concatenate(xs) if xs else np.zeros(0)
    run_logx, run_logy = _log_axes(sweep, x_name, y_name)
    logx = (run_logx if run_logx is not None else _positive_spread(every)) if logx is None else logx
    logy = (run_logy if run_logy is not None else _positive_spread(y)) if logy is None else logy
    # The cells without any special point in the continuation's range (beyond a boundary's tip).
    none = [y[k] for k in range(len(y)) if done[k] and not any(len(sweep.cells[c][k]) for c in sweep.list_columns)]
    for yk in none:
        ax.axhline(yk, color="0.5", ls=":", lw=1.0)
    if none:
        handles.append(Line2D([0], [0], color="0.5", ls=":", label="a cell with no special point in range"))
    log_axes(ax, logx, logy)
    ax.set_xlabel(parameter_label(x_name))
    ax.set_ylabel(parameter_label(y_name))
    ax.grid(alpha=0.3, which="both")
    ax.legend(handles=handles, fontsize=8, loc="best")
    ax.set_title("%s\nspecial points of each continue cell (%d of %d cells)" % (
        title_of(sweep, "sweep"), done.sum(), len(done)), fontsize=9)
    fig.tight_layout()
    return fig


def _line(sweep, column, measure, ax, logx):
    """One outer parameter and a value per cell: the measure against it (open where unstable)."""
    fig, ax = _axes(ax)
    name = sweep.outer[0]
    x, v = column[name], column[measure]
    ax.plot(x, v, "o-", color="C0", ms=4)
    stable = column.get("stable")
    if stable is not None and np.any(stable == 0):
        ax.plot(x[stable == 0], v[stable == 0], "o", mfc="white", color="C0", ms=6, label="unstable")
        ax.legend(fontsize=8)
    if _positive_spread(x) if logx is None else logx:
        ax.set_xscale("log")
    ax.set_xlabel(parameter_label(name))
    ax.set_ylabel(observable_label(measure))
    ax.grid(alpha=0.3)
    ax.set_title(title_of(sweep, "sweep"), fontsize=9)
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
    log_axes(ax, logx, logy)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def _axes(ax, size=(6.6, 5.4)):
    if ax is None:
        fig, ax = plt.subplots(figsize=size)
        return fig, ax
    return ax.figure, ax
