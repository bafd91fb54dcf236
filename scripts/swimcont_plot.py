#!/usr/bin/python3
"""Figures from a swimcont output folder (`swimcont plot FOLDER`; docs/plotting.md).

    swimcont_plot.py FOLDER [--output DIR] [--format png,svg] [--y LIST] [--logx | --linx]
                            [--no-animation] [--quiet]

The folder's manifest.json says which command wrote it:
  simulate  -> timeseries, phase_portrait, trajectory (x-y path with swimmer sketches),
               stroke.gif (animation of the last periods)
  continue  -> bifurcation-<y...> (free parameter against observables, stable solid, unstable
               dashed, special points marked), profiles (orbit at every labelled point),
               orbits (start and user points overlaid)
  optimise  -> optimisation (objective, variables and Ipopt's dual infeasibility by iteration,
               the path of the iterates within the bounds), optimum (the optimal orbit: states
               over one period and the phase portrait)
Every file is written under a temporary name and renamed, so a figure is whole or absent.
Prints the path of each figure written, one per line (not with --quiet).

Exit status: 0 success, 1 failure (matplotlib missing, unreadable data), 2 usage (no such
folder, not a swimcont output folder, unknown --y column).

Runs with Debian's python3-matplotlib (/usr/bin/python3) and the Agg backend: no display needed.
"""

import argparse
import csv
import json
import math
import os
import sys

EXIT_FAILURE = 1
EXIT_USAGE = 2


class UsageError(Exception):
    pass


def fail(message, status=EXIT_FAILURE):
    print("error: " + message, file=sys.stderr)
    sys.exit(status)


def warn(message):
    print("warning: " + message, file=sys.stderr)


try:
    import matplotlib

    matplotlib.use("Agg")  # headless: files only
    import matplotlib.pyplot as plt
    from matplotlib import animation
    from matplotlib.lines import Line2D
    import numpy as np
except ImportError as error:
    fail(
        "swimcont plot needs matplotlib (and numpy) for %s, which cannot import them (%s).\n"
        "Install Debian's package: sudo apt-get install python3-matplotlib\n"
        "(or point SWIMCONT_PYTHON at a Python that has matplotlib)" % (sys.executable, error)
    )

MAROON = "#800000"  # the paper's colour of the converged periodic solution
ROOT_COLOUR = "tab:red"  # branches continued from the start point (the paper's symmetric curve)
CHILD_COLOURS = ["tab:green", "tab:blue", "tab:orange", "tab:purple", "tab:brown", "tab:pink",
                 "tab:olive", "tab:cyan", "tab:gray"]

# Special point types: marker, size, abbreviation shown beside the point, legend name.
# Bifurcations are large and black; zeros, extrema and user points are small.
SPECIAL_STYLE = {
    "pitchfork": dict(marker="o", size=7, abbr="PF", name="pitchfork"),
    "fold": dict(marker="s", size=7, abbr="LP", name="fold"),
    "period_doubling": dict(marker="D", size=6.5, abbr="PD", name="period doubling"),
    "torus": dict(marker="h", size=7.5, abbr="TR", name="torus (Neimark-Sacker)"),
    "branch_point": dict(marker="^", size=7, abbr="BP", name="branch point"),
    "user": dict(marker="*", size=8, abbr="U", name="user point"),
    "zero": dict(marker="v", size=4.5, abbr="", name="zero of an observable"),
    "extremum": dict(marker="d", size=4.5, abbr="", name="extremum of an observable"),
}
SMALL_TYPES = {"zero", "extremum"}  # drawn only on the panel of their own observable
BIFURCATION_TYPES = {"pitchfork", "fold", "period_doubling", "torus", "branch_point"}


# --- Reading the folder -------------------------------------------------------------------------

class DataError(Exception):
    """A data file of the folder that cannot be read as swimcont writes it: printed by main as
    "error: FILE:LINE: problem" (LINE omitted when the problem is the whole file), exit status 1."""

    def __init__(self, path, line, problem):
        Exception.__init__(self, "%s:%s: %s" % (path, line, problem) if line else "%s: %s" % (path, problem))


def _line_of(text, position):
    return text.count("\n", 0, position) + 1


def read_json(path, expect=dict):
    """The JSON value of a file, which must be of type `expect` (a dict or a list)."""
    try:
        with open(path) as f:
            text = f.read()
    except UnicodeDecodeError as error:
        raise DataError(path, None, "not text (%s)" % error)
    try:
        value = json.loads(text)
    except ValueError as error:
        line = getattr(error, "lineno", None)
        reason = getattr(error, "msg", str(error))
        if getattr(error, "colno", None):
            reason += " (column %d)" % error.colno
        if text.strip() and text.rstrip()[-1] not in "]}":
            reason += "; the file is cut short"
        raise DataError(path, line, "not valid JSON: %s" % reason)
    if not isinstance(value, expect):
        raise DataError(path, 1, "expected a JSON %s, got %s" % (
            "object" if expect is dict else "array", type(value).__name__))
    return value


def json_array_lines(text):
    """The line of each element of the (valid) top-level JSON array in text."""
    decoder, lines, i = json.JSONDecoder(), [], text.index("[") + 1
    space = " \t\r\n"
    while True:
        while i < len(text) and text[i] in space:
            i += 1
        if i >= len(text) or text[i] == "]":
            return lines
        lines.append(_line_of(text, i))
        _, i = decoder.raw_decode(text, i)
        while i < len(text) and text[i] in space + ",":
            i += 1


class Column(list):
    """The text cells of one CSV column, with the file and the line of each cell."""

    def __init__(self, path, name):
        list.__init__(self)
        self.path, self.name, self.lines = path, name, []


class Columns(dict):
    """name -> Column; a column the file lacks is a DataError naming the header's line."""

    def __init__(self, path, names):
        dict.__init__(self, ((n, Column(path, n)) for n in names))
        self.path, self.names = path, names

    def __missing__(self, name):
        raise DataError(self.path, 1, "no column '%s' in the header (it has: %s)" % (name, ", ".join(self.names)))


def read_csv(path):
    """Columns of a CSV file with a header: (names, Columns). Every row must have one cell per
    column of the header (a shorter last row: the file was cut short)."""
    try:
        with open(path, newline="") as f:
            text = f.read()
    except UnicodeDecodeError as error:
        raise DataError(path, None, "not text (%s)" % error)
    reader = csv.reader(text.splitlines(keepends=True))
    try:
        rows = [(reader.line_num, row) for row in reader]
    except csv.Error as error:
        raise DataError(path, reader.line_num, "not CSV (%s)" % error)
    if not rows or not rows[0][1]:
        raise DataError(path, 1, "empty: no header line")
    names = rows[0][1]
    for k, n in enumerate(names):
        if not n.strip():
            raise DataError(path, 1, "column %d of the header has no name" % (k + 1))
        if n in names[:k]:
            raise DataError(path, 1, "the header names column '%s' twice" % n)
    columns = Columns(path, names)
    for index, (line, row) in enumerate(rows[1:]):
        if not row:
            continue
        if len(row) != len(names):
            cut = " (the file is cut short)" if index == len(rows) - 2 and not text.endswith("\n") else ""
            raise DataError(path, line, "%d cells, but the header has %d columns%s" % (len(row), len(names), cut))
        for n, v in zip(names, row):
            columns[n].append(v)
            columns[n].lines.append(line)
    return names, columns


def numbers(texts):
    """The cells as floats: an empty cell is a missing value (NaN); other text is a DataError
    naming the file, line and column."""
    out = np.empty(len(texts))
    for i, t in enumerate(texts):
        if not t.strip():
            out[i] = math.nan
            continue
        try:
            out[i] = float(t)
        except ValueError:
            if isinstance(texts, Column):
                raise DataError(texts.path, texts.lines[i], "column '%s': '%s' is not a number" % (texts.name, t))
            out[i] = math.nan
    return out


def manifest_of(folder):
    path = os.path.join(folder, "manifest.json")
    if not os.path.isdir(folder):
        raise UsageError("no folder '%s'" % folder)
    if not os.path.isfile(path):
        raise UsageError("'%s' is not a swimcont output folder: it has no manifest.json" % folder)
    try:
        manifest = read_json(path)
    except (OSError, ValueError, DataError) as error:
        raise UsageError("'%s' is not a swimcont output folder: manifest.json is unreadable (%s)" % (folder, error))
    if not isinstance(manifest, dict) or "command" not in manifest:
        raise UsageError("'%s' is not a swimcont output folder: manifest.json names no command" % folder)
    return manifest


def model_description(manifest):
    return manifest.get("model") or {}


def state_names_of(manifest, fallback):
    names = model_description(manifest).get("state_names")
    return list(names) if names else list(fallback)


class Body:
    """The swimmer's links as the model describes them (the manifest's model.body, written from
    the plugin's body geometry, docs/plugin-guide.md): lengths, head first, and each link's
    absolute angle pose * theta + sum of coefficient * state; the pose (x, y) is the centre of
    the reference link."""

    def __init__(self, links, reference, state_names):
        self.lengths = np.array([float(link["length"]) for link in links])
        self.pose = np.array([float(link.get("pose", 1.0)) for link in links])
        # Angle coefficients as a (links x states) matrix over the trajectory's state columns.
        self.coefficients = np.zeros((len(links), len(state_names)))
        for i, link in enumerate(links):
            for name, coefficient in (link.get("angle") or {}).items():
                if name not in state_names:
                    raise DataError("manifest.json", None, "model.body.links[%d].angle names the state '%s', "
                                    "which the trajectory lacks" % (i, name))
                self.coefficients[i, state_names.index(name)] += float(coefficient)
        self.reference = int(reference)
        if not 0 <= self.reference < len(links):
            raise DataError("manifest.json", None, "model.body.reference_link %d is not a link (0 to %d)"
                            % (self.reference, len(links) - 1))

    def total_length(self):
        return float(self.lengths.sum())


def swimmer_body(manifest, state_names):
    """The Body of the run's model, or None when the manifest describes none (an old manifest,
    or a model that is no swimmer): then there are no sketches."""
    body = model_description(manifest).get("body")
    if not isinstance(body, dict) or not body.get("links"):
        return None
    return Body(body["links"], body.get("reference_link", 0), list(state_names))


# --- Names as the paper writes them -------------------------------------------------------------

GREEK = {"omega": r"\omega", "psi": r"\psi", "gamma": r"\gamma", "phi": r"\phi", "theta": r"\theta",
         "alpha": r"\alpha", "beta": r"\beta", "kappa": r"\kappa", "lambda": r"\lambda", "mu": r"\mu"}


def symbol(name):
    """phi_1 -> $\\phi_1$, A_2 -> $A_2$, omega -> $\\omega$, other names unchanged."""
    base, _, index = name.partition("_")
    if base in GREEK or (len(base) == 1 and base.isalpha()):
        core = GREEK.get(base, base)
        return "$%s_{%s}$" % (core, index) if index else "$%s$" % core
    return name


PARAMETER_MEANING = {"omega": "actuation frequency", "psi": "phase lag", "drag_ratio": "drag ratio $c_n/c_t$"}
PARAMETER_PREFIX_MEANING = {"A": "torque amplitude", "k": "joint stiffness", "gamma": "torque phase"}


def parameter_label(name, swimmer=True):
    if name == "drag_ratio":
        return PARAMETER_MEANING[name]
    if name == "omega" and not swimmer:
        return r"forcing frequency $\omega$"
    meaning = PARAMETER_MEANING.get(name) or PARAMETER_PREFIX_MEANING.get(name.partition("_")[0])
    return "%s %s" % (meaning, symbol(name)) if meaning else symbol(name)


OBSERVABLE_LABEL = {
    "max_multiplier": r"largest Floquet multiplier $\max\,|\lambda_i|$",
    "d": r"displacement per cycle $d$ (link lengths)",
    "V_bar": r"mean speed $\bar V = d/T$",
    "theta_bar": r"mean heading $\bar\theta$ (rad)",
    "delta_theta": r"net rotation per cycle $\Delta\theta$ (rad)",
    "kappa": r"net curvature $\bar\kappa = \Delta\theta/d$",
    "period": r"period $T$",
    "norm": r"norm of the orbit $\|z\|$",
    "phase_difference": r"phase difference $\Delta\psi$ (rad)",
    "mean_input_power": r"mean input power $\overline{\tau\cdot\dot\phi}$",
    "newton_iterations": "Newton iterations",
    "step": "step size ds",
}


def observable_label(name):
    if name in OBSERVABLE_LABEL:
        return OBSERVABLE_LABEL[name]
    for prefix, meaning in (("mean_", "mean"), ("amplitude_", "amplitude of")):
        if name.startswith(prefix):
            state = name[len(prefix):]
            s = symbol(state)
            if state.startswith("phi_"):
                if prefix == "mean_":
                    return r"mean joint angle $\bar\phi_{%s}$ (rad)" % state[4:]
                return r"amplitude $\alpha_{%s}$ of $\phi_{%s}$ (rad)" % (state[4:], state[4:])
            return "%s %s" % (meaning, s)
    return symbol(name)


def state_label(name):
    if name.startswith("phi_"):
        return r"joint angle $\phi_{%s}$ (rad)" % name[4:]
    return symbol(name)


# --- Saving -------------------------------------------------------------------------------------

class FigureWriter:
    def __init__(self, folder, formats, quiet):
        self.folder, self.formats, self.quiet = folder, formats, quiet
        self.written = []
        os.makedirs(folder, exist_ok=True)

    def _commit(self, temporary, final):
        os.replace(temporary, final)
        self.written.append(final)
        if not self.quiet:
            print(final, flush=True)

    def save(self, figure, name):
        for fmt in self.formats:
            final = os.path.join(self.folder, "%s.%s" % (name, fmt))
            temporary = os.path.join(self.folder, ".%s.%s.tmp" % (name, fmt))
            figure.savefig(temporary, format=fmt, dpi=150, bbox_inches="tight")
            self._commit(temporary, final)
        plt.close(figure)

    def save_animation(self, anim, name, fps):
        final = os.path.join(self.folder, name + ".gif")
        temporary = os.path.join(self.folder, ".%s.tmp.gif" % name)
        anim.save(temporary, writer=animation.PillowWriter(fps=fps))
        self._commit(temporary, final)


def panel_letter(ax, index):
    """(a), (b), ... above the panel's top right corner, clear of the data."""
    ax.text(1.0, 1.015, "(%s)" % "abcdefghijklmnopqrstuvwxyz"[index % 26], transform=ax.transAxes,
            ha="right", va="bottom", fontsize=10, fontweight="bold")  # right: the axis offset text is left


# --- The swimmer's shape ------------------------------------------------------------------------

def swimmer_points(z, x, y, theta, body):
    """Joint and tip positions, head tip first: link i at its absolute angle, axis pointing
    towards the head, joined end to end, the reference link's centre at the pose (x, y)."""
    n, r, length = len(body.lengths), body.reference, body.lengths
    angle = body.pose * theta + body.coefficients @ np.asarray(z, dtype=float)
    axis = np.stack([np.cos(angle), np.sin(angle)], axis=1)
    centre = np.zeros((n, 2))
    centre[r] = (x, y)
    for i in range(r + 1, n):
        centre[i] = centre[i - 1] - 0.5 * (length[i - 1] * axis[i - 1] + length[i] * axis[i])
    for i in range(r - 1, -1, -1):
        centre[i] = centre[i + 1] + 0.5 * (length[i + 1] * axis[i + 1] + length[i] * axis[i])
    head_tip = centre[0] + 0.5 * length[0] * axis[0]
    rest = centre - 0.5 * length[:, None] * axis  # tail end of link i = joint i (and the tail tip last)
    return np.vstack([head_tip, rest])


def draw_swimmer(ax, points, colour, linewidth=2.0, alpha=1.0, zorder=3, joints=True):
    ax.plot(points[:, 0], points[:, 1], "-", color=colour, lw=linewidth, alpha=alpha,
            solid_capstyle="round", zorder=zorder)
    if joints and len(points) > 2:
        ax.plot(points[1:-1, 0], points[1:-1, 1], "o", color=colour, ms=linewidth * 1.3, alpha=alpha,
                zorder=zorder + 0.1)
    # The head: a filled dot at the free end of link 1.
    ax.plot(points[0, 0], points[0, 1], "o", color=colour, ms=linewidth * 2.2, alpha=alpha, zorder=zorder + 0.2,
            markeredgecolor="white", markeredgewidth=0.5)


def swimmer_legend_handle(colour="0.2"):
    return Line2D([0], [0], color=colour, lw=2, marker="o", markevery=[0], ms=4.5,
                  label="swimmer (head: large dot, links of length 1)")


# --- simulate -----------------------------------------------------------------------------------

def decimated(indices, limit):
    """At most about limit evenly spaced indices (for huge trajectories)."""
    if len(indices) <= limit:
        return indices
    return indices[:: int(math.ceil(len(indices) / limit))]


def plot_simulate(folder, manifest, writer, options):
    names, columns = read_csv(os.path.join(folder, "trajectory.csv"))
    t = numbers(columns["t"])
    if len(t) < 2:
        raise ValueError("trajectory.csv has fewer than two samples")
    pose_names = [n for n in ("x", "y", "theta") if n in columns]
    states = state_names_of(manifest, [n for n in names if n != "t" and n not in pose_names])
    states = [s for s in states if s in columns]
    z = np.stack([numbers(columns[s]) for s in states], axis=1)
    pose = np.stack([numbers(columns[n]) for n in ("x", "y", "theta")], axis=1) if len(pose_names) == 3 else None

    summary_path = os.path.join(folder, "summary.json")
    summary = read_json(summary_path) if os.path.isfile(summary_path) else {}
    converged = bool(summary.get("converged", False))
    period = summary.get("period")
    if not period:
        omega = (model_description(manifest).get("parameters") or {}).get("omega")
        period = 2 * math.pi / omega if omega else None
    last = np.arange(len(t))
    if period:
        last = np.nonzero(t >= t[-1] - period * (1 + 1e-9))[0]
    last_label = "periodic orbit (last period)" if converged else "last period (not converged)"
    everything = decimated(np.arange(len(t)), 20000)
    title = run_title(folder, manifest)
    swimmer = swimmer_body(manifest, states)

    # Joint angles (and the body angle) against time: the paper's Figs. 2a-b, 10a, 14.
    panels = states if len(states) <= 3 else [None]
    rows = len(panels) + (1 if pose is not None else 0)
    fig, axes = plt.subplots(rows, 1, figsize=(8, 2.3 * rows + 0.6), sharex=True, squeeze=False)
    axes = axes[:, 0]
    for k, s in enumerate(panels):
        ax = axes[k]
        if s is None:
            for i, name in enumerate(states):
                ax.plot(t[everything], z[everything, i], lw=1.0, label=symbol(name))
            ax.axvspan(t[last[0]], t[last[-1]], color=MAROON, alpha=0.08, lw=0, label=last_label)
            ax.set_ylabel("joint angles (rad)" if states[0].startswith("phi_") else "states")
            ax.legend(ncol=min(len(states) + 1, 7), fontsize=8, loc="lower left", bbox_to_anchor=(0.0, 1.0),
                      frameon=False)
        else:
            i = states.index(s)
            ax.plot(t[everything], z[everything, i], color="tab:blue", lw=1.0, label="simulation")
            ax.plot(t[last], z[last, i], color=MAROON, lw=1.8, label=last_label)
            ax.set_ylabel(state_label(s))
            if k == 0:
                ax.legend(fontsize=8, ncol=2, loc="lower left", bbox_to_anchor=(0.0, 1.0), frameon=False)
        panel_letter(ax, k)
        ax.grid(alpha=0.3)
    if pose is not None:
        ax = axes[-1]
        ax.plot(t[everything], pose[everything, 2], color="0.3", lw=1.0)
        ax.plot(t[last], pose[last, 2], color=MAROON, lw=1.8)
        ax.set_ylabel(r"angle $\theta$ of link %d (rad)" % (swimmer.reference + 1) if swimmer
                      else r"body angle $\theta$ (rad)")
        panel_letter(ax, rows - 1)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time $t$")
    fig.suptitle(title, fontsize=10)
    writer.save(fig, "timeseries")

    # Phase portrait phi_1 - phi_2 with shape sketches along the periodic orbit (Fig. 2c, 4b).
    if len(states) >= 2:
        fig, ax = plt.subplots(figsize=(6.4, 5.6))
        ax.plot(z[everything, 0], z[everything, 1], color="tab:blue", lw=0.8, alpha=0.6, label="simulation")
        ax.plot(z[last, 0], z[last, 1], color=MAROON, lw=2.0, label=last_label)
        ax.plot(z[0, 0], z[0, 1], "o", color="tab:blue", ms=5, label="initial state")
        mean = z[last].mean(axis=0)
        ax.plot(mean[0], mean[1], "x", color="black", ms=8, mew=2,
                label=r"mean $(\bar\phi_1, \bar\phi_2)$" if states[0] == "phi_1" else "mean over the last period")
        ax.set_xlabel(state_label(states[0]))
        ax.set_ylabel(state_label(states[1]))
        ax.grid(alpha=0.3)
        handles, labels = ax.get_legend_handles_labels()
        if swimmer is not None and len(last) > 8:
            sketch_shapes_along(ax, z[last], swimmer)
            handles.append(Line2D([0], [0], color="0.15", lw=1.6, marker="o", markevery=[0], ms=4,
                                  label="shape at that point (body link horizontal, head: large dot)"))
        ax.legend(handles=handles, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=2,
                  frameon=False)
        ax.set_title(title, fontsize=10)
        writer.save(fig, "phase_portrait")

    # x-y trajectory of the body link's centre with swimmer sketches along it (Fig. 2d, 4a, 10b).
    if pose is not None and swimmer is not None:
        plot_trajectory(t, z, pose, swimmer, everything, last, last_label, summary, writer, title)
        if options.animation:
            animate_stroke(t, z, pose, swimmer, period, writer, title)


def plot_trajectory(t, z, pose, swimmer, everything, last, last_label, summary, writer, title, count=8):
    fig, ax = plt.subplots(figsize=(7.2, 6.4))
    ax.plot(pose[everything, 0], pose[everything, 1], color="0.55", lw=1.0, label="body link centre")
    ax.plot(pose[last, 0], pose[last, 1], color=MAROON, lw=2.0, label=last_label)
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
    d = summary.get("d")
    if isinstance(d, (int, float)):
        title += "\nlast period: d = %.4g, $\\bar V$ = %.4g" % (d, summary.get("V_bar", math.nan))
    ax.set_title(title, fontsize=10)
    writer.save(fig, "trajectory")


def sketch_shapes_along(ax, orbit, swimmer, count=8):
    """Small swimmer shapes (body frame, body link horizontal) beside points of the orbit."""
    span = max(np.ptp(orbit[:, 0]), np.ptp(orbit[:, 1]), 1e-9)
    scale = 0.06 * span  # sketch size: a fraction of the orbit's extent
    centre = orbit.mean(axis=0)[:2]
    picks = np.linspace(0, len(orbit) - 1, count, endpoint=False).round().astype(int)
    for i in picks:
        p = orbit[i, :2]
        outward = p - centre
        norm = np.hypot(*outward)
        offset = outward / norm * 0.1 * span if norm > 0 else np.zeros(2)
        shape = swimmer_points(orbit[i], 0.0, 0.0, 0.0, swimmer) * scale
        shape -= shape.mean(axis=0)
        where = p + offset
        ax.plot([p[0], where[0]], [p[1], where[1]], ":", color="0.5", lw=0.7, zorder=2)
        ax.plot(p[0], p[1], ".", color="0.15", ms=4, zorder=4)
        draw_swimmer(ax, shape + where, "0.15", linewidth=1.6, zorder=5)
    ax.margins(0.12)


def animate_stroke(t, z, pose, swimmer, period, writer, title):
    import importlib.util
    if importlib.util.find_spec("PIL") is None:  # PillowWriter needs it
        warn("no animation: Python's PIL is missing (sudo apt-get install python3-pil)")
        return
    # The last (up to) two periods, at most 80 frames (a GIF of a few hundred kB).
    window = np.arange(len(t))
    if period:
        window = np.nonzero(t >= t[-1] - 2 * period * (1 + 1e-9))[0]
    frames = decimated(window, 80)
    shapes = [swimmer_points(z[i], *pose[i], swimmer) for i in frames]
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
    ax.set_title(title, fontsize=8)
    trail, = ax.plot([], [], color=MAROON, lw=1.2)
    body, = ax.plot([], [], "-", color="0.15", lw=3, solid_capstyle="round")
    joints, = ax.plot([], [], "o", color="0.15", ms=4)
    head, = ax.plot([], [], "o", color="0.15", ms=7, markeredgecolor="white")
    clock = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize=8)

    def update(k):
        s = shapes[k]
        trail.set_data(pose[frames[0]:frames[k] + 1, 0], pose[frames[0]:frames[k] + 1, 1])
        body.set_data(s[:, 0], s[:, 1])
        joints.set_data(s[1:-1, 0], s[1:-1, 1])
        head.set_data([s[0, 0]], [s[0, 1]])
        clock.set_text("t = %.2f" % t[frames[k]])
        return trail, body, joints, head, clock

    anim = animation.FuncAnimation(fig, update, frames=len(frames), blit=True)
    writer.save_animation(anim, "stroke", fps=20)
    plt.close(fig)


def run_title(folder, manifest):
    model = model_description(manifest)
    name = model.get("plugin", "model")
    body = model.get("body")
    links = len(body.get("links") or []) if isinstance(body, dict) else 0
    what = "%s (N = %d)" % (name, links) if links else name
    return "%s: %s, swimcont %s" % (os.path.basename(os.path.normpath(folder)), what, manifest["command"])


# --- continue -----------------------------------------------------------------------------------

class Branches:
    """branches.csv by branch, and the manifest's branch tree."""

    def __init__(self, folder, manifest):
        names, columns = read_csv(os.path.join(folder, "branches.csv"))
        for required in ("branch", "point", "label", "type"):
            columns[required]  # a DataError naming the header when absent
        self.names = names
        config = (manifest.get("resolved_config") or manifest.get("config") or {}).get("continue") or {}
        parameter = config.get("parameter")
        if parameter not in columns:
            # branches.csv: branch, point, label, type, <free parameter>, norm, ...
            parameter = names[4] if len(names) > 4 else None
        if parameter is None:
            raise ValueError("branches.csv names no free parameter")
        self.parameter = parameter
        self.swimmer = isinstance(model_description(manifest).get("body"), dict)
        self.scale = config.get("scale", "linear")
        self.columns = {}
        for n in names:
            self.columns[n] = columns[n] if n in ("type", "formulation") else numbers(columns[n])
        self.branch_ids = sorted({int(b) for b in self.columns["branch"] if not math.isnan(b)})
        info = {b.get("id"): b for b in manifest.get("branches") or []}
        self.info = {b: info.get(b, {"id": b}) for b in self.branch_ids}
        self.colours = {}
        children = iter(CHILD_COLOURS * 10)
        for b in self.branch_ids:
            self.colours[b] = ROOT_COLOUR if self.info[b].get("parent") is None else next(children)

    def rows(self, branch):
        idx = np.nonzero(self.columns["branch"] == branch)[0]
        return idx[np.argsort(self.columns["point"][idx], kind="stable")]

    def legend_groups(self):
        """(colour, label) per colour: the root branches share one."""
        groups = []
        roots = [b for b in self.branch_ids if self.info[b].get("parent") is None]
        if roots:
            forms = sorted({self.formulation(b) for b in roots})
            groups.append((ROOT_COLOUR, "%s %s (%s, from the start point)" % (
                "branch" if len(roots) == 1 else "branches", ", ".join(map(str, roots)), ", ".join(forms))))
        for b in self.branch_ids:
            if b in roots:
                continue
            parent, label = self.info[b].get("parent"), self.info[b].get("parent_label")
            origin = ", from label %s of branch %s" % (label, parent) if label is not None else ""
            groups.append((self.colours[b], "branch %d (%s%s)" % (b, self.formulation(b), origin)))
        return groups

    def formulation(self, branch):
        f = self.info[branch].get("formulation")
        if f:
            return f
        rows = self.rows(branch)
        return self.columns["formulation"][rows[0]] if "formulation" in self.columns and len(rows) else "?"


def stability_runs(stable):
    """Index ranges [a, b] of equal stability; consecutive runs share their boundary point, so
    the curve stays connected (the segment into a new run is drawn in the old run's style)."""
    runs, start = [], 0
    for i in range(1, len(stable) + 1):
        if i == len(stable) or stable[i] != stable[start]:
            runs.append((start, min(i, len(stable) - 1), stable[start]))
            start = i
    return runs


def special_points(folder):
    """label -> point of special_points.json and user_points.json: arrays of objects, each with
    an integer "label" and a string "type" (a point without them is a DataError at its line)."""
    points = []
    for name in ("special_points.json", "user_points.json"):
        path = os.path.join(folder, name)
        if not os.path.isfile(path):
            continue
        data = read_json(path, expect=list)
        with open(path) as f:
            lines = json_array_lines(f.read())
        for k, (p, line) in enumerate(zip(data, lines)):
            if not isinstance(p, dict):
                raise DataError(path, line, "point %d is not an object" % k)
            for key, kind in (("label", int), ("type", str)):
                if key not in p:
                    raise DataError(path, line, "point %d has no \"%s\"" % (k, key))
                if not isinstance(p[key], kind) or isinstance(p[key], bool):
                    raise DataError(path, line, "point %d: \"%s\" is %s, not %s" % (
                        k, key, json.dumps(p[key]), "an integer" if kind is int else "a string"))
            points.append(p)
    return {p["label"]: p for p in points}


def use_log_x(branches, options):
    x = branches.columns[branches.parameter]
    if options.logx is not None:
        wanted = options.logx
    else:
        wanted = branches.scale == "log"
    if wanted and np.nanmin(x) <= 0:
        warn("a logarithmic %s axis needs positive values: using a linear axis" % branches.parameter)
        return False
    return wanted


def plot_continue(folder, manifest, writer, options):
    branches = Branches(folder, manifest)
    states = state_names_of(manifest, [n[len("mean_"):] for n in branches.names if n.startswith("mean_")])
    if options.y:
        ys = options.y
    else:
        ys = [c for c in ("mean_" + states[0] if states else None, "max_multiplier") if c in branches.columns]
    unknown = [y for y in ys if y not in branches.columns or y in ("type", "formulation")]
    if unknown:
        choices = [n for n in branches.names if n not in ("branch", "point", "label", "type", "formulation")]
        raise UsageError("--y: branches.csv has no column %s; choose from: %s" % (
            ", ".join("'%s'" % u for u in unknown), ", ".join(choices)))
    if not ys:
        raise UsageError("--y: nothing to plot; choose columns of branches.csv")
    points = special_points(folder)
    logx = use_log_x(branches, options)
    title = run_title(folder, manifest)

    n = len(ys)
    cols = n if n <= 3 else 2
    rows = int(math.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(5.6 * cols, 4.4 * rows), squeeze=False)
    shown = set()
    for k, y in enumerate(ys):
        shown |= bifurcation_panel(axes[k // cols][k % cols], branches, y, points, logx)
        panel_letter(axes[k // cols][k % cols], k)
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].set_visible(False)

    handles = [Line2D([0], [0], color=c, lw=2, label=l) for c, l in branches.legend_groups()]
    handles += [Line2D([0], [0], color="black", lw=1.5, label="stable"),
                Line2D([0], [0], color="black", lw=1.5, ls="--", label="unstable")]
    for kind, style in SPECIAL_STYLE.items():
        if kind in shown:
            small = kind in SMALL_TYPES
            handles.append(Line2D([0], [0], ls="", marker=style["marker"], ms=style["size"],
                                  color="black", mfc="white" if small or kind == "user" else "black",
                                  label=style["name"] + (" (%s)" % style["abbr"] if style["abbr"] else "")))
    if "max_multiplier" in ys:
        handles.append(Line2D([0], [0], color="black", lw=0.8, ls=":", label=r"$|\lambda| = 1$"))
    fig.legend(handles=handles, loc="lower center", ncol=min(4, len(handles)), fontsize=8, frameon=False,
               bbox_to_anchor=(0.5, 0.0))
    fig.suptitle(title + " (%d branches)" % len(branches.branch_ids), fontsize=10)
    legend_inches = 0.2 * math.ceil(len(handles) / 4) + 0.25
    fig.tight_layout(rect=(0, legend_inches / fig.get_figheight(), 1, 1 - 0.3 / fig.get_figheight()))
    writer.save(fig, "bifurcation-" + "-".join(ys))

    plot_profiles(folder, branches, points, states, writer, title)


def bifurcation_panel(ax, branches, y, points, logx):
    c = branches.columns
    x_all, y_all = c[branches.parameter], c[y]
    if y == "kappa" and "d" in c:
        # kappa = delta_theta / d has poles where d = 0 (docs/theory.md section 7): leave gaps there
        # instead of spikes of 1e12.
        d = np.abs(c["d"])
        y_all = np.where(d > 1e-6 * np.nanmax(d), y_all, np.nan)
    for b in branches.branch_ids:
        idx = branches.rows(b)
        if len(idx) == 0:
            continue
        stable = [bool(s == 1) for s in c["stable"][idx]] if "stable" in c else [True] * len(idx)
        for start, end, is_stable in stability_runs(stable):
            seg = idx[start:end + 1]
            ax.plot(x_all[seg], y_all[seg], color=branches.colours[b], lw=1.6,
                    ls="-" if is_stable else "--", zorder=2)
    if y == "max_multiplier":
        ax.axhline(1.0, color="black", lw=0.8, ls=":", zorder=1)
    # Labelled rows: special and user points where the curve passes them. Points at the same
    # place (the mirror branches of a pitchfork have equal multipliers) share one annotation.
    drawn, notes = set(), {}
    labels = c["label"]
    for i in np.nonzero(labels > 0)[0]:
        label = int(labels[i])
        point = points.get(label, {})
        kind = point.get("type", c["type"][i] if "type" in c else "")
        style = SPECIAL_STYLE.get(kind)
        if style is None or not (np.isfinite(x_all[i]) and np.isfinite(y_all[i])):
            continue  # start and end of a branch
        if kind in SMALL_TYPES and point.get("observable") not in (y, None):
            continue  # an extremum of d belongs on the d panel
        small = kind in SMALL_TYPES
        drawn.add(kind)
        ax.plot(x_all[i], y_all[i], ls="", marker=style["marker"], ms=style["size"], color="black",
                mfc="white" if small or kind == "user" else "black", mew=1.0, zorder=4)
        key = (style["abbr"], float("%.6g" % x_all[i]), float("%.3g" % y_all[i]))
        notes.setdefault(key, (x_all[i], y_all[i], small, []))[3].append(label)
    for (abbr, _, _), (xv, yv, small, group) in notes.items():
        text = ", ".join(map(str, group))
        # Bifurcations labelled above right, zeros and extrema below right, so that the two
        # rarely overlap where an extremum lies near a bifurcation.
        ax.annotate(abbr + " " + text if abbr else text, (xv, yv), xytext=(4, -9) if small else (4, 4),
                    textcoords="offset points", fontsize=6.5 if small else 8, color="0.35" if small else "black",
                    zorder=5)
    if logx:
        ax.set_xscale("log")
    # A quantity that is zero to round-off (the mean of a symmetric orbit) is drawn as the flat
    # line it is, not as noise magnified to 1e-16.
    finite = y_all[np.isfinite(y_all)]
    if len(finite):
        centre, span = 0.5 * (finite.max() + finite.min()), np.ptp(finite)
        if span < 1e-9 * max(1.0, abs(centre)):
            half = max(0.1 * abs(centre), 0.1)
            ax.set_ylim(centre - half, centre + half)
    ax.set_xlabel(parameter_label(branches.parameter, branches.swimmer) + (" (log scale)" if logx else ""))
    ax.set_ylabel(observable_label(y))
    ax.grid(alpha=0.3, which="both" if not logx else "major")
    return drawn


def read_profile(folder, label, period):
    """(t, states, names) of profiles/label_<k>.csv over one whole period: a symmetric
    (half-period) profile is completed by z(t + T/2) = -z(t) (docs/theory.md section 5)."""
    path = os.path.join(folder, "profiles", "label_%d.csv" % label)
    if not os.path.isfile(path):
        return None
    names, columns = read_csv(path)
    states = [n for n in names if n not in ("s", "t")]
    t = numbers(columns["t"])
    z = np.stack([numbers(columns[s]) for s in states], axis=1)
    if period and len(t) > 1 and abs(t[-1] - period / 2) < 1e-6 * period:
        t = np.concatenate([t, t[1:] + period / 2])
        z = np.vstack([z, -z[1:]])
    return t, z, states


def point_caption(branches, row, points):
    """'3 PF, $\\omega$ = 8.769' or '7 min |V_bar|, ...' for a labelled row of branches.csv."""
    c = branches.columns
    label = int(c["label"][row])
    point = points.get(label, {})
    kind = point.get("type", c["type"][row] if "type" in c else "")
    what = SPECIAL_STYLE.get(kind, {}).get("abbr") or kind
    note = point.get("note") or ""
    if kind == "extremum" and note:
        what = note.replace("maximum of", "max").replace("minimum of", "min")
    elif kind == "zero":
        what = "zero of %s" % point.get("observable", "?")
    return label, "%d %s, %s = %.4g" % (label, what, symbol(branches.parameter), c[branches.parameter][row])


# Which labelled orbits the profile grid keeps first when there are too many.
PROFILE_PRIORITY = {"pitchfork": 0, "fold": 0, "period_doubling": 0, "torus": 0, "branch_point": 0, "user": 1,
                    "start": 2, "zero": 3, "extremum": 3, "end": 4}
MAX_PROFILE_PANELS = 30


def plot_profiles(folder, branches, points, states, writer, title):
    c = branches.columns
    rows = [i for i in np.nonzero(c["label"] > 0)[0]]
    loaded = []
    for i in rows:
        period = c["period"][i] if "period" in c else None
        profile = read_profile(folder, int(c["label"][i]), period)
        if profile is not None:
            loaded.append((i, profile))
    if not loaded:
        return
    total = len(loaded)
    if total > MAX_PROFILE_PANELS:
        def priority(item):
            label = int(c["label"][item[0]])
            return PROFILE_PRIORITY.get(points.get(label, {}).get("type", c["type"][item[0]]), 5), label
        keep = sorted(loaded, key=priority)[:MAX_PROFILE_PANELS]
        loaded = sorted(keep, key=lambda item: int(c["label"][item[0]]))
    two_d = len(loaded[0][1][2]) >= 2
    n = len(loaded)
    cols = min(5, int(math.ceil(math.sqrt(n))))
    nrows = int(math.ceil(n / cols))
    fig, axes = plt.subplots(nrows, cols, figsize=(3.0 * cols, 2.7 * nrows), squeeze=False)
    for k, (i, (t, z, names)) in enumerate(loaded):
        ax = axes[k // cols][k % cols]
        b = int(c["branch"][i])
        style = "-" if ("stable" not in c or c["stable"][i] == 1) else "--"
        if two_d:
            ax.plot(z[:, 0], z[:, 1], style, color=branches.colours[b], lw=1.4)
            ax.plot(z[0, 0], z[0, 1], "o", color=branches.colours[b], ms=3)
            m = z[:-1].mean(axis=0) if len(z) > 1 else z[0]
            ax.plot(m[0], m[1], "x", color="black", ms=5)
        else:
            ax.plot(t, z[:, 0], style, color=branches.colours[b], lw=1.4)
        _, caption = point_caption(branches, i, points)
        ax.set_title(caption + " (br. %d)" % b, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
        if k // cols == nrows - 1 or k + cols >= n:
            ax.set_xlabel(symbol(names[0]) if two_d else "$t$", fontsize=8)
        if k % cols == 0:
            ax.set_ylabel(symbol(names[1]) if two_d else symbol(names[0]), fontsize=8)
    for k in range(n, nrows * cols):
        axes[k // cols][k % cols].set_visible(False)
    which = "every labelled point" if total == n else "%d of the %d labelled points (bifurcations and user " \
        "points first)" % (n, total)
    fig.suptitle(title + ": orbit at %s\n(solid stable, dashed unstable; dot: z(0), x: mean)" % which, fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    writer.save(fig, "profiles")

    # The start and user points overlaid (the paper's Fig. 4b: orbits at one omega, several branches).
    chosen = [(i, p) for i, p in loaded
              if points.get(int(c["label"][i]), {}).get("type", c["type"][i]) in ("user", "start")
              and not (c["type"][i] == "start" and branches.info[int(c["branch"][i])].get("parent") is not None)]
    unique, seen = [], set()
    for i, profile in chosen:
        z = profile[1]
        key = (round(float(c[branches.parameter][i]), 12), round(float(z[0, 0]), 9), round(float(z[0, 1]), 9))
        if key not in seen:  # the two root branches start from the same orbit
            seen.add(key)
            unique.append((i, profile))
    if two_d and len(unique) >= 2:
        fig, ax = plt.subplots(figsize=(6.4, 5.6))
        for i, (t, z, names) in unique:
            b = int(c["branch"][i])
            stable = "stable" not in c or c["stable"][i] == 1
            _, caption = point_caption(branches, i, points)
            ax.plot(z[:, 0], z[:, 1], "-" if stable else "--", color=branches.colours[b], lw=1.8,
                    label="label %s, branch %d, %s" % (caption, b, "stable" if stable else "unstable"))
            m = z[:-1].mean(axis=0)
            ax.plot(m[0], m[1], "x", color=branches.colours[b], ms=8, mew=2)
        ax.set_xlabel(state_label(names[0]))
        ax.set_ylabel(state_label(names[1]))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.11), frameon=False,
                  title="x: mean of the orbit", title_fontsize=8)
        ax.set_title(title + "\norbits at the start and user points", fontsize=10)
        writer.save(fig, "orbits")


# --- optimise -----------------------------------------------------------------------------------

def plot_optimise(folder, manifest, writer, options):
    names, columns = read_csv(os.path.join(folder, "iterations.csv"))
    summary_path = os.path.join(folder, "summary.json")
    summary = read_json(summary_path) if os.path.isfile(summary_path) else {}
    objective = (summary.get("objective") or {}).get("measure")
    if objective is None:
        config = (manifest.get("resolved_config") or manifest.get("config") or {}).get("optimise") or {}
        objective = config.get("objective")
    if objective not in columns:
        raise UsageError("'%s': iterations.csv has no column for the objective '%s'" % (folder, objective))
    bounds = summary.get("bounds") or {}
    first_metric = names.index(objective)
    variables = names[2:first_metric]
    swimmer = isinstance(model_description(manifest).get("body"), dict)
    it = numbers(columns["iteration"])
    title = run_title(folder, manifest)
    if len(it) == 0:
        raise UsageError("'%s': iterations.csv has no iteration (the run stopped before the first)" % folder)

    two = len(variables) == 2
    fig, axes = plt.subplots(1, 4 if two else 3, figsize=(16 if two else 12.5, 3.9))
    value = numbers(columns[objective])
    axes[0].plot(it, value, "o-", color="C0", ms=3)
    axes[0].set_xlabel("Ipopt iteration")
    axes[0].set_ylabel(observable_label(objective))
    axes[0].set_title("objective", fontsize=10)
    for k, name in enumerate(variables):
        x = numbers(columns[name])
        low, high = (bounds.get(name) or [None, None])[:2]
        if low is not None and high is not None and high > low:
            axes[1].plot(it, (x - low) / (high - low), "o-", ms=3, color="C%d" % (k + 1),
                         label="%s in [%.4g, %.4g]" % (parameter_label(name, swimmer), low, high))
        else:
            axes[1].plot(it, x, "o-", ms=3, color="C%d" % (k + 1), label=parameter_label(name, swimmer))
    axes[1].set_xlabel("Ipopt iteration")
    axes[1].set_ylabel("variable, scaled to its bounds")
    axes[1].set_ylim(-0.05, 1.05)
    axes[1].legend(fontsize=8)
    axes[1].set_title("variables", fontsize=10)
    inf_du = numbers(columns["dual_infeasibility"])
    positive = inf_du > 0
    axes[2].semilogy(it[positive], inf_du[positive], "o-", ms=3, color="C3", label="dual (optimality)")
    if "primal_infeasibility" in columns and len(names) > first_metric + 4:
        inf_pr = numbers(columns["primal_infeasibility"])
        if np.any(inf_pr > 0):
            axes[2].semilogy(it[inf_pr > 0], inf_pr[inf_pr > 0], "s-", ms=3, color="C4", label="primal (constraints)")
    axes[2].set_xlabel("Ipopt iteration")
    axes[2].set_ylabel("infeasibility (Ipopt, scaled)")
    axes[2].legend(fontsize=8)
    axes[2].set_title("convergence", fontsize=10)
    if two:
        a, b = variables
        xa, xb = numbers(columns[a]), numbers(columns[b])
        ax = axes[3]
        ax.plot(xa, xb, "o-", ms=3, color="0.3")
        ax.plot(xa[0], xb[0], "s", color="C2", ms=8, label="start")
        ax.plot(xa[-1], xb[-1], "*", color="C3", ms=14, label="last iterate")
        if a in bounds and b in bounds:
            (la, ha), (lb, hb) = bounds[a][:2], bounds[b][:2]
            ax.add_patch(plt.Rectangle((la, lb), ha - la, hb - lb, fill=False, ls=":", color="0.5"))
        ax.set_xlabel(parameter_label(a, swimmer))
        ax.set_ylabel(parameter_label(b, swimmer))
        ax.legend(fontsize=8)
        ax.set_title("path of the iterates (dotted: bounds)", fontsize=10)
    for k, ax in enumerate(axes):
        ax.grid(alpha=0.3, which="both")
        panel_letter(ax, k)
    status = summary.get("status", manifest.get("status", "?"))
    fig.suptitle("%s: %s %s%s, %s" % (title, (summary.get("objective") or {}).get("goal", "optimise"),
                                    "|%s|" % objective if (summary.get("objective") or {}).get("absolute") else objective,
                                    "", status), fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    writer.save(fig, "optimisation")

    profile = read_profile(folder, 1, summary.get("period"))
    if profile is None:
        return
    t, z, states = profile
    two_d = len(states) >= 2
    fig, axes = plt.subplots(1, 2 if two_d else 1, figsize=(11 if two_d else 6, 4), squeeze=False)
    ax = axes[0][0]
    for k, name in enumerate(states):
        ax.plot(t, z[:, k], color="C%d" % k, label=state_label(name))
    ax.set_xlabel("$t$")
    ax.set_ylabel("joint angles" if swimmer else "state")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    if two_d:
        ax = axes[0][1]
        ax.plot(z[:, 0], z[:, 1], "-", color="C0" if summary.get("stable", True) else "C3")
        ax.plot(z[0, 0], z[0, 1], "o", color="black", ms=4)
        ax.set_xlabel(state_label(states[0]))
        ax.set_ylabel(state_label(states[1]))
        ax.grid(alpha=0.3)
    chosen = ", ".join("%s = %.6g" % (symbol(n), v) for n, v in (summary.get("variables") or {}).items())
    fig.suptitle("%s: the optimal orbit (%s; %s = %.6g, %s)" % (
        title, chosen, symbol(objective), (summary.get("objective") or {}).get("value", float("nan")),
        "stable" if summary.get("stable") else "unstable"), fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.92))
    writer.save(fig, "optimum")


# --- main ---------------------------------------------------------------------------------------

def parse_arguments(argv):
    parser = argparse.ArgumentParser(prog="swimcont plot", description=__doc__.split("\n")[0])
    parser.add_argument("folder", help="output folder of a swimcont run")
    parser.add_argument("--output", help="folder for the figures (default FOLDER/figures)")
    parser.add_argument("--format", default="png,svg", help="comma-separated: png, svg, pdf (default png,svg)")
    parser.add_argument("--y", default="", help="continue: comma-separated columns of branches.csv for the "
                        "y axes (default mean_<first state>,max_multiplier)")
    scale = parser.add_mutually_exclusive_group()
    scale.add_argument("--logx", dest="logx", action="store_const", const=True, default=None,
                       help="logarithmic parameter axis")
    scale.add_argument("--linx", dest="logx", action="store_const", const=False, help="linear parameter axis")
    parser.add_argument("--no-animation", dest="animation", action="store_false", help="no stroke.gif")
    parser.add_argument("--quiet", action="store_true", help="print warnings and errors only")
    options = parser.parse_args(argv)
    options.formats = [f.strip().lower() for f in options.format.split(",") if f.strip()]
    bad = [f for f in options.formats if f not in ("png", "svg", "pdf")]
    if bad or not options.formats:
        parser.error("--format: choose from png, svg, pdf (got '%s')" % options.format)
    options.y = [y.strip() for y in options.y.split(",") if y.strip()]
    return options


def main(argv):
    options = parse_arguments(argv)
    try:
        manifest = manifest_of(options.folder)
        command = manifest["command"]
        plotters = {"simulate": (plot_simulate, "trajectory.csv"), "continue": (plot_continue, "branches.csv"),
                    "optimise": (plot_optimise, "iterations.csv")}
        if command not in plotters:
            raise UsageError("'%s' was written by `swimcont %s`, which swimcont plot does not draw (it draws "
                             "simulate, continue and optimise folders)" % (options.folder, command))
        plotter, data = plotters[command]
        if not os.path.isfile(os.path.join(options.folder, data)):
            raise UsageError("'%s' has no %s (the %s run wrote no results; its manifest status is '%s')" % (
                options.folder, data, command, manifest.get("status", "unknown")))
        status = manifest.get("status")
        if status not in (None, "completed"):
            warn("the run's status is '%s': plotting what it saved" % status)
        output = options.output or os.path.join(options.folder, "figures")
        writer = FigureWriter(output, options.formats, options.quiet)
        plotter(options.folder, manifest, writer, options)
    except UsageError as error:
        fail(str(error), EXIT_USAGE)
    except DataError as error:
        fail(str(error))
    except (OSError, ValueError, KeyError, IndexError, TypeError, AttributeError) as error:
        fail("cannot plot '%s': %s: %s" % (options.folder, type(error).__name__, error))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
