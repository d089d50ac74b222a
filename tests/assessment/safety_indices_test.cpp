#include "railval/assessment/safety_indices.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace railval::assessment {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Tests Q/P sample by sample, signed (negative = Q away from the track
// centre), and that it is not formed where P is below the lift threshold.
TEST(DerailmentCoefficient, SignedRatioAndNotFormedDuringLift) {
  const std::vector<double> p{50, 50, 1.5, 40, 0};
  const std::vector<double> q{10, -20, 5, 30, 3};
  const auto qp = derailment_coefficient(p, q, 2.0);
  EXPECT_DOUBLE_EQ(qp[0], 0.2);
  EXPECT_DOUBLE_EQ(qp[1], -0.4);
  EXPECT_TRUE(std::isnan(qp[2]));
  EXPECT_DOUBLE_EQ(qp[3], 0.75);
  EXPECT_TRUE(std::isnan(derailment_coefficient(p, q, 0.0)[4]));  // P = 0 never divides
}

// Tests ΔP/P̄ = (P̄ - Pmin)/P̄ = |PL - PR|/(PL + PR), and the static reference
// (P0 - Pmin)/P0, on hand-computed values.
TEST(WheelLoadReductionRate, MeanAndStaticReference) {
  const std::vector<double> pl{60, 40, 50}, pr{40, 60, 50};
  const auto mean = wheel_load_reduction_rate(pl, pr, LoadReference::kMean, 0, 2.0);
  EXPECT_DOUBLE_EQ(mean[0], 0.2);  // P̄ 50, Pmin 40
  EXPECT_DOUBLE_EQ(mean[1], 0.2);
  EXPECT_DOUBLE_EQ(mean[2], 0.0);
  const auto stat = wheel_load_reduction_rate(pl, pr, LoadReference::kStatic, 31.6, 2.0);
  EXPECT_DOUBLE_EQ(stat[0], (31.6 - 40) / 31.6);  // negative: above static load
  const std::vector<double> zero{0}, also_zero{0};
  EXPECT_TRUE(
      std::isnan(wheel_load_reduction_rate(zero, also_zero, LoadReference::kMean, 0, 0.0)[0]));
}

// Tests that a lifted wheelset (P̄ below the lift threshold: only bridge noise
// of ±0.7 kN) forms no ΔP/P̄, for either reference, while a loaded one does.
TEST(WheelLoadReductionRate, NotFormedForALiftedWheelset) {
  const std::vector<double> pl{0.6, 30.0}, pr{-0.4, 20.0};
  for (const auto reference : {LoadReference::kMean, LoadReference::kStatic}) {
    const auto rate = wheel_load_reduction_rate(pl, pr, reference, 31.6, 2.0);
    EXPECT_TRUE(std::isnan(rate[0]));
    EXPECT_FALSE(std::isnan(rate[1]));
  }
}

// Tests H = QL - QR in the track frame: with end 1 leading vehicle L is track
// left; with running_direction -1 vehicle L is track right, so H changes sign.
TEST(AxleLateralForce, SignFollowsRunningDirection) {
  const std::vector<double> ql{10, -4}, qr{-5, 6};
  const auto forward = axle_lateral_force(ql, qr, +1);
  const auto backward = axle_lateral_force(ql, qr, -1);
  EXPECT_DOUBLE_EQ(forward[0], 15);  // net force on the track to the left
  EXPECT_DOUBLE_EQ(forward[1], -10);
  EXPECT_DOUBLE_EQ(backward[0], -15);
  EXPECT_DOUBLE_EQ(backward[1], 10);
  EXPECT_THROW(axle_lateral_force(ql, qr, 0), std::invalid_argument);
}

// Tests the peak statistic: largest value (one-sided), largest magnitude
// (two-sided), first occurrence, NaN skipped.
TEST(GoverningValue, PeakOneAndTwoSided) {
  const std::vector<double> s{0.1, kNaN, -0.9, 0.7, 0.7, 0.2};
  const auto one = governing_value(s, Statistic::kPeak, false, 99.85, 0.15);
  EXPECT_DOUBLE_EQ(one->value, 0.7);
  EXPECT_EQ(one->index, 3u);
  const auto two = governing_value(s, Statistic::kPeak, true, 99.85, 0.15);
  EXPECT_DOUBLE_EQ(two->value, 0.9);
  EXPECT_EQ(two->index, 2u);
  EXPECT_FALSE(governing_value(std::vector<double>{kNaN}, Statistic::kPeak, false, 99, 1));
}

// Tests the percentile statistic: on 1..1000 the 99.85 % level is 998.5015
// (percentile_test), first reached at index 998 (value 999); two-sided, a
// deeper negative tail governs by magnitude.
TEST(GoverningValue, PercentileLocatedAtFirstSampleBeyond) {
  std::vector<double> s(1000);
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = static_cast<double>(i) + 1;
  const auto g = governing_value(s, Statistic::kPercentile, false, 99.85, 0.15);
  EXPECT_NEAR(g->value, 998.5015, 1e-9);
  EXPECT_EQ(g->index, 998u);
  for (double& v : s) v = -2 * v;  // now the low tail is the large one
  const auto h = governing_value(s, Statistic::kPercentile, true, 99.85, 0.15);
  EXPECT_NEAR(h->value, 2 * 998.5015, 1e-9);
  EXPECT_EQ(h->index, 998u);  // first sample <= -1997.003
}

}  // namespace
}  // namespace railval::assessment
