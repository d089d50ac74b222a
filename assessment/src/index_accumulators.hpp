#pragma once
// Running accumulators of the streaming assessment (assessment_engine.hpp):
// each holds the governing value of one item, index and section so far and
// where it occurred, so nothing of the record itself is kept to the end.

#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

namespace railval::assessment::detail {

// Where a sample lies: time, distance, speed (0 when the record lacks the
// channel; the row then leaves that field empty).
struct Loc {
  double t = 0, d = 0, v = 0;
};

// Running governing value of the kPeak statistic (first occurrence of the
// largest value, or of the largest magnitude when two-sided; NaN skipped),
// exactly as governing_value() over the same sequence.
struct PeakAccumulator {
  bool any = false;
  double value = 0;
  Loc loc;
  // True when x became the governing value.
  bool add(double x, bool two_sided, const Loc& where) {
    if (std::isnan(x)) return false;
    const double v = two_sided ? std::abs(x) : x;
    if (!any || v > value) {
      any = true;
      value = v;
      loc = where;
      return true;
    }
    return false;
  }
};

// Short-impulse rule of the derailment coefficient (DerailmentSettings): the
// exceedance of the limit in progress (it may span blocks) and, per slot,
// whether a failing exceedance touched it and the duration of the exceedance
// holding its governing value.
struct ImpulseTracker {
  std::size_t count = 0;          // samples of the exceedance in progress
  double peak = 0;                // its largest Q/P
  std::vector<char> touched;      // [slot] it has samples in the slot
  std::vector<char> holds;        // [slot] it holds the slot's governing value
  std::vector<char> failed;       // [slot] a failing exceedance touched the slot
  std::vector<double> governing;  // [slot] duration of the governing exceedance [s]; NaN none
};

struct LiftAccumulator {
  std::size_t count = 0;
  std::optional<Loc> first;
};

struct SperlingAccumulator {
  bool any = false;
  double w = 0;
  Loc loc;
};

}  // namespace railval::assessment::detail
