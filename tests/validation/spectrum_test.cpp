#include "railval/validation/spectrum.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace railval::validation {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<double> sine(double amplitude, double f_Hz, double fs_Hz, std::size_t n,
                         double phase = 0.3) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = amplitude * std::sin(2 * kPi * f_Hz * static_cast<double>(i) / fs_Hz + phase);
  return x;
}

std::vector<double> white_noise(double sigma, std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma);
  std::vector<double> x(n);
  for (double& v : x) v = normal(rng);
  return x;
}

std::size_t peak_bin(const Spectrum& s) {
  return static_cast<std::size_t>(std::max_element(s.psd.begin(), s.psd.end()) - s.psd.begin());
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

// Tests a sine of amplitude A on a bin (10 Hz, df = 1 Hz): every segment holds
// whole periods, so its mean is 0 and sum w² sin² = (A²/2) sum w² exactly (w²
// of the periodic Hann has harmonics up to 2, the sine's square at 20 bins):
// the PSD integrates to A²/2 up to rounding (1e-12), and its power lies in
// the bins 9, 10, 11 (the periodic Hann's transform is 3 bins wide).
TEST(Spectrum, SineOnABinIntegratesToHalfTheSquaredAmplitude) {
  const double A = 3.0, fs = 256.0;
  WelchOptions options;
  options.segment_samples = 256;
  const Spectrum s = welch_psd(sine(A, 10.0, fs, 256 * 40), fs, options, "W1.L.Q_kN");
  EXPECT_EQ(s.segments, 79u);  // (10240 - 256) / 128 + 1
  EXPECT_EQ(s.resolution_Hz, 1.0);
  EXPECT_NEAR(s.total_power(), A * A / 2, 1e-12 * A * A);
  EXPECT_EQ(s.frequency_Hz[peak_bin(s)], 10.0);
  EXPECT_NEAR(band_power(s, 9.0, 11.0), A * A / 2, 1e-12 * A * A);
  EXPECT_NEAR(band_power(s, 0.0, 8.5) + band_power(s, 11.5, 128.0), 0.0, 1e-12 * A * A);
  EXPECT_NE(s.brief().find("peak at 10 Hz"), std::string::npos) << s.brief();
}

// Tests a sine between bins (10.3 Hz): the peak is the nearest bin (within
// df/2) and the PSD still integrates to A²/2 within 0.2 %: each segment's
// mean (at most A/(pi * 10.3 periods)) removed adds at most 2 mean²/A² =
// 0.19 % of A²/2; the window's leakage of sin² at 20.6 bins is < 1e-5.
TEST(Spectrum, SineBetweenBinsPeaksAtTheNearestBinAndKeepsItsPower) {
  const double A = 2.0, fs = 256.0;
  WelchOptions options;
  options.resolution_Hz = 1.0;
  const Spectrum s = welch_psd(sine(A, 10.3, fs, 256 * 40), fs, options);
  EXPECT_EQ(s.segment_samples, 256u);
  EXPECT_LE(std::abs(s.frequency_Hz[peak_bin(s)] - 10.3), s.resolution_Hz / 2);
  EXPECT_NEAR(s.total_power(), A * A / 2, 0.002 * A * A / 2);
  // The main lobe (±2 bins around 10.3 Hz) holds nearly all of it: the Hann
  // side lobes fall off as 1/k³, below 1 % beyond it.
  EXPECT_NEAR(band_power(s, 8.0, 12.5), A * A / 2, 0.01 * A * A / 2);
}

// Tests Parseval: the PSD integrates exactly (to rounding, 1e-12 relative) to
// the mean over the 50 %-overlapped segments of sum (w (x - mean))² / sum w²,
// computed here directly without an FFT, on noise with an offset.
TEST(Spectrum, IntegralEqualsTheWindowedMeanSquareOfTheSegments) {
  const std::size_t L = 512;
  std::vector<double> x = white_noise(1.5, 20000, 7);
  for (double& v : x) v += 4.0;
  WelchOptions options;
  options.segment_samples = L;
  const Spectrum s = welch_psd(x, 200.0, options);
  double expected = 0, window_power = 0;
  std::size_t segments = 0;
  for (std::size_t n = 0; n < L; ++n) {
    const double w = 0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(n) / L);
    window_power += w * w;
  }
  for (std::size_t start = 0; start + L <= x.size(); start += L / 2, ++segments) {
    double mean = 0;
    for (std::size_t n = 0; n < L; ++n) mean += x[start + n];
    mean /= L;
    for (std::size_t n = 0; n < L; ++n) {
      const double w = 0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(n) / L);
      expected += w * w * (x[start + n] - mean) * (x[start + n] - mean);
    }
  }
  expected /= window_power * static_cast<double>(segments);
  EXPECT_EQ(s.segments, segments);
  EXPECT_NEAR(s.total_power(), expected, 1e-12 * expected);
  EXPECT_NEAR(band_power(s, 0.0, 100.0), s.total_power(), 1e-12 * expected);
}

// Tests that the PSD of white noise integrates to its variance: within 1 % of
// the sample variance for N = 2^16. The 50 %-overlapped Hann² weights vary
// by ±33 % along the record, so the two differ by a weighted sum of (x² - s²)
// of relative std 0.24 sqrt(2/N) = 0.13 %, and the segment means take 1/L =
// 0.1 % of it: 1 % is over 5 sigma.
TEST(Spectrum, WhiteNoiseIntegratesToItsVariance) {
  const std::vector<double> x = white_noise(2.0, 1 << 16, 11);
  double mean = 0, var = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  for (double v : x) var += (v - mean) * (v - mean);
  var /= static_cast<double>(x.size() - 1);
  WelchOptions options;
  options.segment_samples = 1024;
  const Spectrum s = welch_psd(x, 500.0, options);
  EXPECT_NEAR(s.total_power(), var, 0.01 * var);
}

// Tests the level of white noise, sigma²/(fs/2), and Welch's variance
// reduction. N = 2^16, L = 256: K = 511 segments. One bin's estimate has
// relative std s_b = sqrt((1 + 2 rho²)/K) = 0.0455 (Welch 1967) with the
// overlap correlation of 50 %-overlapped Hann segments rho = sum over the
// overlap of w(n) w(n + L/2) / sum w² = 1/6 (Harris 1978, Proc. IEEE 66,
// table 1: 16.7 %). The mean over the 124 bins 3..126 (bins 0-2 feel the
// mean removal, the Nyquist bin is half scaled) has relative std
// s_b sqrt(1.94/124) = 0.57 % (neighbouring Hann bins' powers correlate by
// (0.25/0.375)² = 0.44, the next by 0.03): 2.5 % is 4.4 sigma. Each bin lies
// within 5 s_b; the bins' spread is s_b within ±30 % (~3.4 sigma for the
// ~64 independent bins).
TEST(Spectrum, WhiteNoiseLevelAndWelchVarianceReduction) {
  const double sigma = 0.8, fs = 100.0;
  const std::vector<double> x = white_noise(sigma, 1 << 16, 3);
  WelchOptions options;
  options.resolution_Hz = fs / 256;
  const Spectrum s = welch_psd(x, fs, options);
  ASSERT_EQ(s.segment_samples, 256u);
  ASSERT_EQ(s.segments, 511u);
  const double level = sigma * sigma / (fs / 2);
  const double s_b = std::sqrt((1 + 2.0 / 36) / 511);
  double sum = 0, sum_sq = 0;
  std::size_t count = 0;
  for (std::size_t k = 3; k <= 126; ++k, ++count) {
    EXPECT_NEAR(s.psd[k], level, 5 * s_b * level) << "bin " << k;
    sum += s.psd[k];
    sum_sq += s.psd[k] * s.psd[k];
  }
  const double mean = sum / static_cast<double>(count);
  EXPECT_NEAR(mean, level, 0.025 * level);
  const double spread = std::sqrt((sum_sq - sum * mean) / static_cast<double>(count - 1)) / mean;
  EXPECT_NEAR(spread, s_b, 0.3 * s_b);
}

// Tests the segment length from a resolution: the smallest power of two L
// with fs/L <= resolution (100 Hz at 0.5 Hz: 200 -> 256; at 0.39 Hz: 256.4 -> 512).
TEST(Spectrum, SegmentLengthFromTheResolution) {
  const std::vector<double> x = white_noise(1.0, 4096, 1);
  WelchOptions options;
  EXPECT_EQ(welch_psd(x, 100.0, options).segment_samples, 256u);  // default 0.5 Hz
  options.resolution_Hz = 0.39;
  const Spectrum s = welch_psd(x, 100.0, options);
  EXPECT_EQ(s.segment_samples, 512u);
  EXPECT_EQ(s.resolution_Hz, 100.0 / 512);
  EXPECT_EQ(s.frequency_Hz.size(), 257u);
  EXPECT_EQ(s.frequency_Hz.back(), 50.0);
  EXPECT_EQ(s.segments, 15u);  // (4096 - 512) / 256 + 1
}

// Tests that unusable input is refused naming the signal and the figure.
TEST(Spectrum, BadInputIsRefused) {
  const std::vector<double> x = white_noise(1.0, 200, 1);
  EXPECT_NE(message_of([&] {
              welch_psd(x, 100.0, {}, "W2.R.P_kN");
            }).find("spectrum of 'W2.R.P_kN': expected at least 256 samples"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              welch_psd(x, 0.0, {}, "a");
            }).find("sample rate: expected a finite number > 0 Hz, got 0"),
            std::string::npos);
  EXPECT_NE(message_of([&] { welch_psd(x, -5.0); }).find("got -5"), std::string::npos);
  std::vector<double> with_nan = x;
  with_nan[17] = std::numeric_limits<double>::quiet_NaN();
  WelchOptions small;
  small.segment_samples = 64;
  EXPECT_NE(message_of([&] {
              welch_psd(with_nan, 100.0, small);
            }).find("sample 17: expected a finite number, got nan"),
            std::string::npos);
  WelchOptions bad;
  bad.segment_samples = 100;
  EXPECT_NE(bad.validate().find("segment_samples: expected a power of two"), std::string::npos);
  bad = {};
  bad.resolution_Hz = 0;
  EXPECT_NE(message_of([&] {
              welch_psd(x, 100.0, bad);
            }).find("resolution_Hz: expected a finite number > 0, got 0"),
            std::string::npos);
  const Spectrum s = welch_psd(x, 100.0, small);
  EXPECT_NE(message_of([&] { band_power(s, 5.0, 2.0); }).find("expected 0 <= f1 <= f2"),
            std::string::npos);
  EXPECT_NE(message_of([&] { band_power(s, -1.0, 2.0); }).find("got f1 -1 Hz"), std::string::npos);
}

}  // namespace
}  // namespace railval::validation
