#include "railval/validation/spectrum.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

namespace railval::validation {
namespace {

// Below 8 samples a Hann segment has too few bins to be a spectrum.
constexpr std::size_t kMinSegment = 8;
// 2^26 samples per segment is beyond any resolution a record can support.
constexpr std::size_t kMaxSegment = std::size_t{1} << 26;

}  // namespace

std::string WelchOptions::validate() const {
  if (segment_samples > 0) {
    if (segment_samples < kMinSegment || !std::has_single_bit(segment_samples) ||
        segment_samples > kMaxSegment) {
      return fmt::format("segment_samples: expected a power of two in [{}, {}], got {}",
                         kMinSegment, kMaxSegment, segment_samples);
    }
    return {};
  }
  if (!(resolution_Hz > 0) || !std::isfinite(resolution_Hz)) {
    return fmt::format("resolution_Hz: expected a finite number > 0, got {}", resolution_Hz);
  }
  return {};
}

double Spectrum::total_power() const {
  double sum = 0;
  for (double p : psd) sum += p;
  return sum * resolution_Hz;
}

std::string Spectrum::brief() const {
  const auto peak = std::max_element(psd.begin(), psd.end());
  return fmt::format(
      "Welch PSD: {} segments of {} samples, df {:.4g} Hz, power {:.6g}, peak at {:.4g} Hz",
      segments, segment_samples, resolution_Hz, total_power(),
      peak == psd.end() ? 0.0 : frequency_Hz[static_cast<std::size_t>(peak - psd.begin())]);
}

Spectrum welch_psd(std::span<const double> samples, double sample_rate_Hz,
                   const WelchOptions& options, std::string_view name) {
  if (!(sample_rate_Hz > 0) || !std::isfinite(sample_rate_Hz)) {
    throw std::invalid_argument(
        fmt::format("spectrum of '{}': sample rate: expected a finite number > 0 Hz, got {}", name,
                    sample_rate_Hz));
  }
  if (const std::string bad = options.validate(); !bad.empty()) {
    throw std::invalid_argument(fmt::format("spectrum of '{}': {}", name, bad));
  }
  std::size_t length = options.segment_samples;
  if (length == 0) {
    const double wanted = std::ceil(sample_rate_Hz / options.resolution_Hz - 1e-9);
    if (wanted > static_cast<double>(kMaxSegment)) {
      throw std::invalid_argument(fmt::format(
          "spectrum of '{}': resolution {} Hz at {} Hz: expected at most {} samples per segment, "
          "got {}",
          name, options.resolution_Hz, sample_rate_Hz, kMaxSegment, wanted));
    }
    length = std::max(kMinSegment, std::bit_ceil(static_cast<std::size_t>(wanted)));
  }
  const double df = sample_rate_Hz / static_cast<double>(length);
  if (samples.size() < length) {
    throw std::invalid_argument(fmt::format(
        "spectrum of '{}': expected at least {} samples (one segment for a resolution of {:.4g} "
        "Hz), got {}",
        name, length, df, samples.size()));
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!std::isfinite(samples[i])) {
      throw std::invalid_argument(fmt::format(
          "spectrum of '{}': sample {}: expected a finite number, got {}", name, i, samples[i]));
    }
  }

  // Periodic Hann window: its 50 %-overlapped copies sum to a constant, so
  // every sample weighs alike in the average.
  std::vector<double> window(length);
  double window_power = 0;  // sum w²
  for (std::size_t n = 0; n < length; ++n) {
    window[n] = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(n) /
                                     static_cast<double>(length));
    window_power += window[n] * window[n];
  }

  Spectrum out;
  out.sample_rate_Hz = sample_rate_Hz;
  out.resolution_Hz = df;
  out.segment_samples = length;
  const std::size_t bins = length / 2 + 1;
  out.psd.assign(bins, 0.0);
  out.frequency_Hz.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) out.frequency_Hz[k] = static_cast<double>(k) * df;

  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<double> segment(length);
  std::vector<std::complex<double>> spectrum;
  const std::size_t hop = length / 2;
  for (std::size_t start = 0; start + length <= samples.size(); start += hop) {
    double mean = 0;
    for (std::size_t n = 0; n < length; ++n) mean += samples[start + n];
    mean /= static_cast<double>(length);
    for (std::size_t n = 0; n < length; ++n) segment[n] = window[n] * (samples[start + n] - mean);
    fft.fwd(spectrum, segment);
    for (std::size_t k = 0; k < bins; ++k) out.psd[k] += std::norm(spectrum[k]);
    ++out.segments;
  }
  // Two-sided density |X_k|² / (fs sum w²) integrates (sum over all L bins
  // times df) to sum (w x)² / sum w² by the DFT's Parseval theorem; the
  // one-sided density doubles every bin but DC and Nyquist, whose mirror is
  // themselves.
  const double scale = 1.0 / (sample_rate_Hz * window_power * static_cast<double>(out.segments));
  for (std::size_t k = 0; k < bins; ++k) {
    out.psd[k] *= (k == 0 || k == bins - 1) ? scale : 2 * scale;
  }
  return out;
}

double band_power(const Spectrum& spectrum, double f1_Hz, double f2_Hz) {
  if (!(f1_Hz >= 0) || !(f2_Hz >= f1_Hz) || !std::isfinite(f2_Hz)) {
    throw std::invalid_argument(fmt::format(
        "band power: expected 0 <= f1 <= f2 (finite), got f1 {} Hz, f2 {} Hz", f1_Hz, f2_Hz));
  }
  double sum = 0;
  for (std::size_t k = 0; k < spectrum.psd.size(); ++k) {
    if (spectrum.frequency_Hz[k] >= f1_Hz && spectrum.frequency_Hz[k] <= f2_Hz) {
      sum += spectrum.psd[k];
    }
  }
  return sum * spectrum.resolution_Hz;
}

}  // namespace railval::validation
