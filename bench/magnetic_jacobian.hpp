// A hand-written evaluation of the magnetic swimmer (models/magnetic, docs/model.md "The magnetic
// swimmer"): f, df/dz, df/dp and df/dt in closed form, the reference that the SDK's automatic
// differentiation of the plugin is checked against (tests/magnetic_model_test.cpp) and measured
// against (bench/model_evaluation_bench.cpp). N links fixed at compile time, as a hand-written
// model of one size would be.
//
// From R(phi) xi = Q (magnetic_swimmer.hpp), at fixed xi:
//   d xi / d z_j = R^{-1} (dQ/dz_j - (dR/dz_j) xi),
// R depends on the joint angles only (the head frame), Q = (0, 0, M, -k phi) with the head torque
// M = m_B0 sin(b sin(omega t) - theta_1). R = sum_i c_t jt_i jt_i^T + c_n jn_i jn_i^T + (c_n / 12)
// jw_i jw_i^T with jt_i, jn_i the rows giving link i's centre velocity along and across its axis
// (jw_i constant), so (dR/dphi_j) xi = sum_i c_t (djt_i . xi) jt_i + c_t (jt_i . xi) djt_i + the
// same in n, and djt_i, djn_i follow from d t_i = [j < i] n_i, d n_i = -[j < i] t_i and the
// centres' recursion c_i = c_{i-1} - (t_{i-1} + t_i) / 2.
#pragma once

#include "models/magnetic/magnetic_swimmer.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cmath>

namespace swimcont::magnetic {

template <int N>
class HandWrittenJacobian {
 public:
  static constexpr int kStates = N;
  static constexpr int kGeneralized = N + 2;   // xi = (v_x, v_y, theta_1', phi')
  static constexpr int kParameters = N + 2;    // the plugin's order: omega, m_B0, b, k_1 .. k_{N-1}
  static constexpr int kOmega = 0, kMB0 = 1, kB = 2, kFirstStiffness = 3;

  // Column-major outputs, each skipped when null: f (N), dfdz (N x N), dfdp (N x (N+2)), dfdt (N).
  void evaluate(double t, const double* z, const double* p, double* f, double* dfdz, double* dfdp,
                double* dfdt) const {
    evaluate(t, z, p, f, dfdz, -1, dfdp, dfdt);
  }
  // The same with df/dp reduced to its column `parameter` (N entries) when parameter >= 0.
  void evaluate(double t, const double* z, const double* p, double* f, double* dfdz, int parameter, double* dfdp,
                double* dfdt) const {
    geometry(z + 1);
    Generalized q = Generalized::Zero();
    const double arg = p[kB] * std::sin(p[kOmega] * t) - z[0];
    q[2] = p[kMB0] * std::sin(arg);
    for (int j = 0; j + 1 < N; ++j) q[3 + j] = -p[kFirstStiffness + j] * z[1 + j];
    const Eigen::LLT<Matrix> llt(resistance_);
    const Generalized xi = llt.solve(q);
    if (f) states_at(f) = xi.template tail<N>();
    if (!dfdz && !dfdp && !dfdt) return;
    const Matrix inverse = llt.solve(Matrix::Identity());
    const auto H = inverse.template bottomRows<N>();  // rows of f = xi.tail(N)
    const double torque_slope = p[kMB0] * std::cos(arg);  // dM / d arg
    if (dfdz) {
      Eigen::Map<Eigen::Matrix<double, N, N>> out(dfdz);
      out.col(0) = H.col(2) * (-torque_slope);  // dM / d theta_1 = -torque_slope; R has no theta_1
      for (int j = 0; j + 1 < N; ++j) {
        Generalized g = -drag_derivative(j, xi);
        g[3 + j] -= p[kFirstStiffness + j];
        out.col(1 + j) = H * g;
      }
    }
    // Each parameter enters Q only: the torque (omega, m_B0, b) or one spring (k_j).
    auto column = [&](int k) -> States {
      if (k == kOmega) return H.col(2) * (torque_slope * p[kB] * std::cos(p[kOmega] * t) * t);
      if (k == kMB0) return H.col(2) * std::sin(arg);
      if (k == kB) return H.col(2) * (torque_slope * std::sin(p[kOmega] * t));
      return H.col(3 + k - kFirstStiffness) * (-z[1 + k - kFirstStiffness]);
    };
    if (dfdp && parameter >= 0) states_at(dfdp) = column(parameter);
    if (dfdp && parameter < 0)
      for (int k = 0; k < kParameters; ++k) states_at(dfdp + k * N) = column(k);
    if (dfdt)
      states_at(dfdt) = H.col(2) * (torque_slope * p[kB] * std::cos(p[kOmega] * t) * p[kOmega]);
  }

 private:
  using Matrix = Eigen::Matrix<double, kGeneralized, kGeneralized>;
  using Generalized = Eigen::Matrix<double, kGeneralized, 1>;
  using States = Eigen::Matrix<double, N, 1>;
  using Point = Eigen::Vector2d;

  static Eigen::Map<States> states_at(double* x) { return Eigen::Map<States>(x); }
  static double cross(const Point& a, const Point& b) { return a.x() * b.y() - a.y() * b.x(); }

  // Axes, normals, centres, the rows jt, jn, jw and R at the joint angles phi.
  void geometry(const double* phi) const {
    double beta = 0.0;
    for (int i = 0; i < N; ++i) {
      if (i > 0) beta += phi[i - 1];
      t_[i] = Point(std::cos(beta), std::sin(beta));
      n_[i] = Point(-t_[i].y(), t_[i].x());
      c_[i] = i == 0 ? Point::Zero() : Point(c_[i - 1] - 0.5 * (t_[i - 1] + t_[i]));
    }
    resistance_.setZero();
    for (int i = 0; i < N; ++i) {
      Generalized jt = Generalized::Zero(), jn = Generalized::Zero(), jw = Generalized::Zero();
      jt.template head<2>() = t_[i];
      jn.template head<2>() = n_[i];
      jt[2] = cross(c_[i], t_[i]);
      jn[2] = cross(c_[i], n_[i]);
      jw[2] = 1.0;
      for (int k = 0; k < i; ++k) {
        const Point r = c_[i] - joint(k);
        jt[3 + k] = cross(r, t_[i]);
        jn[3 + k] = cross(r, n_[i]);
        jw[3 + k] = 1.0;
      }
      jt_.col(i) = jt;
      jn_.col(i) = jn;
      resistance_.noalias() += kTangentialDrag * jt * jt.transpose() + kNormalDrag * jn * jn.transpose() +
                               (kNormalDrag / 12.0) * jw * jw.transpose();
    }
  }
  Point joint(int k) const { return c_[k] - 0.5 * t_[k]; }  // between links k and k+1

  // (dR / dphi_j) xi (jw does not depend on phi).
  Generalized drag_derivative(int j, const Generalized& xi) const {
    Generalized out = Generalized::Zero();
    Point dc_previous = Point::Zero(), dt_previous = Point::Zero();
    Point dc[N];
    for (int i = 0; i < N; ++i) {
      const bool turns = j < i;  // phi_j turns links j+1 .. N-1
      const Point dt = turns ? n_[i] : Point::Zero();
      const Point dn = turns ? Point(-t_[i]) : Point::Zero();
      dc[i] = i == 0 ? Point::Zero() : Point(dc_previous - 0.5 * (dt_previous + dt));
      Generalized djt = Generalized::Zero(), djn = Generalized::Zero();
      djt.template head<2>() = dt;
      djn.template head<2>() = dn;
      djt[2] = cross(dc[i], t_[i]) + cross(c_[i], dt);
      djn[2] = cross(dc[i], n_[i]) + cross(c_[i], dn);
      for (int k = 0; k < i; ++k) {
        const Point r = c_[i] - joint(k);
        const Point dt_k = j < k ? n_[k] : Point::Zero();
        const Point dr = dc[i] - (dc[k] - 0.5 * dt_k);
        djt[3 + k] = cross(dr, t_[i]) + cross(r, dt);
        djn[3 + k] = cross(dr, n_[i]) + cross(r, dn);
      }
      const double ut = jt_.col(i).dot(xi), un = jn_.col(i).dot(xi);
      out += kTangentialDrag * (djt.dot(xi) * jt_.col(i) + ut * djt) + kNormalDrag * (djn.dot(xi) * jn_.col(i) + un * djn);
      dc_previous = dc[i];
      dt_previous = dt;
    }
    return out;
  }

  mutable Point t_[N], n_[N], c_[N];
  mutable Eigen::Matrix<double, kGeneralized, N> jt_, jn_;
  mutable Matrix resistance_;
};

}  // namespace swimcont::magnetic
