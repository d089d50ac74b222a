#include "railval/simulation/train/operation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace railval::simulation::train {

std::vector<OperationEvent> Operation::timeline() const {
  std::vector<OperationEvent> all{{from_time, mode, set_speed, reduction}};
  all.insert(all.end(), events.begin(), events.end());
  return all;
}

bool Operation::braking() const {
  auto brakes = [](DriverAction a) {
    return a == DriverAction::kService || a == DriverAction::kEmergency;
  };
  return brakes(mode) || std::any_of(events.begin(), events.end(),
                                     [&](const OperationEvent& e) { return brakes(e.action); });
}

bool Operation::traction() const {
  return mode == DriverAction::kTraction ||
         std::any_of(events.begin(), events.end(),
                     [](const OperationEvent& e) { return e.action == DriverAction::kTraction; });
}

std::string validate_operation(const Operation& operation, const TrainModel& model,
                               std::size_t* entry) {
  if (entry != nullptr) *entry = std::string::npos;
  for (std::size_t i = 0; i < model.vehicles.size(); ++i)
    if (!model.vehicles[i].type->resistance)
      return fmt::format(
          "vehicle {} ({}) has no [resistance] table: an operation needs every vehicle's", i,
          model.vehicles[i].type->name);
  if (operation.braking())
    for (std::size_t i = 0; i < model.vehicles.size(); ++i)
      if (!model.vehicles[i].type->air_brake)
        return fmt::format("vehicle {} ({}) has no [air_brake] table: braking needs every vehicle's",
                           i, model.vehicles[i].type->name);
  double top = 0.0;  // m/s, the slowest locomotive's design speed
  std::string slowest;
  for (const TrainVehicle& v : model.vehicles)
    if (v.type->traction && (slowest.empty() || v.type->traction->max_speed < top)) {
      top = v.type->traction->max_speed;
      slowest = v.type->name;
    }
  if (operation.traction() && slowest.empty())
    return "traction needs a vehicle with a [traction] table (a locomotive); this train has none";
  if (operation.mode == DriverAction::kRelease)
    return "release is an event (after an application), not a mode";

  const std::vector<OperationEvent> timeline = operation.timeline();
  bool applied = false;  // the air brake is applied (no power until a release)
  for (std::size_t k = 0; k < timeline.size(); ++k) {
    const OperationEvent& e = timeline[k];
    const std::string where =
        k == 0 ? std::string("the mode") : fmt::format("event {} at {:g} s", k, e.time);
    if (entry != nullptr) *entry = k;
    if (!(std::isfinite(e.time) && e.time >= 0.0))
      return fmt::format("{}: expected a start time >= 0 s, got {:g} s", where, e.time);
    if (k > 0 && !(e.time > timeline[k - 1].time))
      return fmt::format("{}: expected the events after one another, each later than the one "
                         "before ({:g} s)",
                         where, timeline[k - 1].time);
    switch (e.action) {
      case DriverAction::kTraction:
        if (applied)
          return fmt::format("{}: power while the brake is applied; release it first", where);
        if (!(e.set_speed >= 1.0 && e.set_speed <= top))
          return fmt::format(
              "{}: expected a set speed in [3.6, {:g}] km/h ({}'s maximum), got {:g} km/h", where,
              3.6 * top, slowest, 3.6 * e.set_speed);
        break;
      case DriverAction::kService:
        if (!(e.reduction > 0.0 && e.reduction <= kFullServiceReduction))
          return fmt::format(
              "{}: expected a service reduction in (0, {:g}] kPa (full service at 500 kPa), got "
              "{:g} kPa",
              where, 1e-3 * kFullServiceReduction, 1e-3 * e.reduction);
        applied = true;
        break;
      case DriverAction::kEmergency:
        applied = true;
        break;
      case DriverAction::kRelease:
        if (!applied) return fmt::format("{}: a release with no application before it", where);
        applied = false;
        break;
      case DriverAction::kCoast:
        break;
    }
  }
  if (entry != nullptr) *entry = std::string::npos;
  return {};
}

}  // namespace railval::simulation::train
