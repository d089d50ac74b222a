#pragma once
// Vega-Lite specs for the report's chart kinds, data inline (data.values).
// Private to reports/: HtmlReport is the public face.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "railval/reports/report_data.hpp"

namespace railval::reports::detail {

struct SpecStyle {
  int width_px = 520, height_px = 240;  // plot area
  int significant_digits = 7;           // of numbers in data.values
  std::size_t max_points = 2000;        // per curve after min/max decimation
};

// (title, spec) for each chart, in the order of first appearance of their index.
using Charts = std::vector<std::pair<std::string, nlohmann::json>>;

Charts position_charts(const std::vector<PositionPoint>& points, const SpecStyle& style);
Charts comparison_charts(const std::vector<ComparisonPoint>& points, const SpecStyle& style);
// One chart per channel, sources overlaid; log_y for spectra. Throws
// InputError when a series' x and y differ in length or a channel's series
// disagree on units.
Charts series_charts(const std::vector<Series>& series, bool log_y, const SpecStyle& style);

}  // namespace railval::reports::detail
