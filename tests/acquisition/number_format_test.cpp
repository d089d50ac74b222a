#include "railval/acquisition/number_format.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

namespace railval::acquisition {
namespace {

// Tests that format_double writes the shortest text that names the double.
TEST(NumberFormat, WritesShortestRoundTripText) {
  EXPECT_EQ(format_double(0.1), "0.1");
  EXPECT_EQ(format_double(-0.0), "-0");
  EXPECT_EQ(format_double(1e300), "1e+300");
  EXPECT_EQ(format_double(5e-324), "5e-324");  // smallest subnormal
  EXPECT_EQ(format_double(123.0), "123");
  EXPECT_EQ(format_double(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(format_double(-std::numeric_limits<double>::infinity()), "-inf");
}

// Tests that formatting then parsing gives back every bit of random doubles,
// drawn as random bit patterns so all exponents and subnormals occur.
TEST(NumberFormat, RoundTripIsBitExactForRandomBitPatterns) {
  std::mt19937_64 random(20261214);
  char text[kMaxDoubleChars];
  int checked = 0;
  while (checked < 200000) {
    const double v = std::bit_cast<double>(random());
    if (!std::isfinite(v)) continue;
    const std::size_t size = format_double(v, text);
    ASSERT_LE(size, kMaxDoubleChars);
    double back = 1.0;
    ASSERT_TRUE(parse_double(std::string_view(text, size), back)) << std::string(text, size);
    ASSERT_EQ(std::memcmp(&v, &back, sizeof v), 0) << std::string(text, size);
    ++checked;
  }
}

// Tests that parse_double accepts a whole number with blanks around it only.
TEST(NumberFormat, ParsesWholeFieldWithBlanksTrimmed) {
  double v = 0.0;
  EXPECT_TRUE(parse_double(" 1.5\t", v));
  EXPECT_EQ(v, 1.5);
  EXPECT_TRUE(parse_double("+2E+03", v));
  EXPECT_EQ(v, 2000.0);
  EXPECT_TRUE(parse_double("-0", v));
  EXPECT_TRUE(std::signbit(v));
  EXPECT_TRUE(parse_double("1e-400", v));  // underflows to zero, like strtod
  EXPECT_EQ(v, 0.0);
}

// Tests that anything but exactly one number is refused, leaving value alone.
TEST(NumberFormat, RefusesEmptyPartialAndMalformedText) {
  for (const char* text : {"", " ", "1.5x", "1,5", "1e", "--1", "+-1", "+", "0x10", "1 2", "abc"}) {
    double v = 42.0;
    EXPECT_FALSE(parse_double(text, v)) << "'" << text << "'";
    EXPECT_EQ(v, 42.0) << "'" << text << "'";
  }
}

// Tests that non-finite spellings parse (callers refuse them with a message).
TEST(NumberFormat, ParsesNonFiniteSpellingsForTheCallerToRefuse) {
  double v = 0.0;
  EXPECT_TRUE(parse_double("nan", v));
  EXPECT_TRUE(std::isnan(v));
  EXPECT_TRUE(parse_double("-inf", v));
  EXPECT_TRUE(std::isinf(v));
}

}  // namespace
}  // namespace railval::acquisition
