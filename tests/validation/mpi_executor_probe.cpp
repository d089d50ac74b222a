// Test program for the executor across processes (mpi_executor_test.cpp runs
// it plainly and under mpirun). It runs --tasks N tasks, handed out in
// reverse order, whose payload is a deterministic function of the task
// number, and on the root writes them sorted by task to --out, and which rank
// ran each to --ranks.
//
//   mpi_executor_probe --tasks N --out FILE --ranks FILE [--threads T]
//                      [--sleep-ms MS] [--quit-rank R]
//
// Tasks with task % 7 == 3 throw (their message goes to --out); task 5's
// payload is 200 000 bytes (longer than any MPI eager limit, so it travels by
// rendezvous). --quit-rank R: rank R leaves before the exchange, as a rank
// whose campaign would not load, and the process exits 2 there.
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "railval/validation/task_executor.hpp"

namespace rv = railval::validation;

namespace {

// Basel partial sum: sum_{k=1}^{1000 + task} 1/k^2, printed with 17 digits,
// the same on every rank (same build, same order of additions).
std::string payload_of(std::size_t task) {
  if (task % 7 == 3) throw std::runtime_error(fmt::format("task {}: deliberate failure", task));
  double sum = 0;
  for (std::size_t k = 1; k <= 1000 + task; ++k)
    sum += 1.0 / (static_cast<double>(k) * static_cast<double>(k));
  std::string payload = fmt::format("{:.17g}", sum);
  if (task == 5) {
    std::string big;
    for (std::size_t k = 0; big.size() < 200000; ++k) big += static_cast<char>('a' + k % 26);
    payload += " " + big;
  }
  return payload;
}

int run(int argc, char** argv) {
  std::map<std::string, std::string> args;
  for (int i = 1; i + 1 < argc; i += 2) args[argv[i]] = argv[i + 1];
  auto number = [&](const std::string& key, long fallback) {
    const auto it = args.find(key);
    return it == args.end() ? fallback : std::stol(it->second);
  };
  const auto tasks_n = static_cast<std::size_t>(number("--tasks", 20));
  const auto sleep_ms = number("--sleep-ms", 0);
  const long quit_rank = number("--quit-rank", -1);
  rv::ExecutorOptions options;
  options.threads = static_cast<unsigned>(number("--threads", 1));

  rv::MpiSession mpi;
  if (mpi.rank() == quit_rank) {
    std::fprintf(stderr, "probe: rank %d leaves before the exchange\n", mpi.rank());
    return 2;
  }
  std::vector<std::size_t> tasks;
  for (std::size_t t = tasks_n; t-- > 0;) tasks.push_back(t);
  std::map<std::size_t, rv::TaskOutcome> outcomes;
  const auto work = [&](std::size_t task, const std::function<void(double)>& progress) {
    progress(0.5);
    std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms));
    return payload_of(task);
  };
  const rv::ExecutionSummary summary = rv::execute_tasks(
      mpi, tasks, options, work, [&](const rv::TaskOutcome& o) { outcomes[o.task] = o; });
  if (!mpi.is_root()) return 0;
  std::ofstream out(args.at("--out"), std::ios::binary),
      ranks(args.at("--ranks"), std::ios::binary);
  for (const auto& [task, o] : outcomes) {
    out << task << (o.ok ? " ok " + o.payload : " failed " + o.error) << "\n";
    ranks << task << " " << o.rank << "\n";
  }
  std::printf("%s\n", summary.brief().c_str());
  return out && ranks ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "probe: failed: %s\n", e.what());
    return 1;
  }
}
