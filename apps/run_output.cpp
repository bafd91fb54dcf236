#include "apps/run_output.hpp"

#include "apps/command.hpp"
#include "core/errors.hpp"

#include <ctime>

namespace fs = std::filesystem;

namespace swimcont::app {

void check_output_folder(const fs::path& folder, bool force) {
  std::error_code ec;
  const auto status = fs::status(folder, ec);
  if (!fs::exists(status)) return;
  if (!fs::is_directory(status))
    throw UsageError("output folder " + folder.string() + " exists and is not a folder");
  if (fs::is_empty(folder, ec) || force) return;
  throw UsageError("output folder " + folder.string() +
                   " exists and is not empty: choose another with --output, or pass --force to replace its files");
}

OutputFolder::OutputFolder(fs::path folder, bool force) : folder_(std::move(folder)) {
  check_output_folder(folder_, force);
  std::error_code ec;
  fs::create_directories(folder_, ec);
  if (ec) throw Error("cannot create output folder " + folder_.string() + ": " + ec.message());
}

void OutputFolder::write(const std::string& name, std::string_view content) {
  write_file_atomically(file(name), content);
  record(name);
}

std::unique_ptr<AtomicFile> OutputFolder::open(const std::string& name) const {
  return std::make_unique<AtomicFile>(file(name));
}

void OutputFolder::record(const std::string& name) {
  for (const auto& f : files_)
    if (f == name) return;
  files_.push_back(name);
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
  data_["status"] = "running";
  data_["interrupted"] = false;
  data_["files"] = nlohmann::ordered_json::array();
}

void RunManifest::set_status(const std::string& status, const std::string& message) {
  data_["status"] = status;
  data_["interrupted"] = status == "interrupted";
  if (!message.empty()) data_["message"] = message;
  if (status != "running") data_["end_time"] = utc_timestamp();
}

void RunManifest::write(OutputFolder& folder) {
  folder.record("manifest.json");
  data_["files"] = folder.files();
  folder.write("manifest.json", data_.dump(2) + "\n");
}

}  // namespace swimcont::app
