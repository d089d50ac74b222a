// Tests that a report renders in a real browser with no network: Debian's
// headless chromium opens the page from file://, runs the inline Vega
// bundles and the page's status script, and dumps the DOM; the status line
// must count every chart rendered, no script error and no request refused
// by the Content-Security-Policy. Broken pages must be caught the same way,
// so the check can fail.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "headless_browser.hpp"
#include "report_test_support.hpp"

namespace railval::reports {
namespace {

using testing::full_report;
using testing::kFullReportCharts;
using testing::test_dir;

using railval::test::BrowserResult;
using railval::test::open_in_chromium;

// Tests that a report with every chart kind renders all its charts offline,
// with no error and nothing blocked: the whole point of the vendored bundles
// and the CSP-compatible (AST-interpreted) Vega expressions.
TEST(HtmlReportBrowser, EveryChartRendersWithNoErrorsAndNoRequests) {
  const auto dir = test_dir();
  const HtmlReport report = full_report();
  ASSERT_EQ(report.chart_count(), kFullReportCharts);
  report.write(dir / "report.html");
  const BrowserResult result = open_in_chromium(dir / "report.html");
  ASSERT_FALSE(result.status.is_null()) << result.problem;
  const nlohmann::json& s = result.status;
  EXPECT_EQ(s.value("done", false), true) << s.dump();
  EXPECT_EQ(s.value("charts", -1), static_cast<int>(kFullReportCharts)) << s.dump();
  EXPECT_EQ(s.value("rendered", -1), static_cast<int>(kFullReportCharts)) << s.dump();
  EXPECT_TRUE(s["errors"].empty()) << s.dump();
  EXPECT_TRUE(s["blocked"].empty()) << s.dump();
  // Vega-Lite warns about specs it had to repair (a dropped encoding, a
  // log scale over zero): the report's own specs must need none.
  EXPECT_TRUE(s["warnings"].empty()) << s.dump();
}

// Tests that a chart whose spec Vega-Lite refuses is counted as not
// rendered and reported, while the others still render.
TEST(HtmlReportBrowser, AnInvalidSpecIsReported) {
  const auto dir = test_dir();
  HtmlReport report = full_report();
  report.add_chart("broken", {{"data", {{"values", nlohmann::json::array({{{"a", 1}}})}}},
                              {"mark", "no-such-mark"},
                              {"encoding", {{"x", {{"field", "a"}, {"type", "quantitative"}}}}}});
  report.write(dir / "report.html");
  const BrowserResult result = open_in_chromium(dir / "report.html");
  ASSERT_FALSE(result.status.is_null()) << result.problem;
  const nlohmann::json& s = result.status;
  EXPECT_EQ(s.value("done", false), true) << s.dump();
  EXPECT_EQ(s.value("charts", -1), static_cast<int>(kFullReportCharts + 1)) << s.dump();
  EXPECT_EQ(s.value("rendered", -1), static_cast<int>(kFullReportCharts)) << s.dump();
  ASSERT_FALSE(s["errors"].empty()) << s.dump();
  EXPECT_NE(s["errors"].dump().find("chart " + std::to_string(kFullReportCharts)), std::string::npos)
      << s.dump();
}

// Tests that the CSP refuses a network request and the page says so: an
// image from https injected into a copy of the page, and a chart that
// loads its data from a URL.
TEST(HtmlReportBrowser, ANetworkRequestIsBlockedAndReported) {
  const auto dir = test_dir();
  {
    std::string html = full_report().html();
    const std::size_t body = html.find("<body>");
    ASSERT_NE(body, std::string::npos);
    html.insert(body + 6, "<img src=\"https://example.com/x.png\" alt=\"\">");
    std::ofstream(dir / "img.html", std::ios::binary) << html;
    const BrowserResult result = open_in_chromium(dir / "img.html");
    ASSERT_FALSE(result.status.is_null()) << result.problem;
    const nlohmann::json& s = result.status;
    ASSERT_FALSE(s["blocked"].empty()) << s.dump();
    EXPECT_NE(s["blocked"].dump().find("example.com"), std::string::npos) << s.dump();
    EXPECT_NE(s["blocked"].dump().find("img-src"), std::string::npos) << s.dump();
  }
  {
    HtmlReport report("data from a URL");
    report.add_chart("remote", {{"data", {{"url", "https://example.com/data.json"}}},
                                {"mark", "point"},
                                {"encoding", {{"x", {{"field", "a"}, {"type", "quantitative"}}}}}});
    report.write(dir / "url.html");
    const BrowserResult result = open_in_chromium(dir / "url.html");
    ASSERT_FALSE(result.status.is_null()) << result.problem;
    const nlohmann::json& s = result.status;
    EXPECT_EQ(s.value("done", false), true) << s.dump();
    ASSERT_FALSE(s["blocked"].empty()) << s.dump();
    EXPECT_NE(s["blocked"].dump().find("connect-src"), std::string::npos) << s.dump();
  }
}

}  // namespace
}  // namespace railval::reports
