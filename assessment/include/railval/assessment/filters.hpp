#pragma once
// Butterworth IIR filters designed by the bilinear transform (with the corner
// frequency pre-warped, so the digital magnitude at the corner is exactly
// 1/sqrt(2) = -3.01 dB) and applied zero-phase (forward, then backward, as
// MATLAB/scipy filtfilt). Zero-phase matters because an index is located at
// its governing sample: a one-way filter would shift every peak in time.
//
// A forward-backward pass squares the magnitude: the filtfilt corner is at
// -6.02 dB of the designed filter. The design functions return the one-way
// filter; the docs state which is applied.

#include <complex>
#include <span>
#include <vector>

namespace railval::assessment {

// One second-order section, a0 = 1: y = b0 x + b1 x[-1] + b2 x[-2] - a1 y[-1] - a2 y[-2].
// A first-order section has b2 = a2 = 0.
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0;
  double a1 = 0, a2 = 0;
};

// Cascade of sections (order n → ceil(n/2) sections).
struct SosFilter {
  std::vector<Biquad> sections;
  double lowest_corner_hz = 0;  // sets filtfilt's default padding
  double fs_hz = 0;             // sample rate the filter was designed for [Hz]
  // Complex frequency response at f [Hz] for the sample rate fs [Hz] (one pass).
  std::complex<double> response(double f_hz, double fs_hz) const;
};

// Order-n Butterworth low-pass / high-pass with corner fc [Hz] at sample
// rate fs [Hz]; requires 0 < fc < fs/2 and 1 <= n (std::invalid_argument otherwise).
SosFilter butterworth_lowpass(int order, double fc_hz, double fs_hz);
SosFilter butterworth_highpass(int order, double fc_hz, double fs_hz);
// Band-pass as a high-pass at f_low followed by a low-pass at f_high, each of
// the given order (valid for the well-separated corners of ride filtering).
SosFilter butterworth_bandpass(int order, double f_low_hz, double f_high_hz, double fs_hz);

// One causal pass (initial state zero).
std::vector<double> filter_forward(const SosFilter& filter, std::span<const double> x);

// Zero-phase forward-backward filtering. The ends are extended by odd
// reflection (2 x[0] - x[k]) over `pad` samples and each section starts in
// its steady state for the first padded value, so a constant input comes out
// unchanged (no start-up transient). pad = 0 chooses 3 periods of the lowest
// corner, at least 3 (2 n_sections + 1), at most x.size() - 1.
std::vector<double> filtfilt(const SosFilter& filter, std::span<const double> x,
                             std::size_t pad = 0);

}  // namespace railval::assessment
