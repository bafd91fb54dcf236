#include "apps/atomic_file.hpp"

#include "core/errors.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace fs = std::filesystem;

namespace swimcont::app {

namespace {

std::atomic<unsigned> temporary_counter{0};

// fsync of a path (a file, or a folder so that the rename itself is durable); best effort for folders.
bool sync_path(const fs::path& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

}  // namespace

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  const fs::path folder = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on a chain of string + here.
  std::string name = ".";
  name.append(target_.filename().string()).append(".tmp-").append(std::to_string(::getpid()));
  name.append("-").append(std::to_string(temporary_counter++));
  temporary_ = folder / name;
  out_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!out_) throw Error("cannot create " + temporary_.string() + ": " + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  fs::remove(temporary_, ec);
}

void AtomicFile::commit(FolderSync folder_sync) {
  if (committed_) return;
  out_.flush();
  const bool written = static_cast<bool>(out_);
  out_.close();
  if (!written || out_.fail()) throw Error("cannot write " + target_.string() + " (disk full?)");
  if (!sync_path(temporary_, false)) throw Error("cannot sync " + temporary_.string() + ": " + std::strerror(errno));
  if (std::rename(temporary_.c_str(), target_.c_str()) != 0)
    throw Error("cannot rename " + temporary_.string() + " to " + target_.string() + ": " + std::strerror(errno));
  committed_ = true;
  if (folder_sync == FolderSync::now) sync_folder(target_.has_parent_path() ? target_.parent_path() : fs::path("."));
}

bool sync_folder(const fs::path& folder) { return sync_path(folder, true); }

void write_file_atomically(const fs::path& target, std::string_view content, FolderSync folder_sync) {
  AtomicFile file(target);
  file.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  file.commit(folder_sync);
}

}  // namespace swimcont::app
