// Tests of the calibrate and convert subcommands (apps/railval/
// calibrate_command.cpp, convert_command.cpp) through CLI11, as main() runs them.
#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>

#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/record_io.hpp"
#include "railval/calibration/calibration_toml.hpp"
#include "railval/commands.hpp"
#include "test_support.hpp"

namespace railval::app {
namespace {

using calibration::testing::grid_steps;
using calibration::testing::kLin2016;

// Parses and runs one command line (callbacks throw on failure, as in main()).
void run(std::vector<std::string> args) {
  CLI::App app{"railval"};
  app.require_subcommand(1);
  add_calibrate_command(app);
  add_convert_command(app);
  std::vector<const char*> argv{"railval"};
  for (const auto& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
}

void write_steps(const std::filesystem::path& path, double Kq = kLin2016.Kq) {
  auto m = kLin2016;
  m.Kq = Kq;
  std::ofstream csv(path);
  csv << "wheelset,wheel,P_kN,Q_kN,eps_P,eps_Q\n";
  for (const auto& s : grid_steps(m, 1, 'L', 0.2, 3)) {
    csv << "W1,L," << s.P_kN << "," << s.Q_kN << "," << s.eps_P << "," << s.eps_Q << "\n";
  }
}

// Tests that `railval calibrate STEPS.csv -o CAL.toml` writes a readable calibration.
TEST(CalibrateCommand, WritesTheCalibration) {
  const auto dir = calibration::testing::test_dir();
  write_steps(dir / "steps.csv");
  run({"calibrate", (dir / "steps.csv").string(), "-o", (dir / "cal.toml").string(),
       "--max-condition", "5", "--min-steps", "10"});
  const auto cal = calibration::read_calibration_toml(dir / "cal.toml");
  ASSERT_EQ(cal.matrices.size(), 1u);
  EXPECT_EQ(cal.options.max_condition, 5.0);
  EXPECT_EQ(cal.options.min_steps, 10);
  EXPECT_EQ(cal.source_file, (dir / "steps.csv").string());
}

// Tests that a refused fit throws (non-zero exit in main) and writes nothing.
TEST(CalibrateCommand, RefusedFitWritesNothing) {
  const auto dir = calibration::testing::test_dir();
  write_steps(dir / "steps.csv", 1e-3);  // dead lateral bridge: ill-conditioned
  try {
    run({"calibrate", (dir / "steps.csv").string(), "-o", (dir / "cal.toml").string()});
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("W1.L: ill-conditioned"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "cal.toml"));
  EXPECT_EQ(calibration::testing::files_in(dir), 1u);
  // Bad settings are input errors (exit 2).
  write_steps(dir / "steps.csv");
  EXPECT_THROW(run({"calibrate", (dir / "steps.csv").string(), "-o", (dir / "cal.toml").string(),
                    "--min-steps", "2"}),
               InputError);
  EXPECT_THROW(run({"calibrate", (dir / "steps.csv").string(), "-o", (dir / "cal.toml").string(),
                    "--strain-unit", "mm"}),
               CLI::ValidationError);
}

// Tests that `railval convert ... --zero-from T0:T1` converts, and that a bad
// interval is an input error that leaves no output.
TEST(ConvertCommand, ConvertsWithZeroFromAndRefusesABadInterval) {
  const auto dir = calibration::testing::test_dir();
  write_steps(dir / "steps.csv");
  run({"calibrate", (dir / "steps.csv").string(), "-o", (dir / "cal.toml").string()});
  {
    std::ofstream csv(dir / "strain.csv");
    csv << "# strain_unit = ue\ntime_s,W1.L.eps_P,W1.L.eps_Q\n";
    for (int i = 0; i < 100; ++i) csv << i * 0.01 << "," << 40 + i % 3 << ",-5\n";
  }
  run({"convert", (dir / "strain.csv").string(), "--calibration", (dir / "cal.toml").string(), "-o",
       (dir / "forces.h5").string(), "--zero-from", "0:0.2", "--keep-strain"});
  const auto out = acquisition::read_record(dir / "forces.h5");
  EXPECT_EQ(out.rows(), 100u);
  EXPECT_TRUE(out.header.has("W1.L.P_kN"));
  EXPECT_TRUE(out.header.has("W1.L.eps_P"));

  EXPECT_THROW(
      run({"convert", (dir / "strain.csv").string(), "--calibration", (dir / "cal.toml").string(),
           "-o", (dir / "f2.csv").string(), "--zero-from", "0.5:0.1"}),
      InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "f2.csv"));
}

}  // namespace
}  // namespace railval::app
