#include "railval/assessment/sperling.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/FFT>

namespace railval::assessment {

double sperling_weighting(double f, SperlingDirection direction) {
  if (direction == SperlingDirection::kVertical) {
    if (f < 5.9) return 0.325 * f * f;
    if (f < 20) return 400 / (f * f);
    return 1;
  }
  if (f < 5.4) return 0.8 * f * f;
  if (f < 26) return 650 / (f * f);
  return 1;
}

double sperling_of_sine(double amplitude, double f_hz, SperlingDirection direction) {
  return kSperlingCoefficientSI *
         std::pow(amplitude * amplitude * amplitude * sperling_weighting(f_hz, direction) / f_hz,
                  0.1);
}

double sperling_window(std::span<const double> acc, double fs_hz, SperlingDirection direction,
                       const SperlingSettings& settings) {
  const std::size_t n = acc.size();
  if (n < 2) throw std::invalid_argument("Sperling window needs at least 2 samples");
  double mean = 0;
  for (double v : acc) mean += v;
  mean /= static_cast<double>(n);
  std::vector<double> x(n);
  double window_sum = 0;     // Σw (coherent gain N·mean(w))
  double window_sum_sq = 0;  // Σw² (energy gain N·mean(w²))
  for (std::size_t k = 0; k < n; ++k) {
    // Periodic Hann (DFT-even): a bin-centred sine leaks exactly A/2 into each neighbour.
    const double w = settings.window == WindowFunction::kHann
                         ? 0.5 * (1 - std::cos(2 * std::numbers::pi * static_cast<double>(k) /
                                               static_cast<double>(n)))
                         : 1.0;
    window_sum += w;
    window_sum_sq += w * w;
    x[k] = w * (acc[k] - mean);
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, x);
  // Divisor of 2|X|: N (none), Σw = N mean(w) (coherent), or
  // sqrt(N Σw²) = N sqrt(mean(w²)) (energy).
  double scale = static_cast<double>(n);
  if (settings.amplitude_correction == AmplitudeCorrection::kCoherent) {
    scale = window_sum;
  } else if (settings.amplitude_correction == AmplitudeCorrection::kEnergy) {
    scale = std::sqrt(static_cast<double>(n) * window_sum_sq);
  }
  const double df = fs_hz / static_cast<double>(n);
  double sum = 0;  // sum of A^3 F(f) / f
  for (std::size_t k = 1; 2 * k < n; ++k) {
    const double f = static_cast<double>(k) * df;
    if (f < settings.f_min_hz || f > settings.f_max_hz) continue;
    const double a = 2 * std::abs(spectrum[k]) / scale;  // single-sided peak [m/s^2]
    sum += a * a * a * sperling_weighting(f, direction) / f;
  }
  return kSperlingCoefficientSI * std::pow(sum, 0.1);
}

SperlingWindows sperling_windows(std::span<const double> acc, double fs_hz,
                                 SperlingDirection direction, const SperlingSettings& settings) {
  if (!(fs_hz / 2 > settings.f_max_hz)) {
    throw std::invalid_argument("sample rate " + std::to_string(fs_hz) +
                                " Hz cannot resolve the Sperling band up to " +
                                std::to_string(settings.f_max_hz) + " Hz (needs fs/2 > f_max)");
  }
  SperlingWindows out;
  out.window_samples = static_cast<std::size_t>(std::llround(settings.window_s * fs_hz));
  if (out.window_samples < 2 || out.window_samples > acc.size()) {
    throw std::invalid_argument("record of " + std::to_string(acc.size()) +
                                " samples is shorter than one Sperling window of " +
                                std::to_string(settings.window_s) + " s (" +
                                std::to_string(out.window_samples) + " samples)");
  }
  const double hop = std::round(static_cast<double>(out.window_samples) * (1 - settings.overlap));
  out.hop_samples = std::max<std::size_t>(1, static_cast<std::size_t>(hop));
  for (std::size_t start = 0; start + out.window_samples <= acc.size(); start += out.hop_samples) {
    out.w.push_back(
        sperling_window(acc.subspan(start, out.window_samples), fs_hz, direction, settings));
    out.centre.push_back(start + out.window_samples / 2);
  }
  return out;
}

}  // namespace railval::assessment
