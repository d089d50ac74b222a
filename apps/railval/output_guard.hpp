#pragma once
// The one output check of every railval command: before any work, each
// output can be written (acquisition::check_output_path) and is neither an
// input named on the command line nor another output; once the inputs are
// read and before the run, none is a file the run read (the case, vehicle
// files and their based_on chain, profiles, contact tables, irregularities,
// calibration, overrides: acquisition/input_files.hpp). Each refusal is an
// InputError (exit 2) naming the option.

#include <filesystem>
#include <initializer_list>
#include <span>
#include <string_view>

namespace railval::app {

struct OutputPath {
  std::string_view option;     // "-o", "--by-vehicle", ...
  std::filesystem::path path;  // empty: not asked for, skipped
};

void check_outputs(std::span<const OutputPath> outputs,
                   std::initializer_list<std::filesystem::path> inputs);
inline void check_outputs(std::initializer_list<OutputPath> outputs,
                          std::initializer_list<std::filesystem::path> inputs) {
  check_outputs(std::span<const OutputPath>(outputs.begin(), outputs.size()), inputs);
}

void refuse_outputs_over_read_inputs(std::span<const OutputPath> outputs);
inline void refuse_outputs_over_read_inputs(std::initializer_list<OutputPath> outputs) {
  refuse_outputs_over_read_inputs(std::span<const OutputPath>(outputs.begin(), outputs.size()));
}

}  // namespace railval::app
