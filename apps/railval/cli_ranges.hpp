#pragma once
// Command-line ranges: "START:STEP:STOP" (inclusive grid) and "T0:T1"
// (closed interval). Bad text throws InputError naming the option.

#include <string_view>
#include <utility>
#include <vector>

namespace railval::app {

struct Interval {
  double begin = 0.0;
  double end = 0.0;
};

// "T0:T1" with T0 < T1, both finite.
Interval parse_interval(std::string_view text, std::string_view option);

// "START:STEP:STOP", STEP > 0 and START <= STOP: START, START+STEP, ... up to
// STOP inclusive (STOP is included when it lies within 1e-9 STEP of the grid).
// Each point is START + i STEP rounded to the decimals START and STEP are
// written with, so "-8:0.1:8" gives -0.2, not -0.1999999999999993.
std::vector<double> parse_range(std::string_view text, std::string_view option);

}  // namespace railval::app
