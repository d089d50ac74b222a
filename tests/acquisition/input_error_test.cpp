#include "railval/acquisition/input_error.hpp"

#include <gtest/gtest.h>

namespace railval {
namespace {

// Tests the "FILE: row R, channel 'C': WHAT" message and its short forms.
TEST(InputError, FormatsFileRowAndChannel) {
  EXPECT_EQ(format_input_error({"a.csv", 3, "x"}, "expected 1, got 2"),
            "a.csv: row 3, channel 'x': expected 1, got 2");
  EXPECT_EQ(format_input_error({"a.csv", 0, "x"}, "w"), "a.csv: channel 'x': w");
  EXPECT_EQ(format_input_error({"a.csv"}, "w"), "a.csv: w");
  EXPECT_EQ(format_input_error({}, "w"), "<input>: w");
  EXPECT_THROW(throw_input_error({"a.csv", 1}, "w"), InputError);
}

}  // namespace
}  // namespace railval
