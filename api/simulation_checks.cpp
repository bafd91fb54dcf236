// validate_simulation: the invariants of a simulation's settings that the command line checks at
// its YAML keys (simulate's option table), for front ends without a configuration file.
#include <swimcont/swimcont.hpp>

#include <algorithm>
#include <string>

namespace swimcont {

std::vector<SettingsViolation> validate_simulation(const Model& model, const Eigen::VectorXd& parameters,
                                                   const Eigen::VectorXd& initial_state, const SimulationOptions& options) {
  std::vector<SettingsViolation> out = options.validate();
  if (initial_state.size() != model.state_dimension())
    out.push_back({"initial_state", "has " + std::to_string(initial_state.size()) + " entries, but model '" +
                                        model.name() + "' has " + std::to_string(model.state_dimension()) + " states"});
  else if (!initial_state.allFinite())
    out.push_back({"initial_state", "must be finite"});
  if (out.empty()) {
    // The grid of core/simulation.cpp: the statistics samples, a multiple of the trajectory's.
    const int stride = std::max(1, (options.statistics_samples_per_period + options.samples_per_period - 1) /
                                       options.samples_per_period);
    const TimeGridCheck grid = check_time_grid(model.period(parameters), static_cast<double>(options.max_periods),
                                               static_cast<double>(stride) * options.samples_per_period);
    if (!grid.ok()) out.push_back({"max_periods", grid.reason});
  }
  return out;
}

}  // namespace swimcont
