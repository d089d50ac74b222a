// Tests the command-line range forms "START:STEP:STOP" and "T0:T1".

#include "railval/cli_ranges.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "railval/acquisition/input_error.hpp"

namespace railval::app {
namespace {

TEST(CliRanges, RangeIncludesStopOnTheGrid) {
  // 0.1 is not exact in binary: -8 + 160*0.1 must still reach 8 (STOP within 1e-9 STEP).
  const auto grid = parse_range("-8:0.1:8", "--y-mm");
  ASSERT_EQ(grid.size(), 161u);
  EXPECT_DOUBLE_EQ(grid.front(), -8.0);
  EXPECT_NEAR(grid.back(), 8.0, 1e-12);
  EXPECT_EQ(parse_range("1:1:1", "--a").size(), 1u);
  EXPECT_EQ(parse_range("1:2:6", "--a").back(), 5.0);  // 7 would pass STOP
}

// Each point is the decimal the user means, the nearest double to it: printed
// shortest, -8 + 78 x 0.1 reads -0.2 (the plain product is -0.1999999999999993).
TEST(CliRanges, GridPointsAreTheDecimalsAsWritten) {
  const auto grid = parse_range("-8:0.1:8", "--y-mm");
  EXPECT_EQ(grid[78], -0.2);
  EXPECT_EQ(grid[80], 0.0);
  EXPECT_FALSE(std::signbit(grid[80]));
  EXPECT_EQ(grid[83], 0.3);
  EXPECT_EQ(grid.back(), 8.0);
  const auto amplitudes = parse_range("1:0.1:6", "--amplitudes");
  EXPECT_EQ(amplitudes[3], 1.3);  // 1 + 3 x 0.1 = 1.3000000000000003 unrounded
  const auto fine = parse_range("0:2.5e-3:0.01", "--a");
  ASSERT_EQ(fine.size(), 5u);
  EXPECT_EQ(fine[3], 0.0075);
  // Exact inputs stay exact.
  EXPECT_EQ(parse_range("0.125:0.0625:0.25", "--a")[1], 0.1875);
}

TEST(CliRanges, IntervalNeedsT0BeforeT1) {
  const Interval i = parse_interval("0:1.9", "--zero-from");
  EXPECT_EQ(i.begin, 0.0);
  EXPECT_EQ(i.end, 1.9);
  EXPECT_THROW(parse_interval("2:1", "--zero-from"), InputError);
}

TEST(CliRanges, BadTextIsRefusedNamingTheOption) {
  for (const char* text : {"", "1:2", "1:x:3", "1:0:3", "3:1:1", "1:-1:3", "nan:1:2", "1:1:2:3"}) {
    try {
      parse_range(text, "--y-mm");
      ADD_FAILURE() << "accepted '" << text << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--y-mm"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(parse_interval("1", "--zero-from"), InputError);
}

}  // namespace
}  // namespace railval::app
