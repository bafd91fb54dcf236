"""Figures of `swimcont reproduce` that combine several runs (docs/paper-reproduction.md):

    python3 -m swimcont.plot.paper fig9 STABILITY_LIMIT_CSV CURVE_FOLDER OUTPUT_STEM

Fig. 9: the stability limit of the symmetric orbit in (omega, k_1): the pitchfork curve of a
continue run with `follow: k_1` (CURVE_FOLDER, its tip from its turning points) and, as an
independent check drawn over it, the pitchforks of one-parameter runs in omega at fixed k_1
(STABILITY_LIMIT_CSV: k_1, omega_pitchfork ("none" beyond the tip), criticality)."""
import csv
import sys

import matplotlib.pyplot as plt
import numpy as np

from ..read import read


def stability_limit(limit_csv, curve_folder, ax=None):
    """Fig. 9 as a Figure (the paper's axes: omega, log, across; k_1 up; the symmetric orbit is
    unstable below the curve)."""
    with open(limit_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    points = [(float(r["omega_pitchfork"]), float(r["k_1"])) for r in rows if r["omega_pitchfork"] != "none"]
    curves = read(curve_folder).curves
    if ax is None:
        fig, ax = plt.subplots(figsize=(6.4, 4.6))
    else:
        fig = ax.figure
    # The pieces of the curve (followed both ways from a pitchfork) joined in order of omega.
    curve = sorted((w, k) for c in curves for w, k in zip(c.first, c.second))
    if curve:
        w, k = np.array(curve).T
        ax.fill_between(w, 0, k, color="tab:red", alpha=0.12, lw=0, label="symmetric orbit unstable")
        ax.plot(w, k, "-", color="tab:blue", lw=1.8, label="pitchfork curve (continue ... follow: k_1)")
    if points:
        ax.plot([p[0] for p in points], [p[1] for p in points], "o", mfc="none", color="k", ms=5,
                label="pitchforks of runs in omega at fixed k_1")
    for c in curves:
        for w, k in c.turning_points:
            ax.plot(w, k, "^", color="tab:red", ms=8, label="tip: k_1 = %.7f at omega = %.4f" % (k, w))
    ax.set_xscale("log")
    ax.set_xlabel(r"$\omega$")
    ax.set_ylabel(r"$k_1$")
    ax.set_title("Fig. 9: stability limit of the symmetric orbit\n($A_1$ = 0.5, $A_2$ = 0, $k_2$ = 1)", fontsize=10)
    ax.set_ylim(0, 0.0175)
    ax.legend(loc="upper right", fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def main(argv):
    if len(argv) != 4 or argv[0] != "fig9":
        print("usage: python3 -m swimcont.plot.paper fig9 STABILITY_LIMIT_CSV CURVE_FOLDER OUTPUT_STEM", file=sys.stderr)
        return 2
    import matplotlib
    matplotlib.use("Agg")
    fig = stability_limit(argv[1], argv[2])
    for ext in ("png", "svg"):
        fig.savefig(argv[3] + "." + ext, dpi=150)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
