#include "apps/run_output.hpp"

#include "apps/command.hpp"
#include "core/errors.hpp"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace fs = std::filesystem;

namespace swimcont::app {

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  return std::string(buf, end);
}

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

nlohmann::ordered_json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

std::vector<double> to_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// Appending piecewise: no temporaries, and none of GCC 12's -Wrestrict false positives on
// `"," + std::string`.
std::string csv_line(const std::vector<std::string>& cells) {
  std::string line;
  for (size_t i = 0; i < cells.size(); ++i) {
    if (i) line += ',';
    line += cells[i];
  }
  line += '\n';
  return line;
}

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

OutputFolder OutputFolder::existing(fs::path folder, const std::vector<std::string>& files) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw UsageError("output folder " + folder.string() + " does not exist");
  OutputFolder out;
  out.folder_ = std::move(folder);
  for (const auto& f : files) out.record(f);
  return out;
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
  data_["status"] = "running";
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
  m.set_status("running");
  return m;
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
  folder.write("manifest.json", json_text(data_));
}

}  // namespace swimcont::app
