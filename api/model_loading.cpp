// load_model: a plugin and the spec's options and parameters, checked against the plugin's own
// declarations (include/swimcont/swimcont.hpp).
#include <swimcont/swimcont.hpp>

#include "core/did_you_mean.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace swimcont {

namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

bool valid_plugin_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

}  // namespace

std::vector<std::string> available_plugins(const PluginLoader& loader) {
  std::vector<std::string> names;
  const std::string prefix = "swimcont_model_", suffix = ".so";
  for (const auto& dir : loader.search_path()) {
    std::error_code ec;
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string f = it->path().filename().string();
      if (f.size() > prefix.size() + suffix.size() && f.starts_with(prefix) && f.ends_with(suffix))
        names.push_back(f.substr(prefix.size(), f.size() - prefix.size() - suffix.size()));
    }
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

Eigen::VectorXd parameters_with(const Model& model, Eigen::VectorXd parameters,
                                const std::vector<std::pair<std::string, double>>& values) {
  std::vector<SettingsViolation> violations;
  std::vector<std::string> names;
  for (const auto& p : model.parameters()) names.push_back(p.name);
  for (const auto& [name, value] : values) {
    const std::string field = "parameters." + name;
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      violations.push_back({field,
                            "model '" + model.name() + "' has no parameter '" + name + "'" +
                                did_you_mean(name, names, " (it has: " + joined(names) + ")"),
                            SettingsViolation::Kind::unknown_name});
      continue;
    }
    const int index = static_cast<int>(it - names.begin());
    const ParameterInfo& info = model.parameters()[static_cast<size_t>(index)];
    if (!info.admits(value)) {
      violations.push_back({field, number_text(value) + " is outside the admissible range " + info.range_text() +
                                       " of '" + info.name + "' (" + info.doc + ")"});
      continue;
    }
    parameters[index] = value;
  }
  // A forced model's frequency: the period is 2 pi / omega (an autonomous model has none).
  const int frequency = model.frequency_parameter();
  const double omega = frequency >= 0 ? parameters[frequency] : 1.0;
  if (violations.empty() && !(omega > 0.0 && std::isfinite(omega)))
    violations.push_back({"parameters." + names[static_cast<size_t>(model.frequency_parameter())],
                          "the forcing frequency must be positive and finite (the period is 2 pi / omega), got " +
                              number_text(omega)});
  if (!violations.empty()) throw SettingsError(std::move(violations));
  return parameters;
}

LoadedModel load_model(const ModelSpec& spec) {
  LoadedModel out;
  const PluginLoader loader = spec.search_path.empty() ? PluginLoader() : PluginLoader(spec.search_path);
  // 1. The plugin: by name on the search path, or from its file.
  if (!spec.plugin_file.empty()) {
    out.library = PluginLoader::open_file(spec.plugin_file);
    out.from_plugin_file = true;
    out.plugin = PluginLoader::describe(out.library);
    if (!spec.plugin.empty() && spec.plugin != out.plugin.name)
      throw SettingsError("plugin", spec.plugin_file.string() + " holds model '" + out.plugin.name + "', not '" +
                                          spec.plugin + "'");
  } else {
    // A name, never a path (a plugin is code: only an explicit plugin_file loads one from a path).
    if (!valid_plugin_name(spec.plugin))
      throw SettingsError("plugin", "invalid plugin name '" + spec.plugin +
                                          "': name a plugin, not a path (letters, digits, '_' and '-'; to load a "
                                          "file, give its plugin file)");
    try {
      out.library = loader.open(spec.plugin);
    } catch (const PluginError& e) {
      // The loader's message ends with the folders searched: the suggestion goes on a line of its own.
      const std::string hint = did_you_mean(spec.plugin, available_plugins(loader));
      throw PluginError(e.what() + (hint.empty() ? "" : "\n" + hint.substr(2)));
    }
    out.plugin = PluginLoader::describe(out.library);
  }

  // 2. Structural options, against the plugin's declared names and ranges.
  std::vector<SettingsViolation> violations;
  std::vector<std::string> option_names;
  for (const auto& o : out.plugin.options) {
    out.options.emplace_back(o.name, o.default_value);
    option_names.push_back(o.name);
  }
  for (const auto& [name, value] : spec.options) {
    const std::string field = "options." + name;
    const auto it = std::find(option_names.begin(), option_names.end(), name);
    if (it == option_names.end()) {
      const std::string hint =
          did_you_mean(name, option_names, option_names.empty() ? " (it has none)" : " (it has: " + joined(option_names) + ")");
      violations.push_back({field, "model '" + out.plugin.name + "' has no option '" + name + "'" + hint,
                            SettingsViolation::Kind::unknown_name});
      continue;
    }
    const size_t index = static_cast<size_t>(it - option_names.begin());
    const OptionInfo& info = out.plugin.options[index];
    if (value < info.min_value || value > info.max_value) {
      violations.push_back({field, std::to_string(value) + " is outside the admissible range [" +
                                       std::to_string(info.min_value) + ", " + std::to_string(info.max_value) + "] (" +
                                       info.doc + ")"});
      continue;
    }
    out.options[index].second = value;
  }
  if (!violations.empty()) throw SettingsError(std::move(violations));
  try {
    out.model = PluginLoader::instantiate(out.library, out.options);
  } catch (const PluginError& e) {
    throw PluginInstanceError(e.what());  // the plugin's own fault (its table, or what its instance describes)
  } catch (const Error& e) {
    throw SettingsError("options", e.what());
  }

  // 3. Parameters: names with "did you mean", the plugin's bounds, and omega > 0 always.
  out.parameters = parameters_with(*out.model, out.model->default_parameters(), spec.parameters);
  return out;
}

}  // namespace swimcont
