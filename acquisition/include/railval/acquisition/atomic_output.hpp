#pragma once
// An output file written under a temporary name beside the target and renamed
// onto it on commit(); removed if the object dies uncommitted. Every railval
// output goes through this so a failure leaves no partial file, and every
// output's missing folders are created here (the one rule for all commands;
// check_output_path() refuses what cannot be created or written). Live
// temporaries are also known to a signal handler (install_interrupt_cleanup)
// so that Ctrl-C or SIGTERM leaves none behind either.

#include <filesystem>
#include <string_view>

namespace railval::acquisition {

class AtomicOutput {
 public:
  // Creates the target's missing folders (throws std::filesystem_error).
  explicit AtomicOutput(std::filesystem::path target);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  const std::filesystem::path& temporary() const { return temporary_; }
  const std::filesystem::path& target() const { return target_; }
  void commit();  // rename temporary -> target (throws std::runtime_error on failure)

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  bool committed_ = false;
  int slot_ = -1;  // in the interrupt handler's table, -1: not tracked
};

// Installs handlers for SIGINT and SIGTERM that remove every live
// AtomicOutput's temporary file, say so on stderr, and then end the process
// by the same signal (its exit status shows the interruption). Call once,
// early in main. At most 32 temporaries are tracked at a time (railval
// writes one or two).
void install_interrupt_cleanup();

// Writes `text` to `target` through an AtomicOutput (small outputs: tables,
// settings). Throws std::runtime_error when the file cannot be written.
void write_file_atomically(const std::filesystem::path& target, std::string_view text);

// Refuses, before any work, an output that could not be written at its end:
// an existing directory, a path through a file ("a.csv/out.h5"), or a folder
// in which no file can be created (permissions, a read-only file system; a
// file is created there and removed to find out). Missing folders are not an
// error: AtomicOutput creates them. Throws InputError naming `option` ("-o")
// and the path.
void check_output_path(const std::filesystem::path& output, std::string_view option);

}  // namespace railval::acquisition
