// The command registry: each `swimcont <command>` is one Command (name, one-line summary, the
// option table of its YAML file, extra flags, run function). main.cpp hands the command line to
// swimcont_main, which builds the CLI11 parser from registered_commands(), so adding a command
// is one entry there (see apps/options.hpp for writing its option table).
//
// Every command gets the same command line:
//   swimcont <command> CONFIG [--output DIR] [--force] [--verbose | --quiet]
//                             [--plugin-file PATH] [--explain [--format text|markdown]]
//
// Exit status (docs/user-guide.md):
//   0  success
//   1  the run failed (numerical failure, model evaluation error, I/O error); what exists is saved
//   2  invalid input: a configuration error (FILE:LINE:COLUMN: key 'a.b': problem), a usage
//      error, or an output folder that exists and is not empty (without --force); nothing is run
//      and no output folder is created
//   3  the plugin cannot be used: not found on the search path, not a swimcont plugin, or
//      built for another model interface version (still reported at its file:line:key);
//      swimcont_mpi: its MPI module, or a library the module needs (Open MPI's), cannot be
//      loaded (apps/mpi/launcher.cpp); nothing is run
//   128 + signal (130 for SIGINT, 143 for SIGTERM): interrupted; the finished steps are saved
//      and the manifest says "interrupted"
#pragma once

#include "apps/exit_status.hpp"
#include "apps/model_config.hpp"
#include "apps/options.hpp"
#include "apps/version.hpp"
#include "core/errors.hpp"

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace swimcont::app {

// A command-line mistake (missing CONFIG, output folder in the way, ...): exit 2.
class UsageError : public Error {
 public:
  using Error::Error;
};

enum class Verbosity { quiet, normal, verbose };

// The parsed command line of one command.
struct CommandLine {
  std::string command;
  std::optional<std::filesystem::path> config;
  std::optional<std::filesystem::path> output;       // --output
  std::optional<std::filesystem::path> plugin_file;  // --plugin-file
  bool force = false;
  bool explain = false;
  std::string explain_format = "text";
  Verbosity verbosity = Verbosity::normal;
  std::set<std::string> flags;          // the command's extra flags that were given (without "--")
  std::map<std::string, std::string> values;  // the command's extra options with a value (--jobs 4), as given
  std::vector<std::string> arguments;   // argv as given, for the manifest
};

struct CommandFlag {
  std::string name;  // without "--", e.g. "resume"
  std::string doc;
  bool takes_value = false;  // --name VALUE (into CommandLine::values) rather than a switch
};

struct Command {
  std::string name;
  std::string summary;
  std::function<std::shared_ptr<const OptionTable>()> config_table;  // root table of its YAML file
  std::vector<CommandFlag> flags;
  std::function<int(const CommandLine&)> run;  // returns the exit status; may throw (see run_command)
  // Keys a particular file need not give (sweep: the required keys of the other jobs' sections).
  std::function<void(const ConfigDocument&, ValidationContext&)> extend_context = {};
};

// Every command, in the order `swimcont --help` lists them.
const std::vector<Command>& registered_commands();
const Command* find_command(std::string_view name);

// Text for a terminal: control characters (a key or plugin name with an escape sequence in it)
// shown as \xNN instead of reaching the terminal; newlines and tabs kept.
std::string terminal_safe(std::string_view text);
// "error: <message>" on stderr, terminal_safe.
void print_error(std::string_view message);

// Sets up spdlog (stderr; --quiet: warnings and errors only; --verbose: debug).
void configure_logging(Verbosity verbosity);

// Runs one command: --explain, or the run function; turns exceptions into the message on stderr
// and the exit status above.
int run_command(const Command& command, const CommandLine& line);
// Inside a catch block: prints the exception being handled and returns its exit status (the
// mapping above, for every command: ConfigError and UsageError 2, PluginError 3, others 1).
int report_current_exception();

// The whole program: parse argv with CLI11 and dispatch.
int swimcont_main(int argc, const char* const* argv);

// What every run starts with: the validated file, the loaded model and the output folder,
// checked (absent, empty, or --force) but not yet created. Throws ConfigError, PluginError, UsageError.
// reuse_output: the folder is an earlier run's, to be added to (`continue --resume`): not checked here.
struct PreparedRun {
  std::shared_ptr<const ConfigDocument> document;
  ConfigSection root;
  LoadedModel model;
  std::filesystem::path output;
};
PreparedRun prepare_run(const Command& command, const CommandLine& line, bool reuse_output = false);

// The manifest's record of the input: config file, config as read and resolved, model.
nlohmann::ordered_json describe_input(const PreparedRun& run);

}  // namespace swimcont::app
