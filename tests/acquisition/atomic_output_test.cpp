#include "railval/acquisition/atomic_output.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace railval::acquisition {
namespace {

// Tests that the target appears only on commit() and an uncommitted
// temporary is removed.
TEST(AtomicOutput, TargetAppearsOnlyOnCommit) {
  const auto dir = testing::test_dir();
  {
    AtomicOutput output(dir / "a.txt");
    testing::write_file(output.temporary(), "partial");
    EXPECT_FALSE(std::filesystem::exists(dir / "a.txt"));
  }
  EXPECT_TRUE(testing::files_in(dir).empty());
  {
    AtomicOutput output(dir / "a.txt");
    testing::write_file(output.temporary(), "done");
    output.commit();
  }
  EXPECT_EQ(testing::read_file(dir / "a.txt"), "done");
  EXPECT_EQ(testing::files_in(dir).size(), 1u);
}

}  // namespace
}  // namespace railval::acquisition
