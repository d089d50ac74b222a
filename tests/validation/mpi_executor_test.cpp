// Tests that the executor across MPI ranks gives the same outcomes as one
// process: mpi_executor_probe (RAILVAL_MPI_PROBE) runs once plainly (its
// MpiSession inactive) and under mpirun (RAILVAL_MPIEXEC), and the root's
// files are compared byte for byte. Label `mpi` (left out of the sanitizer
// run: OpenMPI's own allocations at exit read as leaks there).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct ProcessRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// `timeout` ends a run that hangs (the failure the protocol must not have)
// with exit code 124 instead of blocking the suite.
ProcessRun run(const std::string& command) {
  ProcessRun result;
  FILE* pipe = ::popen(("timeout 120 " + command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) result.output += buffer.data();
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// mpirun as CI runs it: as root it needs both OMPI_ALLOW variables; in a
// container the shared-memory transport without its single-copy mechanism
// (which needs ptrace rights a container lacks) and more ranks than cores.
std::string mpirun(int ranks) {
  return fmt::format(
      "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '{}' -n {} --oversubscribe "
      "--mca btl self,vader --mca btl_vader_single_copy_mechanism none",
      RAILVAL_MPIEXEC, ranks);
}

// A plain run must not see a launcher's variables, whatever ran the suite.
const std::string kPlain = "env -u OMPI_COMM_WORLD_SIZE -u PMIX_RANK -u PMI_SIZE";

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// task -> rank from a --ranks file; fails the test on a task listed twice.
std::map<std::size_t, int> ranks_of(const fs::path& path) {
  std::map<std::size_t, int> out;
  std::istringstream in(slurp(path));
  std::size_t task = 0;
  int rank = 0;
  while (in >> task >> rank)
    EXPECT_TRUE(out.emplace(task, rank).second) << "task " << task << " twice";
  return out;
}

class MpiExecutorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* root = std::getenv("RAILVAL_TEST_TMP");
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = (root != nullptr ? fs::path(root) : fs::temp_directory_path() / "railval") /
           (std::string(info->test_suite_name()) + "." + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string probe(const std::string& name, const std::string& extra) const {
    return fmt::format("'{}' --out '{}' --ranks '{}' {}", RAILVAL_MPI_PROBE,
                       (dir_ / (name + ".txt")).string(), (dir_ / (name + ".ranks")).string(),
                       extra);
  }
  fs::path dir_;
};

TEST_F(MpiExecutorTest, TwoRanksWriteWhatOneProcessWrites) {
  // 20 tasks of 50 ms: rank 1 starts within that and takes some of them.
  const std::string args = "--tasks 20 --sleep-ms 50";
  const ProcessRun plain = run(kPlain + " " + probe("plain", args));
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  const ProcessRun two = run(mpirun(2) + " " + probe("mpi", args));
  ASSERT_EQ(two.exit_code, 0) << two.output;

  const std::string expected = slurp(dir_ / "plain.txt");
  // 20 lines, 3 of them failures (tasks 3, 10, 17), task 5's 200 kB payload.
  EXPECT_GT(expected.size(), 200000u);
  EXPECT_NE(expected.find("10 failed task 10: deliberate failure\n"), std::string::npos);
  EXPECT_EQ(slurp(dir_ / "mpi.txt"), expected) << "the two runs' outcomes differ";

  const auto plain_ranks = ranks_of(dir_ / "plain.ranks");
  const auto mpi_ranks = ranks_of(dir_ / "mpi.ranks");
  ASSERT_EQ(plain_ranks.size(), 20u);
  ASSERT_EQ(mpi_ranks.size(), 20u);
  std::set<int> plain_set, mpi_set;
  for (const auto& [task, rank] : plain_ranks) plain_set.insert(rank);
  for (const auto& [task, rank] : mpi_ranks) mpi_set.insert(rank);
  EXPECT_EQ(plain_set, std::set<int>{0});
  EXPECT_EQ(mpi_set, (std::set<int>{0, 1})) << "both ranks should have run tasks";
  EXPECT_NE(two.output.find("20 tasks (3 failed) on 2 ranks"), std::string::npos) << two.output;
}

TEST_F(MpiExecutorTest, FewerTasksThanRanksEndCleanly) {
  // 3 ranks with 1 task and with none: the idle ranks are told to stop.
  for (const int tasks : {1, 0}) {
    const ProcessRun r =
        run(mpirun(3) + " " + probe(fmt::format("t{}", tasks), fmt::format("--tasks {}", tasks)));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(ranks_of(dir_ / fmt::format("t{}.ranks", tasks)).size(),
              static_cast<std::size_t>(tasks));
  }
}

TEST_F(MpiExecutorTest, WorkerRankThatLeavesEarlyDoesNotHangTheRoot) {
  // Rank 1 returns before the exchange (exit 2); rank 0 does every task
  // itself and writes the same file as a plain run; mpirun reports the
  // rank's failure by a non-zero exit (not 124, the timeout's).
  const std::string args = "--tasks 6";
  ASSERT_EQ(run(kPlain + " " + probe("plain", args)).exit_code, 0);
  const ProcessRun r = run(mpirun(2) + " " + probe("mpi", args + " --quit-rank 1"));
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.exit_code, 124) << "the run hung:\n" << r.output;
  EXPECT_EQ(slurp(dir_ / "mpi.txt"), slurp(dir_ / "plain.txt")) << r.output;
}

TEST_F(MpiExecutorTest, RootThatLeavesEarlyDoesNotHangTheWorkers) {
  const ProcessRun r = run(mpirun(2) + " " + probe("mpi", "--tasks 6 --quit-rank 0"));
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.exit_code, 124) << "the run hung:\n" << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "mpi.txt")) << "no rank should have written the outcomes";
}

}  // namespace
