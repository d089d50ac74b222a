// The compare manifest (compare_manifest.hpp): what it names is checked
// before anything is compared, with file, line and key.

#include "railval/validation/compare_manifest.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "railval/acquisition/input_error.hpp"

namespace railval::validation {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = RAILVAL_SOURCE_DIR;

fs::path write_manifest(const std::string& name, const std::string& tests) {
  const char* base = std::getenv("RAILVAL_TEST_TMP");
  const fs::path dir = fs::path(base ? base : "/tmp") / ("manifest_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir / "theory");
  std::ofstream(dir / "test1.csv") << "time_s,W1.L.P_kN\n0,1\n";
  std::ofstream(dir / "m.toml") << "campaign = \"" << (kSource / "datasets/campaigns/demo.toml").string()
                                << "\"\ntheory = \"theory\"\nchannels = [\"W1.L.Q_kN\"]\n\n"
                                << tests;
  return dir / "m.toml";
}

std::string refusal(const fs::path& manifest) {
  try {
    const CompareManifest m = read_compare_manifest(manifest);
    const Campaign c = read_campaign(m.campaign_file, kSource / "datasets/vehicles");
    load_compared_runs(m, c);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(CompareManifest, ReadsTestsAndTolerances) {
  const fs::path file = write_manifest("reads", R"([tolerances]
maximum_deviation = 0.1

[[test]]
record = "test1.csv"
run = "loaded-first-traction-80kmh-r600-s1"
position = 3
zero_from_s = [0.0, 1.5]
)");
  const CompareManifest m = read_compare_manifest(file);
  ASSERT_EQ(m.tests.size(), 1u);
  EXPECT_EQ(m.tests[0].position, 3);
  EXPECT_EQ(m.tests[0].line, 9);
  EXPECT_DOUBLE_EQ(m.tolerances.maximum_deviation, 0.1);
  EXPECT_DOUBLE_EQ(m.tolerances.sprague_geers_combined, 0.3);  // the default
  EXPECT_EQ(m.channels, std::vector<std::string>{"W1.L.Q_kN"});
  ASSERT_TRUE(m.tests[0].zero_from_s.has_value());
  EXPECT_DOUBLE_EQ(m.tests[0].zero_from_s->second, 1.5);
}

TEST(CompareManifest, RefusesWhatItCannotFind) {
  const std::string missing = refusal(write_manifest("missing", R"([[test]]
record = "no_such.csv"
run = "loaded-first-traction-80kmh-r600-s1"
position = 1
)"));
  EXPECT_NE(missing.find("m.toml: row 6, channel 'test[1].record'"), std::string::npos) << missing;
  EXPECT_NE(missing.find("no such test record"), std::string::npos) << missing;

  const std::string unknown_run = refusal(write_manifest("unknown_run", R"([[test]]
record = "test1.csv"
run = "loaded-first-coasting-80kmh-r600-s1"
position = 1
)"));
  EXPECT_NE(unknown_run.find("row 6"), std::string::npos) << unknown_run;
  EXPECT_NE(unknown_run.find("'loaded-first-coasting-80kmh-r600-s1' is not in the campaign"),
            std::string::npos)
      << unknown_run;

  const std::string no_theory = refusal(write_manifest("no_theory", R"([[test]]
record = "test1.csv"
run = "loaded-first-traction-80kmh-r600-s1"
position = 1
)"));
  EXPECT_NE(no_theory.find("expected the theory of run loaded-first-traction-80kmh-r600-s1"),
            std::string::npos)
      << no_theory;

  const std::string typo = refusal(write_manifest("typo", R"([[test]]
record = "test1.csv"
run = "loaded-first-traction-80kmh-r600-s1"
positon = 1
)"));
  EXPECT_NE(typo.find("unknown key"), std::string::npos) << typo;
}

}  // namespace
}  // namespace railval::validation
