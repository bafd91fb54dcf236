// `swimcont check-plugin` through the real binary (SWIMCONT_EXECUTABLE): the shipped models pass
// every check; a plugin with a wrong Jacobian or a wrong declared symmetry fails that check alone
// with the entry and the point; a model returning NaN is a FAIL naming the point, not a crash;
// the exit statuses of docs/user-guide.md (0 pass, 1 a check fails, 2 usage, 3 plugin).
#include "cli_helpers.hpp"

#include <regex>

namespace fs = std::filesystem;

namespace {

using namespace swimcont_test;

const char* const kChecks[] = {"df/dz", "df/dp", "df/dt", "dg/dz", "symmetry", "determinism", "evaluation"};

// The report line of one check ("PASS  df/dz       worst error ..."), or "" if absent.
std::string line_of(const std::string& out, const std::string& check) {
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);)
    if (line.size() > 6 && line.substr(6).rfind(check + " ", 0) == 0) return line;
  return "";
}

// The number after "worst error " on a check's line; NaN if there is none.
double worst_error(const std::string& line) {
  std::smatch m;
  if (!std::regex_search(line, m, std::regex("worst error ([-+0-9.e]+) "))) return std::nan("");
  return std::stod(m[1]);
}

// The report without its TIME line (timings vary from run to run).
std::string without_timing(const std::string& out) {
  std::istringstream in(out);
  std::string kept;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("TIME  ", 0) != 0) kept += line + "\n";
  return kept;
}

std::vector<std::pair<std::string, std::string>> test_plugins() { return {{"SWIMCONT_PLUGIN_PATH", test_plugin_dir().string()}}; }

// --- The shipped models pass --------------------------------------------------------------------

struct GoodModel {
  std::string name;
  std::vector<std::string> args;
  bool gives_dgdz = true;  // SDK models with templated observables; nlink's are hand-written without dg/dz
  std::string declares;    // the report's line of what the model declares
};
void PrintTo(const GoodModel& m, std::ostream* os) { *os << m.name; }

class ShippedModelTest : public CliTest, public ::testing::WithParamInterface<GoodModel> {};

TEST_P(ShippedModelTest, PassesEveryCheck) {
  const RunResult r = run(GetParam().args);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  for (const char* check : kChecks) {
    const std::string line = line_of(r.out, check);
    if (std::string(check) == "dg/dz" && !GetParam().gives_dgdz)
      EXPECT_EQ(line.rfind("SKIP  dg/dz       the model gives no dg/dz", 0), 0u) << r.out;
    else
      EXPECT_EQ(line.rfind("PASS  ", 0), 0u) << check << "\n" << r.out;
  }
  EXPECT_TRUE(contains(r.out, GetParam().declares)) << r.out;
  // The Jacobians agree with the finite differences far inside the stated tolerance 1e-6 (the
  // Richardson error at step 1e-3 is O(h^4); measured at most 1.3e-9, for six links), so the
  // tolerance is not what makes them pass.
  for (const char* check : {"df/dz", "df/dp", "df/dt", "dg/dz"}) {
    if (std::string(check) == "dg/dz" && !GetParam().gives_dgdz) continue;
    const double worst = worst_error(line_of(r.out, check));
    EXPECT_TRUE(worst >= 0.0 && worst < 1e-7) << check << ": " << worst << "\n" << r.out;
  }
  EXPECT_TRUE(contains(r.out, "(tolerance 1e-06 relative to max(1, |finite difference|)), 20 points")) << r.out;
  EXPECT_TRUE(contains(r.out, "S = (-1, -1")) << r.out;
  EXPECT_TRUE(contains(r.out, "TIME  one evaluation, median of 11 batches: rhs ")) << r.out;
  EXPECT_TRUE(contains(r.out, "result: PASS (7 checks)")) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

INSTANTIATE_TEST_SUITE_P(CheckPlugin, ShippedModelTest,
                         ::testing::Values(GoodModel{"nlink_3_links",
                                                     {"check-plugin", "nlink", "--options", "links=3"},
                                                     false,
                                                     "kind: forced; angle states: none; orientation state: none; "
                                                     "body geometry: 3 links"},
                                           GoodModel{"nlink_6_links_body_link_2",
                                                     {"check-plugin", "--options", "links=6,body_link=2", "nlink"},
                                                     false,
                                                     "body geometry: 6 links"},
                                           GoodModel{"nlink_free_joint_1",
                                                     {"check-plugin", "--options", "links=3,free_joint=1", "nlink"},
                                                     false,
                                                     "angle states: phi_1 (period 2 pi)"},
                                           GoodModel{"magnetic_3_links", {"check-plugin", "magnetic"}, true,
                                                     "kind: forced; angle states: theta_1 (period 2 pi); orientation "
                                                     "state: theta_1; body geometry: 3 links"},
                                           GoodModel{"duffing", {"check-plugin", "duffing"}, true,
                                                     "kind: forced; angle states: none; orientation state: none; "
                                                     "body geometry: none"},
                                           GoodModel{"linear_oscillator", {"check-plugin", "linear_oscillator"}, true,
                                                     "angle states: none"}),
                         [](const auto& info) { return info.param.name; });

TEST_F(CliTest, CheckPluginIsReproducibleForASeedAndMovesWithIt) {
  const RunResult a = run({"check-plugin", "duffing", "--seed", "7", "--samples", "5"});
  const RunResult b = run({"check-plugin", "duffing", "--seed", "7", "--samples", "5"});
  const RunResult c = run({"check-plugin", "duffing", "--seed", "8", "--samples", "5"});
  ASSERT_EQ(a.status, 0) << a.out << a.err;
  EXPECT_TRUE(contains(a.out, "5 random points, seed 7")) << a.out;
  EXPECT_TRUE(contains(line_of(a.out, "df/dz"), ", 5 points")) << a.out;
  EXPECT_EQ(without_timing(a.out), without_timing(b.out));
  EXPECT_NE(without_timing(a.out), without_timing(c.out));
}

// --- Broken plugins fail the right check ----------------------------------------------------------

TEST_F(CliTest, CheckPluginFindsAWrongStateJacobian) {
  const RunResult r = run({"check-plugin", "wrong_jacobian"}, test_plugins());
  ASSERT_EQ(r.status, 1) << r.out << r.err;
  const std::string line = line_of(r.out, "df/dz");
  EXPECT_EQ(line.rfind("FAIL  ", 0), 0u) << r.out;
  EXPECT_TRUE(contains(line, "in d f[v] / d x")) << line;  // the entry with the wrong sign
  // +k instead of -k: |k - (-k)| / max(1, k) = 2 for the sampled k near 2.
  EXPECT_NEAR(worst_error(line), 2.0, 1e-6) << line;
  EXPECT_TRUE(contains(r.out, "at sample ")) << r.out;
  EXPECT_TRUE(contains(r.out, "t = ")) << r.out;
  for (const char* check : {"df/dp", "df/dt", "symmetry", "determinism", "evaluation"})
    EXPECT_EQ(line_of(r.out, check).rfind("PASS  ", 0), 0u) << check << "\n" << r.out;
  EXPECT_TRUE(contains(r.out, "result: FAIL (1 of 7 checks: df/dz)")) << r.out;
}

TEST_F(CliTest, CheckPluginFindsAWrongDeclaredSymmetry) {
  const RunResult r = run({"check-plugin", "wrong_symmetry"}, test_plugins());
  ASSERT_EQ(r.status, 1) << r.out << r.err;
  const std::string line = line_of(r.out, "symmetry");
  EXPECT_EQ(line.rfind("FAIL  ", 0), 0u) << r.out;
  EXPECT_TRUE(contains(line, "S = (-1, 1)")) << line;
  EXPECT_GT(worst_error(line), 1e-3) << line;
  for (const char* check : {"df/dz", "df/dp", "df/dt", "determinism", "evaluation"})
    EXPECT_EQ(line_of(r.out, check).rfind("PASS  ", 0), 0u) << check << "\n" << r.out;
  EXPECT_TRUE(contains(r.out, "result: FAIL (1 of 7 checks: symmetry)")) << r.out;
}

TEST_F(CliTest, CheckPluginReportsNaNAsAFailureNamingThePointNotACrash) {
  // omega is drawn in [0.9, 1.1], always above nan_above, drawn in [0.45, 0.55]: every point gives NaN.
  const RunResult r = run({"check-plugin", "nan_oscillator", "--parameters", "nan_above=0.5"}, test_plugins());
  ASSERT_EQ(r.status, 1) << r.out << r.err;
  const std::string line = line_of(r.out, "evaluation");
  EXPECT_EQ(line.rfind("FAIL  ", 0), 0u) << r.out;
  for (const char* part : {"20 of 20 sample points failed", "model 'nan_oscillator'", "rhs failed at t = ",
                           "state (x = ", "nan_above = 0.", "the result is not finite"})
    EXPECT_TRUE(contains(line, part)) << part << "\n" << line;
  EXPECT_TRUE(contains(r.out, "at sample 0: t = ")) << r.out;
  EXPECT_EQ(line_of(r.out, "df/dz").rfind("SKIP  df/dz       no sample point could be evaluated", 0), 0u) << r.out;
  EXPECT_TRUE(contains(r.out, "result: FAIL (1 of 7 checks: evaluation)")) << r.out;
}

TEST_F(CliTest, CheckPluginChecksThePointsThatEvaluateWhenSomeGiveNaN) {
  // nan_above = 1 inside omega's range [0.9, 1.1]: some points fail, the others are checked.
  const RunResult r = run({"check-plugin", "nan_oscillator", "--parameters", "nan_above=1"}, test_plugins());
  ASSERT_EQ(r.status, 1) << r.out << r.err;
  std::smatch m;
  const std::string line = line_of(r.out, "evaluation");
  ASSERT_TRUE(std::regex_search(line, m, std::regex("FAIL  evaluation  ([0-9]+) of 20 sample points failed"))) << r.out;
  const int failed = std::stoi(m[1]);
  EXPECT_GT(failed, 0);
  EXPECT_LT(failed, 20);
  EXPECT_TRUE(contains(line_of(r.out, "df/dz"), ", " + std::to_string(20 - failed) + " points")) << r.out;
  EXPECT_EQ(line_of(r.out, "df/dz").rfind("PASS  ", 0), 0u) << r.out;
}

TEST_F(CliTest, CheckPluginLoadsAPluginFile) {
  // nan_oscillator without nan_above is a correct model; parameters at infinity are left out of
  // the finite differences and say so.
  const std::string library = (test_plugin_dir() / "swimcont_model_nan_oscillator.so").string();
  const RunResult r = run({"check-plugin", "--plugin-file", library});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, library)) << r.out;
  EXPECT_TRUE(contains(line_of(r.out, "df/dp"), "not differentiated (value not finite or too close to a bound): nan_above"))
      << r.out;
}

// --- Usage and plugin errors ----------------------------------------------------------------------

struct BadCall {
  std::string name;
  std::vector<std::string> args;
  int status;
  std::string message;
};
void PrintTo(const BadCall& b, std::ostream* os) { *os << b.name; }

class CheckPluginBadCallTest : public CliTest, public ::testing::WithParamInterface<BadCall> {};

TEST_P(CheckPluginBadCallTest, ExitStatusAndOneMessage) {
  const BadCall& c = GetParam();
  const RunResult r = run(c.args, test_plugins());
  EXPECT_EQ(r.status, c.status) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, c.message)) << r.err;
  EXPECT_FALSE(contains(r.out, "result:")) << r.out;  // nothing checked
}

INSTANTIATE_TEST_SUITE_P(
    CheckPlugin, CheckPluginBadCallTest,
    ::testing::Values(
        BadCall{"no_plugin", {"check-plugin"}, 2, "give a plugin NAME or --plugin-file FILE (exactly one)"},
        BadCall{"name_and_file", {"check-plugin", "duffing", "--plugin-file", "x.so"}, 2, "(exactly one)"},
        BadCall{"malformed_option", {"check-plugin", "nlink", "--options", "links"}, 2,
                "--options links: expected NAME=VALUE"},
        BadCall{"unknown_option", {"check-plugin", "nlink", "--options", "link=3"}, 2,
                "model 'nlink' has no option 'link' (it has: links, body_link, free_joint)"},
        BadCall{"option_not_integer", {"check-plugin", "nlink", "--options", "links=3.5"}, 2,
                "'3.5' is not an integer"},
        BadCall{"option_out_of_range", {"check-plugin", "nlink", "--options", "links=1"}, 2, "--options: "},
        BadCall{"unknown_parameter", {"check-plugin", "duffing", "--parameters", "omgea=1"}, 2, "--parameters omgea=1: "},
        BadCall{"parameter_outside_bounds", {"check-plugin", "duffing", "--parameters", "omega=-1"}, 2,
                "outside the admissible range (0, inf) of 'omega'"},
        BadCall{"no_samples", {"check-plugin", "duffing", "--samples", "0"}, 2, "--samples: must be at least 1"},
        BadCall{"unknown_plugin", {"check-plugin", "dufing"}, 3, "did you mean 'duffing'?"},
        BadCall{"other_interface_version", {"check-plugin", "wrong_abi"}, 3,
                "was built for model interface version 3, this swimcont speaks version 2"},
        BadCall{"version_1_plugin", {"check-plugin", "abi_version_1"}, 3,
                "was built for model interface version 1, this swimcont speaks version 2: rebuild the plugin"},
        BadCall{"missing_file", {"check-plugin", "--plugin-file", "missing.so"}, 3, "plugin file missing.so does not exist"}),
    [](const auto& info) { return info.param.name; });

}  // namespace
