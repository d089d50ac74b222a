#include "railval/simulation/train/train_start.hpp"

#include <fmt/format.h>

#include "railval/simulation/train/resistance.hpp"
#include "railval/simulation/train/traction_control.hpp"
#include "railval/simulation/vehicle/static_preload.hpp"

namespace railval::simulation::train {

StartCheck start_check(const TrainModel& model, const vehicle::TrackInput& track,
                       double front_distance) {
  StartCheck c;
  double weight = 0.0, start = 0.0;  // N
  for (const TrainVehicle& v : model.vehicles) {
    const vehicle::VehicleType& type = *v.type;
    const double w = type.total_mass() * vehicle::kGravity;
    const double at = front_distance - v.rest_offset;
    weight += w;
    start += 1e-3 * type.resistance->start * w;
    c.resistance += 1e-3 * type.resistance->start * w + grade_resistance(track, at, w) +
                    curve_resistance(*type.resistance, type, track, at, w);
    if (type.traction) c.effort += traction_limit(*type.traction, 0.0);
  }
  c.steepest_grade = 1e3 * (c.effort - start) / weight;
  return c;
}

std::string StartCheck::brief() const {
  return fmt::format(
      "start check (TB/T 1407): {:.1f} kN of effort at standstill against {:.1f} kN of start, "
      "grade and curve resistance where the train stands: {}; it could start on {:.2f} per mille",
      1e-3 * effort, 1e-3 * resistance, can_start() ? "it can start" : "it CANNOT start",
      steepest_grade);
}

}  // namespace railval::simulation::train
