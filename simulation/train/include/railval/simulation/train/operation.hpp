#pragma once
// How a train is driven (a case's [operation]): the driver's actions in
// time, and their checks against the train that is to carry them out.

#include <string>
#include <vector>

#include "railval/simulation/train/train_model.hpp"

namespace railval::simulation::train {

// What the driver does: power (held at a set speed by the controller),
// power off (coast: the effort falls to zero at the locomotive's rate), a
// service or an emergency application of the air brake (power off), or the
// brake valve back to running (release: the pipe recharges and the
// distributors release; a freight brake releases fully, not in steps).
enum class DriverAction { kCoast, kTraction, kService, kEmergency, kRelease };

// One of the driver's actions at a time.
struct OperationEvent {
  double time = 0.0;  // s
  DriverAction action = DriverAction::kCoast;
  double set_speed = 0.0;  // m/s, kTraction
  double reduction = 0.0;  // Pa of brake-pipe pressure below the charged pipe, kService
};

// How the train is driven (a case's [operation]): its mode from
// `from_time`, then the timed events; with it every vehicle meets its
// running and curve resistance (resistance.hpp), without it none (the
// forces are the external ones only).
struct Operation {
  using Mode = DriverAction;  // kRelease only as an event
  Mode mode = Mode::kCoast;
  double set_speed = 0.0;  // m/s, kTraction: held by the speed controller
  // s: kTraction, the train coasts before it; kService / kEmergency, when
  // the driver's brake valve moves (air_brake.hpp); a run that brakes to
  // a stop ends there (TrainRunSummary::stop).
  double from_time = 0.0;
  double reduction = 0.0;  // Pa of brake-pipe pressure, kService (0, 140 kPa]
  std::vector<OperationEvent> events;  // after from_time, in increasing time
  // The mode as the first event, then the events.
  std::vector<OperationEvent> timeline() const;
  // Whether any action applies the air brake (every vehicle then needs
  // one) or takes power (a locomotive is needed).
  bool braking() const;
  bool traction() const;
};
inline constexpr double kFullServiceReduction = 140e3;  // Pa at 500 kPa: 120-type valves equalise there

// Empty when `model` can carry out `operation`: actions in time order after
// a mode that is not a release, each set speed within the slowest
// locomotive's range, each service reduction within full service, no power
// while the brake is applied (a release first), an air brake on every
// vehicle of a braking train and a locomotive for traction. Messages name
// the event ("event 2 at 30 s: ..."); `entry`, when given, is set to the
// timeline's entry at fault (0 the mode), or to npos when the train is.
std::string validate_operation(const Operation& operation, const TrainModel& model,
                               std::size_t* entry = nullptr);

}  // namespace railval::simulation::train
