// Tests that no railval command writes over a file it reads: every input
// kind (case, vehicle file and its based_on base, profiles, contact table,
// measured irregularities, load steps, calibration, record, sections,
// profile overrides, contact cases) given as the output under another
// spelling, a symbolic or a hard link is refused with exit 2, a message
// naming the option and the input, and the input left as it was (content
// and modification time).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "cli_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using railval::test::run_railval;
using railval::test::RunResult;

std::string read_all(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A file's content and modification time, to show it was not replaced.
struct Snapshot {
  explicit Snapshot(const fs::path& file)
      : file(file), text(read_all(file)), mtime(fs::last_write_time(file)) {}
  void expect_unchanged() const {
    EXPECT_EQ(read_all(file), text) << file;
    EXPECT_EQ(fs::last_write_time(file), mtime) << file;
  }
  fs::path file;
  std::string text;
  fs::file_time_type mtime;
};

// Refused before any output: exit 2, the option and the input named.
void expect_refused(const RunResult& r, const std::string& option, const fs::path& input) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("railval: error: " + option + " "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("expected an output other than the input"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(input.filename().string()), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("written:"), std::string::npos) << r.output;
}

class ProtectedInputsCliTest : public railval::test::ScratchDirTest {
 protected:
  ProtectedInputsCliTest() : ScratchDirTest("protected_inputs_cli_") {}

  // A library of its own: the reference vehicle as base.toml and a variant
  // of it, the profiles and DYTSI's table copied beside it, and a measured
  // track file, so every file a run reads lies in the test folder.
  void make_library() {
    const fs::path data = fs::path(RAILVAL_PROFILES_DIR).parent_path();
    for (const char* sub : {"vehicles", "profiles", "contact"}) fs::create_directories(dir_ / sub);
    fs::copy_file(data / "vehicles" / "reference_dytsi.toml", dir_ / "vehicles" / "base.toml");
    write("vehicles/variant.toml",
          "based_on = \"base.toml\"\nname = \"variant-vehicle\"\n[carbody]\nmass_kg = 44000.0\n");
    for (const char* p : {"MBench_S1002_v3.prw", "MBench_UIC60_v3.prr"})
      fs::copy_file(data / "profiles" / p, dir_ / "profiles" / p);
    fs::copy_file(data / "contact" / "RSGEO_S1002_UIC60_1in40.dat", dir_ / "contact" / "rsgeo.dat");
    std::string track = "distance_m,vert_left_mm,vert_right_mm,lat_left_mm,lat_right_mm\n";
    for (int i = 0; i <= 400; ++i) track += fmt::format("{},0.1,0,0,0.1\n", i * 0.5);
    write("track.csv", track);
  }

  fs::path write_case(const std::string& name, const std::string& contact) const {
    return write(name, fmt::format(R"(vehicle = "variant-vehicle"
{}
[run]
duration_s = 0.05
step_s = 1e-4
start_m = 20.0
[speed]
kmh = 80.0
[irregularities]
source = "measured"
file = "track.csv"
)",
                                   contact));
  }

  // A hard link named `name` (with a record's extension, as simulate asks
  // for) to `input`: the same file under another name.
  fs::path hard_link(const fs::path& input, const std::string& name) const {
    const fs::path link = dir_ / name;
    fs::create_hard_link(input, link);
    return link;
  }
};

TEST_F(ProtectedInputsCliTest, SimulateRefusesEveryFileOfTheCaseAsItsOutput) {
  make_library();
  const fs::path on_profiles = write_case("case.toml", "");
  const fs::path on_table =
      write_case("case_rsgeo.toml", "[contact]\nsingle_point_table = \"contact/rsgeo.dat\"");
  const fs::path library = dir_ / "vehicles";
  struct Input {
    fs::path case_file;
    fs::path input;
  };
  const std::vector<Input> inputs = {
      {on_profiles, on_profiles},
      {on_profiles, library / "variant.toml"},
      {on_profiles, library / "base.toml"},  // based_on
      {on_profiles, dir_ / "profiles" / "MBench_S1002_v3.prw"},
      {on_profiles, dir_ / "profiles" / "MBench_UIC60_v3.prr"},
      {on_profiles, dir_ / "track.csv"},
      {on_table, dir_ / "contact" / "rsgeo.dat"},
  };
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    SCOPED_TRACE(inputs[k].input.string());
    const Snapshot before(inputs[k].input);
    // The track file is a .csv already: then another spelling of its path.
    const fs::path output = inputs[k].input.extension() == ".csv"
                                ? dir_ / "profiles" / ".." / "track.csv"
                                : hard_link(inputs[k].input, fmt::format("link{}.csv", k));
    const RunResult r =
        run_railval(fmt::format("simulate '{}' --library '{}' -o '{}'",
                                inputs[k].case_file.string(), library.string(), output.string()));
    expect_refused(r, "-o", inputs[k].input);
    before.expect_unchanged();
  }
}

TEST_F(ProtectedInputsCliTest, CriticalSpeedRefusesTheVariantsBaseAndItsProfiles) {
  make_library();
  const fs::path variant = dir_ / "vehicles" / "variant.toml";
  for (const fs::path& input :
       {dir_ / "vehicles" / "base.toml", variant, dir_ / "profiles" / "MBench_UIC60_v3.prr"}) {
    SCOPED_TRACE(input.string());
    const Snapshot before(input);
    const fs::path other_spelling = dir_ / "contact" / ".." / input.lexically_relative(dir_);
    const RunResult r = run_railval(fmt::format("critical-speed '{}' --method linear -o '{}'",
                                                variant.string(), other_spelling.string()));
    expect_refused(r, "-o", input);
    before.expect_unchanged();
  }
}

TEST_F(ProtectedInputsCliTest, CalibrateConvertAndAssessRefuseTheirInputsUnderLinks) {
  const fs::path sample(RAILVAL_SAMPLE_DIR);
  const fs::path steps = dir_ / "steps.csv";
  fs::copy_file(sample / "calibration_steps.csv", steps);
  fs::create_symlink(steps, dir_ / "steps_link.csv");
  const Snapshot steps_before(steps);
  RunResult r = run_railval(
      fmt::format("calibrate '{}' -o '{}'", steps.string(), (dir_ / "steps_link.csv").string()));
  expect_refused(r, "-o", steps);
  steps_before.expect_unchanged();

  const fs::path cal = dir_ / "cal.toml";
  r = run_railval(fmt::format("calibrate '{}' -o '{}'", steps.string(), cal.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path record = dir_ / "record.csv";
  fs::copy_file(sample / "field_record.csv", record);
  for (const fs::path& input : {cal, record}) {
    SCOPED_TRACE(input.string());
    const Snapshot before(input);
    const fs::path link = hard_link(input, "link_" + input.filename().string());
    r = run_railval(fmt::format("convert '{}' --calibration '{}' -o '{}'", record.string(),
                                cal.string(), link.string()));
    expect_refused(r, "-o", input);
    before.expect_unchanged();
  }

  const fs::path forces = dir_ / "forces.csv";
  fs::copy_file(sample / "truth_forces.csv", forces);
  const fs::path sections = dir_ / "sections.csv";
  fs::copy_file(sample / "sections.csv", sections);
  const fs::path overrides = write("profile.toml", "name = \"mine\"\n");
  fs::create_symlink(overrides, dir_ / "profile_link.csv");
  fs::create_hard_link(sections, dir_ / "sections_link.csv");
  struct Case {
    std::string option;
    fs::path output;
    fs::path input;
  };
  for (const Case& c : {Case{"-o", dir_ / "profile_link.csv", overrides},
                        Case{"--by-vehicle", dir_ / "sections_link.csv", sections},
                        Case{"-o", dir_ / "contact" / ".." / "forces.csv", forces}}) {
    SCOPED_TRACE(c.output.string());
    const Snapshot before(c.input);
    const std::string by_vehicle =
        c.option == "--by-vehicle" ? fmt::format("--by-vehicle '{}'", c.output.string()) : "";
    const fs::path output = c.option == "-o" ? c.output : dir_ / "indices.csv";
    r = run_railval(fmt::format(
        "assess '{}' --static-axle-load-kN 63.2 --sections '{}' --profile-file '{}' -o '{}' {}",
        forces.string(), sections.string(), overrides.string(), output.string(), by_vehicle));
    expect_refused(r, c.option, c.input);
    before.expect_unchanged();
  }
}

TEST_F(ProtectedInputsCliTest, ContactCommandsRefuseTheirInputsUnderLinks) {
  const fs::path cases =
      write("cases.csv",
            "a_mm,b_mm,N_kN,G_GPa,nu,mu,xi_x,xi_y,phi_per_m\n6,4,60,82,0.28,0.3,0.001,0,0\n");
  fs::create_symlink(cases, dir_ / "cases_link.csv");
  const Snapshot cases_before(cases);
  RunResult r = run_railval(fmt::format("contact creep '{}' --model kalker -o '{}'", cases.string(),
                                        (dir_ / "cases_link.csv").string()));
  expect_refused(r, "-o", cases);
  cases_before.expect_unchanged();

  const fs::path wheel = dir_ / "RUIC519A.dat";
  fs::copy_file(fs::path(RAILVAL_PROFILES_DIR) / "RUIC519A.dat", wheel);
  const fs::path rail = fs::path(RAILVAL_PROFILES_DIR) / "SUIC519A.dat";
  const Snapshot wheel_before(wheel);
  fs::create_hard_link(wheel, dir_ / "dr.csv");
  const std::string profiles = fmt::format(
      "--wheel-left '{0}' --wheel-right '{0}' --rail-left '{1}' --rail-right '{1}' "
      "--rail-inclination 0",
      wheel.string(), rail.string());
  r = run_railval(fmt::format("contact delta-r {} -o '{}'", profiles, (dir_ / "dr.csv").string()));
  expect_refused(r, "-o", wheel);
  r = run_railval(fmt::format("contact conicity {} --amplitudes 1:1:3 -o '{}'", profiles,
                              (dir_ / "dr.csv").string()));
  expect_refused(r, "-o", wheel);
  wheel_before.expect_unchanged();
}

}  // namespace
