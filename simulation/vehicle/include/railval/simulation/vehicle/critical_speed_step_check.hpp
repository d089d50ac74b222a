#pragma once
// Does a critical-speed search's answer depend on its time step or on its
// start? (critical_speed.hpp's searches; `railval critical-speed
// --check-step / --check-start`.)
//  - Step: the search's decisive speeds are rerun at half its step, and at a
//    quarter when the half disagrees. Limit cycle: from the state at which
//    its run at the critical speed began (critical_entry), the critical
//    speed and then the next speed down, carried on as the search does.
//    Disturbance: the bisection's last stable and unstable speeds, each from
//    the kick. The answer holds when every decisive speed keeps its verdict
//    (the cycle lives or dies; the kick decays or not), so the critical
//    speed stays where the search put it (to one speed step, or to the
//    bisection's tolerance), and, for a limit cycle, the cycle's amplitude
//    and frequency at the speeds where it lives move by no more than the
//    tolerance (a disturbance's growing transient has no settled amplitude
//    or frequency: its verdicts alone decide).
//  - Start (limit cycle): the whole search again from half the kick at the
//    same top speed. Two attractors (a large flange-contact cycle and a
//    small one) can live at the same speed; which one a search follows
//    down is decided by where it began.
// Each rerun is a few of the search's speeds: the cost is stated in
// docs/formats.md.

#include <optional>
#include <string>
#include <vector>

#include "railval/simulation/vehicle/critical_speed.hpp"

namespace railval::simulation::vehicle {

// One decisive speed as one step found it.
struct DecisiveSpeed {
  double speed = 0.0;      // m/s
  bool unstable = false;   // limit cycle: it lives; disturbance: not decayed (or diverged)
  double amplitude = 0.0;  // m, the search's own measure; infinity: left its contact table
  double frequency_hz = 0.0;  // NaN: not measured
};
struct StepRun {
  double step = 0.0;  // s
  std::vector<DecisiveSpeed> speeds;  // in the order the search met them
};

struct SearchStepCheck {
  std::vector<StepRun> runs;  // the search's step, half of it, a quarter (when run)
  double tolerance = 0.05;    // relative
  // Largest relative change between the search's step and its half, of the
  // cycle's amplitude and frequency at the speeds where it lives at both
  // (limit cycle; 0 for a disturbance search and when none).
  double change = 0.0;
  bool verdicts_agree = false;  // every decisive speed, step against half step
  bool converged = false;       // verdicts agree and change <= tolerance
  std::optional<double> recommended_step;  // s, when half the step is shown enough
  std::string verdict;                     // one line (docs/formats.md)
  double simulated_seconds = 0.0, wall_seconds = 0.0;
};

// The verdict on the runs at h, h/2 and, when h/2 disagreed, h/4 (the
// check functions below run them): converged when h and h/2 agree; "use
// h/2" when they do not but h/2 and h/4 do; else not converged.
SearchStepCheck judge_step_runs(const std::vector<StepRun>& runs, double tolerance,
                                bool limit_cycle);

// `summary` must be a found limit-cycle search run with `options`.
SearchStepCheck check_limit_cycle_step(const VehicleType& vehicle,
                                       const CriticalSpeedOptions& options,
                                       const CriticalSpeedSummary& summary, double tolerance);
// `summary` must be a found disturbance search run with `options`.
SearchStepCheck check_disturbance_step(const VehicleType& vehicle,
                                       const DisturbanceOptions& options,
                                       const CriticalSpeedSummary& summary, double tolerance);

struct SearchStartCheck {
  double kick = 0.0;           // m, of the second start (at the same top speed)
  CriticalSpeedSummary second;  // the search from there
  // Both found within half a speed step of each other, or neither found.
  bool agrees = false;
  std::string verdict;  // one line
};
SearchStartCheck check_limit_cycle_start(const VehicleType& vehicle,
                                         const CriticalSpeedOptions& options,
                                         const CriticalSpeedSummary& summary);

}  // namespace railval::simulation::vehicle
