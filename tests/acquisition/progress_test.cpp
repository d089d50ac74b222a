#include "railval/acquisition/progress.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace railval::acquisition
