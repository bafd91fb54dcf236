// CollocationMesh: NTST mesh intervals on the normalised time s in [0, span] (span = 1 for a
// full period, 1/2 for the symmetric half-period problem), NCOL Gauss-Legendre collocation
// points per interval, and the NCOL + 1 equally spaced Lagrange nodes per interval that carry
// the unknowns (AUTO-07p's choice). Mesh adaptation equidistributes an error estimate.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace swimcont {

class CollocationMesh {
 public:
  // A uniform mesh.
  CollocationMesh(int ntst, int ncol, double span = 1.0);
  // A mesh with the given interval boundaries (increasing, from 0 to span).
  CollocationMesh(std::vector<double> points, int ncol);

  int ntst() const { return static_cast<int>(points_.size()) - 1; }
  int ncol() const { return ncol_; }
  double span() const { return points_.back(); }
  const std::vector<double>& points() const { return points_; }  // ntst + 1 mesh points
  double width(int j) const { return points_[j + 1] - points_[j]; }
  // The full-period mesh of a half-period one: the same intervals repeated on [span, 2 span]
  // (a symmetric orbit extended by its symmetry, docs/theory.md section 5).
  CollocationMesh doubled() const;

  // Reference interval [0, 1]: Gauss points, Gauss weights, node positions (ncol + 1, equally spaced).
  const Eigen::VectorXd& gauss_points() const { return gauss_points_; }
  const Eigen::VectorXd& gauss_weights() const { return gauss_weights_; }
  const Eigen::VectorXd& nodes() const { return nodes_; }
  // basis(c, l): l-th Lagrange node polynomial at Gauss point c; derivative(c, l): its d/dsigma.
  const Eigen::MatrixXd& basis_at_gauss() const { return basis_; }
  const Eigen::MatrixXd& derivative_at_gauss() const { return derivative_; }
  // Lagrange basis values (ncol + 1) and derivatives at an arbitrary sigma in [0, 1].
  Eigen::VectorXd basis(double sigma) const;
  Eigen::VectorXd basis_derivative(double sigma) const;
  // The same into values[0..ncol], without allocating (orbit evaluation at many points).
  void basis(double sigma, double* values) const;
  void basis_derivative(double sigma, double* values) const;
  // Weights of the exact quadrature of the degree-ncol interpolant over [0, 1], per node.
  const Eigen::VectorXd& node_quadrature_weights() const { return node_weights_; }

  // Interval containing s (clamped to [0, ntst - 1]) and the local coordinate sigma in [0, 1].
  int locate(double s, double& sigma) const;

 private:
  void build_reference();
  std::vector<double> points_;
  int ncol_;
  Eigen::VectorXd gauss_points_, gauss_weights_, nodes_, node_weights_;
  Eigen::MatrixXd basis_, derivative_;
};

}  // namespace swimcont
