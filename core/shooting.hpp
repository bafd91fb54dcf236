// Shooting: periodic orbits as fixed points of the period map, found by Newton with the
// monodromy from the variational equations. An independent check of the collocation results.
#pragma once

#include "core/collocation.hpp"
#include "core/model.hpp"
#include "core/ode_integrator.hpp"

#include <Eigen/Core>

namespace swimcont {

struct ShootingOptions {
  double tolerance = 1e-11;
  int max_iterations = 30;
  IntegratorOptions integrator{1e-12, 1e-13, 1e-4};
  // A rotating orbit, z(T) = z(0) + winding_offset(model, winding) (full period only; empty: none).
  Eigen::VectorXi winding;
};

struct ShootingResult {
  bool converged = false;
  int iterations = 0;
  Eigen::VectorXd initial_state;    // z(0) on the orbit
  Eigen::MatrixXd map_jacobian;     // monodromy (none) or DP = S dz(T/2)/dz(0) (half_period)
};

// Newton on P(z0) - c - z0 = 0 (c the winding's offset), with P(z0) = z(T; z0) for none and S z(T/2; z0) for half_period.
ShootingResult shoot_periodic_orbit(const Model& model, const Eigen::VectorXd& p, const Eigen::VectorXd& z0_guess,
                                    OrbitSymmetry symmetry, const ShootingOptions& options = {});

}  // namespace swimcont
