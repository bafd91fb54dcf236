// Floquet multipliers of a periodic orbit from the Jacobian of its period map.
#pragma once

#include <Eigen/Core>

#include <complex>
#include <vector>

namespace swimcont {

struct FloquetMultipliers {
  // Sorted by decreasing modulus; eigenvectors column by column in the same order.
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;
  // Eigenvalues of the map Jacobian they came from, same order: equal to `values` for a
  // monodromy, eig(DP) for a half map (their signs tell a pitchfork, eig(DP) = -1, from a
  // fold, +1: docs/theory.md section 5).
  Eigen::VectorXcd map_eigenvalues;
  double largest_modulus() const;
  // Stable when every |mu| <= 1 + tolerance (a multiplier on the unit circle, as at a
  // bifurcation, is not counted as unstable).
  bool stable(double tolerance = 1e-9) const;
};

// Eigen-decomposition of a full-period monodromy matrix.
FloquetMultipliers floquet_multipliers(const Eigen::MatrixXd& monodromy);
// From the half-period map Jacobian DP of a symmetric orbit: multipliers are eig(DP)^2,
// eigenvectors those of DP.
FloquetMultipliers floquet_multipliers_from_half_map(const Eigen::MatrixXd& half_map_jacobian);
// Either, as CollocationSystem::period_map_jacobian gives the map: the half map DP for a
// symmetric orbit on half a period (half_map), else the monodromy.
FloquetMultipliers floquet_multipliers_of_map(const Eigen::MatrixXd& map, bool half_map);

}  // namespace swimcont
