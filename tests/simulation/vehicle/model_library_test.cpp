// The model library (model_library.hpp): the shipped vehicle files parse,
// validate and put Table A1 / DYTSI values in the right fields; every class
// of bad input names the file, the line and the key; listing and lookup;
// one contact table per distinct wheel-rail setup.

#include "railval/simulation/vehicle/model_library.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "railval/acquisition/input_error.hpp"
#include "railval/simulation/contact/profile_io.hpp"
#include "railval/simulation/vehicle/static_preload.hpp"  // kGravity

namespace railval::simulation::vehicle {
namespace {

namespace fs = std::filesystem;

const fs::path kVehicles = RAILVAL_VEHICLES_DIR;
const std::string kProfiles = RAILVAL_PROFILES_DIR;
const fs::path kCrh380b = kVehicles / "crh380b.toml";
const fs::path kReference = kVehicles / "reference_dytsi.toml";

// A fresh folder for the running test under RAILVAL_TEST_TMP (set by ctest).
fs::path test_dir() {
  const char* root = std::getenv("RAILVAL_TEST_TMP");
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path dir = root != nullptr ? fs::path(root) : fs::path(::testing::TempDir()) / "railval";
  dir /= std::string(info->test_suite_name()) + "." + info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_text(const fs::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

// The shipped CRH380B file with absolute profile paths, so a copy anywhere
// still finds its profiles.
std::string crh380b_text() {
  std::string text = read_text(kCrh380b);
  for (std::size_t at; (at = text.find("\"../profiles/")) != std::string::npos;) {
    text.replace(at, 13, "\"" + kProfiles + "/");
  }
  return text;
}

// `text` with the first `from` replaced by `to`; fails the test if absent.
std::string replaced(std::string text, std::string_view from, std::string_view to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "fixture text lacks: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// 1-based line of the first `fragment` in `text`.
int line_of(std::string_view text, std::string_view fragment) {
  const std::size_t at = text.find(fragment);
  if (at == std::string_view::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// Runs fn, expects an InputError and returns its message after checking that
// it contains every fragment.
std::string expect_input_error(const std::function<void()>& fn,
                               const std::vector<std::string>& fragments) {
  try {
    fn();
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const auto& f : fragments)
      EXPECT_NE(message.find(f), std::string::npos) << "message lacks '" << f << "': " << message;
    return message;
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

// Writes `text` as `name` in `dir` and expects read_two_axle_bogie_parameters
// to refuse it naming the file, the key and the line of `line_fragment`.
void expect_refused(const fs::path& dir, const std::string& text, const std::string& key,
                    std::string_view line_fragment, const std::vector<std::string>& what) {
  const fs::path file = dir / "bad.toml";
  write_text(file, text);
  std::vector<std::string> fragments = what;
  fragments.push_back(file.string());
  fragments.push_back("'" + key + "'");
  if (!line_fragment.empty()) {
    fragments.push_back(fmt::format("row {},", line_of(text, line_fragment)));
  }
  expect_input_error([&] { read_two_axle_bogie_parameters(file); }, fragments);
}

double total_mass(const TwoAxleBogieParameters& p) {
  return p.carbody.mass + 2.0 * p.bogie_frame.mass + 4.0 * p.wheelset.mass;
}

TEST(ModelLibraryTest, ShippedFilesParseAndValidate) {
  for (const fs::path& file : {kCrh380b, kReference}) {
    SCOPED_TRACE(file.string());
    const TwoAxleBogieParameters p = read_two_axle_bogie_parameters(file);
    EXPECT_EQ(p.validate(), "");
    const WheelRailSetup s = read_wheel_rail_setup(file);
    EXPECT_TRUE(fs::is_regular_file(s.wheel_profile)) << s.wheel_profile;
    EXPECT_TRUE(fs::is_regular_file(s.rail_profile)) << s.rail_profile;
    // Both use the shipped UIC60, drawn inclined: no further inclination.
    EXPECT_EQ(s.rail_inclination, 0.0);
    EXPECT_EQ(contact::read_profile(s.wheel_profile.string()).kind(), contact::ProfileKind::kWheel);
    EXPECT_EQ(contact::read_profile(s.rail_profile.string()).kind(), contact::ProfileKind::kRail);
  }
}

// Tests that the CRH380B mass adds up to Table A1's sum and to seed 002's
// static wheel load of 57.2 kN (section 2.5).
TEST(ModelLibraryTest, Crh380bMassGivesTheSeedStaticWheelLoad) {
  const TwoAxleBogieParameters p = read_two_axle_bogie_parameters(kCrh380b);
  // Whole kilograms: the sum is exact in double.
  EXPECT_EQ(total_mass(p), 36453.0 + 2 * 2056.0 + 4 * 1517.0);
  const double wheel_load_kN = total_mass(p) * kGravity / 8.0 / 1e3;  // 57.16 kN
  // The seed rounds to 0.1 kN: within half of that.
  EXPECT_NEAR(wheel_load_kN, 57.2, 0.05);
}

// Tests that Table A1's values land in the fields the template reads, SI
// (spot checks of each group; exact, as the file writes them in SI).
TEST(ModelLibraryTest, Crh380bParametersLandInTheRightFields) {
  const TwoAxleBogieParameters p = read_two_axle_bogie_parameters(kCrh380b);
  EXPECT_EQ(p.name, "CRH380B");
  EXPECT_EQ(p.carbody.inertia, Eigen::Vector3d(93.5e3, 1782.0e3, 1632.0e3));
  EXPECT_EQ(p.bogie_frame.inertia, Eigen::Vector3d(1390.0, 2590.0, 3800.0));
  EXPECT_EQ(p.wheelset.inertia, Eigen::Vector3d(693.0, 118.0, 693.0));
  EXPECT_EQ(p.nominal_wheel_radius, 0.46);
  EXPECT_EQ(p.wheelset.cg_height, p.nominal_wheel_radius);
  EXPECT_EQ(p.bogie_half_distance, 9.0);
  EXPECT_EQ(p.wheelset_half_distance, 1.25);
  EXPECT_EQ(p.primary_stiffness, Eigen::Vector3d(919.8e3, 919.8e3, 886.5e3));
  EXPECT_EQ(p.primary_damping, Eigen::Vector3d(0.0, 0.0, 10.0e3));
  EXPECT_EQ(p.primary_half_span, 0.945);
  EXPECT_EQ(p.secondary_stiffness, Eigen::Vector3d(133.0e3, 133.0e3, 203.0e3));
  EXPECT_EQ(p.secondary_damping, Eigen::Vector3d(0.0, 15.0e3, 15.0e3));
  EXPECT_EQ(p.secondary_half_span, 0.945);
  EXPECT_LT(p.secondary_lateral_height, 0.0);  // at the spring
  EXPECT_EQ(p.yaw_damper_damping, 50.0e3);
  EXPECT_EQ(p.yaw_damper_blow_off_velocity, 0.04);
  EXPECT_EQ(p.traction_rod_stiffness, Eigen::Vector3d(11.9e6, 16.8e3, 28.4e3));
  EXPECT_EQ(p.anti_roll_stiffness, 200.0e3);
  EXPECT_EQ(p.lateral_stop_stiffness, 200.0e3);
  EXPECT_EQ(p.lateral_stop_clearance, 0.030);
  // Heights: Htw = 0.5 m and Hcb = 1.75 m read as c.g. heights above the
  // rail, the secondary Hbt = 0.1 m above the frame c.g. plus half an air
  // spring (the file's header).
  EXPECT_EQ(p.bogie_frame.cg_height, 0.5);
  EXPECT_EQ(p.carbody.cg_height, 1.75);
  EXPECT_EQ(p.secondary_height, 0.75);
  // S1002 datum 70 mm outside a 1353 mm back-to-back: 746.5 mm from the centre.
  EXPECT_NEAR(p.half_axle_offset, 0.7465, 1e-12);

  const WheelRailSetup s = read_wheel_rail_setup(kCrh380b);
  EXPECT_EQ(s.gauge, 1.435);
  EXPECT_EQ(s.rail_material.youngs_modulus, 2.06e11);
  EXPECT_EQ(s.rail_material.poisson_ratio, 0.3);
  EXPECT_EQ(s.settings.creep_model, contact::CreepModel::kShenHedrickElkins);
  EXPECT_EQ(s.settings.normal_damping, 50.0e3);  // Table A2's Cpv
}

// Tests the reference vehicle against DYTSI's values (CooperriderOrthogonalModel, D. Bigoni, DTU) (DYTSI's values).
TEST(ModelLibraryTest, ReferenceVehicleHasTheDytsiValues) {
  const TwoAxleBogieParameters p = read_two_axle_bogie_parameters(kReference);
  EXPECT_EQ(p.name, "reference-vehicle");
  // 54 313.8 kg in the document; 1e-9 kg allows the decimal 2918.9.
  EXPECT_NEAR(total_mass(p), 54313.8, 1e-9);
  EXPECT_EQ(p.wheelset.inertia, Eigen::Vector3d(678.0, 80.0, 678.0));
  EXPECT_EQ(p.nominal_wheel_radius, 0.425);
  // Bogie c.g. 0.0762 m above the axle, car body 1.5584 m above the bogie.
  EXPECT_NEAR(p.bogie_frame.cg_height - p.nominal_wheel_radius, 0.0762, 1e-12);
  EXPECT_NEAR(p.carbody.cg_height - p.bogie_frame.cg_height, 1.5584, 1e-12);
  EXPECT_NEAR(p.secondary_lateral_height - p.bogie_frame.cg_height, 0.6584, 1e-12);
  EXPECT_EQ(p.primary_stiffness, Eigen::Vector3d(3.646e6, 1.823e6, 3.646e6));
  EXPECT_EQ(p.secondary_stiffness, Eigen::Vector3d(0.0, 1.823e5, 3.333e5));
  EXPECT_EQ(p.secondary_damping, Eigen::Vector3d(0.0, 2.92e4, 2.0e4));
  EXPECT_EQ(p.yaw_damper_stiffness, 9.0335e5);
  EXPECT_EQ(p.yaw_damper_damping, 1.66669e5);
  EXPECT_EQ(p.yaw_damper_blow_off_velocity, 0.0);
  EXPECT_EQ(p.yaw_damper_half_span, 1.5);
  // Optional groups absent: none.
  EXPECT_EQ(p.traction_rod_stiffness, Eigen::Vector3d::Zero());
  EXPECT_EQ(p.anti_roll_stiffness, 0.0);
  EXPECT_EQ(p.lateral_stop_stiffness, 0.0);
  // Contact points 0.75 m from the centre (the document's half distance).
  EXPECT_NEAR(p.half_axle_offset, 0.75, 1e-12);
  const WheelRailSetup s = read_wheel_rail_setup(kReference);
  EXPECT_EQ(s.settings.friction, 0.15);
  EXPECT_EQ(s.settings.shear_modulus, 8.27e10);
  EXPECT_EQ(s.settings.normal_damping, 0.0);  // left out: none (DYTSI has none)
  EXPECT_EQ(s.settings.creep_model, contact::CreepModel::kShenHedrickElkins);
}

TEST(ModelLibraryTest, IntegersAreAcceptedWhereFloatsAreExpected) {
  const fs::path dir = test_dir();
  const fs::path file = dir / "ints.toml";
  write_text(file, replaced(replaced(crh380b_text(), "mass_kg = 36453.0", "mass_kg = 36453"),
                            "gauge_mm = 1435.0", "gauge_mm = 1435"));
  EXPECT_EQ(read_two_axle_bogie_parameters(file).carbody.mass, 36453.0);
  EXPECT_EQ(read_wheel_rail_setup(file).gauge, 1.435);
}

TEST(ModelLibraryTest, UnknownKeysAreRefusedNamingTableAndKey) {
  const fs::path dir = test_dir();
  const std::string base = crh380b_text();
  expect_refused(dir, replaced(base, "mass_kg = 36453.0", "mas_kg = 36453.0"), "carbody.mas_kg",
                 "mas_kg", {"unknown key in [carbody]", "mass_kg"});
  expect_refused(dir, replaced(base, "[secondary]", "[secondry]"), "secondry", "[secondry]",
                 {"unknown key in the top level"});
  expect_refused(dir, replaced(base, "gauge_mm = 1435.0", "gauge_mm = 1435.0\ngage_mm = 1435.0"),
                 "contact.gage_mm", "gage_mm", {"unknown key in [contact]"});
}

TEST(ModelLibraryTest, MissingKeysAreRefused) {
  const fs::path dir = test_dir();
  const std::string base = crh380b_text();
  expect_refused(dir, replaced(base, "cg_height_m = 1.75", ""), "carbody.cg_height_m", "",
                 {"missing key in [carbody]", "a number in m > 0"});
  expect_refused(dir, replaced(replaced(base, "[accelerometers]", ""), "height_m = 1.25", ""),
                 "accelerometers", "", {"missing key in the top level: expected a table"});
  expect_refused(dir, replaced(base, "friction_coefficient = 0.3", ""),
                 "contact.friction_coefficient", "", {"missing key in [contact]"});
  expect_refused(dir, replaced(base, "name = \"CRH380B\"", ""), "name", "",
                 {"missing key in the top level"});
  // A blow-off velocity needs the slope after it.
  expect_refused(dir, replaced(base, "damping_after_blow_off_N_s_per_m = 3.333e3", ""),
                 "yaw_damper.damping_after_blow_off_N_s_per_m", "", {"missing key"});
}

TEST(ModelLibraryTest, WrongTypesAndLengthsAreRefused) {
  const fs::path dir = test_dir();
  const std::string base = crh380b_text();
  expect_refused(dir, replaced(base, "mass_kg = 36453.0", "mass_kg = \"36453\""), "carbody.mass_kg",
                 "mass_kg = \"36453\"", {"expected a number in kg, got a string"});
  expect_refused(
      dir,
      replaced(base, "inertia_kg_m2 = [693.0, 118.0, 693.0]", "inertia_kg_m2 = [693.0, 118.0]"),
      "wheelset.inertia_kg_m2", "[693.0, 118.0]", {"3 numbers", "got an array of 2"});
  expect_refused(dir,
                 replaced(base, "stiffness_N_per_m = [919.8e3, 919.8e3, 886.5e3]",
                          "stiffness_N_per_m = [919.8e3, \"stiff\", 886.5e3]"),
                 "primary.stiffness_N_per_m", "\"stiff\"", {"got a string at position 2"});
  expect_refused(dir, replaced(base, "clearance_m = 0.030", "clearance_m = [0.030]"),
                 "lateral_stop.clearance_m", "clearance_m = [", {"got an array"});
  // A scalar where a table belongs (top-level keys come before the first table).
  expect_refused(dir,
                 "accelerometers = 1\n" +
                     replaced(replaced(base, "[accelerometers]", ""), "height_m = 1.25", ""),
                 "accelerometers", "accelerometers = 1", {"expected a table, got an integer"});
  expect_refused(dir, replaced(base, "template = \"two_axle_bogie\"", "template = 2"), "template",
                 "template = 2", {"expected a string, got an integer"});
}

TEST(ModelLibraryTest, OutOfRangeValuesAreRefused) {
  const fs::path dir = test_dir();
  const std::string base = crh380b_text();
  expect_refused(dir, replaced(base, "mass_kg = 2056.0", "mass_kg = -2056.0"),
                 "bogie_frame.mass_kg", "-2056.0", {"expected a value > 0 kg, got -2056 kg"});
  expect_refused(dir, replaced(base, "mass_kg = 1517.0", "mass_kg = 0"), "wheelset.mass_kg",
                 "mass_kg = 0", {"> 0 kg"});
  expect_refused(dir, replaced(base, "[1390.0, 2590.0, 3800.0]", "[1390.0, 0.0, 3800.0]"),
                 "bogie_frame.inertia_kg_m2", "[1390.0, 0.0", {"got 0 kg m^2 at position 2"});
  expect_refused(dir, replaced(base, "rail_inclination_1_in = 0", "rail_inclination_1_in = 3"),
                 "contact.rail_inclination_1_in", "rail_inclination_1_in = 3",
                 {"expected N of 1:N", "got 3"});
  expect_refused(dir, replaced(base, "flange_back_mm = 1353.0", "flange_back_mm = 1500.0"),
                 "contact.flange_back_mm", "flange_back_mm = 1500",
                 {"below the gauge (1435 mm), got 1500 mm"});
  expect_refused(dir, replaced(base, "rail_poisson_ratio = 0.3", "rail_poisson_ratio = 0.7"),
                 "contact.rail_poisson_ratio", "rail_poisson_ratio = 0.7", {"(-1, 0.5]"});
  expect_refused(
      dir, replaced(base, "wheelset_half_distance_m = 1.25", "wheelset_half_distance_m = 9.5"),
      "geometry.wheelset_half_distance_m", "wheelset_half_distance_m = 9.5",
      {"below bogie_half_distance_m = 9 m, got 9.5 m"});
  expect_refused(dir, replaced(base, "front_pivot_m = 11.76", "front_pivot_m = 10.0"),
                 "couplers.front_pivot_m", "front_pivot_m = 10.0", {"beyond the outer axle"});
  expect_refused(dir, replaced(base, "damping_N_s_per_m = 50.0e3", "damping_N_s_per_m = inf"),
                 "yaw_damper.damping_N_s_per_m", "damping_N_s_per_m = inf",
                 {"expected a finite number in N s/m, got inf"});
}

TEST(ModelLibraryTest, TemplatesCreepModelsAndProfilesAreChecked) {
  const fs::path dir = test_dir();
  const std::string base = crh380b_text();
  expect_refused(dir, replaced(base, "\"two_axle_bogie\"", "\"four_axle_bogie\""), "template",
                 "four_axle_bogie",
                 {"known template (two_axle_bogie, three_axle_bogie, three_piece_bogie)",
                  "'four_axle_bogie'"});
  expect_refused(dir, replaced(base, "creep_model = \"she\"", "creep_model = \"shen\""),
                 "contact.creep_model", "\"shen\"", {"kalker, she, polach or fastsim"});
  expect_refused(dir, replaced(base, "MBench_S1002_v3.prw", "missing.prw"), "contact.wheel_profile",
                 "missing.prw", {"missing.prw", "does not exist"});
  // Polach parameters only go with the Polach law.
  expect_refused(dir, base + "\n[contact.polach]\nk_a = 0.5\n", "contact.polach",
                 "[contact.polach]", {"only with creep_model = \"polach\""});
  expect_refused(dir,
                 replaced(base, "creep_model = \"she\"", "creep_model = \"polach\"") +
                     "\n[contact.polach]\nk_a = 0.5\nk_s = 0.9\n",
                 "contact.polach", "", {"k_s"});
}

TEST(ModelLibraryTest, TomlSyntaxErrorsNameFileAndLine) {
  const fs::path dir = test_dir();
  const std::string text = replaced(crh380b_text(), "mass_kg = 2056.0", "mass_kg = = 2056.0");
  const fs::path file = dir / "syntax.toml";
  write_text(file, text);
  expect_input_error(
      [&] { read_wheel_rail_setup(file); },
      {file.string(), fmt::format("row {}", line_of(text, "= = 2056")), "syntax error"});
  expect_input_error([&] { read_two_axle_bogie_parameters(dir / "absent.toml"); },
                     {(dir / "absent.toml").string(), "no such file (expected a vehicle file)"});
}

TEST(ModelLibraryTest, OptionalGroupsAndGridOverride) {
  const fs::path dir = test_dir();
  std::string text = crh380b_text();
  for (const std::string_view group : {"[traction_rod]", "[anti_roll_bar]", "[lateral_stop]"}) {
    text = replaced(text, group, std::string(group).insert(1, "unused_"));
  }
  // Renamed groups are unknown keys: dropping the groups needs their keys gone too.
  const fs::path file = dir / "bare.toml";
  std::string bare;
  bool skip = false;
  for (std::size_t begin = 0; begin < text.size();) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    const std::string line = text.substr(begin, end - begin);
    if (!line.empty() && line[0] == '[') skip = line.rfind("[unused_", 0) == 0;
    if (!skip) bare += line + "\n";
    begin = end + 1;
  }
  bare += "\n[contact.grid]\nlateral_step_mm = 0.5\nroll_min_mrad = -6\nroll_max_mrad = 6\n";
  write_text(file, bare);
  const TwoAxleBogieParameters p = read_two_axle_bogie_parameters(file);
  EXPECT_EQ(p.traction_rod_stiffness, Eigen::Vector3d::Zero());
  EXPECT_EQ(p.anti_roll_stiffness, 0.0);
  EXPECT_EQ(p.lateral_stop_stiffness, 0.0);
  EXPECT_EQ(p.validate(), "");
  const WheelRailSetup s = read_wheel_rail_setup(file);
  EXPECT_EQ(s.grid.lateral_step, 0.5e-3);
  EXPECT_DOUBLE_EQ(s.grid.roll_min, -6e-3);  // -6 mrad x 1e-3: within rounding
  EXPECT_DOUBLE_EQ(s.grid.roll_max, 6e-3);
  const contact::ContactTableGrid defaults = WheelRailSetup{}.grid;
  EXPECT_EQ(s.grid.lateral_min, defaults.lateral_min);  // not overridden
  EXPECT_EQ(s.grid.roll_step, defaults.roll_step);

  expect_refused(dir, crh380b_text() + "\n[contact.grid]\nroll_min_mrad = 1\nroll_max_mrad = 1.5\n",
                 "contact.grid.roll_step_mrad", "", {"at least one step"});
}

// A vehicle file may name a single-point table (relative to itself) in place
// of the table from its profiles; a case's override wins over the file.
TEST(ModelLibraryTest, SinglePointTableFromTheFileOrAnOverride) {
  const fs::path dir = test_dir();
  const fs::path table = fs::path(RAILVAL_CONTACT_TABLES_DIR) / "RSGEO_S1002_UIC60_1in40.dat";
  fs::copy_file(table, dir / "rsgeo.dat");
  std::string text = read_text(kReference);
  for (std::size_t at; (at = text.find("\"../profiles/")) != std::string::npos;) {
    text.replace(at, 13, "\"" + kProfiles + "/");
  }
  text = replaced(text, "[contact]\n", "[contact]\nsingle_point_table = \"rsgeo.dat\"\n");
  const fs::path file = dir / "reference_rsgeo.toml";
  write_text(file, text);
  EXPECT_EQ(read_wheel_rail_setup(file).single_point_table, dir / "rsgeo.dat");
  ContactTableCache cache;
  const VehicleType v = load_vehicle_type(file, cache);
  ASSERT_EQ(cache.size(), 1u);  // no table from the profiles was built
  const contact::ContactTableGrid& g = v.wheelsets[0].left->grid();
  EXPECT_NEAR(g.lateral_min, -0.017, 1e-12);  // the file's rows
  EXPECT_NEAR(g.lateral_step, 1e-5, 1e-12);
  // The same file through an override of the shipped vehicle: the same table.
  VehicleOverrides overrides;
  overrides.single_point_table = dir / "rsgeo.dat";
  overrides.shear_modulus = 1.438e11;
  const VehicleType w = load_vehicle_type(kReference, cache, overrides);
  EXPECT_EQ(w.wheelsets[0].left.get(), v.wheelsets[0].left.get());
  EXPECT_EQ(w.contact.shear_modulus, 1.438e11);
  EXPECT_EQ(cache.size(), 1u);

  expect_refused(dir, replaced(text, "\"rsgeo.dat\"", "\"absent.dat\""),
                 "contact.single_point_table", "absent.dat", {"'absent.dat'"});
  write_text(dir / "broken.dat", "#\n\"y\"\n0 1 2\n");
  write_text(file, replaced(text, "\"rsgeo.dat\"", "\"broken.dat\""));
  expect_input_error([&] { load_vehicle_type(file, cache); },
                     {(dir / "broken.dat").string(), "row 3", "expected 13 columns"});
}

// A variant file (`based_on`) is its base's tables with its own laid over
// them: the shipped empty wagon differs from the loaded one in [carbody]
// only; an error in a key the variant took from its base names the base.
TEST(ModelLibraryTest, VariantFilesLayTheirTablesOverTheirBase) {
  const ThreePieceBogieParameters loaded =
      read_three_piece_bogie_parameters(kVehicles / "c70_loaded.toml");
  const ThreePieceBogieParameters empty =
      read_three_piece_bogie_parameters(kVehicles / "c70_empty.toml");
  EXPECT_EQ(loaded.carbody.mass, 86000.0);
  EXPECT_EQ(empty.carbody.mass, 16000.0);
  EXPECT_EQ(empty.carbody.cg_height, 1.35);
  EXPECT_EQ(empty.bolster.mass, loaded.bolster.mass);
  EXPECT_EQ(empty.nest_stiffness, loaded.nest_stiffness);
  EXPECT_EQ(empty.wedge_angle, loaded.wedge_angle);
  EXPECT_EQ(empty.name, "C70-empty");
  // The wrong template's reader refuses it naming the template.
  expect_input_error([] { read_two_axle_bogie_parameters(kVehicles / "c70_empty.toml"); },
                     {"c70_empty.toml", "expected template 'two_axle_bogie'", "three_piece_bogie"});

  const fs::path dir = test_dir();
  std::string base = read_text(kVehicles / "c70_loaded.toml");
  for (std::size_t at; (at = base.find("\"../profiles/")) != std::string::npos;)
    base.replace(at, 13, "\"" + kProfiles + "/");
  write_text(dir / "base.toml", replaced(base, "angle_deg = 45.0", "angle_deg = 95.0"));
  write_text(
      dir / "variant.toml",
      "based_on = \"base.toml\"\nname = \"V\"\ndescription = \"\"\n[carbody]\nmass_kg = 1.0\n");
  expect_input_error([&] { read_three_piece_bogie_parameters(dir / "variant.toml"); },
                     {(dir / "base.toml").string(), "'wedges.angle_deg'", "(0, 90) deg"});
  write_text(dir / "variant.toml", "based_on = \"../missing.toml\"\nname = \"V\"\n");
  expect_input_error([&] { read_three_piece_bogie_parameters(dir / "variant.toml"); },
                     {(dir / "variant.toml").string(), "'based_on'", "does not exist"});

  // A variant in another folder (a fitted vehicle written next to an
  // identification's results): based_on is relative to the variant, and the
  // profiles its base names resolve against the base's folder.
  fs::create_directories(dir / "fitted");
  const fs::path relative_base = fs::relative(kVehicles / "c70_loaded.toml", dir / "fitted");
  write_text(dir / "fitted" / "c70.toml",
             fmt::format("based_on = \"{}\"\nname = \"C70-fitted\"\n[wedges]\n"
                         "friction_coefficient = 0.36\n",
                         relative_base.generic_string()));
  const VehicleParameters fitted = read_vehicle_parameters(dir / "fitted" / "c70.toml");
  const VehicleParameters shipped = read_vehicle_parameters(kVehicles / "c70_loaded.toml");
  EXPECT_EQ(std::get<ThreePieceBogieParameters>(fitted.model).wedge_friction_coefficient, 0.36);
  EXPECT_EQ(std::get<ThreePieceBogieParameters>(fitted.model).nest_stiffness,
            std::get<ThreePieceBogieParameters>(shipped.model).nest_stiffness);
  EXPECT_EQ(fs::weakly_canonical(fitted.setup.wheel_profile),
            fs::weakly_canonical(shipped.setup.wheel_profile));
}

// The locomotive's three-axle bogies: offsets from the file, decreasing and
// inside the bogie half distance, six wheelsets built.
TEST(ModelLibraryTest, ThreeAxleBogiesTakeTheirAxleOffsets) {
  const fs::path file = kVehicles / "hxd3.toml";
  const TwoAxleBogieParameters p = read_two_axle_bogie_parameters(file);
  EXPECT_EQ(p.axles(), (std::vector<double>{2.125, -0.125, -2.125}));
  EXPECT_EQ(p.validate(), "");
  const fs::path dir = test_dir();
  std::string text = read_text(file);
  for (std::size_t at; (at = text.find("\"../profiles/")) != std::string::npos;)
    text.replace(at, 13, "\"" + kProfiles + "/");
  expect_refused(dir, replaced(text, "[2.125, -0.125, -2.125]", "[2.125, 2.5, -2.125]"),
                 "geometry.axle_offsets_m", "[2.125, 2.5, -2.125]", {"decreasing offsets"});
  expect_refused(dir, replaced(text, "axle_offsets_m", "wheelset_half_distance_m"),
                 "geometry.wheelset_half_distance_m", "wheelset_half_distance_m",
                 {"unknown key", "axle_offsets_m"});
  ContactTableCache cache;
  write_text(dir / "hxd3_coarse.toml",
             text + "\n[contact.grid]\nlateral_step_mm = 2\nroll_step_mrad = 4\n");
  const VehicleType v = load_vehicle_type(dir / "hxd3_coarse.toml", cache);
  ASSERT_EQ(v.wheelsets.size(), 6u);
  EXPECT_EQ(v.template_name, "three_axle_bogie");
  EXPECT_EQ(v.bodies[v.wheelsets[5].body].name, "W6");
  EXPECT_NEAR(v.bodies[v.wheelsets[1].body].position.x(), 5.1 - 0.125, 1e-12);
  EXPECT_NEAR(v.total_mass(), 150000.0, 1e-6);
}

// Bad three-piece-bogie files name file, line and key like the others.
TEST(ModelLibraryTest, ThreePieceBogieFilesAreChecked) {
  const fs::path dir = test_dir();
  std::string base = read_text(kVehicles / "c70_loaded.toml");
  for (std::size_t at; (at = base.find("\"../profiles/")) != std::string::npos;)
    base.replace(at, 13, "\"" + kProfiles + "/");
  const auto refused = [&](const std::string& text, const std::string& key,
                           std::string_view line_fragment, const std::string& what) {
    const fs::path file = dir / "bad_wagon.toml";
    write_text(file, text);
    expect_input_error([&] { read_three_piece_bogie_parameters(file); },
                       {file.string(), "'" + key + "'",
                        fmt::format("row {},", line_of(text, line_fragment)), what});
  };
  refused(replaced(base, "friction_coefficient = 0.30", "friction_coefficient = -0.30"),
          "wedges.friction_coefficient", "friction_coefficient = -0.30", "expected a value >= 0");
  refused(replaced(base, "stiffness_N_per_m = [0.6e6, 0.6e6, 1.5e6]",
                   "stiffness_N_per_m = [0.6e6, 1.5e6]"),
          "spring_nest.stiffness_N_per_m", "[0.6e6, 1.5e6]", "3 numbers");
  refused(replaced(base, "[side_bearers]", "[side_bearer]"), "side_bearer", "[side_bearer]",
          "unknown key");
  refused(replaced(base, "front_pivot_m = 6.248", "front_pivot_m = 5.0"), "couplers.front_pivot_m",
          "front_pivot_m = 5.0", "beyond the outer axle");
  refused(replaced(base, "presliding_displacement_m = 1.0e-4", "presliding_displacement_m = 0.0"),
          "wedges.presliding_displacement_m", "presliding_displacement_m = 0.0",
          "expected a value > 0");
  // One friction law: both keys, or neither, refused.
  refused(replaced(base, "stick_damping_time_s = 5.0e-4",
                   "stick_damping_time_s = 5.0e-4\nregularisation_velocity_m_per_s = 0.002"),
          "wedges.regularisation_velocity_m_per_s", "regularisation_velocity_m_per_s = 0.002",
          "expected one friction law");
  refused(replaced(replaced(base, "presliding_displacement_m = 1.0e-4", ""),
                   "stick_damping_time_s = 5.0e-4", ""),
          "wedges.presliding_displacement_m", "[wedges]", "expected one friction law");
  refused(replaced(base, "stick_damping_time_s = 5.0e-4", "stick_damping_time_s = -1.0"),
          "wedges.stick_damping_time_s", "stick_damping_time_s = -1.0", "expected a value >= 0");
  refused(replaced(base, "second_stage_spring_stiffness_N_per_m = 0.857e6",
                   "second_stage_spring_stiffness_N_per_m = -0.857e6"),
          "wedges.second_stage_spring_stiffness_N_per_m", "= -0.857e6", "expected a value >= 0");
  // Wedge springs with inner coils need the nest's second stage (its
  // engagement is theirs).
  ThreePieceBogieParameters p = read_three_piece_bogie_parameters(kVehicles / "c70_loaded.toml");
  EXPECT_EQ(p.validate(), "");
  p.nest_second_stage_stiffness.setZero();
  EXPECT_NE(p.validate().find("spring nest second stage"), std::string::npos) << p.validate();
}

TEST(ModelLibraryTest, ListsTheShippedLibrarySortedByName) {
  const std::vector<LibraryEntry> entries = list_library(kVehicles);
  ASSERT_EQ(entries.size(), 6u);
  EXPECT_EQ(entries[0].name, "C70-empty");
  EXPECT_EQ(entries[1].name, "C70-loaded");
  EXPECT_EQ(entries[2].name, "CRH380B");
  EXPECT_EQ(entries[2].file, kCrh380b);
  EXPECT_EQ(entries[3].name, "HXD3");
  EXPECT_EQ(entries[4].name, "reference-vehicle");
  EXPECT_EQ(entries[4].file, kReference);
  EXPECT_EQ(entries[5].name, "reference-vehicle-dytsi-table");  // its variant on DYTSI's table
  for (const auto& e : entries) {
    const char* expected = e.name.rfind("C70", 0) == 0 ? "three_piece_bogie"
                           : e.name == "HXD3"          ? "three_axle_bogie"
                                                       : "two_axle_bogie";
    EXPECT_EQ(e.template_name, expected);
    EXPECT_FALSE(e.description.empty());
  }
  EXPECT_EQ(find_in_library(kVehicles, "reference-vehicle"), kReference);
  // Names are case-sensitive; the error lists what there is.
  expect_input_error([] { find_in_library(kVehicles, "crh380b"); },
                     {kVehicles.string(), "C70-empty, C70-loaded, CRH380B, HXD3, reference-vehicle",
                      "got 'crh380b'"});
}

TEST(ModelLibraryTest, ListingRefusesIncompleteFilesDuplicatesAndMissingFolders) {
  const fs::path dir = test_dir();
  expect_input_error([&] { list_library(dir / "none"); }, {(dir / "none").string(), "folder"});
  write_text(dir / "notes.txt", "not a vehicle");  // not *.toml: ignored
  write_text(dir / "a.toml", "template = \"two_axle_bogie\"\nname = \"A\"\n");
  expect_input_error([&] { list_library(dir); },
                     {(dir / "a.toml").string(), "'description'", "missing key"});
  write_text(dir / "a.toml", "template = \"two_axle_bogie\"\nname = \"A\"\ndescription = \"\"\n");
  write_text(dir / "b.toml", "template = \"two_axle_bogie\"\nname = \"A\"\ndescription = \"\"\n");
  expect_input_error([&] { list_library(dir); },
                     {(dir / "b.toml").string(), "unique", (dir / "a.toml").string()});
  fs::remove(dir / "b.toml");
  ASSERT_EQ(list_library(dir).size(), 1u);
  expect_input_error([&] { find_in_library(dir, "B"); }, {"(A)", "got 'B'"});
}

// A coarse grid keeps the table builds short; the cache logic is independent
// of the resolution.
contact::ContactTableGrid coarse_grid() {
  contact::ContactTableGrid grid;
  grid.lateral_step = 2e-3;
  grid.roll_step = 4e-3;
  return grid;
}

TEST(ModelLibraryTest, CacheBuildsOneTablePerDistinctSetup) {
  WheelRailSetup setup = read_wheel_rail_setup(kCrh380b);
  setup.grid = coarse_grid();
  const contact::Profile wheel = contact::read_profile(setup.wheel_profile.string());
  const contact::Profile rail = contact::read_profile(setup.rail_profile.string());
  ContactTableCache cache;
  const auto first = cache.get(setup, wheel, rail, 0.46);
  const auto again = cache.get(setup, wheel, rail, 0.46);
  EXPECT_EQ(first.get(), again.get());
  EXPECT_EQ(cache.size(), 1u);
  // Each input of the table makes a new one.
  EXPECT_NE(cache.get(setup, wheel, rail, 0.45).get(), first.get());
  WheelRailSetup wider = setup;
  wider.gauge = 1.440;
  EXPECT_NE(cache.get(wider, wheel, rail, 0.46).get(), first.get());
  WheelRailSetup softer = setup;
  softer.rail_material.youngs_modulus = 2.0e11;
  EXPECT_NE(cache.get(softer, wheel, rail, 0.46).get(), first.get());
  EXPECT_EQ(cache.size(), 4u);
  // Creep settings do not enter the table.
  WheelRailSetup wet = setup;
  wet.settings.friction = 0.1;
  EXPECT_EQ(cache.get(wet, wheel, rail, 0.46).get(), first.get());
  EXPECT_EQ(cache.size(), 4u);
}

TEST(ModelLibraryTest, LoadingTwiceSharesOneTable) {
  const fs::path dir = test_dir();
  const fs::path file = dir / "crh380b_coarse.toml";
  write_text(file, crh380b_text() + "\n[contact.grid]\nlateral_step_mm = 2\nroll_step_mrad = 4\n");
  ContactTableCache cache;
  const VehicleType a = load_vehicle_type(file, cache);
  const VehicleType b = load_vehicle_type(file, cache);
  EXPECT_EQ(cache.size(), 1u);
  EXPECT_EQ(a.name, "CRH380B");
  EXPECT_EQ(a.template_name, "two_axle_bogie");
  EXPECT_EQ(a.source, file.string());
  EXPECT_EQ(a.validate(), "");
  EXPECT_EQ(a.total_mass(), 46633.0);
  ASSERT_EQ(a.wheelsets.size(), 4u);
  for (const auto& w : a.wheelsets) {
    EXPECT_EQ(w.left.get(), a.wheelsets[0].left.get());
    EXPECT_EQ(w.right.get(), w.left.get());  // one wheel and one rail profile: one table
    EXPECT_NEAR(w.half_axle_offset, 0.7465, 1e-12);
  }
  EXPECT_EQ(b.wheelsets[0].left.get(), a.wheelsets[0].left.get());
  EXPECT_EQ(a.contact.friction, 0.3);
  EXPECT_EQ(a.contact.shear_modulus, 7.92e10);
}

}  // namespace
}  // namespace railval::simulation::vehicle
