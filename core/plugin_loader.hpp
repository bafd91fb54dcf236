// Finding and opening model plugins. A config names a plugin by name; the loader looks
// for swimcont_model_<name>.so on the search path: $SWIMCONT_PLUGIN_PATH (colon-separated),
// the build tree's plugin folder (only for a binary running from the build tree, see
// default_search_path), then the install folders. Loading from an explicit file path is a
// separate call, which the command line allows only behind a flag (a plugin is code).
// Every table is checked field by field before use (validate_model_table, validate_model_info).
#pragma once

#include "core/model.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace swimcont {

// A dlopen'ed library, closed when the last Model using it is gone.
class PluginLibrary {
 public:
  explicit PluginLibrary(const std::filesystem::path& path);  // throws PluginError
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;
  const std::string& path() const { return path_; }
  // The model table, after checking the ABI version symbol and every field of the table
  // (validate_model_table); throws PluginError.
  const swimcont_model_table* table() const;

 private:
  void* handle_ = nullptr;
  std::string path_;
  mutable const swimcont_model_table* checked_table_ = nullptr;
};

// Limits of a model description. The Jacobians cross the ABI as dense n x n matrices
// (include/swimcont/model_abi.h), so a larger state is impractical; the other limits only
// catch garbage counts before anything is allocated from them.
inline constexpr size_t kMaxStateDimension = 4096;
inline constexpr size_t kMaxParameterCount = 4096;
inline constexpr size_t kMaxObservableCount = 4096;
inline constexpr size_t kMaxOptionCount = 64;
inline constexpr size_t kMaxBodyLinks = 4096;
inline constexpr size_t kMaxNameLength = 64;

// Checks every field of a plugin's table that swimcont reads before creating an instance:
// version and size, the name, the structural options (names, defaults within their ranges) and
// the required functions. `origin` names the plugin (its file) in the message, which names the
// field: "plugin ORIGIN: table field options[1].name is NULL". Throws PluginError.
void validate_model_table(const swimcont_model_table* table, const std::string& origin);
// Checks what an instance describes (table->info()): the kind and flags, state dimension, names
// (non-empty, of letters, digits, '_', '-', '.'; unique among the states, the parameters, the
// observables), parameter ranges, bound flags and defaults, the frequency parameter (forced) or
// its absence (autonomous), the angle states (existing, unique, finite periods > 0), the
// orientation state, the body velocity observables, the symmetry sign and the body geometry
// (links, lengths, angle terms, reference link). Throws PluginError "plugin ORIGIN: table field info().parameters[2].name is NULL".
void validate_model_info(const swimcont_model_info* info, const std::string& origin);
// Builds a model from a table in memory, without dlopen: validate_model_table, the options
// (unknown or out of range: Error), the instance, validate_model_info. What instantiate does
// after opening a library; the plugin table fuzzer (apps/fuzz/plugin_table_fuzzer.cpp) calls it
// directly. `library` keeps a dlopen'ed table alive (null for a table in this process).
std::unique_ptr<Model> build_model(const swimcont_model_table* table, const std::string& origin,
                                   const std::vector<std::pair<std::string, int64_t>>& options,
                                   std::shared_ptr<PluginLibrary> library = nullptr);

// Describes a plugin without instantiating it (for --explain and config validation).
struct PluginDescription {
  std::string name;
  std::string description;
  std::string path;
  std::vector<OptionInfo> options;
};

class PluginLoader {
 public:
  // Default search path: default_search_path(this process's executable, $SWIMCONT_PLUGIN_PATH).
  PluginLoader();
  explicit PluginLoader(std::vector<std::filesystem::path> search_path);

  const std::vector<std::filesystem::path>& search_path() const { return search_path_; }
  // The file for a plugin name; throws PluginError listing the folders searched.
  std::filesystem::path find(const std::string& name) const;

  // Opens a plugin by name (search path only).
  std::shared_ptr<PluginLibrary> open(const std::string& name) const;
  // Opens a plugin from an explicit file path (callers gate this behind a flag).
  static std::shared_ptr<PluginLibrary> open_file(const std::filesystem::path& file);

  // The search path of a binary at `executable` (an absolute path as /proc/self/exe gives it;
  // empty when unknown): the folders of `plugin_path` (colon-separated, as $SWIMCONT_PLUGIN_PATH),
  // the build tree's plugin folder only when `executable` lies in the build tree's apps folder
  // (running_from_build_tree), then <prefix>/lib/swimcont/plugins for <prefix>/bin/swimcont
  // and the configured install folder.
  static std::vector<std::filesystem::path> default_search_path(const std::filesystem::path& executable,
                                                                const char* plugin_path);
  // True when `executable` is in the folder where this build tree links the swimcont binary.
  static bool running_from_build_tree(const std::filesystem::path& executable);

  static PluginDescription describe(const std::shared_ptr<PluginLibrary>& library);
  // Creates a model with named options; unknown or out-of-range options throw Error.
  static std::unique_ptr<Model> instantiate(const std::shared_ptr<PluginLibrary>& library,
                                            const std::vector<std::pair<std::string, int64_t>>& options);

 private:
  std::vector<std::filesystem::path> search_path_;
};

// File name of a plugin: swimcont_model_<name>.so
std::string plugin_file_name(const std::string& name);

}  // namespace swimcont
