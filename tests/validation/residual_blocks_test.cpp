#include "railval/validation/residual_blocks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "railval/acquisition/input_error.hpp"
#include "railval/assessment/filters.hpp"

namespace railval::validation {
namespace {

using acquisition::Record;
constexpr double kPi = std::numbers::pi;
constexpr const char* kSource = "TEST_FORCES.csv";

// Record with time_s at fs [Hz] for duration [s], distance_m = d0 + v t and
// speed_kmh = 3.6 v.
Record make_record(double fs_Hz, double duration_s, double speed_m_s = 20.0, double d0_m = 100.0) {
  Record r;
  const auto n = static_cast<std::size_t>(std::llround(duration_s * fs_Hz)) + 1;
  std::vector<double> t(n), d(n), v(n, 3.6 * speed_m_s);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = static_cast<double>(i) / fs_Hz;
    d[i] = d0_m + speed_m_s * t[i];
  }
  r.add_channel({"time_s", "s"}, t);
  r.add_channel({"distance_m", "m"}, d);
  r.add_channel({"speed_kmh", "km/h"}, v);
  return r;
}

// Adds a channel f(t, x), t [s] and x = distance [m].
void add(Record& r, const std::string& name, const std::string& unit,
         const std::function<double(double, double)>& f) {
  const auto& t = r.column("time_s");
  const auto& x = r.column("distance_m");
  std::vector<double> y(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) y[i] = f(t[i], x[i]);
  r.add_channel({name, unit}, y);
}

double bump(double t, double t0, double sigma) {
  const double u = (t - t0) / sigma;
  return std::exp(-0.5 * u * u);
}

// One wheelset with known extremes (as tests/assessment/assess_test.cpp):
// W1.L Q/P peaks at 40 q/50 at t = 1.5 s, W1.R at 10 q/50; H = QL - QR at
// 30 q kN. The bumps (sigma 0.1 s) lie below 5 Hz, so the 50 Hz low-pass of
// the assessment changes the peaks by < 1e-9 relative. 20 s: the Sperling
// index of CB1.acc_y needs one 18 s window.
Record wheelset_record(double q_scale) {
  Record r = make_record(500, 20.0, 19.7, 100.013);
  add(r, "W1.L.P_kN", "kN", [](double t, double) { return 50 + 20 * bump(t, 2.5, 0.1); });
  add(r, "W1.R.P_kN", "kN", [](double t, double) { return 50 - 20 * bump(t, 2.5, 0.1); });
  add(r, "W1.L.Q_kN", "kN", [=](double t, double) { return q_scale * 40 * bump(t, 1.5, 0.1); });
  add(r, "W1.R.Q_kN", "kN", [=](double t, double) { return q_scale * 10 * bump(t, 1.5, 0.1); });
  add(r, "CB1.acc_y", "m/s^2", [](double t, double) {
    return 0.3 * std::sin(2 * kPi * 1.5 * t) + 0.1 * std::sin(2 * kPi * 7 * t);
  });
  return r;
}

ResidualContext context() {
  ResidualContext c;
  c.assess.static_axle_load_kN = 63.2;
  return c;
}

// Records a figure in the test's XML output (--gtest_output=xml), for the
// validation table of the docs.
void record(const std::string& key, double value) {
  std::ostringstream s;
  s << std::setprecision(10) << value;
  ::testing::Test::RecordProperty(key, s.str());
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

// Tests that a theory identical to the test gives residuals that are exactly
// 0, for every kind of block (both sides go through the same arithmetic on
// the same bits), and that the count is the sum of the blocks' counts.
TEST(RecordResiduals, IdenticalRecordsGiveExactlyZero) {
  const Record test = wheelset_record(1.0);
  const std::vector<ResidualBlock> blocks = {
      TimeHistoryBlock{.channels = {"W1.L.Q_kN", "W1.L.P_kN"}, .from = 110, .to = 170, .step = 0.5},
      TimeHistoryBlock{.channels = {"CB1.acc_y"},
                       .abscissa = "time_s",
                       .step = 0.01,
                       .lowpass_Hz = 5,
                       .remove_mean = true,
                       .sigma = 0.05,
                       .max_shift = 0.2},
      SpectrumBlock{.channel = "CB1.acc_y", .bands_Hz = {{1, 2}, {5, 10}}, .sigma_dB = 3},
      IndexBlock{.index = "derailment_coefficient", .sigma = 0.05},
      IndexBlock{.index = "axle_lateral_force", .item = "W1", .sigma = 2}};
  RecordResiduals residuals(test, blocks, context(), kSource);
  // Grid on distance: 110 .. 170 step 0.5 = 121 points, two channels; on
  // time 0 .. 20 s step 0.01 = 2001 points (floor with rounding slack).
  ASSERT_EQ(residuals.blocks().size(), 6u);
  EXPECT_EQ(residuals.blocks()[0].count, 121u);
  EXPECT_EQ(residuals.blocks()[2].count, 2001u);
  EXPECT_EQ(residuals.size(), 2 * 121 + 2001 + 2 + 1 + 1u);
  EXPECT_EQ(residuals.blocks()[3].unit, "dB");
  EXPECT_EQ(residuals.blocks()[5].unit, "kN");
  EXPECT_NE(residuals.brief().find("time_history W1.L.Q_kN"), std::string::npos);

  const Record theory = test;
  const std::vector<double> shifts = residuals.estimate_alignment(theory);
  EXPECT_EQ(shifts[0], 0.0);                 // max_shift 0: not estimated
  EXPECT_NEAR(shifts[1], 0.0, 1e-3 * 0.01);  // identical: the correlation peaks at lag 0
  residuals.set_alignment(std::vector<double>(blocks.size(), 0.0));
  const std::vector<double> r = residuals.evaluate(theory);
  for (std::size_t i = 0; i < r.size(); ++i) ASSERT_EQ(r[i], 0.0) << "residual " << i;
}

// Tests that theory = test + c gives c / sigma at every grid point (to the
// rounding of (x + c) - x, below 1e-13 for |x| <= 70 kN), and 0 with the mean
// removed (the constant is the difference of the means).
TEST(RecordResiduals, ConstantOffsetGivesOffsetOverSigma) {
  const Record test = wheelset_record(1.0);
  Record theory = test;
  const double c = 1.7, sigma = 0.4;  // [kN]
  for (double& v : theory.column("W1.L.P_kN")) v += c;
  RecordResiduals plain(test, {TimeHistoryBlock{.channels = {"W1.L.P_kN"}, .sigma = sigma}},
                        context(), kSource);
  // The whole test: distance 100.013 .. 100.013 + 20 * 19.7 = 394 m, step 0.5 m.
  EXPECT_EQ(plain.size(), 789u);
  for (double r : plain.evaluate(theory)) ASSERT_NEAR(r, c / sigma, 1e-13);

  RecordResiduals fluct(
      test, {TimeHistoryBlock{.channels = {"W1.L.P_kN"}, .remove_mean = true, .sigma = sigma}},
      context(), kSource);
  for (double r : fluct.evaluate(theory)) ASSERT_NEAR(r, 0.0, 1e-12);
}

// Tests a spectrum block against the closed form: a theory whose 2 Hz sine
// has r times the test's amplitude gives 20 log10(r) / sigma_dB in its band
// and 0 in the band of an unchanged 10 Hz sine. fs = 512 Hz and 0.5 Hz
// resolution give 1024-sample segments starting at whole seconds: each sine
// has whole cycles per segment, so the periodic Hann window leaks it only
// into the two neighbouring bins, all inside its band, and the PSD is
// quadratic in the signal: the ratio is exact to rounding (1e-12 dB).
TEST(RecordResiduals, SpectrumBandResidualIsAmplitudeRatioInDecibels) {
  const double ratio = 1.6, sigma_dB = 2.0;
  auto make = [](double a2, double fs_Hz = 512) {
    Record r = make_record(fs_Hz, 16.0);
    add(r, "CB1.acc_y", "m/s^2", [=](double t, double) {
      return a2 * std::sin(2 * kPi * 2 * t + 0.3) + 0.2 * std::sin(2 * kPi * 10 * t);
    });
    return r;
  };
  const Record test = make(0.5), theory = make(0.5 * ratio);
  RecordResiduals residuals(test,
                            {SpectrumBlock{.channel = "CB1.acc_y",
                                           .bands_Hz = {{1, 4}, {8, 12}},
                                           .from_s = 0,
                                           .to_s = 15,
                                           .sigma_dB = sigma_dB}},
                            context(), kSource);
  const std::vector<double> r = residuals.evaluate(theory);
  ASSERT_EQ(r.size(), 2u);
  record("band_2Hz_residual", r[0]);
  record("band_2Hz_expected", 20 * std::log10(ratio) / sigma_dB);
  record("band_10Hz_residual", r[1]);
  EXPECT_NEAR(r[0], 20 * std::log10(ratio) / sigma_dB, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);

  // A theory sampled at 1024 Hz is transformed on its own rate (2048-sample
  // segments, the same 0.5 Hz bins and 2 s segments): the band powers of
  // whole-cycle sines do not depend on the rate, the discrete sums equal
  // their closed forms to rounding (1e-9 dB allows for 1e-10 relative).
  const std::vector<double> fine = residuals.evaluate(make(0.5 * ratio, 1024));
  EXPECT_NEAR(fine[0], 20 * std::log10(ratio) / sigma_dB, 1e-9);
  EXPECT_NEAR(fine[1], 0.0, 1e-9);
  record("band_2Hz_residual_1024Hz_theory", fine[0]);
}

// Tests alignment: a theory that lags the test by d along the distance,
// theory(x) = test(x - d), is found late by d within a tenth of the grid
// step (the parabola through the correlation peak of a smooth signal), and
// the aligned residuals then vanish to the bound of what remains:
// max|y'| |d_est - d| (the shift error) + h^2/8 max|y''| (linear
// interpolation on the 0.1 m samples, h = 0.1 m).
TEST(RecordResiduals, AlignmentFindsADistanceShiftAndTheResidualsVanish) {
  const double d = 1.27;                            // [m], not a whole number of samples
  const double a1 = 10, l1 = 23, a2 = 4, l2 = 7.3;  // amplitudes [kN], wavelengths [m]
  auto y = [=](double x) {
    return a1 * std::sin(2 * kPi * x / l1) + a2 * std::sin(2 * kPi * x / l2 + 0.4);
  };
  Record test = make_record(200, 20.0),
         theory = make_record(200, 20.0);  // 0.1 m samples, 100..500 m
  add(test, "W1.L.Q_kN", "kN", [&](double, double x) { return y(x); });
  add(theory, "W1.L.Q_kN", "kN", [&](double, double x) { return y(x - d); });
  RecordResiduals residuals(
      test,
      {TimeHistoryBlock{
          .channels = {"W1.L.Q_kN"}, .from = 120, .to = 470, .step = 0.5, .max_shift = 3}},
      context(), kSource);
  const std::vector<double> unaligned = residuals.evaluate(theory);
  const double shift = residuals.estimate_alignment(theory).at(0);
  record("shift_m", shift);
  EXPECT_NEAR(shift, d, 0.1 * 0.5);
  EXPECT_EQ(residuals.alignment().at(0), shift);

  const double dy = a1 * 2 * kPi / l1 + a2 * 2 * kPi / l2;
  const double d2y = a1 * std::pow(2 * kPi / l1, 2) + a2 * std::pow(2 * kPi / l2, 2);
  const double bound = dy * std::abs(shift - d) + 0.1 * 0.1 / 8 * d2y + 1e-12;
  const std::vector<double> aligned = residuals.evaluate(theory);
  double largest_unaligned = 0, largest_aligned = 0;
  for (std::size_t i = 0; i < aligned.size(); ++i) {
    ASSERT_LE(std::abs(aligned[i]), bound) << "grid point " << i;
    largest_unaligned = std::max(largest_unaligned, std::abs(unaligned[i]));
    largest_aligned = std::max(largest_aligned, std::abs(aligned[i]));
  }
  record("largest_aligned", largest_aligned);
  record("bound_aligned", bound);
  record("largest_unaligned", largest_unaligned);
  EXPECT_GT(largest_unaligned, 1.0);  // without it the lag is several kN

  // The exact shift leaves only the interpolation error.
  residuals.set_alignment({d});
  for (double r : residuals.evaluate(theory)) ASSERT_LE(std::abs(r), 0.1 * 0.1 / 8 * d2y + 1e-12);
  EXPECT_THROW(residuals.set_alignment({3.5}), std::invalid_argument);  // beyond max_shift
}

// Tests the low-pass: test 3 sin(2 pi t) + 2 sin(2 pi 50 t), theory 3.5
// sin(2 pi t) + 0.5 sin(2 pi 50 t + 1). With a 20 Hz low-pass the residual is
// the 1 Hz difference 0.5 sin(2 pi t) / sigma, within what the filter lets
// through: 0.5 (1 - G(1)) + (2 + 0.5) G(50), G = |H|^2 the forward-backward
// gain (from the filter's own response), plus the start-up transient, which
// decays within 0.1 s and the window keeps 2 s away from both ends (1e-9).
TEST(RecordResiduals, LowpassRemovesFiftyHertzAndKeepsTheOneHertzDifference) {
  constexpr double kFs = 500, sigma = 0.25;
  auto make = [](double a1, double a50, double phase) {
    Record r = make_record(kFs, 10.0);
    add(r, "CB1.acc_y", "m/s^2", [=](double t, double) {
      return a1 * std::sin(2 * kPi * t) + a50 * std::sin(2 * kPi * 50 * t + phase);
    });
    return r;
  };
  const Record test = make(3, 2, 0), theory = make(3.5, 0.5, 1);
  TimeHistoryBlock block{.channels = {"CB1.acc_y"},
                         .abscissa = "time_s",
                         .from = 2,
                         .to = 8,
                         .step = 0.006,
                         .lowpass_Hz = 20,
                         .sigma = sigma};  // 0.3 cycles of 50 Hz
  RecordResiduals filtered(test, {block}, context(), kSource);
  const auto filter = assessment::butterworth_lowpass(4, 20, kFs);
  const double g1 = std::norm(filter.response(1, kFs)), g50 = std::norm(filter.response(50, kFs));
  ASSERT_LT(g50, 1e-3);  // the filter does remove 50 Hz
  const double bound = (0.5 * (1 - g1) + 2.5 * g50) / sigma + 1e-9;
  const std::vector<double> grid = filtered.grid(0);
  const std::vector<double> r = filtered.evaluate(theory);
  ASSERT_EQ(r.size(), grid.size());
  double deviation = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    ASSERT_NEAR(r[i], 0.5 * std::sin(2 * kPi * grid[i]) / sigma, bound) << "t = " << grid[i];
    deviation = std::max(deviation, std::abs(r[i] - 0.5 * std::sin(2 * kPi * grid[i]) / sigma));
  }
  record("largest_deviation", deviation);
  record("bound", bound);

  block.lowpass_Hz = 0;  // unfiltered the 50 Hz difference dominates
  RecordResiduals raw(test, {block}, context(), kSource);
  double worst = 0;
  const std::vector<double> rr = raw.evaluate(theory);
  for (std::size_t i = 0; i < rr.size(); ++i)
    worst = std::max(worst, std::abs(rr[i] - 0.5 * std::sin(2 * kPi * grid[i]) / sigma));
  record("largest_deviation_unfiltered", worst);
  EXPECT_GT(worst, 1.0 / sigma);
}

// Tests index blocks: the test's lateral forces are k times the theory's, so
// (both filters linear) its Q/P and H series are k times the theory's and the
// residual is (1 - k) x / sigma with the governing x of the closed form,
// W1.L Q/P = 40 / (50 + 20 e^-50), W1.R 0.2, H 30 kN; tolerances 1e-6
// relative as the closed form in tests/assessment/assess_test.cpp.
TEST(RecordResiduals, IndexBlockGivesTheScaledDerailmentCoefficientResidual) {
  const double k = 1.25, sigma = 0.05;
  const Record test = wheelset_record(k), theory = wheelset_record(1.0);
  RecordResiduals residuals(
      test,
      {IndexBlock{.index = "derailment_coefficient", .sigma = sigma},
       IndexBlock{.index = "derailment_coefficient", .item = "W1.R", .sigma = sigma},
       IndexBlock{.index = "axle_lateral_force", .sigma = 2.0}},
      context(), kSource);
  const std::vector<double> r = residuals.evaluate(theory);
  ASSERT_EQ(r.size(), 3u);
  const double qp = 40 / (50 + 20 * std::exp(-50.0));
  record("qp_residual", r[0]);
  record("qp_expected", (1 - k) * qp / sigma);
  record("h_residual", r[2]);
  EXPECT_NEAR(r[0], (1 - k) * qp / sigma, 1e-6 * qp / sigma);
  EXPECT_NEAR(r[1], (1 - k) * 0.2 / sigma, 1e-6 * 0.2 / sigma);
  EXPECT_NEAR(r[2], (1 - k) * 30 / 2.0, 1e-6 * 30 / 2.0);
  EXPECT_EQ(residuals.blocks()[2].unit, "kN");
}

// Tests that every refusal of the test side is an InputError naming the
// record and the channel or key, and says what was expected.
TEST(RecordResiduals, RefusalsNameTheRecordAndTheChannel) {
  const Record test = wheelset_record(1.0);
  auto refusal = [&](ResidualBlock block) {
    try {
      RecordResiduals(test, {std::move(block)}, context(), kSource);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no InputError)");
  };
  auto expect = [](const std::string& m, const std::string& channel, const std::string& what) {
    EXPECT_NE(m.find(kSource), std::string::npos) << m;
    EXPECT_NE(m.find(channel), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  };
  expect(refusal(TimeHistoryBlock{.channels = {"W9.L.Q_kN"}}), "W9.L.Q_kN", "not found");
  expect(refusal(TimeHistoryBlock{.channels = {"W1.L.Q_kN"}, .from = 120, .to = 120.3}),
         "distance_m", "expected at least 2 grid points");
  expect(refusal(TimeHistoryBlock{.channels = {"W1.L.Q_kN"}, .sigma = 0}), "W1.L.Q_kN",
         "sigma: expected");
  expect(refusal(TimeHistoryBlock{.channels = {"W1.L.Q_kN"}, .lowpass_Hz = 300}), "W1.L.Q_kN",
         "Nyquist");
  expect(refusal(SpectrumBlock{.channel = "CB1.acc_y", .bands_Hz = {{10, 300}}}), "CB1.acc_y",
         "Nyquist");
  expect(refusal(SpectrumBlock{.channel = "CB1.acc_y", .bands_Hz = {{1, 2}}, .sigma_dB = -1}),
         "CB1.acc_y", "sigma_dB: expected");
  expect(
      refusal(SpectrumBlock{.channel = "CB1.acc_y", .bands_Hz = {{1, 2}}, .from_s = 0, .to_s = 1}),
      "CB1.acc_y", "expected at least");  // 1 s is shorter than one 2 s segment
  expect(refusal(IndexBlock{.index = "wheel_unloading_rate"}), "wheel_unloading_rate",
         "wheel_load_reduction_rate");  // the names assess uses are listed
  expect(refusal(IndexBlock{.index = "sperling_vertical"}), "sperling_vertical",
         "from the test's assessment, got none");  // no acc_z channel
  expect(refusal(IndexBlock{.index = "derailment_coefficient", .section = "S9_curve"}),
         "derailment_coefficient", "section");

  Record empty;
  empty.add_channel({"time_s", "s"}, {});
  const std::string e = message_of([&] {
    RecordResiduals(empty, {TimeHistoryBlock{.channels = {"W1.L.Q_kN"}}}, context(), kSource);
  });
  expect(e, "time_s", "expected at least 2 samples, got 0");

  Record holed = test;
  holed.column("W1.L.Q_kN")[700] = std::nan("");  // t = 1.4 s, distance 127.6 m
  expect(
      [&] {
        try {
          RecordResiduals(holed, {TimeHistoryBlock{.channels = {"W1.L.Q_kN"}}}, context(), kSource);
        } catch (const InputError& e) {
          return std::string(e.what());
        }
        return std::string("(no InputError)");
      }(),
      "W1.L.Q_kN", "row 700");
  // Outside the window the hole does not matter; low-passed it would.
  EXPECT_NO_THROW(RecordResiduals(holed, {TimeHistoryBlock{.channels = {"W1.L.Q_kN"}, .from = 140}},
                                  context(), kSource));
  EXPECT_THROW(
      RecordResiduals(holed,
                      {TimeHistoryBlock{.channels = {"W1.L.Q_kN"}, .from = 140, .lowpass_Hz = 20}},
                      context(), kSource),
      InputError);
}

// Tests the refusals of the theory side: std::invalid_argument naming the
// channel, and for a short theory by how much it falls short.
TEST(RecordResiduals, TheoryRefusalsNameTheChannelAndTheShortfall) {
  const Record test = wheelset_record(1.0);
  RecordResiduals residuals(test,
                            {TimeHistoryBlock{.channels = {"W1.L.Q_kN"}, .from = 110, .to = 150}},
                            context(), kSource);
  Record lacking = make_record(500, 4.0, 19.7, 100.013);
  EXPECT_NE(message_of([&] { residuals.evaluate(lacking); }).find("W1.L.Q_kN"), std::string::npos);

  // Distances 100.013 .. 100.013 + 19.7 * 2 = 139.413 m: 10.587 m short of 150.
  Record shorter = make_record(500, 2.0, 19.7, 100.013);
  add(shorter, "W1.L.Q_kN", "kN", [](double, double) { return 0.0; });
  const std::string m = message_of([&] { residuals.evaluate(shorter, "SIM_run7.h5"); });
  EXPECT_NE(m.find("SIM_run7.h5"), std::string::npos) << m;
  EXPECT_NE(m.find("distance_m"), std::string::npos) << m;
  EXPECT_NE(m.find("10.587"), std::string::npos) << m;
  EXPECT_THROW(residuals.evaluate(shorter), std::invalid_argument);

  Record nan_theory = test;
  nan_theory.column("W1.L.Q_kN")[300] = std::nan("");  // distance 111.8 m, in the window
  const std::string n = message_of([&] { residuals.evaluate(nan_theory); });
  EXPECT_NE(n.find("W1.L.Q_kN"), std::string::npos) << n;
  EXPECT_NE(n.find("row 300"), std::string::npos) << n;

  // An index the theory's assessment cannot give (no wheel forces at all).
  RecordResiduals index(test, {IndexBlock{.index = "derailment_coefficient"}}, context(), kSource);
  Record no_wheels = make_record(500, 20.0, 19.7, 100.013);
  add(no_wheels, "CB1.acc_y", "m/s^2", [](double t, double) { return std::sin(2 * kPi * t); });
  const std::string q = message_of([&] { index.evaluate(no_wheels, "SIM_run7.h5"); });
  EXPECT_NE(q.find("SIM_run7.h5"), std::string::npos) << q;
  EXPECT_NE(q.find("derailment_coefficient"), std::string::npos) << q;
  EXPECT_THROW(index.evaluate(no_wheels), std::invalid_argument);
}

// Tests that evaluate() is const and thread-safe: two threads evaluating the
// same residuals at once give the same bits as one thread alone.
TEST(RecordResiduals, TwoThreadsAtOnceGiveIdenticalBits) {
  const Record test = wheelset_record(1.0), theory = wheelset_record(1.1);
  const RecordResiduals residuals(
      test,
      {TimeHistoryBlock{.channels = {"W1.L.Q_kN", "W1.R.Q_kN"}, .step = 0.1, .lowpass_Hz = 10},
       SpectrumBlock{.channel = "CB1.acc_y", .bands_Hz = {{1, 2}, {5, 10}}},
       IndexBlock{.index = "derailment_coefficient", .sigma = 0.05}},
      context(), kSource);
  const std::vector<double> reference = residuals.evaluate(theory);
  std::vector<double> a(residuals.size()), b(residuals.size());
  bool same_a = true, same_b = true;
  auto work = [&](std::vector<double>& out, bool& same) {
    for (int i = 0; i < 20; ++i) {
      residuals.evaluate(theory, out);
      same = same && std::memcmp(out.data(), reference.data(), out.size() * sizeof(double)) == 0;
    }
  };
  std::thread ta(work, std::ref(a), std::ref(same_a)), tb(work, std::ref(b), std::ref(same_b));
  ta.join();
  tb.join();
  EXPECT_TRUE(same_a);
  EXPECT_TRUE(same_b);
  EXPECT_NE(reference.back(), 0.0);  // the theory differs, so the bits compared are not all zero
}

}  // namespace
}  // namespace railval::validation
