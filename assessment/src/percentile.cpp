#include "railval/assessment/percentile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace railval::assessment {

std::optional<double> percentile(std::span<const double> values, double p) {
  if (!(p >= 0 && p <= 100)) throw std::invalid_argument("percentile p must be in [0, 100]");
  std::vector<double> sorted;
  sorted.reserve(values.size());
  for (double v : values) {
    if (!std::isnan(v)) sorted.push_back(v);
  }
  if (sorted.empty()) return std::nullopt;
  const double h = static_cast<double>(sorted.size() - 1) * p / 100;
  const auto k = static_cast<std::size_t>(std::floor(h));
  const double f = h - static_cast<double>(k);
  // Two nth_element calls select the k-th and (k+1)-th order statistics in O(n).
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
  const double lower = sorted[k];
  if (k + 1 >= sorted.size() || f == 0) return lower;
  const double upper =
      *std::min_element(sorted.begin() + static_cast<std::ptrdiff_t>(k + 1), sorted.end());
  // Clamped so rounding never puts the level beyond both neighbours.
  return std::clamp(lower + f * (upper - lower), lower, upper);
}

std::optional<std::size_t> first_at_or_beyond(std::span<const double> values, double level,
                                              bool upper) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::isnan(values[i])) continue;
    if (upper ? values[i] >= level : values[i] <= level) return i;
  }
  return std::nullopt;
}

}  // namespace railval::assessment
