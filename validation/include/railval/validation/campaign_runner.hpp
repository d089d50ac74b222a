#pragma once
// Runs a campaign into a folder (docs/formats.md "Campaign outputs"):
//
//   DIR/runs/<id>/record.h5        the run's record (when [record] write_records)
//   DIR/runs/<id>/indices.csv      its indices (+ indices.settings.toml, by_vehicle.csv)
//   DIR/runs/<id>/positions.csv    its per-position rows
//   DIR/runs/<id>/run.toml         its stamp, written last (run_stamp.hpp)
//   DIR/positions.csv              every finished run's rows, in run order
//   DIR/runs.csv                   every run's state: kept, done or failed, with the message
//
// Resumable: a run whose stamp still holds is kept, every other one is
// (re)done; a failed run is reported while the others go on. Runs go to a
// pool of threads, or over MPI ranks (task_executor.hpp); the campaign's
// tables are written by the root only, in run order, so they are the same
// byte for byte however the runs were spread.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "railval/validation/campaign.hpp"
#include "railval/validation/positions.hpp"
#include "railval/validation/task_executor.hpp"

namespace railval::validation {

struct CampaignOptions {
  std::filesystem::path library_dir;   // vehicle library
  std::filesystem::path couplers_dir;  // coupler library
  unsigned jobs = 1;                   // runs at once in this process (each rank)
  unsigned threads_per_run = 1;        // threads stepping one run's vehicles
  bool progress = true;                // runs done / total, the current runs, time left
  std::string validate() const;
};

// One run as the plan sees it.
struct PlannedRun {
  const CampaignRun* run = nullptr;
  bool keep = false;     // its stamp holds: not redone
  std::string reason;    // why it is (re)done ("not run yet", "input ... changed")
  double estimated_cpu_s = 0;  // one core [s], from bench/train_realtime's figure
};

// Which runs a `campaign run` into `out_dir` would do, and their estimated cost.
std::vector<PlannedRun> plan_campaign(const Campaign& campaign,
                                      const std::filesystem::path& out_dir);

struct RunOutcome {
  std::string id;
  enum class State { kKept, kDone, kFailed } state = State::kDone;
  std::string message;  // the simulation's brief, or why it failed
  double wall_s = 0;
  int rank = 0;
};

struct CampaignSummary {
  std::size_t runs = 0, kept = 0, done = 0, failed = 0;
  std::vector<RunOutcome> outcomes;  // in run order (root only)
  std::vector<PositionRow> positions;  // every finished run's rows (root only)
  ExecutionSummary execution;
  bool ok() const { return failed == 0; }
  std::string brief() const;
};

// Runs what plan_campaign() says into `out_dir` (every rank calls it; only
// the root writes the campaign's tables and fills the summary's lists).
CampaignSummary run_campaign(const Campaign& campaign, const std::filesystem::path& out_dir,
                             const CampaignOptions& options, const MpiSession& mpi);

// A run's folder.
std::filesystem::path run_folder(const std::filesystem::path& out_dir, const CampaignRun& run);

}  // namespace railval::validation
