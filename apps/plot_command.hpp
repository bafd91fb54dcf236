// `swimcont plot FOLDER`: figures from the output folder of a simulate or continue run
// (docs/plotting.md). Unlike the other commands it reads no YAML file: its argument is a folder,
// so it has its own command line (add_plot_subcommand) beside the registered commands.
//
//   swimcont plot FOLDER [--output DIR] [--format png,svg] [--y LIST] [--logx | --linx]
//                        [--no-animation] [--quiet]
//
// The figures are drawn by the script swimcont ships (scripts/swimcont_plot.py, installed as
// <prefix>/share/swimcont/swimcont_plot.py) with matplotlib, run by Debian's /usr/bin/python3
// (a python3 found first on PATH may lack matplotlib); $SWIMCONT_PYTHON and
// $SWIMCONT_PLOT_SCRIPT override both. The folder is checked here first, so its errors read the
// same whether or not Python works. Exit status as in apps/command.hpp: 0 success, 1 failure
// (Python or matplotlib missing, unreadable data), 2 usage (no such folder, not a swimcont
// output folder, a --y column the run does not have).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace swimcont::app {

struct PlotOptions {
  std::filesystem::path folder;
  std::optional<std::filesystem::path> output;    // default FOLDER/figures
  std::vector<std::string> formats{"png", "svg"};  // png, svg, pdf
  std::vector<std::string> y;                     // continue: columns of branches.csv; empty: the default
  std::optional<bool> log_x;                      // empty: as the run's continue.scale
  bool animation = true;                          // simulate: stroke.gif
  bool quiet = false;
};

// What `swimcont plot` checks before starting Python: the folder exists and has a manifest.json
// naming the command that wrote it (simulate or continue) and that command's data file.
// Returns the command; throws UsageError (exit 2) otherwise.
std::string check_plot_folder(const std::filesystem::path& folder);

// The interpreter and the script, found as described above. The script path is empty when
// none of the candidates exists.
std::filesystem::path plot_python();
std::filesystem::path plot_script();

// Runs the plotting script; prints errors ("error: ...") on stderr; returns the exit status.
int run_plot(const PlotOptions& options);

// Adds the `plot` subcommand to the command line; when it was parsed, call run_plot(options).
CLI::App* add_plot_subcommand(CLI::App& app, PlotOptions& options);

}  // namespace swimcont::app
