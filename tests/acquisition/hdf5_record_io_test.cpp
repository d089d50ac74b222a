#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "railval/acquisition/record_io.hpp"
#include "test_support.hpp"

namespace railval::acquisition {
namespace {

using testing::expect_input_error;

bool bit_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

void expect_bit_equal(const Record& a, const Record& b) {
  ASSERT_EQ(a.header.names(), b.header.names());
  for (std::size_t c = 0; c < a.columns.size(); ++c) {
    EXPECT_TRUE(bit_equal(a.columns[c], b.columns[c])) << a.header.channels[c].name;
  }
}

// A record whose values exercise every part of the double format: random bit
// patterns (all exponents), subnormals, extremes and negative zero.
Record random_record(std::size_t rows) {
  std::mt19937_64 random(5599);
  std::uniform_real_distribution<double> step(1e-9, 1e-3);
  Record record;
  record.header.channels = {{"time_s", "s"},
                            {"W1.L.eps_P", "ue"},
                            {"W1.R.eps_Q", "ue"},
                            {"CB1.acc_z", "m/s^2"},
                            {"distance_m", "m"}};
  record.header.strain_unit = "ue";
  record.columns.assign(5, std::vector<double>(rows));
  const std::vector<double> specials = {-0.0,    0.0,      5e-324,
                                        -5e-324, DBL_MIN,  -DBL_MIN,
                                        DBL_MAX, -DBL_MAX, 2.2250738585072009e-308,
                                        1e-310,  1e308,    1e-300,
                                        0.1,     1.0 / 3.0};
  double time = -12345.678;
  for (std::size_t r = 0; r < rows; ++r) {
    time += step(random);
    record.columns[0][r] = time;
    for (std::size_t c = 1; c < 5; ++c) {
      double v;
      do {
        v = std::bit_cast<double>(random());
      } while (!std::isfinite(v));
      record.columns[c][r] = (r + c) % 7 == 0 ? specials[(r / 7 + c) % specials.size()] : v;
    }
  }
  return record;
}

// Tests that CSV -> record -> HDF5 -> record -> CSV keeps every bit of every
// value, and the two CSV files are byte-identical.
TEST(Hdf5RecordIo, CsvHdf5RoundTripIsBitExact) {
  const auto dir = testing::test_dir();
  const Record original = random_record(20000);  // > one 16384-row chunk, > one 8192-row block
  write_record(dir / "a.csv", original);
  const Record from_csv = read_record(dir / "a.csv");
  expect_bit_equal(from_csv, original);
  write_record(dir / "b.h5", from_csv);
  const Record from_hdf5 = read_record(dir / "b.h5");
  expect_bit_equal(from_hdf5, original);
  write_record(dir / "c.csv", from_hdf5);
  EXPECT_EQ(testing::read_file(dir / "a.csv"), testing::read_file(dir / "c.csv"));
  expect_bit_equal(read_record(dir / "c.csv"), original);
}

// Tests that running direction, strain unit, free attributes and per-channel
// units survive HDF5, including a unit no name implies.
TEST(Hdf5RecordIo, RoundTripsMetadataAndUnits) {
  const auto path = testing::test_dir() / "meta.hdf5";
  Record record;
  record.header.channels = {{"time_s", "s"}, {"W3.R.eps_P.g2", ""}, {"bridge_supply", "V"}};
  record.header.running_direction = -1;
  record.header.strain_unit = "mV/V";
  record.header.attributes = {{"vehicle", "C70"}, {"note", "line 1\nline 2"}};
  record.columns = {{0.0, 1.0}, {1.0, 2.0}, {5.0, 5.0}};
  write_record(path, record);
  const Record back = read_record(path);
  EXPECT_EQ(back.header.running_direction, -1);
  EXPECT_EQ(back.header.strain_unit, "mV/V");
  EXPECT_EQ(back.header.attributes, record.header.attributes);
  EXPECT_EQ(back.header.channels[1].unit, "mV/V");  // filled from the strain unit
  EXPECT_EQ(back.header.channels[2].unit, "V");
  EXPECT_EQ(back.columns, record.columns);
}

// Tests that reading in blocks of 7 samples gives the whole record, and that
// the HDF5 reader knows the total.
TEST(Hdf5RecordIo, StreamsAcrossBlockBoundariesWithSameData) {
  const auto path = testing::test_dir() / "r.h5";
  const Record original = random_record(100);
  write_record(path, original);
  ReadOptions options;
  options.block_rows = 7;
  auto reader = open_record(path, options);
  ASSERT_EQ(reader->total_rows(), std::optional<std::uint64_t>(100));
  Block block;
  Record streamed;
  streamed.columns.resize(5);
  while (reader->read(block) > 0) {
    for (std::size_t c = 0; c < 5; ++c) {
      streamed.columns[c].insert(streamed.columns[c].end(), block.column(c).begin(),
                                 block.column(c).end());
    }
  }
  streamed.header = reader->header();
  EXPECT_EQ(reader->rows_read(), 100u);
  EXPECT_EQ(reader->progress(), 1.0);
  expect_bit_equal(streamed, original);
}

// Tests that blocks of any size are placed exactly across the writer's
// 16384-sample chunks (odd block size, record ending inside a chunk).
TEST(Hdf5RecordIo, WriterPlacesOddBlocksExactlyAcrossChunks) {
  const auto path = testing::test_dir() / "odd.h5";
  RecordHeader header;
  header.channels = {{"time_s", "s"}, {"x", ""}};
  constexpr std::size_t kTotal = 2 * 16384 + 5;
  {
    auto writer = create_record(path, header);
    Block block(2, 7);
    for (std::size_t start = 0; start < kTotal; start += 7) {
      const std::size_t rows = std::min<std::size_t>(7, kTotal - start);
      for (std::size_t r = 0; r < rows; ++r) {
        block.at(r, 0) = static_cast<double>(start + r);
        block.at(r, 1) = -0.5 * static_cast<double>(start + r);
      }
      block.set_rows(rows);
      writer->write(block);
    }
    writer->commit();
  }
  const Record record = read_record(path);
  ASSERT_EQ(record.rows(), kTotal);
  for (std::size_t r = 0; r < kTotal; ++r) {
    ASSERT_EQ(record.columns[0][r], static_cast<double>(r));
    ASSERT_EQ(record.columns[1][r], -0.5 * static_cast<double>(r));
  }
}

// ---- damaged and foreign files, made with plain HDF5 calls ----

constexpr std::size_t kRows = 30;

std::filesystem::path valid_file(const std::filesystem::path& dir) {
  Record record;
  record.header.channels = {
      {"time_s", "s"}, {"x_m", "m"}, {"W1.L.eps_P", "ue"}, {"W1.R.eps_Q", "ue"}};
  record.header.strain_unit = "ue";
  record.columns.assign(4, std::vector<double>(kRows));
  for (std::size_t r = 0; r < kRows; ++r) {
    for (std::size_t c = 0; c < 4; ++c) record.columns[c][r] = static_cast<double>(r) + 0.25 * c;
  }
  const auto path = dir / "valid.h5";
  write_record(path, record);
  return path;
}

void edit(const std::filesystem::path& path, const std::function<void(hid_t)>& change) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  change(file);
  H5Fclose(file);
}

void set_string_attribute(hid_t object, const char* name, const std::string& value) {
  if (H5Aexists(object, name) > 0) H5Adelete(object, name);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  const char* text = value.c_str();
  H5Awrite(attr, type, &text);
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

// Replaces dataset `name` by one of the given type and shape (with a unit).
void replace_dataset(hid_t file, const char* name, hid_t type, std::vector<hsize_t> dims) {
  H5Ldelete(file, name, H5P_DEFAULT);
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t dataset = H5Dcreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  hsize_t count = 1;
  for (const hsize_t d : dims) count *= d;
  std::vector<double> values(count);
  for (std::size_t i = 0; i < count; ++i) values[i] = static_cast<double>(i);
  H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  set_string_attribute(dataset, "unit", "m");
  H5Dclose(dataset);
  H5Sclose(space);
}

void set_sample(hid_t file, const char* name, hsize_t index, double value) {
  const hid_t dataset = H5Dopen2(file, name, H5P_DEFAULT);
  const hid_t space = H5Dget_space(dataset);
  const hsize_t count = 1;
  H5Sselect_hyperslab(space, H5S_SELECT_SET, &index, nullptr, &count, nullptr);
  const hid_t memory = H5Screate_simple(1, &count, nullptr);
  H5Dwrite(dataset, H5T_NATIVE_DOUBLE, memory, space, H5P_DEFAULT, &value);
  H5Sclose(memory);
  H5Sclose(space);
  H5Dclose(dataset);
}

struct BadHdf5 {
  const char* what;
  std::function<void(hid_t)> change;
  std::vector<std::string> fragments;  // besides the file name
};

// Tests that a railval HDF5 file edited into each kind of inconsistency is
// refused with the file, the channel and what was expected.
TEST(Hdf5RecordIo, RefusesInconsistentFilesNamingFileAndChannel) {
  const std::vector<BadHdf5> cases = {
      {"no version",
       [](hid_t f) { H5Adelete(f, "railval_record"); },
       {"railval_record", "foreign"}},
      {"entry without dataset",
       [](hid_t f) { set_string_attribute(f, "channel_order", "time_s\nx_m\nghost"); },
       {"channel 'ghost'", "expected a dataset"}},
      {"time not first",
       [](hid_t f) { set_string_attribute(f, "channel_order", "x_m\ntime_s"); },
       {"expected time_s as the first entry"}},
      {"integer dataset",
       [](hid_t f) { replace_dataset(f, "x_m", H5T_STD_I32LE, {kRows}); },
       {"channel 'x_m'", "1-D float64"}},
      {"float32 dataset",
       [](hid_t f) { replace_dataset(f, "x_m", H5T_IEEE_F32LE, {kRows}); },
       {"channel 'x_m'", "1-D float64"}},
      {"2-D dataset",
       [](hid_t f) {
         replace_dataset(f, "x_m", H5T_IEEE_F64LE, {kRows, 2});
       },
       {"channel 'x_m'", "1-D float64"}},
      {"length differs",
       [](hid_t f) { replace_dataset(f, "x_m", H5T_IEEE_F64LE, {kRows - 1}); },
       {"channel 'x_m'", "expected 30 samples (as time_s), got 29"}},
      {"no unit",
       [](hid_t f) {
         const hid_t d = H5Dopen2(f, "x_m", H5P_DEFAULT);
         H5Adelete(d, "unit");
         H5Dclose(d);
       },
       {"channel 'x_m'", "'unit'"}},
      {"strain units differ",
       [](hid_t f) {
         const hid_t d = H5Dopen2(f, "W1.R.eps_Q", H5P_DEFAULT);
         set_string_attribute(d, "unit", "mV/V");
         H5Dclose(d);
       },
       {"channel 'W1.R.eps_Q'", "expected the strain unit of 'W1.L.eps_P' (ue), got mV/V"}},
      {"root strain unit differs",
       [](hid_t f) { set_string_attribute(f, "strain_unit", "mV/V"); },
       {"channel 'W1.L.eps_P'", "strain_unit"}},
      {"nan sample",
       [](hid_t f) { set_sample(f, "x_m", 4, std::numeric_limits<double>::quiet_NaN()); },
       {"row 5", "channel 'x_m'", "finite value at sample 5, got nan"}},
      {"inf sample",
       [](hid_t f) { set_sample(f, "W1.L.eps_P", 29, -INFINITY); },
       {"row 30", "channel 'W1.L.eps_P'", "sample 30, got -inf"}},
      {"time back at block boundary",  // sample 8 opens the second block of 7
       [](hid_t f) { set_sample(f, "time_s", 7, 5.5); },
       {"row 8", "channel 'time_s'", "strictly increasing at sample 8"}},
  };
  const auto dir = testing::test_dir();
  for (const auto& bad : cases) {
    SCOPED_TRACE(bad.what);
    const auto path = valid_file(dir);
    edit(path, bad.change);
    ReadOptions options;
    options.block_rows = 7;
    auto fragments = bad.fragments;
    fragments.push_back(path.string());
    expect_input_error([&] { read_record(path, options); }, fragments);
  }
}

// Tests that fixed-length string attributes (as other tools write them) are read.
TEST(Hdf5RecordIo, AcceptsFixedLengthStringAttributes) {
  const auto path = valid_file(testing::test_dir());
  edit(path, [](hid_t f) {
    H5Adelete(f, "channel_order");
    const std::string order = "time_s\nx_m";
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, order.size());
    H5Tset_strpad(type, H5T_STR_NULLPAD);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate2(f, "channel_order", type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(attr, type, order.data());
    H5Aclose(attr);
    H5Sclose(space);
    H5Tclose(type);
  });
  const Record record = read_record(path);
  EXPECT_EQ(record.header.names(), (std::vector<std::string>{"time_s", "x_m"}));
  EXPECT_EQ(record.header.strain_unit, "");  // no strain channel selected
}

// Tests that an HDF5 file written without railval's attributes is refused.
TEST(Hdf5RecordIo, RefusesForeignHdf5File) {
  const auto path = testing::test_dir() / "foreign.h5";
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t dims[1] = {3};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t dataset =
      H5Dcreate2(file, "time_s", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const double values[3] = {0.0, 1.0, 2.0};
  H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values);
  H5Dclose(dataset);
  H5Sclose(space);
  H5Fclose(file);
  expect_input_error([&] { open_record(path); }, {path.string(), "railval_record", "foreign"});
}

// Tests that a cut copy of a valid file, and a file that is not HDF5 at all,
// are refused naming the file.
TEST(Hdf5RecordIo, RefusesTruncatedAndNonHdf5Files) {
  const auto dir = testing::test_dir();
  const auto valid = valid_file(dir);
  const std::string bytes = testing::read_file(valid);
  for (const std::size_t keep :
       {bytes.size() / 2, std::size_t{2000}, std::size_t{100}, std::size_t{0}}) {
    SCOPED_TRACE(keep);
    const auto cut = dir / "cut.h5";
    testing::write_file(cut, std::string_view(bytes).substr(0, keep));
    expect_input_error([&] { read_record(cut); }, {cut.string(), "expected"});
  }
  const auto text = dir / "text.h5";
  testing::write_file(text, "time_s,x\n0,1\n");
  expect_input_error([&] { open_record(text); }, {text.string(), "HDF5 signature"});
}

// Tests that a requested strain unit must match the record's.
TEST(Hdf5RecordIo, RefusesStrainUnitMismatch) {
  const auto path = valid_file(testing::test_dir());
  ReadOptions options;
  options.strain_unit = "mV/V";
  expect_input_error([&] { open_record(path, options); },
                     {path.string(), "channel 'W1.L.eps_P'", "'mV/V' (as requested)", "'ue'"});
  options.strain_unit = "ue";
  EXPECT_EQ(open_record(path, options)->header().strain_unit, "ue");
}

// Tests that names HDF5 cannot hold are refused before a file is created, and
// that an uncommitted writer leaves nothing.
TEST(Hdf5RecordIo, WriterRefusesSlashAndLeavesNothingUncommitted) {
  const auto dir = testing::test_dir();
  RecordHeader slash;
  slash.channels = {{"time_s", "s"}, {"acc/x", ""}};
  EXPECT_THROW(create_record(dir / "s.h5", slash), std::invalid_argument);
  EXPECT_TRUE(testing::files_in(dir).empty());
  RecordHeader header;
  header.channels = {{"time_s", "s"}, {"x", ""}};
  Block block(2, 4);
  for (std::size_t r = 0; r < 4; ++r) block.at(r, 0) = static_cast<double>(r);
  block.set_rows(4);
  {
    auto writer = create_record(dir / "w.h5", header);
    writer->write(block);
    EXPECT_THROW(writer->write(block), std::invalid_argument);  // time would go back
  }
  EXPECT_TRUE(testing::files_in(dir).empty());
}

}  // namespace
}  // namespace railval::acquisition
