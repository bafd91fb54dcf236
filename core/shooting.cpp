#include "core/shooting.hpp"

#include "core/errors.hpp"

#include <Eigen/LU>

#include <cmath>

namespace swimcont {

ShootingResult shoot_periodic_orbit(const Model& model, const Eigen::VectorXd& p, const Eigen::VectorXd& z0_guess,
                                    OrbitSymmetry symmetry, const ShootingOptions& options) {
  const int n = model.state_dimension();
  if (z0_guess.size() != n) throw Error("shooting: the initial guess has the wrong length");
  Eigen::VectorXd sign = Eigen::VectorXd::Ones(n);
  double duration = model.period(p);
  if (symmetry == OrbitSymmetry::half_period) {
    if (!model.symmetry_sign())
      throw Error("model '" + model.name() + "' declares no symmetry: a half-period (symmetric) orbit is undefined");
    sign = *model.symmetry_sign();
    duration *= 0.5;
  }
  const Eigen::VectorXd offset = winding_offset(model, options.winding);
  if ((offset.array() != 0.0).any() && symmetry == OrbitSymmetry::half_period)
    throw Error("shooting: a rotating orbit (nonzero winding) cannot be computed on half a period");
  // The period map P(z0) = B z(duration; z0) and its Jacobian B dz(duration)/dz0.
  auto map = [&](const Eigen::VectorXd& z0, Eigen::VectorXd& image, Eigen::MatrixXd& jacobian) {
    Flow flow = integrate_flow(model, p, z0, 0.0, duration, true, options.integrator);
    image = sign.cwiseProduct(flow.state);
    jacobian = sign.asDiagonal() * flow.sensitivity;
  };
  ShootingResult result;
  Eigen::VectorXd z = z0_guess, image;
  Eigen::MatrixXd jacobian;
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  for (int it = 0; it < options.max_iterations; ++it) {
    map(z, image, jacobian);
    result.initial_state = z;
    result.map_jacobian = jacobian;
    const Eigen::VectorXd defect = image - offset - z;
    if (!defect.allFinite()) return result;
    const double scale = 1.0 + z.lpNorm<Eigen::Infinity>();
    if (defect.lpNorm<Eigen::Infinity>() <= options.tolerance * scale) {
      result.converged = true;
      return result;
    }
    // Newton on G(z0) = P(z0) - z0, G' = DP - I.
    const Eigen::VectorXd step = (jacobian - identity).partialPivLu().solve(-defect);
    if (!step.allFinite()) return result;
    z += step;
    result.iterations = it + 1;
    if (step.lpNorm<Eigen::Infinity>() <= options.tolerance * scale) {
      map(z, image, jacobian);
      result.initial_state = z;
      result.map_jacobian = jacobian;
      result.converged = true;
      return result;
    }
  }
  return result;
}

}  // namespace swimcont
