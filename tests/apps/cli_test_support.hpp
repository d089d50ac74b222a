#pragma once
// Shared by the CLI tests: run the railval program (RAILVAL_EXE) and a
// per-test scratch folder under RAILVAL_TEST_TMP.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace railval::test {

struct RunResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

inline RunResult run_railval(const std::string& args) {
  const std::string command = fmt::format("'{}' {} 2>&1", RAILVAL_EXE, args);
  RunResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) result.output += buffer.data();
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

#ifdef RAILVAL_MPIEXEC
// mpirun as CI runs it (tests/validation/mpi_executor_test.cpp): as root it
// needs both OMPI_ALLOW variables; in a container the shared-memory
// transport without its single-copy mechanism, and more ranks than cores.
inline std::string mpirun(int ranks) {
  return fmt::format(
      "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '{}' -n {} --oversubscribe "
      "--mca btl self,vader --mca btl_vader_single_copy_mechanism none",
      RAILVAL_MPIEXEC, ranks);
}
#endif

// A fresh folder per test, named after the suite prefix and the test.
class ScratchDirTest : public ::testing::Test {
 protected:
  explicit ScratchDirTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    const char* base = std::getenv("RAILVAL_TEST_TMP");
    dir_ = std::filesystem::path(base ? base : "/tmp") /
           (prefix_ + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const std::filesystem::path path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }
  std::size_t files_in_dir() const {
    return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir_), {}));
  }

  std::string prefix_;
  std::filesystem::path dir_;
};

}  // namespace railval::test
