// A one-line progress bar on stderr, drawn only when stderr is a terminal (isatty), never
// into logs or pipes. Debian's archive has no small C++ progress-bar library that fits
// (indicators and similar are not packaged), so this is a few lines of our own.
#pragma once

#include <chrono>
#include <string>

namespace swimcont::app {

class ProgressBar {
 public:
  // enabled: draw at all (callers pass stderr_is_terminal() && !quiet).
  ProgressBar(std::string label, long total, bool enabled);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Redraws (at most ten times a second, and always at the end) with a short status text.
  void update(long done, const std::string& status);
  // Erases the bar, so that what follows starts on a clean line.
  void finish();
  bool enabled() const { return enabled_; }

  static bool stderr_is_terminal();

 private:
  std::string label_;
  long total_;
  bool enabled_, drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace swimcont::app
