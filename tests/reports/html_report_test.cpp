// Tests of the page HtmlReport writes: self-contained (the three vendored
// bundles inline, nothing requested from outside, a CSP that forbids it),
// user text escaped, data valid JSON with NaN as null, long curves
// decimated so that hundreds of them stay a few MB. Whether the page really
// renders is html_report_browser_test.cpp.

#include "railval/reports/html_report.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "railval/acquisition/input_error.hpp"
#include "report_test_support.hpp"

namespace railval::reports {
namespace {

using testing::embedded_specs;
using testing::full_report;
using testing::kFullReportCharts;
using testing::read_file;
using testing::test_dir;

std::string vendored(const char* name) {
  return read_file(std::filesystem::path(RAILVAL_REPORTS_VENDOR_DIR) / name);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Tests that the page carries the three bundles byte for byte, each in its
// own inline <script>, and that outside them the page names no http(s) URL
// and loads nothing by src/href (the browser test checks nothing is fetched).
TEST(HtmlReport, PageIsSelfContained) {
  std::string html = full_report().html();
  for (const char* bundle : {"vega.min.js", "vega-lite.min.js", "vega-embed.min.js"}) {
    const std::string text = vendored(bundle);
    ASSERT_GT(text.size(), 10000u) << bundle;
    const std::size_t at = html.find("<script>" + text + "</script>");
    ASSERT_NE(at, std::string::npos) << bundle << " is not inline in the page";
    html.erase(at, text.size() + 17);
  }
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(<(script|img|link|iframe)[^>]*\s(src|href)=)")));
  // Only in-page anchors (the contents list) are links.
  EXPECT_EQ(count(html, "href=\""), count(html, "href=\"#section-"));
}

// Tests that the CSP meta tag forbids every network request and comes
// before the first script, so it governs all of them.
TEST(HtmlReport, ContentSecurityPolicyComesFirst) {
  const std::string html = full_report().html();
  const std::string csp =
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src "
      "'unsafe-inline'; style-src 'unsafe-inline'; img-src data:\">";
  const std::size_t at = html.find(csp);
  ASSERT_NE(at, std::string::npos);
  EXPECT_LT(at, html.find("<script"));
  EXPECT_EQ(count(html, "Content-Security-Policy"), 1u);
  EXPECT_EQ(html.find("unsafe-eval"), std::string::npos);  // Vega runs through its AST interpreter
}

// Tests that titles, settings, table cells and headings are HTML-escaped:
// none of the markup in full_report()'s strings survives raw.
TEST(HtmlReport, UserTextIsEscaped) {
  const std::string html = full_report().html();
  EXPECT_NE(html.find("<title>Campaign &lt;A&amp;B&gt; &quot;test&quot;</title>"), std::string::npos);
  EXPECT_NE(html.find("<h1>Campaign &lt;A&amp;B&gt; &quot;test&quot;</h1>"), std::string::npos);
  EXPECT_NE(html.find("<td>&lt;script&gt;</td><td>x &lt; y &amp;&amp; y &gt; z</td>"), std::string::npos);
  EXPECT_EQ(html.find("<A&B>"), std::string::npos);
  EXPECT_EQ(html.find("x < y"), std::string::npos);
}

// Tests that the settings table and the verdict table appear, with the
// verdict cells coloured by verdict.
TEST(HtmlReport, SettingsAndTablesAppear) {
  const std::string html = full_report().html();
  EXPECT_NE(html.find("<h2>Settings used</h2>"), std::string::npos);
  EXPECT_NE(html.find("<td>profile</td><td>TB10761</td>"), std::string::npos);
  EXPECT_NE(html.find("<h2>Verdicts</h2>"), std::string::npos);
  EXPECT_NE(html.find("<td>0.41</td><td class=\"verdict verdict-good\">pass</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>0.86</td><td class=\"verdict verdict-bad\">fail</td>"), std::string::npos);
}

// Tests that the embedded specs are one valid JSON array with a chart
// element per spec, and NaN data came out as null.
TEST(HtmlReport, SpecsAreValidJsonWithNaNAsNull) {
  HtmlReport report = full_report();
  report.add_positions({{"G1", "push", "tangent", 80.0, 0, "HXD1", "sperling_lateral", std::nan(""),
                         2.75, "n/a", "1"}});
  const std::string html = report.html();
  const nlohmann::json specs = embedded_specs(html);
  ASSERT_TRUE(specs.is_array());
  ASSERT_EQ(specs.size(), kFullReportCharts + 1);
  ASSERT_EQ(report.chart_count(), specs.size());
  for (std::size_t k = 0; k < specs.size(); ++k) {
    EXPECT_NE(html.find("id=\"railval-chart-" + std::to_string(k) + "\""), std::string::npos) << k;
  }
  const nlohmann::json& value = specs.back()["data"]["values"][0]["value"];
  EXPECT_TRUE(value.is_null()) << value;
  const std::size_t data = html.find("id=\"railval-specs\"");
  const std::string text = html.substr(data, html.find("</script>", data) - data);
  EXPECT_EQ(text.find("NaN"), std::string::npos);  // (the bundles' own code does say NaN)
}

// Tests that a long curve is decimated in the page and its peak survives
// exactly (12.5 has an exact 7-digit form, so rounding cannot hide a loss).
TEST(HtmlReport, LongSeriesAreDecimatedKeepingThePeak) {
  Series s{"V1.W1.L.Q_kN", "test", "s", "kN", {}, {}};
  for (int k = 0; k < 100000; ++k) {
    s.x.push_back(k * 1e-3);
    s.y.push_back(k == 61234 ? 12.5 : std::sin(k * 1e-2));
  }
  HtmlReport report("decimation");
  report.add_time_histories("Q", {s});
  const nlohmann::json specs = embedded_specs(report.html());
  const nlohmann::json& values = specs[0]["data"]["values"][0];
  ASSERT_LE(values["y"].size(), 2000u);
  EXPECT_EQ(values["x"].size(), values["y"].size());
  double top = -1;
  for (const auto& v : values["y"]) top = std::max(top, v.get<double>());
  EXPECT_EQ(top, 12.5);
  EXPECT_EQ(values["x"].front().get<double>(), 0.0);
  EXPECT_EQ(values["x"].back().get<double>(), 99.999);
}

// Tests that 200 channels of 20 000 samples (80 MB as undecimated JSON)
// make a page below the bound the decimation promises: the bundles plus at
// most max_points (x, y) pairs per series of at most 12 bytes each
// ("-0.1234567," is 11) plus 64 kB of page around them.
TEST(HtmlReport, HundredsOfSeriesStayAFewMegabytes) {
  std::vector<Series> series;
  for (int c = 0; c < 200; ++c) {
    Series s{fmt::format("V{}.ay_m_s2", c), "test", "s", "m/s^2", {}, {}};
    for (int k = 0; k < 20000; ++k) {
      s.x.push_back(k * 2e-3);
      s.y.push_back(std::sin(k * 1e-3 * (c + 1)) * 0.7 + 0.01 * c);
    }
    series.push_back(std::move(s));
  }
  HtmlReport report("size");
  report.add_time_histories("accelerations", series);
  const std::size_t bundles = vendored("vega.min.js").size() + vendored("vega-lite.min.js").size() +
                              vendored("vega-embed.min.js").size();
  const std::size_t bound = bundles + 200u * 2000u * 2u * 12u + 65536u;
  const std::size_t size = report.html().size();
  EXPECT_LT(size, bound);
  EXPECT_LT(size, 11u << 20);  // "a few MB"
}

// Tests that write() leaves exactly the page at the target (folders made,
// no temporary left beside it).
TEST(HtmlReport, WriteIsAtomicAndComplete) {
  const auto dir = test_dir();
  const HtmlReport report = full_report();
  report.write(dir / "out" / "report.html");
  EXPECT_EQ(read_file(dir / "out" / "report.html"), report.html());
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir / "out")) ++files;
  EXPECT_EQ(files, 1u);
}

// Tests that bad input is refused with a message that says where and what.
TEST(HtmlReport, RefusesBadInputWithClearMessages) {
  HtmlReport report("bad");
  try {
    report.add_table({"Verdicts", {"run", "verdict"}, {{"a", "pass"}, {"b"}}, 1});
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("row 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected 2 cells (one per column), got 1"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(report.add_table({"t", {"a"}, {}, 1}), InputError);
  try {
    report.add_spectra("s", {{"V1.az", "test", "Hz", "(m/s^2)^2/Hz", {1, 2, 3}, {1, 2}}});
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("channel 'V1.az'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("got 3 and 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(report.add_time_histories("t", {{"Q", "theory", "s", "kN", {0}, {1}},
                                               {"Q", "test", "m", "kN", {0}, {1}}}),
               InputError);
  EXPECT_EQ(report.chart_count(), 0u);  // nothing half-added
}

TEST(HtmlReport, OptionsValidateExplains) {
  HtmlReport::Options options;
  EXPECT_EQ(options.validate(), "");
  options.renderer = "webgl";
  EXPECT_EQ(options.validate(), "renderer: expected svg or canvas, got 'webgl'");
  EXPECT_THROW(HtmlReport("x", options), std::invalid_argument);
  options = {};
  options.max_points_per_series = 3;
  EXPECT_NE(options.validate().find("max_points_per_series: expected >= 4"), std::string::npos);
}

}  // namespace
}  // namespace railval::reports
