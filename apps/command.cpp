#include "apps/command.hpp"

#include "apps/run_output.hpp"
#include "apps/continue_command.hpp"
#include "apps/optimise_command.hpp"
#include "apps/simulate_command.hpp"
#include "apps/sweep_command.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>

namespace fs = std::filesystem;

namespace swimcont::app {

const std::vector<Command>& registered_commands() {
  // An explicit list rather than self-registering statics: the commands live in a static
  // library, whose unreferenced objects the linker would drop.
  static const std::vector<Command> commands = {simulate_command(), continue_command(), optimise_command(), sweep_command()};
  return commands;
}

const Command* find_command(std::string_view name) {
  for (const auto& c : registered_commands())
    if (c.name == name) return &c;
  return nullptr;
}

void configure_logging(Verbosity verbosity) {
  auto logger = std::make_shared<spdlog::logger>("swimcont", std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  logger->set_pattern("%^[%l]%$ %v");
  logger->set_level(verbosity == Verbosity::quiet     ? spdlog::level::warn
                    : verbosity == Verbosity::verbose ? spdlog::level::debug
                                                      : spdlog::level::info);
  spdlog::set_default_logger(logger);
}

std::string terminal_safe(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\n' && c != '\t') || u == 0x7F) {
      char code[8];
      std::snprintf(code, sizeof code, "\\x%02X", u);
      out += code;
    } else {
      out += c;
    }
  }
  return out;
}

void print_error(std::string_view message) { std::cerr << "error: " << terminal_safe(message) << std::endl; }

static int explain(const Command& command, const CommandLine& line) {
  const auto table = command.config_table();
  if (line.explain_format == "markdown") {
    std::cout << explain_markdown(*table);
    return kExitSuccess;
  }
  std::cout << "swimcont " << command.name << ": " << command.summary << "\n\n"
            << "Keys of its YAML file (one file per run):\n\n"
            << explain_text(*table);
  if (line.config) {
    auto doc = ConfigDocument::load(*line.config);
    ValidationContext context;
    context.provided_elsewhere = {"output"};
    if (line.plugin_file) context.provided_elsewhere.insert("model.plugin");
    if (command.extend_context) command.extend_context(*doc, context);
    const ConfigSection root = validate_config(doc, table, context);
    const LoadedModel loaded = load_model(root.section("model"), line.plugin_file);
    std::cout << "\n" << explain_model(loaded);
  } else {
    std::cout << "\nThe keys of model.options and model.parameters depend on the plugin: pass a CONFIG to\n"
              << "list those of its model. Plugins found: ";
    const auto plugins = available_plugins(PluginLoader());
    for (size_t i = 0; i < plugins.size(); ++i) std::cout << (i ? ", " : "") << plugins[i];
    std::cout << (plugins.empty() ? "(none)" : "") << "\n";
  }
  return kExitSuccess;
}

int report_current_exception() {
  try {
    throw;
  } catch (const PluginConfigError& e) {
    print_error(e.what());
    return kExitPluginError;
  } catch (const ConfigError& e) {
    print_error(e.what());
    return kExitUsage;
  } catch (const UsageError& e) {
    print_error(e.what());
    return kExitUsage;
  } catch (const PluginError& e) {
    print_error(e.what());
    return kExitPluginError;
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitFailure;
  } catch (...) {
    print_error("unknown error");
    return kExitFailure;
  }
}

int run_command(const Command& command, const CommandLine& line) {
  configure_logging(line.verbosity);
  try {
    if (line.explain) return explain(command, line);
    if (!line.config) throw UsageError("swimcont " + command.name + ": a CONFIG file is required (see --help)");
    return command.run(line);
  } catch (...) {
    return report_current_exception();
  }
}

PreparedRun prepare_run(const Command& command, const CommandLine& line, bool reuse_output) {
  auto document = ConfigDocument::load(*line.config);
  const auto table = command.config_table();
  ValidationContext context;
  if (line.output) context.provided_elsewhere.insert("output");
  if (line.plugin_file) context.provided_elsewhere.insert("model.plugin");
  for (const auto& other : registered_commands())
    if (other.name != command.name && !table->find(other.name))
      context.foreign_keys[other.name] = "section '" + other.name + "' belongs to `swimcont " + other.name +
                                         "`, not `swimcont " + command.name + "` (one command per file)";
  ConfigSection root = validate_config(document, table, context);
  LoadedModel model = load_model(root.section("model"), line.plugin_file);
  fs::path output;
  if (line.output) {
    output = *line.output;
  } else {
    output = root.string("output");
    if (output.empty()) root.fail("output", "the output folder must not be empty");
  }
  if (!reuse_output) check_output_folder(output, line.force, line.config);
  return PreparedRun{document, root, std::move(model), output};
}

nlohmann::ordered_json describe_input(const PreparedRun& run) {
  nlohmann::ordered_json j;
  std::error_code ec;
  j["config_file"] = fs::absolute(run.document->file, ec).string();
  j["config"] = yaml_to_json(run.document->root);
  j["config_text"] = run.document->text;
  j["resolved_config"] = run.root.resolved();
  j["model"] = run.model.describe();
  j["output_folder"] = fs::absolute(run.output, ec).string();
  return j;
}

}  // namespace swimcont::app
