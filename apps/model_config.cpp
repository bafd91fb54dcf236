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
    t->add(real_option("relative_tolerance", "relative local error tolerance per step")
               .of_field(defaults, "relative_tolerance"));
    t->add(real_option("absolute_tolerance", "absolute local error tolerance per step")
               .of_field(defaults, "absolute_tolerance"));
    t->add(real_option("initial_step", "first trial step size").of_field(defaults, "initial_step"));
    t->add(integer_option("max_steps", "step limit between two output samples; beyond it the integration fails")
               .of_field(defaults, "max_steps"));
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

LoadedModel load_model(const ConfigSection& section, const std::optional<fs::path>& plugin_file,
                       const PluginLoader& loader) {
  // The section as a ModelSpec (entries in file order, so that the first mistake reported is the
  // first in the file); the library checks it (swimcont::load_model) and each violation is
  // reported at its entry: an unknown name at its key, a wrong value at the value.
  ModelSpec spec;
  if (plugin_file) spec.plugin_file = *plugin_file;
  if (section.given("plugin") || !plugin_file) spec.plugin = section.string("plugin");
  spec.search_path = loader.search_path();
  std::map<std::string, ConfigSection::MapEntry> entries;  // "options.links" -> its entry
  for (const char* table : {"options", "parameters"})
    for (const auto& entry : section.map_entries(table)) {
      if (std::string(table) == "options")
        spec.options.emplace_back(entry.key, integer_of(entry.value));
      else
        spec.parameters.emplace_back(entry.key, real_of(entry.value));
      entries.emplace(std::string(table) + "." + entry.key, entry);
    }
  swimcont::LoadedModel loaded;
  try {
    loaded = swimcont::load_model(spec);
  } catch (const SettingsError& e) {
    const SettingsViolation& v = e.violations().front();
    const auto it = entries.find(v.field);
    if (it != entries.end()) {
      const YAML::Mark mark = v.kind == SettingsViolation::Kind::unknown_name ? it->second.key_mark
                                                                               : it->second.value.Mark();
      section.fail_at(mark, section.key_path(v.field), v.problem);
    }
    // A default out of place (the frequency not given), or the plugin or the options as a whole.
    const std::string key = v.field.substr(0, v.field.find('.'));
    section.fail(key, v.problem);
  } catch (const PluginInstanceError& e) {
    // A table or instance that fails validation is the plugin's fault, not the options': at the
    // key that chose the plugin (or at the options when the file came from --plugin-file).
    const char* key = plugin_file ? "options" : "plugin";
    throw PluginConfigError(section.document().file, section.mark_of(key), section.key_path(key), e.what());
  } catch (const PluginError& e) {
    if (plugin_file) throw;  // --plugin-file itself: exit 3, the message names the file
    throw PluginConfigError(section.document().file, section.mark_of("plugin"), section.key_path("plugin"), e.what());
  }
  LoadedModel out;
  static_cast<swimcont::LoadedModel&>(out) = std::move(loaded);
  // The commands follow forced orbits only (docs/plugin-guide.md, model kinds).
  if (out.model->kind() == ModelKind::autonomous)
    section.fail(plugin_file ? "options" : "plugin",
                 "model '" + out.model->name() + "' is autonomous (no forcing frequency): the commands support forced "
                 "models only for now");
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
  // The body for figures (swimcont.plot draws the swimmer from it, python/swimcont/plot/_swimmer.py):
  // links head first, each with its length and its absolute angle pose * theta + sum of
  // coefficient * state.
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
