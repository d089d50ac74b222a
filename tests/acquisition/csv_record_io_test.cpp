#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "railval/acquisition/record_io.hpp"
#include "record_io_internal.hpp"
#include "test_support.hpp"

namespace railval::acquisition {
namespace {

using testing::expect_input_error;

constexpr const char* kStrainCsv =
    "# railval_record = 1\n"
    "# running_direction = -1\n"
    "# strain_unit = mV/V\n"
    "# test_id = run 7\n"
    "# a comment without an equals sign\n"
    "time_s,distance_m,W1.L.eps_P,CB1.acc_y,custom\n"
    "0,0,1.5,0.01,7\n"
    "0.0005,0.01,-2.25e-3,0.02,8\n";

// Tests that metadata, channel names, units and values are read as documented.
TEST(CsvRecordIo, ReadsMetadataHeaderUnitsAndRows) {
  const auto path = testing::test_dir() / "in.csv";
  testing::write_file(path, kStrainCsv);
  const Record record = read_record(path);
  const RecordHeader& header = record.header;
  EXPECT_EQ(header.running_direction, -1);
  EXPECT_EQ(header.strain_unit, "mV/V");
  EXPECT_EQ(header.attributes.at("test_id"), "run 7");
  EXPECT_EQ(header.attributes.size(), 1u);
  ASSERT_EQ(header.names(), (std::vector<std::string>{"time_s", "distance_m", "W1.L.eps_P",
                                                      "CB1.acc_y", "custom"}));
  EXPECT_EQ(header.channels[0].unit, "s");
  EXPECT_EQ(header.channels[1].unit, "m");
  EXPECT_EQ(header.channels[2].unit, "mV/V");
  EXPECT_EQ(header.channels[3].unit, "m/s^2");
  EXPECT_EQ(header.channels[4].unit, "");
  ASSERT_EQ(record.rows(), 2u);
  EXPECT_EQ(record.column("W1.L.eps_P")[1], -2.25e-3);
}

// Tests the defaults without metadata: strain in ue, running direction +1;
// CRLF line ends and blanks around fields are accepted.
TEST(CsvRecordIo, DefaultsToMicrostrainAndAcceptsCrlf) {
  const auto path = testing::test_dir() / "plain.csv";
  testing::write_file(path, "time_s, W2.R.eps_Q\r\n0, 1\r\n1 ,2\r\n");
  const Record record = read_record(path);
  EXPECT_EQ(record.header.strain_unit, "ue");
  EXPECT_EQ(record.header.running_direction, +1);
  EXPECT_EQ(record.columns[1], (std::vector<double>{1.0, 2.0}));
}

// Tests that a header-only file is a valid empty record and an empty file is not.
TEST(CsvRecordIo, HeaderOnlyIsEmptyRecordAndEmptyFileIsRefused) {
  const auto dir = testing::test_dir();
  testing::write_file(dir / "header.csv", "time_s,x_m\n");
  const Record record = read_record(dir / "header.csv");
  EXPECT_EQ(record.rows(), 0u);
  EXPECT_EQ(record.header.channels.size(), 2u);
  testing::write_file(dir / "empty.csv", "");
  expect_input_error([&] { read_record(dir / "empty.csv"); }, {"empty.csv", "header"});
  testing::write_file(dir / "meta_only.csv", "# railval_record = 1\n\n");
  expect_input_error([&] { read_record(dir / "meta_only.csv"); }, {"meta_only.csv", "header"});
}

struct BadCsv {
  const char* what;
  std::string text;
  std::string row;      // "row N" expected in the message
  std::string channel;  // channel expected in the message ("" = none)
  std::string detail;   // a fragment of "expected X, got Y"
};

// Tests that every kind of bad CSV record is an InputError naming the file,
// the 1-based line and the channel, with what was expected and found.
TEST(CsvRecordIo, RefusesBadInputNamingFileRowAndChannel) {
  const std::string head = "time_s,a_m,b_kN\n0,1,2\n";
  const std::vector<BadCsv> cases = {
      {"first column", "distance_m,time_s\n", "row 1", "distance_m", "expected time_s"},
      {"empty name", "time_s,,b\n", "row 1", "", "column 2"},
      {"duplicate", "time_s,a,a\n", "row 1", "a", "duplicate of column 2 in column 3"},
      {"too few", head + "1,2\n", "row 3", "b_kN", "expected 3 fields, got 2"},
      {"truncated", head + "1,2", "row 3", "b_kN", "expected 3 fields, got 2"},
      {"too many", head + "1,2,3,4\n", "row 3", "b_kN", "expected 3 fields, got 4"},
      {"empty line", head + "\n1,2,3\n", "row 3", "time_s", "got an empty line"},
      {"empty field", head + "1,,3\n", "row 3", "a_m", "got an empty field"},
      {"non-numeric", head + "1,2,x3\n", "row 3", "b_kN", "expected a number, got 'x3'"},
      {"nan", head + "1,nan,3\n", "row 3", "a_m", "finite number, got 'nan'"},
      {"inf", head + "1,2,-inf\n", "row 3", "b_kN", "finite number, got '-inf'"},
      {"overflow", head + "1,1e999,3\n", "row 3", "a_m", "finite number, got '1e999'"},
      {"time equal", head + "0,2,3\n", "row 3", "time_s", "greater than 0 on line 2), got 0"},
      {"time back", head + "1,2,3\n0.5,2,3\n", "row 4", "time_s", "got 0.5"},
      {"nul byte", head + std::string("1,2,3\0\n", 7), "row 3", "b_kN", "\\x1A"},
      {"direction", "# running_direction = 2\n" + head, "row 1", "running_direction",
       "expected +1 or -1, got '2'"},
      {"version", "# railval_record = 2\n" + head, "row 1", "railval_record",
       "expected format version 1, got '2'"},
      {"unit value", "# strain_unit = uV\n" + head, "row 1", "strain_unit", "got 'uV'"},
      {"duplicate key", "# k = 1\n# k = 2\n" + head, "row 2", "k", "first on line 1"},
      {"metadata after header", head + "# k = v\n", "row 3", "time_s", "expected a number"},
  };
  const auto dir = testing::test_dir();
  for (const auto& bad : cases) {
    SCOPED_TRACE(bad.what);
    const auto path = dir / "bad.csv";
    testing::write_file(path, bad.text);
    std::vector<std::string> fragments = {path.string(), bad.row, bad.detail};
    if (!bad.channel.empty()) fragments.push_back("channel '" + bad.channel + "'");
    expect_input_error([&] { read_record(path); }, fragments);
  }
}

// Tests that a strain unit requested by the caller must match the declared one,
// and that the request sets the unit of an undeclared file.
TEST(CsvRecordIo, RefusesStrainUnitMismatchAndAppliesRequestedUnit) {
  const auto dir = testing::test_dir();
  testing::write_file(dir / "mvv.csv", kStrainCsv);
  ReadOptions microstrain;
  microstrain.strain_unit = "ue";
  expect_input_error([&] { read_record(dir / "mvv.csv", microstrain); },
                     {"mvv.csv", "row 3", "channel 'strain_unit'", "'ue'", "'mV/V'"});
  testing::write_file(dir / "plain.csv", "time_s,W1.L.eps_Q\n0,1\n");
  ReadOptions millivolt;
  millivolt.strain_unit = "mV/V";
  const Record record = read_record(dir / "plain.csv", millivolt);
  EXPECT_EQ(record.header.strain_unit, "mV/V");
  EXPECT_EQ(record.header.channels[1].unit, "mV/V");
}

std::string ramp_csv(int rows) {
  std::string text = "time_s,x,y\n";
  for (int r = 0; r < rows; ++r) {
    text += std::to_string(r) + "," + std::to_string(r * 3) + ",-" + std::to_string(r) + ".25\n";
  }
  return text;
}

// Tests that reading in blocks of 7 rows gives the same data as one block,
// with rows_read() and progress() following.
TEST(CsvRecordIo, StreamsAcrossBlockBoundariesWithSameData) {
  const auto path = testing::test_dir() / "ramp.csv";
  testing::write_file(path, ramp_csv(50));
  const Record whole = read_record(path);
  ReadOptions options;
  options.block_rows = 7;
  auto reader = open_record(path, options);
  Block block;
  std::vector<std::vector<double>> columns(3);
  double last_progress = reader->progress();
  std::size_t blocks = 0;
  while (const std::size_t rows = reader->read(block)) {
    EXPECT_LE(rows, 7u);
    ++blocks;
    for (std::size_t c = 0; c < 3; ++c) {
      columns[c].insert(columns[c].end(), block.column(c).begin(), block.column(c).end());
    }
    EXPECT_GE(reader->progress(), last_progress);
    last_progress = reader->progress();
  }
  EXPECT_EQ(blocks, 8u);  // 7 * 7 + 1
  EXPECT_EQ(reader->rows_read(), 50u);
  EXPECT_EQ(reader->progress(), 1.0);
  EXPECT_FALSE(reader->total_rows().has_value());
  EXPECT_EQ(columns, whole.columns);
}

// Tests that time must increase across a block boundary too (row 8 starts
// the second block of 7).
TEST(CsvRecordIo, RefusesTimeGoingBackAtBlockBoundary) {
  std::string text = "time_s,x\n";
  for (int r = 0; r < 7; ++r) text += std::to_string(r) + ",0\n";
  text += "6,0\n";  // data row 8 = file line 9
  const auto path = testing::test_dir() / "back.csv";
  testing::write_file(path, text);
  ReadOptions options;
  options.block_rows = 7;
  auto reader = open_record(path, options);
  Block block;
  EXPECT_EQ(reader->read(block), 7u);
  expect_input_error([&] { reader->read(block); }, {"back.csv", "row 9", "channel 'time_s'"});
}

// Tests the memory reader used by the fuzz target against the file reader.
TEST(CsvRecordIo, MemoryReaderMatchesFileReader) {
  const auto path = testing::test_dir() / "ramp.csv";
  const std::string text = ramp_csv(20);
  testing::write_file(path, text);
  auto reader = detail::open_csv_record_from_memory(text, "memory.csv", {});
  Block block;
  ASSERT_EQ(reader->read(block), 20u);
  const Record whole = read_record(path);
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_TRUE(
        std::equal(block.column(c).begin(), block.column(c).end(), whole.columns[c].begin()));
  }
  expect_input_error(
      [] {
        Block scratch;
        detail::open_csv_record_from_memory("time_s\n1\n1\n", "mem.csv", {})->read(scratch);
      },
      {"mem.csv", "row 3"});
}

// Tests that metadata written by the writer reads back unchanged.
TEST(CsvRecordIo, WriterRoundTripsMetadata) {
  const auto path = testing::test_dir() / "meta.csv";
  Record record;
  record.header.channels = {{"time_s", "s"}, {"W1.R.eps_P", "mV/V"}};
  record.header.running_direction = -1;
  record.header.strain_unit = "mV/V";
  record.header.attributes = {{"vehicle", "C70 #1234"}, {"test id", "a=b"}, {"empty", ""}};
  record.columns = {{0.0, 1e-3}, {0.5, -0.5}};
  write_record(path, record);
  const std::string text = testing::read_file(path);
  EXPECT_EQ(text.rfind("# railval_record = 1\n# running_direction = -1\n# strain_unit = mV/V\n", 0),
            0u)
      << text;
  const Record back = read_record(path);
  EXPECT_EQ(back.header.running_direction, -1);
  EXPECT_EQ(back.header.strain_unit, "mV/V");
  EXPECT_EQ(back.header.attributes, record.header.attributes);
  EXPECT_EQ(back.columns, record.columns);
}

// Tests that a writer destroyed before commit() leaves neither the target nor
// its temporary, and that a committed one leaves only the target.
TEST(CsvRecordIo, UncommittedWriterLeavesNoFile) {
  const auto dir = testing::test_dir();
  RecordHeader header;
  header.channels = {{"time_s", "s"}, {"x", ""}};
  Block block(2, 3);
  block.at(0, 0) = 0.0;
  block.at(1, 0) = 1.0;
  block.at(2, 0) = 2.0;
  block.set_rows(3);
  {
    auto writer = create_record(dir / "out.csv", header);
    writer->write(block);
    EXPECT_FALSE(testing::files_in(dir).empty());  // the temporary exists meanwhile
  }
  EXPECT_TRUE(testing::files_in(dir).empty());
  {
    auto writer = create_record(dir / "out.csv", header);
    writer->write(block);
    block.at(0, 0) = 1.5;  // time going back: the second write fails
    EXPECT_THROW(writer->write(block), std::invalid_argument);
  }
  EXPECT_TRUE(testing::files_in(dir).empty());
  {
    auto writer = create_record(dir / "out.csv", header);
    writer->commit();
  }
  EXPECT_EQ(testing::files_in(dir), std::vector<std::string>{"out.csv"});
}

// Tests that the writer refuses what CSV cannot hold or the reader would refuse.
TEST(CsvRecordIo, WriterRefusesUnrepresentableHeaderAndValues) {
  const auto dir = testing::test_dir();
  RecordHeader comma;
  comma.channels = {{"time_s", "s"}, {"a,b", ""}};
  EXPECT_THROW(create_record(dir / "c.csv", comma), std::invalid_argument);
  RecordHeader newline;
  newline.channels = {{"time_s", "s"}};
  newline.attributes["note"] = "two\nlines";
  EXPECT_THROW(create_record(dir / "n.csv", newline), std::invalid_argument);
  RecordHeader time_only;
  time_only.channels = {{"time_s", "s"}};
  auto writer = create_record(dir / "v.csv", time_only);
  Block block(1, 1);
  block.at(0, 0) = std::numeric_limits<double>::quiet_NaN();
  block.set_rows(1);
  EXPECT_THROW(writer->write(block), std::invalid_argument);
}

}  // namespace
}  // namespace railval::acquisition
