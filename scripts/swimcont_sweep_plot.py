#!/usr/bin/python3
"""One figure of a `swimcont sweep` output folder, drawn by swimcont.plot.atlas (the one plotting
code; `swimcont plot FOLDER` draws every figure of the folder, docs/plotting.md, "Atlases").

  swimcont_sweep_plot.py FOLDER --points pitchfork_omega --outer k_1 [--logx] [--logy] [-o FILE]
      every value of a list column (the special points of `continue` cells) against the cell's
      outer parameter (swimcont.plot.points).
  swimcont_sweep_plot.py FOLDER --map V_bar [--contour d=0] [--ridge V_bar] [--curves FILE]
                         [--logx] [--logy] [-o FILE]
      the atlas map of a measure (swimcont.plot.atlas): --contour COLUMN=LEVEL (repeatable) where
      a column crosses a level, --ridge COLUMN each row's maximum, --curves a pitchfork_curves.csv
      of a `continue` run with `follow` in the map's two parameters.
The package swimcont is found on PYTHONPATH, else in build/python of this source tree.
"""
import argparse
import os
import pathlib
import sys


def import_swimcont():
    try:
        import swimcont
    except ImportError:
        sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "build" / "python"))
        try:
            import swimcont
        except ImportError as error:
            sys.exit(f"error: the Python package swimcont is not importable ({error}): build it "
                     "(cmake --build build --target swimcont_python) or set PYTHONPATH to <build>/python")
    return swimcont


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("folder")
    what = p.add_mutually_exclusive_group(required=True)
    what.add_argument("--points", help="a list column of cells.csv, e.g. pitchfork_omega")
    what.add_argument("--map", help="a measure, e.g. V_bar")
    p.add_argument("--contour", action="append", default=[], help="--map: COLUMN=LEVEL, e.g. d=0 (repeatable)")
    p.add_argument("--ridge", help="--map: mark each row's maximum of this column, e.g. V_bar")
    p.add_argument("--curves", help="--map: a pitchfork_curves.csv to overlay")
    p.add_argument("--outer", help="the outer parameter on the y axis (--points; default: the first)")
    p.add_argument("--logx", action="store_true")
    p.add_argument("--logy", action="store_true")
    p.add_argument("-o", "--output", help="the figure's file (default: FOLDER/<column>.png)")
    a = p.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    swimcont = import_swimcont()
    sweep = swimcont.read(a.folder)
    try:
        if a.points:
            fig = swimcont.plot.points(sweep, a.points, a.outer, logx=a.logx, logy=a.logy)
        else:
            contours = [(c.partition("=")[0], float(c.partition("=")[2] or 0)) for c in a.contour]
            fig = swimcont.plot.atlas(sweep, a.map, logx=a.logx or None, logy=a.logy or None,
                                      contours=contours, ridge=a.ridge, curves=a.curves)
            if a.ridge:
                for x, y in swimcont.plot.sweep.ridge_points(sweep, a.ridge, a.logx):
                    print(f"ridge: {sweep.outer[0]} = {y:.6g}: max {a.ridge} at {sweep.outer[1]} = {x:.6g}")
    except ValueError as error:
        sys.exit(f"error: {error}")
    out = a.output or os.path.join(a.folder, (a.points or a.map) + ".png")
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()
