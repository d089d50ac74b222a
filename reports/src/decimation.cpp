#include "railval/reports/decimation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace railval::reports {

Decimated decimate_min_max(std::span<const double> x, std::span<const double> y,
                           std::size_t max_points) {
  if (x.size() != y.size()) {
    throw std::invalid_argument(fmt::format(
        "decimate_min_max: expected x and y of equal length, got {} and {}", x.size(), y.size()));
  }
  if (max_points < 4) {
    throw std::invalid_argument(
        fmt::format("decimate_min_max: expected max_points >= 4, got {}", max_points));
  }
  const std::size_t n = y.size();
  Decimated out;
  if (n <= max_points) {
    out.x.assign(x.begin(), x.end());
    out.y.assign(y.begin(), y.end());
    return out;
  }
  out.x.reserve(max_points);
  out.y.reserve(max_points);
  const auto keep = [&](std::size_t k) {
    out.x.push_back(x[k]);
    out.y.push_back(y[k]);
  };
  keep(0);
  // Interior samples 1 .. n-2 in `buckets` runs; run b is [begin(b), begin(b+1)).
  const std::size_t interior = n - 2, buckets = (max_points - 2) / 2;
  const auto begin = [&](std::size_t b) { return 1 + b * interior / buckets; };
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t first = begin(b), last = begin(b + 1);
    std::size_t lo = last, hi = last;  // `last` = none found yet
    for (std::size_t k = first; k < last; ++k) {
      if (std::isnan(y[k])) continue;
      if (lo == last || y[k] < y[lo]) lo = k;
      if (hi == last || y[k] > y[hi]) hi = k;
    }
    if (lo == last) {  // all NaN: keep one sample so the chart shows the gap
      if (first < last) keep(first);
      continue;
    }
    keep(std::min(lo, hi));
    if (lo != hi) keep(std::max(lo, hi));
  }
  keep(n - 1);
  return out;
}

}  // namespace railval::reports
