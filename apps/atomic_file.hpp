// Atomic file writes: content goes to a temporary file in the target's folder, which is
// flushed to disk and then renamed over the target (rename is atomic within a file system),
// so a reader never sees a half-written file and an interrupted run leaves either the old
// file or the new one (docs/reliability.md).
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace swimcont::app {

// Whether commit() also syncs the target's folder (what makes the rename itself durable), or
// leaves that to the caller, who writes several files and syncs their folder once
// (OutputFolder::write_group).
enum class FolderSync { now, by_caller };

// Streams into "<folder>/.<name>.tmp-<pid>-<n>"; commit() renames it to the target.
// Destroying an uncommitted AtomicFile removes the temporary file and leaves the target as it was.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);  // throws Error when the file cannot be created
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::filesystem::path& target() const { return target_; }
  // Flushes, syncs to disk and renames onto the target; throws Error on any failure.
  void commit(FolderSync folder_sync = FolderSync::now);

 private:
  std::filesystem::path target_, temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

// The whole content at once.
void write_file_atomically(const std::filesystem::path& target, std::string_view content,
                           FolderSync folder_sync = FolderSync::now);
// fsync of a folder, so that the renames into it are durable (best effort: false on failure).
bool sync_folder(const std::filesystem::path& folder);

}  // namespace swimcont::app
