// `swimcont continue` through the real binary: bad input gives one message with file,
// line and key and no output folder; broken models are reported with the call, state and
// parameters; a numerical stop (the minimum step) ends a branch with its reason, saved, and the
// run completes; SIGTERM saves a complete, parseable branch table and --resume finishes the run
// as an uninterrupted one would; a killed run resumes too; runs too large are refused up front.
#include "cli_helpers.hpp"

#include <csignal>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

namespace fs = std::filesystem;

namespace {

using namespace swimcont_test;

// Case 4 of the paper: A_1 = 0.5, A_2 = 0, k_1 = 0.01, k_2 = 1, omega in [0.085, 10].
const std::string kCase4Model =
    "model:\n  plugin: nlink\n  options: {links: 3}\n  parameters: {omega: 2, A_1: 0.5, A_2: 0, k_1: 0.01, k_2: 1}\n";

// The case-4 diagram (both symmetric branches, both pitchforks, the two asymmetric branches)
// with a small constant step: about 1080 points, 0.7 s in a release build (0.1 s to the end of
// the first branch, 91 points; the second has 605). A signal 0 or 0.1 s after the first branch is
// saved lands in the second branch; if the solver gets much faster, make this slower.
std::string case4_slow(const std::string& output) {
  return kCase4Model +
         "continue:\n  parameter: omega\n  range: [0.085, 10]\n  scale: log\n  user_points: [2]\n"
         "  start: {symmetric: \"true\", transient_periods: 5}\n  mesh: {ntst: 50, ncol: 4, adapt_every: 3}\n"
         "  step: {initial: 0.02, max: 0.02}\noutput: " + output + "\n";
}

// --- Bad input ----------------------------------------------------------------------------------

class ContinueBadInputTest : public CliTest, public ::testing::WithParamInterface<BadSection> {};

TEST_P(ContinueBadInputTest, OneClearMessageExitStatusTwoAndNoOutputFolder) {
  const BadSection& c = GetParam();
  fs::create_directories(dir_ / "earlier");  // an output folder without labelled points
  write("case.yaml", kCase4Model + c.section + "output: out\n");
  expect_one_config_error(run({"continue", "case.yaml"}), 2, c.location, c.problem, dir_ / "out");
}

// Line 5 is "continue:", the continue section's keys start on line 6.
INSTANTIATE_TEST_SUITE_P(
    Continue, ContinueBadInputTest,
    ::testing::Values(
        BadSection{"UnknownKey", "continue:\n  paramter: omega\n", "case.yaml:6:3: key 'continue.paramter'",
                 "did you mean 'continue.parameter'?"},
        BadSection{"MissingParameter", "continue:\n  range: [1, 3]\n", "case.yaml:6:3: key 'continue.parameter'",
                 "required key is missing"},
        BadSection{"UnknownModelParameter", "continue:\n  parameter: omgea\n  range: [1, 3]\n",
                 "case.yaml:6:14: key 'continue.parameter'", "did you mean 'omega'?"},
        BadSection{"EmptyRange", "continue:\n  parameter: omega\n  range: [3, 1]\n",
                 "case.yaml:7:10: key 'continue.range'", "is empty"},
        BadSection{"RangeOfOneNumber", "continue:\n  parameter: omega\n  range: [3]\n",
                 "case.yaml:7:10: key 'continue.range'", "needs two numbers"},
        BadSection{"RangeOutsideTheParameterBounds", "continue:\n  parameter: omega\n  range: [-1, 3]\n",
                 "case.yaml:7:10: key 'continue.range'", "outside the admissible range"},
        BadSection{"StartOutsideTheRange", "continue:\n  parameter: omega\n  range: [3, 5]\n",
                 "case.yaml:7:10: key 'continue.range'", "does not contain the start value omega = 2"},
        BadSection{"NtstBelowTwo", "continue:\n  parameter: omega\n  range: [1, 3]\n  mesh: {ntst: 1}\n",
                 "case.yaml:8:16: key 'continue.mesh.ntst'", "must be at least 2, got 1"},
        BadSection{"NcolOutsideTwoToSeven", "continue:\n  parameter: omega\n  range: [1, 3]\n  mesh: {ncol: 8}\n",
                 "case.yaml:8:16: key 'continue.mesh.ncol'", "must be between 2 and 7, got 8"},
        BadSection{"StepsOutOfOrder", "continue:\n  parameter: omega\n  range: [1, 3]\n  step: {initial: 1, max: 0.5}\n",
                 "case.yaml:8:19: key 'continue.step.initial'", "needs min <= initial <= max"},
        BadSection{"ZeroOfAnUnknownMeasure",
                 "continue:\n  parameter: omega\n  range: [1, 3]\n  detect: {zeros: [d, dleta_theta]}\n",
                 "case.yaml:8:19: key 'continue.detect.zeros'", "did you mean 'delta_theta'?"},
        BadSection{"ZerosListedTwice", "continue:\n  parameter: omega\n  range: [1, 3]\n  detect: {zeros: \"d, d\"}\n",
                 "case.yaml:8:19: key 'continue.detect.zeros'", "'d' is listed twice"},
        BadSection{"ZerosNotAList", "continue:\n  parameter: omega\n  range: [1, 3]\n  detect: {zeros: {d: 1}}\n",
                 "case.yaml:8:19: key 'continue.detect.zeros'", "expected a list of names"},
        BadSection{"UserPointOutsideTheRange", "continue:\n  parameter: omega\n  range: [1, 3]\n  user_points: [20]\n",
                 "case.yaml:8:16: key 'continue.user_points'", "20 is outside the range [1, 3]"},
        BadSection{"RunAndInitialState",
                 "continue:\n  parameter: omega\n  range: [1, 3]\n  start: {run: earlier, label: 1, initial_state: [0, 0]}\n",
                 "case.yaml:8:50: key 'continue.start.initial_state'", "not both"},
        BadSection{"NoSuchLabel", "continue:\n  parameter: omega\n  range: [1, 3]\n  start: {run: earlier, label: 7}\n",
                 "case.yaml:8:32: key 'continue.start.label'", "no labelled point 7 in earlier"},
        BadSection{"NoSuchRun", "continue:\n  parameter: omega\n  range: [1, 3]\n  start: {run: nowhere, label: 7}\n",
                 "case.yaml:8:16: key 'continue.start.run'", "no such folder: nowhere"},
        BadSection{"FollowUnknownParameter",
                 "continue:\n  parameter: omega\n  range: [1, 3]\n  follow: {parameter: k_11, range: [0, 1]}\n",
                 "case.yaml:8:23: key 'continue.follow.parameter'", "has no parameter 'k_11'; did you mean 'k_1'?"},
        BadSection{"FollowTheContinuationParameter",
                 "continue:\n  parameter: omega\n  range: [1, 3]\n  follow: {parameter: omega, range: [1, 2]}\n",
                 "case.yaml:8:23: key 'continue.follow.parameter'", "is the continuation parameter itself"},
        BadSection{"FollowWithoutParameter", "continue:\n  parameter: omega\n  range: [1, 3]\n  follow: {range: [0, 1]}\n",
                 "case.yaml:8:19: key 'continue.follow.range'", "needs 'parameter'"},
        BadSection{"FollowEmptyRange",
                 "continue:\n  parameter: omega\n  range: [1, 3]\n  follow: {parameter: k_1, range: [0.2, 0.1]}\n",
                 "case.yaml:8:35: key 'continue.follow.range'", "is empty"},
        BadSection{"FollowLogScaleOfANonPositiveRange",
                 "continue:\n  parameter: omega\n  range: [1, 3]\n  follow: {parameter: k_1, range: [0, 0.1], scale: log}\n",
                 "case.yaml:8:35: key 'continue.follow.range'", "a log scale needs a positive range"},
        BadSection{"LogScaleOfANonPositiveRange", "continue:\n  parameter: A_1\n  range: [-1, 1]\n  scale: log\n",
                 "case.yaml:8:10: key 'continue.scale'", "a log scale needs a positive range"},
        // Resource limits: refused up front with the estimate.
        BadSection{"HugeMesh", "continue:\n  parameter: omega\n  range: [1, 3]\n  mesh: {ntst: 1000000000}\n",
                 "case.yaml:8:16: key 'continue.mesh.ntst'", "this run could need about"},
        BadSection{"HugePointCount", "continue:\n  parameter: omega\n  range: [1, 3]\n  max_points: 1000000000000\n",
                 "case.yaml:8:15: key 'continue.max_points'",
                 "per branch 1e+12 points x 2 vectors (orbit, tangent) x 6400 unknowns (2 states x max_ntst 400 x NCOL "
                 "4 x 2 for a full period) x 8 bytes = 102 PB"}),
    [](const auto& info) { return info.param.name; });

TEST_F(CliTest, ResourceEstimateNamesTheMemoryOfTheMachine) {
  write("huge.yaml", kCase4Model + "continue:\n  parameter: omega\n  range: [1, 3]\n  mesh: {ntst: 1000000000}\n"
                                   "output: out\n");
  const RunResult r = run({"continue", "huge.yaml"});
  EXPECT_EQ(r.status, 2);
  // 2 states x 1e9 x 4 x 2 unknowns: the Newton matrix alone is 3 x 1.6e10 x 11 x 12 bytes = 6.3 TB.
  EXPECT_TRUE(contains(r.err, "the Newton matrix with its LU factors, about 6.34 TB; this machine has ")) << r.err;
  EXPECT_TRUE(contains(r.err, "lower NTST")) << r.err;
}

// --- Models that fail -----------------------------------------------------------------------------

// The forced linear oscillator from omega = 1 upwards, through a value where its plugin fails.
std::string failing_continuation(const std::string& plugin, const std::string& failure_parameter) {
  return "model:\n  plugin: " + plugin + "\n  parameters: {omega: 1, " + failure_parameter +
         ": 1.5}\ncontinue:\n  parameter: omega\n  range: [0.5, 3]\n  step: {min: 1e-4}\n"
         "  start: {transient_periods: 100}\n  mesh: {ntst: 20}\noutput: out\n";
}

// A branch that cannot go on ends at the minimum step with its reason (here the model's own
// message, with the call, state and parameters), saved; the other branch is traced; the run
// completes with status 0 and states the early stop in the output, summary.json and manifest.
void expect_numerical_stop(const RunResult& r, const fs::path& out, const std::vector<std::string>& reason_parts) {
  EXPECT_EQ(r.status, 0) << r.err;
  const auto manifest = read_json(out / "manifest.json");
  EXPECT_EQ(manifest["status"], "completed");
  ASSERT_EQ(manifest["branches"].size(), 2u);
  const std::string reason = manifest["branches"][0]["stop_reason"];
  EXPECT_EQ(manifest["branches"][0]["stop"], "step_below_minimum");  // typed, for code that reads the manifest
  EXPECT_EQ(manifest["branches"][1]["stop"], "range_end");
  EXPECT_TRUE(contains(reason, "Newton did not converge even with the minimum step ds_min = 0.0001 at omega = "))
      << reason;
  for (const auto& part : reason_parts) EXPECT_TRUE(contains(reason, part)) << part << "\n" << reason;
  EXPECT_TRUE(contains(manifest["branches"][1]["stop_reason"].get<std::string>(), "lower bound"));
  const auto summary = read_json(out / "summary.json");
  ASSERT_EQ(summary["stopped_early"].size(), 1u);
  EXPECT_EQ(summary["stopped_early"][0]["branch"], 1);
  EXPECT_EQ(summary["stopped_early"][0]["stop_reason"], reason);
  EXPECT_EQ(summary["stopped_early"][0]["stop"], "step_below_minimum");
  EXPECT_TRUE(contains(r.err, "[warning] branch 1 stopped early: " + reason)) << r.err;
  // The branch so far is saved, up to the failing value within the minimum step.
  const auto end_label = manifest["branches"][0]["labels"].back().get<int>();
  const auto end = read_json(out / "profiles" / ("label_" + std::to_string(end_label) + ".json"));
  const double omega = end["parameters"]["omega"];
  EXPECT_LE(omega, 1.5);
  EXPECT_GT(omega, 1.5 - 1e-3);  // the minimum step 1e-4 and the halving get this close
}

TEST_F(CliTest, ContinueThroughAModelThatThrowsStopsTheBranchWithTheModelsMessage) {
  write("case.yaml", failing_continuation("failing_oscillator", "fail_above"));
  const RunResult r = run({"continue", "case.yaml"});
  expect_numerical_stop(r, dir_ / "out",
                        {"model 'failing_oscillator'", "swimcont_model_failing_oscillator.so", "rhs", "state (x = ",
                         "parameters (omega = 1.5", "fail_above = 1.5)", "cannot be evaluated here"});
}

TEST_F(CliTest, ContinueThroughAModelReturningNaNStopsTheBranchWithTheCall) {
  write("case.yaml", failing_continuation("nan_oscillator", "nan_above"));
  const RunResult r = run({"continue", "case.yaml"}, {{"SWIMCONT_PLUGIN_PATH", test_plugin_dir().string()}});
  expect_numerical_stop(r, dir_ / "out",
                        {"model 'nan_oscillator'", "rhs", "state (x = ", "nan_above = 1.5)", "not finite"});
}

TEST_F(CliTest, ContinueWhoseStartCannotBeEvaluatedFailsWithTheMessageAndNoFolder) {
  write("case.yaml", "model:\n  plugin: failing_oscillator\n  parameters: {omega: 2, fail_above: 1}\n"
                     "continue:\n  parameter: omega\n  range: [0.5, 3]\noutput: out\n");
  const RunResult r = run({"continue", "case.yaml"});
  EXPECT_EQ(r.status, 1) << r.err;
  for (const char* part : {"model 'failing_oscillator'", "state (x = ", "parameters (omega = 2,", "cannot be evaluated here"})
    EXPECT_TRUE(contains(r.err, part)) << part << "\n" << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(CliTest, ContinueRefusesPluginsOfAnotherInterfaceVersion) {
  write("case.yaml", "model:\n  plugin: wrong_abi\ncontinue:\n  parameter: omega\n  range: [0.5, 3]\noutput: out\n");
  const RunResult r = run({"continue", "case.yaml"}, {{"SWIMCONT_PLUGIN_PATH", test_plugin_dir().string()}});
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_TRUE(contains(r.err, "error: case.yaml:2:11: key 'model.plugin': ")) << r.err;
  EXPECT_TRUE(contains(r.err, "built for model interface version 3")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// --- Interrupted runs -----------------------------------------------------------------------------

// branches.csv must be complete: a header, and every row with all columns, each a number where
// the header says so. Returns the rows per branch.
std::map<int, size_t> check_branch_table(const fs::path& file) {
  std::istringstream csv(read_file(file));
  std::string line;
  EXPECT_TRUE(std::getline(csv, line));
  const auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::stringstream s(l);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (!l.empty() && l.back() == ',') cells.emplace_back();
    return cells;
  };
  const std::vector<std::string> header = split(line);
  EXPECT_EQ(header.front(), "branch");
  EXPECT_EQ(header.back(), "formulation");
  const std::set<std::string> text_columns{"type", "formulation"};
  std::map<int, size_t> rows;
  size_t line_number = 1;
  while (std::getline(csv, line)) {
    ++line_number;
    const auto cells = split(line);
    EXPECT_EQ(cells.size(), header.size()) << "line " << line_number << ": " << line;
    if (cells.size() != header.size()) continue;
    for (size_t i = 0; i < cells.size(); ++i) {
      if (text_columns.count(header[i])) continue;
      char* end = nullptr;
      std::strtod(cells[i].c_str(), &end);
      EXPECT_TRUE(!cells[i].empty() && *end == '\0') << "line " << line_number << ", " << header[i] << ": '"
                                                      << cells[i] << "'";
    }
    ++rows[std::atoi(cells[0].c_str())];
  }
  return rows;
}

// Special points as (branch, type, observable) -> sorted parameter values.
std::map<std::string, std::vector<double>> special_points(const fs::path& out) {
  std::map<std::string, std::vector<double>> found;
  for (const char* file : {"special_points.json", "user_points.json"})
    for (const auto& s : read_json(out / file))
      found[std::to_string(s["branch"].get<int>()) + " " + s["type"].get<std::string>() + " " +
            s.value("observable", "")]
          .push_back(s["parameters"]["omega"].get<double>());
  for (auto& [key, values] : found) std::sort(values.begin(), values.end());
  return found;
}

class ContinueRunTest : public CliTest {
 protected:
  // Signals a run once its first branch is saved (listed by the manifest), `delay` later.
  RunResult interrupt_after_first_branch(pid_t pid, const fs::path& out, int signal_number, double delay_seconds) {
    // Saved means listed by the manifest, not only begun in branches.csv: the files after the
    // table take tens of ms under load.
    EXPECT_TRUE(wait_for_saved_branch(out, 120)) << "the first branch was never saved";
    std::this_thread::sleep_for(std::chrono::duration<double>(delay_seconds));
    EXPECT_EQ(::kill(pid, signal_number), 0);
    return finish(pid);
  }
};

TEST_F(ContinueRunTest, SigtermSavesACompleteBranchTableAndResumeFinishesTheRun) {
  write("case4.yaml", case4_slow("interrupted"));
  // The reference: the same run, uninterrupted.
  const RunResult reference = run({"continue", "case4.yaml", "--quiet", "--output", "reference"});
  ASSERT_EQ(reference.status, 0) << reference.err;

  const fs::path out = dir_ / "interrupted";
  const RunResult stopped = interrupt_after_first_branch(start({"continue", "case4.yaml"}), out, SIGTERM, 0.1);
  ASSERT_EQ(stopped.status, 128 + SIGTERM) << stopped.err;
  EXPECT_TRUE(contains(stopped.err, "--resume")) << "the message says how to go on:\n" << stopped.err;
  const auto manifest = read_json(out / "manifest.json");
  EXPECT_EQ(manifest["status"], "interrupted");
  EXPECT_TRUE(manifest["interrupted"].get<bool>());
  // The saved table is complete and agrees with the manifest, branch by branch.
  const auto rows = check_branch_table(out / "branches.csv");
  ASSERT_GE(manifest["branches"].size(), 2u);
  bool some_interrupted = false;
  for (const auto& b : manifest["branches"]) {
    EXPECT_EQ(rows.at(b["id"].get<int>()), b["points"].get<size_t>()) << "branch " << b["id"];
    // Every labelled point has its profile, the last point of an interrupted branch included.
    for (const auto& label : b["labels"])
      EXPECT_TRUE(fs::exists(out / "profiles" / ("label_" + std::to_string(label.get<int>()) + ".json"))) << label;
    some_interrupted |= b["stop_reason"] == "interrupted";
  }
  EXPECT_TRUE(some_interrupted);
  EXPECT_NO_THROW(read_json(out / "special_points.json"));
  EXPECT_EQ(read_json(out / "summary.json")["status"], "interrupted");
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_FALSE(contains(entry.path().filename().string(), ".tmp")) << entry.path();

  // --resume completes it, into the same folder, as the uninterrupted run.
  const RunResult resumed = run({"continue", "case4.yaml", "--resume", "--quiet"});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  const auto done = read_json(out / "manifest.json");
  EXPECT_EQ(done["status"], "completed");
  EXPECT_EQ(done["resumed"].size(), 1u);
  EXPECT_EQ(done["resumed"][0]["previous_status"], "interrupted");
  const auto expected = read_json(dir_ / "reference" / "manifest.json");
  ASSERT_EQ(done["branches"].size(), expected["branches"].size());
  const auto final_rows = check_branch_table(out / "branches.csv");
  for (size_t i = 0; i < expected["branches"].size(); ++i) {
    const auto &b = done["branches"][i], &e = expected["branches"][i];
    EXPECT_EQ(b["origin"], e["origin"]);
    EXPECT_EQ(b["stop_reason"], e["stop_reason"]);
    // The same constant step from the resumed point: the same points, give or take the one
    // step that straddles the interruption.
    EXPECT_NEAR(b["points"].get<double>(), e["points"].get<double>(), 2.0) << "branch " << b["id"];
    EXPECT_EQ(final_rows.at(b["id"].get<int>()), b["points"].get<size_t>());
  }
  const auto found = special_points(out), reference_points = special_points(dir_ / "reference");
  ASSERT_EQ(found.size(), reference_points.size());
  for (const auto& [key, values] : reference_points) {
    ASSERT_EQ(found.at(key).size(), values.size()) << key;
    for (size_t i = 0; i < values.size(); ++i)
      EXPECT_NEAR(found.at(key)[i], values[i], 1e-6 * values[i]) << key;  // located to 1e-8 in omega
  }

  // A completed run is not resumed again.
  const RunResult again = run({"continue", "case4.yaml", "--resume"});
  EXPECT_EQ(again.status, 2);
  EXPECT_TRUE(contains(again.err, "already completed")) << again.err;
}

TEST_F(ContinueRunTest, KilledRunResumesFromItsLastSavedBranch) {
  write("case4.yaml", case4_slow("killed"));
  const fs::path out = dir_ / "killed";
  const RunResult killed = interrupt_after_first_branch(start({"continue", "case4.yaml", "--quiet"}), out, SIGKILL, 0.1);
  ASSERT_EQ(killed.status, 128 + SIGKILL);
  EXPECT_EQ(read_json(out / "manifest.json")["status"], "running");  // it had no chance to say more
  check_branch_table(out / "branches.csv");
  const RunResult resumed = run({"continue", "case4.yaml", "--resume", "--quiet"});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_TRUE(contains(resumed.err, "ended without saying so")) << resumed.err;
  const auto manifest = read_json(out / "manifest.json");
  EXPECT_EQ(manifest["status"], "completed");
  ASSERT_EQ(manifest["branches"].size(), 4u);  // up, down, and the two switched at the upper pitchfork
  std::vector<std::string> origins;
  for (const auto& b : manifest["branches"]) origins.push_back(b["origin"]);
  EXPECT_EQ(origins, (std::vector<std::string>{"up", "down", "switch+", "switch-"}));
  check_branch_table(out / "branches.csv");
}

TEST_F(ContinueRunTest, ResumeRefusesAnotherConfigurationAndForce) {
  write("case4.yaml", case4_slow("run"));
  // A saved interrupted run, without computing it: start and interrupt as soon as it is saved.
  const fs::path out = dir_ / "run";
  const RunResult stopped = interrupt_after_first_branch(start({"continue", "case4.yaml", "--quiet"}), out, SIGINT, 0.0);
  ASSERT_EQ(stopped.status, 128 + SIGINT) << stopped.err;
  std::string changed = case4_slow("run");
  changed.replace(changed.find("max: 0.02"), 9, "max: 0.05");
  write("changed.yaml", changed);
  const RunResult other = run({"continue", "changed.yaml", "--resume"});
  EXPECT_EQ(other.status, 2);
  EXPECT_TRUE(contains(other.err, "the configuration differs")) << other.err;
  EXPECT_TRUE(contains(other.err, "continue.step.max")) << other.err;
  const RunResult both = run({"continue", "case4.yaml", "--resume", "--force"});
  EXPECT_EQ(both.status, 2);
  EXPECT_TRUE(contains(both.err, "--resume")) << both.err;
  const RunResult nothing = run({"continue", "case4.yaml", "--resume", "--output", "nowhere"});
  EXPECT_EQ(nothing.status, 2);
  EXPECT_TRUE(contains(nothing.err, "no run to resume")) << nothing.err;
  const RunResult fresh = run({"continue", "case4.yaml"});  // without --resume: the folder is in the way
  EXPECT_EQ(fresh.status, 2);
  EXPECT_TRUE(contains(fresh.err, "exists and is not empty")) << fresh.err;
  EXPECT_EQ(read_json(out / "manifest.json")["status"], "interrupted");  // untouched by the refusals
  // A manifest whose branch has an origin no swimcont writes is refused, naming it.
  auto manifest = nlohmann::ordered_json::parse(read_file(out / "manifest.json"));  // its key order kept
  manifest["branches"][0]["origin"] = "sideways";
  std::ofstream(out / "manifest.json") << manifest.dump(2);
  const RunResult foreign = run({"continue", "case4.yaml", "--resume"});
  EXPECT_EQ(foreign.status, 2);
  EXPECT_TRUE(contains(foreign.err, "the origin 'sideways'")) << foreign.err;
}

// --- A start from a labelled point of an earlier run ----------------------------------------------

TEST_F(CliTest, StartFromALabelOfAnEarlierRunContinuesTheSameOrbit) {
  // A first run samples omega = 3 (a user point) on its way to the upper pitchfork.
  write("first.yaml", kCase4Model +
                          "continue:\n  parameter: omega\n  range: [1.5, 10]\n  direction: up\n  switch: none\n"
                          "  user_points: [3]\n  start: {symmetric: \"true\", transient_periods: 5}\noutput: first\n");
  const RunResult first = run({"continue", "first.yaml", "--quiet"});
  ASSERT_EQ(first.status, 0) << first.err;
  const auto users = read_json(dir_ / "first" / "user_points.json");
  ASSERT_EQ(users.size(), 1u);
  double pitchfork = 0.0;
  for (const auto& s : read_json(dir_ / "first" / "special_points.json"))
    if (s["type"] == "pitchfork") pitchfork = s["parameters"]["omega"];
  ASSERT_GT(pitchfork, 8.0);
  // The second starts from that labelled orbit (not from a simulation) and finds the same pitchfork.
  write("second.yaml", kCase4Model + "continue:\n  parameter: omega\n  range: [2.5, 10]\n  direction: up\n"
                                     "  switch: none\n  start: {run: first, label: " +
                           std::to_string(users[0]["label"].get<int>()) + "}\noutput: second\n");
  const RunResult second = run({"continue", "second.yaml", "--quiet"});
  ASSERT_EQ(second.status, 0) << second.err;
  const auto manifest = read_json(dir_ / "second" / "manifest.json");
  EXPECT_EQ(manifest["start_parameters"]["omega"].get<double>(), 3.0);
  EXPECT_EQ(manifest["branches"][0]["formulation"], "symmetric");  // the label's formulation
  int found = 0;
  for (const auto& s : read_json(dir_ / "second" / "special_points.json"))
    if (s["type"] == "pitchfork") {
      ++found;
      EXPECT_NEAR(s["parameters"]["omega"].get<double>(), pitchfork, 1e-6);  // both located to 1e-8
    }
  EXPECT_EQ(found, 1);
}

}  // namespace
