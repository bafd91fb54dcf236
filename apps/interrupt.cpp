#include "apps/interrupt.hpp"

#include <unistd.h>

#include <csignal>

namespace swimcont::app {

namespace {

volatile std::sig_atomic_t received_signal = 0;
std::atomic<bool> requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler stores into this flag");

extern "C" void on_interrupt(int signal_number) {
  received_signal = signal_number;
  requested.store(true);
  static const char message[] =
      "\nswimcont: interrupt received: finishing the current step and saving; interrupt again to abort\n";
  const ssize_t ignored = ::write(STDERR_FILENO, message, sizeof message - 1);  // async-signal-safe
  (void)ignored;
}

struct sigaction previous_int, previous_term;
int installed = 0;

}  // namespace

InterruptGuard::InterruptGuard() {
  if (installed++ > 0) return;
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // a second signal ends the process
  sigaction(SIGINT, &action, &previous_int);
  sigaction(SIGTERM, &action, &previous_term);
}

InterruptGuard::~InterruptGuard() {
  if (--installed > 0) return;
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
}

bool interrupt_requested() { return received_signal != 0; }
const std::atomic<bool>* interrupt_flag() { return &requested; }
int interrupt_signal() { return received_signal; }
void request_interrupt(int signal_number) {
  received_signal = signal_number;
  requested.store(signal_number != 0);
}
void clear_interrupt() {
  received_signal = 0;
  requested.store(false);
}
int interrupted_exit_status() { return 128 + (received_signal ? static_cast<int>(received_signal) : SIGINT); }

}  // namespace swimcont::app
