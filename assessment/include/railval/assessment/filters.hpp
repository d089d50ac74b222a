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
#include <cstddef>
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

// filtfilt() of a signal that arrives in pieces, in memory bounded by the
// filter (not by the signal's length). The forward pass runs causally across
// pieces, exactly as filtfilt() runs it. The backward pass runs over chunks
// of the forward output, each extended by `margin` samples of forward output
// beyond its end; the backward pass starts there in the steady state of that
// sample, and the error of that start decays as r^margin, r the largest pole
// radius. The default margin is settling_samples(filter, 1e-20), so the
// outputs equal whole-signal filtfilt() to rounding. The signal's true ends are handled exactly
// as filtfilt() does (odd reflection over `pad`, steady-state start); the
// last chunk is bit-identical to filtfilt().
//
//   StreamingFiltfilt f(filter);
//   std::vector<double> y;
//   for (each piece x) f.push(x, y);   // appends the outputs that are final
//   f.finish(y);                       // y == filtfilt(filter, whole x)
class StreamingFiltfilt {
 public:
  explicit StreamingFiltfilt(const SosFilter& filter, std::size_t pad = 0, std::size_t margin = 0);
  // Appends to `out` the filtered values of the next samples that are final.
  void push(std::span<const double> x, std::vector<double>& out);
  // End of signal: appends the remaining filtered values.
  void finish(std::vector<double>& out);
  std::size_t margin() const { return margin_; }
  // Samples held back at most (output delay), independent of the signal length.
  std::size_t max_delay() const { return margin_ + chunk_ + pad_ + 1; }

 private:
  struct State {
    double z1 = 0, z2 = 0;
  };
  void start();
  double forward(double x);
  void backward_chunk(bool last, std::vector<double>& out);

  SosFilter filter_;
  std::size_t pad_ = 0;
  std::size_t margin_ = 0;
  std::size_t chunk_ = 0;
  bool started_ = false;
  bool finished_ = false;
  std::vector<double> head_;     // raw samples before the start (pad + 1 needed)
  std::vector<double> tail_;     // last pad + 1 raw samples (end reflection)
  std::vector<State> state_;     // forward state per section
  std::vector<double> fwd_;      // forward output not yet finalised
  std::vector<double> scratch_;  // backward pass
};

// Samples after which the slowest pole of `filter` has decayed by `ratio`
// (r^n <= ratio), times 1.5 and plus 16 for the polynomial factor of the
// cascade's transient.
std::size_t settling_samples(const SosFilter& filter, double ratio);

}  // namespace railval::assessment
