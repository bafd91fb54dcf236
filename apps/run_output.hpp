// A run's output folder and its manifest.json, shared by every command.
//   - An existing non-empty folder is refused unless --force (then files of the same names are
//     replaced; other files are left alone). The check happens before anything is created,
//     so a refused or invalid run leaves no folder behind.
//   - Every file is written atomically (apps/atomic_file.hpp) and listed in the manifest.
//   - The manifest records the config as read, swimcont's version, the plugin and its
//     interface version, the command line, start and end time, the status ("running",
//     "completed", "interrupted", "failed"), the process id and host of the run (so that a
//     resumed run can tell a killed run from one still running) and the files written. It is
//     written when the run starts and rewritten at the end, so even a crashed run leaves a record.
#pragma once

#include "output/number_format.hpp"
#include "output/run_folder.hpp"

#include "apps/atomic_file.hpp"
#include "apps/folder_lock.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace swimcont::app {

// Throws UsageError (exit 2) when folder exists and is not an empty folder, unless force; and,
// force or not, for a folder that is a file-system root (`--output /`), or, with force, one that
// holds the configuration file (config: the CONFIG of the run, if any) that --force would put at risk.
void check_output_folder(const std::filesystem::path& folder, bool force,
                         const std::optional<std::filesystem::path>& config = std::nullopt);

// RunStatus (how a run stands, as its manifest says): output/run_folder.hpp.

// An output folder, locked for this run (apps/folder_lock.hpp) while the object lives.
class OutputFolder {
 public:
  // check_output_folder, then creates the folder and its parents and takes its lock; with force
  // the hidden temporaries of an earlier, killed run are removed.
  OutputFolder(std::filesystem::path folder, bool force);
  // The folder of an earlier run, to add to it (`continue --resume`): it must exist; its lock is
  // taken (a live run's folder is refused) and the temporaries of a killed run are removed.
  // adopt() then records the files already there (the earlier manifest's list).
  static OutputFolder reopen(std::filesystem::path folder);
  void adopt(const std::vector<std::string>& files);

  const std::filesystem::path& path() const { return folder_; }
  std::filesystem::path file(const std::string& name) const { return folder_ / name; }
  // Writes a whole file atomically and records it.
  void write(const std::string& name, std::string_view content);
  // Several whole files (name, content), each atomically and recorded, in order; their folders
  // are synced once at the end instead of once per file (the tables of a checkpoint, the
  // profiles of a branch: half the fsyncs). Each file is complete before it is renamed into
  // place, so an interrupted group leaves every file either old or new.
  using NamedContent = std::pair<std::string, std::string>;
  void write_group(const std::vector<NamedContent>& files);
  // For streamed files: an AtomicFile in this folder; call record(name) after its commit().
  std::unique_ptr<AtomicFile> open(const std::string& name) const;
  void record(const std::string& name);
  const std::vector<std::string>& files() const { return files_; }

 private:
  OutputFolder() = default;
  std::filesystem::path folder_;
  FolderLock lock_;
  std::vector<std::string> files_;
};

// Removes the hidden temporaries ".<name>.tmp-*" (apps/atomic_file.hpp) that a killed run left
// in folder and its subfolders; only for a folder whose lock this process holds.
void remove_stale_temporaries(const std::filesystem::path& folder);

// Current UTC time as ISO 8601, e.g. 2024-05-01T12:00:00Z.
std::string utc_timestamp();
// JSON text for a file: strings that are not valid UTF-8 (a file name, a plugin's text) are
// written with U+FFFD in place of the bad bytes instead of failing the run.
std::string json_text(const nlohmann::ordered_json& value, int indent = 2);

// Numbers in files (number_text, short_number, number_or_null, csv_line, to_vector): output/number_format.hpp.

// {"pid": ..., "host": ...} of this process, for the manifest.
nlohmann::ordered_json this_process();

class RunManifest {
 public:
  // command: "simulate"; arguments: the full command line.
  RunManifest(std::string command, std::vector<std::string> arguments);
  // An earlier run's manifest, continued (`continue --resume`): its record is kept, the new
  // command line is appended to "resumed" and the status goes back to "running".
  static RunManifest resume(nlohmann::ordered_json earlier, std::vector<std::string> arguments);
  nlohmann::ordered_json& data() { return data_; }
  // message: why, for interrupted and failed.
  void set_status(RunStatus status, const std::string& message = "");
  RunStatus status() const { return status_; }
  // Writes manifest.json (atomically) with the folder's files and the end time when not running,
  // and prepares the record a second signal leaves (apps/interrupt.hpp).
  void write(OutputFolder& folder);
  // The last write of a run: as write(), and when that fails (a full disk has no room for the
  // temporary) the manifest is overwritten in place, so that it never keeps saying "running".
  // Returns false when neither worked.
  bool write_final(OutputFolder& folder) noexcept;

 private:
  RunManifest() = default;
  nlohmann::ordered_json data_;
  RunStatus status_ = RunStatus::running;
};

// --resume: the first place where two JSON values differ, as a key path ("" when equal), and the
// manifest of an earlier run of `command` in folder (UsageError when there is none, it is not
// JSON, or it is another command's run).
std::string first_difference(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b, const std::string& path = "");
nlohmann::ordered_json earlier_manifest(const std::filesystem::path& folder, const std::string& command);

}  // namespace swimcont::app
