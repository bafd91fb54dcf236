#include "core/floquet.hpp"

#include "core/errors.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace swimcont {

namespace {

// Eigen-decomposition of a map Jacobian; multipliers are its eigenvalues raised to `power`
// (1 for a monodromy, 2 for a half map), sorted by decreasing modulus. Ties (a complex pair,
// or +-mu of a half map) are ordered by decreasing imaginary part, then real part, so the
// order is reproducible.
FloquetMultipliers decompose(const Eigen::MatrixXd& map_jacobian, int power) {
  if (map_jacobian.rows() != map_jacobian.cols()) throw Error("Floquet multipliers: the matrix must be square");
  if (!map_jacobian.allFinite()) throw NumericalError("Floquet multipliers: the map Jacobian is not finite");
  const Eigen::Index n = map_jacobian.rows();
  Eigen::EigenSolver<Eigen::MatrixXd> eigen(map_jacobian, true);
  if (eigen.info() != Eigen::Success) throw NumericalError("Floquet multipliers: the eigenvalue iteration failed");
  const Eigen::VectorXcd lambda = eigen.eigenvalues();
  const Eigen::MatrixXcd vectors = eigen.eigenvectors();
  Eigen::VectorXcd mu(n);
  for (Eigen::Index i = 0; i < n; ++i) mu[i] = power == 2 ? lambda[i] * lambda[i] : lambda[i];
  std::vector<Eigen::Index> order(n);
  std::iota(order.begin(), order.end(), 0);
  const double tie = 1e-12;
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    const double ma = std::abs(mu[a]), mb = std::abs(mu[b]);
    if (std::abs(ma - mb) > tie * std::max(1.0, std::max(ma, mb))) return ma > mb;
    if (lambda[a].imag() != lambda[b].imag()) return lambda[a].imag() > lambda[b].imag();
    return lambda[a].real() > lambda[b].real();
  });
  FloquetMultipliers result;
  result.values.resize(n);
  result.map_eigenvalues.resize(n);
  result.vectors.resize(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    result.values[i] = mu[order[i]];
    result.map_eigenvalues[i] = lambda[order[i]];
    result.vectors.col(i) = vectors.col(order[i]);
  }
  return result;
}

}  // namespace

double FloquetMultipliers::largest_modulus() const {
  return values.size() == 0 ? 0.0 : values.cwiseAbs().maxCoeff();
}

bool FloquetMultipliers::stable(double tolerance) const {
  for (Eigen::Index i = 0; i < values.size(); ++i)
    if (std::abs(values[i]) > 1.0 + tolerance) return false;
  return true;
}

FloquetMultipliers floquet_multipliers(const Eigen::MatrixXd& monodromy) { return decompose(monodromy, 1); }

FloquetMultipliers floquet_multipliers_of_map(const Eigen::MatrixXd& map, bool half_map) {
  return half_map ? floquet_multipliers_from_half_map(map) : floquet_multipliers(map);
}

FloquetMultipliers floquet_multipliers_from_half_map(const Eigen::MatrixXd& half_map_jacobian) {
  return decompose(half_map_jacobian, 2);
}

}  // namespace swimcont
