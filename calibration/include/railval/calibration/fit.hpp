#pragma once
// Least-squares fit of the calibration model (calibration.hpp) to load steps.

#include <string>
#include <vector>

#include "railval/calibration/calibration.hpp"
#include "railval/calibration/fit_options.hpp"
#include "railval/calibration/load_steps.hpp"

namespace railval::calibration {

struct FitSummary {
  bool ok = false;
  std::string message;  // empty when ok; else every refused matrix and why
  std::string strain_unit;
  // The accepted matrices, in Calibration order (refused ones are only named
  // in `refused`, since their figures are not valid results).
  std::vector<WheelCalibration> matrices;
  std::vector<std::string> refused;  // one line per refused matrix

  std::string brief() const;  // one line per matrix: S, RMS, max %FS, cond, cross-talk
  std::string full() const;   // brief plus full scales, offsets, step counts
};

// Fits one matrix per (wheelset, side, group, angle) of `steps` by linear
// least squares of each bridge on [P Q 1] (column-pivoting Householder QR on
// the scaled design). Refuses, with ok = false and a message naming the
// matrix and the figure: options that do not validate, fewer than
// options.min_steps steps, a degenerate load programme (no lateral load, no
// vertical variation, P and Q collinear: scaled design condition number above
// options.max_design_condition), a singular or ill-conditioned S (scaled
// condition above options.max_condition), mixed angle/no-angle steps.
// `out` is assigned only when ok.
FitSummary fit_calibration(const std::vector<LoadStep>& steps, const FitOptions& options,
                           Calibration& out, const std::string& source_file);

}  // namespace railval::calibration
