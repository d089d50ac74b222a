#include "railval/assessment/filters.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <span>
#include <vector>

namespace railval::assessment {
namespace {

constexpr double kFs = 500;  // [Hz]

double db(std::complex<double> h) { return 20 * std::log10(std::abs(h)); }

// Tests that the bilinear design with pre-warping puts the -3.01 dB point
// exactly at the corner and has unit DC gain, for odd and even orders.
// Tolerance 1e-9 dB: the identity is exact; only rounding remains.
TEST(ButterworthLowpass, MagnitudeAtCutoffIsMinus3dbAndDcGainIsOne) {
  for (int order = 1; order <= 8; ++order) {
    const SosFilter f = butterworth_lowpass(order, 50, kFs);
    EXPECT_NEAR(db(f.response(50, kFs)), -10 * std::log10(2.0), 1e-9) << "order " << order;
    EXPECT_NEAR(std::abs(f.response(0, kFs)), 1.0, 1e-12) << "order " << order;
  }
}

// Tests the whole magnitude against the analog Butterworth law on the warped
// axis, |H|^2 = 1 / (1 + (tan(pi f/fs) / tan(pi fc/fs))^(2n)) (exact for the
// bilinear transform; tolerance rounding only).
TEST(ButterworthLowpass, MagnitudeFollowsWarpedButterworthLaw) {
  const int order = 4;
  const double fc = 20;
  const SosFilter f = butterworth_lowpass(order, fc, kFs);
  for (double freq : {1.0, 10.0, 19.0, 30.0, 80.0, 200.0}) {
    const double ratio =
        std::tan(std::numbers::pi * freq / kFs) / std::tan(std::numbers::pi * fc / kFs);
    const double expected = 1 / std::sqrt(1 + std::pow(ratio, 2 * order));
    EXPECT_NEAR(std::abs(f.response(freq, kFs)), expected, 1e-12) << freq << " Hz";
  }
}

// Tests the high-pass corner (-3.01 dB), zero DC gain and unit gain at Nyquist,
// and that the band-pass passes its geometric centre and stops far outside.
TEST(ButterworthHighpassAndBandpass, CornersAndAsymptotes) {
  const SosFilter hp = butterworth_highpass(3, 0.4, kFs);
  EXPECT_NEAR(db(hp.response(0.4, kFs)), -10 * std::log10(2.0), 1e-9);
  EXPECT_NEAR(std::abs(hp.response(0, kFs)), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(hp.response(kFs / 2, kFs)), 1.0, 1e-12);
  const SosFilter bp = butterworth_bandpass(4, 0.4, 10, kFs);
  // At 2 Hz both corners are >= 2.3 octaves away: each order-4 stage has
  // |H| >= 1/sqrt(1 + 5^-8) there, flat to within 1e-3.
  EXPECT_NEAR(std::abs(bp.response(2, kFs)), 1.0, 1e-3);
  EXPECT_LT(std::abs(bp.response(40, kFs)), 0.01);   // 2 octaves above: < -40 dB
  EXPECT_LT(std::abs(bp.response(0.1, kFs)), 0.01);  // 2 octaves below
}

TEST(ButterworthDesign, RefusesCornerAtOrAboveNyquist) {
  EXPECT_THROW(butterworth_lowpass(4, 250, kFs), std::invalid_argument);
  EXPECT_THROW(butterworth_lowpass(0, 20, kFs), std::invalid_argument);
}

// Tests that forward-backward filtering of a constant returns it unchanged,
// ends included (steady-state initial conditions; rounding only).
TEST(Filtfilt, ConstantPassesUnchangedIncludingEnds) {
  const std::vector<double> x(1000, 7.25);
  const auto y = filtfilt(butterworth_lowpass(4, 20, kFs), x);
  for (double v : y) ASSERT_NEAR(v, 7.25, 1e-9);
}

// Tests zero phase: a symmetric pulse keeps its peak on the same sample and
// stays symmetric (a one-way filter would delay it by its group delay,
// ~order/(2 pi fc) = 32 ms = 16 samples here).
TEST(Filtfilt, ZeroPhaseKeepsThePeakInPlace) {
  std::vector<double> x(2001);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double u = (static_cast<double>(i) - 1000) / 15;
    x[i] = std::exp(-0.5 * u * u);
  }
  const SosFilter f = butterworth_lowpass(4, 20, kFs);
  const auto y = filtfilt(f, x);
  const auto peak = std::max_element(y.begin(), y.end()) - y.begin();
  EXPECT_EQ(peak, 1000);
  for (int k = 1; k < 200; ++k) ASSERT_NEAR(y[1000 - k], y[1000 + k], 1e-9);
  const auto one_way = filter_forward(f, x);
  const auto delayed = std::max_element(one_way.begin(), one_way.end()) - one_way.begin();
  EXPECT_GT(delayed, 1005);
}

// Tests that filtfilt squares the magnitude: a sine at the corner comes out
// as exactly half of itself (|H|^2 = 1/2, zero phase, so y = x/2 sample by
// sample in the steady middle). Tolerance 1e-6: end transients of the odd
// reflection decay as exp(-t fc) and are far below that 2000 samples in.
TEST(Filtfilt, SquaresTheMagnitude) {
  const double fc = 20;
  std::vector<double> x(5000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = std::sin(2 * std::numbers::pi * fc * static_cast<double>(i) / kFs + 0.3);
  }
  const auto y = filtfilt(butterworth_lowpass(4, fc, kFs), x);
  for (std::size_t i = 2000; i < 3000; ++i) ASSERT_NEAR(y[i], 0.5 * x[i], 1e-6) << i;
}

// Feeds x to a StreamingFiltfilt in pieces of `piece` samples.
std::vector<double> streamed(const SosFilter& f, const std::vector<double>& x, std::size_t piece) {
  StreamingFiltfilt s(f);
  std::vector<double> y;
  for (std::size_t i = 0; i < x.size(); i += piece) {
    s.push(std::span<const double>(x).subspan(i, std::min(piece, x.size() - i)), y);
  }
  s.finish(y);
  return y;
}

std::vector<double> random_signal(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 1);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = 10 + std::sin(0.001 * static_cast<double>(i)) + noise(rng);
  return x;
}

// Tests the block-wise zero-phase filter against whole-signal filtfilt on a
// random signal across many block boundaries (257-sample pieces, so chunk
// ends fall at arbitrary places): equal within 1e-9 of the signal's scale.
// The only difference is the backward pass's start at the end of each chunk,
// whose effect has decayed by 1e-20 after the margin; 1e-9 leaves room for
// rounding only. The last chunk runs exactly the whole-signal operations.
TEST(StreamingFiltfilt, EqualsWholeSignalFiltfiltAcrossBlocks) {
  const std::vector<double> x = random_signal(60000, 7);
  for (const SosFilter& f : {butterworth_lowpass(4, 50, 2000), butterworth_lowpass(8, 20, 500),
                             butterworth_bandpass(4, 0.4, 10, 200)}) {
    const std::vector<double> whole = filtfilt(f, x);
    for (const std::size_t piece : {std::size_t{257}, std::size_t{1}, std::size_t{100000}}) {
      const std::vector<double> y = streamed(f, x, piece);
      ASSERT_EQ(y.size(), x.size());
      double worst = 0;
      for (std::size_t i = 0; i < x.size(); ++i) worst = std::max(worst, std::abs(y[i] - whole[i]));
      EXPECT_LT(worst, 1e-9 * 10) << "piece " << piece;
      EXPECT_EQ(y.back(), whole.back());  // last chunk: the same operations
    }
  }
}

// Tests a signal shorter than the end padding: whole-signal filtfilt (with its
// capped pad) is used, bit-identical.
TEST(StreamingFiltfilt, ShortSignalIsExact) {
  const SosFilter f = butterworth_lowpass(4, 50, 2000);
  const std::vector<double> x = random_signal(40, 3);
  EXPECT_EQ(streamed(f, x, 7), filtfilt(f, x));
  EXPECT_TRUE(streamed(f, {}, 7).empty());
}

// Tests the margin: the slowest pole of a 4th-order 50 Hz low-pass at 2 kHz
// has radius r = |exp(s T)| with Re s = -2 pi 50 sin(pi/8) (analog pole,
// bilinear warping changes it by < 1 %), so r^n = 1e-20 needs n ~ 46/0.1203 =
// 383 samples; times 1.5 plus 16 gives ~590. Checked within 3 %.
TEST(StreamingFiltfilt, MarginFollowsSlowestPole) {
  const double sigma = 2 * std::numbers::pi * 50 * std::sin(std::numbers::pi / 8) / 2000;
  const double expected = 1.5 * std::log(1e20) / sigma + 16;
  EXPECT_NEAR(static_cast<double>(settling_samples(butterworth_lowpass(4, 50, 2000), 1e-20)),
              expected, 0.03 * expected);
}

}  // namespace
}  // namespace railval::assessment
