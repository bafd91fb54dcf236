#include "core/plugin_loader.hpp"

#include "core/errors.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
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
  if (!table || table->abi_version != version || table->table_size < SWIMCONT_MODEL_TABLE_MIN_SIZE ||
      !table->create || !table->destroy || !table->info || !table->rhs || !table->jacobian_state ||
      !table->jacobian_parameters || !table->jacobian_time || !table->observables)
    throw PluginError(path_ + ": the model table is incomplete (a required function is missing)");
  return table;
}

static fs::path executable_dir() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

PluginLoader::PluginLoader() {
  if (const char* env = std::getenv("SWIMCONT_PLUGIN_PATH")) {
    std::stringstream s(env);
    std::string item;
    while (std::getline(s, item, ':'))
      if (!item.empty()) search_path_.emplace_back(item);
  }
#ifdef SWIMCONT_BUILD_PLUGIN_DIR
  search_path_.emplace_back(SWIMCONT_BUILD_PLUGIN_DIR);
#endif
  // Relocatable install: <prefix>/bin/swimcont finds <prefix>/lib/swimcont/plugins.
  const fs::path exe = executable_dir();
  if (!exe.empty()) search_path_.push_back(exe.parent_path() / "lib" / "swimcont" / "plugins");
#ifdef SWIMCONT_INSTALL_PLUGIN_DIR
  search_path_.emplace_back(SWIMCONT_INSTALL_PLUGIN_DIR);
#endif
}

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
  const swimcont_model_table* t = library->table();
  PluginDescription d{t->name ? t->name : "", t->description ? t->description : "", library->path(), {}};
  for (size_t i = 0; i < t->option_count; ++i)
    d.options.push_back({t->options[i].name, t->options[i].doc ? t->options[i].doc : "",
                         t->options[i].default_value, t->options[i].min_value, t->options[i].max_value});
  return d;
}

std::unique_ptr<Model> PluginLoader::instantiate(const std::shared_ptr<PluginLibrary>& library,
                                                 const std::vector<std::pair<std::string, int64_t>>& options) {
  const PluginDescription d = describe(library);
  std::vector<int64_t> values;
  for (const auto& o : d.options) values.push_back(o.default_value);
  for (const auto& [key, value] : options) {
    size_t i = 0;
    while (i < d.options.size() && d.options[i].name != key) ++i;
    if (i == d.options.size()) throw Error("model '" + d.name + "' has no option '" + key + "'");
    if (value < d.options[i].min_value || value > d.options[i].max_value)
      throw Error("model '" + d.name + "': option '" + key + "' = " + std::to_string(value) + " is outside [" +
                  std::to_string(d.options[i].min_value) + ", " + std::to_string(d.options[i].max_value) + "]");
    values[i] = value;
  }
  return std::make_unique<Model>(library, library->table(), values);
}

}  // namespace swimcont
