#include "core/starting_orbit.hpp"

#include "core/errors.hpp"

#include <cmath>
#include <vector>

namespace swimcont {

Eigen::VectorXd orbit_from_initial_state(const CollocationSystem& system, const Eigen::VectorXd& p,
                                         const Eigen::VectorXd& z0, int transient_periods,
                                         const IntegratorOptions& options) {
  const Model& model = system.model();
  const int n = model.state_dimension();
  const double T = model.period(p);
  if (!(T > 0.0) || !std::isfinite(T)) throw Error("the forcing period T = 2 pi / omega is not finite and positive");
  OdeSystem rhs = [&](double t, const double* y, double* dy) { model.rhs(t, y, p.data(), dy); };
  Eigen::VectorXd z = z0;
  if (transient_periods > 0) {
    // An output time at every period end: the step budget options.max_steps counts per period
    // (docs/user-guide.md, integrator.max_steps), not over the whole transient. Output times
    // never shorten the dense-output steps, so the end state is the same as with one interval.
    std::vector<double> ends(static_cast<size_t>(transient_periods) + 1);
    for (int k = 0; k < transient_periods; ++k) ends[static_cast<size_t>(k)] = k * T;
    ends.back() = transient_periods * T;
    if (integrate(rhs, z, ends, nullptr, options) == IntegrationOutcome::interrupted)
      throw IntegrationInterrupted("the start transient was interrupted");
  }
  // The forcing is T-periodic, so the orbit through z at t = kT is sampled from t = 0 on.
  const std::vector<double> nodes = system.node_times();
  std::vector<double> times{0.0};
  for (double s : nodes)
    if (s > 0.0) times.push_back(s * T);
  Eigen::VectorXd u(system.size());
  size_t next = 0;
  Eigen::VectorXd y = z;
  const IntegrationOutcome outcome = integrate(rhs, y, times, [&](double t, const Eigen::VectorXd& state) {
    // nodes are in increasing order; node 0 is s = 0
    while (next < nodes.size() && std::abs(nodes[next] * T - t) <= 1e-12 * (1.0 + t)) {
      u.segment(static_cast<Eigen::Index>(next) * n, n) = state;
      ++next;
    }
  }, options);
  if (outcome == IntegrationOutcome::interrupted) throw IntegrationInterrupted("the start transient was interrupted");
  return u;
}

}  // namespace swimcont
