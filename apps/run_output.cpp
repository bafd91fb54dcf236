#include "apps/run_output.hpp"

#include "apps/command.hpp"
#include "apps/interrupt.hpp"
#include "core/errors.hpp"

#include <spdlog/spdlog.h>

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>

namespace fs = std::filesystem;

namespace swimcont::app {

void check_output_folder(const fs::path& folder, bool force, const std::optional<fs::path>& config) {
  std::error_code ec;
  const fs::path resolved = fs::weakly_canonical(fs::absolute(folder, ec), ec);
  if (!resolved.empty() && resolved == resolved.root_path())
    throw UsageError("output folder " + folder.string() + " is the root of a file system: choose a folder of its own");
  const auto status = fs::status(folder, ec);
  if (!fs::exists(status)) return;
  if (!fs::is_directory(status))
    throw UsageError("output folder " + folder.string() + " exists and is not a folder");
  if (force && config) {
    const fs::path file = fs::weakly_canonical(fs::absolute(*config, ec), ec);
    const auto [end, ignored] = std::mismatch(resolved.begin(), resolved.end(), file.begin(), file.end());
    if (end == resolved.end())
      throw UsageError("output folder " + folder.string() + " holds the configuration file " + config->string() +
                       ": --force could replace it; keep the file outside the output folder");
  }
  if (fs::is_empty(folder, ec) || force) return;
  throw UsageError("output folder " + folder.string() +
                   " exists and is not empty: choose another with --output, or pass --force to replace its files");
}

void remove_stale_temporaries(const fs::path& folder) {
  std::error_code ec;
  std::vector<fs::path> stale;
  for (auto it = fs::recursive_directory_iterator(folder, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp-") != std::string::npos && it->is_regular_file(ec))
      stale.push_back(it->path());
  }
  for (const auto& p : stale) fs::remove(p, ec);
}

OutputFolder::OutputFolder(fs::path folder, bool force) : folder_(std::move(folder)) {
  check_output_folder(folder_, force);
  std::error_code ec;
  fs::create_directories(folder_, ec);
  if (ec) throw Error("cannot create output folder " + folder_.string() + ": " + ec.message());
  lock_ = FolderLock::acquire(folder_);
  if (force) remove_stale_temporaries(folder_);
}

OutputFolder OutputFolder::reopen(fs::path folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw UsageError("--resume: " + folder.string() + " holds no run to resume (no such folder)");
  OutputFolder out;
  out.folder_ = std::move(folder);
  out.lock_ = FolderLock::acquire(out.folder_);
  remove_stale_temporaries(out.folder_);
  return out;
}

void OutputFolder::adopt(const std::vector<std::string>& files) {
  for (const auto& f : files) record(f);
}

void OutputFolder::write(const std::string& name, std::string_view content) {
  write_file_atomically(file(name), content);
  record(name);
}

void OutputFolder::write_group(const std::vector<NamedContent>& files) {
  std::vector<fs::path> folders;
  auto sync_folders = [&folders] {
    for (const fs::path& folder : folders) sync_folder(folder);
  };
  try {
    for (const auto& [name, content] : files) {
      const fs::path target = file(name);
      write_file_atomically(target, content, FolderSync::by_caller);
      record(name);
      if (std::find(folders.begin(), folders.end(), target.parent_path()) == folders.end())
        folders.push_back(target.parent_path());
    }
  } catch (...) {
    sync_folders();  // the files written before the failure stay durable
    throw;
  }
  sync_folders();
}

std::unique_ptr<AtomicFile> OutputFolder::open(const std::string& name) const {
  return std::make_unique<AtomicFile>(file(name));
}

void OutputFolder::record(const std::string& name) {
  for (const auto& f : files_)
    if (f == name) return;
  files_.push_back(name);
}

std::string json_text(const nlohmann::ordered_json& value, int indent) {
  return value.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

nlohmann::ordered_json this_process() {
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = 0;
  return {{"pid", static_cast<long>(getpid())}, {"host", std::string(host)}};
}

std::string utc_timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

RunManifest::RunManifest(std::string command, std::vector<std::string> arguments) {
  data_["swimcont_version"] = version();
  data_["command"] = std::move(command);
  data_["command_line"] = std::move(arguments);
  std::error_code ec;
  data_["working_directory"] = fs::current_path(ec).string();
  data_["start_time"] = utc_timestamp();
  data_["end_time"] = nullptr;
  data_["status"] = to_string(RunStatus::running);
  data_["interrupted"] = false;
  data_["process"] = this_process();
  data_["files"] = nlohmann::ordered_json::array();
}

RunManifest RunManifest::resume(nlohmann::ordered_json earlier, std::vector<std::string> arguments) {
  RunManifest m;
  m.data_ = std::move(earlier);
  nlohmann::ordered_json entry;
  entry["command_line"] = std::move(arguments);
  entry["start_time"] = utc_timestamp();
  entry["previous_status"] = m.data_.value("status", "");
  entry["process"] = this_process();
  if (!m.data_.contains("resumed") || !m.data_["resumed"].is_array()) m.data_["resumed"] = nlohmann::ordered_json::array();
  m.data_["resumed"].push_back(entry);
  m.data_["process"] = this_process();
  m.data_["end_time"] = nullptr;
  m.data_.erase("message");
  m.set_status(RunStatus::running);
  return m;
}

void RunManifest::set_status(RunStatus status, const std::string& message) {
  status_ = status;
  data_["status"] = to_string(status);
  data_["interrupted"] = status == RunStatus::interrupted;
  if (!message.empty()) data_["message"] = message;
  if (status != RunStatus::running) data_["end_time"] = utc_timestamp();
}

void RunManifest::write(OutputFolder& folder) {
  folder.record("manifest.json");
  data_["files"] = folder.files();
  folder.write("manifest.json", json_text(data_));
  if (status_ == RunStatus::running) {
    nlohmann::ordered_json aborted = data_;
    aborted["status"] = to_string(RunStatus::interrupted);
    aborted["interrupted"] = true;
    aborted["message"] = "aborted by a second signal; the files listed were complete at that moment";
    aborted["end_time"] = utc_timestamp();
    set_abort_record(folder.file("manifest.json"), json_text(aborted));
  } else {
    clear_abort_record();
  }
}

bool RunManifest::write_final(OutputFolder& folder) noexcept {
  try {
    write(folder);
    return true;
  } catch (const std::exception& e) {
    spdlog::error("cannot write {}: {}", folder.file("manifest.json").string(), e.what());
  }
  // No room for a temporary: truncating the old manifest frees its blocks for the new text.
  try {
    const std::string text = json_text(data_);
    std::ofstream out(folder.file("manifest.json"), std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (out) return true;
  } catch (...) {
  }
  return false;
}

// The first place where two JSON values differ, as a key path ("" when equal).
std::string first_difference(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b, const std::string& path) {
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      const std::string p = path.empty() ? it.key() : path + "." + it.key();
      if (!b.contains(it.key())) return p;
      if (auto d = first_difference(it.value(), b[it.key()], p); !d.empty()) return d;
    }
    for (auto it = b.begin(); it != b.end(); ++it)
      if (!a.contains(it.key())) return path.empty() ? it.key() : path + "." + it.key();
    return "";
  }
  return a == b ? "" : (path.empty() ? "(the whole configuration)" : path);
}

nlohmann::ordered_json earlier_manifest(const fs::path& folder, const std::string& command) {
  const fs::path file = folder / "manifest.json";
  std::ifstream in(file);
  if (!in) throw UsageError("--resume: " + folder.string() + " holds no run to resume (no manifest.json)");
  nlohmann::ordered_json manifest;
  try {
    manifest = nlohmann::ordered_json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw UsageError("--resume: " + file.string() + " is not valid JSON: " + e.what());
  }
  if (manifest.value("command", "") != command)
    throw UsageError("--resume: " + folder.string() + " holds a run of `swimcont " + manifest.value("command", "?") +
                     "`, not of `swimcont " + command + "`");
  return manifest;
}

}  // namespace swimcont::app
