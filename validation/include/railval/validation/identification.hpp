#pragma once
// Parameter identification (`railval identify`, docs/identification.md):
// the setup's runs simulated with trial values of the fitted parameters,
// each test record's residual blocks against its vehicle of the run, the
// scalar targets against the vehicle types, all fitted by fit_solver.hpp.
//
// One trial point costs one simulation per run; the points of a Jacobian
// (and of a multi-start) are spread over the threads of this process and,
// under mpirun, over every rank (task_executor.hpp), each task one run at
// one point. Every rank builds the same Identification from the setup; the
// root runs the solver and broadcasts each batch of points, the others
// serve the batches until the root says it is done.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "railval/acquisition/record.hpp"
#include "railval/simulation/case/simulation_case.hpp"
#include "railval/validation/fit_solver.hpp"
#include "railval/validation/fitted_vehicles.hpp"
#include "railval/validation/identification_setup.hpp"
#include "railval/validation/residual_blocks.hpp"
#include "railval/validation/task_executor.hpp"

namespace railval::validation {

struct IdentificationOptions {
  std::filesystem::path library_dir;   // vehicle library (the setup's library = wins)
  std::filesystem::path couplers_dir;  // coupler library
  unsigned threads = 1;                // simulations at a time in this process, >= 1
  std::string validate() const;
};

// Where a residual comes from, for the result and the report.
struct ResidualGroup {
  std::string test;   // test name, or "scalar"
  std::string block;  // the block's name (channel, band, index; the scalar's quantity)
  std::string kind;   // time_history, spectrum, index, scalar
  std::size_t offset = 0, count = 0;  // in the residual vector
};

// A test's record beside its theory (the vehicle of its run) at one point.
struct TheoryBesideTest {
  std::string test, run;
  int position = 0;
  const acquisition::Record* test_record = nullptr;  // owned by the Identification
  acquisition::Record theory;
};

// A fit with the cost of each residual group at the start and at the estimate.
struct IdentificationOutcome {
  FitSummary fit;
  std::vector<double> group_cost_before, group_cost_after;  // per Identification::groups()
};

class Identification {
 public:
  // Reads every case, campaign, vehicle file and test record the setup
  // names, builds each run once at the start values (so a case that cannot
  // run is refused before the fit) and prepares the residual blocks.
  // Throws InputError naming the setup (or the file) for what does not fit.
  Identification(const IdentificationSetup& setup, const IdentificationOptions& options);
  ~Identification();
  Identification(const Identification&) = delete;
  Identification& operator=(const Identification&) = delete;

  const IdentificationSetup& setup() const { return setup_; }
  const FittedVehicles& fitted() const { return *fitted_; }
  std::size_t residual_count() const { return residual_count_; }
  const std::vector<ResidualGroup>& groups() const { return groups_; }

  // The residual vectors at the points, the simulations spread as said
  // above. Every rank calls it with the same points (root: the solver's;
  // others: serve()). Throws std::runtime_error naming the run and point
  // when a simulation fails.
  std::vector<std::vector<double>> evaluate(const std::vector<std::vector<double>>& points,
                                            const MpiSession& mpi) const;
  // On the root: fit_parameters over evaluate(), the batches broadcast to
  // the other ranks, then the start and the estimate once more for the
  // group costs; then tells them it is done. On the other ranks: serves the
  // root's batches and returns an empty outcome.
  IdentificationOutcome fit(const MpiSession& mpi, const FitProgressFn& progress = {}) const;

  // Each test beside its theory at `point` (for the report), on this rank.
  std::vector<TheoryBesideTest> theory_beside_tests(const std::vector<double>& point) const;
  // 0.5 Σ r² per group at `point`'s residuals.
  std::vector<double> group_costs(const std::vector<double>& residuals) const;

 private:
  struct Run;
  struct Test;
  std::vector<acquisition::Record> simulate(std::size_t run, const std::vector<double>& point,
                                            simulation::vehicle::ContactTableCache& cache) const;
  void residuals_of(std::size_t run, const std::vector<double>& point, std::span<double> out,
                    simulation::vehicle::ContactTableCache& cache) const;
  void scalar_residuals(const std::vector<double>& point, std::span<double> out,
                        simulation::vehicle::ContactTableCache& cache) const;
  std::unique_ptr<simulation::vehicle::ContactTableCache> take_cache() const;
  void give_cache(std::unique_ptr<simulation::vehicle::ContactTableCache> cache) const;

  IdentificationSetup setup_;
  IdentificationOptions options_;
  std::unique_ptr<FittedVehicles> fitted_;
  std::vector<Run> runs_;
  std::vector<ResidualGroup> groups_;
  std::size_t residual_count_ = 0;
  std::size_t scalar_offset_ = 0;
  struct CachePool;
  std::unique_ptr<CachePool> caches_;
};

}  // namespace railval::validation
