#include "apps/folder_lock.hpp"

#include "apps/command.hpp"
#include "apps/run_output.hpp"
#include "core/errors.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace swimcont::app {

namespace {

std::string owner_of(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  std::string owner = text.str();
  while (!owner.empty() && (owner.back() == '\n' || owner.back() == ' ')) owner.pop_back();
  return owner.empty() ? "another process" : owner;
}

}  // namespace

FolderLock FolderLock::acquire(const fs::path& folder) {
  FolderLock lock;
  lock.file_ = folder / kLockFileName;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(lock.file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw Error("cannot create the lock file " + lock.file_.string() + ": " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      ::close(fd);
      if (error == EWOULDBLOCK)
        throw UsageError("output folder " + folder.string() + " is in use by a run still going (" +
                         owner_of(lock.file_) + "): wait for it to end, or choose another --output");
      throw Error("cannot lock " + lock.file_.string() + ": " + std::strerror(error));
    }
    // The file we locked must still be the one at the path (its owner may have removed it
    // between our open and our flock, and a third run may have created a new one since).
    struct stat opened {}, named {};
    if (::fstat(fd, &opened) == 0 && ::stat(lock.file_.c_str(), &named) == 0 && opened.st_dev == named.st_dev &&
        opened.st_ino == named.st_ino) {
      const std::string owner = "process " + std::to_string(::getpid()) + " on host " +
                                this_process().value("host", std::string("?")) + " since " + utc_timestamp() + "\n";
      if (::ftruncate(fd, 0) == 0) {
        const ssize_t written = ::pwrite(fd, owner.data(), owner.size(), 0);
        (void)written;  // the owner's name is for messages only
      }
      lock.fd_ = fd;
      return lock;
    }
    ::close(fd);
  }
  throw Error("cannot lock " + lock.file_.string() + ": it keeps being replaced");
}

void FolderLock::release() {
  if (fd_ < 0) return;
  // Unlink while still holding the lock: a run waiting on this inode then finds it replaced.
  std::error_code ec;
  fs::remove(file_, ec);
  ::close(fd_);
  fd_ = -1;
}

FolderLock::~FolderLock() { release(); }

FolderLock::FolderLock(FolderLock&& other) noexcept : fd_(other.fd_), file_(std::move(other.file_)) { other.fd_ = -1; }

FolderLock& FolderLock::operator=(FolderLock&& other) noexcept {
  if (this != &other) {
    release();
    fd_ = other.fd_;
    file_ = std::move(other.file_);
    other.fd_ = -1;
  }
  return *this;
}

}  // namespace swimcont::app
