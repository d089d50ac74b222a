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

}  // namespace railval::assessment
