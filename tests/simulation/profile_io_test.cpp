// Readers on the shipped profiles (datasets/profiles) and on bad input.
#include "railval/simulation/contact/profile_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "railval/acquisition/input_error.hpp"
#include "railval/simulation/contact/profile.hpp"

namespace railval::simulation::contact {
namespace {

std::string shipped(const std::string& name) {
  return std::string(RAILVAL_PROFILES_DIR) + "/" + name;
}

ProfilePoint lowest(const Profile& p) {
  return *std::min_element(p.points().begin(), p.points().end(),
                           [](const auto& a, const auto& b) { return a.z < b.z; });
}
ProfilePoint highest(const Profile& p) {
  return *std::max_element(p.points().begin(), p.points().end(),
                           [](const auto& a, const auto& b) { return a.z < b.z; });
}

// Writes `text` to a temp file and returns the InputError message of reading it.
std::string error_reading(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::path(testing::TempDir()) / name).string();
  std::ofstream(path) << text;
  try {
    read_profile(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string two_column_lines(int n) {
  std::string s;
  for (int k = 0; k < n; ++k) s += std::to_string(k) + " 0\n";
  return s;
}

// The S1002 file's header with a placeholder for mirror.y, and a few points.
std::string simpack_wheel(const std::string& mirror_y) {
  std::string s =
      "  header.begin\n    version = 1\n    type = 1 ! wheel\n  header.end\n"
      "  spline.begin\n    mirror.y = " +
      mirror_y +
      "\n    mirror.z = 0\n    inversion = 1\n    units.len.f = +1.0e+03\n    point.begin\n";
  for (int k = 0; k < 12; ++k) s += std::to_string(k) + ".0\t1.0\n";
  return s + "    point.end\n  spline.end\n";
}

TEST(ProfileIo, EveryShippedProfileReadsAsItsKind) {
  for (const char* wheel :
       {"MBench_S1002_v3.prw", "RUIC519A.dat", "RUIC519B.dat", "RUIC519H.dat", "RUIC519I.dat"}) {
    const Profile p = read_profile(shipped(wheel));
    EXPECT_EQ(p.kind(), ProfileKind::kWheel) << wheel;
    EXPECT_GT(p.points().size(), 390u) << wheel;
  }
  for (const char* rail : {"MBench_UIC60_v3.prr", "SUIC519A.dat"}) {
    EXPECT_EQ(read_profile(shipped(rail)).kind(), ProfileKind::kRail) << rail;
  }
}

TEST(ProfileIo, TwoColumnWheelHasFlangeTipAtNegativeYAndZDown28mm) {
  // RUIC519A (S1002-type): flange tip z = -27.99999 mm at y = -55.015 mm in the
  // file; the reader only converts mm -> m. 1e-9 m is the conversion rounding.
  const Profile p = read_profile(shipped("RUIC519A.dat"));
  EXPECT_NEAR(lowest(p).z, -27.99999e-3, 1e-9);
  EXPECT_NEAR(lowest(p).y, -55.015e-3, 1e-9);
  EXPECT_NEAR(p.y_min(), -70e-3, 1e-9);  // flange back first, track-centre side
  EXPECT_NEAR(p.y_max(), 65e-3, 1e-9);
}

TEST(ProfileIo, SimpackS1002MirroredIntoTheSameFrame) {
  // mirror.y = 1 and SIMPACK's z-down give the flange at negative y, tip 28 mm
  // below the tread reference point (z = 0 at y = 0 within 5 um, the file's
  // value next to y = 0 being -2.9 um).
  const Profile p = read_profile(shipped("MBench_S1002_v3.prw"));
  EXPECT_NEAR(lowest(p).z, -27.999518e-3, 1e-9);
  EXPECT_NEAR(lowest(p).y, -54.892493e-3, 1e-9);
  EXPECT_NEAR(ProfileSpline(p).z(0.0), 0.0, 5e-6);
  // Field side at +60 mm rises (the tread is conical, z up toward the field side).
  EXPECT_NEAR(p.y_max(), 60e-3, 1e-9);
  EXPECT_GT(p.points().back().z, 2e-3);
}

TEST(ProfileIo, SimpackAndTwoColumnWheelsAgreeOnTheFlange) {
  // S1002 (SIMPACK) and UIC 519 wheel A (two-column) share the S1002 flange;
  // over y in [-60, -40] mm they differ by < 2.1 um in the files (checked by
  // hand), so 10 um shows the frames (side, z sign, origin) coincide. Their
  // treads differ by up to 0.44 mm, so the tread is not compared.
  const ProfileSpline s(read_profile(shipped("MBench_S1002_v3.prw")));
  const ProfileSpline a(read_profile(shipped("RUIC519A.dat")));
  for (double y = -60e-3; y <= -40e-3; y += 0.5e-3) {
    EXPECT_NEAR(s.z(y), a.z(y), 10e-6) << "y = " << y;
  }
}

TEST(ProfileIo, RailTopsAndGaugeSideAreAsDocumented) {
  // UIC60 (SIMPACK, canted): top z = 0 (file 6.0e-5 mm down) at y = -0.18 mm.
  const Profile uic60 = read_profile(shipped("MBench_UIC60_v3.prr"));
  EXPECT_NEAR(highest(uic60).z, -6.0323487e-8, 1e-12);
  EXPECT_NEAR(highest(uic60).y, -0.18441236e-3, 1e-9);
  // SUIC519A (two-column, inclined): top z = 0.4918 mm at y = +14.33 mm.
  const Profile s519 = read_profile(shipped("SUIC519A.dat"));
  EXPECT_NEAR(highest(s519).y, 14.3325e-3, 0.1e-3);
  EXPECT_NEAR(highest(s519).z, 0.4918e-3, 1e-6);
  // Inclined toward the track centre, the top moves to the field side of the
  // head centre; with negative y toward the track centre the head's middle
  // therefore lies at smaller y than its top in both files.
  for (const Profile* p : {&uic60, &s519}) {
    EXPECT_LT(0.5 * (p->y_min() + p->y_max()), highest(*p).y) << p->source();
  }
}

TEST(ProfileIo, Uic60CrownCurvatureIsTheR300Arc) {
  // UIC60's crown is an R = 300 mm arc, here y ~ -16..+1 mm (canted): curvature
  // -1/0.3 1/m (concave down).
  // The file's points are <= 0.43 mm apart there: the spline's curvature error
  // O(h^2 z'''') is ~1e-6 relative; 1 % covers the digitised file (7 digits).
  const ProfileSpline s(read_profile(shipped("MBench_UIC60_v3.prr")));
  for (double y : {-12e-3, -6e-3, 0.0}) {
    EXPECT_NEAR(s.curvature(y), -1.0 / 0.3, 0.01 / 0.3) << "y = " << y;
  }
}

TEST(ProfileIo, Uic60GaugeCornerCurvaturesAreTheR13AndR80Arcs) {
  // The canted UIC60 head has an R13 gauge corner (y ~ -42..-34 mm here) and an
  // R80 arc (y ~ -32..-23 mm). Points there are <= 0.35 mm apart, so the
  // cubic's O(h^2 z'''') curvature error is well under 1 %; 1 % is the test.
  const ProfileSpline s(read_profile(shipped("MBench_UIC60_v3.prr")));
  for (double y : {-40.7e-3, -38.7e-3, -36.7e-3}) {
    EXPECT_NEAR(s.curvature(y), -1.0 / 0.013, 0.01 / 0.013) << "y = " << y;
  }
  for (double y : {-30.7e-3, -28.7e-3, -25.7e-3}) {
    EXPECT_NEAR(s.curvature(y), -1.0 / 0.080, 0.01 / 0.080) << "y = " << y;
  }
}

TEST(ProfileIo, RefusesNonNumberNamingFileAndLine) {
  const std::string m = error_reading("Rbad.dat", two_column_lines(12) + "1x 0\n");
  EXPECT_NE(m.find("Rbad.dat"), std::string::npos) << m;
  EXPECT_NE(m.find("row 13"), std::string::npos) << m;
  EXPECT_NE(m.find("expected a number for y, got '1x'"), std::string::npos) << m;
}

TEST(ProfileIo, RefusesWrongColumnCount) {
  const std::string m = error_reading("Rcols.dat", "0 0\n1 0 3\n");
  EXPECT_NE(m.find("row 2"), std::string::npos) << m;
  EXPECT_NE(m.find("two columns"), std::string::npos) << m;
}

TEST(ProfileIo, RefusesNanNamingLine) {
  std::string text = two_column_lines(12);
  text.replace(text.find("4 0"), 3, "4 nan");
  const std::string m = error_reading("Rnan.dat", text);
  EXPECT_NE(m.find("row 5"), std::string::npos) << m;
  EXPECT_NE(m.find("finite"), std::string::npos) << m;
}

TEST(ProfileIo, RefusesTooFewPoints) {
  const std::string m = error_reading("Rfew.dat", two_column_lines(3));
  EXPECT_NE(m.find("Rfew.dat"), std::string::npos) << m;
  EXPECT_NE(m.find("at least 10 profile points, got 3"), std::string::npos) << m;
}

TEST(ProfileIo, RefusesGapAndDuplicateNamingLine) {
  std::string text = two_column_lines(12) + "20 0\n";  // 9 mm after y = 11 mm
  std::string m = error_reading("Rgap.dat", text);
  EXPECT_NE(m.find("row 13"), std::string::npos) << m;
  EXPECT_NE(m.find("gap"), std::string::npos) << m;
  m = error_reading("Rdup.dat", two_column_lines(12) + "11 0\n");
  EXPECT_NE(m.find("row 13"), std::string::npos) << m;
  EXPECT_NE(m.find("duplicate"), std::string::npos) << m;
}

TEST(ProfileIo, RefusesYBackTrackingNamingLine) {
  const std::string m = error_reading("Rback.dat", two_column_lines(12) + "10.5 1\n12 1\n");
  EXPECT_NE(m.find("row 13"), std::string::npos) << m;
  EXPECT_NE(m.find("strictly increasing"), std::string::npos) << m;
}

TEST(ProfileIo, RefusesLoopNamingLine) {
  // Up, back over the top, then down through segment lines 7-8 (y 6..7 mm).
  std::string text = two_column_lines(11) + "10 1\n7 1\n6 -1\n";
  const std::string m = error_reading("Rloop.dat", text);
  EXPECT_NE(m.find("row 14"), std::string::npos) << m;
  EXPECT_NE(m.find("lines 7-8"), std::string::npos) << m;
  EXPECT_NE(m.find("cross itself"), std::string::npos) << m;
}

TEST(ProfileIo, RefusesUnknownSimpackFlagValueNamingKeyAndLine) {
  EXPECT_EQ(error_reading("ok.prw", simpack_wheel("1")), "no error");
  const std::string m = error_reading("flag.prw", simpack_wheel("2"));
  EXPECT_NE(m.find("flag.prw"), std::string::npos) << m;
  EXPECT_NE(m.find("row 6"), std::string::npos) << m;
  EXPECT_NE(m.find("spline.mirror.y"), std::string::npos) << m;
  EXPECT_NE(m.find("expected 0 or 1, got 2"), std::string::npos) << m;
}

TEST(ProfileIo, RefusesSimpackTypeNotMatchingExtension) {
  const std::string m = error_reading("wheel_as_rail.prr", simpack_wheel("1"));
  EXPECT_NE(m.find("row 3"), std::string::npos) << m;
  EXPECT_NE(m.find("header.type"), std::string::npos) << m;
}

TEST(ProfileIo, RefusesSimpackUnsupportedShiftAndUnknownKey) {
  std::string text = simpack_wheel("1");
  text.replace(text.find("    inversion"), 0, "    shift.y = 2.5\n");
  std::string m = error_reading("shift.prw", text);
  EXPECT_NE(m.find("spline.shift.y"), std::string::npos) << m;
  EXPECT_NE(m.find("does not apply"), std::string::npos) << m;
  text = simpack_wheel("1");
  text.replace(text.find("    inversion"), 0, "    scale = 2\n");
  m = error_reading("key.prw", text);
  EXPECT_NE(m.find("row 8"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown key"), std::string::npos) << m;
}

TEST(ProfileIo, RefusesSimpackRepeatedKey) {
  std::string text = simpack_wheel("1");
  text.replace(text.find("    inversion"), 0, "    mirror.z = 1\n");
  const std::string m = error_reading("twice.prw", text);
  EXPECT_NE(m.find("row 8"), std::string::npos) << m;
  EXPECT_NE(m.find("first on row 7"), std::string::npos) << m;
}

TEST(ProfileIo, RefusesSimpackWithoutPointEnd) {
  std::string text = simpack_wheel("1");
  text.erase(text.find("    point.end"));
  const std::string m = error_reading("open.prw", text);
  EXPECT_NE(m.find("spline.end"), std::string::npos) << m;
}

TEST(ProfileIo, RefusesUnknownFileKind) {
  const std::string m = error_reading("profile.txt", two_column_lines(12));
  EXPECT_NE(m.find("give the kind explicitly"), std::string::npos) << m;
}

// A name that says no kind takes the role of the option or key naming it; a
// missing file is "no such file" whatever its name; a byte-order mark before
// the first point is not a field (it gave "got 3 fields").
TEST(ProfileIo, RoleGivesTheKindOfAFileWhoseNameSaysNone) {
  const std::string path = (std::filesystem::path(testing::TempDir()) / "wheel_A.txt").string();
  std::ofstream(path) << "\xEF\xBB\xBF" << two_column_lines(12);
  EXPECT_EQ(read_profile(path, ProfileKind::kWheel).kind(), ProfileKind::kWheel);
  EXPECT_EQ(read_profile(path, ProfileKind::kRail).kind(), ProfileKind::kRail);
  EXPECT_EQ(read_profile(shipped("SUIC519A.dat"), ProfileKind::kWheel).kind(), ProfileKind::kRail);
  try {
    read_profile(path + ".missing");
    ADD_FAILURE() << "read a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ".missing: no such file (expected a profile file)");
  }
}

}  // namespace
}  // namespace railval::simulation::contact
