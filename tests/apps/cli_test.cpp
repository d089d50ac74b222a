// Tests that the railval program maps bad input to a clear message and a
// non-zero exit without leaving output files, and that the demo runs end to end.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_test_support.hpp"
#include "headless_browser.hpp"

namespace {

namespace fs = std::filesystem;

using railval::test::RunResult;
RunResult run(const std::string& args) { return railval::test::run_railval(args); }

class CliTest : public railval::test::ScratchDirTest {
 protected:
  CliTest() : ScratchDirTest("cli_") {}
  // Files in the test folder other than the inputs we wrote.
  bool only_inputs_left(std::size_t inputs) const { return files_in_dir() == inputs; }
};

// Each help ends with its own example, not the program's typical session
// (which subcommands without a footer of their own inherit).
TEST_F(CliTest, EverySubcommandHasHelpWithAnExample) {
  for (const char* sub : {"calibrate", "convert", "assess", "demo", "simulate", "critical-speed",
                          "contact", "contact delta-r", "contact conicity", "contact creep"}) {
    const auto r = run(fmt::format("{} --help", sub));
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.output.find("railval " + std::string(sub)), std::string::npos)
        << sub << " help lacks an example:\n"
        << r.output;
    EXPECT_EQ(r.output.find("Typical session"), std::string::npos) << sub << ":\n" << r.output;
  }
  // The case is required (the usage line shows it so), except for --list-vehicles.
  auto r = run("simulate --help");
  EXPECT_NE(r.output.find("simulate [OPTIONS] CASE.toml\n"), std::string::npos) << r.output;
  r = run("simulate -o x.h5");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("CASE.toml is required"), std::string::npos) << r.output;
  r = run("simulate --list-vehicles");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("reference-vehicle"), std::string::npos) << r.output;
}

TEST_F(CliTest, MissingInputIsRefusedNamingTheFile) {
  const auto r = run(fmt::format("calibrate '{}' -o '{}'", (dir_ / "nope.csv").string(),
                                 (dir_ / "cal.toml").string()));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("nope.csv"), std::string::npos) << r.output;
  EXPECT_TRUE(only_inputs_left(0));
}

TEST_F(CliTest, NanInARecordIsRefusedNamingRowAndChannelAndLeavesNoOutput) {
  // A valid calibration first, from the bundled steps.
  const fs::path cal = dir_ / "cal.toml";
  ASSERT_EQ(run(fmt::format("calibrate '{}/calibration_steps.csv' -o '{}'", RAILVAL_SAMPLE_DIR,
                            cal.string()))
                .exit_code,
            0);
  const fs::path record = write("record.csv",
                                "time_s,W1.L.eps_P,W1.L.eps_Q\n"
                                "0,1,2\n"
                                "0.001,nan,2\n");
  const fs::path out = dir_ / "forces.csv";
  const auto r = run(fmt::format("convert '{}' --calibration '{}' -o '{}'", record.string(),
                                 cal.string(), out.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("record.csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("row 3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("W1.L.eps_P"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(only_inputs_left(2));  // cal.toml and record.csv only
}

TEST_F(CliTest, DegenerateCalibrationIsRefusedNamingTheWheelAndWritesNothing) {
  // No lateral load at all: Kq and Epq cannot be identified.
  std::string steps = "wheelset,wheel,P_kN,Q_kN,eps_P,eps_Q\n";
  for (int i = 0; i < 10; ++i)
    steps += fmt::format("W1,L,{},0,{},{}\n", 10 * i, 0.7 * 10 * i, 0.1 * i);
  const fs::path in = write("steps.csv", steps);
  const fs::path out = dir_ / "cal.toml";
  const auto r = run(fmt::format("calibrate '{}' -o '{}'", in.string(), out.string()));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("W1.L"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliTest, UnknownStandardIsRefusedListingTheKnownOnes) {
  const fs::path forces = write("forces.csv",
                                "time_s,W1.L.P_kN,W1.L.Q_kN,W1.R.P_kN,W1.R.Q_kN\n"
                                "0,30,1,30,1\n0.01,31,2,29,0\n");
  const fs::path out = dir_ / "indices.csv";
  const auto r = run(fmt::format("assess '{}' --standard gb9999 --static-axle-load-kN 63.2 -o '{}'",
                                 forces.string(), out.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("gb5599-1985"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliTest, UnknownRecordExtensionIsRefused) {
  const fs::path cal = dir_ / "cal.toml";
  ASSERT_EQ(run(fmt::format("calibrate '{}/calibration_steps.csv' -o '{}'", RAILVAL_SAMPLE_DIR,
                            cal.string()))
                .exit_code,
            0);
  const fs::path record = write("record.txt", "time_s\n0\n");
  const auto r = run(fmt::format("convert '{}' --calibration '{}' -o '{}'", record.string(),
                                 cal.string(), (dir_ / "f.csv").string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("record.txt"), std::string::npos) << r.output;
}

TEST_F(CliTest, CalibrateNeverOverwritesItsInput) {
  const fs::path steps = dir_ / "steps.csv";
  fs::copy_file(fs::path(RAILVAL_SAMPLE_DIR) / "calibration_steps.csv", steps);
  const auto before = fs::file_size(steps);
  const auto r = run(fmt::format("calibrate '{}' -o '{}'", steps.string(), steps.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("never overwritten"), std::string::npos) << r.output;
  EXPECT_EQ(fs::file_size(steps), before);
}

// The demo's whole chain on the bundled data (theory campaign, field test,
// strain records, comparison, report, identification); `railval compare` on
// the test records it leaves gives the comparison the demo made in memory,
// byte for byte; the identification's result holds the three changed
// parameters and the demo prints each beside its truth. Labelled long
// (minutes here, many more under the sanitizers).
TEST_F(CliTest, DemoIsTheWholeChainLong) {
  const auto r = run(fmt::format("demo --out '{}'", dir_.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"theory/positions.csv", "theory/runs.csv", "field/truth.toml",
                           "field/compare.toml", "field/calibration_V1.toml", "comparison.csv",
                           "report.html", "identification/setup.toml", "identification/result.toml"}) {
    EXPECT_TRUE(fs::exists(dir_ / name)) << name;
  }
  const auto slurp = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string demo = slurp(dir_ / "comparison.csv");
  EXPECT_EQ(demo.rfind("run,group,mode,speed_kmh,line,position,section,quantity,metric,unit,"
                       "test_mean,test_std,test_count,theory,deviation,tolerance,verdict\n",
                       0),
            0u);
  EXPECT_NE(r.output.find("6/7 report"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("estimate +- std. error"), std::string::npos) << r.output;
  const std::string result = slurp(dir_ / "identification" / "result.toml");
  for (const char* path : {"wedges.friction_coefficient", "spring_nest.stiffness_N_per_m[3]",
                           "centre_plate.friction_coefficient"})
    EXPECT_NE(result.find(fmt::format("path = \"{}\"", path)), std::string::npos) << path;
  const auto again = run(fmt::format("compare '{}' -o '{}'", (dir_ / "field/compare.toml").string(),
                                     (dir_ / "again.csv").string()));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(slurp(dir_ / "again.csv"), demo);
  // The report renders in headless chromium: every chart, no error, no request.
  const railval::test::BrowserResult page = railval::test::open_in_chromium(dir_ / "report.html");
  ASSERT_FALSE(page.status.is_null()) << page.problem;
  EXPECT_EQ(page.status.value("done", false), true) << page.status.dump();
  EXPECT_GT(page.status.value("charts", 0), 5) << page.status.dump();
  EXPECT_EQ(page.status.value("rendered", -1), page.status.value("charts", -2)) << page.status.dump();
  EXPECT_TRUE(page.status["errors"].empty()) << page.status.dump();
  EXPECT_TRUE(page.status["blocked"].empty()) << page.status.dump();
}

}  // namespace
