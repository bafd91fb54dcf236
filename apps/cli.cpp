// The command line: CLI11 (Debian's libcli11-dev, header only) builds one subcommand per
// registered command, all with the same options.
#include "apps/check_plugin_command.hpp"
#include "apps/command.hpp"
#include "apps/plot_command.hpp"
#include "apps/reproduce_command.hpp"
#include "core/thread_pool.hpp"

#include <CLI/CLI.hpp>

#include <iostream>

namespace swimcont::app {

namespace {

struct ParsedOptions {
  std::string config, output, plugin_file, format = "text";
  bool force = false, explain = false, verbose = false, quiet = false;
  int threads = 0;
  std::vector<std::pair<std::string, bool>> flags;
  std::vector<std::pair<std::string, std::string>> values;
};

}  // namespace

int swimcont_main(int argc, const char* const* argv) {
  CLI::App app{"swimcont: periodic gaits of microswimmers (Purcell-type link chains in Stokes flow): "
               "simulation, continuation of periodic orbits, bifurcations, optimisation.\n"
               "Run `swimcont <command> --help` for a command's options and `swimcont <command> --explain` "
               "for the keys of its YAML file."};
  app.set_version_flag("--version", std::string("swimcont ") + version());
  app.require_subcommand(0, 1);

  // An empty path given on purpose is a mistake, not "use the default" (`--plugin-file ''`).
  const CLI::Validator non_empty([](std::string& value) { return value.empty() ? std::string("must not be empty") : ""; },
                                 "NOT EMPTY");
  const auto& commands = registered_commands();
  std::vector<ParsedOptions> parsed(commands.size());
  std::vector<CLI::App*> subcommands;
  for (size_t i = 0; i < commands.size(); ++i) {
    const Command& c = commands[i];
    ParsedOptions& p = parsed[i];
    CLI::App* sub = app.add_subcommand(c.name, c.summary);
    sub->add_option("config", p.config, "YAML configuration file of the run")->check(non_empty);
    sub->add_option("-o,--output", p.output, "output folder (overrides the file's 'output')")->check(non_empty);
    sub->add_flag("--force", p.force, "reuse a non-empty output folder, replacing the files this run writes");
    auto* verbose = sub->add_flag("-v,--verbose", p.verbose, "log every step (debug level)");
    auto* quiet = sub->add_flag("-q,--quiet", p.quiet, "log warnings and errors only");
    verbose->excludes(quiet);
    sub->add_flag("--explain", p.explain,
                  "print the keys of the YAML file (with CONFIG: also its model's options and parameters)");
    sub->add_option("--format", p.format, "format of --explain")->check(CLI::IsMember({"text", "markdown"}));
    sub->add_option("--plugin-file", p.plugin_file,
                    "load the model from this shared library instead of by name (a plugin is code: "
                    "only this flag loads one from an explicit path)")
        ->check(non_empty);
    sub->add_option("--threads", p.threads,
                    "threads for the per-interval work of continuation (0: all cores; results are the same)")
        ->check(CLI::NonNegativeNumber);
    p.flags.reserve(c.flags.size());
    p.values.reserve(c.flags.size());
    for (const auto& f : c.flags) {
      if (f.takes_value) {
        p.values.emplace_back(f.name, "");
        sub->add_option("--" + f.name, p.values.back().second, f.doc)->check(non_empty);
        continue;
      }
      p.flags.emplace_back(f.name, false);
      sub->add_flag("--" + f.name, p.flags.back().second, f.doc);
    }
    subcommands.push_back(sub);
  }
  // `plot` takes a run's output folder, not a YAML file: its own options (apps/plot_command.hpp).
  PlotOptions plot_options;
  CLI::App* plot = add_plot_subcommand(app, plot_options);
  ReproduceOptions reproduce_options;
  CLI::App* reproduce = add_reproduce_subcommand(app, reproduce_options);
  // `check-plugin` takes a plugin name or file (apps/check_plugin_command.hpp).
  CheckPluginOptions check_plugin_options;
  CLI::App* check_plugin = add_check_plugin_subcommand(app, check_plugin_options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);  // prints help, version or the message
    return status == 0 ? kExitSuccess : kExitUsage;
  }
  if (plot->parsed()) return run_plot(plot_options);
  if (check_plugin->parsed()) return run_check_plugin(check_plugin_options);
  if (reproduce->parsed()) {
    try {
      return run_reproduce(reproduce_options);
    } catch (...) {
      return report_current_exception();
    }
  }

  for (size_t i = 0; i < commands.size(); ++i) {
    if (!subcommands[i]->parsed()) continue;
    const ParsedOptions& p = parsed[i];
    set_default_thread_count(p.threads);
    CommandLine line;
    line.command = commands[i].name;
    if (!p.config.empty()) line.config = p.config;
    if (!p.output.empty()) line.output = p.output;
    if (!p.plugin_file.empty()) line.plugin_file = p.plugin_file;
    line.force = p.force;
    line.explain = p.explain;
    line.explain_format = p.format;
    line.verbosity = p.quiet ? Verbosity::quiet : p.verbose ? Verbosity::verbose : Verbosity::normal;
    for (const auto& [name, given] : p.flags)
      if (given) line.flags.insert(name);
    for (const auto& [name, value] : p.values)
      if (!value.empty()) line.values[name] = value;
    for (int a = 0; a < argc; ++a) line.arguments.emplace_back(argv[a]);
    return run_command(commands[i], line);
  }
  std::cerr << app.help();
  return kExitUsage;
}

}  // namespace swimcont::app
