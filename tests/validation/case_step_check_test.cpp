// Tests of the step check (case_step_check.hpp, record_window.hpp): the
// windowed writer passes exactly the window's rows, the comparison's floors
// and verdicts on made-up figures, and on a real case the figures at h taken
// from a longer main run's rows equal those of a run of the window alone.
#include "railval/validation/case_step_check.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "railval/validation/record_window.hpp"

namespace railval::validation {
namespace {

namespace fs = std::filesystem;

// Keeps every row written to it.
class CollectRows : public acquisition::RecordWriter {
 public:
  void write(const acquisition::Block& block) override {
    columns.resize(block.channels());
    for (std::size_t c = 0; c < block.channels(); ++c) {
      const auto col = block.column(c);
      columns[c].insert(columns[c].end(), col.begin(), col.end());
    }
    ++blocks;
  }
  void commit() override { committed = true; }
  std::vector<std::vector<double>> columns;
  int blocks = 0;
  bool committed = false;
};

// Rows t = k / 1000 s (as the run computes them), k = 0..11, in three blocks
// of 4; channel 1 = 10 k, channel 2 = -k.
void write_blocks(acquisition::RecordWriter& w) {
  acquisition::Block block(3, 4);
  for (int b = 0; b < 3; ++b) {
    for (int r = 0; r < 4; ++r) {
      const int k = 4 * b + r;
      block.column_storage(0)[r] = k / 1000.0;
      block.column_storage(1)[r] = 10.0 * k;
      block.column_storage(2)[r] = -k;
    }
    block.set_rows(4);
    w.write(block);
  }
}

TEST(CaseStepCheckWindow, PassesExactlyTheRowsInTheWindow) {
  // Bounds written in decimal on row times: both rows at the bounds are in.
  CollectRows kept;
  WindowWriter window(0.003, 0.008, kept, {}, 1e-9);
  write_blocks(window);
  ASSERT_EQ(kept.columns.size(), 3u);
  EXPECT_EQ(window.rows(), 6u);
  ASSERT_EQ(kept.columns[0].size(), 6u);  // 3..8 ms
  EXPECT_EQ(kept.columns[0].front(), 0.003);
  EXPECT_EQ(kept.columns[0].back(), 0.008);
  EXPECT_EQ(kept.columns[1].front(), 30.0);
  EXPECT_EQ(kept.columns[2].back(), -8.0);
  EXPECT_EQ(kept.blocks, 3);  // blocks 0-3 and 8-11 cut, 4-7 whole
  window.commit();
  EXPECT_TRUE(kept.committed);

  // Between rows, and selected channels (time first).
  CollectRows some;
  WindowWriter between(0.0025, 0.0105, some, {0, 2});
  write_blocks(between);
  ASSERT_EQ(some.columns.size(), 2u);
  ASSERT_EQ(some.columns[0].size(), 8u);  // 3..10 ms
  EXPECT_EQ(some.columns[0].front(), 0.003);
  EXPECT_EQ(some.columns[0].back(), 0.010);
  EXPECT_EQ(some.columns[1].front(), -3.0);

  // A window before every row passes nothing; a tee passes everything to both.
  CollectRows none, all;
  WindowWriter early(-1.0, -0.5, none);
  TeeWriter tee(all, early);
  write_blocks(tee);
  EXPECT_EQ(none.blocks, 0);
  ASSERT_EQ(all.columns.size(), 3u);
  EXPECT_EQ(all.columns[0].size(), 12u);

  const acquisition::RecordHeader header{{{"time_s", "s"}, {"a", "kN"}, {"b", "-"}}, 1, "", {}};
  const acquisition::RecordHeader picked = select_channels(header, {0, 2});
  ASSERT_EQ(picked.channels.size(), 2u);
  EXPECT_EQ(picked.channels[1].name, "b");
  EXPECT_THROW(select_channels(header, {1, 2}), std::invalid_argument);
}

assessment::VehicleSummaryRow summary_row(int position, const std::string& index, double value) {
  assessment::VehicleSummaryRow r;
  r.vehicle = "CRH380B";
  r.position = position;
  r.index = index;
  r.value = value;
  return r;
}

WindowFigures figures(const std::vector<assessment::VehicleSummaryRow>& rows) {
  WindowFigures f;
  f.rows = rows;
  for (const auto& r : rows) f.items.push_back(r.index == "derailment_coefficient" ? "W1.L" : "W1");
  return f;
}

TEST(CaseStepCheck, IdenticalFiguresAreConvergedWithinZero) {
  const std::vector<assessment::VehicleSummaryRow> rows = {
      summary_row(0, "derailment_coefficient", 0.652),
      summary_row(0, "wheel_load_reduction_rate", 0.31), summary_row(0, "axle_lateral_force", 41.5),
      summary_row(0, "sperling_lateral", std::nan(""))};  // NaN: not compared
  const CaseStepCheck c = judge_step_figures(1e-4, {0.5, 2.0}, 0.05, rows, figures(rows), nullptr);
  fmt::print("[figure] identical figures: {}\n", c.verdict);
  EXPECT_TRUE(c.converged);
  EXPECT_EQ(c.largest_change, 0.0);
  EXPECT_EQ(c.verdict.rfind("converged within 0 % (0.0001 s against 5e-05 s over 0.5-2 s", 0), 0u)
      << c.verdict;
  ASSERT_EQ(c.rows.size(), 4u);
  EXPECT_TRUE(std::isnan(c.rows[3].change));
  EXPECT_FALSE(c.recommended_step);
  EXPECT_EQ(c.rows[2].unit, "kN");
}

TEST(CaseStepCheck, FloorsKeepNearZeroIndicesFromBlowingUp) {
  // |0.002 - 0.001| / max(0.001, 0.05) = 2 %, not 100 %.
  EXPECT_DOUBLE_EQ(relative_change(0.001, 0.002, *change_floor("derailment_coefficient")), 0.02);
  // 0.2 kN of H about 0.1 kN: against 1 kN, 10 %.
  EXPECT_DOUBLE_EQ(relative_change(0.1, 0.3, *change_floor("axle_lateral_force")), 0.2);
  EXPECT_EQ(*change_floor("wheel_lift"), 0.01);
  EXPECT_EQ(*change_floor("sperling_vertical"), 0.05);
  EXPECT_TRUE(std::isnan(relative_change(std::nan(""), 1.0, 0.05)));
  // Above the floor, relative to the coarser step's value (0.55 - 0.5 is
  // not exact in binary: a few ulps of 0.1).
  EXPECT_NEAR(relative_change(0.5, 0.55, 0.05), 0.1, 1e-15);

  const std::vector<assessment::VehicleSummaryRow> at_step = {
      summary_row(0, "derailment_coefficient", 0.001)};
  const std::vector<assessment::VehicleSummaryRow> at_half = {
      summary_row(0, "derailment_coefficient", 0.002)};
  const CaseStepCheck c =
      judge_step_figures(1e-4, {0, 1}, 0.05, at_step, figures(at_half), nullptr);
  EXPECT_TRUE(c.converged) << c.verdict;
  EXPECT_DOUBLE_EQ(c.largest_change, 0.02);
  EXPECT_NE(c.verdict.find("largest: V0 W1.L derailment_coefficient 0.001 -> 0.002"),
            std::string::npos)
      << c.verdict;
}

TEST(CaseStepCheck, VerdictsWhenHalfTheStepDiffers) {
  const std::vector<assessment::VehicleSummaryRow> h = {
      summary_row(1, "derailment_coefficient", 0.60)};
  const std::vector<assessment::VehicleSummaryRow> h2 = {
      summary_row(1, "derailment_coefficient", 0.70)};
  const std::vector<assessment::VehicleSummaryRow> near = {
      summary_row(1, "derailment_coefficient", 0.71)};
  const std::vector<assessment::VehicleSummaryRow> far = {
      summary_row(1, "derailment_coefficient", 0.80)};
  const WindowFigures half = figures(h2);
  // 0.6 -> 0.7 is 16.7 %; 0.7 -> 0.71 1.4 %: use h/2.
  const WindowFigures q1 = figures(near);
  CaseStepCheck c = judge_step_figures(2e-4, {0, 2}, 0.05, h, half, &q1);
  EXPECT_FALSE(c.converged);
  ASSERT_TRUE(c.recommended_step);
  EXPECT_EQ(*c.recommended_step, 1e-4);
  EXPECT_EQ(c.verdict.rfind("step too large for this case: use 0.0001 s (", 0), 0u) << c.verdict;
  // 0.7 -> 0.8 is 14 %: not converged down to h/4, no recommendation.
  const WindowFigures q2 = figures(far);
  c = judge_step_figures(2e-4, {0, 2}, 0.05, h, half, &q2);
  EXPECT_FALSE(c.converged);
  EXPECT_FALSE(c.recommended_step);
  EXPECT_EQ(c.verdict.rfind("not converged down to 5e-05 s: ", 0), 0u) << c.verdict;
  EXPECT_NE(c.verdict.find("judge them over several irregularity seeds"), std::string::npos);
  const std::string csv = step_check_csv(c);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "position,vehicle,index,unit,value_at_step,value_at_half_step,value_at_quarter_step,"
            "change_pct,change_pct_half_to_quarter");
  EXPECT_NE(csv.find("\n1,CRH380B,derailment_coefficient,-,0.6,0.7,0.8,"), std::string::npos)
      << csv;
}

// The CRH380B on FRA class 5 at 140 km/h (datasets/cases/crh380b_class5_straight.toml), 3 s.
const char* kCase = R"(title = "CRH380B, FRA class 5 straight, 140 km/h, 3 s"
vehicle = "CRH380B"
[run]
duration_s = 3.0
step_s = 1e-4
output_interval_s = 1e-3
start_m = 50.0
[speed]
kmh = 140.0
[irregularities]
source = "fra"
fra_class = 5
seed = 1
)";

TEST(CaseStepCheck, MainRunWindowEqualsARunOfTheWindowAndAVerdictIsGiven) {
  const fs::path vehicles = fs::path(RAILVAL_SOURCE_DIR) / "datasets" / "vehicles";
  const fs::path couplers = fs::path(RAILVAL_SOURCE_DIR) / "datasets" / "couplers";
  const simulation::SimulationCase c = simulation::read_simulation_case(
      toml::parse(kCase), fs::path(::testing::TempDir()) / "step_check.toml", vehicles);
  simulation::vehicle::ContactTableCache cache;
  const simulation::PreparedCase prepared =
      simulation::prepare_case(c, {vehicles, couplers, 1, {}}, cache);
  const StepWindow window{0.5, 2.0};

  // The main run (3 s) into a record and, through the tee, the window's assessment.
  CollectRows record;
  WindowAssessment at_step(prepared, window, "main run");
  TeeWriter tee(record, at_step.writer());
  const simulation::train::TrainRunSummary main = simulation::run_case(prepared, tee);
  ASSERT_TRUE(main.ok()) << main.brief();
  EXPECT_EQ(record.columns[0].size(), 3001u);
  const WindowFigures from_main = at_step.finish();

  // The window alone at h: the same trajectory up to 2 s, so the same bits.
  const StepRun alone =
      run_case_window(prepared, window, 1e-4, simulation::vehicle::Integrator::kZhai);
  ASSERT_TRUE(alone.summary.ok()) << alone.summary.brief();
  EXPECT_EQ(alone.summary.rows, 2001u);
  ASSERT_EQ(from_main.rows.size(), alone.figures.rows.size());
  ASSERT_GE(from_main.rows.size(), 3u);  // Q/P, ΔP/P̄, H at least (Sperling left out: 1.5 s < 18 s)
  for (std::size_t k = 0; k < from_main.rows.size(); ++k) {
    EXPECT_EQ(from_main.rows[k].index, alone.figures.rows[k].index);
    EXPECT_EQ(std::memcmp(&from_main.rows[k].value, &alone.figures.rows[k].value, sizeof(double)),
              0)
        << from_main.rows[k].index << ": " << from_main.rows[k].value << " against "
        << alone.figures.rows[k].value;
    EXPECT_EQ(from_main.items[k], alone.figures.items[k]);
    EXPECT_NE(from_main.rows[k].index, "sperling_lateral");
  }

  const CaseStepCheck check = check_case_step(prepared, window, 0.05, &from_main.rows);
  fmt::print("[figure] CRH380B class 5, 140 km/h, 0.5-2 s: {}\n", check.verdict);
  fmt::print("[figure] check cost: {:.3f} s simulated in {:.2f} s wall; main run 3 s in {:.2f} s\n",
             check.simulated_seconds, check.wall_seconds, main.wall_seconds);
  ASSERT_TRUE(check.largest);
  EXPECT_EQ(check.converged, check.largest_change <= 0.05);
  if (check.converged) {
    EXPECT_TRUE(check.verdict.starts_with("converged within ")) << check.verdict;
  } else {
    EXPECT_TRUE(check.quarter_step_run);
    EXPECT_TRUE(check.verdict.starts_with("step too large") ||
                check.verdict.starts_with("not converged down to"))
        << check.verdict;
  }
  // The h/2 run (and h/4 when run) of [0, 2] s: 2 s simulated each.
  EXPECT_NEAR(check.simulated_seconds, check.quarter_step_run ? 4.0 : 2.0, 1e-9);
  // The cost in steps: 2 T1/D of the main run's when converged, 6 T1/D when not.
  EXPECT_EQ(check.steps, (check.quarter_step_run ? 6 : 2) * main.steps * 2 / 3);
  for (const IndexChange& r : check.rows)
    fmt::print("[figure]   V{} {} {}: {:.6g} -> {:.6g} -> {:.6g} ({:.3g} %, {:.3g} %)\n",
               r.position, r.item, r.index, r.at_step, r.at_half_step, r.at_quarter_step,
               100 * r.change, 100 * r.change_half_to_quarter);

  EXPECT_THROW(check_case_step(prepared, {2.0, 3.5}, 0.05), std::invalid_argument);  // beyond D
  EXPECT_THROW(check_case_step(prepared, {1.0, 1.0}, 0.05), std::invalid_argument);  // empty
}

}  // namespace
}  // namespace railval::validation
