"""The package's plotting (swimcont.plot, the code `swimcont plot` runs), branch switching from
Python, sweeps from Python, and read results with their labelled orbits:
- the figure functions give their figures for live and read results (axes and artists counted
  where cheap), `swimcont plot` on a sweep folder writes the atlas;
- switch() at each pitchfork of the case-4 diagram gives the command line's switched branches;
- read() of a continue folder carries the profiles/ files as arrays, exactly;
- sweep() gives the command line's cells.csv for the same cells."""
import os
import subprocess

import numpy as np
import pytest
from matplotlib.animation import FuncAnimation
from matplotlib.figure import Figure
import matplotlib.pyplot as plt

import swimcont
from conftest import SOURCE
from test_results_match_cli import case1

# Case 4 in omega on [0.3, 10] for four springs k_1 across Fig. 9's boundary: at k_1 = 0.004 the
# lower pitchfork only in range, at 0.01 and 0.012 both, at 0.02 (beyond the tip of the curve at 0.0140,
# docs/paper-reproduction.md) none; a coarse mesh.
TINY_ATLAS = """model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 2, A_1: 0.5, A_2: 0, k_1: 0.01, k_2: 1}
sweep:
  job: continue
  values: {k_1: [0.004, 0.01, 0.012, 0.02]}
continue:
  parameter: omega
  range: [0.3, 10]
  scale: log
  start: {symmetric: "true", transient_periods: 5}
  mesh: {ntst: 20, ncol: 4}
  step: {max: 0.5}
output: atlas
"""


# Case 1's swimmer (both torques, docs/model.md) on a 4 x 2 grid of the torque phase gamma_2 and
# omega: the direction of swimming reverses with the sign of gamma_2 (d = 0 between).
TINY_GRID = """model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 1, A_1: 0.5, A_2: 0.5, k_1: 1, k_2: 1, gamma_2: 1.5707963267948966}
sweep:
  job: orbit
  values: {gamma_2: [-1, -0.3, 0.4, 1], omega: [0.8, 1.6]}
orbit:
  start: {transient_periods: 10}
  mesh: {ntst: 20, ncol: 4}
output: grid
"""


def cli(*args, cwd):
    binary = os.environ.get("SWIMCONT_BINARY")
    if not binary:
        pytest.skip("SWIMCONT_BINARY is not set (run through ctest)")
    return subprocess.run([binary, *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=300,
                          env={**os.environ, "MPLBACKEND": "Agg", "DISPLAY": ""})


@pytest.fixture(scope="module")
def atlas_folder(tmp_path_factory):
    where = tmp_path_factory.mktemp("atlas")
    (where / "atlas.yaml").write_text(TINY_ATLAS)
    r = cli("sweep", "atlas.yaml", "--jobs", "2", "--quiet", cwd=where)
    assert r.returncode == 0, r.stderr
    return where / "atlas"


def test_figures_of_live_and_read_results(run_cli, diagram4):
    sim = case1()
    fig = swimcont.plot.time_series(sim)
    assert isinstance(fig, Figure) and len(fig.axes) == 3  # phi_1, phi_2, theta
    fig = swimcont.plot.phase_portrait(sim)
    assert len(fig.axes[0].lines) > 8 * 3  # the orbit, and each of the 8 swimmer sketches' lines
    fig = swimcont.plot.trajectory(sim)
    assert len(fig.axes) == 2  # the path and the colour bar of the sketches' times
    anim = swimcont.plot.stroke_animation(sim, frames=10)
    assert isinstance(anim, FuncAnimation)
    read_sim = swimcont.read(run_cli("simulate", "case1_simulate.yaml"))
    assert len(swimcont.plot.trajectory(read_sim).axes) == 2  # the body geometry from the manifest
    # A live diagram's labelled orbits are sampled from its special points' orbits.
    fig = swimcont.plot.orbits(diagram4)
    assert len(fig.axes) == 1 and len(fig.axes[0].get_legend().get_texts()) >= 2
    read4 = swimcont.read(run_cli("continue", "case4_continue.yaml"))
    fig = swimcont.plot.profiles(read4)
    assert sum(a.get_visible() for a in fig.axes) == len(read4.profiles)
    assert isinstance(swimcont.plot.orbits(read4), Figure)
    opt = swimcont.read(run_cli("optimise", "case7_optimise.yaml"))
    assert len(swimcont.plot.optimisation(opt).axes) == 4  # objective, variables, convergence, path
    assert len(swimcont.plot.optimum(opt).axes) == 2
    plt.close("all")


def test_read_carries_the_labelled_orbits_of_profiles(run_cli):
    folder = run_cli("continue", "case4_continue.yaml")
    d = swimcont.read(folder)
    files = sorted((folder / "profiles").glob("label_*.csv"))
    assert files and len(d.profiles) == len(files)
    for path in files:
        label = int(path.stem.split("_")[1])
        table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        p = d.profiles[label]
        assert np.array_equal(p.s, table[:, 0]) and np.array_equal(p.t, table[:, 1])
        assert np.array_equal(p.z, table[:, 2:])
        assert p.state_names == path.read_text().splitlines()[0].split(",")[2:]
    for point in d.special_points:
        assert point.profile is d.profiles.get(point.label)
    # Over one whole period (the files hold it also for a symmetric orbit): periodic.
    p = d.profiles[d.pitchforks()[0].label]
    t, z = p.whole_period()
    assert t[-1] == pytest.approx(p.period, rel=1e-12) and np.allclose(z[-1], z[0], atol=1e-8)


def test_switch_gives_the_command_lines_switched_branches(run_cli, diagram4):
    read4 = swimcont.read(run_cli("continue", "case4_continue.yaml"))
    # The command line switches at the pitchforks whose branches no earlier branch covers (in
    # case 4 the first: the branches born there end on the second).
    switched_at = {b.parent_label for b in read4.branches if b.parent_label > 0}
    assert switched_at
    for p in (q for q in diagram4.pitchforks() if q.label in switched_at):
        switched = swimcont.switch(p, diagram=diagram4, range=(0.085, 10), scale="log", user_points=[2])
        assert len(switched.branches) == 2 and not switched.interrupted
        cli_branches = [b for b in read4.branches if b.parent_label == p.label]
        assert len(cli_branches) == 2
        for mine, theirs in zip(switched.branches, cli_branches):
            assert mine.stop is theirs.stop and len(mine) == len(theirs)
            for column in ("parameter", "norm", "V_bar", "d", "max_multiplier", "stable"):
                assert np.array_equal(mine[column], theirs[column]), (p.label, column)
    with pytest.raises(swimcont.SettingsError, match="not a pitchfork"):
        swimcont.switch(diagram4.special_points_of("user")[0], range=(0.085, 10))


def test_sweep_from_python_gives_the_command_lines_cells(tmp_path):
    r = cli("sweep", SOURCE / "examples" / "sweeps" / "duffing_orbit_grid.yaml", "--output", tmp_path / "grid",
            "--jobs", "2", "--quiet", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    read = swimcont.read(tmp_path / "grid")
    model = swimcont.load_model("duffing", omega=1.0, c=0.2, k=1.0, b=0.1, A=0.5)
    live = swimcont.sweep(model, {"A": [0.25, 0.5, 1.0], "omega": np.linspace(0.6, 1.5, 4)}, job="orbit",
                          jobs=2, transient_periods=30, ntst=40, ncol=4)
    assert live.outer == read.outer == ["A", "omega"] and live.job == read.job == "orbit"
    for column in read.cells.columns:
        if column in ("status", "failure"):
            assert list(live.cells[column]) == list(read.cells[column]), column
        else:
            assert np.array_equal(live.cells[column], read.cells[column], equal_nan=True), column
    assert live.to_dataframe().shape[0] == 12
    with pytest.raises(swimcont.UnknownNameError, match="did you mean 'omega'"):
        swimcont.sweep(model, {"omgea": [1.0]})


def test_atlas_of_continue_cells_and_swimcont_plot_on_the_folder(atlas_folder, tmp_path):
    sweep = swimcont.read(atlas_folder)
    assert isinstance(sweep, swimcont.Sweep) and sweep.job == "continue" and sweep.outer == ["k_1"]
    assert [len(v) for v in sweep.cells["pitchfork_omega"]] == [1, 2, 2, 0]
    fig = swimcont.plot.atlas(sweep)
    ax = fig.axes[0]
    assert ax.get_xscale() == "log"  # continue.scale: log
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["pitchforks of the cells", "a cell with no special point in range"]
    assert [line.get_ydata()[0] for line in ax.lines if line.get_linestyle() == ":"] == [0.02]
    joined = [line for line in ax.lines if line.get_linestyle() == "-"]
    assert len(joined) == 2  # the lower pitchfork from k_1 = 0.004 to 0.012, the upper from 0.01
    plt.close("all")
    # `swimcont plot` on the folder: the atlas and the pitchforks per k_1.
    r = cli("plot", atlas_folder, "--output", tmp_path / "f", "--format", "png", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    for name in ("atlas.png", "pitchfork_omega.png"):
        assert (tmp_path / "f" / name).stat().st_size > 20000, name
    with pytest.raises(ValueError, match="special points, no measure"):  # exit status 2 of swimcont plot
        swimcont.plot.figures(atlas_folder, tmp_path / "g", measure="V_bar")
    assert not (tmp_path / "g").exists()


def test_atlas_map_over_two_outer_parameters(tmp_path):
    (tmp_path / "grid.yaml").write_text(TINY_GRID)
    r = cli("sweep", "grid.yaml", "--jobs", "2", "--quiet", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    grid = swimcont.read(tmp_path / "grid")
    assert grid.outer == ["gamma_2", "omega"] and grid.completed.all()
    # The swimmer swims one way for gamma_2 < 0 and the other for gamma_2 > 0; it does not turn.
    assert (grid.cells["d"] * grid.cells["gamma_2"] < 0).all()
    assert (abs(grid.cells["delta_theta"]) < 1e-14).all()
    fig = swimcont.plot.atlas(grid, "V_bar")
    assert len(fig.axes) == 2  # the map and its colour bar
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels == ["d = 0 (direction reversal)"]  # delta_theta's round-off draws no steering curve
    plt.close("all")
    # Level curves of any column, the ridge of a measure, a follow run's curves.
    level = float(np.median(grid.cells["V_bar"]))
    (tmp_path / "curves.csv").write_text("curve,omega,gamma_2\n1,0.5,-0.5\n1,0.6,0.5\n")
    fig = swimcont.plot.atlas(grid, "V_bar", contours=[("V_bar", level), ("d", 0.0)], ridge="V_bar",
                              curves=tmp_path / "curves.csv")
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "pitchfork curves (follow)" in labels and f"V_bar = {level:g}" in labels
    assert labels.count("d = 0 (direction reversal)") == 1  # a contour d = 0 is the zero curve, once
    ridge = swimcont.plot.sweep.ridge_points(grid, "V_bar", False)
    cells = grid.cells
    for x, y in ridge:  # two omegas per row: the ridge is the faster cell's omega
        row = [(v, w) for v, w, g in zip(cells["V_bar"], cells["omega"], cells["gamma_2"]) if g == y]
        assert x == max(row)[1]
    assert len(ridge) == len(set(cells["gamma_2"]))
    plt.close("all")
    (tmp_path / "wrong.csv").write_text("curve,k_1,omega\n1,0.1,0.5\n")
    with pytest.raises(ValueError, match="no columns curve, omega, gamma_2"):
        swimcont.plot.atlas(grid, "V_bar", curves=tmp_path / "wrong.csv")
    plt.close("all")
    with pytest.raises(ValueError, match="no measure 'V_bra'"):
        swimcont.plot.atlas(grid, "V_bra")
    r = cli("plot", tmp_path / "grid", "--measure", "d", "--format", "png", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "grid" / "figures" / "atlas-d.png").stat().st_size > 20000
    r = cli("plot", tmp_path / "grid", "--measure", "no_such", "--output", tmp_path / "g", cwd=tmp_path)
    assert r.returncode == 2 and "no_such" in r.stderr and not (tmp_path / "g").exists()


def test_the_readme_reproduces_the_case4_diagram_and_figure_in_five_lines(tmp_path, monkeypatch):
    text = (SOURCE / "README.md").read_text()
    block = text.split("and the case-4 diagram and its figure are five lines")[1].split("```python\n")[1]
    lines = block.split("```")[0].strip().splitlines()
    assert len(lines) == 5
    monkeypatch.chdir(tmp_path)
    namespace = {}
    exec("\n".join(lines), namespace)
    assert len(namespace["diagram"].pitchforks()) == 2
    assert (tmp_path / "case4.png").stat().st_size > 20000
    plt.close("all")


def test_fig9_of_reproduce_from_the_package(run_cli, tmp_path):
    """`swimcont reproduce`'s Fig. 9 (swimcont.plot.paper, which reproduce runs): the pitchfork
    curve of examples/fig9_continue.yaml, its tip, and the pitchforks of runs at fixed k_1."""
    from swimcont.plot import paper
    folder = run_cli("continue", "fig9_continue.yaml")
    limit = tmp_path / "stability_limit.csv"
    limit.write_text("k_1,omega_pitchfork,criticality\n0.01,1.17,supercritical\n0.01,8.77,supercritical\n"
                     "0.02,none,\n")
    fig = paper.stability_limit(limit, folder)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels[:3] == ["symmetric orbit unstable", "pitchfork curve (continue ... follow: k_1)",
                          "pitchforks of runs in omega at fixed k_1"]
    assert any(label.startswith("tip: k_1 = 0.0140") for label in labels), labels
    assert paper.main(["fig9", str(limit), str(folder), str(tmp_path / "fig9")]) == 0
    assert (tmp_path / "fig9.png").stat().st_size > 20000 and (tmp_path / "fig9.svg").is_file()
    plt.close("all")
