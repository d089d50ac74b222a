#include "railval/validation/latin_hypercube.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace railval::validation {

namespace {

// Uniform in [0, 1): the top 53 bits of one output (every double in the
// result is a multiple of 2^-53, so 1 is never reached).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Index in [0, bound): one output modulo bound (see the header).
std::size_t uniform_index(std::mt19937_64& rng, std::size_t bound) {
  return static_cast<std::size_t>(rng() % static_cast<std::uint64_t>(bound));
}

}  // namespace

std::vector<std::vector<double>> latin_hypercube(std::size_t n, const std::vector<double>& lower,
                                                 const std::vector<double>& upper,
                                                 std::uint64_t seed) {
  if (n == 0) throw std::invalid_argument("latin hypercube: points: expected >= 1, got 0");
  if (lower.empty() || lower.size() != upper.size()) {
    throw std::invalid_argument(
        fmt::format("latin hypercube: bounds: expected as many lower as upper bounds (>= 1), got "
                    "{} lower and {} upper",
                    lower.size(), upper.size()));
  }
  const std::size_t d = lower.size();
  for (std::size_t j = 0; j < d; ++j) {
    if (!std::isfinite(lower[j]) || !std::isfinite(upper[j]) || !(lower[j] < upper[j])) {
      throw std::invalid_argument(
          fmt::format("latin hypercube: dimension {}: expected finite lower < upper, got [{}, {}]",
                      j, lower[j], upper[j]));
    }
  }

  std::mt19937_64 rng(seed);
  std::vector<std::vector<double>> points(n, std::vector<double>(d));
  std::vector<std::size_t> stratum(n);
  for (std::size_t j = 0; j < d; ++j) {
    std::iota(stratum.begin(), stratum.end(), std::size_t{0});
    for (std::size_t i = n - 1; i > 0; --i)
      std::swap(stratum[i], stratum[uniform_index(rng, i + 1)]);
    const double width = (upper[j] - lower[j]) / static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double s = static_cast<double>(stratum[k]);
      double x = lower[j] + (s + uniform01(rng)) * width;
      // Rounding may put a point of the top stratum on upper itself; the
      // promise is [lower, upper), so step back one ulp.
      if (x >= upper[j]) x = std::nextafter(upper[j], lower[j]);
      points[k][j] = x;
    }
  }
  return points;
}

}  // namespace railval::validation
