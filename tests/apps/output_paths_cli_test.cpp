// Tests that every railval command checks its output path before the work:
// a directory, a path through a file, or a folder that cannot be written is
// refused with exit 2 and a plain message naming the option; a missing
// folder is created, the same rule for every command (docs/formats.md).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using railval::test::run_railval;
using railval::test::RunResult;

class OutputPathsCliTest : public railval::test::ScratchDirTest {
 protected:
  OutputPathsCliTest() : ScratchDirTest("output_paths_cli_") {}

  // Each command with its inputs; "{out}" stands for the output path.
  std::vector<std::string> commands() const {
    const fs::path sample(RAILVAL_SAMPLE_DIR), profiles(RAILVAL_PROFILES_DIR);
    const std::string wheelset = fmt::format(
        "--wheel-left '{0}/RUIC519A.dat' --wheel-right '{0}/RUIC519A.dat' "
        "--rail-left '{0}/SUIC519A.dat' --rail-right '{0}/SUIC519A.dat' --rail-inclination 0",
        profiles.string());
    return {
        fmt::format("calibrate '{}' -o '{{out}}'", (sample / "calibration_steps.csv").string()),
        fmt::format("convert '{}' --calibration '{}' -o '{{out}}'",
                    (sample / "field_record.csv").string(), cal_.string()),
        fmt::format("assess '{}' --static-axle-load-kN 63.2 -o '{{out}}'",
                    (sample / "truth_forces.csv").string()),
        fmt::format("contact creep '{}' --model kalker -o '{{out}}'", cases_.string()),
        fmt::format("contact delta-r {} --y-mm -1:1:1 -o '{{out}}'", wheelset),
        fmt::format("contact conicity {} --amplitudes 1:1:2 -o '{{out}}'", wheelset),
        fmt::format("simulate '{}/crh380b_class5_straight.toml' -o '{{out}}'", RAILVAL_CASES_DIR),
        "critical-speed C70-empty -o '{out}'",
    };
  }
  void SetUp() override {
    ScratchDirTest::SetUp();
    cal_ = dir_ / "inputs" / "cal.toml";
    cases_ = dir_ / "inputs" / "cases.csv";
    fs::create_directories(cal_.parent_path());
    write("inputs/cases.csv",
          "a_mm,b_mm,N_kN,G_GPa,nu,mu,xi_x,xi_y,phi_per_m\n6,4,60,82,0.28,0.3,0.001,0,0\n");
    const RunResult r = run_railval(fmt::format("calibrate '{}/calibration_steps.csv' -o '{}'",
                                                RAILVAL_SAMPLE_DIR, cal_.string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static std::string with_output(std::string command, const fs::path& out) {
    command.replace(command.find("{out}"), 5, out.string());
    return command;
  }

  fs::path cal_, cases_;
};

// The output extension each command writes (simulate asks for a record's).
fs::path output_name(const std::string& command) {
  if (command.starts_with("calibrate")) return "out.toml";
  if (command.starts_with("convert") || command.starts_with("simulate")) return "out.h5";
  return "out.csv";
}

TEST_F(OutputPathsCliTest, DirectoryAsOutputIsRefusedBeforeTheWork) {
  const fs::path folder = dir_ / "folder.csv";
  fs::create_directories(folder);
  for (const std::string& command : commands()) {
    SCOPED_TRACE(command);
    const RunResult r = run_railval(with_output(command, folder));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(fmt::format("railval: error: -o {}: expected a file to write, got a "
                                        "directory",
                                        folder.string())),
              std::string::npos)
        << r.output;
    // Refused before the work: no contact tables built, nothing simulated.
    EXPECT_EQ(r.output.find("building"), std::string::npos) << r.output;
  }
}

TEST_F(OutputPathsCliTest, PathThroughAFileIsRefusedBeforeTheWork) {
  const fs::path file = write("plain.txt", "not a folder\n");
  for (const std::string& command : commands()) {
    SCOPED_TRACE(command);
    const RunResult r = run_railval(with_output(command, file / "sub" / output_name(command)));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(fmt::format("expected a folder at '{}', got a file", file.string())),
              std::string::npos)
        << r.output;
    EXPECT_EQ(r.output.find("building"), std::string::npos) << r.output;
  }
}

TEST_F(OutputPathsCliTest, UnwritableFolderIsRefusedBeforeTheWork) {
  // root writes anywhere a mode allows nothing; /proc takes no new file from anyone.
  fs::path folder = "/proc";
  if (::geteuid() != 0) {
    folder = dir_ / "read_only";
    fs::create_directories(folder);
    fs::permissions(folder, fs::perms::owner_read | fs::perms::owner_exec);
  }
  for (const std::string& command : commands()) {
    SCOPED_TRACE(command);
    const RunResult r = run_railval(with_output(command, folder / output_name(command)));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(fmt::format("cannot write in the folder '{}'", folder.string())),
              std::string::npos)
        << r.output;
    EXPECT_EQ(r.output.find("building"), std::string::npos) << r.output;
  }
  // Give the folder back its mode so that the scratch folder can be removed
  // (only the test's own folder: /proc stays as it is).
  if (::geteuid() != 0) fs::permissions(folder, fs::perms::owner_all, fs::perm_options::add);
}

// The one rule for a missing folder: it is created (the quick commands).
TEST_F(OutputPathsCliTest, MissingFoldersAreCreatedByEveryCommand) {
  const std::vector<std::string> all = commands();
  for (std::size_t k = 0; k < 6; ++k) {
    SCOPED_TRACE(all[k]);
    const fs::path out = dir_ / fmt::format("new{}", k) / "deeper" / output_name(all[k]);
    const RunResult r = run_railval(with_output(all[k], out));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(fs::is_regular_file(out)) << r.output;
  }
}

}  // namespace
