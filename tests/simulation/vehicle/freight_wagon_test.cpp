// Tests the three-piece-bogie wagons of the library (datasets/vehicles/
// c70_loaded.toml, c70_empty.toml): static loads, the wedges' normal force
// from the nest load and their Coulomb energy, steady curving on seed 001's
// R 600 m curve, and the disturbance critical speeds of loaded and empty.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "railval/simulation/vehicle/critical_speed.hpp"
#include "railval/simulation/vehicle/critical_speed_step_check.hpp"
#include "railval/simulation/vehicle/model_library.hpp"
#include "railval/simulation/vehicle/static_equilibrium.hpp"
#include "railval/simulation/vehicle/static_preload.hpp"
#include "railval/simulation/vehicle/suspension_forces.hpp"

namespace railval::simulation::vehicle {
namespace {

const VehicleType& wagon(bool loaded) {
  static ContactTableCache cache;
  static const VehicleType full = load_vehicle_type(RAILVAL_VEHICLES_DIR "/c70_loaded.toml", cache);
  static const VehicleType empty = load_vehicle_type(RAILVAL_VEHICLES_DIR "/c70_empty.toml", cache);
  return loaded ? full : empty;
}

const VehicleType& locomotive() {
  static ContactTableCache cache;
  static const VehicleType v = load_vehicle_type(RAILVAL_VEHICLES_DIR "/hxd3.toml", cache);
  return v;
}

// The freight vehicles by name: "loaded", "empty", "locomotive".
const VehicleType& freight(const std::string& which) {
  if (which == "locomotive") return locomotive();
  return wagon(which == "loaded");
}

const SuspensionElement& element(const VehicleType& v, const std::string& name) {
  for (const SuspensionElement& e : v.elements)
    if (e.name == name) return e;
  ADD_FAILURE() << "no element " << name;
  return v.elements.front();
}

double total_vertical(const VehicleWorkspace& ws) {
  double sum = 0.0;
  for (const WheelForces& w : ws.wheels) sum += w.vertical;
  return sum;
}

// s: the wagons' friction surfaces (v_reg 2 mm/s) need 5e-5 s for Zhai to
// stay within 1 % of RK4 (integrators_test.cpp); the locomotive shares it
// here for simplicity.
constexpr double kWagonStep = 5e-5;

class FreightWagonTest : public ::testing::TestWithParam<bool> {};  // loaded?
class FreightVehicleTest : public ::testing::TestWithParam<std::string> {};

TEST_P(FreightVehicleTest, StaticWheelLoadsCarryTheWeight) {
  const VehicleType& v = freight(GetParam());
  VehicleState state(v);
  VehicleWorkspace ws(v);
  state.motion.speed = 10.0;
  ASSERT_TRUE(solve_static_equilibrium(v, TrackInput{}, VehicleInputs{}, state, ws).converged);
  const double weight = v.total_mass() * kGravity;
  // 0.1 % (the figure). The wagon is symmetric and loads its 8
  // wheels alike (0.5 %); the locomotive's bogies have unequal axle
  // spacings (2250 + 2000 mm about the pivot), so only the sides share
  // alike there (0.1 %).
  EXPECT_NEAR(total_vertical(ws), weight, 1e-3 * weight);
  const double wheel = weight / static_cast<double>(ws.wheels.size());
  for (std::size_t i = 0; i < ws.wheels.size(); ++i) {
    if (GetParam() != "locomotive") {
      EXPECT_NEAR(ws.wheels[i].vertical, wheel, 0.005 * wheel);
    }
    if (i % 2 == 1) {
      EXPECT_NEAR(ws.wheels[i].vertical, ws.wheels[i - 1].vertical, 1e-3 * wheel);
    }
  }
  std::printf("[figure] %s: mass %.0f kg, wheel loads sum %.1f N, weight %.1f N, wheel %.1f N\n",
              v.name.c_str(), v.total_mass(), total_vertical(ws), weight, ws.wheels[0].vertical);
}

// The wedges' normal force follows the nest load: from the library's
// two-stage nest (k1 = 1.5 MN/m, k2 = 6 MN/m added beyond 35 mm) the static
// compression delta solves W = k1 delta (+ k2 (delta - 35 mm)), and per
// wedge N = [k_w1 (delta + 13 mm) + k_w2 max(0, delta - 35 mm)] / tan(45 deg)
// (the wedge springs' outer coils 13 mm taller, their inner coils engaging
// with the nest's). Then an imposed bolster bounce of A = 5 mm at 2 Hz
// dissipates 4 mu N (A - delta) per wedge within 5 % (the figure)
// on the library's stick-slip law (delta its presliding displacement; the
// steady second cycle, the anchors slipped after each step as a run does):
// N swings linearly with the bounce and
// the linear part cancels over a cycle while both stages stay engaged (the
// loaded inner coils have 21.5 mm in hand); the empty wagon's inner coils
// stay 6.9 mm short of engaging, so they add nothing.
TEST_P(FreightWagonTest, WedgeNormalForceFollowsTheNestLoad) {
  const VehicleType& v = wagon(GetParam());
  const SuspensionElement& front = element(v, "nest.B1.L.F");
  const SuspensionElement& back = element(v, "nest.B1.L.B");
  const SuspensionElement& inner = element(v, "nest_second_stage.B1.L");
  // Static nest load W: both halves plus the second stage's push at rest.
  ElementDeflection rest;
  const double load = front.preload.z() + back.preload.z() + element_force(inner, rest).z();
  const double k1 = 1.5e6, k2 = 6.0e6, engage = 0.035;
  const double delta = load / k1 <= engage ? load / k1 : (load + k2 * engage) / (k1 + k2);
  EXPECT_EQ(delta > engage, GetParam())
      << "the loaded nest works on both stages, the empty one not";
  const SuspensionElement& outer_coils = element(v, "wedge.B1.L.F");
  const SuspensionElement& inner_coils = element(v, "wedge_inner.B1.L.F");
  const double cot = 1.0 / std::tan(std::numbers::pi / 4);
  EXPECT_NEAR(outer_coils.normal_force, 0.21e6 * (delta + 0.013) * cot, 1e-3);
  EXPECT_NEAR(inner_coils.normal_force, 0.857e6 * (delta - engage) * cot, 1e-3);
  const double normal = outer_coils.normal_force + std::max(0.0, inner_coils.normal_force);
  // The nest load itself: a quarter of the carbody and half the bolster.
  const double carbody = v.bodies[0].mass, bolster = v.bodies[1].mass;
  EXPECT_NEAR(load, (carbody / 4 + bolster / 2) * kGravity, 1e-3 * load);

  const double a = 5e-3, f = 2.0, w = 2 * std::numbers::pi * f;
  ASSERT_TRUE(is_stick_slip(outer_coils) && is_stick_slip(inner_coils));
  const double travel = outer_coils.presliding_displacement;
  double energy = 0.0;
  const int n = 100000;
  Eigen::Vector3d outer_anchor = Eigen::Vector3d::Zero(), inner_anchor = outer_anchor;
  for (int k = 0; k < 2 * n; ++k) {
    const double t = (k + 0.5) / (f * n);
    ElementDeflection d;
    d.value.z() = a * std::sin(w * t);
    d.rate.z() = a * w * std::cos(w * t);
    if (k >= n)
      energy -= (element_force(outer_coils, d, &outer_anchor) +
                 element_force(inner_coils, d, &inner_anchor))
                    .dot(d.rate) /
                (f * n);
    slip_anchor(outer_coils, d, outer_anchor);
    slip_anchor(inner_coils, d, inner_anchor);
  }
  const double coulomb = 4 * outer_coils.friction_coefficient * normal * (a - travel);
  EXPECT_NEAR(energy, coulomb, 0.05 * coulomb);
  std::printf(
      "[figure] %s: nest load %.1f kN, compression %.1f mm, wedge N %.2f kN (inner coils %.2f; "
      "relative friction %.3f per side), 5 mm at 2 Hz: %.2f J per cycle vs 4 mu N (A - delta) "
      "%.2f J (%+.2f %%)\n",
      v.name.c_str(), load / 1e3, delta * 1e3, normal / 1e3,
      std::max(0.0, inner_coils.normal_force) / 1e3,
      2 * outer_coils.friction_coefficient * normal / load, energy, coulomb,
      100 * (energy / coulomb - 1));
}

// Seed 001's curve: 110 m transitions into R 600 m (to the left) with the
// 100 mm cant of the shipped cases, smooth rails, 90 km/h (0.38 m/s^2 cant
// deficiency). In the body of the curve the rails' lateral forces balance
// m (v^2/R cos(phi) - g sin(phi)) within 2 % (the figure, of the
// larger of that and m g sin(phi): the friction surfaces may hold the bodies
// a little off their frictionless places, but not accelerate them), and the
// leading wheelset runs on the flange of its high-rail (right) wheel.
TEST_P(FreightVehicleTest, SteadyCurvingAt90KmhOnSeed001sCurve) {
  const VehicleType& v = freight(GetParam());
  const double radius = 600.0, cant = 0.100, speed = 90.0 / 3.6;
  const track::DesignLine line({track::Segment::straight(40.0), track::Segment::transition(110.0),
                                track::Segment::curve(400.0, radius, cant)});
  const TrackInput track(&line, nullptr);
  VehicleState state(v);
  VehicleWorkspace ws(v);
  state.motion = {20.0, speed, 0.0};
  const VehicleInputs inputs;
  ASSERT_TRUE(solve_static_equilibrium(v, track, inputs, state, ws).converged);
  const double rear = -v.bodies[v.wheelsets.back().body].position.x();  // m behind the centre
  const double settled = 150.0 + rear + 4.0 * speed;  // m: rear axle 4 s into the curve
  double sum = 0.0, flange = 0.0, high_q = 0.0, angle = 0.0;
  int n = 0;
  while (state.motion.distance < settled + 2.0 * speed) {
    integrate_step(Integrator::kZhai, v, track, inputs, state, ws, kWagonStep);
    ASSERT_FALSE(check_divergence(v, state, ws).has_value());
    if (state.motion.distance < settled) continue;
    for (std::size_t i = 0; i < ws.wheels.size(); ++i)
      sum += (i % 2 == 0 ? -1.0 : 1.0) * ws.wheels[i].lateral;  // track frame, + left
    // W1 right: the high rail. Flange contact: the most loaded patch at a
    // contact angle beyond 0.2 rad, inside the jump of this wheelset's
    // contact from S1002's tread (<= 0.13 rad up to y = 8.4 mm) to its
    // flange root (>= 0.30 rad from 8.5 mm; `railval contact delta-r` with
    // the wagon's 1353 mm back-to-back and 840 mm wheels).
    flange += ws.wheels[1].contact_angle > 0.2 ? 1.0 : 0.0;
    angle += ws.wheels[1].contact_angle;
    high_q += ws.wheels[1].lateral;
    ++n;
  }
  const double phi = std::asin(cant / 1.5);
  const double expected =
      v.total_mass() * (speed * speed / radius * std::cos(phi) - kGravity * std::sin(phi));
  const double scale = std::max(std::abs(expected), v.total_mass() * kGravity * std::sin(phi));
  std::printf(
      "[figure] %s, R 600 m, 100 mm, 90 km/h: sum of lateral wheel forces %.0f N, m (v^2/R cos - "
      "g sin) %.0f N (%+.2f %% of %.0f N); W1 high-rail wheel Q %.1f kN, contact angle %.2f rad, "
      "on its flange %.0f %% of the time\n",
      v.name.c_str(), sum / n, expected, 100 * (sum / n - expected) / scale, scale,
      high_q / n / 1e3, angle / n, 100 * flange / n);
  EXPECT_NEAR(sum / n, expected, 0.02 * scale);
  EXPECT_GT(flange / n, 0.99);
}

// Disturbance critical speed (3 mm on the leading wheelset, straight smooth
// track, 600 m per speed, stable when W1's motion over the last 100 m is
// below 0.3 mm; bisection to 0.25 m/s between 10 and 100 m/s). Checked: a
// critical speed exists in the bracket, the motion decays 5 % below it and
// lives at it, and the cycle there is a hunting cycle (1-5 Hz, the Klingel
// range of these wheelsets and bogies at 90-360 km/h). The issue's "empty
// below loaded" is reported, not asserted: with the library's estimated
// friction surfaces it does not hold (docs/validation.md).
TEST_P(FreightWagonTest, DisturbanceCriticalSpeed) {
  const VehicleType& v = wagon(GetParam());
  DisturbanceOptions o;
  o.speed_min = 10.0;
  o.speed_max = 100.0;
  o.step = kWagonStep;
  const CriticalSpeedSummary s = disturbance_critical_speed(v, o);
  std::printf("[figure] %s: %s\n", v.name.c_str(), s.brief("disturbance").c_str());
  ASSERT_TRUE(s.found);
  const DisturbanceResponse below = disturbance_response(v, 0.95 * s.speed, o);
  const DisturbanceResponse at = disturbance_response(v, s.speed, o);
  std::printf("[figure] %s: at %.1f km/h W1 %.3f mm (%.2f Hz), at %.1f km/h %.3f mm\n",
              v.name.c_str(), s.speed * 3.6, at.amplitude * 1e3, at.frequency_hz,
              0.95 * s.speed * 3.6, below.amplitude * 1e3);
  EXPECT_LT(below.amplitude, o.decayed_fraction * o.kick);
  EXPECT_TRUE(at.diverged || at.amplitude >= o.decayed_fraction * o.kick);
  // The search is `railval critical-speed --method disturbance`'s default:
  // its decisive speeds keep their verdicts at half the step
  // (step_convergence_test.cpp has the other library vehicles).
  const SearchStepCheck check = check_disturbance_step(v, o, s, 0.05);
  std::printf("[figure] %s: disturbance step check: %s\n", v.name.c_str(), check.verdict.c_str());
  EXPECT_TRUE(check.converged) << check.verdict;
  if (!at.diverged) {
    EXPECT_GT(at.frequency_hz, 1.0);
    EXPECT_LT(at.frequency_hz, 5.0);
  }
}

// Limit-cycle critical speed: the lowest speed at which a hunting cycle
// lives (the nonlinear critical speed of bifurcation analysis, True 1999).
// Every wheelset is set 10 mm off centre at 360 km/h on straight smooth
// track, and the speed is lowered in 2 m/s (7.2 km/h) steps, 6 s each,
// carrying the motion on; the cycle is alive while W1's half peak-to-peak
// over the last second exceeds 1 mm. Checked: the search ends inside the
// bracket, the cycle at the critical speed is a flange-to-flange hunting
// cycle (3-15 mm, 1-5 Hz), and one step lower it dies (< 1 mm). Not
// asserted, reported: the "empty below loaded" (docs/validation.md).
TEST_P(FreightWagonTest, LimitCycleCriticalSpeed) {
  const VehicleType& v = wagon(GetParam());
  CriticalSpeedOptions o;
  o.speed_max = 100.0;
  o.speed_min = 10.0;
  o.speed_step = 2.0;
  o.run_time = 6.0;
  o.kick = 10e-3;
  o.step = kWagonStep;
  const CriticalSpeedSummary s = nonlinear_critical_speed(v, o);
  std::printf("[figure] %s: %s\n", v.name.c_str(), s.brief("limit-cycle").c_str());
  ASSERT_TRUE(s.found);
  ASSERT_GE(s.trace.size(), 2u);
  EXPECT_GT(s.speed, o.speed_min);
  const auto dead = s.trace.back(), alive = s.trace[s.trace.size() - 2];
  std::printf("[figure] %s: cycle %.2f mm at %.1f km/h, %.3f mm at %.1f km/h\n", v.name.c_str(),
              alive.second * 1e3, alive.first * 3.6, dead.second * 1e3, dead.first * 3.6);
  EXPECT_DOUBLE_EQ(alive.first, s.speed);
  EXPECT_GT(alive.second, 3e-3);
  EXPECT_LT(alive.second, 15e-3);
  EXPECT_LT(dead.second, o.alive_amplitude);
  EXPECT_GT(s.frequency_hz, 1.0);
  EXPECT_LT(s.frequency_hz, 5.0);
  // `railval critical-speed`'s default search: at half the step its two
  // decisive speeds keep their verdicts and the cycle moves by < 5 %.
  const SearchStepCheck check = check_limit_cycle_step(v, o, s, 0.05);
  std::printf("[figure] %s: limit-cycle step check: %s\n", v.name.c_str(), check.verdict.c_str());
  EXPECT_TRUE(check.converged) << check.verdict;
}

// A short disturbance run (also run under ASan, which leaves out the
// critical-speed searches): at 72 km/h, far below the critical speeds, the
// 3 mm kick has decayed to under half within 100 m, and the run stays on its
// contact tables.
TEST_P(FreightWagonTest, ShortDisturbanceRunDecays) {
  DisturbanceOptions o;
  o.distance = 100.0;
  o.window = 20.0;
  o.step = kWagonStep;
  const DisturbanceResponse r = disturbance_response(wagon(GetParam()), 20.0, o);
  EXPECT_FALSE(r.diverged);
  EXPECT_LT(r.amplitude, 0.5 * o.kick);
  std::printf("[figure] %s: 3 mm kick at 72 km/h, W1 over 80-100 m: %.3f mm\n",
              wagon(GetParam()).name.c_str(), r.amplitude * 1e3);
}

INSTANTIATE_TEST_SUITE_P(WagonsAndLocomotive, FreightVehicleTest,
                         ::testing::Values("loaded", "empty", "locomotive"),
                         [](const auto& info) { return info.param; });

INSTANTIATE_TEST_SUITE_P(LoadedAndEmpty, FreightWagonTest, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "Loaded" : "Empty"; });

}  // namespace
}  // namespace railval::simulation::vehicle
