// validate_simulation (include/swimcont/swimcont.hpp): the invariants of a simulation that the
// command line checks at its YAML keys, named by SimulationOptions' fields for other front ends.
#include <swimcont/swimcont.hpp>

#include <gtest/gtest.h>

#include <algorithm>

namespace swimcont {
namespace {

std::vector<std::string> fields_of(const std::vector<SettingsViolation>& violations) {
  std::vector<std::string> out;
  for (const auto& v : violations) out.push_back(v.field);
  return out;
}

TEST(ValidateSimulation, AcceptsTheDefaultsAndNamesEveryViolatedField) {
  ModelSpec spec;
  spec.plugin = "nlink";
  spec.search_path = {SWIMCONT_BUILD_PLUGIN_DIR};
  const LoadedModel m = load_model(spec);
  const Eigen::VectorXd z0 = Eigen::VectorXd::Zero(m.model->state_dimension());
  EXPECT_TRUE(validate_simulation(*m.model, m.parameters, z0, SimulationOptions{}).empty());

  SimulationOptions bad;
  bad.max_periods = 0;
  bad.samples_per_period = 0;
  bad.convergence_tolerance = -1;
  bad.integrator.relative_tolerance = 0;
  bad.integrator.max_steps = 0;
  const std::vector<std::string> fields = fields_of(validate_simulation(*m.model, m.parameters, z0, bad));
  for (const char* f : {"max_periods", "samples_per_period", "convergence_tolerance", "integrator.relative_tolerance",
                        "integrator.max_steps"})
    EXPECT_NE(std::find(fields.begin(), fields.end(), f), fields.end()) << f;

  EXPECT_EQ(fields_of(validate_simulation(*m.model, m.parameters, Eigen::VectorXd::Zero(5), SimulationOptions{})),
            std::vector<std::string>{"initial_state"});
  Eigen::VectorXd nan = z0;
  nan[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(fields_of(validate_simulation(*m.model, m.parameters, nan, SimulationOptions{})),
            std::vector<std::string>{"initial_state"});
  // A period double precision cannot resolve over the run.
  Eigen::VectorXd fast = m.parameters;
  fast[m.model->parameter_index("omega")] = 1e300;
  EXPECT_EQ(fields_of(validate_simulation(*m.model, fast, z0, SimulationOptions{})), std::vector<std::string>{"max_periods"});
}

}  // namespace
}  // namespace swimcont
