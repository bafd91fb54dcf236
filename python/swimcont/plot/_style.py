"""Colours, markers and names as the paper writes them: one place for every figure of swimcont.plot."""
import os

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
            if state.startswith("phi_"):
                if prefix == "mean_":
                    return r"mean joint angle $\bar\phi_{%s}$ (rad)" % state[4:]
                return r"amplitude $\alpha_{%s}$ of $\phi_{%s}$ (rad)" % (state[4:], state[4:])
            return "%s %s" % (meaning, symbol(state))
    return symbol(name)


def state_label(name):
    if name.startswith("phi_"):
        return r"joint angle $\phi_{%s}$ (rad)" % name[4:]
    return symbol(name)


def log_axes(ax, logx=False, logy=False):
    """Logarithmic x and/or y axes, as asked."""
    if logx:
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")


def panel_letter(ax, index):
    """(a), (b), ... above the panel's top right corner, clear of the data."""
    ax.text(1.0, 1.015, "(%s)" % "abcdefghijklmnopqrstuvwxyz"[index % 26], transform=ax.transAxes,
            ha="right", va="bottom", fontsize=10, fontweight="bold")  # right: the axis offset text is left


def model_of(result):
    """(plugin name, body dict or None, is a swimmer) of a live or read result."""
    run = getattr(result, "run", None)
    if run is not None:
        return run.model.get("plugin", "model"), run.body, isinstance(run.model.get("body"), dict)
    model = getattr(result, "model", None)
    if model is None and getattr(result, "orbit", None) is not None:
        model = result.orbit.model
    if model is None:
        return "model", None, True
    body = model._handle.body
    return model.name, body, body is not None or model.is_swimmer


def title_of(result, command):
    """'case4: nlink (N = 3), swimcont continue' for a read result, 'nlink (N = 3), swimcont.<command>' for a live one."""
    name, body, _ = model_of(result)
    links = len(body["links"]) if body else 0
    what = "%s (N = %d)" % (name, links) if links else name
    run = getattr(result, "run", None)
    if run is not None:
        return "%s: %s, swimcont %s" % (os.path.basename(os.path.normpath(run.folder)), what, command)
    return "%s, swimcont.%s" % (what, command)
