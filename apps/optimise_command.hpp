// `swimcont optimise CONFIG [--output DIR]`: the gait that maximises (or minimises) a measure of
// the periodic orbit (V_bar, d, efficiency, any measure of the branch table) over chosen model
// parameters within bounds, under bounds on other measures, with Ipopt
// (continuation/gait_optimisation.hpp). Output folder:
//   summary.json          the optimum: status, the variables and every parameter, the objective
//                         and the constraints with their values, the gradient, the bounds that
//                         are active, every orbit measure, the Floquet multipliers and stability,
//                         the start for comparison, iterations and orbits solved
//   iterations.csv        one row per Ipopt iteration: NTST, the variables, the objective, the
//                         constrained measures, Ipopt's dual and primal infeasibility (rewritten
//                         atomically after every iteration)
//   profiles/label_1.csv  the optimal orbit z(s); label_1.json its exact discretisation, from
//                         which `continue` can start (start: {run: FOLDER, label: 1})
//   manifest.json         config, versions, plugin, status
// SIGINT/SIGTERM stop after the current iteration with the best iterate saved (exit 128 + signal).
#pragma once

#include "apps/command.hpp"
#include "apps/options.hpp"
#include "continuation/gait_optimisation.hpp"

#include <memory>

namespace swimcont::app {

std::shared_ptr<const OptionTable> optimise_section_table();
std::shared_ptr<const OptionTable> optimise_config_table();
Command optimise_command();

// The problem and options an `optimise` section of run.root asks for, its keys checked against
// run.model at FILE:LINE (the same reading as `swimcont optimise`; `swimcont sweep` uses it).
struct OptimiseSettings {
  GaitOptimisationProblem problem;
  GaitOptimisationOptions options;
};
OptimiseSettings optimise_settings(const PreparedRun& run);

}  // namespace swimcont::app
