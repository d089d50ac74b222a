// Step convergence of the critical-speed searches (issue 19): every library
// vehicle's hunting cycle with flange contact and its critical speeds from
// the limit-cycle and the disturbance searches, with Zhai's method at 2e-4,
// 1e-4, 5e-5 and 2.5e-5 s against RK4 at 2.5e-5 s (fourth order: at this
// step its cycle agrees with RK4 at 1.25e-5 s within 1 % on the reference
// vehicle, docs/validation.md), each search as `railval critical-speed` runs
// it by default. The tables of docs/validation.md, "Step convergence of
// nonlinear results", are these tests' [figure] lines.
//  - Study (label extended, minutes per vehicle): every step, checked at the
//    commands' default step against RK4.
//  - At the default step (label long): the search, then its decisive speeds
//    at half the step (critical_speed_step_check.hpp) must agree.
#include "railval/simulation/vehicle/critical_speed_step_check.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "railval/simulation/vehicle/model_library.hpp"
#include "railval/simulation/vehicle/vehicle_stepping.hpp"

namespace railval::simulation::vehicle {
namespace {

constexpr double kKmh = 1.0 / 3.6;
// `railval critical-speed`'s default step, chosen from these tables.
constexpr double kDefaultStep = 5e-5;

struct StudyVehicle {
  const char* file;
  const char* name;
  double top_kmh = 360.0;  // the limit-cycle search's start (the command's default)
  double kick_mm = 10.0;
};

const VehicleType& vehicle(const StudyVehicle& v) {
  static ContactTableCache cache;
  static std::map<std::string, VehicleType> built;
  auto it = built.find(v.file);
  if (it == built.end())
    it = built.emplace(v.file, load_vehicle_type(std::string(RAILVAL_VEHICLES_DIR "/") + v.file, cache))
             .first;
  return it->second;
}

// The command's defaults: limit cycle from every wheelset 10 mm off at
// 360 km/h, down in 7.2 km/h steps of 6 s; disturbance 3 mm on W1, 600 m per
// speed, 36-360 km/h, bisection to 0.25 m/s.
CriticalSpeedOptions limit_cycle_options(const StudyVehicle& v, double step,
                                         Integrator integrator) {
  CriticalSpeedOptions o;
  o.speed_min = 36 * kKmh;
  o.speed_max = v.top_kmh * kKmh;
  o.kick = v.kick_mm * 1e-3;
  o.speed_step = 7.2 * kKmh;
  o.run_time = 6.0;
  o.step = step;
  o.integrator = integrator;
  return o;
}
DisturbanceOptions disturbance_options(double step, Integrator integrator) {
  DisturbanceOptions o;
  o.speed_min = 36 * kKmh;
  o.speed_max = 360 * kKmh;
  o.step = step;
  o.integrator = integrator;
  return o;
}

struct StepFigures {
  CriticalSpeedSummary limit, disturbance;
};

// The cycle the limit-cycle search met at `speed` (NaN amplitude when it
// did not reach that speed alive).
CycleResponse cycle_at(const CriticalSpeedSummary& s, double speed) {
  for (std::size_t i = 0; i < s.trace.size(); ++i)
    if (std::abs(s.trace[i].first - speed) < 1e-9) return s.cycles[i];
  CycleResponse none;
  none.amplitude = none.frequency_hz = std::nan("");
  return none;
}

// The verdict's logic on made-up runs (no simulation): h and h/2 agree ->
// converged; they disagree but h/2 and h/4 agree -> "use h/2"; else not
// converged. A 4 % move is within 5 %, a verdict change is never.
TEST(StepVerdict, ConvergedUseHalfOrNotConverged) {
  const double nan = std::nan("");
  const auto run = [&](double step, bool alive, double amplitude_mm) {
    return StepRun{step, {{30.0, alive, amplitude_mm * 1e-3, alive ? 2.0 : nan},
                          {28.0, false, 0.3e-3, nan}}};
  };
  SearchStepCheck c = judge_step_runs({run(1e-4, true, 7.0), run(5e-5, true, 7.28)}, 0.05, true);
  EXPECT_TRUE(c.converged);
  EXPECT_NEAR(c.change, 0.04, 1e-12);
  EXPECT_EQ(c.verdict.rfind("converged within 4 % (0.0001 s against 5e-05 s;", 0), 0u) << c.verdict;
  c = judge_step_runs({run(1e-4, true, 7.0), run(5e-5, true, 8.0)}, 0.05, true);
  EXPECT_FALSE(c.converged);  // 14 %
  EXPECT_FALSE(c.recommended_step.has_value());
  c = judge_step_runs({run(1e-4, false, 0.5), run(5e-5, true, 7.3), run(2.5e-5, true, 7.4)}, 0.05,
                      true);
  EXPECT_FALSE(c.verdicts_agree);
  ASSERT_TRUE(c.recommended_step.has_value());
  EXPECT_EQ(*c.recommended_step, 5e-5);
  EXPECT_EQ(c.verdict.rfind("step too large for this case: use 5e-05 s", 0), 0u) << c.verdict;
  c = judge_step_runs({run(1e-4, false, 0.5), run(5e-5, true, 7.3), run(2.5e-5, false, 0.4)},
                      0.05, true);
  EXPECT_FALSE(c.recommended_step.has_value());
  EXPECT_EQ(c.verdict.rfind("not converged down to 2.5e-05 s", 0), 0u) << c.verdict;
  EXPECT_THROW(judge_step_runs({run(1e-4, true, 7.0)}, 0.05, true), std::invalid_argument);
  // A disturbance search: its verdicts alone decide (the 14 % is reported).
  c = judge_step_runs({run(1e-4, true, 7.0), run(5e-5, true, 8.0)}, 0.05, false);
  EXPECT_TRUE(c.converged);
  EXPECT_EQ(c.verdict.rfind("converged: every decisive speed keeps its verdict", 0), 0u)
      << c.verdict;
}

// A living cycle is at least the alive amplitude and comes back through its
// band: W1 drifting 2 mm with no upward passage in the last second is not
// a cycle, nor is a run that left its contact table.
TEST(CycleAlive, ADriftOrADivergedRunIsNoCycle) {
  CycleResponse r;
  r.amplitude = 2e-3;
  r.passages = 0;
  EXPECT_FALSE(r.alive(1e-3));
  r.passages = 1;
  EXPECT_TRUE(r.alive(1e-3));
  EXPECT_FALSE(r.alive(3e-3));
  r.diverged = true;
  EXPECT_FALSE(r.alive(1e-3));
}

class StepConvergence : public ::testing::TestWithParam<StudyVehicle> {};
class StepConvergenceAtDefault : public ::testing::TestWithParam<StudyVehicle> {};

TEST_P(StepConvergence, StudyAgainstRungeKutta) {
  const VehicleType& v = vehicle(GetParam());
  struct Column {
    double step;
    Integrator integrator;
    const char* label;
  };
  const Column columns[] = {{2.5e-5, Integrator::kRungeKutta4, "RK4 2.5e-5"},
                            {2e-4, Integrator::kZhai, "Zhai 2e-4"},
                            {1e-4, Integrator::kZhai, "Zhai 1e-4"},
                            {5e-5, Integrator::kZhai, "Zhai 5e-5"},
                            {2.5e-5, Integrator::kZhai, "Zhai 2.5e-5"}};
  std::vector<StepFigures> figures;
  for (const Column& c : columns) {
    StepFigures f;
    f.limit = nonlinear_critical_speed(v, limit_cycle_options(GetParam(), c.step, c.integrator));
    f.disturbance = disturbance_critical_speed(v, disturbance_options(c.step, c.integrator));
    figures.push_back(std::move(f));
  }
  // The cycle is compared two speed steps above the reference's critical
  // speed: where it lives clearly at every step that keeps it.
  const StepFigures& ref = figures[0];
  const double test_speed = ref.limit.found ? ref.limit.speed + 2 * 7.2 * kKmh : std::nan("");
  for (std::size_t i = 0; i < figures.size(); ++i) {
    const StepFigures& f = figures[i];
    const CycleResponse c = cycle_at(f.limit, test_speed);
    const auto speed = [](const CriticalSpeedSummary& r, const char* otherwise) {
      return r.found ? fmt::format("{:.1f} km/h ({:.2f} Hz)", r.speed * 3.6, r.frequency_hz)
                     : std::string(otherwise);
    };
    std::printf(
        "[figure] %s | %s | limit cycle %s | cycle at %.1f km/h: %.2f mm, %.2f Hz "
        "| disturbance %s | %.0f + %.0f s simulated, %.1f + %.1f s wall\n",
        v.name.c_str(), columns[i].label, speed(f.limit, "none found").c_str(), test_speed * 3.6,
        c.amplitude * 1e3, c.frequency_hz, speed(f.disturbance, "stable at the top").c_str(),
        f.limit.simulated_seconds, f.disturbance.simulated_seconds, f.limit.wall_seconds,
        f.disturbance.wall_seconds);
  }
  // At the default step: the limit-cycle critical speed within one speed
  // step of RK4's (the search's resolution), the cycle's amplitude and
  // frequency within 5 % (the --check-step tolerance), the disturbance
  // critical speed within two bisection tolerances (0.5 m/s).
  const StepFigures& d = figures[3];
  ASSERT_EQ(columns[3].step, kDefaultStep);
  ASSERT_TRUE(ref.limit.found) << "RK4: no limit cycle";
  ASSERT_TRUE(d.limit.found);
  EXPECT_NEAR(d.limit.speed, ref.limit.speed, 7.2 * kKmh + 1e-9);
  const CycleResponse a = cycle_at(ref.limit, test_speed), b = cycle_at(d.limit, test_speed);
  EXPECT_NEAR(b.amplitude, a.amplitude, 0.05 * a.amplitude);
  if (!std::isnan(a.frequency_hz)) {
    EXPECT_NEAR(b.frequency_hz, a.frequency_hz, 0.05 * a.frequency_hz);
  }
  EXPECT_EQ(d.disturbance.found, ref.disturbance.found);
  if (ref.disturbance.found) {
    EXPECT_NEAR(d.disturbance.speed, ref.disturbance.speed, 0.5 + 1e-9);
  }
}

// At the default step the search's result holds at half the step: its
// decisive speeds keep their verdicts and the cycle there moves by less
// than the --check-step tolerance of 5 %.
TEST_P(StepConvergenceAtDefault, HalfTheStepKeepsTheResult) {
  const VehicleType& v = vehicle(GetParam());
  const CriticalSpeedOptions lo = limit_cycle_options(GetParam(), kDefaultStep, Integrator::kZhai);
  const CriticalSpeedSummary limit = nonlinear_critical_speed(v, lo);
  ASSERT_TRUE(limit.found) << limit.brief("limit-cycle");
  const SearchStepCheck lc = check_limit_cycle_step(v, lo, limit, 0.05);
  std::printf("[figure] %s: %s\n[figure] %s: limit-cycle step check: %s\n", v.name.c_str(),
              limit.brief("limit-cycle").c_str(), v.name.c_str(), lc.verdict.c_str());
  EXPECT_TRUE(lc.converged) << lc.verdict;
  const DisturbanceOptions d = disturbance_options(kDefaultStep, Integrator::kZhai);
  const CriticalSpeedSummary dist = disturbance_critical_speed(v, d);
  if (!dist.found) {
    // Stable at the top of the bracket (the study: at every step): so it
    // stays at half the step.
    ASSERT_EQ(dist.trace.size(), 1u) << "the bisection stops at a stable top";
    DisturbanceOptions half = d;
    half.step = kDefaultStep / 2;
    const DisturbanceResponse top = disturbance_response(v, d.speed_max, half);
    std::printf("[figure] %s: a 3 mm kick decays at 360 km/h at %g s (%.4f mm) and %g s (%.4f mm)\n",
                v.name.c_str(), d.step, dist.trace[0].second * 1e3, half.step,
                top.amplitude * 1e3);
    EXPECT_FALSE(top.unstable(d));
    EXPECT_LT(dist.trace[0].second, d.decayed_fraction * d.kick);
    return;
  }
  const SearchStepCheck dc = check_disturbance_step(v, d, dist, 0.05);
  std::printf("[figure] %s: %s\n[figure] %s: disturbance step check: %s\n", v.name.c_str(),
              dist.brief("disturbance").c_str(), v.name.c_str(), dc.verdict.c_str());
  EXPECT_TRUE(dc.converged) << dc.verdict;
}

// The issue's case: the reference vehicle on DYTSI's table, every wheelset
// kicked 5 mm at 120 m/s, 10 s, then 10 s at 70 m/s. Reached by that jump
// the 70 m/s outcome is a property of the start, not of the step: kicks
// 0.1 um apart land on the ~7.3 mm flange-contact cycle or on the
// equilibrium (< 0.1 mm) at 1e-4 s and at 5e-5 s alike (the 120 m/s motion
// is irregular, so any change of the trajectory, a step or a kick, picks
// one of the two basins at 70 m/s). Checked: among 8 kicks each step
// reaches both attractors.
struct JumpOutcome {
  int cycle = 0, rest = 0;
};
JumpOutcome jump_outcomes(const VehicleType& v, double step) {
  JumpOutcome out;
  for (int k = 0; k < 8; ++k) {
    VehicleState state(v);
    VehicleWorkspace ws(v);
    VehicleStart start;
    start.motion = {0.0, 120.0, 0.0};
    start.kick_every = 5e-3 + k * 1e-7;
    EXPECT_TRUE(start_vehicle(v, TrackInput{}, {}, start, state, ws).converged);
    CriticalSpeedOptions o;
    o.step = step;
    o.run_time = 10.0;
    CycleResponse r = limit_cycle_response(v, 120.0, o, state, ws);
    if (!r.diverged) r = limit_cycle_response(v, 70.0, o, state, ws);
    if (r.diverged) continue;
    if (r.amplitude > 5e-3) ++out.cycle;
    if (r.amplitude < 0.2e-3) ++out.rest;
  }
  return out;
}

TEST(StepConvergenceIssueCase, TheJumpFrom120To70MetresPerSecondIsDecidedByTheStart) {
  const VehicleType& v = vehicle({"reference_dytsi_table.toml", "ReferenceOnDytsiTable"});
  for (const double step : {1e-4, 5e-5}) {
    const JumpOutcome o = jump_outcomes(v, step);
    std::printf("[figure] jump 120 -> 70 m/s, 8 kicks 5 mm + k 0.1 um, Zhai %g s: %d on the "
                "cycle, %d at rest\n",
                step, o.cycle, o.rest);
    EXPECT_GE(o.cycle, 1) << step;
    EXPECT_GE(o.rest, 1) << step;
  }
}

// The same attractor, once reached, at every step: the cycle is followed
// down from 432 km/h at 5e-5 s to 259.2 km/h (7.2 km/h steps of 6 s, as the
// search does), and from that state on every step and RK4 at 2.5e-5 s
// carry it on at 259.2 and 252 km/h (70 m/s; Zhai's history restarted).
// The cycle at 70 m/s within 5 % (the --check-step tolerance) of RK4's in
// amplitude and frequency at every step the study calls converged for this
// vehicle (1e-4 to 2.5e-5 s; 2e-4 s loses the cycle in the study).
TEST(StepConvergenceIssueCase, TheCycleAt70MetresPerSecondIsTheSameAtEveryConvergedStep) {
  const StudyVehicle sv{"reference_dytsi_table.toml", "ReferenceOnDytsiTable", 432.0, 5.0};
  const VehicleType& v = vehicle(sv);
  CriticalSpeedOptions o = limit_cycle_options(sv, 5e-5, Integrator::kZhai);
  o.speed_min = 259.2 * kKmh;
  const CriticalSpeedSummary reached = nonlinear_critical_speed(v, o);
  ASSERT_TRUE(reached.found && reached.speed == o.speed_min) << reached.brief("limit-cycle");
  const auto cycle = [&](double step, Integrator integrator) {
    CriticalSpeedOptions c = o;
    c.step = step;
    c.integrator = integrator;
    VehicleState state = *reached.critical_entry;
    state.has_previous = false;
    VehicleWorkspace ws(v);
    limit_cycle_response(v, 259.2 * kKmh, c, state, ws);
    return limit_cycle_response(v, 70.0, c, state, ws);
  };
  const CycleResponse ref = cycle(2.5e-5, Integrator::kRungeKutta4);
  std::printf("[figure] cycle at 252 km/h, RK4 2.5e-5 s: %.3f mm, %.3f Hz\n",
              ref.amplitude * 1e3, ref.frequency_hz);
  ASSERT_GT(ref.amplitude, 5e-3);
  for (const double step : {1e-4, 5e-5, 2.5e-5}) {
    const CycleResponse c = cycle(step, Integrator::kZhai);
    std::printf("[figure] cycle at 252 km/h, Zhai %g s: %.3f mm, %.3f Hz\n", step,
                c.amplitude * 1e3, c.frequency_hz);
    EXPECT_NEAR(c.amplitude, ref.amplitude, 0.05 * ref.amplitude) << step;
    EXPECT_NEAR(c.frequency_hz, ref.frequency_hz, 0.05 * ref.frequency_hz) << step;
  }
}

const StudyVehicle kVehicles[] = {// Its ~1 mm wheelset cycle from the start validated in
                                  // critical_speed_test.cpp (5 mm at 70 m/s); from 10 mm at
                                  // 360 km/h no cycle is established (RK4).
                                  {"reference_dytsi.toml", "ReferenceVehicle", 252.0, 5.0},
                                  // The issue's start: 5 mm at 120 m/s (10 mm at 100 m/s leaves DYTSI's
                                  // +-17 mm table at RK4 and at Zhai 2e-4 s).
                                  {"reference_dytsi_table.toml", "ReferenceOnDytsiTable", 432.0, 5.0},
                                  {"crh380b.toml", "CRH380B"},
                                  {"hxd3.toml", "HXD3"},
                                  {"c70_loaded.toml", "C70Loaded"},
                                  {"c70_empty.toml", "C70Empty"}};
INSTANTIATE_TEST_SUITE_P(Library, StepConvergence, ::testing::ValuesIn(kVehicles),
                         [](const auto& info) { return std::string(info.param.name); });
// The wagons' default searches are checked in freight_wagon_test.cpp (the
// same searches, run there already), the DYTSI-table vehicle's through the
// command (CriticalSpeedCliTest.CheckStepAndStartSayWhetherTheResultHoldsLong).
INSTANTIATE_TEST_SUITE_P(Library, StepConvergenceAtDefault,
                         ::testing::Values(kVehicles[0], kVehicles[2], kVehicles[3]),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace railval::simulation::vehicle
