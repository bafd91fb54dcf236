"""`swimcont plot FOLDER`: every figure of an output folder written to files (docs/plotting.md).
The folder is read by swimcont.read and drawn by the figure functions of this package; each file
is written under a temporary name and renamed, so a figure is whole or absent."""
import os

import matplotlib.pyplot as plt

from ..read import read
from . import bifurcation as _diagram
from . import gait as _optimisation
from . import simulation as _simulation
from . import sweep as _atlas


class PlotUsageError(ValueError):
    """A figure the run cannot give (a --y column or --measure it does not have): exit status 2."""


class FigureWriter:
    def __init__(self, folder, formats=("png", "svg"), quiet=True):
        self.folder, self.formats, self.quiet = str(folder), list(formats), quiet
        self.written = []
        os.makedirs(self.folder, exist_ok=True)

    def _commit(self, temporary, final):
        os.replace(temporary, final)
        self.written.append(final)
        if not self.quiet:
            print(final, flush=True)

    def save(self, figure, name):
        if figure is None:
            return
        for fmt in self.formats:
            final = os.path.join(self.folder, "%s.%s" % (name, fmt))
            temporary = os.path.join(self.folder, ".%s.%s.tmp" % (name, fmt))
            figure.savefig(temporary, format=fmt, dpi=150, bbox_inches="tight")
            self._commit(temporary, final)
        plt.close(figure)

    def save_animation(self, anim, name, fps=20):
        from matplotlib import animation
        final = os.path.join(self.folder, name + ".gif")
        temporary = os.path.join(self.folder, ".%s.tmp.gif" % name)
        anim.save(temporary, writer=animation.PillowWriter(fps=fps))
        plt.close(anim._fig)
        self._commit(temporary, final)


def figures(folder, output=None, *, formats=("png", "svg"), y=None, logx=None, measure=None, animation=True,
            quiet=True, warn=None):
    """Draws every figure of the output folder `folder` into `output` (default FOLDER/figures) and
    returns the paths written: simulate -> timeseries, phase_portrait, trajectory, stroke.gif;
    continue -> bifurcation-<y...>, profiles, orbits; optimise -> optimisation, optimum;
    sweep -> atlas-<measure> (atlas for continue cells over one parameter), <list column> (e.g.
    pitchfork_omega). ValueError for a column or measure the run does not have."""
    result = read(folder)
    command = result.run.command
    # Every check that reads the data comes before the figures folder is made.
    if command == "continue":
        ys = list(y) if y else _diagram.default_y(result)
        branches = _diagram.Branches(result)
        unknown = [n for n in ys if n not in branches.columns or n in ("type", "formulation", "branch", "parameter")]
        if unknown:
            choices = [n for n in branches.names if n not in ("branch", "point", "label", "type", "formulation")]
            raise PlotUsageError("--y: branches.csv has no column %s; choose from: %s" % (
                ", ".join("'%s'" % u for u in unknown), ", ".join(choices)))
        if not ys:
            raise PlotUsageError("--y: nothing to plot; choose columns of branches.csv")
    elif command == "sweep":
        if _atlas.is_special_point_atlas(result):
            if measure is not None:
                raise PlotUsageError("--measure: the atlas of continue cells over one outer parameter draws their "
                                     "special points, no measure (cells.csv holds no branch)")
        else:
            measure = measure or next((m for m in ("V_bar", "max_multiplier", "norm") if m in result.cells),
                                      "max_multiplier")
            try:
                _atlas.check_measure(result, measure)
            except ValueError as error:
                raise PlotUsageError("--measure: %s" % error) from None
    writer = FigureWriter(output or os.path.join(str(folder), "figures"), formats, quiet)
    if command == "simulate":
        writer.save(_simulation.time_series(result), "timeseries")
        if len(result.state_names) >= 2:
            writer.save(_simulation.phase_portrait(result), "phase_portrait")
        if _simulation.has_body(result):
            writer.save(_simulation.trajectory(result), "trajectory")
            if animation:
                import importlib.util
                if importlib.util.find_spec("PIL") is None:  # PillowWriter needs it
                    if warn:
                        warn("no animation: Python's PIL is missing (sudo apt-get install python3-pil)")
                else:
                    writer.save_animation(_simulation.stroke_animation(result), "stroke", fps=20)
    elif command == "continue":
        writer.save(_diagram.diagram(result, ys, logx=logx), "bifurcation-" + "-".join(ys))
        writer.save(_diagram.profiles(result), "profiles")
        writer.save(_diagram.orbits(result), "orbits")
    elif command == "optimise":
        writer.save(_optimisation.optimisation(result), "optimisation")
        writer.save(_optimisation.optimum(result), "optimum")
    elif command == "sweep":
        writer.save(_atlas.atlas(result, measure, logx=logx), "atlas-" + measure if measure else "atlas")
        # Each list column (the special points of continue cells) against the first outer parameter.
        for column in result.list_columns:
            if any(len(v) for v in result.cells[column]):
                writer.save(_atlas.points(result, column), column)
    return writer.written
