#include "railval/acquisition/progress.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace railval::acquisition {
namespace {

// Tests that a disabled Progress (stderr not a terminal) prints nothing.
TEST(Progress, DisabledPrintsNothing) {
  ::testing::internal::CaptureStderr();
  {
    Progress progress("convert", false);
    progress.update(0.5, "detail");
    progress.finish();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

// Tests that the log style prints a start line, one line per tenth reached
// (not one per update) and a last line, without terminal control codes.
TEST(Progress, LogStylePrintsAFewPlainLines) {
  ::testing::internal::CaptureStderr();
  {
    Progress progress("simulate", ProgressStyle::kLog);
    for (int k = 0; k <= 1000; ++k) progress.update(k / 1000.0, fmt::format("{} s", k));
    progress.finish();
  }
  const std::string log = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(log.rfind("simulate: started\n", 0), 0u) << log;
  EXPECT_NE(log.find("simulate:  10 %  100 s  ("), std::string::npos) << log;
  EXPECT_NE(log.find("simulate:  90 %  900 s  ("), std::string::npos) << log;
  EXPECT_EQ(log.find("100 %"), std::string::npos) << log;
  EXPECT_NE(log.find("simulate: done in "), std::string::npos) << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 11);  // start, 10 % ... 90 %, done
  EXPECT_EQ(log.find('\r'), std::string::npos) << log;
  EXPECT_EQ(log.find('\x1b'), std::string::npos) << log;
}

}  // namespace
}  // namespace railval::acquisition
