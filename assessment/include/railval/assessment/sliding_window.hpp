#pragma once
// Distance-based sliding mean (EN 14363's "2 m sliding mean sampled each
// 0.5 m"): windows of length L [m] whose centres are placed every `step` [m]
// from distance[0] + L/2 to distance[last] - L/2; each output is the mean of
// the samples whose distance lies in [centre - L/2, centre + L/2). Samples
// that are NaN (e.g. Q/P not formed during wheel lift) are skipped; a window
// with no valid sample gives NaN.

#include <cstddef>
#include <span>
#include <vector>

namespace railval::assessment {

struct SlidingMean {
  std::vector<double> value;        // window means
  std::vector<double> centre_m;     // window centres [m]
  std::vector<std::size_t> sample;  // first record sample at or beyond the centre
};

// distance must be non-decreasing (std::invalid_argument otherwise) and as
// long as values; window_m > 0, step_m > 0. Runs in O(samples + windows).
SlidingMean sliding_mean_by_distance(std::span<const double> distance_m,
                                     std::span<const double> values, double window_m,
                                     double step_m);

}  // namespace railval::assessment
