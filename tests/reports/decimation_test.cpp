// Tests of the min/max decimation: the peaks a report is about (largest
// Q/P, deepest unloading) and both ends must survive exactly.

#include "railval/reports/decimation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace railval::reports {
namespace {

struct Curve {
  std::vector<double> x, y;
};

// Noise with one positive spike and one negative one inside the record.
Curve noisy_curve(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  Curve c;
  for (std::size_t k = 0; k < n; ++k) {
    c.x.push_back(static_cast<double>(k) * 1e-3);
    c.y.push_back(noise(rng));
  }
  c.y[n / 3 + 17] = 25.0;
  c.y[2 * n / 3 + 5] = -19.0;
  return c;
}

// Tests that the decimated curve keeps the exact maximum, minimum, first and
// last sample, holds at most max_points samples, and is a subsequence of the
// input in its order (x here is the sample index times 1 ms, so each kept x
// names its sample and must carry that sample's y).
TEST(Decimation, KeepsMaximumMinimumAndEnds) {
  for (const std::size_t n : {2001u, 10007u, 100000u}) {
    const Curve c = noisy_curve(n, static_cast<unsigned>(n));
    const Decimated d = decimate_min_max(c.x, c.y, 2000);
    ASSERT_LE(d.x.size(), 2000u);
    ASSERT_EQ(d.x.size(), d.y.size());
    EXPECT_EQ(*std::max_element(d.y.begin(), d.y.end()), *std::max_element(c.y.begin(), c.y.end()));
    EXPECT_EQ(*std::min_element(d.y.begin(), d.y.end()), *std::min_element(c.y.begin(), c.y.end()));
    EXPECT_EQ(d.x.front(), c.x.front());
    EXPECT_EQ(d.y.front(), c.y.front());
    EXPECT_EQ(d.x.back(), c.x.back());
    EXPECT_EQ(d.y.back(), c.y.back());
    for (std::size_t k = 0; k < d.x.size(); ++k) {
      const auto index = static_cast<std::size_t>(std::lround(d.x[k] / 1e-3));
      ASSERT_EQ(d.y[k], c.y[index]) << "sample " << k;
      if (k > 0) {
        ASSERT_GT(d.x[k], d.x[k - 1]) << "order lost at " << k;
      }
    }
  }
}

// Tests that every bucket's extreme survives, not only the global ones: the
// envelope of a decimated sine still reaches ±amplitude in every period
// (1 Hz at 1 kHz for 100 s: 100 periods, 999 buckets of ~100 samples, so
// each crest lies in a bucket of its own and keeps its exact sample).
TEST(Decimation, KeepsEveryCrestOfASine) {
  Curve c;
  for (int k = 0; k < 100000; ++k) {
    c.x.push_back(k * 1e-3);
    c.y.push_back(std::sin(2.0 * std::numbers::pi * k * 1e-3));
  }
  const Decimated d = decimate_min_max(c.x, c.y, 2000);
  for (int period = 0; period < 100; ++period) {
    double top = -2.0;
    for (std::size_t k = 0; k < d.x.size(); ++k) {
      if (d.x[k] >= period && d.x[k] < period + 1.0) top = std::max(top, d.y[k]);
    }
    const double crest = c.y[static_cast<std::size_t>(period * 1000 + 250)];  // sin at a quarter period
    EXPECT_EQ(top, crest) << "period " << period;
  }
}

// Tests that a curve within the limit comes back unchanged.
TEST(Decimation, ShortCurveUnchanged) {
  const Curve c = noisy_curve(2000, 3);
  const Decimated d = decimate_min_max(c.x, c.y, 2000);
  EXPECT_EQ(d.x, c.x);
  EXPECT_EQ(d.y, c.y);
}

// Tests that NaN never wins as an extreme and an all-NaN stretch stays a gap.
TEST(Decimation, NaNIsNeitherMaximumNorLost) {
  Curve c = noisy_curve(10000, 5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 4000; k < 6000; ++k) c.y[k] = nan;  // ~200 whole buckets of NaN
  const Decimated d = decimate_min_max(c.x, c.y, 2000);
  EXPECT_EQ(*std::max_element(d.y.begin(), d.y.end(), [](double a, double b) {
              return std::isnan(a) || (!std::isnan(b) && a < b);
            }),
            25.0);
  EXPECT_TRUE(std::any_of(d.y.begin(), d.y.end(), [](double v) { return std::isnan(v); }));
  EXPECT_LE(d.x.size(), 2000u);
}

TEST(Decimation, RefusesMismatchedLengthsAndTooFewPoints) {
  const std::vector<double> x{0, 1, 2}, y{0, 1};
  EXPECT_THROW(decimate_min_max(x, y, 2000), std::invalid_argument);
  const std::vector<double> y3{0, 1, 2};
  EXPECT_THROW(decimate_min_max(x, y3, 3), std::invalid_argument);
}

}  // namespace
}  // namespace railval::reports
