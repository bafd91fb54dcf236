"""Figures of a simulation (a Simulation from swimcont.simulate or swimcont.read of a simulate
folder) and of one orbit: time series, phase portrait, x-y trajectory with swimmer sketches, the
stroke animation. Each returns its matplotlib figure (the animation its FuncAnimation)."""
import math

import numpy as np

import matplotlib
import matplotlib.pyplot as plt
from matplotlib import animation as _animation
from matplotlib.lines import Line2D

from ..results import Orbit, Profile, Simulation
from ._style import MAROON, model_of, panel_letter, state_label, symbol, title_of
from ._swimmer import body_of, draw_swimmer, sketch_shapes_along, swimmer_points


class _Samples:
    """A simulation's trajectory as arrays: t, z (states), pose (x, y, theta) or None, the last
    period's indices, the swimmer's Body or None."""

    def __init__(self, sim, states=None, periods=None):
        if not isinstance(sim, Simulation):
            raise TypeError(f"takes a swimcont.Simulation, not {type(sim).__name__}")
        if sim.trajectory is None:
            raise ValueError("this Simulation has no trajectory: simulate(..., trajectory=True)")
        tr = sim.trajectory
        t = np.asarray(tr["t"], dtype=float)
        if len(t) < 2:
            raise ValueError("the trajectory has fewer than two samples")
        names = [s for s in (sim.state_names or [n for n in tr.columns if n not in ("t", "x", "y", "theta")])
                 if s in tr]
        all_names = list(names)
        if states is not None:
            unknown = [s for s in states if s not in names]
            if unknown:
                raise ValueError(f"no state {unknown[0]!r} (the states: {', '.join(names)})")
            names = list(states)
        keep = np.arange(len(t))
        if periods is not None and sim.period:
            keep = np.nonzero(t >= t[-1] - periods * sim.period * (1 + 1e-9))[0]
        self.t = t[keep]
        self.z = np.column_stack([np.asarray(tr[s], dtype=float)[keep] for s in names])
        self.z_all = np.column_stack([np.asarray(tr[s], dtype=float)[keep] for s in all_names])
        self.states, self.all_states = names, all_names
        self.pose = (np.column_stack([np.asarray(tr[n], dtype=float)[keep] for n in ("x", "y", "theta")])
                     if all(n in tr for n in ("x", "y", "theta")) else None)
        self.period, self.converged = sim.period, bool(sim.converged)
        self.last = np.arange(len(self.t))
        if self.period:
            self.last = np.nonzero(self.t >= self.t[-1] - self.period * (1 + 1e-9))[0]
        self.last_label = "periodic orbit (last period)" if self.converged else "last period (not converged)"
        self.every = decimated(np.arange(len(self.t)), 20000)
        _, body, _ = model_of(sim)
        self.swimmer = body_of(body, all_names)
        self.title = title_of(sim, "simulate")


def decimated(indices, limit):
    """At most about limit evenly spaced indices (for huge trajectories)."""
    if len(indices) <= limit:
        return indices
    return indices[:: int(math.ceil(len(indices) / limit))]


def time_series(sim, states=None, *, periods=None, ax=None):
    """The states against time, the last period highlighted (the paper's Figs. 2a-b, 10a, 14): one
    panel per state up to three (and the body angle), else one panel; all on `ax` when given."""
    s = _Samples(sim, states, periods)
    t, z, last, every = s.t, s.z, s.last, s.every
    if ax is not None:
        for i, name in enumerate(s.states):
            ax.plot(t[every], z[every, i], lw=1.0, label=state_label(name))
        ax.set_xlabel("time $t$")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        return ax.figure
    panels = s.states if len(s.states) <= 3 else [None]
    rows = len(panels) + (1 if s.pose is not None else 0)
    fig, axes = plt.subplots(rows, 1, figsize=(8, 2.3 * rows + 0.6), sharex=True, squeeze=False)
    axes = axes[:, 0]
    for k, name in enumerate(panels):
        a = axes[k]
        if name is None:
            for i, n in enumerate(s.states):
                a.plot(t[every], z[every, i], lw=1.0, label=symbol(n))
            a.axvspan(t[last[0]], t[last[-1]], color=MAROON, alpha=0.08, lw=0, label=s.last_label)
            a.set_ylabel("joint angles (rad)" if s.states[0].startswith("phi_") else "states")
            a.legend(ncol=min(len(s.states) + 1, 7), fontsize=8, loc="lower left", bbox_to_anchor=(0.0, 1.0),
                     frameon=False)
        else:
            i = s.states.index(name)
            a.plot(t[every], z[every, i], color="tab:blue", lw=1.0, label="simulation")
            a.plot(t[last], z[last, i], color=MAROON, lw=1.8, label=s.last_label)
            a.set_ylabel(state_label(name))
            if k == 0:
                a.legend(fontsize=8, ncol=2, loc="lower left", bbox_to_anchor=(0.0, 1.0), frameon=False)
        panel_letter(a, k)
        a.grid(alpha=0.3)
    if s.pose is not None:
        a = axes[-1]
        a.plot(t[every], s.pose[every, 2], color="0.3", lw=1.0)
        a.plot(t[last], s.pose[last, 2], color=MAROON, lw=1.8)
        a.set_ylabel(r"angle $\theta$ of link %d (rad)" % (s.swimmer.reference + 1) if s.swimmer
                     else r"body angle $\theta$ (rad)")
        panel_letter(a, rows - 1)
        a.grid(alpha=0.3)
    axes[-1].set_xlabel("time $t$")
    fig.suptitle(s.title, fontsize=10)
    return fig


def phase_portrait(source, x=None, y=None, *, ax=None):
    """Two states against each other (the first two by default; Fig. 2c, 4b): of a Simulation
    (the whole run, its last period highlighted, swimmer sketches along it), of an Orbit or of a
    Profile (one period)."""
    if isinstance(source, (Orbit, Profile)):
        return _orbit_portrait(source, x, y, ax)
    s = _Samples(source)
    names = s.all_states
    x = x or names[0]
    y = y or names[1 if len(names) > 1 else 0]
    for n in (x, y):
        if n not in names:
            raise ValueError(f"no state {n!r} (the states: {', '.join(names)})")
    i, j = names.index(x), names.index(y)
    z, last, every = s.z_all, s.last, s.every
    fig, ax = _axes(ax, (6.4, 5.6))
    ax.plot(z[every, i], z[every, j], color="tab:blue", lw=0.8, alpha=0.6, label="simulation")
    ax.plot(z[last, i], z[last, j], color=MAROON, lw=2.0, label=s.last_label)
    ax.plot(z[0, i], z[0, j], "o", color="tab:blue", ms=5, label="initial state")
    mean = z[last].mean(axis=0)
    ax.plot(mean[i], mean[j], "x", color="black", ms=8, mew=2,
            label=r"mean $(\bar\phi_1, \bar\phi_2)$" if (x, y) == ("phi_1", "phi_2") else "mean over the last period")
    ax.set_xlabel(state_label(x))
    ax.set_ylabel(state_label(y))
    ax.grid(alpha=0.3)
    handles, _ = ax.get_legend_handles_labels()
    if s.swimmer is not None and len(last) > 8 and (i, j) == (0, 1):
        sketch_shapes_along(ax, z[last], s.swimmer)
        handles.append(Line2D([0], [0], color="0.15", lw=1.6, marker="o", markevery=[0], ms=4,
                              label="shape at that point (body link horizontal, head: large dot)"))
    ax.legend(handles=handles, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=2, frameon=False)
    ax.set_title(s.title, fontsize=10)
    return fig


def _orbit_portrait(source, x, y, ax):
    if isinstance(source, Orbit):
        t, z = source.sample(400)
        names = source.model.state_names
    else:
        t, z = source.whole_period()
        names = source.state_names
    x = x or names[0]
    y = y or names[1 if len(names) > 1 else 0]
    i, j = names.index(x), names.index(y)
    fig, ax = _axes(ax, (6.4, 4.0))
    ax.plot(z[:, i], z[:, j], color=MAROON, lw=1.2)
    ax.plot(z[0, i], z[0, j], "o", color="black", ms=4)
    ax.set_xlabel(state_label(x))
    ax.set_ylabel(state_label(y))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def trajectory(sim, *, count=8, ax=None):
    """The x-y path of the reference link's centre with swimmer sketches along it, evenly spaced in
    arc length and coloured by time (Fig. 2d, 4a, 10b). ValueError for a model without a body
    geometry or a planar pose."""
    s = _Samples(sim)
    if s.pose is None or s.swimmer is None:
        raise ValueError("trajectory(): the model declares no body geometry and planar pose (x, y, theta)")
    t, z, pose, last, every, swimmer = s.t, s.z_all, s.pose, s.last, s.every, s.swimmer
    fig, ax = _axes(ax, (7.2, 6.4))
    ax.plot(pose[every, 0], pose[every, 1], color="0.55", lw=1.0, label="body link centre")
    ax.plot(pose[last, 0], pose[last, 1], color=MAROON, lw=2.0, label=s.last_label)
    ax.plot(pose[0, 0], pose[0, 1], "o", color="0.4", ms=4, label="start")
    # Sketches evenly spaced in arc length (evenly in time would repeat one phase of the stroke
    # when the spacing is a multiple of the period), drawn smaller than life when the swimmer
    # (N link lengths) is large against the path, so that the path stays visible.
    step = np.hypot(np.diff(pose[:, 0]), np.diff(pose[:, 1]))
    arc = np.concatenate([[0.0], np.cumsum(step)])
    picks = np.unique(np.searchsorted(arc, np.linspace(0, arc[-1], count)).clip(0, len(t) - 1))
    extent = max(np.ptp(pose[:, 0]), np.ptp(pose[:, 1]), 1e-12)
    scale = min(1.0, 0.12 * extent / swimmer.total_length())
    colour_map, norm = plt.get_cmap("viridis"), matplotlib.colors.Normalize(t[0], t[-1])
    for i in picks:
        shape = swimmer_points(z[i], pose[i, 0], pose[i, 1], pose[i, 2], swimmer)
        shape = pose[i, :2] + scale * (shape - pose[i, :2])  # scaled about the body link centre
        draw_swimmer(ax, shape, colour_map(norm(t[i])), linewidth=1.8, alpha=0.9)
    colour_bar = fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=colour_map), ax=ax, shrink=0.8, pad=0.02)
    colour_bar.set_label("time $t$ of the swimmer sketch")
    ax.set_aspect("equal", adjustable="datalim")
    ax.margins(0.08)
    ax.set_xlabel("$x$ (link lengths)")
    ax.set_ylabel("$y$ (link lengths)")
    ax.grid(alpha=0.3)
    handles, _ = ax.get_legend_handles_labels()
    size = "links of length 1" if scale == 1.0 else "drawn at %.2g of its size" % scale
    handles.append(Line2D([0], [0], color="0.2", lw=2, marker="o", markevery=[0], ms=4.5,
                          label="swimmer (head: large dot; %s)" % size))
    ax.legend(handles=handles, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2, frameon=False)
    title = s.title
    d, v = _last_period(sim, "d"), _last_period(sim, "V_bar")
    if d is not None:
        title += "\nlast period: d = %.4g, $\\bar V$ = %.4g" % (d, v if v is not None else math.nan)
    ax.set_title(title, fontsize=10)
    return fig


def _last_period(sim, name):
    if sim.periods is not None and name in sim.periods and len(sim.periods[name]):
        return float(sim.periods[name][-1])
    value = (sim.run.summary if sim.run is not None else {}).get(name)
    return value if isinstance(value, (int, float)) else None


def has_body(sim):
    """Whether trajectory() and stroke_animation() can draw `sim` (a body geometry and a planar pose)."""
    s = _Samples(sim)
    return s.pose is not None and s.swimmer is not None


def stroke_animation(sim, *, frames=80):
    """The swimmer's stroke over the last (up to) two periods, at most `frames` frames: a
    matplotlib FuncAnimation (save it with anim.save("stroke.gif", writer=PillowWriter(fps=20)))."""
    s = _Samples(sim)
    if s.pose is None or s.swimmer is None:
        raise ValueError("stroke_animation(): the model declares no body geometry and planar pose (x, y, theta)")
    t, z, pose = s.t, s.z_all, s.pose
    window = np.arange(len(t))
    if s.period:
        window = np.nonzero(t >= t[-1] - 2 * s.period * (1 + 1e-9))[0]
    picks = decimated(window, frames)
    shapes = [swimmer_points(z[i], *pose[i], s.swimmer) for i in picks]
    every = np.vstack(shapes)
    low, high = every.min(axis=0), every.max(axis=0)
    middle, half = (low + high) / 2, max(high - low) / 2 + 0.3
    fig, ax = plt.subplots(figsize=(4.4, 4.4), dpi=80)
    ax.set_xlim(middle[0] - half, middle[0] + half)
    ax.set_ylim(middle[1] - half, middle[1] + half)
    ax.set_aspect("equal")
    ax.set_xlabel("$x$ (link lengths)")
    ax.set_ylabel("$y$ (link lengths)")
    ax.grid(alpha=0.3)
    ax.set_title(s.title, fontsize=8)
    trail, = ax.plot([], [], color=MAROON, lw=1.2)
    body, = ax.plot([], [], "-", color="0.15", lw=3, solid_capstyle="round")
    joints, = ax.plot([], [], "o", color="0.15", ms=4)
    head, = ax.plot([], [], "o", color="0.15", ms=7, markeredgecolor="white")
    clock = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize=8)

    def update(k):
        shape = shapes[k]
        trail.set_data(pose[picks[0]:picks[k] + 1, 0], pose[picks[0]:picks[k] + 1, 1])
        body.set_data(shape[:, 0], shape[:, 1])
        joints.set_data(shape[1:-1, 0], shape[1:-1, 1])
        head.set_data([shape[0, 0]], [shape[0, 1]])
        clock.set_text("t = %.2f" % t[picks[k]])
        return trail, body, joints, head, clock

    return _animation.FuncAnimation(fig, update, frames=len(picks), blit=True)


def _axes(ax, size):
    if ax is None:
        fig, ax = plt.subplots(figsize=size)
        return fig, ax
    return ax.figure, ax
