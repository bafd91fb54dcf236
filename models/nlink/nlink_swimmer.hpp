// The N-link swimmer of the paper (purcell-active-elastic-joints.tex, section 2 and the
// six-link section): N equal slender links in Stokes flow with resistive-force drag
// (eq. 1-2), joints driven by torque + torsion spring (eq. 6, E:moment at joints, with the
// six-link phase lag of case 7, E:case 8), shape dynamics phidot = H(phi) tau (eq. 4) and
// body motion qdot = Rot(theta) G(phi) phidot (eq. 3).
// Header-only and free of swimcont internals, so tests can include it directly; the
// plugin (nlink_plugin.cpp) wraps it in the SDK class. See docs/model.md.
// Conventions and units: nlink_chain.hpp.
#pragma once

#include "nlink_chain.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace swimcont::nlink {

// The swimmer for a fixed number of links, by the recursive formulation of docs/model.md,
// "Long chains: the recursive formulation": the resistance problem R(phi) xi = Q of a chain
// is solved by two sweeps along the chain (articulated drags inwards from both ends to the
// reference link, velocities outwards), O(N) per right-hand side; the Jacobians are N + 2
// more right-hand sides of the same sweeps, O(N^2) for df/dphi. The dense formulation
// (assembled R, Cholesky, O(N^3)) is kept in nlink_dense.hpp: the reference, and the plugin's for N <= 3.
//
// Spatial vectors (eq. L1) live in the body frame, referred to its origin (the reference
// link's centre), ordered like xi: a twist (v_x, v_y, w) is the velocity of the body point
// at the origin and the angular rate, a wrench (F_x, F_y, M) a force and its moment about the
// origin. FixedLinks = Eigen::Dynamic works for any N; a compile-time N fixes the loop counts.
//
// Evaluations share a cache keyed on (phi, drag_ratio): the link drags and the sweeps'
// shape-only part (articulated drags and pivots) are computed once per shape, so rhs followed
// by the Jacobians at the same point (as integrators and Newton do) pays for them once.
// The cache makes an instance single-threaded; use one instance per thread.
template <int FixedLinks = Eigen::Dynamic>
class NLinkSwimmer : public LinkChain<FixedLinks> {
  using Chain = LinkChain<FixedLinks>;
  using Chain::kDynamic, Chain::kJoints, Chain::kLinks;
  using Chain::n_links_, Chain::n_joints_, Chain::n_gen_, Chain::reference_;
  using Chain::tangent_, Chain::normal_, Chain::centre_, Chain::joint_;
  using Chain::joint_sign, Chain::links_count, Chain::joints_count;

 public:
  using typename Chain::GeneralizedVector, typename Chain::JointVector, typename Chain::ResistanceMatrix;

  // links: N >= 2; body_link: 1-based reference link, 0 = auto (resolve_body_link).
  NLinkSwimmer(int links, int body_link_option) : Chain(links, body_link_option, "NLinkSwimmer") {
    drag_.resize(n_links_);
    composite_.resize(n_joints_);
    axis_.resize(3, n_joints_);
    articulated_axis_.resize(3, n_joints_);
    composite_axis_.resize(3, n_joints_);
    inverse_pivot_.resize(n_joints_);
    twist_.resize(3, n_links_);
    subtree_wrench_.resize(3, n_joints_);
    torque_.resize(n_joints_);
    xi_.resize(n_gen_);
    resistance_.resize(n_gen_, n_gen_);
    const int most_columns = 2 * n_joints_ + 3;  // df/dz, the whole df/dp (H and drag_ratio), df/dt
    rows_.resize(static_cast<size_t>(n_gen_) * most_columns);
    for (auto* w : {&tail_, &head_, &moving_}) w->resize(3 * static_cast<size_t>(most_columns));
  }

  // The resistance matrix R(phi) of Q = -R xi, xi = (v_x, v_y, thetadot, phidot) (N+2), from
  // the composite drags (eq. L3): O(N^2), for tests and for readers; the sweeps never form it.
  const ResistanceMatrix& resistance(const double* phi, double drag_ratio) const {
    prepare(phi, drag_ratio);
    const int J = joints_count(), r = reference_;
    resistance_.setZero();
    resistance_.template topLeftCorner<3, 3>() = total_drag_;
    for (int k = 0; k < J; ++k) {
      resistance_.col(3 + k).template head<3>() = composite_axis_.col(k);
      resistance_.row(3 + k).template head<3>() = composite_axis_.col(k).transpose();
      for (int l = 0; l < J; ++l) {
        if ((k >= r) != (l >= r)) continue;  // opposite sides of r move no link in common
        const bool l_farther = k >= r ? l >= k : l <= k;
        resistance_(3 + k, 3 + l) =
            l_farther ? axis_.col(k).dot(composite_axis_.col(l)) : axis_.col(l).dot(composite_axis_.col(k));
      }
    }
    return resistance_;
  }

  // Generalised velocity xi = R^{-1} (0, 0, 0, tau) at (t, phi, p).
  const GeneralizedVector& generalized_velocity(double t, const double* phi, const double* p) const {
    solve_velocity(t, phi, p);
    return xi_;
  }

  // Shape equations phidot = H(phi) tau (paper eq. 4).
  void rhs(double t, const double* z, const double* p, double* f) const {
    solve_velocity(t, z, p);
    for (int k = 0; k < n_joints_; ++k) f[k] = xi_[3 + k];
  }

  // (v_x, v_y, thetadot) of the reference link in body coordinates, and tau . phidot.
  void observables(double t, const double* z, const double* p, double* g) const {
    solve_velocity(t, z, p);
    g[0] = xi_[0];
    g[1] = xi_[1];
    g[2] = xi_[2];
    g[3] = torque_.dot(xi_.tail(n_joints_));
  }

  // df/dphi, column-major (N-1) x (N-1): the phidot rows of R^{-1} ((0, dtau_k) - dR_k xi)
  // (eq. L6-L8), all columns in one pair of sweeps.
  void jacobian_state(double t, const double* z, const double* p, double* dfdz) const {
    evaluate(t, z, p, nullptr, dfdz, -1, nullptr, nullptr);
  }

  // df/dp, column-major (N-1) x (3 + 3(N-1)): torque parameters through H dtau/dp,
  // drag_ratio through -R^{-1} (dR/dc_n) xi (eq. L9).
  void jacobian_parameters(double t, const double* z, const double* p, double* dfdp) const {
    evaluate(t, z, p, nullptr, nullptr, -1, dfdp, nullptr);
  }

  // df/dt = H dtau/dt.
  void jacobian_time(double t, const double* z, const double* p, double* dfdt) const {
    evaluate(t, z, p, nullptr, nullptr, -1, nullptr, dfdt);
  }

  // Everything Newton and continuation need at one point, sharing the velocity solve and
  // the sweeps: f, df/dz, df/dp and df/dt, each skipped when its pointer is null. df/dp is the
  // full (N-1) x (3 + 3(N-1)) matrix for parameter < 0, else only its column `parameter`.
  // Every derivative asked for is a column of one multi-column solve.
  void evaluate(double t, const double* z, const double* p, double* f, double* dfdz, int parameter, double* dfdp,
                double* dfdt) const {
    const ParameterLayout at{n_joints_};
    if (dfdp && parameter >= at.count())
      throw std::out_of_range("nlink: parameter column " + std::to_string(parameter) + " out of range");
    solve_velocity(t, z, p);
    if (f)
      for (int k = 0; k < n_joints_; ++k) f[k] = xi_[3 + k];
    if (!dfdz && !dfdp && !dfdt) return;
    link_motion();
    const int J = joints_count();
    const bool whole = dfdp && parameter < 0;
    int cols = 0;
    const int state_col = cols;
    if (dfdz) cols += J;
    const int inverse_col = cols;  // H = the phidot rows of R^{-1} (0; I), then the drag_ratio column
    if (whole) cols += J + 1;
    const int parameter_col = cols;
    if (dfdp && !whole) cols += 1;
    const int time_col = cols;
    if (dfdt) cols += 1;
    double* q = rows_.data();
    std::fill(q, q + static_cast<size_t>(n_gen_) * cols, 0.0);
    auto Q = [&](int row, int col) -> double& { return q[static_cast<size_t>(row) * cols + col]; };
    const double omega = p[at.omega];
    auto argument = [&](int j) { return omega * t + p[at.phase(j)] - j * p[at.psi]; };
    auto a_cos = [&](int j) { return p[at.amplitude(j)] * std::cos(argument(j)); };
    if (dfdz) state_columns(p, q, cols, state_col);
    if (whole) {
      for (int j = 0; j < J; ++j) Q(3 + j, inverse_col + j) = 1.0;
      drag_ratio_column(q, cols, inverse_col + J);
    }
    if (dfdp && !whole) {
      if (parameter == at.drag_ratio) {
        drag_ratio_column(q, cols, parameter_col);
      } else {
        // dtau/dp: every joint for omega and psi, one joint for the per-joint parameters.
        for (int j = 0; j < J; ++j) {
          double& entry = Q(3 + j, parameter_col);
          if (parameter == at.omega) entry = a_cos(j) * t;
          else if (parameter == at.psi) entry = -j * a_cos(j);
          else if (parameter == at.amplitude(j)) entry = std::sin(argument(j));
          else if (parameter == at.stiffness(j)) entry = -z[j];
          else if (parameter == at.phase(j)) entry = a_cos(j);
        }
      }
    }
    if (dfdt)
      for (int j = 0; j < J; ++j) Q(3 + j, time_col) = a_cos(j) * omega;
    solve_rows(q, cols);
    if (dfdz)
      for (int m = 0; m < J; ++m)
        for (int i = 0; i < J; ++i) dfdz[i + m * J] = Q(3 + i, state_col + m);
    if (dfdp && !whole)
      for (int i = 0; i < J; ++i) dfdp[i] = Q(3 + i, parameter_col);
    if (dfdt)
      for (int i = 0; i < J; ++i) dfdt[i] = Q(3 + i, time_col);
    if (whole) {
      Eigen::Map<Eigen::MatrixXd> out(dfdp, J, at.count());
      out.setZero();
      auto H = [&](int i, int j) { return Q(3 + i, inverse_col + j); };  // symmetric
      for (int j = 0; j < J; ++j) {
        const double c = a_cos(j), s = std::sin(argument(j));
        for (int i = 0; i < J; ++i) {
          const double h = H(i, j);
          out(i, at.omega) += h * c * t;
          out(i, at.psi) += h * (-j * c);
          out(i, at.amplitude(j)) = h * s;
          out(i, at.stiffness(j)) = h * (-z[j]);
          out(i, at.phase(j)) = h * c;
        }
      }
      for (int i = 0; i < J; ++i) out(i, at.drag_ratio) = Q(3 + i, inverse_col + J);
    }
  }

 private:
  // Link i's drag referred to the origin (eq. L2): D_i = [C_i, C_i a_i; a_i^T C_i, c_n/12 + a_i^T C_i a_i],
  // C_i = c_t t_i t_i^T + c_n n_i n_i^T, a_i = J rho_i (l = 1).
  Eigen::Matrix3d link_drag(int i, double cn) const {
    const Eigen::Vector2d t = tangent_.col(i), n = normal_.col(i);
    const Eigen::Vector2d a(-centre_(1, i), centre_(0, i));
    const Eigen::Matrix2d C = kTangentialDrag * (t * t.transpose()) + cn * (n * n.transpose());
    const Eigen::Vector2d Ca = C * a;
    Eigen::Matrix3d D;
    D.template topLeftCorner<2, 2>() = C;
    D.template topRightCorner<2, 1>() = Ca;
    D.template bottomLeftCorner<1, 2>() = Ca.transpose();
    D(2, 2) = rotational_drag(cn) + a.dot(Ca);
    return D;
  }

  // Joint k's pivot of the inward sweep (eq. L4): U_k = A s_k, 1/(s_k . U_k), E_k = C s_k with
  // A the articulated and C the composite drag beyond joint k; returns what joint k passes on.
  Eigen::Matrix3d pivot(int k, const Eigen::Matrix3d& articulated, const Eigen::Matrix3d& composite,
                        double drag_ratio) const {
    const Eigen::Vector3d s = axis_.col(k);
    const Eigen::Vector3d u = articulated * s;
    const double d = s.dot(u);
    if (!(d > 0.0))
      throw std::runtime_error("nlink: resistance matrix is not positive definite (drag_ratio = " +
                               std::to_string(drag_ratio) + ")");
    articulated_axis_.col(k) = u;
    inverse_pivot_[k] = 1.0 / d;
    composite_[k] = composite;
    composite_axis_.col(k) = composite * s;
    return articulated - (u * u.transpose()) / d;
  }

  // Geometry, link drags and the shape-only part of the sweeps for (phi, c_n), unless cached.
  void prepare(const double* phi, double drag_ratio) const {
    if (this->shape_cached(phi, drag_ratio)) return;
    this->update_shape(phi);
    const int N = links_count(), r = reference_;
    for (int i = 0; i < N; ++i) drag_[i] = link_drag(i, drag_ratio);
    // Joint k's twist per unit phidot_k: the turn of its far side about P_k (eq. L1).
    for (int k = 0; k + 1 < N; ++k) {
      const double s = joint_sign(k);
      axis_(0, k) = s * joint_(1, k);
      axis_(1, k) = -s * joint_(0, k);
      axis_(2, k) = s;
    }
    Eigen::Matrix3d base = drag_[r];
    total_drag_ = drag_[r];
    if (r + 1 < N) {  // tail side, from the tail end inwards
      Eigen::Matrix3d articulated = drag_[N - 1], composite = drag_[N - 1];
      for (int k = N - 2; k >= r; --k) {
        const Eigen::Matrix3d passed = pivot(k, articulated, composite, drag_ratio);
        if (k > r) {
          articulated = drag_[k] + passed;
          composite += drag_[k];
        } else {
          base += passed;
          total_drag_ += composite;
        }
      }
    }
    if (r > 0) {  // head side, from the head end inwards
      Eigen::Matrix3d articulated = drag_[0], composite = drag_[0];
      for (int k = 0; k < r; ++k) {
        const Eigen::Matrix3d passed = pivot(k, articulated, composite, drag_ratio);
        if (k + 1 < r) {
          articulated = drag_[k + 1] + passed;
          composite += drag_[k + 1];
        } else {
          base += passed;
          total_drag_ += composite;
        }
      }
    }
    const Eigen::LLT<Eigen::Matrix3d> base_factor(base);
    if (base_factor.info() != Eigen::Success)
      throw std::runtime_error("nlink: resistance matrix is not positive definite (drag_ratio = " +
                               std::to_string(drag_ratio) + ")");
    base_inverse_ = base_factor.solve(Eigen::Matrix3d::Identity());
    this->cache_shape(phi, drag_ratio);
  }

  // Solves R X = Q for `cols` right-hand sides stored by rows in q (row i at q + i cols) and
  // overwrites Q with X (eq. L4-L5): inwards from both ends, each joint's generalised force
  // net of its far side's bias becomes u_k and the bias passes on; the reference link's
  // twist from its 3 x 3 articulated drag; outwards, phidot_k = u_k - U_k . V / d_k and the
  // twist V moves on by s_k phidot_k. O(N cols); the inner loops run over the columns.
  void solve_rows(double* q, int cols) const {
    const int N = links_count(), r = reference_;
    double* tail[3] = {tail_.data(), tail_.data() + cols, tail_.data() + 2 * cols};
    double* head[3] = {head_.data(), head_.data() + cols, head_.data() + 2 * cols};
    double* moving[3] = {moving_.data(), moving_.data() + cols, moving_.data() + 2 * cols};
    std::fill(tail_.begin(), tail_.begin() + 3 * cols, 0.0);
    std::fill(head_.begin(), head_.begin() + 3 * cols, 0.0);
    auto inward = [&](int k, double* const* bias) {
      double* row = q + static_cast<size_t>(3 + k) * cols;
      const double s0 = axis_(0, k), s1 = axis_(1, k), s2 = axis_(2, k);
      const double u0 = articulated_axis_(0, k), u1 = articulated_axis_(1, k), u2 = articulated_axis_(2, k);
      const double inv = inverse_pivot_[k];
      double *b0 = bias[0], *b1 = bias[1], *b2 = bias[2];
      for (int c = 0; c < cols; ++c) {
        const double u = (row[c] - s0 * b0[c] - s1 * b1[c] - s2 * b2[c]) * inv;
        row[c] = u;
        b0[c] += u0 * u;
        b1[c] += u1 * u;
        b2[c] += u2 * u;
      }
    };
    for (int k = N - 2; k >= r; --k) inward(k, tail);
    for (int k = 0; k < r; ++k) inward(k, head);
    double *x0 = q, *x1 = q + cols, *x2 = q + 2 * cols;
    for (int c = 0; c < cols; ++c) {
      const Eigen::Vector3d b(x0[c] - tail[0][c] - head[0][c], x1[c] - tail[1][c] - head[1][c],
                              x2[c] - tail[2][c] - head[2][c]);
      const Eigen::Vector3d v = base_inverse_ * b;
      x0[c] = v[0];
      x1[c] = v[1];
      x2[c] = v[2];
    }
    auto outward = [&](int k) {
      double* row = q + static_cast<size_t>(3 + k) * cols;
      const double s0 = axis_(0, k), s1 = axis_(1, k), s2 = axis_(2, k);
      const double u0 = articulated_axis_(0, k), u1 = articulated_axis_(1, k), u2 = articulated_axis_(2, k);
      const double inv = inverse_pivot_[k];
      double *v0 = moving[0], *v1 = moving[1], *v2 = moving[2];
      for (int c = 0; c < cols; ++c) {
        const double rate = row[c] - inv * (u0 * v0[c] + u1 * v1[c] + u2 * v2[c]);
        row[c] = rate;
        v0[c] += s0 * rate;
        v1[c] += s1 * rate;
        v2[c] += s2 * rate;
      }
    };
    auto start_at_reference = [&] {
      for (int a = 0; a < 3; ++a) std::copy(q + a * cols, q + (a + 1) * cols, moving[a]);
    };
    start_at_reference();
    for (int k = r; k + 1 < N; ++k) outward(k);
    start_at_reference();
    for (int k = r - 1; k >= 0; --k) outward(k);
  }

  void solve_velocity(double t, const double* phi, const double* p) const {
    prepare(phi, p[ParameterLayout::drag_ratio]);
    joint_torques(n_joints_, t, phi, p, torque_.data());
    double* q = rows_.data();
    q[0] = q[1] = q[2] = 0.0;
    for (int k = 0; k < n_joints_; ++k) q[3 + k] = torque_[k];
    solve_rows(q, 1);
    for (int i = 0; i < n_gen_; ++i) xi_[i] = q[i];
  }

  // After solve_velocity: every link's twist V_i (eq. L1) and the wrench F_k the links beyond
  // joint k exert on the fluid, sum of D_i V_i (the Jacobians' ingredients, eq. L7).
  void link_motion() const {
    const int N = links_count(), r = reference_;
    twist_.col(r) = xi_.template head<3>();
    for (int k = r; k + 1 < N; ++k) twist_.col(k + 1) = twist_.col(k) + axis_.col(k) * xi_[3 + k];
    for (int k = r - 1; k >= 0; --k) twist_.col(k) = twist_.col(k + 1) + axis_.col(k) * xi_[3 + k];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int k = N - 2; k >= r; --k) subtree_wrench_.col(k) = sum += drag_[k + 1] * twist_.col(k + 1);
    sum.setZero();
    for (int k = 0; k < r; ++k) subtree_wrench_.col(k) = sum += drag_[k] * twist_.col(k);
  }

  // Columns state_col + m (m = 0..N-2) of Q: (0, dtau/dphi_m) - dR/dphi_m xi (eq. L7-L8). With
  // c = s_m, V the twist of joint m's near link and F, C the wrench and composite drag of its far
  // side: b = c x V, a = c x* F - C b; the base rows get -a, joint k on m's side of r gets
  // E_k . b when it is m or farther, -s_k . a when nearer; the spring adds -k_m on the diagonal.
  void state_columns(const double* p, double* q, int cols, int state_col) const {
    const int J = joints_count(), r = reference_;
    const ParameterLayout at{n_joints_};
    for (int m = 0; m < J; ++m) {
      const Eigen::Vector3d c = axis_.col(m), v = twist_.col(m >= r ? m : m + 1), F = subtree_wrench_.col(m);
      const double bx = -c[2] * v[1] + v[2] * c[1], by = c[2] * v[0] - v[2] * c[0];
      const Eigen::Matrix3d& C = composite_[m];
      const Eigen::Vector3d a(-c[2] * F[1] - C(0, 0) * bx - C(0, 1) * by, c[2] * F[0] - C(1, 0) * bx - C(1, 1) * by,
                              -c[1] * F[0] + c[0] * F[1] - C(2, 0) * bx - C(2, 1) * by);
      const int col = state_col + m;
      for (int i = 0; i < 3; ++i) q[static_cast<size_t>(i) * cols + col] = -a[i];
      // Joints on m's side of r: k from m outwards (farther or m), and the ones between r and m.
      const bool tail_side = m >= r;
      const int first = tail_side ? r : 0, last = tail_side ? J - 1 : r - 1;
      for (int k = first; k <= last; ++k) {
        const bool farther = tail_side ? k >= m : k <= m;
        q[static_cast<size_t>(3 + k) * cols + col] =
            farther ? composite_axis_(0, k) * bx + composite_axis_(1, k) * by : -axis_.col(k).dot(a);
      }
      q[static_cast<size_t>(3 + m) * cols + col] -= p[at.stiffness(m)];
    }
  }

  // Column `col` of Q: -(dR/dc_n) xi (eq. L9), from each link's g_i = dD_i/dc_n V_i =
  // (n (n . u), w/12 + (a . n)(n . u)), u = v + w a the velocity of its centre.
  void drag_ratio_column(double* q, int cols, int col) const {
    const int N = links_count(), r = reference_;
    auto g = [&](int i) {
      const Eigen::Vector3d V = twist_.col(i);
      const Eigen::Vector2d n = normal_.col(i), a(-centre_(1, i), centre_(0, i));
      const double normal_speed = n.dot(V.template head<2>() + V[2] * a);
      return Eigen::Vector3d(n[0] * normal_speed, n[1] * normal_speed, V[2] / 12.0 + a.dot(n) * normal_speed);
    };
    Eigen::Vector3d total = g(r), sum = Eigen::Vector3d::Zero();
    for (int k = N - 2; k >= r; --k) {
      sum += g(k + 1);
      q[static_cast<size_t>(3 + k) * cols + col] = -axis_.col(k).dot(sum);
    }
    total += sum;
    sum.setZero();
    for (int k = 0; k < r; ++k) {
      sum += g(k);
      q[static_cast<size_t>(3 + k) * cols + col] = -axis_.col(k).dot(sum);
    }
    total += sum;
    for (int i = 0; i < 3; ++i) q[static_cast<size_t>(i) * cols + col] = -total[i];
  }

  // Cache and workspace beyond the chain's geometry (mutable: evaluations are logically const).
  mutable std::vector<Eigen::Matrix3d> drag_;       // D_i, link i's drag at the origin (eq. L2)
  mutable std::vector<Eigen::Matrix3d> composite_;  // C_k: sum of D_i beyond joint k
  mutable Eigen::Matrix3d total_drag_, base_inverse_;  // sum of all D_i; the inverse articulated drag at r
  mutable Eigen::Matrix<double, 3, kJoints> axis_, articulated_axis_, composite_axis_;  // s_k, U_k, E_k
  mutable JointVector inverse_pivot_;                                                  // 1 / (s_k . U_k)
  mutable Eigen::Matrix<double, 3, kLinks> twist_;                                     // V_i
  mutable Eigen::Matrix<double, 3, kJoints> subtree_wrench_;                           // F_k
  mutable JointVector torque_;
  mutable GeneralizedVector xi_;
  mutable ResistanceMatrix resistance_;
  mutable std::vector<double> rows_, tail_, head_, moving_;  // the sweeps' columns
};

}  // namespace swimcont::nlink
