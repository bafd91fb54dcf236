// The dense formulation of the N-link swimmer: the (N+2)-square resistance matrix R(phi)
// assembled from the link velocity maps, factorised by Cholesky, xi = R^{-1}(0, tau), and the
// exact Jacobian df/dphi_k = H dtau_k - X^T (dR_k xi) with X = R^{-1}(0; I): O(N^3) per point
// (docs/model.md, "Exact Jacobians"). The reference for the recursive formulation of
// nlink_swimmer.hpp (tests/nlink_long_chain_test.cpp), and the plugin's choice for N = 2 and 3,
// where its fixed-size 5 x 5 factorisation takes fewer instructions than the sweeps
// (docs/benchmarks.md, "Long chains").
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

// The swimmer for a fixed number of links. FixedLinks = Eigen::Dynamic works for any N;
// a compile-time N gives fixed-size Eigen types (no loops over runtime sizes, for small N).
//
// Evaluations share a cache keyed on (phi, drag_ratio): the resistance matrix, its Cholesky
// factor and its inverse columns are computed once per shape, so rhs followed by the
// Jacobians at the same point (as integrators and Newton do) assembles R only once.
// The cache makes an instance single-threaded; use one instance per thread.
template <int FixedLinks = Eigen::Dynamic>
class DenseNLinkSwimmer : public LinkChain<FixedLinks> {
  using Chain = LinkChain<FixedLinks>;
  using Chain::kDynamic, Chain::kGeneralized, Chain::kJoints, Chain::kLinks;
  using Chain::n_links_, Chain::n_joints_, Chain::n_gen_, Chain::reference_;
  using Chain::tangent_, Chain::normal_, Chain::centre_, Chain::joint_;
  using Chain::joint_sign, Chain::is_distal, Chain::sigma;

 public:
  using typename Chain::LinkVector, typename Chain::JointVector, typename Chain::GeneralizedVector,
      typename Chain::ResistanceMatrix;
  using LinkMatrix = Eigen::Matrix<double, kLinks, kGeneralized>;  // one row per link, one column per xi
  using GeneralizedJointMatrix = Eigen::Matrix<double, kGeneralized, kJoints>;
  using LinkJointMatrix = Eigen::Matrix<double, kLinks, kJoints>;
  using JointMatrix = Eigen::Matrix<double, kJoints, kJoints>;

  // links: N >= 2; body_link: 1-based reference link, 0 = auto (resolve_body_link).
  DenseNLinkSwimmer(int links, int body_link_option)
      : Chain(links, body_link_option, "DenseNLinkSwimmer"), cholesky_(links + 2) {
    jt_.resize(n_links_, n_gen_);
    jn_.resize(n_links_, n_gen_);
    jw_.setZero(n_links_, n_gen_);
    rotational_.resize(n_gen_, n_gen_);
    resistance_.resize(n_gen_, n_gen_);
    inverse_columns_.resize(n_gen_, n_joints_);
    torque_.resize(n_joints_);
    rhs_.resize(n_gen_);
    xi_.resize(n_gen_);
    ut_.resize(n_links_);
    un_.resize(n_links_);
    w_.resize(n_links_);
    et_.resize(n_links_, n_joints_);
    en_.resize(n_links_, n_joints_);
    drag_derivative_.resize(n_gen_, n_joints_);
    work_.resize(n_gen_);
    unit_.resize(n_gen_);
    // Angular rates w_i = thetadot + sum_k sigma_ik phidot_k do not depend on the shape.
    for (int i = 0; i < n_links_; ++i) {
      jw_(i, 2) = 1.0;
      for (int k = 0; k < n_joints_; ++k) jw_(i, 3 + k) = sigma(i, k);
    }
    rotational_.noalias() = jw_.transpose() * jw_;
  }

  // The resistance matrix R(phi) of Q = -R xi, xi = (v_x, v_y, thetadot, phidot) (N+2).
  const ResistanceMatrix& resistance(const double* phi, double drag_ratio) const {
    prepare(phi, drag_ratio);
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

  // df/dphi, column-major (N-1) x (N-1). From R xi = (0, tau):
  //   dR_k xi + R dxi_k = (0, dtau_k)  =>  dphidot/dphi_k = H dtau_k - X^T (dR_k xi),
  // with X = R^{-1} (0; I) (so H is X's lower block). dR_k xi = A_k + B_k: A_k from the
  // changed drag of each link (its orientation and velocity), B_k from the changed lever
  // arms of the generalised forces; both exact, O(N^3) in all.
  void jacobian_state(double t, const double* z, const double* p, double* dfdz) const {
    solve_velocity(t, z, p);
    prepare_inverse();
    state_jacobian(p, dfdz);
  }

  // df/dp, column-major (N-1) x (3 + 3(N-1)): torque parameters through H dtau/dp,
  // drag_ratio through -X^T (dR/dc_n) xi.
  void jacobian_parameters(double t, const double* z, const double* p, double* dfdp) const {
    solve_velocity(t, z, p);
    prepare_inverse();
    parameter_jacobian(t, z, p, dfdp);
  }

  // df/dt = H dtau/dt.
  void jacobian_time(double t, const double* z, const double* p, double* dfdt) const {
    solve_velocity(t, z, p);
    prepare_inverse();
    time_derivative(t, p, dfdt);
  }

  // Everything Newton and continuation need at one point, sharing the velocity solve and
  // R^-1: f, df/dz, df/dp and df/dt, each skipped when its pointer is null. df/dp is the full
  // (N-1) x (3 + 3(N-1)) matrix for parameter < 0, else only its column `parameter`.
  void evaluate(double t, const double* z, const double* p, double* f, double* dfdz, int parameter, double* dfdp,
                double* dfdt) const {
    solve_velocity(t, z, p);
    if (f)
      for (int k = 0; k < n_joints_; ++k) f[k] = xi_[3 + k];
    if (!dfdz && !dfdp && !dfdt) return;
    prepare_inverse();
    if (dfdz) state_jacobian(p, dfdz);
    if (dfdp && parameter < 0) parameter_jacobian(t, z, p, dfdp);
    if (dfdp && parameter >= 0) parameter_column(t, z, p, parameter, dfdp);
    if (dfdt) time_derivative(t, p, dfdt);
  }

 private:
  // The Jacobians once solve_velocity and prepare_inverse have run at the point.
  void state_jacobian(const double* p, double* dfdz) const {
    drag_derivative_.setZero();  // holds dR_k xi, column k
    accumulate_shape_derivative(p[ParameterLayout::drag_ratio]);
    Eigen::Map<Eigen::Matrix<double, kJoints, kJoints>> out(dfdz, n_joints_, n_joints_);
    out.noalias() = -inverse_columns_.transpose() * drag_derivative_;
    const ParameterLayout at{n_joints_};
    for (int k = 0; k < n_joints_; ++k) out.col(k) -= p[at.stiffness(k)] * inverse_columns_.col(k).tail(n_joints_);
  }

  void parameter_jacobian(double t, const double* z, const double* p, double* dfdp) const {
    const ParameterLayout at{n_joints_};
    Eigen::Map<Eigen::MatrixXd> out(dfdp, n_joints_, at.count());
    out.setZero();
    const auto H = inverse_columns_.bottomRows(n_joints_);  // symmetric
    const double omega = p[at.omega];
    for (int j = 0; j < n_joints_; ++j) {
      const double argument = omega * t + p[at.phase(j)] - j * p[at.psi];
      const double a_cos = p[at.amplitude(j)] * std::cos(argument);
      // dtau_j/dp is nonzero in joint j only for the per-joint parameters.
      out.col(at.omega) += H.col(j) * (a_cos * t);
      out.col(at.psi) += H.col(j) * (-j * a_cos);
      out.col(at.amplitude(j)) = H.col(j) * std::sin(argument);
      out.col(at.stiffness(j)) = H.col(j) * (-z[j]);
      out.col(at.phase(j)) = H.col(j) * a_cos;
    }
    // dR/dc_n xi = Jn^T (Jn xi) + (1/12) Jw^T (Jw xi), 1/12 = d rotational_drag / dc_n.
    work_.noalias() = jn_.transpose() * un_;
    work_.noalias() += rotational_drag(1.0) * (jw_.transpose() * w_);
    out.col(at.drag_ratio).noalias() = -inverse_columns_.transpose() * work_;
  }

  // Column `parameter` of parameter_jacobian alone (the same terms, one column).
  void parameter_column(double t, const double* z, const double* p, int parameter, double* column) const {
    const ParameterLayout at{n_joints_};
    Eigen::Map<Eigen::Matrix<double, kJoints, 1>> out(column, n_joints_);
    const auto H = inverse_columns_.bottomRows(n_joints_);
    const double omega = p[at.omega];
    auto a_cos = [&](int j) { return p[at.amplitude(j)] * std::cos(omega * t + p[at.phase(j)] - j * p[at.psi]); };
    if (parameter == at.drag_ratio) {
      work_.noalias() = jn_.transpose() * un_;
      work_.noalias() += rotational_drag(1.0) * (jw_.transpose() * w_);
      out.noalias() = -inverse_columns_.transpose() * work_;
      return;
    }
    out.setZero();
    if (parameter == at.omega || parameter == at.psi) {
      for (int j = 0; j < n_joints_; ++j) out += H.col(j) * (parameter == at.omega ? a_cos(j) * t : -j * a_cos(j));
      return;
    }
    for (int j = 0; j < n_joints_; ++j) {
      if (parameter == at.amplitude(j)) out = H.col(j) * std::sin(omega * t + p[at.phase(j)] - j * p[at.psi]);
      else if (parameter == at.stiffness(j)) out = H.col(j) * (-z[j]);
      else if (parameter == at.phase(j)) out = H.col(j) * a_cos(j);
    }
  }

  void time_derivative(double t, const double* p, double* dfdt) const {
    const ParameterLayout at{n_joints_};
    const double omega = p[at.omega];
    Eigen::Map<Eigen::Matrix<double, kJoints, 1>> out(dfdt, n_joints_);
    out.setZero();
    for (int j = 0; j < n_joints_; ++j)
      out += inverse_columns_.col(j).tail(n_joints_) *
             (p[at.amplitude(j)] * omega * std::cos(omega * t + p[at.phase(j)] - j * p[at.psi]));
  }

  static double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

  // Geometry, R and its Cholesky factor for (phi, c_n), unless cached.
  void prepare(const double* phi, double drag_ratio) const {
    if (this->shape_cached(phi, drag_ratio)) return;
    this->update_shape(phi);
    // Rows of the link velocity maps, tangential and normal components:
    //   u_i = v + thetadot J rho_i + sum_k sigma_ik phidot_k J (rho_i - P_k), t.(J a) = a x t.
    for (int i = 0; i < n_links_; ++i) {
      const double tx = tangent_(0, i), ty = tangent_(1, i), nx = normal_(0, i), ny = normal_(1, i);
      const double rx = centre_(0, i), ry = centre_(1, i);
      jt_(i, 0) = tx;
      jt_(i, 1) = ty;
      jt_(i, 2) = cross(rx, ry, tx, ty);
      jn_(i, 0) = nx;
      jn_(i, 1) = ny;
      jn_(i, 2) = cross(rx, ry, nx, ny);
      for (int k = 0; k < n_joints_; ++k) {
        if (!is_distal(i, k)) {
          jt_(i, 3 + k) = 0.0;
          jn_(i, 3 + k) = 0.0;
          continue;
        }
        const double s = joint_sign(k), dx = rx - joint_(0, k), dy = ry - joint_(1, k);
        jt_(i, 3 + k) = s * cross(dx, dy, tx, ty);
        jn_(i, 3 + k) = s * cross(dx, dy, nx, ny);
      }
    }
    // R = sum_i J_i^T diag(c_t t t^T + c_n n n^T, c_n / 12) J_i  (paper eq. 1, l = 1).
    const double cn = drag_ratio;
    resistance_.noalias() = jt_.transpose() * jt_;
    resistance_.noalias() += cn * (jn_.transpose() * jn_);
    resistance_ += rotational_drag(cn) * rotational_;
    cholesky_.compute(resistance_);
    if (cholesky_.info() != Eigen::Success)
      throw std::runtime_error("nlink: resistance matrix is not positive definite (drag_ratio = " +
                               std::to_string(drag_ratio) + ")");
    this->cache_shape(phi, drag_ratio);
    inverse_valid_ = false;
  }

  // X = R^{-1} (0; I): its lower block is H (eq. 4), its upper block G H (eq. 3).
  void prepare_inverse() const {
    if (inverse_valid_) return;
    if constexpr (kDynamic) {
      inverse_columns_.setZero();
      inverse_columns_.bottomRows(n_joints_).setIdentity();
      cholesky_.solveInPlace(inverse_columns_);  // blocked: the better choice for many links
    } else {
      // Column by column: Eigen's matrix triangular solve has a blocking overhead that costs
      // more than the arithmetic at these fixed small sizes (measured: ~1 us per call for N = 3).
      for (int k = 0; k < n_joints_; ++k) {
        unit_.setZero();
        unit_[3 + k] = 1.0;
        cholesky_.solveInPlace(unit_);
        inverse_columns_.col(k) = unit_;
      }
    }
    inverse_valid_ = true;
  }

  void solve_velocity(double t, const double* phi, const double* p) const {
    prepare(phi, p[ParameterLayout::drag_ratio]);
    joint_torques(n_joints_, t, phi, p, torque_.data());
    rhs_.head(3).setZero();
    rhs_.tail(n_joints_) = torque_;
    xi_ = cholesky_.solve(rhs_);
    ut_.noalias() = jt_ * xi_;
    un_.noalias() = jn_ * xi_;
    w_.noalias() = jw_ * xi_;
  }

  // Adds dR_k xi (k = 0..N-2) to drag_derivative_ (needs solve_velocity first).
  void accumulate_shape_derivative(double cn) const {
    const double ct = kTangentialDrag, half = 0.5 * kAxisSign;
    // A_k = sum_{i distal to k} s_k J_i^T (J h_i - C_i J U_k): the drag on link i changes as
    // it turns (dC_i) and as its velocity turns (du_i = sigma_ik J (u_i - U_k)); h_i = C_i u_i
    // is the resistive force and U_k the velocity of joint point P_k (a point of link k).
    // In (t_i, n_i) components: t.(J h) = -c_n un, n.(J h) = c_t ut, t.(C J U) = -c_t n.U,
    // n.(C J U) = c_n t.U.
    for (int k = 0; k < n_joints_; ++k) {
      const double ux = ut_[k] * tangent_(0, k) + un_[k] * normal_(0, k) + w_[k] * half * normal_(0, k);
      const double uy = ut_[k] * tangent_(1, k) + un_[k] * normal_(1, k) + w_[k] * half * normal_(1, k);
      const double s = joint_sign(k);
      for (int i = 0; i < n_links_; ++i) {
        if (!is_distal(i, k)) {
          et_(i, k) = 0.0;
          en_(i, k) = 0.0;
          continue;
        }
        const double t_dot_u = tangent_(0, i) * ux + tangent_(1, i) * uy;
        const double n_dot_u = normal_(0, i) * ux + normal_(1, i) * uy;
        et_(i, k) = s * (-cn * un_[i] + ct * n_dot_u);
        en_(i, k) = s * (ct * ut_[i] - cn * t_dot_u);
      }
    }
    drag_derivative_.noalias() += jt_.transpose() * et_;
    drag_derivative_.noalias() += jn_.transpose() * en_;
    // B_k = sum_i (dJ_i/dphi_k)^T h_i: with W_k = sum_{i distal to k} (rho_i - P_k) . h_i,
    // row theta gets -s_k W_k, row phi_l gets -W_m with m the farther of (k, l) from the
    // reference link when both lie on the same side, 0 otherwise.
    double* moment = work_.data();  // W_k, k < N-1 <= N+2 entries
    for (int k = 0; k < n_joints_; ++k) {
      double sum = 0.0;
      for (int i = 0; i < n_links_; ++i) {
        if (!is_distal(i, k)) continue;
        const double hx = ct * ut_[i] * tangent_(0, i) + cn * un_[i] * normal_(0, i);
        const double hy = ct * ut_[i] * tangent_(1, i) + cn * un_[i] * normal_(1, i);
        sum += (centre_(0, i) - joint_(0, k)) * hx + (centre_(1, i) - joint_(1, k)) * hy;
      }
      moment[k] = sum;
    }
    const int r = reference_;
    for (int k = 0; k < n_joints_; ++k) {
      drag_derivative_(2, k) -= joint_sign(k) * moment[k];
      for (int l = 0; l < n_joints_; ++l) {
        const bool tail_side = k >= r && l >= r, head_side = k < r && l < r;
        if (tail_side) drag_derivative_(3 + l, k) -= moment[std::max(k, l)];
        else if (head_side) drag_derivative_(3 + l, k) -= moment[std::min(k, l)];
      }
    }
  }

  // Cache and workspace beyond the chain's geometry (mutable: evaluations are logically const).
  mutable LinkMatrix jt_, jn_, jw_;
  mutable ResistanceMatrix rotational_, resistance_;
  mutable Eigen::LLT<ResistanceMatrix> cholesky_;
  mutable GeneralizedJointMatrix inverse_columns_, drag_derivative_;
  mutable JointVector torque_;
  mutable GeneralizedVector rhs_, xi_, work_, unit_;
  mutable LinkVector ut_, un_, w_;
  mutable LinkJointMatrix et_, en_;
  mutable bool inverse_valid_ = false;
};

}  // namespace swimcont::nlink
