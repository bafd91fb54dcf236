#include "core/starting_orbit.hpp"

#include <vector>

namespace swimcont {

Eigen::VectorXd orbit_from_initial_state(const CollocationSystem& system, const Eigen::VectorXd& p,
                                         const Eigen::VectorXd& z0, int transient_periods,
                                         const IntegratorOptions& options) {
  const Model& model = system.model();
  const int n = model.state_dimension();
  const double T = model.period(p);
  Eigen::VectorXd z = z0;
  if (transient_periods > 0) z = integrate_flow(model, p, z0, 0.0, transient_periods * T, false, options).state;
  // The forcing is T-periodic, so the orbit through z at t = kT is sampled from t = 0 on.
  const std::vector<double> nodes = system.node_times();
  std::vector<double> times{0.0};
  for (double s : nodes)
    if (s > 0.0) times.push_back(s * T);
  Eigen::VectorXd u(system.size());
  size_t next = 0;
  OdeSystem rhs = [&](double t, const double* y, double* dy) { model.rhs(t, y, p.data(), dy); };
  Eigen::VectorXd y = z;
  integrate(rhs, y, times, [&](double t, const Eigen::VectorXd& state) {
    // nodes are in increasing order; node 0 is s = 0
    while (next < nodes.size() && std::abs(nodes[next] * T - t) <= 1e-12 * (1.0 + t)) {
      u.segment(static_cast<Eigen::Index>(next) * n, n) = state;
      ++next;
    }
  }, options);
  return u;
}

}  // namespace swimcont
