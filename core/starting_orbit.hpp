// Starting orbits for collocation: from a state integrated forward until
// the transient has died out, sampled at the collocation nodes and refined by Newton.
#pragma once

#include "core/collocation.hpp"
#include "core/ode_integrator.hpp"

#include <Eigen/Core>

namespace swimcont {

// Node values of the trajectory through z0 at t = 0 after `transient_periods` forcing periods
// (the state at the end of the transient is the orbit's value at s = 0).
Eigen::VectorXd orbit_from_initial_state(const CollocationSystem& system, const Eigen::VectorXd& p,
                                         const Eigen::VectorXd& z0, int transient_periods,
                                         const IntegratorOptions& options = {});

}  // namespace swimcont
