// Finding and opening model plugins. A config names a plugin by name; the loader looks
// for swimcont_model_<name>.so on the search path: $SWIMCONT_PLUGIN_PATH (colon-separated),
// the build tree's plugin folder, then the install prefix. Loading from an explicit file
// path is a separate call, which the command line allows only behind a flag (a plugin is code).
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
  // The model table, after checking the ABI version symbol; throws PluginError.
  const swimcont_model_table* table() const;

 private:
  void* handle_ = nullptr;
  std::string path_;
};

// Describes a plugin without instantiating it (for --explain and config validation).
struct PluginDescription {
  std::string name;
  std::string description;
  std::string path;
  std::vector<OptionInfo> options;
};

class PluginLoader {
 public:
  // Default search path: $SWIMCONT_PLUGIN_PATH, build tree, install prefix.
  PluginLoader();
  explicit PluginLoader(std::vector<std::filesystem::path> search_path);

  const std::vector<std::filesystem::path>& search_path() const { return search_path_; }
  // The file for a plugin name; throws PluginError listing the folders searched.
  std::filesystem::path find(const std::string& name) const;

  // Opens a plugin by name (search path only).
  std::shared_ptr<PluginLibrary> open(const std::string& name) const;
  // Opens a plugin from an explicit file path (callers gate this behind a flag).
  static std::shared_ptr<PluginLibrary> open_file(const std::filesystem::path& file);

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
