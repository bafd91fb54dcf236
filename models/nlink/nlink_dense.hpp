// The dense formulation of the N-link swimmer: the (N+2)-square resistance matrix R(phi)
// assembled from the link velocity maps, factorised by Cholesky, xi = R^{-1}(0, tau), and the
// exact Jacobian df/dphi_k = H dtau_k - X^T (dR_k xi) with X = R^{-1}(0; I): O(N^3) per point
// (docs/model.md, "Exact Jacobians"). The reference for the recursive formulation of
// nlink_swimmer.hpp (tests/nlink_long_chain_test.cpp), and the plugin's choice for N = 2, 3 and 6,
// where it takes fewer instructions than the sweeps (docs/benchmarks.md, "Long chains").
//
// A compile-time N (the plugin's N = 2, 3, 6) takes the small-chain kernels (docs/benchmarks.md,
// "The N-link model's evaluation for small chains"): the reference link as a compile-time
// constant, so that the velocity maps' structural zeros drop out of the unrolled loops; R's
// lower triangle only (R is symmetric); the unrolled SmallCholesky; X = R^{-1}(0; I) with every
// shape and xi = X tau, a matrix-vector product. Any N (Eigen::Dynamic) keeps Eigen's products,
// blocked LLT and direct solve.
#pragma once

#include "nlink_chain.hpp"
#include "nlink_small_cholesky.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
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
  using Chain::joint_sign, Chain::is_distal, Chain::sigma;  // with a static form taking r
  using Chain::links_count, Chain::joints_count;  // compile-time for a fixed N: unrolled loops

 public:
  using typename Chain::LinkVector, typename Chain::JointVector, typename Chain::GeneralizedVector,
      typename Chain::ResistanceMatrix;
  using LinkMatrix = Eigen::Matrix<double, kLinks, kGeneralized>;  // one row per link, one column per xi
  using GeneralizedJointMatrix = Eigen::Matrix<double, kGeneralized, kJoints>;
  using LinkJointMatrix = Eigen::Matrix<double, kLinks, kJoints>;
  using JointMatrix = Eigen::Matrix<double, kJoints, kJoints>;

  // links: N >= 2; body_link: 1-based reference link, 0 = auto (resolve_body_link).
  DenseNLinkSwimmer(int links, int body_link_option)
      : Chain(links, body_link_option, "DenseNLinkSwimmer"), cholesky_(make_factor(links + 2)) {
    jt_.resize(n_links_, n_gen_);
    jn_.resize(n_links_, n_gen_);
    jw_.setZero(n_links_, n_gen_);
    rotational_.resize(n_gen_, n_gen_);
    resistance_.resize(n_gen_, n_gen_);
    inverse_columns_.resize(n_gen_, n_joints_);
    torque_.resize(n_joints_);
    forcing_sin_.resize(n_joints_);
    forcing_cos_.resize(n_joints_);
    offset_sin_.resize(n_joints_);
    offset_cos_.resize(n_joints_);
    cached_gamma_.resize(n_joints_);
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
    force_.resize(2, n_links_);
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
    if constexpr (!kDynamic)  // the small-chain assembly fills the lower triangle only
      for (int a = 0; a < n_gen_; ++a)
        for (int b = 0; b < a; ++b) resistance_(b, a) = resistance_(a, b);
    return resistance_;
  }

  // Generalised velocity xi = R^{-1} (0, 0, 0, tau) at (t, phi, p).
  const GeneralizedVector& generalized_velocity(double t, const double* phi, const double* p) const {
    solve_velocity(t, phi, p, false);
    return xi_;
  }

  // Shape equations phidot = H(phi) tau (paper eq. 4).
  void rhs(double t, const double* z, const double* p, double* f) const {
    solve_velocity(t, z, p, false);
    for (int k = 0; k < n_joints_; ++k) f[k] = xi_[3 + k];
  }

  // (v_x, v_y, thetadot) of the reference link in body coordinates, and tau . phidot.
  void observables(double t, const double* z, const double* p, double* g) const {
    solve_velocity(t, z, p, false);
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
    evaluate(t, z, p, nullptr, dfdz, -1, nullptr, nullptr);
  }

  // df/dp, column-major (N-1) x (3 + 3(N-1)): torque parameters through H dtau/dp,
  // drag_ratio through -X^T (dR/dc_n) xi.
  void jacobian_parameters(double t, const double* z, const double* p, double* dfdp) const {
    evaluate(t, z, p, nullptr, nullptr, -1, dfdp, nullptr);
  }

  // df/dt = H dtau/dt.
  void jacobian_time(double t, const double* z, const double* p, double* dfdt) const {
    evaluate(t, z, p, nullptr, nullptr, -1, nullptr, dfdt);
  }

  // Everything Newton and continuation need at one point, sharing the velocity solve and
  // R^-1: f, df/dz, df/dp and df/dt, each skipped when its pointer is null. df/dp is the full
  // (N-1) x (3 + 3(N-1)) matrix for parameter < 0, else only its column `parameter`.
  void evaluate(double t, const double* z, const double* p, double* f, double* dfdz, int parameter, double* dfdp,
                double* dfdt) const {
    const bool derivatives = dfdz || dfdp || dfdt;
    solve_velocity(t, z, p, derivatives);
    if (f)
      for (int k = 0; k < joints_count(); ++k) f[k] = xi_[3 + k];
    if (!derivatives) return;
    prepare_inverse();
    with_reference([&](auto r) {
      link_velocities(r);
      if (dfdz) accumulate_shape_derivative(r, p[ParameterLayout::drag_ratio]);
    });
    if (dfdz) state_jacobian(p, dfdz);
    if (dfdp && parameter < 0) parameter_jacobian(t, z, p, dfdp);
    if (dfdp && parameter >= 0) parameter_column(t, z, p, parameter, dfdp);
    if (dfdt) time_derivative(t, p, dfdt);
  }

 private:
  // The joint rows 3..N+1 of a generalised vector or matrix (fixed-size for a fixed N).
  template <class M>
  auto joint_rows(M&& m) const {
    if constexpr (kDynamic) return m.bottomRows(n_joints_);
    else return m.template bottomRows<kJoints>();
  }

  // The Jacobians once solve_velocity, prepare_inverse, link_velocities and (for df/dz)
  // accumulate_shape_derivative have run at the point.
  void state_jacobian(const double* p, double* dfdz) const {
    Eigen::Map<Eigen::Matrix<double, kJoints, kJoints>> out(dfdz, n_joints_, n_joints_);
    out.noalias() = -inverse_columns_.transpose() * drag_derivative_;
    const ParameterLayout at{n_joints_};
    for (int k = 0; k < joints_count(); ++k) out.col(k) -= p[at.stiffness(k)] * joint_rows(inverse_columns_.col(k));
  }

  void parameter_jacobian(double t, const double* z, const double* p, double* dfdp) const {
    const ParameterLayout at{n_joints_};
    Eigen::Map<Eigen::MatrixXd> out(dfdp, n_joints_, at.count());
    out.setZero();
    const auto H = joint_rows(inverse_columns_);  // symmetric
    for (int j = 0; j < joints_count(); ++j) {
      const double a_cos = p[at.amplitude(j)] * forcing_cos_[j];
      // dtau_j/dp is nonzero in joint j only for the per-joint parameters.
      out.col(at.omega) += H.col(j) * (a_cos * t);
      out.col(at.psi) += H.col(j) * (-j * a_cos);
      out.col(at.amplitude(j)) = H.col(j) * forcing_sin_[j];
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
    const auto H = joint_rows(inverse_columns_);
    auto a_cos = [&](int j) { return p[at.amplitude(j)] * forcing_cos_[j]; };
    if (parameter == at.drag_ratio) {
      work_.noalias() = jn_.transpose() * un_;
      work_.noalias() += rotational_drag(1.0) * (jw_.transpose() * w_);
      out.noalias() = -inverse_columns_.transpose() * work_;
      return;
    }
    out.setZero();
    if (parameter == at.omega || parameter == at.psi) {
      for (int j = 0; j < joints_count(); ++j) out += H.col(j) * (parameter == at.omega ? a_cos(j) * t : -j * a_cos(j));
      return;
    }
    for (int j = 0; j < joints_count(); ++j) {
      if (parameter == at.amplitude(j)) out = H.col(j) * forcing_sin_[j];
      else if (parameter == at.stiffness(j)) out = H.col(j) * (-z[j]);
      else if (parameter == at.phase(j)) out = H.col(j) * a_cos(j);
    }
  }

  void time_derivative(double t, const double* p, double* dfdt) const {
    const ParameterLayout at{n_joints_};
    const double omega = p[at.omega];
    Eigen::Map<Eigen::Matrix<double, kJoints, 1>> out(dfdt, n_joints_);
    out.setZero();
    for (int j = 0; j < joints_count(); ++j)
      out += joint_rows(inverse_columns_.col(j)) * (p[at.amplitude(j)] * omega * forcing_cos_[j]);
  }

  static double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

  // The factorisation of R: Eigen's blocked LLT for any N, the unrolled one for a fixed N.
  using Factor = std::conditional_t<kDynamic, Eigen::LLT<ResistanceMatrix>, SmallCholesky<kGeneralized>>;
  static Factor make_factor(int size) {
    if constexpr (kDynamic) return Factor(size);
    else return Factor();
  }

  // Calls kernel(r) with the reference link r: for a fixed N as a std::integral_constant, one
  // instantiation per reference link, so that the velocity maps' structural zeros (links a
  // joint does not move, is_distal) are known at compile time and their terms vanish from the
  // unrolled loops; for any N the run-time int (the loops branch on is_distal).
  template <class Kernel>
  void with_reference(Kernel&& kernel) const {
    if constexpr (kDynamic) {
      kernel(reference_);
    } else {
      [&]<int... r>(std::integer_sequence<int, r...>) {
        ((reference_ == r ? kernel(std::integral_constant<int, r>{}) : void()), ...);
      }(std::make_integer_sequence<int, FixedLinks>{});
    }
  }

  // Column a of link i's velocity map can be nonzero: the body columns always, joint column
  // 3 + k when joint k moves link i.
  static constexpr bool in_map(int r, int i, int a) { return a < 3 || Chain::is_distal(r, i, a - 3); }

  // Geometry, R and its Cholesky factor for (phi, c_n), unless cached (X follows when asked for:
  // prepare_inverse).
  void prepare(const double* phi, double drag_ratio) const {
    if (this->shape_cached(phi, drag_ratio)) return;
    bool positive_definite = false;
    with_reference([&](auto r) {
      this->update_shape(phi, r);
      velocity_map_rows(r);
      positive_definite = factorise_resistance(r, drag_ratio);
    });
    if (!positive_definite)
      throw std::runtime_error("nlink: resistance matrix is not positive definite (drag_ratio = " +
                               std::to_string(drag_ratio) + ")");
    this->cache_shape(phi, drag_ratio);
    inverse_valid_ = false;
  }

  // Rows of the link velocity maps, tangential and normal components:
  //   u_i = v + thetadot J rho_i + sum_k sigma_ik phidot_k J (rho_i - P_k), t.(J a) = a x t
  // (docs/model.md, "Link velocities").
  template <class Reference>
  void velocity_map_rows(Reference r) const {
    for (int i = 0; i < links_count(); ++i) {
      const double tx = tangent_(0, i), ty = tangent_(1, i), nx = normal_(0, i), ny = normal_(1, i);
      const double rx = centre_(0, i), ry = centre_(1, i);
      jt_(i, 0) = tx;
      jt_(i, 1) = ty;
      jt_(i, 2) = cross(rx, ry, tx, ty);
      jn_(i, 0) = nx;
      jn_(i, 1) = ny;
      jn_(i, 2) = cross(rx, ry, nx, ny);
      for (int k = 0; k < joints_count(); ++k) {
        if (!is_distal(r, i, k)) {
          jt_(i, 3 + k) = 0.0;
          jn_(i, 3 + k) = 0.0;
          continue;
        }
        const double s = joint_sign(r, k), dx = rx - joint_(0, k), dy = ry - joint_(1, k);
        jt_(i, 3 + k) = s * cross(dx, dy, tx, ty);
        jn_(i, 3 + k) = s * cross(dx, dy, nx, ny);
      }
    }
  }

  // R = sum_i J_i^T diag(c_t t t^T + c_n n n^T, c_n / 12) J_i  (paper eq. 1, l = 1), and its
  // Cholesky factor; false unless R is positive definite.
  template <class Reference>
  bool factorise_resistance(Reference r, double cn) const {
    if constexpr (kDynamic) {
      resistance_.noalias() = jt_.transpose() * jt_;
      resistance_.noalias() += cn * (jn_.transpose() * jn_);
      resistance_ += rotational_drag(cn) * rotational_;
      cholesky_.compute(resistance_);
      return cholesky_.info() == Eigen::Success;
    } else {
      // R is symmetric: its lower triangle is all the factor reads, and only the links whose
      // map columns a and b are both nonzero add to entry (a, b) (26 of 45 terms for N = 3 with
      // the middle link as reference). Fully unrolled: GCC's own limit stops short of it.
      const double cr = rotational_drag(cn);
#pragma GCC unroll 8
      for (int a = 0; a < kGeneralized; ++a)
#pragma GCC unroll 8
        for (int b = 0; b <= a; ++b) {
          double tangential = 0.0, normal = 0.0;
#pragma GCC unroll 8
          for (int i = 0; i < kLinks; ++i) {
            if (!in_map(r, i, a) || !in_map(r, i, b)) continue;
            tangential += jt_(i, a) * jt_(i, b);
            normal += jn_(i, a) * jn_(i, b);
          }
          resistance_(a, b) = tangential + cn * normal + cr * rotational_(a, b);
        }
      return cholesky_.compute(resistance_);
    }
  }

  // X = R^{-1} (0; I): its lower block is H (eq. 4), its upper block G H (eq. 3).
  void prepare_inverse() const {
    if (inverse_valid_) return;
    if constexpr (kDynamic) {
      inverse_columns_.setZero();
      inverse_columns_.bottomRows(n_joints_).setIdentity();
      cholesky_.solveInPlace(inverse_columns_);  // blocked: the better choice for many links
    } else {
      // Column by column, each unit column's leading zeros skipped by the forward sweep.
      for (int k = 0; k < kJoints; ++k) {
        unit_.setZero();
        unit_[3 + k] = 1.0;
        cholesky_.solve_in_place(unit_.data(), 3 + k);
        inverse_columns_.col(k) = unit_;
      }
    }
    inverse_valid_ = true;
  }

  // The torques tau_j = A_j sin(omega t + c_j) - k_j phi_j, c_j = gamma_j - j psi (eq. 6), and
  // the phases' sines and cosines the derivatives share (df/dt, df/domega, df/dpsi, df/dgamma).
  // By angle addition for two joints or more: one sincos of omega t per evaluation, those of
  // c_j once per (psi, gamma) (cached), instead of a sine and a cosine per joint.
  // `derivatives`: the cosines are wanted (a single joint's sine alone is cheaper).
  void forcing(double t, const double* phi, const double* p, bool derivatives) const {
    const ParameterLayout at{n_joints_};
    if (joints_count() == 1) {  // N = 2: nothing to share
      const double phase = forcing_phase(at, 0, t, p);
      forcing_sin_[0] = std::sin(phase);
      if (derivatives) forcing_cos_[0] = std::cos(phase);
    } else {
      update_phase_offsets(p);
      const double omega_t = p[at.omega] * t, s = std::sin(omega_t), c = std::cos(omega_t);
      for (int j = 0; j < joints_count(); ++j) {
        forcing_sin_[j] = s * offset_cos_[j] + c * offset_sin_[j];
        forcing_cos_[j] = c * offset_cos_[j] - s * offset_sin_[j];
      }
    }
    for (int j = 0; j < joints_count(); ++j)
      torque_[j] = p[at.amplitude(j)] * forcing_sin_[j] - p[at.stiffness(j)] * phi[j];
  }
  void update_phase_offsets(const double* p) const {
    const ParameterLayout at{n_joints_};
    bool same = p[at.psi] == cached_psi_;
    for (int j = 0; j < joints_count() && same; ++j) same = p[at.phase(j)] == cached_gamma_[j];
    if (same) return;
    for (int j = 0; j < joints_count(); ++j) {
      const double offset = p[at.phase(j)] - j * p[at.psi];
      offset_sin_[j] = std::sin(offset);
      offset_cos_[j] = std::cos(offset);
      cached_gamma_[j] = p[at.phase(j)];
    }
    cached_psi_ = p[at.psi];
  }

  // xi = R^{-1} (0, tau); `derivatives`: the Jacobians follow. For a fixed N with derivatives,
  // xi = X tau (N - 1 multiply-adds per row: X is needed by the Jacobians anyway); without, one
  // solve with the factor, a fifth of forming X for six links (the simulations and the
  // observables ask for no derivatives). Which of the two depends only on `derivatives`, never
  // on what the shape cache holds, so that a result does not depend on the calls before it.
  void solve_velocity(double t, const double* phi, const double* p, bool derivatives) const {
    prepare(phi, p[ParameterLayout::drag_ratio]);
    forcing(t, phi, p, derivatives);
    if constexpr (kDynamic) {
      rhs_.head(3).setZero();
      rhs_.tail(n_joints_) = torque_;
      xi_ = cholesky_.solve(rhs_);
    } else if (derivatives) {
      prepare_inverse();
      xi_.noalias() = inverse_columns_ * torque_;
    } else {
      xi_.template head<3>().setZero();
      xi_.template tail<kJoints>() = torque_;
      cholesky_.solve_in_place(xi_.data(), 3);
    }
  }

  // Link velocities u_i = (ut_i, un_i) in (t_i, n_i) components and w_i, for the Jacobians.
  template <class Reference>
  void link_velocities(Reference r) const {
    if constexpr (kDynamic) {
      ut_.noalias() = jt_ * xi_;
      un_.noalias() = jn_ * xi_;
      w_.noalias() = jw_ * xi_;
    } else {
      for (int i = 0; i < kLinks; ++i) {
        double ut = 0.0, un = 0.0, w = xi_[2];
        for (int a = 0; a < kGeneralized; ++a) {
          if (!in_map(r, i, a)) continue;
          ut += jt_(i, a) * xi_[a];
          un += jn_(i, a) * xi_[a];
          if (a >= 3) w += joint_sign(r, a - 3) * xi_[a];
        }
        ut_[i] = ut;
        un_[i] = un;
        w_[i] = w;
      }
    }
  }

  // B_k's joint rows (accumulate_shape_derivative): the farther of joints k and l from the
  // reference link r when both lie on its same side, -1 otherwise.
  static constexpr int farther(int r, int k, int l) {
    return k >= r && l >= r ? std::max(k, l) : k < r && l < r ? std::min(k, l) : -1;
  }

  // Sets drag_derivative_ to dR_k xi (k = 0..N-2) (needs link_velocities first).
  template <class Reference>
  void accumulate_shape_derivative(Reference r, double cn) const {
    const double ct = kTangentialDrag, half = 0.5 * kAxisSign;
    // A_k = sum_{i distal to k} s_k J_i^T (J h_i - C_i J U_k): the drag on link i changes as
    // it turns (dC_i) and as its velocity turns (du_i = sigma_ik J (u_i - U_k)); h_i = C_i u_i
    // is the resistive force and U_k the velocity of joint point P_k (a point of link k).
    // In (t_i, n_i) components: t.(J h) = -c_n un, n.(J h) = c_t ut, t.(C J U) = -c_t n.U,
    // n.(C J U) = c_n t.U.
    for (int k = 0; k < joints_count(); ++k) {
      const double ux = ut_[k] * tangent_(0, k) + un_[k] * normal_(0, k) + w_[k] * half * normal_(0, k);
      const double uy = ut_[k] * tangent_(1, k) + un_[k] * normal_(1, k) + w_[k] * half * normal_(1, k);
      const double s = joint_sign(r, k);
      for (int i = 0; i < links_count(); ++i) {
        if (!is_distal(r, i, k)) {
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
    if constexpr (kDynamic) {
      drag_derivative_.noalias() = jt_.transpose() * et_;
      drag_derivative_.noalias() += jn_.transpose() * en_;
    } else {
      // The same products over the nonzero entries only (distal links, their map columns).
      drag_derivative_.setZero();
      for (int k = 0; k < kJoints; ++k)
        for (int i = 0; i < kLinks; ++i) {
          if (!is_distal(r, i, k)) continue;
          for (int a = 0; a < kGeneralized; ++a)
            if (in_map(r, i, a)) drag_derivative_(a, k) += jt_(i, a) * et_(i, k) + jn_(i, a) * en_(i, k);
        }
    }
    // B_k = sum_i (dJ_i/dphi_k)^T h_i: with W_k = sum_{i distal to k} (rho_i - P_k) . h_i,
    // row theta gets -s_k W_k, row phi_l gets -W_m with m the farther of (k, l) from the
    // reference link when both lie on the same side, 0 otherwise.
    for (int i = 0; i < links_count(); ++i) {
      force_(0, i) = ct * ut_[i] * tangent_(0, i) + cn * un_[i] * normal_(0, i);
      force_(1, i) = ct * ut_[i] * tangent_(1, i) + cn * un_[i] * normal_(1, i);
    }
    double* moment = work_.data();  // W_k, k < N-1 <= N+2 entries
    for (int k = 0; k < joints_count(); ++k) {
      double sum = 0.0;
      for (int i = 0; i < links_count(); ++i) {
        if (!is_distal(r, i, k)) continue;
        sum += (centre_(0, i) - joint_(0, k)) * force_(0, i) + (centre_(1, i) - joint_(1, k)) * force_(1, i);
      }
      moment[k] = sum;
    }
    for (int k = 0; k < joints_count(); ++k) {
      drag_derivative_(2, k) -= joint_sign(r, k) * moment[k];
      for (int l = 0; l < joints_count(); ++l)
        if (farther(r, k, l) >= 0) drag_derivative_(3 + l, k) -= moment[farther(r, k, l)];
    }
  }

  // Cache and workspace beyond the chain's geometry (mutable: evaluations are logically const).
  mutable LinkMatrix jt_, jn_, jw_;
  mutable ResistanceMatrix rotational_, resistance_;
  mutable Factor cholesky_;
  mutable GeneralizedJointMatrix inverse_columns_, drag_derivative_;
  mutable JointVector torque_, forcing_sin_, forcing_cos_;
  mutable JointVector offset_sin_, offset_cos_, cached_gamma_;  // sin c_j, cos c_j at gamma_j (forcing)
  mutable double cached_psi_ = std::nan("");
  mutable GeneralizedVector rhs_, xi_, work_, unit_;
  mutable LinkVector ut_, un_, w_;
  mutable LinkJointMatrix et_, en_;
  mutable typename Chain::Points force_;  // h_i = C_i u_i, body frame
  mutable bool inverse_valid_ = false;
};

}  // namespace swimcont::nlink
