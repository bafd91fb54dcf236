"""`cmake --install` puts the package under <prefix>/lib/python3/dist-packages/swimcont, and the
installed module, imported from there with no build tree in sight, finds the installed plugins
(<prefix>/lib/swimcont/plugins); broken plugins are refused with the plugin error classes."""
import os
import subprocess
import sys

import pytest

import swimcont


def test_installed_module_imports_and_finds_its_plugins(tmp_path, run_cli):
    build, cmake = os.environ.get("SWIMCONT_BUILD_DIR"), os.environ.get("CMAKE_COMMAND")
    if not build or not cmake:
        pytest.skip("SWIMCONT_BUILD_DIR / CMAKE_COMMAND are not set (run through ctest)")
    prefix = tmp_path / "prefix"
    subprocess.run([cmake, "--install", build, "--prefix", str(prefix)], check=True, capture_output=True, timeout=120)
    site = prefix / "lib" / "python3" / "dist-packages"
    assert (site / "swimcont" / "__init__.py").is_file()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "SWIMCONT_PLUGIN_PATH")}
    env["PYTHONPATH"] = str(site)
    script = ("import swimcont; m = swimcont.load_model('nlink', links=3); "
              "print(swimcont.__file__); print(m.library_path)")
    out = subprocess.run([sys.executable, "-c", script], env=env, cwd=tmp_path, capture_output=True, text=True,
                         check=True, timeout=60).stdout.split()
    assert out[0].startswith(str(site))
    assert out[1].startswith(str(prefix / "lib" / "swimcont" / "plugins"))
    # The installed `swimcont plot` runs the installed package (<prefix>/lib/python3/dist-packages
    # beside <prefix>/bin), with no PYTHONPATH.
    figures = tmp_path / "figures"
    plot = subprocess.run([str(prefix / "bin" / "swimcont"), "plot", str(run_cli("simulate", "case1_simulate.yaml")),
                           "--output", str(figures), "--format", "png", "--no-animation"],
                          env={**env, "MPLBACKEND": "Agg"}, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert plot.returncode == 0, plot.stderr
    assert sorted(p.name for p in figures.iterdir()) == ["phase_portrait.png", "timeseries.png", "trajectory.png"]


def test_broken_plugins_raise_plugin_errors(test_plugin_dir):
    with pytest.raises(swimcont.PluginInstanceError, match="state_names"):
        swimcont.load_model("null_state_names", search_path=[test_plugin_dir])
    with pytest.raises(swimcont.PluginError, match="(?i)abi"):
        swimcont.load_model("wrong_abi", search_path=[test_plugin_dir])
