#include "railval/validation/signal_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace railval::validation {
namespace {

constexpr double kPi = std::numbers::pi;

struct Sampled {
  std::vector<double> x, y;
  SignalView view(std::string_view name) const { return {name, x, y}; }
};

// n samples x_i = x0 + i h of f.
Sampled sample(const std::function<double(double)>& f, double x0, double h, std::size_t n) {
  Sampled s;
  for (std::size_t i = 0; i < n; ++i) {
    s.x.push_back(x0 + static_cast<double>(i) * h);
    s.y.push_back(f(s.x.back()));
  }
  return s;
}

// A force-like test signal [kN]: mean, two harmonics, both signs.
double wave(double t) {
  return 2.0 + 5.0 * std::sin(2 * kPi * 1.3 * t) + 1.5 * std::cos(2 * kPi * 4.1 * t);
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

// Tests that a signal compared with itself agrees perfectly: the two grids'
// values are bit-identical, so psi_cc = psi_mm gives M = 0 exactly and the
// Kahan angle of identical unit vectors is 0 exactly (the arccos form would
// give up to 5e-9 from one rounding of its argument).
TEST(SignalMetrics, SelfComparisonIsPerfect) {
  const Sampled m = sample(wave, 0.0, 0.005, 2001);
  const ComparisonSummary r = compare_signals(m.view("test"), m.view("theory"));
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.sprague_geers.magnitude, 0.0);
  EXPECT_EQ(r.sprague_geers.phase, 0.0);
  EXPECT_EQ(r.sprague_geers.combined, 0.0);
  EXPECT_EQ(r.rel_error_abs_max, 0.0);
  EXPECT_EQ(r.rel_error_max, 0.0);
  EXPECT_EQ(r.rel_error_min, 0.0);
  EXPECT_EQ(r.relative_rms_difference, 0.0);
  EXPECT_EQ(r.grid_points, 2001u);  // automatic grid: the signals' own spacing
  EXPECT_NE(r.brief().find("M +0.000 P 0.000 C 0.000"), std::string::npos) << r.brief();
}

// Tests c = 1.1 m: psi_cc = 1.21 psi_mm, so M = 0.1; c/|c| = m/|m|, so P = 0;
// every extreme scales by 1.1: max|x| and max +10 %, the (negative) min is
// 10 % lower, (c - m)/|m| = -10 %; rms(c - m)/rms(m) = 0.1. Only rounding of
// the products remains (a few ulp of the sums): 1e-12.
TEST(SignalMetrics, TenPercentLargerGivesMagnitudeTenPercentAndNoPhase) {
  const Sampled m = sample(wave, 0.0, 0.005, 2001);
  Sampled c = m;
  for (double& y : c.y) y *= 1.1;
  const ComparisonSummary r = compare_signals(m.view("test"), c.view("theory"));
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.sprague_geers.magnitude, 0.1, 1e-12);
  EXPECT_NEAR(r.sprague_geers.phase, 0.0, 1e-12);
  EXPECT_NEAR(r.sprague_geers.combined, 0.1, 1e-12);
  EXPECT_NEAR(r.sprague_geers.correlation, 1.0, 1e-12);
  EXPECT_NEAR(r.rel_error_abs_max, 0.1, 1e-12);
  EXPECT_NEAR(r.rel_error_max, 0.1, 1e-12);
  ASSERT_LT(r.measured.min, 0.0);
  EXPECT_NEAR(r.rel_error_min, -0.1, 1e-12);
  EXPECT_NEAR(r.relative_rms_difference, 0.1, 1e-12);
  EXPECT_NEAR(r.rms_computed / r.rms_measured, 1.1, 1e-12);
  EXPECT_NE(r.brief().find("max|x| +10.0 %"), std::string::npos) << r.brief();
}

// Tests P = phi/pi for c = sin(wt - phi) against m = sin(wt) over 4 whole
// periods at 100 samples per period: psi_mc/sqrt(psi_mm psi_cc) = cos(phi)
// exactly in the continuum, and the trapezoidal rule over whole periods of
// a trigonometric polynomial of degree 2 (m c, m², c²) sampled 100 times per
// period is exact, so only rounding remains (1e-12). The magnitude is 0 alike.
TEST(SignalMetrics, PhaseShiftedSineGivesPhaseOverPi) {
  const double f = 2.0, h = 1.0 / (100 * f);
  const Sampled m = sample([&](double t) { return std::sin(2 * kPi * f * t); }, 0.0, h, 401);
  for (double phi : {0.05, 0.5, 1.0, 2.0, 3.0}) {
    const Sampled c =
        sample([&](double t) { return std::sin(2 * kPi * f * t - phi); }, 0.0, h, 401);
    const ComparisonSummary r = compare_signals(m.view("test"), c.view("theory"));
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_NEAR(r.sprague_geers.phase, phi / kPi, 1e-12) << "phi " << phi;
    EXPECT_NEAR(r.sprague_geers.correlation, std::cos(phi), 1e-12) << "phi " << phi;
    EXPECT_NEAR(r.sprague_geers.magnitude, 0.0, 1e-12) << "phi " << phi;
    EXPECT_NEAR(r.sprague_geers.combined, std::hypot(0.0, phi / kPi), 1e-12);
  }
}

// Tests the linear resampling against its closed form: the computed sine is
// sampled half a step off the measured grid, so every grid value is the mean
// of two samples, (sin(a - b) + sin(a + b))/2 = cos(b) sin(a) with b = w h/2:
// the resampled sine is the true one scaled by cos(w h / 2). Hence
// M = cos(w h/2) - 1 (-0.0123 at 20 samples per period) and P = phi/pi
// unchanged. Rounding of the interpolation weight (~N ulp = 1e-13) bounds the
// error: 1e-11.
TEST(SignalMetrics, ResamplingBetweenSamplesScalesASineByCosHalfStep) {
  const double f = 1.0, h = 1.0 / (20 * f), w = 2 * kPi * f, phi = 0.7;
  const Sampled m = sample([&](double t) { return std::sin(w * t); }, 0.0, h, 201);
  // Half a step off and one step beyond m at both ends: the overlap is m's range.
  const Sampled c = sample([&](double t) { return std::sin(w * t - phi); }, -h / 2, h, 202);
  const ComparisonSummary r = compare_signals(m.view("test"), c.view("theory"));
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.grid_points, 201u);
  EXPECT_NEAR(r.sprague_geers.magnitude, std::cos(w * h / 2) - 1, 1e-11);
  EXPECT_NEAR(r.sprague_geers.phase, phi / kPi, 1e-11);
}

// Tests remove_mean on m = 5 + sin, c = 5 + 1.1 sin over whole periods: the
// fluctuations give M = 0.1; with the means M = sqrt((25 + 1.21/2)/(25 + 1/2)) - 1
// (psi/T = mean² + amplitude²/2, exact by the trapezoidal rule on whole periods).
TEST(SignalMetrics, RemoveMeanComparesTheFluctuations) {
  const double h = 0.01;
  const Sampled m = sample([](double t) { return 5 + std::sin(2 * kPi * t); }, 0.0, h, 301);
  const Sampled c = sample([](double t) { return 5 + 1.1 * std::sin(2 * kPi * t); }, 0.0, h, 301);
  CompareOptions options;
  const ComparisonSummary raw = compare_signals(m.view("test"), c.view("theory"), options);
  EXPECT_NEAR(raw.sprague_geers.magnitude, std::sqrt((25 + 1.21 / 2) / (25 + 0.5)) - 1, 1e-12);
  options.remove_mean = true;
  const ComparisonSummary fluct = compare_signals(m.view("test"), c.view("theory"), options);
  EXPECT_NEAR(fluct.sprague_geers.magnitude, 0.1, 1e-12);
  EXPECT_NEAR(fluct.rms_measured, 1 / std::sqrt(2.0), 1e-12);
  // The maxima stay the signals' own: 6 and 6.1.
  EXPECT_NEAR(fluct.measured.max, 6.0, 1e-12);
  EXPECT_NEAR(fluct.rel_error_max, 0.1 / 6, 1e-12);
}

// Tests that the extremes are the signals' own peaks, not the grid's: a
// triangle peaking at t = 0.5 s between grid points (7 points over [0, 1]
// fall at multiples of 1/6 s) still gives max 1 and its ends' interpolated values.
TEST(SignalMetrics, ExtremesKeepAPeakBetweenGridPoints) {
  const Sampled m = sample([](double t) { return 1 - std::abs(2 * t - 1); }, 0.0, 0.05, 21);
  CompareOptions options;
  options.grid_points = 7;
  const ComparisonSummary r = compare_signals(m.view("test"), m.view("theory"), options);
  EXPECT_EQ(r.grid_points, 7u);
  EXPECT_NEAR(r.grid_step, 1.0 / 6, 1e-15);
  EXPECT_DOUBLE_EQ(r.measured.max, 1.0);
  EXPECT_DOUBLE_EQ(r.computed.abs_max, 1.0);
  EXPECT_NEAR(r.measured.min, 0.0, 1e-15);
}

// Tests the grid_step option: over the overlap [0.3, 2.0] of two signals, a
// step of 0.25 gives the points 0.3, 0.55, ..., 1.8 (7 whole steps).
TEST(SignalMetrics, GridStepCoversTheOverlapInWholeSteps) {
  const Sampled m = sample(wave, 0.0, 0.01, 201);
  const Sampled c = sample(wave, 0.3, 0.01, 301);
  CompareOptions options;
  options.grid_step = 0.25;
  const CommonGrid g = resample_on_overlap(m.view("test"), c.view("theory"), options);
  EXPECT_NEAR(g.start, 0.3, 1e-15);
  EXPECT_EQ(g.step, 0.25);
  ASSERT_EQ(g.measured.size(), 7u);
  // Both sample the same function, so the linear interpolants differ by at
  // most the interpolation error (h² max|f''|/8 = 1e-4/8 * 5(2pi 1.3)² + ... < 2e-3).
  for (std::size_t i = 0; i < g.measured.size(); ++i) {
    EXPECT_NEAR(g.measured[i], wave(g.start + static_cast<double>(i) * g.step), 2e-3);
    EXPECT_NEAR(g.computed[i], g.measured[i], 4e-3);
  }
}

// A Gaussian pulse of 10 samples' width at t0.
double pulse(double t, double t0, double sigma) {
  return std::exp(-(t - t0) * (t - t0) / (2 * sigma * sigma));
}

// Tests that the cross-correlation recovers a known shift of a pulse to a
// fraction of a sample: c(t) = m(t - s) with s = ±3.37 steps. The correlation
// peak of two Gaussians of width sigma is a Gaussian of width sigma sqrt(2) =
// 14 steps; a parabola through 3 of its samples misplaces the vertex by
// O(delta (1 - delta) / width²) ~ 1e-3 step at that width (3e-4 seen), so
// 0.01 step is a safe bound. By default the shift is only reported: the
// phase error stays (P = 0.075 for 3.37 steps).
TEST(SignalMetrics, AlignmentRecoversTheShiftOfAPulse) {
  const double h = 0.01, sigma = 10 * h;
  const Sampled m = sample([&](double t) { return pulse(t, 2.0, sigma); }, 0.0, h, 401);
  for (double steps : {3.37, -3.37, 0.5}) {
    const double s = steps * h;
    const Sampled c = sample([&](double t) { return pulse(t - s, 2.0, sigma); }, 0.0, h, 401);
    CompareOptions options;
    options.max_shift = 20 * h;
    const ComparisonSummary reported = compare_signals(m.view("test"), c.view("theory"), options);
    ASSERT_TRUE(reported.shift_estimated);
    ASSERT_TRUE(reported.shift.ok) << reported.shift.message;
    EXPECT_NEAR(reported.shift.shift, s, 0.01 * h) << "shift " << steps << " steps";
    EXPECT_FALSE(reported.shift_applied);
    EXPECT_GT(reported.sprague_geers.phase, 0.01);

    options.align = true;
    const ComparisonSummary aligned = compare_signals(m.view("test"), c.view("theory"), options);
    ASSERT_TRUE(aligned.ok) << aligned.message;
    EXPECT_TRUE(aligned.shift_applied);
    // What remains is the residual shift (< 0.01 step: P < 0.01 * 0.075/3.37)
    // and the linear resampling of the pulse at a fractional shift, at most
    // h² max|f''| / 8 = (h/sigma)² / 8 = 1.25e-3 of its peak: P < 1e-3 (3e-5 seen).
    EXPECT_LT(aligned.sprague_geers.phase, 1e-3);
  }
}

// Tests that a shift beyond the search range is flagged (peak at the limit)
// and not applied, with the reason in the summary.
TEST(SignalMetrics, ShiftBeyondTheSearchRangeIsNotApplied) {
  const double h = 0.01, sigma = 10 * h;
  const Sampled m = sample([&](double t) { return pulse(t, 2.0, sigma); }, 0.0, h, 401);
  const Sampled c = sample([&](double t) { return pulse(t - 0.3, 2.0, sigma); }, 0.0, h, 401);
  CompareOptions options;
  options.max_shift = 5 * h;
  options.align = true;
  const ComparisonSummary r = compare_signals(m.view("test"), c.view("theory"), options);
  EXPECT_TRUE(r.shift.at_limit);
  EXPECT_FALSE(r.shift.ok);
  EXPECT_FALSE(r.shift_applied);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("alignment not applied"), std::string::npos) << r.message;
  EXPECT_NEAR(r.shift.shift, 5 * h, 1e-12);
}

// Tests that a shift cannot be estimated against a constant signal (no
// correlation coefficient at any lag): reported with the reason, the
// comparison itself still formed.
TEST(SignalMetrics, ShiftOfAConstantSignalIsNotEstimated) {
  const Sampled m = sample(wave, 0.0, 0.01, 201);
  const Sampled c = sample([](double) { return 3.0; }, 0.0, 0.01, 201);
  CompareOptions options;
  options.max_shift = 0.1;
  const ComparisonSummary r = compare_signals(m.view("test"), c.view("theory"), options);
  EXPECT_TRUE(r.shift_estimated);
  EXPECT_FALSE(r.shift.ok);
  EXPECT_NE(r.shift.message.find("a signal is constant"), std::string::npos) << r.shift.message;
  EXPECT_TRUE(r.ok) << r.message;  // not asked to align: the metrics stand
  EXPECT_TRUE(std::isfinite(r.sprague_geers.phase));
}

// Tests the zero-signal guards: metrics that divide by a zero energy or
// maximum are NaN with the reason, not a crash or an exception.
TEST(SignalMetrics, ZeroSignalGivesNanWithAReason) {
  const Sampled m = sample([](double) { return 0.0; }, 0.0, 0.01, 101);
  const Sampled c = sample(wave, 0.0, 0.01, 101);
  const ComparisonSummary r = compare_signals(m.view("test"), c.view("theory"));
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(std::isnan(r.sprague_geers.magnitude));
  EXPECT_TRUE(std::isnan(r.sprague_geers.phase));
  EXPECT_TRUE(std::isnan(r.sprague_geers.combined));
  EXPECT_TRUE(std::isnan(r.rel_error_abs_max));
  EXPECT_TRUE(std::isnan(r.relative_rms_difference));
  EXPECT_NE(r.message.find("measured signal is zero throughout"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("measured max |x| is 0"), std::string::npos) << r.message;

  const ComparisonSummary swapped = compare_signals(c.view("test"), m.view("theory"));
  EXPECT_TRUE(std::isnan(swapped.sprague_geers.phase));
  EXPECT_NE(swapped.message.find("computed signal is zero"), std::string::npos) << swapped.message;
  EXPECT_NEAR(swapped.rel_error_abs_max, -1.0, 1e-15);  // (0 - m)/|m|
}

// Tests that bad signals are refused with messages naming the signal, the
// sample and what was expected.
TEST(SignalMetrics, BadSignalsAreRefusedWithTheirName) {
  const Sampled good = sample(wave, 0.0, 0.01, 11);
  const auto refuse = [&](const Sampled& bad) {
    return message_of([&] { compare_signals(good.view("test Q_kN"), bad.view("theory Q_kN")); });
  };
  Sampled flat = good;
  flat.x[4] = flat.x[3];
  EXPECT_NE(refuse(flat).find("signal 'theory Q_kN': abscissa not strictly increasing at sample 4: "
                              "expected > 0.03, got 0.03"),
            std::string::npos)
      << refuse(flat);
  Sampled nan_value = good;
  nan_value.y[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(refuse(nan_value).find("value at sample 2: expected a finite number, got nan"),
            std::string::npos)
      << refuse(nan_value);
  Sampled nan_x = good;
  nan_x.x[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(refuse(nan_x).find("abscissa at sample 5: expected a finite number"), std::string::npos)
      << refuse(nan_x);
  const Sampled single = sample(wave, 0.0, 0.01, 1);
  EXPECT_NE(refuse(single).find("'theory Q_kN': expected at least 2 points, got 1"),
            std::string::npos)
      << refuse(single);
  Sampled short_values = good;
  short_values.y.pop_back();
  EXPECT_NE(refuse(short_values).find("differ in length"), std::string::npos);
  const Sampled later = sample(wave, 5.0, 0.01, 11);
  EXPECT_NE(refuse(later).find("no overlap: measured 'test Q_kN' spans [0, 0.1], computed "
                               "'theory Q_kN' spans [5, 5.1]"),
            std::string::npos)
      << refuse(later);
}

// Tests that inconsistent options are refused before any work.
TEST(SignalMetrics, BadOptionsAreRefused) {
  CompareOptions o;
  EXPECT_EQ(o.validate(), "");
  o.grid_step = -1;
  EXPECT_NE(o.validate().find("grid_step: expected a finite number >= 0"), std::string::npos);
  o = {};
  o.grid_step = 0.1;
  o.grid_points = 10;
  EXPECT_NE(o.validate().find("at most one of them"), std::string::npos);
  o = {};
  o.grid_points = 1;
  EXPECT_NE(o.validate().find("grid_points: expected 0 (automatic) or >= 2, got 1"),
            std::string::npos);
  o = {};
  o.align = true;
  EXPECT_NE(o.validate().find("align: expected max_shift > 0"), std::string::npos);
  const Sampled s = sample(wave, 0.0, 0.01, 11);
  EXPECT_NE(message_of([&] {
              compare_signals(s.view("m"), s.view("c"), o);
            }).find("compare options: align"),
            std::string::npos);
  o = {};
  o.grid_step = 1.0;  // longer than the 0.1 overlap
  EXPECT_NE(message_of([&] {
              compare_signals(s.view("m"), s.view("c"), o);
            }).find("expected at least one grid step 1"),
            std::string::npos);
}

}  // namespace
}  // namespace railval::validation
