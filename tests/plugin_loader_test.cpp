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
  explicit Valid(const std::vector<int64_t>&) {}
  sdk::ModelDescription describe() const {
    sdk::ModelDescription d;
    d.state_names = {"phi_1", "phi_2"};
    d.parameters = {{"omega", 1.0, "frequency", 0.0, sdk::kInfinity, true, false}, {"A", 1.0, "amplitude"},
                    {"c", 0.5, "damping", 0.0, 1.0}};
    d.observables = {{"vx", ""}, {"vy", ""}, {"turn", ""}};
    d.body_velocity_observable = "vx";
    d.symmetry_sign = {-1.0, -1.0};
    return d;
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
    g[1] = z[0];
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
  // Options are still checked against the table (an Error, not a PluginError: the config's mistake).
  EXPECT_THROW(build_model(&table, "/x/valid.so", {{"order", 4}}), Error);
  EXPECT_THROW(build_model(&table, "/x/valid.so", {{"no_such", 0}}), Error);
}

TEST(ModelTable, EachTableFieldIsCheckedAndNamed) {
  const std::string p = "plugin /x/valid.so: table field ";
  EXPECT_EQ(plugin_error_of([] { validate_model_table(nullptr, "/x/valid.so"); }),
            "plugin /x/valid.so: swimcont_model_get_table() returned NULL");
  const std::vector<std::pair<TableEdit, std::string>> cases = {
      {[](auto& t, auto&) { t.abi_version = 7; }, "abi_version is 7, but this swimcont speaks version 1"},
      {[](auto& t, auto&) { t.table_size = 8; }, "table_size is 8, smaller than the smallest version-1 table"},
      {[](auto& t, auto&) { t.name = nullptr; }, "name is NULL"},
      {[](auto& t, auto&) { t.name = ""; }, "name is empty"},
      {[](auto& t, auto&) { t.name = "va lid"; }, "name 'va...' contains the character ' '"},
      {[](auto& t, auto&) { t.name = "bell\a"; }, "name 'bell...' contains the character 0x07"},
      {[](auto& t, auto&) { t.rhs = nullptr; }, "rhs is NULL (a required function)"},
      {[](auto& t, auto&) { t.create = nullptr; }, "create is NULL (a required function)"},
      {[](auto& t, auto&) { t.observables = nullptr; }, "observables is NULL (a required function)"},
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
      {[](InfoEdit& e) { e.parameters[2].upper = 0.0; e.parameters[2].upper_open = 1; },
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
            }),
            "");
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
