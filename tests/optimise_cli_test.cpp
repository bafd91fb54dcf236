// `swimcont optimise` through the real binary: bad input gives one message with file, line and
// key and no output folder; a run writes its summary, iteration table and the optimal orbit,
// from which `continue` starts (simulate -> optimise -> continue, the user guide's worked example).
#include "cli_helpers.hpp"

#include <csignal>
#include <cmath>

namespace fs = std::filesystem;

namespace {

using namespace swimcont_test;

// Case 2 of the paper: A_1 = 0.5, A_2 = 0, k_1 = k_2 = 1 (lines 1-4).
const std::string kCase2Model =
    "model:\n  plugin: nlink\n  options: {links: 3}\n  parameters: {omega: 3, A_1: 0.5, A_2: 0, k_1: 1, k_2: 1}\n";

class OptimiseBadInputTest : public CliTest, public ::testing::WithParamInterface<BadSection> {};

TEST_P(OptimiseBadInputTest, OneClearMessageExitStatusTwoAndNoOutputFolder) {
  const BadSection& c = GetParam();
  write("case.yaml", kCase2Model + c.section + "output: out\n");
  expect_one_config_error(run({"optimise", "case.yaml"}), 2, c.location, c.problem, dir_ / "out");
}

// Line 5 is "optimise:", its keys start on line 6.
INSTANTIATE_TEST_SUITE_P(
    Optimise, OptimiseBadInputTest,
    ::testing::Values(
        BadSection{"UnknownKey", "optimise:\n  objectve: V_bar\n", "case.yaml:6:3: key 'optimise.objectve'",
                 "did you mean 'optimise.objective'?"},
        BadSection{"MissingVariables", "optimise:\n  objective: V_bar\n", "case.yaml:6:3: key 'optimise.variables'",
                 "required key is missing"},
        BadSection{"UnknownMeasure", "optimise:\n  objective: V_bra\n  variables: {omega: [1, 5]}\n",
                 "case.yaml:6:14: key 'optimise.objective'", "did you mean 'V_bar'?"},
        BadSection{"UnknownVariable", "optimise:\n  objective: V_bar\n  variables: {omgea: [1, 5]}\n",
                 "case.yaml:7:15: key 'optimise.variables.omgea'", "did you mean 'omega'?"},
        BadSection{"BoundsNotAPair", "optimise:\n  objective: V_bar\n  variables: {omega: [1]}\n",
                 "case.yaml:7:22: key 'optimise.variables.omega'", "expected [lower, upper] with lower < upper"},
        BadSection{"BoundsNotNumbers", "optimise:\n  objective: V_bar\n  variables: {omega: [1, fast]}\n",
                 "case.yaml:7:26: key 'optimise.variables.omega[1]'", "expected a number"},
        BadSection{"BoundOutsideTheParameterRange", "optimise:\n  objective: V_bar\n  variables: {omega: [-1, 5]}\n",
                 "case.yaml:7:22: key 'optimise.variables.omega'", "outside the admissible range"},
        BadSection{"StartOutsideTheBounds", "optimise:\n  objective: V_bar\n  variables: {omega: [4, 5]}\n",
                 "case.yaml:7:22: key 'optimise.variables.omega'", "the start omega = 3 (model.parameters) is outside"},
        BadSection{"UnknownConstraintMeasure",
                 "optimise:\n  objective: V_bar\n  variables: {omega: [1, 5]}\n  at_most: {power: 1}\n",
                 "case.yaml:8:13: key 'optimise.at_most.power'", "has no orbit measure 'power'"},
        BadSection{"EmptyConstraint",
                 "optimise:\n  objective: V_bar\n  variables: {omega: [1, 5]}\n  at_least: {d: 1}\n  at_most: {d: 0}\n",
                 "case.yaml:9:13: key 'optimise.at_most.d'", "at_least 1 is above at_most 0"},
        BadSection{"WrongGoal", "optimise:\n  objective: V_bar\n  goal: maximize\n  variables: {omega: [1, 5]}\n",
                 "case.yaml:7:9: key 'optimise.goal'", "did you mean 'maximise'?"}),
    [](const ::testing::TestParamInfo<BadSection>& info) { return info.param.name; });

TEST_F(CliTest, SimulateOptimiseContinueChain) {
  // The fastest omega of case 2 under a cap on the mean input power; then a continuation in
  // omega from the optimum, which passes through it with the power equal to the cap.
  write("optimise.yaml", kCase2Model +
                             "optimise:\n  objective: V_bar\n  absolute: true\n  variables: {omega: [0.5, 20]}\n"
                             "  at_most: {mean_input_power: 0.01}\n  mesh: {ntst: 40}\noutput: best\n");
  const RunResult r = run({"optimise", "optimise.yaml"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "the optimal gait is stable")) << r.err;
  const auto summary = read_json(dir_ / "best" / "summary.json");
  EXPECT_EQ(summary["status"], "optimal");
  EXPECT_EQ(summary["constraints"][0]["active"], true);
  EXPECT_NEAR(summary["constraints"][0]["value"].get<double>(), 0.01, 1e-9);
  const double omega = summary["variables"]["omega"].get<double>();
  EXPECT_EQ(summary["parameters"]["omega"].get<double>(), omega);
  EXPECT_GT(count_lines(read_file(dir_ / "best" / "iterations.csv")), 2u);
  EXPECT_EQ(read_json(dir_ / "best" / "manifest.json")["status"], "completed");

  write("continue.yaml", kCase2Model +
                             "continue:\n  parameter: omega\n  range: [0.5, 20]\n  user_points: [" +
                             std::to_string(omega) + "]\n  start: {run: best, label: 1}\n  mesh: {ntst: 40}\n"
                             "  detect: {zeros: [], extrema: []}\noutput: branch\n");
  const RunResult c = run({"continue", "continue.yaml"});
  ASSERT_EQ(c.status, 0) << c.err;
  const auto start = read_json(dir_ / "branch" / "manifest.json")["start_parameters"];
  EXPECT_DOUBLE_EQ(start["omega"].get<double>(), omega);  // the branch starts at the optimum
}

TEST_F(CliTest, OptimiseKeepsAnEarlierOutputFolderWithoutForce) {
  write("optimise.yaml", kCase2Model +
                             "optimise:\n  objective: d\n  absolute: true\n  variables: {omega: [1, 5]}\n"
                             "  mesh: {ntst: 20}\noutput: best\n");
  ASSERT_EQ(run({"optimise", "optimise.yaml", "--quiet"}).status, 0);
  const std::string summary = read_file(dir_ / "best" / "summary.json");
  const RunResult again = run({"optimise", "optimise.yaml"});
  EXPECT_EQ(again.status, 2) << again.err;
  EXPECT_TRUE(contains(again.err, "--force")) << again.err;
  EXPECT_EQ(read_file(dir_ / "best" / "summary.json"), summary);  // untouched
  EXPECT_EQ(run({"optimise", "optimise.yaml", "--force", "--quiet"}).status, 0);
}

TEST_F(CliTest, SigtermStopsAfterTheIterationWithTheIterateSaved) {
  // A slow optimisation (case 7's six links on a fine fixed mesh, ~40 ms per orbit): SIGTERM
  // once two iterations are on disk; the run finishes that iteration and saves it whole.
  write("slow.yaml",
        "model:\n  plugin: nlink\n  options: {links: 6, body_link: 1}\n"
        "  parameters: {omega: 1, psi: 1.2, A_1: 1, A_2: 1, A_3: 1, A_4: 1, A_5: 1}\n"
        "optimise:\n  objective: V_bar\n  absolute: true\n  variables: {omega: [0.2, 40], psi: [0, 3.14159]}\n"
        "  start: {transient_periods: 30}\n  mesh: {ntst: 400, tolerance: 0}\noutput: stopped\n");
  const pid_t pid = start({"optimise", "slow.yaml"});
  const fs::path history = dir_ / "stopped" / "iterations.csv";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(600);
  while (!(fs::exists(history) && count_lines(read_file(history)) >= 3) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  const RunResult r = finish(pid);
  ASSERT_EQ(r.status, 128 + SIGTERM) << r.err;
  const fs::path out = dir_ / "stopped";
  EXPECT_EQ(read_json(out / "manifest.json")["status"], "interrupted");
  const auto summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["status"], "interrupted");
  EXPECT_FALSE(summary["converged"].get<bool>());
  // The saved iterate is a whole orbit, from which a later run can start.
  const auto orbit = read_json(out / "profiles" / "label_1.json");
  EXPECT_EQ(orbit["parameters"]["omega"].get<double>(), summary["variables"]["omega"].get<double>());
  // Every row of the history is complete: as many cells as its header.
  const std::string text = read_file(history);
  const size_t columns = static_cast<size_t>(std::count(text.begin(), text.begin() + text.find('\n'), ',')) + 1;
  std::stringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    EXPECT_EQ(static_cast<size_t>(std::count(line.begin(), line.end(), ',')) + 1, columns) << line;
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_FALSE(contains(entry.path().filename().string(), ".tmp")) << entry.path();
}

// examples/case7_optimise.yaml with omega's bounds [0.2, upper], and psi a variable or not.
std::string case7_with_upper_bound(const std::string& upper, bool psi) {
  return "model:\n  plugin: nlink\n  options: {links: 6, body_link: 1}\n"
         "  parameters: {omega: 1, psi: 1.2, A_1: 1, A_2: 1, A_3: 1, A_4: 1, A_5: 1,\n"
         "               k_1: 1, k_2: 1, k_3: 1, k_4: 1, k_5: 1}\n"
         "optimise:\n  objective: V_bar\n  absolute: true\n"
         "  variables: {omega: [0.2, " + upper + "]" + (psi ? ", psi: [0, 3.141592653589793]" : "") + "}\n"
         "  start: {transient_periods: 30}\n  mesh: {ntst: 30}\noutput: best\n";
}

struct HugeBound {
  const char* name;
  const char* upper;
  bool psi;           // psi a variable (else fixed at 1.2)
  double omega, objective;  // the true optimum
};

class OptimiseHugeBoundTest : public CliTest, public ::testing::WithParamInterface<HugeBound> {};

TEST_P(OptimiseHugeBoundTest, ExitsZeroOnlyAtTheCheckedTrueOptimum) {
  // Once "optimal" with exit 0 at omega = 503.95, |V_bar| = 0.0030 (upper 1e20; the start has
  // 0.055) and, with omega alone, at omega = 90478 (1e6), |V_bar| = 7.5e-6. The true optimum
  // is examples/case7_optimise.yaml's: omega = 10.5429, psi = 2.01144, |V_bar| = 0.1118320;
  // with psi = 1.2 fixed omega = 2.85528, |V_bar| = 0.0724340 (the same run with omega in
  // [0.2, 40]). Either the run finds it, checked, or it says it did not (exit 1, status not
  // optimal, the iterate saved).
  const HugeBound& c = GetParam();
  write("case.yaml", case7_with_upper_bound(c.upper, c.psi));
  const RunResult r = run({"optimise", "case.yaml"});
  const auto summary = read_json(dir_ / "best" / "summary.json");
  const auto manifest = read_json(dir_ / "best" / "manifest.json");
  if (r.status == 0) {
    EXPECT_EQ(summary["status"], "optimal");
    EXPECT_TRUE(summary["optimality"]["passed"].get<bool>());
    EXPECT_LE(summary["optimality"]["stationarity"].get<double>(), summary["optimality"]["tolerance"].get<double>());
    EXPECT_NEAR(summary["variables"]["omega"].get<double>(), c.omega, 1e-5 * c.omega) << r.err;
    if (c.psi) {
      EXPECT_NEAR(summary["variables"]["psi"].get<double>(), 2.01144413, 1e-5 * 2.01);
    }
    EXPECT_NEAR(std::abs(summary["objective"]["value"].get<double>()), c.objective, 1e-8 * c.objective);
    EXPECT_EQ(summary["at_bound"]["omega"], "none");
    if (c.psi) {
      EXPECT_EQ(summary["at_bound"]["psi"], "none");
    }
    EXPECT_EQ(manifest["status"], "completed");
  } else {
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(summary["status"], "optimal");
    EXPECT_FALSE(summary["converged"].get<bool>());
    EXPECT_EQ(manifest["status"], "failed");
    EXPECT_TRUE(fs::exists(dir_ / "best" / "profiles" / "label_1.json"));
  }
}

INSTANTIATE_TEST_SUITE_P(Optimise, OptimiseHugeBoundTest,
                         ::testing::Values(HugeBound{"Upper1e20", "1e20", true, 10.5429065, 0.1118319622},
                                           HugeBound{"Upper1e6", "1e6", true, 10.5429065, 0.1118319622},
                                           HugeBound{"Upper1e6OmegaAlone", "1e6", false, 2.8552779, 0.07243404913},
                                           HugeBound{"Upper1e308", "1e308", true, 10.5429065, 0.1118319622}),
                         [](const ::testing::TestParamInfo<HugeBound>& info) { return std::string(info.param.name); });

TEST_F(CliTest, OptimiseIpoptSuccessThatFailsTheOptimalityCheckExitsOne) {
  // tolerance 10: Ipopt calls the start (case 2, omega = 3) solved; the optimum of |V_bar| is
  // at 7.0017. The check at the returned point rejects it: exit 1, status not_optimal, the
  // projected gradient recorded, the iterate saved.
  write("case.yaml", kCase2Model + "optimise:\n  objective: V_bar\n  absolute: true\n  variables: {omega: [1, 12]}\n"
                                   "  tolerance: 10\n  mesh: {ntst: 20}\noutput: best\n");
  const RunResult r = run({"optimise", "case.yaml"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "not_optimal")) << r.err;
  const auto summary = read_json(dir_ / "best" / "summary.json");
  EXPECT_EQ(summary["status"], "not_optimal");
  EXPECT_FALSE(summary["converged"].get<bool>());
  EXPECT_EQ(summary["ipopt_status"], "SUCCESS");
  EXPECT_FALSE(summary["optimality"]["passed"].get<bool>());
  EXPECT_GT(summary["optimality"]["projected_gradient"]["omega"].get<double>(),
            summary["optimality"]["tolerance"].get<double>());
  const auto manifest = read_json(dir_ / "best" / "manifest.json");
  EXPECT_EQ(manifest["status"], "failed");
  EXPECT_TRUE(fs::exists(dir_ / "best" / "profiles" / "label_1.json"));
}

TEST_F(CliTest, OptimiseExplainListsItsKeys) {
  const RunResult r = run({"optimise", "--explain"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* key : {"optimise.objective", "optimise.variables", "optimise.at_most", "optimise.start.run",
                          "optimise.mesh.max_ntst"})
    EXPECT_TRUE(contains(r.out, key)) << key << "\n" << r.out;
}

}  // namespace
