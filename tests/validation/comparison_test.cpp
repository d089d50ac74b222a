// Theory beside test (comparison.hpp) on a record whose indices and
// metrics have closed forms: compared with itself every deviation and
// metric is at its perfect value; a test scaled by 1.1 gives +10 % on the
// axle lateral force and the channels' maxima, M = 0.1, P = 0, Q/P and
// the load reduction unchanged, and Sperling W 1.1^0.3 − 1 higher.

#include "railval/validation/comparison.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "railval/acquisition/input_error.hpp"
#include "railval/validation/vehicle_record.hpp"

namespace railval::validation {
namespace {

using acquisition::Record;

// 20 s at 500 Hz, 20 m/s: two wheelsets with slow swings (far below the
// profiles' force low-pass, so the filtered peaks are the sines'), a carbody
// location with two tones; static axle load 100 kN.
Record make_vehicle_record() {
  Record r;
  const std::size_t n = 10001;
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) / 500.0;
  auto column = [&](auto f) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = f(t[i]);
    return x;
  };
  const double w = 2 * std::numbers::pi;
  r.add_channel({"time_s", "s"}, t);
  r.add_channel({"distance_m", "m"}, column([](double s) { return 100 + 20 * s; }));
  r.add_channel({"speed_kmh", "km/h"}, column([](double) { return 72.0; }));
  for (int ws = 1; ws <= 2; ++ws) {
    const std::string p = "W" + std::to_string(ws) + ".";
    const double f = 0.9 + 0.4 * ws;
    r.add_channel({p + "L.P_kN", "kN"}, column([&](double s) { return 50 + 6 * std::sin(w * f * s); }));
    r.add_channel({p + "L.Q_kN", "kN"}, column([&](double s) { return 10 + 8 * std::sin(w * 0.7 * s + ws); }));
    r.add_channel({p + "R.P_kN", "kN"}, column([&](double s) { return 50 - 6 * std::sin(w * f * s); }));
    r.add_channel({p + "R.Q_kN", "kN"}, column([&](double s) { return -2 + 3 * std::sin(w * 1.1 * s); }));
  }
  r.add_channel({"CB1.acc_y", "m/s^2"},
                column([&](double s) { return 0.3 * std::sin(w * 1.5 * s) + 0.1 * std::sin(w * 4 * s); }));
  r.add_channel({"CB1.acc_z", "m/s^2"}, column([&](double s) { return 0.4 * std::sin(w * 3 * s); }));
  r.header.attributes["static_axle_load_kN"] = "100";
  r.header.attributes["vehicle"] = "test wagon";
  return r;
}

Record scaled(Record r, double factor) {
  for (std::size_t c = 0; c < r.header.channels.size(); ++c) {
    const std::string& name = r.header.channels[c].name;
    if (name.ends_with("_kN") || name.ends_with(".acc_y") || name.ends_with(".acc_z"))
      for (double& x : r.columns[c]) x *= factor;
  }
  return r;
}

ComparedRun compared(Record theory, std::vector<Record> tests) {
  ComparedRun run{"r1", "g", "traction", "line", 72.0, 3, {}, std::move(theory), "theory.h5", {}, {}};
  for (std::size_t k = 0; k < tests.size(); ++k) {
    run.tests.push_back(std::move(tests[k]));
    run.test_names.push_back("test" + std::to_string(k + 1) + ".csv");
  }
  return run;
}

const ComparisonRow& row(const ComparisonResult& r, const std::string& quantity,
                         const std::string& metric) {
  for (const ComparisonRow& x : r.rows)
    if (x.quantity == quantity && x.metric == metric && x.section == "all") return x;
  throw std::runtime_error("no row " + quantity + " " + metric);
}

TEST(Comparison, SelfComparisonIsPerfect) {
  const Record theory = make_vehicle_record();
  const ComparisonResult r = compare_runs({compared(theory, {theory, theory})}, {});
  ASSERT_FALSE(r.rows.empty());
  for (const ComparisonRow& x : r.rows) {
    // Same samples through the same engine: exactly equal.
    EXPECT_EQ(x.deviation, 0.0) << x.quantity << " " << x.metric;
    EXPECT_EQ(x.test.count, 2u);
    if (x.metric == "maximum") {
      EXPECT_EQ(x.test.std_dev, 0.0);
    }
    if (!std::isnan(x.tolerance)) {
      EXPECT_EQ(x.verdict, "agree") << x.quantity << " " << x.metric;
    }
  }
  EXPECT_EQ(r.disagree, 0u);
  EXPECT_EQ(r.histories.size(), 2u * 10u);  // theory and test of 8 forces and 2 accelerations
}

TEST(Comparison, TestScaledByElevenTenths) {
  const Record theory = make_vehicle_record();
  const ComparisonResult r = compare_runs({compared(theory, {scaled(theory, 1.1)})}, {});
  // Linear in the forces: the filtered H and the maxima scale exactly (rounding: 1e-12).
  EXPECT_NEAR(row(r, "axle_lateral_force", "maximum").deviation, 0.1, 1e-12);
  // Ratios of scaled forces (the mean-reference reduction rate too): unchanged.
  EXPECT_NEAR(row(r, "derailment_coefficient", "maximum").deviation, 0.0, 1e-12);
  for (const char* channel : {"W1.L.Q_kN", "W2.R.P_kN", "CB1.acc_y"}) {
    EXPECT_NEAR(row(r, channel, "channel_maximum").deviation, 0.1, 1e-12) << channel;
    EXPECT_NEAR(row(r, channel, "sprague_geers_magnitude").deviation, 0.1, 1e-12) << channel;
    EXPECT_NEAR(row(r, channel, "sprague_geers_phase").deviation, 0.0, 1e-12) << channel;
    EXPECT_NEAR(row(r, channel, "sprague_geers_combined").deviation, 0.1, 1e-12) << channel;
  }
  // Sperling: W = 0.896 (a^3 F(f) / f)^(1/10) per band, so W scales by 1.1^0.3
  // (the weighting is linear in the spectrum; rounding only).
  EXPECT_NEAR(row(r, "sperling_lateral", "maximum").deviation, std::pow(1.1, 0.3) - 1, 1e-9);
  EXPECT_NEAR(row(r, "sperling_vertical", "maximum").deviation, std::pow(1.1, 0.3) - 1, 1e-9);
}

// Repeats: the test's mean, sample standard deviation and count.
TEST(Comparison, RepeatedTestsGiveMeanAndScatter) {
  const Record theory = make_vehicle_record();
  const ComparisonResult r = compare_runs(
      {compared(theory, {scaled(theory, 1.0), scaled(theory, 1.1), scaled(theory, 1.2)})}, {});
  const ComparisonRow& h = row(r, "axle_lateral_force", "maximum");
  EXPECT_EQ(h.test.count, 3u);
  EXPECT_NEAR(h.test.mean, 1.1 * h.theory, 1e-9 * h.theory);
  EXPECT_NEAR(h.test.std_dev, 0.1 * h.theory, 1e-9 * h.theory);  // s of {1, 1.1, 1.2} x H
  EXPECT_NEAR(h.deviation, 0.1, 1e-12);
}

TEST(Comparison, RecordsThatDoNotMatchAreRefused) {
  const Record theory = make_vehicle_record();
  Record other;
  other.add_channel({"time_s", "s"}, theory.column("time_s"));
  other.add_channel({"W7.L.P_kN", "kN"}, theory.column("W1.L.P_kN"));
  other.add_channel({"W7.L.Q_kN", "kN"}, theory.column("W1.L.Q_kN"));
  other.add_channel({"W7.R.P_kN", "kN"}, theory.column("W1.R.P_kN"));
  other.add_channel({"W7.R.Q_kN", "kN"}, theory.column("W1.R.Q_kN"));
  try {
    compare_runs({compared(theory, {other})}, {});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test1.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("both have, found none"), std::string::npos) << e.what();
  }
  ComparisonSettings asked;
  asked.channels = {"W3.L.Q_kN"};
  try {
    compare_runs({compared(theory, {theory})}, asked);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("W3.L.Q_kN"), std::string::npos) << e.what();
  }
}

// A train record's vehicle as the single-vehicle record a test of it gives.
TEST(Comparison, VehicleOfATrainRecord) {
  const Record v = make_vehicle_record();
  Record train;
  train.add_channel({"time_s", "s"}, v.column("time_s"));
  train.add_channel({"distance_m", "m"}, v.column("distance_m"));
  for (std::size_t c = 1; c < v.header.channels.size(); ++c)
    train.add_channel({"V3." + v.header.channels[c].name, v.header.channels[c].unit}, v.columns[c]);
  train.add_channel({"V4.W1.L.P_kN", "kN"}, v.column("W1.L.P_kN"));
  train.header.attributes["V3.static_axle_load_kN"] = "100";
  const Record extracted = vehicle_record(train, 3, "train.h5");
  EXPECT_EQ(extracted.header.names(), v.header.names());
  EXPECT_EQ(extracted.column("W2.R.Q_kN"), v.column("W2.R.Q_kN"));
  EXPECT_EQ(record_static_axle_load_kN(extracted.header), 100.0);
  EXPECT_THROW(vehicle_record(train, 5, "train.h5"), InputError);
}

}  // namespace
}  // namespace railval::validation
