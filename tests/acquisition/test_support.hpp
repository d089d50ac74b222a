#pragma once
// Helpers shared by the acquisition tests: a per-test temporary directory,
// file writing, and a check that an InputError message names where it points.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "railval/acquisition/input_error.hpp"

namespace railval::acquisition::testing {

// A fresh directory for the running test under RAILVAL_TEST_TMP (set by ctest).
inline std::filesystem::path test_dir() {
  const char* root = std::getenv("RAILVAL_TEST_TMP");
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path dir = root != nullptr ? std::filesystem::path(root)
                                              : std::filesystem::temp_directory_path() / "railval";
  dir /= std::string(info->test_suite_name()) + "." + info->name();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void write_file(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs fn, expects an InputError, and returns its message after checking it
// contains every fragment.
inline std::string expect_input_error(const std::function<void()>& fn,
                                      const std::vector<std::string>& fragments) {
  try {
    fn();
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const auto& fragment : fragments) {
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "message lacks '" << fragment << "': " << message;
    }
    return message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected InputError, got none";
  return {};
}

// Files in dir (to check that a failed writer left nothing behind).
inline std::vector<std::string> files_in(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  return names;
}

}  // namespace railval::acquisition::testing
