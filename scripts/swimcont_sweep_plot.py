#!/usr/bin/env python3
"""Figures of a `swimcont sweep` output folder (docs/user-guide.md, "swimcont sweep").

  swimcont_sweep_plot.py FOLDER --points pitchfork_omega --outer k_1 [--logx] [--logy] [-o FILE]
      every value of a list column (the special points of `continue` cells, ';'-separated) against
      the cell's outer parameter: for case 4 in (omega, k_1), where the symmetric gait changes
      stability (docs/paper-reproduction.md, "Atlases with swimcont sweep").
  swimcont_sweep_plot.py FOLDER --map V_bar [--contour d=0] [--ridge V_bar] [--logx] [--logy] [-o FILE]
      a colour map of a measure over a grid of two outer parameters (the first on the y axis);
      --contour COLUMN=LEVEL (repeatable) draws where a column crosses a level (d = 0: direction
      reversal; max_multiplier = 1: the stability boundary), --ridge COLUMN marks in each row the
      x of the column's maximum (a parabola through the best cell and its neighbours, in log x
      with --logx), --curves FILE overlays the curves of a `continue` run's pitchfork_curves.csv
      (`follow` in the map's two parameters).
Failed cells are left out (points) or shown blank (maps). Needs matplotlib (Debian's python3).
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_cells(folder):
    with open(os.path.join(folder, "cells.csv"), newline="") as f:
        return list(csv.DictReader(f))


def outer_names(rows):
    names = list(rows[0].keys())
    return names[1:names.index("status")]


def plot_points(rows, column, outer, ax):
    xs, ys = [], []
    for r in rows:
        if r["status"] != "completed" or not r[column]:
            continue
        for v in r[column].split(";"):
            xs.append(float(v))
            ys.append(float(r[outer]))
    ax.plot(xs, ys, "o", ms=4)
    ax.set_xlabel(column.split("_", 1)[-1] if "_" in column else column)
    ax.set_ylabel(outer)
    ax.set_title(f"{column} of each cell")
    return len(xs)


def grid_of(rows, names, column):
    ys = sorted({float(r[names[0]]) for r in rows})
    xs = sorted({float(r[names[1]]) for r in rows})
    grid = [[math.nan] * len(xs) for _ in ys]
    for r in rows:
        if r["status"] == "completed" and r[column] not in ("", "nan"):
            grid[ys.index(float(r[names[0]]))][xs.index(float(r[names[1]]))] = float(r[column])
    return xs, ys, grid


def ridge_of(xs, row, logx):
    """The x of the row's maximum: a parabola through the best cell and its two neighbours."""
    finite = [i for i, v in enumerate(row) if not math.isnan(v)]
    if not finite:
        return None
    i = max(finite, key=lambda j: row[j])
    if i == 0 or i == len(row) - 1 or math.isnan(row[i - 1]) or math.isnan(row[i + 1]):
        return xs[i]
    t = [math.log(x) if logx else x for x in xs[i - 1:i + 2]]
    f = row[i - 1:i + 2]
    d = (t[1] - t[0]) * (f[1] - f[2]) - (t[1] - t[2]) * (f[1] - f[0])
    if d == 0:
        return xs[i]
    top = t[1] - 0.5 * ((t[1] - t[0]) ** 2 * (f[1] - f[2]) - (t[1] - t[2]) ** 2 * (f[1] - f[0])) / d
    return math.exp(top) if logx else top


def plot_curves(path, names, ax):
    """The pitchfork curves of a `continue` run with `follow` in the map's two parameters."""
    with open(path, newline="") as f:
        points = list(csv.DictReader(f))
    if points and not all(n in points[0] for n in names):
        sys.exit(f"--curves: {path} has no columns {', '.join(names)}")
    curves = {}
    for p in points:
        curves.setdefault(p["curve"], []).append((float(p[names[1]]), float(p[names[0]])))
    for i, c in enumerate(curves.values()):
        ax.plot([x for x, _ in c], [y for _, y in c], "r-", lw=1.2, label="pitchfork curves (follow)" if i == 0 else None)


def plot_map(rows, measure, ax, contours=(), ridge=None, logx=False, curves=None):
    names = outer_names(rows)
    if len(names) != 2:
        sys.exit(f"--map needs a grid of two outer parameters, this sweep has {len(names)}: {', '.join(names)}")
    xs, ys, grid = grid_of(rows, names, measure)
    mesh = ax.pcolormesh(xs, ys, grid, shading="nearest")
    for spec, colour in zip(contours, ["w", "r", "k", "m"]):
        column, _, level = spec.partition("=")
        if column not in rows[0]:
            sys.exit(f"--contour: cells.csv has no column '{column}'")
        cx, cy, cgrid = grid_of(rows, names, column)
        c = ax.contour(cx, cy, cgrid, levels=[float(level or 0)], colors=colour, linewidths=1.5)
        c.collections[0].set_label(f"{column} = {level or 0}")
    if ridge:
        _, _, rgrid = grid_of(rows, names, ridge)
        pts = [(ridge_of(xs, row, logx), y) for row, y in zip(rgrid, ys)]
        pts = [(x, y) for x, y in pts if x is not None]
        ax.plot([x for x, _ in pts], [y for _, y in pts], "k^-", ms=4, label=f"max {ridge} per {names[0]}")
        for x, y in pts:
            print(f"ridge: {names[0]} = {y:.6g}: max {ridge} at {names[1]} = {x:.6g}")
    if curves:
        plot_curves(curves, names, ax)
    if contours or ridge or curves:
        ax.legend(loc="best", fontsize=7)
    plt.colorbar(mesh, ax=ax, label=measure)
    ax.set_xlabel(names[1])
    ax.set_ylabel(names[0])
    return len(rows)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("folder")
    what = p.add_mutually_exclusive_group(required=True)
    what.add_argument("--points", help="a list column of cells.csv, e.g. pitchfork_omega")
    what.add_argument("--map", help="a measure column of cells.csv, e.g. V_bar")
    p.add_argument("--contour", action="append", default=[], help="--map: COLUMN=LEVEL, e.g. d=0 (repeatable)")
    p.add_argument("--ridge", help="--map: mark each row's maximum of this column, e.g. V_bar")
    p.add_argument("--curves", help="--map: a pitchfork_curves.csv to overlay (follow in the map's parameters)")
    p.add_argument("--outer", help="the outer parameter on the y axis (--points; default: the first)")
    p.add_argument("--logx", action="store_true")
    p.add_argument("--logy", action="store_true")
    p.add_argument("-o", "--output", help="the figure's file (default: FOLDER/<column>.png)")
    a = p.parse_args(argv)
    rows = read_cells(a.folder)
    if not rows:
        sys.exit("cells.csv has no cells")
    fig, ax = plt.subplots(figsize=(5.5, 4))
    column = a.points or a.map
    if column not in rows[0]:
        sys.exit(f"cells.csv has no column '{column}' (it has: {', '.join(rows[0].keys())})")
    if a.points:
        outer = a.outer or outer_names(rows)[0]
        n = plot_points(rows, a.points, outer, ax)
    else:
        n = plot_map(rows, a.map, ax, a.contour, a.ridge, a.logx, a.curves)
    if a.logx:
        ax.set_xscale("log")
    if a.logy:
        ax.set_yscale("log")
    fig.tight_layout()
    out = a.output or os.path.join(a.folder, column + ".png")
    fig.savefig(out, dpi=120)
    print(f"{out}: {n} points")


if __name__ == "__main__":
    main()
