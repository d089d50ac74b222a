// Per-position rows (positions.hpp): a line's judged sections choose the
// rows a vehicle's value comes from, the worst verdict wins, and the CSV
// reads back as written.

#include "railval/validation/positions.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "railval/acquisition/input_error.hpp"

namespace railval::validation {
namespace {

namespace fs = std::filesystem;
using assessment::IndexRow;
using assessment::SectionKind;

Campaign one_run_campaign(std::vector<SectionKind> judged) {
  Campaign c;
  c.groups.push_back({"g", "HXD3", 1});
  c.modes.push_back({"traction", {}, std::nullopt, std::nullopt, 0});
  CampaignLine line;
  line.name = "r600";
  line.judged = std::move(judged);
  c.lines.push_back(std::move(line));
  c.runs.push_back({0, "g-traction-80kmh-r600-s1", 0, 0, 0, 80.0, 1});
  return c;
}

IndexRow row(const std::string& item, const std::string& section, double value,
             const std::string& verdict) {
  IndexRow r;
  r.item = item;
  r.index = "derailment_coefficient";
  r.value = value;
  r.limit = 1.2;
  r.verdict = verdict;
  r.section = section;
  return r;
}

// One vehicle with Q/P 1.5 on the straight (a fail), 0.9 and 0.7 in the arc.
assessment::AssessmentResult result() {
  assessment::AssessmentResult r;
  r.sections = {{0, 100, SectionKind::kStraight, std::nullopt, "S1_straight"},
                {100, 200, SectionKind::kCurve, 600.0, "S2_curve_R600"}};
  r.rows = {row("W1.L", "S1_straight", 1.5, "fail"), row("W1.L", "S2_curve_R600", 0.9, "pass"),
            row("W1.R", "S2_curve_R600", 0.7, "pass")};
  assessment::VehicleResult v;
  v.type = "C70-empty";
  v.position = 3;
  v.first_row = 0;
  v.end_row = 3;
  r.vehicles.push_back(v);
  return r;
}

TEST(Positions, JudgedSectionsChooseTheRows) {
  const Campaign all = one_run_campaign({});
  const std::vector<PositionRow> every = position_rows(all, all.runs[0], result());
  ASSERT_EQ(every.size(), 1u);
  EXPECT_DOUBLE_EQ(every[0].value, 1.5);
  EXPECT_EQ(every[0].verdict, "fail");
  EXPECT_EQ(every[0].position, 3);

  const Campaign curve = one_run_campaign({SectionKind::kCurve});
  const std::vector<PositionRow> arc = position_rows(curve, curve.runs[0], result());
  ASSERT_EQ(arc.size(), 1u);
  EXPECT_DOUBLE_EQ(arc[0].value, 0.9);  // the largest in the arc; the straight's fail left out
  EXPECT_EQ(arc[0].verdict, "pass");
  EXPECT_EQ(arc[0].group, "g");
  EXPECT_EQ(arc[0].line, "r600");
  EXPECT_DOUBLE_EQ(arc[0].speed_kmh, 80.0);
}

TEST(Positions, CsvReadsBackAsWritten) {
  const Campaign c = one_run_campaign({});
  const std::vector<PositionRow> rows = position_rows(c, c.runs[0], result());
  const char* base = std::getenv("RAILVAL_TEST_TMP");
  const fs::path dir = fs::path(base ? base : "/tmp") / "positions_csv";
  fs::create_directories(dir);
  std::ofstream(dir / "p.csv") << positions_csv(rows, true);
  const std::vector<PositionRow> back = read_positions_csv(dir / "p.csv");
  ASSERT_EQ(back.size(), rows.size());
  EXPECT_EQ(back[0].vehicle, "C70-empty");
  EXPECT_EQ(back[0].value, rows[0].value);  // shortest round-trip digits: exact
  EXPECT_EQ(back[0].limit, rows[0].limit);
  std::ofstream(dir / "bad.csv") << positions_csv({}, true) << "g,m,80,l,C70,-1,x,1,,pass\n";
  EXPECT_THROW(read_positions_csv(dir / "bad.csv"), InputError);
}

}  // namespace
}  // namespace railval::validation
