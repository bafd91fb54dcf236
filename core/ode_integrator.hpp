// Time integration: an adaptive Dormand-Prince 5(4) method with dense output, from
// Boost.Odeint (a well-kept, header-only library in Debian's libboost-dev), so that output
// times never shorten the steps. Used by `simulate`, by shooting and by the Floquet checks.
#pragma once

#include "core/model.hpp"

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace swimcont {

struct IntegratorOptions {
  double relative_tolerance = 1e-10;
  double absolute_tolerance = 1e-12;
  double initial_step = 1e-3;
  long max_steps = 50'000'000;  // over the whole call; beyond it the integration fails
};

// y' = F(t, y) on plain arrays.
using OdeSystem = std::function<void(double t, const double* y, double* dydt)>;
// Called at each requested output time with the state there.
using OdeObserver = std::function<void(double t, const Eigen::VectorXd& y)>;

// Integrates from (times.front(), y) through the increasing output times; y ends at times.back().
// Throws NumericalError when the step size collapses or max_steps is exceeded.
void integrate(const OdeSystem& system, Eigen::VectorXd& y, const std::vector<double>& times,
               const OdeObserver& observer, const IntegratorOptions& options = {});

// The model's flow z(t1) from z(t0) = z0, with the monodromy dz(t1)/dz0 when asked
// (integrating the variational equations Y' = f_z Y, Y(t0) = I, alongside).
struct Flow {
  Eigen::VectorXd state;
  Eigen::MatrixXd sensitivity;  // empty unless requested
};
Flow integrate_flow(const Model& model, const Eigen::VectorXd& p, const Eigen::VectorXd& z0, double t0, double t1,
                    bool with_sensitivity, const IntegratorOptions& options = {});

}  // namespace swimcont
