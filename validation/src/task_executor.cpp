// The executor on one process: the worker thread pool, the root's guarded
// callbacks, and the local hand-out loop. The MPI run is mpi_executor.cpp.
#include "railval/validation/task_executor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "executor_internal.hpp"

namespace railval::validation {
namespace {

using Clock = std::chrono::steady_clock;

// More threads than this is a typo (a campaign run needs memory for its
// contact tables and train state; no machine runs thousands at once).
constexpr unsigned kMaximumThreads = 1024;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Hands the tasks out to the pool, at most `threads` at a time so that a stop
// leaves the rest unstarted, and delivers outcomes and progress.
ExecutionSummary execute_local(const std::vector<std::size_t>& tasks,
                               const ExecutorOptions& options, const TaskWork& work,
                               detail::RootCallbacks& callbacks) {
  const auto start = Clock::now();
  ExecutionSummary summary;
  summary.threads = options.threads;
  if (tasks.empty()) return summary;
  const std::size_t threads = std::min<std::size_t>(options.threads, tasks.size());
  detail::WorkerPool pool(static_cast<unsigned>(threads), work, 0);
  std::size_t next = 0, in_flight = 0;
  auto last_progress = Clock::now();
  for (;;) {
    const bool stopping = callbacks.failed() || (options.stop != nullptr && options.stop->load());
    while (!stopping && in_flight < threads && next < tasks.size()) {
      pool.submit(tasks[next++]);
      ++in_flight;
    }
    if (in_flight == 0) break;
    // Sleep until an outcome or the next progress tick (no busy wait).
    const auto since =
        std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - last_progress);
    pool.wait_for_outcome(
        std::max(std::chrono::milliseconds(1), detail::kProgressInterval - since));
    if (Clock::now() - last_progress >= detail::kProgressInterval) {
      for (const auto& [task, fraction] : pool.take_progress()) callbacks.progress(task, fraction);
      last_progress = Clock::now();
    }
    for (const TaskOutcome& outcome : pool.take_outcomes()) {
      --in_flight;
      if (callbacks.failed()) continue;  // the caller's callback threw: drain only
      ++summary.tasks;
      if (!outcome.ok) ++summary.failed;
      callbacks.done(outcome);
    }
  }
  summary.not_started = tasks.size() - next;
  summary.wall_s = seconds_since(start);
  return summary;
}

}  // namespace

std::string ExecutorOptions::validate() const {
  if (threads < 1 || threads > kMaximumThreads) {
    return fmt::format("threads: expected a count in [1, {}], got {}", kMaximumThreads, threads);
  }
  return {};
}

std::string ExecutionSummary::brief() const {
  std::string s = fmt::format("{} task{}", tasks, tasks == 1 ? "" : "s");
  if (failed > 0) s += fmt::format(" ({} failed)", failed);
  s += fmt::format(" on {} rank{} x {} thread{} in {:.1f} s", ranks, ranks == 1 ? "" : "s", threads,
                   threads == 1 ? "" : "s", wall_s);
  if (not_started > 0) s += fmt::format("; stopped with {} not started", not_started);
  return s;
}

namespace detail {

WorkerPool::WorkerPool(unsigned threads, const TaskWork& work, int rank)
    : work_(work), rank_(rank) {
  try {
    for (unsigned k = 0; k < threads; ++k) threads_.emplace_back([this] { run_worker(); });
  } catch (...) {
    stop_and_join();  // std::system_error when a thread cannot start: end the ones started
    throw;
  }
}

WorkerPool::~WorkerPool() { stop_and_join(); }

void WorkerPool::stop_and_join() {
  {
    const std::lock_guard lock(mutex_);
    closing_ = true;
    queue_.clear();
  }
  work_ready_.notify_all();
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
}

void WorkerPool::submit(std::size_t task) {
  {
    const std::lock_guard lock(mutex_);
    queue_.push_back(task);
  }
  work_ready_.notify_one();
}

void WorkerPool::wait_for_outcome(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  outcome_ready_.wait_for(lock, timeout, [this] { return !finished_.empty(); });
}

std::vector<TaskOutcome> WorkerPool::take_outcomes() {
  const std::lock_guard lock(mutex_);
  return std::exchange(finished_, {});
}

std::vector<std::pair<std::size_t, double>> WorkerPool::take_progress() {
  const std::lock_guard lock(mutex_);
  std::vector<std::pair<std::size_t, double>> out(progress_.begin(), progress_.end());
  progress_.clear();
  return out;
}

void WorkerPool::report(std::size_t task, double fraction) {
  if (!std::isfinite(fraction)) return;
  const std::lock_guard lock(mutex_);
  progress_[task] = std::clamp(fraction, 0.0, 1.0);
}

void WorkerPool::run_worker() {
  for (;;) {
    std::size_t task = 0;
    {
      std::unique_lock lock(mutex_);
      work_ready_.wait(lock, [this] { return closing_ || !queue_.empty(); });
      if (closing_) return;
      task = queue_.front();
      queue_.pop_front();
    }
    TaskOutcome outcome;
    outcome.task = task;
    outcome.rank = rank_;
    const auto start = Clock::now();
    const std::function<void(double)> progress = [this, task](double f) { report(task, f); };
    try {
      outcome.payload = work_(task, progress);
      outcome.ok = true;
    } catch (const std::exception& e) {
      outcome.error = e.what();
    } catch (...) {
      outcome.error = "unknown exception (not derived from std::exception)";
    }
    outcome.seconds = seconds_since(start);
    {
      const std::lock_guard lock(mutex_);
      progress_.erase(task);  // the outcome supersedes the task's progress
      finished_.push_back(std::move(outcome));
    }
    outcome_ready_.notify_one();
  }
}

void RootCallbacks::done(const TaskOutcome& outcome) {
  if (error_ || !done_) return;
  try {
    done_(outcome);
  } catch (...) {
    error_ = std::current_exception();
  }
}

void RootCallbacks::progress(std::size_t task, double fraction) {
  if (error_ || !on_progress_) return;
  try {
    on_progress_(task, fraction);
  } catch (...) {
    error_ = std::current_exception();
  }
}

void check_options(const ExecutorOptions& options) {
  if (const std::string why = options.validate(); !why.empty()) {
    throw std::invalid_argument("executor options: " + why);
  }
}

}  // namespace detail

ExecutionSummary execute_tasks(const MpiSession& mpi, const std::vector<std::size_t>& tasks,
                               const ExecutorOptions& options, const TaskWork& work,
                               const TaskDone& done,
                               const std::function<void(std::size_t, double)>& on_progress) {
  detail::check_options(options);
  std::vector<std::size_t> sorted = tasks;
  std::sort(sorted.begin(), sorted.end());
  if (const auto twice = std::adjacent_find(sorted.begin(), sorted.end()); twice != sorted.end()) {
    throw std::invalid_argument(
        fmt::format("tasks: expected distinct task numbers, got {} more than once", *twice));
  }
  detail::RootCallbacks callbacks(done, on_progress);
  ExecutionSummary summary = mpi.active() && mpi.size() > 1
                                 ? detail::execute_tasks_mpi(mpi, tasks, options, work, callbacks)
                                 : execute_local(tasks, options, work, callbacks);
  callbacks.rethrow_if_failed();
  return summary;
}

}  // namespace railval::validation
