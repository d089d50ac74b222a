#include "railval/validation/identification.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cstring>
#include <mutex>
#include <set>
#include <stdexcept>

#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/memory_record_writer.hpp"
#include "railval/assessment/sections.hpp"
#include "railval/simulation/case/run_case.hpp"
#include "railval/simulation/vehicle/critical_speed.hpp"
#include "railval/validation/campaign.hpp"
#include "railval/validation/mpi_broadcast.hpp"
#include "railval/validation/test_record.hpp"
#include "railval/validation/vehicle_record.hpp"

namespace railval::validation {

namespace fs = std::filesystem;
namespace sv = simulation::vehicle;

struct Identification::Test {
  std::string name;
  int position = 0;
  acquisition::Record record;
  std::unique_ptr<RecordResiduals> residuals;
  bool aligned = false;    // a time-history block asks for an alignment shift
  std::size_t offset = 0;  // of its residuals in the whole vector
};

struct Identification::Run {
  std::string name;
  simulation::SimulationCase spec;  // recording only the tested vehicles
  std::vector<Test> tests;
  std::size_t offset = 0, count = 0;
};

// Contact tables (and profiles) built once, a copy per worker thread: a
// cache is not thread-safe, and its tables are shared read-only.
struct Identification::CachePool {
  std::mutex mutex;
  sv::ContactTableCache base;
  std::vector<std::unique_ptr<sv::ContactTableCache>> free;
};

std::string IdentificationOptions::validate() const {
  if (threads < 1) return fmt::format("threads: expected >= 1, got {}", threads);
  return {};
}

namespace {

std::string point_text(const std::vector<double>& point) {
  return fmt::format("({:.6g})", fmt::join(point, ", "));
}

std::string to_bytes(std::span<const double> values) {
  std::string bytes(values.size() * sizeof(double), '\0');
  if (!values.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

}  // namespace

Identification::Identification(const IdentificationSetup& setup,
                               const IdentificationOptions& options)
    : setup_(setup), options_(options), caches_(std::make_unique<CachePool>()) {
  if (const std::string problem = options.validate(); !problem.empty())
    throw std::invalid_argument(problem);
  if (setup_.library_dir) options_.library_dir = *setup_.library_dir;
  const std::string file = setup_.file.string();
  caches_->base.set_keep_profiles(true);

  // The runs' cases, each built once as the files say (which reads them).
  std::vector<fs::path> vehicle_files;
  for (const IdentificationRun& r : setup_.runs) {
    Run run;
    run.name = r.name;
    std::vector<assessment::Section> sections;
    if (!r.case_file.empty()) {
      run.spec = simulation::read_simulation_case(r.case_file, options_.library_dir);
      sections = setup_.sections_file ? assessment::read_sections(*setup_.sections_file)
                                      : line_sections(run.spec);
    } else {
      const Campaign campaign = read_campaign(r.campaign_file, options_.library_dir);
      const CampaignRun* found = nullptr;
      for (const CampaignRun& c : campaign.runs)
        if (c.id == r.campaign_run) found = &c;
      if (found == nullptr)
        throw_input_error({file, r.line, "run.campaign_run"},
                          fmt::format("run '{}' is not in the campaign {}", r.campaign_run,
                                      r.campaign_file.string()));
      run.spec = campaign_case(campaign, *found);
      sections = setup_.sections_file ? assessment::read_sections(*setup_.sections_file)
                                      : campaign_sections(campaign, run.spec);
    }
    std::set<std::size_t> positions;
    for (const IdentificationTest& t : r.tests) positions.insert(static_cast<std::size_t>(t.position));
    if (run.spec.is_train()) {
      run.spec.record_all = false;
      run.spec.run.recorded.assign(positions.begin(), positions.end());
    } else if (!positions.empty() && *positions.rbegin() != 0) {
      throw_input_error({file, r.line, "run.test.position"},
                        fmt::format("run '{}' is a single vehicle: expected position 0, got {}",
                                    r.name, *positions.rbegin()));
    }
    try {
      const simulation::PreparedCase prepared = simulation::prepare_case(
          run.spec, {options_.library_dir, options_.couplers_dir, 1, {}}, caches_->base);
      for (const auto& v : prepared.model().vehicles) vehicle_files.emplace_back(v.type->source);
    } catch (const std::invalid_argument& e) {
      throw_input_error({file, r.line, "run"}, fmt::format("run '{}': {}", r.name, e.what()));
    }
    for (const IdentificationTest& t : r.tests) {
      Test test;
      test.name = t.name;
      test.position = t.position;
      test.record = read_test_record(t.record, t.calibration, t.zero_from_s,
                                     {file, t.line, "run.test.calibration"});
      std::vector<ResidualBlock> blocks;
      for (const ResidualSpec& s : setup_.residuals)
        if (s.tests.empty() || std::find(s.tests.begin(), s.tests.end(), t.name) != s.tests.end()) {
          blocks.push_back(s.block);
          if (const auto* b = std::get_if<TimeHistoryBlock>(&s.block))
            test.aligned = test.aligned || b->max_shift > 0;
        }
      if (blocks.empty())
        throw_input_error({file, t.line, "run.test"},
                          fmt::format("test '{}': no [[residual]] block names it", t.name));
      ResidualContext context;
      context.assess = setup_.assess;
      context.sections = sections;
      test.residuals = std::make_unique<RecordResiduals>(test.record, std::move(blocks),
                                                         std::move(context), t.record.string());
      run.tests.push_back(std::move(test));
    }
    runs_.push_back(std::move(run));
  }
  fitted_ = std::make_unique<FittedVehicles>(setup_.parameters, vehicle_files, setup_.file);
  const std::vector<std::string> types = fitted_->fitted_types();
  for (ScalarTarget& s : setup_.scalars) {
    if (!s.vehicle.empty() &&
        std::find(types.begin(), types.end(), s.vehicle) == types.end())
      throw_input_error({file, s.line, "scalar.vehicle"},
                        fmt::format("expected a fitted vehicle type ({}), got '{}'",
                                    fmt::join(types, ", "), s.vehicle));
    if (s.vehicle.empty() && types.size() != 1)
      throw_input_error({file, s.line, "scalar.vehicle"},
                        fmt::format("several types are fitted ({}): expected vehicle = \"NAME\"",
                                    fmt::join(types, ", ")));
    if (s.vehicle.empty()) s.vehicle = types.front();  // the one fitted type
  }

  // Alignment from the start's theory, where a block asks for it.
  const std::vector<double> start = [&] {
    std::vector<double> x;
    for (const FitParameter& p : fitted_->fit_parameters()) x.push_back(p.start);
    return x;
  }();
  for (std::size_t j = 0; j < runs_.size(); ++j) {
    std::vector<acquisition::Record> theory;  // simulated once, when a test asks
    for (std::size_t k = 0; k < runs_[j].tests.size(); ++k) {
      Test& t = runs_[j].tests[k];
      if (!t.aligned) continue;
      if (theory.empty()) theory = simulate(j, start, caches_->base);
      t.residuals->estimate_alignment(theory[k]);  // kept in the test's RecordResiduals
    }
  }

  // Offsets and groups.
  std::size_t at = 0;
  for (Run& run : runs_) {
    run.offset = at;
    for (Test& t : run.tests) {
      t.offset = at;
      for (const ResidualBlockInfo& b : t.residuals->blocks())
        groups_.push_back({t.name, b.name, b.kind, at + b.offset, b.count});
      at += t.residuals->size();
    }
    run.count = at - run.offset;
  }
  scalar_offset_ = at;
  for (const ScalarTarget& s : setup_.scalars) groups_.push_back({"scalar", s.quantity, "scalar", at++, 1});
  residual_count_ = at;
}

Identification::~Identification() = default;

std::unique_ptr<sv::ContactTableCache> Identification::take_cache() const {
  const std::lock_guard lock(caches_->mutex);
  if (caches_->free.empty()) return std::make_unique<sv::ContactTableCache>(caches_->base);
  auto cache = std::move(caches_->free.back());
  caches_->free.pop_back();
  return cache;
}

void Identification::give_cache(std::unique_ptr<sv::ContactTableCache> cache) const {
  const std::lock_guard lock(caches_->mutex);
  caches_->free.push_back(std::move(cache));
}

std::vector<acquisition::Record> Identification::simulate(std::size_t j,
                                                          const std::vector<double>& point,
                                                          sv::ContactTableCache& cache) const {
  const Run& run = runs_[j];
  const simulation::PreparedCase prepared = simulation::prepare_case(
      run.spec, {options_.library_dir, options_.couplers_dir, 1, fitted_->loader(point)}, cache);
  acquisition::MemoryRecordWriter writer(prepared.header());
  const simulation::train::TrainRunSummary summary = simulation::run_case(prepared, writer);
  if (!summary.ok())
    throw std::runtime_error(fmt::format(
        "run '{}' at {}: the simulation failed ({})", run.name, point_text(point),
        summary.divergence ? "it diverged" : "a vehicle's static equilibrium did not settle"));
  acquisition::Record record = writer.take();
  std::vector<acquisition::Record> out;
  for (const Test& t : run.tests)
    out.push_back(run.spec.is_train() ? vehicle_record(record, t.position, run.name) : record);
  return out;
}

void Identification::residuals_of(std::size_t j, const std::vector<double>& point,
                                  std::span<double> out, sv::ContactTableCache& cache) const {
  const Run& run = runs_[j];
  const std::vector<acquisition::Record> theory = simulate(j, point, cache);
  for (std::size_t k = 0; k < run.tests.size(); ++k) {
    const Test& t = run.tests[k];
    t.residuals->evaluate(theory[k], out.subspan(t.offset - run.offset, t.residuals->size()));
  }
}

void Identification::scalar_residuals(const std::vector<double>& point, std::span<double> out,
                                      sv::ContactTableCache& cache) const {
  for (std::size_t i = 0; i < setup_.scalars.size(); ++i) {
    const ScalarTarget& s = setup_.scalars[i];
    const std::string& name = s.vehicle;  // resolved when constructed
    const sv::VehicleType vehicle =
        sv::build_vehicle_type(fitted_->parameters_with(name, point), cache);
    double value = 0;
    if (s.quantity == "static_axle_load_kN") {
      value = 1e-3 * vehicle.static_axle_load();
    } else {
      sv::CriticalSpeedOptions o;
      // A bisection to 1e-4 m/s, so the figure varies smoothly with the
      // parameters (the default 0.1 m/s would be a staircase).
      o.tolerance = 1e-4;
      const sv::CriticalSpeedSummary c = sv::linear_critical_speed(vehicle, o);
      if (!c.found)
        throw std::runtime_error(fmt::format("{} at {}: no linear critical speed in {}-{} km/h",
                                             name, point_text(point), 3.6 * o.speed_min,
                                             3.6 * o.speed_max));
      value = 3.6 * c.speed;
    }
    out[i] = (value - s.measured) / s.sigma;
  }
}

std::vector<std::vector<double>> Identification::evaluate(
    const std::vector<std::vector<double>>& points, const MpiSession& mpi) const {
  const std::size_t per_point = runs_.size() + (setup_.scalars.empty() ? 0 : 1);
  std::vector<std::size_t> tasks(points.size() * per_point);
  for (std::size_t t = 0; t < tasks.size(); ++t) tasks[t] = t;
  std::vector<std::vector<double>> out(points.size(), std::vector<double>(residual_count_));
  std::vector<std::string> errors;
  ExecutorOptions executor;
  executor.threads = options_.threads;
  const TaskWork work = [&](std::size_t task, const std::function<void(double)>&) {
    const std::size_t p = task / per_point, j = task % per_point;
    const bool scalar = j == runs_.size();
    std::vector<double> r(scalar ? setup_.scalars.size() : runs_[j].count);
    if (r.empty()) return std::string();  // a run that only names the vehicles
    auto cache = take_cache();
    try {
      scalar ? scalar_residuals(points[p], r, *cache) : residuals_of(j, points[p], r, *cache);
    } catch (...) {
      give_cache(std::move(cache));
      throw;
    }
    give_cache(std::move(cache));
    return to_bytes(r);
  };
  const TaskDone done = [&](const TaskOutcome& o) {
    if (!o.ok) {
      errors.push_back(o.error);
      return;
    }
    const std::size_t p = o.task / per_point, j = o.task % per_point;
    const std::size_t offset = j == runs_.size() ? scalar_offset_ : runs_[j].offset;
    std::memcpy(out[p].data() + offset, o.payload.data(), o.payload.size());
  };
  execute_tasks(mpi, tasks, executor, work, done);
  if (!errors.empty())
    throw std::runtime_error(fmt::format("{} of {} simulations failed; the first: {}",
                                         errors.size(), tasks.size(), errors.front()));
  return out;
}

IdentificationOutcome Identification::fit(const MpiSession& mpi,
                                          const FitProgressFn& progress) const {
  const std::size_t n = fitted_->fit_parameters().size();
  if (!mpi.is_root()) {
    // Serve the root's batches: [n, point 1, point 2, ...]; empty when done.
    for (;;) {
      const std::vector<double> wire = broadcast_from_root(mpi, std::vector<double>{});
      if (wire.empty()) return {};
      std::vector<std::vector<double>> points;
      for (std::size_t at = 1; at + n <= wire.size(); at += n)
        points.emplace_back(wire.begin() + static_cast<std::ptrdiff_t>(at),
                            wire.begin() + static_cast<std::ptrdiff_t>(at + n));
      evaluate(points, mpi);
    }
  }
  const bool distributed = mpi.active() && mpi.size() > 1;
  const BatchResiduals batch = [&](const std::vector<std::vector<double>>& points) {
    if (distributed) {
      std::vector<double> wire{static_cast<double>(n)};
      for (const auto& p : points) wire.insert(wire.end(), p.begin(), p.end());
      broadcast_from_root(mpi, std::move(wire));
    }
    return evaluate(points, mpi);
  };
  IdentificationOutcome out;
  try {
    out.fit = fit_parameters(fitted_->fit_parameters(), residual_count_, batch, setup_.solver,
                             progress);
    std::vector<double> start, estimate;
    for (const ParameterEstimate& e : out.fit.parameters) {
      start.push_back(e.start);
      estimate.push_back(e.estimate);
    }
    const std::vector<std::vector<double>> r = batch({start, estimate});
    out.group_cost_before = group_costs(r[0]);
    out.group_cost_after = group_costs(r[1]);
  } catch (...) {
    if (distributed) broadcast_from_root(mpi, std::vector<double>{});
    throw;
  }
  if (distributed) broadcast_from_root(mpi, std::vector<double>{});
  return out;
}

std::vector<TheoryBesideTest> Identification::theory_beside_tests(
    const std::vector<double>& point) const {
  std::vector<TheoryBesideTest> out;
  auto cache = take_cache();
  for (std::size_t j = 0; j < runs_.size(); ++j) {
    std::vector<acquisition::Record> theory = simulate(j, point, *cache);
    for (std::size_t k = 0; k < theory.size(); ++k)
      out.push_back({runs_[j].tests[k].name, runs_[j].name, runs_[j].tests[k].position,
                     &runs_[j].tests[k].record, std::move(theory[k])});
  }
  give_cache(std::move(cache));
  return out;
}

std::vector<double> Identification::group_costs(const std::vector<double>& r) const {
  std::vector<double> out;
  for (const ResidualGroup& g : groups_) {
    double sum = 0;
    for (std::size_t i = g.offset; i < g.offset + g.count; ++i) sum += r[i] * r[i];
    out.push_back(0.5 * sum);
  }
  return out;
}

}  // namespace railval::validation
