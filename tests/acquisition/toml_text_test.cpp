// Tests the shared TOML text pieces: what they write parses back, through
// toml++, to exactly the value written.

#include "railval/acquisition/toml_text.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <string>

namespace railval::acquisition {
namespace {

double parse_float(const std::string& text) {
  return toml::parse("v = " + text)["v"].value<double>().value();
}

TEST(TomlText, FloatsAreShortestAndReadBackBitExact) {
  EXPECT_EQ(toml_float(0.85), "0.85");
  EXPECT_EQ(toml_float(50.0), "50.0");  // a float, not the integer 50
  EXPECT_EQ(toml_float(-INFINITY), "-inf");
  EXPECT_EQ(toml_float(NAN), "nan");
  for (const double v : {0.1, 1.0 / 3.0, 1e22, 5e-324, -0.0, 63.2, 2.5403}) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(parse_float(toml_float(v))),
              std::bit_cast<std::uint64_t>(v))
        << toml_float(v);
  }
}

TEST(TomlText, StringsAndKeysAreEscapedOnlyWhereNeeded) {
  const std::string awkward = "a \"b\" \\ c\n\t\x01";
  const auto table = toml::parse("s = " + toml_string(awkward));
  EXPECT_EQ(table["s"].value<std::string>().value(), awkward);
  EXPECT_EQ(toml_key("lowpass_hz"), "lowpass_hz");
  EXPECT_EQ(toml_key("W1.L"), "\"W1.L\"");  // a dot would make it a dotted key
}

}  // namespace
}  // namespace railval::acquisition
