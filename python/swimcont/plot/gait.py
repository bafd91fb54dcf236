"""Figures of a gait optimisation (a GaitOptimum from swimcont.optimise or swimcont.read of an
optimise folder): the history of the Ipopt iterates, and the optimal orbit."""
import numpy as np

import matplotlib.pyplot as plt

from ..results import GaitOptimum, Profile
from ._style import model_of, observable_label, panel_letter, parameter_label, state_label, symbol, title_of


def _objective(opt):
    summary = opt.run.summary if opt.run is not None else {}
    objective = summary.get("objective") or {}
    name = objective.get("measure")
    if name is None and opt.run is not None:
        name = opt.run.config("optimise").get("objective")
    return name, objective


def optimisation(opt):
    """The objective, the variables (scaled to their bounds) and Ipopt's infeasibilities by
    iteration, and for two variables the path of the iterates within the bounds. ValueError
    when the history is empty or lacks the objective."""
    if not isinstance(opt, GaitOptimum):
        raise TypeError(f"takes a swimcont.GaitOptimum, not {type(opt).__name__}")
    h = opt.history
    objective, about = _objective(opt)
    if objective is None:
        objective = next((n for n in h.columns[2:] if n not in opt.variables), None)
    if objective not in h:
        raise ValueError("the optimisation history has no column for the objective '%s'" % objective)
    names = h.columns
    if len(h) == 0:
        raise ValueError("the optimisation history has no iteration (the run stopped before the first)")
    summary = opt.run.summary if opt.run is not None else {}
    bounds = summary.get("bounds") or {}
    first_metric = names.index(objective)
    variables = names[2:first_metric]
    _, _, swimmer = model_of(opt)
    it = np.asarray(h["iteration"], dtype=float)
    two = len(variables) == 2
    fig, axes = plt.subplots(1, 4 if two else 3, figsize=(16 if two else 12.5, 3.9))
    axes[0].plot(it, h[objective], "o-", color="C0", ms=3)
    axes[0].set_xlabel("Ipopt iteration")
    axes[0].set_ylabel(observable_label(objective))
    axes[0].set_title("objective", fontsize=10)
    for k, name in enumerate(variables):
        x = np.asarray(h[name], dtype=float)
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
    inf_du = np.asarray(h["dual_infeasibility"], dtype=float)
    positive = inf_du > 0
    axes[2].semilogy(it[positive], inf_du[positive], "o-", ms=3, color="C3", label="dual (optimality)")
    if "primal_infeasibility" in h and len(names) > first_metric + 4:
        inf_pr = np.asarray(h["primal_infeasibility"], dtype=float)
        if np.any(inf_pr > 0):
            axes[2].semilogy(it[inf_pr > 0], inf_pr[inf_pr > 0], "s-", ms=3, color="C4", label="primal (constraints)")
    axes[2].set_xlabel("Ipopt iteration")
    axes[2].set_ylabel("infeasibility (Ipopt, scaled)")
    axes[2].legend(fontsize=8)
    axes[2].set_title("convergence", fontsize=10)
    if two:
        a, b = variables
        xa, xb = np.asarray(h[a], dtype=float), np.asarray(h[b], dtype=float)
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
    status = summary.get("status") or (opt.termination.value if opt.termination is not None else "?")
    fig.suptitle("%s: %s %s, %s" % (title_of(opt, "optimise"), about.get("goal", "optimise"),
                                   "|%s|" % objective if about.get("absolute") else objective, status), fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    return fig


def optimum(opt):
    """The optimal orbit: the states over one period and the phase portrait; None without an orbit."""
    if not isinstance(opt, GaitOptimum):
        raise TypeError(f"takes a swimcont.GaitOptimum, not {type(opt).__name__}")
    profile = opt.profile or (Profile.of_orbit(opt.orbit, 1) if opt.orbit is not None else None)
    if profile is None:
        return None
    t, z = profile.whole_period()
    states = profile.state_names
    objective, about = _objective(opt)
    _, _, swimmer = model_of(opt)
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
        ax.plot(z[:, 0], z[:, 1], "-", color="C0" if opt.stable else "C3")
        ax.plot(z[0, 0], z[0, 1], "o", color="black", ms=4)
        ax.set_xlabel(state_label(states[0]))
        ax.set_ylabel(state_label(states[1]))
        ax.grid(alpha=0.3)
    chosen = ", ".join("%s = %.6g" % (symbol(n), v) for n, v in (opt.variables or {}).items())
    fig.suptitle("%s: the optimal orbit (%s; %s = %.6g, %s)" % (
        title_of(opt, "optimise"), chosen, symbol(objective or "objective"), opt.objective,
        "stable" if opt.stable else "unstable"), fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.92))
    return fig
