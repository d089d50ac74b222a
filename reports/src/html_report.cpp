#include "railval/reports/html_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/reports/html_escape.hpp"
#include "vega_specs.hpp"
#include "vendor_bundles.hpp"

namespace railval::reports {
namespace {

// Forbids every fetch, frame, form target and font: only the page's own
// inline scripts and styles and data: images (the export button's PNG) run.
constexpr std::string_view kCsp =
    "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:";

constexpr std::string_view kStyle = R"css(
body { font-family: system-ui, sans-serif; margin: 1.5em; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
nav ul { columns: 2; } .note { color: #555; font-size: 0.9em; }
.charts { display: flex; flex-wrap: wrap; gap: 1em; }
.chart { min-width: 300px; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: left; }
th { background: #f2f2f2; }
td.verdict-good { background: #d4f4dd; } td.verdict-bad { background: #f8d0d0; }
td.verdict-warn { background: #fbeec1; } td.verdict-none { background: #eee; }
#railval-status { color: #888; font-size: 0.75em; white-space: pre-wrap; }
)css";

// Records script errors, unhandled rejections, CSP refusals and Vega
// warnings into window.railvalStatus and shows it in #railval-status. It runs
// before the bundles so that an error in them is caught too.
constexpr std::string_view kStatusScript = R"js(
(function () {
  var s = window.railvalStatus = {done: false, charts: 0, rendered: 0, errors: [], blocked: [], warnings: []};
  var show = window.railvalShow = function () {
    var e = document.getElementById('railval-status');
    if (e) e.textContent = JSON.stringify(s);
  };
  var text = function (v) { return v && v.message ? String(v.message) : String(v); };
  window.addEventListener('error', function (e) {
    s.errors.push('error: ' + (e.message || text(e.error)) + (e.lineno ? ' (line ' + e.lineno + ')' : ''));
    show();
  });
  window.addEventListener('unhandledrejection', function (e) {
    s.errors.push('unhandled rejection: ' + text(e.reason));
    show();
  });
  document.addEventListener('securitypolicyviolation', function (e) {
    s.blocked.push(e.violatedDirective + ' ' + (e.blockedURI || '(inline)'));
    show();
  });
  // Vega and Vega-Lite log through console: keep their warnings and errors.
  var wrap = function (name, into) {
    var original = console[name];
    console[name] = function () {
      into.push(Array.prototype.map.call(arguments, text).join(' '));
      show();
      return original.apply(console, arguments);
    };
  };
  wrap('warn', s.warnings);
  wrap('error', s.errors);
})();
)js";

// Embeds every spec of #railval-specs into #railval-chart-<k>; a chart counts
// as rendered when its promise resolved and an svg or canvas is there.
constexpr std::string_view kEmbedScript = R"js(
(function () {
  var s = window.railvalStatus, show = window.railvalShow;
  var specs = JSON.parse(document.getElementById('railval-specs').textContent);
  var renderer = document.getElementById('railval-specs').getAttribute('data-renderer');
  s.charts = specs.length;
  show();
  var jobs = specs.map(function (spec, k) {
    var id = 'railval-chart-' + k;
    return vegaEmbed('#' + id, spec, {
      mode: 'vega-lite', renderer: renderer, ast: true,
      actions: {export: true, source: false, compiled: false, editor: false}
    }).then(function () {
      if (document.getElementById(id).querySelector('svg, canvas')) s.rendered += 1;
      else s.errors.push('chart ' + k + ': nothing drawn');
    }, function (err) {
      s.errors.push('chart ' + k + ': ' + (err && err.message ? err.message : String(err)));
    });
  });
  Promise.allSettled(jobs).then(function () { s.done = true; show(); });
})();
)js";

std::string verdict_class(std::string verdict) {
  std::transform(verdict.begin(), verdict.end(), verdict.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* good : {"pass", "ok", "agree", "within"}) {
    if (verdict == good) return "verdict-good";
  }
  for (const char* bad : {"fail", "disagree", "exceeded", "exceeds"}) {
    if (verdict == bad) return "verdict-bad";
  }
  for (const char* warn : {"warn", "warning", "marginal"}) {
    if (verdict == warn) return "verdict-warn";
  }
  return "verdict-none";
}

std::string table_html(const Table& table) {
  std::string out = "<table>\n<thead><tr>";
  for (const auto& c : table.columns) out += "<th>" + html_escape(c) + "</th>";
  out += "</tr></thead>\n<tbody>\n";
  for (const auto& row : table.rows) {
    out += "<tr>";
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (table.verdict_column && *table.verdict_column == k) {
        out += "<td class=\"verdict " + verdict_class(row[k]) + "\">" + html_escape(row[k]) + "</td>";
      } else {
        out += "<td>" + html_escape(row[k]) + "</td>";
      }
    }
    out += "</tr>\n";
  }
  return out + "</tbody>\n</table>\n";
}

}  // namespace

std::string HtmlReport::Options::validate() const {
  if (max_points_per_series < 4) {
    return fmt::format("max_points_per_series: expected >= 4 (both ends and one min/max pair), got {}",
                       max_points_per_series);
  }
  if (significant_digits < 3 || significant_digits > 17) {
    return fmt::format("significant_digits: expected 3..17, got {}", significant_digits);
  }
  if (renderer != "svg" && renderer != "canvas") {
    return fmt::format("renderer: expected svg or canvas, got '{}'", renderer);
  }
  if (chart_width_px < 50 || chart_height_px < 50) {
    return fmt::format("chart_width_px, chart_height_px: expected >= 50, got {} and {}", chart_width_px,
                       chart_height_px);
  }
  return {};
}

HtmlReport::HtmlReport(std::string title) : HtmlReport(std::move(title), Options{}) {}

HtmlReport::HtmlReport(std::string title, Options options)
    : title_(std::move(title)), options_(std::move(options)) {
  if (const std::string problem = options_.validate(); !problem.empty()) {
    throw std::invalid_argument("HtmlReport options: " + problem);
  }
}

void HtmlReport::add_settings(std::vector<std::pair<std::string, std::string>> settings) {
  Table table{"Settings used", {"setting", "value"}, {}, std::nullopt};
  for (auto& [key, value] : settings) table.rows.push_back({std::move(key), std::move(value)});
  blocks_.push_back({table.title, table_html(table), {}});
}

namespace {
detail::SpecStyle style_of(const HtmlReport::Options& o) {
  return {o.chart_width_px, o.chart_height_px, o.significant_digits, o.max_points_per_series};
}
}  // namespace

void HtmlReport::add_positions(std::vector<PositionPoint> points) {
  Block block{"Per-position maxima",
              "<p class=\"note\">Largest value of each index per vehicle position, one line per "
              "group (click the legend to highlight one); the dashed red line is the limit. Choose "
              "the run with the dropdowns below a chart.</p>\n",
              {}};
  for (auto& [title, spec] : detail::position_charts(points, style_of(options_))) {
    block.charts.push_back({std::move(title), std::move(spec)});
  }
  blocks_.push_back(std::move(block));
}

void HtmlReport::add_comparison(std::vector<ComparisonPoint> points) {
  Block block{"Theory vs test",
              "<p class=\"note\">Test: mean over the repeats with &#177;1 standard deviation error "
              "bars; theory: diamonds. The tooltip gives the deviation (theory &#8722; test)/test "
              "and the comparison's verdict.</p>\n",
              {}};
  for (auto& [title, spec] : detail::comparison_charts(points, style_of(options_))) {
    block.charts.push_back({std::move(title), std::move(spec)});
  }
  blocks_.push_back(std::move(block));
}

void HtmlReport::add_time_histories(std::string title, std::vector<Series> series) {
  Block block{std::move(title),
              "<p class=\"note\">Drag to pan, scroll to zoom, double-click to reset.</p>\n", {}};
  for (auto& [t, spec] : detail::series_charts(series, false, style_of(options_))) {
    block.charts.push_back({std::move(t), std::move(spec)});
  }
  blocks_.push_back(std::move(block));
}

void HtmlReport::add_spectra(std::string title, std::vector<Series> series) {
  Block block{std::move(title),
              "<p class=\"note\">Log scale (bins &#8804; 0 left out). Drag to pan, scroll to zoom, "
              "double-click to reset.</p>\n",
              {}};
  for (auto& [t, spec] : detail::series_charts(series, true, style_of(options_))) {
    block.charts.push_back({std::move(t), std::move(spec)});
  }
  blocks_.push_back(std::move(block));
}

void HtmlReport::add_table(Table table) {
  if (table.verdict_column && *table.verdict_column >= table.columns.size()) {
    throw_input_error({.file = "report table '" + table.title + "'", .row = 0, .channel = "verdict_column"},
                      fmt::format("expected a column index < {}, got {}", table.columns.size(),
                                  *table.verdict_column));
  }
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    if (table.rows[r].size() != table.columns.size()) {
      throw_input_error({.file = "report table '" + table.title + "'", .row = static_cast<std::int64_t>(r + 1)},
                        fmt::format("expected {} cells (one per column), got {}", table.columns.size(),
                                    table.rows[r].size()));
    }
  }
  blocks_.push_back({table.title, table_html(table), {}});
}

void HtmlReport::add_chart(std::string title, nlohmann::json vega_lite_spec) {
  Block block{title, {}, {}};
  block.charts.push_back({std::move(title), std::move(vega_lite_spec)});
  blocks_.push_back(std::move(block));
}

std::size_t HtmlReport::chart_count() const {
  std::size_t n = 0;
  for (const auto& b : blocks_) n += b.charts.size();
  return n;
}

std::string HtmlReport::html() const {
  std::string out;
  out.reserve(vendor::vega_js().size() + vendor::vega_lite_js().size() + vendor::vega_embed_js().size() +
              (1u << 16));
  const std::string title = html_escape(title_);
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += fmt::format("<meta http-equiv=\"Content-Security-Policy\" content=\"{}\">\n", kCsp);
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  out += fmt::format("<title>{}</title>\n<style>{}</style>\n<script>{}</script>\n</head>\n<body>\n", title,
                     kStyle, kStatusScript);
  out += fmt::format("<h1>{}</h1>\n<nav><ul>\n", title);
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    out += fmt::format("<li><a href=\"#section-{}\">{}</a></li>\n", b, html_escape(blocks_[b].heading));
  }
  out += "</ul></nav>\n";
  nlohmann::json specs = nlohmann::json::array();
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const Block& block = blocks_[b];
    out += fmt::format("<section id=\"section-{}\">\n<h2>{}</h2>\n{}", b, html_escape(block.heading), block.html);
    if (!block.charts.empty()) {
      out += "<div class=\"charts\">\n";
      for (const Chart& chart : block.charts) {
        out += fmt::format("<div class=\"chart\" id=\"railval-chart-{}\" aria-label=\"{}\"></div>\n",
                           specs.size(), html_escape(chart.title));
        specs.push_back(chart.spec);
      }
      out += "</div>\n";
    }
    out += "</section>\n";
  }
  out += "<pre id=\"railval-status\">{\"done\": false}</pre>\n";
  for (const std::string_view bundle : {vendor::vega_js(), vendor::vega_lite_js(), vendor::vega_embed_js()}) {
    out += "<script>";
    out += bundle;
    out += "</script>\n";
  }
  out += fmt::format("<script type=\"application/json\" id=\"railval-specs\" data-renderer=\"{}\">", options_.renderer);
  out += json_for_script(specs);
  out += "</script>\n<script>";
  out += kEmbedScript;
  out += "</script>\n</body>\n</html>\n";
  return out;
}

void HtmlReport::write(const std::filesystem::path& file) const {
  acquisition::write_file_atomically(file, html());
}

}  // namespace railval::reports
