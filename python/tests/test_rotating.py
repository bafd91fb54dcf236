"""Rotating orbits in Python: an angle state that winds by its period per lap (docs/theory.md
section 12). The forced phase oscillator (models/phase_oscillator, a test model) locks 1:1 to the
forcing, theta(T) = theta(0) + 2 pi: its orbit, live or read from a CLI run, carries the winding."""
import math
import os
import subprocess

import numpy as np
import pytest

import swimcont

CONFIG = """model:
  plugin: phase_oscillator
  parameters: {omega: 1, nu: 1.2, eps: 0.5}
continue:
  parameter: nu
  range: [1.0, 1.3]
  user_points: [1.1]
  start: {transient_periods: 20}
  mesh: {ntst: 20, ncol: 4}
output: run
"""


def test_a_live_rotating_orbit_has_its_winding_and_closes_modulo_two_pi():
    model = swimcont.load_model("phase_oscillator", omega=1.0, nu=1.2, eps=0.5)
    orbit = swimcont.solve_orbit(model, transient_periods=20, ntst=20, ncol=4).orbit
    assert list(orbit.winding) == [1, 0]
    _, z = orbit.sample(np.array([0.0, 1.0]))
    assert z[1, 0] - z[0, 0] == pytest.approx(2 * math.pi, abs=1e-9)
    assert z[1, 1] == pytest.approx(z[0, 1], abs=1e-9)
    # Locked 1:1, theta = omega t + phi with sin(phi) = (nu - omega) / eps (closed form).
    phi = math.asin((1.2 - 1.0) / 0.5)
    assert z[0, 0] % (2 * math.pi) == pytest.approx(phi % (2 * math.pi), abs=1e-6)
    assert list(swimcont.Profile.of_orbit(orbit).winding) == [1, 0]
    # An ordinary periodic orbit has none.
    duffing = swimcont.load_model("duffing", omega=1.0, c=0.2, k=1.0, b=0.1, A=0.5)
    plain = swimcont.solve_orbit(duffing, transient_periods=30, ntst=40, ncol=4).orbit
    assert not plain.winding.any()
    assert swimcont.Profile.of_orbit(plain).winding is None


def test_labelled_rotating_orbits_read_back_with_their_winding(tmp_path):
    binary = os.environ.get("SWIMCONT_BINARY")
    if not binary:
        pytest.skip("SWIMCONT_BINARY is not set (run through ctest)")
    (tmp_path / "phase.yaml").write_text(CONFIG)
    subprocess.run([binary, "continue", "phase.yaml", "-q"], cwd=tmp_path, check=True, timeout=120)
    diagram = swimcont.read(tmp_path / "run")
    assert diagram.profiles, "the run labels its branch ends and the user point"
    for label, profile in diagram.profiles.items():
        assert list(profile.winding) == [1, 0], label
        # The profile itself closes modulo 2 pi in theta.
        assert profile.z[-1, 0] - profile.z[0, 0] == pytest.approx(2 * math.pi, abs=1e-6)
