// Tests that inputs are opened as plain regular files (a missing one, a
// directory named as such), a byte-order mark is dropped, and an output is
// refused when it is, by device and inode, a file read before: another
// spelling, a symbolic or a hard link, whichever reader read it; and that
// an InputCapture lists what one stage reads.
#include "railval/acquisition/input_files.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "railval/acquisition/csv_table.hpp"
#include "railval/acquisition/input_error.hpp"

namespace railval::acquisition {
namespace {

namespace fs = std::filesystem;

class InputFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("input_files_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  static std::string message(const auto& call) {
    try {
      call();
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(InputFilesTest, MissingFileAndDirectoryAreNamedAsSuch) {
  const fs::path missing = dir_ / "none.csv";
  std::string m = message([&] { read_input_text(missing, "profile file"); });
  EXPECT_EQ(m, missing.string() + ": no such file (expected a profile file)");
  m = message([&] { read_input_text(dir_, "profile file"); });
  EXPECT_EQ(m, dir_.string() + ": expected a profile file, got a directory");
  // Through the CSV reader (LineInput) the same.
  m = message([&] { CsvTable::read(dir_); });
  EXPECT_EQ(m, dir_.string() + ": expected a CSV file, got a directory");
}

TEST_F(InputFilesTest, ByteOrderMarkIsDropped) {
  EXPECT_EQ(read_input_text(write("bom.txt", "\xEF\xBB\xBFy z\n"), "file"), "y z\n");
  EXPECT_EQ(read_input_text(write("plain.txt", "y z\n"), "file"), "y z\n");
  const CsvTable table = CsvTable::read(write("bom.csv",
                                              "\xEF\xBB\xBF"
                                              "a,b\n1,2\n"));
  EXPECT_TRUE(table.find_column("a").has_value());
}

TEST_F(InputFilesTest, OutputOverAnyNotedInputIsRefusedByIdentity) {
  note_input_files();
  const fs::path read = write("read.csv", "a,b\n1,2\n");
  const fs::path unread = write("unread.csv", "a,b\n1,2\n");
  (void)CsvTable::read(read);
  fs::create_symlink(read, dir_ / "symlink.csv");
  fs::create_hard_link(read, dir_ / "hardlink.csv");
  for (const fs::path& output : {read, dir_ / "symlink.csv", dir_ / "hardlink.csv",
                                 dir_ / ".." / dir_.filename() / "read.csv"}) {
    const std::string m = message([&] { refuse_overwriting_inputs(output, {}, "-o"); });
    EXPECT_EQ(m, "-o " + output.string() + ": expected an output other than the input '" +
                     read.string() + "' (inputs are never overwritten)");
  }
  EXPECT_EQ(message([&] { refuse_overwriting_inputs(unread, {}, "-o"); }), "no error");
  EXPECT_EQ(message([&] { refuse_overwriting_inputs(dir_ / "new.csv", {}, "-o"); }), "no error");
  // Named inputs not read yet: by identity when they exist, else by path.
  EXPECT_NE(message([&] { refuse_overwriting_inputs(unread, {dir_ / "." / "unread.csv"}); }),
            "no error");
  EXPECT_NE(
      message([&] { refuse_overwriting_inputs(dir_ / "a" / ".." / "x.csv", {dir_ / "x.csv"}); }),
      "no error");
}

}  // namespace
}  // namespace railval::acquisition

namespace railval::acquisition {
namespace {

// Tests that a capture sees every file opened while it lives, on any thread
// (contact tables are read on pool threads), each once, and nothing opened
// before it or after it ended.
TEST_F(InputFilesTest, CaptureSeesWhatIsReadWhileItLives) {
  const fs::path before = write("before.txt", "0"), a = write("a.txt", "1"),
                 b = write("b.txt", "2"), after = write("after.txt", "3");
  read_input_text(before, "test file");
  std::vector<fs::path> seen;
  {
    const InputCapture capture;
    read_input_text(a, "test file");
    std::thread([&] { read_input_text(b, "test file"); }).join();
    read_input_text(a, "test file");  // twice: listed once
    seen = capture.files();
  }
  EXPECT_EQ(seen, (std::vector<fs::path>{a, b}));
  read_input_text(after, "test file");
  const InputCapture next;  // a new capture starts empty
  EXPECT_TRUE(next.files().empty());
}

}  // namespace
}  // namespace railval::acquisition
