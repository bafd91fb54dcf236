#include "core/plugin_loader.hpp"

#include "core/errors.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <string_view>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace fs = std::filesystem;

namespace swimcont {

std::string plugin_file_name(const std::string& name) { return "swimcont_model_" + name + ".so"; }

PluginLibrary::PluginLibrary(const fs::path& path) : path_(path.string()) {
  handle_ = dlopen(path_.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle_) {
    const char* why = dlerror();
    throw PluginError("cannot open plugin " + path_ + ": " + (why ? why : "unknown dlopen error"));
  }
}

PluginLibrary::~PluginLibrary() {
  if (handle_) dlclose(handle_);
}

const swimcont_model_table* PluginLibrary::table() const {
  if (checked_table_) return checked_table_;
  dlerror();
  auto version_fn = reinterpret_cast<swimcont_model_abi_version_fn>(dlsym(handle_, SWIMCONT_ABI_VERSION_SYMBOL));
  if (!version_fn)
    throw PluginError(path_ + " is not a swimcont plugin: it exports no " SWIMCONT_ABI_VERSION_SYMBOL "()");
  const uint32_t version = version_fn();
  if (version != SWIMCONT_MODEL_ABI_VERSION)
    throw PluginError(path_ + " was built for model interface version " + std::to_string(version) +
                      ", this swimcont speaks version " + std::to_string(SWIMCONT_MODEL_ABI_VERSION) +
                      ": rebuild the plugin against this swimcont's SDK");
  auto table_fn = reinterpret_cast<swimcont_model_table_fn>(dlsym(handle_, SWIMCONT_TABLE_SYMBOL));
  if (!table_fn) throw PluginError(path_ + " is not a swimcont plugin: it exports no " SWIMCONT_TABLE_SYMBOL "()");
  const swimcont_model_table* table = table_fn();
  validate_model_table(table, path_);
  checked_table_ = table;
  return table;
}

// --- Validation of a model table (include/swimcont/model_abi.h) ------------------------------

namespace {

[[noreturn]] void bad_field(const std::string& origin, const std::string& field, const std::string& problem) {
  throw PluginError("plugin " + origin + ": table field " + field + " " + problem);
}

std::string indexed(const std::string& array, size_t i, const char* member) {
  return array + "[" + std::to_string(i) + "]" + (member ? std::string(".") + member : std::string());
}

// A name configs, CSV headers and messages use: letters, digits, '_', '-', '.', at most
// kMaxNameLength characters. Read with strnlen so an unterminated name cannot run away.
std::string checked_name(const char* name, const std::string& origin, const std::string& field) {
  if (!name) bad_field(origin, field, "is NULL");
  const size_t length = strnlen(name, kMaxNameLength + 1);
  if (length == 0) bad_field(origin, field, "is empty");
  if (length > kMaxNameLength)
    bad_field(origin, field, "is longer than " + std::to_string(kMaxNameLength) + " characters");
  for (size_t i = 0; i < length; ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    const bool allowed = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                         c == '-' || c == '.';
    if (!allowed) {
      std::ostringstream problem;
      problem << "'" << std::string_view(name, i) << "...' contains the character ";
      if (c >= 0x20 && c < 0x7f) {
        problem << "'" << static_cast<char>(c) << "'";
      } else {
        char code[8];
        std::snprintf(code, sizeof code, "0x%02x", static_cast<unsigned>(c));
        problem << code;
      }
      problem << " (a name has letters, digits, '_', '-' and '.' only)";
      bad_field(origin, field, problem.str());
    }
  }
  return std::string(name, length);
}

// Names in one namespace (the states, the parameters, the observables, the options) are unique.
void check_unique(const std::vector<std::string>& names, const std::string& origin, const std::string& array) {
  for (size_t i = 0; i < names.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (names[i] == names[j])
        bad_field(origin, indexed(array, i, "name"),
                  "'" + names[i] + "' repeats " + indexed(array, j, "name") + " (names must be unique)");
}

void check_count(size_t count, size_t limit, const void* array, const std::string& origin, const std::string& count_field,
                 const std::string& array_field) {
  if (count > limit)
    bad_field(origin, count_field, "is " + std::to_string(count) + ", more than the limit " + std::to_string(limit));
  if (count > 0 && !array) bad_field(origin, array_field, "is NULL but " + count_field + " is " + std::to_string(count));
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string names_of_state(const swimcont_model_info* info, int64_t state) {
  std::string quoted = "'";
  quoted += info->state_names[state];
  quoted += '\'';
  return quoted;
}

// The body geometry (swimcont_body_geometry): links with finite positive lengths, angle terms of
// existing states with finite coefficients, a reference link among them.
void validate_body(const swimcont_body_geometry& body, size_t n, const std::string& origin, const std::string& at) {
  if (body.link_count == 0) bad_field(origin, at + "link_count", "is 0 (a body has at least one link)");
  check_count(body.link_count, kMaxBodyLinks, body.links, origin, at + "link_count", at + "links");
  if (body.reference_link < 0 || static_cast<size_t>(body.reference_link) >= body.link_count)
    bad_field(origin, at + "reference_link",
              "is " + std::to_string(body.reference_link) + ", not the index of a link (0 to " +
                  std::to_string(body.link_count - 1) + ")");
  for (size_t i = 0; i < body.link_count; ++i) {
    const swimcont_body_link& l = body.links[i];
    const std::string field = indexed(at + "links", i, nullptr);
    if (!(l.length > 0.0) || !std::isfinite(l.length))
      bad_field(origin, field + ".length", "is " + number(l.length) + ", not a finite length > 0");
    if (!std::isfinite(l.pose_coefficient))
      bad_field(origin, field + ".pose_coefficient", "is " + number(l.pose_coefficient) + ", not finite");
    check_count(l.term_count, n, l.terms, origin, field + ".term_count", field + ".terms");
    for (size_t k = 0; k < l.term_count; ++k) {
      const swimcont_angle_term& term = l.terms[k];
      if (term.state < 0 || static_cast<size_t>(term.state) >= n)
        bad_field(origin, indexed(field + ".terms", k, "state"),
                  "is " + std::to_string(term.state) + ", not the index of a state (0 to " + std::to_string(n - 1) + ")");
      if (!std::isfinite(term.coefficient))
        bad_field(origin, indexed(field + ".terms", k, "coefficient"), "is " + number(term.coefficient) + ", not finite");
    }
  }
}

}  // namespace

void validate_model_table(const swimcont_model_table* t, const std::string& origin) {
  if (!t) throw PluginError("plugin " + origin + ": " SWIMCONT_TABLE_SYMBOL "() returned NULL");
  if (t->abi_version != SWIMCONT_MODEL_ABI_VERSION)
    bad_field(origin, "abi_version", "is " + std::to_string(t->abi_version) + ", but this swimcont speaks version " +
                                         std::to_string(SWIMCONT_MODEL_ABI_VERSION));
  if (t->table_size < sizeof(swimcont_model_table))
    bad_field(origin, "table_size", "is " + std::to_string(t->table_size) + ", smaller than the version-" +
                                        std::to_string(SWIMCONT_MODEL_ABI_VERSION) + " table (" +
                                        std::to_string(sizeof(swimcont_model_table)) + " bytes)");
  checked_name(t->name, origin, "name");
  // The functions swimcont calls unconditionally (last_error is optional, model_abi.h).
  const std::pair<const char*, bool> required[] = {{"create", t->create != nullptr},
                                                   {"destroy", t->destroy != nullptr},
                                                   {"info", t->info != nullptr},
                                                   {"evaluate", t->evaluate != nullptr}};
  for (const auto& [field, present] : required)
    if (!present) bad_field(origin, field, "is NULL (a required function)");
  check_count(t->option_count, kMaxOptionCount, t->options, origin, "option_count", "options");
  std::vector<std::string> names;
  for (size_t i = 0; i < t->option_count; ++i) {
    const swimcont_option_info& o = t->options[i];
    names.push_back(checked_name(o.name, origin, indexed("options", i, "name")));
    if (o.min_value > o.max_value)
      bad_field(origin, indexed("options", i, nullptr),
                "('" + names.back() + "') has min_value " + std::to_string(o.min_value) + " > max_value " +
                    std::to_string(o.max_value));
    if (o.default_value < o.min_value || o.default_value > o.max_value)
      bad_field(origin, indexed("options", i, "default_value"),
                "('" + names.back() + "') is " + std::to_string(o.default_value) + ", outside its range [" +
                    std::to_string(o.min_value) + ", " + std::to_string(o.max_value) + "]");
  }
  check_unique(names, origin, "options");
}

void validate_model_info(const swimcont_model_info* info, const std::string& origin) {
  if (!info) throw PluginError("plugin " + origin + ": info() returned NULL for the new instance");
  const std::string at = "info().";
  const size_t n = info->state_dimension, np = info->parameter_count, ng = info->observable_count;
  if (n == 0) bad_field(origin, at + "state_dimension", "is 0 (a model has at least one state)");
  check_count(n, kMaxStateDimension, info->state_names, origin, at + "state_dimension", at + "state_names");
  if (np == 0) bad_field(origin, at + "parameter_count", "is 0 (a model has at least its frequency parameter)");
  check_count(np, kMaxParameterCount, info->parameters, origin, at + "parameter_count", at + "parameters");
  check_count(ng, kMaxObservableCount, info->observables, origin, at + "observable_count", at + "observables");

  if (info->kind != SWIMCONT_MODEL_FORCED && info->kind != SWIMCONT_MODEL_AUTONOMOUS)
    bad_field(origin, at + "kind",
              "is " + std::to_string(info->kind) + ", neither SWIMCONT_MODEL_FORCED (1) nor SWIMCONT_MODEL_AUTONOMOUS (2)");
  if (info->flags & ~static_cast<uint32_t>(SWIMCONT_MODEL_HAS_OBSERVABLES_JACOBIAN))
    bad_field(origin, at + "flags", "has unknown bits set (" + std::to_string(info->flags) + ")");
  const bool forced = info->kind == SWIMCONT_MODEL_FORCED;
  const bool locomotion = info->body_velocity_observable != -1;
  std::vector<std::string> names;
  for (size_t i = 0; i < n; ++i) {
    const std::string field = indexed(at + "state_names", i, nullptr);
    names.push_back(checked_name(info->state_names[i], origin, field));
    // Output columns beside the states (trajectory.csv of `simulate`, docs/user-guide.md).
    if (names.back() == "t") bad_field(origin, field, "is 't', the name of the time column");
    if (locomotion && (names.back() == "x" || names.back() == "y" || names.back() == "theta"))
      bad_field(origin, field, "is '" + names.back() + "', a column of the body pose of a swimmer");
  }
  for (size_t i = 1; i < n; ++i)
    for (size_t j = 0; j < i; ++j)
      if (names[i] == names[j])
        bad_field(origin, indexed(at + "state_names", i, nullptr),
                  "'" + names[i] + "' repeats " + indexed(at + "state_names", j, nullptr) + " (names must be unique)");

  names.clear();
  for (size_t i = 0; i < np; ++i) {
    const swimcont_parameter_info& p = info->parameters[i];
    names.push_back(checked_name(p.name, origin, indexed(at + "parameters", i, "name")));
    const std::string field = indexed(at + "parameters", i, nullptr), which = "('" + names.back() + "')";
    if (std::isnan(p.lower)) bad_field(origin, field + ".lower", which + " is NaN");
    if (std::isnan(p.upper)) bad_field(origin, field + ".upper", which + " is NaN");
    if (p.bounds & ~static_cast<uint32_t>(SWIMCONT_LOWER_OPEN | SWIMCONT_UPPER_OPEN))
      bad_field(origin, field + ".bounds", which + " has unknown bits set (" + std::to_string(p.bounds) + ")");
    const ParameterInfo range{names.back(), "", p.default_value, p.lower, p.upper,
                              (p.bounds & SWIMCONT_LOWER_OPEN) != 0, (p.bounds & SWIMCONT_UPPER_OPEN) != 0};
    if (p.lower > p.upper || (p.lower == p.upper && (range.lower_open || range.upper_open)))
      bad_field(origin, field, which + " has an empty range " + range.range_text());
    // A default of +-inf is allowed at an infinite end of its range: a threshold never crossed.
    const bool infinite_end = std::isinf(p.default_value) && (p.default_value == p.lower || p.default_value == p.upper);
    if (!range.admits(p.default_value) && !infinite_end)
      bad_field(origin, field + ".default_value",
                which + " is " + number(p.default_value) + ", outside its range " + range.range_text());
  }
  check_unique(names, origin, at + "parameters");

  names.clear();
  for (size_t i = 0; i < ng; ++i) names.push_back(checked_name(info->observables[i].name, origin, indexed(at + "observables", i, "name")));
  check_unique(names, origin, at + "observables");

  const int64_t w = info->frequency_parameter;
  if (!forced && w != -1)
    bad_field(origin, at + "frequency_parameter",
              "is " + std::to_string(w) + ", but an autonomous model has no forcing frequency (-1)");
  if (forced && (w < 0 || static_cast<size_t>(w) >= np))
    bad_field(origin, at + "frequency_parameter",
              "is " + std::to_string(w) + ", not the index of a parameter (0 to " + std::to_string(np - 1) + ")");
  // The period is 2 pi / omega (model_abi.h): it needs omega > 0.
  if (forced && (!(info->parameters[w].default_value > 0.0) || std::isinf(info->parameters[w].default_value)))
    bad_field(origin, indexed(at + "parameters", static_cast<size_t>(w), "default_value"),
              "('" + std::string(info->parameters[w].name) + "', the frequency parameter) is " +
                  number(info->parameters[w].default_value) + ": the period 2 pi / omega needs a finite omega > 0");

  // Angle states: each a state, at most once, with a finite positive period.
  check_count(info->angle_state_count, n, info->angle_states, origin, at + "angle_state_count", at + "angle_states");
  for (size_t i = 0; i < info->angle_state_count; ++i) {
    const swimcont_angle_state& a = info->angle_states[i];
    const std::string field = indexed(at + "angle_states", i, nullptr);
    if (a.state < 0 || static_cast<size_t>(a.state) >= n)
      bad_field(origin, field + ".state",
                "is " + std::to_string(a.state) + ", not the index of a state (0 to " + std::to_string(n - 1) + ")");
    for (size_t j = 0; j < i; ++j)
      if (info->angle_states[j].state == a.state)
        bad_field(origin, field + ".state",
                  "(" + names_of_state(info, a.state) + ") repeats " + indexed(at + "angle_states", j, "state"));
    if (!(a.period > 0.0) || !std::isfinite(a.period))
      bad_field(origin, field + ".period",
                "(" + names_of_state(info, a.state) + ") is " + number(a.period) + ", not a finite period > 0");
  }
  const int64_t b = info->body_velocity_observable;
  if (locomotion && (b < 0 || ng < 3 || static_cast<size_t>(b) > ng - 3))
    bad_field(origin, at + "body_velocity_observable",
              "is " + std::to_string(b) + ": it must be -1 or the first of three observables (0 to " +
                  (ng >= 3 ? std::to_string(ng - 3) : std::string("none, the model has ") + std::to_string(ng)) + ")");
  // The orientation state is the pose angle theta, so the model must describe a moving body.
  const int64_t o = info->orientation_state;
  if (o != -1 && (o < 0 || static_cast<size_t>(o) >= n))
    bad_field(origin, at + "orientation_state",
              "is " + std::to_string(o) + ": it must be -1 or the index of a state (0 to " + std::to_string(n - 1) + ")");
  if (o != -1 && !locomotion)
    bad_field(origin, at + "orientation_state",
              "is " + std::to_string(o) + " (" + names_of_state(info, o) +
                  "), but the model declares no body velocity (body_velocity_observable is -1): no pose to orient");
  if (info->symmetry_sign)
    for (size_t i = 0; i < n; ++i)
      if (info->symmetry_sign[i] != 1.0 && info->symmetry_sign[i] != -1.0)
        bad_field(origin, indexed(at + "symmetry_sign", i, nullptr),
                  "is " + number(info->symmetry_sign[i]) + ", not +1 or -1 (S is a diagonal of signs)");
  if (info->body) validate_body(*info->body, n, origin, at + "body->");
}

// --- The search path ---------------------------------------------------------------------------

static fs::path executable_path() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe;
}

// The build tree's plugin folder is trusted by the binary that lives in the build tree only. Why
// the running binary's own location, not a second compile definition for an installed target:
// a binary copied out of the tree by hand (not by `cmake --install`) would still carry the
// build-tree definition, and a deleted or world-writable build folder could then be refilled with
// a planted plugin. /proc/self/exe is resolved by the kernel (symlinks and argv[0] cannot fake
// it), and a binary inside the build tree's apps folder is only as trusted as that tree anyway:
// whoever can write there can replace the binary itself. Unknown location: not trusted.
bool PluginLoader::running_from_build_tree(const fs::path& executable) {
#ifdef SWIMCONT_BUILD_APPS_DIR
  if (executable.empty() || !executable.is_absolute()) return false;
  // The kernel appends " (deleted)" when the running file was removed: its tree is gone.
  const std::string text = executable.string();
  static const std::string deleted = " (deleted)";
  if (text.size() >= deleted.size() && text.compare(text.size() - deleted.size(), deleted.size(), deleted) == 0)
    return false;
  std::error_code ec;
  const fs::path apps = fs::weakly_canonical(SWIMCONT_BUILD_APPS_DIR, ec);
  if (ec) return false;
  const fs::path dir = fs::weakly_canonical(executable.parent_path(), ec);
  return !ec && dir == apps;
#else
  (void)executable;
  return false;
#endif
}

std::vector<fs::path> PluginLoader::default_search_path(const fs::path& executable, const char* plugin_path) {
  std::vector<fs::path> path;
  if (plugin_path) {
    std::stringstream s(plugin_path);
    std::string item;
    while (std::getline(s, item, ':'))
      if (!item.empty()) path.emplace_back(item);
  }
#ifdef SWIMCONT_BUILD_PLUGIN_DIR
  if (running_from_build_tree(executable)) path.emplace_back(SWIMCONT_BUILD_PLUGIN_DIR);
#endif
  // Relocatable install: <prefix>/bin/swimcont finds <prefix>/lib/swimcont/plugins.
  if (!executable.empty()) path.push_back(executable.parent_path().parent_path() / "lib" / "swimcont" / "plugins");
#ifdef SWIMCONT_INSTALL_PLUGIN_DIR
  if (std::find(path.begin(), path.end(), fs::path(SWIMCONT_INSTALL_PLUGIN_DIR)) == path.end())
    path.emplace_back(SWIMCONT_INSTALL_PLUGIN_DIR);
#endif
  return path;
}

PluginLoader::PluginLoader() : search_path_(default_search_path(executable_path(), std::getenv("SWIMCONT_PLUGIN_PATH"))) {}

PluginLoader::PluginLoader(std::vector<fs::path> search_path) : search_path_(std::move(search_path)) {}

fs::path PluginLoader::find(const std::string& name) const {
  if (name.empty() || name.find('/') != std::string::npos || name.find("..") != std::string::npos)
    throw PluginError("invalid plugin name '" + name + "': a config names a plugin, not a path");
  std::string looked;
  for (const auto& dir : search_path_) {
    const fs::path candidate = dir / plugin_file_name(name);
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return candidate;
    looked += "\n  " + dir.string();
  }
  throw PluginError("plugin '" + name + "' not found: no " + plugin_file_name(name) + " in" + looked +
                    "\n(set SWIMCONT_PLUGIN_PATH to add folders)");
}

std::shared_ptr<PluginLibrary> PluginLoader::open(const std::string& name) const {
  auto lib = std::make_shared<PluginLibrary>(find(name));
  lib->table();  // validate now, so errors surface at load time
  return lib;
}

std::shared_ptr<PluginLibrary> PluginLoader::open_file(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw PluginError("plugin file " + file.string() + " does not exist");
  auto lib = std::make_shared<PluginLibrary>(fs::absolute(file));
  lib->table();
  return lib;
}

PluginDescription PluginLoader::describe(const std::shared_ptr<PluginLibrary>& library) {
  const swimcont_model_table* t = library->table();  // validated: names non-NULL
  PluginDescription d{t->name, t->description ? t->description : "", library->path(), {}};
  for (size_t i = 0; i < t->option_count; ++i)
    d.options.push_back({t->options[i].name, t->options[i].doc ? t->options[i].doc : "",
                         t->options[i].default_value, t->options[i].min_value, t->options[i].max_value});
  return d;
}

std::unique_ptr<Model> build_model(const swimcont_model_table* table, const std::string& origin,
                                   const std::vector<std::pair<std::string, int64_t>>& options,
                                   std::shared_ptr<PluginLibrary> library) {
  validate_model_table(table, origin);
  const std::string name = table->name;
  std::vector<int64_t> values;
  for (size_t i = 0; i < table->option_count; ++i) values.push_back(table->options[i].default_value);
  for (const auto& [key, value] : options) {
    size_t i = 0;
    while (i < table->option_count && key != table->options[i].name) ++i;
    if (i == table->option_count) throw Error("model '" + name + "' has no option '" + key + "'");
    const swimcont_option_info& o = table->options[i];
    if (value < o.min_value || value > o.max_value)
      throw Error("model '" + name + "': option '" + key + "' = " + std::to_string(value) + " is outside [" +
                  std::to_string(o.min_value) + ", " + std::to_string(o.max_value) + "]");
    values[i] = value;
  }
  return std::make_unique<Model>(std::move(library), table, values, origin);
}

std::unique_ptr<Model> PluginLoader::instantiate(const std::shared_ptr<PluginLibrary>& library,
                                                 const std::vector<std::pair<std::string, int64_t>>& options) {
  return build_model(library->table(), library->path(), options, library);
}

}  // namespace swimcont
