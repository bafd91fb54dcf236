// `swimcont check-plugin NAME | --plugin-file FILE [--options k=v ...] [--parameters k=v ...]
//                         [--samples N] [--seed S] [--tolerance TOL]`
// checks a model plugin the way the in-tree tests check the shipped models (docs/plugin-guide.md,
// "Checking a plugin"): at random points (t, z, p) it compares df/dz, df/dp and df/dt with
// Richardson-extrapolated central differences of f (and dg/dz with those of g, when the model
// gives it), verifies the declared Z2 symmetry
// f(t + T/2, S z, p) = S f(t, z, p) (docs/theory.md, section 5), that evaluations are deterministic and that
// the combined evaluate agrees with the separate calls, and that no evaluation fails or returns
// non-finite values; it also times one evaluation. One PASS/FAIL line per check on stdout, with
// the worst error and where it was found.
//
// Exit status (docs/user-guide.md): 0 every check passes, 1 a check fails, 2 a usage error
// (neither or both of NAME and --plugin-file, a malformed k=v, an unknown option or parameter),
// 3 the plugin cannot be loaded (PluginError).
#pragma once

#include "core/model.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace swimcont::app {

struct CheckPluginOptions {
  std::string name;                                   // plugin name on the search path
  std::optional<std::filesystem::path> plugin_file;   // --plugin-file
  std::vector<std::string> options;                   // --options name=integer
  std::vector<std::string> parameters;                // --parameters name=real: centre of the samples
  int samples = 20;
  uint64_t seed = 1;
  double tolerance = 1e-6;  // relative to max(1, |entry|) of the finite-difference value
};

// What is checked; the report prints one line per kind.
enum class CheckKind {
  state_jacobian,
  parameter_jacobian,
  time_jacobian,
  observables_jacobian,
  symmetry,
  determinism,
  evaluation
};
enum class CheckVerdict { pass, fail, skipped };

// Where the worst error of a check was found.
struct CheckPoint {
  int sample = -1;
  double t = 0.0;
  Eigen::VectorXd z, p;
};

struct CheckResult {
  CheckKind kind = CheckKind::evaluation;
  CheckVerdict verdict = CheckVerdict::pass;
  double worst = 0.0;      // worst error found (relative, as the tolerance)
  double tolerance = 0.0;
  std::string entry;       // which entry had it, e.g. "d f[v] / d x"
  std::optional<CheckPoint> where;
  std::string detail;      // the failure's message or why skipped
  int points = 0;          // sample points this check covered
};

struct CheckTiming {
  double rhs_us = 0.0, rhs_and_state_jacobian_us = 0.0, full_evaluate_us = 0.0, parameter_column_us = 0.0;
  int repeats = 0;  // batches whose median is reported
};

struct CheckReport {
  std::vector<CheckResult> results;
  std::optional<CheckTiming> timing;
  bool passed() const;
};

// Runs every check on a loaded model; `centre` is the parameter vector the samples are drawn
// around (inside the declared bounds).
CheckReport check_model(const Model& model, const Eigen::VectorXd& centre, int samples, uint64_t seed,
                        double tolerance);
std::string format_report(const Model& model, const CheckReport& report);

// The whole command: loads the plugin, checks, prints; returns the exit status (catches its errors).
int run_check_plugin(const CheckPluginOptions& options);
CLI::App* add_check_plugin_subcommand(CLI::App& app, CheckPluginOptions& options);

}  // namespace swimcont::app
