// Tests of the executor on one process (the thread pool): every task runs
// once, outcomes carry their task and payload, failures stay with their task,
// callbacks come on the calling thread, stops and callback errors drain
// cleanly. The runs across MPI ranks are mpi_executor_test.cpp.
#include "railval/validation/task_executor.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace rv = railval::validation;

// Not started by mpirun (ctest sets no launcher variables): an inactive session.
const rv::MpiSession& session() {
  static const rv::MpiSession mpi;
  return mpi;
}

TEST(MpiSession, IsInactiveWithoutMpirun) {
  EXPECT_FALSE(session().active());
  EXPECT_EQ(session().rank(), 0);
  EXPECT_EQ(session().size(), 1);
  EXPECT_TRUE(session().is_root());
}

TEST(ExecutorOptions, ValidateExplainsTheThreadCount) {
  EXPECT_EQ(rv::ExecutorOptions{}.validate(), "");
  rv::ExecutorOptions none;
  none.threads = 0;
  EXPECT_EQ(none.validate(), "threads: expected a count in [1, 1024], got 0");
  const auto work = [](std::size_t, const std::function<void(double)>&) { return std::string(); };
  EXPECT_THROW(rv::execute_tasks(session(), {1}, none, work, {}), std::invalid_argument);
}

TEST(ExecuteTasks, RefusesATaskListedTwice) {
  std::atomic<int> calls{0};
  const auto work = [&](std::size_t, const std::function<void(double)>&) {
    ++calls;
    return std::string();
  };
  try {
    rv::execute_tasks(session(), {4, 2, 4}, {}, work, {});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "tasks: expected distinct task numbers, got 4 more than once");
  }
  EXPECT_EQ(calls.load(), 0) << "no task may start before the list is checked";
}

TEST(ExecuteTasks, EmptyListReturnsAtOnce) {
  bool worked = false, delivered = false;
  const auto summary = rv::execute_tasks(
      session(), {}, {},
      [&](std::size_t, const std::function<void(double)>&) {
        worked = true;
        return std::string();
      },
      [&](const rv::TaskOutcome&) { delivered = true; });
  EXPECT_FALSE(worked);
  EXPECT_FALSE(delivered);
  EXPECT_EQ(summary.tasks, 0u);
  EXPECT_EQ(summary.not_started, 0u);
}

// Tests that each task of a subset given out of order runs exactly once, its
// outcome carries its own task number and payload, and no more tasks run at
// once than there are threads (a counter raised and lowered around work()).
TEST(ExecuteTasks, EveryTaskRunsOnceWithItsPayloadForOneToFourThreads) {
  std::vector<std::size_t> tasks;
  for (std::size_t t = 61; t-- > 1;)
    if (t % 3 != 0) tasks.push_back(t);  // 40 tasks, descending, gaps
  for (unsigned threads = 1; threads <= 4; ++threads) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    std::array<std::atomic<int>, 61> runs{};
    std::atomic<int> running{0}, most{0};
    const auto work = [&](std::size_t task, const std::function<void(double)>&) {
      const int now = ++running;
      for (int seen = most.load(); now > seen && !most.compare_exchange_weak(seen, now);) {
      }
      ++runs[task];
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      --running;
      return "payload " + std::to_string(task * task);
    };
    std::map<std::size_t, rv::TaskOutcome> outcomes;
    rv::ExecutorOptions options;
    options.threads = threads;
    const auto summary =
        rv::execute_tasks(session(), tasks, options, work, [&](const rv::TaskOutcome& o) {
          EXPECT_TRUE(outcomes.emplace(o.task, o).second)
              << "task " << o.task << " delivered twice";
        });
    EXPECT_EQ(summary.tasks, tasks.size());
    EXPECT_EQ(summary.failed, 0u);
    EXPECT_EQ(summary.threads, threads);
    EXPECT_EQ(summary.ranks, 1);
    EXPECT_LE(most.load(), static_cast<int>(threads));
    ASSERT_EQ(outcomes.size(), tasks.size());
    for (const std::size_t t : tasks) {
      EXPECT_EQ(runs[t].load(), 1) << "task " << t;
      const rv::TaskOutcome& o = outcomes.at(t);
      EXPECT_TRUE(o.ok);
      EXPECT_EQ(o.payload, "payload " + std::to_string(t * t));
      EXPECT_EQ(o.rank, 0);
      EXPECT_GE(o.seconds, 0.0);
    }
    for (std::size_t t = 0; t < runs.size(); t += 3) {
      EXPECT_EQ(runs[t].load(), 0) << "task " << t << " was not asked for";
    }
  }
}

TEST(ExecuteTasks, AThrowingTaskFailsWithItsMessageWhileTheOthersFinish) {
  const auto work = [](std::size_t task, const std::function<void(double)>&) -> std::string {
    if (task == 3) throw std::runtime_error("run 3: train derailed at 1520.0 m");
    if (task == 4) throw 42;  // not a std::exception
    return "fine " + std::to_string(task);
  };
  std::map<std::size_t, rv::TaskOutcome> outcomes;
  rv::ExecutorOptions options;
  options.threads = 3;
  const auto summary = rv::execute_tasks(session(), {0, 1, 2, 3, 4, 5, 6, 7}, options, work,
                                         [&](const rv::TaskOutcome& o) { outcomes[o.task] = o; });
  EXPECT_EQ(summary.tasks, 8u);
  EXPECT_EQ(summary.failed, 2u);
  ASSERT_EQ(outcomes.size(), 8u);
  EXPECT_FALSE(outcomes[3].ok);
  EXPECT_EQ(outcomes[3].error, "run 3: train derailed at 1520.0 m");
  EXPECT_EQ(outcomes[3].payload, "");
  EXPECT_FALSE(outcomes[4].ok);
  EXPECT_EQ(outcomes[4].error, "unknown exception (not derived from std::exception)");
  for (const std::size_t t : {0, 1, 2, 5, 6, 7}) {
    EXPECT_TRUE(outcomes[t].ok) << t;
    EXPECT_EQ(outcomes[t].payload, "fine " + std::to_string(t));
  }
  EXPECT_EQ(summary.brief().rfind("8 tasks (2 failed) on 1 rank x 3 threads in ", 0), 0u)
      << summary.brief();
}

// Tests that progress and done come on the thread that called execute_tasks.
// Each task reports 0.25 (out of range values are clamped: 7.0 -> 1.0) and
// waits until on_progress has seen it, so the test does not hang on timing:
// the wait gives up after 20 s and the test then fails on the missing call.
TEST(ExecuteTasks, ProgressAndDoneArriveOnTheCallingThread) {
  const auto caller = std::this_thread::get_id();
  std::array<std::atomic<bool>, 4> seen{};
  const auto work = [&](std::size_t task, const std::function<void(double)>& progress) {
    progress(task == 2 ? 7.0 : 0.25);
    const auto start = std::chrono::steady_clock::now();
    while (!seen[task].load() &&
           std::chrono::steady_clock::now() - start < std::chrono::seconds(20))
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return std::string("done");
  };
  std::map<std::size_t, double> fractions;
  int done_calls = 0;
  rv::ExecutorOptions options;
  options.threads = 2;
  rv::execute_tasks(
      session(), {0, 1, 2, 3}, options, work,
      [&](const rv::TaskOutcome& o) {
        EXPECT_EQ(std::this_thread::get_id(), caller);
        EXPECT_TRUE(seen[o.task].load())
            << "the outcome of task " << o.task << " came before its progress";
        ++done_calls;
      },
      [&](std::size_t task, double fraction) {
        EXPECT_EQ(std::this_thread::get_id(), caller);
        fractions[task] = fraction;
        seen[task].store(true);
      });
  EXPECT_EQ(done_calls, 4);
  const std::map<std::size_t, double> expected{{0, 0.25}, {1, 0.25}, {2, 1.0}, {3, 0.25}};
  EXPECT_EQ(fractions, expected);
}

// Tests that a stop (as an interrupt handler would set it) hands out no more
// tasks: one thread, the stop set when the first outcome arrives, so exactly
// one task ran and the other nine are counted as not started.
TEST(ExecuteTasks, AStopHandsOutNoMoreTasks) {
  std::atomic<bool> stop{false};
  std::atomic<int> calls{0};
  rv::ExecutorOptions options;
  options.stop = &stop;
  const auto work = [&](std::size_t, const std::function<void(double)>&) {
    ++calls;
    return std::string();
  };
  const auto summary = rv::execute_tasks(session(), {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, options, work,
                                         [&](const rv::TaskOutcome&) { stop = true; });
  EXPECT_EQ(calls.load(), 1);
  EXPECT_EQ(summary.tasks, 1u);
  EXPECT_EQ(summary.not_started, 9u);
  EXPECT_NE(summary.brief().find("stopped with 9 not started"), std::string::npos);
}

// Tests that an exception from done ends the run cleanly and reaches the
// caller: two threads take the first two tasks; done throws at the first
// outcome, so no third task starts and the exception comes out once both
// running tasks have ended.
TEST(ExecuteTasks, AnExceptionFromDoneDrainsAndIsRethrown) {
  std::atomic<int> calls{0};
  rv::ExecutorOptions options;
  options.threads = 2;
  const auto work = [&](std::size_t, const std::function<void(double)>&) {
    ++calls;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return std::string();
  };
  int done_calls = 0;
  try {
    rv::execute_tasks(session(), {0, 1, 2, 3, 4, 5}, options, work, [&](const rv::TaskOutcome&) {
      ++done_calls;
      throw std::runtime_error("cannot write runs/0.h5");
    });
    FAIL() << "expected the exception from done";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "cannot write runs/0.h5");
  }
  EXPECT_EQ(done_calls, 1);
  EXPECT_EQ(calls.load(), 2);
}

}  // namespace
