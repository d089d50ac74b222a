#include "railval/assessment/filters.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace railval::assessment {
namespace {

using Complex = std::complex<double>;

void check_corner(int order, double fc_hz, double fs_hz) {
  if (order < 1) throw std::invalid_argument("Butterworth order must be >= 1");
  if (!(fs_hz > 0) || !(fc_hz > 0) || !(fc_hz < fs_hz / 2)) {
    throw std::invalid_argument("Butterworth corner " + std::to_string(fc_hz) +
                                " Hz must lie in (0, fs/2) for fs = " + std::to_string(fs_hz) +
                                " Hz");
  }
}

// Bilinear map of an analog pole s (rad/s) to the z plane at sample rate fs.
Complex bilinear(Complex s, double fs_hz) { return (2 * fs_hz + s) / (2 * fs_hz - s); }

// Analog Butterworth design: poles of the unit prototype scaled to the
// pre-warped corner (low-pass) or inverted (high-pass), mapped by the
// bilinear transform; all zeros at z = -1 (low-pass) or z = +1 (high-pass).
SosFilter butterworth(int order, double fc_hz, double fs_hz, bool highpass) {
  check_corner(order, fc_hz, fs_hz);
  const double warped = 2 * fs_hz * std::tan(std::numbers::pi * fc_hz / fs_hz);  // [rad/s]
  SosFilter filter;
  filter.lowest_corner_hz = fc_hz;
  filter.fs_hz = fs_hz;
  const double zero = highpass ? 1.0 : -1.0;
  auto analog = [&](Complex prototype) {
    return highpass ? warped / prototype : warped * prototype;
  };
  // Conjugate pairs: prototype poles exp(i pi (2k + n - 1) / (2n)), k = 1 .. n/2.
  for (int k = 1; k <= order / 2; ++k) {
    const double angle = std::numbers::pi * (2.0 * k + order - 1) / (2.0 * order);
    const Complex z = bilinear(analog(std::polar(1.0, angle)), fs_hz);
    Biquad q;
    q.a1 = -2 * z.real();
    q.a2 = std::norm(z);
    // Unit gain at DC (low-pass) or Nyquist (high-pass), where |b(z)| = 4.
    const double gain = highpass ? (1 - q.a1 + q.a2) / 4 : (1 + q.a1 + q.a2) / 4;
    q.b0 = gain;
    q.b1 = -2 * zero * gain;
    q.b2 = gain;
    filter.sections.push_back(q);
  }
  if (order % 2 == 1) {
    const Complex z = bilinear(analog(Complex(-1, 0)), fs_hz);
    Biquad q;
    q.a1 = -z.real();
    const double gain = highpass ? (1 - q.a1) / 2 : (1 + q.a1) / 2;
    q.b0 = gain;
    q.b1 = -zero * gain;
    filter.sections.push_back(q);
  }
  return filter;
}

// Runs the cascade over x in place, each section starting from state (z1, z2).
void run(const SosFilter& filter, std::vector<double>& x, double initial_input) {
  double u0 = initial_input;  // steady input of the current section
  for (const Biquad& q : filter.sections) {
    // Steady state for a constant input u0: y = G u0.
    const double g = (q.b0 + q.b1 + q.b2) / (1 + q.a1 + q.a2);
    const double y0 = g * u0;
    double z2 = q.b2 * u0 - q.a2 * y0;
    double z1 = q.b1 * u0 - q.a1 * y0 + z2;
    for (double& v : x) {  // direct form II transposed
      const double in = v;
      const double out = q.b0 * in + z1;
      z1 = q.b1 * in - q.a1 * out + z2;
      z2 = q.b2 * in - q.a2 * out;
      v = out;
    }
    u0 = y0;
  }
}

}  // namespace

Complex SosFilter::response(double f_hz, double fs) const {
  const Complex z1 = std::polar(1.0, -2 * std::numbers::pi * f_hz / fs);  // z^-1
  Complex h(1, 0);
  for (const Biquad& q : sections) {
    h *= (q.b0 + q.b1 * z1 + q.b2 * z1 * z1) / (1.0 + q.a1 * z1 + q.a2 * z1 * z1);
  }
  return h;
}

SosFilter butterworth_lowpass(int order, double fc_hz, double fs_hz) {
  return butterworth(order, fc_hz, fs_hz, false);
}

SosFilter butterworth_highpass(int order, double fc_hz, double fs_hz) {
  return butterworth(order, fc_hz, fs_hz, true);
}

SosFilter butterworth_bandpass(int order, double f_low_hz, double f_high_hz, double fs_hz) {
  if (!(f_low_hz < f_high_hz)) {
    throw std::invalid_argument("band-pass needs f_low < f_high");
  }
  SosFilter filter = butterworth_highpass(order, f_low_hz, fs_hz);
  const SosFilter low = butterworth_lowpass(order, f_high_hz, fs_hz);
  filter.sections.insert(filter.sections.end(), low.sections.begin(), low.sections.end());
  return filter;
}

std::vector<double> filter_forward(const SosFilter& filter, std::span<const double> x) {
  std::vector<double> y(x.begin(), x.end());
  // Zero initial state: a steady input of 0.
  run(filter, y, 0.0);
  return y;
}

std::vector<double> filtfilt(const SosFilter& filter, std::span<const double> x, std::size_t pad) {
  const std::size_t n = x.size();
  if (n < 2) return {x.begin(), x.end()};
  if (pad == 0) {
    const std::size_t minimum = 3 * (2 * filter.sections.size() + 1);
    const double periods =
        filter.lowest_corner_hz > 0 ? 3 * filter.fs_hz / filter.lowest_corner_hz : 0;
    pad = std::max(minimum, static_cast<std::size_t>(std::ceil(periods)));
  }
  pad = std::min(pad, n - 1);
  // Odd reflection keeps value and slope continuous at both ends.
  std::vector<double> ext;
  ext.reserve(n + 2 * pad);
  for (std::size_t k = pad; k >= 1; --k) ext.push_back(2 * x[0] - x[k]);
  ext.insert(ext.end(), x.begin(), x.end());
  for (std::size_t k = 1; k <= pad; ++k) ext.push_back(2 * x[n - 1] - x[n - 1 - k]);

  run(filter, ext, ext.front());
  std::reverse(ext.begin(), ext.end());
  run(filter, ext, ext.front());
  std::reverse(ext.begin(), ext.end());
  return {ext.begin() + static_cast<std::ptrdiff_t>(pad),
          ext.begin() + static_cast<std::ptrdiff_t>(pad + n)};
}

std::size_t settling_samples(const SosFilter& filter, double ratio) {
  double r = 0;  // largest pole radius
  for (const Biquad& q : filter.sections) {
    const double disc = q.a1 * q.a1 - 4 * q.a2;
    if (disc < 0) {
      r = std::max(r, std::sqrt(q.a2));  // complex pair: |z|^2 = a2
    } else {
      const double s = std::sqrt(disc);
      r = std::max({r, std::abs((-q.a1 + s) / 2), std::abs((-q.a1 - s) / 2)});
    }
  }
  if (!(r > 0)) return 16;
  if (!(r < 1)) throw std::invalid_argument("filter is not stable (pole radius >= 1)");
  return static_cast<std::size_t>(std::ceil(1.5 * std::log(ratio) / std::log(r))) + 16;
}

StreamingFiltfilt::StreamingFiltfilt(const SosFilter& filter, std::size_t pad, std::size_t margin)
    : filter_(filter), pad_(pad), margin_(margin) {
  if (pad_ == 0) {
    const std::size_t minimum = 3 * (2 * filter.sections.size() + 1);
    const double periods =
        filter.lowest_corner_hz > 0 ? 3 * filter.fs_hz / filter.lowest_corner_hz : 0;
    pad_ = std::max(minimum, static_cast<std::size_t>(std::ceil(periods)));
  }
  if (margin_ == 0) margin_ = settling_samples(filter, 1e-20);
  chunk_ = std::max<std::size_t>(margin_, 4096);
}

double StreamingFiltfilt::forward(double x) {
  double v = x;
  for (std::size_t k = 0; k < filter_.sections.size(); ++k) {
    const Biquad& q = filter_.sections[k];
    State& s = state_[k];
    const double out = q.b0 * v + s.z1;
    s.z1 = q.b1 * v - q.a1 * out + s.z2;
    s.z2 = q.b2 * v - q.a2 * out;
    v = out;
  }
  return v;
}

void StreamingFiltfilt::start() {
  // As filtfilt(): steady state for the first value of the odd reflection.
  const double first = 2 * head_[0] - head_[pad_];
  state_.assign(filter_.sections.size(), State{});
  double u0 = first;
  for (std::size_t k = 0; k < filter_.sections.size(); ++k) {
    const Biquad& q = filter_.sections[k];
    const double g = (q.b0 + q.b1 + q.b2) / (1 + q.a1 + q.a2);
    const double y0 = g * u0;
    state_[k].z2 = q.b2 * u0 - q.a2 * y0;
    state_[k].z1 = q.b1 * u0 - q.a1 * y0 + state_[k].z2;
    u0 = y0;
  }
  for (std::size_t k = pad_; k >= 1; --k) forward(2 * head_[0] - head_[k]);
  started_ = true;
}

void StreamingFiltfilt::backward_chunk(bool last, std::vector<double>& out) {
  // Backward pass over fwd_ from its end, starting in the steady state of
  // its last value (as filtfilt() starts on the reversed signal).
  const std::size_t n = fwd_.size();
  if (n == 0) return;
  scratch_.assign(fwd_.begin(), fwd_.end());
  double u0 = scratch_.back();
  for (const Biquad& q : filter_.sections) {
    const double g = (q.b0 + q.b1 + q.b2) / (1 + q.a1 + q.a2);
    const double y0 = g * u0;
    double z2 = q.b2 * u0 - q.a2 * y0;
    double z1 = q.b1 * u0 - q.a1 * y0 + z2;
    for (std::size_t i = n; i-- > 0;) {
      const double in = scratch_[i];
      const double o = q.b0 * in + z1;
      z1 = q.b1 * in - q.a1 * o + z2;
      z2 = q.b2 * in - q.a2 * o;
      scratch_[i] = o;
    }
    u0 = y0;
  }
  // The last call's fwd_ ends with the end reflection (pad_ values), not output.
  const std::size_t keep = last ? n - pad_ : n - margin_;
  out.insert(out.end(), scratch_.begin(), scratch_.begin() + static_cast<std::ptrdiff_t>(keep));
  fwd_.erase(fwd_.begin(), fwd_.begin() + static_cast<std::ptrdiff_t>(keep));
}

void StreamingFiltfilt::push(std::span<const double> x, std::vector<double>& out) {
  if (finished_) throw std::logic_error("StreamingFiltfilt: push after finish");
  std::size_t i = 0;
  if (!started_) {
    while (i < x.size() && head_.size() < pad_ + 1) head_.push_back(x[i++]);
    if (head_.size() < pad_ + 1) return;
    start();
    for (const double v : head_) {
      fwd_.push_back(forward(v));
      tail_.push_back(v);
    }
    head_.clear();
    head_.shrink_to_fit();
  }
  for (; i < x.size(); ++i) {
    fwd_.push_back(forward(x[i]));
    tail_.push_back(x[i]);
    if (tail_.size() >= 2 * (pad_ + 1)) {
      tail_.erase(tail_.begin(), tail_.end() - static_cast<std::ptrdiff_t>(pad_ + 1));
    }
    if (fwd_.size() >= margin_ + chunk_) backward_chunk(false, out);
  }
}

void StreamingFiltfilt::finish(std::vector<double>& out) {
  if (finished_) return;
  finished_ = true;
  if (!started_) {  // shorter than pad + 1: filtfilt() caps the pad
    const std::vector<double> y = filtfilt(filter_, head_, pad_);
    out.insert(out.end(), y.begin(), y.end());
    head_.clear();
    return;
  }
  const std::size_t m = tail_.size();  // >= pad + 1
  const double last = tail_[m - 1];
  for (std::size_t k = 1; k <= pad_; ++k) fwd_.push_back(forward(2 * last - tail_[m - 1 - k]));
  backward_chunk(true, out);
}

}  // namespace railval::assessment
