// Tests of the train's operation against closed forms: the TB/T 1407 unit
// resistances of the library vehicles, the locomotive's effort curve, the
// speed controller on a single mass, and a train held at its speed on a
// grade (the controller's effort equals the train's resistance, each
// coupler carries the resistance behind it).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "railval/simulation/track/design_line.hpp"
#include "railval/simulation/vehicle/static_preload.hpp"
#include "railval/simulation/train/air_brake.hpp"
#include "railval/simulation/train/resistance.hpp"
#include "railval/simulation/train/traction_control.hpp"
#include "railval/simulation/train/train_start.hpp"
#include "train_test_support.hpp"

namespace railval::simulation::train {
namespace {

using test::library_train;
using test::MemoryWriter;
using test::operated;

double weight_of(const vehicle::VehicleType& v) { return v.total_mass() * vehicle::kGravity; }

// w0 = a + b V + c V^2 N/kN at 80 km/h from the files' TB/T 1407
// coefficients, and at the 10 km/h floor below it; to rounding.
TEST(Resistance, RunningResistanceIsTheTbt1407UnitResistance) {
  const TrainModel model = library_train("HXD3 + C70-loaded + C70-empty");
  const double w_loco = 2.25 + 0.019 * 80 + 0.00032 * 80 * 80;     // 5.818 N/kN
  const double w_loaded = 0.92 + 0.0048 * 80 + 0.000125 * 80 * 80;  // 2.104 N/kN
  const double w_empty = 2.23 + 0.0053 * 80 + 0.000675 * 80 * 80;   // 6.974 N/kN
  const double expected[] = {w_loco, w_loaded, w_empty};
  for (std::size_t i = 0; i < 3; ++i) {
    const vehicle::VehicleType& v = *model.vehicles[i].type;
    ASSERT_TRUE(v.resistance) << v.name;
    const double w = weight_of(v);
    EXPECT_NEAR(running_resistance(*v.resistance, w, 80 / 3.6), 1e-3 * expected[i] * w, 1e-9 * w)
        << v.name;
  }
  const vehicle::ResistanceLaw& loaded = *model.vehicles[1].type->resistance;
  const double w = weight_of(*model.vehicles[1].type);
  EXPECT_DOUBLE_EQ(running_resistance(loaded, w, 1.5), running_resistance(loaded, w, 10 / 3.6));
}

// 600 / R N/kN with every wheelset in R 600 m; a vehicle straddling the
// curve's start (no clothoid) meets it by the share of its wheelsets in it;
// the grade's share is m g sin(theta).
TEST(Resistance, CurveResistanceFollowsTheWheelsetsAndGradeIsGravity) {
  const TrainModel model = library_train("C70-loaded");
  const vehicle::VehicleType& v = *model.vehicles[0].type;
  const double w = weight_of(v);
  const track::DesignLine line({track::Segment::straight(100.0),
                                track::Segment::curve(500.0, 600.0, 0.0)},
                               {{0.0, 0.006, 10000.0}});
  const vehicle::TrackInput track(&line, nullptr);
  EXPECT_NEAR(curve_resistance(*v.resistance, v, track, 400.0, w), 1e-3 * w, 1e-9 * w);
  EXPECT_EQ(curve_resistance(*v.resistance, v, track, 50.0, w), 0.0);
  // Centre on the curve's start: W1, W2 (x > 0, ahead) in it, W3, W4 not.
  EXPECT_NEAR(curve_resistance(*v.resistance, v, track, 100.0, w), 0.5e-3 * w, 1e-9 * w);
  EXPECT_NEAR(grade_resistance(track, 300.0, w), w * 0.006 / std::hypot(1.0, 0.006), 1e-9 * w);
}

// HXD3: 570 kN up to 45.5 km/h, then 7200 kW / v (324 kN at 80 km/h), none
// beyond 120 km/h; electric brake min(400 kN, P / v).
TEST(TractionControl, LocomotiveCurve) {
  const TrainModel model = library_train("HXD3");
  const vehicle::TractionUnit& u = *model.vehicles[0].type->traction;
  EXPECT_NEAR(traction_limit(u, 10 / 3.6), 570e3, 1e-6);
  EXPECT_NEAR(traction_limit(u, 80 / 3.6), 7200e3 * 3.6 / 80, 1e-6);
  EXPECT_EQ(traction_limit(u, 121 / 3.6), 0.0);
  EXPECT_NEAR(electric_brake_limit(u, 40 / 3.6), 400e3, 1e-6);
  EXPECT_NEAR(electric_brake_limit(u, 90 / 3.6), 288e3, 1e-6);
}

// On one mass M against a constant resistance R the controller settles
// where its effort is R and the speed its set speed (closed loop, 1 ms
// Euler steps; at its 300 kN limit for the first ~55 s, then critically
// damped with a 6 s time constant: 1e-6 of R after 200 s), never moving faster than its rate
// and never beyond its limit (no wind-up: after a saturated climb the
// overshoot stays under 0.1 km/h).
TEST(TractionControl, SpeedControllerSettlesOnTheResistance) {
  const double mass = 3.0e6, resistance = 150e3, set = 80 / 3.6, rate = 100e3;
  SpeedController c(mass, set);
  double v = 70 / 3.6, largest = 0.0, previous = 0.0, fastest_change = 0.0, fastest = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double f = c.update(v, 1e-3, 300e3, 200e3, rate);
    fastest_change = std::max(fastest_change, std::abs(f - previous) / 1e-3);
    previous = f;
    largest = std::max(largest, f);
    v += (f - resistance) / mass * 1e-3;
    fastest = std::max(fastest, v);
  }
  EXPECT_LT(fastest, set + 0.1 / 3.6);
  EXPECT_NEAR(c.force(), resistance, 1e-6 * resistance);
  EXPECT_NEAR(v, set, 1e-6);
  EXPECT_LE(largest, 300e3);
  EXPECT_LE(fastest_change, rate * (1 + 1e-9));
}

// Tests TB/T 1407's start check for HXD3 + 65 loaded C70: on level
// straight track the start resistance is sum W w_q (5 N/kN the locomotive,
// 3.5 the wagons) to rounding, and the steepest grade it could start on
// (F - sum W w_q) / sum W; on a 5 per mille grade sum W (w_q + i) within
// 1e-4 of the grade's share (its sine for its tangent is 1.25e-5; the rest
// is the line's gradient as sampled at each vehicle, 3e-5 here); it cannot
// start on 8 per mille.
TEST(TrainStart, StartResistanceOfTbt1407) {
  const TrainModel model = library_train("HXD3 + 65*C70-loaded");
  double weight = 0.0, start = 0.0;  // N
  for (const TrainVehicle& v : model.vehicles) {
    weight += weight_of(*v.type);
    start += 1e-3 * v.type->resistance->start * weight_of(*v.type);
  }
  EXPECT_EQ(model.vehicles[0].type->resistance->start, 5.0);
  EXPECT_EQ(model.vehicles[1].type->resistance->start, 3.5);
  const StartCheck level = start_check(model, {}, 1000.0);
  EXPECT_NEAR(level.resistance, start, 1e-9 * start);
  EXPECT_NEAR(level.effort, 570e3, 1e-6);
  EXPECT_NEAR(level.steepest_grade, 1e3 * (570e3 - start) / weight, 1e-9);
  EXPECT_TRUE(level.can_start());
  std::printf("[figure] %s\n", level.brief().c_str());
  for (const double grade : {0.005, 0.008}) {
    const track::DesignLine line({track::Segment::straight(3000.0)}, {{0.0, grade, 10000.0}});
    const vehicle::TrackInput track(&line, nullptr);
    const StartCheck c = start_check(model, track, 1500.0);
    EXPECT_NEAR(c.resistance, start + grade * weight, 1e-4 * grade * weight) << grade;
    EXPECT_EQ(c.can_start(), 1e3 * grade < level.steepest_grade) << grade;
  }
  EXPECT_GT(level.steepest_grade, 5.0);
  EXPECT_LT(level.steepest_grade, 8.0);
}

// Tests the traction condition on a 6 per mille grade: HXD3 + 7 C70 held
// at 80 km/h on straight track; over the last 10 s of 90 s the
// controller's effort equals the train's resistance (running + grade) and
// each coupler's force the resistance of the vehicles behind it, within
// 1 % (the tolerance; the averages smooth the slack's ringing).
TEST(TrainOperationLong, ConstantSpeedOnAGrade) {
  const TrainModel model = library_train("HXD3 + 3*C70-loaded + 2*C70-empty + 2*C70-loaded");
  const std::size_t n = model.vehicles.size();
  const track::DesignLine line({track::Segment::straight(3000.0)}, {{0.0, 0.006, 10000.0}});
  const vehicle::TrackInput track(&line, nullptr);
  TrainRunOptions o =
      operated(model, 80.0, 90.0, 200.0, Operation{Operation::Mode::kTraction, 80 / 3.6, 0.0, 0.0, {}});
  o.recorded.resize(n);
  std::iota(o.recorded.begin(), o.recorded.end(), std::size_t{0});
  TrainState state(model);
  MemoryWriter w(train_record_header(model, o));
  const TrainRunSummary s = run_train(model, track, o, state, w);
  ASSERT_TRUE(s.ok()) << s.brief();
  const std::size_t from = w.columns[0].size() - 1000;  // the last 10 s
  auto mean = [&](const std::string& channel) {
    const auto& x = w.channel(channel);
    return std::accumulate(x.begin() + static_cast<std::ptrdiff_t>(from), x.end(), 0.0) /
           static_cast<double>(x.size() - from);
  };
  std::vector<double> resistance(n);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) total += resistance[i] = mean(fmt::format("V{}.resistance_kN", i));
  // The closed form of the total: TB/T running resistance at 80 km/h plus
  // m g sin(theta) of each vehicle (within 0.1 %: the speeds ring by
  // ~0.01 km/h about 80).
  double expected = 0.0;
  for (const TrainVehicle& v : model.vehicles) {
    const double weight = weight_of(*v.type);
    expected += 1e-3 * (running_resistance(*v.type->resistance, weight, 80 / 3.6) +
                        weight * 0.006 / std::hypot(1.0, 0.006));
  }
  EXPECT_NEAR(total, expected, 1e-3 * expected);
  const double traction = mean("V0.traction_kN");
  std::printf("[figure] traction %.3f kN against the train's resistance %.3f kN\n", traction, total);
  EXPECT_NEAR(traction, total, 0.01 * total);
  EXPECT_NEAR(mean("speed_kmh"), 80.0, 0.01);
  double behind = total;
  for (std::size_t j = 1; j < n; ++j) {
    behind -= resistance[j - 1];
    const double coupler = mean(fmt::format("C{}.F_kN", j));
    std::printf("[figure] C%zu %.3f kN against the resistance behind %.3f kN\n", j, coupler, behind);
    EXPECT_NEAR(coupler, behind, 0.01 * behind) << "C" << j;
  }
}


// TB/T 1407's braking distance (m) of a train from v0 (km/h) on level track:
// the idle run v0 t_k / 3.6 plus sum over 1 km/h steps of 4.17 (V1^2 - V2^2)
// / (1000 phi_h(V) theta_h + w0(V)), w0 the train's unit running resistance
// (N/kN, weighted by weight).
double tbt_braking_distance(const TrainModel& model, double v0, double idle, double theta) {
  double weight = 0.0;
  for (const TrainVehicle& v : model.vehicles) weight += weight_of(*v.type);
  double s = v0 * idle / 3.6;
  for (double v1 = v0; v1 > 0.0; v1 -= 1.0) {
    const double v2 = std::max(0.0, v1 - 1.0), vm = 0.5 * (v1 + v2);
    double w0 = 0.0;
    for (const TrainVehicle& v : model.vehicles)
      w0 += 1e3 * running_resistance(*v.type->resistance, weight_of(*v.type), vm / 3.6) / weight;
    s += 4.17 * (v1 * v1 - v2 * v2) / (1000.0 * converted_shoe_friction(vm / 3.6) * theta + w0);
  }
  return s;
}

// Tests that braking needs every vehicle's [air_brake] (a wagon without one
// is refused by position and type) and a service reduction within full
// service.
TEST(TrainOperation, BrakingNeedsEveryVehiclesAirBrake) {
  TrainModel model = library_train("HXD3 + 2*C70-loaded");
  TrainRunOptions o;
  o.initial_speed = 20.0;
  o.operation = Operation{Operation::Mode::kService, 0.0, 0.0, 160e3, {}};
  EXPECT_NE(o.validate(model).find("expected a service reduction in (0, 140] kPa"),
            std::string::npos)
      << o.validate(model);
  auto bare = std::make_shared<vehicle::VehicleType>(*model.vehicles[2].type);
  bare->air_brake.reset();
  model.vehicles[2].type = bare;
  o.operation->reduction = 70e3;
  EXPECT_NE(o.validate(model).find("vehicle 2 (C70-loaded) has no [air_brake] table"),
            std::string::npos)
      << o.validate(model);
}

// Tests that only a brake application stops a braking run: a wagon held
// back by 300 kN from 10 km/h falls below 3.6 km/h before its service
// application at 5 s: that is the run's divergence, not a stop (whose
// braking distance would count from an application that never was).
TEST(TrainOperation, SlowingBeforeTheApplicationIsNoStop) {
  const TrainModel model = library_train("C70-loaded");
  TrainRunOptions o = operated(model, 10.0, 3.0, 100.0,
                               Operation{Operation::Mode::kService, 0.0, 5.0, 50e3, {}});
  o.substeps.clear();
  o.external_forces = {{0, -300e3}};
  TrainState state(model);
  test::NullWriter writer;
  const TrainRunSummary s = run_train(model, {}, o, state, writer);
  EXPECT_FALSE(s.stop) << s.brief();
  ASSERT_TRUE(s.divergence) << s.brief();
  EXPECT_NE(s.divergence->message().find("below 3.6 km/h"), std::string::npos) << s.brief();
}

// The converted braking ratio theta_h = sum K_h / sum W of the train's brake
// at its steady state after `command` (60 s of pneumatics alone).
double converted_braking_ratio(const TrainModel& model, BrakeCommand command, double reduction) {
  TrainAirBrake brake(model);
  brake.command(command, reduction);
  for (int k = 0; k < 300000; ++k) brake.step(2e-4);
  double shoes = 0.0, weight = 0.0;
  for (std::size_t i = 0; i < model.vehicles.size(); ++i) {
    const vehicle::VehicleType& v = *model.vehicles[i].type;
    shoes += v.air_brake->shoes * converted_shoe_force(brake.shoe_force(i));
    weight += weight_of(v);
  }
  return shoes / weight;
}

// The braking distance of HXD3 + 65 loaded C70 from `kmh` on level straight
// smooth track, the driver's valve moved at 1 s.
TrainStop braking_run(const TrainModel& model, Operation::Mode mode, double kmh, double reduction) {
  const TrainRunOptions o = operated(model, kmh, 200.0, 1000.0, Operation{mode, 0.0, 1.0, reduction, {}});
  TrainState state(model);
  test::NullWriter writer;
  const TrainRunSummary s = run_train(model, {}, o, state, writer);
  EXPECT_TRUE(s.ok()) << s.brief();
  EXPECT_TRUE(s.stop) << s.brief();
  return s.stop.value_or(TrainStop{});
}

// Checks the stopping distance of a 66-vehicle loaded train against TB/T
// 1407's calculation with the same converted braking ratio (the model's
// shoe forces at its steady cylinder pressure): within 10 % (the issue's:
// the calculation's idle time t_k stands for the build-up the model
// simulates). Emergency: t_k = 1.6 + 0.065 n; service (70 kPa): t_k = 3.6 +
// 0.00176 r n, r in kPa, n = 65 wagons.
void check_stopping_distance(Operation::Mode mode, double kmh) {
  const TrainModel model = library_train("HXD3 + 65*C70-loaded");
  const bool emergency = mode == Operation::Mode::kEmergency;
  const double reduction = emergency ? 0.0 : 70e3;
  const double theta = converted_braking_ratio(
      model, emergency ? BrakeCommand::kEmergency : BrakeCommand::kService, reduction);
  const double idle = emergency ? 1.6 + 0.065 * 65 : 3.6 + 0.00176 * 70 * 65;
  const TrainStop stop = braking_run(model, mode, kmh, reduction);
  const double tbt = tbt_braking_distance(model, kmh, idle, theta);
  std::printf("[figure] %s from %.0f km/h: %.1f m in %.1f s; TB/T 1407 %.1f m with theta_h %.4f "
              "(%+.1f %%)\n",
              emergency ? "emergency" : "70 kPa service", kmh, stop.braking_distance,
              stop.braking_time, tbt, theta, 100.0 * (stop.braking_distance / tbt - 1.0));
  EXPECT_NEAR(stop.braking_distance, tbt, 0.1 * tbt) << kmh << " km/h";
}

// Tests the stopping distances of HXD3 + 65 loaded C70 (check above), one
// test each so that ctest runs them side by side.
TEST(TrainOperationLong, EmergencyStoppingDistanceFrom80KmhAgainstTbt1407) {
  check_stopping_distance(Operation::Mode::kEmergency, 80.0);
}
TEST(TrainOperationLong, EmergencyStoppingDistanceFrom90KmhAgainstTbt1407) {
  check_stopping_distance(Operation::Mode::kEmergency, 90.0);
}
TEST(TrainOperationLong, ServiceStoppingDistanceFrom80KmhAgainstTbt1407) {
  check_stopping_distance(Operation::Mode::kService, 80.0);
}

// Tests a run of timed events on HXD3 + 10 loaded C70 from 72 km/h, level
// straight smooth track: a 50 kPa service application at 1 s, a release at
// 15 s, power at 30 s to hold 72 km/h, power off at 52 s. Every cylinder
// applies, then the
// release runs back along the train (each wagon's cylinder vents below 20
// kPa, the front before the rear; the HXD3's 30 L of cylinders vent later
// than a wagon's 11 L through the same exhaust); the brake slowed the train and power brings it
// back, the demanded effort rising from zero at no more than the
// locomotive's rate limit and, coasting, falling back to zero at it; the
// run with power prints TB/T 1407's start check.
TEST(TrainOperationLong, TimedEventsReleaseThenPower) {
  const TrainModel model = library_train("HXD3 + 10*C70-loaded");
  const std::size_t n = model.vehicles.size();
  Operation operation{Operation::Mode::kService, 0.0, 1.0, 50e3, {}};
  operation.events = {{15.0, DriverAction::kRelease, 0.0, 0.0},
                      {30.0, DriverAction::kTraction, 72 / 3.6, 0.0},
                      {52.0, DriverAction::kCoast, 0.0, 0.0}};
  TrainRunOptions o = operated(model, 72.0, 60.0, 1000.0, operation);
  o.recorded.resize(n);
  std::iota(o.recorded.begin(), o.recorded.end(), std::size_t{0});
  TrainState state(model);
  MemoryWriter writer(train_record_header(model, o));
  const TrainRunSummary s = run_train(model, {}, o, state, writer);
  ASSERT_TRUE(s.ok()) << s.brief();
  ASSERT_FALSE(s.stop) << s.brief();
  ASSERT_TRUE(s.start) << s.brief();
  EXPECT_TRUE(s.start->can_start()) << s.start->brief();
  const std::vector<double>& time = writer.channel("time_s");
  const std::vector<double>& speed = writer.channel("speed_kmh");
  const std::vector<double>& traction = writer.channel("V0.traction_kN");
  auto at = [&](double t) {
    return static_cast<std::size_t>(std::lower_bound(time.begin(), time.end(), t - 1e-9) - time.begin());
  };
  double released_before = 0.0;  // s, the last wagon's release so far
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<double>& cylinder = writer.channel(fmt::format("V{}.brake_cylinder_kPa", i));
    const double applied = *std::max_element(cylinder.begin() + at(1.0), cylinder.begin() + at(15.0));
    EXPECT_GT(applied, 50.0) << "V" << i << " did not apply";
    std::size_t k = at(15.0);
    while (k < cylinder.size() && cylinder[k] > 20.0) ++k;
    ASSERT_LT(k, at(30.0)) << "V" << i << " not released before power";
    std::printf("[figure] V%zu: applied to %.0f kPa, released (below 20 kPa) at %.2f s\n", i,
                applied, time[k]);
    if (i == 0) continue;
    EXPECT_GE(time[k], released_before) << "V" << i << " released before the wagon ahead";
    released_before = time[k];
  }
  // No power while braked, then a rate-limited rise (N/s summed over the locomotives).
  EXPECT_EQ(*std::max_element(traction.begin(), traction.begin() + at(30.0)), 0.0);
  const double rate = model.vehicles[0].type->traction->rate;
  for (std::size_t k = at(30.0); k < at(52.0); ++k)
    EXPECT_LE(1e3 * traction[k], rate * (time[k] - 30.0) + 1.0) << time[k];
  // Coasting from 52 s: down at the rate, to zero once its effort / rate has passed.
  const double at_off = 1e3 * traction[at(52.0)];
  for (std::size_t k = at(52.0) + 1; k < time.size(); ++k) {
    EXPECT_LE(traction[k], traction[k - 1]) << time[k];
    EXPECT_GE(1e3 * traction[k], at_off - rate * (time[k] - 52.0) - 1.0) << time[k];
  }
  EXPECT_GT(at_off, 0.0);
  EXPECT_LT(at_off / rate, 7.0);  // s: so that it is off by the end
  EXPECT_EQ(traction.back(), 0.0);
  const double slowest = *std::min_element(speed.begin() + at(15.0), speed.begin() + at(30.0));
  std::printf("[figure] 72 km/h, 50 kPa service 1-15 s: down to %.1f km/h; %.1f km/h at 52 s "
              "(power from 30 s)\n",
              slowest, speed[at(52.0)]);
  EXPECT_LT(slowest, 70.0);
  EXPECT_GT(speed[at(52.0)], speed[at(30.0)] + 1.0);
}

// Tests emergency braking of seed 001's group 3 (HXD3 + 5 empty + 55
// loaded + 5 empty C70) from 80 km/h, level straight smooth track: the
// brake wave runs back, so the rear runs into the front: every coupling
// goes into compression, the largest compression lies in the train's
// middle third (more than at either end), and the peaks stay under the
// 2250 kN coupler limit (Chang et al., Railway Sciences 2(4), 2023).
TEST(TrainOperationLong, EmergencyBrakingPushesTheRearIntoTheFront) {
  const TrainModel model = library_train("HXD3 + 5*C70-empty + 55*C70-loaded + 5*C70-empty");
  const std::size_t m = model.vehicles.size() - 1;
  TrainRunOptions o =
      operated(model, 80.0, 200.0, 1000.0, Operation{Operation::Mode::kEmergency, 0.0, 1.0, 0.0, {}});
  std::vector<double> least(m, 0.0), most(m, 0.0);  // N over the run, per coupling
  o.on_step = [&](const TrainState& s) {
    for (std::size_t j = 0; j < m; ++j) {
      least[j] = std::min(least[j], s.couplers[j].force);
      most[j] = std::max(most[j], s.couplers[j].force);
    }
  };
  TrainState state(model);
  test::NullWriter writer;
  const TrainRunSummary s = run_train(model, {}, o, state, writer);
  ASSERT_TRUE(s.ok() && s.stop) << s.brief();
  const auto peak = std::min_element(least.begin(), least.end());
  const std::size_t where = static_cast<std::size_t>(peak - least.begin()) + 1;  // C<where>
  std::printf("[figure] group 3 emergency from 80 km/h: stopped in %.1f m; largest compression "
              "%.0f kN at C%zu (C1 %.0f, C%zu %.0f kN); largest tension %.0f kN\n",
              s.stop->braking_distance, 1e-3 * *peak, where, 1e-3 * least.front(), m,
              1e-3 * least.back(), 1e-3 * *std::max_element(most.begin(), most.end()));
  for (std::size_t j = 0; j < m; ++j) EXPECT_LT(least[j], 0.0) << "C" << j + 1 << " never pushed";
  EXPECT_GT(where, m / 3);
  EXPECT_LT(where, 2 * m / 3 + 1);
  EXPECT_LT(*peak, least.front());
  EXPECT_LT(*peak, least.back());
  EXPECT_GT(*peak, -2250e3);
  EXPECT_LT(*std::max_element(most.begin(), most.end()), 2250e3);
}

}  // namespace
}  // namespace railval::simulation::train
