// train_realtime: the circular-variable train's speed and memory
// (docs/performance.md), each figure a ratio against a baseline measured in
// the same run (the machines are shared; absolute seconds drift 2x):
//   1. seed 001's group 2 (HXD3 + 65 C70, datasets/cases/
//      seed001_group2_r600_80kmh.toml) on FRA class-5 track, its front
//      20 m before the clothoid into R 600 m: the real-time factor on 1 and
//      2 threads and the parallel efficiency, at the case's steps (wagons
//      2e-4 s, the locomotive on two substeps) and with every vehicle at
//      1e-4 s;
//   2. the cost per vehicle per step against a one-vehicle train of a
//      loaded C70 on the same track, same step;
//   3. 300 vehicles (HXD3 + 239 loaded + 60 empty C70): the cost per
//      vehicle per step against the 66-vehicle train's (linearity), and the
//      memory each added vehicle takes (resident set growth from 66 to 300
//      vehicles over 234; the contact tables are shared);
//   4. braking to a stop (the substeps a slowing vehicle takes) against
//      running at constant speed, HXD3 + 10 loaded C70.
// Every run records all its vehicles' channels into a writer that keeps
// nothing. Nothing here is a pass/fail test.
//
//   train_realtime [simulated seconds of the 66-vehicle runs, default 3]

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <string>

#include "railval/simulation/case/run_case.hpp"
#include "railval/simulation/train/air_brake.hpp"

namespace {

namespace rs = railval::simulation;
namespace rt = railval::simulation::train;

class NullWriter : public railval::acquisition::RecordWriter {
 public:
  void write(const railval::acquisition::Block&) override {}
  void commit() override {}
};

// Resident set size (bytes) of this process.
double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  double pages = 0.0, resident = 0.0;
  statm >> pages >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE));
}

struct Timing {
  double wall = 0.0, simulated = 0.0;
  long long steps = 0;
  std::size_t vehicles = 0;
  double per_vehicle_step() const {
    return wall / (static_cast<double>(steps) * static_cast<double>(vehicles));
  }
  double factor() const { return simulated / wall; }
};

Timing run(const rs::PreparedCase& p, unsigned threads, double duration) {
  rt::TrainRunOptions o = p.options();
  o.threads = threads;
  o.duration = duration;
  rt::TrainState state(p.model());
  NullWriter writer;
  const auto t0 = std::chrono::steady_clock::now();
  const rt::TrainRunSummary s = rt::run_train(p.model(), p.track(), o, state, writer);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!s.ok()) {
    fmt::print(stderr, "train_realtime: run failed: {}\n", s.brief());
    std::exit(1);
  }
  // The start (every vehicle's static equilibrium) is not stepping: time
  // only the steps by subtracting a zero-length run's wall time.
  return {wall, s.simulated_seconds, s.steps, p.model().vehicles.size()};
}

// The start's wall time (static equilibria), for subtraction.
double start_seconds(const rs::PreparedCase& p) {
  rt::TrainRunOptions o = p.options();
  o.duration = o.step;
  rt::TrainState state(p.model());
  NullWriter writer;
  const auto t0 = std::chrono::steady_clock::now();
  rt::run_train(p.model(), p.track(), o, state, writer);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Timing steps_only(const rs::PreparedCase& p, unsigned threads, double duration) {
  const double start = start_seconds(p);
  Timing t = run(p, threads, duration);
  t.wall -= start;
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  const double duration = argc > 1 ? std::stod(argv[1]) : 3.0;
  const std::string cases = RAILVAL_CASES_DIR;
  const rs::CaseOptions options{RAILVAL_VEHICLES_DIR, RAILVAL_COUPLERS_DIR, 0, {}};
  railval::simulation::vehicle::ContactTableCache cache;
  // step > 0: that step for every vehicle instead of the case's (no
  // substeps); braked: in emergency from the start instead of the traction.
  auto prepare = [&](const std::string& formation, double step = 0.0, bool braked = false) {
    rs::SimulationCase c =
        rs::read_simulation_case(cases + "/seed001_group2_r600_80kmh.toml", RAILVAL_VEHICLES_DIR);
    c.formation = formation;
    if (step > 0.0) {
      c.run.step = step;
      c.substeps.clear();
    }
    if (braked) c.run.operation = rt::Operation{rt::Operation::Mode::kEmergency, 0.0, 0.0, 0.0, {}};
    // The case's substeps name the locomotive, and its traction needs one:
    // a train without it coasts (with its resistance).
    if (formation.find("HXD3") == std::string::npos) {
      c.substeps.clear();
      if (c.run.operation) c.run.operation->mode = railval::simulation::train::Operation::Mode::kCoast;
    }
    // Vehicle 0 20 m before the clothoid (a run starts from the static
    // equilibrium, which a vehicle in a curve may not reach): at 80 km/h
    // the front runs into the clothoid after 1 s, the curve after 6 s.
    c.run.start_distance = 1080.0;
    return rs::prepare_case(c, options, cache);
  };
  const std::string group2 =
      "HXD3 + 16*C70-loaded + 5*C70-empty + 23*C70-loaded + 5*C70-empty + 16*C70-loaded";
  const rs::PreparedCase one = prepare("C70-loaded");
  const double before66 = resident_bytes();
  const rs::PreparedCase train66 = prepare(group2);
  const Timing single = steps_only(one, 1, duration);
  const Timing t1 = steps_only(train66, 1, duration);
  const Timing t2 = steps_only(train66, 2, duration);
  fmt::print("66 vehicles (seed 001 group 2), FRA class 5, into R 600 m, step {:g} s, {:g} s simulated\n",
             train66.options().step, duration);
  fmt::print("  1 thread:  {:.3f}x real time\n", t1.factor());
  fmt::print("  2 threads: {:.3f}x real time, parallel efficiency {:.2f}\n", t2.factor(),
             t2.factor() / t1.factor() / 2.0);
  fmt::print("  cost per vehicle per step against one loaded C70 alone (1 thread): {:.3f}\n",
             t1.per_vehicle_step() / single.per_vehicle_step());
  fmt::print("  one loaded C70 alone: {:.2f}x real time\n", single.factor());
  {
    const rs::PreparedCase fine = prepare(group2, 1e-4);
    const Timing f2 = steps_only(fine, 2, duration);
    fmt::print("  every vehicle at 1e-4 s, 2 threads: {:.3f}x real time ({:.2f} of the case's)\n",
               f2.factor(), f2.factor() / t2.factor());
  }
  {
    // Braking: the same train in emergency from the start (the air brake's
    // pneumatics on the calling thread before each step), and the
    // pneumatics alone over the same number of steps.
    const rs::PreparedCase braked = prepare(group2, 0.0, true);
    const Timing b2 = steps_only(braked, 2, duration);
    rt::TrainAirBrake brake(braked.model());
    brake.command(rt::BrakeCommand::kEmergency);
    const auto t0 = std::chrono::steady_clock::now();
    for (long long k = 0; k < b2.steps; ++k) brake.step(braked.options().step);
    const double pneumatics = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    fmt::print("  emergency braking, 2 threads: {:.3f}x real time ({:.2f} of the traction case's); the "
               "pneumatics alone {:.1f} % of the braked run's wall time\n",
               b2.factor(), b2.factor() / t2.factor(), 100.0 * pneumatics / b2.wall);
  }

  const double after66 = resident_bytes();
  const rs::PreparedCase train300 = prepare("HXD3 + 239*C70-loaded + 60*C70-empty");
  rt::TrainState state300(train300.model());
  const double after300 = resident_bytes();
  const Timing t300 = steps_only(train300, 1, duration * 0.3);
  fmt::print("300 vehicles: cost per vehicle per step against the 66-vehicle train's (1 thread): {:.3f}\n",
             t300.per_vehicle_step() / t1.per_vehicle_step());
  fmt::print("  memory per added vehicle (model and state, tables shared): {:.3f} MB\n",
             (after300 - after66) / 234.0 / 1e6);
  fmt::print("  (the 66-vehicle train with its contact tables took {:.1f} MB)\n",
             (after66 - before66) / 1e6);
  {
    // Braking to a stop: as the vehicles slow they take more substeps (the
    // creep time constant, train_run.hpp); against the same short train at
    // its constant 80 km/h.
    const std::string short_train = "HXD3 + 10*C70-loaded";
    const Timing cruise = steps_only(prepare(short_train), 2, 10.0);
    const Timing stop = steps_only(prepare(short_train, 0.0, true), 2, 200.0);
    fmt::print("{}: emergency from 80 km/h to the stop ({:.1f} s simulated), 2 threads: {:.2f} of "
               "the real-time factor at constant 80 km/h\n",
               short_train, stop.simulated, stop.factor() / cruise.factor());
  }
  return 0;
}
