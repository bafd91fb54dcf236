// The magnetic swimmer (docs/model.md, "The magnetic swimmer"): N equal slender links of length 1
// in Stokes flow with resistive-force drag (c_t = 1, c_n = 2, rotational drag c_n / 12 about each
// link centre), passive torsion springs k_i at the joints, and a head (link 1) magnetised along
// its axis in a field of strength B0 whose direction swings as b sin(omega t): the field exerts
// the torque m B0 sin(b sin(omega t) - theta_1) on the head, theta_1 the head's absolute angle.
//
// Written as a user writes a model: scalar-templated (the SDK differentiates it), free of
// swimcont internals (tests include it directly). The equations are solved in the head's frame:
//   R(phi) xi = Q,   xi = (v_x, v_y, theta_1', phi'),   Q = (0, 0, M(t, theta_1), -k phi),
// R the resistance matrix of the chain (the same as nlink's with the head as reference link,
// nlink_swimmer.hpp), so f = (theta_1', phi') = the last N entries of xi.
//
// Numbering as in the N-link swimmer: links 1..N from the head, joint i joins links i and i+1,
// phi_i = theta_{i+1} - theta_i, each link's unit axis t_i points towards the head.
#pragma once

#include <cmath>
#include <vector>

namespace swimcont::magnetic {

inline constexpr double kTangentialDrag = 1.0;
inline constexpr double kNormalDrag = 2.0;

// R(phi) of the chain in the head's frame (head centre at the origin, head axis along x), row
// major (N+2) x (N+2), for the generalised velocity xi = (v_x, v_y, theta_1', phi_1' ..).
template <class S>
void resistance(int links, const S* phi, std::vector<S>& R) {
  using std::cos;
  using std::sin;
  const int m = links + 2;
  // Every constant is made from an input, so that under automatic differentiation it carries a
  // derivative vector of the input's size (Eigen's AutoDiffScalar cannot mix an empty one into
  // a longer expression: docs/plugin-guide.md, automatic differentiation).
  const S zero = 0.0 * phi[0], one = zero + 1.0;
  R.assign(static_cast<size_t>(m * m), zero);
  // Link angles beta_i relative to the head, axes t_i, centres c_i and the joint points P_i.
  std::vector<S> beta(links), tx(links), ty(links), cx(links), cy(links);
  beta[0] = zero;
  for (int i = 1; i < links; ++i) beta[i] = beta[i - 1] + phi[i - 1];
  for (int i = 0; i < links; ++i) {
    tx[i] = cos(beta[i]);
    ty[i] = sin(beta[i]);
  }
  cx[0] = zero;
  cy[0] = zero;
  for (int i = 1; i < links; ++i) {
    cx[i] = cx[i - 1] - 0.5 * (tx[i - 1] + tx[i]);
    cy[i] = cy[i - 1] - 0.5 * (ty[i - 1] + ty[i]);
  }
  // Rows of the maps xi -> (t_i . u_i, n_i . u_i, omega_i) for link i's centre velocity u_i and
  // angular rate omega_i: u_i = v + theta_1' J c_i + sum_{k < i} phi_k' J (c_i - P_k), with
  // J the quarter turn and P_k = c_k - t_k / 2 the joint between links k and k+1.
  std::vector<S> jt(m), jn(m), jw(m);
  for (int i = 0; i < links; ++i) {
    const S nx = -ty[i], ny = tx[i];
    for (int a = 0; a < m; ++a) jt[a] = jn[a] = jw[a] = zero;
    // d u / d v
    jt[0] = tx[i];
    jt[1] = ty[i];
    jn[0] = nx;
    jn[1] = ny;
    // d u / d theta_1' = J c_i = (-c_y, c_x)
    jt[2] = -cy[i] * tx[i] + cx[i] * ty[i];
    jn[2] = -cy[i] * nx + cx[i] * ny;
    jw[2] = one;
    for (int k = 0; k < i; ++k) {
      const S rx = cx[i] - (cx[k] - 0.5 * tx[k]), ry = cy[i] - (cy[k] - 0.5 * ty[k]);
      jt[3 + k] = -ry * tx[i] + rx * ty[i];
      jn[3 + k] = -ry * nx + rx * ny;
      jw[3 + k] = one;
    }
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b)
        R[a * m + b] += kTangentialDrag * jt[a] * jt[b] + kNormalDrag * jn[a] * jn[b] +
                        (kNormalDrag / 12.0) * jw[a] * jw[b];
  }
}

// Solves R x = q in place (q becomes x) for the symmetric positive definite R, by Cholesky.
template <class S>
void solve_spd(int m, std::vector<S>& R, S* q) {
  using std::sqrt;
  for (int j = 0; j < m; ++j) {
    S d = R[j * m + j];
    for (int k = 0; k < j; ++k) d -= R[j * m + k] * R[j * m + k];
    R[j * m + j] = sqrt(d);
    for (int i = j + 1; i < m; ++i) {
      S s = R[i * m + j];
      for (int k = 0; k < j; ++k) s -= R[i * m + k] * R[j * m + k];
      R[i * m + j] = s / R[j * m + j];
    }
  }
  for (int i = 0; i < m; ++i) {
    for (int k = 0; k < i; ++k) q[i] -= R[i * m + k] * q[k];
    q[i] /= R[i * m + i];
  }
  for (int i = m - 1; i >= 0; --i) {
    for (int k = i + 1; k < m; ++k) q[i] -= R[k * m + i] * q[k];
    q[i] /= R[i * m + i];
  }
}

// The generalised velocity xi (N+2 entries) at the state z = (theta_1, phi_1 .. phi_{N-1}) for
// the head torque `torque` and spring stiffnesses k (N-1 entries).
template <class S>
void generalized_velocity(int links, const S* z, const S& torque, const S* k, S* xi) {
  std::vector<S> R;
  resistance(links, z + 1, R);
  xi[0] = 0.0 * z[0];  // made from an input, as the constants of resistance()
  xi[1] = 0.0 * z[0];
  xi[2] = torque;
  for (int j = 0; j + 1 < links; ++j) xi[3 + j] = -k[j] * z[1 + j];
  solve_spd(links + 2, R, xi);
}

}  // namespace swimcont::magnetic
