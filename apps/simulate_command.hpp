// `swimcont simulate CONFIG`: time simulation of the model (core/simulation.hpp) from the
// file's initial state for a number of periods or until the period map has converged.
// Writes to the output folder:
//   trajectory.csv  t, each state by name, and x, y, theta for a planar swimmer
//   periods.csv     one row per period: period_index, t_start, map_change, d, V_bar, theta_bar,
//                   delta_theta, kappa (swimmers), mean_<state>, amplitude_<state>, mean_<observable>
//   summary.json    the last period under the paper's names: d, V_bar, theta_bar, delta_theta,
//                   kappa, mean_phi, amplitude_phi, period, converged, periods_run, ...
//   manifest.json   see apps/run_output.hpp
#pragma once

#include "apps/command.hpp"
#include "apps/options.hpp"
#include "core/simulation.hpp"

#include <nlohmann/json.hpp>

#include <memory>

namespace swimcont::app {

std::shared_ptr<const OptionTable> simulate_section_table();
std::shared_ptr<const OptionTable> simulate_config_table();  // {model, simulate, output}
Command simulate_command();

// The simulate section as the library's settings (simulate and the sweep's simulate job read it
// so): the initial state (zeros when absent; its length checked against the model at its key)
// and the options.
struct SimulationSection {
  Eigen::VectorXd initial_state;
  SimulationOptions options;
};
SimulationSection read_simulation_section(const ConfigSection& sim, const Model& model);

// summary.json's content: the last completed period of a finished (or stopped) simulation.
nlohmann::ordered_json simulation_summary(const Model& model, const PeriodRecord& last, double period,
                                          double tolerance, const std::string& stop_reason);

}  // namespace swimcont::app
