#include "vega_specs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>
#include <variant>

#include "railval/acquisition/input_error.hpp"
#include "railval/reports/decimation.hpp"
#include "railval/reports/html_escape.hpp"

namespace railval::reports::detail {
namespace {

using nlohmann::json;

// Indices of `items` grouped by key, groups in order of first appearance.
template <class T, class Key>
std::vector<std::vector<std::size_t>> group_by(const std::vector<T>& items, Key key) {
  std::vector<std::vector<std::size_t>> groups;
  std::map<std::string, std::size_t> slot;
  for (std::size_t k = 0; k < items.size(); ++k) {
    const auto [it, fresh] = slot.emplace(key(items[k]), groups.size());
    if (fresh) groups.emplace_back();
    groups[it->second].push_back(k);
  }
  return groups;
}

std::string with_unit(const std::string& name, const std::string& unit) {
  return unit.empty() || unit == "1" ? name : fmt::format("{} ({})", name, unit);
}

// A run coordinate that gets a dropdown when its values differ among the
// chart's points: adds the bound parameter and its filter.
struct Choice {
  std::string field, label;
  std::vector<std::variant<std::string, double>> values;  // sorted, distinct
};

void add_dropdowns(json& spec, const std::vector<Choice>& choices) {
  json params = json::array(), filters = json::array();
  for (const auto& c : choices) {
    if (c.values.size() < 2) continue;
    json options = json::array();
    for (const auto& v : c.values) {
      if (const auto* s = std::get_if<std::string>(&v)) options.push_back(*s);
      else options.push_back(std::get<double>(v));
    }
    const std::string param = "choose_" + c.field;
    params.push_back({{"name", param},
                      {"value", options[0]},
                      {"bind", {{"input", "select"}, {"options", options}, {"name", c.label + " "}}}});
    filters.push_back({{"filter", fmt::format("datum.{} == {}", c.field, param)}});
  }
  if (!params.empty()) {
    spec["params"] = params;
    spec["transform"] = filters;
  }
}

template <class T>
Choice choice_of(const std::vector<T>& items, const std::vector<std::size_t>& which, std::string field,
                 std::string label, std::string T::*member) {
  std::set<std::string> distinct;
  for (const auto k : which) distinct.insert(items[k].*member);
  Choice c{std::move(field), std::move(label), {}};
  for (const auto& v : distinct) c.values.emplace_back(v);
  return c;
}

template <class T>
Choice speed_choice(const std::vector<T>& items, const std::vector<std::size_t>& which) {
  std::set<double> distinct;
  for (const auto k : which) distinct.insert(items[k].speed_kmh);
  Choice c{"speed_kmh", "speed (km/h)", {}};
  for (const auto v : distinct) c.values.emplace_back(v);
  return c;
}

json optional_number(const std::optional<double>& v, int digits) {
  return v ? json_number(*v, digits) : json(nullptr);
}

// The limit as a rule when it is one value for the whole chart, else as a
// dashed line over the positions (e.g. an axle-load-dependent H limit).
template <class T>
void add_limit_layer(json& layers, const std::vector<T>& items, const std::vector<std::size_t>& which,
                     const std::string& y_title) {
  std::set<double> limits;
  for (const auto k : which) {
    if (items[k].limit) limits.insert(*items[k].limit);
  }
  if (limits.empty()) return;
  const json style = {{"color", "#c0392b"}, {"strokeDash", {6, 4}}, {"strokeWidth", 1.5}};
  if (limits.size() == 1) {
    json mark = style;
    mark["type"] = "rule";
    layers.push_back({{"data", {{"values", json::array({{{"limit", *limits.begin()}}})}}},
                      {"mark", mark},
                      {"encoding",
                       {{"y", {{"field", "limit"}, {"type", "quantitative"}, {"title", y_title}}},
                        {"tooltip", json::array({{{"field", "limit"}, {"title", "limit"}}})}}}});
    return;
  }
  json mark = style;
  mark["type"] = "line";
  mark["interpolate"] = "step";
  layers.push_back(
      {{"transform", json::array({{{"filter", "isValid(datum.limit)"}}})},
       {"mark", mark},
       {"encoding",
        {{"x", {{"field", "position"}, {"type", "quantitative"}}},
         {"y", {{"field", "limit"}, {"type", "quantitative"}, {"aggregate", "max"}, {"title", y_title}}},
         {"detail", {{"field", "group"}}}}}});
}

const json kPositionAxis = {{"field", "position"},
                            {"type", "quantitative"},
                            {"title", "vehicle position (0 = front)"},
                            {"axis", {{"tickMinStep", 1}, {"format", "d"}}},
                            {"scale", {{"nice", false}, {"padding", 10}}}};

json tooltip(std::initializer_list<std::pair<const char*, const char*>> fields,
             std::initializer_list<std::pair<const char*, const char*>> formatted = {}) {
  json t = json::array();
  for (const auto& [field, title] : fields) t.push_back({{"field", field}, {"title", title}});
  for (const auto& [field, format] : formatted) {
    t.push_back({{"field", field}, {"type", "quantitative"}, {"format", format}});
  }
  return t;
}

}  // namespace

Charts position_charts(const std::vector<PositionPoint>& points, const SpecStyle& style) {
  Charts charts;
  const int d = style.significant_digits;
  for (const auto& which : group_by(points, [](const PositionPoint& p) { return p.index; })) {
    const PositionPoint& first = points[which.front()];
    json values = json::array();
    for (const auto k : which) {
      const PositionPoint& p = points[k];
      values.push_back({{"group", p.group}, {"mode", p.mode}, {"line", p.line},
                        {"speed_kmh", json_number(p.speed_kmh, d)}, {"position", p.position},
                        {"vehicle", p.vehicle}, {"value", json_number(p.value, d)},
                        {"limit", optional_number(p.limit, d)}, {"verdict", p.verdict}});
    }
    const std::string y_title = with_unit(first.index, first.unit);
    json layers = json::array();
    layers.push_back(
        {{"mark", {{"type", "line"}, {"point", {{"filled", true}, {"size", 50}}}}},
         {"params", json::array({{{"name", "pick_group"},
                                  {"select", {{"type", "point"}, {"fields", {"group"}}}},
                                  {"bind", "legend"}}})},
         {"encoding",
          {{"x", kPositionAxis},
           {"y", {{"field", "value"}, {"type", "quantitative"}, {"title", y_title}}},
           {"color", {{"field", "group"}, {"type", "nominal"}, {"title", "group (click)"}}},
           {"opacity", {{"condition", {{"param", "pick_group"}, {"value", 1}}}, {"value", 0.15}}},
           {"tooltip", tooltip({{"group", "group"}, {"mode", "mode"}, {"line", "line"},
                                {"speed_kmh", "speed (km/h)"}, {"position", "position"},
                                {"vehicle", "vehicle"}, {"verdict", "verdict"}},
                               {{"value", ".4g"}, {"limit", ".4g"}})}}}});
    add_limit_layer(layers, points, which, y_title);
    json spec = {{"title", y_title},
                 {"width", style.width_px},
                 {"height", style.height_px},
                 {"data", {{"values", values}}},
                 {"layer", layers}};
    add_dropdowns(spec, {choice_of(points, which, "mode", "mode", &PositionPoint::mode),
                         speed_choice(points, which),
                         choice_of(points, which, "line", "line", &PositionPoint::line)});
    charts.emplace_back(y_title, std::move(spec));
  }
  return charts;
}

Charts comparison_charts(const std::vector<ComparisonPoint>& points, const SpecStyle& style) {
  Charts charts;
  const int d = style.significant_digits;
  for (const auto& which : group_by(points, [](const ComparisonPoint& p) { return p.index; })) {
    const ComparisonPoint& first = points[which.front()];
    json values = json::array();
    for (const auto k : which) {
      const ComparisonPoint& p = points[k];
      values.push_back({{"group", p.group}, {"mode", p.mode}, {"line", p.line},
                        {"speed_kmh", json_number(p.speed_kmh, d)}, {"position", p.position},
                        {"section", p.section}, {"test_mean", json_number(p.test_mean, d)},
                        {"test_std", json_number(p.test_std, d)},
                        {"test_low", json_number(p.test_mean - p.test_std, d)},
                        {"test_high", json_number(p.test_mean + p.test_std, d)},
                        {"test_count", p.test_count}, {"theory", json_number(p.theory, d)},
                        {"deviation", json_number(p.deviation, d)},
                        {"limit", optional_number(p.limit, d)}, {"verdict", p.verdict}});
    }
    const std::string y_title = with_unit(first.index, first.unit);
    const json tips = tooltip({{"group", "group"}, {"mode", "mode"}, {"line", "line"},
                               {"speed_kmh", "speed (km/h)"}, {"section", "section"},
                               {"position", "position"}, {"test_count", "test repeats"},
                               {"verdict", "verdict"}},
                              {{"test_mean", ".4g"}, {"test_std", ".3g"}, {"theory", ".4g"},
                               {"deviation", "+.1%"}});
    // The legend comes from constant colour data ("test", "theory") shared by the layers.
    const json color_scale = {{"domain", {"test", "theory"}}, {"range", {"#1f77b4", "#d62728"}}};
    json layers = json::array();
    layers.push_back({{"mark", {{"type", "errorbar"}, {"ticks", true}}},
                      {"encoding",
                       {{"x", kPositionAxis},
                        {"y", {{"field", "test_low"}, {"type", "quantitative"}, {"title", y_title}}},
                        {"y2", {{"field", "test_high"}}},
                        {"color", {{"datum", "test"}, {"scale", color_scale}, {"title", "source"}}}}}});
    layers.push_back({{"mark", {{"type", "point"}, {"filled", true}, {"size", 60}}},
                      {"encoding",
                       {{"x", kPositionAxis},
                        {"y", {{"field", "test_mean"}, {"type", "quantitative"}, {"title", y_title}}},
                        {"color", {{"datum", "test"}}},
                        {"tooltip", tips}}}});
    layers.push_back({{"mark", {{"type", "point"}, {"shape", "diamond"}, {"filled", true}, {"size", 80}}},
                      {"encoding",
                       {{"x", kPositionAxis},
                        {"y", {{"field", "theory"}, {"type", "quantitative"}, {"title", y_title}}},
                        {"color", {{"datum", "theory"}}},
                        {"tooltip", tips}}}});
    add_limit_layer(layers, points, which, y_title);
    const std::string title = y_title + ": theory vs test (mean ± 1 std)";
    json spec = {{"title", title},
                 {"width", style.width_px},
                 {"height", style.height_px},
                 {"data", {{"values", values}}},
                 {"layer", layers}};
    add_dropdowns(spec, {choice_of(points, which, "group", "group", &ComparisonPoint::group),
                         choice_of(points, which, "mode", "mode", &ComparisonPoint::mode),
                         speed_choice(points, which),
                         choice_of(points, which, "line", "line", &ComparisonPoint::line),
                         choice_of(points, which, "section", "section", &ComparisonPoint::section)});
    charts.emplace_back(title, std::move(spec));
  }
  return charts;
}

Charts series_charts(const std::vector<Series>& series, bool log_y, const SpecStyle& style) {
  for (const Series& s : series) {
    if (s.x.size() != s.y.size()) {
      throw_input_error({.file = "report series", .row = 0, .channel = s.channel},
                        fmt::format("source '{}': expected x and y of equal length, got {} and {}",
                                    s.source, s.x.size(), s.y.size()));
    }
  }
  Charts charts;
  const int d = style.significant_digits;
  for (const auto& which : group_by(series, [](const Series& s) { return s.channel; })) {
    const Series& first = series[which.front()];
    json values = json::array();
    for (const auto k : which) {
      const Series& s = series[k];
      if (s.x_unit != first.x_unit || s.y_unit != first.y_unit) {
        throw_input_error({.file = "report series", .row = 0, .channel = s.channel},
                          fmt::format("source '{}': expected the units of source '{}' ({} over {}), "
                                      "got {} over {}",
                                      s.source, first.source, first.y_unit, first.x_unit, s.y_unit,
                                      s.x_unit));
      }
      const Decimated kept = decimate_min_max(s.x, s.y, style.max_points);
      json x = json::array(), y = json::array();
      for (std::size_t i = 0; i < kept.x.size(); ++i) {
        x.push_back(json_number(kept.x[i], d));
        y.push_back(json_number(kept.y[i], d));
      }
      // Columns, unfolded in the browser (flatten): half the size of one object per sample.
      values.push_back({{"source", s.source}, {"x", std::move(x)}, {"y", std::move(y)}});
    }
    const std::string& xu = first.x_unit;
    const std::string x_name = xu == "s" ? "time" : xu == "m" ? "distance" : xu == "Hz" ? "frequency" : "x";
    json transform = json::array({{{"flatten", {"x", "y"}}}});
    // A log axis cannot show y <= 0 (a spectrum's zero bins): left out, not an error.
    if (log_y) transform.push_back({{"filter", "isValid(datum.y) && datum.y > 0"}});
    json y_axis = {{"field", "y"}, {"type", "quantitative"}, {"title", with_unit(first.channel, first.y_unit)}};
    if (log_y) y_axis["scale"] = {{"type", "log"}};
    else y_axis["scale"] = {{"zero", false}};
    json spec = {
        {"title", first.channel},
        {"width", style.width_px},
        {"height", style.height_px},
        {"data", {{"values", std::move(values)}}},
        {"transform", std::move(transform)},
        {"params", json::array({{{"name", "zoom"}, {"select", "interval"}, {"bind", "scales"}}})},
        {"mark", {{"type", "line"}, {"strokeWidth", 1}, {"clip", true}}},
        {"encoding",
         {{"x", {{"field", "x"}, {"type", "quantitative"}, {"title", with_unit(x_name, xu)},
                 {"scale", {{"zero", false}, {"nice", false}}}}},
          {"y", y_axis},
          {"color", {{"field", "source"}, {"type", "nominal"}, {"title", "source"}}}}}};
    charts.emplace_back(first.channel, std::move(spec));
  }
  return charts;
}

}  // namespace railval::reports::detail
