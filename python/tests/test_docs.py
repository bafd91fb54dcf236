"""docs/python.md's table of YAML keys and keywords agrees with the command line's option tables
(`swimcont <command> --explain`: every key of a value is in the table, no key is made up) and
with the module: every keyword named is one the function takes, and every default given is the
settings struct's own (the library's single source of defaults)."""
import ast
import os
import re
import subprocess

import pytest

import swimcont
from swimcont import _swimcont

ROW = re.compile(r"^\| `([^`]+)` \| (?:`([a-z_]+)\(([^)]*)\)`|—) \| (?:`([^`]*)`|—) \|")

# The struct whose field a keyword sets, per function, and the keyword -> field renamings.
STRUCTS = {"simulate": _swimcont.SimulationOptions, "solve_orbit": _swimcont.OrbitSettings,
           "continuation": _swimcont.ContinuationSettings, "optimise": _swimcont.GaitOptimisationOptions}
NESTED = {"integrator": _swimcont.IntegratorOptions, "newton": _swimcont.NewtonOptions,
          "follow": _swimcont.PitchforkCurveSettings}
RENAMED = {("simulate", "periods"): "max_periods", ("simulate", "tolerance"): "convergence_tolerance"}


def table_rows(source_dir):
    text = (source_dir / "docs" / "python.md").read_text()
    body = text.split("<!-- keyword-table begin -->")[1].split("<!-- keyword-table end -->")[0]
    rows = [ROW.match(line) for line in body.splitlines() if line.startswith("| `")]
    assert all(rows), "a row of the keyword table does not parse"
    return rows


def explain_keys(command):
    binary = os.environ.get("SWIMCONT_BINARY")
    if not binary:
        pytest.skip("SWIMCONT_BINARY is not set (run through ctest)")
    out = subprocess.run([binary, command, "--explain"], capture_output=True, text=True, check=True).stdout
    keys = {}
    for line in out.splitlines():
        parts = line.split()
        if parts and "." in parts[0] or parts[:1] == ["output"]:
            keys[parts[0]] = parts[1]  # the type column: "section" for tables
    return keys


def test_every_yaml_key_is_in_the_table_and_no_other(source_dir):
    documented = {m.group(1) for m in table_rows(source_dir)}
    expected = set()
    for command in ("simulate", "continue", "optimise"):
        expected |= {k for k, kind in explain_keys(command).items() if kind != "section"}
    assert documented == expected


def test_keywords_exist_and_defaults_are_the_structs(source_dir):
    for m in table_rows(source_dir):
        key, function, argument, default = m.group(1), m.group(2), m.group(3), m.group(4)
        if function is None:
            continue
        keyword, _, inner = argument.partition("[")
        if function == "load_model":
            assert keyword in ("plugin", "options", "parameters"), key
            continue
        assert keyword in swimcont.keywords(function), f"{key}: {function}() takes no keyword '{keyword}'"
        if default is None:
            continue
        if function == "optimise" and keyword in _swimcont.gait_problem_defaults():
            assert _swimcont.gait_problem_defaults()[keyword] == ast.literal_eval(default), key
            continue
        if inner:
            struct, field = NESTED[keyword], ast.literal_eval(inner.rstrip("]"))
            assert field in struct._fields, key
        else:
            struct, field = STRUCTS[function], RENAMED.get((function, keyword), keyword)
        actual = getattr(struct(), field)
        assert actual == ast.literal_eval(default), f"{key}: the table says {default}, the struct {actual!r}"


def test_every_function_has_its_section_with_an_example(source_dir):
    """Each function of swimcont (its __all__) has a "### `name(...)`" section with a code block
    that calls it; each function of swimcont.plot is called in the Plotting section's block."""
    import inspect
    text = (source_dir / "docs" / "python.md").read_text()
    sections = {s.split("`")[1].split("(")[0]: s for s in text.split("\n### ")[1:] if s.startswith("`")}
    functions = [n for n in swimcont.__all__ if inspect.isfunction(getattr(swimcont, n, None))]
    assert functions
    for name in functions:
        assert name in sections, f"docs/python.md has no section for {name}()"
        block = sections[name].split("```python\n")[1].split("```")[0]
        assert f"swimcont.{name}(" in block, f"the example of {name}() does not call it"
    plotting = text.split("### Plotting: `swimcont.plot`")[1].split("```python\n")[1].split("```")[0]
    for name in swimcont.plot.__all__:
        assert f"swimcont.plot.{name}(" in plotting, f"the Plotting example does not call swimcont.plot.{name}()"
