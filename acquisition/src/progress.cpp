#include "railval/acquisition/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include <fmt/format.h>

namespace railval::acquisition {

Progress::Progress(std::string label, bool enabled)
    : Progress(std::move(label), enabled ? ProgressStyle::kTerminal : ProgressStyle::kOff) {}

Progress::Progress(std::string label, ProgressStyle style)
    : label_(std::move(label)),
      style_(style),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_ - std::chrono::seconds(1)) {
  if (style_ == ProgressStyle::kLog) fmt::print(stderr, "{}: started\n", label_);
}

Progress::~Progress() {
  if (style_ == ProgressStyle::kTerminal && !finished_) std::fputs("\n", stderr);
}

bool Progress::stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

ProgressStyle Progress::terminal_or_log() {
  return stderr_is_terminal() ? ProgressStyle::kTerminal : ProgressStyle::kLog;
}

void Progress::update(double fraction, const std::string& detail) {
  if (style_ == ProgressStyle::kOff) return;
  const auto now = std::chrono::steady_clock::now();
  if (style_ == ProgressStyle::kLog) {
    // One line per tenth reached (the last tenth is finish()'s line).
    const int tenths = static_cast<int>(std::floor(fraction * 10.0 + 1e-9));
    if (tenths <= logged_tenths_ || tenths >= 10) return;
    logged_tenths_ = tenths;
    fmt::print(stderr, "{}: {:3d} %  {}  ({:.1f} s elapsed)\n", label_, 10 * tenths, detail,
               std::chrono::duration<double>(now - start_).count());
    std::fflush(stderr);
    return;
  }
  if (now - last_draw_ < std::chrono::milliseconds(200)) return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  fmt::print(stderr, "\r{}: {:5.1f} %  {}  ({:.1f} s elapsed)\x1b[K", label_, 100.0 * fraction,
             detail, elapsed);
  std::fflush(stderr);
}

void Progress::finish() {
  if (style_ == ProgressStyle::kOff || finished_) return;
  finished_ = true;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (style_ == ProgressStyle::kLog)
    fmt::print(stderr, "{}: done in {:.1f} s\n", label_, elapsed);
  else
    fmt::print(stderr, "\r{}: done in {:.1f} s\x1b[K\n", label_, elapsed);
}

}  // namespace railval::acquisition
