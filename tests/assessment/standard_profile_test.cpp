#include "railval/assessment/standard_profile.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "railval/acquisition/input_error.hpp"
#include "test_support.hpp"

namespace railval::assessment {
namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

std::string as_text(const StandardProfile& p) {
  std::ostringstream s;
  s << profile_to_toml(p);
  return s.str();
}

TEST(StandardProfile, BuiltinNamesWithDefaultFirst) {
  const auto names = builtin_profile_names();
  ASSERT_EQ(names.size(), 3u);
  EXPECT_EQ(names[0], "gb5599-1985");
  EXPECT_EQ(names[1], "gb5599-2019");
  EXPECT_EQ(names[2], "en14363");
  for (const auto& n : names) EXPECT_EQ(builtin_profile(n).name, n);
}

TEST(StandardProfile, UnknownNameListsTheKnownOnes) {
  const std::string m = message_of([] { builtin_profile("uic518"); });
  EXPECT_NE(m.find("uic518"), std::string::npos) << m;
  for (const auto& n : builtin_profile_names()) EXPECT_NE(m.find(n), std::string::npos) << m;
}

// Tests the GB/T 5599-1985 table of DOMAIN.md §3.
TEST(StandardProfile, Gb1985LimitsAndProcessing) {
  const StandardProfile p = builtin_profile("gb5599-1985");
  EXPECT_DOUBLE_EQ(*p.derailment.limits.limit, 1.2);
  EXPECT_DOUBLE_EQ(*p.derailment.limits.limit2, 1.0);
  EXPECT_DOUBLE_EQ(*p.load_reduction.limits.limit, 0.65);
  EXPECT_DOUBLE_EQ(*p.load_reduction.limits.limit2, 0.60);
  EXPECT_EQ(p.forces.statistic, Statistic::kPeak);
  EXPECT_DOUBLE_EQ(p.forces.sliding_window_m, 0);
  EXPECT_DOUBLE_EQ(p.forces.lowpass_hz, 50);
  EXPECT_EQ(p.sperling_grades(VehicleClass::kFreight), (std::vector<double>{3.5, 4.0, 4.25}));
  EXPECT_EQ(p.sperling_grades(VehicleClass::kPassenger), (std::vector<double>{2.5, 2.75, 3.0}));
}

// Tests the Prud'homme limit of the seeds: 0.85 (10 + 63.2/3) = 26.407 kN,
// printed as 26.4 kN (tolerance 0.05: the seed rounds to 0.1 kN).
TEST(StandardProfile, PrudhommeLimitIs26_4kNFor63_2kNAxle) {
  const StandardProfile p = builtin_profile("gb5599-1985");
  EXPECT_NEAR(*p.axle_lateral_limit_kN(63.2, VehicleClass::kFreight), 26.4, 0.05);
}

// Tests the EN 14363 table: (Y/Q)2m <= 0.8, (SumY)2m <= alpha (10 + 2 Q0/3)
// with 2 Q0 = Pst (alpha 1.0 passenger), no ΔP limit, percentiles of a 2 m
// sliding mean each 0.5 m, Sperling off, 0.4-10 Hz carbody band-pass.
TEST(StandardProfile, En14363LimitsAndProcessing) {
  const StandardProfile p = builtin_profile("en14363");
  EXPECT_DOUBLE_EQ(*p.derailment.limits.limit, 0.8);
  EXPECT_FALSE(p.load_reduction.limits.limit.has_value());
  EXPECT_NEAR(*p.axle_lateral_limit_kN(160, VehicleClass::kPassenger), 10 + 160.0 / 3, 1e-12);
  EXPECT_NEAR(*p.axle_lateral_limit_kN(160, VehicleClass::kFreight), 0.85 * (10 + 160.0 / 3),
              1e-12);
  EXPECT_EQ(p.forces.statistic, Statistic::kPercentile);
  EXPECT_DOUBLE_EQ(p.forces.sliding_window_m, 2);
  EXPECT_DOUBLE_EQ(p.forces.sliding_step_m, 0.5);
  EXPECT_DOUBLE_EQ(p.forces.percentile_high, 99.85);
  EXPECT_DOUBLE_EQ(p.forces.percentile_low, 0.15);
  EXPECT_GE(p.forces.lowpass_hz, 20);
  EXPECT_FALSE(p.sperling.enabled);
  EXPECT_EQ(p.sperling.acceleration_filter.kind, FilterKind::kBandPass);
  EXPECT_DOUBLE_EQ(p.sperling.acceleration_filter.f_low_hz, 0.4);
  EXPECT_DOUBLE_EQ(p.sperling.acceleration_filter.f_high_hz, 10);
}

TEST(StandardProfile, Gb2019UsesSlidingMeanPercentileAnd5sWindows) {
  const StandardProfile p = builtin_profile("gb5599-2019");
  EXPECT_DOUBLE_EQ(*p.derailment.limits.limit, 0.8);
  EXPECT_EQ(p.forces.statistic, Statistic::kPercentile);
  EXPECT_DOUBLE_EQ(p.forces.sliding_window_m, 2);
  EXPECT_DOUBLE_EQ(p.sperling.window_s, 5);
  EXPECT_NEAR(*p.axle_lateral_limit_kN(150, VehicleClass::kPassenger), 15 + 50, 1e-12);
}

// Tests that an override changes exactly the keys it names.
TEST(StandardProfile, OverrideAppliesAnySubsetOfKeys) {
  StandardProfile p = builtin_profile("gb5599-1985");
  const StandardProfile before = p;
  apply_profile_text(p,
                     "[forces]\nlowpass_hz = 30\n"
                     "[derailment_coefficient]\nlimit = 1\nlimit2 = \"none\"\n"
                     "[sperling]\nwindow = \"rectangular\"\n",
                     "x.toml");
  EXPECT_DOUBLE_EQ(p.forces.lowpass_hz, 30);
  EXPECT_DOUBLE_EQ(*p.derailment.limits.limit, 1.0);
  EXPECT_FALSE(p.derailment.limits.limit2.has_value());
  EXPECT_EQ(p.sperling.window, WindowFunction::kRectangular);
  // Everything else untouched.
  StandardProfile expected = before;
  expected.forces.lowpass_hz = 30;
  expected.derailment.limits = {1.0, std::nullopt};
  expected.sperling.window = WindowFunction::kRectangular;
  EXPECT_EQ(as_text(p), as_text(expected));
}

TEST(StandardProfile, UnknownKeysAreRefusedNamingTheKey) {
  StandardProfile p = builtin_profile("gb5599-1985");
  std::string m =
      message_of([&] { apply_profile_text(p, "[sperling]\nwindow_length = 5\n", "x.toml"); });
  EXPECT_NE(m.find("x.toml"), std::string::npos) << m;
  EXPECT_NE(m.find("sperling.window_length"), std::string::npos) << m;
  m = message_of([&] { apply_profile_text(p, "speed = 3\n", "x.toml"); });
  EXPECT_NE(m.find("'speed'"), std::string::npos) << m;
  m = message_of(
      [&] { apply_profile_text(p, "[sperling.acceleration_filter]\ncorner = 3\n", "x.toml"); });
  EXPECT_NE(m.find("sperling.acceleration_filter.corner"), std::string::npos) << m;
}

TEST(StandardProfile, WrongTypesRangesAndChoicesAreRefused) {
  StandardProfile p = builtin_profile("gb5599-1985");
  const StandardProfile before = p;
  EXPECT_NE(message_of([&] {
              apply_profile_text(p, "[forces]\nlowpass_hz = \"fast\"\n", "x");
            }).find("forces.lowpass_hz"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              apply_profile_text(p, "[sperling]\noverlap = 1.5\n", "x");
            }).find("sperling.overlap"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              apply_profile_text(p, "[sperling]\nwindow = \"kaiser\"\n", "x");
            }).find("rectangular, hann"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              apply_profile_text(p, "[sperling]\ngrades_freight = [4, 3, 5]\n", "x");
            }).find("increasing"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              apply_profile_text(p, "[forces]\nlowpass_hz = 2\n[x\n", "x");
            }).find("row 3"),
            std::string::npos);
  EXPECT_EQ(as_text(p), as_text(before));  // a refused override changes nothing
}

// Tests that profile_to_toml writes every key back in the override schema:
// applying the echo of a profile to a different one reproduces it.
TEST(StandardProfile, EchoRoundTripsThroughOverrides) {
  const StandardProfile en = builtin_profile("en14363");
  StandardProfile p = builtin_profile("gb5599-1985");
  apply_profile_overrides(p, profile_to_toml(en), "echo");
  EXPECT_EQ(as_text(p), as_text(en));
}

TEST(StandardProfile, OverrideFromFile) {
  const auto dir = testing::scratch_dir("profile_file");
  testing::write_file(dir / "p.toml", "[wheel_load_reduction_rate]\nreference = \"static\"\n");
  StandardProfile p = builtin_profile("gb5599-1985");
  apply_profile_file(p, (dir / "p.toml").string());
  EXPECT_EQ(p.load_reduction.reference, LoadReference::kStatic);
}

}  // namespace
}  // namespace railval::assessment
