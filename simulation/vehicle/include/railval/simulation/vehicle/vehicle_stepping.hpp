#pragma once
// The one way a vehicle is started and stepped, shared by every run: the
// train's step (train_run.hpp, which a single-vehicle case also uses) and the
// critical-speed searches.
//   start:   static equilibrium at the start motion, then the kicks, then
//            the accelerations at the kicked state (Zhai's history cleared);
//   advance: one integrator step, then the divergence check.

#include <optional>

#include "railval/simulation/vehicle/integrators.hpp"
#include "railval/simulation/vehicle/static_equilibrium.hpp"

namespace railval::simulation::vehicle {

struct VehicleStart {
  VehicleMotion motion;        // frame's place, speed and acceleration at t = 0
  double kick_every = 0.0;     // m, lateral offset added to every wheelset after equilibrium
  double kick_leading = 0.0;   // m, added to the leading wheelset (W1) only
};

// Solves the static equilibrium at start.motion (state.q, state.v set), adds
// the kicks and evaluates state.a there. The state's time is set to 0.
StaticEquilibriumSummary start_vehicle(const VehicleType& vehicle, const TrackInput& track,
                                       const VehicleInputs& inputs, const VehicleStart& start,
                                       VehicleState& state, VehicleWorkspace& workspace);

// The creep forces damp a wheelset's lateral, spin and yaw rates with a time
// constant tau = m V / (creep coefficient) that falls with the speed V (the
// creepages are slips over V): a loaded wagon's wheelset spin has ~5e-4 s
// at 80 km/h, ~2e-5 s at 1 m/s. Zhai's velocity update is second-order
// Adams-Bashforth, stable for a decay only while dt < tau (train_run.hpp keeps
// dt < 0.7 tau): slower trains need smaller steps. Returns tau / V
// (s per m/s), the least over every wheelset's three rates, measured at the
// state (central differences of the accelerations in each rate: the model's
// own creep law and loads, linear at these tiny slips).
double creep_time_per_speed(const VehicleType& vehicle, const TrackInput& track,
                            const VehicleInputs& inputs, const VehicleState& state,
                            VehicleWorkspace& workspace);

// One step of dt (s); the divergence when the new state has left the
// model's range. No allocation unless it diverges.
std::optional<Divergence> advance_vehicle(Integrator integrator, const VehicleType& vehicle,
                                          const TrackInput& track, const VehicleInputs& inputs,
                                          VehicleState& state, VehicleWorkspace& workspace,
                                          double dt);

// `steps` steps of dt with no inputs from outside; after each, `observe(k)`
// (k from 1) may return false to stop early. Returns the divergence if one
// stopped it.
template <class Observe>
std::optional<Divergence> step_vehicle(Integrator integrator, const VehicleType& vehicle,
                                       const TrackInput& track, VehicleState& state,
                                       VehicleWorkspace& workspace, double dt, long long steps,
                                       Observe&& observe) {
  const VehicleInputs inputs;
  for (long long k = 1; k <= steps; ++k) {
    if (auto d = advance_vehicle(integrator, vehicle, track, inputs, state, workspace, dt)) return d;
    if (!observe(k)) break;
  }
  return std::nullopt;
}

}  // namespace railval::simulation::vehicle
