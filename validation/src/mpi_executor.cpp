// The executor across MPI ranks, and the MPI session. Only the main thread of
// each rank calls MPI (MPI_THREAD_FUNNELED); the worker threads of the pool
// hand their outcomes to it through the pool's mutex and condition variable.
//
// Protocol (MPI_COMM_WORLD, point to point, rank 0 = root):
//   worker -> root  kHello    uint32 threads: this rank can run that many at once
//   root -> worker  kTask     uint64 task number, one per free thread
//   worker -> root  kProgress uint64 task, double fraction (at most every 0.5 s)
//   worker -> root  kOutcome  the encoded TaskOutcome; frees one thread
//   root -> worker  kStop     when no task is left (or a stop is requested) and
//                             the rank has none running; it returns then
//   worker -> root  kQuit     the rank's session ends without (or in the middle
//                             of) the exchange: its running tasks fail
// Messages from one rank arrive in the order sent (MPI's non-overtaking rule
// for receives that match any tag), so a task's progress never follows its
// outcome.
#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "executor_internal.hpp"

namespace railval::validation {

namespace detail {
struct MpiAccess {
  static void set_exchanged(const MpiSession& mpi) { mpi.exchanged_ = true; }
};
}  // namespace detail

namespace {

using Clock = std::chrono::steady_clock;

enum Tag : int { kHello = 1, kTask, kProgress, kOutcome, kStop, kQuit };

// The root's idle wait between polls: short against a run of minutes, long
// enough that an idle root costs no measurable CPU (500 wake-ups a second).
constexpr std::chrono::milliseconds kPollInterval{2};
// How often a worker rank sends its tasks' progress to the root.
constexpr std::chrono::milliseconds kRemoteProgressInterval{500};

bool launched_by_mpirun() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

void send_bytes(const std::string& bytes, int to, Tag tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

void send_empty(int to, Tag tag) { MPI_Send(nullptr, 0, MPI_BYTE, to, tag, MPI_COMM_WORLD); }

// Receives the message that `status` (from a probe) describes, of any length.
std::string receive_bytes(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  std::string bytes(static_cast<std::size_t>(count), '\0');
  MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return bytes;
}

// Native byte order: every rank of one job runs the same railval build.
template <typename T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  template <typename T>
  T get() {
    T value{};
    need(sizeof(T));
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  std::string text(std::uint64_t length) {
    need(length);
    std::string s = bytes_.substr(at_, length);
    at_ += length;
    return s;
  }

 private:
  void need(std::uint64_t n) const {
    if (n > bytes_.size() - at_) {
      throw std::runtime_error("executor: a truncated MPI message (expected " + std::to_string(n) +
                               " more bytes, got " + std::to_string(bytes_.size() - at_) + ")");
    }
  }
  const std::string& bytes_;
  std::size_t at_ = 0;
};

std::string encode(const TaskOutcome& o) {
  std::string out;
  put<std::uint64_t>(out, o.task);
  put<std::uint8_t>(out, o.ok ? 1 : 0);
  put<std::int32_t>(out, o.rank);
  put<double>(out, o.seconds);
  put<std::uint64_t>(out, o.payload.size());
  put<std::uint64_t>(out, o.error.size());
  out += o.payload;
  out += o.error;
  return out;
}

TaskOutcome decode(const std::string& bytes) {
  Reader in(bytes);
  TaskOutcome o;
  o.task = in.get<std::uint64_t>();
  o.ok = in.get<std::uint8_t>() != 0;
  o.rank = in.get<std::int32_t>();
  o.seconds = in.get<double>();
  const auto payload = in.get<std::uint64_t>(), error = in.get<std::uint64_t>();
  o.payload = in.text(payload);
  o.error = in.text(error);
  return o;
}

// What rank 0 knows of another rank.
struct RemoteRank {
  bool joined = false;  // said hello
  bool ended = false;   // told to stop, or quit
  unsigned free = 0;    // threads without a task
  std::set<std::size_t> running;
};

ExecutionSummary run_root(const MpiSession& mpi, const std::vector<std::size_t>& tasks,
                          const ExecutorOptions& options, const TaskWork& work,
                          detail::RootCallbacks& callbacks) {
  const auto start = Clock::now();
  ExecutionSummary summary;
  summary.threads = options.threads;
  std::vector<RemoteRank> ranks(static_cast<std::size_t>(mpi.size()));
  ranks[0].joined = ranks[0].ended = true;  // the root itself: its pool below
  detail::WorkerPool pool(options.threads, work, 0);
  std::size_t next = 0, local_in_flight = 0;
  std::map<std::size_t, double> remote_progress;  // latest, not yet delivered
  auto last_progress = Clock::now();

  auto deliver = [&](const TaskOutcome& outcome) {
    if (callbacks.failed()) return;  // the caller's callback threw: drain only
    ++summary.tasks;
    if (!outcome.ok) ++summary.failed;
    callbacks.done(outcome);
  };

  for (;;) {
    const bool stopping = callbacks.failed() || (options.stop != nullptr && options.stop->load());
    while (!stopping && local_in_flight < options.threads && next < tasks.size()) {
      pool.submit(tasks[next++]);
      ++local_in_flight;
    }
    bool all_ended = true;
    for (int r = 1; r < mpi.size(); ++r) {
      RemoteRank& rank = ranks[static_cast<std::size_t>(r)];
      while (!stopping && !rank.ended && rank.free > 0 && next < tasks.size()) {
        const auto task = static_cast<std::uint64_t>(tasks[next++]);
        MPI_Send(&task, 1, MPI_UINT64_T, r, kTask, MPI_COMM_WORLD);
        rank.running.insert(task);
        --rank.free;
      }
      if (rank.joined && !rank.ended && rank.running.empty() &&
          (stopping || next == tasks.size())) {
        send_empty(r, kStop);
        rank.ended = true;
      }
      all_ended = all_ended && rank.ended;
    }
    if (all_ended && local_in_flight == 0 && (stopping || next == tasks.size())) break;

    // Everything that has arrived from the other ranks.
    bool received = false;
    for (;;) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
      if (flag == 0) break;
      received = true;
      const std::string bytes = receive_bytes(status);
      RemoteRank& rank = ranks[static_cast<std::size_t>(status.MPI_SOURCE)];
      Reader in(bytes);
      switch (status.MPI_TAG) {
        case kHello:
          rank.joined = true;
          rank.free = in.get<std::uint32_t>();
          break;
        case kProgress: {
          const auto task = in.get<std::uint64_t>();
          const auto fraction = in.get<double>();
          if (rank.running.count(task) != 0) remote_progress[task] = fraction;
          break;
        }
        case kOutcome: {
          const TaskOutcome outcome = decode(bytes);
          rank.running.erase(outcome.task);
          remote_progress.erase(outcome.task);
          ++rank.free;
          deliver(outcome);
          break;
        }
        case kQuit:
          // The rank's session ended outside the exchange: what it was
          // running will not come back.
          rank.ended = true;
          for (const std::size_t task : rank.running) {
            TaskOutcome lost;
            lost.task = task;
            lost.rank = status.MPI_SOURCE;
            lost.error =
                "rank " + std::to_string(status.MPI_SOURCE) + " ended before finishing this task";
            remote_progress.erase(task);
            deliver(lost);
          }
          rank.running.clear();
          break;
        default:
          throw std::logic_error("executor: unexpected MPI tag " + std::to_string(status.MPI_TAG));
      }
    }

    pool.wait_for_outcome(received ? std::chrono::milliseconds(0) : kPollInterval);
    if (Clock::now() - last_progress >= detail::kProgressInterval) {
      for (const auto& [task, fraction] : pool.take_progress()) callbacks.progress(task, fraction);
      for (const auto& [task, fraction] : remote_progress) callbacks.progress(task, fraction);
      remote_progress.clear();
      last_progress = Clock::now();
    }
    for (const TaskOutcome& outcome : pool.take_outcomes()) {
      --local_in_flight;
      deliver(outcome);
    }
  }
  summary.ranks = 1;
  for (int r = 1; r < mpi.size(); ++r) summary.ranks += ranks[static_cast<std::size_t>(r)].joined;
  summary.not_started = tasks.size() - next;
  summary.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return summary;
}

ExecutionSummary run_worker(const MpiSession& mpi, const ExecutorOptions& options,
                            const TaskWork& work) {
  const auto start = Clock::now();
  ExecutionSummary summary;
  summary.threads = options.threads;
  summary.ranks = mpi.size();
  std::string hello;
  put<std::uint32_t>(hello, options.threads);
  send_bytes(hello, 0, kHello);
  detail::WorkerPool pool(options.threads, work, mpi.rank());
  auto last_progress = Clock::now();
  for (bool stop = false; !stop;) {
    for (;;) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
      if (flag == 0) break;
      if (status.MPI_TAG == kTask) {
        std::uint64_t task = 0;
        MPI_Recv(&task, 1, MPI_UINT64_T, 0, kTask, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        pool.submit(static_cast<std::size_t>(task));
      } else if (status.MPI_TAG == kStop) {
        MPI_Recv(nullptr, 0, MPI_BYTE, 0, kStop, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        stop = true;  // the root sends it once this rank has nothing running
        break;
      } else {
        throw std::logic_error("executor: unexpected MPI tag " + std::to_string(status.MPI_TAG));
      }
    }
    if (stop) break;
    pool.wait_for_outcome(kPollInterval);
    // Progress before outcomes: a finished task's progress is gone from the
    // pool by the time its outcome is there.
    if (Clock::now() - last_progress >= kRemoteProgressInterval) {
      for (const auto& [task, fraction] : pool.take_progress()) {
        std::string message;
        put<std::uint64_t>(message, task);
        put<double>(message, fraction);
        send_bytes(message, 0, kProgress);
      }
      last_progress = Clock::now();
    }
    for (const TaskOutcome& outcome : pool.take_outcomes()) {
      ++summary.tasks;
      if (!outcome.ok) ++summary.failed;
      send_bytes(encode(outcome), 0, kOutcome);
    }
  }
  summary.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return summary;
}

}  // namespace

MpiSession::MpiSession() {
  if (!launched_by_mpirun()) return;
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (initialised != 0 || finalised != 0) {
    throw std::logic_error("MpiSession: expected one per process, got a second one");
  }
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw std::runtime_error(
        "MPI: expected thread support MPI_THREAD_FUNNELED (worker threads beside MPI), got level " +
        std::to_string(provided));
  }
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (!active_) return;
  if (!exchanged_ && size_ > 1) {
    // This rank leaves without the exchange the others wait for: say so.
    if (rank_ == 0) {
      for (int r = 1; r < size_; ++r) send_empty(r, kStop);
    } else {
      send_empty(0, kQuit);
    }
  }
  MPI_Finalize();
}

namespace detail {

ExecutionSummary execute_tasks_mpi(const MpiSession& mpi, const std::vector<std::size_t>& tasks,
                                   const ExecutorOptions& options, const TaskWork& work,
                                   RootCallbacks& callbacks) {
  ExecutionSummary summary = mpi.is_root() ? run_root(mpi, tasks, options, work, callbacks)
                                           : run_worker(mpi, options, work);
  MpiAccess::set_exchanged(mpi);
  return summary;
}

}  // namespace detail
}  // namespace railval::validation
