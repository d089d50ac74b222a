// Tests reading simulation cases: the shipped examples, defaults, the FRA
// cover length, and bad files naming file, line and key.
#include "railval/simulation/case/simulation_case.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "railval/acquisition/input_error.hpp"

namespace railval::simulation {
namespace {

namespace fs = std::filesystem;

fs::path write_case(const std::string& name, const std::string& text) {
  const fs::path path = fs::path(::testing::TempDir()) / name;
  std::ofstream(path) << text;
  return path;
}

std::string refusal(const fs::path& file) {
  try {
    read_simulation_case(file, RAILVAL_VEHICLES_DIR);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(SimulationCaseTest, ReadsTheShippedCurveCase) {
  const SimulationCase c =
      read_simulation_case(RAILVAL_CASES_DIR "/crh380b_r600_deficiency.toml", RAILVAL_VEHICLES_DIR);
  EXPECT_EQ(c.vehicle, "CRH380B");
  EXPECT_EQ(c.vehicle_file.filename(), "crh380b.toml");
  ASSERT_EQ(c.segments.size(), 5u);
  EXPECT_EQ(c.segments[2].kind, track::Segment::Kind::kCurve);
  EXPECT_EQ(c.segments[2].radius_m, 600.0);
  EXPECT_NEAR(c.segments[2].cant_m, 0.100, 1e-15);             // mm in the file
  EXPECT_NEAR(c.speed.speed_at(0.0), 100.8 / 3.6, 1e-12);  // km/h in the file
  EXPECT_EQ(c.irregularities, SimulationCase::Irregularities::kNone);
  EXPECT_EQ(c.run.integrator, vehicle::Integrator::kZhai);
}

TEST(SimulationCaseTest, ContactOverridesOfTheDytsiCase) {
  const SimulationCase c = read_simulation_case(
      RAILVAL_CASES_DIR "/reference_rsgeo_class6_straight.toml", RAILVAL_VEHICLES_DIR);
  EXPECT_EQ(c.vehicle, "reference-vehicle");
  // Resolved against the case's folder.
  EXPECT_EQ(fs::weakly_canonical(c.vehicle_overrides.single_point_table),
            fs::weakly_canonical(RAILVAL_CONTACT_TABLES_DIR "/RSGEO_S1002_UIC60_1in40.dat"));
  EXPECT_FALSE(c.vehicle_overrides.shear_modulus.has_value());
  const SimulationCase plain = read_simulation_case(
      RAILVAL_CASES_DIR "/reference_class5_straight.toml", RAILVAL_VEHICLES_DIR);
  EXPECT_TRUE(plain.vehicle_overrides.single_point_table.empty());
  const SimulationCase g = read_simulation_case(
      write_case("g.toml",
                 "vehicle = \"reference-vehicle\"\n[contact]\nshear_modulus_Pa = "
                 "1.438e11\n[run]\nduration_s = 1.0\n[speed]\nkmh = 80.0\n"),
      RAILVAL_VEHICLES_DIR);
  ASSERT_TRUE(g.vehicle_overrides.shear_modulus.has_value());
  EXPECT_EQ(*g.vehicle_overrides.shear_modulus, 1.438e11);
}

TEST(SimulationCaseTest, TrackSupportIsReadInSi) {
  const SimulationCase c = read_simulation_case(
      write_case(
          "ts.toml",
          "vehicle = \"C70-loaded\"\n[track_support]\nlateral_mass_kg = 200.0\n"
          "lateral_stiffness_N_per_m = 30e6\nlateral_damping_Ns_per_m = 31e3\n"
          "vertical_mass_kg = 250.0\nvertical_stiffness_N_per_m = 81e6\n"
          "vertical_damping_Ns_per_m = 46e3\n[run]\nduration_s = 1.0\n[speed]\nkmh = 80.0\n"),
      RAILVAL_VEHICLES_DIR);
  ASSERT_TRUE(c.vehicle_overrides.track_support.has_value());
  const vehicle::TrackSupport& s = *c.vehicle_overrides.track_support;
  EXPECT_EQ(s.lateral_mass, 200.0);
  EXPECT_EQ(s.lateral_stiffness, 30e6);
  EXPECT_EQ(s.lateral_damping, 31e3);
  EXPECT_EQ(s.vertical_mass, 250.0);
  EXPECT_EQ(s.vertical_stiffness, 81e6);
  EXPECT_EQ(s.vertical_damping, 46e3);
  EXPECT_FALSE(
      read_simulation_case(RAILVAL_CASES_DIR "/c70_loaded_r600_90kmh.toml", RAILVAL_VEHICLES_DIR)
          .vehicle_overrides.track_support.has_value());
}

TEST(SimulationCaseTest, FraCoverIsAPowerOfTwoOfSamplesWhateverTheDuration) {
  const std::string base = R"(vehicle = "CRH380B"
[speed]
kmh = 100.0
[irregularities]
source = "fra"
fra_class = 5
[run]
)";
  const SimulationCase a =
      read_simulation_case(write_case("a.toml", base + "duration_s = 3.0\n"), RAILVAL_VEHICLES_DIR);
  const SimulationCase b = read_simulation_case(write_case("b.toml", base + "duration_s = 30.0\n"),
                                                RAILVAL_VEHICLES_DIR);
  // 2048 m (8192 samples at 0.25 m) covers both, so both see the same track.
  EXPECT_EQ(a.generation.length_m, 2048.0);
  EXPECT_EQ(b.generation.length_m, 2048.0);
  EXPECT_EQ(a.generation.start_m, -30.0);  // behind the rear wheelsets
  const SimulationCase c = read_simulation_case(write_case("c.toml", base + "duration_s = 300.0\n"),
                                                RAILVAL_VEHICLES_DIR);
  EXPECT_EQ(c.generation.length_m, 16384.0);  // 300 s at 27.8 m/s + 60 m, rounded up
}

// A case's vehicle may be a vehicle file beside it (railval identify's
// --fitted-vehicle output): the file is the one read, not a library name.
TEST(SimulationCaseTest, AVehicleFileBesideTheCaseIsTaken) {
  const fs::path dir = fs::path(::testing::TempDir()) / "case_vehicle_file";
  fs::create_directories(dir);
  const fs::path base = fs::path(RAILVAL_VEHICLES_DIR) / "crh380b.toml";
  std::ofstream(dir / "variant.toml")
      << "based_on = \"" << fs::relative(base, dir).generic_string()
      << "\"\nname = \"CRH380B-variant\"\n";
  std::ofstream(dir / "case.toml") << "vehicle = \"variant.toml\"\n[run]\nduration_s = 1.0\n"
                                       "[speed]\nkmh = 80.0\n";
  const SimulationCase c = read_simulation_case(dir / "case.toml", RAILVAL_VEHICLES_DIR);
  EXPECT_EQ(c.vehicle_file, dir / "variant.toml");
  EXPECT_FALSE(c.is_train());
}

TEST(SimulationCaseTest, BadFilesNameFileLineAndKey) {
  const std::string speed = "[speed]\nkmh = 80.0\n";
  auto expect = [&](const std::string& name, const std::string& text,
                    std::initializer_list<const char*> fragments) {
    const std::string message = refusal(write_case(name, text));
    for (const char* f : fragments) EXPECT_NE(message.find(f), std::string::npos) << message;
  };
  expect("v.toml", "vehicle = \"ICE\"\n[run]\nduration_s = 1.0\n" + speed,
         {"v.toml", "'vehicle'", "CRH380B, HXD3, reference-vehicle"});
  // A vehicle file (a fitted variant) is taken relative to the case; a missing one is named.
  expect("f.toml", "vehicle = \"fitted_missing.toml\"\n[run]\nduration_s = 1.0\n" + speed,
         {"f.toml", "'vehicle'", "fitted_missing.toml", "does not exist"});
  expect("k.toml", "vehicle = \"CRH380B\"\n[run]\nduration_s = 1.0\nstep = 1e-4\n" + speed,
         {"k.toml", "row 4", "run.step", "unknown key"});
  expect("s.toml",
         "vehicle = \"CRH380B\"\n[run]\nduration_s = 1.0\n[speed]\nkmh = 80\nprofile = [[0, 80]]\n",
         {"speed.kmh", "either kmh"});
  expect("p.toml",
         "vehicle = \"CRH380B\"\n[run]\nduration_s = 1.0\n[speed]\nprofile = [[0, 80], [0, 90]]\n",
         {"speed.profile", "times increasing"});
  expect("u.toml",
         "vehicle = \"CRH380B\"\n[run]\nduration_s = 1.0\nsubsteps = { CRH380B = 1.5 }\n" + speed,
         {"u.toml", "row 4", "run.substeps.CRH380B", "whole number of Zhai steps"});
  expect("o.toml",
         "vehicle = \"CRH380B\"\n[run]\nduration_s = 1.0\noutput_interval_s = 1.5e-4\n" + speed,
         {"whole number of steps"});
  expect("l.toml",
         "vehicle = \"CRH380B\"\n[run]\nduration_s = 1.0\n" + speed +
             "[line]\nsegments = [{ kind = \"spiral\", length_m = 10.0 }]\n",
         {"line.segments[1].kind", "straight, transition or curve"});
  expect("i.toml",
         "vehicle = \"CRH380B\"\n[run]\nduration_s = 1.0\n" + speed +
             "[irregularities]\nsource = \"fra\"\nfra_class = 7\n",
         {"irregularities.fra_class", "1..6"});
  expect("c.toml",
         "vehicle = \"CRH380B\"\n[contact]\nsingle_point_table = \"none.dat\"\n[run]\nduration_s = "
         "1.0\n" +
             speed,
         {"c.toml", "row 3", "contact.single_point_table", "'none.dat'"});
  expect("g.toml",
         "vehicle = \"CRH380B\"\n[contact]\nshear_modulus_Pa = -1.0\n[run]\nduration_s = 1.0\n" +
             speed,
         {"contact.shear_modulus_Pa"});
  expect("f.toml",
         "vehicle = \"CRH380B\"\n[contact]\nfriction_coefficient = 0.2\n[run]\nduration_s = 1.0\n" +
             speed,
         {"contact.friction_coefficient", "unknown key"});
  expect("t.toml",
         "vehicle = \"C70-loaded\"\n[track_support]\nlateral_mass_kg = 200.0\n"
         "lateral_stiffness_N_per_m = 30e6\nlateral_damping_Ns_per_m = 31e3\nvertical_mass_kg = "
         "250.0\nvertical_stiffness_N_per_m = -81e6\nvertical_damping_Ns_per_m = 46e3\n[run]\n"
         "duration_s = 1.0\n" +
             speed,
         {"t.toml", "track_support.vertical_stiffness_N_per_m"});
  expect("u.toml",
         "vehicle = \"C70-loaded\"\n[track_support]\nlateral_mass_kg = 200.0\n[run]\n"
         "duration_s = 1.0\n" +
             speed,
         {"u.toml", "track_support.lateral_stiffness_N_per_m"});
}

// Tests the train keys: formation, [record], [[external_force]] (kN to N,
// its time window) and [[vehicle_override]] (quoted dotted paths, values in
// the key's unit), and positions beyond the formation refused with the key.
TEST(SimulationCaseTest, ReadsTheTrainKeys) {
  const SimulationCase c = read_simulation_case(write_case("train.toml", R"(
formation = "HXD3 + 3*C70-loaded"
[run]
duration_s = 2.0
initial_slack = "bunched"
[speed]
kmh = 36.0
[record]
vehicles = [3, 0]
[[external_force]]
vehicle = 3
force_kN = -250.0
from_s = 0.5
to_s = 1.5
[[vehicle_override]]
positions = [1, 2]
parameters = { "carbody.mass_kg" = 70000.0, "wedges.friction_coefficient" = 0.12 }
)"),
                                                RAILVAL_VEHICLES_DIR);
  EXPECT_TRUE(c.is_train());
  EXPECT_EQ(c.run.slack, train::InitialSlack::kBunched);
  EXPECT_FALSE(c.record_all);
  EXPECT_EQ(c.run.recorded, (std::vector<std::size_t>{0, 3}));
  ASSERT_EQ(c.run.external_forces.size(), 1u);
  EXPECT_EQ(c.run.external_forces[0].vehicle, 3u);
  EXPECT_EQ(c.run.external_forces[0].force, -250e3);
  EXPECT_EQ(c.run.external_forces[0].from, 0.5);
  EXPECT_EQ(c.run.external_forces[0].to, 1.5);
  ASSERT_EQ(c.position_overrides.size(), 1u);
  EXPECT_EQ(c.position_overrides[0].positions, (std::vector<std::size_t>{1, 2}));
  ASSERT_EQ(c.position_overrides[0].parameters.size(), 2u);
  EXPECT_EQ(c.position_overrides[0].parameters[0].first, "carbody.mass_kg");
  EXPECT_EQ(c.position_overrides[0].parameters[0].second, 70000.0);

  const std::string beyond = refusal(write_case("beyond.toml", R"(
formation = "HXD3 + 3*C70-loaded"
[run]
duration_s = 2.0
[speed]
kmh = 36.0
[[vehicle_override]]
positions = [4]
parameters = { "carbody.mass_kg" = 70000.0 }
)"));
  EXPECT_NE(beyond.find("vehicle_override[1].positions"), std::string::npos) << beyond;
  EXPECT_NE(beyond.find("last vehicle is 3"), std::string::npos) << beyond;
}

// Tests [operation]: traction holds the initial speed unless a set speed is
// given (km/h to m/s), from a start time; service takes a reduction in kPa
// up to full service (140 kPa), emergency none; coast takes no traction or
// braking keys; a one-vehicle case takes no operation.
TEST(SimulationCaseTest, ReadsTheOperation) {
  const std::string head = "formation = \"HXD3 + 3*C70-loaded\"\n[run]\nduration_s = 2.0\n"
                           "[speed]\nkmh = 72.0\n";
  const SimulationCase held = read_simulation_case(
      write_case("held.toml", head + "[operation]\nmode = \"traction\"\n"), RAILVAL_VEHICLES_DIR);
  ASSERT_TRUE(held.run.operation);
  EXPECT_EQ(held.run.operation->mode, train::Operation::Mode::kTraction);
  EXPECT_DOUBLE_EQ(held.run.operation->set_speed, 20.0);
  const SimulationCase set = read_simulation_case(
      write_case("set.toml",
                 head + "[operation]\nmode = \"traction\"\nset_speed_kmh = 90.0\nfrom_s = 5.0\n"),
      RAILVAL_VEHICLES_DIR);
  EXPECT_DOUBLE_EQ(set.run.operation->set_speed, 25.0);
  EXPECT_EQ(set.run.operation->from_time, 5.0);
  const SimulationCase coast = read_simulation_case(
      write_case("coast.toml", head + "[operation]\nmode = \"coast\"\n"), RAILVAL_VEHICLES_DIR);
  EXPECT_EQ(coast.run.operation->mode, train::Operation::Mode::kCoast);

  auto refused = [&](const std::string& name, const std::string& text,
                     std::initializer_list<const char*> fragments) {
    const std::string message = refusal(write_case(name, text));
    for (const char* f : fragments) EXPECT_NE(message.find(f), std::string::npos) << message;
  };
  const SimulationCase service = read_simulation_case(
      write_case("service.toml",
                 head + "[operation]\nmode = \"service\"\nreduction_kPa = 70.0\nfrom_s = 2.0\n"),
      RAILVAL_VEHICLES_DIR);
  EXPECT_EQ(service.run.operation->mode, train::Operation::Mode::kService);
  EXPECT_DOUBLE_EQ(service.run.operation->reduction, 70e3);
  EXPECT_EQ(service.run.operation->from_time, 2.0);
  const SimulationCase emergency = read_simulation_case(
      write_case("emergency.toml", head + "[operation]\nmode = \"emergency\"\n"),
      RAILVAL_VEHICLES_DIR);
  EXPECT_EQ(emergency.run.operation->mode, train::Operation::Mode::kEmergency);
  refused("noreduction.toml", head + "[operation]\nmode = \"service\"\n",
          {"noreduction.toml", "operation.reduction_kPa", "missing key"});
  refused("beyond.toml", head + "[operation]\nmode = \"service\"\nreduction_kPa = 170.0\n",
          {"operation.reduction_kPa", "up to full service, 140 kPa", "got 170 kPa"});
  refused("emred.toml", head + "[operation]\nmode = \"emergency\"\nreduction_kPa = 70.0\n",
          {"operation.reduction_kPa", "for mode = \"service\""});
  refused("mode.toml", head + "[operation]\nmode = \"cruise\"\n",
          {"operation.mode", "coast, traction, service or emergency"});
  refused("coastset.toml", head + "[operation]\nmode = \"coast\"\nset_speed_kmh = 80.0\n",
          {"operation.set_speed_kmh", "mode = \"traction\""});
  refused("one.toml",
          "vehicle = \"C70-loaded\"\n[run]\nduration_s = 1.0\n[speed]\nkmh = 36.0\n"
          "[operation]\nmode = \"coast\"\n",
          {"one.toml", "operation", "for a formation"});
}

// Tests [[operation.event]]: each event's action, time and figure in SI
// units after the mode, a traction event holding the initial speed unless
// given one; refused with the event's key and line: events out of time
// order, an unknown action, a figure for another action, a missing time,
// and release as the mode.
TEST(SimulationCaseTest, ReadsTheOperationEvents) {
  const std::string head = "formation = \"HXD3 + 3*C70-loaded\"\n[run]\nduration_s = 2.0\n"
                           "[speed]\nkmh = 72.0\n[operation]\nmode = \"service\"\n"
                           "reduction_kPa = 50.0\nfrom_s = 1.0\n";
  const SimulationCase c = read_simulation_case(
      write_case("events.toml", head + "[[operation.event]]\nat_s = 20.0\naction = \"release\"\n"
                                       "[[operation.event]]\nat_s = 40.0\naction = \"traction\"\n"
                                       "[[operation.event]]\nat_s = 60.0\naction = \"traction\"\n"
                                       "set_speed_kmh = 54.0\n"
                                       "[[operation.event]]\nat_s = 80.0\naction = \"coast\"\n"
                                       "[[operation.event]]\nat_s = 90.0\naction = \"emergency\"\n"),
      RAILVAL_VEHICLES_DIR);
  ASSERT_TRUE(c.run.operation);
  const std::vector<train::OperationEvent> t = c.run.operation->timeline();
  ASSERT_EQ(t.size(), 6u);
  EXPECT_EQ(t[0].action, train::DriverAction::kService);
  EXPECT_DOUBLE_EQ(t[0].reduction, 50e3);
  EXPECT_EQ(t[1].action, train::DriverAction::kRelease);
  EXPECT_EQ(t[1].time, 20.0);
  EXPECT_EQ(t[2].action, train::DriverAction::kTraction);
  EXPECT_DOUBLE_EQ(t[2].set_speed, 20.0);  // the initial 72 km/h
  EXPECT_DOUBLE_EQ(t[3].set_speed, 15.0);
  EXPECT_EQ(t[4].action, train::DriverAction::kCoast);
  EXPECT_EQ(t[5].action, train::DriverAction::kEmergency);
  EXPECT_TRUE(c.run.operation->braking());
  EXPECT_TRUE(c.run.operation->traction());
  ASSERT_EQ(c.operation_keys.size(), 6u);
  EXPECT_EQ(c.operation_keys[0].key, "operation.reduction_kPa");
  EXPECT_EQ(c.operation_keys[3].key, "operation.event[3].set_speed_kmh");
  EXPECT_EQ(c.operation_keys[3].line, 19);

  auto refused = [&](const std::string& name, const std::string& events,
                     std::initializer_list<const char*> fragments) {
    const std::string message = refusal(write_case(name, head + events));
    for (const char* f : fragments) EXPECT_NE(message.find(f), std::string::npos) << message;
  };
  refused("order.toml",
          "[[operation.event]]\nat_s = 20.0\naction = \"release\"\n"
          "[[operation.event]]\nat_s = 20.0\naction = \"traction\"\n",
          {"order.toml: row 14", "operation.event[2].at_s", "each after the one before (20 s)"});
  refused("before.toml", "[[operation.event]]\nat_s = 0.5\naction = \"release\"\n",
          {"operation.event[1].at_s", "(1 s), got 0.5 s"});
  refused("unknown.toml", "[[operation.event]]\nat_s = 20.0\naction = \"brake\"\n",
          {"operation.event[1].action", "coast, traction, service, emergency or release",
           "got 'brake'"});
  refused("figure.toml",
          "[[operation.event]]\nat_s = 20.0\naction = \"release\"\nreduction_kPa = 30.0\n",
          {"operation.event[1].reduction_kPa", "for action = \"service\""});
  refused("notime.toml", "[[operation.event]]\naction = \"release\"\n",
          {"operation.event[1].at_s", "missing key"});
  refused("deep.toml",
          "[[operation.event]]\nat_s = 20.0\naction = \"service\"\nreduction_kPa = 150.0\n",
          {"operation.event[1].reduction_kPa", "up to full service, 140 kPa"});
  const std::string released = refusal(write_case(
      "modeisrelease.toml", "formation = \"HXD3 + 3*C70-loaded\"\n[run]\nduration_s = 2.0\n"
                            "[speed]\nkmh = 72.0\n[operation]\nmode = \"release\"\n"));
  EXPECT_NE(released.find("operation.mode"), std::string::npos) << released;
  EXPECT_NE(released.find("a release is an [[operation.event]]"), std::string::npos) << released;
}

// Tests that physically meaningless run settings are refused before a run,
// with the range and its key: a step of 1e-300 s (the step count would
// overflow), a duration of 1e12 s, a start 1e308 m along the line, a speed
// of 1e6 km/h (constant, profile, or a train's initial speed).
TEST(SimulationCaseTest, MeaninglessRunSettingsAreRefused) {
  auto message = [](const std::string& name, const std::string& run, const std::string& speed,
                    const std::string& head = "vehicle = \"CRH380B\"\n") {
    return refusal(write_case(name, head + "[run]\n" + run + "[speed]\n" + speed));
  };
  const std::string ok_speed = "kmh = 80.0\n";
  std::string m = message("step.toml", "duration_s = 1.0\nstep_s = 1e-300\n", ok_speed);
  EXPECT_NE(m.find("[1e-7, 0.01] s"), std::string::npos) << m;
  m = message("long.toml", "duration_s = 1e12\n", ok_speed);
  EXPECT_NE(m.find("(0, 1e5] s"), std::string::npos) << m;
  m = message("far.toml", "duration_s = 1.0\nstart_m = 1e308\n", ok_speed);
  EXPECT_NE(m.find("+-1e7 m"), std::string::npos) << m;
  m = message("fast.toml", "duration_s = 1.0\n", "kmh = 1e6\n");
  EXPECT_NE(m.find("speed.kmh"), std::string::npos) << m;
  EXPECT_NE(m.find("[3.6, 600] km/h"), std::string::npos) << m;
  m = message("fast_profile.toml", "duration_s = 1.0\n", "profile = [[0, 80], [10, 1e6]]\n");
  EXPECT_NE(m.find("speed.profile"), std::string::npos) << m;
  m = message("fast_train.toml", "duration_s = 1.0\n", "kmh = 1e6\n",
              "formation = \"2*C70-loaded\"\n");
  EXPECT_NE(m.find("speed.kmh"), std::string::npos) << m;
}

}  // namespace
}  // namespace railval::simulation
