// Tests of the circular-variable train run against closed forms and
// conservation laws: a steady pull, slack run-in (momentum, energy), curving
// under compression, a one-vehicle train against the single-vehicle run,
// symmetry, thread-count independence and no allocation in the step loop.
#include "railval/simulation/train/train_run.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <numeric>

#include "allocation_counter.hpp"
#include "railval/simulation/track/design_line.hpp"
#include "railval/simulation/track/irregularities.hpp"
#include "train_test_support.hpp"

namespace railval::simulation::train {
namespace {

using test::library_train;
using test::MemoryWriter;
using test::NullWriter;
using test::rolling_mass;

TrainRunOptions options_for(const TrainModel& model, double speed, double duration, double step) {
  TrainRunOptions o;
  o.initial_speed = speed;
  o.duration = duration;
  o.step = step;
  o.output_interval = 10 * step;
  o.start_distance = 200.0;
  o.recorded.resize(model.vehicles.size());
  std::iota(o.recorded.begin(), o.recorded.end(), std::size_t{0});
  o.body_channels = false;
  return o;
}

double mean_over(const std::vector<double>& x, std::size_t from) {
  double s = 0.0;
  for (std::size_t i = from; i < x.size(); ++i) s += x[i];
  return s / static_cast<double>(x.size() - from);
}

// Tests that a constant pull F on the locomotive of a mixed train on level
// straight track accelerates it at F / M and loads coupler i with
// F M_behind(i) / M, M counting each wheelset's rolling inertia I_y / r0^2
// (the wheels must spin up with the train). 1 %: the tolerance; the
// averages over the last 2 s smooth the cars' bouncing within the slack.
TEST(TrainRunLong, SteadyPullAccelerationAndCouplerForces) {
  const TrainModel model = library_train("HXD3 + 3*C70-loaded + 2*C70-empty + 2*C70-loaded");
  TrainRunOptions o = options_for(model, 10.0, 7.0, 1e-4);
  o.substeps = std::vector<int>(model.vehicles.size(), 1);
  o.substeps[0] = 2;  // the locomotive, as the seed-001 cases run it
  const double force = 300e3;
  o.external_forces = {{0, force}};
  double mass = 0.0;
  for (const TrainVehicle& v : model.vehicles) mass += rolling_mass(*v.type);
  // Mean acceleration of every vehicle over the last 2 s from its speeds.
  const long long window = std::llround(2.0 / o.step);
  const long long total = std::llround(o.duration / o.step);
  std::vector<double> speed_start(model.vehicles.size());
  long long k = 0;
  o.on_step = [&](const TrainState& s) {
    if (++k == total - window)
      for (std::size_t i = 0; i < s.vehicles.size(); ++i)
        speed_start[i] = s.vehicles[i].motion.speed;
  };
  TrainState state(model);
  MemoryWriter writer(train_record_header(model, o));
  const TrainRunSummary summary = run_train(model, {}, o, state, writer);
  ASSERT_TRUE(summary.ok()) << summary.brief();
  const double expected = force / mass;
  for (std::size_t i = 0; i < model.vehicles.size(); ++i) {
    const double a = (state.vehicles[i].motion.speed - speed_start[i]) / 2.0;
    EXPECT_NEAR(a, expected, 0.01 * expected) << "vehicle " << i;
  }
  double behind = mass;
  const std::size_t from =
      writer.columns[0].size() - static_cast<std::size_t>(std::llround(2.0 / o.output_interval));
  for (std::size_t j = 1; j < model.vehicles.size(); ++j) {
    behind -= rolling_mass(*model.vehicles[j - 1].type);
    const double coupler = 1e3 * mean_over(writer.channel(fmt::format("C{}.F_kN", j)), from);
    EXPECT_NEAR(coupler, force * behind / mass, 0.01 * force * behind / mass) << "C" << j;
  }
}

// Tests slack run-in: a bunched train of identical wagons pulled at the
// front takes its slack up coupling by coupling from the front; its momentum
// (frames and the bodies' motion relative to them) changes by exactly the
// impulse of the pull and the rails' longitudinal forces, with Zhai's own
// quadrature (couplers are internal: 1e-6 of the impulse, rounding over 10^5
// steps); and the work of the pull and the rails less the change of kinetic
// energy is the work done on the connections, the energy they store plus the
// draft gears' dissipated work. From 5 m/s: at 5e-5 s the wagons keep one
// Zhai step per step there (slower, their creep time constant asks for
// substeps, train_run.hpp), so the quadrature is the run's.
TEST(TrainRunLong, SlackRunInMomentumAndEnergy) {
  const TrainModel model = library_train("6*C70-loaded");
  TrainRunOptions o = options_for(model, 5.0, 5.0, 5e-5);
  o.slack = InitialSlack::kBunched;
  const double force = 400e3;
  o.external_forces = {{0, force}};
  const std::size_t n = model.vehicles.size();

  struct Totals {
    double momentum = 0.0, kinetic = 0.0, forces = 0.0, power = 0.0;  // N s, J, N, W
  };
  auto totals = [&](const TrainState& s) {
    Totals t;
    for (std::size_t i = 0; i < n; ++i) {
      const vehicle::VehicleType& v = *model.vehicles[i].type;
      const vehicle::VehicleState& x = s.vehicles[i];
      for (std::size_t b = 0; b < v.bodies.size(); ++b) {
        const double relative = x.v[vehicle::kBodyDofs * static_cast<int>(b)];
        t.momentum += v.bodies[b].mass * (x.motion.speed + relative);
        t.kinetic += 0.5 * v.bodies[b].mass * std::pow(x.motion.speed + relative, 2);
      }
      t.forces += x.balance.rail + x.balance.applied;
      t.power += x.balance.rail * x.motion.speed + (i == 0 ? force * x.motion.speed : 0.0);
    }
    return t;
  };

  std::vector<double> taken_up(n - 1, -1.0);  // s, when each coupling's slack is taken up
  std::vector<double> elongation(n - 1), coupler_force(n - 1);
  Totals start, previous, before_previous;
  double impulse = 0.0, work = 0.0, connection_work = 0.0;
  long long calls = 0;
  o.on_step = [&](const TrainState& s) {
    const Totals now = totals(s);
    if (calls == 0) {
      start = previous = now;
    } else {
      // Zhai: v_{k+1} = v_k + dt (3 a_k - a_{k-1}) / 2 (the first step: dt a_0).
      impulse += calls == 1 ? o.step * previous.forces
                            : o.step * (1.5 * previous.forces - 0.5 * before_previous.forces);
      work += 0.5 * o.step * (previous.power + now.power);
    }
    for (std::size_t j = 0; j + 1 < n; ++j) {
      const CouplerReading& c = s.couplers[j];
      if (calls > 0) connection_work += 0.5 * (coupler_force[j] + c.force) * (c.elongation - elongation[j]);
      elongation[j] = c.elongation;
      coupler_force[j] = c.force;
      if (taken_up[j] < 0.0 && c.elongation > -0.5 * model.couplings[j].connection.slack_m() + 1e-4)
        taken_up[j] = s.time;
    }
    before_previous = previous;
    previous = now;
    ++calls;
  };
  TrainState state(model);
  NullWriter writer;
  const TrainRunSummary summary = run_train(model, {}, o, state, writer);
  ASSERT_TRUE(summary.ok()) << summary.brief();
  ASSERT_EQ(summary.most_substeps, 1) << summary.brief();

  // The slack wave runs back: each coupling takes its slack up after the one
  // in front of it.
  for (std::size_t j = 0; j + 1 < n; ++j) {
    ASSERT_GE(taken_up[j], 0.0) << "C" << j + 1 << " never took its slack up";
    if (j > 0) {
      EXPECT_GT(taken_up[j], taken_up[j - 1]) << "C" << j + 1;
    }
  }
  const double pulled = force * o.duration;
  EXPECT_NEAR(previous.momentum - start.momentum, impulse, 1e-6 * pulled);
  // The connections' work as stored plus dissipated energy.
  double stored = 0.0;
  for (std::size_t j = 0; j + 1 < n; ++j)
    stored += recoverable_energy(model.couplings[j].connection, state.connections[j]);
  const double dissipated = connection_work - stored;
  EXPECT_GT(dissipated, 0.0);
  const double closure = work - (previous.kinetic - start.kinetic) - connection_work;
  RecordProperty("connection_work_J", std::to_string(connection_work));
  RecordProperty("dissipated_J", std::to_string(dissipated));
  RecordProperty("closure_J", std::to_string(closure));
  std::printf("slack run-in: pull work %.1f J, kinetic %.1f J, connections %.1f J (stored %.1f, "
              "dissipated %.1f), closure %.3f J\n",
              work, previous.kinetic - start.kinetic, connection_work, stored, dissipated, closure);
  // 2 % of the connections' work: what the step-wise sums and the bodies'
  // suspension vibrations (not counted) leave.
  EXPECT_NEAR(closure, 0.0, 0.02 * connection_work);
}

// A curve to the left for the curving tests: 60 m straight, 60 m clothoid,
// then R 600 m with 100 mm cant (balanced at about 20 m/s).
track::DesignLine curve_line() {
  return track::DesignLine({track::Segment::straight(260.0), track::Segment::transition(60.0),
                            track::Segment::curve(800.0, 600.0, 0.100)});
}

// Net lateral force of the rails on a vehicle's wheels (N, + left, the
// curve's inside): Q is + toward the track centre on each wheel.
double net_lateral(const MemoryWriter& w, std::size_t vehicle, std::size_t wheelsets,
                   std::size_t from) {
  double sum = 0.0;
  for (std::size_t k = 1; k <= wheelsets; ++k)
    sum += 1e3 * (mean_over(w.channel(fmt::format("V{}.W{}.R.Q_kN", vehicle, k)), from) -
                  mean_over(w.channel(fmt::format("V{}.W{}.L.Q_kN", vehicle, k)), from));
  return sum;
}

// Tests curving under compression in a run: equal and opposite forces at
// the ends of a uniform train (every coupling carries the compression F) on
// R 600 m push a middle car outward, which its wheels take up: its net
// lateral wheel force grows inward by F L / R (2 %, the tolerance;
// L its centre-to-centre spacing). Both hold for cars at the curve's
// geometry; the coupler yaw relative to the carbody approaches L / (2 R) as
// the friction-locked bogies let the carbody's yaw relax (0.8 to 0.13 mrad
// over 18 s): within 20 % at 25 s (coupler_force_test.cpp checks it to
// 0.1 % with the cars held on the line). So the wagons run on the
// regularised friction law here, which creeps: on the stick-slip law they
// keep the yaw their curve entry left them in (the coupler yaw 25 % off
// L / (2 R) after 25 s, the net force 12 % short): dry friction's hysteresis.
TEST(TrainRunLong, CurvingUnderCompression) {
  TrainModel model = library_train("5*C70-loaded");
  auto type = std::make_shared<vehicle::VehicleType>(*model.vehicles[0].type);
  for (vehicle::SuspensionElement& e : type->elements)
    if (vehicle::is_stick_slip(e)) {
      e.presliding_displacement = 0.0;
      e.regularisation_velocity = 2e-3;  // m/s, the library's before the stick-slip law
    }
  for (TrainVehicle& v : model.vehicles) v.type = type;
  const track::DesignLine line = curve_line();
  const vehicle::TrackInput track(&line, nullptr);
  const double force = 300e3, radius = 600.0;
  auto run = [&](double f) {
    TrainRunOptions o = options_for(model, 20.0, 25.0, 5e-5);  // the regularised law's step
    o.output_interval = 1e-2;
    o.start_distance = 240.0;
    o.threads = 1;
    o.external_forces = {{0, -f}, {4, f}};
    TrainState state(model);
    auto writer = std::make_unique<MemoryWriter>(train_record_header(model, o));
    const TrainRunSummary summary = run_train(model, track, o, state, *writer);
    EXPECT_TRUE(summary.ok()) << summary.brief();
    return writer;
  };
  const auto free = run(0.0), pushed = run(force);
  const std::size_t from = 2200;  // the last 3 s
  const double spacing = model.vehicles[2].rest_offset - model.vehicles[1].rest_offset;
  const std::size_t axles = model.vehicles[2].type->wheelsets.size();
  const double change = net_lateral(*pushed, 2, axles, from) - net_lateral(*free, 2, axles, from);
  std::printf("curving under compression: change %.0f N against F L / R %.0f N\n", change,
              force * spacing / radius);
  EXPECT_NEAR(change, force * spacing / radius, 0.02 * force * spacing / radius);
  const double yaw = mean_over(pushed->channel("C3.yaw_deg"), from) * M_PI / 180.0;
  std::printf("coupler yaw %.5f rad against L / (2 R) %.5f rad\n", yaw, spacing / (2 * radius));
  EXPECT_NEAR(-yaw, spacing / (2 * radius), 0.2 * spacing / (2 * radius));
  EXPECT_NEAR(mean_over(pushed->channel("C3.F_kN"), from), -1e-3 * force, 0.01e-3 * force);
}

// Tests that a record's times are whole numbers of steps and not their
// running sum: after 5000 steps of 1e-4 s each row's time is the double
// nearest r x 1e-3 s (k / 10000), so it prints at 4 decimals with nothing
// after (a sum drifts by ~1e-12 and printed 34.060000000568905).
TEST(TrainRun, RecordTimesAreWholeSteps) {
  const TrainModel model = library_train("C70-loaded");
  TrainRunOptions o = options_for(model, 20.0, 0.5, 1e-4);
  TrainState state(model);
  MemoryWriter w(train_record_header(model, o));
  ASSERT_TRUE(run_train(model, {}, o, state, w).ok());
  const std::vector<double>& time = w.channel("time_s");
  ASSERT_EQ(time.size(), 501u);
  for (std::size_t r = 0; r < time.size(); ++r) {
    EXPECT_EQ(time[r], static_cast<double>(r) / 1000.0) << r;
    EXPECT_EQ(std::stod(fmt::format("{:.4f}", time[r])), time[r]) << fmt::format("{}", time[r]);
  }
  EXPECT_EQ(state.time, 0.5);
}

// Tests that a one-vehicle train at constant speed with no forces gives the
// single-vehicle run: the frame running free reproduces the prescribed run.
// They differ only where the kicked wheelsets' longitudinal creep forces do
// not cancel (a few 100 N while they sway): the free frame takes that as
// its own acceleration, the prescribed frame's bodies in their x
// coordinates. That moves the wheel forces by ~1e-4 of their largest value
// and the carbody's lateral acceleration by ~0.5 % of its largest (the
// kick's first jolt); 1 % of the largest value is the tolerance.
TEST(TrainRun, OneVehicleTrainGivesTheSingleVehicleRun) {
  const TrainModel model = library_train("C70-empty");
  TrainRunOptions o = options_for(model, 20.0, 0.5, 5e-5);
  o.prefix_channels = false;
  o.kick = 2e-3;
  TrainState free_state(model), prescribed_state(model);
  MemoryWriter free(train_record_header(model, o));
  ASSERT_TRUE(run_train(model, {}, o, free_state, free).ok());
  o.prescribed_speed = vehicle::SpeedProfile{{{0.0, 20.0}}};
  MemoryWriter prescribed(train_record_header(model, o));
  ASSERT_TRUE(run_train(model, {}, o, prescribed_state, prescribed).ok());
  EXPECT_NEAR(free_state.vehicles[0].motion.speed, 20.0, 1e-5);
  for (const char* channel : {"W1.L.P_kN", "W1.L.Q_kN", "W4.R.Q_kN", "CB1.acc_y"}) {
    const auto& a = free.channel(channel);
    const auto& b = prescribed.channel(channel);
    ASSERT_EQ(a.size(), b.size());
    double largest = 0.0, difference = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      largest = std::max(largest, std::abs(b[i]));
      difference = std::max(difference, std::abs(a[i] - b[i]));
    }
    std::printf("%s: largest %.6g, largest difference %.3g\n", channel, largest, difference);
    EXPECT_LT(difference, 1e-2 * largest) << channel;
  }
}

// Tests that a train of identical cars pulled on straight smooth track stays
// symmetric: the slack run-in's shocks excite no lateral motion and leave
// left and right wheel loads equal, to rounding (the static equilibrium is
// symmetric to 1e-16 m; 1e-9 mm, kN and m/s^2 would catch any asymmetry of
// the couplers or the step: a 1 N lateral coupler force moves P by ~1e-3
// kN). CRH380B cars (linear suspensions), and loaded C70 wagons on their
// stick-slip friction, whose stuck surfaces hold the symmetric state (on
// the regularised law rounding grew to kN: docs/validation.md, "Train
// symmetry"); theirs within 1e-6 (rounding of 115 kN wheel loads through
// the friction caps reaches ~5e-10 kN in 0.5 s; still a thousandth of the
// 1 N coupler figure).
class TrainSymmetryTest : public ::testing::TestWithParam<std::pair<const char*, double>> {};

TEST_P(TrainSymmetryTest, IdenticalCarsOnStraightSmoothTrackStaySymmetric) {
  const auto [formation, tolerance] = GetParam();
  const TrainModel model = library_train(formation);
  TrainRunOptions o = options_for(model, 10.0, 0.5, 1e-4);
  o.slack = InitialSlack::kBunched;
  o.external_forces = {{0, 150e3}};
  TrainState state(model);
  MemoryWriter w(train_record_header(model, o));
  ASSERT_TRUE(run_train(model, {}, o, state, w).ok());
  double tension = 0.0;
  for (double f : w.channel("C2.F_kN")) tension = std::max(tension, f);
  EXPECT_GT(tension, 10.0);  // the slack was taken up: the cars were jolted
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t k = 1; k <= 4; ++k) {
      const auto& left = w.channel(fmt::format("V{}.W{}.L.P_kN", i, k));
      const auto& right = w.channel(fmt::format("V{}.W{}.R.P_kN", i, k));
      const auto& y = w.channel(fmt::format("V{}.W{}.y_mm", i, k));
      for (std::size_t r = 0; r < left.size(); ++r) {
        ASSERT_NEAR(left[r], right[r], tolerance) << "V" << i << ".W" << k << " row " << r;
        ASSERT_NEAR(y[r], 0.0, tolerance) << "V" << i << ".W" << k << " row " << r;
      }
    }
    for (double a : w.channel(fmt::format("V{}.CB1.acc_y", i))) ASSERT_NEAR(a, 0.0, tolerance);
  }
}

INSTANTIATE_TEST_SUITE_P(TrainRun, TrainSymmetryTest,
                         ::testing::Values(std::pair{"3*CRH380B", 1e-9},
                                           std::pair{"3*C70-loaded", 1e-6}),
                         [](const auto& info) {
                           std::string name;  // the formation's letters and digits
                           for (const char c : std::string(info.param.first))
                             if (std::isalnum(static_cast<unsigned char>(c))) name += c;
                           return name;
                         });

// Tests that neither thread count nor how the vehicles fall to threads
// changes a result: a mixed train in a curve on rough track gives
// bit-identical records on 1, 2 and 3 threads (the locomotive on two
// substeps per step).
TEST(TrainRun, BitIdenticalForAnyThreadCount) {
  const TrainModel model = library_train("HXD3 + C70-loaded + C70-empty + C70-loaded");
  const track::DesignLine line = curve_line();
  track::IrregularityGenerationOptions g;
  g.fra_class = 5;
  g.start_m = 0.0;
  g.length_m = 2048.0;
  const track::TrackIrregularities irregularities = track::TrackIrregularities::generate(g);
  vehicle::TrackInput track(&line, &irregularities);
  track.set_fade_in(260.0, 20.0);
  std::vector<std::vector<std::vector<double>>> records;
  for (unsigned threads : {1u, 2u, 3u}) {
    TrainRunOptions o = options_for(model, 20.0, 0.3, 5e-5);
    o.start_distance = 250.0;
    o.threads = threads;
    o.external_forces = {{0, 200e3}};
    o.substeps = {2, 1, 1, 1};
    TrainState state(model);
    MemoryWriter w(train_record_header(model, o));
    ASSERT_TRUE(run_train(model, track, o, state, w).ok());
    records.push_back(w.columns);
  }
  for (std::size_t t = 1; t < records.size(); ++t) {
    ASSERT_EQ(records[t].size(), records[0].size());
    for (std::size_t c = 0; c < records[0].size(); ++c)
      ASSERT_EQ(records[t][c], records[0][c]) << "column " << c << ", " << t + 1 << " threads";
  }
}

// Tests that the step loop allocates nothing: between the tenth step and the
// last no operator new is called (writer blocks included, on 2 threads).
TEST(TrainRun, NoHeapAllocationInsideTheStepLoop) {
  const TrainModel model = library_train("HXD3 + C70-loaded + C70-empty");
  TrainRunOptions o = options_for(model, 15.0, 0.2, 5e-5);
  o.threads = 2;
  o.block_rows = 64;  // several blocks written inside the loop
  o.external_forces = {{0, 100e3}};
  o.substeps = {3, 1, 1};
  const long long total = std::llround(o.duration / o.step);
  long long k = 0;
  std::size_t at_ten = 0, at_end = 0;
  o.on_step = [&](const TrainState&) {
    if (k == 10) at_ten = railval::test::allocation_count();
    if (k == total) at_end = railval::test::allocation_count();
    ++k;
  };
  TrainState state(model);
  NullWriter writer;
  ASSERT_TRUE(run_train(model, {}, o, state, writer).ok());
  ASSERT_EQ(k, total + 1);
  EXPECT_GT(writer.rows, 4 * o.block_rows);
  EXPECT_EQ(at_end, at_ten);
}

// Tests that a vehicle's substeps are its own Zhai steps: a one-vehicle
// train (no couplings, so nothing is held over the substeps) on two
// substeps of 1e-4 s per 2e-4 s step gives bit for bit the record of steps
// of 1e-4 s; and substeps that do not fit are refused.
TEST(TrainRun, SubstepsAreTheVehiclesOwnSteps) {
  const TrainModel model = library_train("C70-empty");
  TrainRunOptions fine = options_for(model, 20.0, 0.3, 1e-4);
  fine.output_interval = 2e-3;
  fine.kick = 2e-3;
  TrainRunOptions coarse = fine;
  coarse.step = 2e-4;
  coarse.substeps = {2};
  std::vector<std::vector<double>> records[2];
  for (int k = 0; k < 2; ++k) {
    const TrainRunOptions& o = k == 0 ? fine : coarse;
    TrainState state(model);
    MemoryWriter w(train_record_header(model, o));
    ASSERT_TRUE(run_train(model, {}, o, state, w).ok());
    records[k] = w.columns;
  }
  ASSERT_EQ(records[0].size(), records[1].size());
  for (std::size_t c = 0; c < records[0].size(); ++c)
    ASSERT_EQ(records[0][c], records[1][c]) << "column " << c;

  TrainRunOptions bad = coarse;
  bad.substeps = {0};
  EXPECT_NE(bad.validate(model).find("expected 1 to 100 substeps, got 0"), std::string::npos);
  bad.substeps = {1, 1};
  EXPECT_NE(bad.validate(model).find("substeps for each of the 1 vehicles, got 2"),
            std::string::npos);
  bad.substeps = {2};
  bad.integrator = vehicle::Integrator::kRungeKutta4;
  EXPECT_NE(bad.validate(model).find("rk4"), std::string::npos);
}

// Tests that an external force acts only inside its time window: a
// one-wagon "train" pushed by F from 0.1 to 0.3 s gains F (0.3 - 0.1) / M
// of speed (M with the wheelsets' rolling inertia; 1 %: the creep that
// spins the wheels up is not instantaneous) and none outside the window.
TEST(TrainRun, ExternalForceActsOnlyInItsWindow) {
  const TrainModel model = library_train("C70-loaded");
  TrainRunOptions o = options_for(model, 10.0, 0.5, 5e-5);
  const double force = 50e3;
  o.external_forces = {{0, force, 0.1, 0.3}};
  double before = 0.0, after_window = 0.0;
  o.on_step = [&](const TrainState& s) {
    if (s.time <= 0.1 - 0.5 * o.step) before = s.vehicles[0].motion.speed;
    if (s.time <= 0.3 + 0.5 * o.step) after_window = s.vehicles[0].motion.speed;
  };
  TrainState state(model);
  NullWriter writer;
  ASSERT_TRUE(run_train(model, {}, o, state, writer).ok());
  const double gain = force * 0.2 / rolling_mass(*model.vehicles[0].type);
  EXPECT_NEAR(after_window - before, gain, 0.01 * gain);
  EXPECT_NEAR(before, 10.0, 1e-3 * gain);                                 // nothing before
  EXPECT_NEAR(state.vehicles[0].motion.speed, after_window, 1e-2 * gain);  // nothing after
}

}  // namespace
}  // namespace railval::simulation::train
