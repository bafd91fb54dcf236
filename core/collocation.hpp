// CollocationSystem: the periodic-orbit boundary-value problem of a forced ODE, discretised
// by orthogonal collocation (methods.md 1-2). With T = 2 pi / omega and t = T s,
//   dz/ds = T f(T s, z, p),  s in [0, span],  z(span) = B z(0),
// where span = 1, B = I for a full period, and span = 1/2, B = S (the model's symmetry
// sign) for a symmetric orbit z(t + T/2) = S z(t) computed on half a period (methods.md 3).
// Forced: no phase condition; the system is square, n * NTST * NCOL equations and unknowns.
//
// Unknown layout: for interval j = 0..NTST-1 and node l = 0..NCOL-1, the n values of z at
// node l of interval j, at offset n * (j * NCOL + l). The right end of the last interval is
// not stored: it is B times the first node (periodicity by construction).
#pragma once

#include "core/collocation_mesh.hpp"
#include "core/model.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <functional>
#include <vector>

namespace swimcont {

enum class OrbitSymmetry {
  none,         // full period, z(1) = z(0)
  half_period,  // symmetric orbit on [0, 1/2], z(1/2) = S z(0)
};

class CollocationSystem {
 public:
  // Throws Error if half_period is asked of a model without symmetry.
  CollocationSystem(const Model& model, CollocationMesh mesh, OrbitSymmetry symmetry);

  const Model& model() const { return *model_; }
  const CollocationMesh& mesh() const { return mesh_; }
  OrbitSymmetry symmetry() const { return symmetry_; }
  int state_dimension() const { return n_; }
  int size() const { return size_; }  // unknowns = equations

  // Collocation residual r(u, p).
  void residual(const Eigen::VectorXd& u, const Eigen::VectorXd& p, Eigen::VectorXd& r) const;

  // Residual and Jacobian at (u, p), assembled into `jacobian`, whose sparsity pattern is
  // built on the first call and then only its values are overwritten (so a solver's symbolic
  // factorisation can be reused while the mesh is unchanged).
  // Without border (free_parameter < 0): jacobian is size x size.
  // With border (free_parameter >= 0): jacobian is (size + 1) x (size + 1): column `size` holds
  // dr/dp[free_parameter] (at fixed s: omega enters through T and t = T s), row `size` holds
  // border_row (length size + 1, dense); residual has length size (the caller appends its own).
  void linearise(const Eigen::VectorXd& u, const Eigen::VectorXd& p, int free_parameter,
                 const Eigen::VectorXd* border_row, Eigen::SparseMatrix<double>& jacobian,
                 Eigen::VectorXd& residual) const;

  // dr/dp[k] at fixed s (dense column), for every k at once: size x parameter_count.
  Eigen::MatrixXd parameter_derivatives(const Eigen::VectorXd& u, const Eigen::VectorXd& p) const;

  // Jacobian of the period map over the span from condensation of the collocation Jacobian
  // interval by interval (methods.md 2): for none, the monodromy M = dz(1)/dz(0); for
  // half_period, DP = S dz(1/2)/dz(0), whose eigenvalues squared are the Floquet multipliers.
  Eigen::MatrixXd period_map_jacobian(const Eigen::VectorXd& u, const Eigen::VectorXd& p) const;

  // The orbit at normalised time s in [0, 1] (beyond the span, by the symmetry: z(s + 1/2) = S z(s)).
  Eigen::VectorXd evaluate(const Eigen::VectorXd& u, double s) const;
  // Its derivative dz/ds.
  Eigen::VectorXd evaluate_derivative(const Eigen::VectorXd& u, double s) const;
  // Node values of a function of s (an initial guess).
  Eigen::VectorXd discretise(const std::function<Eigen::VectorXd(double)>& z_of_s) const;
  // The same orbit on another mesh or formulation (interpolation; half -> full extends by symmetry).
  Eigen::VectorXd transfer(const Eigen::VectorXd& u, const CollocationSystem& target) const;

  // Weights w (length size) such that sum_i w_i a_i b_i approximates the integral over [0, span]
  // of a(s) . b(s) ds, exact for the piecewise interpolants (the arclength inner product).
  const Eigen::VectorXd& inner_product_weights() const { return weights_; }
  // Normalised time of each node (length NTST * NCOL).
  std::vector<double> node_times() const;

 private:
  const Model* model_;
  CollocationMesh mesh_;
  OrbitSymmetry symmetry_;
  int n_ = 0;
  int size_ = 0;
  Eigen::VectorXd boundary_sign_;  // diagonal of B
  Eigen::VectorXd weights_;
  // Positions of each assembled entry in the CSC value array, fixed once the pattern exists.
  mutable std::vector<int> value_positions_;
  mutable bool pattern_bordered_ = false;
};

// Newton's method on the collocation equations alone (fixed parameters), for starting orbits.
struct NewtonOptions {
  double tolerance = 1e-10;   // on the max-norm of the update and of the residual
  int max_iterations = 20;
};
struct NewtonReport {
  bool converged = false;
  int iterations = 0;
  double residual_norm = 0.0;
  double update_norm = 0.0;
};
NewtonReport solve_collocation(const CollocationSystem& system, const Eigen::VectorXd& p, Eigen::VectorXd& u,
                               const NewtonOptions& options = {});

}  // namespace swimcont
