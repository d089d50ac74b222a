// Tests preparing and running cases: a formation case's record (channels,
// attributes), a single-vehicle case's unprefixed record, and what only the
// built train can refuse, named with the case file.
#include "railval/simulation/case/run_case.hpp"

#include <gtest/gtest.h>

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

vehicle::ContactTableCache& cache() {
  static vehicle::ContactTableCache c;
  return c;
}

PreparedCase prepare(const fs::path& file) {
  return prepare_case(read_simulation_case(file, RAILVAL_VEHICLES_DIR),
                      {RAILVAL_VEHICLES_DIR, RAILVAL_COUPLERS_DIR, 2, {}}, cache());
}

std::string refusal(const std::string& name, const std::string& text) {
  try {
    prepare(write_case(name, text));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "accepted";
}

class KeepRows : public acquisition::RecordWriter {
 public:
  void write(const acquisition::Block& block) override { rows += block.rows(); }
  void commit() override {}
  std::size_t rows = 0;
};

const char* kTrain = R"(formation = "HXD3 + 2*C70-loaded + C70-empty"
[run]
duration_s = 0.05
step_s = 5e-5
output_interval_s = 1e-3
start_m = 100.0
[speed]
kmh = 36.0
)";

bool has_channel(const acquisition::RecordHeader& h, const std::string& name) {
  for (const acquisition::Channel& c : h.channels)
    if (c.name == name) return true;
  return false;
}

// Tests that a formation case records each vehicle's channels with its V<i>.
// prefix, every coupling's, and each vehicle's type, mass and static axle
// load (the weight over its axles) as attributes.
TEST(RunCase, FormationRecordHasPrefixedChannelsAndAttributes) {
  const PreparedCase p = prepare(write_case("train.toml", std::string(kTrain) +
                                                              "[record]\nvehicles = [0, 3]\n"));
  const acquisition::RecordHeader& h = p.header();
  for (const char* name : {"time_s", "distance_m", "speed_kmh", "V0.W1.L.Q_kN", "V3.W4.R.P_kN",
                           "V3.CB1.acc_y", "V3.speed_kmh", "V0.distance_m", "C1.F_kN",
                           "C3.stroke_mm", "C3.yaw_deg"})
    EXPECT_TRUE(has_channel(h, name)) << name;
  EXPECT_FALSE(has_channel(h, "V1.W1.L.Q_kN"));  // not recorded
  EXPECT_FALSE(has_channel(h, "C4.F_kN"));       // three couplings
  EXPECT_EQ(h.attributes.at("V3.vehicle"), "C70-empty");
  EXPECT_EQ(h.attributes.at("C1.coupling"), "13A/No.17 + QKX100/MT-2");  // loco to wagon
  EXPECT_EQ(h.attributes.at("V1.mass_kg"), "93800.0");
  // 23.8 t over 4 axles at g = 9.80665 m/s^2.
  EXPECT_NEAR(std::stod(h.attributes.at("V3.static_axle_load_kN")), 23.8 * 9.80665 / 4, 1e-3);
  KeepRows rows;
  const train::TrainRunSummary s = run_case(p, rows);
  ASSERT_TRUE(s.ok()) << s.brief();
  EXPECT_EQ(rows.rows, 51u);  // t = 0 and every 1 ms to 50 ms
  // What `railval simulate` warns about before a large run: rows x channels x 8 B.
  EXPECT_EQ(train::record_bytes(h, p.options()), 51.0 * static_cast<double>(h.channels.size()) * 8);
}

TEST(RunCase, SingleVehicleRecordKeepsItsChannelNames) {
  const PreparedCase p = prepare(RAILVAL_CASES_DIR "/crh380b_class5_straight.toml");
  EXPECT_TRUE(has_channel(p.header(), "W1.L.Q_kN"));
  EXPECT_TRUE(has_channel(p.header(), "distance_m"));
  EXPECT_FALSE(has_channel(p.header(), "V0.W1.L.Q_kN"));
  EXPECT_EQ(p.header().attributes.at("vehicle"), "CRH380B");
}

TEST(RunCase, RefusesWhatTheTrainCannotHaveNamingTheCase) {
  const std::string beyond =
      refusal("beyond.toml", std::string(kTrain) + "[record]\nvehicles = [2, 4]\n");
  EXPECT_NE(beyond.find("beyond.toml"), std::string::npos) << beyond;
  EXPECT_NE(beyond.find("recorded vehicle 4"), std::string::npos) << beyond;
  const std::string force = refusal(
      "force.toml", std::string(kTrain) + "[[external_force]]\nvehicle = 7\nforce_kN = 10\n");
  EXPECT_NE(force.find("external force on vehicle 7"), std::string::npos) << force;
  const std::string unknown =
      refusal("unknown.toml", "formation = \"HXD3 + C80\"\n[run]\nduration_s = 1\n[speed]\nkmh = 36\n");
  EXPECT_NE(unknown.find("'C80' is not in the library"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("C70-empty"), std::string::npos) << unknown;  // the list
  // A formation case may not give a speed profile (a train runs free).
  const std::string profile = refusal(
      "profile.toml", "formation = \"2*C70-loaded\"\n[run]\nduration_s = 1\n[speed]\nprofile = [[0, 36], [1, 40]]\n");
  EXPECT_NE(profile.find("speed.profile"), std::string::npos) << profile;
  const std::string zero =
      refusal("zero.toml", "formation = \"0*C70-loaded\"\n[run]\nduration_s = 1\n[speed]\nkmh = 36\n");
  EXPECT_NE(zero.find("count >= 1"), std::string::npos) << zero;
  EXPECT_NE(zero.find("zero.toml"), std::string::npos) << zero;
  // Substeps name a vehicle type of the train; a case's are set per position.
  auto with_substeps = [](const char* table) {
    std::string text = kTrain;
    text.replace(text.find("start_m = 100.0\n"), 16, std::string("start_m = 100.0\n") + table);
    return text;
  };
  const std::string substeps =
      refusal("substeps.toml", with_substeps("substeps = { CRH380B = 2 }\n"));
  EXPECT_NE(substeps.find("run.substeps"), std::string::npos) << substeps;
  EXPECT_NE(substeps.find("(HXD3, C70-loaded, C70-empty), got 'CRH380B'"), std::string::npos)
      << substeps;
  const PreparedCase p =
      prepare(write_case("loco.toml", with_substeps("substeps = { HXD3 = 2, C70-empty = 3 }\n")));
  EXPECT_EQ(p.options().substeps, (std::vector<int>{2, 1, 1, 3}));

  // An operation needs every vehicle's resistance and, for traction, a
  // locomotive whose maximum speed the set speed stays within.
  const std::string fast = refusal(
      "fast.toml",
      std::string(kTrain) + "[operation]\nmode = \"traction\"\nset_speed_kmh = 130.0\n");
  EXPECT_NE(fast.find("operation"), std::string::npos) << fast;
  EXPECT_NE(fast.find("set speed in [3.6, 120] km/h (HXD3's maximum), got 130"),
            std::string::npos)
      << fast;
  const std::string no_loco = refusal(
      "noloco.toml", "formation = \"2*C70-loaded\"\n[run]\nduration_s = 1\n[speed]\nkmh = 36\n"
                     "[operation]\nmode = \"traction\"\n");
  EXPECT_NE(no_loco.find("[traction] table"), std::string::npos) << no_loco;
  const std::string no_resistance = refusal(
      "nores.toml", "formation = \"2*CRH380B\"\n[run]\nduration_s = 1\n[speed]\nkmh = 36\n"
                    "[operation]\nmode = \"coast\"\n");
  EXPECT_NE(no_resistance.find("vehicle 0 (CRH380B) has no [resistance] table"), std::string::npos)
      << no_resistance;
}

// Tests the events' checks against the train, each refused with the case
// file, the event's line and key: a set speed above the locomotive's
// maximum, power while the brake is applied, a release with no application.
TEST(RunCase, OperationEventsAreCheckedAgainstTheTrain) {
  const std::string braking =
      std::string(kTrain) + "[operation]\nmode = \"service\"\nreduction_kPa = 50.0\n";
  const std::string fast = refusal(
      "eventfast.toml", braking + "[[operation.event]]\nat_s = 0.01\naction = \"release\"\n"
                                  "[[operation.event]]\nat_s = 0.02\naction = \"traction\"\n"
                                  "set_speed_kmh = 130.0\n");
  EXPECT_NE(fast.find("eventfast.toml: row 18, channel 'operation.event[2].set_speed_kmh'"),
            std::string::npos)
      << fast;
  EXPECT_NE(fast.find("event 2 at 0.02 s: expected a set speed in [3.6, 120] km/h (HXD3's "
                      "maximum), got 130 km/h"),
            std::string::npos)
      << fast;
  const std::string braked = refusal(
      "eventbraked.toml", braking + "[[operation.event]]\nat_s = 0.02\naction = \"traction\"\n");
  EXPECT_NE(braked.find("row 14, channel 'operation.event[1].action'"), std::string::npos) << braked;
  EXPECT_NE(braked.find("power while the brake is applied; release it first"), std::string::npos)
      << braked;
  const std::string unapplied =
      refusal("eventunapplied.toml",
              std::string(kTrain) + "[operation]\nmode = \"traction\"\n"
                                    "[[operation.event]]\nat_s = 0.02\naction = \"release\"\n");
  EXPECT_NE(unapplied.find("a release with no application before it"), std::string::npos)
      << unapplied;
}

// Tests that a braking train's record has each vehicle's brake pipe and
// cylinder pressures and its brake force.
TEST(RunCase, BrakingRecordHasTheBrakeChannels) {
  const PreparedCase p = prepare(write_case(
      "braking.toml", std::string(kTrain) + "[operation]\nmode = \"emergency\"\n"));
  for (const char* name : {"V0.brake_pipe_kPa", "V3.brake_cylinder_kPa", "V3.brake_force_kN",
                           "V3.resistance_kN"})
    EXPECT_TRUE(has_channel(p.header(), name)) << name;
  KeepRows rows;
  ASSERT_TRUE(run_case(p, rows).ok());
}

// Tests that an operated train's record has each vehicle's resistance and
// the locomotive's traction effort, in kN.
TEST(RunCase, OperatedRecordHasResistanceAndTraction) {
  const PreparedCase p = prepare(write_case(
      "operated.toml", std::string(kTrain) + "[operation]\nmode = \"traction\"\n"));
  const acquisition::RecordHeader& h = p.header();
  for (const char* name : {"V0.resistance_kN", "V0.traction_kN", "V3.resistance_kN"})
    EXPECT_TRUE(has_channel(h, name)) << name;
  EXPECT_FALSE(has_channel(h, "V1.traction_kN"));  // a wagon
  KeepRows rows;
  ASSERT_TRUE(run_case(p, rows).ok());
}


// Tests that every shipped case reads and prepares (its vehicles, couplers,
// operation and line are consistent): the seed-001 groups in their three
// passing modes among them.
TEST(RunCase, EveryShippedCasePrepares) {
  std::size_t seed001 = 0;
  for (const auto& entry : fs::directory_iterator(RAILVAL_CASES_DIR)) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    const PreparedCase p = prepare(entry.path());
    EXPECT_GT(p.header().channels.size(), 3u);
    if (entry.path().filename().string().rfind("seed001_group", 0) == 0) ++seed001;
  }
  EXPECT_EQ(seed001, 12u);  // 4 groups x traction, service, emergency
}

}  // namespace
}  // namespace railval::simulation
