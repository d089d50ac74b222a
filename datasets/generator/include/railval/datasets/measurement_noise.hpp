#pragma once
// Seeded measurement noise on a force record, for the identification's
// synthetic "tests" (a simulated record of a variant vehicle standing in for
// a measured one): independent Gaussian noise of a stated standard deviation
// on each chosen channel, one random stream per channel (by its position in
// the record), so the same seed gives the same record everywhere.

#include <cstdint>
#include <string>
#include <vector>

#include "railval/acquisition/record.hpp"

namespace railval::datasets {

struct ChannelNoise {
  // A channel's name ends with this ("_kN": every wheel force, ".acc_y":
  // every lateral acceleration); the first rule that matches applies.
  std::string suffix;
  double sigma = 0;  // standard deviation, in the channel's unit, >= 0
};

// Adds the noise to every channel a rule matches; other channels (time,
// distance, speed, displacements) are left as they are. Throws
// std::invalid_argument for a negative or non-finite sigma.
void add_measurement_noise(acquisition::Record& record, const std::vector<ChannelNoise>& rules,
                           std::uint64_t seed);

}  // namespace railval::datasets
