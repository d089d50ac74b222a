#include "railval/calibration/load_steps.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "railval/acquisition/input_error.hpp"
#include "test_support.hpp"

namespace railval::calibration {
namespace {

// Expects parse_load_steps to throw InputError whose message holds every part.
void expect_refused(const std::string& csv, const std::vector<std::string>& parts) {
  try {
    parse_load_steps(csv, "steps.csv");
    ADD_FAILURE() << "accepted:\n" << csv;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const auto& part : parts) EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
}

// Tests that both wheelset spellings, optional columns and comments are read.
TEST(LoadSteps, ReadsRowsWithOptionalColumns) {
  const auto steps = parse_load_steps(
      "# static calibration, wheelset 1\n"
      "wheelset,wheel,P_kN,Q_kN,eps_P,eps_Q,angle_deg,bridge_group\n"
      "W1,L,50,-20,37.1,-48.2,90,g2\n"
      "12,R,0,0,0.5,-0.25,,\n",
      "steps.csv");
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].wheelset, 1);
  EXPECT_EQ(steps[0].side, 'L');
  EXPECT_EQ(steps[0].P_kN, 50.0);
  EXPECT_EQ(steps[0].Q_kN, -20.0);
  EXPECT_EQ(steps[0].eps_P, 37.1);
  EXPECT_EQ(steps[0].eps_Q, -48.2);
  EXPECT_EQ(steps[0].angle_deg, 90.0);
  EXPECT_EQ(steps[0].group, "g2");
  EXPECT_EQ(steps[0].line, 3);
  EXPECT_EQ(steps[1].wheelset, 12);
  EXPECT_EQ(steps[1].side, 'R');
  EXPECT_FALSE(steps[1].angle_deg.has_value());
  EXPECT_EQ(steps[1].group, "");
  EXPECT_EQ(steps[1].line, 4);
}

// Tests that columns may come in any order and the minimal set suffices.
TEST(LoadSteps, ReadsColumnsInAnyOrder) {
  const auto steps = parse_load_steps("eps_Q,eps_P,Q_kN,P_kN,wheel,wheelset\n1,2,3,4,R,W2\n", "s");
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].eps_Q, 1.0);
  EXPECT_EQ(steps[0].P_kN, 4.0);
  EXPECT_EQ(steps[0].wheelset, 2);
}

constexpr const char* kHeader = "wheelset,wheel,P_kN,Q_kN,eps_P,eps_Q\n";

// Tests that each bad field is refused naming file, line and column.
TEST(LoadSteps, RefusesBadFieldsNamingFileLineAndColumn) {
  const std::string h = kHeader;
  expect_refused(h + "W1,L,50,-20,37.1,-48.2\nX1,L,1,2,3,4\n",
                 {"steps.csv", "row 3", "wheelset", "X1"});
  expect_refused(h + "W0,L,1,2,3,4\n", {"row 2", "wheelset"});
  expect_refused(h + "W1,Left,1,2,3,4\n", {"row 2", "wheel", "expected L or R"});
  expect_refused(h + "W1,L,abc,2,3,4\n", {"steps.csv", "row 2", "P_kN"});
  expect_refused(h + "W1,L,1,,3,4\n", {"row 2", "Q_kN"});
  expect_refused(h + "W1,L,1,2,nan,4\n", {"row 2", "eps_P"});
  expect_refused(h + "W1,L,1,2,3,inf\n", {"row 2", "eps_Q"});
  expect_refused(h + "W1,L,1,2,3\n", {"steps.csv", "row 2"});  // ragged
  expect_refused("wheelset,wheel,P_kN,Q_kN,eps_P\nW1,L,1,2,3\n", {"steps.csv", "eps_Q"});
  expect_refused(h, {"steps.csv", "expected load steps"});
  // Beyond 10 MN: a typo or N for kN, not a calibration load.
  expect_refused(h + "W1,L,1e308,2,3,4\n",
                 {"steps.csv: row 2, channel 'P_kN': expected a load within +-10000 kN"});
  expect_refused(h + "W1,L,1,-20000,3,4\n", {"row 2", "Q_kN", "got -20000 kN"});
  EXPECT_NO_THROW(parse_load_steps(h + "W1,L,10000,-10000,3,4\n", "steps.csv"));
}

// Tests that bad bridge groups and mixed angle use are refused.
TEST(LoadSteps, RefusesBadGroupsAndMixedAngles) {
  expect_refused("wheelset,wheel,P_kN,Q_kN,eps_P,eps_Q,bridge_group\nW1,L,1,2,3,4,g.2\n",
                 {"row 2", "bridge_group", "g.2"});
  expect_refused("wheelset,wheel,P_kN,Q_kN,eps_P,eps_Q,angle_deg\nW1,L,1,2,3,4,0\nW1,L,1,2,3,4,\n",
                 {"row 3", "angle_deg", "line 2"});
}

// Tests that read_load_steps reads a file and names it in errors.
TEST(LoadSteps, ReadsAFileAndNamesItInErrors) {
  const auto dir = testing::test_dir();
  const auto path = dir / "steps.csv";
  std::ofstream(path) << kHeader << "W1,L,50,-20,37.1,-48.2\n";
  EXPECT_EQ(read_load_steps(path).size(), 1u);
  std::ofstream(path) << kHeader << "W1,L,50,-20,x,-48.2\n";
  try {
    read_load_steps(path);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_load_steps(dir / "missing.csv"), InputError);
}

}  // namespace
}  // namespace railval::calibration
