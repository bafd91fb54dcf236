#!/usr/bin/env python3
"""Runs one example and compares its results with the expected values committed beside it.

    check_example.py SWIMCONT EXAMPLE.yaml EXPECTED.json OUTDIR [--update]

Examples are regression tests (SUNDIALS style): examples/<name>.yaml has <name>.expected.json
beside it, registered with ctest by examples/CMakeLists.txt. The expected file:

    {
      "command": "simulate",              # the swimcont command (default "simulate")
      "arguments": [],                    # extra command-line arguments (optional)
      "exit_status": 0,                   # expected exit status (default 0)
      "note": "where the values come from and what the paper claims",
      "expect": {
        "summary.json": {                 # a JSON file of the output folder
          "converged": {"equals": true},
          "d": {"value": -0.0419, "rel_tol": 1e-6,
                "claim": {"less_than": 0}, "paper": "d < 0: swims towards joint 2"},
          "mean_phi": {"claim": {"value": [0, 0], "abs_tol": 1e-6}},
          "special_points[0].omega": {"value": 1.16, "abs_tol": 1e-3}
        }
      }
    }

A key is a path into the JSON file: names separated by dots, list indices in brackets. A check
may combine: "value" with tolerances (|actual - value| <= abs_tol + rel_tol |value|, element by
element for lists; exact when no tolerance is given), "equals" (exact), "less_than" and
"greater_than" (element by element), "monotonic": "increasing" or "decreasing" (strictly, for a
list) and "valley_at": i (a list strictly decreasing up to element i and increasing after it).
A nested "claim" is a check of the same form stating what the paper says (its numbers, signs and
orderings); other fields ("paper", "note") are comments. Every run must also leave manifest.json
with status "completed" (unless "exit_status" says otherwise).

--update rewrites the regression "value"s from this run (tolerances and claims are kept), for when
a deliberate change moves the numbers; the claims still have to pass. Review the diff.
Uses the standard library only.
"""
import json
import math
import os
import re
import subprocess
import sys


def resolve(data, path):
    """The value at a key path like 'a.b[2].c'; raises KeyError with the failing part."""
    current = data
    for part in path.split("."):
        match = re.fullmatch(r"([^\[\]]*)((?:\[\d+\])*)", part)
        if not match:
            raise KeyError(path)
        name, indices = match.group(1), match.group(2)
        if name:
            if not isinstance(current, dict) or name not in current:
                raise KeyError(f"{path}: no '{name}'")
            current = current[name]
        for index in re.findall(r"\[(\d+)\]", indices):
            i = int(index)
            if not isinstance(current, list) or i >= len(current):
                raise KeyError(f"{path}: no element [{i}]")
            current = current[i]
    return current


def elements(value):
    return value if isinstance(value, list) else [value]


def close(actual, expected, abs_tol, rel_tol):
    if expected is None or actual is None:
        return actual is None and expected is None
    if isinstance(expected, bool) or isinstance(expected, str):
        return actual == expected
    if not isinstance(actual, (int, float)) or isinstance(actual, bool):
        return False
    if math.isnan(actual):
        return False
    return abs(actual - expected) <= abs_tol + rel_tol * abs(expected)


def check(actual, spec):
    """A list of problems (empty when the check passes)."""
    problems = []
    if "equals" in spec and actual != spec["equals"]:
        problems.append(f"expected exactly {json.dumps(spec['equals'])}")
    if "value" in spec:
        expected = spec["value"]
        abs_tol, rel_tol = spec.get("abs_tol", 0.0), spec.get("rel_tol", 0.0)
        a, e = elements(actual), elements(expected)
        if isinstance(expected, list) != isinstance(actual, list) or len(a) != len(e):
            problems.append(f"expected {json.dumps(expected)}")
        else:
            for i, (x, y) in enumerate(zip(a, e)):
                if not close(x, y, abs_tol, rel_tol):
                    where = f"[{i}] " if isinstance(expected, list) else ""
                    problems.append(f"{where}expected {y} within abs {abs_tol} + rel {rel_tol}, got {x}")
    if "monotonic" in spec:
        a = elements(actual)
        up = spec["monotonic"] == "increasing"
        for i in range(len(a) - 1):
            if not (a[i] < a[i + 1] if up else a[i] > a[i + 1]):
                problems.append(f"not strictly {spec['monotonic']} at elements {i}, {i + 1}")
    if "valley_at" in spec:
        a, v = elements(actual), spec["valley_at"]
        for i in range(len(a) - 1):
            if not (a[i] > a[i + 1] if i < v else a[i] < a[i + 1]):
                problems.append(f"not smallest at element {v} and growing towards both ends ({i}, {i + 1})")
    for bound, test in (("less_than", lambda x, b: x < b), ("greater_than", lambda x, b: x > b)):
        if bound in spec:
            for i, x in enumerate(elements(actual)):
                if not isinstance(x, (int, float)) or not test(x, spec[bound]):
                    problems.append(f"element {i}: {x} is not {bound.replace('_', ' ')} {spec[bound]}")
    if "claim" in spec:
        problems += ["paper claim: " + p for p in check(actual, spec["claim"])]
    return problems


def dumps(value, indent=0, used=0):
    """JSON text with every part that fits in 100 columns on one line (readable diffs);
    used: columns already taken on the first line (by the key)."""
    flat = json.dumps(value)
    if indent + used + len(flat) <= 100 or not isinstance(value, (dict, list)) or not value:
        return flat
    pad = " " * (indent + 2)
    if isinstance(value, list):
        parts = [pad + dumps(v, indent + 2) for v in value]
        return "[\n" + ",\n".join(parts) + "\n" + " " * indent + "]"
    parts = []
    for k, v in value.items():
        key = json.dumps(k) + ": "
        parts.append(pad + key + dumps(v, indent + 2, len(key)))
    return "{\n" + ",\n".join(parts) + "\n" + " " * indent + "}"


def main(argv):
    update = "--update" in argv
    args = [a for a in argv[1:] if a != "--update"]
    if len(args) != 4:
        print(__doc__.splitlines()[2].strip(), file=sys.stderr)
        return 2
    swimcont, example, expected_file, outdir = args
    with open(expected_file) as f:
        expected = json.load(f)
    command = [swimcont, expected.get("command", "simulate"), example, "--output", outdir, "--force", "--quiet"]
    command += expected.get("arguments", [])
    print("running:", " ".join(command), flush=True)
    run = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if run.stdout:
        print(run.stdout, end="")
    failures = []
    want_status = expected.get("exit_status", 0)
    if run.returncode != want_status:
        failures.append(f"exit status {run.returncode}, expected {want_status}")
    if want_status == 0:
        try:
            with open(os.path.join(outdir, "manifest.json")) as f:
                status = json.load(f).get("status")
            if status != "completed":
                failures.append(f"manifest.json: status '{status}', expected 'completed'")
        except (OSError, ValueError) as e:
            failures.append(f"manifest.json: {e}")

    checked = 0
    for file_name, checks in expected.get("expect", {}).items():
        try:
            with open(os.path.join(outdir, file_name)) as f:
                data = json.load(f)
        except (OSError, ValueError) as e:
            failures.append(f"{file_name}: {e}")
            continue
        for key, spec in checks.items():
            checked += 1
            try:
                actual = resolve(data, key)
            except KeyError as e:
                failures.append(f"{file_name}: {e}")
                continue
            if update and "value" in spec:
                spec["value"] = actual
            problems = check(actual, spec)
            status = "ok  " if not problems else "FAIL"
            print(f"{status} {file_name}: {key} = {json.dumps(actual)}")
            for p in problems:
                comment = f" ({spec['paper']})" if "paper" in spec else ""
                failures.append(f"{file_name}: {key}: {p}{comment}")

    if update:
        with open(expected_file, "w") as f:
            f.write(dumps(expected) + "\n")
        print(f"updated the values in {expected_file}: review the diff before committing")
    if failures:
        print(f"\n{len(failures)} check(s) failed for {example}:")
        for f in failures:
            print("  " + f)
        return 1
    print(f"\nall {checked} checks passed for {os.path.basename(example)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
