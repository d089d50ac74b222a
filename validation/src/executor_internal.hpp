#pragma once
// Private to the executor: the worker thread pool of one process and the
// root's guarded callbacks, shared by the local run (task_executor.cpp) and
// the MPI run (mpi_executor.cpp).

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "railval/validation/task_executor.hpp"

namespace railval::validation::detail {

// `threads` worker threads that take task numbers from a queue, run work()
// with every exception caught, and leave the outcomes for the owner's thread
// to take. Only the owner's thread calls the member functions.
class WorkerPool {
 public:
  WorkerPool(unsigned threads, const TaskWork& work, int rank);
  ~WorkerPool();  // the threads end after their current task, then are joined
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void submit(std::size_t task);
  // Returns when an outcome is ready or `timeout` has passed.
  void wait_for_outcome(std::chrono::milliseconds timeout);
  // The finished outcomes, in completion order, since the last call.
  std::vector<TaskOutcome> take_outcomes();
  // The latest fraction of each running task reported since the last call.
  std::vector<std::pair<std::size_t, double>> take_progress();

 private:
  void run_worker();
  void stop_and_join();
  void report(std::size_t task, double fraction);

  const TaskWork& work_;
  const int rank_;
  std::mutex mutex_;
  std::condition_variable work_ready_, outcome_ready_;
  std::deque<std::size_t> queue_;
  std::vector<TaskOutcome> finished_;
  std::map<std::size_t, double> progress_;  // running task -> latest fraction
  bool closing_ = false;
  std::vector<std::thread> threads_;
};

// The root's done/on_progress, guarded: the first exception either throws is
// kept (and the callbacks are not called again) so that the executor can end
// every task and rank cleanly before rethrowing it.
class RootCallbacks {
 public:
  RootCallbacks(const TaskDone& done, const std::function<void(std::size_t, double)>& on_progress)
      : done_(done), on_progress_(on_progress) {}
  void done(const TaskOutcome& outcome);
  void progress(std::size_t task, double fraction);
  bool failed() const { return error_ != nullptr; }
  void rethrow_if_failed() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  const TaskDone& done_;
  const std::function<void(std::size_t, double)>& on_progress_;
  std::exception_ptr error_;
};

// How often rank 0 passes the latest progress of its own tasks to on_progress.
inline constexpr std::chrono::milliseconds kProgressInterval{100};

// Throws std::invalid_argument with options.validate()'s explanation.
void check_options(const ExecutorOptions& options);

// The MPI run (mpi_executor.cpp): mpi is active with size() > 1.
ExecutionSummary execute_tasks_mpi(const MpiSession& mpi, const std::vector<std::size_t>& tasks,
                                   const ExecutorOptions& options, const TaskWork& work,
                                   RootCallbacks& callbacks);

}  // namespace railval::validation::detail
