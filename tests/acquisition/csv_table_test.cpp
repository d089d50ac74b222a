#include "railval/acquisition/csv_table.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace railval::acquisition {
namespace {

using testing::expect_input_error;

// A field written for CSV as RFC 4180 readers (spreadsheets, pandas) take
// it: plain text as it is, a comma, quote or line break quoted with the
// quotes doubled. (CsvTable itself reads only unquoted tables.)
TEST(CsvField, QuotesOnlyWhatNeedsIt) {
  EXPECT_EQ(csv_field("C70-loaded"), "C70-loaded");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field("cr\r"), "\"cr\r\"");
}

// Tests the documented reading rules: '#' lines before the header and blank
// lines skipped, fields trimmed, numbers exact, lines numbered in the file.
TEST(CsvTable, ReadsHeaderAndRowsSkippingCommentsAndBlankLines) {
  const CsvTable table = CsvTable::parse(
      "# load steps\n\nwheelset,wheel,P_kN,Q_kN\r\nW1, L ,50,-20\n\nW1,R,0.1,\n", "steps.csv");
  ASSERT_EQ(table.columns().size(), 4u);
  ASSERT_EQ(table.rows(), 2u);
  EXPECT_EQ(table.text(0, 1), "L");
  EXPECT_EQ(table.line_of(0), 4);
  EXPECT_EQ(table.line_of(1), 6);
  EXPECT_EQ(table.number(1, table.require_column("P_kN")), 0.1);  // exact: same double as 0.1
  EXPECT_EQ(table.optional_number(1, 3), std::nullopt);
  EXPECT_EQ(table.find_column("angle_deg"), std::nullopt);
}

// Tests that read() from a file gives what parse() gives from memory.
TEST(CsvTable, ReadsFileLikeMemory) {
  const auto path = testing::test_dir() / "sections.csv";
  testing::write_file(path, "start_m,end_m,kind,radius_m\n0,100,straight,\n100,210,curve,600\n");
  const CsvTable table = CsvTable::read(path);
  EXPECT_EQ(table.name(), path.string());
  ASSERT_EQ(table.rows(), 2u);
  EXPECT_EQ(table.number(1, 3), 600.0);
}

// Tests that each malformed table is refused with file, row and column named.
TEST(CsvTable, RefusesMalformedTablesNamingFileRowAndColumn) {
  expect_input_error([] { CsvTable::parse("", "t.csv"); }, {"t.csv", "empty file"});
  expect_input_error([] { CsvTable::parse("# only\n\n", "t.csv"); }, {"t.csv", "header"});
  expect_input_error([] { CsvTable::parse("a,,c\n", "t.csv"); }, {"t.csv", "row 1", "column 2"});
  expect_input_error([] { CsvTable::parse("a,b,a\n", "t.csv"); },
                     {"t.csv", "row 1", "channel 'a'", "duplicate"});
  expect_input_error([] { CsvTable::parse("a,b,c\n1,2\n", "t.csv"); },
                     {"t.csv", "row 2", "channel 'c'", "expected 3 fields, got 2"});
  expect_input_error([] { CsvTable::parse("a,b\n1,2,3\n", "t.csv"); },
                     {"t.csv", "row 2", "expected 2 fields, got 3"});
  expect_input_error([] { CsvTable::parse(std::string("a,b\n1,\0\n", 8), "t.csv"); },
                     {"t.csv", "row 2", "control character"});
  expect_input_error([] { CsvTable::parse("a\n1\n", "t.csv").require_column("b"); },
                     {"t.csv", "channel 'b'", "expected a column 'b'"});
}

// Tests that number() refuses empty, non-numeric and non-finite fields.
TEST(CsvTable, RefusesNonNumbersNamingFileRowAndColumn) {
  const CsvTable table = CsvTable::parse("x,y\n1,\n2,abc\n3,nan\n4,-inf\n5,1e999\n", "n.csv");
  expect_input_error([&] { table.number(0, 1); }, {"n.csv", "row 2", "channel 'y'", "empty"});
  expect_input_error([&] { table.number(1, 1); }, {"n.csv", "row 3", "channel 'y'", "'abc'"});
  expect_input_error([&] { table.number(2, 1); }, {"row 4", "finite", "'nan'"});
  expect_input_error([&] { table.number(3, 1); }, {"row 5", "finite", "'-inf'"});
  expect_input_error([&] { table.number(4, 1); }, {"row 6", "finite", "'1e999'"});
  expect_input_error([&] { table.optional_number(1, 1); }, {"row 3", "'abc'"});
}

}  // namespace
}  // namespace railval::acquisition
