// One run per output folder at a time (docs/reliability.md, "Output folders").
//
// The lock is the file `.swimcont-lock` in the folder, held with flock(2) for the life of the
// run and holding the owner's pid, host and start time for the message that refuses a second
// run. The kernel drops a flock when its process dies (SIGKILL included), so a lock left by a
// killed run is stale by construction: the next run takes it over without any pid guessing.
// The file is removed when the run ends; a run that finds the lock file replaced under it (the
// owner removed it between our open and our flock) opens it again, so two runs can never both
// believe they hold it.
#pragma once

#include <filesystem>
#include <string>

namespace swimcont::app {

inline constexpr const char* kLockFileName = ".swimcont-lock";

class FolderLock {
 public:
  FolderLock() = default;
  // Takes the lock of an existing folder; throws UsageError (exit 2) naming the owner when
  // another live process holds it, Error when the lock file cannot be created.
  static FolderLock acquire(const std::filesystem::path& folder);
  ~FolderLock();
  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&& other) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  bool held() const { return fd_ >= 0; }
  void release();

 private:
  int fd_ = -1;
  std::filesystem::path file_;
};

}  // namespace swimcont::app
