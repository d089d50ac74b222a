#include "railval/acquisition/record_io.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace railval::acquisition {
namespace {

using testing::expect_input_error;

Record small_record() {
  Record record;
  record.header.channels = {{"time_s", "s"}, {"W1.L.P_kN", "kN"}};
  record.columns = {{0.0, 0.5, 1.0}, {10.0, -2.5, 3.25}};
  return record;
}

// Tests that the format follows the extension, case-insensitively.
TEST(RecordIo, ChoosesFormatFromExtension) {
  EXPECT_EQ(record_format_for("a/b.csv"), RecordFormat::kCsv);
  EXPECT_EQ(record_format_for("B.CSV"), RecordFormat::kCsv);
  EXPECT_EQ(record_format_for("x.h5"), RecordFormat::kHdf5);
  EXPECT_EQ(record_format_for("x.HDF5"), RecordFormat::kHdf5);
  expect_input_error([] { record_format_for("run.txt"); }, {"run.txt", "'.txt'"});
  expect_input_error([] { record_format_for("run"); }, {"run", ".csv"});
}

// Tests that create_record refuses a header that no reader would accept,
// before any file exists.
TEST(RecordIo, CreateRefusesBadHeaderWithoutCreatingAFile) {
  const auto dir = testing::test_dir();
  for (const char* name : {"a.csv", "a.h5"}) {
    RecordHeader no_time;
    no_time.channels = {{"distance_m", "m"}, {"time_s", "s"}};
    EXPECT_THROW(create_record(dir / name, no_time), std::invalid_argument);
    RecordHeader duplicate;
    duplicate.channels = {{"time_s", "s"}, {"x", ""}, {"x", ""}};
    EXPECT_THROW(create_record(dir / name, duplicate), std::invalid_argument);
    RecordHeader strain_without_unit;
    strain_without_unit.channels = {{"time_s", "s"}, {"W1.L.eps_P", ""}};
    EXPECT_THROW(create_record(dir / name, strain_without_unit), std::invalid_argument);
    RecordHeader reserved = small_record().header;
    reserved.attributes["channel_order"] = "x";
    EXPECT_THROW(create_record(dir / name, reserved), std::invalid_argument);
  }
  EXPECT_TRUE(testing::files_in(dir).empty());
}

// Tests the whole-record helpers on both formats.
TEST(RecordIo, WholeRecordHelpersRoundTripBothFormats) {
  const auto dir = testing::test_dir();
  const Record record = small_record();
  for (const char* name : {"r.csv", "r.hdf5"}) {
    write_record(dir / name, record);
    const Record back = read_record(dir / name);
    EXPECT_EQ(back.header.names(), record.header.names());
    EXPECT_EQ(back.columns, record.columns);
    EXPECT_EQ(back.header.channels[1].unit, "kN");
  }
}

// Tests that a missing input is an InputError naming the path.
TEST(RecordIo, OpenRefusesMissingFileNamingIt) {
  const auto dir = testing::test_dir();
  expect_input_error([&] { open_record(dir / "none.csv"); }, {"none.csv"});
  expect_input_error([&] { open_record(dir / "none.h5"); }, {"none.h5", "no such file"});
}

// Tests that invalid options are refused before reading.
TEST(RecordIo, OpenRefusesInvalidOptions) {
  const auto dir = testing::test_dir();
  write_record(dir / "r.csv", small_record());
  ReadOptions zero_rows;
  zero_rows.block_rows = 0;
  EXPECT_THROW(open_record(dir / "r.csv", zero_rows), std::invalid_argument);
  ReadOptions bad_unit;
  bad_unit.strain_unit = "kN";
  EXPECT_THROW(open_record(dir / "r.csv", bad_unit), std::invalid_argument);
}

}  // namespace
}  // namespace railval::acquisition
