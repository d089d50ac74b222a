// End-to-end checks of `railval simulate`: the shipped library lists, a
// short run writes a record that `railval assess` judges, and bad cases or
// failed runs exit non-zero without leaving an output behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numeric>
#include <regex>
#include <string>

#include "cli_test_support.hpp"
#include "railval/acquisition/record_io.hpp"

namespace {

using railval::test::run_railval;

class SimulateCliTest : public railval::test::ScratchDirTest {
 protected:
  SimulateCliTest() : ScratchDirTest("simulate_cli_") {}

  // The reference vehicle over `seconds` at 80 km/h on FRA class 6.
  std::string short_case(double seconds, const std::string& extra_run = "") const {
    return fmt::format(R"(title = "test run"
vehicle = "reference-vehicle"
[run]
duration_s = {}
step_s = 1e-4
output_interval_s = 1e-3
start_m = 20.0
{}
[speed]
kmh = 80.0
[irregularities]
source = "fra"
fra_class = 6
fade_in_m = 20.0
)",
                       seconds, extra_run);
  }
};

TEST_F(SimulateCliTest, ListsTheShippedVehicles) {
  const auto r = run_railval("simulate --list-vehicles");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("CRH380B"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("reference-vehicle"), std::string::npos) << r.output;
}

TEST_F(SimulateCliTest, ShortRunIsAssessedLikeAFieldRecord) {
  // 20 s: GB/T 5599-1985's Sperling window is 18 s.
  const auto case_file = write("case.toml", short_case(20.0));
  const auto out = dir_ / "run.csv";
  const auto r =
      run_railval(fmt::format("simulate '{}' -o '{}'", case_file.string(), out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Off a terminal (here a pipe), a start line, progress lines and an end line.
  EXPECT_NE(r.output.find("simulate: started\n"), std::string::npos) << r.output;
  // (the run reports every few simulated seconds: a line per tenth reached)
  EXPECT_TRUE(std::regex_search(r.output, std::regex("\nsimulate: +[1-9]0 %  [0-9.]+ s of 20 s "
                                                     "simulated, [0-9.]+x real time")))
      << r.output;
  EXPECT_NE(r.output.find("simulate: done in "), std::string::npos) << r.output;
  const railval::acquisition::Record record = railval::acquisition::read_record(out);
  ASSERT_EQ(record.rows(), 20001u);  // 0..20 s at 1 kHz
  // The wheel loads carry the weight on average (the reference vehicle's
  // 54 313.8 kg of DYTSI's CooperriderOrthogonalModel): 1 % (class-6 irregularities move
  // the sum by the bodies' vertical accelerations, which average out).
  double total = 0.0;
  for (int w = 1; w <= 4; ++w)
    for (char side : {'L', 'R'}) {
      const auto& p = record.column(fmt::format("W{}.{}.P_kN", w, side));
      total += std::accumulate(p.begin(), p.end(), 0.0) / p.size();
    }
  EXPECT_NEAR(total, 54313.8 * 9.80665e-3, 0.01 * 54313.8 * 9.80665e-3);
  const auto indices = dir_ / "indices.csv";
  const auto a =
      run_railval(fmt::format("assess '{}' --standard gb5599-1985 "
                              "--static-axle-load-kN 133.2 -o '{}'",
                              out.string(), indices.string()));
  EXPECT_EQ(a.exit_code, 0) << a.output;
  EXPECT_TRUE(std::filesystem::exists(indices));
  EXPECT_NE(a.output.find("derailment"), std::string::npos) << a.output;
}

TEST_F(SimulateCliTest, BadCasesNameFileAndKeyAndWriteNothing) {
  const auto out = dir_ / "run.h5";
  std::string text = short_case(1.0);
  text.replace(text.find("reference-vehicle"), 17, "no-such-car");
  auto r = run_railval(
      fmt::format("simulate '{}' -o '{}'", write("a.toml", text).string(), out.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("a.toml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("CRH380B"), std::string::npos) << r.output;  // lists the names there are

  r = run_railval(fmt::format("simulate '{}' -o '{}'",
                              write("b.toml", short_case(1.0, "duraton_s = 3.0")).string(),
                              out.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("run.duraton_s"), std::string::npos) << r.output;

  r = run_railval(fmt::format("simulate '{}' -o '{}'", write("c.toml", short_case(-1.0)).string(),
                              out.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("run.duration_s"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(SimulateCliTest, DivergedRunExitsNonZeroWithoutOutput) {
  // A wagon held back by 300 kN from 10 km/h falls below 3.6 km/h within a
  // second, where the creep laws lose meaning: the run must stop and say
  // where. (A too large step is no way to it any more: the vehicles'
  // substeps keep within their creep time constant, up to 100.)
  const std::string text = R"(title = "held back"
formation = "C70-loaded"
[run]
duration_s = 5.0
step_s = 2e-4
output_interval_s = 1e-2
start_m = 20.0
[speed]
kmh = 10.0
[[external_force]]
vehicle = 0
force_kN = -300.0
)";
  const auto out = dir_ / "run.csv";
  const auto r = run_railval(
      fmt::format("simulate '{}' -o '{}'", write("d.toml", text).string(), out.string()));
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("simulation stopped at t ="), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(files_in_dir(), 1u);  // the case file only: no temporary left
}

TEST_F(SimulateCliTest, CheckStepPrintsAVerdictAndExitsByIt) {
  // 1 s of the reference vehicle at 1e-4 s; the check reruns it at 5e-5 s
  // (and 2.5e-5 s when they differ), seconds in all.
  const auto case_file = write("case.toml", short_case(1.0));
  const auto out = dir_ / "run.csv";
  const auto check = dir_ / "check.csv";
  const auto r = run_railval(fmt::format("simulate '{}' -o '{}' --check-step --check-output '{}'",
                                         case_file.string(), out.string(), check.string()));
  std::smatch verdict;
  ASSERT_TRUE(std::regex_search(r.output, verdict, std::regex("step check: ([^\n]*)\n")))
      << r.output;
  fmt::print("[figure] reference vehicle, class 6, 80 km/h, 0-1 s: {}\n", verdict[1].str());
  const bool converged = verdict[1].str().starts_with("converged within ");
  EXPECT_EQ(r.exit_code, converged ? 0 : 1) << r.output;
  if (!converged) {
    EXPECT_NE(r.output.find("step check failed: "), std::string::npos) << r.output;
    EXPECT_TRUE(std::regex_search(verdict[1].str(),
                                  std::regex("^(step too large for this case: use 5e-05 s|not "
                                             "converged down to 2.5e-05 s)")))
        << verdict[1].str();
  }
  EXPECT_NE(r.output.find("check at 5e-05 s: started"), std::string::npos) << r.output;
  // The record is written either way: the run is valid at the case's step.
  EXPECT_EQ(railval::acquisition::read_record(out).rows(), 1001u);
  std::ifstream csv(check);
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  EXPECT_EQ(header,
            "position,vehicle,index,unit,value_at_step,value_at_half_step,value_at_quarter_step,"
            "change_pct,change_pct_half_to_quarter");
  EXPECT_EQ(first.rfind("0,reference-vehicle,derailment_coefficient,-,", 0), 0u) << first;

  // A tolerance below any change the halved step makes (a millionth of a
  // per cent: the runs differ at least in rounding) fails the check: exit
  // 1, the record still written, the h/4 column filled.
  std::filesystem::remove(out);
  const auto strict = run_railval(fmt::format(
      "simulate '{}' -o '{}' --check-step --check-tolerance-pct 1e-6 --check-output '{}'",
      case_file.string(), out.string(), check.string()));
  EXPECT_EQ(strict.exit_code, 1) << strict.output;
  EXPECT_NE(strict.output.find("step check failed: "), std::string::npos) << strict.output;
  EXPECT_NE(strict.output.find("check at 2.5e-05 s: started"), std::string::npos) << strict.output;
  EXPECT_EQ(railval::acquisition::read_record(out).rows(), 1001u);
  std::ifstream strict_csv(check);
  std::getline(strict_csv, header);
  std::getline(strict_csv, first);
  EXPECT_TRUE(std::regex_match(first, std::regex("0,reference-vehicle,derailment_coefficient,-,"
                                                 "[^,]+,[^,]+,[^,]+,[^,]+,[^,]+")))
      << first;
}

TEST_F(SimulateCliTest, CheckOptionsAreRefusedNamingTheOption) {
  const auto case_file = write("case.toml", short_case(1.0));
  const auto out = dir_ / "run.csv";
  const auto simulate = [&](const std::string& extra) {
    return run_railval(
        fmt::format("simulate '{}' -o '{}' {}", case_file.string(), out.string(), extra));
  };
  for (const char* bad : {"--check-step --check-window 0.5:2",    // beyond the 1 s run
                          "--check-step --check-window -1:0.5",   // before its start
                          "--check-step --check-window 0.8:0.2",  // empty
                          "--check-step --check-window 0.2",      // not T0:T1
                          "--check-window 0:0.5"}) {              // without --check-step
    const auto r = simulate(bad);
    EXPECT_EQ(r.exit_code, 2) << bad << "\n" << r.output;
    EXPECT_NE(r.output.find("--check-window"), std::string::npos) << bad << "\n" << r.output;
  }
  auto r = simulate("--check-output x.csv");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--check-output"), std::string::npos) << r.output;
  r = simulate("--check-step --check-tolerance-pct 0");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--check-tolerance-pct"), std::string::npos) << r.output;
  // The check's output is guarded like -o: not the record, not an input.
  r = simulate(fmt::format("--check-step --check-output '{}'", out.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--check-output"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(files_in_dir(), 1u);  // the case only
}

}  // namespace
