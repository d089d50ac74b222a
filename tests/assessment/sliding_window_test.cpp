#include "railval/assessment/sliding_window.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace railval::assessment {
namespace {

// Samples at an irrational spacing h = 0.01 sqrt(2) m so no window edge
// falls on a sample (no tie-breaking in the expected values).
const double kSpacing = 0.01 * std::numbers::sqrt2;

std::vector<double> positions(double length_m) {
  std::vector<double> d;
  for (double x = 0; x <= length_m; x = static_cast<double>(d.size()) * kSpacing) d.push_back(x);
  return d;
}

// Tests the output grid: centres from d0 + L/2 every 0.5 m to d_end - L/2,
// each located at the first sample at or beyond its centre.
TEST(SlidingMean, CentresEveryStepAndLocatedSamples) {
  const auto d = positions(20);
  const std::vector<double> v(d.size(), 1.0);
  const SlidingMean sm = sliding_mean_by_distance(d, v, 2.0, 0.5);
  const auto expected = static_cast<std::size_t>(std::floor((d.back() - 2.0) / 0.5)) + 1;
  ASSERT_EQ(sm.value.size(), expected);
  for (std::size_t k = 0; k < sm.value.size(); ++k) {
    EXPECT_NEAR(sm.centre_m[k], 1.0 + 0.5 * static_cast<double>(k), 1e-12);
    EXPECT_DOUBLE_EQ(sm.value[k], 1.0);
    EXPECT_GE(d[sm.sample[k]], sm.centre_m[k]);
    EXPECT_LT(d[sm.sample[k] - 1], sm.centre_m[k]);
  }
}

// Tests the 2 m mean of a sine of wavelength 5 m against the continuous
// mean sin(2 pi c / lambda) sinc(L / lambda). Tolerance 2 h / L * A: the
// sample set covers the window up to one spacing h at either end (each end
// error <= h/(2L) A, rounded up), the midpoint quadrature error is O(h^2).
TEST(SlidingMean, TwoMetreMeanOfASineMatchesTheContinuousMean) {
  const double lambda = 5, amplitude = 3, window = 2;
  const auto d = positions(50);
  std::vector<double> v(d.size());
  for (std::size_t i = 0; i < d.size(); ++i)
    v[i] = amplitude * std::sin(2 * std::numbers::pi * d[i] / lambda);
  const SlidingMean sm = sliding_mean_by_distance(d, v, window, 0.5);
  const double x = std::numbers::pi * window / lambda;
  const double sinc = std::sin(x) / x;
  for (std::size_t k = 0; k < sm.value.size(); ++k) {
    const double expected =
        amplitude * std::sin(2 * std::numbers::pi * sm.centre_m[k] / lambda) * sinc;
    ASSERT_NEAR(sm.value[k], expected, 2 * kSpacing / window * amplitude) << "window " << k;
  }
}

// Tests that NaN samples (Q/P not formed) are skipped, and an all-NaN window is NaN.
TEST(SlidingMean, SkipsNanSamples) {
  const auto d = positions(10);
  std::vector<double> v(d.size(), 2.0);
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d[i] > 6) v[i] = std::numeric_limits<double>::quiet_NaN();
    if (d[i] < 1) v[i] = 100;  // outside the windows below
  }
  const SlidingMean sm = sliding_mean_by_distance(d, v, 2.0, 0.5);
  EXPECT_DOUBLE_EQ(sm.value[4], 2.0);     // centre 3 m: [2, 4)
  EXPECT_DOUBLE_EQ(sm.value[9], 2.0);     // centre 5.5 m: [4.5, 6.5) partly NaN
  EXPECT_TRUE(std::isnan(sm.value[12]));  // centre 7 m: [6, 8) all NaN
}

TEST(SlidingMean, RefusesDecreasingDistance) {
  const std::vector<double> d{0, 1, 0.5, 2}, v{1, 1, 1, 1};
  EXPECT_THROW(sliding_mean_by_distance(d, v, 1, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace railval::assessment
