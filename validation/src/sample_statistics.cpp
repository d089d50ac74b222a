#include "railval/validation/sample_statistics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace railval::validation {

void RunningStatistics::add(double value) {
  if (std::isnan(value)) {
    ++missing_;
    return;
  }
  if (!std::isfinite(value)) {
    throw std::invalid_argument(
        fmt::format("sample statistics: value {}: expected a finite value or NaN (missing), got {}",
                    count_ + missing_, value));
  }
  ++count_;
  if (count_ == 1) {
    min_ = max_ = value;
  } else {
    min_ = std::min(min_, value);
    max_ = std::max(max_, value);
  }
  const double delta = value - mean_;
  mean_ += delta / static_cast<double>(count_);
  m2_ += delta * (value - mean_);
}

SampleStatistics RunningStatistics::summary() const {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  SampleStatistics s;
  s.count = count_;
  s.missing = missing_;
  s.mean = count_ > 0 ? mean_ : nan;
  s.std_dev = count_ > 1 ? std::sqrt(m2_ / static_cast<double>(count_ - 1)) : nan;
  s.min = count_ > 0 ? min_ : nan;
  s.max = count_ > 0 ? max_ : nan;
  return s;
}

SampleStatistics sample_statistics(std::span<const double> values) {
  RunningStatistics r;
  for (double v : values) r.add(v);
  return r.summary();
}

std::string SampleStatistics::brief() const {
  std::string s =
      fmt::format("n {} mean {:.6g} s {:.6g} [{:.6g}, {:.6g}]", count, mean, std_dev, min, max);
  if (missing > 0) s += fmt::format(" ({} missing)", missing);
  return s;
}

}  // namespace railval::validation
