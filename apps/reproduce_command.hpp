// `swimcont reproduce [--output DIR]`: regenerates the figures of the paper's sections 3-5
// (Figs. 2-15) from the shipped examples into one folder. Each figure is a
// list of runs of shipped examples (examples/*.yaml, run by this same binary as
// `simulate`/`continue`) and the `plot` of their folders; Fig. 9, the stability limit curve in
// the (k_1, omega) plane, comes from repeated one-parameter continuations in omega, one per k_1
// (no two-parameter continuation yet), whose pitchforks make the curve. The folder gets one
// subfolder per run, figures/ with every figure named after the paper's, and index.md listing
// them with the paper's captions (docs/paper-reproduction.md shows them beside the paper's
// numbers).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace swimcont::app {

struct ReproduceOptions {
  std::optional<std::filesystem::path> output;  // default: reproduction
  std::vector<std::string> only;                // figure ids to make ("fig6"), empty: all
  bool force = false;
  bool quiet = false;
};

int run_reproduce(const ReproduceOptions& options);
CLI::App* add_reproduce_subcommand(CLI::App& app, ReproduceOptions& options);

}  // namespace swimcont::app
