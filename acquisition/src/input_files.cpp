#include "railval/acquisition/input_files.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <system_error>

#include "railval/acquisition/input_error.hpp"

namespace railval::acquisition {
namespace {

namespace fs = std::filesystem;

struct NotedFile {
  fs::path path;  // as the reader named it, for the message
  dev_t device;
  ino_t inode;
};

// Readers may run on several threads (contact tables are built in parallel).
std::atomic<bool> g_noting{false};
std::atomic<bool> g_capturing{false};
std::mutex g_mutex;
std::vector<NotedFile> g_noted;
std::vector<NotedFile> g_captured;  // while an InputCapture lives
std::mutex g_capture_turn;          // held by the living InputCapture

void add_once(std::vector<NotedFile>& list, const fs::path& file, const struct stat& info) {
  for (const NotedFile& n : list) {
    if (n.device == info.st_dev && n.inode == info.st_ino) return;
  }
  list.push_back({file, info.st_dev, info.st_ino});
}

void note(const fs::path& file, const struct stat& info) {
  if (!g_noting.load() && !g_capturing.load()) return;
  const std::lock_guard lock(g_mutex);
  if (g_noting.load()) add_once(g_noted, file, info);
  if (g_capturing.load()) add_once(g_captured, file, info);
}

[[noreturn]] void refuse_open(const fs::path& file, std::string_view what, int error) {
  if (error == ENOENT) {
    throw_input_error({file.string()}, fmt::format("no such file (expected a {})", what));
  }
  throw_input_error({file.string()},
                    fmt::format("cannot open the {} for reading: {}", what, std::strerror(error)));
}

}  // namespace

void note_input_files() { g_noting.store(true); }

std::FILE* open_input_file(const fs::path& file, std::string_view what) {
  std::FILE* in = std::fopen(file.c_str(), "rb");
  if (in == nullptr) refuse_open(file, what, errno);
  struct stat info {};
  if (::fstat(::fileno(in), &info) != 0) {
    const int error = errno;
    std::fclose(in);
    refuse_open(file, what, error);
  }
  if (!S_ISREG(info.st_mode)) {
    std::fclose(in);
    throw_input_error({file.string()},
                      fmt::format("expected a {}, got {}", what,
                                  S_ISDIR(info.st_mode) ? "a directory" : "a special file"));
  }
  note(file, info);
  return in;
}

std::string read_input_text(const fs::path& file, std::string_view what) {
  std::FILE* in = open_input_file(file, what);
  std::string text;
  char buffer[65536];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, in)) > 0) text.append(buffer, n);
  const bool failed = std::ferror(in) != 0;
  std::fclose(in);
  if (failed) throw_input_error({file.string()}, fmt::format("cannot read the {}", what));
  if (text.starts_with("\xEF\xBB\xBF")) text.erase(0, 3);  // UTF-8 byte-order mark
  return text;
}

void note_input_file(const fs::path& file) {
  struct stat info {};
  if (::stat(file.c_str(), &info) == 0) note(file, info);
}

std::vector<fs::path> noted_input_files() {
  const std::lock_guard lock(g_mutex);
  std::vector<fs::path> out;
  for (const NotedFile& n : g_noted) out.push_back(n.path);
  return out;
}

InputCapture::InputCapture() : turn_(g_capture_turn) {
  const std::lock_guard lock(g_mutex);
  g_captured.clear();
  g_capturing.store(true);
}

InputCapture::~InputCapture() {
  const std::lock_guard lock(g_mutex);
  g_capturing.store(false);
  g_captured.clear();
}

std::vector<fs::path> InputCapture::files() const {
  const std::lock_guard lock(g_mutex);
  std::vector<fs::path> out;
  for (const NotedFile& n : g_captured) out.push_back(n.path);
  return out;
}

bool same_file(const fs::path& a, const fs::path& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0)
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  std::error_code ec;
  const fs::path normal = fs::weakly_canonical(a, ec);
  return !normal.empty() && normal == fs::weakly_canonical(b, ec);
}

void refuse_overwriting_inputs(const fs::path& output, std::initializer_list<fs::path> inputs,
                               std::string_view option) {
  const std::string name =
      option.empty() ? output.string() : fmt::format("{} {}", option, output.string());
  const auto refuse = [&](const fs::path& input) {
    throw_input_error({name}, fmt::format("expected an output other than the input '{}' "
                                          "(inputs are never overwritten)",
                                          input.string()));
  };
  for (const fs::path& input : inputs)
    if (!input.empty() && same_file(output, input)) refuse(input);
  struct stat out {};
  if (::stat(output.c_str(), &out) != 0) return;  // every noted input exists: it was read
  const std::lock_guard lock(g_mutex);
  for (const NotedFile& n : g_noted) {
    if (n.device == out.st_dev && n.inode == out.st_ino) refuse(n.path);
  }
}

}  // namespace railval::acquisition
