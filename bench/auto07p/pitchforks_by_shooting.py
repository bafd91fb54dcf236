#!/usr/bin/python3
"""The case-4 pitchforks by shooting, independent of both collocation codes (docs/benchmarks.md,
"Against AUTO-07p"): the three-link swimmer of docs/model.md (the formulas of case4.f90) is
integrated with scipy's DOP853 (rtol 1e-13) with its variational equations, the symmetric orbit
is the fixed point z0 = -z(T/2; z0) of the half-period map (docs/theory.md section 5), and a
pitchfork is where the half map's multiplier is -1: det(I - M(T/2)) = 0, M the monodromy matrix
of the half period. Needs numpy and scipy (Debian's /usr/bin/python3); takes about a minute.

  /usr/bin/python3 bench/auto07p/pitchforks_by_shooting.py
"""

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

A1, A2, K1, K2, CN = 0.5, 0.0, 0.01, 1.0, 2.0  # paper case 4, drag ratio c_n / c_t = 2
W1 = np.array([0, 0, 1, -1, 0.0])
W3 = np.array([0, 0, 1, 0, 1.0])


def rhs(t, phi, omega):
    """phidot = H(phi) tau (paper eq. 4), middle reference link, as in case4.f90."""
    c1, s1 = np.cos(phi[0]), -np.sin(phi[0])
    c3, s3 = np.cos(phi[1]), np.sin(phi[1])
    t1, n1 = np.array([c1, s1, 0.5 * s1, 0, 0]), np.array([-s1, c1, 0.5 * (1 + c1), -0.5, 0])
    t3, n3 = np.array([c3, s3, -0.5 * s3, 0, 0]), np.array([-s3, c3, -0.5 * (1 + c3), 0, -0.5])
    r = (np.outer(t1, t1) + np.outer(t3, t3) + CN * (np.outer(n1, n1) + np.outer(n3, n3))
         + CN / 12 * (np.outer(W1, W1) + np.outer(W3, W3)))
    r[0, 0] += 1
    r[1, 1] += CN
    r[2, 2] += CN / 12
    x = np.sin(omega * t)
    b = np.array([0, 0, 0, A1 * x - K1 * phi[0], A2 * x - K2 * phi[1]], dtype=r.dtype)
    return np.linalg.solve(r, b)[3:]


def jacobian(t, phi, omega, h=1e-30):
    """df/dphi by the complex step: exact to rounding, no difference error."""
    out = np.zeros((2, 2))
    for k in range(2):
        z = phi.astype(complex)
        z[k] += 1j * h
        out[:, k] = rhs(t, z, omega).imag / h
    return out


def half_period(z0, omega):
    def extended(t, y):
        return np.concatenate([rhs(t, y[:2], omega), (jacobian(t, y[:2], omega) @ y[2:].reshape(2, 2)).ravel()])
    s = solve_ivp(extended, (0, np.pi / omega), np.concatenate([z0, np.eye(2).ravel()]), method="DOP853",
                  rtol=1e-13, atol=1e-14)
    return s.y[:2, -1], s.y[2:, -1].reshape(2, 2)


def symmetric_orbit(omega, z0):
    """Newton on z0 + z(T/2; z0) = 0; returns z0 and the half period's monodromy matrix."""
    for _ in range(30):
        z_half, m = half_period(z0, omega)
        step = np.linalg.solve(np.eye(2) + m, -(z0 + z_half))
        z0 = z0 + step
        if np.max(np.abs(step)) < 1e-13:
            break
    return z0, half_period(z0, omega)[1]


def main():
    for estimate in (8.7688, 1.1715):
        z = np.array([-1.154, 0.048])  # the paper's symmetric orbit at omega = 2
        for omega in np.linspace(2.0, estimate, 25):  # follow it towards the pitchfork
            z, _ = symmetric_orbit(omega, z)
        memory = {"z": z}

        def test(omega):
            memory["z"], m = symmetric_orbit(omega, memory["z"])
            return np.linalg.det(np.eye(2) - m)

        root = brentq(test, estimate - 2e-4, estimate + 2e-4, xtol=1e-13, rtol=1e-14)
        z, m = symmetric_orbit(root, memory["z"])
        print("pitchfork omega = %.10f   phi(0) = (%.8f, %.8f)   half-map multipliers %s" % (
            root, z[0], z[1], np.array2string(np.sort(np.linalg.eigvals(-m).real), precision=10)))


if __name__ == "__main__":
    main()
