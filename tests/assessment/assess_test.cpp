#include "railval/assessment/assess.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <utility>

#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/record_io.hpp"
#include "railval/assessment/filters.hpp"
#include "railval/assessment/safety_indices.hpp"
#include "railval/assessment/sliding_window.hpp"
#include "railval/assessment/sperling.hpp"
#include "test_support.hpp"

namespace railval::assessment {
namespace {

using acquisition::Record;
using testing::add_signal;
using testing::bump;
using testing::make_record;

constexpr double kFs = 500;      // [Hz]
constexpr double kSpeed = 19.7;  // [m/s]
constexpr double kD0 = 100.013;  // [m]

const IndexRow& row(const AssessmentResult& r, const std::string& item, const std::string& index,
                    const std::string& section = "") {
  for (const IndexRow& x : r.rows) {
    if (x.item == item && x.index == index && x.section == section) return x;
  }
  throw std::runtime_error("no row " + item + " " + index + " " + section);
}

AssessOptions options(const std::string& standard = "gb5599-1985") {
  AssessOptions o;
  o.standard = standard;
  o.static_axle_load_kN = 63.2;
  return o;
}

// One wheelset with known extremes (kN): W1.L Q/P peaks at 40/50 = 0.8 at
// t = 1.5 s; W1.R Q/P 0.2; ΔP/P̄ peaks at 20/50 = 0.4 at t = 2.5 s; H = QL - QR
// peaks at 30 kN at t = 1.5 s. Bumps have sigma = 0.1 s (spectrum below 5 Hz),
// so the 50 Hz low-pass changes the peaks by < 1e-9 relative.
Record wheelset_record(bool with_distance) {
  Record r = make_record(kFs, 4.0, with_distance, kSpeed, kD0);
  add_signal(r, "W1.L.P_kN", "kN", [](double t) { return 50 + 20 * bump(t, 2.5, 0.1); });
  add_signal(r, "W1.R.P_kN", "kN", [](double t) { return 50 - 20 * bump(t, 2.5, 0.1); });
  add_signal(r, "W1.L.Q_kN", "kN", [](double t) { return 40 * bump(t, 1.5, 0.1); });
  add_signal(r, "W1.R.Q_kN", "kN", [](double t) { return 10 * bump(t, 1.5, 0.1); });
  return r;
}

// Tests Q/P, ΔP/P̄ and H on constructed signals: values, verdicts, limits and
// the location (time, distance, speed) of each governing sample.
// Tolerances: values 1e-6 relative (filter effect < 1e-9 plus the sample
// grid, which contains the exact peak times); locations exact to rounding.
TEST(AssessRecord, ForceIndicesOnConstructedSignalsWithLocations) {
  const AssessmentResult r = assess_record(wheelset_record(true), options(), {}, "mem");
  const IndexRow& qp = row(r, "W1.L", "derailment_coefficient");
  // At t = 1.5: Q 40, P = 50 + 20 bump(1.5; 2.5) = 50 + 20 e^-50.
  EXPECT_NEAR(qp.value, 40 / (50 + 20 * std::exp(-50.0)), 1e-6);
  EXPECT_NEAR(*qp.time_s, 1.5, 1e-9);
  EXPECT_NEAR(*qp.distance_m, kD0 + kSpeed * 1.5, 1e-9);
  EXPECT_NEAR(*qp.speed_kmh, 3.6 * kSpeed, 1e-9);
  EXPECT_DOUBLE_EQ(*qp.limit, 1.2);
  EXPECT_DOUBLE_EQ(*qp.limit2, 1.0);
  EXPECT_EQ(qp.verdict, "pass");
  EXPECT_EQ(qp.unit, "-");
  EXPECT_NEAR(row(r, "W1.R", "derailment_coefficient").value, 0.2, 1e-6);
  const IndexRow& dp = row(r, "W1", "wheel_load_reduction_rate");
  EXPECT_NEAR(dp.value, 0.4, 1e-6);
  EXPECT_NEAR(*dp.time_s, 2.5, 1e-9);
  EXPECT_EQ(dp.verdict, "pass");
  const IndexRow& h = row(r, "W1", "axle_lateral_force");
  EXPECT_NEAR(h.value, 30, 1e-5);
  EXPECT_NEAR(*h.time_s, 1.5, 1e-9);
  EXPECT_NEAR(*h.limit, 0.85 * (10 + 63.2 / 3), 1e-12);
  EXPECT_EQ(h.verdict, "fail");  // 30 kN > 26.4 kN
  EXPECT_EQ(h.unit, "kN");
  EXPECT_FALSE(r.all_pass());
}

// Tests that a record without distance/speed still assesses under
// gb5599-1985 and leaves distance_m and speed_kmh empty.
TEST(AssessRecord, WithoutDistanceLeavesLocationFieldsEmpty) {
  const AssessmentResult r = assess_record(wheelset_record(false), options(), {}, "mem");
  const IndexRow& qp = row(r, "W1.L", "derailment_coefficient");
  EXPECT_NEAR(*qp.time_s, 1.5, 1e-9);
  EXPECT_FALSE(qp.distance_m.has_value());
  EXPECT_FALSE(qp.speed_kmh.has_value());
}

// Tests signs with running_direction -1: vehicle L is track right, so the
// track-frame H changes sign (|H| governs: same value and place), while each
// wheel's Q/P (Q toward the track centre) is unchanged.
TEST(AssessRecord, RunningDirectionMinusOneKeepsQpAndMagnitudeOfH) {
  Record rec = wheelset_record(true);
  rec.header.running_direction = -1;
  const AssessmentResult r = assess_record(rec, options(), {}, "mem");
  EXPECT_EQ(r.running_direction, -1);
  EXPECT_NEAR(row(r, "W1.L", "derailment_coefficient").value, 0.8, 1e-6);
  EXPECT_NEAR(row(r, "W1", "axle_lateral_force").value, 30, 1e-5);
  // The signed track-frame series is checked in safety_indices_test.
}

// Tests wheel lift: where P < threshold Q/P is not formed (Q/P stays at
// Q = 0.2 P elsewhere) and a wheel_lift row reports the lifted time. P dips
// as 50 (1 - bump(t; 3, 0.05)) < 2 kN for |t - 3| < 0.05 sqrt(2 ln(1/0.96))
// = 0.01428 s, i.e. 0.02857 s; tolerance 2 samples (4 ms) for the sample grid.
TEST(AssessRecord, WheelLiftIsReportedAndQpNotFormed) {
  Record r = make_record(kFs, 4.0, true, kSpeed, kD0);
  auto p = [](double t) { return 50 * (1 - bump(t, 3.0, 0.05)); };
  add_signal(r, "W2.L.P_kN", "kN", p);
  add_signal(r, "W2.L.Q_kN", "kN", [&](double t) { return 0.2 * p(t); });
  add_signal(r, "W2.R.P_kN", "kN", [](double) { return 50; });
  add_signal(r, "W2.R.Q_kN", "kN", [](double) { return 5; });
  AssessOptions o = options();
  const auto dir = testing::scratch_dir("lift");
  testing::write_file(dir / "p.toml", "[forces]\nlowpass_hz = 0\n");  // exact dip shape
  o.profile_file = dir / "p.toml";
  const AssessmentResult res = assess_record(r, o, {}, "mem");
  EXPECT_NEAR(row(res, "W2.L", "derailment_coefficient").value, 0.2, 1e-12);
  const IndexRow& lift = row(res, "W2.L", "wheel_lift");
  EXPECT_NEAR(lift.value, 0.02857, 0.004);
  EXPECT_NEAR(*lift.time_s, 3 - 0.01428, 0.004);
  EXPECT_EQ(lift.unit, "s");
  EXPECT_EQ(lift.verdict, "n/a");
  for (const IndexRow& x : res.rows) EXPECT_FALSE(x.item == "W2.R" && x.index == "wheel_lift");
}

// Tests per-section results: the Q/P bump at distance kD0 + 29.55 m falls in
// S1, so S1 carries 0.8 and S2 only the base level (W1.L Q is 0 there: Q/P ~ 0).
TEST(AssessRecord, SectionsSplitResults) {
  const std::vector<Section> sections{
      {kD0, kD0 + 40, SectionKind::kStraight, std::nullopt, "S1_straight"},
      {kD0 + 40, kD0 + 100, SectionKind::kCurve, 600.0, "S2_curve_R600"}};
  const AssessmentResult r = assess_record(wheelset_record(true), options(), sections, "mem");
  EXPECT_NEAR(row(r, "W1.L", "derailment_coefficient", "S1_straight").value, 0.8, 1e-6);
  const IndexRow& s2 = row(r, "W1.L", "derailment_coefficient", "S2_curve_R600");
  EXPECT_LT(s2.value, 1e-3);
  EXPECT_GE(*s2.distance_m, kD0 + 40);
  // ΔP bump at kD0 + 49.25 m lies in S2.
  EXPECT_NEAR(row(r, "W1", "wheel_load_reduction_rate", "S2_curve_R600").value, 0.4, 1e-6);
  // One row per item, index and section: 2 wheels + 2 wheelset indices, x 2.
  EXPECT_EQ(r.rows.size(), 8u);
}

// Tests the EN 14363 statistic: Q/P rising linearly with distance, Q/P =
// 0.1 + 0.005 (d - d0); its 2 m sliding means at centres d0 + 1 + 0.5 k
// (k = 0..K) equal the centre values to within half a sample spacing times
// the slope (0.005 * 0.0394 / 2 = 1e-4); the 99.85 % percentile of the K+1
// means is at h = 0.9985 K. Tolerance 2e-4 (the spacing bound, doubled).
TEST(AssessRecord, En14363PercentileOfTwoMetreSlidingMean) {
  Record r = make_record(kFs, 4.0, true, kSpeed, kD0);
  add_signal(r, "W1.L.P_kN", "kN", [](double) { return 50; });
  add_signal(r, "W1.R.P_kN", "kN", [](double) { return 50; });
  add_signal(r, "W1.L.Q_kN", "kN", [](double t) { return 50 * (0.1 + 0.005 * kSpeed * t); });
  add_signal(r, "W1.R.Q_kN", "kN", [](double) { return 5; });
  const AssessmentResult res = assess_record(r, options("en14363"), {}, "mem");
  const double length = kSpeed * 4.0;
  const double windows = std::floor((length - 2) / 0.5);  // K
  const double centre = 1 + 0.5 * (0.9985 * windows);     // [m after d0]
  const IndexRow& qp = row(res, "W1.L", "derailment_coefficient");
  EXPECT_NEAR(qp.value, 0.1 + 0.005 * centre, 2e-4);
  EXPECT_EQ(qp.verdict, "pass");
  EXPECT_DOUBLE_EQ(*qp.limit, 0.8);
  // Located at the first window mean at or beyond it: the last window (K).
  EXPECT_NEAR(*qp.distance_m, kD0 + 1 + 0.5 * windows, 0.04);
  const IndexRow& dp = row(res, "W1", "wheel_load_reduction_rate");
  EXPECT_EQ(dp.verdict, "n/a");
  EXPECT_FALSE(dp.limit.has_value());
  EXPECT_NEAR(dp.value, 0, 1e-9);
  for (const IndexRow& x : res.rows) EXPECT_EQ(x.index.rfind("sperling", 0), std::string::npos);
}

// Tests Sperling through assess_record (gb5599-2019: 5 s windows, Hann,
// coherent gain): two 5 s windows of a bin-centred 2 Hz lateral sine read
// the three-line Hann sum (sperling_test), located at the window centres,
// graded with the freight or passenger table.
TEST(AssessRecord, SperlingPerCarbodyLocationWithGrades) {
  Record r = make_record(200, 10.0 - 1.0 / 200, false);
  add_signal(r, "CB1.acc_y", "m/s^2",
             [](double t) { return 0.5 * std::sin(2 * std::numbers::pi * 2 * t); });
  add_signal(r, "CB1.acc_z", "m/s^2", [](double t) {
    return 0.5 * (1 + 2 * (t > 5)) * std::sin(2 * std::numbers::pi * 2 * t);
  });
  AssessOptions o = options("gb5599-2019");
  const AssessmentResult freight = assess_record(r, o, {}, "mem");
  ASSERT_EQ(freight.rows.size(), 2u);  // no force channels: Sperling only
  const IndexRow& lat = row(freight, "CB1", "sperling_lateral");
  const double closed = sperling_of_sine(0.5, 2, SperlingDirection::kLateral);
  EXPECT_NEAR(lat.value / closed, 1.0226, 0.002);  // Hann + CG reads 2.26 % high
  EXPECT_NEAR(*lat.time_s, 2.5, 1e-9);             // first of two equal windows
  EXPECT_EQ(lat.verdict, "excellent");             // ~3.1 < 3.5
  EXPECT_DOUBLE_EQ(*lat.limit, 4.25);
  EXPECT_NEAR(*row(freight, "CB1", "sperling_vertical").time_s, 7.5, 1e-9);  // louder half
  o.vehicle_class = VehicleClass::kPassenger;
  EXPECT_EQ(row(assess_record(r, o, {}, "mem"), "CB1", "sperling_lateral").verdict,
            "fail");  // > 3.0
}

// Tests that an override file changes the verdict (limit 0.5 < Q/P 0.8).
TEST(AssessRecord, ProfileFileOverridesLimits) {
  const auto dir = testing::scratch_dir("override");
  testing::write_file(dir / "p.toml", "[derailment_coefficient]\nlimit = 0.5\n");
  AssessOptions o = options();
  o.profile_file = dir / "p.toml";
  const AssessmentResult r = assess_record(wheelset_record(true), o, {}, "mem");
  EXPECT_EQ(row(r, "W1.L", "derailment_coefficient").verdict, "fail");
  EXPECT_DOUBLE_EQ(*r.profile.derailment.limits.limit, 0.5);
  testing::write_file(dir / "bad.toml", "[derailment_coefficient]\nlimits = 0.5\n");
  o.profile_file = dir / "bad.toml";
  EXPECT_THROW(assess_record(wheelset_record(true), o, {}, "mem"), InputError);
}

// Tests the file path: the record through acquisition's CSV writer/reader
// and a sections CSV give the same rows as assess_record on the record.
TEST(AssessFile, ReadsRecordAndSectionsFiles) {
  const auto dir = testing::scratch_dir("assess_file");
  const Record rec = wheelset_record(true);
  acquisition::write_record(dir / "forces.csv", rec);
  testing::write_file(
      dir / "sections.csv",
      "start_m,end_m,kind,radius_m\n100.013,140.013,straight,\n140.013,200,curve,600\n");
  AssessOptions o = options();
  o.sections = dir / "sections.csv";
  const AssessmentResult r = assess_file(dir / "forces.csv", o);
  ASSERT_EQ(r.rows.size(), 8u);
  EXPECT_NEAR(row(r, "W1.L", "derailment_coefficient", "S1_straight").value, 0.8, 1e-6);
  EXPECT_EQ(r.sections[1].label, "S2_curve_R600");
  // HDF5 gives the same governing values (both formats round-trip doubles exactly).
  acquisition::write_record(dir / "forces.h5", rec);
  const AssessmentResult h5 = assess_file(dir / "forces.h5", o);
  ASSERT_EQ(h5.rows.size(), r.rows.size());
  for (std::size_t k = 0; k < r.rows.size(); ++k) EXPECT_EQ(h5.rows[k].value, r.rows[k].value);
  testing::write_file(dir / "bad_sections.csv", "start_m,end_m,kind,radius_m\n0,10,curve,\n");
  o.sections = dir / "bad_sections.csv";
  EXPECT_THROW(assess_file(dir / "forces.csv", o), InputError);
}

// Tests the gb5599-1985 governing Q/P when a wheel never pushes toward the
// track centre: the largest signed Q/P, i.e. negative (-10/50 = -0.2), not 0
// and not the largest magnitude; W1.R (Q/P -0.8 throughout) reports -0.8.
// Constant signals pass the zero-phase low-pass unchanged to rounding, hence 1e-9.
TEST(AssessRecord, AllNegativeQpReportsLargestSignedValue) {
  Record r = make_record(kFs, 2.0, true, kSpeed, kD0);
  add_signal(r, "W1.L.P_kN", "kN", [](double) { return 50; });
  add_signal(r, "W1.R.P_kN", "kN", [](double) { return 50; });
  // W1.L: Q/P from -0.2 (t < 1 s) to -0.6 (t >= 1 s): the largest signed value is -0.2.
  add_signal(r, "W1.L.Q_kN", "kN", [](double t) { return t < 1 ? -10.0 : -30.0; });
  add_signal(r, "W1.R.Q_kN", "kN", [](double) { return -40; });
  AssessOptions o = options();
  const auto dir = testing::scratch_dir("negative_qp");
  testing::write_file(dir / "p.toml", "[forces]\nlowpass_hz = 0\n");  // exact step
  o.profile_file = dir / "p.toml";
  const AssessmentResult res = assess_record(r, o, {}, "mem");
  const IndexRow& left = row(res, "W1.L", "derailment_coefficient");
  EXPECT_NEAR(left.value, -0.2, 1e-12);
  EXPECT_NEAR(*left.time_s, 0, 1e-12);  // first occurrence
  EXPECT_EQ(left.verdict, "pass");
  EXPECT_NEAR(row(res, "W1.R", "derailment_coefficient").value, -0.8, 1e-12);
}

// ---- streaming ---------------------------------------------------------------

// A record long enough to cross the sample-rate span (10 000 samples) and
// many blocks: 2 wheelsets with noisy forces (Q/P, ΔP/P̄, H all vary), a
// brief wheel lift, and two carbody accelerations. fs 500 Hz, 40 s.
Record streaming_record() {
  Record r = make_record(kFs, 40.0, true, kSpeed, kD0);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0, 1);
  auto noisy = [&](double level, double amplitude) {
    return [&rng, &noise, level, amplitude](double t) {
      return level + amplitude * (std::sin(0.7 * t) + 0.3 * noise(rng));
    };
  };
  add_signal(r, "W1.L.P_kN", "kN", [&](double t) {
    return (50 + 5 * std::sin(1.3 * t) + noise(rng)) * (1 - bump(t, 21.0, 0.05));
  });
  add_signal(r, "W1.R.P_kN", "kN", noisy(50, 5));
  add_signal(r, "W1.L.Q_kN", "kN", noisy(10, 8));
  add_signal(r, "W1.R.Q_kN", "kN", noisy(5, 8));
  add_signal(r, "W2.L.P_kN", "kN", noisy(48, 6));
  add_signal(r, "W2.R.P_kN", "kN", noisy(52, 6));
  add_signal(r, "W2.L.Q_kN", "kN", noisy(-4, 6));
  add_signal(r, "W2.R.Q_kN", "kN", noisy(7, 6));
  add_signal(r, "CB1.acc_y", "m/s^2", [&](double t) {
    return 0.3 * std::sin(2 * std::numbers::pi * 1.7 * t) * (1 + t / 40) + 0.05 * noise(rng);
  });
  add_signal(r, "CB1.acc_z", "m/s^2", [&](double t) {
    return 0.4 * std::sin(2 * std::numbers::pi * 3.1 * t) + 0.05 * noise(rng);
  });
  return r;
}

std::vector<Section> streaming_sections() {
  return {{kD0, kD0 + 300, SectionKind::kStraight, std::nullopt, "S1_straight"},
          {kD0 + 300, kD0 + 500, SectionKind::kTransition, std::nullopt, "S2_transition"},
          {kD0 + 500, kD0 + 900, SectionKind::kCurve, 600.0, "S3_curve_R600"}};
}

void expect_same_rows(const AssessmentResult& a, const AssessmentResult& b, double rel) {
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    const IndexRow& x = a.rows[k];
    const IndexRow& y = b.rows[k];
    const std::string what = x.item + " " + x.index + " " + x.section;
    EXPECT_EQ(x.item, y.item);
    EXPECT_EQ(x.index, y.index);
    EXPECT_EQ(x.section, y.section);
    EXPECT_EQ(x.verdict, y.verdict) << what;
    EXPECT_EQ(x.limit, y.limit) << what;
    EXPECT_EQ(x.limit2, y.limit2) << what;
    if (rel == 0) {
      EXPECT_EQ(x.value, y.value) << what;
    } else {
      EXPECT_NEAR(x.value, y.value, rel * std::abs(y.value)) << what;
    }
    EXPECT_EQ(x.time_s, y.time_s) << what;
    EXPECT_EQ(x.distance_m, y.distance_m) << what;
    EXPECT_EQ(x.speed_kmh, y.speed_kmh) << what;
  }
}

// Tests that assess_file, streaming a CSV (and an HDF5 file) written from a
// record in blocks of 257 rows, gives rows identical in every field to
// assess_record on that record with the same block size, for a peak profile
// (gb5599-1985 with 5 s Sperling windows) and a percentile profile with
// sliding means and a band-pass acceleration filter (en14363 plus Sperling).
// Both files round-trip doubles exactly and both paths run the same engine,
// so equality is exact.
TEST(AssessFile, StreamingEqualsInMemoryAssessment) {
  const auto dir = testing::scratch_dir("streaming_equal");
  const Record rec = streaming_record();
  acquisition::write_record(dir / "forces.csv", rec);
  acquisition::write_record(dir / "forces.h5", rec);
  testing::write_file(dir / "sections.csv",
                      "start_m,end_m,kind,radius_m\n100.013,400.013,straight,\n"
                      "400.013,600.013,transition,\n600.013,1000.013,curve,600\n");
  testing::write_file(dir / "gb.toml", "[sperling]\nwindow_s = 5.0\noverlap = 0.5\n");
  testing::write_file(dir / "en.toml",
                      "[sperling]\nenabled = true\nwindow_s = 6.0\noverlap = 0.25\n"
                      "grades_freight = [3.5, 4.0, 4.25]\n");
  for (const auto& [standard, profile] :
       {std::pair{"gb5599-1985", "gb.toml"}, std::pair{"en14363", "en.toml"}}) {
    AssessOptions o = options(standard);
    o.profile_file = dir / profile;
    o.block_rows = 257;
    const AssessmentResult in_memory = assess_record(rec, o, streaming_sections(), "mem");
    o.sections = dir / "sections.csv";
    for (const char* file : {"forces.csv", "forces.h5"}) {
      SCOPED_TRACE(std::string(standard) + " " + file);
      const AssessmentResult streamed = assess_file(dir / file, o);
      EXPECT_EQ(streamed.samples, rec.rows());
      EXPECT_EQ(streamed.sample_rate_hz, in_memory.sample_rate_hz);
      expect_same_rows(streamed, in_memory, 0);
    }
    bool lift = false;
    for (const IndexRow& x : in_memory.rows) lift = lift || x.index == "wheel_lift";
    EXPECT_TRUE(lift);  // W1.L's P dips to 0 at t = 21 s: the lift path is exercised too
  }
}

// Short Q/P impulses under gb5599-1985 (impulse_max_s 0.05 s, c 0.04): a
// 30 s record at 500 Hz, P = 50 kN, unfiltered (lowpass_hz = 0) so each
// impulse is exactly n samples long, t = n / 500 s. W1.L: 10 samples (0.02 s)
// of Q/P 1.5 <= c/t = 2.0; W1.R: 10 samples of 2.5 > 2.0; W2.L: 50 samples
// (0.1 s >= 0.05 s) of 1.3; W2.R: 0.2 everywhere. The impulses start at
// samples 11045 and 12070, i.e. after the first 10 000 rows (which the engine
// buffers before it knows the sample rate) and across the 257-row block
// boundaries at 11051 and 12079.
Record impulse_record() {
  Record r = make_record(kFs, 30.0, true, kSpeed, kD0);
  auto level = [](double t, std::size_t first, std::size_t n, double qp) {
    const auto i = static_cast<std::size_t>(std::llround(t * kFs));
    return 50 * (i >= first && i < first + n ? qp : 0.2);
  };
  add_signal(r, "W1.L.P_kN", "kN", [](double) { return 50; });
  add_signal(r, "W1.R.P_kN", "kN", [](double) { return 50; });
  add_signal(r, "W1.L.Q_kN", "kN", [&](double t) { return level(t, 11045, 10, 1.5); });
  add_signal(r, "W1.R.Q_kN", "kN", [&](double t) { return level(t, 11045, 10, 2.5); });
  add_signal(r, "W2.L.P_kN", "kN", [](double) { return 50; });
  add_signal(r, "W2.R.P_kN", "kN", [](double) { return 50; });
  add_signal(r, "W2.L.Q_kN", "kN", [&](double t) { return level(t, 12070, 50, 1.3); });
  add_signal(r, "W2.R.Q_kN", "kN", [](double) { return 10; });
  return r;
}

AssessmentResult assess_impulses(std::size_t block_rows) {
  const auto dir = testing::scratch_dir("impulse");
  testing::write_file(dir / "p.toml", "[forces]\nlowpass_hz = 0\n");  // exact impulse shapes
  AssessOptions o = options();
  o.profile_file = dir / "p.toml";
  o.block_rows = block_rows;
  return assess_record(impulse_record(), o, {}, "mem");
}

// Tests the verdicts of the short-impulse rule and the derailment_impulse
// row. The governing value stays the largest Q/P; only the verdict changes.
// Values are exact ratios of exactly representable loads (50 * 1.5 / 50):
// tolerance 1e-12; durations are sample counts / 500 Hz: 1e-12.
TEST(AssessRecord, ShortQpImpulsesAreJudgedAgainstCOverT) {
  const AssessmentResult r = assess_impulses(257);
  const IndexRow& pass = row(r, "W1.L", "derailment_coefficient");
  EXPECT_NEAR(pass.value, 1.5, 1e-12);
  EXPECT_NEAR(*pass.time_s, 11045 / kFs, 1e-9);  // first sample of the impulse
  EXPECT_EQ(pass.verdict, "pass");               // 0.02 s < 0.05 s and 1.5 <= 0.04 / 0.02 = 2.0
  const IndexRow& pass_t = row(r, "W1.L", "derailment_impulse");
  EXPECT_NEAR(pass_t.value, 0.02, 1e-12);
  EXPECT_EQ(pass_t.unit, "s");
  EXPECT_NEAR(*pass_t.limit, 0.05, 1e-15);
  EXPECT_NEAR(*pass_t.limit2, 2.0, 1e-12);  // c / t
  EXPECT_EQ(pass_t.verdict, "n/a");
  EXPECT_EQ(pass_t.time_s, pass.time_s);

  const IndexRow& spike = row(r, "W1.R", "derailment_coefficient");
  EXPECT_NEAR(spike.value, 2.5, 1e-12);
  EXPECT_EQ(spike.verdict, "fail");  // 2.5 > c/t = 2.0
  EXPECT_NEAR(row(r, "W1.R", "derailment_impulse").value, 0.02, 1e-12);

  const IndexRow& plateau = row(r, "W2.L", "derailment_coefficient");
  EXPECT_NEAR(plateau.value, 1.3, 1e-12);
  EXPECT_EQ(plateau.verdict, "fail");  // 0.1 s is not shorter than 0.05 s
  EXPECT_NEAR(row(r, "W2.L", "derailment_impulse").value, 0.1, 1e-12);

  // No exceedance: no derailment_impulse row.
  EXPECT_EQ(row(r, "W2.R", "derailment_coefficient").verdict, "pass");
  EXPECT_THROW(row(r, "W2.R", "derailment_impulse"), std::runtime_error);

  // Without the rule (impulse_max_s = "none") the short impulse fails as before.
  const auto dir = testing::scratch_dir("impulse_off");
  testing::write_file(dir / "p.toml",
                      "[forces]\nlowpass_hz = 0\n[derailment_coefficient]\n"
                      "impulse_max_s = \"none\"\nimpulse_c = 0\n");
  AssessOptions o = options();
  o.profile_file = dir / "p.toml";
  const AssessmentResult off = assess_record(impulse_record(), o, {}, "mem");
  EXPECT_EQ(row(off, "W1.L", "derailment_coefficient").verdict, "fail");
  EXPECT_THROW(row(off, "W1.L", "derailment_impulse"), std::runtime_error);
}

// Tests that a passing short impulse does not excuse a longer exceedance of
// the same wheel: W1.L has 0.02 s of Q/P 1.5 (passes as an impulse) and later
// 0.1 s of 1.25 (fails). The governing value is the impulse's 1.5 and the
// derailment_impulse row reports its 0.02 s, but the verdict is fail.
// Tolerances as above (exact ratios, sample counts).
TEST(AssessRecord, ShortImpulseDoesNotExcuseALongerExceedance) {
  Record r = make_record(kFs, 30.0, true, kSpeed, kD0);
  add_signal(r, "W1.L.P_kN", "kN", [](double) { return 50; });
  add_signal(r, "W1.R.P_kN", "kN", [](double) { return 50; });
  add_signal(r, "W1.L.Q_kN", "kN", [](double t) {
    const auto i = static_cast<std::size_t>(std::llround(t * kFs));
    if (i >= 11045 && i < 11055) return 50 * 1.5;
    if (i >= 13000 && i < 13050) return 50 * 1.25;
    return 10.0;
  });
  add_signal(r, "W1.R.Q_kN", "kN", [](double) { return 10; });
  const auto dir = testing::scratch_dir("impulse_mixed");
  testing::write_file(dir / "p.toml", "[forces]\nlowpass_hz = 0\n");
  AssessOptions o = options();
  o.profile_file = dir / "p.toml";
  o.block_rows = 257;
  const AssessmentResult res = assess_record(r, o, {}, "mem");
  const IndexRow& qp = row(res, "W1.L", "derailment_coefficient");
  EXPECT_NEAR(qp.value, 1.5, 1e-12);
  EXPECT_NEAR(*qp.time_s, 11045 / kFs, 1e-9);
  EXPECT_EQ(qp.verdict, "fail");
  EXPECT_NEAR(row(res, "W1.L", "derailment_impulse").value, 0.02, 1e-12);
}

// Tests that exceedances spanning block boundaries are tracked across blocks:
// every field of every row is identical (exact) for 257-row and 100000-row
// blocks (the whole record in one block).
TEST(AssessRecord, ShortQpImpulsesDoNotDependOnBlockSize) {
  expect_same_rows(assess_impulses(257), assess_impulses(100000), 0);
}

// Tests that the block size changes nothing but rounding: blocks of 257,
// 1000 and 8192 rows (whole record at once: 20 001 rows > 8192) give the
// same rows; values within 1e-12 relative (the filters' backward passes
// start at different places, an effect decayed below 1e-20), locations
// identical.
TEST(AssessRecord, BlockSizeDoesNotChangeResults) {
  const Record rec = streaming_record();
  AssessOptions o = options("gb5599-2019");
  const AssessmentResult reference = assess_record(rec, o, streaming_sections(), "mem");
  for (const std::size_t rows : {std::size_t{257}, std::size_t{1000}, std::size_t{100000}}) {
    o.block_rows = rows;
    SCOPED_TRACE(rows);
    expect_same_rows(assess_record(rec, o, streaming_sections(), "mem"), reference, 1e-12);
  }
}

// Tests the streaming engine against the whole-record computation built from
// the public building blocks (filtfilt over the whole record, Q/P, the 2 m
// sliding mean, the percentile): the en14363 Q/P per section of W1.L agrees
// within 1e-9 relative (whole-record vs block-wise filtfilt, see
// StreamingFiltfilt) and is located at the same sample.
TEST(AssessRecord, StreamingEqualsWholeRecordComputation) {
  const Record rec = streaming_record();
  AssessOptions o = options("en14363");
  o.block_rows = 333;
  const AssessmentResult res = assess_record(rec, o, streaming_sections(), "mem");
  const StandardProfile p = builtin_profile("en14363");
  const SosFilter lp = butterworth_lowpass(p.forces.filter_order, p.forces.lowpass_hz, kFs);
  const auto qp =
      derailment_coefficient(filtfilt(lp, rec.column("W1.L.P_kN")),
                             filtfilt(lp, rec.column("W1.L.Q_kN")), p.forces.lift_threshold_kN);
  const SlidingMean sm = sliding_mean_by_distance(
      rec.column("distance_m"), qp, p.forces.sliding_window_m, p.forces.sliding_step_m);
  for (const Section& section : streaming_sections()) {
    std::vector<double> values;
    std::vector<std::size_t> where;
    for (std::size_t k = 0; k < sm.value.size(); ++k) {
      if (!section.contains(sm.centre_m[k])) continue;
      values.push_back(sm.value[k]);
      where.push_back(sm.sample[k]);
    }
    const auto g = governing_value(values, Statistic::kPercentile, false, p.forces.percentile_high,
                                   p.forces.percentile_low);
    ASSERT_TRUE(g.has_value());
    const IndexRow& r = row(res, "W1.L", "derailment_coefficient", section.label);
    EXPECT_NEAR(r.value, g->value, 1e-9 * std::abs(g->value)) << section.label;
    EXPECT_EQ(*r.time_s, rec.column("time_s")[where[g->index]]) << section.label;
  }
}

// ---- bad input -------------------------------------------------------------

void expect_input_error(const Record& rec, const AssessOptions& o, const std::vector<Section>& s,
                        const std::vector<std::string>& fragments) {
  try {
    assess_record(rec, o, s, "forces.csv");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    for (const auto& f : fragments)
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
}

TEST(AssessRecordBadInput, PWithoutQ) {
  Record r = make_record(kFs, 1.0, true);
  add_signal(r, "W1.L.P_kN", "kN", [](double) { return 50; });
  add_signal(r, "W1.R.P_kN", "kN", [](double) { return 50; });
  add_signal(r, "W1.R.Q_kN", "kN", [](double) { return 5; });
  expect_input_error(r, options(), {}, {"forces.csv", "W1.L.P_kN", "W1.L.Q_kN"});
}

TEST(AssessRecordBadInput, WheelsetWithOneWheel) {
  Record r = make_record(kFs, 1.0, true);
  add_signal(r, "W1.L.P_kN", "kN", [](double) { return 50; });
  add_signal(r, "W1.L.Q_kN", "kN", [](double) { return 5; });
  expect_input_error(r, options(), {}, {"W1.R", "both wheels"});
}

TEST(AssessRecordBadInput, NoForceOrAccelerationChannels) {
  Record r = make_record(kFs, 1.0, true);
  add_signal(r, "W1.L.eps_P", "ue", [](double) { return 5; });
  expect_input_error(r, options(), {}, {"forces.csv", "found none"});
}

// Tests that a strain record (not yet converted) is refused naming the file
// and its first strain channel, also when it has accelerations beside.
TEST(AssessRecordBadInput, StrainBridgesWithoutForcesNeedConvert) {
  Record r = make_record(200, 20.0, true);
  add_signal(r, "CB1.acc_y", "m/s^2", [](double t) { return std::sin(t); });
  add_signal(r, "W1.L.eps_P", "ue", [](double) { return 5; });
  add_signal(r, "W1.L.eps_Q", "ue", [](double) { return 5; });
  expect_input_error(r, options(), {},
                     {"forces.csv", "W1.L.eps_P", "strain bridges, not forces", "railval convert"});
}

// Tests that forces of one bridge group (W1.L.P_kN.g2) are refused by name
// rather than skipped: they must be combined into one force per wheel first.
TEST(AssessRecordBadInput, GroupedForceChannelsRefused) {
  Record r = wheelset_record(true);
  add_signal(r, "W1.L.P_kN.g2", "kN", [](double) { return 50; });
  expect_input_error(r, options(), {}, {"forces.csv", "W1.L.P_kN.g2", "combined"});
}

TEST(AssessRecordBadInput, StaticAxleLoadNotPositive) {
  AssessOptions o = options();
  o.static_axle_load_kN = 0;
  EXPECT_NE(o.validate().find("static axle load"), std::string::npos);
  expect_input_error(wheelset_record(true), o, {}, {"static axle load", "got 0"});
  o.static_axle_load_kN = -63.2;
  expect_input_error(wheelset_record(true), o, {}, {"static axle load"});
}

TEST(AssessRecordBadInput, UnknownStandard) {
  expect_input_error(wheelset_record(true), options("gb5599"), {},
                     {"unknown standard 'gb5599'", "gb5599-1985", "gb5599-2019", "en14363"});
}

TEST(AssessRecordBadInput, SectionsOrSlidingMeanWithoutDistance) {
  const std::vector<Section> s{{0, 10, SectionKind::kStraight, std::nullopt, "S1_straight"}};
  expect_input_error(wheelset_record(false), options(), s, {"distance_m", "sections"});
  expect_input_error(wheelset_record(false), options("en14363"), {},
                     {"distance_m", "2 m sliding mean"});
}

TEST(AssessRecordBadInput, NonUniformTime) {
  Record r = wheelset_record(true);
  r.column("time_s")[100] += 0.5 / kFs;
  expect_input_error(r, options(), {}, {"time_s", "uniform"});
}

TEST(AssessRecordBadInput, RecordShorterThanSperlingWindow) {
  Record r = make_record(200, 3.0, false);
  add_signal(r, "CB1.acc_y", "m/s^2", [](double t) { return std::sin(t); });
  expect_input_error(r, options(), {}, {"CB1.acc_y", "shorter than one Sperling window"});
}

TEST(AssessRecordBadInput, LowpassAboveNyquist) {
  Record r = make_record(80, 2.0, false);
  add_signal(r, "W1.L.P_kN", "kN", [](double) { return 50; });
  add_signal(r, "W1.R.P_kN", "kN", [](double) { return 50; });
  add_signal(r, "W1.L.Q_kN", "kN", [](double) { return 5; });
  add_signal(r, "W1.R.Q_kN", "kN", [](double) { return 5; });
  expect_input_error(r, options(), {}, {"forces.lowpass_hz", "half the sample rate"});
}

}  // namespace
}  // namespace railval::assessment
