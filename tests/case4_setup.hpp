// The set-up several tests share: a plugin of the build tree and the parameters of the paper's
// case 4 (section 4, eq. case 4: A_1 = 0.5, A_2 = 0, k_1 = 0.01, k_2 = 1), at a given omega.
#pragma once

#include "core/model.hpp"
#include "core/plugin_loader.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace swimcont_test {

// The plugin `name` of this build's plugin folder, instantiated with `options`.
inline std::unique_ptr<swimcont::Model> load_build_plugin(const std::string& name,
                                                          std::vector<std::pair<std::string, int64_t>> options = {}) {
  using swimcont::PluginLoader;
  return PluginLoader::instantiate(PluginLoader({SWIMCONT_BUILD_PLUGIN_DIR}).open(name), options);
}

// The three-link swimmer of the paper's cases 1-9.
inline std::unique_ptr<swimcont::Model> load_three_link_swimmer() { return load_build_plugin("nlink", {{"links", 3}}); }

// Case 4's parameters at omega, the others at the model's defaults.
inline Eigen::VectorXd case4_parameters(const swimcont::Model& m, double omega) {
  Eigen::VectorXd p = m.default_parameters();
  p[m.parameter_index("A_1")] = 0.5;
  p[m.parameter_index("A_2")] = 0.0;
  p[m.parameter_index("k_1")] = 0.01;
  p[m.parameter_index("k_2")] = 1.0;
  p[m.parameter_index("omega")] = omega;
  return p;
}

}  // namespace swimcont_test
