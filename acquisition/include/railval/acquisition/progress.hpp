#pragma once
// Progress display on stderr for long runs, shown only when stderr is a
// terminal (so logs and CI output stay clean). Redraws at most every 0.2 s.

#include <chrono>
#include <string>

namespace railval::acquisition {

class Progress {
 public:
  explicit Progress(std::string label, bool enabled = stderr_is_terminal());
  ~Progress();
  // fraction in [0, 1]; detail is printed after the percentage (e.g. "12.3 s of record").
  void update(double fraction, const std::string& detail = {});
  void finish();
  static bool stderr_is_terminal();

 private:
  std::string label_;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace railval::acquisition
