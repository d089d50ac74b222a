#pragma once
// The driver of an operated train run: carries out the operation's actions
// at their times (operation.hpp) and turns them into axle torques, before
// each step from the states at its start:
//   traction: the speed controller's demand (traction_control.hpp), shared
//     among the locomotives by their maximum efforts; power off (coast, a
//     brake application), the demand falls to zero at the locomotives'
//     rate;
//   air brake: the pneumatics stepped (air_brake.hpp), each vehicle's shoe
//     friction at its speed as a braking torque on every wheelset.
// A locomotive's torque is its traction less its brake. No allocation in
// drive().

#include <optional>
#include <vector>

#include "railval/simulation/train/air_brake.hpp"
#include "railval/simulation/train/operation.hpp"
#include "railval/simulation/train/traction_control.hpp"
#include "railval/simulation/train/train_state.hpp"

namespace railval::simulation::train {

class TrainDriver {
 public:
  // `operation` must pass validate_operation for `model`; `step` s, the
  // run's. Sizes the axle torques of every vehicle it drives in `state`.
  TrainDriver(const TrainModel& model, const Operation& operation, double step, TrainState& state);

  // The actions due by state.time, then the torques for the step from it.
  void drive(TrainState& state);

  bool braking() const { return brake_.has_value(); }
  const TrainAirBrake& brake() const { return *brake_; }  // braking() only
  double traction(std::size_t i) const { return traction_[i]; }      // N at vehicle i's rims
  double brake_force(std::size_t i) const { return brake_force_[i]; }  // N at its rims
  // The last application of the brake (service or emergency): when, and
  // where vehicle 0 stood; empty before the first.
  struct Application {
    double time = 0.0, distance = 0.0;  // s, m
  };
  const std::optional<Application>& last_application() const { return application_; }

 private:
  void act(const OperationEvent& event, const TrainState& state);
  double traction_demand(const TrainState& state);  // N, all locomotives together

  const TrainModel& model_;
  double step_;
  std::vector<OperationEvent> timeline_;
  std::size_t next_ = 0;  // the first action not yet taken
  std::vector<std::size_t> locomotives_;
  double effort_total_ = 0.0;  // N, the locomotives' maximum efforts summed (their shares)
  std::optional<SpeedController> controller_;  // while the power is on
  double demand_ = 0.0;                        // N, the last traction demand
  std::optional<TrainAirBrake> brake_;
  std::optional<Application> application_;
  std::vector<double> traction_, brake_force_;  // N per vehicle
};

}  // namespace railval::simulation::train
