#include "railval/validation/latin_hypercube.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace railval::validation {
namespace {

// Tests the defining property (McKay, Beckman & Conover 1979): with n points,
// each of the n equal strata of every dimension holds exactly one point, and
// every point lies in the box [lower, upper). The stratum of a coordinate is
// floor((x - lower) / width * n); the boxes are chosen with widths of several
// magnitudes and signs of the bounds. Exact: counting, no tolerance.
TEST(LatinHypercube, EveryStratumOfEveryDimensionHoldsExactlyOnePoint) {
  const std::vector<double> lower{-3.0, 0.0, 1e-4, -1e5};
  const std::vector<double> upper{3.0, 1.0, 2e-4, 1e5};
  for (std::size_t n : {1u, 2u, 7u, 64u}) {
    const auto points = latin_hypercube(n, lower, upper, 42);
    ASSERT_EQ(points.size(), n);
    for (std::size_t j = 0; j < lower.size(); ++j) {
      std::vector<int> hits(n, 0);
      for (const auto& p : points) {
        ASSERT_EQ(p.size(), lower.size());
        ASSERT_GE(p[j], lower[j]);
        ASSERT_LT(p[j], upper[j]);
        const double width = upper[j] - lower[j];
        auto s = static_cast<std::size_t>(std::floor((p[j] - lower[j]) / width * double(n)));
        s = std::min(s, n - 1);  // the division may round a top-stratum point up to n
        ++hits[s];
      }
      for (std::size_t s = 0; s < n; ++s) {
        EXPECT_EQ(hits[s], 1) << "n " << n << " dimension " << j << " stratum " << s;
      }
    }
  }
}

// Tests a consequence of the stratification that plain random sampling lacks:
// the mean of a dimension is lower + width (sum of strata + sum of offsets) /
// n^2 with the strata summing to n(n-1)/2 and each offset in [0, 1), so it lies
// within width / (2n) of the midpoint for every seed (random sampling: only in
// probability, with spread width / sqrt(12 n)).
TEST(LatinHypercube, MeanOfEachDimensionIsWithinHalfAStratumOfTheMidpoint) {
  const std::size_t n = 50;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto points = latin_hypercube(n, {0.0, 10.0}, {1.0, 30.0}, seed);
    for (std::size_t j = 0; j < 2; ++j) {
      double mean = 0.0;
      for (const auto& p : points) mean += p[j] / double(n);
      const double lo = j == 0 ? 0.0 : 10.0, hi = j == 0 ? 1.0 : 30.0;
      EXPECT_LE(std::abs(mean - 0.5 * (lo + hi)), (hi - lo) / (2.0 * double(n)) + 1e-12)
          << "seed " << seed << " dimension " << j;
    }
  }
}

// Tests determinism: the same seed gives bit-identical points (the fit's
// multi-start must be reproducible), another seed other points.
TEST(LatinHypercube, SameSeedSamePointsOtherSeedOtherPoints) {
  const auto a = latin_hypercube(16, {0.0, -1.0}, {1.0, 1.0}, 7);
  const auto b = latin_hypercube(16, {0.0, -1.0}, {1.0, 1.0}, 7);
  const auto c = latin_hypercube(16, {0.0, -1.0}, {1.0, 1.0}, 8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// Tests the refusals, each naming what it expected.
TEST(LatinHypercube, RefusesAnEmptyOrInvertedOrInfiniteBox) {
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message([] { latin_hypercube(0, {0.0}, {1.0}, 1); }).find("points: expected >= 1"),
            std::string::npos);
  EXPECT_NE(message([] {
              latin_hypercube(3, {0.0, 0.0}, {1.0}, 1);
            }).find("got 2 lower and 1 upper"),
            std::string::npos);
  EXPECT_NE(message([] {
              latin_hypercube(3, {0.0, 1.0}, {1.0, 1.0}, 1);
            }).find("dimension 1: expected finite lower < upper, got [1, 1]"),
            std::string::npos);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(message([&] { latin_hypercube(3, {0.0}, {inf}, 1); }).find("dimension 0"),
            std::string::npos);
}

}  // namespace
}  // namespace railval::validation
