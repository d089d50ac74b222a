#include "railval/simulation/train/train_driver.hpp"

#include <algorithm>

namespace railval::simulation::train {

TrainDriver::TrainDriver(const TrainModel& model, const Operation& operation, double step,
                         TrainState& state)
    : model_(model),
      step_(step),
      timeline_(operation.timeline()),
      traction_(model.vehicles.size(), 0.0),
      brake_force_(model.vehicles.size(), 0.0) {
  if (operation.braking()) brake_.emplace(model);
  for (std::size_t i = 0; i < model.vehicles.size(); ++i) {
    const vehicle::VehicleType& type = *model.vehicles[i].type;
    const bool powered = operation.traction() && type.traction;
    if (powered) {
      locomotives_.push_back(i);
      effort_total_ += type.traction->max_effort;
    }
    if (powered || brake_) state.inputs[i].axle_torque.assign(type.wheelsets.size(), 0.0);
  }
}

void TrainDriver::act(const OperationEvent& e, const TrainState& state) {
  switch (e.action) {
    case DriverAction::kTraction:
      // Taking over from the effort already demanded: no step in it.
      if (controller_)
        controller_->set_target(e.set_speed);
      else
        controller_.emplace(model_.total_mass(), e.set_speed, demand_);
      return;
    case DriverAction::kCoast:
      controller_.reset();
      return;
    case DriverAction::kService:
    case DriverAction::kEmergency:
      controller_.reset();
      brake_->command(e.action == DriverAction::kService ? BrakeCommand::kService
                                                         : BrakeCommand::kEmergency,
                      e.reduction);
      application_ = Application{state.time, state.vehicles[0].motion.distance};
      return;
    case DriverAction::kRelease:
      brake_->command(BrakeCommand::kRelease);
      return;
  }
}

double TrainDriver::traction_demand(const TrainState& state) {
  double up = 0.0, down = 0.0, rate = 0.0;  // N, N, N/s over the locomotives
  for (std::size_t i : locomotives_) {
    const vehicle::TractionUnit& u = *model_.vehicles[i].type->traction;
    up += traction_limit(u, state.vehicles[i].motion.speed);
    down += electric_brake_limit(u, state.vehicles[i].motion.speed);
    rate += u.rate;
  }
  if (controller_)
    return controller_->update(state.vehicles[locomotives_.front()].motion.speed, step_, up, down,
                               rate);
  // Power off: back to zero at the rate limit.
  const double fall = rate * step_;
  return std::clamp(0.0, demand_ - fall, demand_ + fall);
}

void TrainDriver::drive(TrainState& state) {
  while (next_ < timeline_.size() && state.time >= timeline_[next_].time - 0.5 * step_)
    act(timeline_[next_++], state);
  if (brake_) {
    brake_->step(step_);
    for (std::size_t i = 0; i < model_.vehicles.size(); ++i)
      brake_force_[i] = brake_->braking_force(i, state.vehicles[i].motion.speed);
  }
  if (!locomotives_.empty()) {
    demand_ = traction_demand(state);
    for (std::size_t i : locomotives_)
      traction_[i] = demand_ * model_.vehicles[i].type->traction->max_effort / effort_total_;
  }
  for (std::size_t i = 0; i < model_.vehicles.size(); ++i) {
    std::vector<double>& torque = state.inputs[i].axle_torque;
    if (torque.empty()) continue;
    const vehicle::VehicleType& type = *model_.vehicles[i].type;
    const double per_wheelset =
        (traction_[i] - brake_force_[i]) / static_cast<double>(type.wheelsets.size());
    for (std::size_t w = 0; w < type.wheelsets.size(); ++w)
      torque[w] = per_wheelset * type.wheelsets[w].nominal_radius;
  }
}

}  // namespace railval::simulation::train
