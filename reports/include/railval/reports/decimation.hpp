#pragma once
// Min/max decimation of a sampled curve for plotting: a report with hundreds
// of 100 000-sample channels must stay a few MB, yet a peak (the largest
// Q/P, the deepest unloading) must still be on the chart.

#include <cstddef>
#include <span>
#include <vector>

namespace railval::reports {

struct Decimated {
  std::vector<double> x, y;  // a subsequence of the input, original order
};

// Keeps at most `max_points` samples (max_points >= 4): the first and the
// last, and of each of (max_points - 2)/2 consecutive, nearly equal buckets
// of the samples between them the one with the smallest and the one with the
// largest y (NaN y is ignored; an all-NaN bucket keeps its first sample so the
// gap stays). So the global maximum and minimum of y and both ends survive
// exactly. A curve with at most max_points samples comes back unchanged.
// Throws std::invalid_argument when x and y differ in length or max_points < 4.
Decimated decimate_min_max(std::span<const double> x, std::span<const double> y,
                           std::size_t max_points);

}  // namespace railval::reports
