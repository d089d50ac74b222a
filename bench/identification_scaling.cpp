// Identification cost (docs/performance.md "Identification"): on a setup
// (default the shipped datasets/identification/crh380b_r1500.toml, a 20 s
// run of one vehicle),
//   1. evaluations per second: one batch of 8 trial points (a forward
//      Jacobian of 8 parameters' size) evaluated on 1 thread, then on 2, and
//      the ratio (the Jacobian's parallel efficiency = speed-up / threads);
//   2. the whole three-parameter fit on 1 thread and on 2: wall time,
//      evaluations, and the ratio; both fits must give the same estimates
//      bit for bit (the simulations are deterministic on any thread).
// Ratios are measured in the same program run (the machines are shared and
// noisy: compare ratios, not seconds across runs). Asserts nothing about
// time; exits non-zero only when the two fits disagree.
//
//   identification_scaling [SETUP.toml]

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include "railval/validation/identification.hpp"
#include "railval/validation/identification_setup.hpp"

namespace {

namespace va = railval::validation;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string setup_file =
      argc > 1 ? argv[1] : RAILVAL_SOURCE_DIR "/datasets/identification/crh380b_r1500.toml";
  const va::IdentificationSetup setup = va::read_identification_setup(setup_file);
  const va::MpiSession mpi;
  std::vector<double> wall(3), evaluations(3);
  std::vector<std::vector<double>> estimates(3);
  double batch_s[3] = {0, 0, 0};
  for (unsigned threads : {1u, 2u}) {
    va::IdentificationOptions o;
    o.library_dir = RAILVAL_SOURCE_DIR "/datasets/vehicles";
    o.couplers_dir = RAILVAL_SOURCE_DIR "/datasets/couplers";
    o.threads = threads;
    const va::Identification id(setup, o);
    std::vector<std::vector<double>> points;
    for (int k = 0; k < 8; ++k) {
      std::vector<double> p;
      for (const va::FitParameter& f : id.fitted().fit_parameters())
        p.push_back(f.start * (1.0 + 1e-3 * k));
      points.push_back(p);
    }
    auto t = std::chrono::steady_clock::now();
    id.evaluate(points, mpi);
    batch_s[threads] = seconds_since(t);
    fmt::print("batch of 8 points on {} thread(s): {:.2f} s, {:.2f} evaluations/s\n", threads,
               batch_s[threads], 8.0 / batch_s[threads]);
    t = std::chrono::steady_clock::now();
    const va::IdentificationOutcome out = id.fit(mpi);
    wall[threads] = seconds_since(t);
    evaluations[threads] = static_cast<double>(out.fit.evaluations);
    for (const va::ParameterEstimate& e : out.fit.parameters) estimates[threads].push_back(e.estimate);
    fmt::print("fit on {} thread(s): {:.1f} s wall, {} evaluations in {} batches ({:.2f} evaluations/s), "
               "{}\n",
               threads, wall[threads], out.fit.evaluations, out.fit.batches,
               evaluations[threads] / wall[threads], out.fit.brief());
  }
  const double speedup = batch_s[1] / batch_s[2];
  fmt::print("Jacobian batch: speed-up {:.2f} on 2 threads, parallel efficiency {:.2f}\n", speedup,
             speedup / 2.0);
  fmt::print("whole fit: 2 threads / 1 thread wall time {:.2f} (speed-up {:.2f})\n",
             wall[2] / wall[1], wall[1] / wall[2]);
  if (estimates[1] != estimates[2]) {
    fmt::print(stderr, "the fits on 1 and 2 threads disagree\n");
    return 1;
  }
  fmt::print("the fits on 1 and 2 threads agree bit for bit\n");
  return 0;
}
