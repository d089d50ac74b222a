#pragma once
// One-sided power spectral density by Welch's method (Welch 1967, IEEE Trans.
// Audio Electroacoust. AU-15:70–73): segments of L samples (a power of two),
// 50 % overlap, each with its mean removed and a periodic Hann window,
// periodograms averaged. Scaled so that the PSD integrates to the mean square
// of what was transformed (Parseval): for a stationary signal the variance.
// Also the power in a frequency band, for residuals between measured and
// computed spectra.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace railval::validation {

struct WelchOptions {
  // Frequency resolution wanted [Hz]: the segment is the smallest power of
  // two L with sample_rate / L <= resolution_Hz. 0.5 Hz separates carbody
  // modes (about 1 Hz) from bogie hunting (2–8 Hz) with 2 s segments.
  double resolution_Hz = 0.5;
  // > 0: the segment length [samples] itself, a power of two >= 8 (then
  // resolution_Hz is not used).
  std::size_t segment_samples = 0;

  // Empty when usable; else what is wrong
  // ("segment_samples: expected a power of two in [8, 67108864], got 100").
  std::string validate() const;
};

struct Spectrum {
  double sample_rate_Hz = 0.0;
  double resolution_Hz = 0.0;  // df = sample_rate / segment_samples [Hz]
  std::size_t segment_samples = 0;
  std::size_t segments = 0;          // averaged segments (samples after the last whole one unused)
  std::vector<double> frequency_Hz;  // k df, k = 0 .. L/2 [Hz]
  std::vector<double> psd;           // [signal unit² / Hz], one-sided

  // sum_k psd_k df [signal unit²]: the mean square of the mean-removed,
  // windowed segments (Parseval), an estimate of the variance.
  double total_power() const;
  // One line: segments, resolution, total power, frequency of the largest bin.
  std::string brief() const;
};

// Throws std::invalid_argument naming `name` for a non-positive or non-finite
// sample rate, options that do not validate, a non-finite sample, or fewer
// samples than one segment ("expected at least L samples (resolution df Hz),
// got n").
Spectrum welch_psd(std::span<const double> samples, double sample_rate_Hz,
                   const WelchOptions& options = {}, std::string_view name = "signal");

// Power in [f1_Hz, f2_Hz]: sum of psd_k df over the bins whose frequency lies
// in the band (both ends included) [signal unit²]. A band narrower than df
// may hold no bin (0). Throws std::invalid_argument unless 0 <= f1 <= f2.
double band_power(const Spectrum& spectrum, double f1_Hz, double f2_Hz);

}  // namespace railval::validation
