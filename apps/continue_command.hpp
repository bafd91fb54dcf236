// `swimcont continue CONFIG [--output DIR] [--resume]`: branches of periodic orbits in one
// parameter, with stability, special points and branch switching at pitchforks, robust to bad
// input, numerical failure and interruption. Output folder:
//   branches.csv          one row per point: branch, point, label, type, the free parameter,
//                         norm, the orbit measures (d, V_bar, ...), max_multiplier, stable, ...
//   special_points.json   the labelled special points (fold, pitchfork, period_doubling, torus,
//                         zero, extremum, branch_point), each with its parameters and observables
//   user_points.json      the points at the requested parameter values (user_points), same form
//   summary.json          the special points grouped by type, each branch's stop reason
//   profiles/label_<k>.csv  the orbit z(s) at each labelled point; label_<k>.json its exact
//                         discretisation, from which a later run can start (start.run/label)
//                         and from which --resume continues an interrupted branch
//   manifest.json         config, versions, plugin, branches with parent/child links and their
//                         origin (up, down, switch+, switch-), status
//
// The run is a list of jobs (trace up, trace down, switch at each pitchfork); after each one the
// tables and the manifest are rewritten (atomically), so a killed run loses at most the branch
// in progress. SIGINT/SIGTERM end the current step, the branch so far is saved and the exit
// status is 128 + signal. --resume continues every interrupted branch from its last labelled
// point ("end") and then does the jobs not yet done, merging into the same folder.
#pragma once

#include "apps/command.hpp"
#include "apps/options.hpp"

#include <memory>

namespace swimcont::app {

std::shared_ptr<const OptionTable> continue_section_table();
std::shared_ptr<const OptionTable> continue_config_table();
Command continue_command();

// The diagram a `continue` section of run.root asks for, its keys checked against run.model at
// FILE:LINE (the same reading as `swimcont continue`; `swimcont sweep` runs one per cell).
DiagramSettings continue_diagram_settings(const PreparedRun& run);

}  // namespace swimcont::app
