#include "railval/acquisition/record.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace railval::acquisition {
namespace {

// Tests that reusing a Block with the same shape keeps its storage (the
// streaming readers rely on this to avoid touching fresh memory per block).
TEST(Block, ReuseWithSameShapeKeepsStorage) {
  Block block(3, 16);
  double* before = block.column_storage(2);
  block.set_rows(5);
  block.reset(3, 16);
  EXPECT_EQ(block.column_storage(2), before);
  EXPECT_EQ(block.rows(), 0u);
  block.at(4, 1) = 2.5;
  block.set_rows(5);
  EXPECT_EQ(block.column(1)[4], 2.5);
  EXPECT_EQ(block.column(1).size(), 5u);
}

// Tests header lookup by name.
TEST(RecordHeader, FindsChannelsByName) {
  RecordHeader header;
  header.channels = {{"time_s", "s"}, {"W1.L.P_kN", "kN"}};
  EXPECT_EQ(header.find("W1.L.P_kN"), std::optional<std::size_t>(1));
  EXPECT_FALSE(header.has("W1.R.P_kN"));
  EXPECT_EQ(header.names(), (std::vector<std::string>{"time_s", "W1.L.P_kN"}));
}

// Tests that Record refuses a duplicate or mis-sized channel and names an absent one.
TEST(Record, AddChannelChecksNameAndLength) {
  Record record;
  record.add_channel({"time_s", "s"}, {0.0, 1.0});
  record.add_channel({"x_m", "m"}, {2.0, 3.0});
  EXPECT_EQ(record.rows(), 2u);
  EXPECT_EQ(record.column("x_m")[1], 3.0);
  EXPECT_THROW(record.add_channel({"x_m", "m"}, {0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(record.add_channel({"y_m", "m"}, {0.0}), std::invalid_argument);
  EXPECT_THROW(record.column("nope"), std::out_of_range);
}

}  // namespace
}  // namespace railval::acquisition
