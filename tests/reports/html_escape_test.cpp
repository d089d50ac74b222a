// Tests of the escaping of user text into the page: HTML text and JSON
// inside <script>.

#include "railval/reports/html_escape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace railval::reports {
namespace {

TEST(HtmlEscape, EscapesTheFiveSpecialCharacters) {
  EXPECT_EQ(html_escape("<a href='x'>Q&P \"1\"</a>"),
            "&lt;a href=&#39;x&#39;&gt;Q&amp;P &quot;1&quot;&lt;/a&gt;");
  EXPECT_EQ(html_escape("V3.W1.L.Q_kN ΔP/P"), "V3.W1.L.Q_kN ΔP/P");  // UTF-8 passes through
}

// Tests that NaN and infinities become JSON null (JSON has no NaN) and
// finite values keep the requested significant digits.
TEST(HtmlEscape, NumbersNaNIsNullAndDigitsAreRounded) {
  EXPECT_TRUE(json_number(std::numeric_limits<double>::quiet_NaN()).is_null());
  EXPECT_TRUE(json_number(std::numeric_limits<double>::infinity()).is_null());
  EXPECT_TRUE(json_number(-std::numeric_limits<double>::infinity(), 7).is_null());
  EXPECT_EQ(json_number(1.23456789, 7).dump(), "1.234568");
  EXPECT_EQ(json_number(0.1 + 0.2, 7).dump(), "0.3");
  EXPECT_EQ(json_number(0.1 + 0.2).dump(), "0.30000000000000004");  // 17 digits: exact
  EXPECT_EQ(json_number(4.9e-324, 7).get<double>(), 4.9e-324);       // subnormal: no throw
  const nlohmann::json row = {{"value", json_number(std::nan(""))}};
  EXPECT_EQ(row.dump(), "{\"value\":null}");
}

// Tests that no user string can end the <script> element or open an HTML
// comment, and that the JSON still reads back to the same strings.
TEST(HtmlEscape, JsonForScriptCannotEndTheScript) {
  const std::string evil = "</script><script>alert(1)</script><!-- & \xE2\x80\xA8 end";
  const nlohmann::json j = {{"channel", evil}, {"values", {1, 2}}};
  const std::string text = json_for_script(j);
  EXPECT_EQ(text.find('<'), std::string::npos) << text;
  EXPECT_EQ(text.find('>'), std::string::npos) << text;
  EXPECT_EQ(text.find('&'), std::string::npos) << text;
  EXPECT_EQ(text.find("\xE2\x80\xA8"), std::string::npos) << text;
  EXPECT_EQ(nlohmann::json::parse(text), j);
}

TEST(HtmlEscape, InvalidUtf8IsReplacedNotThrown) {
  const nlohmann::json j = {{"channel", std::string("bad \xFF byte")}};
  std::string text;
  EXPECT_NO_THROW(text = json_for_script(j));
  // nlohmann writes U+FFFD as raw UTF-8 (ensure_ascii off).
  EXPECT_NE(text.find("\xEF\xBF\xBD"), std::string::npos) << text;
  EXPECT_EQ(text.find('\xFF'), std::string::npos) << text;
}

}  // namespace
}  // namespace railval::reports
