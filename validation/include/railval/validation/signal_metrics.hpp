#pragma once
// Time-history comparison of a computed ("theory") signal with a measured
// ("test") one of the same channel: both are resampled by linear
// interpolation onto one uniform grid over the stretch where both exist,
// optionally aligned by cross-correlation, then compared by the
// Sprague–Geers magnitude/phase/combined metrics (Sprague & Geers 2004, in the
// form of Schwer 2007, Eng. with Computers 23:295–309), the relative error of
// the maxima and the RMS. The abscissa is time [s] or distance [m]; every
// abscissa-valued field below is in that same unit.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace railval::validation {

// A signal on a strictly increasing abscissa. `name` (e.g. "test W1.L.Q_kN")
// only labels error messages; the spans must outlive the call.
struct SignalView {
  std::string_view name;
  std::span<const double> abscissa;  // [s] or [m], strictly increasing, finite
  std::span<const double> value;     // same length as abscissa, finite
};

// Throws std::invalid_argument naming the signal for: lengths that differ,
// fewer than 2 points, a non-finite abscissa or value (sample index given),
// an abscissa that does not strictly increase ("expected > X, got Y").
void check_signal(const SignalView& signal);

struct CompareOptions {
  // The common grid over the overlap [abscissa unit]. grid_step > 0: that
  // step from the overlap's start (the last point is the last whole step in
  // the overlap); grid_points >= 2: that many points spanning the overlap
  // exactly; both 0 (default): the overlap spanned with a step no coarser
  // than the finer signal's mean sample spacing, so neither signal is thinned.
  double grid_step = 0.0;
  std::size_t grid_points = 0;
  // > 0: estimate, within ±max_shift [abscissa unit], the shift of the
  // computed signal against the measured one (the lag of the largest
  // correlation coefficient, sub-sample by a parabola through the peak);
  // reported in the summary. 0 (default): not estimated.
  double max_shift = 0.0;
  // Apply the estimated shift before comparing (needs max_shift > 0).
  // Default off: a test on distance is usually aligned by the distance
  // channel already, and a shift hides a real phase error of the model.
  bool align = false;
  // Compare the fluctuations: subtract each signal's mean over the overlap
  // before the Sprague–Geers metrics and the RMS (not before the maxima,
  // which are the signals' own peak values). Default off.
  bool remove_mean = false;

  // Empty when usable; else what is wrong ("max_shift: expected >= 0, got -1").
  std::string validate() const;
};

// Two signals on one uniform grid: x_i = start + i * step, i < measured.size().
struct CommonGrid {
  double start = 0.0;  // [abscissa unit]
  double step = 0.0;   // [abscissa unit]
  std::vector<double> measured;
  std::vector<double> computed;
};

// Resamples both onto the grid of `options` over their overlap, the computed
// abscissa taken as abscissa - computed_shift (so computed(x + shift) is set
// beside measured(x)). Throws std::invalid_argument for a bad signal
// (check_signal), options that do not validate, no overlap (both ranges named)
// or an overlap too short for 2 grid points.
CommonGrid resample_on_overlap(const SignalView& measured, const SignalView& computed,
                               const CompareOptions& options, double computed_shift = 0.0);

struct ShiftEstimate {
  bool ok = false;
  std::string message;  // why not ok (constant signal, peak at the limit, ...)
  double shift = 0.0;   // [abscissa unit] computed(x) ≈ measured(x - shift): > 0, computed late
  double correlation = 0.0;  // correlation coefficient at the best whole-sample lag
  bool at_limit = false;     // the peak lies at ±max lag: the true shift may be larger
};

// Shift of `computed` against `measured`, both on one uniform grid of `step`,
// within ±max_shift (limited to half the grid, so every lag compares at least
// half of the samples). Each lag's score is the correlation coefficient of the
// overlapping parts (not the raw product sum, which favours the lags with the
// longest overlap and is biased by a mean offset); all lags by one FFT.
ShiftEstimate estimate_shift(std::span<const double> measured, std::span<const double> computed,
                             double step, double max_shift);

// Sprague–Geers metrics of computed c against measured m on one uniform grid
// (trapezoidal integrals): psi_mm = ∫m², psi_cc = ∫c², psi_mc = ∫mc;
// M = sqrt(psi_cc/psi_mm) - 1, P = arccos(psi_mc / sqrt(psi_mm psi_cc)) / π,
// C = sqrt(M² + P²). P is evaluated by Kahan's angle formula
// 2 atan2(|m/|m| - c/|c||, |m/|m| + c/|c||), equal to the arccos in exact
// arithmetic but not losing half the digits near agreement (one rounding in
// the arccos argument alone gives P ≈ 5e-9 for identical signals).
struct SpragueGeers {
  bool ok = false;
  std::string message;       // why M, P, C are NaN (a signal that is zero throughout)
  double magnitude = 0.0;    // M [-]
  double phase = 0.0;        // P [-], in [0, 1]
  double combined = 0.0;     // C [-]
  double correlation = 0.0;  // psi_mc / sqrt(psi_mm psi_cc), clamped to [-1, 1]
  double psi_mm = 0.0, psi_cc = 0.0, psi_mc = 0.0;  // [unit² * abscissa unit]
};
SpragueGeers sprague_geers(std::span<const double> measured, std::span<const double> computed,
                           double step);

// Signed extremes and the largest magnitude of one signal over the overlap.
struct Extremes {
  double max = 0.0;
  double min = 0.0;
  double abs_max = 0.0;  // max |x|
};

struct ComparisonSummary {
  bool ok = false;      // every metric below is a number
  std::string message;  // empty when ok; else each metric that is NaN and why

  // The common grid over the overlap [abscissa unit].
  double grid_start = 0.0, grid_step = 0.0;
  std::size_t grid_points = 0;

  // Alignment (shift_estimated only when options.max_shift > 0).
  bool shift_estimated = false;
  bool shift_applied = false;
  ShiftEstimate shift;

  SpragueGeers sprague_geers;

  // RMS over the overlap [signal unit], of the mean-removed signals when
  // options.remove_mean; relative_rms_difference = rms(c - m) / rms(m).
  double rms_measured = 0.0, rms_computed = 0.0, relative_rms_difference = 0.0;

  // Extremes of the signals themselves (linear interpolants) over the overlap:
  // the samples inside it and the interpolated values at its ends, so a peak
  // between grid points is not cut. Relative errors (c - m)/|m| [-].
  Extremes measured, computed;
  double rel_error_abs_max = 0.0, rel_error_max = 0.0, rel_error_min = 0.0;

  // One line: "M +0.100 P 0.000 C 0.100 | max|x| +10.0 % max +10.0 % min +10.0 % | RMS ...".
  std::string brief() const;
};

// The whole comparison (see the options). Throws std::invalid_argument as
// resample_on_overlap; metrics that cannot be formed (a signal zero
// throughout, a zero measured maximum) are NaN and named in `message`.
ComparisonSummary compare_signals(const SignalView& measured, const SignalView& computed,
                                  const CompareOptions& options = {});

}  // namespace railval::validation
