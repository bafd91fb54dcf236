#!/usr/bin/env python3
"""Two builds' Newton work on the same jobs, side by side (docs/benchmarks.md, issue 13).

    compare_newton.py OLD.json NEW.json

OLD.json and NEW.json are written by `newton_bench --json FILE` (bench/newton_bench.cpp) of each
build. Prints per job: steps, the steps' Newton iterations, all Newton iterations (locations
included) and CPU time, old -> new, and whether the special points match: the same count of
each type on each branch, and every special point of the old run found in the new one with the
same branch, type and observable within 1e-6 (relative) in the parameter. Exit status 1 when a
job's special points differ or a job's total iterations went up.
"""
import json
import sys


def matched(old, new):
    """The old special points missing from the new run (branch, type, observable, parameter)."""
    unused = list(new)
    missing = []
    for s in old:
        key = (s["branch"], s["type"], s["observable"])
        found = None
        for i, t in enumerate(unused):
            if (t["branch"], t["type"], t["observable"]) == key and \
                    abs(t["parameter"] - s["parameter"]) <= 1e-6 * (1.0 + abs(s["parameter"])):
                found = i
                break
        if found is None:
            missing.append(s)
        else:
            unused.pop(found)
    return missing, unused


def main():
    old = {j["job"]: j for j in json.load(open(sys.argv[1]))}
    new = {j["job"]: j for j in json.load(open(sys.argv[2]))}
    worse = False
    print("| job | steps | iterations of the steps | all iterations | CPU s | special points |")
    print("|---|---|---|---|---|---|")
    totals = [0, 0, 0, 0]
    for name, a in old.items():
        b = new.get(name)
        if b is None:
            continue
        missing, extra = matched(a["specials"], b["specials"])
        same = not missing and not extra and a["exit_status"] == b["exit_status"]
        change = 100.0 * (b["iterations"] - a["iterations"]) / max(a["iterations"], 1)
        print(f"| {name} | {a['steps']} -> {b['steps']} | {a['step_iterations']} -> {b['step_iterations']} "
              f"| {a['iterations']} -> {b['iterations']} ({change:+.1f} %) | {a['cpu']:.3f} -> {b['cpu']:.3f} "
              f"| {len(a['specials'])} -> {len(b['specials'])}{'' if same else ' DIFFER'} |")
        for s in missing:
            print(f"    lost: branch {s['branch']} {s['type']} {s['observable']} at {s['parameter']:.10g}")
        for s in extra:
            print(f"    new:  branch {s['branch']} {s['type']} {s['observable']} at {s['parameter']:.10g}")
        worse = worse or not same or b["iterations"] > a["iterations"]
        totals[0] += a["iterations"]
        totals[1] += b["iterations"]
        totals[2] += a["cpu"]
        totals[3] += b["cpu"]
    print(f"| all | | | {totals[0]} -> {totals[1]} ({100.0 * (totals[1] - totals[0]) / max(totals[0], 1):+.1f} %) "
          f"| {totals[2]:.3f} -> {totals[3]:.3f} | |")
    return 1 if worse else 0


if __name__ == "__main__":
    sys.exit(main())
