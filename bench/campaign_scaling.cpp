// Campaign throughput (docs/performance.md): runs per hour of one campaign
// (default datasets/campaigns/seed001_reduced.toml) run by the railval
// program, each time into a fresh folder, with
//   --jobs 1 --threads-per-run 1      the 1-core baseline
//   --jobs 2 --threads-per-run 1      two runs at once in one process
//   --jobs 1 --threads-per-run 2      one run, its vehicles on two threads
//   mpirun -n 2 ... --jobs 1 --threads-per-run 1   one run on each of 2 ranks
// and the ratio of each to the baseline measured in this same program run
// (machines are noisy; compare ratios, not figures across machines). Each
// configuration's positions.csv must equal the baseline's byte for byte.
// Then the campaign report: its size, and the real wall time headless
// chromium takes to open it and dump the DOM (no virtual-time budget), with
// the page's status line (charts rendered, errors, done).
//
//   campaign_scaling [CAMPAIGN.toml] [--out DIR] [--no-mpi]
//
// Not a test: it asserts nothing about time; it exits non-zero only when a
// campaign run fails or two configurations disagree.

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "headless_browser.hpp"

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t lines_in(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// Wall time of a shell command [s]; its output into `log`. -1 when it failed.
double timed(const std::string& command, const fs::path& log) {
  const auto start = std::chrono::steady_clock::now();
  const int rc = std::system((command + " > '" + log.string() + "' 2>&1").c_str());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return rc == 0 ? s : -1.0;
}

struct Config {
  std::string name, prefix, flags;
  double cores = 1;  // cores it asks for: ranks x jobs x threads
};

}  // namespace

int main(int argc, char** argv) {
  fs::path campaign = fs::path(RAILVAL_CAMPAIGNS_DIR) / "seed001_reduced.toml";
  fs::path out = fs::temp_directory_path() / "railval_campaign_scaling";
  bool mpi = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--no-mpi") {
      mpi = false;
    } else if (!a.empty() && a[0] != '-') {
      campaign = a;
    } else {
      fmt::print(stderr, "usage: campaign_scaling [CAMPAIGN.toml] [--out DIR] [--no-mpi]\n");
      return 2;
    }
  }
  // mpirun as the tests run it (tests/validation/mpi_executor_test.cpp); a
  // plain run must not see a launcher's variables.
  const std::string plain = "env -u OMPI_COMM_WORLD_SIZE -u PMIX_RANK -u PMI_SIZE ";
  const std::string mpirun = fmt::format(
      "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '{}' -n 2 --oversubscribe "
      "--mca btl self,vader --mca btl_vader_single_copy_mechanism none ",
      RAILVAL_MPIEXEC);
  std::vector<Config> configs = {{"1 job x 1 thread", plain, "--jobs 1 --threads-per-run 1", 1},
                                 {"2 jobs x 1 thread", plain, "--jobs 2 --threads-per-run 1", 2},
                                 {"1 job x 2 threads", plain, "--jobs 1 --threads-per-run 2", 2}};
  if (mpi) configs.push_back({"mpirun -n 2, 1 job x 1 thread", mpirun, "--jobs 1 --threads-per-run 1", 2});

  fs::create_directories(out);
  fmt::print("campaign: {}\nmachine: {} hardware threads, load average at start: {}\n",
             campaign.string(), std::thread::hardware_concurrency(),
             slurp("/proc/loadavg").substr(0, 14));
  fmt::print("{:<32} {:>6} {:>9} {:>10} {:>9} {:>11}  {}\n", "configuration", "runs", "wall [s]",
             "runs/hour", "vs 1 core", "efficiency", "positions.csv");
  double baseline = 0;
  std::string reference;
  int status = 0;
  for (std::size_t k = 0; k < configs.size(); ++k) {
    const Config& c = configs[k];
    const fs::path dir = out / fmt::format("config{}", k);
    fs::remove_all(dir);
    const double wall =
        timed(fmt::format("{}'{}' campaign run '{}' --out '{}' {}", c.prefix, RAILVAL_EXE,
                          campaign.string(), dir.string(), c.flags),
              out / fmt::format("config{}.log", k));
    if (wall < 0) {
      fmt::print("{:<32} FAILED: see {}\n", c.name, (out / fmt::format("config{}.log", k)).string());
      status = 1;
      continue;
    }
    const std::size_t runs = lines_in(slurp(dir / "runs.csv")) - 1;
    const double per_hour = 3600.0 * static_cast<double>(runs) / wall;
    if (k == 0) {
      baseline = per_hour;
      reference = slurp(dir / "positions.csv");
    }
    const bool same = slurp(dir / "positions.csv") == reference;
    if (!same) status = 1;
    const double ratio = baseline > 0 ? per_hour / baseline : 0;
    fmt::print("{:<32} {:>6} {:>9.1f} {:>10.1f} {:>9.2f} {:>10.0f}%  {}\n", c.name, runs, wall,
               per_hour, ratio, 100 * ratio / c.cores, same ? "same bytes" : "DIFFERS");
  }

  // The report of the baseline's folder: every run kept, so the time is the
  // report's own (reading the runs' tables, building the page).
  const fs::path report = out / "report" / "campaign.html";
  fs::create_directories(report.parent_path());
  const double write_s =
      timed(fmt::format("{}'{}' campaign run '{}' --out '{}' --jobs 1 --report '{}'", plain,
                        RAILVAL_EXE, campaign.string(), (out / "config0").string(), report.string()),
            out / "report.log");
  if (write_s < 0 || !fs::exists(report)) {
    fmt::print("report: FAILED: see {}\n", (out / "report.log").string());
    return 1;
  }
  fmt::print("report: {:.0f} kB, written in {:.2f} s (every run kept)\n",
             static_cast<double>(fs::file_size(report)) / 1024.0, write_s);
  // Real time: no virtual-time budget, chromium dumps the DOM once the page
  // has loaded and its scripts ran; then once with the tests' 20 s budget,
  // for the status line when the real-time dump came before it was done.
  for (const int budget_ms : {0, 20000}) {
    const railval::test::BrowserResult r = railval::test::open_in_chromium(report, budget_ms);
    const std::string what = budget_ms == 0 ? "real time" : "20 s virtual-time budget";
    if (r.status.is_null()) {
      fmt::print("chromium ({}): {:.2f} s, {}\n", what, r.wall_s, r.problem);
      status = 1;
      continue;
    }
    fmt::print("chromium ({}): {:.2f} s wall; charts {}, rendered {}, errors {}, blocked {}, done {}\n",
               what, r.wall_s, r.status.value("charts", -1), r.status.value("rendered", -1),
               r.status["errors"].size(), r.status["blocked"].size(), r.status.value("done", false));
  }
  return status;
}
