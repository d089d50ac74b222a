// `railval contact delta-r`: the CSV equals the library's geometry, and bad
// wheelset options are refused without output.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "cli_test_support.hpp"
#include "railval/acquisition/csv_table.hpp"
#include "railval/simulation/contact/profile_io.hpp"
#include "railval/simulation/contact/wheelset_geometry.hpp"

namespace railval {
namespace {

namespace sc = simulation::contact;
const std::string kProfiles = RAILVAL_PROFILES_DIR;

class ContactDeltaRCliTest : public test::ScratchDirTest {
 protected:
  ContactDeltaRCliTest() : ScratchDirTest("delta_r_cli_") {}
  std::string wheelset(const std::string& rail_inclination) const {
    return fmt::format(
        "--wheel-left '{0}/RUIC519A.dat' --wheel-right '{0}/RUIC519B.dat' --rail-left "
        "'{0}/SUIC519A.dat' --rail-right '{0}/SUIC519A.dat' --diameter-right-mm 916 "
        "--rail-inclination {1}",
        kProfiles, rail_inclination);
  }
};

TEST_F(ContactDeltaRCliTest, WritesTheLibraryGeometry) {
  const std::string out = (dir_ / "dr.csv").string();
  const test::RunResult r = test::run_railval(
      fmt::format("contact delta-r {} --y-mm -6:0.5:6 -o '{}'", wheelset("0"), out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const acquisition::CsvTable table = acquisition::CsvTable::read(out);
  ASSERT_EQ(table.rows(), 25u);
  const sc::Profile a = sc::read_profile(kProfiles + "/RUIC519A.dat");
  const sc::Profile b = sc::read_profile(kProfiles + "/RUIC519B.dat");
  const sc::Profile rail = sc::read_profile(kProfiles + "/SUIC519A.dat");
  sc::WheelsetSetup setup;
  setup.wheel_left = &a;
  setup.wheel_right = &b;
  setup.rail_left = setup.rail_right = &rail;
  setup.rail_inclination = 0.0;
  setup.radius_right = 0.458;
  const sc::WheelsetGeometry geometry(setup);
  const std::size_t y = table.require_column("y_mm");
  const std::size_t dr = table.require_column("delta_r_mm");
  const std::size_t angle = table.require_column("left_contact_angle_rad");
  for (std::size_t row = 0; row < table.rows(); ++row) {
    const sc::WheelsetContact c = geometry.solve(table.number(row, y) * 1e-3);
    // Shortest round-trip text: the same doubles.
    EXPECT_EQ(table.number(row, dr), c.delta_r() / 1e-3) << row;  // as the command divides
    EXPECT_EQ(table.number(row, angle), c.left.contact.contact_angle) << row;
  }
}

TEST_F(ContactDeltaRCliTest, RefusesBadInclinationAndSwappedProfiles) {
  const std::string out = (dir_ / "dr.csv").string();
  test::RunResult r =
      test::run_railval(fmt::format("contact delta-r {} -o '{}'", wheelset("3"), out));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--rail-inclination"), std::string::npos) << r.output;
  r = test::run_railval(fmt::format(
      "contact delta-r --wheel-left '{0}/SUIC519A.dat' --wheel-right '{0}/RUIC519A.dat' "
      "--rail-left '{0}/SUIC519A.dat' --rail-right '{0}/SUIC519A.dat' -o '{1}'",
      kProfiles, out));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("expected a wheel profile"), std::string::npos) << r.output;
  r = test::run_railval(
      fmt::format("contact delta-r {} --gauge-mm -1435 -o '{}'", wheelset("40"), out));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--gauge-mm"), std::string::npos) << r.output;
  r = test::run_railval(
      fmt::format("contact delta-r {} --flange-back-mm 1500 -o '{}'", wheelset("0"), out));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--flange-back-mm"), std::string::npos) << r.output;
  EXPECT_EQ(files_in_dir(), 0u);
}

// Profile files named neither R*/S* nor .prw/.prr take the kind of the option
// naming them; a wheel file named S* (S1002) is read as a wheel with
// --profile-kind-from-option; missing files, directories and byte-order
// marks are named as such, not read as empty or as a third field.
TEST_F(ContactDeltaRCliTest, ProfileKindMissingFilesDirectoriesAndByteOrderMarks) {
  const auto copy_as = [&](const std::string& from, const std::string& to, bool bom) {
    std::ifstream in(kProfiles + "/" + from);
    std::ofstream out(dir_ / to);
    if (bom) out << "\xEF\xBB\xBF";
    out << in.rdbuf();
    return (dir_ / to).string();
  };
  const std::string wheel = copy_as("RUIC519A.dat", "wheel_a.txt", true);
  const std::string s_wheel = copy_as("RUIC519A.dat", "S1002_like.dat", false);
  const std::string rail = copy_as("SUIC519A.dat", "uic_rail.txt", true);
  const auto profiles = [&](const std::string& w, const std::string& r) {
    return fmt::format(
        "--wheel-left '{0}' --wheel-right '{0}' --rail-left '{1}' "
        "--rail-right '{1}' --rail-inclination 0 --y-mm -2:1:2",
        w, r);
  };
  const std::string out = (dir_ / "out" / "dr.csv").string();
  test::RunResult r =
      test::run_railval(fmt::format("contact delta-r {} -o '{}'", profiles(wheel, rail), out));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string reference = (dir_ / "out" / "reference.csv").string();
  r = test::run_railval(
      fmt::format("contact delta-r {} -o '{}'",
                  profiles(kProfiles + "/RUIC519A.dat", kProfiles + "/SUIC519A.dat"), reference));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The same geometry as the shipped files give: the BOM changed nothing.
  EXPECT_EQ(acquisition::CsvTable::read(out).rows(), 5u);
  std::ifstream a(out), b(reference);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}),
            std::string(std::istreambuf_iterator<char>(b), {}));

  r = test::run_railval(fmt::format("contact delta-r {} -o '{}'", profiles(s_wheel, rail), out));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("expected a wheel profile, got a rail profile (by its file name"),
            std::string::npos)
      << r.output;
  r = test::run_railval(fmt::format("contact delta-r {} --profile-kind-from-option -o '{}'",
                                    profiles(s_wheel, rail), out));
  EXPECT_EQ(r.exit_code, 0) << r.output;

  r = test::run_railval(
      fmt::format("contact delta-r {} -o '{}'", profiles((dir_ / "none.dat").string(), rail), out));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("none.dat: no such file (expected a profile file)"), std::string::npos)
      << r.output;
  r = test::run_railval(
      fmt::format("contact delta-r {} -o '{}'", profiles(dir_.string(), rail), out));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(dir_.string() + ": expected a profile file, got a directory"),
            std::string::npos)
      << r.output;
}

// A shift the rails cannot carry (the wheel off its rail) fails with a clear
// message and writes nothing (exit 1: a numerical outcome, not bad input).
TEST_F(ContactDeltaRCliTest, ShiftBeyondTheRailFailsWithoutOutput) {
  const std::string out = (dir_ / "dr.csv").string();
  const test::RunResult r = test::run_railval(
      fmt::format("contact delta-r {} --y-mm 0:20:60 -o '{}'", wheelset("0"), out));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("y = "), std::string::npos) << r.output;
  EXPECT_EQ(files_in_dir(), 0u);
}

// The EN 15302 reference setup from the command line: --no-roll keeps the
// wheelset level and --gauge-depth-mm moves the gauge points; wheel B's 1:40
// tread then gives the reference's exact 2 y / 40 (E2: 0.080 mm at 1.6 mm).
TEST_F(ContactDeltaRCliTest, En15302SetupOptions) {
  const std::string out = (dir_ / "dr.csv").string();
  const test::RunResult r = test::run_railval(fmt::format(
      "contact delta-r --wheel-left '{0}/RUIC519B.dat' --wheel-right '{0}/RUIC519B.dat' "
      "--rail-left '{0}/SUIC519A.dat' --rail-right '{0}/SUIC519A.dat' --rail-inclination 0 "
      "--no-roll --gauge-depth-mm 14.49 --y-mm 1.6:1:1.6 -o '{1}'",
      kProfiles, out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const acquisition::CsvTable table = acquisition::CsvTable::read(out);
  ASSERT_EQ(table.rows(), 1u);
  EXPECT_EQ(table.number(0, table.require_column("roll_mrad")), 0.0);
  // The reference has 3 decimals; the files' cone is straight to 10 nm.
  EXPECT_NEAR(table.number(0, table.require_column("delta_r_mm")), 0.080, 1e-3);
}

}  // namespace
}  // namespace railval
