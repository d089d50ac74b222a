#pragma once
// The results a report shows: per-position index maxima of campaign runs,
// theory beside test, sampled curves and tables. Plain data, filled by the
// caller (validation/, apps/); HtmlReport turns them into charts.

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace railval::reports {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One per-position result: the largest value of an index on one vehicle in one run.
struct PositionPoint {
  std::string group, mode, line;  // campaign run coordinates
  double speed_kmh = 0;           // run speed, km/h
  int position = 0;               // vehicle number in the train, 0 = front
  std::string vehicle;            // vehicle type name
  // derailment_coefficient, wheel_load_reduction_rate, axle_lateral_force,
  // sperling_lateral, sperling_vertical (any name: one chart per distinct index)
  std::string index;
  double value = kNaN;          // in `unit`; NaN (not computed) is shown as a gap
  std::optional<double> limit;  // the profile's limit in `unit`, drawn as a rule
  std::string verdict;          // "pass", "fail", ... (shown in tooltips)
  std::string unit;             // "1" for ratios, "kN", ...
};

// Theory beside test for one index, run, position and section.
struct ComparisonPoint {
  std::string group, mode, line;
  double speed_kmh = 0;  // km/h
  int position = 0;      // vehicle number in the train, 0 = front
  std::string index, section, unit;
  double test_mean = kNaN, test_std = kNaN;  // over the test's repeats, in `unit`
  int test_count = 0;                        // repeats behind test_mean
  double theory = kNaN;                      // in `unit`
  double deviation = kNaN;                   // (test_mean - theory)/|theory|, 1
  std::optional<double> limit;               // in `unit`
  std::string verdict;                       // of the comparison: agree/disagree/n/a
};

// A sampled curve (time history or spectrum) of one channel and source.
struct Series {
  std::string channel;         // e.g. "V3.W1.L.Q_kN"
  std::string source;          // "theory" or "test" (or a run id)
  std::string x_unit, y_unit;  // "s" or "m" or "Hz"; "kN", "m/s^2", "kN^2/Hz"...
  std::vector<double> x, y;    // same length; NaN in y is a gap
};

// A plain table. Cells of verdict_column are coloured by their verdict
// (pass/agree/ok green, fail/disagree red, warn/marginal amber, else grey).
struct Table {
  std::string title;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  // each as wide as `columns`
  std::optional<std::size_t> verdict_column;   // 0-based, < columns.size()
};

}  // namespace railval::reports
