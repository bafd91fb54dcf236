// `swimcont plot FOLDER`: figures from the output folder of a simulate, continue, optimise or
// sweep run (docs/plotting.md). Unlike the other commands it reads no YAML file: its argument is
// a folder, so it has its own command line (add_plot_subcommand) beside the registered commands.
//
//   swimcont plot FOLDER [--output DIR] [--format png,svg] [--y LIST] [--measure NAME]
//                        [--logx | --linx] [--no-animation] [--quiet]
//
// The figures are drawn by the Python package swimcont (swimcont.plot, the same code a notebook
// calls; python/), run as `python3 -m swimcont._plot_command` by Debian's /usr/bin/python3 (a
// python3 found first on PATH may lack matplotlib) with the package first on PYTHONPATH: the
// build tree's <build>/python for the build tree's binary, <prefix>/lib/python3/dist-packages
// after `cmake --install`. $SWIMCONT_PYTHON and $SWIMCONT_PYTHON_PACKAGE_DIR override both. The
// folder is checked here first, so its errors read the same whether or not Python works. Exit
// status as in apps/command.hpp: 0 success, 1 failure (Python, matplotlib or the package missing,
// unreadable data), 2 usage (no such folder, not a swimcont output folder, a --y column or a
// --measure the run does not have).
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
  std::optional<std::string> measure;             // sweep: the atlas's measure; empty: the default
  std::optional<bool> log_x;                      // empty: as the run's continue.scale
  bool animation = true;                          // simulate: stroke.gif
  bool quiet = false;
};

// What `swimcont plot` checks before starting Python: the folder exists and has a manifest.json
// naming the command that wrote it (simulate or continue) and that command's data file.
// Returns the command; throws UsageError (exit 2) otherwise.
std::string check_plot_folder(const std::filesystem::path& folder);

// The interpreter and the folder holding the package swimcont, found as described above. The
// folder is empty when none of the candidates holds the package.
std::filesystem::path plot_python();
std::filesystem::path plot_package_dir();

// {python, "-m", module}: a module of the package run by the interpreter above, with the package
// first on PYTHONPATH (set in this process's environment for its children). Error (exit 1) saying
// how to build the package when none is found.
std::vector<std::string> python_module_command(const std::string& module);

// Runs the package's plot command; prints errors ("error: ...") on stderr; returns the exit status.
int run_plot(const PlotOptions& options);

// Adds the `plot` subcommand to the command line; when it was parsed, call run_plot(options).
CLI::App* add_plot_subcommand(CLI::App& app, PlotOptions& options);

}  // namespace swimcont::app
