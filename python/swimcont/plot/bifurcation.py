"""Figures of a bifurcation diagram (a Diagram from swimcont.continuation or swimcont.read of a
continue folder): the diagram panels (stable solid, unstable dashed, special points marked and
labelled), the orbit at every labelled point, the orbits at the start and user points overlaid,
and pitchfork curves in two parameters."""
import math

import numpy as np

import matplotlib.pyplot as plt
from matplotlib.lines import Line2D

from ..results import Diagram, Profile
from ._style import (CHILD_COLOURS, ROOT_COLOUR, SMALL_TYPES, SPECIAL_STYLE, log_axes, model_of, observable_label,
                     panel_letter, parameter_label, state_label, symbol, title_of)


class Branches:
    """A Diagram's branches as one column table (branches.csv's columns), its branch tree and colours."""

    def __init__(self, diagram):
        if not isinstance(diagram, Diagram):
            raise TypeError(f"takes a swimcont.Diagram, not {type(diagram).__name__}")
        table = diagram.branch_table()
        self.parameter = diagram.parameter
        self.names = [n for n in table.columns if n != "parameter"]
        self.columns = {k: np.asarray(table[k]) for k in table.columns}
        self.columns["stable"] = self.columns["stable"].astype(float)
        self.branch_ids = [b.id for b in diagram.branches]
        self.info = {b.id: {"parent": None if b.parent < 0 else b.parent,
                            "parent_label": None if b.parent_label < 0 else b.parent_label,
                            "formulation": b.formulation} for b in diagram.branches}
        _, _, self.swimmer = model_of(diagram)
        self.scale = diagram.run.config("continue").get("scale") if diagram.run is not None else None
        children = iter(CHILD_COLOURS * 10)
        self.colours = {b: ROOT_COLOUR if self.info[b]["parent"] is None else next(children) for b in self.branch_ids}
        self.points = {p.label: {"type": p.type.value, "observable": p.observable or None, "note": p.note}
                       for p in diagram.special_points}

    def rows(self, branch):
        idx = np.nonzero(self.columns["branch"] == branch)[0]
        return idx[np.argsort(self.columns["point"][idx], kind="stable")]

    def legend_groups(self):
        """(colour, label) per colour: the root branches share one."""
        groups = []
        roots = [b for b in self.branch_ids if self.info[b]["parent"] is None]
        if roots:
            forms = sorted({self.formulation(b) for b in roots})
            groups.append((ROOT_COLOUR, "%s %s (%s, from the start point)" % (
                "branch" if len(roots) == 1 else "branches", ", ".join(map(str, roots)), ", ".join(forms))))
        for b in self.branch_ids:
            if b in roots:
                continue
            parent, label = self.info[b]["parent"], self.info[b]["parent_label"]
            origin = ", from label %s of branch %s" % (label, parent) if label is not None else ""
            groups.append((self.colours[b], "branch %d (%s%s)" % (b, self.formulation(b), origin)))
        return groups

    def formulation(self, branch):
        return self.info[branch].get("formulation") or "?"

    def kind(self, row):
        """The type of a labelled row: its special point's, else the table's (start, end)."""
        label = int(self.columns["label"][row])
        return self.points.get(label, {}).get("type", self.columns["type"][row])


def stability_runs(stable):
    """Index ranges [a, b] of equal stability; consecutive runs share their boundary point, so
    the curve stays connected (the segment into a new run is drawn in the old run's style)."""
    runs, start = [], 0
    for i in range(1, len(stable) + 1):
        if i == len(stable) or stable[i] != stable[start]:
            runs.append((start, min(i, len(stable) - 1), stable[start]))
            start = i
    return runs


def default_y(diagram):
    """The panels `swimcont plot` draws by default: mean_<first state> and max_multiplier."""
    branches = Branches(diagram)
    states = _state_names(diagram, branches)
    return [c for c in ("mean_" + states[0] if states else None, "max_multiplier") if c in branches.columns]


def _state_names(diagram, branches):
    if diagram.run is not None and diagram.run.state_names:
        return diagram.run.state_names
    if diagram.model is not None:
        return diagram.model.state_names
    return [n[len("mean_"):] for n in branches.names if n.startswith("mean_")]


def use_log_x(branches, logx):
    """logx if given, else the run's scale (a read diagram), else a positive range over 50x."""
    x = branches.columns[branches.parameter]
    if logx is None:
        if branches.scale is not None:
            logx = branches.scale == "log"
        else:
            logx = bool(len(x)) and np.nanmin(x) > 0 and np.nanmax(x) / np.nanmin(x) > 50
    return bool(logx) and bool(len(x)) and np.nanmin(x) > 0


def diagram(d, y="V_bar", *, logx=None, ax=None):
    """The bifurcation diagram: the free parameter against `y` (a column of the branches: a
    measure, "norm", "max_multiplier"), one panel per name when `y` is a list; the legend names
    the branches, the stability and the special point types shown. ValueError for an unknown column."""
    branches = Branches(d)
    ys = [y] if isinstance(y, str) else list(y)
    unknown = [n for n in ys if n not in branches.columns or n in ("type", "formulation", "branch", "parameter")]
    if unknown:
        from .. import _swimcont
        choices = [n for n in branches.names if n not in ("branch", "point", "label", "type", "formulation")]
        raise ValueError("no column %s%s; choose from: %s" % (
            ", ".join("'%s'" % u for u in unknown), _swimcont.did_you_mean(unknown[0], choices), ", ".join(choices)))
    if not ys:
        raise ValueError("nothing to plot: name columns of the branches")
    logx = use_log_x(branches, logx)
    if ax is not None:
        fig, axes = ax.figure, [ax]
        ys = ys[:1]
        cols = rows = 1
    else:
        n = len(ys)
        cols = n if n <= 3 else 2
        rows = int(math.ceil(n / cols))
        fig, grid = plt.subplots(rows, cols, figsize=(5.6 * cols, 4.4 * rows), squeeze=False)
        axes = [grid[k // cols][k % cols] for k in range(rows * cols)]
    shown = set()
    for k, name in enumerate(ys):
        shown |= bifurcation_panel(axes[k], branches, name, logx)
        if len(ys) > 1:
            panel_letter(axes[k], k)
    for k in range(len(ys), len(axes)):
        axes[k].set_visible(False)
    if ax is not None:
        return fig
    handles = [Line2D([0], [0], color=c, lw=2, label=label) for c, label in branches.legend_groups()]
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
    fig.suptitle(title_of(d, "continue") + " (%d branches)" % len(branches.branch_ids), fontsize=10)
    legend_inches = 0.2 * math.ceil(len(handles) / 4) + 0.25
    fig.tight_layout(rect=(0, legend_inches / fig.get_figheight(), 1, 1 - 0.3 / fig.get_figheight()))
    return fig


def bifurcation_panel(ax, branches, y, logx):
    """One panel of the diagram; returns the special point types drawn."""
    c = branches.columns
    x_all, y_all = c[branches.parameter], np.asarray(c[y], dtype=float)
    if y == "kappa" and "d" in c:
        # kappa = delta_theta / d has poles where d = 0 (docs/theory.md section 7): leave gaps there
        # instead of spikes of 1e12.
        d = np.abs(c["d"])
        y_all = np.where(d > 1e-6 * np.nanmax(d), y_all, np.nan)
    for b in branches.branch_ids:
        idx = branches.rows(b)
        if len(idx) == 0:
            continue
        stable = [bool(s == 1) for s in c["stable"][idx]]
        for start, end, is_stable in stability_runs(stable):
            seg = idx[start:end + 1]
            ax.plot(x_all[seg], y_all[seg], color=branches.colours[b], lw=1.6, ls="-" if is_stable else "--", zorder=2)
    if y == "max_multiplier":
        ax.axhline(1.0, color="black", lw=0.8, ls=":", zorder=1)
    # Labelled rows: special and user points where the curve passes them. Points at the same
    # place (the mirror branches of a pitchfork have equal multipliers) share one annotation.
    drawn, notes = set(), {}
    labels = c["label"]
    for i in np.nonzero(labels > 0)[0]:
        label = int(labels[i])
        kind = branches.kind(i)
        style = SPECIAL_STYLE.get(kind)
        if style is None or not (np.isfinite(x_all[i]) and np.isfinite(y_all[i])):
            continue  # start and end of a branch
        if kind in SMALL_TYPES and branches.points.get(label, {}).get("observable") not in (y, None):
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


def labelled_orbits(d):
    """{label: Profile}: a read diagram's profiles, or a live one's special points' orbits."""
    if d.profiles:
        return dict(d.profiles)
    return {p.label: Profile.of_orbit(p.orbit, p.label) for p in d.special_points if p.orbit is not None}


def _caption(branches, row):
    """'3 PF, $\\omega$ = 8.769' or '7 min |V_bar|, ...' for a labelled row."""
    c = branches.columns
    label = int(c["label"][row])
    point = branches.points.get(label, {})
    kind = branches.kind(row)
    what = SPECIAL_STYLE.get(kind, {}).get("abbr") or kind
    note = point.get("note") or ""
    if kind == "extremum" and note:
        what = note.replace("maximum of", "max").replace("minimum of", "min")
    elif kind == "zero":
        what = "zero of %s" % point.get("observable", "?")
    return "%d %s, %s = %.4g" % (label, what, symbol(branches.parameter), c[branches.parameter][row])


# Which labelled orbits the profile grid keeps first when there are too many.
PROFILE_PRIORITY = {"pitchfork": 0, "fold": 0, "period_doubling": 0, "torus": 0, "branch_point": 0, "user": 1,
                    "start": 2, "zero": 3, "extremum": 3, "end": 4}
MAX_PROFILE_PANELS = 30


def _loaded_profiles(d, branches):
    orbits = labelled_orbits(d)
    c = branches.columns
    loaded = []
    for i in np.nonzero(c["label"] > 0)[0]:
        label = int(c["label"][i])
        if label in orbits:
            loaded.append((i, orbits[label]))
    return loaded


def profiles(d):
    """The orbit at every labelled point (up to 30: bifurcations and user points first), one panel
    each: the first two states against each other (solid stable, dashed unstable). None when the
    diagram has no labelled orbit."""
    branches = Branches(d)
    c = branches.columns
    loaded = _loaded_profiles(d, branches)
    if not loaded:
        return None
    total = len(loaded)
    if total > MAX_PROFILE_PANELS:
        def priority(item):
            return PROFILE_PRIORITY.get(branches.kind(item[0]), 5), int(c["label"][item[0]])
        loaded = sorted(sorted(loaded, key=priority)[:MAX_PROFILE_PANELS], key=lambda item: int(c["label"][item[0]]))
    names = loaded[0][1].state_names
    two_d = len(names) >= 2
    n = len(loaded)
    cols = min(5, int(math.ceil(math.sqrt(n))))
    nrows = int(math.ceil(n / cols))
    fig, axes = plt.subplots(nrows, cols, figsize=(3.0 * cols, 2.7 * nrows), squeeze=False)
    for k, (i, profile) in enumerate(loaded):
        t, z = profile.whole_period()
        ax = axes[k // cols][k % cols]
        b = int(c["branch"][i])
        style = "-" if c["stable"][i] == 1 else "--"
        if two_d:
            ax.plot(z[:, 0], z[:, 1], style, color=branches.colours[b], lw=1.4)
            ax.plot(z[0, 0], z[0, 1], "o", color=branches.colours[b], ms=3)
            m = z[:-1].mean(axis=0) if len(z) > 1 else z[0]
            ax.plot(m[0], m[1], "x", color="black", ms=5)
        else:
            ax.plot(t, z[:, 0], style, color=branches.colours[b], lw=1.4)
        ax.set_title(_caption(branches, i) + " (br. %d)" % b, fontsize=8)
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
    fig.suptitle(title_of(d, "continue") + ": orbit at %s\n(solid stable, dashed unstable; dot: z(0), x: mean)"
                 % which, fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return fig


def orbits(d):
    """The orbits at the start and user points overlaid (the paper's Fig. 4b: orbits at one omega
    on several branches), or None when there are fewer than two or one state only."""
    branches = Branches(d)
    c = branches.columns
    chosen = [(i, p) for i, p in _loaded_profiles(d, branches)
              if branches.kind(i) in ("user", "start")
              and not (c["type"][i] == "start" and branches.info[int(c["branch"][i])]["parent"] is not None)]
    unique, seen = [], set()
    for i, profile in chosen:
        _, z = profile.whole_period()
        if z.shape[1] < 2:
            return None
        key = (round(float(c[branches.parameter][i]), 12), round(float(z[0, 0]), 9), round(float(z[0, 1]), 9))
        if key not in seen:  # the two root branches start from the same orbit
            seen.add(key)
            unique.append((i, profile))
    if len(unique) < 2:
        return None
    fig, ax = plt.subplots(figsize=(6.4, 5.6))
    for i, profile in unique:
        _, z = profile.whole_period()
        b = int(c["branch"][i])
        stable = c["stable"][i] == 1
        ax.plot(z[:, 0], z[:, 1], "-" if stable else "--", color=branches.colours[b], lw=1.8,
                label="label %s, branch %d, %s" % (_caption(branches, i), b, "stable" if stable else "unstable"))
        m = z[:-1].mean(axis=0)
        ax.plot(m[0], m[1], "x", color=branches.colours[b], ms=8, mew=2)
    names = unique[0][1].state_names
    ax.set_xlabel(state_label(names[0]))
    ax.set_ylabel(state_label(names[1]))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.11), frameon=False,
              title="x: mean of the orbit", title_fontsize=8)
    ax.set_title(title_of(d, "continue") + "\norbits at the start and user points", fontsize=10)
    return fig


def pitchfork_curves(curves, *, ax=None, logx=False, logy=False):
    """Pitchfork curves (Diagram.curves, or follow_pitchfork results) in their two parameters."""
    curves = curves.curves if isinstance(curves, Diagram) else list(curves)
    if ax is None:
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
    else:
        fig = ax.figure
    for c in curves:
        ax.plot(c.first, c.second, color="tab:red", lw=1.4)
    if curves:
        ax.set_xlabel(parameter_label(curves[0].first_name))
        ax.set_ylabel(parameter_label(curves[0].second_name))
    log_axes(ax, logx, logy)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig
