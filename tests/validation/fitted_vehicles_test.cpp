// The identification's fitted vehicles (fitted_vehicles.hpp): the loader's
// vehicle against the file-read vehicle with the same change given as a case
// override, the loader reading no file, tied parameters, the refusals of bad
// [[parameter]] tables, and the fitted variant file read back.

#include "railval/validation/fitted_vehicles.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/input_files.hpp"

namespace railval::validation {
namespace {

namespace fs = std::filesystem;
namespace sv = simulation::vehicle;

const fs::path kSource = RAILVAL_SOURCE_DIR;
const fs::path kLibrary = kSource / "datasets" / "vehicles";
const fs::path kLoaded = kLibrary / "c70_loaded.toml";
const fs::path kEmpty = kLibrary / "c70_empty.toml";
const fs::path kCrh = kLibrary / "crh380b.toml";
const fs::path kSetup = "ident_setup.toml";  // named in messages only

fs::path scratch(const std::string& name) {
  const char* base = std::getenv("RAILVAL_TEST_TMP");
  const fs::path dir = fs::path(base ? base : "/tmp") / ("fitted_vehicles_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// One cache for the suite, profiles kept: the S1002/UIC60 table (the same
// for every vehicle here) takes seconds to build and is built once.
sv::ContactTableCache& shared_cache() {
  static sv::ContactTableCache cache = [] {
    sv::ContactTableCache c;
    c.set_keep_profiles(true);
    return c;
  }();
  return cache;
}

FittedParameterSpec spec(std::string path, std::vector<std::string> vehicles, double lower,
                         double upper, std::int64_t line = 7) {
  FittedParameterSpec s;
  s.path = std::move(path);
  s.vehicles = std::move(vehicles);
  s.lower = lower;
  s.upper = upper;
  s.line = line;
  return s;
}

// Every number build_vehicle_type derives from the parameters (masses, rest
// positions, element stiffnesses, preloads and friction normal forces),
// compared bit for bit: the loader and load_vehicle_type must run the same
// arithmetic on the same values, so any difference is a different input.
void expect_identical(const sv::VehicleType& a, const sv::VehicleType& b) {
  EXPECT_EQ(a.total_mass(), b.total_mass());
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (std::size_t i = 0; i < a.bodies.size(); ++i) {
    EXPECT_EQ(a.bodies[i].mass, b.bodies[i].mass) << a.bodies[i].name;
    EXPECT_EQ(a.bodies[i].position, b.bodies[i].position) << a.bodies[i].name;
    EXPECT_EQ(a.bodies[i].inertia, b.bodies[i].inertia) << a.bodies[i].name;
  }
  ASSERT_EQ(a.elements.size(), b.elements.size());
  for (std::size_t i = 0; i < a.elements.size(); ++i) {
    const sv::SuspensionElement& x = a.elements[i];
    const sv::SuspensionElement& y = b.elements[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.preload, y.preload) << x.name;
    EXPECT_EQ(x.stiffness, y.stiffness) << x.name;
    EXPECT_EQ(x.axial_stiffness, y.axial_stiffness) << x.name;
    EXPECT_EQ(x.normal_force, y.normal_force) << x.name;
    EXPECT_EQ(x.normal_stiffness, y.normal_stiffness) << x.name;
    EXPECT_EQ(x.clearance_below, y.clearance_below) << x.name;
    EXPECT_EQ(x.friction_coefficient, y.friction_coefficient) << x.name;
  }
}

// How many elements' rest loads (preload, friction normal force) differ.
int rest_loads_differing(const sv::VehicleType& a, const sv::VehicleType& b) {
  int n = 0;
  for (std::size_t i = 0; i < a.elements.size() && i < b.elements.size(); ++i)
    if (a.elements[i].preload != b.elements[i].preload ||
        a.elements[i].normal_force != b.elements[i].normal_force)
      ++n;
  return n;
}

TEST(FittedVehicles, LoaderEqualsTheFileWithTheSameOverride) {
  // The vertical first-stage nest stiffness: with the loaded wagon on its
  // second stage it moves the split of the static load between the coil
  // stages and the wedge springs' compression, so the preloads and the
  // wedges' normal forces (derived quantities) follow it.
  const std::string path = "spring_nest.stiffness_N_per_m[3]";
  const double value = 1.8e6;  // N/m, library 1.5e6
  const FittedVehicles fitted({spec(path, {"C70-loaded"}, 0.5e6, 3e6)}, {kLoaded}, kSetup);
  sv::ContactTableCache& cache = shared_cache();
  const sv::VehicleType by_loader = fitted.loader({value})(kLoaded, cache, {});
  sv::VehicleOverrides o;
  o.parameters = {{path, value}};
  const sv::VehicleType by_file = sv::load_vehicle_type(kLoaded, cache, o);
  const sv::VehicleType unchanged = sv::load_vehicle_type(kLoaded, cache);
  expect_identical(by_loader, by_file);
  // Reference that the comparison can fail: the library value gives other loads.
  EXPECT_GT(rest_loads_differing(by_loader, unchanged), 0);
}

TEST(FittedVehicles, LoaderEqualsTheFileForAMassAndATiedPair) {
  // The carbody mass of the empty wagon (its own key over c70_loaded's) and
  // the tied wedge friction: total mass and rest loads as the file-read
  // vehicle with both overrides.
  const FittedVehicles fitted(
      {spec("carbody.mass_kg", {"C70-empty"}, 10e3, 30e3),
       spec("wedges.friction_coefficient", {"C70-loaded", "C70-empty"}, 0.1, 0.6)},
      {kLoaded, kEmpty}, kSetup);
  sv::ContactTableCache& cache = shared_cache();
  const std::vector<double> values{17250.5, 0.37};
  for (const fs::path& file : {kEmpty, kLoaded}) {
    sv::VehicleOverrides o;
    if (file == kEmpty) o.parameters.emplace_back("carbody.mass_kg", values[0]);
    o.parameters.emplace_back("wedges.friction_coefficient", values[1]);
    SCOPED_TRACE(file.string());
    expect_identical(fitted.loader(values)(file, cache, {}), sv::load_vehicle_type(file, cache, o));
  }
  const sv::VehicleType empty = fitted.loader(values)(kEmpty, cache, {});
  const sv::VehicleType library_empty = sv::load_vehicle_type(kEmpty, cache);
  // The carbody gains exactly the mass difference (kg; sums of the same
  // doubles in the same order differ by rounding only: 1e-9 relative).
  EXPECT_NEAR(empty.total_mass() - library_empty.total_mass(), 17250.5 - 16000.0,
              1e-9 * empty.total_mass());
  EXPECT_GT(rest_loads_differing(empty, library_empty), 0);
}

TEST(FittedVehicles, LoaderRefusesForeignFilesAndOverridesOfFittedKeys) {
  const FittedVehicles fitted({spec("carbody.mass_kg", {"C70-loaded"}, 50e3, 100e3)}, {kLoaded},
                              kSetup);
  sv::ContactTableCache& cache = shared_cache();
  EXPECT_THROW(fitted.loader({86e3})(kCrh, cache, {}), std::invalid_argument);
  sv::VehicleOverrides o;
  o.parameters = {{"carbody.mass_kg", 9e4}};
  EXPECT_THROW(fitted.loader({86e3})(kLoaded, cache, o), std::invalid_argument);
}

TEST(FittedVehicles, LoaderReadsNoFile) {
  const FittedVehicles fitted(
      {spec("spring_nest.stiffness_N_per_m[3]", {"C70-loaded"}, 0.5e6, 3e6)}, {kLoaded}, kSetup);
  sv::ContactTableCache& base = shared_cache();
  (void)fitted.loader({1.5e6})(kLoaded, base, {});  // profiles read and kept, table built
  sv::ContactTableCache kept = base;
  {
    const acquisition::InputCapture capture;
    (void)fitted.loader({1.6e6})(kLoaded, kept, {});
    (void)fitted.loader({1.7e6})(kLoaded, kept, {});
    EXPECT_TRUE(capture.files().empty()) << capture.files().front();
  }
  // Reference that the capture sees the profile reads: the same cache with
  // keep_profiles off reads the two profile files again.
  sv::ContactTableCache reading = base;
  reading.set_keep_profiles(false);
  const acquisition::InputCapture capture;
  (void)fitted.loader({1.6e6})(kLoaded, reading, {});
  EXPECT_EQ(capture.files().size(), 2u);
}

TEST(FittedVehicles, TiedParameterIsSetInEveryNamedType) {
  const FittedVehicles fitted(
      {spec("wedges.friction_coefficient", {"C70-loaded", "C70-empty"}, 0.1, 0.6)},
      {kLoaded, kEmpty, kCrh}, kSetup);
  ASSERT_EQ(fitted.fit_parameters().size(), 1u);
  EXPECT_EQ(fitted.fit_parameters()[0].name, "wedges.friction_coefficient (C70-loaded, C70-empty)");
  EXPECT_EQ(fitted.fit_parameters()[0].start, 0.30);  // the library value, as the file spells it
  EXPECT_EQ(fitted.fitted_types(), (std::vector<std::string>{"C70-loaded", "C70-empty"}));
  const std::vector<double> x{0.4375};
  EXPECT_EQ(
      sv::get_parameter(fitted.parameters_with("C70-loaded", x), "wedges.friction_coefficient"),
      0.4375);
  EXPECT_EQ(
      sv::get_parameter(fitted.parameters_with("C70-empty", x), "wedges.friction_coefficient"),
      0.4375);
  // The type no parameter names keeps its file's values.
  EXPECT_EQ(sv::get_parameter(fitted.parameters_with("CRH380B", x), "carbody.mass_kg"), 36453.0);
  EXPECT_THROW(fitted.parameters_with("HXD3", x), std::invalid_argument);
}

TEST(FittedVehicles, UntiedPathOfSeveralTypesIsRefusedNamingThem) {
  try {
    FittedVehicles({spec("wedges.friction_coefficient", {}, 0.1, 0.6, 12)}, {kLoaded, kEmpty},
                   kSetup);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ident_setup.toml: row 12, channel 'parameter.vehicles'"), std::string::npos)
        << m;
    EXPECT_NE(m.find("(C70-loaded, C70-empty)"), std::string::npos) << m;
  }
  // A path only one type has needs no `vehicles`: the CRH380B's yaw damper.
  const FittedVehicles one({spec("yaw_damper.damping_N_s_per_m", {}, 1e4, 1e6)}, {kLoaded, kCrh},
                           kSetup);
  EXPECT_EQ(one.vehicles_of(0), std::vector<std::string>{"CRH380B"});
}

// The message of a refused spec (its row is 7), "accepted" when none.
std::string refusal(const FittedParameterSpec& s, const std::vector<fs::path>& files = {kLoaded}) {
  try {
    FittedVehicles({s}, files, kSetup);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

bool has(const std::string& message, const std::string& part) {
  return message.find(part) != std::string::npos;
}

TEST(FittedVehicles, RefusesAnUnknownPathWithTheNearestNames) {
  const std::string m = refusal(spec("carbody.mas_kg", {}, 1e4, 1e5));
  EXPECT_TRUE(has(m, "ident_setup.toml: row 7, channel 'parameter.path'")) << m;
  EXPECT_TRUE(has(m, "unknown parameter 'carbody.mas_kg'")) << m;
  EXPECT_TRUE(has(m, "nearest known: carbody.mass_kg")) << m;
  EXPECT_TRUE(has(m, kLoaded.string())) << m;
}

TEST(FittedVehicles, RefusesANonNumericKey) {
  const std::string m = refusal(spec("contact.wheel_profile", {}, 0, 1));
  EXPECT_TRUE(has(m, "channel 'parameter.path'")) << m;
  EXPECT_TRUE(has(m, "expected a numeric key, got contact.wheel_profile = a string")) << m;
  EXPECT_TRUE(has(m, kLoaded.string())) << m;
}

TEST(FittedVehicles, RefusesAnArrayKeyWithoutItsIndex) {
  const std::string m = refusal(spec("secondary.stiffness_N_per_m", {}, 1e5, 1e7), {kCrh});
  EXPECT_TRUE(has(m, "channel 'parameter.path'")) << m;
  EXPECT_TRUE(has(m, "secondary.stiffness_N_per_m[1] to secondary.stiffness_N_per_m[3]")) << m;
  EXPECT_TRUE(has(m, kCrh.string())) << m;
}

TEST(FittedVehicles, RefusesAnArrayIndexOutOfRangeAsTheRegistryDoes) {
  // The key is numeric: the refusal is of the index (the registry's
  // message), not "expected a numeric key".
  const std::string m = refusal(spec("secondary.stiffness_N_per_m[4]", {}, 1e5, 1e7), {kCrh});
  EXPECT_TRUE(has(m, "channel 'parameter.path'")) << m;
  EXPECT_TRUE(has(m, "expected an index 1 to 3")) << m;
  EXPECT_FALSE(has(m, "expected a numeric key")) << m;
  const std::string scalar = refusal(spec("carbody.mass_kg[1]", {}, 1e4, 1e5));
  EXPECT_TRUE(has(scalar, "channel 'parameter.path'")) << scalar;
  EXPECT_FALSE(has(scalar, "expected a numeric key")) << scalar;
}

TEST(FittedVehicles, RefusesAParameterWhenTheRunsNameNoVehicle) {
  // A setup of [[scalar]] targets alone has no run, so no vehicle file:
  // there is no type to set the parameter in.
  const std::string m = refusal(spec("carbody.mass_kg", {}, 1e4, 1e5), {});
  EXPECT_TRUE(has(m, "ident_setup.toml: row 7, channel 'parameter.vehicles'")) << m;
  EXPECT_TRUE(has(m, "no vehicle")) << m;
}

TEST(FittedVehicles, RefusesBoundsOutsideTheKeysRange) {
  // A friction coefficient is >= 0; a mass is > 0 (0 itself is outside).
  std::string m = refusal(spec("contact.friction_coefficient", {}, -0.1, 0.5));
  EXPECT_TRUE(has(m, "channel 'parameter.lower'")) << m;
  EXPECT_TRUE(has(m, "expected a bound inside the valid range of contact.friction_coefficient"))
      << m;
  EXPECT_TRUE(has(m, "got -0.1")) << m;
  EXPECT_TRUE(has(m, kLoaded.string())) << m;
  m = refusal(spec("carbody.mass_kg", {}, 0, 1e5));
  EXPECT_TRUE(has(m, "channel 'parameter.lower'")) << m;
  EXPECT_TRUE(has(m, "(0, inf) kg, got 0")) << m;
  // The reference: a positive lower bound is accepted.
  EXPECT_EQ(refusal(spec("carbody.mass_kg", {}, 1, 1e5)), "accepted");
}

TEST(FittedVehicles, RefusesAStartOutsideTheBoundsAndEmptyBounds) {
  FittedParameterSpec s = spec("wedges.friction_coefficient", {}, 0.1, 0.6);
  s.start = 0.7;
  std::string m = refusal(s);
  EXPECT_TRUE(has(m, "channel 'parameter.start'")) << m;
  EXPECT_TRUE(has(m, "expected the start 0.7 within [0.1, 0.6]")) << m;
  // Without a start the library value (0.30) is the start: bounds that
  // leave it out are refused at `lower`.
  m = refusal(spec("wedges.friction_coefficient", {}, 0.35, 0.6));
  EXPECT_TRUE(has(m, "channel 'parameter.lower'")) << m;
  EXPECT_TRUE(has(m, "0.3 (the library value) within [0.35, 0.6]")) << m;
  m = refusal(spec("wedges.friction_coefficient", {}, 0.5, 0.5));
  EXPECT_TRUE(has(m, "channel 'parameter.upper'")) << m;
  EXPECT_TRUE(has(m, "expected upper > lower (0.5), got 0.5")) << m;
}

TEST(FittedVehicles, RefusesAVehicleNotInTheRuns) {
  const std::string m = refusal(spec("carbody.mass_kg", {"HXD3"}, 1e4, 1e5));
  EXPECT_TRUE(has(m, "channel 'parameter.vehicles'")) << m;
  EXPECT_TRUE(has(m, "expected a vehicle type of the runs (C70-loaded), got 'HXD3'")) << m;
}

TEST(FittedVehicles, FittedVehicleFileReadsBackTheEstimates) {
  const FittedVehicles fitted(
      {spec("spring_nest.stiffness_N_per_m[3]", {"C70-loaded"}, 0.5e6, 3e6),
       spec("wedges.friction_coefficient", {"C70-loaded", "C70-empty"}, 0.1, 0.6),
       spec("carbody.mass_kg", {"C70-empty"}, 10e3, 30e3)},
      {kLoaded, kEmpty}, kSetup);
  // Estimates whose shortest decimal forms are long (and one integral, which
  // the file then spells as a TOML integer).
  FitSummary summary;
  const std::vector<double> estimates{1.6e6, 0.1 + 0.2, 16000.0 / 3.0};
  for (std::size_t k = 0; k < estimates.size(); ++k) {
    ParameterEstimate e;
    e.name = fitted.fit_parameters()[k].name;
    e.start = fitted.fit_parameters()[k].start;
    e.estimate = estimates[k];
    e.standard_error = 0.01 * estimates[k];
    e.lower = fitted.fit_parameters()[k].lower;
    e.upper = fitted.fit_parameters()[k].upper;
    summary.parameters.push_back(e);
  }
  const fs::path dir = scratch("roundtrip");
  const fs::path loaded_out = dir / "c70_loaded_fitted.toml";
  const fs::path empty_out = dir / "c70_empty_fitted.toml";
  std::ofstream(loaded_out) << fitted_vehicle_toml(fitted, "C70-loaded", summary, loaded_out);
  std::ofstream(empty_out) << fitted_vehicle_toml(fitted, "C70-empty", summary, empty_out);

  const sv::VehicleParameters base_loaded = sv::read_vehicle_parameters(kLoaded);
  const sv::VehicleParameters base_empty = sv::read_vehicle_parameters(kEmpty);
  const sv::VehicleParameters loaded = sv::read_vehicle_parameters(loaded_out);
  const sv::VehicleParameters empty = sv::read_vehicle_parameters(empty_out);
  EXPECT_EQ(loaded.name, "C70-loaded-fitted");
  EXPECT_EQ(empty.name, "C70-empty-fitted");
  // The fitted values exactly (shortest round-trip printing).
  EXPECT_EQ(sv::get_parameter(loaded, "spring_nest.stiffness_N_per_m[3]"), estimates[0]);
  EXPECT_EQ(sv::get_parameter(loaded, "wedges.friction_coefficient"), estimates[1]);
  EXPECT_EQ(sv::get_parameter(empty, "wedges.friction_coefficient"), estimates[1]);
  EXPECT_EQ(sv::get_parameter(empty, "carbody.mass_kg"), estimates[2]);
  // The array's other elements, and what each type does not fit, as the base.
  for (const char* p : {"spring_nest.stiffness_N_per_m[1]", "spring_nest.stiffness_N_per_m[2]"}) {
    EXPECT_EQ(sv::get_parameter(loaded, p), sv::get_parameter(base_loaded, p)) << p;
    EXPECT_EQ(sv::get_parameter(empty, p), sv::get_parameter(base_empty, p)) << p;
  }
  for (const char* p :
       {"carbody.mass_kg", "carbody.cg_height_m", "centre_plate.friction_coefficient",
        "wedges.angle_deg", "contact.gauge_mm", "contact.friction_coefficient",
        "spring_nest.second_stage_stiffness_N_per_m[3]", "couplers.height_m"})
    EXPECT_EQ(sv::get_parameter(loaded, p), sv::get_parameter(base_loaded, p)) << p;
  for (const char* p : {"carbody.cg_height_m", "spring_nest.stiffness_N_per_m[3]",
                        "resistance.running_N_per_kN[1]", "air_brake.cylinder_pressure_ratio"})
    EXPECT_EQ(sv::get_parameter(empty, p), sv::get_parameter(base_empty, p)) << p;
  // Both files build, their profiles found through the library base.
  sv::ContactTableCache& cache = shared_cache();
  const sv::VehicleType built = sv::load_vehicle_type(empty_out, cache);
  EXPECT_EQ(
      built.total_mass(),
      sv::build_vehicle_type(fitted.parameters_with("C70-empty", estimates), cache).total_mass());
  EXPECT_NO_THROW(sv::load_vehicle_type(loaded_out, cache));
}

TEST(FittedVehicles, FittedVehicleFileWritesTwoElementsOfOneArrayOnce) {
  // Two elements of one array key: the file holds the key once (TOML refuses
  // a key twice) with both estimates and the base's third element.
  const FittedVehicles fitted(
      {spec("spring_nest.stiffness_N_per_m[1]", {"C70-loaded"}, 0.1e6, 2e6),
       spec("spring_nest.stiffness_N_per_m[3]", {"C70-loaded"}, 0.5e6, 3e6)},
      {kLoaded}, kSetup);
  FitSummary summary;
  for (const double x : {0.7123e6, 1.9876e6}) {
    ParameterEstimate e;
    e.estimate = x;
    summary.parameters.push_back(e);
  }
  const fs::path out = scratch("array") / "c70_loaded_fitted.toml";
  std::ofstream(out) << fitted_vehicle_toml(fitted, "C70-loaded", summary, out);
  const sv::VehicleParameters p = sv::read_vehicle_parameters(out);
  EXPECT_EQ(sv::get_parameter(p, "spring_nest.stiffness_N_per_m[1]"), 0.7123e6);
  EXPECT_EQ(
      sv::get_parameter(p, "spring_nest.stiffness_N_per_m[2]"),
      sv::get_parameter(sv::read_vehicle_parameters(kLoaded), "spring_nest.stiffness_N_per_m[2]"));
  EXPECT_EQ(sv::get_parameter(p, "spring_nest.stiffness_N_per_m[3]"), 1.9876e6);
}

}  // namespace
}  // namespace railval::validation
