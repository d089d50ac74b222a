#pragma once
// The stamp of a finished campaign run (runs/<id>/run.toml, written last):
// what defined it (the digest of its definition), the input files it read
// with their content digests, and its output files with sizes and digests.
// A campaign that resumes keeps a run only when all of these still hold;
// anything else (no stamp, a stamp that does not parse, a changed input, a
// missing or altered output) redoes the run. Digests are 64-bit FNV-1a of
// the bytes, written as 16 hex digits: a change detector, not a security
// measure.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace railval::validation {

// FNV-1a 64 of `text`, as 16 hex digits.
std::string text_digest(std::string_view text);
// Of a file's bytes (read in blocks); nullopt when it cannot be read.
std::optional<std::string> file_digest(const std::filesystem::path& file);

struct StampedFile {
  std::string path;    // inputs: absolute; outputs: relative to the run folder
  std::string digest;  // file_digest
  std::uintmax_t bytes = 0;
};

struct RunStamp {
  std::string id;
  std::string definition_digest;  // text_digest(run_definition(...))
  std::vector<StampedFile> inputs, outputs;
  double wall_s = 0;        // the run's wall time [s]
  std::string summary;      // the simulation summary's brief line
};

// Stamps `outputs` (relative to `run_dir`) and the inputs as read now.
RunStamp make_run_stamp(std::string id, std::string definition_digest,
                        const std::vector<std::filesystem::path>& inputs,
                        const std::filesystem::path& run_dir,
                        const std::vector<std::string>& outputs);

// Written through AtomicOutput: a stamp is there whole or not at all.
void write_run_stamp(const std::filesystem::path& file, const RunStamp& stamp);
// nullopt, with the reason in `why`, when the file is missing or not a stamp.
std::optional<RunStamp> read_run_stamp(const std::filesystem::path& file, std::string& why);

// Empty when the stamp still holds for `definition_digest`, its inputs and
// the outputs in `run_dir`; else the first thing that does not ("input
// datasets/vehicles/c70_loaded.toml changed").
std::string stamp_mismatch(const RunStamp& stamp, std::string_view definition_digest,
                           const std::filesystem::path& run_dir);

}  // namespace railval::validation
