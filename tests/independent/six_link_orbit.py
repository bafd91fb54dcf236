"""The expected values of LibraryApi.SolveOrbitRefinesTheMeshToItsTolerance (tests/api_test.cpp):
a six-link full-period orbit at low frequency with a free joint, by the independent model of
nlink_rft.py. Run: /usr/bin/python3 tests/independent/six_link_orbit.py (needs NumPy and SciPy;
about 4 minutes of CPU)."""
import numpy as np

from nlink_rft import Swimmer

swimmer = Swimmer(6, body_link=5, omega=0.4097580348530407, drag_ratio=1.8774977663722865, psi=-0.40066668029136476,
                  A=[0.9210814807411634, -0.796065637126447, 1.0486994941987966, 0.0, -0.8971715384218695],
                  k=[0.0, 0.8067927578606024, 0.01, 2.8755436935315317, 1.1498465680850327],
                  gamma=[0.27637434381763226, 0.6487397868056761, 0.8803210957738212, -0.4247492443396137,
                         2.4311680255548245])
# The test's start: its initial state, 100 transient periods, then Newton on the period map.
z0 = np.array([0.3356760923639591, 0.4333577853920362, -0.05409435837675158, 0.23008591447430238, -0.06930421321372704])
for _ in range(100):
    z0 = swimmer.period_map(z0)
monodromy = swimmer.monodromy_var(z0)
for _ in range(12):
    step = np.linalg.solve(monodromy - np.eye(len(z0)), -(swimmer.period_map(z0) - z0))
    z0 = z0 + step
    if np.max(np.abs(step)) < 1e-12:
        break
measures = swimmer.measures(z0)
for name in ("d", "theta_bar", "delta_theta", "mean_phi_3"):
    print(f"{name} {measures[name]!r}")
print(f"max_multiplier {np.max(np.abs(np.linalg.eigvals(swimmer.monodromy_var(z0))))!r}")
