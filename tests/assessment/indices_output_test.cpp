#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "railval/acquisition/input_error.hpp"
#include "railval/assessment/assess.hpp"
#include "test_support.hpp"

namespace railval::assessment {
namespace {

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

AssessmentResult small_result() {
  AssessmentResult r;
  r.profile = builtin_profile("gb5599-1985");
  r.options.static_axle_load_kN = 63.2;
  r.source_name = "forces.csv";
  r.sample_rate_hz = 500;
  r.samples = 1000;
  r.sections.push_back({0, 40, SectionKind::kCurve, 600.0, "S1_curve_R600"});
  IndexRow qp;
  qp.item = "W1.L";
  qp.index = "derailment_coefficient";
  qp.value = 0.8;
  qp.unit = "-";
  qp.limit = 1.2;
  qp.limit2 = 1.0;
  qp.verdict = "pass";
  qp.time_s = 1.5;
  qp.distance_m = 29.55;
  qp.section = "S1_curve_R600";
  r.rows.push_back(qp);
  IndexRow empty;
  empty.item = "CB1";
  empty.index = "sperling_lateral";
  empty.unit = "-";
  empty.verdict = "n/a";
  empty.section = "S1_curve_R600";
  r.rows.push_back(empty);
  return r;
}

// Tests the exact column set and order, the empty fields for missing
// values, and the exact round-trip number format.
TEST(WriteIndices, CsvColumnsAndFields) {
  const auto dir = testing::scratch_dir("indices_csv");
  write_indices(small_result(), dir / "INDICES.csv");
  EXPECT_EQ(read_text(dir / "INDICES.csv"),
            "item,index,value,unit,limit,verdict,time_s,distance_m,speed_kmh,section,limit2\n"
            "W1.L,derailment_coefficient,0.8,-,1.2,pass,1.5,29.55,,S1_curve_R600,1\n"
            "CB1,sperling_lateral,,-,,n/a,,,,S1_curve_R600,\n");
}

// Tests that the settings echo sits beside the table, holds the run
// settings, and that its profile part reads back as a profile override
// reproducing the profile used.
TEST(WriteIndices, SettingsEchoBesideTheTableRoundTrips) {
  const auto dir = testing::scratch_dir("indices_settings");
  const AssessmentResult r = small_result();
  write_indices(r, dir / "INDICES.csv");
  ASSERT_EQ(settings_path_for(dir / "INDICES.csv"), dir / "INDICES.settings.toml");
  toml::table t = toml::parse_file((dir / "INDICES.settings.toml").string());
  EXPECT_EQ(t["name"].value<std::string>(), "gb5599-1985");
  EXPECT_EQ(t["run"]["static_axle_load_kN"].value<double>(), 63.2);
  EXPECT_EQ(t["run"]["vehicle_class"].value<std::string>(), "freight");
  EXPECT_EQ(t["sperling"]["window_s"].value<double>(), 18.0);
  EXPECT_EQ(t["run"]["sections"][0]["label"].value<std::string>(), "S1_curve_R600");
  t.erase("run");
  StandardProfile p = builtin_profile("en14363");
  apply_profile_overrides(p, t, "echo");
  std::ostringstream a, b;
  a << profile_to_toml(p);
  b << profile_to_toml(r.profile);
  EXPECT_EQ(a.str(), b.str());
}

// Tests that the settings echo prints floats in their shortest round-trip
// form (0.85, not toml++'s 17-digit 0.84999999999999998) and still reads
// back through --profile-file to the very same doubles (exact comparison:
// shortest round-trip text is bit-exact by construction).
TEST(WriteIndices, SettingsEchoPrintsShortestFloats) {
  const auto dir = testing::scratch_dir("indices_settings_short");
  const AssessmentResult r = small_result();
  write_indices(r, dir / "INDICES.csv");
  const std::string text = read_text(dir / "INDICES.settings.toml");
  EXPECT_NE(text.find("\nalpha_freight = 0.85\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nstatic_axle_load_kN = 63.2\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\npercentile_high = 99.85\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nlowpass_hz = 50.0\n"), std::string::npos) << text;  // still a float
  EXPECT_EQ(text.find("99999999"), std::string::npos) << text;
  EXPECT_EQ(text.find("00000001"), std::string::npos) << text;

  toml::table t = toml::parse(text);
  t.erase("run");
  StandardProfile p = builtin_profile("en14363");
  apply_profile_overrides(p, t, "echo");
  EXPECT_EQ(p.axle_lateral.alpha_freight, 0.85);
  EXPECT_EQ(p.axle_lateral.axle_load_factor, r.profile.axle_lateral.axle_load_factor);
  EXPECT_EQ(p.forces.percentile_high, 99.85);
}

// Tests that a failure leaves no output: the CSV target is a directory, so
// its final rename fails after the settings file was placed; both are gone.
TEST(WriteIndices, FailureLeavesNeitherFile) {
  const auto dir = testing::scratch_dir("indices_fail");
  std::filesystem::create_directories(dir / "INDICES.csv" / "occupied");
  EXPECT_ANY_THROW(write_indices(small_result(), dir / "INDICES.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "INDICES.settings.toml"));
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename(), "INDICES.csv") << "left behind: " << entry.path();
  }
  // A folder that cannot be created (its parent is a file) fails the same
  // way; a missing folder is created (every output's rule, AtomicOutput).
  testing::write_file(dir / "plain_file", "x\n");
  EXPECT_ANY_THROW(write_indices(small_result(), dir / "plain_file" / "sub" / "INDICES.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "INDICES.settings.toml"));
  EXPECT_NO_THROW(write_indices(small_result(), dir / "missing_dir" / "INDICES.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "missing_dir" / "INDICES.settings.toml"));
}

// Tests the write order: when the table cannot be placed (its target is a
// directory), an earlier run's settings file is left untouched; when the
// settings cannot be placed, the new table is taken back (no table without
// its settings).
TEST(WriteIndices, FailureNeverRemovesAnEarlierRunsFiles) {
  const auto dir = testing::scratch_dir("indices_keep_old");
  testing::write_file(dir / "INDICES.settings.toml", "# earlier run\n");
  std::filesystem::create_directories(dir / "INDICES.csv" / "occupied");
  EXPECT_ANY_THROW(write_indices(small_result(), dir / "INDICES.csv"));
  EXPECT_EQ(read_text(dir / "INDICES.settings.toml"), "# earlier run\n");

  std::filesystem::create_directories(dir / "B.settings.toml" / "occupied");
  EXPECT_ANY_THROW(write_indices(small_result(), dir / "B.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "B.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "B.settings.toml" / "occupied"));
}

// Tests that an output (table or settings) that is an input is refused and
// the input is unchanged: the force record (same file), the profile file (as
// the settings path), and a sections file named by a path that does not
// exist yet (lexical comparison).
TEST(WriteIndices, RefusesToOverwriteAnInput) {
  const auto dir = testing::scratch_dir("indices_inputs");
  testing::write_file(dir / "forces.csv", "time_s\n0\n");
  AssessmentResult r = small_result();
  r.source_name = (dir / "forces.csv").string();
  EXPECT_THROW(write_indices(r, dir / "." / "forces.csv"), InputError);
  EXPECT_EQ(read_text(dir / "forces.csv"), "time_s\n0\n");

  testing::write_file(dir / "X.settings.toml", "[forces]\n");
  r.options.profile_file = dir / "X.settings.toml";
  EXPECT_THROW(write_indices(r, dir / "X.csv"), InputError);
  EXPECT_EQ(read_text(dir / "X.settings.toml"), "[forces]\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "X.csv"));

  r.options.profile_file.reset();
  r.options.sections = dir / "sub" / ".." / "S.csv";
  EXPECT_THROW(write_indices(r, dir / "S.csv"), InputError);
  EXPECT_NO_THROW(write_indices(r, dir / "INDICES.csv"));
}

TEST(AssessmentResult, TableListsRowsAndPassState) {
  const AssessmentResult r = small_result();
  const std::string table = r.format_table();
  EXPECT_NE(table.find("derailment_coefficient"), std::string::npos);
  EXPECT_NE(table.find("S1_curve_R600"), std::string::npos);
  EXPECT_TRUE(r.all_pass());
}

// A Q/P above its limit that passes says why (GB/T 5599-1985's short-impulse
// rule, from the duration row after it), and every row shows its unit.
TEST(AssessmentResult, TableShowsUnitsAndWhyAQpAboveItsLimitPasses) {
  AssessmentResult r = small_result();
  r.rows[0].value = 1.649;
  IndexRow impulse;
  impulse.item = "W1.L";
  impulse.index = "derailment_impulse";
  impulse.value = 0.02;
  impulse.unit = "s";
  impulse.limit = 0.05;
  impulse.limit2 = 0.04 / 0.02;
  impulse.verdict = "n/a";
  r.rows.insert(r.rows.begin() + 1, impulse);
  const std::string table = r.format_table();
  EXPECT_NE(table.find(" unit "), std::string::npos) << table;
  EXPECT_NE(table.find("1.649        1.2 -    pass"), std::string::npos) << table;
  EXPECT_NE(table.find("short impulse: above 1.2 for 0.02 s < 0.05 s, within c/t = 2"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("0.02       0.05 s    n/a"), std::string::npos) << table;
  // Below its limit: no note.
  r.rows[0].value = 0.8;
  EXPECT_EQ(r.format_table().find("short impulse"), std::string::npos);
}

}  // namespace
}  // namespace railval::assessment
