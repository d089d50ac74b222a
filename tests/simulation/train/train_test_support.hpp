#pragma once
// Shared by the train suites: library trains built once per test binary (the
// contact tables take seconds), a discarding record writer, runs on a level
// straight smooth line.

#include <memory>
#include <string>

#include "railval/acquisition/record_io.hpp"
#include "railval/simulation/train/formation.hpp"
#include "railval/simulation/train/train_run.hpp"

namespace railval::simulation::train::test {

inline vehicle::ContactTableCache& shared_cache() {
  static vehicle::ContactTableCache cache;
  return cache;
}

inline TrainBuildOptions library_options() {
  TrainBuildOptions o;
  o.library_dir = RAILVAL_VEHICLES_DIR;
  o.couplers_dir = RAILVAL_COUPLERS_DIR;
  o.base_dir = RAILVAL_CASES_DIR;
  return o;
}

inline TrainModel library_train(const std::string& formation) {
  return build_train_model(formation, library_options(), shared_cache());
}

// Keeps nothing: for runs whose checks read the state, not the record.
class NullWriter : public acquisition::RecordWriter {
 public:
  void write(const acquisition::Block& block) override { rows += block.rows(); }
  void commit() override {}
  std::size_t rows = 0;
};

// Keeps every block's values per channel (for short runs).
class MemoryWriter : public acquisition::RecordWriter {
 public:
  explicit MemoryWriter(const acquisition::RecordHeader& header) : header(header) {
    columns.resize(header.channels.size());
  }
  void write(const acquisition::Block& block) override {
    for (std::size_t c = 0; c < columns.size(); ++c)
      for (std::size_t r = 0; r < block.rows(); ++r) columns[c].push_back(block.column(c)[r]);
  }
  void commit() override {}
  const std::vector<double>& channel(const std::string& name) const {
    for (std::size_t c = 0; c < header.channels.size(); ++c)
      if (header.channels[c].name == name) return columns[c];
    throw std::out_of_range("no channel " + name);
  }
  acquisition::RecordHeader header;
  std::vector<std::vector<double>> columns;
};

// An operated run of a train whose vehicle 0 is an HXD3, as the seed-001
// cases run it: 2e-4 s with the locomotive on two substeps, 100 Hz output,
// vehicle 0 starting at `start` m; on one thread (ctest runs tests side by
// side, and the results are bit-identical for any thread count).
inline TrainRunOptions operated(const TrainModel& model, double kmh, double duration, double start,
                         const Operation& operation) {
  TrainRunOptions o;
  o.initial_speed = kmh / 3.6;
  o.duration = duration;
  o.step = 2e-4;
  o.substeps.assign(model.vehicles.size(), 1);
  o.substeps[0] = 2;
  o.output_interval = 1e-2;
  o.start_distance = start;
  o.body_channels = false;
  o.operation = operation;
  o.threads = 1;
  return o;
}

// The train's mass with each wheelset's rotating inertia I_y / r0^2: what a
// longitudinal force accelerates when the wheels roll (kg).
inline double rolling_mass(const vehicle::VehicleType& v) {
  double m = v.total_mass();
  for (const vehicle::WheelsetSpec& w : v.wheelsets)
    m += v.bodies[w.body].inertia.y() / (w.nominal_radius * w.nominal_radius);
  return m;
}

}  // namespace railval::simulation::train::test
