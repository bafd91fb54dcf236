// A slow, independent reference for the N-link swimmer, for tests only: the world-frame
// pose of every link is built by walking the chain joint to joint (end points, not the
// centre recursion of nlink_swimmer.hpp), the link velocity maps J_i = d(pose_i)/dq come
// from automatic differentiation of that walk, and the resistance matrix from summing the
// link drags of paper eq. 1 in world coordinates. Same conventions as nlink_swimmer.hpp.
#pragma once

#include "nlink_swimmer.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

#include <cmath>
#include <vector>

namespace swimcont::nlink::reference {

// Centre and axis angle of one link in the world frame.
template <class S>
struct LinkPose {
  S x, y, angle;
};

// q = (x, y, theta, phi_1..phi_{N-1}): world pose of the reference link r (0-based) and the
// joint angles. Joint k joins links k and k+1; t_i points towards the head, so link i's head
// end is centre + (1/2) t_i and its tail end centre - (1/2) t_i (for kAxisSign = -1).
template <class S>
std::vector<LinkPose<S>> link_poses(int links, int r, const S* q) {
  using std::cos;
  using std::sin;
  const double toward_head = -kAxisSign;  // +1: t_i points to the head end
  const S half(0.5 * toward_head);  // in S: a complex S takes no double factors
  std::vector<LinkPose<S>> pose(links);
  pose[r] = {q[0], q[1], q[2]};
  // Tailwards: link i+1 hangs from the tail end of link i, turned by phi_i.
  for (int i = r; i + 1 < links; ++i) {
    const S tail_x = pose[i].x - half * cos(pose[i].angle);
    const S tail_y = pose[i].y - half * sin(pose[i].angle);
    const S angle = pose[i].angle + q[3 + i];
    pose[i + 1] = {tail_x - half * cos(angle), tail_y - half * sin(angle), angle};
  }
  // Headwards: link i-1 hangs from the head end of link i, turned by -phi_{i-1}.
  for (int i = r; i > 0; --i) {
    const S head_x = pose[i].x + half * cos(pose[i].angle);
    const S head_y = pose[i].y + half * sin(pose[i].angle);
    const S angle = pose[i].angle - q[3 + i - 1];
    pose[i - 1] = {head_x + half * cos(angle), head_y + half * sin(angle), angle};
  }
  return pose;
}

// J_i = d(x_i, y_i, angle_i)/dq for every link, by forward-mode automatic differentiation.
inline std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> link_jacobians(int links, int r, const Eigen::VectorXd& q) {
  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  const int m = links + 2;
  std::vector<AD> qs(m);
  for (int j = 0; j < m; ++j) qs[j] = AD(q[j], m, j);
  const auto pose = link_poses<AD>(links, r, qs.data());
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> jac(links, Eigen::Matrix<double, 3, Eigen::Dynamic>(3, m));
  for (int i = 0; i < links; ++i) {
    auto row = [&](const AD& s) {
      Eigen::VectorXd d = Eigen::VectorXd::Zero(m);
      if (s.derivatives().size() == m) d = s.derivatives();
      return d;
    };
    jac[i].row(0) = row(pose[i].x).transpose();
    jac[i].row(1) = row(pose[i].y).transpose();
    jac[i].row(2) = row(pose[i].angle).transpose();
  }
  return jac;
}

// Per-link drag matrix diag(c_t t t^T + c_n n n^T, c_n / 12) in world axes (l = c_t = 1).
inline Eigen::Matrix3d link_drag(double angle, double drag_ratio) {
  const Eigen::Vector2d t(std::cos(angle), std::sin(angle)), n(-std::sin(angle), std::cos(angle));
  Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
  D.topLeftCorner<2, 2>() = t * t.transpose() + drag_ratio * n * n.transpose();
  D(2, 2) = drag_ratio / 12.0;
  return D;
}

// Resistance matrix in world coordinates qdot = (xdot, ydot, thetadot, phidot).
inline Eigen::MatrixXd world_resistance(int links, int r, const Eigen::VectorXd& q, double drag_ratio) {
  const auto jac = link_jacobians(links, r, q);
  const auto pose = link_poses<double>(links, r, q.data());
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(links + 2, links + 2);
  for (int i = 0; i < links; ++i) R += jac[i].transpose() * link_drag(pose[i].angle, drag_ratio) * jac[i];
  return R;
}

// qdot in world coordinates for joint torques tau: R_w qdot = (0, 0, 0, tau).
inline Eigen::VectorXd world_velocity(int links, int r, const Eigen::VectorXd& q, const Eigen::VectorXd& tau,
                                      double drag_ratio) {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(links + 2);
  b.tail(links - 1) = tau;
  return world_resistance(links, r, q, drag_ratio).llt().solve(b);
}

// Viscous dissipation sum_i (u_i, w_i) . D_i (u_i, w_i) of the link motions J_i qdot.
inline double dissipation(int links, int r, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, double drag_ratio) {
  const auto jac = link_jacobians(links, r, q);
  const auto pose = link_poses<double>(links, r, q.data());
  double sum = 0.0;
  for (int i = 0; i < links; ++i) {
    const Eigen::Vector3d g = jac[i] * qdot;
    sum += g.dot(link_drag(pose[i].angle, drag_ratio) * g);
  }
  return sum;
}

}  // namespace swimcont::nlink::reference

namespace swimcont::nlink::reference {

// The body-frame resistance problem in any scalar type S (long double for a more accurate
// truth than double, std::complex<long double> for complex-step derivatives): the link poses
// from the chain walk above (base at the origin, angle 0), each link's velocity map written
// out from them (u_i = v + thetadot J rho_i + sum over joints k behind link i, seen from r, of
// +-phidot_k J (rho_i - P_k), P_k the joint's end point), R = sum_i J_i^T diag(C_i, c_n/12) J_i,
// and R xi = (0, tau) solved by a symmetric elimination without pivoting or conjugation (R is
// positive definite), so that complex steps pass through it analytically. O(N^3), for tests.
template <class S>
std::vector<S> body_velocity(int links, int r, const std::vector<S>& phi, const std::vector<S>& tau, const S& drag_ratio) {
  using std::cos;
  using std::sin;
  const int m = links + 2;
  std::vector<S> q(m, S(0));
  for (int k = 0; k + 1 < links; ++k) q[3 + k] = phi[k];
  const auto pose = link_poses<S>(links, r, q.data());
  const double toward_head = -kAxisSign;
  // Joint k joins links k and k+1: the tail end of link k.
  std::vector<S> px(links - 1), py(links - 1);
  for (int k = 0; k + 1 < links; ++k) {
    px[k] = pose[k].x - S(0.5 * toward_head) * cos(pose[k].angle);
    py[k] = pose[k].y - S(0.5 * toward_head) * sin(pose[k].angle);
  }
  std::vector<S> R(m * m, S(0));
  std::vector<S> Jx(m), Jy(m), Jw(m);
  for (int i = 0; i < links; ++i) {
    std::fill(Jx.begin(), Jx.end(), S(0));
    std::fill(Jy.begin(), Jy.end(), S(0));
    std::fill(Jw.begin(), Jw.end(), S(0));
    Jx[0] = S(1);
    Jy[1] = S(1);
    Jx[2] = -pose[i].y;
    Jy[2] = pose[i].x;
    Jw[2] = S(1);
    for (int k = 0; k + 1 < links; ++k) {
      // Link i turns with joint k when it lies beyond k seen from r: +1 tailwards, -1 headwards.
      const double turn = (k >= r && i > k) ? 1.0 : (k < r && i <= k) ? -1.0 : 0.0;
      if (turn == 0.0) continue;
      Jx[3 + k] = S(-turn) * (pose[i].y - py[k]);
      Jy[3 + k] = S(turn) * (pose[i].x - px[k]);
      Jw[3 + k] = S(turn);
    }
    const S c = cos(pose[i].angle), s = sin(pose[i].angle);
    const S cxx = c * c + drag_ratio * s * s, cxy = (S(1) - drag_ratio) * c * s, cyy = s * s + drag_ratio * c * c;
    const S cw = drag_ratio / S(12);
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b)
        R[a * m + b] += Jx[a] * (cxx * Jx[b] + cxy * Jy[b]) + Jy[a] * (cxy * Jx[b] + cyy * Jy[b]) + Jw[a] * cw * Jw[b];
  }
  std::vector<S> x(m, S(0));
  for (int k = 0; k + 1 < links; ++k) x[3 + k] = tau[k];
  for (int j = 0; j < m; ++j) {  // symmetric Gaussian elimination
    for (int i = j + 1; i < m; ++i) {
      const S factor = R[i * m + j] / R[j * m + j];
      for (int l = j; l < m; ++l) R[i * m + l] -= factor * R[j * m + l];
      x[i] -= factor * x[j];
    }
  }
  for (int j = m - 1; j >= 0; --j) {
    for (int l = j + 1; l < m; ++l) x[j] -= R[j * m + l] * x[l];
    x[j] /= R[j * m + j];
  }
  return x;
}

// Joint torques of nlink::joint_torques in the scalar S (only the spring term depends on phi).
template <class S>
std::vector<S> torques(int joints, double t, const std::vector<S>& phi, const double* p) {
  const ParameterLayout at{joints};
  std::vector<S> tau(joints);
  for (int j = 0; j < joints; ++j)
    tau[j] = S(p[at.amplitude(j)] * std::sin(p[at.omega] * t + p[at.phase(j)] - j * p[at.psi])) -
             S(p[at.stiffness(j)]) * phi[j];
  return tau;
}

}  // namespace swimcont::nlink::reference
