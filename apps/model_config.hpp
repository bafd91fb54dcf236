// The configuration pieces every command shares: the `model` section (plugin, structural
// options, parameters), the `integrator` section, and the root layout of a run's file
//   model: {...}      the model (this file)
//   <command>: {...}  the command's own section (simulate, continue, ...)
//   output: DIR       the output folder (--output overrides)
// load_model validates the model section against the plugin's own declarations (parameter
// and option names with "did you mean", parameter bounds, option ranges, omega > 0) and
// returns the Model and its parameter vector. A plugin is code: the file names plugins by
// name only, found on the plugin search path; --plugin-file PATH is the only way to load a
// library from an explicit path.
#pragma once

#include "apps/options.hpp"
#include "core/model.hpp"
#include "core/ode_integrator.hpp"
#include "core/plugin_loader.hpp"

#include <swimcont/swimcont.hpp>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace swimcont::app {

// A configuration mistake about the plugin itself (not found, not a swimcont plugin, interface
// version mismatch): still located at file:line:key, but exit status 3 (kExitPluginError).
class PluginConfigError : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

std::shared_ptr<const OptionTable> model_section_table();
std::shared_ptr<const OptionTable> integrator_table();
// {model, <command section>, output}; the command section may be null (a command without one).
std::shared_ptr<const OptionTable> root_config_table(const std::string& command, const std::string& doc,
                                                     std::shared_ptr<const OptionTable> command_section);

IntegratorOptions integrator_options(const ConfigSection& integrator_section);

// The library's LoadedModel (include/swimcont/swimcont.hpp) with the manifest's description.
struct LoadedModel : swimcont::LoadedModel {
  // For the manifest: plugin name, path, interface version, options and parameters by name.
  nlohmann::ordered_json describe() const;
};

// Loads and validates the model section. plugin_file: the --plugin-file flag (then model.plugin
// may be omitted; if given it must match the plugin's name). Throws ConfigError (a wrong key or
// value, exit 2), PluginConfigError (the plugin, exit 3) or PluginError (--plugin-file, exit 3).
LoadedModel load_model(const ConfigSection& model_section,
                       const std::optional<std::filesystem::path>& plugin_file = std::nullopt,
                       const PluginLoader& loader = PluginLoader());

// --explain with a config: the loaded model's options, parameters, states and observables.
std::string explain_model(const LoadedModel& loaded);



}  // namespace swimcont::app
