#include "apps/model_config.hpp"

#include "core/errors.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace swimcont::app {

std::shared_ptr<const OptionTable> model_section_table() {
  static const auto table = [] {
    auto t = std::make_shared<OptionTable>("model", "the model: plugin, structural options and parameters");
    t->add(string_option("plugin", "name of the model plugin, found on the plugin search path "
                                   "($SWIMCONT_PLUGIN_PATH, build tree, install prefix); --plugin-file overrides")
               .is_required());
    t->add(map_option("options", OptionType::integer,
                      "structural integer options of the plugin, by name (e.g. links: 3); "
                      "the plugin's defaults otherwise"));
    t->add(map_option("parameters", OptionType::real,
                      "parameter values by name (e.g. omega: 1); the plugin's defaults otherwise"));
    return t;
  }();
  return table;
}

std::shared_ptr<const OptionTable> integrator_table() {
  static const auto table = [] {
    auto t = std::make_shared<OptionTable>(
        "integrator", "time integration: adaptive Dormand-Prince 5(4) with dense output (Boost.Odeint)");
    const IntegratorOptions defaults;
    auto text = [](double v) {
      std::ostringstream s;
      s << v;
      return s.str();
    };
    t->add(real_option("relative_tolerance", "relative local error tolerance per step")
               .with_default(text(defaults.relative_tolerance))
               .greater_than(0)
               .less_than(1));
    t->add(real_option("absolute_tolerance", "absolute local error tolerance per step")
               .with_default(text(defaults.absolute_tolerance))
               .greater_than(0));
    t->add(real_option("initial_step", "first trial step size").with_default(text(defaults.initial_step)).greater_than(0));
    t->add(integer_option("max_steps", "step limit between two output samples; beyond it the integration fails")
               .with_default(std::to_string(defaults.max_steps))
               .at_least(1)
               .at_most(2'000'000'000));
    return t;
  }();
  return table;
}

std::shared_ptr<const OptionTable> root_config_table(const std::string& command, const std::string& doc,
                                                     std::shared_ptr<const OptionTable> command_section) {
  auto t = std::make_shared<OptionTable>("", doc);
  t->add(table_option("model", model_section_table()).is_required());
  if (command_section) t->add(table_option(command, std::move(command_section)));
  t->add(string_option("output", "output folder (relative to the current directory); --output overrides")
             .is_required());
  return t;
}

IntegratorOptions integrator_options(const ConfigSection& s) {
  IntegratorOptions o;
  o.relative_tolerance = s.real("relative_tolerance");
  o.absolute_tolerance = s.real("absolute_tolerance");
  o.initial_step = s.real("initial_step");
  o.max_steps = s.integer("max_steps");
  return o;
}

std::vector<std::string> available_plugins(const PluginLoader& loader) {
  std::set<std::string> names;
  const std::string prefix = "swimcont_model_", suffix = ".so";
  for (const auto& dir : loader.search_path()) {
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string f = it->path().filename().string();
      if (f.size() > prefix.size() + suffix.size() && f.starts_with(prefix) && f.ends_with(suffix))
        names.insert(f.substr(prefix.size(), f.size() - prefix.size() - suffix.size()));
    }
  }
  return {names.begin(), names.end()};
}

namespace {

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string names_of_parameters(const Model& m) {
  std::string out;
  for (const auto& p : m.parameters()) out += (out.empty() ? "" : ", ") + p.name;
  return out;
}

}  // namespace

LoadedModel load_model(const ConfigSection& section, const std::optional<fs::path>& plugin_file,
                       const PluginLoader& loader) {
  LoadedModel out;
  const std::string file = section.document().file;

  // 1. The plugin: by name on the search path, or from --plugin-file.
  if (plugin_file) {
    out.library = PluginLoader::open_file(*plugin_file);  // PluginError: exit 3, names the file
    out.from_plugin_file = true;
    out.plugin = PluginLoader::describe(out.library);
    if (section.given("plugin") && section.string("plugin") != out.plugin.name)
      section.fail("plugin", "--plugin-file " + plugin_file->string() + " holds model '" + out.plugin.name +
                                 "', not '" + section.string("plugin") + "'");
  } else {
    const std::string name = section.string("plugin");
    // A name, never a path (a plugin is code: only --plugin-file loads one from a path). The
    // loader refuses the same names; here the refusal is an input error at its key (exit 2).
    const bool valid = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    if (!valid)
      section.fail("plugin", "invalid plugin name '" + name +
                                 "': a config names a plugin, not a path (letters, digits, '_' and '-'; to load a "
                                 "file, use --plugin-file)");
    try {
      out.library = loader.open(name);
    } catch (const PluginError& e) {
      // The loader's message ends with the folders searched: the suggestion goes on a line of its own.
      const std::string hint = did_you_mean(name, available_plugins(loader));
      throw PluginConfigError(file, section.mark_of("plugin"), section.key_path("plugin"),
                              e.what() + (hint.empty() ? "" : "\n" + hint.substr(2)));
    }
    out.plugin = PluginLoader::describe(out.library);
  }

  // 2. Structural options, against the plugin's declared names and ranges.
  for (const auto& o : out.plugin.options) out.options.emplace_back(o.name, o.default_value);
  std::vector<std::string> option_names;
  for (const auto& o : out.plugin.options) option_names.push_back(o.name);
  for (const auto& entry : section.map_entries("options")) {
    const std::string path = section.key_path("options") + "." + entry.key;
    auto it = std::find(option_names.begin(), option_names.end(), entry.key);
    if (it == option_names.end()) {
      std::string known;
      for (const auto& n : option_names) known += (known.empty() ? "" : ", ") + n;
      const std::string hint = did_you_mean(entry.key, option_names, option_names.empty() ? " (it has none)" : " (it has: " + known + ")");
      section.fail_at(entry.key_mark, path, "model '" + out.plugin.name + "' has no option '" + entry.key + "'" + hint);
    }
    const auto& info = out.plugin.options[static_cast<size_t>(it - option_names.begin())];
    const int64_t value = integer_of(entry.value);
    if (value < info.min_value || value > info.max_value)
      section.fail_at(entry.value.Mark(), path,
                      std::to_string(value) + " is outside the admissible range [" + std::to_string(info.min_value) +
                          ", " + std::to_string(info.max_value) + "] (" + info.doc + ")");
    out.options[static_cast<size_t>(it - option_names.begin())].second = value;
  }
  try {
    out.model = PluginLoader::instantiate(out.library, out.options);
  } catch (const PluginError& e) {
    // A table that fails validation is the plugin's fault, not the options': reported at the
    // key that chose the plugin (or at the options when the file came from --plugin-file).
    const char* key = plugin_file ? "options" : "plugin";
    throw PluginConfigError(file, section.mark_of(key), section.key_path(key), e.what());
  } catch (const Error& e) {
    section.fail("options", e.what());
  }
  const Model& model = *out.model;
  // The commands follow forced orbits only (docs/plugin-guide.md, model kinds).
  if (model.kind() == ModelKind::autonomous)
    section.fail(plugin_file ? "options" : "plugin",
                 "model '" + model.name() + "' is autonomous (no forcing frequency): the commands support forced "
                 "models only for now");

  // 3. Parameters: names with "did you mean", the plugin's bounds, and omega > 0 always.
  out.parameters = model.default_parameters();
  std::vector<std::string> parameter_names;
  for (const auto& p : model.parameters()) parameter_names.push_back(p.name);
  YAML::Mark frequency_mark = section.mark_of("parameters");
  for (const auto& entry : section.map_entries("parameters")) {
    const std::string path = section.key_path("parameters") + "." + entry.key;
    auto it = std::find(parameter_names.begin(), parameter_names.end(), entry.key);
    if (it == parameter_names.end()) {
      section.fail_at(entry.key_mark, path,
                      "model '" + model.name() + "' has no parameter '" + entry.key + "'" +
                          did_you_mean(entry.key, parameter_names, " (it has: " + names_of_parameters(model) + ")"));
    }
    const int index = static_cast<int>(it - parameter_names.begin());
    const double value = real_of(entry.value);
    const ParameterInfo& info = model.parameters()[static_cast<size_t>(index)];
    if (!info.admits(value))
      section.fail_at(entry.value.Mark(), path,
                      number_text(value) + " is outside the admissible range " + info.range_text() + " of '" +
                          info.name + "' (" + info.doc + ")");
    out.parameters[index] = value;
    if (index == model.frequency_parameter()) frequency_mark = entry.value.Mark();
  }
  const double omega = out.parameters[model.frequency_parameter()];
  if (!(omega > 0.0) || !std::isfinite(omega))
    section.fail_at(frequency_mark, section.key_path("parameters") + "." + parameter_names[model.frequency_parameter()],
                    "the forcing frequency must be positive and finite (the period is 2 pi / omega), got " +
                        number_text(omega));
  return out;
}

nlohmann::ordered_json LoadedModel::describe() const {
  nlohmann::ordered_json j;
  j["plugin"] = plugin.name;
  j["description"] = plugin.description;
  j["path"] = plugin.path;
  j["abi_version"] = model->abi_version();
  j["loaded_from_plugin_file"] = from_plugin_file;
  nlohmann::ordered_json opts = nlohmann::ordered_json::object();
  for (const auto& [name, value] : options) opts[name] = value;
  j["options"] = opts;
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  for (int i = 0; i < model->parameter_count(); ++i) params[model->parameters()[i].name] = parameters[i];
  j["parameters"] = params;
  j["state_names"] = model->state_names();
  std::vector<std::string> observables;
  for (const auto& o : model->observables()) observables.push_back(o.name);
  j["observable_names"] = observables;
  j["kind"] = model->kind() == ModelKind::autonomous ? "autonomous" : "forced";
  nlohmann::ordered_json angles = nlohmann::ordered_json::object();
  for (const auto& a : model->angle_states()) angles[model->state_names()[static_cast<size_t>(a.state)]] = a.period;
  j["angle_states"] = angles;
  const int orientation = model->orientation_state();
  j["orientation_state"] = orientation >= 0 ? nlohmann::ordered_json(model->state_names()[static_cast<size_t>(orientation)])
                                            : nlohmann::ordered_json();
  // The body for figures (scripts/swimcont_plot.py draws the swimmer from it): links head first,
  // each with its length and its absolute angle pose * theta + sum of coefficient * state.
  if (const auto& body = model->body()) {
    nlohmann::ordered_json links = nlohmann::ordered_json::array();
    for (const auto& link : body->links) {
      nlohmann::ordered_json angle = nlohmann::ordered_json::object();
      for (const auto& [state, coefficient] : link.terms) {
        const std::string& name = model->state_names()[static_cast<size_t>(state)];
        angle[name] = angle.value(name, 0.0) + coefficient;  // a state named twice: its terms add
      }
      links.push_back({{"length", link.length}, {"pose", link.pose_coefficient}, {"angle", angle}});
    }
    j["body"] = {{"links", links}, {"reference_link", body->reference_link}};
  }
  return j;
}

std::string explain_model(const LoadedModel& loaded) {
  const Model& m = *loaded.model;
  std::ostringstream out;
  out << "Model '" << loaded.plugin.name << "' (" << loaded.plugin.path << ", model interface version "
      << m.abi_version() << "): " << loaded.plugin.description << "\n";
  auto pad = [](const std::string& s, size_t w) { return s + std::string(w > s.size() ? w - s.size() : 0, ' '); };
  size_t w = 4;
  for (const auto& o : loaded.plugin.options) w = std::max(w, o.name.size());
  for (const auto& p : m.parameters()) w = std::max(w, p.name.size());
  out << "\nmodel.options (structural, integers):\n";
  if (loaded.plugin.options.empty()) out << "  (none)\n";
  for (size_t i = 0; i < loaded.plugin.options.size(); ++i) {
    const auto& o = loaded.plugin.options[i];
    out << "  " << pad(o.name, w) << "  " << pad(std::to_string(loaded.options[i].second), 12) << "  ["
        << o.min_value << ", " << o.max_value << "]  " << o.doc << " (default " << o.default_value << ")\n";
  }
  out << "\nmodel.parameters (value in this config, admissible range):\n";
  for (int i = 0; i < m.parameter_count(); ++i) {
    const auto& p = m.parameters()[i];
    std::ostringstream v;
    v << loaded.parameters[i];
    out << "  " << pad(p.name, w) << "  " << pad(v.str(), 12) << "  " << pad(p.range_text(), 12) << "  " << p.doc
        << (i == m.frequency_parameter() && p.doc.find("frequency") == std::string::npos ? " (forcing frequency)" : "")
        << "\n";
  }
  out << "\nstates (" << m.state_dimension() << "): ";
  for (int i = 0; i < m.state_dimension(); ++i) out << (i ? ", " : "") << m.state_names()[i];
  out << "\nobservables (" << m.observable_count() << "): ";
  for (int i = 0; i < m.observable_count(); ++i) out << (i ? ", " : "") << m.observables()[i].name;
  out << "\nplanar body velocity: "
      << (m.body_velocity_observable() >= 0 ? "yes (the pose x, y, theta is integrated)" : "no") << "\n";
  return out.str();
}

}  // namespace swimcont::app
