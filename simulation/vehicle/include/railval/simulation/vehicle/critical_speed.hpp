#pragma once
// Lateral stability of one vehicle on straight, smooth track.
//  - Linear critical speed: the lowest speed at which an oscillatory mode of
//    the model linearised about its static equilibrium (linear_analysis.hpp)
//    has a positive real part, by bisection between a stable and an unstable
//    speed.
//  - Nonlinear critical speed: a hunting limit cycle started at a high speed
//    by a large lateral kick is followed down in speed, each run starting
//    from the previous end state, until it dies; the lowest speed at which
//    it persists.
//  - Disturbance critical speed (the freight practice of the issue): from
//    the static equilibrium the leading wheelset is displaced laterally
//    (e.g. 3 mm) and the vehicle runs a fixed distance; the speed is stable
//    when the motion has decayed over that distance, and a bisection on
//    speed finds the lowest unstable one. Works with friction elements,
//    whose linearisation at rest is meaningless.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "railval/simulation/vehicle/integrators.hpp"
#include "railval/simulation/vehicle/linear_analysis.hpp"

namespace railval::simulation::vehicle {

struct LinearStability {
  double speed = 0.0;         // m/s
  double growth = 0.0;        // 1/s, largest real part of an oscillatory mode (> 0: unstable)
  double frequency_hz = 0.0;  // of that mode
};
// At one speed (static equilibrium solved there).
LinearStability linear_stability(const VehicleType& vehicle, double speed);

struct CriticalSpeedOptions {
  double speed_min = 10.0,
         speed_max = 150.0;  // m/s, the bracket searched (nonlinear: from the top)
  double tolerance = 0.1;    // m/s (linear bisection)
  // Nonlinear search:
  double kick = 5e-3;       // m, lateral offset of every wheelset at the start
  double speed_step = 1.0;  // m/s between runs going down
  double run_time = 5.0;    // s per speed (>= 2)
  // m, half peak-to-peak of W1's y over the last second above which the
  // cycle counts as hunting. 1 mm: S1002 on UIC60 at 1:40 has a contact
  // jump at +-0.25 mm, across which the wheelsets chatter with ~0.3 mm at
  // any speed (docs/validation.md); that is not hunting. The cycle must
  // also come back (CycleResponse::alive).
  double alive_amplitude = 1e-3;
  double step = 1e-4;  // s
  Integrator integrator = Integrator::kZhai;  // RK4: the reference of the step study
  // Called after each speed is evaluated with (speed m/s, the trace value:
  // growth 1/s or amplitude m), for progress; may be empty.
  std::function<void(double, double)> on_speed;
};

// The limit-cycle search's measure at one speed (limit_cycle_response).
struct CycleResponse {
  double amplitude = 0.0;  // m, half range of W1's y over the last second
  double before = 0.0;     // m, the same over the second before (decay test at the top)
  double frequency_hz = 0.0;  // upward passages through the mid-range band; NaN: < 2 of them
  int passages = 0;           // those passages in the last second
  bool diverged = false;      // left its contact table
  double simulated_seconds = 0.0;
  // A living cycle: at least alive_amplitude, and it comes back: one upward
  // passage through its band in the last second at least (a drift of W1
  // over a millimetre, with no oscillation, is not a cycle).
  bool alive(double alive_amplitude) const {
    return !diverged && amplitude >= alive_amplitude && passages >= 1;
  }
};
struct CriticalSpeedSummary {
  bool found = false;
  double speed = 0.0;            // m/s
  double frequency_hz = 0.0;     // hunting frequency there; NaN: not measured (too few cycles)
  int evaluations = 0;           // speeds tried
  double simulated_seconds = 0;  // nonlinear: total simulated time
  double wall_seconds = 0.0;
  std::vector<std::pair<double, double>> trace;  // (speed m/s, growth 1/s or amplitude m)
  // Limit cycle: the kick was still decaying at the top speed (its last
  // second's range below 0.9 of the second's before): no cycle was
  // established there, so no speed below can be said to keep one.
  bool decaying_at_top = false;
  // Limit cycle: where its cycle came from (the kick of every wheelset at
  // the top speed), and the state at which the run at `speed` began (the
  // end of the speed above, or the kicked start), from which its decisive
  // speeds are rerun at other steps (critical_speed_step_check.hpp).
  double start_speed = 0.0;  // m/s
  double start_kick = 0.0;   // m
  std::shared_ptr<const VehicleState> critical_entry;
  std::vector<CycleResponse> cycles;  // limit cycle: one per trace entry
  std::string brief(const char* what) const;
};

// `run_time` s at `speed` from `state` (carried on: the next speed starts
// where this one ended).
CycleResponse limit_cycle_response(const VehicleType& vehicle, double speed,
                                   const CriticalSpeedOptions& options, VehicleState& state,
                                   VehicleWorkspace& workspace);

struct DisturbanceOptions {
  double speed_min = 5.0, speed_max = 60.0;  // m/s, bracket (the low end must be stable)
  double tolerance = 0.25;                   // m/s
  double kick = 3e-3;                        // m, lateral offset of the leading wheelset
  double distance = 600.0;                   // m run at each speed
  // Stable when the largest |y| of the leading wheelset over the last
  // `window` metres, about its mean there, is below decayed_fraction * kick.
  double window = 100.0;          // m
  double decayed_fraction = 0.1;  // -
  double step = 1e-4;             // s
  Integrator integrator = Integrator::kZhai;
  // As CriticalSpeedOptions::on_speed (amplitude m; infinity: diverged).
  std::function<void(double, double)> on_speed;
};
// One run: the largest |y - mean| of W1 over the last window (m) and the
// frequency of its oscillation there (Hz, 0 when it has no cycles).
struct DisturbanceResponse {
  double amplitude = 0.0;
  double frequency_hz = 0.0;
  bool diverged = false;  // left its contact table (flange climbing): unstable
  // The search's verdict: not decayed (or diverged).
  bool unstable(const DisturbanceOptions& o) const {
    return diverged || amplitude >= o.decayed_fraction * o.kick;
  }
};
DisturbanceResponse disturbance_response(const VehicleType& vehicle, double speed,
                                         const DisturbanceOptions& options);
// trace: (speed, amplitude); frequency_hz: of the cycle at the critical speed.
CriticalSpeedSummary disturbance_critical_speed(const VehicleType& vehicle,
                                                const DisturbanceOptions& options = {});

// The trace as CSV (docs/formats.md "Critical-speed trace"): linear
// `speed_kmh,speed_m_per_s,growth_per_s`, else
// `speed_kmh,speed_m_per_s,w1_amplitude_mm,diverged` (a diverged speed has
// an empty amplitude and diverged = 1).
std::string critical_speed_trace_csv(const CriticalSpeedSummary& summary, bool linear);

CriticalSpeedSummary linear_critical_speed(const VehicleType& vehicle,
                                           const CriticalSpeedOptions& options = {});
CriticalSpeedSummary nonlinear_critical_speed(const VehicleType& vehicle,
                                              const CriticalSpeedOptions& options = {});

}  // namespace railval::simulation::vehicle
