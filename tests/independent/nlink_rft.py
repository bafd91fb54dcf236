"""An independent implementation of the N-link swimmer (resistive force theory), to check
swimcont's orbits and measures against (tests/independent/README.md).

Written from the paper's equations as docs/model.md states them, sharing no code with the plugin:
  links 1..N head to tail, phi_i = theta_{i+1} - theta_i, t_i points towards the head,
  link i+1's centre = link i's centre - (t_i + t_{i+1}) / 2; c_t = 1, c_n = drag_ratio, rotational
  drag c_n / 12; tau_i = A_i sin(omega t + gamma_i - (i - 1) psi) - k_i phi_i; body_link r
  (1-based; 0: the middle link (N + 1) / 2 for odd N, the head for even N).
Generalised coordinates: (x, y, theta) of the reference link's centre, and phi; the balance
R(phi) xi = (0, 0, 0, tau) with xi = (v_body, thetadot, phidot), R built by differentiating the
link centres and angles directly (not through docs/model.md's recursion). Orbits by SciPy's DOP853
at rtol 1e-12 and Newton on the period map; multipliers from the variational equations
(complex-step Jacobian); measures as docs/theory.md section 9 defines them (the period from t = 0).
"""
import numpy as np
from scipy.integrate import solve_ivp

Jrot = np.array([[0.0, -1.0], [1.0, 0.0]])


class Swimmer:
    def __init__(self, N, body_link=0, omega=1.0, drag_ratio=2.0, psi=0.0, A=None, k=None, gamma=None):
        self.N = N
        if body_link == 0:
            body_link = (N + 1) // 2 if N % 2 == 1 else 1
        self.r = body_link  # 1-based
        self.omega = omega
        self.cn = drag_ratio
        self.ct = 1.0
        self.psi = psi
        m = N - 1
        self.A = np.zeros(m) if A is None else np.asarray(A, float)
        self.k = np.ones(m) if k is None else np.asarray(k, float)
        self.gamma = np.zeros(m) if gamma is None else np.asarray(gamma, float)
        self.T = 2 * np.pi / omega

    def resistance(self, phi):
        """R(phi) for real phi (the complex-safe assembly below, whose imaginary parts are then zero)."""
        return self.resistance_c(np.asarray(phi, dtype=complex)).real

    def tau(self, t, phi):
        j = np.arange(self.N - 1)
        return self.A * np.sin(self.omega * t + self.gamma - j * self.psi) - self.k * phi

    def xi(self, t, phi):
        R = self.resistance(phi)
        rhs = np.zeros(self.N + 2)
        rhs[3:] = self.tau(t, phi)
        return np.linalg.solve(R, rhs)

    def f_shape(self, t, phi):
        return self.xi(t, phi)[3:]

    def f_full(self, t, z):
        m = self.N - 1
        phi = z[:m]
        th = z[m + 2]
        xi = self.xi(t, phi)
        c, s = np.cos(th), np.sin(th)
        v = xi[0:2]
        return np.concatenate([xi[3:], [c * v[0] - s * v[1], s * v[0] + c * v[1], xi[2]], [th]])

    def period_map(self, phi0, t0=0.0, periods=1, rtol=1e-12, atol=1e-13):
        sol = solve_ivp(self.f_shape, (t0, t0 + periods * self.T), phi0, method='DOP853', rtol=rtol, atol=atol)
        return sol.y[:, -1]

    def steady(self, phi0, periods=200, tol=1e-11, rtol=1e-11, atol=1e-13, newton=True):
        z = np.asarray(phi0, float)
        for kper in range(periods):
            zn = self.period_map(z, rtol=rtol, atol=atol)
            ch = np.max(np.abs(zn - z))
            z = zn
            if ch < tol:
                break
        if newton:
            for it in range(6):
                P = self.period_map(z) - z
                M = self.monodromy(z)
                dz = np.linalg.solve(M - np.eye(len(z)), -P)
                z = z + dz
                if np.max(np.abs(dz)) < 1e-13:
                    break
        return z, kper, ch

    def monodromy(self, z, h=1e-6, half=False):
        n = len(z)
        M = np.zeros((n, n))
        per = 0.5 if half else 1.0
        for j in range(n):
            e = np.zeros(n)
            e[j] = h
            if half:
                fp = solve_ivp(self.f_shape, (0, self.T / 2), z + e, method='DOP853', rtol=1e-12, atol=1e-13).y[:, -1]
                fm = solve_ivp(self.f_shape, (0, self.T / 2), z - e, method='DOP853', rtol=1e-12, atol=1e-13).y[:, -1]
                M[:, j] = -(fp - fm) / (2 * h)  # half-period map P(z) = S z(T/2), S = -I
            else:
                M[:, j] = (self.period_map(z + e) - self.period_map(z - e)) / (2 * h)
        return M

    def jac_cs(self, t, phi, h=1e-30):
        n = len(phi)
        Jm = np.zeros((n, n))
        for j in range(n):
            p = phi.astype(complex)
            p[j] += 1j * h
            R = self.resistance_c(p)
            rhs = np.zeros(self.N + 2, complex)
            rhs[3:] = self.A * np.sin(self.omega * t + self.gamma - np.arange(n) * self.psi) - self.k * p
            Jm[:, j] = np.linalg.solve(R, rhs)[3:].imag / h
        return Jm

    def resistance_c(self, phi):
        # same assembly, complex-safe (analytic in phi)
        N = self.N
        m = N - 1
        nx = m + 3
        r = self.r - 1
        beta = np.zeros(N, complex)
        dbeta = np.zeros((N, m))
        for i in range(r + 1, N):
            beta[i] = beta[i - 1] + phi[i - 1]
            dbeta[i] = dbeta[i - 1]
            dbeta[i, i - 1] += 1.0
        for i in range(r - 1, -1, -1):
            beta[i] = beta[i + 1] - phi[i]
            dbeta[i] = dbeta[i + 1]
            dbeta[i, i] -= 1.0
        t = np.stack([np.cos(beta), np.sin(beta)], axis=1)
        dt = np.einsum('ab,ib,ik->iak', Jrot, t, dbeta)
        rho = np.zeros((N, 2), complex)
        drho = np.zeros((N, 2, m), complex)
        for i in range(r + 1, N):
            rho[i] = rho[i - 1] - 0.5 * (t[i - 1] + t[i])
            drho[i] = drho[i - 1] - 0.5 * (dt[i - 1] + dt[i])
        for i in range(r - 1, -1, -1):
            rho[i] = rho[i + 1] + 0.5 * (t[i] + t[i + 1])
            drho[i] = drho[i + 1] + 0.5 * (dt[i] + dt[i + 1])
        R = np.zeros((nx, nx), complex)
        for i in range(N):
            Ju = np.zeros((2, nx), complex)
            Ju[:, 0:2] = np.eye(2)
            Ju[:, 2] = Jrot @ rho[i]
            Ju[:, 3:] = drho[i]
            Jw = np.zeros(nx)
            Jw[2] = 1.0
            Jw[3:] = dbeta[i]
            ti = t[i]
            ni = Jrot @ ti
            C = self.ct * np.outer(ti, ti) + self.cn * np.outer(ni, ni)
            R += Ju.T @ C @ Ju + (self.cn / 12.0) * np.outer(Jw, Jw)
        return R

    def monodromy_var(self, z, half=False):
        n = len(z)
        def rhs(t, y):
            phi = y[:n]
            Y = y[n:].reshape(n, n)
            return np.concatenate([self.f_shape(t, phi), (self.jac_cs(t, phi) @ Y).ravel()])
        tend = self.T / 2 if half else self.T
        y0 = np.concatenate([z, np.eye(n).ravel()])
        sol = solve_ivp(rhs, (0, tend), y0, method='DOP853', rtol=1e-12, atol=1e-14)
        M = sol.y[n:, -1].reshape(n, n)
        return -M if half else M

    def measures(self, phi0, nsamp=20001):
        m = self.N - 1
        z0 = np.concatenate([phi0, [0.0, 0.0, 0.0, 0.0]])
        ts = np.linspace(0, self.T, nsamp)
        sol = solve_ivp(self.f_full, (0, self.T), z0, method='DOP853', rtol=1e-12, atol=1e-14, dense_output=True, t_eval=ts)
        y = sol.y
        zT = y[:, -1]
        theta_bar = zT[m + 3] / self.T
        dr = zT[m:m + 2]
        d = dr @ np.array([np.cos(theta_bar), np.sin(theta_bar)])
        out = dict(d=d, V_bar=d / self.T, theta_bar=theta_bar, delta_theta=zT[m + 2], kappa=zT[m + 2] / d,
                   period=self.T, periodicity=np.max(np.abs(zT[:m] - phi0)))
        # means via trapezoid on dense grid (periodic -> spectral accuracy), amplitudes with refinement
        for j in range(m):
            ph = y[j]
            out['mean_phi_%d' % (j + 1)] = np.mean(ph[:-1])
            mx = self._extreme(sol, j, ts, ph, +1)
            mn = self._extreme(sol, j, ts, ph, -1)
            out['amplitude_phi_%d' % (j + 1)] = 0.5 * (mx - mn)
        if m >= 2:
            # first harmonic lag of phi_1 behind phi_2, in [0, 2 pi)
            w = np.exp(-1j * 2 * np.pi * ts[:-1] / self.T)
            c1 = np.sum(y[0][:-1] * w)
            c2 = np.sum(y[1][:-1] * w)
            out['phase_difference'] = np.mod(np.angle(c2) - np.angle(c1), 2 * np.pi)
        # mean input power tau . phidot
        pw = np.array([self.tau(ts[i], y[:m, i]) @ self.f_shape(ts[i], y[:m, i]) for i in range(0, len(ts) - 1, 10)])
        out['mean_input_power'] = np.mean(pw)
        return out

    def _extreme(self, sol, j, ts, ph, sgn):
        from scipy.optimize import minimize_scalar
        i = np.argmax(sgn * ph)
        dt = ts[1] - ts[0]
        a, b = ts[i] - dt, ts[i] + dt
        g = lambda tt: -sgn * sol.sol(np.mod(tt, self.T) if (tt < 0 or tt > self.T) else tt)[j]
        res = minimize_scalar(g, bounds=(a, b), method='bounded', options=dict(xatol=1e-12))
        return max(sgn * ph[i], -res.fun) * sgn
