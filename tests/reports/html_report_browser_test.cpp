// Tests that a report renders in a real browser with no network: Debian's
// headless chromium opens the page from file://, runs the inline Vega
// bundles and the page's status script, and dumps the DOM; the status line
// must count every chart rendered, no script error and no request refused
// by the Content-Security-Policy. Broken pages must be caught the same way,
// so the check can fail.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report_test_support.hpp"

namespace railval::reports {
namespace {

using testing::full_report;
using testing::kFullReportCharts;
using testing::read_file;
using testing::test_dir;

// /usr/bin/chromium (Debian's package), else the first chromium on PATH.
std::filesystem::path find_chromium() {
  if (std::filesystem::exists("/usr/bin/chromium")) return "/usr/bin/chromium";
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "";
  std::size_t begin = 0;
  while (begin <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', begin), dirs.size());
    for (const char* name : {"chromium", "chromium-browser"}) {
      const std::filesystem::path candidate = std::filesystem::path(dirs.substr(begin, end - begin)) / name;
      if (!dirs.substr(begin, end - begin).empty() && std::filesystem::exists(candidate)) return candidate;
    }
    begin = end + 1;
  }
  return {};
}

std::string unescape_html_text(const std::string& text) {
  std::string out;
  for (std::size_t k = 0; k < text.size(); ++k) {
    if (text[k] != '&') {
      out += text[k];
      continue;
    }
    bool matched = false;
    for (const auto& [entity, c] : std::vector<std::pair<std::string, std::string>>{
             {"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}, {"&quot;", "\""}, {"&#39;", "'"}, {"&nbsp;", " "}}) {
      if (text.compare(k, entity.size(), entity) == 0) {
        out += c;
        k += entity.size() - 1;
        matched = true;
        break;
      }
    }
    if (!matched) out += '&';
  }
  return out;
}

struct BrowserResult {
  nlohmann::json status;  // the page's status line, null when there was none
  std::string problem;    // why there is no status (with chromium's stderr)
};

// Opens `page` in headless chromium with a fresh profile, all background
// networking off, and 20 s of virtual time (the page's timers and promises
// run to completion however slow the machine), and reads #railval-status.
BrowserResult open_in_chromium(const std::filesystem::path& page) {
  const std::filesystem::path chromium = find_chromium();
  if (chromium.empty()) {
    return {nullptr,
            "chromium not found (looked for /usr/bin/chromium and chromium on PATH): run "
            "scripts/install-deps.sh, which installs Debian's chromium package (CI does)"};
  }
  const std::filesystem::path dir = page.parent_path();
  const std::filesystem::path profile = dir / "chromium-profile", dom = dir / "dom.html",
                              errors = dir / "chromium-stderr.txt";
  std::filesystem::remove_all(profile);
  std::filesystem::create_directories(profile);
  // `timeout` ends a chromium that hangs (120 s wall: it takes seconds).
  const std::string command =
      "timeout 120 '" + chromium.string() +
      "' --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync "
      "--disable-default-apps --user-data-dir='" +
      profile.string() + "' --virtual-time-budget=20000 --dump-dom 'file://" +
      std::filesystem::absolute(page).string() + "' > '" + dom.string() + "' 2> '" + errors.string() + "'";
  const int rc = std::system(command.c_str());
  std::filesystem::remove_all(profile);
  const std::string text = read_file(dom);
  const std::string open = "<pre id=\"railval-status\">";
  const std::size_t begin = text.find(open);
  const std::size_t end = begin == std::string::npos ? begin : text.find("</pre>", begin);
  if (begin == std::string::npos || end == std::string::npos) {
    return {nullptr, "no #railval-status in chromium's DOM dump (exit status " + std::to_string(rc) +
                         "); chromium's stderr:\n" + read_file(errors)};
  }
  const std::string line = unescape_html_text(text.substr(begin + open.size(), end - begin - open.size()));
  try {
    return {nlohmann::json::parse(line), {}};
  } catch (const nlohmann::json::exception& e) {
    return {nullptr, "status is not JSON (" + std::string(e.what()) + "): " + line};
  }
}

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
