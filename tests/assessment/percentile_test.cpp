#include "railval/assessment/percentile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace railval::assessment {
namespace {

// Tests type-7 interpolation against a hand computation: sorted
// {15, 20, 35, 40, 50}, p = 40: h = 4 * 0.40 = 1.6, so 20 + 0.6 (35 - 20) = 29
// (numpy.percentile gives the same). Order of the input must not matter.
TEST(Percentile, MatchesHandComputedExample) {
  const std::vector<double> v{40, 15, 50, 35, 20};
  EXPECT_DOUBLE_EQ(*percentile(v, 40), 29.0);
  EXPECT_DOUBLE_EQ(*percentile(v, 0), 15.0);
  EXPECT_DOUBLE_EQ(*percentile(v, 50), 35.0);
  EXPECT_DOUBLE_EQ(*percentile(v, 100), 50.0);
}

// Tests the EN 14363 level on 1..1000: h = 999 * 0.9985 = 997.5015, so
// x(997) + 0.5015 = 998.5015; and 0.15 %: h = 1.4985 -> 2.4985.
TEST(Percentile, HighAndLowPercentilesOfARamp) {
  std::vector<double> v(1000);
  for (int i = 0; i < 1000; ++i) v[static_cast<std::size_t>(i)] = i + 1;
  EXPECT_NEAR(*percentile(v, 99.85), 998.5015, 1e-9);
  EXPECT_NEAR(*percentile(v, 0.15), 2.4985, 1e-9);
}

TEST(Percentile, IgnoresNanAndReportsEmpty) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_DOUBLE_EQ(*percentile(std::vector<double>{nan, 1, 3, nan}, 50), 2.0);
  EXPECT_FALSE(percentile(std::vector<double>{nan}, 50).has_value());
  EXPECT_FALSE(percentile(std::vector<double>{}, 50).has_value());
  EXPECT_THROW(percentile(std::vector<double>{1}, 101), std::invalid_argument);
}

// Tests the location rule: first index at or beyond the level, in time order.
TEST(Percentile, LocatesFirstSampleAtOrBeyond) {
  const std::vector<double> v{1, 5, 2, 7, 7, 0};
  EXPECT_EQ(*first_at_or_beyond(v, 6.5, true), 3u);
  EXPECT_EQ(*first_at_or_beyond(v, 1.0, false), 0u);
  EXPECT_EQ(*first_at_or_beyond(v, 0.5, false), 5u);
  EXPECT_FALSE(first_at_or_beyond(v, 8, true).has_value());
}

}  // namespace
}  // namespace railval::assessment
