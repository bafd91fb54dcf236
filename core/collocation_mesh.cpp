#include "core/collocation_mesh.hpp"

#include "core/errors.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <string>

namespace swimcont {

namespace {

// Legendre polynomial P_m(x) and its derivative on [-1, 1], by the three-term recurrence.
void legendre(int m, double x, double& value, double& derivative) {
  double p_prev = 1.0, p = x;
  if (m == 0) {
    value = 1.0;
    derivative = 0.0;
    return;
  }
  for (int k = 2; k <= m; ++k) {
    const double p_next = ((2.0 * k - 1.0) * x * p - (k - 1.0) * p_prev) / k;
    p_prev = p;
    p = p_next;
  }
  value = p;
  derivative = m * (x * p - p_prev) / (x * x - 1.0);
}

// Gauss-Legendre points and weights on [0, 1]: Golub-Welsch (eigenvalues of the Jacobi
// matrix) for a start, then Newton on P_m for the last digits; weights from the classical
// formula 2 / ((1 - x^2) P_m'(x)^2), halved for [0, 1].
void gauss_legendre(int m, Eigen::VectorXd& points, Eigen::VectorXd& weights) {
  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(m, m);
  for (int k = 1; k < m; ++k) {
    const double beta = k / std::sqrt(4.0 * k * k - 1.0);
    jacobi(k, k - 1) = jacobi(k - 1, k) = beta;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(jacobi);
  Eigen::VectorXd x = eigen.eigenvalues();  // increasing
  points.resize(m);
  weights.resize(m);
  for (int i = 0; i < m; ++i) {
    double xi = x[i], value = 0.0, derivative = 0.0;
    for (int it = 0; it < 3; ++it) {
      legendre(m, xi, value, derivative);
      xi -= value / derivative;
    }
    legendre(m, xi, value, derivative);
    points[i] = 0.5 * (xi + 1.0);
    weights[i] = 1.0 / ((1.0 - xi * xi) * derivative * derivative);
  }
}

}  // namespace

CollocationMesh::CollocationMesh(int ntst, int ncol, double span) : ncol_(ncol) {
  if (ntst < 1) throw Error("collocation mesh: NTST must be at least 1 (got " + std::to_string(ntst) + ")");
  if (!(span > 0.0)) throw Error("collocation mesh: the span must be positive");
  points_.resize(ntst + 1);
  for (int j = 0; j <= ntst; ++j) points_[j] = span * j / ntst;
  points_.back() = span;
  build_reference();
}

CollocationMesh::CollocationMesh(std::vector<double> points, int ncol) : points_(std::move(points)), ncol_(ncol) {
  if (points_.size() < 2) throw Error("collocation mesh: at least two mesh points are needed");
  if (points_.front() != 0.0) throw Error("collocation mesh: the first mesh point must be 0");
  for (size_t j = 1; j < points_.size(); ++j)
    if (!(points_[j] > points_[j - 1]))
      throw Error("collocation mesh: mesh points must increase strictly (point " + std::to_string(j) + ")");
  build_reference();
}

CollocationMesh CollocationMesh::doubled() const {
  std::vector<double> points = points_;
  for (size_t i = 1; i < points_.size(); ++i) points.push_back(points_[i] + span());
  return CollocationMesh(points, ncol_);
}

void CollocationMesh::build_reference() {
  if (ncol_ < 2 || ncol_ > 7)
    throw Error("collocation mesh: NCOL must be in 2..7 (got " + std::to_string(ncol_) + ")");
  gauss_legendre(ncol_, gauss_points_, gauss_weights_);
  nodes_.resize(ncol_ + 1);
  for (int l = 0; l <= ncol_; ++l) nodes_[l] = static_cast<double>(l) / ncol_;
  basis_.resize(ncol_, ncol_ + 1);
  derivative_.resize(ncol_, ncol_ + 1);
  for (int c = 0; c < ncol_; ++c) {
    basis_.row(c) = basis(gauss_points_[c]).transpose();
    derivative_.row(c) = basis_derivative(gauss_points_[c]).transpose();
  }
  // The interpolant has degree ncol <= 2 ncol - 1, so Gauss quadrature integrates it exactly.
  node_weights_ = basis_.transpose() * gauss_weights_;
}

Eigen::VectorXd CollocationMesh::basis(double sigma) const {
  Eigen::VectorXd b(ncol_ + 1);
  basis(sigma, b.data());
  return b;
}

Eigen::VectorXd CollocationMesh::basis_derivative(double sigma) const {
  Eigen::VectorXd d(ncol_ + 1);
  basis_derivative(sigma, d.data());
  return d;
}

void CollocationMesh::basis(double sigma, double* b) const {
  for (int l = 0; l <= ncol_; ++l) {
    double v = 1.0;
    for (int m = 0; m <= ncol_; ++m)
      if (m != l) v *= (sigma - nodes_[m]) / (nodes_[l] - nodes_[m]);
    b[l] = v;
  }
}

void CollocationMesh::basis_derivative(double sigma, double* d) const {
  for (int l = 0; l <= ncol_; ++l) {
    double sum = 0.0;
    for (int k = 0; k <= ncol_; ++k) {
      if (k == l) continue;
      double v = 1.0 / (nodes_[l] - nodes_[k]);
      for (int m = 0; m <= ncol_; ++m)
        if (m != l && m != k) v *= (sigma - nodes_[m]) / (nodes_[l] - nodes_[m]);
      sum += v;
    }
    d[l] = sum;
  }
}

int CollocationMesh::locate(double s, double& sigma) const {
  const int n = ntst();
  // First mesh point strictly above s, minus one: the interval [points_j, points_{j+1}) holding s.
  auto it = std::upper_bound(points_.begin(), points_.end(), s);
  int j = static_cast<int>(it - points_.begin()) - 1;
  j = std::clamp(j, 0, n - 1);
  sigma = (s - points_[j]) / width(j);
  return j;
}

}  // namespace swimcont
