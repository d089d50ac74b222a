#pragma once
// TB/T 1407's start check: can the locomotives start the train where it
// stands? The simulated motion cannot begin at rest (the creep laws divide
// by the speed, and the wheelsets' creep time constant falls to zero with
// it: vehicle_stepping.hpp), so a start is judged by the calculation rule:
// the locomotives' effort at standstill against every vehicle's start
// resistance w_q (which stands for the running resistance at starting) plus
// the grade and the curve at its own place.

#include <string>

#include "railval/simulation/train/train_model.hpp"
#include "railval/simulation/vehicle/track_input.hpp"

namespace railval::simulation::train {

struct StartCheck {
  double effort = 0.0;          // N, the locomotives' efforts at standstill
  double resistance = 0.0;      // N, sum over the vehicles of W (w_q + i + A / R)
  double steepest_grade = 0.0;  // per mille: the steepest uniform straight grade it could start on
  bool can_start() const { return effort >= resistance; }
  std::string brief() const;  // one line, kN and per mille
};

// The check with vehicle 0's centre at `front_distance` (m) and the others
// at their rest places behind it. Every vehicle needs a ResistanceLaw.
StartCheck start_check(const TrainModel& model, const vehicle::TrackInput& track,
                       double front_distance);

}  // namespace railval::simulation::train
