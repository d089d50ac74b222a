#pragma once
// Progress display on stderr for long runs: on a terminal one line redrawn
// at most every 0.2 s; off a terminal either nothing (so logs and CI output
// stay clean) or, for runs of minutes (simulate), log lines: one at the
// start, one at each tenth of the run, one at the end.

#include <chrono>
#include <string>

namespace railval::acquisition {

enum class ProgressStyle { kOff, kTerminal, kLog };

class Progress {
 public:
  explicit Progress(std::string label, bool enabled = stderr_is_terminal());
  Progress(std::string label, ProgressStyle style);
  // kTerminal on a terminal, else kLog.
  static ProgressStyle terminal_or_log();
  ~Progress();
  // fraction in [0, 1]; detail is printed after the percentage (e.g. "12.3 s of record").
  void update(double fraction, const std::string& detail = {});
  void finish();
  static bool stderr_is_terminal();

 private:
  std::string label_;
  ProgressStyle style_;
  int logged_tenths_ = 0;  // kLog: tenths of the run reported so far
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace railval::acquisition
