"""Shared fixtures of the Python tests (python/CMakeLists.txt registers them with ctest and sets
the environment: PYTHONPATH=<build>/python, SWIMCONT_BINARY, SWIMCONT_SOURCE_DIR,
SWIMCONT_TEST_PLUGIN_DIR)."""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("SWIMCONT_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE


@pytest.fixture(scope="session")
def test_plugin_dir():
    d = os.environ.get("SWIMCONT_TEST_PLUGIN_DIR")
    if not d:
        pytest.skip("SWIMCONT_TEST_PLUGIN_DIR is not set (run through ctest)")
    return pathlib.Path(d)


@pytest.fixture(scope="session")
def run_cli(tmp_path_factory):
    """Runs the build tree's `swimcont <command> <example>` once per example into a temporary
    folder and returns that folder."""
    binary = os.environ.get("SWIMCONT_BINARY")
    if not binary:
        pytest.skip("SWIMCONT_BINARY is not set (run through ctest)")
    done = {}

    def run(command, example):
        if example not in done:
            out = tmp_path_factory.mktemp(pathlib.Path(example).stem)
            subprocess.run([binary, command, str(SOURCE / "examples" / example), "--output", str(out / "run"),
                            "--force", "-q"], check=True, cwd=out, capture_output=True, timeout=300)
            done[example] = out / "run"
        return done[example]

    return run


def read_json(path):
    with open(path) as f:
        return json.load(f)


@pytest.fixture(scope="session")
def diagram4():
    """The case-4 diagram (examples/case4_continue.yaml) through the Python module, once."""
    from test_results_match_cli import case4_diagram
    return case4_diagram()
