// The real `swimcont` binary (SWIMCONT_EXECUTABLE) end to end: bad input gives one clear message
// with file, line and key, the documented exit status and no output folder; a good run writes
// every file; --output, --force, --explain, --plugin-file; SIGTERM saves what exists.
#include "cli_helpers.hpp"

#include <csignal>

namespace fs = std::filesystem;

namespace {

using namespace swimcont_test;

// --- Bad input --------------------------------------------------------------------------------

struct BadInput {
  std::string name;
  std::string yaml;
  int status;
  std::string location;  // "case.yaml:LINE:COLUMN: key 'a.b'"
  std::string problem;
};

void PrintTo(const BadInput& b, std::ostream* os) { *os << b.name; }

class BadInputTest : public CliTest, public ::testing::WithParamInterface<BadInput> {};

TEST_P(BadInputTest, OneClearMessageExitStatusAndNoOutputFolder) {
  const BadInput& c = GetParam();
  write("case.yaml", c.yaml);
  expect_one_config_error(run({"simulate", "case.yaml"}), c.status, c.location, c.problem, dir_ / "out");
}

const std::string kModel = "model:\n  plugin: nlink\n  options: {links: 3}\n  parameters: {omega: 1, A_1: 0.5}\n";

INSTANTIATE_TEST_SUITE_P(
    Simulate, BadInputTest,
    ::testing::Values(
        BadInput{"UnknownKey", kModel + "simulate:\n  periodz: 10\noutput: out\n", 2,
                 "case.yaml:6:3: key 'simulate.periodz'", "did you mean 'simulate.periods'?"},
        BadInput{"WrongType", kModel + "simulate:\n  periods: ten\noutput: out\n", 2,
                 "case.yaml:6:12: key 'simulate.periods'", "expected an integer, got 'ten'"},
        BadInput{"LinksBelowTwo", "model:\n  plugin: nlink\n  options: {links: 1}\noutput: out\n", 2,
                 "case.yaml:3:20: key 'model.options.links'", "outside the admissible range [2,"},
        BadInput{"NegativePeriodCount", kModel + "simulate:\n  periods: -3\noutput: out\n", 2,
                 "case.yaml:6:12: key 'simulate.periods'", "got -3"},
        BadInput{"MissingPlugin", "model:\n  plugin: nlinkk\noutput: out\n", 3, "case.yaml:2:11: key 'model.plugin'",
                 "plugin 'nlinkk' not found"},
        BadInput{"ZeroOmega", "model:\n  plugin: nlink\n  parameters: {omega: 0}\noutput: out\n", 2,
                 "case.yaml:3:23: key 'model.parameters.omega'", "outside the admissible range"},
        BadInput{"NegativeOmega", "model:\n  plugin: nlink\n  parameters:\n    omega: -2\noutput: out\n", 2,
                 "case.yaml:4:12: key 'model.parameters.omega'", "outside the admissible range"},
        BadInput{"NaNParameter", "model:\n  plugin: nlink\n  parameters: {A_1: .nan}\noutput: out\n", 2,
                 "case.yaml:3:21: key 'model.parameters.A_1'", "finite"},
        BadInput{"UnknownParameter", "model:\n  plugin: nlink\n  parameters: {A1: 0.5}\noutput: out\n", 2,
                 "case.yaml:3:16: key 'model.parameters.A1'", "did you mean 'A_1'?"},
        BadInput{"MissingRequiredKey", "model:\n  parameters: {omega: 1}\noutput: out\n", 2,
                 "case.yaml:2:3: key 'model.plugin'", "required key is missing"},
        BadInput{"MissingOutput", kModel, 2, "case.yaml:1:1: key 'output'", "required key is missing"},
        BadInput{"InitialStateLength", kModel + "simulate:\n  initial_state: [1, 2, 3]\noutput: out\n", 2,
                 "case.yaml:6:18: key 'simulate.initial_state'", "has 3 entries, but model 'nlink' has 2 states"},
        BadInput{"TooLargeRun", kModel + "simulate:\n  periods: 1000000000\n  samples_per_period: 100000\noutput: out\n",
                 2, "case.yaml:6:12: key 'simulate.periods'", "more than the limit"}),
    [](const auto& info) { return info.param.name; });

TEST_F(CliTest, MissingConfigFileAndUsageErrors) {
  const RunResult missing = run({"simulate", "nowhere.yaml"});
  EXPECT_EQ(missing.status, 2);
  EXPECT_TRUE(contains(missing.err, "nowhere.yaml: no such configuration file")) << missing.err;
  EXPECT_EQ(run({"simulate"}).status, 2);
  EXPECT_EQ(run({"no_such_command"}).status, 2);
  EXPECT_EQ(run({"simulate", "a.yaml", "--no-such-flag"}).status, 2);
  const RunResult version = run({"--version"});
  EXPECT_EQ(version.status, 0);
  EXPECT_TRUE(contains(version.out, "swimcont ")) << version.out;
}

// --- A good run ------------------------------------------------------------------------------

const std::string kDuffing =
    "model:\n  plugin: duffing\n  parameters: {omega: 1.2, A: 0.4}\n"
    "simulate:\n  initial_state: [0.1, 0]\n  periods: 300\n  samples_per_period: 20\n"
    "output: results/duffing\n";

TEST_F(CliTest, SimulateWritesEveryFile) {
  write("duffing.yaml", kDuffing);
  const RunResult r = run({"simulate", "duffing.yaml"});
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path out = dir_ / "results" / "duffing";
  for (const char* f : {"trajectory.csv", "periods.csv", "summary.json", "manifest.json"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  // No temporary file is left behind.
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_FALSE(contains(entry.path().filename().string(), ".tmp")) << entry.path();

  const auto summary = read_json(out / "summary.json");
  for (const char* key : {"d", "V_bar", "theta_bar", "delta_theta", "kappa", "mean_phi", "amplitude_phi", "period",
                          "converged", "periods_run"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_TRUE(summary["converged"].get<bool>());
  EXPECT_TRUE(summary["d"].is_null());  // the Duffing oscillator has no body velocity
  EXPECT_EQ(summary["mean_phi"].size(), 2u);
  EXPECT_NEAR(summary["period"].get<double>(), 2 * 3.14159265358979323846 / 1.2, 1e-14);
  const long periods = summary["periods_run"].get<long>();
  EXPECT_GT(periods, 1);
  EXPECT_LT(periods, 300);

  // One row per period, one per sample (plus t = 0), one header line each.
  EXPECT_EQ(count_lines(read_file(out / "periods.csv")), static_cast<size_t>(periods) + 1);
  EXPECT_EQ(count_lines(read_file(out / "trajectory.csv")), static_cast<size_t>(periods) * 20 + 2);
  EXPECT_EQ(read_file(out / "trajectory.csv").substr(0, 6), "t,x,v\n");

  const auto manifest = read_json(out / "manifest.json");
  EXPECT_EQ(manifest["command"], "simulate");
  EXPECT_EQ(manifest["status"], "completed");
  EXPECT_FALSE(manifest["interrupted"].get<bool>());
  EXPECT_FALSE(manifest["swimcont_version"].get<std::string>().empty());
  EXPECT_EQ(manifest["model"]["plugin"], "duffing");
  EXPECT_EQ(manifest["model"]["abi_version"], 2);
  EXPECT_EQ(manifest["config"]["model"]["parameters"]["A"], 0.4);
  EXPECT_EQ(manifest["resolved_config"]["simulate"]["tolerance"], 1e-9);
  EXPECT_FALSE(manifest["start_time"].is_null());
  EXPECT_FALSE(manifest["end_time"].is_null());
  std::vector<std::string> files = manifest["files"];
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"manifest.json", "periods.csv", "summary.json", "trajectory.csv"}));
  // Not a terminal: no progress bar (it redraws with carriage returns).
  EXPECT_FALSE(contains(r.err, "\r")) << r.err;
}

TEST_F(CliTest, QuietPrintsNothingVerboseLogsEveryPeriod) {
  write("duffing.yaml", kDuffing);
  const RunResult quiet = run({"simulate", "duffing.yaml", "--quiet", "--output", "q"});
  EXPECT_EQ(quiet.status, 0);
  EXPECT_EQ(quiet.err, "");
  const RunResult verbose = run({"simulate", "duffing.yaml", "--verbose", "--output", "v"});
  EXPECT_EQ(verbose.status, 0);
  EXPECT_TRUE(contains(verbose.err, "period 2: max |dz|")) << verbose.err;
}

TEST_F(CliTest, OutputFlagOverridesAndExistingFolderNeedsForce) {
  write("duffing.yaml", kDuffing);
  ASSERT_EQ(run({"simulate", "duffing.yaml", "--output", "elsewhere"}).status, 0);
  EXPECT_TRUE(fs::exists(dir_ / "elsewhere" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir_ / "results"));
  const std::string before = read_file(dir_ / "elsewhere" / "manifest.json");
  const RunResult again = run({"simulate", "duffing.yaml", "--output", "elsewhere"});
  EXPECT_EQ(again.status, 2);
  EXPECT_TRUE(contains(again.err, "not empty")) << again.err;
  EXPECT_TRUE(contains(again.err, "--force")) << again.err;
  EXPECT_EQ(read_file(dir_ / "elsewhere" / "manifest.json"), before);  // untouched
  EXPECT_EQ(run({"simulate", "duffing.yaml", "--output", "elsewhere", "--force"}).status, 0);
  // An empty folder is fine without --force; a file in the way is not.
  fs::create_directories(dir_ / "empty");
  EXPECT_EQ(run({"simulate", "duffing.yaml", "--output", "empty"}).status, 0);
  write("a_file", "x");
  EXPECT_EQ(run({"simulate", "duffing.yaml", "--output", "a_file", "--force"}).status, 2);
}

TEST_F(CliTest, ExplainPrintsTheTableAndTheModel) {
  const RunResult general = run({"simulate", "--explain"});
  EXPECT_EQ(general.status, 0) << general.err;
  for (const char* key : {"model.plugin", "model.parameters", "simulate.periods", "simulate.tolerance",
                          "simulate.integrator.relative_tolerance", "output"})
    EXPECT_TRUE(contains(general.out, key)) << key;
  EXPECT_TRUE(contains(general.out, "nlink")) << "lists the plugins found";
  write("duffing.yaml", kDuffing);
  const RunResult with_model = run({"simulate", "duffing.yaml", "--explain"});
  EXPECT_EQ(with_model.status, 0) << with_model.err;
  for (const char* part : {"Model 'duffing'", "omega", "forcing frequency", "cubic stiffness", "states (2): x, v"})
    EXPECT_TRUE(contains(with_model.out, part)) << part << "\n" << with_model.out;
  EXPECT_FALSE(fs::exists(dir_ / "results"));
  const RunResult markdown = run({"simulate", "--explain", "--format", "markdown"});
  EXPECT_TRUE(contains(markdown.out, "| `simulate.periods` | integer | `200` |")) << markdown.out;
}

TEST_F(CliTest, PluginFileFlagLoadsAnExplicitLibrary) {
  write("anonymous.yaml", "model:\n  parameters: {omega: 1.1}\nsimulate: {periods: 5, until_converged: false}\n"
                          "output: out\n");
  const std::string library = std::string(SWIMCONT_BUILD_PLUGIN_DIR) + "/swimcont_model_duffing.so";
  const RunResult r = run({"simulate", "anonymous.yaml", "--plugin-file", library});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto manifest = read_json(dir_ / "out" / "manifest.json");
  EXPECT_TRUE(manifest["model"]["loaded_from_plugin_file"].get<bool>());
  EXPECT_EQ(manifest["model"]["path"], library);
  EXPECT_EQ(read_json(dir_ / "out" / "summary.json")["periods_run"], 5);
  // Without the flag the same file is incomplete, and a path is never accepted as a name.
  EXPECT_EQ(run({"simulate", "anonymous.yaml", "--output", "o2"}).status, 2);
  write("path.yaml", "model:\n  plugin: " + library + "\noutput: o3\n");
  const RunResult path = run({"simulate", "path.yaml"});
  EXPECT_EQ(path.status, 2);  // an input error at model.plugin (docs/user-guide.md, exit statuses)
  EXPECT_TRUE(contains(path.err, "not a path")) << path.err;
  const RunResult missing = run({"simulate", "anonymous.yaml", "--plugin-file", "no_such.so", "--output", "o4"});
  EXPECT_EQ(missing.status, 3);
  EXPECT_FALSE(fs::exists(dir_ / "o4"));
}

TEST_F(CliTest, ModelFailureExitsOneAndRecordsTheReason) {
  // failing_oscillator throws for omega > fail_above: the message must reach the user.
  write("failing.yaml", "model:\n  plugin: failing_oscillator\n  parameters: {omega: 2, fail_above: 1}\n"
                        "output: failed\n");
  const RunResult r = run({"simulate", "failing.yaml"});
  EXPECT_EQ(r.status, 1) << r.err;
  // The plugin, the call, the state and the parameters where it happened, and the model's reason.
  for (const char* part : {"model 'failing_oscillator'", "swimcont_model_failing_oscillator.so", "rhs",
                           "state (x = ", "parameters (omega = 2,", "fail_above = 1)", "cannot be evaluated here"})
    EXPECT_TRUE(contains(r.err, part)) << part << "\n" << r.err;
  const auto manifest = read_json(dir_ / "failed" / "manifest.json");
  EXPECT_EQ(manifest["status"], "failed");
  EXPECT_TRUE(contains(manifest["message"].get<std::string>(), "cannot be evaluated here"));
  EXPECT_FALSE(fs::exists(dir_ / "failed" / "summary.json"));  // no period was completed
  EXPECT_TRUE(fs::exists(dir_ / "failed" / "periods.csv"));
}

// --- Broken plugins: each refused or reported with the plugin, the call, the
// state and the parameters -------------------------------------------------------------------

TEST_F(CliTest, PluginOfAnotherInterfaceVersionIsRefusedByNameAndByFile) {
  write("abi.yaml", "model:\n  plugin: wrong_abi\noutput: out\n");
  const RunResult by_name = run({"simulate", "abi.yaml"}, {{"SWIMCONT_PLUGIN_PATH", test_plugin_dir().string()}});
  EXPECT_EQ(by_name.status, 3) << by_name.err;
  EXPECT_TRUE(contains(by_name.err, "error: abi.yaml:2:11: key 'model.plugin': ")) << by_name.err;
  EXPECT_TRUE(contains(by_name.err, "swimcont_model_wrong_abi.so was built for model interface version 3, this "
                                    "swimcont speaks version 2")) << by_name.err;
  const std::string library = (test_plugin_dir() / "swimcont_model_wrong_abi.so").string();
  write("anonymous.yaml", "model: {}\noutput: out\n");
  const RunResult by_file = run({"simulate", "anonymous.yaml", "--plugin-file", library});
  EXPECT_EQ(by_file.status, 3) << by_file.err;
  EXPECT_TRUE(contains(by_file.err, library + " was built for model interface version 3")) << by_file.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(CliTest, PluginWithoutModelTableIsRefused) {
  write("anonymous.yaml", "model: {}\noutput: out\n");
  const std::string library = (test_plugin_dir() / "swimcont_model_no_table.so").string();
  const RunResult r = run({"simulate", "anonymous.yaml", "--plugin-file", library});
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_TRUE(contains(r.err, library + " is not a swimcont plugin: it exports no swimcont_model_get_table()")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  // A file that is not a shared library at all.
  write("not_a_library.so", "text");
  const RunResult text = run({"simulate", "anonymous.yaml", "--plugin-file", "not_a_library.so"});
  EXPECT_EQ(text.status, 3) << text.err;
  EXPECT_TRUE(contains(text.err, "cannot open plugin")) << text.err;
}

TEST_F(CliTest, ModelReturningNaNIsReportedWithCallStateAndParameters) {
  write("nan.yaml", "model:\n  plugin: nan_oscillator\n  parameters: {omega: 2, nan_above: 1}\noutput: out\n");
  const RunResult r = run({"simulate", "nan.yaml"}, {{"SWIMCONT_PLUGIN_PATH", test_plugin_dir().string()}});
  EXPECT_EQ(r.status, 1) << r.err;
  for (const char* part : {"model 'nan_oscillator'", "swimcont_model_nan_oscillator.so", "rhs", "failed at t = ",
                           "state (x = ", ", v = ", "parameters (omega = 2, c = 0.3,", "nan_above = 1)",
                           "the result is not finite"})
    EXPECT_TRUE(contains(r.err, part)) << part << "\n" << r.err;
  EXPECT_EQ(read_json(dir_ / "out" / "manifest.json")["status"], "failed");
}

TEST_F(CliTest, SigtermStopsAfterTheCurrentPeriodAndSaves) {
  // A run far longer than the test: the signal must end it early with everything saved.
  write("long.yaml",
        "model:\n  plugin: duffing\nsimulate:\n  periods: 100000000\n  until_converged: false\n"
        "  samples_per_period: 1\noutput: long\n");
  const pid_t pid = start({"simulate", "long.yaml"});
  const fs::path manifest_file = dir_ / "long" / "manifest.json";
  for (int i = 0; i < 200 && !fs::exists(manifest_file); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  const RunResult r = finish(pid);
  EXPECT_EQ(r.status, 128 + SIGTERM) << r.err;
  const auto manifest = read_json(manifest_file);
  EXPECT_EQ(manifest["status"], "interrupted");
  EXPECT_TRUE(manifest["interrupted"].get<bool>());
  const auto summary = read_json(dir_ / "long" / "summary.json");
  const long periods = summary["periods_run"].get<long>();
  EXPECT_GT(periods, 0);
  EXPECT_EQ(summary["stop_reason"], "interrupted");
  // Every completed period is in both tables, and the trajectory ends at the last period's end.
  EXPECT_EQ(count_lines(read_file(dir_ / "long" / "periods.csv")), static_cast<size_t>(periods) + 1);
  EXPECT_EQ(count_lines(read_file(dir_ / "long" / "trajectory.csv")), static_cast<size_t>(periods) + 2);
}

}  // namespace
