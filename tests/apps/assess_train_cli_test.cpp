// End-to-end checks of `railval assess` on a train record: each vehicle
// judged with its own static axle load from the record, prefixed items,
// --vehicles, --by-vehicle, and refusals that leave no output behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../assessment/train_record_fixture.hpp"
#include "cli_test_support.hpp"
#include "railval/acquisition/record_io.hpp"

namespace {

namespace fs = std::filesystem;
using railval::test::run_railval;
using railval::train_fixture::default_train;
using railval::train_fixture::make_train_record;

// One CSV line split at commas (the tests' type names have no quotes
// except where a test checks the quoting itself).
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (const char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

std::vector<std::vector<std::string>> read_rows(const fs::path& path, std::string* header) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  if (header) *header = line;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) rows.push_back(fields(line));
  return rows;
}

class AssessTrainCliTest : public railval::test::ScratchDirTest {
 protected:
  AssessTrainCliTest() : ScratchDirTest("assess_train_cli_") {}
  void SetUp() override {
    ScratchDirTest::SetUp();
    train_ = dir_ / "train.h5";
    railval::acquisition::write_record(train_, make_train_record(default_train()));
  }
  fs::path train_;
};

// Tests the train record end to end: every vehicle judged, items keep the
// prefix, V17's H (29 kN) fails its own limit 0.85 (10 + 60/3) = 25.5 kN,
// and the --by-vehicle rows are the per-vehicle maxima of INDICES.csv.
TEST_F(AssessTrainCliTest, JudgesEveryVehicleWithItsOwnLoadAndWritesTheSummary) {
  const fs::path out = dir_ / "indices.csv", by = dir_ / "by_vehicle.csv";
  const auto r = run_railval(fmt::format("assess '{}' -o '{}' --by-vehicle '{}'", train_.string(),
                                         out.string(), by.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("vehicle 17 C70-empty: static axle load 60 kN (record)"),
            std::string::npos)
      << r.output;
  const auto indices = read_rows(out, nullptr);
  std::map<std::pair<std::string, std::string>, double> largest;  // (position, index) -> value
  std::map<std::pair<std::string, std::string>, std::string> limit;
  bool v17_h_fails = false;
  for (const auto& row : indices) {
    ASSERT_GE(row.size(), 6u);
    const std::string& item = row[0];
    ASSERT_EQ(item[0], 'V') << item;
    if (item == "V17.W1" && row[1] == "axle_lateral_force") {
      EXPECT_NEAR(std::stod(row[2]), 29, 1e-9);
      EXPECT_NEAR(std::stod(row[4]), 25.5, 1e-9);
      v17_h_fails = row[5] == "fail";
    }
    if (item == "V0.W1" && row[1] == "axle_lateral_force") {
      EXPECT_NEAR(std::stod(row[4]), 42.5, 1e-9);  // 0.85 (10 + 120/3)
      EXPECT_EQ(row[5], "pass");
    }
    const auto key = std::make_pair(item.substr(1, item.find('.') - 1), row[1]);
    if (!largest.contains(key) || std::stod(row[2]) > largest[key]) {
      largest[key] = std::stod(row[2]);
      limit[key] = row[4];
    }
  }
  EXPECT_TRUE(v17_h_fails);
  std::string header;
  const auto summary = read_rows(by, &header);
  EXPECT_EQ(header, "vehicle,position,index,value,limit,verdict");
  ASSERT_EQ(summary.size(), largest.size());
  for (const auto& row : summary) {
    ASSERT_EQ(row.size(), 6u);
    const auto key = std::make_pair(row[1], row[2]);
    ASSERT_TRUE(largest.contains(key)) << row[1] << " " << row[2];
    EXPECT_EQ(std::stod(row[3]), largest[key]) << row[1] << " " << row[2];
    EXPECT_EQ(row[4], limit[key]);
    if (row[1] == "18") {
      EXPECT_EQ(row[0], "C70, half load");  // quoted in the file
    }
    if (row[1] == "17" && row[2] == "axle_lateral_force") {
      EXPECT_EQ(row[5], "fail");
    }
  }
  EXPECT_TRUE(fs::exists(dir_ / "indices.settings.toml"));
}

// Tests --vehicles 17,18: only those vehicles' items are written.
TEST_F(AssessTrainCliTest, VehiclesSelectsWhichAreJudged) {
  const fs::path out = dir_ / "indices.csv", by = dir_ / "by.csv";
  const auto r = run_railval(fmt::format("assess '{}' --vehicles 17,18 -o '{}' --by-vehicle '{}'",
                                         train_.string(), out.string(), by.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  bool any17 = false, any18 = false;
  for (const auto& row : read_rows(out, nullptr)) {
    EXPECT_TRUE(row[0].rfind("V17.", 0) == 0 || row[0].rfind("V18.", 0) == 0) << row[0];
    any17 = any17 || row[0].rfind("V17.", 0) == 0;
    any18 = any18 || row[0].rfind("V18.", 0) == 0;
  }
  EXPECT_TRUE(any17 && any18);
  for (const auto& row : read_rows(by, nullptr)) EXPECT_NE(row[1], "0");
}

// Tests that a position not in the record is refused by name, exit 2, and
// nothing is written.
TEST_F(AssessTrainCliTest, UnknownVehicleIsRefusedWithoutOutput) {
  const fs::path out = dir_ / "indices.csv", by = dir_ / "by.csv";
  const auto r = run_railval(fmt::format("assess '{}' --vehicles 17,5 -o '{}' --by-vehicle '{}'",
                                         train_.string(), out.string(), by.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("vehicle 5 is not in the record"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("train.h5"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir_ / "indices.settings.toml"));
  EXPECT_FALSE(fs::exists(by));
}

// Tests the override (--static-axle-load-kN for every vehicle: V17's H limit
// becomes vehicle 0's 42.5 kN with 120 kN) and that a given 0, or 1e308
// kN (beyond any axle in service: a unit mistake), is refused.
TEST_F(AssessTrainCliTest, GivenStaticAxleLoadIsUsedForEveryVehicle) {
  const fs::path out = dir_ / "indices.csv";
  auto r = run_railval(
      fmt::format("assess '{}' --static-axle-load-kN 120 -o '{}'", train_.string(), out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const auto& row : read_rows(out, nullptr)) {
    if (row[1] == "axle_lateral_force") {
      EXPECT_NEAR(std::stod(row[4]), 42.5, 1e-9) << row[0];
    }
  }
  fs::remove(out);
  r = run_railval(
      fmt::format("assess '{}' --static-axle-load-kN 0 -o '{}'", train_.string(), out.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--static-axle-load-kN: expected a value in (0, 500] kN, got 0"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
  r = run_railval(
      fmt::format("assess '{}' --static-axle-load-kN 1e308 -o '{}'", train_.string(), out.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--static-axle-load-kN: expected a value in (0, 500] kN"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// Tests bad train records: an attribute that is not a number, and V3's
// P_kN without its Q_kN, are refused naming the file and the name, exit 2,
// with no output.
TEST_F(AssessTrainCliTest, BadTrainRecordsAreRefusedByName) {
  auto record = make_train_record(default_train());
  record.header.attributes["V17.static_axle_load_kN"] = "6O";  // letter O
  const fs::path bad_attribute = dir_ / "bad_attribute.csv";
  railval::acquisition::write_record(bad_attribute, record);
  const fs::path out = dir_ / "indices.csv", by = dir_ / "by.csv";
  auto r = run_railval(fmt::format("assess '{}' -o '{}' --by-vehicle '{}'", bad_attribute.string(),
                                   out.string(), by.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad_attribute.csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("V17.static_axle_load_kN"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'6O'"), std::string::npos) << r.output;

  auto train = make_train_record({{3, "wagon", 80.0, 10.0, 0.1, 0.0, true}}, 2.0);
  railval::acquisition::Record partial;
  partial.header = train.header;
  partial.header.channels.clear();
  for (std::size_t c = 0; c < train.header.channels.size(); ++c) {
    if (train.header.channels[c].name == "V3.W1.L.Q_kN") continue;
    partial.add_channel(train.header.channels[c], train.columns[c]);
  }
  const fs::path inconsistent = dir_ / "inconsistent.h5";
  railval::acquisition::write_record(inconsistent, partial);
  r = run_railval(fmt::format("assess '{}' -o '{}' --by-vehicle '{}'", inconsistent.string(),
                              out.string(), by.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("inconsistent.h5"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("V3.W1.L.P_kN"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("V3.W1.L.Q_kN"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir_ / "indices.settings.toml"));
  EXPECT_FALSE(fs::exists(by));
}

// Tests that a single-vehicle record still needs --static-axle-load-kN
// (exit 2 naming it, nothing written) and is judged as before with it.
TEST_F(AssessTrainCliTest, SingleVehicleRecordStillNeedsStaticAxleLoad) {
  const fs::path forces = write("forces.csv",
                                "time_s,W1.L.P_kN,W1.L.Q_kN,W1.R.P_kN,W1.R.Q_kN\n"
                                "0,30,1,30,1\n0.01,31,2,29,0\n0.02,30,1,30,1\n");
  const fs::path out = dir_ / "indices.csv";
  auto r = run_railval(fmt::format("assess '{}' --profile-file '{}' -o '{}'", forces.string(),
                                   write("p.toml",
                                         "[forces]\nlowpass_hz = 0\n[sperling]\n"
                                         "enabled = false\n")
                                       .string(),
                                   out.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--static-axle-load-kN"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("forces.csv"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  r = run_railval(fmt::format("assess '{}' --profile-file '{}' --static-axle-load-kN 63.2 -o '{}'",
                              forces.string(), (dir_ / "p.toml").string(), out.string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("\nW1.L,derailment_coefficient,"), std::string::npos) << text.str();
}

// Tests that --by-vehicle never overwrites the record or the indices table.
TEST_F(AssessTrainCliTest, SummaryNeverOverwritesInputOrIndices) {
  const auto size = fs::file_size(train_);
  const fs::path out = dir_ / "indices.csv";
  auto r = run_railval(fmt::format("assess '{}' -o '{}' --by-vehicle '{}'", train_.string(),
                                   out.string(), train_.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("never overwritten"), std::string::npos) << r.output;
  EXPECT_EQ(fs::file_size(train_), size);
  r = run_railval(fmt::format("assess '{}' -o '{}' --by-vehicle '{}'", train_.string(),
                              out.string(), out.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
