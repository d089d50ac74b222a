// End-to-end checks of `railval critical-speed`: its three methods give the
// library's figures (docs/validation.md) and write one trace row per speed
// tried; bad options and unknown vehicles exit 2 and write nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_support.hpp"

namespace {

using railval::test::run_railval;

class CriticalSpeedCliTest : public railval::test::ScratchDirTest {
 protected:
  CriticalSpeedCliTest() : ScratchDirTest("critical_speed_cli_") {}

  // The trace's rows after the header, as numbers ("" -> NaN).
  static std::vector<std::vector<double>> rows(const std::filesystem::path& csv) {
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    std::vector<std::vector<double>> out;
    while (std::getline(in, line)) {
      std::vector<double> row;
      std::stringstream cells(line);
      std::string cell;
      while (std::getline(cells, cell, ','))
        row.push_back(cell.empty() ? std::nan("") : std::stod(cell));
      out.push_back(row);
    }
    return out;
  }
};

TEST_F(CriticalSpeedCliTest, LinearCriticalSpeedOfTheReferenceVehicle) {
  const auto out = dir_ / "trace.csv";
  const auto r = run_railval(
      fmt::format("critical-speed reference-vehicle --method linear --speed-kmh 100:300 -o '{}'",
                  out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // 53.9 m/s (4.8 Hz), the figure of critical_speed_test.cpp's time-domain
  // check (a kick decays 15 % below it and grows 15 % above); the
  // bisection's tolerance is 0.1 m/s.
  EXPECT_NE(r.output.find("linear critical speed 193.9 km/h (53.87 m/s)"), std::string::npos)
      << r.output;
  const auto trace = rows(out);
  ASSERT_GE(trace.size(), 3u);
  for (const auto& row : trace) {
    ASSERT_EQ(row.size(), 3u);
    EXPECT_NEAR(row[0], row[1] * 3.6, 1e-9 * row[0]);
    // Every speed tried is stable below the critical speed and unstable at
    // or above it.
    EXPECT_EQ(row[2] > 0.0, row[1] >= 53.87 - 1e-6) << row[1];
  }
  // A bracket above it: unstable at its bottom, said so, exit 1 (nothing
  // established), the two speeds tried kept.
  const auto above = run_railval(
      fmt::format("critical-speed reference-vehicle --method linear --speed-kmh 200:300 -o '{}'",
                  out.string()));
  ASSERT_EQ(above.exit_code, 1) << above.output;
  EXPECT_NE(above.output.find("unstable at the bottom of the bracket, 200.0 km/h"),
            std::string::npos)
      << above.output;
  EXPECT_EQ(rows(out).size(), 2u);  // the top, then the bottom
}

// Limit-cycle search on a short bracket around the empty wagon's figure
// (158.4 km/h from 360 km/h in freight_wagon_test.cpp): a 10 mm kick at
// 165.6 km/h lands on a ~6.6 mm flange-to-flange cycle, which lives down to
// 151.2 km/h and dies at 144.0 km/h: one speed step below the long search,
// whose cycle (reached from 360 km/h, on the stick-slip friction law) died
// at 151.2 km/h. Where a cycle dies depends on how it was reached
// (docs/validation.md, "Stick-slip friction").
TEST_F(CriticalSpeedCliTest, LimitCycleCriticalSpeedOfTheEmptyWagon) {
  const auto out = dir_ / "trace.csv";
  const auto r = run_railval(
      fmt::format("critical-speed C70-empty --speed-kmh 144:165.6 -o '{}'", out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("limit-cycle critical speed 151.2 km/h"), std::string::npos) << r.output;
  // One progress line per speed tried, as it finishes.
  EXPECT_NE(r.output.find("  144.0 km/h: W1 0."), std::string::npos) << r.output;
  const auto trace = rows(out);
  ASSERT_EQ(trace.size(), 4u);  // 165.6, 158.4, 151.2, 144.0 km/h: it stops where the cycle died
  EXPECT_NEAR(trace[2][0], 151.2, 1e-9);
  EXPECT_GT(trace[2][2], 3.0);  // mm: a flange-to-flange cycle
  EXPECT_LT(trace[3][2], 1.0);  // below the 1 mm that counts as alive
  EXPECT_EQ(trace[3][3], 0.0);
}

// Searches whose start shows no cycle are refused with the advice that
// fits, exit 1, the speeds tried kept: at 108 km/h a 2 s run leaves the 10
// mm kick still decaying at 1.3 mm (above the 1 mm that counts as alive,
// which the search once took for a cycle and reported 108 km/h); a 2 ms
// step leaves the contact tables at the first speed (its row marked).
TEST_F(CriticalSpeedCliTest, ASearchWhoseStartShowsNoCycleIsNoResult) {
  const auto out = dir_ / "trace.csv";
  auto r = run_railval(fmt::format(
      "critical-speed C70-empty --speed-kmh 36:108 --run-s 2 -o '{}'", out.string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no critical speed established: the kick was still decaying at 108.0 "
                          "km/h, so no cycle was established there"),
            std::string::npos)
      << r.output;
  auto trace = rows(out);
  ASSERT_EQ(trace.size(), 1u);
  EXPECT_GT(trace[0][2], 1.0);  // mm
  r = run_railval(fmt::format(
      "critical-speed C70-empty --speed-kmh 36:108 --step-s 2e-3 -o '{}'", out.string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the run at 108.0 km/h left the contact tables before anything was "
                          "measured (flange climb, or a step too large): a smaller --step-s"),
            std::string::npos)
      << r.output;
  trace = rows(out);
  ASSERT_EQ(trace.size(), 1u);
  EXPECT_EQ(trace[0][3], 1.0);  // diverged
}

// A bracket whose top is stable: not found, said so with the advice, exit
// 1 (no result established), the speed tried kept in the trace.
TEST_F(CriticalSpeedCliTest, DisturbanceCriticalSpeedAboveTheBracketIsReported) {
  const auto out = dir_ / "trace.csv";
  const auto r = run_railval(fmt::format(
      "critical-speed C70-empty --method disturbance --speed-kmh 72:108 --distance-m 200 -o '{}'",
      out.string()));
  ASSERT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("not found in the bracket"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no critical speed established: stable at the top of the bracket, "
                          "108.0 km/h: raise it"),
            std::string::npos)
      << r.output;
  const auto trace = rows(out);
  ASSERT_EQ(trace.size(), 1u);
  EXPECT_LT(trace[0][2], 0.3);  // mm: a tenth of the 3 mm kick
}

// --check-step and --check-start on the reference vehicle on DYTSI's table
// (its ~7 mm flange-contact cycle; the study in step_convergence_test.cpp):
// from 5 mm at 432 km/h (the 120 m/s start; from 259.2 km/h neither
// 5 nor 10 mm reaches the cycle) it lives down to 223.2 km/h at 5e-5 s and
// dies at 216 km/h; the two decisive speeds rerun at 2.5e-5 s keep their
// verdicts and the cycle moves by less than 5 % (the study: 2.6 %), so the
// verdict is "converged" and the exit status 0; --check-start repeats the
// search from 2.5 mm. The exit status follows the printed verdicts.
TEST_F(CriticalSpeedCliTest, CheckStepAndStartSayWhetherTheResultHoldsLong) {
  const auto r = run_railval(
      "critical-speed reference-vehicle-dytsi-table --speed-kmh 200:432 --kick-mm 5 "
      "--check-step --check-start");
  const bool step_ok = r.output.find("step check: converged within") != std::string::npos;
  const bool start_ok = r.output.find("start check: the same from both starts") != std::string::npos;
  EXPECT_NE(r.output.find("the cycle from a 5 mm kick of every wheelset at 432.0 km/h"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(step_ok) << r.output;
  EXPECT_NE(r.output.find("at 5e-05 s: 223.2 km/h alive"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at 2.5e-05 s: 223.2 km/h alive"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("216.0 km/h dead"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("start check: "), std::string::npos) << r.output;
  EXPECT_EQ(r.exit_code, step_ok && start_ok ? 0 : 1) << r.output;
  if (!start_ok) {
    EXPECT_NE(r.output.find("critical speed not established: the result depends on the start"),
              std::string::npos)
        << r.output;
  }
}

// From 5 mm at 504 km/h (140 m/s) at 1e-4 s the search stays on a smaller
// ~3 mm cycle that dies below 324 km/h, while from 2.5 mm it lands on the
// 7 mm flange-contact cycle down to 223.2 km/h (the study's figure at every
// converged step): --check-start reports both and the command exits 1
// rather than giving one number. The step check alone cannot see it (both
// steps, from the same entry state, agree on the smaller cycle).
TEST_F(CriticalSpeedCliTest, CheckStartReportsTwoAttractorsLong) {
  const auto r = run_railval(
      "critical-speed reference-vehicle-dytsi-table --speed-kmh 200:504 --kick-mm 5 "
      "--step-s 1e-4 --check-start");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("start check: depends on the start (from a 5 mm kick at 504.0 km/h: "
                          "324.0 km/h; from 2.5 mm: 223.2 km/h)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("critical speed not established: the result depends on the start"),
            std::string::npos)
      << r.output;
}

TEST_F(CriticalSpeedCliTest, BadOptionsAndVehiclesExitTwoAndWriteNothing) {
  const auto out = dir_ / "trace.csv";
  const std::string o = fmt::format(" -o '{}'", out.string());
  auto r = run_railval("critical-speed no-such-car" + o);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("C70-empty"), std::string::npos) << r.output;  // lists the names
  r = run_railval("critical-speed C70-empty --method eigen" + o);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--method"), std::string::npos) << r.output;
  r = run_railval("critical-speed C70-empty --kick-mm 0" + o);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--kick-mm"), std::string::npos) << r.output;
  // 1e6 mm: off the contact tables (+-16 mm) before the first step.
  r = run_railval("critical-speed C70-empty --kick-mm 1e6" + o);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--kick-mm: expected a kick inside the contact tables' lateral range "
                          "(below 16 mm), got 1e+06 mm"),
            std::string::npos)
      << r.output;
  r = run_railval("critical-speed C70-empty --speed-kmh 0:100" + o);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--speed-kmh"), std::string::npos) << r.output;
  r = run_railval("critical-speed C70-empty --run-s 1" + o);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--run-s"), std::string::npos) << r.output;
  // The checks need a time step and, for --check-start, a start.
  r = run_railval("critical-speed C70-empty --method linear --check-step" + o);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--check-step: the linear method has no time step"), std::string::npos)
      << r.output;
  r = run_railval("critical-speed C70-empty --method disturbance --check-start" + o);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--check-start: only the limit-cycle search"), std::string::npos)
      << r.output;
  r = run_railval("critical-speed C70-empty --check-tolerance-pct 2" + o);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--check-tolerance-pct: only with --check-step"), std::string::npos)
      << r.output;
  r = run_railval("critical-speed C70-empty --check-step --check-tolerance-pct -1" + o);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--check-tolerance-pct"), std::string::npos) << r.output;
  r = run_railval(fmt::format("critical-speed '{}'", (dir_ / "missing.toml").string()) + o);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("missing.toml"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(files_in_dir(), 0u);
  // The trace may not overwrite the vehicle file it reads.
  const auto vehicle = write("car.toml", "name = \"x\"\n");
  r = run_railval(fmt::format("critical-speed '{}' -o '{}'", vehicle.string(), vehicle.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("car.toml"), std::string::npos) << r.output;
}

}  // namespace
