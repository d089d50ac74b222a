#include "railval/reports/comparison_report.hpp"

#include <fmt/format.h>

#include <cmath>

namespace railval::reports {
namespace {

std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : "-"; }

std::vector<Series> series_of(const std::vector<validation::ComparisonCurve>& curves) {
  std::vector<Series> out;
  for (const validation::ComparisonCurve& c : curves)
    out.push_back({fmt::format("{} V{} {}", c.run, c.position, c.channel), c.source, c.x_unit,
                   c.y_unit, c.x, c.y});
  return out;
}

}  // namespace

HtmlReport comparison_report(const std::string& title, const validation::ComparisonResult& r,
                             std::vector<std::pair<std::string, std::string>> settings) {
  HtmlReport report(title);
  settings.emplace_back("result", r.brief());
  report.add_settings(std::move(settings));

  std::vector<ComparisonPoint> points;
  for (const validation::ComparisonRow& row : r.rows) {
    if (row.metric != "maximum") continue;
    points.push_back({row.group, row.mode, row.line, row.speed_kmh, row.position, row.quantity,
                      row.section, row.unit == "-" ? "1" : row.unit, row.test.mean,
                      row.test.std_dev, static_cast<int>(row.test.count), row.theory,
                      row.deviation, std::nullopt, row.verdict});
  }
  report.add_comparison(std::move(points));

  Table table{"Theory against test",
              {"run", "position", "section", "quantity", "metric", "test mean", "test std",
               "n", "theory", "deviation", "tolerance", "verdict"},
              {},
              11};
  for (const validation::ComparisonRow& row : r.rows)
    table.rows.push_back({row.run, std::to_string(row.position), row.section, row.quantity,
                          row.metric, number(row.test.mean), number(row.test.std_dev),
                          std::to_string(row.test.count), number(row.theory),
                          number(row.deviation), number(row.tolerance), row.verdict});
  report.add_table(std::move(table));
  if (!r.histories.empty()) report.add_time_histories("Time histories", series_of(r.histories));
  if (!r.spectra.empty()) report.add_spectra("Power spectral densities (Welch)", series_of(r.spectra));
  return report;
}

}  // namespace railval::reports
