#include "apps/interrupt.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <memory>

namespace swimcont::app {

namespace {

constexpr int kHandledSignals[] = {SIGINT, SIGTERM, SIGHUP};

volatile std::sig_atomic_t received_signal = 0;
std::atomic<bool> requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler stores into this flag");

// The manifest a second signal leaves behind. The handler only reads it; it is replaced by a
// new object (the old one kept alive until the next replacement), so the handler never sees a
// half-updated text.
struct AbortRecord {
  std::string target, temporary, text;
};
std::atomic<AbortRecord*> abort_record{nullptr};
std::unique_ptr<AbortRecord> current_record, previous_record;
static_assert(std::atomic<AbortRecord*>::is_always_lock_free, "the signal handler loads this pointer");

void write_all(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n <= 0) return;
    data += n;
    size -= static_cast<size_t>(n);
  }
}

// Async-signal-safe calls only (signal-safety(7)): write, open, fsync, close, rename, _exit.
void abort_now(int signal_number) {
  static const char message[] = "\nswimcont: second signal: aborting now (finished results are saved)\n";
  write_all(STDERR_FILENO, message, sizeof message - 1);
  if (const AbortRecord* record = abort_record.load()) {
    const int fd = ::open(record->temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      write_all(fd, record->text.data(), record->text.size());
      const bool synced = ::fsync(fd) == 0;
      ::close(fd);
      if (synced) ::rename(record->temporary.c_str(), record->target.c_str());
      else ::unlink(record->temporary.c_str());
    }
  }
  ::_exit(128 + signal_number);
}

extern "C" void on_signal(int signal_number) {
  if (received_signal != 0) abort_now(signal_number);
  received_signal = signal_number;
  requested.store(true);
  static const char message[] =
      "\nswimcont: interrupt received: finishing the current step and saving; interrupt again to abort\n";
  write_all(STDERR_FILENO, message, sizeof message - 1);
}

struct sigaction previous[3], previous_pipe, previous_xfsz;
int installed = 0;

}  // namespace

InterruptGuard::InterruptGuard() {
  if (installed++ > 0) return;
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  for (int s : kHandledSignals) sigaddset(&action.sa_mask, s);  // one handler at a time
  action.sa_flags = 0;
  for (int i = 0; i < 3; ++i) sigaction(kHandledSignals[i], &action, &previous[i]);
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGPIPE, &ignore, &previous_pipe);
  // A file-size limit (RLIMIT_FSIZE) then fails the write with EFBIG, reported like a full disk.
  sigaction(SIGXFSZ, &ignore, &previous_xfsz);
}

InterruptGuard::~InterruptGuard() {
  if (--installed > 0) return;
  for (int i = 0; i < 3; ++i) sigaction(kHandledSignals[i], &previous[i], nullptr);
  sigaction(SIGPIPE, &previous_pipe, nullptr);
  sigaction(SIGXFSZ, &previous_xfsz, nullptr);
  clear_abort_record();
}

bool interrupt_requested() { return received_signal != 0; }
const std::atomic<bool>* interrupt_flag() { return &requested; }
int interrupt_signal() { return received_signal; }
void clear_interrupt() {
  received_signal = 0;
  requested.store(false);
}
int interrupted_exit_status() { return 128 + (received_signal ? static_cast<int>(received_signal) : SIGINT); }

void set_abort_record(const std::filesystem::path& target, const std::string& text) {
  auto record = std::make_unique<AbortRecord>();
  record->target = target.string();
  // A hidden temporary of the form every resume and --force clears (apps/atomic_file.hpp).
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on a chain of string + here.
  std::string name = ".";
  name.append(target.filename().string()).append(".tmp-").append(std::to_string(::getpid())).append("-abort");
  record->temporary = (target.parent_path() / name).string();
  record->text = text;
  abort_record.store(record.get());
  previous_record = std::move(current_record);
  current_record = std::move(record);
}

void clear_abort_record() {
  abort_record.store(nullptr);
  previous_record.reset();
  current_record.reset();
}

}  // namespace swimcont::app
