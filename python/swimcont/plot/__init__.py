"""Figures from result objects, returning matplotlib figures (docs/python.md, "Plotting"; docs/plotting.md).

The one plotting code of swimcont: `swimcont plot FOLDER` reads the folder with swimcont.read and
draws it with these functions (swimcont.plot.figures), and a notebook calls them on live results
(swimcont.continuation(...)) or read ones (swimcont.read(folder)) alike.

    fig = swimcont.plot.diagram(diagram, ["V_bar", "max_multiplier"])
    fig = swimcont.plot.time_series(simulation)
    fig = swimcont.plot.atlas(swimcont.read("out/atlas"), "V_bar")

Modules: bifurcation (diagram, profiles, orbits, pitchfork_curves), simulation (time_series,
phase_portrait, trajectory, stroke_animation), gait (optimisation, optimum), sweep (atlas,
points), files (figures: every figure of a folder to files), paper (the figures of `swimcont
reproduce` that combine runs).
"""
# The backend is the caller's (a notebook's inline one; matplotlib falls back to Agg without a
# display); `swimcont plot` selects Agg (swimcont/_plot_command.py).
from .sweep import atlas, points
from .bifurcation import diagram, orbits, pitchfork_curves, profiles
from .files import figures
from .gait import optimisation, optimum
from .simulation import phase_portrait, stroke_animation, time_series, trajectory

__all__ = ["diagram", "profiles", "orbits", "pitchfork_curves", "time_series", "phase_portrait", "trajectory",
           "stroke_animation", "optimisation", "optimum", "atlas", "points", "figures"]
