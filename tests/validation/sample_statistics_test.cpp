#include "railval/validation/sample_statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace railval::validation {
namespace {

// Tests mean and sample standard deviation of a set with a hand-worked
// result: {2,4,4,4,5,5,7,9} has mean 5 and sum of squared deviations 32, so
// s = sqrt(32/7). The values are small integers, so only the last rounding of
// the square root remains (1e-15).
TEST(SampleStatistics, MeanAndSampleStandardDeviationOfAKnownSet) {
  const std::vector<double> v{2, 4, 4, 4, 5, 5, 7, 9};
  const SampleStatistics s = sample_statistics(v);
  EXPECT_EQ(s.count, 8u);
  EXPECT_EQ(s.missing, 0u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.std_dev, std::sqrt(32.0 / 7.0), 1e-15);
  EXPECT_EQ(s.min, 2.0);
  EXPECT_EQ(s.max, 9.0);
  EXPECT_NE(s.brief().find("n 8 mean 5"), std::string::npos) << s.brief();
}

// Tests the small counts: one run has a mean but no sample spread (n - 1 = 0),
// no run has neither.
TEST(SampleStatistics, OneValueHasNoSpreadAndNoValueHasNoMean) {
  const std::vector<double> one{3.5};
  const SampleStatistics s1 = sample_statistics(one);
  EXPECT_EQ(s1.count, 1u);
  EXPECT_EQ(s1.mean, 3.5);
  EXPECT_TRUE(std::isnan(s1.std_dev));
  const SampleStatistics s0 = RunningStatistics{}.summary();
  EXPECT_EQ(s0.count, 0u);
  EXPECT_TRUE(std::isnan(s0.mean));
  EXPECT_TRUE(std::isnan(s0.std_dev));
  EXPECT_TRUE(std::isnan(s0.min));
}

// Tests Welford's accuracy on Knuth's hard case: 1e9 + {4, 7, 13, 16} has
// variance 30 exactly (deviations -6, -3, 3, 6). The textbook
// (sum x² - n mean²)/(n-1) loses everything (rounding of x² ~ 1e18 * 1e-16 =
// 100 against 90); Welford's deltas carry an absolute error of about one ulp
// of 1e9 (1.2e-7), so the variance is within 1e-6 relative.
TEST(SampleStatistics, WelfordKeepsTheSpreadOfValuesWithALargeMean) {
  RunningStatistics r;
  for (double d : {4.0, 7.0, 13.0, 16.0}) r.add(1e9 + d);
  const SampleStatistics s = r.summary();
  EXPECT_DOUBLE_EQ(s.mean, 1e9 + 10);
  EXPECT_NEAR(s.std_dev * s.std_dev, 30.0, 30.0 * 1e-6);
}

// Tests that a figure not formed in a run (NaN) is counted as missing and
// left out, and that an infinite value is refused with its position.
TEST(SampleStatistics, NanIsMissingAndInfinityIsRefused) {
  const std::vector<double> v{1.0, std::numeric_limits<double>::quiet_NaN(), 3.0};
  const SampleStatistics s = sample_statistics(v);
  EXPECT_EQ(s.count, 2u);
  EXPECT_EQ(s.missing, 1u);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.std_dev, std::sqrt(2.0));
  EXPECT_NE(s.brief().find("1 missing"), std::string::npos) << s.brief();

  RunningStatistics r;
  r.add(1.0);
  try {
    r.add(std::numeric_limits<double>::infinity());
    FAIL() << "infinity accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("value 1: expected a finite value or NaN"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(r.count(), 1u);
}

}  // namespace
}  // namespace railval::validation
