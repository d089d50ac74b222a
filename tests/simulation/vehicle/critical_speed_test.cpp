// Tests the stability analyses on the reference vehicle of the library
// (DYTSI's CooperriderOrthogonalModel, D. Bigoni, DTU): the eigenvalue critical speed against the
// nonlinear model's own response to a small kick on either side of it, and
// the hunting search's figures.
#include "railval/simulation/vehicle/critical_speed.hpp"

#include <gtest/gtest.h>

#include <limits>

#include <cmath>
#include <cstdio>

#include "railval/simulation/vehicle/model_library.hpp"
#include "railval/simulation/vehicle/static_equilibrium.hpp"
#include "railval/simulation/vehicle/static_preload.hpp"

namespace railval::simulation::vehicle {
namespace {

const VehicleType& reference_vehicle() {
  static ContactTableCache cache;
  static const VehicleType v =
      load_vehicle_type(RAILVAL_VEHICLES_DIR "/reference_dytsi.toml", cache);
  return v;
}

// The same vehicle on DYTSI's own single-point contact table.
const VehicleType& reference_vehicle_on_dytsi_table() {
  static ContactTableCache cache;
  VehicleOverrides overrides;
  overrides.single_point_table = RAILVAL_CONTACT_TABLES_DIR "/RSGEO_S1002_UIC60_1in40.dat";
  static const VehicleType v =
      load_vehicle_type(RAILVAL_VEHICLES_DIR "/reference_dytsi.toml", cache, overrides);
  return v;
}

// Largest |lateral displacement| of any wheelset from its equilibrium in the
// second and in the last second of a run of `seconds` from a kick of every
// wheelset by `kick`, at `speed`.
struct KickResponse {
  double early = 0.0, late = 0.0;  // m
};
KickResponse kick_response(const VehicleType& vehicle, double speed, double kick,
                           double seconds = 4.0) {
  VehicleState state(vehicle);
  VehicleWorkspace ws(vehicle);
  state.motion = {0.0, speed, 0.0};
  const TrackInput track;
  const VehicleInputs inputs;
  EXPECT_TRUE(solve_static_equilibrium(vehicle, track, inputs, state, ws).converged);
  const Eigen::VectorXd centre = state.q;
  for (const WheelsetSpec& w : vehicle.wheelsets) state.q[kBodyDofs * w.body + kY] += kick;
  initialise_accelerations(vehicle, track, inputs, state, ws);
  const double dt = 1e-4;
  const int steps = static_cast<int>(std::lround(seconds / dt));
  KickResponse r;
  for (int k = 1; k <= steps; ++k) {
    integrate_step(Integrator::kZhai, vehicle, track, inputs, state, ws, dt);
    double d = 0.0;
    for (const WheelsetSpec& w : vehicle.wheelsets) {
      const Eigen::Index y = kBodyDofs * w.body + kY;
      d = std::max(d, std::abs(state.q[y] - centre[y]));
    }
    if (k * dt > 1.0 && k * dt <= 2.0) r.early = std::max(r.early, d);
    if (k * dt > seconds - 1.0) r.late = std::max(r.late, d);
  }
  return r;
}

TEST(CriticalSpeedTest, LinearCriticalSpeedSeparatesDecayFromGrowth) {
  const CriticalSpeedSummary linear = linear_critical_speed(reference_vehicle());
  ASSERT_TRUE(linear.found);
  std::printf("[figure] %s\n", linear.brief("linear").c_str());
  // A 0.01 mm kick stays well inside the +-0.25 mm where the S1002/UIC60
  // contact is smooth, so the nonlinear model must behave as the linear
  // one: 15 % below the critical speed it decays, 15 % above it grows (the
  // growth rate there is ~0.7 1/s: x e^2 or more over 3 s).
  const double kick = 1e-5;
  const double below = kick_response(reference_vehicle(), 0.85 * linear.speed, kick).late;
  const double above = kick_response(reference_vehicle(), 1.15 * linear.speed, kick).late;
  std::printf("[figure] 0.01 mm kick after 3-4 s: %.4f mm at %.1f m/s, %.4f mm at %.1f m/s\n",
              below * 1e3, 0.85 * linear.speed, above * 1e3, 1.15 * linear.speed);
  EXPECT_LT(below, kick);
  EXPECT_GT(above, 2.0 * kick);
}

// On DYTSI's table: the static loads carry the weight (0.1 %, as for the
// profile table) and equal DYTSI's 66.6 kN per wheel (its
// 54 313.8 kg / 8; 0.1 % covers the printed digits), and the linearised
// model again separates decay from growth of a small kick. The kick is
// 0.01 mm as above: the file's rows are 0.01 mm apart and smooth over the
// tread, so the linearisation holds there too. The growth rate 15 % above
// the critical speed is lower than on the profile table (~0.5 1/s against
// ~1 1/s) and a decaying mode of the other bogie beats with it for the
// first seconds, so the runs last 10 s and growth is judged as the last
// second's amplitude over the second's: > 3 (e^(0.5 x 8) ~ 50 expected),
// decay as the last second's below the kick.
TEST(CriticalSpeedTest, OnTheDytsiTableTheLinearCriticalSpeedSeparatesDecayFromGrowth) {
  const VehicleType& vehicle = reference_vehicle_on_dytsi_table();
  VehicleState state(vehicle);
  VehicleWorkspace ws(vehicle);
  state.motion.speed = 10.0;
  ASSERT_TRUE(
      solve_static_equilibrium(vehicle, TrackInput{}, VehicleInputs{}, state, ws).converged);
  const double weight = vehicle.total_mass() * kGravity;
  double sum = 0.0;
  for (const WheelForces& w : ws.wheels) {
    sum += w.vertical;
    EXPECT_NEAR(w.vertical, 66.6e3, 0.001 * 66.6e3);
  }
  EXPECT_NEAR(sum, weight, 1e-3 * weight);
  const CriticalSpeedSummary linear = linear_critical_speed(vehicle);
  ASSERT_TRUE(linear.found);
  std::printf("[figure] DYTSI table: %s\n", linear.brief("linear").c_str());
  const double kick = 1e-5;
  const KickResponse below = kick_response(vehicle, 0.85 * linear.speed, kick, 10.0);
  const KickResponse above = kick_response(vehicle, 1.15 * linear.speed, kick, 10.0);
  std::printf(
      "[figure] DYTSI table, 0.01 mm kick, in the 2nd and 10th s: %.4f, %.4f mm at %.1f m/s; "
      "%.4f, %.4f mm at %.1f m/s\n",
      below.early * 1e3, below.late * 1e3, 0.85 * linear.speed, above.early * 1e3, above.late * 1e3,
      1.15 * linear.speed);
  EXPECT_LT(below.late, kick);
  EXPECT_GT(above.late, 3.0 * above.early);
}

TEST(CriticalSpeedTest, HuntingCycleFollowedDownInSpeed) {
  CriticalSpeedOptions options;
  options.speed_max = 67.0;  // m/s, above the linear critical speed (53.9 m/s)
  options.speed_min = 40.0;
  const CriticalSpeedSummary s = nonlinear_critical_speed(reference_vehicle(), options);
  std::printf("[figure] %s\n", s.brief("nonlinear").c_str());
  for (const auto& [speed, amplitude] : s.trace)
    std::printf("[figure]   %.1f m/s: amplitude %.3f mm\n", speed, amplitude * 1e3);
  ASSERT_TRUE(s.found);
  // The search stops at the first speed whose cycle is below the hunting
  // threshold, and every speed above it carries a cycle above it.
  ASSERT_GE(s.trace.size(), 2u);
  EXPECT_LT(s.trace.back().second, options.alive_amplitude);
  for (std::size_t i = 0; i + 1 < s.trace.size(); ++i)
    EXPECT_GE(s.trace[i].second, options.alive_amplitude);
  EXPECT_GT(s.frequency_hz, 0.0);
}

}  // namespace
}  // namespace railval::simulation::vehicle

namespace railval::simulation::vehicle {
namespace {

// Tests that the trace prints a speed grid's km/h as written: 96 m/s is
// 345.6 km/h, which 96 x 3.6 in doubles gives as 345.59999999999997; the
// grid max - i step (not a running difference) and km/h to 1e-9 km/h.
TEST(CriticalSpeedTrace, SpeedsPrintAsTheGridWasWritten) {
  CriticalSpeedSummary s;
  s.trace = {{96.0, 1e-3}, {360.0 / 3.6 - 3 * (1.2 / 3.6), 2e-3}};
  const std::string csv = critical_speed_trace_csv(s, false);
  EXPECT_NE(csv.find("\n345.6,96,1,0\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n356.4,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("99999"), std::string::npos) << csv;
}

// Tests that a hunting frequency that could not be measured (fewer than two
// cycles in the judged second: NaN) is said so, never printed as 0.00 Hz.
TEST(CriticalSpeedTrace, AnUnmeasuredFrequencyIsNotPrintedAsZero) {
  CriticalSpeedSummary s;
  s.found = true;
  s.speed = 40.0;
  s.frequency_hz = std::numeric_limits<double>::quiet_NaN();
  const std::string brief = s.brief("limit-cycle");
  EXPECT_EQ(brief.find("0.00 Hz"), std::string::npos) << brief;
  EXPECT_NE(brief.find("hunting frequency not measured"), std::string::npos) << brief;
  s.frequency_hz = 2.5;
  EXPECT_NE(s.brief("limit-cycle").find("hunting 2.50 Hz"), std::string::npos);
}

}  // namespace
}  // namespace railval::simulation::vehicle
