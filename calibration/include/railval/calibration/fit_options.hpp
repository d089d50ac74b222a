#pragma once
// Settings of the calibration fit; stored in the calibration TOML so a
// calibration records how it was accepted.

#include <string>

namespace railval::calibration {

struct FitOptions {
  // Strain unit of the load-step readings and of the resulting calibration:
  // "ue" (microstrain) or "mV/V".
  std::string strain_unit = "ue";
  // Fewest load steps per matrix. The fit has 3 unknowns per bridge (two
  // sensitivities and an offset); 6 leaves 3 degrees of freedom for the
  // residual RMS. At least 4 is required.
  int min_steps = 6;
  // Largest accepted scale-free condition number of S (2-norm, S scaled to
  // unit full scale: diag(|Kp| P_fs, |Kq| Q_fs)^-1 * S * diag(P_fs, Q_fs)).
  // It bounds the amplification of a relative strain error at full scale
  // into the relative load error. 10 admits symmetric cross-talk up to 82 %
  // or one-sided cross-talk up to ~3x, far beyond a usable wheelset (a few
  // percent, cond ~1.1), while refusing swapped or nearly dependent bridges.
  double max_condition = 10.0;
  // Largest accepted condition number of the scaled design matrix
  // [P/P_fs, Q/Q_fs, 1] of the load programme. Above it the programme cannot
  // separate Kp, Epq/Eqp, Kq and the offsets (no vertical variation, no
  // lateral variation, P and Q collinear). 1000 refuses e.g. P varied over
  // less than ~0.5 % of its full scale.
  double max_design_condition = 1000.0;

  // Empty when the options are usable, else what is wrong ("min_steps: expected >= 4, got 2").
  std::string validate() const;
};

}  // namespace railval::calibration
