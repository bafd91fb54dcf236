#include "apps/plot_command.hpp"

#include "apps/child_process.hpp"

#include "apps/command.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <stdlib.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>

namespace fs = std::filesystem;

namespace swimcont::app {

namespace {

// The data file each command's folder must hold for a figure to be possible.
const char* data_file_of(const std::string& command) {
  if (command == "simulate") return "trajectory.csv";
  if (command == "continue") return "branches.csv";
  if (command == "optimise") return "iterations.csv";
  if (command == "sweep") return "cells.csv";
  return nullptr;
}

[[maybe_unused]] fs::path executable_dir() { return this_executable().parent_path(); }

std::string join(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

std::string non_empty_env(const char* name) {
  const char* value = std::getenv(name);
  return value ? std::string(value) : std::string();
}

}  // namespace

std::string check_plot_folder(const fs::path& folder) {
  const std::string name = folder.string();
  std::error_code ec;
  if (!fs::exists(folder, ec)) throw UsageError("swimcont plot: no folder '" + name + "'");
  if (!fs::is_directory(folder, ec))
    throw UsageError("swimcont plot: '" + name + "' is not a folder (give the output folder of a swimcont run)");
  const fs::path manifest_path = folder / "manifest.json";
  if (!fs::is_regular_file(manifest_path, ec))
    throw UsageError("swimcont plot: '" + name + "' is not a swimcont output folder: it has no manifest.json");
  nlohmann::json manifest;
  try {
    std::ifstream in(manifest_path);
    manifest = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw UsageError("swimcont plot: '" + name + "' is not a swimcont output folder: manifest.json is not valid JSON (" +
                     e.what() + ")");
  }
  if (!manifest.is_object() || !manifest.contains("command") || !manifest["command"].is_string())
    throw UsageError("swimcont plot: '" + name + "' is not a swimcont output folder: manifest.json names no command");
  const std::string command = manifest["command"];
  const char* data = data_file_of(command);
  if (!data)
    throw UsageError("swimcont plot: '" + name + "' was written by `swimcont " + command +
                     "`; swimcont plot draws the folders of `swimcont simulate`, `swimcont continue`, `swimcont optimise` and "
                     "`swimcont sweep`");
  if (!fs::is_regular_file(folder / data, ec)) {
    const std::string status = manifest.value("status", std::string("unknown"));
    throw UsageError("swimcont plot: '" + name + "' has no " + data + ": the " + command +
                     " run saved no results (its manifest says status '" + status + "')");
  }
  return command;
}

fs::path plot_python() {
  if (const std::string python = non_empty_env("SWIMCONT_PYTHON"); !python.empty()) return python;
  // Debian's python3-matplotlib belongs to /usr/bin/python3; a pyenv or venv python3 found
  // first on PATH usually lacks it.
  if (::access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  return "python3";
}

bool holds_package(const fs::path& dir) {
  std::error_code ec;
  return !dir.empty() && fs::is_regular_file(dir / "swimcont" / "plot" / "files.py", ec);
}

fs::path plot_package_dir() {
  if (const std::string dir = non_empty_env("SWIMCONT_PYTHON_PACKAGE_DIR"); !dir.empty()) return dir;
  std::vector<fs::path> candidates;
  // A relocatable install first (<prefix>/bin/swimcont beside <prefix>/<python dir>), then the
  // build tree's package (a build-tree binary has no such neighbour), then the configured prefix.
#ifdef SWIMCONT_PYTHON_INSTALL_DIR
  if (const fs::path exe = executable_dir(); !exe.empty())
    candidates.push_back(exe.parent_path() / SWIMCONT_PYTHON_INSTALL_DIR);
  candidates.emplace_back(SWIMCONT_PYTHON_BUILD_DIR);
  candidates.emplace_back(SWIMCONT_PYTHON_INSTALL_FULL_DIR);
#endif
  for (const auto& c : candidates)
    if (holds_package(c)) return c;
  return {};
}

std::vector<std::string> python_module_command(const std::string& module) {
  const fs::path package = plot_package_dir();
  if (package.empty())
    throw Error(
        "swimcont plot: its figures are drawn by the Python package swimcont (swimcont.plot), which this build "
        "lacks: build with -DSWIMCONT_BUILD_PYTHON=ON (needs pybind11-dev and python3-dev; it is off under "
        "SWIMCONT_SANITIZE), install it with cmake --install, or set SWIMCONT_PYTHON_PACKAGE_DIR to the folder "
        "holding swimcont/");
  // The package first on the child's path (this process only starts children and exits).
  const std::string path = non_empty_env("PYTHONPATH");
  const std::string first = package.string();
  if (path != first && !path.starts_with(first + ":"))
    ::setenv("PYTHONPATH", (path.empty() ? first : first + ":" + path).c_str(), 1);
  return {plot_python().string(), "-m", module};
}

int run_plot(const PlotOptions& options) {
  try {
    check_plot_folder(options.folder);
    std::vector<std::string> args = python_module_command("swimcont._plot_command");
    const fs::path python = args.front();
    args.push_back(options.folder.string());

    if (options.output) args.insert(args.end(), {"--output", options.output->string()});
    if (!options.formats.empty()) args.insert(args.end(), {"--format", join(options.formats, ",")});
    if (!options.y.empty()) args.insert(args.end(), {"--y", join(options.y, ",")});
    if (options.measure) args.insert(args.end(), {"--measure", *options.measure});
    if (options.log_x) args.emplace_back(*options.log_x ? "--logx" : "--linx");
    if (!options.animation) args.emplace_back("--no-animation");
    if (options.quiet) args.emplace_back("--quiet");

    const ChildResult child = run_child(args);
    if (!child.started)
      throw Error("swimcont plot: cannot run Python '" + python.string() + "' (" + std::strerror(child.spawn_error) +
                  "): install Debian's python3 and python3-matplotlib (sudo apt-get install python3-matplotlib) "
                  "or set SWIMCONT_PYTHON to a Python that has matplotlib");
    const int status = child.exit_status;
    // posix_spawnp reports a missing interpreter as the child's exit status 127.
    if (status == 127 && python.string().find('/') == std::string::npos)
      throw Error("swimcont plot: cannot run Python '" + python.string() +
                  "': install Debian's python3 and python3-matplotlib (sudo apt-get install python3-matplotlib) "
                  "or set SWIMCONT_PYTHON to a Python that has matplotlib");
    return status;  // the package's own: 0, 1 (failure, matplotlib missing) or 2 (usage)
  } catch (...) {
    return report_current_exception();
  }
}

CLI::App* add_plot_subcommand(CLI::App& app, PlotOptions& options) {
  CLI::App* sub = app.add_subcommand(
      "plot",
      "figures from the output folder of a simulate, continue, optimise or sweep run (matplotlib; PNG, SVG, PDF): "
      "bifurcation diagrams, orbit profiles, time series, phase portraits, x-y trajectories, stroke animation, "
      "optimisation history and optimal orbit, atlas maps of a sweep");
  sub->add_option_function<std::string>(
         "folder", [&options](const std::string& folder) { options.folder = folder; },
         "output folder of a swimcont simulate, continue, optimise or sweep run")
      ->required();
  sub->add_option_function<std::string>(
      "-o,--output", [&options](const std::string& output) { options.output = output; },
      "folder for the figures (default FOLDER/figures)");
  sub->add_option("--format", options.formats, "figure formats, comma-separated (default png,svg)")
      ->delimiter(',')
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
  sub->add_option("--y", options.y,
                  "continue: columns of branches.csv on the y axes, comma-separated, one panel each "
                  "(default mean_<first state>,max_multiplier)")
      ->delimiter(',');
  sub->add_option_function<std::string>(
      "--measure", [&options](const std::string& measure) { options.measure = measure; },
      "sweep: the measure the atlas maps, e.g. V_bar, d, max_multiplier, delta_theta (default V_bar where the "
      "cells have it, else max_multiplier)");
  auto* logx = sub->add_flag_callback("--logx", [&options] { options.log_x = true; },
                                      "continue: logarithmic parameter axis (default: as the run's continue.scale)");
  auto* linx = sub->add_flag_callback("--linx", [&options] { options.log_x = false; }, "continue: linear parameter axis");
  logx->excludes(linx);
  sub->add_flag_callback("--no-animation", [&options] { options.animation = false; },
                         "simulate: skip the stroke animation (stroke.gif)");
  sub->add_flag("-q,--quiet", options.quiet, "print warnings and errors only (not the list of figures)");
  return sub;
}

}  // namespace swimcont::app
