#!/usr/bin/env python3
"""Time the case-4 job in swimcont and in AUTO-07p, whole processes alternating.

swimcont: `swimcont continue bench/case4_same_job_as_auto.yaml`. AUTO-07p: the five runs of
bench/auto07p/c.case4.* (homotopy start, the symmetric branch up and down, branch switching at
the upper pitchfork both ways) with the equations file bench/auto07p/case4.f90, run by one
shell script. Both are timed from outside (CPU = user + system of the process and the
children it waited for, from wait4), A B A B ..., after one warm-up run of each. Then both
programs' pitchforks are printed side by side with the step counts. docs/benchmarks.md,
"Against AUTO-07p", has the measured numbers and what the settings mean.

Needs AUTO_DIR (an AUTO-07p source tree, built with ./configure && make); without it the
script says so and exits 0. Standard library only (any python3).

  AUTO_DIR=/path/to/auto-07p bench/auto07p/compare.py [--runs 5] [--swimcont build/apps/swimcont]
"""

import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
AUTO_RUNS = ["hom", "up", "down", "asym1", "asym2"]
# AUTO-07p's solution types (ITP mod 10 in the b. files) for the points located on a branch.
AUTO_TYPES = {1: "BP", 2: "LP", 3: "HB", 4: "UZ", 5: "LP", 6: "BP", 7: "PD", 8: "TR", 9: "EP"}


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=5, help="timed runs of each job (default 5)")
    parser.add_argument("--swimcont", default=os.path.join(REPO, "build", "apps", "swimcont"),
                        help="the swimcont executable (default build/apps/swimcont)")
    parser.add_argument("--config", default=os.path.join(REPO, "bench", "case4_same_job_as_auto.yaml"),
                        help="swimcont's side of the job")
    parser.add_argument("--threads", type=int, default=None,
                        help="swimcont's --threads (default: its own, all cores; 1 compares one thread with one)")
    parser.add_argument("--auto-threads", type=int, default=1,
                        help="OMP_NUM_THREADS for AUTO-07p (default 1: both programs single-threaded; "
                             "AUTO-07p's default build uses OpenMP)")
    parser.add_argument("--ntst", type=int, default=None, help="override NTST in AUTO-07p's constants files")
    parser.add_argument("--jac", type=int, choices=[0, 1], default=None,
                        help="override JAC (1: the analytic derivatives of case4.f90, 0: AUTO's differences)")
    parser.add_argument("--keep", default=None, help="work in this folder and keep it (default: a temporary one)")
    args = parser.parse_args(argv)
    if args.runs < 1:
        parser.error("--runs must be at least 1")
    args.swimcont = os.path.abspath(args.swimcont)
    args.config = os.path.abspath(args.config)
    return args


def build_auto(auto_dir, work, ntst, jac):
    """Copy the AUTO-07p files into `work` and compile with AUTO's own makefile (its flags)."""
    shutil.copy(os.path.join(HERE, "case4.f90"), work)
    for run in AUTO_RUNS:
        with open(os.path.join(HERE, "c.case4." + run)) as source:
            text = source.read()
        if ntst is not None:
            text = re.sub(r"NTST=\s*\d+", "NTST= %d" % ntst, text)
        if jac is not None:
            text = re.sub(r"JAC=\s*-?\d+", "JAC= %d" % jac, text)
        with open(os.path.join(work, "c.case4." + run), "w") as target:
            target.write(text)
    env = dict(os.environ, AUTO_DIR=auto_dir)
    make = subprocess.run(["make", "-f", os.path.join(auto_dir, "cmds", "cmds.make"), "EQUATION_NAME=case4",
                           "case4.exe"], cwd=work, env=env, capture_output=True, text=True)
    if make.returncode != 0 or not os.path.exists(os.path.join(work, "case4.exe")):
        sys.exit("compare.py: building case4.exe with AUTO-07p failed:\n" + make.stdout + make.stderr)
    with open(os.path.join(work, "auto_job.sh"), "w") as script:
        script.write("#!/bin/sh\n# The five AUTO-07p runs of the case-4 job, in order (each restarts from the last).\n"
                     "set -e\ncd \"$(dirname \"$0\")\"\n")
        for run in AUTO_RUNS:
            script.write("./case4.exe < c.case4.%s > out.%s\n" % (run, run))


def check_equations(work):
    """case4.f90 against the plugin's model (check_equations.cpp), when g++ and Eigen are at hand."""
    eigen = next((d for d in ("/usr/include/eigen3", "/usr/local/include/eigen3") if os.path.isdir(d)), None)
    if shutil.which("g++") is None or eigen is None:
        print("equations check skipped (needs g++ and Eigen 3)")
        return
    program = os.path.join(work, "check_equations")
    for command in (["gfortran", "-O", "-c", "case4.f90", "-o", "check_case4.o"],
                    ["g++", "-O2", "-std=c++20", "-I", os.path.join(REPO, "models", "nlink"), "-I", eigen,
                     os.path.join(HERE, "check_equations.cpp"), "check_case4.o", "-lgfortran", "-o", program],
                    [program]):
        result = subprocess.run(command, cwd=work, capture_output=True, text=True)
        if result.returncode != 0:
            sys.exit("compare.py: the equations check failed (%s):\n%s%s" % (" ".join(command), result.stdout,
                                                                             result.stderr))
    print(result.stdout.strip())


def run_timed(command, cwd, env):
    """CPU (user + system, the children it waited for included) and wall seconds of one process."""
    with tempfile.TemporaryFile() as errors:  # a file, not a pipe: nothing blocks while it runs
        start = time.monotonic()
        process = subprocess.Popen(command, cwd=cwd, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                   stderr=errors)
        _, status, usage = os.wait4(process.pid, 0)
        wall = time.monotonic() - start
        process.returncode = os.waitstatus_to_exitcode(status)
        if process.returncode != 0:
            errors.seek(0)
            sys.exit("compare.py: %s exited with %d:\n%s" % (" ".join(command), process.returncode,
                                                              errors.read().decode(errors="replace")))
    return usage.ru_utime + usage.ru_stime, wall


def spread(values):
    return "min %.3f  median %.3f  max %.3f" % (min(values), statistics.median(values), max(values))


def swimcont_results(folder):
    """Pitchforks (omega by branch) from special_points.json, steps and Newton iterations per branch."""
    with open(os.path.join(folder, "special_points.json")) as f:
        points = json.load(f)
    pitchforks = [(p["branch"], p["parameters"]["omega"]) for p in points if p["type"] == "pitchfork"]
    steps, iterations = {}, {}
    import csv
    with open(os.path.join(folder, "branches.csv")) as f:
        for row in csv.DictReader(f):
            branch = int(row["branch"])
            iterations[branch] = iterations.get(branch, 0) + int(row["newton_iterations"])
            # A row is an accepted step unless it is the branch's start or a point located or
            # sampled inside a step (a pitchfork, a user point).
            if row["type"] not in ("start", "pitchfork", "user"):
                steps[branch] = steps.get(branch, 0) + 1
    return pitchforks, steps, iterations


def auto_results(work):
    """Located points and the step count of each AUTO-07p run, from its b. file."""
    results = {}
    for run in AUTO_RUNS:
        located, last = [], 0
        with open(os.path.join(work, "b." + run)) as f:
            for line in f:
                words = line.split()
                if len(words) < 5 or words[0] == "0":
                    continue
                try:
                    point, kind, parameter = int(words[1]), int(words[2]), float(words[4])
                except ValueError:
                    continue
                last = abs(point)
                name = AUTO_TYPES.get(abs(kind) % 10, "")
                if name in ("BP", "LP", "PD", "TR"):
                    located.append((name, parameter))
        # Newton iterations: the d. file (IID = 2) lists every corrector iterate as
        # "BR PT IT PAR L2-NORM", IT = 0 being the predicted point.
        iterations = 0
        with open(os.path.join(work, "d." + run)) as f:
            for line in f:
                words = line.split()
                if len(words) == 5 and "E" in words[3] and all(re.fullmatch(r"-?\d+", w) for w in words[:3]):
                    iterations += int(words[2]) > 0
        results[run] = (located, last, iterations)
    return results


def auto_solutions(path):
    """The labelled solutions of an s. file: (type code, PAR(1), PAR(11), t values, U rows, NCOL)."""
    words = open(path).read().split()
    solutions, at = [], 0
    while at + 16 <= len(words):
        header = [int(w) for w in words[at:at + 16]]
        kind, nfpr, ntpl, nar, ncol, npar = (header[2], header[4], header[6], header[7],
                                              header[10], header[11])
        at += 16
        table = [float(w) for w in words[at:at + ntpl * nar]]
        at += ntpl * nar
        at += 2 * nfpr + ntpl * (nar - 1)  # ICP, the parameters' direction, the orbit's direction
        parameters = [float(w) for w in words[at:at + npar]]
        at += npar
        rows = [table[i * nar:(i + 1) * nar] for i in range(ntpl)]
        solutions.append((kind, parameters[0], parameters[10], [r[0] for r in rows], [r[1:] for r in rows], ncol))
    return solutions


def auto_initial_state(solution):
    """phi at physical time 0 (sin(omega t) = 0, cos(omega t) = 1) of an AUTO-07p orbit: its time
    origin is set by AUTO's phase condition, the oscillator's phase tells where t = 0 lies, and the
    collocation polynomial of that mesh interval (NCOL + 1 stored points) is evaluated there."""
    import cmath
    import math
    _, _, _, ts, us, ncol = solution
    # theta(s) = atan2(x, y) = theta_0 + 2 pi s on the oscillator's cycle; circular mean of theta_0.
    mean = sum(cmath.exp(1j * (math.atan2(u[2], u[3]) - 2 * math.pi * t)) for t, u in zip(ts, us))
    origin = (-cmath.phase(mean) / (2 * math.pi)) % 1.0
    interval = min(int(origin * (len(ts) - 1) / ncol), (len(ts) - 1) // ncol - 1)
    while interval > 0 and ts[interval * ncol] > origin:
        interval -= 1
    while ts[(interval + 1) * ncol] < origin:
        interval += 1
    nodes = range(interval * ncol, (interval + 1) * ncol + 1)
    state = [0.0, 0.0]
    for i in nodes:
        weight = 1.0
        for j in nodes:
            if j != i:
                weight *= (origin - ts[j]) / (ts[i] - ts[j])
        state[0] += weight * us[i][0]
        state[1] += weight * us[i][1]
    return state


def compare(args, auto_dir, work):
    """Build, check, time and compare in `work`."""
    build_auto(auto_dir, work, args.ntst, args.jac)
    check_equations(work)
    auto_env = dict(os.environ, AUTO_DIR=auto_dir, OMP_NUM_THREADS=str(args.auto_threads))
    sc_output = os.path.join(work, "swimcont_out")
    sc_command = [args.swimcont, "continue", args.config, "--output", sc_output, "--force", "--quiet"]
    if args.threads is not None:
        sc_command += ["--threads", str(args.threads)]
    auto_command = ["sh", os.path.join(work, "auto_job.sh")]

    cpu = {"swimcont": [], "AUTO-07p": []}
    wall = {"swimcont": [], "AUTO-07p": []}
    for index in range(args.runs + 1):  # the first pair is the warm-up, not counted
        for name, command, env in (("swimcont", sc_command, os.environ), ("AUTO-07p", auto_command, auto_env)):
            seconds, elapsed = run_timed(command, REPO, env)
            if index > 0:
                cpu[name].append(seconds)
                wall[name].append(elapsed)

    print("case-4 job, %d runs each, alternating (after one warm-up of each); swimcont --threads %s; AUTO-07p with "
          "OMP_NUM_THREADS=%d, NTST %s, JAC %s" % (args.runs, args.threads if args.threads is not None else "default",
                                                  args.auto_threads, args.ntst or "as in c.case4.*",
                                                  args.jac if args.jac is not None else "as in c.case4.*"))
    for name in cpu:
        print("  %-9s CPU s: %s   wall s: %s" % (name, spread(cpu[name]), spread(wall[name])))
    ratios = [a / s for a, s in zip(cpu["AUTO-07p"], cpu["swimcont"])]
    print("  AUTO-07p / swimcont, CPU, pair by pair: %s" % spread(ratios))

    pitchforks, steps, iterations = swimcont_results(sc_output)
    auto = auto_results(work)
    print("\npitchforks (omega)")
    print("  %-34s %-20s %s" % ("swimcont (branch)", "AUTO-07p (run)", "AUTO - swimcont"))
    auto_points = [(run, value) for run in AUTO_RUNS for kind, value in auto[run][0] if kind == "BP"]
    for branch, omega in sorted(pitchforks, key=lambda p: p[1]):
        near = [p for p in auto_points if abs(p[1] - omega) < 1e-3 * omega]
        if not near:
            print("  %.10f (%d)%s not found by AUTO-07p" % (omega, branch, " " * 18))
        for run, value in near:
            print("  %.10f (%d)%s %.10f (%s)%s %+.2e" % (omega, branch, " " * 17, value, run,
                                                        " " * (7 - len(run)), value - omega))
    unmatched = [p for p in auto_points if all(abs(p[1] - o) >= 1e-3 * o for _, o in pitchforks)]
    for run, value in unmatched:
        print("  %-34s %.10f (%s), no swimcont pitchfork there" % ("", value, run))
    other = [(run, kind, value) for run in AUTO_RUNS for kind, value in auto[run][0] if kind != "BP"]
    for run, kind, value in other:
        print("  AUTO-07p also located %s at omega = %.10f (%s)" % (kind, value, run))

    print("\nasymmetric orbits at the user point omega = 2, phi(0)")
    with open(os.path.join(sc_output, "user_points.json")) as f:
        users = [p for p in json.load(f) if p.get("formulation") == "full"]
    auto_users = [(run, auto_initial_state(sol), sol[1]) for run in ("asym1", "asym2")
                  for sol in auto_solutions(os.path.join(work, "s." + run))
                  if abs(sol[0]) % 10 == 4 and abs(sol[1] - 2.0) < 1e-6]
    for user in users:
        z = user["initial_state"]
        best = min(auto_users, key=lambda a: abs(a[1][0] - z[0]) + abs(a[1][1] - z[1]), default=None)
        if best is None:
            print("  swimcont branch %d: (%.8f, %.8f); AUTO-07p: none" % (user["branch"], z[0], z[1]))
            continue
        print("  swimcont branch %d: (%.8f, %.8f)   AUTO-07p %s (at omega = %.10f): (%.8f, %.8f)   "
              "difference %.1e" % (user["branch"], z[0], z[1], best[0], best[2], best[1][0], best[1][1],
                                   max(abs(best[1][0] - z[0]), abs(best[1][1] - z[1]))))

    print("\nsteps")
    print("  swimcont: %s; total %d, Newton iterations %d (of the points kept)" % (
        ", ".join("branch %d: %d" % (b, steps[b]) for b in sorted(steps)), sum(steps.values()),
        sum(iterations.values())))
    print("  AUTO-07p: %s; total %d, Newton iterations %d (location trials included)" % (
        ", ".join("%s: %d" % (run, auto[run][1]) for run in AUTO_RUNS), sum(auto[run][1] for run in AUTO_RUNS),
        sum(auto[run][2] for run in AUTO_RUNS)))


def main(argv):
    args = parse_arguments(argv)
    auto_dir = os.environ.get("AUTO_DIR")
    if not auto_dir:
        print("AUTO_DIR is not set: no AUTO-07p build to compare with, nothing done. Build AUTO-07p "
              "(github.com/auto-07p/auto-07p: ./configure && make) and set AUTO_DIR to its folder.")
        return 0
    if not os.path.isdir(os.path.join(auto_dir, "lib")) or not os.path.exists(os.path.join(auto_dir, "cmds", "cmds.make")):
        print("AUTO_DIR=%s holds no AUTO-07p build (no lib/ or cmds/cmds.make): nothing done." % auto_dir)
        return 0
    if not os.access(args.swimcont, os.X_OK):
        sys.exit("compare.py: no swimcont executable at %s (build it: cmake --build build --target swimcont "
                 "swimcont_model_nlink, or pass --swimcont)" % args.swimcont)

    work = args.keep or tempfile.mkdtemp(prefix="swimcont-auto07p-")
    os.makedirs(work, exist_ok=True)
    try:
        compare(args, auto_dir, work)
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    if args.keep:
        print("\noutputs kept in %s (AUTO-07p: b.*, s.*, d.*; swimcont: swimcont_out/)" % work)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
