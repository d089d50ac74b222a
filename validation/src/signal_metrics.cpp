#include "railval/validation/signal_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

namespace railval::validation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A grid finer than this is a wrong grid_step (1e8 doubles = 800 MB per signal).
constexpr std::size_t kMaxGridPoints = 100'000'000;

void append(std::string& message, const std::string& line) {
  if (!message.empty()) message += "; ";
  message += line;
}

// Linear interpolation of `s` on x_i = start + i*step, the signal's abscissa
// taken as abscissa - offset. The grid lies within the (shifted) abscissa up to
// rounding, so t is clamped to [0, 1]; (1-t)v0 + t v1 returns a sample exactly
// where the grid meets it.
void interpolate(const SignalView& s, double offset, double start, double step, std::size_t n,
                 std::vector<double>& out) {
  out.resize(n);
  const auto& a = s.abscissa;
  const auto& v = s.value;
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = start + static_cast<double>(i) * step;
    while (j + 2 < a.size() && a[j + 1] - offset <= x) ++j;
    const double x0 = a[j] - offset, x1 = a[j + 1] - offset;
    const double t = std::clamp((x - x0) / (x1 - x0), 0.0, 1.0);
    out[i] = (1 - t) * v[j] + t * v[j + 1];
  }
}

double interpolate_at(const SignalView& s, double offset, double x) {
  std::vector<double> one;
  interpolate(s, offset, x, 0.0, 1, one);
  return one[0];
}

// Extremes of the linear interpolant of `s` (abscissa - offset) over [lo, hi].
Extremes extremes_over(const SignalView& s, double offset, double lo, double hi) {
  const double first = interpolate_at(s, offset, lo), last = interpolate_at(s, offset, hi);
  Extremes e{std::max(first, last), std::min(first, last), 0.0};
  for (std::size_t j = 0; j < s.abscissa.size(); ++j) {
    const double x = s.abscissa[j] - offset;
    if (x > lo && x < hi) {
      e.max = std::max(e.max, s.value[j]);
      e.min = std::min(e.min, s.value[j]);
    }
  }
  e.abs_max = std::max(std::abs(e.max), std::abs(e.min));
  return e;
}

// Trapezoidal weights on a uniform grid: step inside, step/2 at both ends.
double weight(std::size_t i, std::size_t n, double step) {
  return (i == 0 || i + 1 == n) ? step / 2 : step;
}

double trapezoid_mean(const std::vector<double>& x, double step) {
  double sum = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sum += weight(i, x.size(), step) * x[i];
  return sum / (static_cast<double>(x.size() - 1) * step);
}

double relative_error(double computed, double measured, std::string_view what,
                      std::string& message) {
  if (measured == 0) {
    append(message, fmt::format("relative error of {}: measured {} is 0", what, what));
    return kNaN;
  }
  return (computed - measured) / std::abs(measured);
}

std::string format_range(const SignalView& s, double offset) {
  return fmt::format("'{}' spans [{}, {}]", s.name, s.abscissa.front() - offset,
                     s.abscissa.back() - offset);
}

}  // namespace

void check_signal(const SignalView& s) {
  if (s.abscissa.size() != s.value.size()) {
    throw std::invalid_argument(
        fmt::format("signal '{}': abscissa and values differ in length: expected {} values, got {}",
                    s.name, s.abscissa.size(), s.value.size()));
  }
  if (s.abscissa.size() < 2) {
    throw std::invalid_argument(
        fmt::format("signal '{}': expected at least 2 points, got {}", s.name, s.abscissa.size()));
  }
  for (std::size_t i = 0; i < s.abscissa.size(); ++i) {
    if (!std::isfinite(s.abscissa[i])) {
      throw std::invalid_argument(
          fmt::format("signal '{}': abscissa at sample {}: expected a finite number, got {}",
                      s.name, i, s.abscissa[i]));
    }
    if (!std::isfinite(s.value[i])) {
      throw std::invalid_argument(
          fmt::format("signal '{}': value at sample {}: expected a finite number, got {}", s.name,
                      i, s.value[i]));
    }
    if (i > 0 && !(s.abscissa[i] > s.abscissa[i - 1])) {
      throw std::invalid_argument(fmt::format(
          "signal '{}': abscissa not strictly increasing at sample {}: expected > {}, got {}",
          s.name, i, s.abscissa[i - 1], s.abscissa[i]));
    }
  }
}

std::string CompareOptions::validate() const {
  if (!(grid_step >= 0) || !std::isfinite(grid_step)) {
    return fmt::format("grid_step: expected a finite number >= 0 (0: automatic), got {}",
                       grid_step);
  }
  if (grid_points == 1) {
    return "grid_points: expected 0 (automatic) or >= 2, got 1";
  }
  if (grid_step > 0 && grid_points > 0) {
    return fmt::format("grid_step and grid_points: expected at most one of them set, got {} and {}",
                       grid_step, grid_points);
  }
  if (!(max_shift >= 0) || !std::isfinite(max_shift)) {
    return fmt::format("max_shift: expected a finite number >= 0 (0: not estimated), got {}",
                       max_shift);
  }
  if (align && max_shift == 0) {
    return "align: expected max_shift > 0 to search the shift in, got max_shift 0";
  }
  return {};
}

CommonGrid resample_on_overlap(const SignalView& measured, const SignalView& computed,
                               const CompareOptions& options, double computed_shift) {
  if (const std::string bad = options.validate(); !bad.empty()) {
    throw std::invalid_argument("compare options: " + bad);
  }
  check_signal(measured);
  check_signal(computed);
  const double lo = std::max(measured.abscissa.front(), computed.abscissa.front() - computed_shift);
  const double hi = std::min(measured.abscissa.back(), computed.abscissa.back() - computed_shift);
  if (!(hi > lo)) {
    throw std::invalid_argument(
        fmt::format("no overlap: measured {}, computed {}{}: expected ranges that overlap",
                    format_range(measured, 0.0), format_range(computed, computed_shift),
                    computed_shift != 0 ? fmt::format(" (shifted by {})", computed_shift) : ""));
  }
  const double length = hi - lo;
  std::size_t n = 0;
  double step = 0;
  if (options.grid_points >= 2) {
    n = options.grid_points;
    step = length / static_cast<double>(n - 1);
  } else if (options.grid_step > 0) {
    step = options.grid_step;
    // Slack of 1e-9 steps keeps a last point that lies on hi up to rounding.
    const double steps = std::floor(length / step + 1e-9);
    if (steps < 1) {
      throw std::invalid_argument(fmt::format(
          "overlap [{}, {}] of '{}' and '{}': expected at least one grid step {}, got length {}",
          lo, hi, measured.name, computed.name, step, length));
    }
    n = steps >= static_cast<double>(kMaxGridPoints) ? kMaxGridPoints + 1
                                                     : static_cast<std::size_t>(steps) + 1;
  } else {
    const auto spacing = [](const SignalView& s) {
      return (s.abscissa.back() - s.abscissa.front()) / static_cast<double>(s.abscissa.size() - 1);
    };
    const double finest = std::min(spacing(measured), spacing(computed));
    const double steps = std::ceil(length / finest - 1e-9);
    n = steps >= static_cast<double>(kMaxGridPoints)
            ? kMaxGridPoints + 1
            : std::max<std::size_t>(static_cast<std::size_t>(steps), 1) + 1;
    step = length / static_cast<double>(n - 1);
  }
  if (n > kMaxGridPoints) {
    throw std::invalid_argument(
        fmt::format("grid over [{}, {}]: expected at most {} points, got {} (grid_step too fine?)",
                    lo, hi, kMaxGridPoints, n));
  }
  CommonGrid grid;
  grid.start = lo;
  grid.step = step;
  interpolate(measured, 0.0, lo, step, n, grid.measured);
  interpolate(computed, computed_shift, lo, step, n, grid.computed);
  return grid;
}

ShiftEstimate estimate_shift(std::span<const double> measured, std::span<const double> computed,
                             double step, double max_shift) {
  if (measured.size() != computed.size() || measured.size() < 2) {
    throw std::invalid_argument(fmt::format(
        "shift estimate: expected two signals of one grid with >= 2 points, got {} and {}",
        measured.size(), computed.size()));
  }
  if (!(step > 0) || !(max_shift > 0) || !std::isfinite(step) || !std::isfinite(max_shift)) {
    throw std::invalid_argument(fmt::format(
        "shift estimate: expected step > 0 and max_shift > 0, got {} and {}", step, max_shift));
  }
  ShiftEstimate out;
  const std::size_t n = measured.size();
  const double lag_limit = std::floor(max_shift / step + 1e-9);
  const auto max_lag = static_cast<std::ptrdiff_t>(std::min(lag_limit, static_cast<double>(n / 2)));
  if (max_lag < 1) {
    out.message = fmt::format("max_shift {} is below one grid step {} (or the grid has < 2 points)",
                              max_shift, step);
    return out;
  }
  // Means removed first so that the prefix sums of squares below do not cancel.
  const auto centred = [](std::span<const double> x) {
    double mean = 0;
    for (double v : x) mean += v;
    mean /= static_cast<double>(x.size());
    std::vector<double> c(x.begin(), x.end());
    for (double& v : c) v -= mean;
    return c;
  };
  const std::vector<double> m = centred(measured), c = centred(computed);

  // r[k] = sum_i m[i] c[i+k] by the cross-correlation theorem; zero padding to
  // >= n + max_lag keeps lags |k| <= max_lag free of wrap-around.
  std::size_t fft_size = 1;
  while (fft_size < n + static_cast<std::size_t>(max_lag)) fft_size *= 2;
  std::vector<double> padded(fft_size, 0.0);
  std::vector<std::complex<double>> fm, fc;
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);  // real signals: bins 0 .. fft_size/2 suffice
  std::copy(m.begin(), m.end(), padded.begin());
  fft.fwd(fm, padded);
  std::fill(padded.begin(), padded.end(), 0.0);
  std::copy(c.begin(), c.end(), padded.begin());
  fft.fwd(fc, padded);
  for (std::size_t k = 0; k < fm.size(); ++k) fm[k] = std::conj(fm[k]) * fc[k];
  std::vector<double> r;
  fft.inv(r, fm, static_cast<Eigen::Index>(fft_size));

  // Prefix sums give each lag's overlap sums in O(1).
  std::vector<double> sm(n + 1, 0.0), smm(n + 1, 0.0), sc(n + 1, 0.0), scc(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    sm[i + 1] = sm[i] + m[i];
    smm[i + 1] = smm[i] + m[i] * m[i];
    sc[i + 1] = sc[i] + c[i];
    scc[i + 1] = scc[i] + c[i] * c[i];
  }
  const auto score = [&](std::ptrdiff_t k) {
    const auto sn = static_cast<std::ptrdiff_t>(n);
    const std::size_t m_lo = k >= 0 ? 0 : static_cast<std::size_t>(-k);
    const std::size_t m_hi = k >= 0 ? static_cast<std::size_t>(sn - k) : n;
    const std::size_t c_lo = k >= 0 ? static_cast<std::size_t>(k) : 0;
    const std::size_t c_hi = k >= 0 ? n : static_cast<std::size_t>(sn + k);
    const double count = static_cast<double>(m_hi - m_lo);
    const double a = sm[m_hi] - sm[m_lo], b = sc[c_hi] - sc[c_lo];
    const double var_m = smm[m_hi] - smm[m_lo] - a * a / count;
    const double var_c = scc[c_hi] - scc[c_lo] - b * b / count;
    const double product =
        r[static_cast<std::size_t>(k >= 0 ? k : static_cast<std::ptrdiff_t>(fft_size) + k)];
    if (!(var_m > 0) || !(var_c > 0)) return kNaN;
    return (product - a * b / count) / std::sqrt(var_m * var_c);
  };
  std::vector<double> rho(static_cast<std::size_t>(2 * max_lag + 1));
  std::ptrdiff_t best = 0;
  double best_rho = -std::numeric_limits<double>::infinity();
  for (std::ptrdiff_t k = -max_lag; k <= max_lag; ++k) {
    const double value = score(k);
    rho[static_cast<std::size_t>(k + max_lag)] = value;
    if (value > best_rho) {  // NaN never wins
      best_rho = value;
      best = k;
    }
  }
  if (!std::isfinite(best_rho)) {
    out.message = "no lag with a correlation coefficient (a signal is constant over the overlap)";
    return out;
  }
  out.correlation = best_rho;
  out.shift = static_cast<double>(best) * step;
  if (best == -max_lag || best == max_lag) {
    out.at_limit = true;
    out.message = fmt::format(
        "correlation peak at the search limit {} ({} grid steps{}): the shift may be larger",
        out.shift, max_lag,
        static_cast<double>(max_lag) < lag_limit ? ", limited to half the grid" : "");
    return out;
  }
  // Parabola through the peak and its neighbours; its vertex lies within half
  // a step of the peak when the peak is a strict local maximum.
  const double y_minus = rho[static_cast<std::size_t>(best - 1 + max_lag)];
  const double y0 = best_rho;
  const double y_plus = rho[static_cast<std::size_t>(best + 1 + max_lag)];
  const double curvature = y_minus - 2 * y0 + y_plus;
  if (std::isfinite(curvature) && curvature < 0) {
    const double delta = std::clamp(0.5 * (y_minus - y_plus) / curvature, -0.5, 0.5);
    out.shift = (static_cast<double>(best) + delta) * step;
  }
  out.ok = true;
  return out;
}

SpragueGeers sprague_geers(std::span<const double> measured, std::span<const double> computed,
                           double step) {
  if (measured.size() != computed.size() || measured.size() < 2 || !(step > 0)) {
    throw std::invalid_argument(fmt::format(
        "Sprague-Geers: expected two signals of one grid with >= 2 points and step > 0, got {} "
        "and {} points, step {}",
        measured.size(), computed.size(), step));
  }
  SpragueGeers sg;
  const std::size_t n = measured.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double w = weight(i, n, step);
    sg.psi_mm += w * measured[i] * measured[i];
    sg.psi_cc += w * computed[i] * computed[i];
    sg.psi_mc += w * measured[i] * computed[i];
  }
  if (sg.psi_mm == 0 || sg.psi_cc == 0) {
    sg.message = fmt::format("Sprague-Geers: the {} signal is zero throughout the overlap",
                             sg.psi_mm == 0 ? "measured" : "computed");
    sg.magnitude = sg.phase = sg.combined = sg.correlation = kNaN;
    return sg;
  }
  sg.magnitude = std::sqrt(sg.psi_cc / sg.psi_mm) - 1;
  sg.correlation = std::clamp(sg.psi_mc / std::sqrt(sg.psi_mm * sg.psi_cc), -1.0, 1.0);
  // Kahan: angle = 2 atan2(|u - v|, |u + v|) for the unit vectors u, v.
  const double norm_m = std::sqrt(sg.psi_mm), norm_c = std::sqrt(sg.psi_cc);
  double difference = 0, sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = weight(i, n, step);
    const double u = measured[i] / norm_m, v = computed[i] / norm_c;
    difference += w * (u - v) * (u - v);
    sum += w * (u + v) * (u + v);
  }
  sg.phase = 2 * std::atan2(std::sqrt(difference), std::sqrt(sum)) / std::numbers::pi;
  sg.combined = std::hypot(sg.magnitude, sg.phase);
  sg.ok = true;
  return sg;
}

ComparisonSummary compare_signals(const SignalView& measured, const SignalView& computed,
                                  const CompareOptions& options) {
  ComparisonSummary out;
  CommonGrid grid = resample_on_overlap(measured, computed, options);
  if (options.max_shift > 0) {
    out.shift_estimated = true;
    out.shift = estimate_shift(grid.measured, grid.computed, grid.step, options.max_shift);
    if (options.align) {
      if (out.shift.ok) {
        grid = resample_on_overlap(measured, computed, options, out.shift.shift);
        out.shift_applied = true;
      } else {
        append(out.message, "alignment not applied: " + out.shift.message);
      }
    }
  }
  const std::size_t n = grid.measured.size();
  const double applied = out.shift_applied ? out.shift.shift : 0.0;
  out.grid_start = grid.start;
  out.grid_step = grid.step;
  out.grid_points = n;

  if (options.remove_mean) {
    const double mean_m = trapezoid_mean(grid.measured, grid.step);
    const double mean_c = trapezoid_mean(grid.computed, grid.step);
    for (double& v : grid.measured) v -= mean_m;
    for (double& v : grid.computed) v -= mean_c;
  }
  out.sprague_geers = sprague_geers(grid.measured, grid.computed, grid.step);
  if (!out.sprague_geers.ok) append(out.message, out.sprague_geers.message);

  const double length = static_cast<double>(n - 1) * grid.step;
  double psi_difference = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = grid.computed[i] - grid.measured[i];
    psi_difference += weight(i, n, grid.step) * d * d;
  }
  out.rms_measured = std::sqrt(out.sprague_geers.psi_mm / length);
  out.rms_computed = std::sqrt(out.sprague_geers.psi_cc / length);
  if (out.rms_measured > 0) {
    out.relative_rms_difference = std::sqrt(psi_difference / length) / out.rms_measured;
  } else {
    out.relative_rms_difference = kNaN;
    append(out.message, "relative RMS difference: the measured RMS is 0");
  }

  const double lo = grid.start, hi = grid.start + length;
  out.measured = extremes_over(measured, 0.0, lo, hi);
  out.computed = extremes_over(computed, applied, lo, hi);
  out.rel_error_abs_max =
      relative_error(out.computed.abs_max, out.measured.abs_max, "max |x|", out.message);
  out.rel_error_max = relative_error(out.computed.max, out.measured.max, "max", out.message);
  out.rel_error_min = relative_error(out.computed.min, out.measured.min, "min", out.message);
  out.ok = out.message.empty();
  return out;
}

std::string ComparisonSummary::brief() const {
  const auto percent = [](double x) { return fmt::format("{:+.1f} %", 100 * x); };
  std::string s = fmt::format(
      "M {:+.3f} P {:.3f} C {:.3f} | max|x| {} max {} min {} | RMS m {:.4g} c {:.4g} diff {:.1f} % "
      "| {} points step {:.4g}",
      sprague_geers.magnitude, sprague_geers.phase, sprague_geers.combined,
      percent(rel_error_abs_max), percent(rel_error_max), percent(rel_error_min), rms_measured,
      rms_computed, 100 * relative_rms_difference, grid_points, grid_step);
  if (shift_estimated) {
    s += fmt::format(" | shift {:.4g} (r {:.3f}, {})", shift.shift, shift.correlation,
                     shift_applied ? "applied" : "not applied");
  }
  if (!ok) s += " | " + message;
  return s;
}

}  // namespace railval::validation
