#pragma once
// The files a run reads. Every reader opens its file through
// read_input_text() or open_input_file(), which refuse what is not a readable
// regular file with a plain message and note the file's identity (device
// and inode); refuse_overwriting_inputs() then compares an output with every
// file noted so far, so a different spelling, a symbolic or a hard link of an
// input is caught, whichever reader (case, vehicle file and its based_on
// chain, profile, contact table, irregularities, calibration, ...) read it.
// Noting starts with note_input_files() (main() calls it: one process, one
// run); until then only the inputs passed to the check are compared.

#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace railval::acquisition {

// Opens `file` for reading in binary mode and notes it as an input of this
// run. Throws InputError naming the file: "no such file", "is a directory,
// expected a file", or the system's reason it cannot be read. `what` names
// the file's role in messages ("vehicle file").
std::FILE* open_input_file(const std::filesystem::path& file, std::string_view what);

// The whole file as text (open_input_file), without a leading UTF-8
// byte-order mark (Windows editors write one; no railval format uses it).
std::string read_input_text(const std::filesystem::path& file, std::string_view what);

// From now on, every input opened is noted (call once, early in main).
void note_input_files();

// Notes a file a reader opened by other means (HDF5) as an input.
void note_input_file(const std::filesystem::path& file);

// The inputs noted so far in this process, as they were named when read.
std::vector<std::filesystem::path> noted_input_files();

// Collects every input opened, on any thread, while it lives: what one
// stage reads (a campaign run's case, vehicle files, profiles), for its
// fingerprint. One capture at a time in a process: a second one waits for
// the first to end, so stages that capture take turns.
class InputCapture {
 public:
  InputCapture();
  ~InputCapture();
  InputCapture(const InputCapture&) = delete;
  InputCapture& operator=(const InputCapture&) = delete;
  // The files opened so far, as their readers named them, each once.
  std::vector<std::filesystem::path> files() const;

 private:
  std::lock_guard<std::mutex> turn_;
};

// Whether a and b name one file: the same device and inode when both exist,
// else the same normalised path (a file not yet written).
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

// Throws InputError when `output` is the same file as an input of this run:
// one noted so far, or one of `inputs` (named on the command line, not yet
// read). Files that both exist compare by device and inode, others by their
// normalised paths. `option` names the output in the message
// ("-o", "--by-vehicle"; empty: the output's path alone).
void refuse_overwriting_inputs(const std::filesystem::path& output,
                               std::initializer_list<std::filesystem::path> inputs = {},
                               std::string_view option = {});

}  // namespace railval::acquisition
