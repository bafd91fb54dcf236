// `swimcont continue CONFIG [--output DIR]`: branches of periodic orbits in one parameter, with
// stability, special points and branch switching at pitchforks (issue 3, part 7). Output folder:
//   branches.csv          one row per point: branch, point, label, type, the free parameter,
//                         norm, the orbit measures (d, V_bar, ...), max_multiplier, stable, ...
//   special_points.json   the labelled special points (fold, pitchfork, period_doubling, torus,
//                         zero, extremum, user), each with its parameters and observables
//   profiles/label_<k>.csv  the orbit z(s) at each labelled point; label_<k>.json its exact
//                         discretisation, from which a later run can start (start.run/label)
//   manifest.json         config, versions, plugin, branches with parent/child links
#pragma once

#include "apps/command.hpp"
#include "apps/options.hpp"

#include <memory>

namespace swimcont::app {

std::shared_ptr<const OptionTable> continue_section_table();
std::shared_ptr<const OptionTable> continue_config_table();
Command continue_command();

}  // namespace swimcont::app
