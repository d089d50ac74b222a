#include "railval/assessment/sections.hpp"

#include <gtest/gtest.h>

#include <string>

#include "railval/acquisition/input_error.hpp"

namespace railval::assessment {
namespace {

using acquisition::CsvTable;

std::vector<Section> parse(const std::string& text) {
  return parse_sections(CsvTable::parse(text, "S.csv"));
}

// Expects InputError whose message contains every fragment.
void expect_refused(const std::string& text, const std::vector<std::string>& fragments) {
  try {
    parse(text);
    FAIL() << "accepted:\n" << text;
  } catch (const InputError& e) {
    for (const auto& f : fragments)
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
}

TEST(Sections, ParsesKindsRadiiAndLabels) {
  const auto s = parse(
      "start_m,end_m,kind,radius_m\n"
      "0,100,straight,\n"
      "100,210,transition,\n"
      "210,500,curve,600\n");
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].label, "S1_straight");
  EXPECT_EQ(s[1].kind, SectionKind::kTransition);
  EXPECT_EQ(s[2].label, "S3_curve_R600");
  EXPECT_DOUBLE_EQ(*s[2].radius_m, 600);
  EXPECT_TRUE(s[0].contains(0));
  EXPECT_FALSE(s[0].contains(100));  // end exclusive
  EXPECT_TRUE(s[1].contains(100));
}

TEST(Sections, RefusesStartNotBeforeEnd) {
  expect_refused("start_m,end_m,kind,radius_m\n0,100,straight,\n200,150,straight,\n",
                 {"S.csv", "row 3", "end_m", "expected end_m > start_m"});
}

TEST(Sections, RefusesOverlaps) {
  expect_refused("start_m,end_m,kind,radius_m\n0,100,straight,\n90,150,curve,600\n",
                 {"S.csv", "row 3", "start_m", "overlaps"});
}

TEST(Sections, RefusesUnknownKind) {
  expect_refused("start_m,end_m,kind,radius_m\n0,100,bend,300\n", {"row 2", "kind", "'bend'"});
}

TEST(Sections, RefusesCurveWithoutRadiusAndStraightWithRadius) {
  expect_refused("start_m,end_m,kind,radius_m\n0,100,curve,\n", {"row 2", "radius_m", "empty"});
  expect_refused("start_m,end_m,kind,radius_m\n0,100,straight,600\n", {"row 2", "radius_m"});
  expect_refused("start_m,end_m,kind,radius_m\n0,100,curve,-600\n", {"row 2", "radius_m", "> 0"});
}

TEST(Sections, RefusesMissingColumnAndBadNumbers) {
  expect_refused("start_m,end_m,kind\n0,100,straight\n", {"radius_m"});
  expect_refused("start_m,end_m,kind,radius_m\nabc,100,straight,\n", {"start_m"});
}

}  // namespace
}  // namespace railval::assessment
