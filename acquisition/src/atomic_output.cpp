#include "railval/acquisition/atomic_output.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "railval/acquisition/input_error.hpp"

namespace railval::acquisition {
namespace {

// The live temporaries, for the signal handler: fixed slots of C strings
// (a handler may only call async-signal-safe functions: unlink, write).
constexpr std::size_t kSlots = 32, kPathMax = 4096;
std::array<std::array<char, kPathMax>, kSlots> g_paths;
std::array<std::atomic<bool>, kSlots> g_live{};

int track(const std::filesystem::path& path) {
  const std::string s = path.string();
  if (s.size() >= kPathMax) return -1;
  for (std::size_t k = 0; k < kSlots; ++k) {
    if (g_live[k].load()) continue;
    std::memcpy(g_paths[k].data(), s.c_str(), s.size() + 1);
    g_live[k].store(true);
    return static_cast<int>(k);
  }
  return -1;
}

void untrack(int slot) {
  if (slot >= 0) g_live[static_cast<std::size_t>(slot)].store(false);
}

void write_stderr(const char* text) {
  ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
  (void)ignored;
}

extern "C" void remove_temporaries_and_exit(int sig) {
  for (std::size_t k = 0; k < kSlots; ++k) {
    if (!g_live[k].load()) continue;
    ::unlink(g_paths[k].data());
    write_stderr("railval: interrupted: removed the unfinished output ");
    write_stderr(g_paths[k].data());
    write_stderr("\n");
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

void install_interrupt_cleanup() {
  struct sigaction action {};
  action.sa_handler = remove_temporaries_and_exit;
  sigemptyset(&action.sa_mask);
  for (const int sig : {SIGINT, SIGTERM}) ::sigaction(sig, &action, nullptr);
}

AtomicOutput::AtomicOutput(std::filesystem::path target) : target_(std::move(target)) {
  if (target_.has_parent_path()) std::filesystem::create_directories(target_.parent_path());
  // Same directory as the target so the final rename stays on one filesystem.
  temporary_ = target_;
  temporary_ += ".tmp" + std::to_string(::getpid());
  slot_ = track(temporary_);
}

AtomicOutput::~AtomicOutput() {
  untrack(slot_);
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
}

void AtomicOutput::commit() {
  std::error_code error;
  std::filesystem::rename(temporary_, target_, error);
  if (error) {
    throw std::runtime_error("cannot move " + temporary_.string() + " to " + target_.string() +
                             ": " + error.message());
  }
  committed_ = true;
  untrack(slot_);
  slot_ = -1;
}

void write_file_atomically(const std::filesystem::path& target, std::string_view text) {
  AtomicOutput output(target);
  std::ofstream out(output.temporary(), std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) {
    throw std::runtime_error("cannot write " + target.string() + " (via " +
                             output.temporary().string() + ")");
  }
  output.commit();
}

void check_output_path(const std::filesystem::path& output, std::string_view option) {
  namespace fs = std::filesystem;
  const std::string name = fmt::format("{} {}", option, output.string());
  std::error_code ec;
  if (output.empty()) throw_input_error({option}, "expected an output path, got an empty one");
  if (fs::is_directory(output, ec)) {
    throw_input_error({name}, "expected a file to write, got a directory");
  }
  if (fs::exists(output, ec) && !fs::is_regular_file(output, ec)) {
    throw_input_error({name}, "expected a file to write, got a special file");
  }
  // The nearest folder that exists; the folders below it will be created.
  fs::path folder = output.parent_path();
  if (folder.empty()) folder = ".";
  while (!fs::exists(folder, ec) && folder.has_parent_path() && folder != folder.parent_path())
    folder = folder.parent_path();
  if (!fs::exists(folder, ec)) folder = ".";
  if (!fs::is_directory(folder, ec)) {
    throw_input_error({name},
                      fmt::format("expected a folder at '{}', got a file", folder.string()));
  }
  const fs::path probe = folder / (".railval-probe" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) {
    throw_input_error({name}, fmt::format("cannot write in the folder '{}': {}", folder.string(),
                                          std::strerror(errno)));
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace railval::acquisition
