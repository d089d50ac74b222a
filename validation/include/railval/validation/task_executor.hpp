#pragma once
// The campaign's task executor: independent tasks (simulation runs, minutes
// of CPU each) spread over a thread pool in this process and, when the
// process was started by mpirun/mpiexec, over all MPI ranks. Rank 0 hands
// the tasks out one at a time to whichever rank has a free thread; the
// outcomes (a short payload string per task) come back to rank 0, where the
// caller writes every output, so that a run under `mpirun -n 4` writes the
// same files as a single process. See validation/docs_execution.md.

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace railval::validation {

namespace detail {
struct MpiAccess;  // the executor's access to the session's bookkeeping
}

// MPI for this process, initialised only when it was started by
// mpirun/mpiexec (OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE in the
// environment), so a plain `railval ...` never pays for or depends on an MPI
// launch. MPI_Init_thread asks for MPI_THREAD_FUNNELED: only the thread that
// created the session (the main thread) calls MPI; the worker threads never
// do. One per process, created first thing by the command; MPI_Finalize runs
// in the destructor.
//
// Under mpirun every rank must call execute_tasks() once with this session
// (an empty task list is fine). A rank whose session ends before that (bad
// input, an exception leaving the command) tells the others on its way out:
// a worker rank tells rank 0, which does the tasks without it; rank 0 tells
// every worker rank to stop. So no rank waits forever for one that has left.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const { return active_; }      // MPI initialised (started by mpirun)
  int rank() const { return rank_; }           // 0 when not active
  int size() const { return size_; }           // 1 when not active
  bool is_root() const { return rank_ == 0; }  // the rank that writes outputs

 private:
  friend struct detail::MpiAccess;
  bool active_ = false;
  int rank_ = 0;
  int size_ = 1;
  // Set by execute_tasks() once this rank has taken part in an exchange to
  // its end; until then the destructor says goodbye (see above).
  mutable bool exchanged_ = false;
};

// The end of one task, delivered to the root.
struct TaskOutcome {
  std::size_t task = 0;  // the task number given to execute_tasks
  bool ok = false;       // work() returned (false: it threw)
  std::string payload;   // what work() returned (ok only)
  std::string error;     // the exception's message (!ok only)
  int rank = 0;          // the MPI rank that ran it (0 without MPI)
  double seconds = 0;    // wall time of work() on its worker thread, s
};

struct ExecutorOptions {
  // Tasks run at a time in each process (worker threads), >= 1. Under
  // mpirun every rank uses its own options' value.
  unsigned threads = 1;
  // When set and true, no task is handed out any more (the running ones end
  // and are delivered); the tasks never started are counted in
  // ExecutionSummary::not_started. Read on the root only, by its main thread;
  // a signal handler may set it (a lock-free atomic).
  const std::atomic<bool>* stop = nullptr;

  // Empty when valid, else what is wrong ("threads: expected ..., got ...").
  std::string validate() const;
};

// Called on the root's main thread, in completion order, once per finished task.
using TaskDone = std::function<void(const TaskOutcome&)>;

// Runs one task: returns its payload (a short string sent to the root) or
// throws (the message becomes TaskOutcome::error and the other tasks go on).
// progress(fraction in [0, 1]) may be called from the worker thread while the
// task runs; the latest value per task reaches on_progress on the root's main
// thread at most every 0.1 s (rank 0's own tasks) or 0.5 s (other ranks').
using TaskWork =
    std::function<std::string(std::size_t task, const std::function<void(double)>& progress)>;

struct ExecutionSummary {
  std::size_t tasks = 0;        // tasks delivered to done (ok or failed)
  std::size_t failed = 0;       // of those, failed
  std::size_t not_started = 0;  // left when a stop was requested (or done threw)
  int ranks = 1;                // MPI ranks that took part (1 without MPI)
  unsigned threads = 1;         // worker threads per rank (this rank's)
  double wall_s = 0;            // from the call to the last outcome, s

  // "20 tasks (1 failed) on 2 ranks x 1 thread in 0.6 s".
  std::string brief() const;
};

// Runs the given task numbers (any subset, any order, each once) over the
// threads of this process or, in an active MpiSession of size > 1, over all
// ranks: rank 0's main thread hands out tasks in the order given, one to
// each free thread of any rank, and also runs `threads` worker threads
// itself; the other ranks run their worker threads and send the outcomes
// back. Every rank must call it with the same task list. On ranks > 0 it
// returns when rank 0 says stop (done is never called there): the caller
// writes outputs only on the root (is_root()).
//
// Throws std::invalid_argument when options are invalid (on every rank
// alike), before any task runs. An exception from done or on_progress stops
// the hand-out; the running tasks end (their outcomes are dropped), every
// rank is told to stop, and then the exception is rethrown on the root.
ExecutionSummary execute_tasks(const MpiSession& mpi, const std::vector<std::size_t>& tasks,
                               const ExecutorOptions& options, const TaskWork& work,
                               const TaskDone& done,
                               const std::function<void(std::size_t, double)>& on_progress = {});

}  // namespace railval::validation
