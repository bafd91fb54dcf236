// The chain both formulations of the N-link swimmer share (nlink_swimmer.hpp, the recursive
// one, and nlink_dense.hpp, the dense reference): the conventions and parameter layout, the
// drag law's constants, and LinkChain, the chain's set-up (sizes, reference link, which links
// a joint moves) and its body-frame geometry per shape. See docs/model.md.
//
// Dimensionless units: link length l = 1, tangential drag c_t = 1, normal drag
// c_n = drag_ratio (paper: 2), rotational drag c_n l^3 / 12 about the link centre.
//
// Numbering and signs (established against the paper in tests/nlink_model_test.cpp):
//  - links 1..N from head to tail; joint i joins links i and i+1;
//  - phi_i = theta_{i+1} - theta_i (counter-clockwise positive, paper Fig. new_sketch),
//    the same chain convention for every N, three links included;
//  - theta_i is the angle of link i's unit axis t_i, which points towards the head (from
//    joint i to joint i-1), kAxisSign = -1 below; n_i = J t_i (t_i turned by +90 degrees).
//  - the body frame is the reference link r: origin at its centre, x along t_r.
//
// Internally links are 0-based (0..N-1), joint k joins links k and k+1 (k = 0..N-2).
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace swimcont::nlink {

// +1: t_i points from the head end of link i to its tail end; -1: towards the head.
// -1 reproduces the paper's sign of d in case 1 (d < 0, "towards joint 2").
inline constexpr double kAxisSign = -1.0;

// Parameter vector layout, shared by the plugin, the tests and the docs:
// (omega, drag_ratio, psi, A_1..A_{N-1}, k_1..k_{N-1}, gamma_1..gamma_{N-1}).
struct ParameterLayout {
  int joints;
  static constexpr int omega = 0;
  static constexpr int drag_ratio = 1;
  static constexpr int psi = 2;
  int amplitude(int joint) const { return 3 + joint; }                 // joint 0-based
  int stiffness(int joint) const { return 3 + joints + joint; }
  int phase(int joint) const { return 3 + 2 * joints + joint; }
  int count() const { return 3 + 3 * joints; }
};

// Reference link (1-based) for the structural option body_link: 0 means the middle link
// for odd N and the head for even N (the paper's choices for N = 3 and N = 6).
inline int resolve_body_link(int links, int body_link_option) {
  if (links < 2) throw std::invalid_argument("the swimmer needs at least 2 links, got " + std::to_string(links));
  if (body_link_option < 0 || body_link_option > links)
    throw std::invalid_argument("body_link must be 0 (auto) or a link number in 1.." + std::to_string(links) +
                                ", got " + std::to_string(body_link_option));
  if (body_link_option != 0) return body_link_option;
  return links % 2 == 1 ? (links + 1) / 2 : 1;
}

// Joint torques tau_i = A_i sin(omega t + gamma_i - (i-1) psi) - k_i phi_i (paper eq. 6 with
// the six-link phase lag of case 7); i 1-based here, 0-based `joint` in code.
// forcing_phase is the sine's argument, shared with the derivatives' cosines.
inline double forcing_phase(const ParameterLayout& at, int joint, double t, const double* p) {
  return p[at.omega] * t + p[at.phase(joint)] - joint * p[at.psi];
}
inline void joint_torques(int joints, double t, const double* phi, const double* p, double* tau) {
  const ParameterLayout at{joints};
  for (int j = 0; j < joints; ++j)
    tau[j] = p[at.amplitude(j)] * std::sin(forcing_phase(at, j, t, p)) - p[at.stiffness(j)] * phi[j];
}

// The drag law's constants in the units above (paper eq. 1): c_t, and the rotational drag of a
// link about its centre for c_n = drag_ratio.
inline constexpr double kTangentialDrag = 1.0;
inline constexpr double rotational_drag(double drag_ratio) { return drag_ratio / 12.0; }

// The chain of N links for a fixed number of links (FixedLinks = Eigen::Dynamic: any N; a
// compile-time N gives fixed-size Eigen types and loop counts), the base of both
// formulations: its sizes, its reference link r, which links each joint moves, and the
// body-frame geometry of a shape phi (update_shape). The derived class caches its work per
// shape through shape_cached / cache_shape; the cache makes an instance single-threaded.
template <int FixedLinks = Eigen::Dynamic>
class LinkChain {
 protected:
  static constexpr bool kDynamic = FixedLinks == Eigen::Dynamic;
  static constexpr int kLinks = FixedLinks;
  static constexpr int kJoints = kDynamic ? Eigen::Dynamic : FixedLinks - 1;
  static constexpr int kGeneralized = kDynamic ? Eigen::Dynamic : FixedLinks + 2;

 public:
  using LinkVector = Eigen::Matrix<double, kLinks, 1>;
  using JointVector = Eigen::Matrix<double, kJoints, 1>;
  using GeneralizedVector = Eigen::Matrix<double, kGeneralized, 1>;
  using ResistanceMatrix = Eigen::Matrix<double, kGeneralized, kGeneralized>;
  using Points = Eigen::Matrix<double, 2, kLinks>;

  int links() const { return n_links_; }
  int joints() const { return n_joints_; }
  int generalized_dimension() const { return n_gen_; }
  int reference_link() const { return reference_ + 1; }  // 1-based
  ParameterLayout layout() const { return {n_joints_}; }

  // Joint k (0-based) moves the links on its far side from the reference link, its
  // "distal" links: k+1..N-1 (sign +1, they turn by +dphi_k) when k >= r, 0..k (sign -1)
  // when k < r. sigma(i, k) = d beta_i / d phi_k.
  // The static forms take the reference link r, a compile-time constant in the dense
  // formulation's small-chain kernels (nlink_dense.hpp), so that the zeros fold away.
  static constexpr double joint_sign(int r, int k) { return k >= r ? 1.0 : -1.0; }
  static constexpr bool is_distal(int r, int i, int k) { return k >= r ? i > k : i <= k; }
  double joint_sign(int k) const { return joint_sign(reference_, k); }
  bool is_distal(int i, int k) const { return is_distal(reference_, i, k); }
  double sigma(int i, int k) const { return is_distal(i, k) ? joint_sign(k) : 0.0; }

  // Body-frame shape: link angles beta_i (relative to the reference link) and link centres
  // rho_i (relative to the reference centre). beta has N entries, centres 2N (x0, y0, x1, ...).
  void body_frame_links(const double* phi, double* beta, double* centres) const {
    update_shape(phi);
    for (int i = 0; i < n_links_; ++i) {
      beta[i] = beta_[i];
      centres[2 * i] = centre_(0, i);
      centres[2 * i + 1] = centre_(1, i);
    }
  }

 protected:
  // links: N >= 2; body_link: 1-based reference link, 0 = auto (resolve_body_link); `name`
  // (the derived class's) for the message when a compile-time N is given another N.
  LinkChain(int links, int body_link_option, const char* name)
      : n_links_(links), n_joints_(links - 1), n_gen_(links + 2),
        reference_(resolve_body_link(links, body_link_option) - 1) {
    if (!kDynamic && links != FixedLinks)
      throw std::invalid_argument(std::string(name) + "<" + std::to_string(FixedLinks) + "> built with " +
                                  std::to_string(links) + " links");
    beta_.resize(n_links_);
    tangent_.resize(2, n_links_);
    normal_.resize(2, n_links_);
    centre_.resize(2, n_links_);
    joint_.resize(2, n_joints_);
    cached_phi_.assign(n_joints_, std::nan(""));
  }

  int links_count() const {
    if constexpr (kDynamic) return n_links_;
    else return FixedLinks;
  }
  int joints_count() const { return links_count() - 1; }

  // Link angles, axes, centres and joint positions in the body frame. `Reference`: an int, or
  // the reference link as a std::integral_constant (the loops then have constant bounds).
  void update_shape(const double* phi) const { update_shape(phi, reference_); }
  template <class Reference>
  void update_shape(const double* phi, Reference reference) const {
    const int r = reference, N = links_count();
    auto set_axes = [this](int i, double c, double s) {
      tangent_(0, i) = c;
      tangent_(1, i) = s;
      normal_(0, i) = -s;
      normal_(1, i) = c;
    };
    // beta_r = 0: cos 1 and sin 0 exactly, without the trigonometric calls (the same bits).
    beta_[r] = 0.0;
    set_axes(r, 1.0, 0.0);
    for (int i = r + 1; i < N; ++i) {
      beta_[i] = beta_[i - 1] + phi[i - 1];
      set_axes(i, std::cos(beta_[i]), std::sin(beta_[i]));
    }
    for (int i = r - 1; i >= 0; --i) {
      beta_[i] = beta_[i + 1] - phi[i];
      set_axes(i, std::cos(beta_[i]), std::sin(beta_[i]));
    }
    // Joint k sits at the kAxisSign end of link k: P_k = rho_k + (kAxisSign / 2) t_k = rho_{k+1} - (kAxisSign / 2) t_{k+1}.
    const double half = 0.5 * kAxisSign;
    centre_.col(r).setZero();
    for (int i = r + 1; i < N; ++i) centre_.col(i) = centre_.col(i - 1) + half * (tangent_.col(i - 1) + tangent_.col(i));
    for (int i = r - 1; i >= 0; --i) centre_.col(i) = centre_.col(i + 1) - half * (tangent_.col(i) + tangent_.col(i + 1));
    for (int k = 0; k + 1 < N; ++k) joint_.col(k) = centre_.col(k) + half * tangent_.col(k);
  }

  // True when (phi, drag_ratio) is the shape the derived class last prepared; else the cache
  // is cleared, so that a throw before cache_shape leaves no stale entry.
  bool shape_cached(const double* phi, double drag_ratio) const {
    bool same = drag_ratio == cached_drag_ratio_;
    for (int k = 0; k < n_joints_ && same; ++k) same = phi[k] == cached_phi_[k];
    if (!same) cached_drag_ratio_ = std::nan("");
    return same;
  }
  void cache_shape(const double* phi, double drag_ratio) const {
    for (int k = 0; k < n_joints_; ++k) cached_phi_[k] = phi[k];
    cached_drag_ratio_ = drag_ratio;
  }

  int n_links_, n_joints_, n_gen_, reference_;

  // The geometry of the last shape (mutable: evaluations are logically const).
  mutable LinkVector beta_;
  mutable Points tangent_, normal_, centre_;
  mutable Eigen::Matrix<double, 2, kJoints> joint_;

 private:
  mutable std::vector<double> cached_phi_;
  mutable double cached_drag_ratio_ = std::nan("");
};

}  // namespace swimcont::nlink
