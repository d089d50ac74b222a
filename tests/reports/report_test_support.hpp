#pragma once
// Helpers shared by the reports tests: a per-test temporary directory, a
// report with every kind of chart, and the page's embedded specs.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "railval/reports/html_report.hpp"

namespace railval::reports::testing {

// A fresh directory for the running test under RAILVAL_TEST_TMP (set by ctest).
inline std::filesystem::path test_dir() {
  const char* root = std::getenv("RAILVAL_TEST_TMP");
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path dir = root != nullptr ? std::filesystem::path(root)
                                              : std::filesystem::temp_directory_path() / "railval";
  dir /= std::string(info->test_suite_name()) + "." + info->name();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The JSON array of Vega-Lite specs a page embeds (parsing it also checks it is valid JSON).
inline nlohmann::json embedded_specs(const std::string& html) {
  const std::string open = "id=\"railval-specs\"";
  const std::size_t at = html.find(open);
  if (at == std::string::npos) return nullptr;
  const std::size_t begin = html.find('>', at) + 1;
  const std::size_t end = html.find("</script>", begin);
  return nlohmann::json::parse(html.substr(begin, end - begin));
}

// Charts in full_report(): 2 position indices + 2 comparison indices +
// 2 time-history channels + 1 spectrum channel.
inline constexpr std::size_t kFullReportCharts = 7;

// A campaign-like report with every chart kind: positions of 2 groups x
// 2 speeds on 4 vehicles (one index with a fixed limit, one with a
// per-vehicle limit), theory vs test in 2 sections, a 50 000-sample time
// history (decimated), a spectrum with zero bins, a verdict table, settings.
inline HtmlReport full_report() {
  HtmlReport report("Campaign <A&B> \"test\"");
  report.add_settings({{"profile", "TB10761"}, {"dt_s", "1e-4"}, {"<script>", "x < y && y > z"}});
  std::vector<PositionPoint> positions;
  for (const std::string group : {"G1 (loco + 3 wagons)", "G2"}) {
    for (const double speed : {80.0, 120.0}) {
      for (int pos = 0; pos < 4; ++pos) {
        const double q_p = 0.2 + 0.05 * pos + speed / 1000.0 + (group == "G2" ? 0.1 : 0.0);
        positions.push_back({group, "push", "curve R600", speed, pos, pos == 0 ? "HXD1" : "C80",
                             "derailment_coefficient", q_p, 0.8, q_p < 0.8 ? "pass" : "fail", "1"});
        const double p0_kN = pos == 0 ? 125.0 : 105.0;  // static wheel load
        positions.push_back({group, "push", "curve R600", speed, pos, pos == 0 ? "HXD1" : "C80",
                             "axle_lateral_force", 20.0 + 5.0 * pos, 10.0 + 2.0 * p0_kN / 3.0, "pass",
                             "kN"});
      }
    }
  }
  report.add_positions(positions);
  std::vector<ComparisonPoint> comparison;
  for (const std::string section : {"curve", "tangent"}) {
    for (int pos = 0; pos < 4; ++pos) {
      const double mean = 0.3 + 0.02 * pos, theory = mean * 1.08;
      comparison.push_back({"G1", "push", "curve R600", 80.0, pos, "derailment_coefficient", section, "1",
                            mean, 0.04, 5, theory, (theory - mean) / mean, 0.8, "agree"});
      comparison.push_back({"G1", "push", "curve R600", 80.0, pos, "sperling_lateral", section, "1", 2.4,
                            0.2, 5, 2.9, (2.9 - 2.4) / 2.4, 2.75, "disagree"});
    }
  }
  report.add_comparison(comparison);
  std::vector<Series> histories;
  for (const std::string source : {"theory", "test"}) {
    Series q{"V3.W1.L.Q_kN", source, "s", "kN", {}, {}};
    for (int k = 0; k < 50000; ++k) {
      const double t = k * 1e-3;
      q.x.push_back(t);
      q.y.push_back(30.0 * std::sin(2.0 * std::numbers::pi * 1.5 * t) + (source == "test" ? 2.0 : 0.0));
    }
    histories.push_back(q);
    histories.push_back({"V3.W1.L.P_kN", source, "s", "kN", {0.0, 0.5, 1.0}, {105.0, 98.0, 111.0}});
  }
  report.add_time_histories("Time histories", histories);
  std::vector<Series> spectra;
  for (const std::string source : {"theory", "test"}) {
    Series s{"V3.carbody.ay_m_s2", source, "Hz", "(m/s^2)^2/Hz", {}, {}};
    for (int k = 0; k < 256; ++k) {
      s.x.push_back(k * 0.25);
      s.y.push_back(k == 0 ? 0.0 : 1e-3 / (1.0 + std::pow(k * 0.25 - 1.2, 2)));
    }
    spectra.push_back(s);
  }
  report.add_spectra("Spectra", spectra);
  report.add_table({"Verdicts", {"run", "index", "value", "verdict"},
                    {{"G1 80 km/h", "Q/P", "0.41", "pass"}, {"G2 120 km/h", "Q/P", "0.86", "fail"}},
                    3});
  return report;
}

}  // namespace railval::reports::testing
