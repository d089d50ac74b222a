#pragma once
// Traction and electric braking of a train's locomotives, and the speed
// controller of seed 001's "traction condition" (the train held at a set
// speed through curve and straight).
//
// The effort at the rims is limited by the locomotive's curve, min(F_max,
// P / v) in traction and min(B_max, P / v) in electric braking, and moves
// at most `rate` N/s. It is applied as axle torques (force / wheelsets x
// the nominal radius on each wheelset), so the wheel-rail creep forces
// carry it, limited by adhesion, and the wheel loads and couplers respond.
// The controller is a PI law on the speed error of the leading traction
// vehicle, F = M/T_p (e + (1/T_i) integral e dt), M the train's mass:
// a time constant T_p = 3 s and T_i = 12 s (critically damped for the
// train as one mass, settling in ~30 s: a driver-like, well-damped
// loop for a train whose slack ringing is ~1 s; ESTIMATE, not from a
// standard), integrating only while the effort is not at a limit.

#include "railval/simulation/vehicle/vehicle_type.hpp"

namespace railval::simulation::train {

// N: the largest traction effort at `speed` (m/s), and the largest
// electric braking effort (>= 0).
double traction_limit(const vehicle::TractionUnit& unit, double speed);
double electric_brake_limit(const vehicle::TractionUnit& unit, double speed);

class SpeedController {
 public:
  static constexpr double kProportionalTime = 3.0;  // s, T_p
  static constexpr double kIntegralTime = 12.0;     // s, T_i

  // `mass` kg of the whole train; the units' limits summed over the
  // locomotives; `set_speed` m/s; `initial_force` N (e.g. 0 when taking over
  // from coasting).
  SpeedController(double mass, double set_speed, double initial_force = 0.0);

  // The demanded effort (N, + traction, - electric braking) after dt (s)
  // at `speed` (m/s) of the leading traction vehicle, within
  // [-brake_limit, traction_limit] and moved at most rate * dt.
  double update(double speed, double dt, double traction_limit, double brake_limit, double rate);
  double force() const { return force_; }
  double set_speed() const { return set_speed_; }
  // A new set speed; the effort and the integral carry over (no jump).
  void set_target(double set_speed) { set_speed_ = set_speed; }

 private:
  double gain_;       // N per m/s, M / T_p
  double set_speed_;  // m/s
  double integral_ = 0.0;  // m, integral of the speed error
  double force_;           // N
};

}  // namespace railval::simulation::train
