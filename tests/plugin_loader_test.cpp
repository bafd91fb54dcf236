// The plugin loader and the Model wrapper, on the small test models.
#include "cli_helpers.hpp"
#include "core/errors.hpp"
#include "core/plugin_loader.hpp"

#include <swimcont/model_sdk.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <numbers>

namespace swimcont {
namespace {

PluginLoader build_tree_loader() { return PluginLoader({SWIMCONT_BUILD_PLUGIN_DIR}); }

TEST(PluginLoader, LoadsDuffingAndEvaluates) {
  auto lib = build_tree_loader().open("duffing");
  auto model = PluginLoader::instantiate(lib, {});
  EXPECT_EQ(model->name(), "duffing");
  EXPECT_EQ(model->state_dimension(), 2);
  EXPECT_EQ(model->frequency_parameter(), model->parameter_index("omega"));
  ASSERT_TRUE(model->symmetry_sign().has_value());
  Eigen::VectorXd p = model->default_parameters();
  Eigen::VectorXd z(2);
  z << 0.3, -0.2;
  const double t = 0.7;
  Eigen::VectorXd f = model->rhs(t, z, p);
  EXPECT_NEAR(f[1], p[4] * std::cos(p[0] * t) - p[1] * z[1] - p[2] * z[0] - p[3] * std::pow(z[0], 3), 1e-15);
  // Automatic-differentiation Jacobians against central differences.
  Eigen::MatrixXd J = model->jacobian_state(t, z, p);
  Eigen::MatrixXd Jp = model->jacobian_parameters(t, z, p);
  const double h = 1e-6;
  for (int k = 0; k < 2; ++k) {
    Eigen::VectorXd dz = Eigen::VectorXd::Zero(2);
    dz[k] = h;
    Eigen::VectorXd fd = (model->rhs(t, z + dz, p) - model->rhs(t, z - dz, p)) / (2 * h);
    EXPECT_LT((fd - J.col(k)).norm(), 1e-8);
  }
  for (int k = 0; k < model->parameter_count(); ++k) {
    Eigen::VectorXd dp = Eigen::VectorXd::Zero(p.size());
    dp[k] = h;
    Eigen::VectorXd fd = (model->rhs(t, z, p + dp) - model->rhs(t, z, p - dp)) / (2 * h);
    EXPECT_LT((fd - Jp.col(k)).norm(), 1e-8);
  }
  Eigen::VectorXd ft(2);
  model->jacobian_time(t, z.data(), p.data(), ft.data());
  Eigen::VectorXd fd = (model->rhs(t + h, z, p) - model->rhs(t - h, z, p)) / (2 * h);
  EXPECT_LT((fd - ft).norm(), 1e-8);
}

TEST(PluginLoader, MissingPluginSaysWhereItLooked) {
  try {
    build_tree_loader().find("no_such_model");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_model"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(SWIMCONT_BUILD_PLUGIN_DIR), std::string::npos);
  }
}

TEST(PluginLoader, RejectsPathsAsNames) {
  EXPECT_THROW(build_tree_loader().find("../etc/evil"), PluginError);
}

TEST(PluginLoader, NonPluginLibraryIsRejected) {
  // libm is a shared library but not a swimcont plugin.
  try {
    PluginLoader::open_file("/lib/x86_64-linux-gnu/libm.so.6");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("not a swimcont plugin"), std::string::npos);
  }
}

TEST(Model, NonFiniteOutputIsAnErrorNamingTheState) {
  auto model = PluginLoader::instantiate(build_tree_loader().open("duffing"), {});
  Eigen::VectorXd p = model->default_parameters();
  Eigen::VectorXd z(2);
  z << std::nan(""), 0.0;
  try {
    model->rhs(0.0, z, p);
    FAIL();
  } catch (const ModelEvaluationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("rhs"), std::string::npos);
    EXPECT_NE(what.find("x = nan"), std::string::npos);
    EXPECT_NE(what.find("omega = 1"), std::string::npos);
  }
}

// --- The table validation (validate_model_table, validate_model_info) ---------------------------

// The message a PluginError carries, or "" when `body` does not throw one.
std::string plugin_error_of(const std::function<void()>& body) {
  try {
    body();
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}

// The plugins of models/broken_plugins with one defect each in their description: each refused
// at load through the loader, the message naming the file and the field.
struct BrokenPlugin {
  std::string name;
  std::string field_and_problem;
};
void PrintTo(const BrokenPlugin& b, std::ostream* os) { *os << b.name; }

class BrokenPluginTable : public ::testing::TestWithParam<BrokenPlugin> {};

TEST_P(BrokenPluginTable, IsRefusedNamingThePluginAndTheField) {
  const BrokenPlugin& b = GetParam();
  const PluginLoader loader({swimcont_test::test_plugin_dir()});
  const std::string file = (swimcont_test::test_plugin_dir() / plugin_file_name(b.name)).string();
  const std::string what = plugin_error_of([&] { PluginLoader::instantiate(loader.open(b.name), {}); });
  EXPECT_EQ(what, "plugin " + file + ": table field " + b.field_and_problem);
}

INSTANTIATE_TEST_SUITE_P(
    PluginLoader, BrokenPluginTable,
    ::testing::Values(
        BrokenPlugin{"null_state_names", "info().state_names is NULL but info().state_dimension is 2"},
        BrokenPlugin{"null_parameter_name", "info().parameters[2].name is NULL"},
        BrokenPlugin{"duplicate_parameter_names",
                     "info().parameters[3].name 'c' repeats info().parameters[1].name (names must be unique)"},
        BrokenPlugin{"zero_states", "info().state_dimension is 0 (a model has at least one state)"},
        BrokenPlugin{"default_outside_bounds",
                     "info().parameters[2].default_value ('k') is 2, outside its range [3, inf)"}),
    [](const auto& info) { return info.param.name; });

// A small valid model built in this process, whose table and description a test breaks one
// field at a time before build_model (the path of every loaded plugin, without dlopen).
struct Valid {
  static constexpr const char* name = "valid";
  static constexpr const char* description = "x' = v, v' = A cos(omega t) - x (for the validation tests)";
  static std::vector<sdk::Option> options() { return {{"order", 1, "an option", 0, 3}, {"mode", 0, "another", 0, 1}}; }
  explicit Valid(sdk::Declaration& d) {
    const sdk::StateId phi_1 = d.state({.name = "phi_1", .angle_period = sdk::kTwoPi});
    d.state({.name = "phi_2"});
    d.forced(d.parameter({.name = "omega", .default_value = 1.0, .lower = 0.0, .bounds = sdk::Bounds::lower_open,
                          .doc = "frequency"}));
    d.parameter({.name = "A", .default_value = 1.0, .doc = "amplitude"});
    d.parameter({.name = "c", .default_value = 0.5, .lower = 0.0, .upper = 1.0, .unit = "1/s", .doc = "damping"});
    d.body_velocity(d.observable({.name = "vx"}));
    d.observable({.name = "vy"});
    d.observable({.name = "turn"});
    d.symmetry({-1.0, -1.0});
    d.body({{.length = 1.0, .pose = 1.0}, {.length = 0.5, .pose = 1.0, .terms = {{phi_1, 1.0}}}}, 0);
  }
  template <class S>
  void rhs(const S& t, const S* z, const S* p, S* f) const {
    using std::cos;
    f[0] = z[1];
    f[1] = p[1] * cos(p[0] * t) - z[0];
  }
  template <class S>
  void observables(const S&, const S* z, const S*, S* g) const {
    g[0] = z[1];
    g[1] = z[0] * z[1];
    g[2] = 0.0 * z[0];
  }
};
using ValidTable = sdk::detail::Table<Valid>;

// The description a test breaks, copied from the instance at every info() call.
struct InfoEdit {
  swimcont_model_info info;
  std::vector<const char*> state_names;
  std::vector<swimcont_parameter_info> parameters;
  std::vector<swimcont_observable_info> observables;
  std::vector<double> sign;
  std::vector<swimcont_angle_state> angles;
  swimcont_body_geometry body;
  std::vector<swimcont_body_link> links;
  std::vector<std::vector<swimcont_angle_term>> terms;
};
std::function<void(InfoEdit&)> info_edit;

const swimcont_model_info* edited_info(const swimcont_model_instance* instance) {
  static InfoEdit e;
  const swimcont_model_info* base = ValidTable::info(instance);
  e.info = *base;
  e.state_names.assign(base->state_names, base->state_names + base->state_dimension);
  e.parameters.assign(base->parameters, base->parameters + base->parameter_count);
  e.observables.assign(base->observables, base->observables + base->observable_count);
  e.sign.assign(base->symmetry_sign, base->symmetry_sign + base->state_dimension);
  e.info.state_names = e.state_names.data();
  e.info.parameters = e.parameters.data();
  e.info.observables = e.observables.data();
  e.info.symmetry_sign = e.sign.data();
  e.angles.assign(base->angle_states, base->angle_states + base->angle_state_count);
  e.info.angle_states = e.angles.data();
  e.body = *base->body;
  e.links.assign(base->body->links, base->body->links + base->body->link_count);
  e.terms.clear();
  for (auto& link : e.links) {
    e.terms.emplace_back(link.terms, link.terms + link.term_count);
    link.terms = e.terms.back().empty() ? nullptr : e.terms.back().data();
  }
  e.body.links = e.links.data();
  e.info.body = &e.body;
  if (info_edit) info_edit(e);
  return &e.info;
}

// build_model on the valid table with `edit_table` and `edit_info` applied; the PluginError's
// message, or "" when the model was built.
std::string build_error(const std::function<void(swimcont_model_table&, std::vector<swimcont_option_info>&)>& edit_table,
                        const std::function<void(InfoEdit&)>& edit_info = {}) {
  swimcont_model_table table = *ValidTable::table();
  std::vector<swimcont_option_info> options(table.options, table.options + table.option_count);
  table.options = options.data();
  table.info = &edited_info;
  if (edit_table) edit_table(table, options);
  info_edit = edit_info;
  const std::string what = plugin_error_of([&] { (void)build_model(&table, "/x/valid.so", {}); });
  info_edit = nullptr;
  return what;
}

using TableEdit = std::function<void(swimcont_model_table&, std::vector<swimcont_option_info>&)>;

TEST(ModelTable, TheValidTableBuildsAndKeepsItsDescription) {
  EXPECT_EQ(build_error({}), "");
  swimcont_model_table table = *ValidTable::table();
  const auto model = build_model(&table, "/x/valid.so", {{"order", 2}});
  EXPECT_EQ(model->library_path(), "/x/valid.so");
  EXPECT_EQ(model->state_names(), (std::vector<std::string>{"phi_1", "phi_2"}));
  EXPECT_EQ(model->parameter_index("c"), 2);
  EXPECT_EQ(model->body_velocity_observable(), 0);
  // What version 2 adds: the kind, the angle states, the unit, the body geometry, dg/dz.
  EXPECT_EQ(model->kind(), ModelKind::forced);
  ASSERT_EQ(model->angle_states().size(), 1u);
  EXPECT_EQ(model->angle_states()[0].state, 0);
  EXPECT_EQ(model->angle_states()[0].period, 2.0 * std::numbers::pi);
  EXPECT_EQ(model->orientation_state(), -1);
  EXPECT_EQ(model->parameters()[2].unit, "1/s");
  EXPECT_TRUE(model->parameters()[0].lower_open);
  EXPECT_FALSE(model->parameters()[0].upper_open);
  ASSERT_TRUE(model->body().has_value());
  ASSERT_EQ(model->body()->links.size(), 2u);
  EXPECT_EQ(model->body()->reference_link, 0);
  EXPECT_EQ(model->body()->links[1].length, 0.5);
  EXPECT_EQ(model->body()->links[1].terms, (std::vector<std::pair<int, double>>{{0, 1.0}}));
  EXPECT_TRUE(model->has_observables_jacobian());
  // Options are still checked against the table (an Error, not a PluginError: the config's mistake).
  EXPECT_THROW(build_model(&table, "/x/valid.so", {{"order", 4}}), Error);
  EXPECT_THROW(build_model(&table, "/x/valid.so", {{"no_such", 0}}), Error);
}

TEST(ModelTable, EachTableFieldIsCheckedAndNamed) {
  const std::string p = "plugin /x/valid.so: table field ";
  EXPECT_EQ(plugin_error_of([] { validate_model_table(nullptr, "/x/valid.so"); }),
            "plugin /x/valid.so: swimcont_model_get_table() returned NULL");
  const std::vector<std::pair<TableEdit, std::string>> cases = {
      {[](auto& t, auto&) { t.abi_version = 7; }, "abi_version is 7, but this swimcont speaks version 2"},
      {[](auto& t, auto&) { t.table_size = 8; }, "table_size is 8, smaller than the version-2 table"},
      {[](auto& t, auto&) { t.name = nullptr; }, "name is NULL"},
      {[](auto& t, auto&) { t.name = ""; }, "name is empty"},
      {[](auto& t, auto&) { t.name = "va lid"; }, "name 'va...' contains the character ' '"},
      {[](auto& t, auto&) { t.name = "bell\a"; }, "name 'bell...' contains the character 0x07"},
      {[](auto& t, auto&) { t.evaluate = nullptr; }, "evaluate is NULL (a required function)"},
      {[](auto& t, auto&) { t.create = nullptr; }, "create is NULL (a required function)"},
      {[](auto& t, auto&) { t.destroy = nullptr; }, "destroy is NULL (a required function)"},
      {[](auto& t, auto&) { t.info = nullptr; }, "info is NULL (a required function)"},
      {[](auto& t, auto&) { t.options = nullptr; }, "options is NULL but option_count is 2"},
      {[](auto& t, auto&) { t.option_count = 1000; }, "option_count is 1000, more than the limit 64"},
      {[](auto&, auto& o) { o[1].name = nullptr; }, "options[1].name is NULL"},
      {[](auto&, auto& o) { o[1].name = "order"; }, "options[1].name 'order' repeats options[0].name"},
      {[](auto&, auto& o) { o[0].default_value = 5; }, "options[0].default_value ('order') is 5, outside its range [0, 3]"},
      {[](auto&, auto& o) { o[0].min_value = 4; }, "options[0] ('order') has min_value 4 > max_value 3"},
  };
  for (const auto& [edit, expected] : cases) {
    const std::string what = build_error(edit);
    EXPECT_EQ(what.rfind(p + expected, 0), 0u) << "expected: " << expected << "\n got: " << what;
  }
}

TEST(ModelTable, EachDescriptionFieldIsCheckedAndNamed) {
  const std::string p = "plugin /x/valid.so: table field info().";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::pair<std::function<void(InfoEdit&)>, std::string>> cases = {
      {[](InfoEdit& e) { e.info.state_dimension = 100000; }, "state_dimension is 100000, more than the limit 4096"},
      {[](InfoEdit& e) { e.state_names[1] = nullptr; }, "state_names[1] is NULL"},
      {[](InfoEdit& e) { e.state_names[1] = "phi_1"; }, "state_names[1] 'phi_1' repeats info().state_names[0]"},
      {[](InfoEdit& e) { e.state_names[1] = "t"; }, "state_names[1] is 't', the name of the time column"},
      {[](InfoEdit& e) { e.state_names[0] = "theta"; }, "state_names[0] is 'theta', a column of the body pose"},
      {[](InfoEdit& e) { e.parameters[2].default_value = sdk::kInfinity; }, "parameters[2].default_value ('c') is inf, outside its range [0, 1]"},
      {[](InfoEdit& e) { e.info.parameter_count = 0; }, "parameter_count is 0"},
      {[](InfoEdit& e) { e.info.parameters = nullptr; }, "parameters is NULL but info().parameter_count is 3"},
      {[](InfoEdit& e) { e.parameters[1].name = ""; }, "parameters[1].name is empty"},
      {[](InfoEdit& e) { e.parameters[2].name = "omega"; }, "parameters[2].name 'omega' repeats info().parameters[0].name"},
      {[nan](InfoEdit& e) { e.parameters[2].lower = nan; }, "parameters[2].lower ('c') is NaN"},
      {[nan](InfoEdit& e) { e.parameters[2].upper = nan; }, "parameters[2].upper ('c') is NaN"},
      {[](InfoEdit& e) { e.parameters[2].lower = 2.0; }, "parameters[2] ('c') has an empty range [2, 1]"},
      {[](InfoEdit& e) { e.parameters[2].upper = 0.0; e.parameters[2].bounds = SWIMCONT_UPPER_OPEN; },
       "parameters[2] ('c') has an empty range [0, 0)"},
      {[nan](InfoEdit& e) { e.parameters[2].default_value = nan; }, "parameters[2].default_value ('c') is nan, outside its range [0, 1]"},
      {[](InfoEdit& e) { e.parameters[2].default_value = 1.5; }, "parameters[2].default_value ('c') is 1.5, outside its range [0, 1]"},
      {[](InfoEdit& e) { e.info.observables = nullptr; }, "observables is NULL but info().observable_count is 3"},
      {[](InfoEdit& e) { e.observables[2].name = "vx"; }, "observables[2].name 'vx' repeats info().observables[0].name"},
      {[](InfoEdit& e) { e.info.frequency_parameter = 3; }, "frequency_parameter is 3, not the index of a parameter (0 to 2)"},
      {[](InfoEdit& e) { e.info.frequency_parameter = -1; }, "frequency_parameter is -1"},
      {[](InfoEdit& e) { e.info.frequency_parameter = 1; e.parameters[1].default_value = 0.0; },
       "parameters[1].default_value ('A', the frequency parameter) is 0: the period 2 pi / omega needs a finite omega > 0"},
      {[](InfoEdit& e) { e.info.body_velocity_observable = 1; }, "body_velocity_observable is 1: it must be -1 or the first of three observables (0 to 0)"},
      {[](InfoEdit& e) { e.info.body_velocity_observable = -2; }, "body_velocity_observable is -2"},
      {[](InfoEdit& e) { e.sign[1] = 0.5; }, "symmetry_sign[1] is 0.5, not +1 or -1"},
      // Version 2: the kind, the flags, the bound flags.
      {[](InfoEdit& e) { e.info.kind = 0; }, "kind is 0, neither SWIMCONT_MODEL_FORCED (1) nor SWIMCONT_MODEL_AUTONOMOUS (2)"},
      {[](InfoEdit& e) { e.info.flags = 6; }, "flags has unknown bits set (6)"},
      {[](InfoEdit& e) { e.parameters[1].bounds = 4; }, "parameters[1].bounds ('A') has unknown bits set (4)"},
      {[](InfoEdit& e) { e.info.kind = SWIMCONT_MODEL_AUTONOMOUS; },
       "frequency_parameter is 0, but an autonomous model has no forcing frequency (-1)"},
      // The angle states.
      {[](InfoEdit& e) { e.info.angle_states = nullptr; }, "angle_states is NULL but info().angle_state_count is 1"},
      {[](InfoEdit& e) { e.info.angle_state_count = 3; }, "angle_state_count is 3, more than the limit 2"},
      {[](InfoEdit& e) { e.angles[0].state = 2; }, "angle_states[0].state is 2, not the index of a state (0 to 1)"},
      {[](InfoEdit& e) { e.angles[0].state = -1; }, "angle_states[0].state is -1, not the index of a state"},
      {[](InfoEdit& e) { e.angles.push_back(e.angles[0]); e.info.angle_states = e.angles.data(); e.info.angle_state_count = 2; },
       "angle_states[1].state ('phi_1') repeats info().angle_states[0].state"},
      {[](InfoEdit& e) { e.angles[0].period = 0.0; }, "angle_states[0].period ('phi_1') is 0, not a finite period > 0"},
      {[nan](InfoEdit& e) { e.angles[0].period = nan; }, "angle_states[0].period ('phi_1') is nan, not a finite period > 0"},
      {[](InfoEdit& e) { e.angles[0].period = sdk::kInfinity; }, "angle_states[0].period ('phi_1') is inf"},
      // The orientation state.
      {[](InfoEdit& e) { e.info.orientation_state = 2; },
       "orientation_state is 2: it must be -1 or the index of a state (0 to 1)"},
      {[](InfoEdit& e) { e.info.orientation_state = -3; }, "orientation_state is -3: it must be -1 or the index"},
      {[](InfoEdit& e) { e.info.orientation_state = 1; e.info.body_velocity_observable = -1; },
       "orientation_state is 1 ('phi_2'), but the model declares no body velocity (body_velocity_observable is -1)"},
      // The body geometry.
      {[](InfoEdit& e) { e.body.link_count = 0; }, "body->link_count is 0 (a body has at least one link)"},
      {[](InfoEdit& e) { e.body.links = nullptr; }, "body->links is NULL but info().body->link_count is 2"},
      {[](InfoEdit& e) { e.body.link_count = 5000; }, "body->link_count is 5000, more than the limit 4096"},
      {[](InfoEdit& e) { e.body.reference_link = 2; }, "body->reference_link is 2, not the index of a link (0 to 1)"},
      {[](InfoEdit& e) { e.links[1].length = 0.0; }, "body->links[1].length is 0, not a finite length > 0"},
      {[nan](InfoEdit& e) { e.links[0].length = nan; }, "body->links[0].length is nan, not a finite length > 0"},
      {[nan](InfoEdit& e) { e.links[0].pose_coefficient = nan; }, "body->links[0].pose_coefficient is nan, not finite"},
      {[](InfoEdit& e) { e.links[1].terms = nullptr; }, "body->links[1].terms is NULL but info().body->links[1].term_count is 1"},
      {[](InfoEdit& e) { e.links[1].term_count = 3; }, "body->links[1].term_count is 3, more than the limit 2"},
      {[](InfoEdit& e) { e.terms[1][0].state = 7; }, "body->links[1].terms[0].state is 7, not the index of a state (0 to 1)"},
      {[](InfoEdit& e) { e.terms[1][0].coefficient = sdk::kInfinity; }, "body->links[1].terms[0].coefficient is inf, not finite"},
  };
  for (const auto& [edit, expected] : cases) {
    const std::string what = build_error({}, edit);
    EXPECT_EQ(what.rfind(p + expected, 0), 0u) << "expected: " << expected << "\n got: " << what;
  }
  // Optional entries may be NULL: docs, the symmetry, the body velocity. A state may be called
  // x when the model is no swimmer; a default may be the infinite end of its range (a threshold
  // never crossed, as nan_above of models/broken_plugins/oscillator.hpp).
  EXPECT_EQ(build_error({}, [](InfoEdit& e) {
              e.state_names[0] = "x";
              e.parameters[1].default_value = -sdk::kInfinity;
              e.parameters[0].doc = nullptr;
              e.observables[0].doc = nullptr;
              e.info.symmetry_sign = nullptr;
              e.info.body_velocity_observable = -1;
              e.info.angle_states = nullptr;
              e.info.angle_state_count = 0;
              e.info.body = nullptr;
              e.parameters[2].unit = nullptr;
            }),
            "");
  // The orientation state of a body that moves is accepted, and so is an autonomous model
  // (no frequency parameter), which Model reports as such; its period is an Error.
  EXPECT_EQ(build_error({}, [](InfoEdit& e) { e.info.orientation_state = 1; }), "");
  EXPECT_EQ(build_error({}, [](InfoEdit& e) {
              e.info.kind = SWIMCONT_MODEL_AUTONOMOUS;
              e.info.frequency_parameter = -1;
            }),
            "");
}

TEST(ModelTable, AnAutonomousModelIsLoadedAndReportedAsSuch) {
  swimcont_model_table table = *ValidTable::table();
  table.info = &edited_info;
  info_edit = [](InfoEdit& e) {
    e.info.kind = SWIMCONT_MODEL_AUTONOMOUS;
    e.info.frequency_parameter = -1;
    e.info.orientation_state = 1;
  };
  const auto model = build_model(&table, "/x/valid.so", {});
  info_edit = nullptr;
  EXPECT_EQ(model->kind(), ModelKind::autonomous);
  EXPECT_EQ(model->frequency_parameter(), -1);
  EXPECT_EQ(model->orientation_state(), 1);
  EXPECT_THROW((void)model->period(model->default_parameters()), Error);
}

// The SDK's one evaluation: every output at once agrees bit for bit with each asked for alone
// (the automatic differentiation seeds them in one pass), the parameter columns come in the
// order asked, and dg/dz is the derivative of the templated observables.
TEST(ModelSdk, OneEvaluationGivesEachOutputAsAskedFor) {
  swimcont_model_table table = *ValidTable::table();
  const auto model = build_model(&table, "/x/valid.so", {});
  const Eigen::Vector2d z(0.3, -0.7);
  const Eigen::Vector3d p(1.3, 0.8, 0.5);
  const double t = 0.4;
  Eigen::Vector2d f, dfdt, column;
  Eigen::Matrix2d dfdz;
  Eigen::MatrixXd dfdp(2, 3);
  model->evaluate(t, z.data(), p.data(), f.data(), dfdz.data(), dfdp.data(), dfdt.data());
  EXPECT_EQ(f, model->rhs(t, z, p));
  EXPECT_EQ(dfdz, model->jacobian_state(t, z, p));
  EXPECT_EQ(dfdp, model->jacobian_parameters(t, z, p));
  // f[1] = A cos(omega t) - phi_1: exact derivatives.
  EXPECT_EQ(dfdz, (Eigen::Matrix2d() << 0.0, 1.0, -1.0, 0.0).finished());
  EXPECT_DOUBLE_EQ(dfdp(1, 0), -p[1] * t * std::sin(p[0] * t));
  EXPECT_DOUBLE_EQ(dfdp(1, 1), std::cos(p[0] * t));
  EXPECT_EQ(dfdp(1, 2), 0.0);
  EXPECT_DOUBLE_EQ(dfdt[1], -p[1] * p[0] * std::sin(p[0] * t));
  model->evaluate(t, z.data(), p.data(), nullptr, nullptr, 1, column.data(), nullptr);
  EXPECT_EQ(column, dfdp.col(1));
  // g = (phi_2, phi_1 phi_2, 0): dg/dz = [[0, 1], [phi_2, phi_1], [0, 0]].
  const Eigen::MatrixXd G = model->observables_jacobian_state(t, z, p);
  ASSERT_EQ(G.rows(), 3);
  EXPECT_EQ(G, (Eigen::MatrixXd(3, 2) << 0.0, 1.0, z[1], z[0], 0.0, 0.0).finished());
}

// A plugin's output made not finite after a correct evaluation: which output (the ABI's order:
// f, f_z, f_p, f_t, g, dg/dz) and entry, and its value. The evaluate below writes it.
struct Corruption {
  int output = -1;  // -1: none
  int entry = 0;
  double value = 0.0;
};
Corruption corruption;
int corrupting_evaluate(const swimcont_model_instance* instance, const swimcont_evaluation* e) {
  const int status = ValidTable::table()->evaluate(instance, e);
  double* outputs[] = {e->f, e->dfdz, e->dfdp, e->dfdt, e->g, e->dgdz};
  if (corruption.output >= 0 && outputs[corruption.output]) outputs[corruption.output][corruption.entry] = corruption.value;
  return status;
}

// Every evaluation is checked (core/model.cpp): a NaN or an infinity in any entry of any output
// asked for is a ModelEvaluationError naming the model, the call with that output, the entry and
// the point; an entry that is finite, however large, is not.
TEST(Model, ANonFiniteEntryOfAnyOutputIsNamed) {
  swimcont_model_table table = *ValidTable::table();
  table.evaluate = &corrupting_evaluate;
  const auto model = build_model(&table, "/x/valid.so", {});
  const Eigen::Vector2d z(0.3, -0.7);
  const Eigen::Vector3d p(1.3, 0.8, 0.5);
  Eigen::Vector2d f, dfdt;
  Eigen::Matrix2d dfdz;
  Eigen::MatrixXd dfdp(2, 3), dgdz(3, 2);
  Eigen::Vector3d g;
  // One call per output asked for alone (the names of the single calls), then all of f, f_z,
  // f_p and f_t in one evaluate.
  const char* alone[] = {"rhs", "jacobian_state", "jacobian_parameters", "jacobian_time", "observables",
                         "observables_jacobian_state"};
  const int sizes[] = {2, 4, 6, 2, 3, 6};
  auto call_alone = [&](int output) {
    switch (output) {
      case 0: model->rhs(0.4, z.data(), p.data(), f.data()); break;
      case 1: model->jacobian_state(0.4, z.data(), p.data(), dfdz.data()); break;
      case 2: model->jacobian_parameters(0.4, z.data(), p.data(), dfdp.data()); break;
      case 3: model->jacobian_time(0.4, z.data(), p.data(), dfdt.data()); break;
      case 4: model->observables(0.4, z.data(), p.data(), g.data()); break;
      default: model->observables_jacobian_state(0.4, z.data(), p.data(), dgdz.data()); break;
    }
  };
  auto message = [](const std::function<void()>& body) -> std::string {
    try {
      body();
    } catch (const ModelEvaluationError& e) {
      return e.what();
    }
    return "";
  };
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()}) {
    for (int output = 0; output < 6; ++output)
      for (int entry = 0; entry < sizes[output]; ++entry) {
        corruption = {output, entry, bad};
        const std::string what = message([&] { call_alone(output); });
        const std::string where = " failed at t = 0.4, state (phi_1 = 0.3, phi_2 = -0.7), parameters (omega = 1.3, "
                                  "A = 0.8, c = 0.5): the result is not finite (entry " + std::to_string(entry) + ")";
        EXPECT_EQ(what, "model 'valid' (/x/valid.so): " + std::string(alone[output]) + where) << output << " " << entry;
        if (output > 3) continue;
        const std::string both = message([&] {
          model->evaluate(0.4, z.data(), p.data(), f.data(), dfdz.data(), dfdp.data(), dfdt.data());
        });
        EXPECT_EQ(both, "model 'valid' (/x/valid.so): evaluate (" + std::string(alone[output]) + ")" + where)
            << output << " " << entry;
      }
  }
  corruption = {1, 3, 1e308};
  EXPECT_EQ(message([&] { model->evaluate(0.4, z.data(), p.data(), f.data(), dfdz.data(), dfdp.data(), dfdt.data()); }),
            "");
  EXPECT_EQ(dfdz(1, 1), 1e308);
  corruption = {};
}

// Names are looked up, not counted: an unknown name is refused when the instance is created.
struct UnknownName {
  static constexpr const char* name = "unknown_name";
  static constexpr const char* description = "looks up a parameter it does not declare";
  explicit UnknownName(sdk::Declaration& d) {
    d.state({.name = "x"});
    d.forced(d.parameter({.name = "omega", .default_value = 1.0, .lower = 0.0, .bounds = sdk::Bounds::lower_open}));
    EXPECT_EQ(d.parameter_index("omega").value, 0);
    (void)d.parameter_index("omgea");
  }
  template <class S>
  void rhs(const S&, const S* z, const S*, S* f) const {
    f[0] = -z[0];
  }
};

TEST(ModelSdk, AParameterIsLookedUpByNameAndAnUnknownNameIsRefused) {
  swimcont_model_table table = *sdk::detail::Table<UnknownName>::table();
  try {
    (void)build_model(&table, "/x/unknown.so", {});
    FAIL() << "built";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("parameter 'omgea' is not declared"), std::string::npos) << e.what();
  }
}

// A plugin built for version 1 is refused before its table is read, naming both versions.
TEST(PluginLoader, AVersionOnePluginIsRefusedNamingBothVersions) {
  const PluginLoader loader({swimcont_test::test_plugin_dir()});
  const std::string file = (swimcont_test::test_plugin_dir() / plugin_file_name("abi_version_1")).string();
  const std::string what = plugin_error_of([&] { (void)loader.open("abi_version_1"); });
  EXPECT_EQ(what, file + " was built for model interface version 1, this swimcont speaks version 2: rebuild the "
                         "plugin against this swimcont's SDK");
}

// --- The search path -----------------------------------------------------------------------------

bool has(const std::vector<std::filesystem::path>& path, const std::filesystem::path& folder) {
  return std::find(path.begin(), path.end(), folder) != path.end();
}

TEST(PluginSearchPath, OnlyTheBuildTreeBinarySearchesTheBuildPluginFolder) {
  const std::filesystem::path build_plugins = SWIMCONT_BUILD_PLUGIN_DIR;
  const std::filesystem::path exe = std::filesystem::canonical(SWIMCONT_EXECUTABLE);
  EXPECT_TRUE(PluginLoader::running_from_build_tree(exe));
  const auto in_tree = PluginLoader::default_search_path(exe, "/a:/b");
  ASSERT_GE(in_tree.size(), 3u);
  EXPECT_EQ(in_tree[0], "/a");
  EXPECT_EQ(in_tree[1], "/b");
  EXPECT_EQ(in_tree[2], build_plugins);
  // Installed (or copied) elsewhere: its own lib/swimcont/plugins, never the build folder.
  const auto installed = PluginLoader::default_search_path("/opt/sc/bin/swimcont", nullptr);
  EXPECT_FALSE(has(installed, build_plugins));
  EXPECT_TRUE(has(installed, "/opt/sc/lib/swimcont/plugins"));
  EXPECT_FALSE(PluginLoader::running_from_build_tree("/opt/sc/bin/swimcont"));
  // Another folder of the build tree, a deleted binary, an unknown location: not trusted either.
  EXPECT_FALSE(PluginLoader::running_from_build_tree(std::filesystem::path(SWIMCONT_BINARY_DIR) / "swimcont"));
  EXPECT_FALSE(PluginLoader::running_from_build_tree(exe.string() + " (deleted)"));
  EXPECT_FALSE(PluginLoader::running_from_build_tree(""));
  EXPECT_FALSE(has(PluginLoader::default_search_path("", nullptr), build_plugins));
}

// The real binary, in the build tree and copied out of it.
class PluginLoaderCli : public swimcont_test::CliTest {
 protected:
  // Runs `binary args...` in the scratch folder without SWIMCONT_PLUGIN_PATH (or with `plugin_path`).
  swimcont_test::RunResult run_binary(const std::filesystem::path& binary, const std::string& args,
                                      const std::string& plugin_path = "") const {
    const std::string env = plugin_path.empty() ? "env -u SWIMCONT_PLUGIN_PATH" : "env SWIMCONT_PLUGIN_PATH='" + plugin_path + "'";
    const std::string command = "cd '" + dir_.string() + "' && " + env + " '" + binary.string() + "' " + args +
                                " > .stdout 2> .stderr";
    const int raw = std::system(command.c_str());
    swimcont_test::RunResult r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = swimcont_test::read_file(dir_ / ".stdout");
    r.err = swimcont_test::read_file(dir_ / ".stderr");
    return r;
  }
};

TEST_F(PluginLoaderCli, ACopiedBinaryDoesNotSearchTheBuildPluginFolder) {
  write("duffing.yaml", "model:\n  plugin: duffing\nsimulate: {periods: 2, until_converged: false}\n");
  const std::string build_plugins = SWIMCONT_BUILD_PLUGIN_DIR;
  // The build-tree binary finds the build-tree plugin.
  const auto in_tree = run_binary(SWIMCONT_EXECUTABLE, "simulate duffing.yaml --output in_tree --quiet");
  ASSERT_EQ(in_tree.status, 0) << in_tree.err;
  EXPECT_EQ(swimcont_test::read_json(dir_ / "in_tree" / "manifest.json")["model"]["path"],
            build_plugins + "/swimcont_model_duffing.so");
  // A copy outside the tree (as `cp build/apps/swimcont ~/bin` would make) does not look there.
  std::filesystem::create_directories(dir_ / "bin");
  std::filesystem::copy_file(SWIMCONT_EXECUTABLE, dir_ / "bin" / "swimcont");
  const auto copied = run_binary(dir_ / "bin" / "swimcont", "simulate duffing.yaml --output copied --quiet");
  EXPECT_FALSE(swimcont_test::contains(copied.err, build_plugins)) << copied.err;
  if (copied.status == 0) {
    // Only when this machine has a duffing plugin installed: then from there, not the build tree.
    const std::string path = swimcont_test::read_json(dir_ / "copied" / "manifest.json")["model"]["path"];
    EXPECT_NE(path.rfind(build_plugins, 0), 0u) << path;
  } else {
    EXPECT_EQ(copied.status, 3) << copied.err;
    EXPECT_TRUE(swimcont_test::contains(copied.err, "plugin 'duffing' not found")) << copied.err;
    EXPECT_TRUE(swimcont_test::contains(copied.err, (dir_ / "lib" / "swimcont" / "plugins").string())) << copied.err;
  }
  // SWIMCONT_PLUGIN_PATH still works for the copy.
  const auto by_env = run_binary(dir_ / "bin" / "swimcont", "simulate duffing.yaml --output by_env --quiet", build_plugins);
  EXPECT_EQ(by_env.status, 0) << by_env.err;
}

// An autonomous model loads and is reported as such; `simulate` refuses it at the key that
// chose it (exit 2), and `check-plugin` checks it without a period (all checks pass).
TEST_F(PluginLoaderCli, AnAutonomousModelLoadsButTheCommandsRefuseIt) {
  const PluginLoader loader({swimcont_test::test_plugin_dir()});
  const auto model = PluginLoader::instantiate(loader.open("autonomous_oscillator"), {});
  EXPECT_EQ(model->kind(), ModelKind::autonomous);
  EXPECT_EQ(model->frequency_parameter(), -1);
  write("autonomous.yaml", "model:\n  plugin: autonomous_oscillator\noutput: out\n");
  const std::vector<std::pair<std::string, std::string>> env = {
      {"SWIMCONT_PLUGIN_PATH", swimcont_test::test_plugin_dir().string()}};
  const swimcont_test::RunResult r = run({"simulate", "autonomous.yaml"}, env);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(swimcont_test::contains(r.err, "autonomous.yaml:2:11: key 'model.plugin': model 'autonomous_oscillator' is "
                                             "autonomous (no forcing frequency): the commands support forced models "
                                             "only for now"))
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out"));
  const swimcont_test::RunResult check = run({"check-plugin", "autonomous_oscillator"}, env);
  EXPECT_EQ(check.status, 0) << check.out << check.err;
  EXPECT_TRUE(swimcont_test::contains(check.out, "kind: autonomous")) << check.out;
  EXPECT_TRUE(swimcont_test::contains(check.out, "points: t uniform in [0, 2 pi) (autonomous: no period)")) << check.out;
  EXPECT_TRUE(swimcont_test::contains(check.out, "f(t, S z, p) = S f(t, z, p), S = (-1, -1)")) << check.out;
  EXPECT_TRUE(swimcont_test::contains(check.out, "result: PASS (7 checks)")) << check.out;
}

TEST_F(PluginLoaderCli, ABrokenPluginTableExitsThreeNamingTheField) {
  write("broken.yaml", "model:\n  plugin: null_state_names\noutput: out\n");
  const swimcont_test::RunResult r = run({"simulate", "broken.yaml"}, {{"SWIMCONT_PLUGIN_PATH", swimcont_test::test_plugin_dir().string()}});
  EXPECT_EQ(r.status, 3) << r.err;
  const std::string file = (swimcont_test::test_plugin_dir() / "swimcont_model_null_state_names.so").string();
  EXPECT_TRUE(swimcont_test::contains(r.err, "plugin " + file + ": table field info().state_names is NULL")) << r.err;
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out"));
  // The same through --plugin-file.
  write("anonymous.yaml", "model: {}\noutput: out\n");
  const swimcont_test::RunResult by_file = run({"simulate", "anonymous.yaml", "--plugin-file",
                                  (swimcont_test::test_plugin_dir() / "swimcont_model_null_parameter_name.so").string()});
  EXPECT_EQ(by_file.status, 3) << by_file.err;
  EXPECT_TRUE(swimcont_test::contains(by_file.err, "table field info().parameters[2].name is NULL")) << by_file.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out"));
}

}  // namespace
}  // namespace swimcont
