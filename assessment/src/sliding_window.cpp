#include "railval/assessment/sliding_window.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace railval::assessment {

SlidingMean sliding_mean_by_distance(std::span<const double> distance_m,
                                     std::span<const double> values, double window_m,
                                     double step_m) {
  if (distance_m.size() != values.size()) {
    throw std::invalid_argument("sliding mean: distance and values differ in length");
  }
  if (!(window_m > 0) || !(step_m > 0)) {
    throw std::invalid_argument("sliding mean: window and step must be > 0");
  }
  const std::size_t n = distance_m.size();
  for (std::size_t i = 1; i < n; ++i) {
    if (distance_m[i] < distance_m[i - 1]) {
      throw std::invalid_argument("sliding mean: distance decreases at sample " +
                                  std::to_string(i));
    }
  }
  SlidingMean out;
  if (n == 0) return out;
  const double half = window_m / 2;
  const double first = distance_m.front() + half;
  const double last = distance_m.back() - half;
  if (first > last) return out;
  // Index-based centres (no accumulated rounding); tiny slack keeps an exact last centre.
  const auto count = static_cast<std::size_t>(std::floor((last - first) / step_m + 1e-9)) + 1;
  out.value.reserve(count);
  out.centre_m.reserve(count);
  out.sample.reserve(count);
  // Running sum over [lo, hi) of valid samples; both ends only move forward.
  std::size_t lo = 0, hi = 0, centre_index = 0, valid = 0;
  double sum = 0;
  for (std::size_t w = 0; w < count; ++w) {
    const double centre = first + static_cast<double>(w) * step_m;
    while (hi < n && distance_m[hi] < centre + half) {
      if (!std::isnan(values[hi])) {
        sum += values[hi];
        ++valid;
      }
      ++hi;
    }
    while (lo < hi && distance_m[lo] < centre - half) {
      if (!std::isnan(values[lo])) {
        sum -= values[lo];
        --valid;
      }
      ++lo;
    }
    while (centre_index + 1 < n && distance_m[centre_index] < centre) ++centre_index;
    // Recompute the sum exactly every window would cost O(n L); instead the
    // running sum is refreshed when a window is empty to stop drift.
    if (valid == 0) sum = 0;
    out.value.push_back(valid > 0 ? sum / static_cast<double>(valid)
                                  : std::numeric_limits<double>::quiet_NaN());
    out.centre_m.push_back(centre);
    out.sample.push_back(centre_index);
  }
  return out;
}

}  // namespace railval::assessment
