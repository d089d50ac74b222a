// Tests of the Vega-Lite specs built for each chart kind: the data rows,
// the dropdowns (only where a run coordinate has a choice), the limit
// drawn as a rule, the error bars, log spectra.

#include "vega_specs.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "railval/acquisition/input_error.hpp"

namespace railval::reports::detail {
namespace {

using nlohmann::json;

const json* find_param(const json& spec, const std::string& name) {
  if (!spec.contains("params")) return nullptr;
  for (const auto& p : spec["params"]) {
    if (p["name"] == name) return &p;
  }
  return nullptr;
}

const json* find_layer(const json& spec, const std::string& mark) {
  for (const auto& layer : spec["layer"]) {
    const json& m = layer["mark"];
    if ((m.is_string() && m == mark) || (m.is_object() && m["type"] == mark)) return &layer;
  }
  return nullptr;
}

std::vector<PositionPoint> two_groups_two_speeds() {
  std::vector<PositionPoint> points;
  for (const std::string group : {"G1", "G2"}) {
    for (const double speed : {120.0, 80.0}) {
      for (int pos = 0; pos < 3; ++pos) {
        points.push_back({group, "pull", "R800", speed, pos, "C80", "derailment_coefficient",
                          0.1 * pos + speed / 1000.0, 0.8, "pass", "1"});
      }
    }
  }
  return points;
}

// Tests that the speed (which differs) gets a dropdown with its values in
// ascending order and a filter, while mode and line (one value) get none.
TEST(VegaSpecs, PositionsDropdownsOnlyWhereThereIsAChoice) {
  const Charts charts = position_charts(two_groups_two_speeds(), {});
  ASSERT_EQ(charts.size(), 1u);
  const json& spec = charts[0].second;
  const json* speed = find_param(spec, "choose_speed_kmh");
  ASSERT_NE(speed, nullptr) << spec.dump();
  EXPECT_EQ((*speed)["bind"]["options"], json({80.0, 120.0}));
  EXPECT_EQ((*speed)["value"], 80.0);
  EXPECT_EQ(find_param(spec, "choose_mode"), nullptr);
  EXPECT_EQ(find_param(spec, "choose_line"), nullptr);
  EXPECT_EQ(spec["transform"], json::array({{{"filter", "datum.speed_kmh == choose_speed_kmh"}}}));
  EXPECT_EQ(spec["data"]["values"].size(), 12u);  // 2 groups x 2 speeds x 3 positions
}

// Tests that one limit for the whole chart is a rule at that value, and
// limits that differ by vehicle become a line over the positions.
TEST(VegaSpecs, PositionsLimitIsARule) {
  const json spec = position_charts(two_groups_two_speeds(), {})[0].second;
  const json* rule = find_layer(spec, "rule");
  ASSERT_NE(rule, nullptr) << spec.dump();
  EXPECT_EQ((*rule)["data"]["values"], json::array({{{"limit", 0.8}}}));

  auto points = two_groups_two_speeds();
  for (auto& p : points) p.limit = 10.0 + 2.0 * (100.0 + p.position) / 3.0;  // H limit, kN
  const json varying = position_charts(points, {})[0].second;
  EXPECT_EQ(find_layer(varying, "rule"), nullptr);
  EXPECT_EQ(varying["layer"].size(), 2u);  // values and the limit line
}

// Tests that the comparison's error bar spans mean ± 1 std and the theory
// and deviation are carried to the tooltip rows.
TEST(VegaSpecs, ComparisonErrorBarsAreMeanPlusMinusOneStd) {
  std::vector<ComparisonPoint> points;
  for (const std::string section : {"curve", "tangent"}) {
    points.push_back({"G1", "push", "R600", 80.0, 2, "sperling_lateral", section, "1", 2.5, 0.25, 4, 2.75,
                      0.1, 2.75, "agree"});
  }
  const Charts charts = comparison_charts(points, {});
  ASSERT_EQ(charts.size(), 1u);
  const json& spec = charts[0].second;
  const json& row = spec["data"]["values"][0];
  EXPECT_DOUBLE_EQ(row["test_low"].get<double>(), 2.25);
  EXPECT_DOUBLE_EQ(row["test_high"].get<double>(), 2.75);
  EXPECT_EQ(row["theory"], 2.75);
  EXPECT_EQ(row["deviation"], 0.1);
  const json* bars = find_layer(spec, "errorbar");
  ASSERT_NE(bars, nullptr);
  EXPECT_EQ((*bars)["encoding"]["y"]["field"], "test_low");
  EXPECT_EQ((*bars)["encoding"]["y2"]["field"], "test_high");
  EXPECT_NE(find_param(spec, "choose_section"), nullptr);  // two sections: a choice
  EXPECT_EQ(find_param(spec, "choose_group"), nullptr);
}

// Tests that the sources of a channel share one chart, with columns the
// browser flattens, zoom bound to the scales, and spectra on a log axis
// without their zero bins.
TEST(VegaSpecs, SeriesOneChartPerChannel) {
  const std::vector<Series> series = {{"Q", "theory", "s", "kN", {0, 1}, {1, 2}},
                                      {"P", "theory", "s", "kN", {0, 1}, {3, 4}},
                                      {"Q", "test", "s", "kN", {0, 1, 2}, {1, 2, std::nan("")}}};
  const Charts charts = series_charts(series, false, {});
  ASSERT_EQ(charts.size(), 2u);
  EXPECT_EQ(charts[0].first, "Q");
  const json& q = charts[0].second;
  ASSERT_EQ(q["data"]["values"].size(), 2u);
  EXPECT_EQ(q["data"]["values"][1]["source"], "test");
  EXPECT_TRUE(q["data"]["values"][1]["y"][2].is_null());
  EXPECT_EQ(q["transform"][0]["flatten"], json({"x", "y"}));
  EXPECT_EQ(q["params"][0]["bind"], "scales");
  EXPECT_EQ(q["encoding"]["x"]["title"], "time (s)");

  const json spectrum = series_charts({{"az", "test", "Hz", "(m/s^2)^2/Hz", {0, 1}, {0, 1e-3}}}, true, {})[0].second;
  EXPECT_EQ(spectrum["encoding"]["y"]["scale"]["type"], "log");
  EXPECT_EQ(spectrum["transform"][1]["filter"], "isValid(datum.y) && datum.y > 0");
  EXPECT_EQ(spectrum["encoding"]["x"]["title"], "frequency (Hz)");
}

TEST(VegaSpecs, SeriesUnitsMustAgreeWithinAChannel) {
  try {
    series_charts({{"Q", "theory", "s", "kN", {0}, {1}}, {"Q", "test", "s", "N", {0}, {1}}}, false, {});
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("channel 'Q'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected the units of source 'theory' (kN over s), got N over s"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace railval::reports::detail
