#include "railval/datasets/measurement_noise.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "railval/datasets/seeded_random.hpp"

namespace railval::datasets {

void add_measurement_noise(acquisition::Record& record, const std::vector<ChannelNoise>& rules,
                           std::uint64_t seed) {
  for (const ChannelNoise& r : rules)
    if (!(r.sigma >= 0) || !std::isfinite(r.sigma))
      throw std::invalid_argument(
          fmt::format("noise on *{}: expected a standard deviation >= 0, got {}", r.suffix, r.sigma));
  for (std::size_t c = 1; c < record.header.channels.size(); ++c) {
    const std::string& name = record.header.channels[c].name;
    for (const ChannelNoise& r : rules) {
      if (!name.ends_with(r.suffix)) continue;
      SeededRandom random(seed, 1000 + c);  // streams apart from the synthetic test's
      for (double& x : record.columns[c]) x += r.sigma * random.normal();
      break;
    }
  }
}

}  // namespace railval::datasets
