#pragma once
// One self-contained, interactive HTML page per campaign or comparison:
// per-position charts, theory-vs-test charts with error bars, time
// histories, spectra, tables with verdicts and the settings used. Charts
// are Vega-Lite specs rendered by the vendored Vega bundles inlined into the
// page (reports/vendor); a Content-Security-Policy forbids every network
// request, so the page works offline and cannot leak or fetch anything.
//
// The page's status element <pre id="railval-status"> holds, once every
// chart has been embedded, one JSON line
//   {"done": true, "charts": N, "rendered": N, "errors": [...], "blocked": [...], "warnings": [...]}
// (errors: script errors, unhandled rejections, failed charts; blocked:
// requests the CSP refused; warnings: Vega/Vega-Lite warnings), for tests
// and for anyone who wants to know whether a page rendered.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "railval/reports/report_data.hpp"

namespace railval::reports {

class HtmlReport {
 public:
  struct Options {
    // Most samples per curve after min/max decimation (decimation.hpp):
    // 2000 is about 4 per pixel of a full-width chart and keeps a report of
    // hundreds of series at a few MB (~9 bytes per number).
    std::size_t max_points_per_series = 2000;
    // Significant digits of the numbers in the chart data: 7 resolves 1 ms in
    // 1000 s and 0.1 m in 100 km, finer than a chart or tooltip shows.
    int significant_digits = 7;
    std::string renderer = "svg";  // "svg" (sharp, selectable text) or "canvas" (faster with many points)
    int chart_width_px = 520;      // plot area of one chart
    int chart_height_px = 240;

    // Empty when the options are usable, else what is wrong ("renderer: expected svg or canvas, got x").
    std::string validate() const;
  };

  // Throws std::invalid_argument with validate()'s text for bad options.
  explicit HtmlReport(std::string title);
  HtmlReport(std::string title, Options options);

  // Key/value table "Settings used".
  void add_settings(std::vector<std::pair<std::string, std::string>> settings);
  // One chart per index: value vs vehicle position, one line per group, the
  // limit as a rule; dropdowns for mode/speed/line where there is a choice;
  // click a legend entry to highlight a group; tooltips.
  void add_positions(std::vector<PositionPoint> points);
  // One chart per index: test mean with ±1 std error bars and theory as
  // points vs vehicle position; dropdowns for group/mode/speed/line/section
  // where there is a choice; tooltips with deviation and verdict.
  void add_comparison(std::vector<ComparisonPoint> points);
  // One chart per channel, its sources (theory, test, ...) overlaid;
  // drag to pan, wheel to zoom (interval bound to the scales).
  void add_time_histories(std::string title, std::vector<Series> series);
  // As add_time_histories with a log y axis (samples with y <= 0 left out).
  void add_spectra(std::string title, std::vector<Series> series);
  // HTML table, verdict cells coloured.
  void add_table(Table table);
  // Any Vega-Lite spec (no "$schema" needed; "data.values" inline: a spec
  // that loads a URL is refused by the page's CSP and reported as blocked).
  void add_chart(std::string title, nlohmann::json vega_lite_spec);

  std::size_t chart_count() const;  // charts the page will embed
  const std::string& title() const { return title_; }

  std::string html() const;  // the whole self-contained page
  // Writes html() atomically (temporary beside `file`, renamed; missing
  // folders created). Throws std::runtime_error when it cannot be written.
  void write(const std::filesystem::path& file) const;

 private:
  struct Chart {
    std::string title;
    nlohmann::json spec;
  };
  // A section of the page: a heading, optional HTML (escaped at add time)
  // and charts below it.
  struct Block {
    std::string heading;
    std::string html;
    std::vector<Chart> charts;
  };
  std::string title_;
  Options options_;
  std::vector<Block> blocks_;
};

}  // namespace railval::reports
